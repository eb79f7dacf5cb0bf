"""From program text to a flown (or refused) mission: pre-flight, then monitored execution."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

from .contract import wrap_delta
from .executor import ExecutionLimits, Interpreter, ProgramAborted, ProgramError, ProgramRejected, SkillError
from .preflight import Plan, PlanRejected, SafetyLimits, SkillCall, SkillRecorder, actions_of, check_plan, dry_run
from .vehicles import Tolerance, Vehicle

ON_ABORT_CHOICES = ("hold", "land")


class Rejected(Exception):
    """Pre-flight refused the program; nothing was sent to the vehicle."""


@dataclass
class Outcome:
    state: str  # done, failed or aborted
    detail: str
    actions: list[list[float]] = field(default_factory=list)
    duration_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"state": self.state, "detail": self.detail, "actions": self.actions,
                "duration_s": round(self.duration_s, 2)}


class DeviationError(ProgramError):
    pass


class MissionRunner:
    """Verifies programs against the vehicle's current state and flies the ones that pass."""

    def __init__(self, vehicle: Vehicle, safety: SafetyLimits = SafetyLimits(),
                 limits: ExecutionLimits = ExecutionLimits(),
                 deviation: Tolerance = Tolerance(position_m=1.0, yaw_deg=10.0),
                 on_abort: str = "hold"):
        if on_abort not in ON_ABORT_CHOICES:
            raise ValueError(f"on_abort must be one of {ON_ABORT_CHOICES}, got {on_abort!r}")
        self.vehicle = vehicle
        self.safety = safety
        self.limits = limits
        self.deviation = deviation
        self.on_abort = on_abort

    def preflight(self, source: str) -> Plan:
        try:
            plan = dry_run(source, self.vehicle.state(), self.limits)
            check_plan(plan, self.safety)
        except (ProgramRejected, ProgramError, PlanRejected) as err:
            raise Rejected(str(err)) from None
        return plan

    def abort(self) -> None:
        self.vehicle.cancel.set()

    def execute(self, plan: Plan) -> Outcome:
        """Fly a verified plan; every reached state is compared with the planned one."""
        self.vehicle.cancel.clear()
        recorder = SkillRecorder(self.vehicle, lambda index, call: self._check_deviation(plan, index, call))
        started = time.monotonic()
        try:
            Interpreter(recorder, self.limits, self.vehicle.cancel).run(plan.tree)
            state, detail = "done", f"{len(recorder.calls)} skill calls flown"
        except ProgramAborted as err:
            state, detail = "aborted", f"{err}; vehicle {self._after_abort()}"
        except (ProgramError, SkillError) as err:
            state, detail = "failed", f"{err}; vehicle {self._after_abort()}"
        return Outcome(state, detail, actions_of(recorder.calls), time.monotonic() - started)

    def _after_abort(self) -> str:
        self.vehicle.cancel.clear()
        try:
            self.vehicle.hold()
            if self.on_abort == "land" and self.vehicle.state().airborne:
                self.vehicle.land()
                return "landed"
        except (SkillError, ProgramAborted) as err:
            return f"could not {self.on_abort}: {err}"
        return "holding"

    def _check_deviation(self, plan: Plan, index: int, call: SkillCall) -> None:
        if index >= len(plan.calls) or plan.calls[index].name != call.name:
            raise DeviationError(f"skill call {index + 1} (aw.{call.name}) was not in the verified plan")
        planned = plan.calls[index].after
        position_error = math.dist(planned[:3], call.after[:3])
        yaw_error = abs(wrap_delta(planned[3] - call.after[3]))
        if position_error > self.deviation.position_m or yaw_error > self.deviation.yaw_deg:
            raise DeviationError(
                f"after skill call {index + 1} (aw.{call.name}) the vehicle is {position_error:.2f} m and "
                f"{yaw_error:.1f} deg from the plan (tolerance {self.deviation.position_m:g} m, "
                f"{self.deviation.yaw_deg:g} deg)")
