import os
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))


@pytest.fixture(scope="session")
def symcorr():
    import symcorr as module

    return module


@pytest.fixture(scope="session")
def data_dir():
    d = os.environ.get("SYMCORR_DATA", os.path.join(ROOT, "..", "shared", "data"))
    if not os.path.exists(os.path.join(d, "README.md")):
        pytest.skip("benchmark data not available")
    return d


@pytest.fixture(scope="session")
def cli():
    return os.path.join(ROOT, "build", "bin", "symcorr")
