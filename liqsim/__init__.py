"""liqsim: grain-scale simulation of drained, earthquake-induced soil liquefaction."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("liqsim")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.1.0"

__all__ = ["__version__"]
