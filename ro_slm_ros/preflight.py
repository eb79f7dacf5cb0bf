"""Pre-flight: dry-run a program on a shadow kinematic vehicle and check the plan against limits."""
from __future__ import annotations

import ast
import math
from dataclasses import dataclass, field
from typing import Any, Callable

from .contract import MOTION_SKILLS, transition
from .errors import SkillError
from .executor import ExecutionLimits, Interpreter, ProgramError, ProgramRejected, parse_program
from .safety import SafetyLimits, altitude_violation, geofence_violation
from .vehicles import Vehicle, VehicleState
from .vehicles.kinematic import SimulatedVehicle

MOVE_EPSILON_M = 0.05
TURN_EPSILON_DEG = 0.5

Pose = tuple[float, float, float, float]


class PlanRejected(Exception):
    """The program runs, but its plan breaks a safety limit or does nothing."""


@dataclass(frozen=True)
class SkillCall:
    name: str
    args: tuple[Any, ...]
    before: Pose
    after: Pose
    # False for a call cut short by an abort or a failure; ``after`` is where the vehicle was then.
    completed: bool = True

    @property
    def transition(self) -> list[float]:
        return transition(self.before, self.after)

    @property
    def moved(self) -> bool:
        dx, dy, dz, dyaw = self.transition
        return math.hypot(dx, dy, dz) > MOVE_EPSILON_M or abs(dyaw) > TURN_EPSILON_DEG


class SkillRecorder:
    """Stands between the interpreter and a vehicle and records every motion skill call.

    ``before_call(index, name, args, state)`` runs before each motion call is sent to the vehicle,
    ``after_call(index, call)`` after it; raising from either stops the program. A call cut short
    by an exception is recorded (``completed=False``) with the pose the vehicle had reached.
    """

    def __init__(self, vehicle: Vehicle, after_call: Callable[[int, SkillCall], None] | None = None,
                 before_call: Callable[[int, str, tuple[Any, ...], VehicleState], None] | None = None):
        self.vehicle = vehicle
        self.calls: list[SkillCall] = []
        self._after_call = after_call
        self._before_call = before_call

    def __getattr__(self, name: str) -> Callable[..., Any]:
        if name in MOTION_SKILLS:
            return lambda *args: self._motion(name, args)
        if name in ("get_yaw", "get_drone_position"):
            return getattr(self.vehicle, name)
        raise AttributeError(name)

    def _motion(self, name: str, args: tuple[Any, ...]) -> None:
        state = self.vehicle.state()
        if self._before_call is not None:
            self._before_call(len(self.calls), name, args, state)
        try:
            getattr(self.vehicle, name)(*args)
        except BaseException:
            self._record_partial(name, args, state.pose)
            raise
        call = SkillCall(name, args, state.pose, self.vehicle.state().pose)
        self.calls.append(call)
        if self._after_call is not None:
            self._after_call(len(self.calls) - 1, call)

    def _record_partial(self, name: str, args: tuple[Any, ...], before: Pose) -> None:
        try:
            reached = self.vehicle.state().pose
        except SkillError:
            return  # the link is gone: where the vehicle got to is unknown
        self.calls.append(SkillCall(name, args, before, reached, completed=False))

    def actions(self) -> list[list[float]]:
        return actions_of(self.calls)


def actions_of(calls: list[SkillCall]) -> list[list[float]]:
    """One [dx, dy, dz, dyaw] per skill call that moved the vehicle."""
    return [[round(v, 3) for v in call.transition] for call in calls if call.moved]


@dataclass
class Plan:
    code: str
    tree: ast.Module
    start: VehicleState
    calls: list[SkillCall]
    trajectory: list[tuple[float, float, float, float, float]]
    duration_s: float
    output: list[str] = field(default_factory=list)

    @property
    def actions(self) -> list[list[float]]:
        return actions_of(self.calls)

    @property
    def path_length_m(self) -> float:
        return sum(math.dist(a[1:4], b[1:4]) for a, b in zip(self.trajectory, self.trajectory[1:]))

    def to_dict(self) -> dict[str, Any]:
        return {"actions": self.actions, "duration_s": round(self.duration_s, 2),
                "path_length_m": round(self.path_length_m, 2)}


def dry_run(source: str, start: VehicleState, limits: ExecutionLimits = ExecutionLimits()) -> Plan:
    """Parse and run ``source`` on a shadow vehicle at ``start``.

    Raises ProgramRejected or ProgramError, and nothing else: whatever else goes wrong becomes a
    ProgramError, so that a program can only be refused, never crash its caller.
    """
    try:
        tree = parse_program(source, limits)
        shadow = SimulatedVehicle(start, realtime=False)
        recorder = SkillRecorder(shadow)
        run = Interpreter(recorder, limits).run(tree)
        return Plan(ast.unparse(tree), tree, start, recorder.calls, shadow.trajectory,
                    shadow.model.time_s, run.output or [])
    except (ProgramRejected, ProgramError):
        raise
    except Exception as err:  # the interpreter's own bounds should make this unreachable
        raise ProgramError(f"the program could not be rehearsed: {type(err).__name__}: {err}") from None


def check_plan(plan: Plan, safety: SafetyLimits) -> None:
    """Raise PlanRejected with the first limit the plan breaks."""
    actions = plan.actions
    if not actions:
        raise PlanRejected("the program does nothing: no skill call moves the vehicle")
    if len(actions) > safety.max_actions:
        raise PlanRejected(f"{len(actions)} actions exceed the limit of {safety.max_actions}")
    if plan.path_length_m > safety.max_path_length_m:
        raise PlanRejected(f"path of {plan.path_length_m:.1f} m exceeds {safety.max_path_length_m:g} m")
    for number, call in enumerate(plan.calls, start=1):
        problem = None if call.name == "land" else altitude_violation(safety, call.after[2])
        if problem:
            raise PlanRejected(f"skill call {number} (aw.{call.name}) ends where its {problem}")
    for _, x, y, _, _ in plan.trajectory:
        problem = geofence_violation(safety, x, y)
        if problem:
            raise PlanRejected(problem)
