"""Task generation (F1): structured task specs, their expected transitions, and random samplers.

A task is a list of steps. Steps are the paper's two actions (move and rotate) plus the square
patterns that complex tasks are built from. ``expected_transitions`` computes what a correct
program must do from the benchmark start (hovering, yaw 0) by plain geometry, independently of the
program compiler, so that executing the compiled program is a real check.
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass, field, replace
from functools import cached_property

from ..contract import GROUND_Z_M, body_to_world, wrap_delta, wrap_heading
from ..vehicles.kinematic import BENCHMARK_START

START_Z_M = BENCHMARK_START.position[2]
MIN_ALTITUDE_M = 1.0

HEADINGS = {"forward": 0.0, "right": 90.0, "backward": 180.0, "left": 270.0}
COMPASS = {"forward": "north", "right": "east", "backward": "south", "left": "west"}
OPPOSITE = {"forward": "backward", "backward": "forward", "left": "right", "right": "left",
            "up": "down", "down": "up"}
QUADRANTS = (("left", "backward"), ("left", "forward"), ("right", "forward"), ("right", "backward"))


@dataclass(frozen=True)
class TakeOff:
    pass


@dataclass(frozen=True)
class Land:
    pass


@dataclass(frozen=True)
class Turn:
    """Relative turn (``by``, clockwise positive) or absolute heading (``to``)."""
    by: float | None = None
    to: float | None = None
    as_heading_number: bool = False  # say "a heading of 90 degrees" instead of "east"


@dataclass(frozen=True)
class Move:
    """A straight move of ``distance`` m.

    ``direction`` is forward/backward/left/right/up/down. In the world frame forward is north and
    right is east. A diagonal move (``angle`` set) goes ``angle`` degrees above or below the
    horizontal in the body ``plane`` ("YZ": right/left with up/down, "XZ": forward/backward with
    up/down); ``direction`` is then the horizontal part and ``vertical`` the vertical part.
    """
    frame: str
    direction: str
    distance: int
    vertical: str | None = None
    angle: int | None = None
    compass_words: bool = False
    frame_stated: bool = True

    @property
    def plane(self) -> str | None:
        if self.angle is None:
            return None
        return "YZ" if self.direction in ("left", "right") else "XZ"

    def body_offset(self) -> tuple[float, float, float]:
        """(forward, right, up) metres; in the world frame read as (north, east, up)."""
        horizontal, up = float(self.distance), 0.0
        if self.angle is not None:
            horizontal = self.distance * math.cos(math.radians(self.angle))
            up = self.distance * math.sin(math.radians(self.angle)) * (1 if self.vertical == "up" else -1)
        if self.direction == "up":
            return (0.0, 0.0, horizontal)
        if self.direction == "down":
            return (0.0, 0.0, -horizontal)
        heading = math.radians(HEADINGS[self.direction])
        return (horizontal * math.cos(heading), horizontal * math.sin(heading), up)


@dataclass(frozen=True)
class Square:
    """Four legs of ``side`` m on a horizontal plane.

    * world frame: ``legs`` are world directions; ``heading`` is "none" (keep the heading),
      "travel" (face each leg's direction), "opposite" or "inside" (face the square's inside,
      which is the next leg's direction).
    * body frame with ``heading`` "turn-right"/"turn-left": fly forward and turn 90 degrees at
      each corner. With "none": the legs are body directions at a fixed heading.

    ``relation`` and ``quadrant`` only steer the wording (how this square relates to the one
    before it, and where a figure-8 square lies).
    """
    legs: tuple[str, str, str, str]
    side: int
    frame: str = "world"
    heading: str = "none"
    relation: str | None = None
    quadrant: tuple[str, str] | None = None
    compass_words: bool = False
    frame_stated: bool = True


Step = TakeOff | Land | Turn | Move | Square


@dataclass(frozen=True)
class TaskSpec:
    family: str      # "simple" or a square-pattern family
    complexity: str  # "simple-N" or Low/Medium/High/Very High
    steps: tuple[Step, ...]
    held_heading: float | None = None  # a fixed heading that the wording states once for a square

    @cached_property
    def transitions(self) -> list[list[float]]:
        return expected_transitions(self.steps)

    def lowest_altitude_m(self) -> float:
        """Lowest height above ground along the plan, before any landing."""
        transitions = self.transitions
        if self.steps and isinstance(self.steps[-1], Land):
            transitions = transitions[:-1]
        z, highest_z = START_Z_M, START_Z_M
        for _, _, dz, _ in transitions:
            z += dz
            highest_z = max(highest_z, z)
        return GROUND_Z_M - highest_z

    def plan_key(self) -> str:
        return plan_key(self.transitions)


def plan_key(plan: list[list[float]]) -> str:
    """Plans are equal when their transitions are (to the centimetre and centidegree)."""
    return repr([[round(v, 2) for v in t] for t in plan])


def square_leg_headings(square: Square) -> list[float | None]:
    if square.heading == "travel":
        return [HEADINGS[leg] for leg in square.legs]
    if square.heading == "opposite":
        return [wrap_heading(HEADINGS[leg] + 180) for leg in square.legs]
    if square.heading == "inside":
        return [HEADINGS[square.legs[(i + 1) % 4]] for i in range(4)]
    return [None] * 4


def expected_transitions(steps: tuple[Step, ...]) -> list[list[float]]:
    """Transitions [dx, dy, dz, dyaw] from hovering at yaw 0; zero-size steps produce none."""
    yaw, z = 0.0, START_Z_M
    out: list[list[float]] = []

    def turn_to(heading: float) -> None:
        nonlocal yaw
        delta = wrap_delta(heading - yaw)
        if abs(delta) > 1e-9:
            out.append([0.0, 0.0, 0.0, delta])
        yaw = wrap_heading(heading)

    def move(offset_body: tuple[float, float, float], frame: str) -> None:
        nonlocal z
        forward, right, up = offset_body
        dx, dy, dz = body_to_world(offset_body, yaw) if frame == "body" else (forward, right, -up)
        out.append([dx, dy, dz, 0.0])
        z += dz

    for step in steps:
        if isinstance(step, Turn):
            turn_to(step.to if step.to is not None else yaw + step.by)
        elif isinstance(step, Move):
            move(step.body_offset(), step.frame)
        elif isinstance(step, Square):
            if step.frame == "body" and step.heading in ("turn-right", "turn-left"):
                corner = 90.0 if step.heading == "turn-right" else -90.0
                for i in range(4):
                    if i:
                        turn_to(yaw + corner)
                    move((step.side, 0.0, 0.0), "body")
            else:
                for leg, heading in zip(step.legs, square_leg_headings(step)):
                    if heading is not None:
                        turn_to(heading)
                    offset = Move(step.frame, leg, step.side).body_offset()
                    move(offset, step.frame)
        elif isinstance(step, Land):
            out.append([0.0, 0.0, GROUND_Z_M - z, 0.0])
            z = GROUND_Z_M
    return [[round(v, 6) + 0.0 for v in t] for t in out]


@dataclass
class SamplerConfig:
    distance_m: tuple[int, int] = (3, 9)  # the paper's policy
    turn_step_deg: int = 30
    diagonal_angles_deg: tuple[int, ...] = (30, 45, 60)
    simple_actions: dict[int, float] = field(default_factory=lambda: {1: 0.15, 2: 0.35, 3: 0.2, 4: 0.15, 5: 0.15})
    simple_kinds: dict[str, float] = field(default_factory=lambda: {
        "turn": 0.2, "face": 0.12, "world": 0.2, "body": 0.25, "vertical": 0.13, "diagonal": 0.1})
    square_families: dict[str, float] = field(default_factory=lambda: {
        "square": 0.25, "square-heading": 0.25, "square-repeat": 0.1, "square-reverse": 0.1,
        "square-mirror": 0.08, "square-shift": 0.08, "square-altitudes": 0.06, "figure-8": 0.08})
    frame_omission: float = 0.1
    # share of figure-8s whose second square goes straight on through the crossing (so the two
    # squares turn opposite ways); the others start it against the first square's first leg
    figure8_crossing: float = 0.5


COMPLEXITY = {"square": "Low", "square-heading": "Medium", "square-repeat": "Medium",
              "square-shift": "Medium", "square-reverse": "High", "square-mirror": "High",
              "square-altitudes": "High", "figure-8": "Very High"}


class TaskSampler:
    def __init__(self, config: SamplerConfig, rng: random.Random):
        self.config = config
        self.rng = rng

    def distance(self) -> int:
        low, high = self.config.distance_m
        return self.rng.randint(low, high)

    def _weighted(self, weights: dict):
        keys = list(weights)
        return self.rng.choices(keys, weights=[weights[k] for k in keys])[0]

    # simple tasks ---------------------------------------------------------------------------
    def simple(self) -> TaskSpec:
        count = int(self._weighted(self.config.simple_actions))
        steps: list[Step] = []
        yaw = 0.0
        if self.rng.random() < 0.12:
            steps.append(TakeOff())
        while len([s for s in steps if not isinstance(s, TakeOff)]) < count:
            step = self._simple_action(yaw)
            if isinstance(step, Turn):
                target = step.to if step.to is not None else yaw + step.by
                if abs(wrap_delta(target - yaw)) < 1e-9:
                    continue
                yaw = wrap_heading(target)
            steps.append(step)
        if self.rng.random() < 0.05:
            steps.append(Land())
        return TaskSpec("simple", f"simple-{count}", tuple(steps))

    def _simple_action(self, yaw: float) -> Step:
        kind = self._weighted(self.config.simple_kinds)
        rng = self.rng
        if kind == "turn":
            degrees = rng.randint(1, 180 // self.config.turn_step_deg) * self.config.turn_step_deg
            return Turn(by=degrees * rng.choice((1, -1)))
        if kind == "face":
            return Turn(to=rng.choice((0.0, 90.0, 180.0, 270.0)), as_heading_number=rng.random() < 0.15)
        if kind == "vertical":
            return Move(rng.choice(("world", "body")), rng.choice(("up", "down")), self.distance(),
                        frame_stated=rng.random() > 0.35)
        if kind == "diagonal":
            return Move("body", rng.choice(("forward", "backward", "left", "right")), self.distance(),
                        vertical=rng.choice(("up", "down")), angle=rng.choice(self.config.diagonal_angles_deg))
        frame = "world" if kind == "world" else "body"
        return Move(frame, rng.choice(("forward", "backward", "left", "right")), self.distance(),
                    compass_words=frame == "world" and rng.random() < 0.5)

    # square patterns --------------------------------------------------------------------------
    def _legs(self) -> tuple[str, str, str, str]:
        first, second = self.rng.choice(QUADRANTS)
        if self.rng.random() < 0.5:
            first, second = second, first
        return (first, second, OPPOSITE[first], OPPOSITE[second])

    def _square(self, side: int, **overrides) -> Square:
        square = Square(self._legs(), side, compass_words=self.rng.random() < 0.3,
                        frame_stated=self.rng.random() > self.config.frame_omission)
        return replace(square, **overrides)

    def _climb(self) -> list[Step]:
        return [TakeOff(), Move("world", "up", self.distance(), frame_stated=self.rng.random() < 0.6)]

    def square_task(self) -> TaskSpec:
        family = self._weighted(self.config.square_families)
        rng = self.rng
        side = self.distance()
        steps: list[Step] = self._climb() if rng.random() < 0.85 else []
        held = None
        if family == "square":
            if rng.random() < 0.4:
                steps.append(self._square(side, frame="body", heading=rng.choice(("turn-right", "turn-left")),
                                          legs=("forward",) * 4))
            else:
                steps.append(self._square(side, frame=rng.choice(("world", "world", "body"))))
        elif family == "square-heading":
            rule = rng.choice(("travel", "opposite", "inside", "fixed"))
            if rule == "fixed":
                held = rng.choice((0.0, 90.0, 180.0, 270.0))
                first = rng.choice([h for h in (0.0, 90.0, 180.0, 270.0) if h != held])
                if rng.random() < 0.5:
                    steps.append(Turn(to=first))
                steps.append(Turn(to=held))
                steps.append(self._square(side))
            else:
                steps.append(self._square(side, heading=rule))
        elif family in ("square-repeat", "square-reverse", "square-mirror", "square-shift", "square-altitudes"):
            rules = ("none", "none", "travel", "opposite", "inside")
            first = self._square(side, heading=rng.choice(rules))
            second_rule = rng.choice(rules) if rng.random() < 0.35 else first.heading
            steps.append(first)
            if family in ("square-reverse", "square-mirror", "square-altitudes") and (
                    family == "square-altitudes" or rng.random() < 0.5):
                steps.append(Move("world", rng.choice(("up", "down")), self.distance(),
                                  frame_stated=rng.random() < 0.6))
            if family == "square-shift":
                steps.append(Move("world", rng.choice(tuple(HEADINGS)), self.distance(),
                                  compass_words=rng.random() < 0.6))
            if family == "square-reverse":
                legs = tuple(OPPOSITE[leg] for leg in reversed(first.legs))
                relation = "reverse"
            elif family == "square-mirror":
                axis = rng.choice(("x", "y"))
                flip = ("left", "right") if axis == "x" else ("forward", "backward")
                legs = tuple(OPPOSITE[leg] if leg in flip else leg for leg in first.legs)
                relation = f"mirror-{axis}"
            else:
                legs, relation = first.legs, "repeat"
            steps.append(replace(first, legs=legs, relation=relation, heading=second_rule))
        else:
            quadrant = rng.choice(QUADRANTS)
            other = (OPPOSITE[quadrant[0]], OPPOSITE[quadrant[1]])
            rules = [rng.choice(("none", "travel", "travel", "inside", "opposite"))] * 2
            if rng.random() < 0.3:
                rules[1] = rng.choice(("none", "travel", "inside", "opposite"))
            start = rng.choice(quadrant)
            turn = quadrant[1] if start == quadrant[0] else quadrant[0]
            first = self._square(side, legs=(start, turn, OPPOSITE[start], OPPOSITE[turn]), heading=rules[0],
                                 quadrant=quadrant)
            # the second square lies in the opposite quadrant: straight on through the crossing it
            # is the first one's legs in reverse order, otherwise the first one's legs negated
            if rng.random() < self.config.figure8_crossing:
                legs = tuple(reversed(first.legs))
            else:
                legs = tuple(OPPOSITE[leg] for leg in first.legs)
            steps += [first, self._square(side, legs=legs, heading=rules[1], quadrant=other, relation="figure-8")]
        return TaskSpec(family, COMPLEXITY[family], tuple(steps), held)
