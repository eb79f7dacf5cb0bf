"""The step planner that ``make_dev_suite.py`` (drone) and ``make_rover_suites.py`` (rover) share.

Both robots' frames put x along heading 0 and y along heading 90, and turn positive towards heading 90:
the drone's NED world (x north, y east) with clockwise yaw, and the rover's ENU odom (x east, y north)
with counter-clockwise yaw. So a body move's second component and a positive turn point to the
drone's right and the rover's left, and one planner serves both; a ``Frame`` names the directions,
and each script's ``Planner`` subclass takes its moves, checks them, and adds its own kinds of step.

* ``("face", heading[, skip])``: absolute, the short way round (exactly 180 is +180); with ``skip``
  the turn is left out where the robot already faces that way (shape heading rules), otherwise a no-op
  face is an error in the task.
* ``("home",)``: one straight move back to the start position; ``("home_yaw",)``: back to the start
  heading; ``("retrace", k)``: the last ``k`` moves negated, newest first (turns are not undone);
  ``("face_back",)``: face opposite the last horizontal move; ``("hold",)``: no action.
* Shapes (``poly``) put the heading rule's turn before each leg: ``held`` (no turns), ``travel`` (face
  along the leg), ``tail`` (face against it), ``inward`` / ``outward`` (perpendicular, into or out of
  the shape; ``inside`` says on which side of the track the shape lies, by default heading + 90's).
"""
from __future__ import annotations

import math

from ro_slm_ros.contract import wrap_delta, wrap_heading

HOME = ("home",)
HOME_YAW = ("home_yaw",)
FACE_BACK = ("face_back",)
HOLD = ("hold",)


def FACE(heading): return ("face", heading)
def RETRACE(k): return ("retrace", k)


class TaskError(ValueError):
    pass


def r3(value: float) -> float:
    value = float(round(value, 3))
    return 0.0 if value == 0 else value


def offset(name: str, value: float) -> str:
    value = r3(value)
    if value == 0:
        return name
    return f"{name} + {abs(value):g}" if value > 0 else f"{name} - {abs(value):g}"


def level(actions: int, short_is_null: bool) -> str | None:
    """Low <= 6 actions, Medium <= 10, High <= 16, Very High above; null for at most 4 if ``short_is_null``."""
    if short_is_null and actions <= 4:
        return None
    if actions <= 6:
        return "Low"
    if actions <= 10:
        return "Medium"
    if actions <= 16:
        return "High"
    return "Very High"


def legs(*pairs):
    return list(pairs)


def rep(n, *steps):
    return list(steps) * n


def ring(n, side, first, increasing=True):
    """(heading, length) legs of a regular n-gon, the heading increasing (or decreasing) at each corner."""
    step = 360.0 / n if increasing else -360.0 / n
    return [(wrap_heading(first + k * step), side) for k in range(n)]


def rect(a, b, first, increasing=True):
    step = 90 if increasing else -90
    return [(wrap_heading(first + k * step), (a, b)[k % 2]) for k in range(4)]


class Frame:
    """A robot's names for the planner's directions: ``positive`` is the side ("left" or "right") at
    heading + 90, ``north`` the index of north in a world move, and ``vertical`` says that moves carry a
    third, vertical, component (0 in the moves made here)."""

    def __init__(self, positive: str, north: int, vertical: bool):
        self.positive, self.north = positive, north
        self.left = 1 if positive == "left" else -1  # the sign of a move or a turn to the left
        self.no_climb = (0,) if vertical else ()

    def shorthands(self):
        """F, B, L, R, N, S, E, W (each taking metres) and TL, TR (degrees)."""
        def body(forward, left):
            return ("body", forward, self.left * left, *self.no_climb)

        def world(north, east):
            return ("world", *((north, east) if self.north == 0 else (east, north)), *self.no_climb)

        return (lambda d: body(d, 0), lambda d: body(-d, 0), lambda d: body(0, d), lambda d: body(0, -d),
                lambda d: world(d, 0), lambda d: world(-d, 0), lambda d: world(0, d), lambda d: world(0, -d),
                lambda deg: ("turn", self.left * deg), lambda deg: ("turn", -self.left * deg))

    def poly(self, pairs, rule="held", inside=None, final=None):
        """Legs given as (heading, length), taken under a heading rule (see the module docstring)."""
        into = 90 if inside in (None, self.positive) else -90
        steps = []
        for heading, length in pairs:
            face = {"held": None, "travel": heading, "tail": heading + 180, "inward": heading + into,
                    "outward": heading - into}[rule]
            if face is not None:
                steps.append(("face", wrap_heading(face), True))
            steps.append(("bearing", heading, length, *self.no_climb))
        if final is not None:
            steps.append(("face", wrap_heading(final), True))
        return steps


