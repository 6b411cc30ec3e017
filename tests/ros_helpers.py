"""Helpers for tests that run real rclpy over real DDS (Fast DDS on loopback); no mocks.

The ROS environment (domain, discovery range, log directory) is set for the whole test run by
``tests/conftest.py`` before rclpy is imported; everything here inherits it.

- :func:`ros_node` -- an rclpy ``Context`` + node + executor of its own, cleaned up on exit (timers cancelled
  first, then node destroyed, then context shut down).
- :func:`python_child` / :func:`run_python` -- run a Python snippet in a child process with this venv's
  interpreter and the same ROS environment (for a second DDS participant in another process).
- :func:`ros2msg_schema` -- the complete ``ros2msg`` definition of a message type, in rosbag2's layout, from
  the ``.msg`` files installed in the venv (for MCAP tests).
- :func:`shm_segments` / :func:`shm_segments_in_use` -- Fast DDS shared-memory files in ``/dev/shm``.

Every wait has a timeout, so a broken DDS fails a test in seconds instead of hanging it.
"""

from __future__ import annotations

import contextlib
import os
import queue
import re
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

REPO_ROOT = Path(__file__).resolve().parents[1]
VENV_PREFIX = Path(sys.prefix)
SHARE_DIR = VENV_PREFIX / "share"

# ---------------------------------------------------------------------------------------------------------
# In-process node
# ---------------------------------------------------------------------------------------------------------


@dataclass
class RosNode:
    """A node with its own context and single-threaded executor (see :func:`ros_node`)."""

    context: Any
    node: Any
    executor: Any

    def spin_until(self, predicate: Callable[[], bool], timeout: float, step: float = 0.05) -> bool:
        """Spin until ``predicate()`` is true; return False if ``timeout`` seconds pass first."""
        deadline = time.monotonic() + timeout
        while True:
            if predicate():
                return True
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return False
            self.executor.spin_once(timeout_sec=min(step, remaining))

    def spin_for(self, duration: float, step: float = 0.05) -> None:
        """Spin for ``duration`` seconds."""
        self.spin_until(lambda: False, duration, step)


@contextlib.contextmanager
def ros_node(
    name: str,
    *,
    namespace: str | None = None,
    domain_id: int | None = None,
    **node_kwargs: Any,
) -> Iterator[RosNode]:
    """Create an rclpy context, a node in it and an executor spinning it; tear all three down on exit.

    ``domain_id`` defaults to ``ROS_DOMAIN_ID`` (set per test run by conftest). Extra keyword arguments go
    to ``rclpy.create_node`` (e.g. ``parameter_overrides``).
    """
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    context = Context()
    rclpy.init(context=context, domain_id=domain_id)
    node = executor = None
    try:
        node = rclpy.create_node(name, namespace=namespace, context=context, **node_kwargs)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        yield RosNode(context=context, node=node, executor=executor)
    finally:
        if node is not None:
            # Cancel timers before destroying the node, else rclpy prints
            # "cannot use Destroyable because destruction was requested".
            for timer in list(node.timers):
                timer.cancel()
                node.destroy_timer(timer)
        if executor is not None:
            executor.remove_node(node)
            executor.shutdown(timeout_sec=1.0)
        if node is not None:
            node.destroy_node()
        context.try_shutdown()


# ---------------------------------------------------------------------------------------------------------
# Child processes
# ---------------------------------------------------------------------------------------------------------


def child_env(extra: Mapping[str, str] | None = None) -> dict[str, str]:
    """The environment for a child Python: this process's (with conftest's ROS settings), plus ``extra``.

    It keeps ``_ROS_WHEELS_BOOTSTRAP_COMPLETE=1`` and ``LD_LIBRARY_PATH``, which the venv's start-up hook
    set when this process started: the child runs the same venv's interpreter, so both are right for it,
    and it skips the hook's re-exec (tests/test_msgs_seastate.py checks that rclpy works in such a child).
    """
    env = dict(os.environ)
    env["PYTHONUNBUFFERED"] = "1"
    if extra:
        env.update(extra)
    return env


