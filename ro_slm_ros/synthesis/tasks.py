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

from ..contract import GROUND_Z_M, NOISELESS_EPSILON, body_to_world, wrap_delta, wrap_heading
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
    """Relative turn (``by``, clockwise positive) or absolute heading (``to``).

    ``back`` names a turn said by where it points rather than by its angle: "start" is back to the
    heading at the start (``to`` 0, the plan's start heading; the program turns to the heading it
    read first), "came" faces back along the move before it (the turn that does so, as ``by`` or
    ``to``)."""
    by: float | None = None
    to: float | None = None
    as_heading_number: bool = False  # say "a heading of 90 degrees" instead of "east"
    back: str = ""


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
    distance: float  # whole metres but for WIDE_DISTANCES_M's halves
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
    before it, and where a figure-8 square lies). ``spelled``: the wording gives this square its
    own turning sense and first leg ("clockwise from north") or its legs, as operators say it,
    rather than its relation to the square before, and the program lists its legs.
    """
    legs: tuple[str, str, str, str]
    side: int
    frame: str = "world"
    heading: str = "none"
    relation: str | None = None
    quadrant: tuple[str, str] | None = None
    compass_words: bool = False
    frame_stated: bool = True
    spelled: bool = False

    @property
    def clockwise(self) -> bool:
        """Whether a world square turns right at its corners (its second leg 90 degrees clockwise of its first)."""
        return (HEADINGS[self.legs[1]] - HEADINGS[self.legs[0]]) % 360 == 90


@dataclass(frozen=True)
class Offset:
    """One straight move on two or three axes at once ("6 m north and 4 m east at the same time").

    World frame: (north, east, up) metres; body frame: (forward, right, up) metres.
    """
    frame: str
    forward: int
    right: int
    up: int

    def body_offset(self) -> tuple[float, float, float]:
        return (float(self.forward), float(self.right), float(self.up))

    @property
    def axes(self) -> int:
        return sum(1 for v in (self.forward, self.right, self.up) if v)


SHAPE_SIDES = {"square": 4, "rectangle": 4, "triangle": 3}
POLYGON_NAMES = {5: "pentagon", 6: "hexagon", 8: "octagon"}


@dataclass(frozen=True)
class Shape:
    """A closed shape or a zig-zag, flown as one loop over its legs.

    * world frame: leg ``i`` goes on the compass bearing ``bearings()[i]``; ``start`` is the first
      leg's bearing, ``sense`` +1 turns clockwise (right) at the corners, -1 counterclockwise.
      ``heading`` is the rule applied on every leg: "held" (no turning), "travel" (face the leg),
      "tail" (tail first), "inward" (face the shape's inside, perpendicular to the leg) or
      "outward" (face away from it).
    * body frame, ``heading`` "turn": fly forward each leg and turn by the exterior angle, toward
      ``sense``, at each corner.
    * body frame, ``heading`` "held" (squares and rectangles): the legs run along the drone's own
      axes without turning, ``start`` and the bearings clockwise from the nose (90 is right).
    * vertical frame (squares and rectangles, ``heading`` "held"): the legs run in the plane of the
      nose and the vertical, bearing 0 forward, 90 up, 180 back, 270 down.

    A zig-zag has ``count`` legs, alternating ``angle`` degrees either side of the line ``start``,
    the first toward ``sense`` (+1: the right of the line).
    """
    kind: str                 # square, rectangle, triangle, polygon, zigzag
    lengths: tuple[int, ...]  # one per leg
    start: float = 0.0
    sense: int = 1
    heading: str = "held"
    frame: str = "world"      # world, body, vertical
    angle: int | None = None  # zig-zag only
    computed: bool = False  # the program works out each leg's bearing (start + side * exterior) instead of listing them

    @property
    def count(self) -> int:
        return len(self.lengths)

    @property
    def exterior(self) -> float:
        return 360.0 / self.count

    def bearings(self) -> list[float]:
        if self.kind == "zigzag":
            return [wrap_heading(self.start + self.angle * self.sense * (1 if i % 2 == 0 else -1))
                    for i in range(self.count)]
        return [wrap_heading(self.start + i * self.exterior * self.sense) for i in range(self.count)]

    @property
    def axis_aligned(self) -> bool:
        return all(b % 90 == 0 for b in self.bearings())

    @property
    def along_body_axes(self) -> bool:
        """Flown without turning on the drone's own axes (body frame) or in the vertical plane."""
        return self.frame in ("body", "vertical") and self.heading == "held"

    def body_offsets(self) -> list[tuple[float, float, float]]:
        """(forward, right, up) metres of each leg of a shape flown ``along_body_axes``."""
        if self.frame == "body":
            return [(forward, right, 0.0) for forward, right in self.leg_offsets()]
        return [(forward, 0.0, up) for forward, up in self.leg_offsets()]

    def leg_offsets(self) -> list[tuple[float, float]]:
        """Each leg's metres: (north, east) in the world frame, (forward, right) in the body frame,
        (forward, up) in the vertical frame."""
        out = []
        for bearing, length in zip(self.bearings(), self.lengths):
            if bearing % 90 == 0:
                out.append({0: (length, 0), 90: (0, length), 180: (-length, 0), 270: (0, -length)}[int(bearing)])
            else:
                out.append((length * math.cos(math.radians(bearing)), length * math.sin(math.radians(bearing))))
        return out

    def leg_headings(self) -> list[float | None]:
        offset = {"held": None, "travel": 0.0, "tail": 180.0, "inward": 90.0 * self.sense,
                  "outward": -90.0 * self.sense}[self.heading]
        if offset is None:
            return [None] * self.count
        return [wrap_heading(b + offset) for b in self.bearings()]


@dataclass(frozen=True)
class Repeat:
    """``body`` (one to four steps) flown ``times`` times; ``wording`` "times", "twice" or "again".
    ``scoped``: a group of several steps is worded only in forms whose scope is clear ("do this
    twice: ...", "...; repeat the pair twice"), never as "A and then B twice"."""
    body: tuple
    times: int
    wording: str = "times"
    scoped: bool = False


@dataclass(frozen=True)
class Return:
    """Straight back, in one move, to the start (``target`` None) or to where the drone was after
    the task's step ``target`` (0-based)."""
    target: int | None = None


@dataclass(frozen=True)
class Retrace:
    """Back the way it came: the moves at step indexes ``moves`` (newest first), each flown
    negated, that is back to the point it started from; turns are not undone."""
    moves: tuple[int, ...]
    everything: bool = True  # the wording says "the way you came" (all moves) or "the last N moves"
    straight_back: bool = False  # one move, said "come straight back" (the move before it undone)


@dataclass(frozen=True)
class Bearing:
    """A straight horizontal move of ``distance`` m at ``bearing`` degrees: a compass bearing in the
    world frame (45 is north-east), clockwise from the nose in the body frame (45 is forward-right)."""
    frame: str
    bearing: int
    distance: float

    def body_offset(self) -> tuple[float, float, float]:
        """(forward, right, 0) metres; in the world frame read as (north, east, 0)."""
        angle = math.radians(self.bearing)
        return (self.distance * math.cos(angle), self.distance * math.sin(angle), 0.0)


@dataclass(frozen=True)
class Altitude:
    """Straight up or down to ``height`` m above home, or (``height`` None) back to the height the
    task began at. ``climb``: whether that is up from where the drone is (the wording says so)."""
    height: float | None
    climb: bool


@dataclass(frozen=True)
class Again:
    """The task's step ``index`` (0-based) flown once more, referred to by its position."""
    index: int


Step = TakeOff | Land | Turn | Move | Square | Offset | Shape | Repeat | Return | Retrace | Again | Altitude | Bearing
STRAIGHT_MOVES = (Move, Offset, Bearing)  # one straight move each, given by its body_offset()


@dataclass(frozen=True)
class TaskSpec:
    family: str      # "simple" or a square-pattern family
    complexity: str  # "simple-N" or Low/Medium/High/Very High
    steps: tuple[Step, ...]
    held_heading: float | None = None  # a fixed heading that the wording states once for a square
    forms: tuple[str, ...] = ()  # compositional forms the spec contains (tags for stats and tests)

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


def heading_after(steps) -> float:
    """The heading, in [0, 360), after flying ``steps`` from the plan's start heading (0)."""
    return wrap_heading(sum(t[3] for t in expected_transitions(tuple(steps))))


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
    x = y = 0.0
    out: list[list[float]] = []
    after: list[tuple[float, float, float]] = []  # the position after each top-level step

    def turn_to(heading: float) -> None:
        nonlocal yaw
        delta = wrap_delta(heading - yaw)
        if abs(delta) > NOISELESS_EPSILON:
            out.append([0.0, 0.0, 0.0, delta])
        yaw = wrap_heading(heading)

    def move(offset_body: tuple[float, float, float], frame: str) -> None:
        nonlocal x, y, z
        forward, right, up = offset_body
        dx, dy, dz = body_to_world(offset_body, yaw) if frame == "body" else (forward, right, -up)
        out.append([dx, dy, dz, 0.0])
        x, y, z = x + dx, y + dy, z + dz

    def go_to(point: tuple[float, float, float]) -> None:
        nonlocal x, y, z
        delta = [point[0] - x, point[1] - y, point[2] - z]
        if any(abs(v) > NOISELESS_EPSILON for v in delta):
            out.append([*delta, 0.0])
        x, y, z = point

    def before(index: int) -> tuple[float, float, float]:
        return after[index - 1] if index else (0.0, 0.0, START_Z_M)

    def fly(step: Step) -> None:
        nonlocal z
        if isinstance(step, Turn):
            turn_to(step.to if step.to is not None else yaw + step.by)
        elif isinstance(step, STRAIGHT_MOVES):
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
        elif isinstance(step, Shape):
            if step.heading == "turn":
                for i, length in enumerate(step.lengths):
                    if i:
                        turn_to(yaw + step.exterior * step.sense)
                    move((float(length), 0.0, 0.0), "body")
            elif step.along_body_axes:
                for offset in step.body_offsets():
                    move(offset, "body")
            else:
                for (north, east), heading in zip(step.leg_offsets(), step.leg_headings()):
                    if heading is not None:
                        turn_to(heading)
                    move((north, east, 0.0), "world")
        elif isinstance(step, Repeat):
            for _ in range(step.times):
                for inner in step.body:
                    fly(inner)
        elif isinstance(step, Again):
            fly(steps[step.index])
        elif isinstance(step, Return):
            go_to(before(0) if step.target is None else after[step.target])
        elif isinstance(step, Retrace):
            for index in step.moves:
                go_to(before(index))
        elif isinstance(step, Altitude):
            go_to((x, y, before(0)[2] if step.height is None else GROUND_Z_M - step.height))
        elif isinstance(step, Land):
            out.append([0.0, 0.0, GROUND_Z_M - z, 0.0])
            z = GROUND_Z_M

    for step in steps:
        fly(step)
        after.append((x, y, z))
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
    # share of the square families' world squares said as operators say them, each square by its
    # own sense and first leg or its legs (Square.spelled), a second square then sometimes of
    # another size; at 0 no draw is made for it, so the tasks are those drawn before it existed
    operator_squares: float = 0.0
    # compositional tasks (drawn only where SynthConfig.compositional_share > 0): a sequence of
    # top-level steps, each of a kind drawn independently
    composition_steps: dict[int, float] = field(default_factory=lambda: {
        1: 0.08, 2: 0.15, 3: 0.16, 4: 0.15, 5: 0.13, 6: 0.12, 7: 0.11, 8: 0.1})
    composition_kinds: dict[str, float] = field(default_factory=lambda: {
        "body": 0.12, "world": 0.12, "vertical": 0.08, "diagonal-2-axis": 0.08, "diagonal-3-axis": 0.05,
        "slanted": 0.07, "turn": 0.1, "heading": 0.08, "shape": 0.1, "repetition": 0.07,
        "return-direct": 0.035, "return-point": 0.025, "retrace": 0.04, "reference": 0.03})
    composition_shapes: dict[str, float] = field(default_factory=lambda: {
        "square": 0.15, "rectangle": 0.3, "triangle": 0.2, "polygon": 0.15, "zigzag": 0.2})
    composition_heading_rules: tuple[str, ...] = ("held", "travel", "tail", "inward", "outward")
    composition_turn_step_deg: int = 15
    composition_body_shapes: float = 0.25  # share of closed shapes flown by turning at each corner
    composition_takeoff: float = 0.2
    composition_land: float = 0.12
    slant_angles_deg: tuple[int, ...] = (15, 20, 30, 45, 60)
    zigzag_angles_deg: tuple[int, ...] = (30, 45, 60)
    polygon_sides: tuple[int, ...] = (5, 6, 8)
    repeat_times: tuple[int, ...] = (2, 3, 4)
    # the repeated group's parts, by weight: "move", "turn-move", "move-turn", "move-move",
    # "move-move-move", up to four parts, where "heading" is a compass heading ("face east, go forward
    # 6 m, face north, go forward 6 m"); empty draws the groups drawn before these were configurable
    # (mostly one move or a turn then a move)
    repeat_bodies: dict[str, float] = field(default_factory=dict)
    # share of a compositional task's single moves (body, world, vertical) whose distance is drawn
    # from WIDE_DISTANCES_M, halves and distances beyond 12 m, rather than from distance_m; at 0 no
    # draw is made for it, so the tasks are those drawn before it existed
    wide_distances: float = 0.0
    # heights above home that the "altitude" kind ("climb to 18 m") goes to, whole metres
    altitude_m: tuple[int, int] = (2, 25)
    # share of world-frame equal-sided shapes (square, triangle, polygon) whose first leg runs on an
    # intercardinal bearing ("a diamond whose first leg runs north-east"); at 0 no draw is made for it
    shape_diagonal_starts: float = 0.0
    # equal-sided shapes off the axes compute each leg's bearing in the program (Shape.computed)
    # instead of listing it; draws nothing
    computed_bearings: bool = False
    # share of squares and rectangles flown without turning along the drone's own axes or in the
    # vertical plane (Shape frames "body" with heading "held", and "vertical"); at 0 no draw is made
    plane_shapes: float = 0.0


# Distances operators give that distance_m (whole metres, 2 to 12 in the moves mixes) leaves out.
WIDE_DISTANCES_M = (0.5, 1, 1.5, 2.5, 3.5, 4.5, 13, 14, 15, 16, 18, 20, 25)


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

    def _other_distance(self, than: int) -> int:
        """A whole distance of ``distance_m`` other than ``than`` (a rectangle's second side)."""
        low, high = self.config.distance_m
        return self.rng.choice([d for d in range(low, high + 1) if d != than])

    def move_distance(self) -> float:
        """A single move's distance: ``distance`` or, with ``wide_distances`` probability, a wide one."""
        if self.config.wide_distances and self.rng.random() < self.config.wide_distances:
            return self.rng.choice(WIDE_DISTANCES_M)
        return self.distance()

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
                if abs(wrap_delta(target - yaw)) < NOISELESS_EPSILON:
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
        if self.config.operator_squares and rng.random() < self.config.operator_squares:
            steps = self._spelled(steps, family)
        return TaskSpec(family, COMPLEXITY[family], tuple(steps), held)

    def _spelled(self, steps: list[Step], family: str) -> list[Step]:
        """The world squares said by their own sense and first leg; a second square that is not the
        first again may be another size (a figure-8's squares touch at a corner, so not there)."""
        out, squares = [], 0
        for step in steps:
            if isinstance(step, Square) and step.frame == "world" and step.relation != "repeat":
                squares += 1
                side = step.side
                if squares == 2 and family != "figure-8" and self.rng.random() < 0.3:
                    side = self._other_distance(step.side)
                step = replace(step, spelled=True, side=side, compass_words=True)
            out.append(step)
        return out

    # compositional tasks ------------------------------------------------------------------------
    def compositional(self) -> TaskSpec:
        """A sequence of 1-8 top-level steps, each of a kind drawn on its own."""
        rng, config = self.rng, self.config
        count = int(self._weighted(config.composition_steps))
        steps: list[Step] = []
        tags: set[str] = {f"steps-{count}"}
        if count >= 2 and rng.random() < config.composition_takeoff:
            steps.append(TakeOff())
            tags.add("takeoff")
        land = count >= 2 and rng.random() < config.composition_land
        tries = 0
        while len(steps) < count - land and tries < 200:
            tries += 1
            kind = self._weighted(config.composition_kinds)
            step = self._composition_step(kind, steps)
            if step is None:
                continue
            steps.append(step)
            tags.add(kind)
            if isinstance(step, Shape):
                tags.add({"polygon": "polygon", "zigzag": "zig-zag"}.get(step.kind, step.kind))
                tags.add(f"heading-{step.heading}")
            if isinstance(step, Repeat):
                tags.add(f"repetition-{step.wording}")
        if land:
            steps.append(Land())
            tags.add("land")
        return TaskSpec("compositional", f"steps-{len(steps)}", tuple(steps), forms=tuple(sorted(tags)))

    def _signed_distance(self) -> int:
        return self.distance() * self.rng.choice((1, -1))

    def _composition_step(self, kind: str, steps: list[Step]) -> Step | None:
        rng, config = self.rng, self.config
        horizontal = ("forward", "backward", "left", "right")
        if kind in ("body", "world"):
            return Move(kind, rng.choice(horizontal), self.move_distance(),
                        compass_words=kind == "world" and rng.random() < 0.7)
        if kind == "vertical":
            return Move("world", rng.choice(("up", "down")), self.move_distance(), frame_stated=False)
        if kind == "diagonal-2-axis":
            frame = rng.choice(("world", "body"))
            if rng.random() < 0.6:
                return Offset(frame, self._signed_distance(), self._signed_distance(), 0)
            if rng.random() < 0.5:
                return Offset(frame, self._signed_distance(), 0, self._signed_distance())
            return Offset(frame, 0, self._signed_distance(), self._signed_distance())
        if kind == "diagonal-3-axis":
            return Offset(rng.choice(("world", "body")), self._signed_distance(), self._signed_distance(),
                          self._signed_distance())
        if kind == "slanted":
            frame = rng.choice(("world", "body"))
            return Move(frame, rng.choice(horizontal), self.distance(), vertical=rng.choice(("up", "down")),
                        angle=rng.choice(config.slant_angles_deg), compass_words=frame == "world")
        if kind == "turn":
            step = config.composition_turn_step_deg
            return Turn(by=rng.randint(1, 180 // step) * step * rng.choice((1, -1)))
        if kind == "heading":
            heading = float(rng.randrange(8) * 45 if rng.random() < 0.3 else rng.randrange(4) * 90)
            if abs(wrap_delta(heading - heading_after(steps))) < NOISELESS_EPSILON:
                return None
            return Turn(to=heading, as_heading_number=rng.random() < 0.2)
        if kind == "shape":
            return self._shape()
        if kind == "repetition":
            return self._repeat()
        if kind == "return-direct":
            return Return() if self._away(steps, (0.0, 0.0, 0.0)) else None
        if kind == "return-point":
            here = self._position(steps)
            candidates = [i for i, s in enumerate(steps[:-1]) if not isinstance(s, (TakeOff, Turn))
                          and math.dist(self._position(steps[:i + 1]), here) > 1.0]
            return Return(rng.choice(candidates)) if candidates else None
        if kind == "retrace":
            return self._retrace(steps)
        if kind == "retrace-one":
            last = len(steps) - 1
            return Retrace((last,), everything=False, straight_back=True) \
                if steps and isinstance(steps[last], STRAIGHT_MOVES) else None
        if kind == "return-heading":
            return Turn(to=0.0, back="start") if abs(wrap_delta(heading_after(steps))) > NOISELESS_EPSILON else None
        if kind == "face-back":
            return self._face_back(steps)
        if kind == "diagonal-bearing":  # "north-east 10 m", "forward-left 6 m"
            return Bearing(rng.choice(("world", "body")), rng.choice((45, 135, 225, 315)), self.move_distance())
        if kind == "altitude":
            here = self._height(steps)
            low, high = config.altitude_m
            height = rng.choice([h for h in range(low, high + 1) if abs(h - here) >= 1])
            return Altitude(height, climb=height > here)
        if kind == "altitude-back":  # a take-off or a landing leaves "the height you began at" unclear
            here, start = self._height(steps), GROUND_Z_M - START_Z_M
            if abs(here - start) < 1 or any(isinstance(s, (TakeOff, Land)) for s in steps):
                return None
            return Altitude(None, climb=start > here)
        if kind == "reference":
            candidates = [i for i, s in enumerate(steps) if isinstance(s, (Move, Offset))
                          or (isinstance(s, Turn) and s.by is not None)]
            return Again(rng.choice(candidates)) if candidates else None
        raise ValueError(f"unknown composition kind {kind!r}")

    def _shape(self) -> Shape:
        rng, config = self.rng, self.config
        kind = self._weighted(config.composition_shapes)
        start = float(rng.randrange(4) * 90)
        sense = rng.choice((1, -1))
        if kind == "zigzag":
            return Shape("zigzag", (self.distance(),) * rng.randint(3, 6), start, sense,
                         rng.choice(("held", "travel", "tail")), angle=rng.choice(config.zigzag_angles_deg))
        if kind == "rectangle":
            width = self.distance()
            height = self._other_distance(width)
            lengths = (width, height, width, height)
        else:
            sides = rng.choice(config.polygon_sides) if kind == "polygon" else SHAPE_SIDES[kind]
            lengths = (self.distance(),) * sides
        if kind in ("square", "rectangle") and config.plane_shapes and rng.random() < config.plane_shapes:
            frame = rng.choice(("body", "vertical"))
            if frame == "vertical":  # up before down: a first leg down could take it under its start
                start, sense = rng.choice(((90.0, 1), (90.0, -1), (0.0, 1), (180.0, -1)))
            return Shape(kind, lengths, start, sense, "held", frame=frame)
        if rng.random() < config.composition_body_shapes:
            return Shape(kind, lengths, 0.0, sense, "turn", frame="body")
        if kind != "rectangle" and config.shape_diagonal_starts and rng.random() < config.shape_diagonal_starts:
            start += 45.0
        return Shape(kind, lengths, start, sense, rng.choice(config.composition_heading_rules),
                     computed=config.computed_bearings and kind != "rectangle")

    def _repeat(self) -> Repeat:
        rng = self.rng
        if self.config.repeat_bodies:
            parts = self._weighted(self.config.repeat_bodies).split("-")
            body: list[Step] = []
            for index, part in enumerate(parts):
                body.append(self._body_heading(body) if part == "heading" else self._composition_step(
                    "turn" if part == "turn" else rng.choice(("body", "world", "vertical", "diagonal-2-axis")
                                                             if index == 0 else ("body", "world", "vertical")), []))
        else:
            body = [self._composition_step(rng.choice(("body", "world", "vertical", "diagonal-2-axis")), [])]
            if rng.random() < 0.35:
                body.insert(0, self._composition_step("turn", []))
            elif rng.random() < 0.15:
                body.append(self._composition_step(rng.choice(("body", "world", "vertical")), []))
        times = rng.choice(self.config.repeat_times)
        wording = rng.choice(("times", "twice", "again")) if times == 2 else rng.choice(("times", "times", "again"))
        return Repeat(tuple(body), times, wording, scoped=bool(self.config.repeat_bodies))

    def _body_heading(self, body: list[Step]) -> Turn:
        """A compass heading for a repeated group, other than the group's heading before it."""
        before = [s.to for s in body if isinstance(s, Turn) and s.to is not None]
        return Turn(to=self.rng.choice([h for h in (0.0, 90.0, 180.0, 270.0) if not before or h != before[-1]]))

    def _retrace(self, steps: list[Step]) -> Retrace | None:
        """The newest run of plain moves (turns may sit among them) flown back, newest first."""
        moves: list[int] = []
        index = len(steps) - 1
        while index >= 0 and isinstance(steps[index], (*STRAIGHT_MOVES, Turn)):
            if not isinstance(steps[index], Turn):
                moves.append(index)
            index -= 1
        if not moves:
            return None
        everything = all(isinstance(s, TakeOff) for s in steps[:index + 1])
        if not everything or (len(moves) > 1 and self.rng.random() < 0.3):
            moves = moves[:self.rng.randint(1, len(moves))]
            everything = everything and len(moves) == len([s for s in steps if isinstance(s, STRAIGHT_MOVES)])
        return Retrace(tuple(moves), everything)

    def _face_back(self, steps: list[Step]) -> Turn | None:
        """The turn that faces back along the horizontal move just flown: a compass heading after a
        world move, a relative turn after a body move (none after a move backward, which already
        faces that way)."""
        move = steps[-1] if steps else None
        if not isinstance(move, Move) or move.angle is not None or move.direction in ("up", "down", "backward"):
            return None
        if move.frame == "body":
            return Turn(by={"forward": 180.0, "left": 90.0, "right": -90.0}[move.direction], back="came")
        heading = wrap_heading(HEADINGS[move.direction] + 180)
        if abs(wrap_delta(heading - heading_after(steps))) < NOISELESS_EPSILON:
            return None
        return Turn(to=heading, back="came")

    @staticmethod
    def _position(steps) -> tuple[float, float, float]:
        transitions = expected_transitions(tuple(steps))
        return tuple(sum(t[i] for t in transitions) for i in range(3))

    def _height(self, steps) -> float:
        """Metres above home after ``steps``."""
        return GROUND_Z_M - START_Z_M - self._position(steps)[2]

    def _away(self, steps, point) -> bool:
        return math.dist(self._position(steps), point) > 1.0
