"""Spinning a node whose busy subscriptions are drained through a wait set of our own (bridge, recorder).

rclpy's executor rebuilds its whole wait set in Python at every wake-up (about 0.4 ms for a node with a
dozen subscriptions and their QoS event handlers), runs one callback per ready entity, and after each one
triggers its own guard condition, so that it wakes once more. A node that forwards or records every topic
of the graph spends nearly all its CPU there. :func:`spin_draining` instead

- waits on the *drained* subscriptions itself: a wait set of just their handles, built in microseconds;
- at each wake-up takes everything waiting on all of them (the node's ``drain``, with :func:`take_waiting`);
- after a wake-up that took only a few messages pauses ``batch_wait_s`` [s], so that the next one takes
  many (a sample's messages arrive over a millisecond or so, one topic after the other);
- every ``poll_period_s`` [s] runs, without blocking, whatever the executor has ready for the rest of the
  node: timers (so they fire up to that much late), parameter services, other subscriptions, and the QoS
  events of the drained subscriptions (rclpy's incompatible-QoS warning).

A drained subscription is made with :func:`drained_subscription`: it belongs to the node's
:class:`DrainedGroup`, which the executor leaves out of its wait set and whose callbacks it never runs.
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Callable
from typing import Any

from rclpy.callback_groups import CallbackGroup
from rclpy.executors import (
    ExternalShutdownException,
    ShutdownException,
    SingleThreadedExecutor,
    TimeoutException,
)
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy  # rclpy's executor's own
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.subscription import Subscription

DRAIN_LIMIT = (
    10_000  # messages taken from one subscription at a time at most: a busy topic cannot starve others
)


class DrainedGroup(CallbackGroup):
    """The callback group of a node's drained subscriptions: rclpy's executor never waits on them."""

    def can_execute(self, entity: Any) -> bool:
        return False

    def beginning_execution(self, entity: Any) -> bool:
        return False

    def ending_execution(self, entity: Any) -> None:
        pass


def drained_subscription(
    node: Node, group: DrainedGroup, msg_type: Any, topic: str, qos: QoSProfile, raw: bool
) -> Subscription:
    """A subscription of ``node`` that :func:`spin_draining` waits on (``group``), not the executor. Its QoS
    event handlers stay in the node's default group, so the executor still reports incompatible QoS."""
    subscription = node.create_subscription(msg_type, topic, lambda *_: None, qos, raw=raw)
    group.add_entity(subscription)
    subscription.callback_group = group  # the callback above is never run: the node's drain takes
    return subscription


def take_waiting(subscription: Any, raw: bool, limit: int = DRAIN_LIMIT) -> list[tuple[Any, Any]]:
    """Take up to ``limit`` messages already waiting on an rclpy subscription, without the executor:
    (message, or its CDR bytes with ``raw``; the MessageInfo dict) each."""
    taken: list[tuple[Any, Any]] = []
    with subscription.handle:
        for _ in range(limit):
            item = subscription.handle.take_message(subscription.msg_type, raw)
            if item is None:
                break
            taken.append(item)
    return taken


def spin_draining(
    node: Node,
    group: DrainedGroup,
    drain: Callable[[], int],
    *,
    batch_wait_s: float,
    gather: int,
    poll_period_s: float = 0.1,
    until: Callable[[], bool] = lambda: False,
    deadline: float | None = None,
) -> None:
    """Spin ``node`` (see the module docstring) until its context is shut down, ``until()`` is true or
    ``time.monotonic()`` reaches ``deadline`` [s].

    ``drain()`` takes every message waiting on the subscriptions of ``group`` and returns how many it took;
    after a wake-up that took fewer than ``gather`` (but some), the loop pauses ``batch_wait_s`` [s]: the
    extra latency of a message is at most that. Exceptions of the node's callbacks propagate.
    """
    context = node.context
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    next_poll = time.monotonic()
    taken = 0
    try:
        while context.ok() and not until():
            if 0 < taken < gather:
                time.sleep(batch_wait_s)
            now = time.monotonic()
            end = math.inf if deadline is None else deadline
            if now >= end:
                return
            drained = [s for s in node.subscriptions if s.callback_group is group]
            _wait(context, drained, min(next_poll, end) - now)
            taken = drain()
            if time.monotonic() >= next_poll:
                _run_ready(executor)
                next_poll = time.monotonic() + poll_period_s
    except (ExternalShutdownException, ShutdownException):
        pass
    except RuntimeError:
        if context.ok():  # else the context was shut down (Ctrl-C) under a wait or a take
            raise
    finally:
        executor.remove_node(node)
        executor.shutdown(timeout_sec=1.0)


def _wait(context: Any, subscriptions: list[Subscription], timeout_s: float) -> None:
    """Block until a message is waiting on one of ``subscriptions`` or ``timeout_s`` [s] has passed."""
    if not subscriptions:  # nothing subscribed yet (rcl refuses an empty wait set)
        time.sleep(max(timeout_s, 0.0))
        return
    with contextlib.ExitStack() as stack:
        handles = [s.handle for s in subscriptions]
        for handle in handles:
            stack.enter_context(handle)
        stack.enter_context(context.handle)
        wait_set = _rclpy.WaitSet(len(handles), 0, 0, 0, 0, 0, context.handle)
        for handle in handles:
            wait_set.add_subscription(handle)
        wait_set.wait(max(round(timeout_s * 1e9), 0))


def _run_ready(executor: SingleThreadedExecutor) -> None:
    """Run every callback the executor has ready now (timers, services, ...), without waiting."""
    while True:
        try:
            handler, _, _ = executor.wait_for_ready_callbacks(timeout_sec=0)
        except TimeoutException:
            return
        handler()
        handler.result()  # raises the callback's exception
