"""Rehearsal: a program run once on a shadow kinematic vehicle, instantly, recorded statement by
statement and call by call. Pre-flight plans with it; scoring, synthesis verification and the
GRPO reward score, verify and reward what it records."""
from __future__ import annotations

import ast
import math
from dataclasses import dataclass, field
from typing import Any

from .contract import transition
from .executor import ExecutionLimits, Interpreter, ProgramError, ProgramRejected, parse_program
from .profiles import DRONE, RobotProfile
from .recording import SkillCall, SkillRecorder, actions_of
from .vehicles import VehicleState


@dataclass
class Plan:
    """What a program did on the shadow vehicle, up to its end or to ``error``."""
    code: str  # the parsed program written back; empty when it was refused unparsed
    tree: ast.Module | None
    start: VehicleState
    calls: list[SkillCall]
    statement_transitions: list[list[float]]  # the change over each statement the interpreter reports
    trajectory: list[tuple[float, float, float, float, float]]
    duration_s: float
    output: list[str] = field(default_factory=list)
    error: ProgramRejected | ProgramError | None = None

    @property
    def actions(self) -> list[list[float]]:
        return actions_of(self.calls)

    @property
    def call_transitions(self) -> list[list[float]]:
        return [call.transition for call in self.calls]

    @property
    def path_length_m(self) -> float:
        return sum(math.dist(a[1:4], b[1:4]) for a, b in zip(self.trajectory, self.trajectory[1:]))

    def to_dict(self) -> dict[str, Any]:
        return {"actions": self.actions, "duration_s": round(self.duration_s, 2),
                "path_length_m": round(self.path_length_m, 2)}


def rehearse(source: str, start: VehicleState | None = None,
             limits: ExecutionLimits = ExecutionLimits(), profile: RobotProfile = DRONE) -> Plan:
    """Parse and run ``source`` on ``profile``'s shadow vehicle at ``start`` (by default the
    profile's start). Never raises: a refused or failing program gives a plan with ``error`` set,
    so that it can never crash its caller."""
    start = profile.start if start is None else start
    shadow = profile.shadow(start)
    recorder = SkillRecorder(shadow, api=profile.api)
    statement_transitions: list[list[float]] = []
    last = shadow.state().pose

    def after_statement(_) -> None:
        nonlocal last
        now = shadow.state().pose
        statement_transitions.append(transition(last, now))
        last = now

    code, tree, output, error = "", None, [], None
    try:
        tree = parse_program(source, limits, profile.api)
        code = ast.unparse(tree)
        output = Interpreter(recorder, limits, after_statement=after_statement, api=profile.api).run(tree).output or []
    except (ProgramRejected, ProgramError) as err:
        error = err
    except Exception as err:  # the interpreter's own bounds should make this unreachable
        error = ProgramError(f"the program could not be rehearsed: {type(err).__name__}: {err}")
    return Plan(code, tree, start, recorder.calls, statement_transitions, shadow.trajectory,
                shadow.model.time_s, output, error)
