"""Drives any ROS rover that speaks ``cmd_vel`` and ``odom``: ``roslm_sim_rover`` or a real base.

* ``odom`` (nav_msgs/Odometry, subscribed, best effort so that any publisher matches): the pose in
  the odom frame (ENU) and the twist in the body frame (REP-105).
* ``cmd_vel`` (geometry_msgs/Twist, published): body-frame velocities, holonomic (linear x and y,
  angular z).

Each skill is a closed loop at ``POLL_PERIOD_S``: the pose error, turned into the body frame,
times a gain, capped at the contract's speeds and the safety caps. It ends when the rover has
settled within the tolerance of the target and the command has shrunk below the settled speeds (so
that a move shorter than the tolerance is still driven), or when the deadline (the contract
duration plus the margin) passes. Whatever
ends the loop (arrival, abort, a failure, odometry older than ``ODOM_TIMEOUT_S``), a zero Twist is
published.
"""
from __future__ import annotations

import math
import threading
import time

from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data

from .. import rover_contract
from ..contract import wrap_delta, wrap_heading
from ..errors import SkillError
from . import POLL_PERIOD_S, SETTLED_SPEED_M_S, SETTLED_YAW_RATE_DEG_S, Rover, Tolerance, VehicleState

ODOM_TIMEOUT_S = 0.5
# Proportional gains (per second): the commanded speed is the error times the gain, until capped.
POSITION_GAIN_PER_S = 2.0
YAW_GAIN_PER_S = 2.0
# How long hold() waits for the odometry to show the rover standing still.
STOP_TIMEOUT_S = 3.0


def odometry_pose(msg: Odometry) -> tuple[float, float, float, float]:
    """(x, y, z, yaw_deg) of an Odometry message, yaw counter-clockwise from +x."""
    q = msg.pose.pose.orientation
    yaw = math.degrees(math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z)))
    p = msg.pose.pose.position
    return p.x, p.y, p.z, yaw


def twist(forward_m_s: float = 0.0, left_m_s: float = 0.0, yaw_rate_deg_s: float = 0.0) -> Twist:
    msg = Twist()
    msg.linear.x, msg.linear.y = float(forward_m_s), float(left_m_s)
    msg.angular.z = math.radians(yaw_rate_deg_s)
    return msg


class RosRover(Rover):
    """Rover backend over ``cmd_vel`` and ``odom``. ``node`` must be spun elsewhere."""

    def __init__(self, node: Node, cmd_vel_topic: str = "/cmd_vel", odom_topic: str = "/odom",
                 tolerance: Tolerance = Tolerance(), connect_timeout_s: float = 10.0,
                 timeout_margin_s: float = 10.0, max_speed_m_s: float = rover_contract.SPEED_M_S,
                 max_yaw_rate_deg_s: float = rover_contract.YAW_RATE_DEG_S):
        super().__init__()
        self._node = node
        self._tolerance = tolerance
        self._connect_timeout_s = connect_timeout_s
        self._margin_s = timeout_margin_s
        self._max_speed = min(rover_contract.SPEED_M_S, max_speed_m_s)
        self._max_yaw_rate = min(rover_contract.YAW_RATE_DEG_S, max_yaw_rate_deg_s)
        self._lock = threading.Lock()
        self._latest: VehicleState | None = None
        self._latest_at = 0.0
        self._cmd_vel = node.create_publisher(Twist, cmd_vel_topic, 10)
        self._odom_sub = node.create_subscription(Odometry, odom_topic, self._on_odom, qos_profile_sensor_data)

    def _on_odom(self, msg: Odometry) -> None:
        x, y, z, yaw = odometry_pose(msg)
        forward, left = msg.twist.twist.linear.x, msg.twist.twist.linear.y
        c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
        state = VehicleState((x, y, z), wrap_heading(yaw), False,
                             (forward * c - left * s, forward * s + left * c, msg.twist.twist.linear.z),
                             math.degrees(msg.twist.twist.angular.z))
        with self._lock:
            self._latest, self._latest_at = state, time.monotonic()

    def _odometry(self) -> tuple[VehicleState | None, float]:
        with self._lock:
            return self._latest, time.monotonic() - self._latest_at

    def readiness(self) -> str | None:
        latest, age = self._odometry()
        if latest is None:
            return "no odometry from the rover yet"
        return f"odometry is {age:.1f} s old" if age > ODOM_TIMEOUT_S else None

    def state(self) -> VehicleState:
        deadline = time.monotonic() + self._connect_timeout_s
        while True:
            latest, age = self._odometry()
            if latest is not None and age <= ODOM_TIMEOUT_S:
                return latest
            if time.monotonic() > deadline:
                problem = "no odometry received" if latest is None else f"odometry is {age:.1f} s old"
                raise SkillError(f"rover unreachable: {problem}")
            time.sleep(POLL_PERIOD_S)

    def _live_state(self, what: str) -> VehicleState:
        """The latest odometry, or SkillError at once when it is older than ODOM_TIMEOUT_S."""
        latest, age = self._odometry()
        if latest is None or age > ODOM_TIMEOUT_S:
            raise SkillError(f"odometry lost during {what}: none for {age:.1f} s")
        return latest

    def _drive(self, target: tuple[float, float, float, float], expected_s: float, what: str) -> None:
        def arrived() -> bool:
            state = self._live_state(what)
            command = self._toward(state, target)
            if state.settled and self._tolerance.reached(state, target[:3], target[3]) and (
                    math.hypot(command.linear.x, command.linear.y) < SETTLED_SPEED_M_S
                    and abs(math.degrees(command.angular.z)) < SETTLED_YAW_RATE_DEG_S):
                return True
            self._cmd_vel.publish(command)
            return False

        try:
            self._wait_until(arrived, expected_s + self._margin_s, what)
        finally:
            self._cmd_vel.publish(twist())

    def _toward(self, state: VehicleState, target: tuple[float, float, float, float]) -> Twist:
        dx, dy = target[0] - state.position[0], target[1] - state.position[1]
        yaw = math.radians(state.yaw_deg)
        forward = POSITION_GAIN_PER_S * (dx * math.cos(yaw) + dy * math.sin(yaw))
        left = POSITION_GAIN_PER_S * (-dx * math.sin(yaw) + dy * math.cos(yaw))
        speed = math.hypot(forward, left)
        if speed > self._max_speed:
            forward, left = forward * self._max_speed / speed, left * self._max_speed / speed
        yaw_rate = YAW_GAIN_PER_S * wrap_delta(target[3] - state.yaw_deg)
        return twist(forward, left, max(-self._max_yaw_rate, min(self._max_yaw_rate, yaw_rate)))

    def hold(self) -> None:
        """Publish zero velocity until the odometry shows the rover standing still."""
        def stopped() -> bool:
            self._cmd_vel.publish(twist())
            return self._live_state("stop").settled

        try:
            self._wait_until(stopped, STOP_TIMEOUT_S, "stop", abortable=False)
        except SkillError as err:
            raise SkillError(f"zero velocity sent, but the odometry does not show the rover stopped: {err}") from None

    def close(self) -> None:
        self._cmd_vel.publish(twist())
        self._node.destroy_publisher(self._cmd_vel)
        self._node.destroy_subscription(self._odom_sub)
