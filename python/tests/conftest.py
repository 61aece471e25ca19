import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("HNUSS_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def data():
    """The repository's bundled meshes (examples/data)."""
    return SOURCE_DIR / "examples" / "data"


@pytest.fixture
def cli():
    """The hnuss command-line tool of the same build (ctest sets HNUSS_CLI)."""
    path = os.environ.get("HNUSS_CLI")
    if not path or not os.path.exists(path):
        pytest.fail("HNUSS_CLI does not name the built hnuss tool (run through ctest)")
    return path
