"""roslm_node: instruction -> model -> verified program -> vehicle, with a status for every step.

Topics (relative names, so a namespace or remap applies):

* ``roslm/instruction`` (std_msgs/String, in): plain text, or JSON ``{"id": ..., "text": ...}``.
* ``roslm/program`` (std_msgs/String, in): a ready program; same validation and pre-flight.
* ``roslm/abort`` (std_msgs/Empty, in): stop the running program, drop the queued ones.
* ``roslm/code`` (std_msgs/String, out): each program that passed pre-flight and is about to fly.
* ``roslm/status`` (std_msgs/String, out): JSON ``{"id", "source", "state", "detail", "timings", ...}``.
  ``state`` runs received -> [generating] -> executing -> done | failed | aborted, or ends in
  rejected. Every instruction reaches exactly one terminal state.
"""
from __future__ import annotations

import itertools
import json
import queue
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from std_msgs.msg import Empty, String

from . import config
from .mission import MissionRunner, Outcome, Rejected
from .model import CodeModel, LlamaCppModel
from .vehicles import Vehicle

TERMINAL_STATES = ("rejected", "done", "failed", "aborted")
MAX_INSTRUCTION_CHARS = 2000
BUILT_IN_PARAMETERS = {"use_sim_time", "start_type_description_service"}


@dataclass
class Job:
    id: str
    source: str  # "instruction" or "program"
    text: str
    received_at: float = field(default_factory=time.monotonic)
    cancelled: threading.Event = field(default_factory=threading.Event)
    timings: dict[str, float] = field(default_factory=dict)
    record: dict[str, Any] = field(default_factory=dict)


class AuditLog:
    def __init__(self, path: str):
        self._path = Path(path).expanduser() if path else None
        self._lock = threading.Lock()
        if self._path is not None:
            self._path.parent.mkdir(parents=True, exist_ok=True)

    def write(self, entry: dict[str, Any]) -> None:
        if self._path is None:
            return
        with self._lock, self._path.open("a") as log:
            log.write(json.dumps(entry) + "\n")