@dataclass
class PythonChild:
    """A running child Python (see :func:`python_child`). Its stdout and stderr are merged and collected."""

    process: subprocess.Popen[str]
    name: str
    _lines: queue.Queue[str | None] = field(default_factory=queue.Queue)
    _seen: list[str] = field(default_factory=list)
    _eof: bool = False

    def __post_init__(self) -> None:
        threading.Thread(target=self._pump, name=f"{self.name}-stdout", daemon=True).start()

    def _pump(self) -> None:
        assert self.process.stdout is not None
        for line in self.process.stdout:
            self._lines.put(line.rstrip("\n"))
        self._lines.put(None)

    def _drain(self, timeout: float) -> bool:
        """Move one output line to ``_seen``; False at the end of the output or after ``timeout`` s."""
        if self._eof:
            return False
        try:
            line = self._lines.get(timeout=max(timeout, 0.0)) if timeout > 0 else self._lines.get_nowait()
        except queue.Empty:
            return False
        if line is None:
            self._eof = True
            return False
        self._seen.append(line)
        return True

    def wait_for_line(self, pattern: str, timeout: float) -> re.Match[str]:
        """Wait for an output line matching the regex ``pattern``; AssertionError after ``timeout`` s or
        when the child's output ends without one."""
        regex = re.compile(pattern)
        for line in self._seen:
            if m := regex.search(line):
                return m
        deadline = time.monotonic() + timeout
        while self._drain(deadline - time.monotonic()):
            if m := regex.search(self._seen[-1]):
                return m
        why = "its output ended" if self._eof else f"{timeout} s passed"
        raise AssertionError(f"{self.name}: no line matching {pattern!r} ({why})\n{self.describe()}")

    def output(self) -> str:
        """Everything the child printed so far."""
        while self._drain(0):
            pass
        return "\n".join(self._seen)

    def describe(self) -> str:
        code = self.process.poll()
        state = "running" if code is None else f"exited with {code}"
        return f"--- {self.name} ({state}) output ---\n{self.output()}\n--- end of {self.name} output ---"

    def wait(self, timeout: float) -> int:
        """Wait for the child to exit by itself; AssertionError (child killed) after ``timeout`` s."""
        try:
            code = self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.stop()
            raise AssertionError(f"{self.name} did not exit within {timeout} s\n{self.describe()}") from None
        self._drain_until_eof(1.0)
        return code

    def _drain_until_eof(self, timeout: float) -> None:
        deadline = time.monotonic() + timeout
        while self._drain(deadline - time.monotonic()):
            pass

    def stop(self, grace: float = 5.0) -> int:
        """End the child: SIGINT (rclpy shuts down cleanly, freeing its shared memory), then SIGTERM, then
        SIGKILL (which would leave Fast DDS segments in /dev/shm for conftest to clean)."""
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            if self.process.poll() is not None:
                break
            self.process.send_signal(sig)
            try:
                self.process.wait(timeout=grace)
            except subprocess.TimeoutExpired:
                continue
        self._drain_until_eof(1.0)
        return self.process.wait()


@contextlib.contextmanager
def python_child(
    code: str,
    args: Sequence[str] = (),
    *,
    name: str = "child",
    env: Mapping[str, str] | None = None,
    cwd: str | os.PathLike[str] | None = None,
) -> Iterator[PythonChild]:
    """Start ``sys.executable -c code args...`` with the test run's ROS environment; stop it on exit.

    Inside the snippet, ``sys.argv[1:]`` is ``args``. Use :meth:`PythonChild.wait_for_line` to synchronise
    on what it prints, and :meth:`PythonChild.wait` to require that it exits by itself.
    """
    process = subprocess.Popen(
        [sys.executable, "-c", code, *args],
        env=child_env(env),
        cwd=cwd if cwd is not None else REPO_ROOT,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        bufsize=1,
    )
    child = PythonChild(process=process, name=name)
    try:
        yield child
    finally:
        child.stop()


