"""Flies the ``roslm_sim_vehicle`` node over ROS, the way a real vehicle would be flown.

ROS interface of the simulated vehicle (under the prefix, default ``/roslm_sim``):

* ``pose`` (geometry_msgs/PoseStamped, published): position in world NED metres, frame_id
  ``local_ned``; orientation is the heading as a rotation about the down axis.
* ``setpoint`` (geometry_msgs/PoseStamped, subscribed): position + heading target, flown in a
  straight line at the contract speed.
* ``takeoff`` and ``land`` (std_srvs/Trigger services).

The pose carries no velocity, so the velocity and yaw rate are differenced between consecutive
pose messages (by their header stamps), never between polls.
"""
from __future__ import annotations

import math
import threading
import time
from dataclasses import replace

from geometry_msgs.msg import PoseStamped
from rclpy.node import Node
from std_srvs.srv import Trigger

from ..contract import FLY_SPEED_M_S, TAKEOFF_ALTITUDE_M, VERTICAL_SPEED_M_S, YAW_RATE_DEG_S, wrap_delta
from ..errors import SkillError
from . import POLL_PERIOD_S, Tolerance, Vehicle, VehicleState

FRAME_ID = "local_ned"
POSE_STALE_S = 1.0
SETPOINT_REPEAT_S = 0.5


def pose_message(x: float, y: float, z: float, yaw_deg: float, stamp=None) -> PoseStamped:
    msg = PoseStamped()
    msg.header.frame_id = FRAME_ID
    if stamp is not None:
        msg.header.stamp = stamp
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = float(x), float(y), float(z)
    half = math.radians(yaw_deg) / 2.0
    msg.pose.orientation.w = math.cos(half)
    msg.pose.orientation.z = math.sin(half)
    return msg


def pose_of(msg: PoseStamped) -> tuple[float, float, float, float]:
    q = msg.pose.orientation
    yaw = math.degrees(math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z)))
    p = msg.pose.position
    return p.x, p.y, p.z, yaw


class RosSimVehicle(Vehicle):
    """Vehicle backend over the sim node's topics and services. ``node`` must be spun elsewhere."""

    def __init__(self, node: Node, prefix: str = "/roslm_sim", tolerance: Tolerance = Tolerance(),
                 connect_timeout_s: float = 10.0, timeout_margin_s: float = 10.0):
        super().__init__()
        self._node = node
        self._tolerance = tolerance
        self._connect_timeout_s = connect_timeout_s
        self._margin_s = timeout_margin_s
        self._lock = threading.Lock()
        self._latest: VehicleState | None = None
        self._latest_stamp = 0.0
        self._latest_at = 0.0
        prefix = prefix.rstrip("/")
        self._setpoints = node.create_publisher(PoseStamped, f"{prefix}/setpoint", 10)
        self._pose_sub = node.create_subscription(PoseStamped, f"{prefix}/pose", self._on_pose, 10)
        self._takeoff = node.create_client(Trigger, f"{prefix}/takeoff")
        self._land = node.create_client(Trigger, f"{prefix}/land")

    def _on_pose(self, msg: PoseStamped) -> None:
        pose = VehicleState.from_pose(*pose_of(msg))
        stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        with self._lock:
            previous, previous_stamp = self._latest, self._latest_stamp
            dt = stamp - previous_stamp
            if previous is not None and dt > 0:
                velocity = tuple((a - b) / dt for a, b in zip(pose.position, previous.position))
                yaw_rate = wrap_delta(pose.yaw_deg - previous.yaw_deg) / dt
                pose = replace(pose, velocity=velocity, yaw_rate_deg_s=yaw_rate)
            self._latest, self._latest_stamp = pose, stamp
            self._latest_at = time.monotonic()

    def readiness(self) -> str | None:
        with self._lock:
            latest, age = self._latest, time.monotonic() - self._latest_at
        if latest is None:
            return "no pose from the simulated vehicle yet"
        return f"pose is {age:.1f} s old" if age >= POSE_STALE_S else None

    def state(self) -> VehicleState:
        deadline = time.monotonic() + self._connect_timeout_s
        while True:
            with self._lock:
                latest, age = self._latest, time.monotonic() - self._latest_at
            if latest is not None and age < POSE_STALE_S:
                return latest
            if time.monotonic() > deadline:
                problem = "no pose received" if latest is None else f"pose is {age:.1f} s old"
                raise SkillError(f"simulated vehicle unreachable: {problem}")
            time.sleep(POLL_PERIOD_S)

    def takeoff(self) -> None:
        if self.state().airborne:
            return
        self._trigger(self._takeoff, "take-off")
        self._wait_until(lambda: self.state().position[2] <= -TAKEOFF_ALTITUDE_M + self._tolerance.position_m,
                         TAKEOFF_ALTITUDE_M / VERTICAL_SPEED_M_S + self._margin_s, "take-off")

    def land(self) -> None:
        self._require_airborne("aw.land()")
        altitude = -self.state().position[2]
        self._trigger(self._land, "landing")
        self._wait_until(lambda: not self.state().airborne, altitude / VERTICAL_SPEED_M_S + self._margin_s,
                         "landing")

    def fly_to(self, point: list[float]) -> None:
        self._require_airborne("aw.fly_to()")
        now = self.state()
        self._go(tuple(point), now.yaw_deg, math.dist(now.position, point) / FLY_SPEED_M_S, "fly_to")

    def set_yaw(self, deg: float) -> None:
        self._require_airborne("aw.set_yaw()")
        now = self.state()
        self._go(now.position, deg, abs(wrap_delta(deg - now.yaw_deg)) / YAW_RATE_DEG_S, "set_yaw")

    def hold(self) -> None:
        if (reason := self.readiness()) is not None:
            raise SkillError(reason)
        with self._lock:
            latest = self._latest
        if not latest.airborne:
            raise SkillError("the vehicle is on the ground: nothing to hold")
        self._setpoints.publish(pose_message(*latest.pose))

    def _go(self, position: tuple[float, float, float], yaw_deg: float, expected_s: float, what: str) -> None:
        setpoint = pose_message(*position, yaw_deg)
        self._setpoints.publish(setpoint)
        last_sent = [time.monotonic()]

        def repeat_setpoint() -> None:
            if time.monotonic() - last_sent[0] > SETPOINT_REPEAT_S:
                self._setpoints.publish(setpoint)
                last_sent[0] = time.monotonic()

        self._wait_for_pose(self._tolerance, position, yaw_deg, expected_s + self._margin_s, what,
                            repeat_setpoint)

    def _trigger(self, client, what: str) -> None:
        deadline = time.monotonic() + self._connect_timeout_s
        while not client.service_is_ready():
            if time.monotonic() > deadline:
                raise SkillError(f"{what} service {client.srv_name} is not available")
            time.sleep(POLL_PERIOD_S)
        future = client.call_async(Trigger.Request())
        while not future.done():
            if time.monotonic() > deadline:
                raise SkillError(f"{what} service {client.srv_name} did not answer")
            time.sleep(POLL_PERIOD_S)
        response = future.result()
        if not response.success:
            raise SkillError(f"{what} refused: {response.message}")

    def close(self) -> None:
        self._node.destroy_publisher(self._setpoints)
        self._node.destroy_subscription(self._pose_sub)
        self._node.destroy_client(self._takeoff)
        self._node.destroy_client(self._land)
