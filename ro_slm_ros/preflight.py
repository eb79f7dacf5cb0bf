"""Pre-flight: rehearse a program from the vehicle's state and check the plan against limits."""
from __future__ import annotations

from .executor import ExecutionLimits
from .profiles import DRONE, RobotProfile
from .rehearsal import Plan, rehearse
from .safety import (RoverSafetyLimits, SafetyLimits, altitude_violation, geofence_violation, radius_violation,
                     speed_violation)
from .vehicles import VehicleState


class PlanRejected(Exception):
    """The program runs, but its plan breaks a safety limit or does nothing."""


def dry_run(source: str, start: VehicleState, limits: ExecutionLimits = ExecutionLimits(),
            profile: RobotProfile = DRONE) -> Plan:
    """The plan of ``source`` rehearsed on ``profile``'s shadow vehicle at ``start``.

    Raises ProgramRejected or ProgramError, and nothing else: whatever else goes wrong becomes a
    ProgramError, so that a program can only be refused, never crash its caller.
    """
    plan = rehearse(source, start, limits, profile)
    if plan.error is not None:
        raise plan.error
    return plan


def check_plan(plan: Plan, safety: SafetyLimits | RoverSafetyLimits) -> None:
    """Raise PlanRejected with the first limit the plan breaks (the limits' type names the profile)."""
    actions = plan.actions
    if not actions:
        raise PlanRejected("the program does nothing: no skill call moves the vehicle")
    if len(actions) > safety.max_actions:
        raise PlanRejected(f"{len(actions)} actions exceed the limit of {safety.max_actions}")
    if plan.path_length_m > safety.max_path_length_m:
        raise PlanRejected(f"path of {plan.path_length_m:.1f} m exceeds {safety.max_path_length_m:g} m")
    if isinstance(safety, RoverSafetyLimits):
        _check_rover_plan(plan, safety)
        return
    for number, call in enumerate(plan.calls, start=1):
        problem = None if call.name == "land" else altitude_violation(safety, call.after[2])
        if problem:
            raise PlanRejected(f"skill call {number} (aw.{call.name}) ends where its {problem}")
    for _, x, y, _, _ in plan.trajectory:
        problem = geofence_violation(safety, x, y)
        if problem:
            raise PlanRejected(problem)


def _check_rover_plan(plan: Plan, safety: RoverSafetyLimits) -> None:
    for _, x, y, _, _ in plan.trajectory:
        problem = radius_violation(safety.geofence_radius_m, x, y)
        if problem:
            raise PlanRejected(problem)
    problem = speed_violation(safety, plan.trajectory)
    if problem:
        raise PlanRejected(problem)
