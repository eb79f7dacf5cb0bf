"""The profile's simulator (roslm_sim_vehicle or roslm_sim_rover), roslm_node and a client on one
private rclpy context, in one process.

Used by ``roslm demo``, the tests and the benchmark scripts: the composition that a launch file
would make, without launch.
"""
from __future__ import annotations

import json
import time
from typing import Any, Callable

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from std_msgs.msg import Empty, String

from .jobs import TERMINAL_STATES
from .model import CodeModel
from .node import INPUT_DEPTH, STATUS_DEPTH, RoslmNode, reliable
from .profiles import DRONE, PROFILES


class LocalGraph:
    def __init__(self, overrides: dict[str, Any] | None = None, on_status: Callable[[dict], None] | None = None,
                 ready_timeout_s: float = 10.0, model: CodeModel | None = None):
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        profile = PROFILES[(overrides or {}).get("robot.profile", DRONE.name)]
        self.sim = profile.simulator(context=self.context)
        self.node = RoslmNode(model, context=self.context, parameter_overrides=[
            Parameter(name, value=value) for name, value in (overrides or {}).items()])
        self.client = rclpy.create_node("roslm_local_client", context=self.context)
        self.statuses: list[dict] = []
        self.code: list[str] = []
        self._on_status = on_status
        self.client.create_subscription(String, "roslm/status", self._status, reliable(STATUS_DEPTH))
        self.client.create_subscription(String, "roslm/code", lambda m: self.code.append(m.data), reliable(10))
        self.instructions = self.client.create_publisher(String, "roslm/instruction", reliable(INPUT_DEPTH))
        self.programs = self.client.create_publisher(String, "roslm/program", reliable(INPUT_DEPTH))
        self.aborts = self.client.create_publisher(Empty, "roslm/abort", reliable(INPUT_DEPTH))
        for node in (self.sim, self.node, self.client):
            self.executor.add_node(node)
        self.spin_until(lambda: self.programs.get_subscription_count() and self.instructions.get_subscription_count()
                        and self.aborts.get_subscription_count() and self.node.vehicle.readiness() is None,
                        ready_timeout_s)

    def _status(self, message: String) -> None:
        document = json.loads(message.data)
        self.statuses.append(document)
        if self._on_status is not None:
            self._on_status(document)

    def spin_until(self, condition: Callable[[], Any], timeout_s: float, period_s: float = 0.02) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if condition():
                return True
            self.executor.spin_once(timeout_sec=period_s)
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
