# pytest setup for the Python module's tests (tests/CMakeLists.txt runs them with the build's
# package on PYTHONPATH). Exit 77 (ctest: skipped) when the module was not built.
import glob
import os
import sys

import pytest


def pytest_configure(config):
    built = any(glob.glob(os.path.join(p, "handsim", "_core*.so"))
                for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) + sys.path if p)
    if not built:
        pytest.exit("handsim Python module not built (no pybind11?)", returncode=77)