def run_python(
    code: str,
    args: Sequence[str] = (),
    *,
    timeout: float = 30.0,
    env: Mapping[str, str] | None = None,
    check: bool = True,
) -> subprocess.CompletedProcess[str]:
    """Run a snippet to completion in a child Python (as :func:`python_child`); return its result.

    With ``check`` (the default) a non-zero exit or a timeout is an AssertionError showing the output.
    """
    try:
        result = subprocess.run(
            [sys.executable, "-c", code, *args],
            env=child_env(env),
            cwd=REPO_ROOT,
            stdin=subprocess.DEVNULL,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired as exc:
        raise AssertionError(
            f"child Python did not finish within {timeout} s\n{exc.stdout}\n{exc.stderr}"
        ) from None
    if check and result.returncode != 0:
        raise AssertionError(
            f"child Python exited with {result.returncode}\n--- stdout ---\n{result.stdout}"
            f"\n--- stderr ---\n{result.stderr}"
        )
    return result


# ---------------------------------------------------------------------------------------------------------
# Message definitions (ros2msg, rosbag2 layout)
# ---------------------------------------------------------------------------------------------------------

# rosbag2_cpp's LocalMessageDefinitionSource (Jazzy), transcribed: its PRIMITIVE_TYPES (plus wstring, which
# hooksim treats as primitive where rosbag2 would fall back to IDL) and its MSG_FIELD_TYPE_REGEX.
_PRIMITIVES = {
    "bool",
    "byte",
    "char",
    "float32",
    "float64",
    "int8",
    "uint8",
    "int16",
    "uint16",
    "int32",
    "uint32",
    "int64",
    "uint64",
    "string",
    "wstring",
}
_ROSBAG2_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+", re.ASCII)
ROS2MSG_DELIMITER = "=" * 80


def msg_file(type_name: str, share: Path = SHARE_DIR) -> Path:
    """The installed ``.msg`` file of ``pkg/msg/Type`` (or ``pkg/Type``)."""
    pkg, _, rest = type_name.partition("/")
    return share / pkg / "msg" / f"{rest.rpartition('/')[2]}.msg"


def _rosbag2_deps(text: str, package: str) -> list[str]:
    """parse_msg_dependencies: a std::set of the field types as written, same-package ones prefixed."""
    deps = set()
    for match in _ROSBAG2_FIELD_TYPE.finditer(text):
        if match.group(1) not in _PRIMITIVES:
            deps.add(match.group(1) if "/" in match.group(1) else package + "/" + match.group(1))
    return sorted(deps)


def _rosbag2_full_text(type_name: str, share: Path) -> tuple[str, list[str]]:
    """get_full_text: (the concatenated text, the names of the MSG: sections in order)."""
    seen: set[str] = set()
    order: list[str] = []

    def append_recursive(name: str) -> str:
        result = msg_file(name, share).read_bytes().decode("utf-8")
        for dep in _rosbag2_deps(result, name.split("/")[0]):
            if dep not in seen:
                seen.add(dep)
                order.append(dep)
                result += "\n" + ROS2MSG_DELIMITER + "\nMSG: " + dep + "\n" + append_recursive(dep)
        return result

    return append_recursive(type_name), order


def ros2msg_dependencies(type_name: str, share: Path = SHARE_DIR) -> list[str]:
    """The names of the ``MSG:`` sections rosbag2 writes for ``type_name``, in order (as written)."""
    return _rosbag2_full_text(type_name, share)[1]


def ros2msg_schema(type_name: str, share: Path = SHARE_DIR) -> str:
    """The complete ``ros2msg`` definition of ``type_name`` (``pkg/msg/Type``) as rosbag2 Jazzy writes it: the
    .msg file as installed, then depth first, dependencies sorted and each once, ``"\n" + 80 "=" + "\nMSG: "
    + name as written + "\n"`` and the dependency's .msg file."""
    return _rosbag2_full_text(type_name, share)[0]


# ---------------------------------------------------------------------------------------------------------
# Fast DDS shared memory
# ---------------------------------------------------------------------------------------------------------

SHM_DIR = Path("/dev/shm")
_SHM_PREFIXES = ("fastrtps_", "fast_datasharing", "sem.fastrtps_", "sem.fast_datasharing")


def shm_segments() -> set[str]:
    """Names of the Fast DDS files (segments, their ``_el`` lock files, ``sem.*`` mutexes) in /dev/shm."""
    try:
        return {p.name for p in SHM_DIR.iterdir() if p.name.startswith(_SHM_PREFIXES)}
    except FileNotFoundError:
        return set()


def shm_base(name: str) -> str:
    """The segment a /dev/shm file belongs to: ``sem.fastrtps_port7000_mutex`` -> ``fastrtps_port7000``."""
    if name.startswith("sem."):
        name = name[4:]
    for suffix in ("_el", "_mutex"):
        name = name.removesuffix(suffix)
    return name


def shm_segments_in_use() -> set[str]:
    """Segments (see :func:`shm_base`) that a live process has mapped or open, read from /proc."""
    in_use: set[str] = set()
    prefix = str(SHM_DIR) + "/"
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        with contextlib.suppress(OSError):
            for line in (proc / "maps").read_text().splitlines():
                parts = line.split(maxsplit=5)
                path = parts[5] if len(parts) == 6 else ""
                if path.startswith(prefix):
                    in_use.add(shm_base(path[len(prefix) :].removesuffix(" (deleted)")))
        with contextlib.suppress(OSError):
            for fd in (proc / "fd").iterdir():
                with contextlib.suppress(OSError):
                    target = os.readlink(fd)
                    if target.startswith(prefix):
                        in_use.add(shm_base(target[len(prefix) :].removesuffix(" (deleted)")))
    return in_use


def fastdds_shm_clean(timeout: float = 30.0) -> subprocess.CompletedProcess[str] | None:
    """Run Fast DDS's ``fastdds shm clean`` (removes only segments of dead processes); None if not installed.

    The venv's ``bin/fastdds`` wrapper runs whatever ``python3`` is first on PATH, so this calls its script
    ``<venv>/tools/fastdds/fastdds.py`` with this interpreter instead.
    """
    script = VENV_PREFIX / "tools" / "fastdds" / "fastdds.py"
    if script.is_file():
        cmd = [sys.executable, str(script), "shm", "clean"]
    elif (VENV_PREFIX / "bin" / "fastdds").is_file():
        cmd = [str(VENV_PREFIX / "bin" / "fastdds"), "shm", "clean"]
    else:
        return None
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)


