"""In-process ROS graph for tests: the sim vehicle, roslm_node and a client, on one private context."""
from __future__ import annotations

import json
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from std_msgs.msg import Empty, String

from ro_slm_ros.node import TERMINAL_STATES, RoslmNode
from ro_slm_ros.sim_vehicle_node import SimVehicleNode


class RosGraph:
    def __init__(self, overrides: dict | None = None):
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.sim = SimVehicleNode(context=self.context)
        self.node = RoslmNode(context=self.context, parameter_overrides=[
            Parameter(name, value=value) for name, value in (overrides or {}).items()])
        self.client = rclpy.create_node("roslm_test_client", context=self.context)
        self.statuses: list[dict] = []
        self.code: list[str] = []
        self.client.create_subscription(String, "roslm/status", lambda m: self.statuses.append(json.loads(m.data)), 100)
        self.client.create_subscription(String, "roslm/code", lambda m: self.code.append(m.data), 10)
        self.instructions = self.client.create_publisher(String, "roslm/instruction", 10)
        self.programs = self.client.create_publisher(String, "roslm/program", 10)
        self.aborts = self.client.create_publisher(Empty, "roslm/abort", 10)
        for node in (self.sim, self.node, self.client):
            self.executor.add_node(node)
        self.spin_until(lambda: self.programs.get_subscription_count() and self.instructions.get_subscription_count()
                        and self.node._vehicle._latest is not None, 10.0)

    def spin_until(self, condition, timeout_s: float) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if condition():
                return True
            self.executor.spin_once(timeout_sec=0.02)
        return bool(condition())

    def states_of(self, job_id: str) -> list[str]:
        return [s["state"] for s in self.statuses if s["id"] == job_id]

    def wait_terminal(self, count: int, timeout_s: float) -> list[dict]:
        self.spin_until(lambda: len(self.terminal()) >= count, timeout_s)
        return self.terminal()

    def terminal(self) -> list[dict]:
        return [s for s in self.statuses if s["state"] in TERMINAL_STATES]

    def close(self) -> None:
        for node in (self.client, self.node, self.sim):
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()
        rclpy.shutdown(context=self.context)