class Planner:
    """Plans a step list from the subclass's ``start`` (the position's components, then the yaw): for
    each action its transition, the pose after it and its kind ("move" or "turn"). The subclass takes a
    move (``move``, which calls ``record``), its own kinds of step (``step``) and checks the whole plan
    (``check``)."""

    start: tuple[float, ...]
    min_turn_deg = 0.0

    def __init__(self, steps):
        self.position, self.yaw = list(self.start[:-1]), self.start[-1]
        self.moves: list[tuple[float, ...]] = []
        self.transitions: list[list[float]] = []
        self.poses: list[tuple[float, ...]] = []
        self.kinds: list[str] = []
        for step in steps:
            kind, args = step[0], step[1:]
            if kind == "turn":
                if not -180 <= args[0] <= 180 or args[0] == 0:
                    raise TaskError(f"relative turn {args[0]} is outside [-180, 180] or zero")
                self.face(self.yaw + args[0])
            elif kind == "face":
                self.face(*args)
            elif kind == "home":
                self.move(*(s - p for s, p in zip(self.start, self.position)))
            elif kind == "home_yaw":
                self.face(self.start[-1])
            elif kind == "retrace":
                if not 1 <= args[0] <= len(self.moves):
                    raise TaskError(f"cannot retrace {args[0]} of {len(self.moves)} moves")
                for delta in reversed(self.moves[-args[0]:]):
                    self.move(*(-d for d in delta))
            elif kind == "face_back":
                dx, dy = next(m[:2] for m in reversed(self.moves) if math.hypot(m[0], m[1]) > 1e-6)
                self.face(math.degrees(math.atan2(-dy, -dx)))
            elif kind != "hold":
                self.step(kind, args)
        self.check()

    def step(self, kind, args) -> None:
        raise TaskError(f"unknown step {(kind, *args)}")

    def record(self, kind: str, transition: list[float]) -> None:
        self.transitions.append(transition)
        self.poses.append((*map(r3, self.position), self.yaw))
        self.kinds.append(kind)

    def face(self, heading, skip=False):
        heading = r3(wrap_heading(heading))
        if heading >= 360.0:  # r3 rounds a heading just below 360 up to 360
            heading = 0.0
        delta = r3(wrap_delta(heading - self.yaw))
        if delta == -180.0:
            delta = 180.0
        if abs(delta) < 1e-9:
            if skip:
                return
            raise TaskError(f"facing {heading:g} while already facing it is no action")
        if abs(delta) < self.min_turn_deg - 1e-9:
            raise TaskError(f"a turn of {delta:g} degrees is below {self.min_turn_deg:g}")
        self.yaw = heading
        self.record("turn", [0.0, 0.0, 0.0, delta])


def row(task_id: str, instruction: str, steps, alternatives, plan, level_of, reference) -> dict:
    """A suite row: ``steps`` planned with ``plan``, the alternatives that plan differently, the level
    (``level_of`` the action count) and the ``reference`` program of the plan."""
    try:
        planned = plan(steps)
        alts = [plan(alt).transitions for alt in alternatives]
    except TaskError as err:
        raise TaskError(f"{task_id} ({instruction!r}): {err}") from None
    alts = [alt for alt in alts if alt != planned.transitions]
    result = {"id": task_id, "instruction": instruction, "expected": planned.transitions,
              "level": level_of(len(planned.transitions))}
    if alts:
        result["alternatives"] = alts
    result["reference"] = reference(planned)
    return result
