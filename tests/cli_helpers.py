"""The hooksim command line as a user runs it, for the CLI tests: in a child process, or in this process
(quicker: the imports and compiled kernels are already loaded)."""

from __future__ import annotations

import subprocess
import sys

import pytest


def hooksim(*args: str, check: bool = True, timeout: float = 300.0) -> subprocess.CompletedProcess:
    """Run ``python -m hooksim_core.cli args...``; with ``check``, assert that it exited 0."""
    result = subprocess.run(
        [sys.executable, "-m", "hooksim_core.cli", *args], capture_output=True, text=True, timeout=timeout
    )
    if check:
        assert result.returncode == 0, result.stderr
    return result


def in_process(capsys: pytest.CaptureFixture[str], *args: str, check: bool = False) -> tuple[int, str, str]:
    """Run ``hooksim args...`` in this process: (exit code, stdout, stderr); with ``check``, assert that it
    exited 0."""
    from hooksim_core.cli import main

    capsys.readouterr()
    try:
        code = main(list(args))
    except SystemExit as exc:  # --help
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    if check:
        assert code == 0, err
    return code, out, err
