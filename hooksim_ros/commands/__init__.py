"""The ``hooksim`` subcommands of the ROS suite (entry point ``hooksim.commands``).

One module per area in ``COMMAND_MODULES``, each with ``register(subparsers)`` like
``hooksim_core.commands``; they import rclpy inside their handlers only, so ``hooksim --help`` stays fast
and works without a ROS graph.
"""

from __future__ import annotations

import argparse
import importlib

COMMAND_MODULES: tuple[str, ...] = ("bag", "estimate", "suite")


def register(sub: argparse._SubParsersAction) -> None:
    for name in COMMAND_MODULES:
        importlib.import_module(f"hooksim_ros.commands.{name}").register(sub)
