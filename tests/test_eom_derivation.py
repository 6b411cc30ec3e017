"""The generated equations of motion are what the sympy derivation gives today."""

import pytest
from derivation_check import RUNNING, start


def test_generated_code_is_current(request: pytest.FixtureRequest) -> None:
    pytest.importorskip("sympy")
    # Started with the session (tests/conftest.py), or now when this test runs alone.
    process = request.config.stash.get(RUNNING, None) or start()
    _, stderr = process.communicate(timeout=600)
    assert process.returncode == 0, stderr
