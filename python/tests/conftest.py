"""Where the tests find the CLI and the shared data (as the C++ tests do: $SHAPEPRINT_DATA, else
the build's default; with CI=true missing data fails the test instead of skipping it)."""
import os
import pathlib

import pytest


@pytest.fixture(scope="session")
def cli():
    return os.environ["SHAPEPRINT_CLI"]


@pytest.fixture(scope="session")
def data():
    folder = pathlib.Path(os.environ.get("SHAPEPRINT_DATA") or os.environ["SHAPEPRINT_DEFAULT_DATA"])
    if not (folder / "MANIFEST.md").exists():
        message = f"shared data missing at {folder}: set SHAPEPRINT_DATA"
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    return folder
