"""The check that the generated equations of motion are current (``tools/derive_eom.py --check``) re-derives
them with sympy: a minute and more on one core.  When its test is collected it starts with the session, in
a child process beside the other tests, and the test waits for its result."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
RUNNING = pytest.StashKey["subprocess.Popen[str]"]()


def start() -> subprocess.Popen[str]:
    """``tools/derive_eom.py --check`` in a child process (stdout and stderr captured)."""
    return subprocess.Popen(
        [sys.executable, str(ROOT / "tools" / "derive_eom.py"), "--check"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def stop(process: subprocess.Popen[str]) -> None:
    """End the check if it is still running (its test was deselected or never reached)."""
    if process.poll() is None:
        process.kill()
    process.communicate()
