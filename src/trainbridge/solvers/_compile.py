"""The one place where the numerical kernels are handed to numba.

Every kernel module imports its decorators from here
(``from ._compile import njit, prange``) instead of from numba, so that

* the private numba option ``_nrt=False`` (compile without numba's reference
  counted runtime: smaller, faster code for kernels that allocate no arrays)
  is used only where the installed numba release accepts it; a release that
  no longer knows the option gets plain compilation (same results, the
  runtime left in), never an error at the first call;
* every kernel is cached on disk (``cache=True``) unless a caller says
  otherwise.

numba is imported here, so importing this module loads numba; the package
imports kernel modules lazily (``import trainbridge`` does not load numba).
"""

from __future__ import annotations

import numba
from numba import prange

__all__ = ["njit", "prange", "nrt_option_accepted"]


def _numba_knows(option: str) -> bool:
    """True if the installed numba's CPU target lists ``option`` as a target option."""
    try:
        from numba.core.cpu import CPUTargetOptions
        from numba.core.options import TargetOptions
    except ImportError:  # internal layout changed: assume the option is gone
        return False
    return isinstance(getattr(CPUTargetOptions, option, None), TargetOptions.Mapping)


def nrt_option_accepted() -> bool:
    """True if the installed numba release accepts ``_nrt`` (checked at each decoration)."""
    return _numba_knows("_nrt")


def njit(*args, **options):
    """``numba.njit`` with ``cache=True`` by default and the private options guarded.

    Used exactly like ``numba.njit``: bare (``@njit``), with options
    (``@njit(parallel=True)``) or with signatures. A private option the
    installed numba does not accept is dropped (plain compilation).
    """
    options.setdefault("cache", True)
    if "_nrt" in options and not nrt_option_accepted():
        del options["_nrt"]
    return numba.njit(*args, **options)