class RoslmNode(Node):
    """Thin ROS adapter over ``MissionRunner`` and a ``CodeModel``.

    ``model`` and ``vehicle`` may be injected (for composition); otherwise they are built from
    the parameters.
    """

    def __init__(self, model: CodeModel | None = None, vehicle: Vehicle | None = None, **kwargs):
        super().__init__("roslm_node", **kwargs)
        self.params = self._declare_parameters()
        self._model = model
        self._model_error: str | None = None
        self._vehicle = vehicle or self._make_vehicle()
        self._runner = MissionRunner(self._vehicle, config.safety_limits(self.params),
                                     config.execution_limits(self.params),
                                     config.deviation_tolerance(self.params), self.params["safety.on_abort"])
        self._audit = AuditLog(self.params["audit_log"])
        self._ids = itertools.count(1)
        self._jobs: queue.Queue[Job | None] = queue.Queue(maxsize=int(self.params["queue_size"]))
        self._current: Job | None = None
        self._code_pub = self.create_publisher(String, "roslm/code", 10)
        self._status_pub = self.create_publisher(String, "roslm/status", 50)
        self.create_subscription(String, "roslm/instruction", self._on_instruction, 10)
        self.create_subscription(String, "roslm/program", self._on_program, 10)
        self.create_subscription(Empty, "roslm/abort", self._on_abort, 10)
        self._worker = threading.Thread(target=self._work, name="roslm_worker", daemon=True)
        self._worker.start()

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

    def _make_vehicle(self) -> Vehicle:
        tolerance = config.vehicle_tolerance(self.params)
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

    def _load_model(self) -> None:
        if self._model is not None:
            return
        try:
            model = LlamaCppModel.from_params(self.params)
            self.get_logger().info(f"loaded {model.model_path.name}"
                                   + (f" with adapter {model.lora_path.name}" if model.lora_path else ""))
            self._model = model
        except Exception as err:  # any load failure must leave programs working
            self._model_error = f"model unavailable: {err}"
            self.get_logger().error(self._model_error)

    # callbacks (spinning thread)
    def _on_instruction(self, msg: String) -> None:
        job_id, text = self._split_id(msg.data)
        self._submit(Job(job_id, "instruction", text))

    def _on_program(self, msg: String) -> None:
        self._submit(Job(f"p{next(self._ids)}", "program", msg.data))

    def _split_id(self, data: str) -> tuple[str, str]:
        try:
            document = json.loads(data)
        except ValueError:
            document = None
        if isinstance(document, dict) and isinstance(document.get("text"), str):
            return str(document.get("id") or f"i{next(self._ids)}"), document["text"]
        return f"i{next(self._ids)}", data

    def _submit(self, job: Job) -> None:
        self._status(job, "received", f"{len(job.text)} characters")
        problem = None
        if not job.text.strip():
            problem = f"empty {job.source}"
        elif job.source == "instruction" and len(job.text) > MAX_INSTRUCTION_CHARS:
            problem = f"instruction longer than {MAX_INSTRUCTION_CHARS} characters"
        if problem is None:
            try:
                self._jobs.put_nowait(job)
                return
            except queue.Full:
                problem = f"queue full ({self._jobs.maxsize} waiting); try again later"
        self._finish(job, "rejected", problem)

    def _on_abort(self, msg: Empty) -> None:
        self.get_logger().warning("abort requested")
        self._abort_all()

    def _abort_all(self) -> None:
        current = self._current
        if current is not None:
            current.cancelled.set()
            self._runner.abort()
        while True:
            try:
                job = self._jobs.get_nowait()
            except queue.Empty:
                break
            if job is not None:
                self._finish(job, "aborted", "aborted before it started")

    # worker thread
    def _work(self) -> None:
        self._load_model()
        while True:
            job = self._jobs.get()
            if job is None:
                return
            self._current = job
            try:
                self._run(job)
            except Exception as err:  # a bug must cost one job, never the worker
                self.get_logger().error(f"job {job.id} crashed: {err!r}")
                self._finish(job, "failed", f"internal error: {err!r}")
            finally:
                self._current = None

    def _run(self, job: Job) -> None:
        self._vehicle.cancel.clear()
        code = job.text
        if job.source == "instruction":
            code = self._generate(job)
            if code is None:
                return
        job.record["code"] = code
        started = time.monotonic()
        try:
            plan = self._runner.preflight(code)
        except Rejected as err:
            plan, rejection = None, err
        job.timings["preflight_s"] = round(time.monotonic() - started, 3)
        if plan is None:
            self._finish(job, "rejected", f"pre-flight: {rejection}")
            return
        job.record["plan"] = plan.to_dict()
        if job.cancelled.is_set():
            self._finish(job, "aborted", "aborted before execution")
            return
        self._code_pub.publish(String(data=plan.code))
        self._status(job, "executing", f"{len(plan.actions)} planned actions", plan=plan.to_dict())
        outcome: Outcome = self._runner.execute(plan)
        job.timings["execution_s"] = round(outcome.duration_s, 3)
        self._finish(job, outcome.state, outcome.detail, actions=outcome.actions)

    def _generate(self, job: Job) -> str | None:
        if self._model is None:
            self._finish(job, "failed", self._model_error or "no model")
            return None
        self._status(job, "generating", "")
        try:
            generation = self._model.generate(job.text)
        except Exception as err:  # the model library may raise anything
            self._finish(job, "failed", f"generation failed: {err}")
            return None
        job.timings.update(generation.timings())
        job.record["raw_output"] = generation.text
        if job.cancelled.is_set():
            self._finish(job, "aborted", "aborted during generation")
            return None
        return generation.code

    # status
    def _status(self, job: Job, state: str, detail: str, **extra: Any) -> None:
        timings = dict(job.timings, total_s=round(time.monotonic() - job.received_at, 3))
        document = {"id": job.id, "source": job.source, "state": state, "detail": detail,
                    "timings": timings, **extra}
        self._status_pub.publish(String(data=json.dumps(document)))
        # rclpy ties a severity to each logging call site, hence two calls.
        if state in ("rejected", "failed", "aborted"):
            self.get_logger().warning(f"[{job.id}] {state}: {detail}")
        else:
            self.get_logger().info(f"[{job.id}] {state}: {detail}")

    def _finish(self, job: Job, state: str, detail: str, **extra: Any) -> None:
        if state == "rejected" and "code" in job.record:
            extra["code"] = job.record["code"]
        self._audit.write({"time": time.time(), "id": job.id, "source": job.source, "text": job.text,
                           "verdict": state, "detail": detail, "timings": job.timings,
                           "executed_actions": extra.get("actions", []), **job.record})
        self._status(job, state, detail, **extra)

    def destroy_node(self) -> None:
        self._abort_all()
        self._jobs.put(None, timeout=1.0)
        self._worker.join(timeout=5.0)
        self._vehicle.close()
        super().destroy_node()


def main(args=None) -> None:
    rclpy.init(args=args)
    node = RoslmNode()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
