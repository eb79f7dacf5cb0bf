"""roslm_sim_rover: a holonomic rover that integrates ``cmd_vel`` and publishes ``odom``.

* ``cmd_vel`` (geometry_msgs/Twist, subscribed): body-frame velocities (linear x forward, linear y
  left, angular z counter-clockwise). The rover reaches them at the rover contract's accelerations
  and, like a real base driver, stops when no command came for ``cmd_timeout_s``.
* ``odom`` (nav_msgs/Odometry, published at ``rate_hz``): the pose in ``odom`` (ENU) and the twist
  in ``base_link``.

Parameters: ``initial_pose`` [x, y, yaw_deg], ``rate_hz`` (at least 20), ``cmd_timeout_s``.
"""
from __future__ import annotations

import math
import threading
import time

from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node

from . import rover_contract
from .vehicles import VehicleState

ODOM_FRAME = "odom"
BODY_FRAME = "base_link"


def _approach(value: float, target: float, step: float) -> float:
    return target if abs(target - value) <= step else value + math.copysign(step, target - value)


class SimRoverNode(Node):
    def __init__(self, **kwargs):
        super().__init__("roslm_sim_rover", **kwargs)
        start = self.declare_parameter(
            "initial_pose", [0.0, 0.0, 0.0],
            ParameterDescriptor(description="[x, y, yaw_deg] at start, odom ENU, yaw counter-clockwise from +x",
                                read_only=True)).value
        rate_hz = self.declare_parameter(
            "rate_hz", 50.0,
            ParameterDescriptor(description="simulation step and odometry publish rate", read_only=True)).value
        self._cmd_timeout_s = self.declare_parameter(
            "cmd_timeout_s", 0.5,
            ParameterDescriptor(description="stop when no cmd_vel arrived for this long", read_only=True)).value
        if len(start) != 3 or rate_hz < 20.0:
            raise ValueError("initial_pose needs [x, y, yaw_deg] and rate_hz must be at least 20")
        self._x, self._y, self._yaw_rad = float(start[0]), float(start[1]), math.radians(start[2])
        self._velocity = [0.0, 0.0, 0.0]  # forward m/s, left m/s, counter-clockwise rad/s
        self._command = [0.0, 0.0, 0.0]
        self._commanded_at = 0.0
        self._lock = threading.Lock()
        self._odom_pub = self.create_publisher(Odometry, "odom", 10)
        self.create_subscription(Twist, "cmd_vel", self._on_cmd_vel, 10)
        self._last_step = time.monotonic()
        self.create_timer(1.0 / rate_hz, self._step)

    def state(self) -> VehicleState:
        with self._lock:
            return VehicleState.from_pose(self._x, self._y, 0.0, math.degrees(self._yaw_rad))

    def _on_cmd_vel(self, msg: Twist) -> None:
        with self._lock:
            self._command = [msg.linear.x, msg.linear.y, msg.angular.z]
            self._commanded_at = time.monotonic()

    def _step(self) -> None:
        now = time.monotonic()
        dt, self._last_step = now - self._last_step, now
        with self._lock:
            command = self._command if now - self._commanded_at <= self._cmd_timeout_s else [0.0, 0.0, 0.0]
            linear_step = rover_contract.ACCELERATION_M_S2 * dt
            angular_step = math.radians(rover_contract.YAW_ACCELERATION_DEG_S2) * dt
            self._velocity = [_approach(self._velocity[0], command[0], linear_step),
                              _approach(self._velocity[1], command[1], linear_step),
                              _approach(self._velocity[2], command[2], angular_step)]
            forward, left, yaw_rate = self._velocity
            c, s = math.cos(self._yaw_rad), math.sin(self._yaw_rad)
            self._x += (forward * c - left * s) * dt
            self._y += (forward * s + left * c) * dt
            self._yaw_rad = math.remainder(self._yaw_rad + yaw_rate * dt, math.tau)
            msg = self._odometry(forward, left, yaw_rate)
        self._odom_pub.publish(msg)

    def _odometry(self, forward: float, left: float, yaw_rate: float) -> Odometry:
        msg = Odometry()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = ODOM_FRAME
        msg.child_frame_id = BODY_FRAME
        msg.pose.pose.position.x, msg.pose.pose.position.y = self._x, self._y
        msg.pose.pose.orientation.w = math.cos(self._yaw_rad / 2.0)
        msg.pose.pose.orientation.z = math.sin(self._yaw_rad / 2.0)
        msg.twist.twist.linear.x, msg.twist.twist.linear.y = forward, left
        msg.twist.twist.angular.z = yaw_rate
        return msg


def main(args=None) -> None:
    from .node import spin  # here, so that the simulator alone does not load roslm_node's modules
    spin(SimRoverNode, args)
