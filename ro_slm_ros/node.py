"""roslm_node: instruction -> model -> verified program -> vehicle, with a status for every step.

``robot.profile`` chooses the robot (``profiles.py``): the drone (``aw``) or the rover (``gv``, on
``cmd_vel``/``odom``).

Topics (relative names, so a namespace or remap applies):

* ``roslm/instruction`` (std_msgs/String, in): plain text, or JSON ``{"id": ..., "text": ...}``.
* ``roslm/program`` (std_msgs/String, in): a ready program; same validation and pre-flight.
* ``roslm/abort`` (std_msgs/Empty, in): stop the running program, drop the queued ones.
* ``roslm/confirm`` (std_msgs/String, in): the id of a job in ``awaiting_confirmation`` lets it fly
  (``safety.confirm_on_doubt``).
* ``roslm/code`` (std_msgs/String, out): each program that passed pre-flight and is about to fly.
* ``roslm/status`` (std_msgs/String, out): JSON ``{"id", "source", "state", "detail", "timings", ...}``.
  ``state`` runs received -> [generating] -> executing -> done | failed | aborted, or ends in
  rejected. Every message reaches exactly one terminal state (``jobs.JobQueue``). The vehicle's
  readiness is published as ``{"id": null, "source": "vehicle", "state": "waiting_for_vehicle" |
  "ready", "detail": ...}`` whenever it changes, and every ``READINESS_REPEAT_S``.

Inputs are reliable with a history of ``INPUT_DEPTH`` messages: a burst of up to that many messages
on one topic is received whole, and each gets its terminal status (``rejected: queue full`` beyond
``queue_size``). The status topic keeps ``STATUS_DEPTH`` messages for a reliable subscriber.
"""
from __future__ import annotations

import json
import time
from typing import Any, Callable

import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Empty, String

from . import config
from .jobs import JobQueue, printable
from .mission import MissionRunner
from .model import CodeModel, LlamaCppModel
from .profiles import PROFILES
from .vehicles import Robot

BUILT_IN_PARAMETERS = {"use_sim_time", "start_type_description_service"}
INPUT_DEPTH = 1000
STATUS_DEPTH = 5000
READINESS_PERIOD_S = 0.5
# The vehicle's state is republished this often even when unchanged, for subscribers that join late.
READINESS_REPEAT_S = 5.0


def reliable(depth: int) -> QoSProfile:
    return QoSProfile(depth=depth, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.RELIABLE)


