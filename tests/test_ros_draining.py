"""hooksim_ros.draining over real DDS: the drained subscriptions are taken by the node's drain, not by
rclpy's executor, and the executor still runs the node's timers; an empty group only waits."""

from __future__ import annotations

import time

import rclpy
from ros_helpers import ros_node
from std_msgs.msg import String

from hooksim_ros.draining import DrainedGroup, drained_subscription, spin_draining, take_waiting


def test_drain_takes_every_message_and_the_executor_runs_the_timers() -> None:
    with ros_node("draining_publisher") as ros:
        publisher = ros.node.create_publisher(String, "/drained", 100)
        node = rclpy.create_node("draining_node", context=ros.context)
        try:
            group = DrainedGroup()
            subscription = drained_subscription(node, group, String, "/drained", 100, raw=False)
            ticks: list[float] = []
            node.create_timer(0.05, lambda: ticks.append(time.monotonic()))
            assert ros.spin_until(lambda: publisher.get_subscription_count() > 0, 10)
            for i in range(20):
                publisher.publish(String(data=str(i)))
            taken: list[str] = []

            def drain() -> int:
                messages = take_waiting(subscription, raw=False)
                taken.extend(message.data for message, _ in messages)
                return len(messages)

            spin_draining(
                node,
                group,
                drain,
                batch_wait_s=0.005,
                gather=4,
                until=lambda: len(taken) >= 20 and len(ticks) >= 3,
            )
        finally:
            node.destroy_node()
    assert taken == [str(i) for i in range(20)]
    assert len(ticks) >= 3


def test_an_empty_group_waits_until_the_deadline() -> None:
    with ros_node("draining_empty") as ros:
        node = rclpy.create_node("draining_empty_node", context=ros.context)
        try:
            start = time.monotonic()
            spin_draining(node, DrainedGroup(), lambda: 0, batch_wait_s=0.005, gather=1, deadline=start + 0.3)
            elapsed = time.monotonic() - start
        finally:
            node.destroy_node()
    assert 0.3 <= elapsed < 2.0
