"""The numba cache folder follows the kernel sources (liqsim/_kernel_cache.py)."""

from __future__ import annotations

from liqsim._kernel_cache import kernel_cache_dir, source_hash


def _tree(root, contact_law: str, cli: str) -> None:
    (root / "grains").mkdir(parents=True, exist_ok=True)
    (root / "grains" / "contact.py").write_text(f"from numba import njit\n{contact_law}\n")
    (root / "cli.py").write_text(cli)


def test_an_edit_of_an_inlined_helper_changes_the_cache_folder(tmp_path):
    _tree(tmp_path, "F = 1", "print('a')")
    before = source_hash(tmp_path)
    _tree(tmp_path, "F = 2", "print('a')")
    assert source_hash(tmp_path) != before


def test_edits_outside_the_kernel_modules_keep_the_cache(tmp_path):
    _tree(tmp_path, "F = 1", "print('a')")
    before = source_hash(tmp_path)
    _tree(tmp_path, "F = 1", "print('b')")
    assert source_hash(tmp_path) == before


def test_the_folder_lives_under_the_user_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    _tree(tmp_path / "src", "F = 1", "")
    path = kernel_cache_dir(tmp_path / "src")
    assert path.parent == tmp_path / "xdg" / "liqsim" / "numba"
    assert path.name == source_hash(tmp_path / "src")