class RoslmNode(Node):
    """Thin ROS adapter over ``JobQueue`` (which drives ``MissionRunner`` and a ``CodeModel``).

    ``model`` and ``vehicle`` may be injected (for composition); otherwise they are built from
    the parameters.
    """

    def __init__(self, model: CodeModel | None = None, vehicle: Robot | None = None, **kwargs):
        super().__init__("roslm_node", **kwargs)
        self.params = self._declare_parameters()
        self.profile = PROFILES[self.params["robot.profile"]]
        self._vehicle = vehicle or self._make_vehicle()
        runner = MissionRunner(self._vehicle, config.safety_limits(self.params),
                               config.execution_limits(self.params),
                               config.deviation_tolerance(self.params), self.params["safety.on_abort"],
                               self.profile)
        self._code_pub = self.create_publisher(String, "roslm/code", reliable(10))
        self._status_pub = self.create_publisher(String, "roslm/status", reliable(STATUS_DEPTH))
        self._ready: str | None | bool = False  # False: not yet published
        self._ready_published_at = 0.0
        self._jobs = JobQueue(runner, lambda: model if model is not None else self._load_model(),
                              publish_status=self._publish_status,
                              publish_code=lambda code: self._code_pub.publish(String(data=printable(code))),
                              log=self._log, queue_size=int(self.params["queue_size"]),
                              audit_path=self.params["audit_log"], readiness=self._vehicle.readiness,
                              correction=config.correction_settings(self.params),
                              confirm_on_doubt=self.params["safety.confirm_on_doubt"],
                              min_agreement=float(self.params["model.min_agreement"]),
                              confirm_timeout_s=float(self.params["safety.confirm_timeout_s"]))
        self.create_subscription(String, "roslm/instruction", lambda m: self._jobs.submit_instruction(m.data),
                                 reliable(INPUT_DEPTH))
        self.create_subscription(String, "roslm/program", lambda m: self._jobs.submit_program(m.data),
                                 reliable(INPUT_DEPTH))
        self.create_subscription(Empty, "roslm/abort", self._on_abort, reliable(INPUT_DEPTH))
        self.create_subscription(String, "roslm/confirm", lambda m: self._jobs.confirm(m.data.strip()),
                                 reliable(INPUT_DEPTH))
        self.create_timer(READINESS_PERIOD_S, self._publish_readiness)
        self._publish_readiness()

    # set-up
    def _declare_parameters(self) -> dict[str, Any]:
        for spec in config.PARAMETERS:
            self.declare_parameter(spec.name, spec.default,
                                   ParameterDescriptor(description=spec.description, read_only=True))
        unknown = set(self._parameter_overrides) - set(config.DEFAULTS) - BUILT_IN_PARAMETERS
        if unknown:
            raise ValueError(f"unknown parameters: {', '.join(sorted(unknown))}")
        params = {spec.name: self.get_parameter(spec.name).value for spec in config.PARAMETERS}
        config.validate(params)
        return params

    def _make_vehicle(self) -> Robot:
        tolerance = config.vehicle_tolerance(self.params)
        if self.params["vehicle.backend"] == "cmd_vel":
            from .vehicles.ros_rover import RosRover
            self.get_logger().info(f"driving a rover on {self.params['vehicle.cmd_vel_topic']} "
                                   f"and {self.params['vehicle.odom_topic']}")
            return RosRover(self, self.params["vehicle.cmd_vel_topic"], self.params["vehicle.odom_topic"],
                            tolerance, self.params["vehicle.connect_timeout_s"],
                            self.params["vehicle.skill_timeout_margin_s"],
                            self.params["safety.rover_max_speed_m_s"], self.params["safety.rover_max_yaw_rate_deg_s"])
        if self.params["vehicle.backend"] == "mavlink":
            from .vehicles.mavlink import MavlinkVehicle
            self.get_logger().warning(f"flying a MAVLink vehicle at {self.params['vehicle.mavlink_url']}")
            return MavlinkVehicle(self.params["vehicle.mavlink_url"], tolerance,
                                  self.params["vehicle.connect_timeout_s"],
                                  self.params["vehicle.skill_timeout_margin_s"])
        from .vehicles.ros_sim import RosSimVehicle
        return RosSimVehicle(self, self.params["vehicle.sim_prefix"], tolerance,
                             self.params["vehicle.connect_timeout_s"],
                             self.params["vehicle.skill_timeout_margin_s"])

    def _load_model(self) -> CodeModel:
        model = LlamaCppModel.from_params(self.params)
        self.get_logger().info(f"loaded {model.model_path.name}"
                               + (f" with adapter {model.lora_path.name}" if model.lora_path else ""))
        return model

    @property
    def vehicle(self) -> Robot:
        return self._vehicle

    # adapters
    def _on_abort(self, msg: Empty) -> None:
        self.get_logger().warning("abort requested")
        self._jobs.abort()

    def _publish_status(self, document: dict[str, Any]) -> None:
        self._status_pub.publish(String(data=json.dumps(document)))

    def _publish_readiness(self) -> None:
        try:
            reason = self._vehicle.readiness()
        except Exception as err:  # a backend fault is a reason not to fly, not a crash of the timer
            reason = f"readiness check failed: {err!r}"
        now = time.monotonic()
        changed = reason != self._ready
        if not changed and now - self._ready_published_at < READINESS_REPEAT_S:
            return
        self._ready, self._ready_published_at = reason, now
        state = "ready" if reason is None else "waiting_for_vehicle"
        self._publish_status({"id": None, "source": "vehicle", "state": state, "detail": reason or ""})
        if changed:
            self._log("info" if reason is None else "warning", f"vehicle {state}" + (f": {reason}" if reason else ""))

    def _log(self, level: str, message: str) -> None:
        # rclpy ties a severity to each logging call site, hence one call per level.
        logger = self.get_logger()
        if level == "error":
            logger.error(message)
        elif level == "warning":
            logger.warning(message)
        else:
            logger.info(message)

    def destroy_node(self) -> None:
        self._jobs.close()
        self._vehicle.close()
        super().destroy_node()


def spin(make_node: Callable[[], Node], args=None) -> None:
    """A console script's ``main``: spin ``make_node()`` until Ctrl-C or an external shutdown."""
    rclpy.init(args=args)
    node = make_node()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def main(args=None) -> None:
    spin(RoslmNode, args)
