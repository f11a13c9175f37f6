import pathlib

import pytest

SHARED = pathlib.Path(__file__).resolve().parents[1].parent / "shared"


@pytest.fixture(scope="session")
def shared_dir():
    """``../shared`` beside the checkout; tests that need it skip without it."""
    if not SHARED.is_dir():
        pytest.skip(f"../shared (paper, geometries, authors' catalogs) not found at {SHARED}")
    return SHARED


@pytest.fixture(scope="session")
def reference_catalogs(shared_dir):
    path = shared_dir / "reference-catalogs"
    if not (path / "Top6.xml").is_file():
        pytest.skip(f"the authors' catalogs are not in {path}")
    return path
