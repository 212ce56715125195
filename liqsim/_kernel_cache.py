"""Where numba caches liqsim's compiled kernels: one folder per version of the source.

numba keys a cached function on the modification time of the file that defines it, not on
the numba functions it calls or inlines from other modules (the contact law in
`liqsim.grains.contact` is inlined into the force kernel of `liqsim.grains.kernels`). After
an edit of such a helper the kernel would load stale machine code. Keying the cache folder
on a hash of every source file that uses numba makes any edit of one start a fresh cache
(edits elsewhere, the CLI say, keep it). Folders of older sources are not pruned; `make clean`
removes them all.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


def source_hash(root: Path) -> str:
    """A short hash of the relative paths and contents of the ``*.py`` files under `root`
    that mention ``numba`` (the modules holding compiled kernels)."""
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        text = path.read_bytes()
        if b"numba" not in text:
            continue
        h.update(path.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(text)
        h.update(b"\0")
    return h.hexdigest()[:16]


def kernel_cache_dir(root: Path | None = None) -> Path:
    """``$XDG_CACHE_HOME/liqsim/numba/<source hash>`` (``~/.cache`` without XDG_CACHE_HOME)."""
    root = root or Path(__file__).resolve().parent
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "liqsim" / "numba" / source_hash(root)


def configure() -> None:
    """Point NUMBA_CACHE_DIR at `kernel_cache_dir()` unless the user has set it.

    Must run before numba is imported (numba reads the variable once); if numba is already
    loaded, its own default (``__pycache__`` beside the sources) stays in effect.
    """
    if "NUMBA_CACHE_DIR" not in os.environ:
        try:
            os.environ["NUMBA_CACHE_DIR"] = str(kernel_cache_dir())
        except (OSError, RuntimeError):  # unreadable sources, or no home: numba's default
            pass
