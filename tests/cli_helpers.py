"""The hooksim command line in a child process, as a user runs it (for the CLI tests)."""

from __future__ import annotations

import subprocess
import sys


def hooksim(*args: str, check: bool = True, timeout: float = 300.0) -> subprocess.CompletedProcess:
    """Run ``python -m hooksim_core.cli args...``; with ``check``, assert that it exited 0."""
    result = subprocess.run(
        [sys.executable, "-m", "hooksim_core.cli", *args], capture_output=True, text=True, timeout=timeout
    )
    if check:
        assert result.returncode == 0, result.stderr
    return result
