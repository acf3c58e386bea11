"""Shared test fixtures: where the real DualSPHysics files and reference data live."""
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
FIXTURES = SHARED / "fixtures"
REFDATA = SHARED / "refdata"
EXAMPLES = REPO / "examples"


@pytest.fixture(scope="session")
def fixtures_dir() -> Path:
    if not FIXTURES.is_dir():
        pytest.fail(f"missing {FIXTURES}: the shared fixtures must sit beside the checkout")
    return FIXTURES


@pytest.fixture(scope="session")
def refdata_dir() -> Path:
    if not REFDATA.is_dir():
        pytest.fail(f"missing {REFDATA}: the shared reference data must sit beside the checkout")
    return REFDATA
