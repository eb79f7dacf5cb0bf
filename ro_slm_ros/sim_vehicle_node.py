"""roslm_sim_vehicle: the kinematic model as a ROS node (interface in ``vehicles/ros_sim.py``)."""
from __future__ import annotations

import threading
import time

from geometry_msgs.msg import PoseStamped
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from std_srvs.srv import Trigger

from .vehicles import VehicleState
from .vehicles.kinematic import BENCHMARK_START, KinematicModel
from .vehicles.ros_sim import pose_message, pose_of


class SimVehicleNode(Node):
    def __init__(self, **kwargs):
        super().__init__("roslm_sim_vehicle", **kwargs)
        start = self.declare_parameter(
            "initial_pose", list(BENCHMARK_START.pose),
            ParameterDescriptor(description="[x, y, z, yaw_deg] at start, world NED; z < 0 is airborne",
                                read_only=True)).value
        rate_hz = self.declare_parameter(
            "rate_hz", 50.0,
            ParameterDescriptor(description="simulation step and pose publish rate", read_only=True)).value
        if len(start) != 4 or rate_hz < 20.0:
            raise ValueError("initial_pose needs [x, y, z, yaw_deg] and rate_hz must be at least 20")
        self._model = KinematicModel(VehicleState.from_pose(*start))
        self._lock = threading.Lock()
        self._pose_pub = self.create_publisher(PoseStamped, "roslm_sim/pose", 10)
        self.create_subscription(PoseStamped, "roslm_sim/setpoint", self._on_setpoint, 10)
        self.create_service(Trigger, "roslm_sim/takeoff", self._on_takeoff)
        self.create_service(Trigger, "roslm_sim/land", self._on_land)
        self._last_step = time.monotonic()
        self.create_timer(1.0 / rate_hz, self._step)

    def state(self) -> VehicleState:
        with self._lock:
            return self._model.state()

    def _step(self) -> None:
        now = time.monotonic()
        with self._lock:
            self._model.step(now - self._last_step)
            pose = (*self._model.position, self._model.yaw_deg)
        self._last_step = now
        self._pose_pub.publish(pose_message(*pose, self.get_clock().now().to_msg()))

    def _on_setpoint(self, msg: PoseStamped) -> None:
        x, y, z, yaw = pose_of(msg)
        with self._lock:
            if not self._model.state().airborne:
                self.get_logger().warning("setpoint ignored: the vehicle is on the ground")
                return
            self._model.command([x, y, z], yaw)

    def _on_takeoff(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        with self._lock:
            started = self._model.command_takeoff()
        response.success = True
        response.message = "taking off" if started else "already airborne"
        return response

    def _on_land(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        with self._lock:
            airborne = self._model.state().airborne
            if airborne:
                self._model.command_land()
        response.success = airborne
        response.message = "landing" if airborne else "already on the ground"
        return response


def main(args=None) -> None:
    from .node import spin  # here, so that the simulator alone does not load roslm_node's modules
    spin(SimVehicleNode, args)
