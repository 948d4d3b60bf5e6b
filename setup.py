"""Build hook: compile the numba kernels into the wheel, so an installation starts warm.

Everything else is in pyproject.toml. After the usual ``build_py`` copy of the
package into the build folder, the kernels of ``build_support/kernel_signatures.txt``
(compiled by their argument types, two processes at once, begun early by the
build backend ``build_support/backend.py`` while pip collects the dependencies,
``build_support/kernel_precompile.py``) are copied next to their modules
(numba's ``__pycache__/*.nbi, *.nbc``), and the wheel carries these files. numba keys
them on the module's content (not its path or date), the numba release and
this machine's CPU, so the installed package loads them instead of compiling;
on another CPU or numba release it compiles on first use as before.

``TRAINBRIDGE_NO_PRECOMPILE=1`` skips it (a wheel for other machines). A failed
compilation never fails the build: the package then compiles on first use.
"""

from __future__ import annotations

import sys
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent


class BuildPyWithKernels(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return
        sys.path.insert(0, str(HERE / "build_support"))
        try:
            import kernel_precompile
        except ImportError:  # a tree without build_support: compile on first use
            return
        kernel_precompile.collect(HERE, Path(self.build_lib).resolve())


setup(cmdclass={"build_py": BuildPyWithKernels})
