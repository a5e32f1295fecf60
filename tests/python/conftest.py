import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("BRACHIATE_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.fixture(scope="session")
def source_dir() -> pathlib.Path:
    return SOURCE_DIR