# ---------------------------------------------------------------------------------------------------------
# hooksim nodes in child processes, parameters over the parameter services
# ---------------------------------------------------------------------------------------------------------

NODE_MAIN = "import sys; from {module} import main; sys.exit(main(sys.argv))"


@contextlib.contextmanager
def node_child(
    module: str,
    ros_args: Sequence[str] = (),
    *,
    name: str | None = None,
    env: Mapping[str, str] | None = None,
) -> Iterator[PythonChild]:
    """Run a hooksim node module (e.g. ``hooksim_ros.nodes.advisor``) as a child process with
    ``--ros-args ros_args...``; stopped (SIGINT first) on exit."""
    args = ["--ros-args", *ros_args] if ros_args else []
    with python_child(NODE_MAIN.format(module=module), args, name=name or module, env=env) as child:
        yield child


def _destroy_parameter_client(ros: RosNode, client: Any) -> None:
    """AsyncParameterClient has no destroy(): destroy the service clients it created on the node."""
    for name, value in list(vars(client).items()):
        if name.endswith("_client") and value in ros.node.clients:
            ros.node.destroy_client(value)


def set_parameters(
    ros: RosNode, node_name: str, values: Mapping[str, Any], timeout: float = 10.0
) -> list[Any]:
    """Set parameters of the node ``node_name`` through its parameter service; returns the
    rcl_interfaces/SetParametersResult of each (in order). AssertionError when the service does not answer."""
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    client = AsyncParameterClient(ros.node, node_name)
    try:
        assert client.wait_for_services(timeout_sec=timeout), f"{node_name}: no parameter services"
        future = client.set_parameters([Parameter(k, value=v) for k, v in values.items()])
        assert ros.spin_until(future.done, timeout), f"{node_name}: set_parameters did not answer"
        return list(future.result().results)
    finally:
        _destroy_parameter_client(ros, client)


def get_parameters(ros: RosNode, node_name: str, names: Sequence[str], timeout: float = 10.0) -> list[Any]:
    """Values of parameters of ``node_name`` (through its parameter service), in order."""
    from rclpy.parameter import parameter_value_to_python
    from rclpy.parameter_client import AsyncParameterClient

    client = AsyncParameterClient(ros.node, node_name)
    try:
        assert client.wait_for_services(timeout_sec=timeout), f"{node_name}: no parameter services"
        future = client.get_parameters(list(names))
        assert ros.spin_until(future.done, timeout), f"{node_name}: get_parameters did not answer"
        return [parameter_value_to_python(v) for v in future.result().values]
    finally:
        _destroy_parameter_client(ros, client)
