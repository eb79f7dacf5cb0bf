"""Pre-flight: dry-run a program on a shadow kinematic vehicle and check the plan against limits."""
from __future__ import annotations

import ast
import math
from dataclasses import dataclass, field
from typing import Any, Callable

from .contract import GROUND_Z_M, MOTION_SKILLS, transition
from .executor import ExecutionLimits, Interpreter, parse_program
from .vehicles import Vehicle, VehicleState
from .vehicles.kinematic import SimulatedVehicle

MOVE_EPSILON_M = 0.05
TURN_EPSILON_DEG = 0.5

Pose = tuple[float, float, float, float]


class PlanRejected(Exception):
    """The program runs, but its plan breaks a safety limit or does nothing."""


@dataclass(frozen=True)
class SafetyLimits:
    min_altitude_m: float = 1.0
    max_altitude_m: float = 30.0
    geofence_radius_m: float = 50.0
    # (x_min, x_max, y_min, y_max) in world NED metres; replaces the radius when set.
    geofence_box: tuple[float, float, float, float] | None = None
    max_path_length_m: float = 300.0
    max_actions: int = 40


@dataclass(frozen=True)
class SkillCall:
    name: str
    args: tuple[Any, ...]
    before: Pose
    after: Pose

    @property
    def transition(self) -> list[float]:
        return transition(self.before, self.after)

    @property
    def moved(self) -> bool:
        dx, dy, dz, dyaw = self.transition
        return math.hypot(dx, dy, dz) > MOVE_EPSILON_M or abs(dyaw) > TURN_EPSILON_DEG


class SkillRecorder:
    """Stands between the interpreter and a vehicle and records every motion skill call.

    ``after_call(index, call)`` runs after each motion call; raising from it stops the program.
    """

    def __init__(self, vehicle: Vehicle, after_call: Callable[[int, SkillCall], None] | None = None):
        self.vehicle = vehicle
        self.calls: list[SkillCall] = []
        self._after_call = after_call

    def __getattr__(self, name: str) -> Callable[..., Any]:
        if name in MOTION_SKILLS:
            return lambda *args: self._motion(name, args)
        if name in ("get_yaw", "get_drone_position"):
            return getattr(self.vehicle, name)
        raise AttributeError(name)

    def _motion(self, name: str, args: tuple[Any, ...]) -> None:
        before = self.vehicle.state().pose
        getattr(self.vehicle, name)(*args)
        call = SkillCall(name, args, before, self.vehicle.state().pose)
        self.calls.append(call)
        if self._after_call is not None:
            self._after_call(len(self.calls) - 1, call)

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
    """Parse and run ``source`` on a shadow vehicle at ``start``. Raises ProgramRejected/ProgramError."""
    tree = parse_program(source, limits)
    shadow = SimulatedVehicle(start, realtime=False)
    recorder = SkillRecorder(shadow)
    run = Interpreter(recorder, limits).run(tree)
    return Plan(ast.unparse(tree), tree, start, recorder.calls, shadow.trajectory,
                shadow.model.time_s, run.output or [])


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
        x, y, z, _ = call.after
        altitude = GROUND_Z_M - z
        if call.name != "land" and not safety.min_altitude_m <= altitude <= safety.max_altitude_m:
            raise PlanRejected(
                f"skill call {number} (aw.{call.name}) ends at altitude {altitude:.1f} m, outside "
                f"[{safety.min_altitude_m:g}, {safety.max_altitude_m:g}] m")
    for _, x, y, _, _ in plan.trajectory:
        if safety.geofence_box is not None:
            x_min, x_max, y_min, y_max = safety.geofence_box
            if not (x_min <= x <= x_max and y_min <= y <= y_max):
                raise PlanRejected(f"point ({x:.1f}, {y:.1f}) leaves the geofence box {list(safety.geofence_box)}")
        elif math.hypot(x, y) > safety.geofence_radius_m:
            raise PlanRejected(
                f"point ({x:.1f}, {y:.1f}) is {math.hypot(x, y):.1f} m from home, beyond the "
                f"{safety.geofence_radius_m:g} m geofence")
