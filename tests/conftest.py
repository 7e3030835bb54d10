"""Shared fixtures for the API, case and CLI tests (the physics tests have their own)."""

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "examples"


@pytest.fixture
def examples_dir() -> Path:
    return EXAMPLES


@pytest.fixture
def example_cases():
    """Every example case file, so a new example is tested without editing the tests."""
    cases = sorted(EXAMPLES.glob("*.toml"))
    assert cases, f"no example cases found in {EXAMPLES}"
    return cases


@pytest.fixture
def stick_slip_params():
    """A short uniform string that sticks and slips within seconds (seed-002 style bit, stiff top).

    Coarse cells keep every test that runs it in the millisecond range.
    """
    return {
        "topdrive.mode": 1,
        "pipe.length": 1000.0,
        "bha.length": 0.0,
        "bit.inertia": 50.0,
        "bit.model": 1,
        "bit.radius": 0.155575,
        "solver.cell_length": 25.0,
    }


@pytest.fixture
def stick_slip_inputs():
    return {"topdrive.speed_command": ([0.0, 1.0], [0.0, 5.0]), "bit.weight_on_bit": 97347.0}
