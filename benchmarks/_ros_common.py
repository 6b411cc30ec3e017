"""What the ROS benchmarks share (imported by them; `make bench` skips files starting with _)."""

from __future__ import annotations

import contextlib
import fcntl
import os
import subprocess
import tempfile
from collections.abc import Iterator
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
_domain_lock = None  # held until the process exits


def isolate_ros() -> int:
    """A free ROS domain (lock files shared with tests/conftest.py), localhost discovery, logs in build/."""
    global _domain_lock
    for i in range(100):
        domain = 1 + (os.getpid() + i) % 100
        handle = open(Path(tempfile.gettempdir()) / f"hooksim-test-ros-domain-{domain}.lock", "a+")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _domain_lock = handle
        break
    else:
        raise SystemExit("no free ROS domain")
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ["RMW_IMPLEMENTATION"] = "rmw_fastrtps_cpp"
    (REPO / "build" / "ros_log").mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("ROS_LOG_DIR", str(REPO / "build" / "ros_log"))
    return domain


def cpu_seconds(pid: int) -> float:
    """utime + stime of a process [s] (/proc/<pid>/stat)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


@contextlib.contextmanager
def child_process(args: list[str], **popen_kwargs) -> Iterator[subprocess.Popen]:
    """A child process, stopped with SIGINT (killed after 10 s) on exit."""
    process = subprocess.Popen(args, stdin=subprocess.DEVNULL, **popen_kwargs)
    try:
        yield process
    finally:
        process.send_signal(2)
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
