import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def musa_cli():
    """The command line built beside the package (make test sets MUSA_BINARY)."""
    path = os.environ.get("MUSA_BINARY", str(ROOT / "build" / "test" / "musa"))
    if not os.path.exists(path):
        pytest.fail(f"no musa binary at {path}: build it (make test does) or set MUSA_BINARY")
    return path
