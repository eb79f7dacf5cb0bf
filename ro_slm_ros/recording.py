"""The recording layer between the interpreter and a vehicle: every motion skill call, with the
pose before and after it (used by rehearsal and by the mission's monitored flight)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

from .contract import API, MOVE_EPSILON_M, TURN_EPSILON_DEG, SkillApi, transition
from .errors import SkillError
from .vehicles import Robot, VehicleState

Pose = tuple[float, float, float, float]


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
    """Stands between the interpreter and a vehicle and records every motion skill call of ``api``.

    ``before_call(index, name, args, state)`` runs before each motion call is sent to the vehicle,
    ``after_call(index, call)`` after it; raising from either stops the program. A call cut short
    by an exception is recorded (``completed=False``) with the pose the vehicle had reached.
    """

    def __init__(self, vehicle: Robot, after_call: Callable[[int, SkillCall], None] | None = None,
                 before_call: Callable[[int, str, tuple[Any, ...], VehicleState], None] | None = None,
                 api: SkillApi = API):
        self.vehicle = vehicle
        self._api = api
        self.calls: list[SkillCall] = []
        self._after_call = after_call
        self._before_call = before_call

    def __getattr__(self, name: str) -> Callable[..., Any]:
        if name in self._api.motion_skills:
            return lambda *args: self._motion(name, args)
        if name in self._api.queries:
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
