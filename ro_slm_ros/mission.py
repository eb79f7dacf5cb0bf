"""From program text to a flown (or refused) mission: pre-flight, then monitored execution."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

from .contract import wrap_delta
from .errors import ProgramAborted, SkillError
from .executor import ExecutionLimits, Interpreter, ProgramError, ProgramRejected
from .preflight import PlanRejected, check_plan, dry_run
from .profiles import DRONE, RobotProfile
from .recording import SkillCall, SkillRecorder, actions_of
from .rehearsal import Plan
from .safety import RoverSafetyLimits, SafetyLimits
from .vehicles import Robot, Tolerance, VehicleState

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
    """Verifies programs against the vehicle's current state and flies the ones that pass.

    ``profile`` (the drone by default) gives the skills, the shadow vehicle, the default ``safety``
    limits and the guard; a ground vehicle stops after an abort or failure instead of holding or
    landing."""

    def __init__(self, vehicle: Robot, safety: SafetyLimits | RoverSafetyLimits | None = None,
                 limits: ExecutionLimits = ExecutionLimits(),
                 deviation: Tolerance = Tolerance(position_m=1.0, yaw_deg=10.0),
                 on_abort: str = "hold", profile: RobotProfile = DRONE):
        if on_abort not in ON_ABORT_CHOICES:
            raise ValueError(f"on_abort must be one of {ON_ABORT_CHOICES}, got {on_abort!r}")
        if on_abort == "land" and not profile.flies:
            raise ValueError(f"on_abort 'land' needs a profile that flies, not {profile.name!r}")
        self.vehicle = vehicle
        self.safety = profile.limits if safety is None else safety
        self.limits = limits
        self.deviation = deviation
        self.on_abort = on_abort
        self.profile = profile

    def preflight(self, source: str) -> Plan:
        """The verified plan of ``source`` from the vehicle's current state; Rejected otherwise."""
        try:
            plan = dry_run(source, self.vehicle.state(), self.limits, self.profile)
            check_plan(plan, self.safety)
        except (ProgramRejected, ProgramError, PlanRejected) as err:
            raise Rejected(str(err)) from None
        except SkillError as err:
            raise Rejected(f"vehicle state unavailable: {err}") from None
        return plan

    def abort(self) -> None:
        self.vehicle.cancel.set()

    def execute(self, plan: Plan) -> Outcome:
        """Fly a verified plan. Each skill call must match the plan's next call before it is sent,
        and the state it reaches must match the planned one. The cancel flag is the caller's: an
        abort that arrives at any time up to the end of the flight stops it."""
        recorder = SkillRecorder(self.profile.guard(self.vehicle, self.safety),
                                 after_call=lambda index, call: self._check_reached(plan, index, call),
                                 before_call=lambda index, name, args, state: self._check_next(
                                     plan, index, name, args, state),
                                 api=self.profile.api)
        started = time.monotonic()
        try:
            Interpreter(recorder, self.limits, self.vehicle.cancel, api=self.profile.api).run(plan.tree)
            state, detail = "done", f"{len(recorder.calls)} skill calls flown"
        except ProgramAborted as err:
            state, detail = "aborted", f"{err}; vehicle {self._after_abort()}"
        except (ProgramError, SkillError) as err:
            state, detail = "failed", f"{err}; vehicle {self._after_abort()}"
        except Exception as err:  # whatever breaks in flight, the vehicle still gets the abort path
            state, detail = "failed", f"internal error in flight: {err!r}; vehicle {self._after_abort()}"
        return Outcome(state, detail, actions_of(recorder.calls), time.monotonic() - started)

    def _after_abort(self) -> str:
        """Hold (or land); what it says is true only of what the vehicle acknowledged."""
        self.vehicle.cancel.clear()
        try:
            if not self.profile.flies:
                self.vehicle.hold()
                return "stopped"
            if not self.vehicle.state().airborne:
                return "on the ground"
            self.vehicle.hold()
            if self.on_abort == "land" and self.vehicle.state().airborne:
                self.vehicle.land()
                return "landed"
        except (SkillError, ProgramAborted) as err:
            return f"could not {self.on_abort}: {err}"
        except Exception as err:
            return f"could not {self.on_abort}: internal error: {err!r}"
        return "holding"

    def _check_next(self, plan: Plan, index: int, name: str, args: tuple, state: VehicleState) -> None:
        """Before the vehicle is commanded: the call must be the plan's next one, and its target,
        computed from the live state, must be the planned target."""
        call = f"{self.profile.api.object_name}.{name}"
        if index >= len(plan.calls) or plan.calls[index].name != name:
            raise DeviationError(f"skill call {index + 1} ({call}) was not in the verified plan; "
                                 "nothing was sent")
        target = self.profile.end_pose(name, args, state)
        self._compare(plan.calls[index].after, target,
                      f"skill call {index + 1} ({call}) targets a pose that", "; nothing was sent")

    def _check_reached(self, plan: Plan, index: int, call: SkillCall) -> None:
        skill = f"{self.profile.api.object_name}.{call.name}"
        self._compare(plan.calls[index].after, call.after, f"after skill call {index + 1} ({skill}) the vehicle", "")

    def _compare(self, planned: tuple, actual: tuple, what: str, consequence: str) -> None:
        position_error = math.dist(planned[:3], actual[:3])
        yaw_error = abs(wrap_delta(planned[3] - actual[3]))
        if position_error > self.deviation.position_m or yaw_error > self.deviation.yaw_deg:
            raise DeviationError(
                f"{what} is {position_error:.2f} m and {yaw_error:.1f} deg from the plan (tolerance "
                f"{self.deviation.position_m:g} m, {self.deviation.yaw_deg:g} deg){consequence}")
