"""The version of trainbridge, as installed (``trainbridge --version``, the web page)."""

from __future__ import annotations


def version() -> str:
    """The installed distribution's version, or the package's ``__version__`` when run from a
    source tree that is not installed."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as dist_version

    try:
        return dist_version("trainbridge")
    except PackageNotFoundError:
        from . import __version__

        return __version__
