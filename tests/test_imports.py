"""Every module of the package imports (a name removed from one module but still imported
by another, e.g. a re-export taken for unused, fails here, not in a user's first figure)."""

from __future__ import annotations

import importlib
import pkgutil

import pytest

import trainbridge

MODULES = [m.name for m in pkgutil.walk_packages(trainbridge.__path__, "trainbridge.")
           if not m.name.endswith("__main__")]


def test_the_package_has_its_modules():
    assert len(MODULES) > 100 and "trainbridge.paper.fig1" in MODULES


@pytest.mark.parametrize("name", MODULES)
def test_module_imports(name):
    importlib.import_module(name)
