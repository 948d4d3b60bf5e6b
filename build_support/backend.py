"""The build backend: setuptools', with the kernels' compile begun as soon as pip asks for the
wheel's requirements (``build_support/kernel_precompile.py``), so that it runs while pip
resolves and collects the run-time dependencies instead of after them.

Every hook is setuptools' own; the two first hooks of a wheel build also start the compile.
"""

from __future__ import annotations

from pathlib import Path

import kernel_precompile
from setuptools import build_meta as _setuptools
from setuptools.build_meta import *  # noqa: F403  (every hook as setuptools defines it)

ROOT = Path(__file__).resolve().parent.parent


def get_requires_for_build_wheel(config_settings=None):
    kernel_precompile.start(ROOT)
    return _setuptools.get_requires_for_build_wheel(config_settings)


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    kernel_precompile.start(ROOT)
    return _setuptools.prepare_metadata_for_build_wheel(metadata_directory, config_settings)
