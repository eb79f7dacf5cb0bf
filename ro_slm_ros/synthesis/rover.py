"""Rover synthesis (issue 18): compositional ``gv`` tasks, their expected transitions by plain
geometry, verified programs and operator wordings.

A task is a sequence of independently drawn steps: body moves (forward, back, sideways slides, two
axes at once), world moves (compass directions and diagonals on the odom axes), relative turns and
compass headings, shapes (squares, rectangles, triangles and other polygons, turning at the
corners or holding the heading and sliding; zig-zags), repetitions ("three times", "again"),
detours around an obstacle spelled out as moves, and returns to the start. The geometry below
follows the rover contract (odom ENU, yaw counter-clockwise from east, start at the origin facing
east) and is independent of the compiler, so running the compiled program on the shadow rover is a
real check. ``synthesis/run.py`` deduplicates, decontaminates and splits the pairs as it does the
drone's.
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass, field, replace

from ..contract import NOISELESS_EPSILON, wrap_delta
from ..profiles import ROVER
from ..rover_contract import body_to_odom
from .language import NUMBER_WORDS, capitalise
from .programs import Verification, verify

COMPASS = {"east": 0.0, "north": 90.0, "west": 180.0, "south": -90.0,
           "north-east": 45.0, "north-west": 135.0, "south-west": -135.0, "south-east": -45.0}
CARDINAL = ("east", "north", "west", "south")
POLYGONS = {3: "triangle", 4: "square", 5: "pentagon", 6: "hexagon", 8: "octagon"}
GEOFENCE_M = 8.0  # inside the default rover geofence (10 m), with a margin
MAX_PATH_M = 60.0
MAX_ACTIONS = 30


def _r(value: float) -> float:
    value = round(value, 3)
    return 0.0 if value == 0 else value


@dataclass(frozen=True)
class Drive:
    """A straight move: body frame (forward, left) or world frame (east, north), metres."""
    frame: str
    a: float
    b: float
    compass: str | None = None  # a world diagonal worded by its compass point, ``distance`` along it
    distance: float | None = None


@dataclass(frozen=True)
class Turn:
    by: float | None = None  # relative, counter-clockwise (left) positive
    to: str | None = None    # a compass heading


@dataclass(frozen=True)
class Shape:
    """A closed polygon (``sides`` are its leg lengths) or a zig-zag (``sides`` = (forward, sideways)).

    ``sense`` +1 goes counter-clockwise (left turns), -1 clockwise. ``slide`` keeps the heading and
    drives each leg sideways or backwards as needed instead of turning at the corners; a turning
    shape turns after every leg, the last one included, so it ends facing as it started. ``look``
    (turning shapes only): at each corner, before turning for the next leg, turn ``look`` degrees
    to look and turn back.
    """
    kind: str
    sides: tuple[float, ...]
    sense: int
    slide: bool = False
    legs: int = 0  # zig-zag legs
    look: float = 0.0

    def corner_turns(self, after: float) -> list[float]:
        """The turns at a corner whose turn for the next leg is ``after``: the look and back first."""
        return ([self.look, -self.look] if self.look else []) + [after]


@dataclass(frozen=True)
class Course:
    """A shape on the odom axes: ``legs`` are (compass heading, length), driven holding the heading
    (``rule`` "hold": straight world moves) or facing each leg before driving it (``rule`` "travel";
    no turn where the rover already faces that way). ``name`` (square, rectangle, triangle, hexagon,
    zigzag, figure-8) and ``sense`` only steer the wording."""
    name: str
    legs: tuple[tuple[float, float], ...]
    rule: str
    sense: int = 1


@dataclass(frozen=True)
class Repeat:
    steps: tuple
    times: int
    again: bool = False  # worded as "... then do it again" (times 2), or "... and repeat that twice more"


@dataclass(frozen=True)
class Return:
    heading: bool = False  # also turn back to the start heading
    position: bool = True  # False: only turn back to the start heading


@dataclass(frozen=True)
class Retrace:
    """The last ``moves`` moves undone, newest first (the sampler puts it only after moves with no
    turn between them: body moves, and compass moves with ``world_retrace``); ``moves`` 1 is "come
    straight back" or "undo". ``to_start``:
    they are all the moves so far, so the retrace ends where the rover started."""
    moves: int
    to_start: bool = False


@dataclass(frozen=True)
class FaceBack:
    """Turn to face opposite the direction of the last move ("face the way you came")."""


@dataclass(frozen=True)
class Detour:
    """Around an obstacle ahead: slide ``offset`` to one side (``side`` +1 left), drive ``length``
    forward, slide back; with ``turns``, turn 90 degrees towards the side and drive instead of
    sliding, and turn back to the first heading at the end. ``obstacles`` 2 (sliding only): weave
    past two in a row, sliding across by twice the offset between them and back at the end."""
    side: int
    offset: float
    length: float
    turns: bool = False
    obstacles: int = 1

    def slides(self) -> list[tuple[float, float]]:
        """The sliding detour's body moves (forward, left)."""
        out = [(0.0, self.side * self.offset), (self.length, 0.0)]
        for _ in range(self.obstacles - 1):
            out += [(0.0, -2 * self.side * self.offset), (self.length, 0.0)]
        sign = -1 if self.obstacles % 2 else 1
        return out + [(0.0, sign * self.side * self.offset)]


@dataclass(frozen=True)
class Waypoints:
    """Straight moves to points given in odom metres from the start (east, north), one after another."""
    points: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Inspect:
    """``stops`` inspection stops ``spacing`` apart straight ahead: at each, turn ``by`` degrees to
    look and turn back before going on."""
    stops: int
    spacing: float
    by: float


@dataclass(frozen=True)
class Scaled:
    """A body move, an optional turn, then a forward move (or, with no turn, the same move) whose
    length the operator gives as a multiple of the first ("then drive double that distance")."""
    first: Drive
    turn: Turn | None
    factor: float

    @property
    def second(self) -> Drive:
        if self.turn is None:
            return Drive("body", _r(self.first.a * self.factor), _r(self.first.b * self.factor))
        return Drive("body", _r(max(abs(self.first.a), abs(self.first.b)) * self.factor), 0.0)


Step = Drive | Turn | Shape | Course | Repeat | Return | Retrace | FaceBack | Detour | Waypoints | Inspect | Scaled
# The course rules other than "hold": the heading each leg is driven at (from the leg's compass
# heading and the course's sense) and the body move along the leg at that heading.
COURSE_RULES = {"travel": (lambda h, s: h, lambda length, s: (length, 0.0)),
                "tail": (lambda h, s: h + 180, lambda length, s: (-length, 0.0)),
                "inward": (lambda h, s: h + 90 * s, lambda length, s: (0.0, -s * length)),
                "outward": (lambda h, s: h - 90 * s, lambda length, s: (0.0, s * length))}


def course_legs(headings: list[float], lengths: list[float]) -> tuple[tuple[float, float], ...]:
    return tuple((wrap_delta(h), length) for h, length in zip(headings, lengths))


def face_back_heading(dx: float, dy: float) -> float:
    """The heading opposite a move (dx, dy), as the program writes it (3 decimals)."""
    return _r(wrap_delta(math.degrees(math.atan2(-_r(dy), -_r(dx)))))


def _world_offset(heading: float, length: float) -> tuple[float, float]:
    """A leg along ``heading`` in odom metres, as the program writes it (3 decimals)."""
    dx, dy = body_to_odom(length, 0.0, heading)
    return _r(dx), _r(dy)


def shape_legs(shape: Shape) -> list[tuple[float, float, float]]:
    """(forward, left, turn after) of each leg, in the body frame at the shape's start heading for a
    sliding shape, at the heading of each leg for a turning one."""
    if shape.kind == "zigzag":
        forward, sideways = shape.sides
        return [(forward, _r(shape.sense * sideways * (1 if i % 2 == 0 else -1)), 0.0) for i in range(shape.legs)]
    exterior = 360.0 / len(shape.sides)
    if not shape.slide:
        return [(side, 0.0, shape.sense * exterior) for side in shape.sides]
    legs = []
    for i, side in enumerate(shape.sides):
        angle = math.radians(shape.sense * exterior * i)
        legs.append((_r(side * math.cos(angle)), _r(side * math.sin(angle)), 0.0))
    return legs


def expand(steps: tuple[Step, ...]) -> list[Step]:
    """Repetitions unrolled; everything else as it is."""
    out: list[Step] = []
    for step in steps:
        if isinstance(step, Repeat):
            for _ in range(step.times):
                out += expand(step.steps)
        else:
            out.append(step)
    return out


def plan(steps: tuple[Step, ...]) -> list[list[float]]:
    """Expected transitions ``[dx, dy, 0, dyaw]`` from the rover start (origin, facing east)."""
    x = y = yaw = 0.0
    actions: list[list[float]] = []
    moves: list[tuple[float, float]] = []

    def move(dx: float, dy: float) -> None:
        nonlocal x, y
        x, y = x + dx, y + dy
        actions.append([_r(dx), _r(dy), 0.0, 0.0])
        moves.append((dx, dy))

    def body(forward: float, left: float) -> None:
        move(*body_to_odom(forward, left, yaw))

    def turn(delta: float) -> None:
        nonlocal yaw
        delta = wrap_delta(delta)
        if abs(delta) > NOISELESS_EPSILON:
            yaw += delta
            actions.append([0.0, 0.0, 0.0, _r(delta)])

    for step in expand(steps):
        if isinstance(step, Drive):
            body(step.a, step.b) if step.frame == "body" else move(step.a, step.b)
        elif isinstance(step, Turn):
            turn(step.by if step.by is not None else COMPASS[step.to] - yaw)
        elif isinstance(step, Shape):
            for forward, left, after in shape_legs(step):
                body(forward, left)
                for delta in step.corner_turns(after):
                    turn(delta)
        elif isinstance(step, Course):
            for heading, length in step.legs:
                if step.rule == "hold":
                    move(*_world_offset(heading, length))
                else:
                    face, along = COURSE_RULES[step.rule]
                    turn(face(heading, step.sense) - yaw)
                    body(*along(length, step.sense))
        elif isinstance(step, Retrace):
            for dx, dy in moves[-step.moves:][::-1]:
                move(-dx, -dy)
        elif isinstance(step, FaceBack):
            turn(face_back_heading(*moves[-1]) - yaw)
        elif isinstance(step, Detour) and step.turns:
            for delta, forward in ((90, step.offset), (-90, step.length), (-90, step.offset)):
                turn(step.side * delta)
                body(forward, 0.0)
            turn(step.side * 90)
        elif isinstance(step, Detour):
            for forward, left in step.slides():
                body(forward, left)
        elif isinstance(step, Return):
            if step.position:
                move(-x, -y)
            if step.heading or not step.position:
                turn(-yaw)
        elif isinstance(step, Waypoints):
            for px, py in step.points:
                move(px - x, py - y)
        elif isinstance(step, Inspect):
            for _ in range(step.stops):
                body(step.spacing, 0.0)
                turn(step.by)
                turn(-step.by)
        elif isinstance(step, Scaled):
            body(step.first.a, step.first.b)
            if step.turn is not None:
                turn(step.turn.by)
            body(step.second.a, step.second.b)
    return actions


@dataclass(frozen=True)
class RoverSpec:
    family: str
    complexity: str
    steps: tuple[Step, ...]
    forms: tuple[str, ...] = ()

    @property
    def transitions(self) -> list[list[float]]:
        return plan(self.steps)

    def plan_key(self) -> str:
        return repr([[round(v, 2) for v in t] for t in self.transitions])

    def rejection(self) -> str | None:
        """Why the plan is not drawn: outside the geofence, too long, or a move to nowhere."""
        x = y = path = 0.0
        for dx, dy, _, _ in self.transitions:
            x, y, path = x + dx, y + dy, path + math.hypot(dx, dy)
            if math.hypot(x, y) > GEOFENCE_M:
                return "outside the geofence"
        if path > MAX_PATH_M or len(self.transitions) > MAX_ACTIONS:
            return "too long"
        if any(isinstance(s, Return) for s in self.steps) and \
                any(math.hypot(a[0], a[1]) < 0.3 and not a[3] for a in self.transitions):
            return "a return from the start"
        return None


# ---------------------------------------------------------------- programs
def _num(value: float) -> str:
    value = _r(value)
    return str(int(value)) if value == int(value) else repr(value)


def _offset(base: str, amount: float) -> str:
    if abs(amount) < NOISELESS_EPSILON:
        return base
    return f"{base} {'+' if amount > 0 else '-'} {_num(abs(amount))}"


def _step_lines(step: Step) -> list[str]:
    if isinstance(step, Drive):
        if step.frame == "body":
            return [f"gv.move({_num(step.a)}, {_num(step.b)})"]
        return ["x, y, yaw = gv.get_pose()", f"gv.move_to({_offset('x', step.a)}, {_offset('y', step.b)})"]
    if isinstance(step, Turn):
        return [f"gv.turn({_num(step.by)})"] if step.by is not None else [f"gv.turn_to({_num(COMPASS[step.to])})"]
    if isinstance(step, Shape):
        legs = shape_legs(step)
        if step.slide or step.kind == "zigzag":
            table = ", ".join(f"({_num(f)}, {_num(left)})" for f, left, _ in legs)
            return [f"for forward, left in [{table}]:", "    gv.move(forward, left)"]
        turns = [f"    gv.turn({_num(delta)})" for delta in step.corner_turns(legs[0][2])]
        if len(set(step.sides)) == 1:
            return [f"for i in range({len(legs)}):", f"    gv.move({_num(step.sides[0])}, 0)", *turns]
        return [f"for side in [{', '.join(_num(s) for s in step.sides)}]:", "    gv.move(side, 0)", *turns]
    if isinstance(step, Course):
        if step.rule == "hold":
            table = ", ".join("({}, {})".format(*map(_num, _world_offset(h, length))) for h, length in step.legs)
            return [f"for dx, dy in [{table}]:", "    x, y, yaw = gv.get_pose()", "    gv.move_to(x + dx, y + dy)"]
        face, along = COURSE_RULES[step.rule]
        table = ", ".join(f"({_num(wrap_delta(face(h, step.sense)))}, {_num(length)})" for h, length in step.legs)
        forward, left = along(1, step.sense)
        move = {(1, 0): "length, 0", (-1, 0): "-length, 0", (0, 1): "0, length", (0, -1): "0, -length"}[(forward, left)]
        return [f"for heading, length in [{table}]:", "    gv.turn_to(heading)", f"    gv.move({move})"]
    if isinstance(step, Detour) and step.turns:
        turn = _num(90 * step.side)
        back = _num(-90 * step.side)
        return [f"gv.turn({turn})", f"gv.move({_num(step.offset)}, 0)", f"gv.turn({back})",
                f"gv.move({_num(step.length)}, 0)", f"gv.turn({back})", f"gv.move({_num(step.offset)}, 0)",
                f"gv.turn({turn})"]
    if isinstance(step, Detour):
        return [f"gv.move({_num(forward)}, {_num(left)})" for forward, left in step.slides()]
    if isinstance(step, Repeat):
        return [f"for i in range({step.times}):"] + ["    " + line for s in step.steps for line in _step_lines(s)]
    if isinstance(step, Waypoints):
        return [f"gv.move_to({_offset('x0', px)}, {_offset('y0', py)})" for px, py in step.points]
    if isinstance(step, Inspect):
        return [f"for i in range({step.stops}):", f"    gv.move({_num(step.spacing)}, 0)",
                f"    gv.turn({_num(step.by)})", f"    gv.turn({_num(-step.by)})"]
    if isinstance(step, Scaled):
        return _step_lines(step.first) + (_step_lines(step.turn) if step.turn else []) + _step_lines(step.second)
    if isinstance(step, Return):
        return (["gv.move_to(x0, y0)"] if step.position else []) + \
            (["gv.turn_to(yaw0)"] if step.heading or not step.position else [])
    raise TypeError(f"not a rover step: {step!r}")


def _program_lines(steps: tuple[Step, ...]) -> list[str]:
    """Retrace and face-back need the moves before them, so they are written from those steps."""
    lines: list[str] = []
    for index, step in enumerate(steps):
        if isinstance(step, Retrace):
            undone = [s for s in steps[:index] if isinstance(s, Drive)][-step.moves:][::-1]
            for s in undone:
                lines += _step_lines(Drive(s.frame, -s.a, -s.b))
        elif isinstance(step, FaceBack):
            lines.append(f"gv.turn_to({_num(face_back_heading(*plan(steps[:index])[-1][:2]))})")
        else:
            lines += _step_lines(step)
    return lines


def compile_program(steps: tuple[Step, ...]) -> str:
    """The canonical rover program: the start pose read first where a return needs it, then one
    block per step (loops for shapes and repetitions)."""
    lines = ["x0, y0, yaw0 = gv.get_pose()"] if any(isinstance(s, (Return, Waypoints)) for s in steps) else []
    return "\n".join(lines + _program_lines(steps)) + "\n"


def verified_program(spec: RoverSpec) -> tuple[str, Verification]:
    source = compile_program(spec.steps)
    return source, verify(source, spec.transitions, profile=ROVER)


# ---------------------------------------------------------------- sampling
@dataclass
class RoverSamplerConfig:
    steps: dict[int, float] = field(default_factory=lambda: {1: 0.22, 2: 0.22, 3: 0.2, 4: 0.14, 5: 0.12, 6: 0.1})
    kinds: dict[str, float] = field(default_factory=lambda: {
        "body": 0.26, "world": 0.13, "turn": 0.14, "face": 0.07, "shape": 0.09, "course": 0.12, "repeat": 0.08,
        "detour": 0.05, "return": 0.06})
    distances_m: tuple[float, ...] = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0)
    turns_deg: tuple[float, ...] = (45.0, 90.0, 90.0, 135.0, 180.0)
    # what a repeated group is drawn from ("world" adds compass moves) and how many laps a
    # repeated shape makes; the defaults draw what was drawn before these were settings
    repeat_kinds: tuple[str, ...] = ("body", "body", "turn")
    lap_counts: tuple[int, ...] = (2,)
    laps: float = 0.2  # the share of repeated groups that are laps of a shape or a course
    # from here on, each default draws nothing: a retrace of compass moves as well as body moves;
    # the share of sliding detours that weave past two obstacles; the share of turning polygons
    # that look aside and back at each corner
    world_retrace: bool = False
    weaves: float = 0.0
    corner_looks: float = 0.0
    # the share of repeated groups (one step or two) said as done once and then again a number of
    # times ("..., and repeat that twice more"; wording revision 4)
    again_counts: float = 0.0


def _weighted(rng: random.Random, table: dict):
    keys = list(table)
    return rng.choices(keys, weights=[table[k] for k in keys])[0]


class RoverSampler:
    def __init__(self, config: RoverSamplerConfig, rng: random.Random):
        self.config = config
        self.rng = rng

    def distance(self, short: bool = False) -> float:
        choices = [d for d in self.config.distances_m if d <= 2.0] if short else self.config.distances_m
        return self.rng.choice(choices)

    def step(self, kind: str) -> Step:
        rng = self.rng
        if kind == "body":
            shape = rng.choice(("forward", "forward", "back", "left", "right", "two"))
            d = self.distance()
            if shape == "two":
                return Drive("body", rng.choice((1, -1)) * self.distance(), rng.choice((1, -1)) * self.distance(True))
            return Drive("body", *{"forward": (d, 0.0), "back": (-d, 0.0), "left": (0.0, d), "right": (0.0, -d)}[shape])
        if kind == "world":
            form = rng.choice(("cardinal", "cardinal", "two", "diagonal"))
            if form == "diagonal":
                point, d = rng.choice(("north-east", "north-west", "south-west", "south-east")), self.distance()
                heading = math.radians(COMPASS[point])
                return Drive("world", _r(d * math.cos(heading)), _r(d * math.sin(heading)), point, d)
            if form == "two":
                return Drive("world", rng.choice((1, -1)) * self.distance(), rng.choice((1, -1)) * self.distance())
            heading = math.radians(COMPASS[rng.choice(CARDINAL)])
            d = self.distance()
            return Drive("world", _r(d * math.cos(heading)), _r(d * math.sin(heading)))
        if kind == "turn":
            return Turn(by=rng.choice((1, -1)) * rng.choice(self.config.turns_deg))
        if kind == "face":
            return Turn(to=rng.choice(list(COMPASS)[:4] * 2 + list(COMPASS)[4:]))
        if kind == "shape":
            return self.shape()
        if kind == "course":
            return self.course()
        if kind == "repeat":
            if rng.random() < self.config.laps:
                laps = self.config.lap_counts
                return Repeat((self.shape() if rng.random() < 0.5 else self.course(laps=True),),
                              rng.choice(laps) if len(laps) > 1 else laps[0])
            inner = tuple(self.step(rng.choice(self.config.repeat_kinds)) for _ in range(rng.choice((1, 1, 2))))
            if len(inner) == 2 and all(isinstance(s, Turn) for s in inner):
                inner = (self.step("body"), inner[0])
            if self.config.again_counts:
                return Repeat(inner, rng.choice((2, 2, 3, 3, 4)), rng.random() < self.config.again_counts)
            again = len(inner) == 1 and rng.random() < 0.3
            return Repeat(inner, 2 if again else rng.choice((2, 2, 3, 3, 4)), again)
        if kind == "detour":
            detour = Detour(rng.choice((1, -1)), self.distance(True), rng.choice((2.0, 2.5, 3.0, 4.0)), rng.random() < 0.35)
            if not detour.turns and self.config.weaves and rng.random() < self.config.weaves:
                detour = replace(detour, length=rng.choice((1.5, 2.0, 2.5)), obstacles=2)
            return detour
        if kind == "return":
            roll = rng.random()
            return Return(heading=roll < 0.3) if roll < 0.85 else Return(position=False)
        if kind == "sweep":
            return self.sweep()
        if kind == "spiral":
            return self.spiral()
        if kind == "waypoints":
            return self.waypoints()
        if kind == "inspect":
            return Inspect(rng.choice((1, 2, 3, 3, 4)), rng.choice((1.0, 1.5, 2.0)),
                           rng.choice((1, -1)) * rng.choice((90.0, 90.0, 45.0, 135.0)))
        if kind == "scaled":
            return self.scaled()
        raise ValueError(kind)

    # mission kinds (drawn only where the config's ``kinds`` lists them): legs, counts or distances
    # that the operator leaves to be worked out
    def sweep(self) -> Course:
        """Lawnmower lanes: ``lanes`` runs of one length, alternating direction, a shift between them."""
        rng = self.rng
        length, spacing, lanes = rng.choice((2.0, 3.0, 4.0)), rng.choice((0.5, 1.0, 1.0)), rng.choice((3, 4, 5))
        first = rng.choice((0.0, 90.0, 180.0, -90.0))
        sense = rng.choice((1, -1))  # the shift goes to the left (+1) or right of the first lane
        shift = first + 90 * sense
        legs: list[tuple[float, float]] = []
        for lane in range(lanes):
            if lane:
                legs.append((shift, spacing))
            legs.append((first if lane % 2 == 0 else first + 180, length))
        headings, lengths = zip(*legs)
        return Course("sweep", course_legs(list(headings), list(lengths)), rng.choice(("hold", "travel")), sense)

    def spiral(self) -> Course:
        """An outward square spiral: each leg ``step`` longer than the one before, turning one way."""
        rng = self.rng
        start, step = rng.choice((0.5, 1.0)), rng.choice((0.5, 0.5, 1.0))
        count = rng.choice([n for n in (4, 5, 6, 7) if start + step * (n - 1) <= 4.0])
        first = rng.choice((0.0, 90.0, 180.0, -90.0))
        sense = rng.choice((1, -1))
        headings = [first + sense * 90 * i for i in range(count)]
        return Course("spiral", course_legs(headings, [start + step * i for i in range(count)]),
                      rng.choice(("hold", "hold", "travel")), sense)

    def waypoints(self) -> Waypoints:
        """2-4 points within 4 m of the start, each at least a metre from the one before."""
        rng = self.rng
        grid = [v / 2 for v in range(-8, 9) if v]
        points: list[tuple[float, float]] = []
        last = (0.0, 0.0)
        while len(points) < rng.choice((2, 3, 3, 4)):
            point = (rng.choice(grid), rng.choice(grid))
            if max(abs(point[0] - last[0]), abs(point[1] - last[1])) >= 1.0 and \
                    all(abs(point[i] - last[i]) <= 4.0 for i in (0, 1)):
                points.append(point)
                last = point
        return Waypoints(tuple(points))

    def scaled(self) -> Scaled:
        rng = self.rng
        factor = rng.choice((2.0, 2.0, 0.5, 1.0, 3.0))
        first = rng.choice([d for d in self.config.distances_m if 0.5 <= d * factor <= 4.0])
        direction = rng.choice(("forward", "forward", "back", "left", "right"))
        drive = Drive("body", *{"forward": (first, 0.0), "back": (-first, 0.0), "left": (0.0, first),
                                "right": (0.0, -first)}[direction])
        turn = Turn(by=rng.choice((1, -1)) * rng.choice((90.0, 90.0, 45.0, 180.0))) if rng.random() < 0.6 else None
        return Scaled(drive, turn, factor)

    def legs(self) -> list[Drive]:
        """Two or three compass legs in a row, each in a new direction ("go 2 m north, 1 m east")."""
        out, previous = [], None
        for _ in range(self.rng.choice((2, 2, 3))):
            previous = self.rng.choice([c for c in CARDINAL if c != previous])
            heading, d = math.radians(COMPASS[previous]), self.distance()
            out.append(Drive("world", _r(d * math.cos(heading)), _r(d * math.sin(heading))))
        return out

    def undo(self, steps: list[Step]) -> Step | None:
        """A retrace of the moves that end ``steps`` (body moves, with ``world_retrace`` compass moves
        too; no turn among them), or a face-back after a move; None where neither fits."""
        trailing = 0
        for step in reversed(steps):
            if not (isinstance(step, Drive) and (step.frame == "body" or self.config.world_retrace)):
                break
            trailing += 1
        if trailing and self.rng.random() < 0.7:
            if any(step.frame == "world" for step in steps[-trailing:]):
                # compass legs may have been said as one clause ("4 m east and then 1 m south"),
                # which "come straight back" would undo as a whole: all of them, then
                return Retrace(trailing, to_start=trailing == len(steps))
            moves = self.rng.randint(1, min(trailing, 3)) if self.rng.random() < 0.5 else trailing
            return Retrace(moves, to_start=moves == len(steps))
        if steps and isinstance(steps[-1], Drive):
            return FaceBack()
        return None

    def shape(self) -> Shape:
        rng = self.rng
        kind = rng.choice(("square", "square", "rectangle", "rectangle", "triangle", "polygon", "zigzag"))
        sense = rng.choice((1, -1))
        if kind == "zigzag":
            return Shape("zigzag", (self.distance(True), self.distance(True)), sense, legs=rng.choice((2, 3, 4, 5, 6)))
        if kind == "rectangle":
            a, b = rng.sample([d for d in self.config.distances_m if d >= 1.0], 2)
            return Shape("rectangle", (a, b, a, b), sense, rng.random() < 0.35)
        sides = {"square": 4, "triangle": 3, "polygon": rng.choice((5, 6, 8))}[kind]
        shape = Shape(POLYGONS[sides], (self.distance(),) * sides, sense, rng.random() < 0.35)
        if not shape.slide and self.config.corner_looks and rng.random() < self.config.corner_looks:
            shape = replace(shape, look=rng.choice((1, -1)) * rng.choice((45.0, 90.0, 90.0)))
        return shape

    def course(self, laps: bool = False) -> Course:
        rng = self.rng
        name = rng.choice(("square", "rectangle") if laps else
                          ("square", "square", "rectangle", "rectangle", "triangle", "hexagon", "zigzag", "figure-8"))
        rule = rng.choice(("hold", "hold", "travel", "travel", "tail", "inward", "outward"))
        sense = rng.choice((1, -1))
        start = rng.choice((0.0, 90.0, 180.0, -90.0) * 3 + (45.0, 135.0, -45.0, -135.0))
        if name == "zigzag":
            first = round(start / 90) * 90 + 45 * rng.choice((1, -1))
            rule = rule if rule in ("hold", "travel") else "travel"
            count = rng.choice((3, 4, 5, 6))
            headings = [first if i % 2 == 0 else first - 90 * sense for i in range(count)]
            return Course(name, course_legs(headings, [self.distance(True)] * count), rule, sense)
        if name == "figure-8":
            side = self.distance(True) if self.rng.random() < 0.7 else 2.5
            start = round(start / 90) * 90
            rule = rule if rule in ("hold", "travel") else "travel"
            second = start - 90 * sense
            headings = [start + sense * 90 * i for i in range(4)] + [second - sense * 90 * i for i in range(4)]
            return Course(name, course_legs(headings, [side] * 8), rule, sense)
        sides = {"square": 4, "rectangle": 4, "triangle": 3, "hexagon": 6}[name]
        headings = [start + sense * 360.0 / sides * i for i in range(sides)]
        if name == "rectangle":
            a, b = rng.sample([d for d in self.config.distances_m if d >= 1.0], 2)
            lengths = [a, b, a, b]
        else:
            lengths = [self.distance(name == "hexagon")] * sides
        return Course(name, course_legs(headings, lengths), rule, sense)

    def draw(self) -> RoverSpec:
        count = _weighted(self.rng, self.config.steps)
        kinds = [k for k in self.config.kinds if k != "return"]
        steps: list[Step] = []
        for index in range(count):
            last = index == count - 1
            kind = _weighted(self.rng, {k: self.config.kinds[k] for k in kinds}) if not (last and index and
                      self.rng.random() < 4 * self.config.kinds["return"]) else "return"
            if kind == "legs":
                steps += self.legs()
                continue
            step = self.step(kind)
            if isinstance(step, Turn) and step.to is not None and steps and isinstance(steps[-1], Turn):
                continue  # two turns in a row that a heading name could fold into one
            if isinstance(step, Return) and self.rng.random() < 0.5:
                step = self.undo(steps) or step
            steps.append(step)
        spec_steps = tuple(steps)
        actions = len(plan(spec_steps))
        forms = sorted({_form_of(s) for s in spec_steps} | ({"sequence"} if len(spec_steps) > 1 else set()))
        family = "rover-" + (_form_of(spec_steps[0]) if len(spec_steps) == 1 else "sequence")
        complexity = f"simple-{actions}" if actions <= 2 else \
            ("Low" if actions <= 6 else "Medium" if actions <= 10 else "High" if actions <= 16 else "Very High")
        return RoverSpec(family, complexity, spec_steps, tuple(forms))


def _form_of(step: Step) -> str:
    if isinstance(step, Drive):
        if step.frame == "world":
            return "world-diagonal" if step.compass or (step.a and step.b) else "world"
        return "body-diagonal" if step.a and step.b else "body"
    if isinstance(step, Turn):
        return "heading" if step.to else "turn"
    if isinstance(step, Shape):
        return step.kind if step.kind in ("zigzag", "rectangle") else "polygon" if step.kind != "square" else "square"
    if isinstance(step, Course):
        return step.name if step.name in ("figure-8", "sweep", "spiral") else f"course-{step.rule}"
    return {Repeat: "repetition", Return: "return", Retrace: "retrace", FaceBack: "face-back",
            Detour: "detour", Waypoints: "waypoints", Inspect: "inspect", Scaled: "scaled"}[type(step)]


# ---------------------------------------------------------------- wording
UNITS = ("m", " m", " meters", " metres")
TIMES = {2: "twice", 3: "three times", 4: "four times"}
BODY_VERBS = {"forward": (("drive {d} forward", "f1"), ("go forward {d}", "f2"), ("move ahead {d}", "f3"),
                          ("roll {d} straight ahead", "f4"), ("advance {d}", "f5"), ("drive forward by {d}", "f6"),
                          ("head forward {d}", "f7"), ("creep forward {d}", "f8"), ("go {d} ahead", "f9")),
              "back": (("back up {d}", "b1"), ("reverse {d}", "b2"), ("drive {d} backward", "b3"),
                       ("move back {d}", "b4"), ("go backwards {d}", "b5"), ("roll back {d}", "b6"),
                       ("reverse by {d}", "b7")),
              "left": (("slide {d} to the left", "l1"), ("strafe left {d}", "l2"), ("move sideways {d} to the left", "l3"),
                       ("shift left by {d}", "l4"), ("slide left {d} without turning", "l5"),
                       ("drive {d} to your left", "l6"), ("sidestep {d} left", "l7")),
              "right": (("slide {d} to the right", "r1"), ("strafe right {d}", "r2"),
                        ("move sideways {d} to the right", "r3"), ("shift right by {d}", "r4"),
                        ("slide right {d} without turning", "r5"), ("drive {d} to your right", "r6"),
                        ("sidestep {d} right", "r7"))}
TWO_AXIS_BODY = (("drive {f} {fd} and {s} to the {sd} at the same time", "t1"),
                 ("{fd} {f} and {sd} {s} in one go", "t5"), ("{f} {fd} and {s} {sd} as a single move", "t6"),
                 ("move diagonally, {f} {fd} and {s} {sd}", "t2"),
                 ("go {f} {fd} and {s} {sd} in one straight line", "t3"),
                 ("slide {s} {sd} while driving {f} {fd}", "t4"))
# no bare "left 2": in this register it reads as close to the turn "left 90"
TERSE_BODY_WORDS = {"forward": ("forward", "ahead", "fwd"), "back": ("back", "reverse"),
                    "left": ("strafe left", "slide left"), "right": ("strafe right", "slide right")}
WORLD_VERBS = (("drive {d} {c}", "w1"), ("head {d} {c}", "w2"), ("go {d} to the {c}", "w3"), ("move {d} {c}", "w4"),
               ("travel {d} {c}ward", "w5"), ("drive {c} for {d}", "w6"), ("go {c} {d}", "w7"))
TWO_AXIS_WORLD = (("go {a} {ca} and {b} {cb} at the same time", "u1"),
                  ("{a} {ca} and {b} {cb} in a single diagonal move", "u4"),
                  ("move {a} {ca} and {b} {cb} in one straight leg", "u2"),
                  ("drive diagonally: {a} {ca} and {b} {cb}", "u3"))
WORLD_FRAME = ("", "", "", " in the odom frame", " on the map axes", " in world coordinates")
BODY_FRAME = ("", "", "", "", " relative to the robot", " in the robot's own frame")
TURN_LEFT = (("turn left {a}", "tl1"), ("rotate {a} to the left", "tl2"), ("spin {a} counter-clockwise", "tl3"),
             ("turn {a} anticlockwise", "tl4"), ("pivot left by {a}", "tl5"), ("turn counterclockwise by {a}", "tl6"))
TURN_RIGHT = (("turn right {a}", "tr1"), ("rotate {a} to the right", "tr2"), ("spin {a} clockwise", "tr3"),
              ("turn clockwise by {a}", "tr4"), ("pivot right by {a}", "tr5"), ("rotate right {a}", "tr6"))
FACE = (("face {c}", "h1"), ("turn to face {c}", "h2"), ("rotate until you face {c}", "h3"),
        ("look {c}", "h6"), ("swing round to face {c}", "h7"), ("point {c}", "h8"),
        ("point the front towards the {c}", "h4"), ("turn so that you are facing {c}", "h5"))
RETURNS = (("come back to where you started", "z1"), ("return to the start", "z2"), ("go home", "z6"),
           ("head back home in a straight line", "z7"), ("return to your starting spot", "z8"),
           ("go back to your starting point", "z3"), ("drive straight back to the start position", "z4"),
           ("head back to where you began", "z5"))
RETURN_HEADING = (" and face the way you started", " and turn back to your original heading",
                  " and end facing your starting direction",
                  ", then face the direction you started in")
SENSE_WORDS = {1: (("turning left at each corner", "left"), ("counter-clockwise", "ccw"),
                   ("making left turns", "lefts"), ("anticlockwise, turning left at the corners", "anti")),
               -1: (("turning right at each corner", "right"), ("clockwise", "cw"), ("making right turns", "rights"),
                    ("clockwise, turning right at the corners", "clock"))}
HEADING_BACK = (("turn back to your original heading", "o1"), ("face the way you started", "o2"),
                ("rotate back to the heading you began with", "o3"), ("point the way you were facing at the start", "o4"))
RETRACE = {1: (("come straight back", "k1"), ("undo that move", "k2"), ("reverse that last move", "k3"),
               ("go back the way you came", "k4")),
           2: (("retrace your last two moves", "k5"), ("undo the last two moves, newest first", "k6")),
           3: (("retrace your last three moves", "k7"), ("undo the last three moves in reverse order", "k8"))}
RETRACE_ALL = (("retrace your path back to the start", "k9"), ("undo every move, newest first", "k10"),
               ("retrace all of those moves", "k11"))
FACE_BACK = (("face back the way you came", "q1"), ("turn to face where you came from", "q2"),
             ("look back along the way you came", "q3"))
# Revision 2's shorter rule words ("heading held", "nose leading").
COURSE_RULE_WORDS_ADDED = {
    "hold": (("heading held", "hh"), ("holding heading", "hg"), ("with no rotation at all", "nr")),
    "travel": (("nose leading", "nl"), ("facing along every side", "fa")),
    "tail": (("back end leading", "bl"),),
    "inward": (("nose to the middle", "nm"),),
    "outward": (("nose pointing out", "no"),)}
COURSE_RULE_WORDS = {
    "hold": (("without turning", "h"), ("keeping the heading", "k"), ("on the odom axes without rotating", "o"),
             ("sliding, never turning", "s")),
    "travel": (("facing the direction of travel on each leg", "t"), ("turning to face each leg before driving it", "f"),
               ("nose first along every side", "n"), ("always pointing where you are going", "p")),
    "tail": (("tail first", "tf"), ("driving backwards along each leg", "tb"), ("reversing along every side", "tr"),
             ("facing away from the direction of travel", "ta")),
    "inward": (("facing the centre", "ic"), ("looking into the middle of the shape", "im"),
               ("facing inward the whole way", "iw"), ("with the front towards the centre", "if")),
    "outward": (("facing outward", "oo"), ("looking away from the centre", "oa"),
                ("with your back to the middle", "ob"), ("facing out of the shape on every leg", "of")),
}
OPENERS = ("", "", "", "", "The aisle is clear. ", "Okay robot, ", "We're mapping the lab: ", "Inspection run: ",
           "Rover, ", "Next task. ", "The floor is dry, so ")
CLOSERS = ("", "", "", "", " Go easy on the turns.", " Thanks.", " Keep it slow near the shelves.", " That's all.")


class RoverWording:
    """Operator wordings of a rover spec, from independent parts; each call returns
    (text, form id, tags), the form id naming the wrapper, the ordering form and each clause's template."""

    TERSE_STEP = 0.8

    def __init__(self, rng: random.Random, revision: int = 1, terse_share: float = 0.0):
        """``revision`` 2 adds operator forms (revision 1 keeps the earlier datasets' texts): compass
        legs under one verb ("go 2 m north, 2 m east, then 1 m south") or as bare
        sentences ("North 1. East 3."), counts ("three rounds of: ...", "..., twice over"), short
        heading rules ("heading held", "nose leading"), fractions
        of a turn, "together" for two axes, and "your opening move / closing move" orders; revision 3
        also calls a square course on its corner a diamond; revision 4 says a group of two steps with
        its count after it ("...; do both twice") and "..., then the same again".

        ``terse_share``: the share of instructions spoken in the terse register, each a run of short
        sentences ("Forward 2. Pivot left 90. Pentagon, 2 m sides, left turns. Home."), each step in
        it said tersely with ``TERSE_STEP`` probability where it has a terse form; at 0 no draw is
        made for it, so the texts are those drawn before it."""
        self.rng = rng
        self.revision = revision
        self.terse_share = terse_share
        self._terse = False

    def _pick(self, base: tuple, added: tuple) -> tuple:
        """A choice among ``base``, and from revision 2 among ``added`` too."""
        return self.rng.choice(base + added if self.revision >= 2 else base)

    def number(self, value: float, terse: bool = False) -> str:
        rng = self.rng
        if terse and rng.random() < 0.5:
            return _num(value)
        if value == 0.5 and rng.random() < 0.3:
            return rng.choice(("half a metre", "half a meter", "50 cm", "fifty centimetres"))
        whole = int(value)
        if value == 1:
            return rng.choice(("1 m", "1m", "one metre", "one meter", "1 meter", "a metre"))
        if value == whole and whole in NUMBER_WORDS and rng.random() < 0.3:
            return f"{NUMBER_WORDS[whole]} {rng.choice(('metres', 'meters'))}"
        if value - whole == 0.5 and whole in NUMBER_WORDS and rng.random() < 0.25:
            return f"{NUMBER_WORDS[whole]} and a half {rng.choice(('metres', 'meters'))}"
        return f"{_num(value)}{rng.choice(UNITS)}"

    def _rotation(self, sense: int) -> str:
        """"clockwise", or one of its counter-clockwise words, for a shape's ``sense``."""
        return self.rng.choice(("counter-clockwise", "anticlockwise")) if sense > 0 else "clockwise"

    def angle(self, value: float) -> str:
        rng = self.rng
        value = abs(value)
        if int(value) in NUMBER_WORDS and rng.random() < 0.25:
            return f"{NUMBER_WORDS[int(value)]} degrees"
        return f"{_num(value)}{rng.choice((' degrees', ' degrees', '°', ' deg'))}"

    def clause(self, step: Step) -> tuple[str, str]:
        rng = self.rng
        if self._terse and rng.random() < self.TERSE_STEP and (terse := self._terse_clause(step)):
            return terse
        if isinstance(step, Drive):
            if step.frame == "body":
                if step.a and step.b:
                    text, form = self._pick(TWO_AXIS_BODY, (("{f} {fd} and {s} {sd} together", "t7"),
                                                            ("drive {fd} {f} and {sd} {s}, both at once", "t8")))
                    return text.format(f=self.number(abs(step.a)), fd="forward" if step.a > 0 else "back",
                                       s=self.number(abs(step.b)), sd="left" if step.b > 0 else "right") \
                        + rng.choice(BODY_FRAME), form
                direction = _body_direction(step)
                if rng.random() < 0.15:
                    word = rng.choice({"forward": ("ahead", "forward"), "back": ("back", "backwards"),
                                       "left": ("left", "slide left"), "right": ("right", "slide right")}[direction])
                    return f"{word} {self.number(abs(step.a or step.b), terse=True)}", "x" + direction[0]
                text, form = rng.choice(BODY_VERBS[direction])
                return text.format(d=self.number(abs(step.a or step.b))) + rng.choice(BODY_FRAME), form
            if step.compass:
                text, form = rng.choice(WORLD_VERBS[:4] + WORLD_VERBS[6:])
                return text.format(d=self.number(step.distance), c=step.compass) + rng.choice(WORLD_FRAME), form + "d"
            if step.a and step.b:
                parts = [(abs(step.b), "north" if step.b > 0 else "south"), (abs(step.a), "east" if step.a > 0 else "west")]
                rng.shuffle(parts)
                text, form = rng.choice(TWO_AXIS_WORLD)
                return text.format(a=self.number(parts[0][0]), ca=parts[0][1], b=self.number(parts[1][0]),
                                   cb=parts[1][1]) + rng.choice(WORLD_FRAME), form
            distance, compass = _leg_words(step)
            if rng.random() < 0.15:
                return f"{compass} {self.number(distance, terse=True)}", "xc"
            text, form = rng.choice(WORLD_VERBS)
            return text.format(d=self.number(distance), c=compass) + rng.choice(WORLD_FRAME), form
        if isinstance(step, Turn):
            if step.to is not None:
                text, form = rng.choice(FACE)
                return text.format(c=step.to), form
            if abs(step.by) == 180 and rng.random() < 0.4:
                return rng.choice((("turn around", "ta1"), ("do a U-turn", "ta2"), ("spin round to face the other way", "ta3")))
            if abs(step.by) in (90, 180) and rng.random() < 0.25:
                part = "a quarter turn" if abs(step.by) == 90 else "a half turn"
                return rng.choice(((f"make {part} to the {'left' if step.by > 0 else 'right'}", "tq1"),
                                   (f"rotate {'anticlockwise' if step.by > 0 else 'clockwise'} {part}", "tq2")))
            if self.revision >= 2 and abs(step.by) in (45, 180) and rng.random() < 0.25:
                side = "left" if step.by > 0 else "right"
                return rng.choice(((f"one eighth turn {side}", "te1"), (f"an eighth of a turn to the {side}", "te2"))
                                  if abs(step.by) == 45 else ((f"about-face to the {side}", "te3"),
                                                              (f"half turn to the {side}", "te4")))
            if rng.random() < 0.12 and not self._terse:  # beside terse slides, "left 90" says too little
                return f"{'left' if step.by > 0 else 'right'} {_num(abs(step.by))}", "xt"
            text, form = rng.choice(TURN_LEFT if step.by > 0 else TURN_RIGHT)
            return text.format(a=self.angle(step.by)), form
        if isinstance(step, Shape):
            return self.shape(step)
        if isinstance(step, Course) and step.name in ("sweep", "spiral"):
            return self.sweep(step) if step.name == "sweep" else self.spiral(step)
        if isinstance(step, Course):
            return self.course(step)
        if isinstance(step, Waypoints):
            return self.waypoints(step)
        if isinstance(step, Inspect):
            return self.inspect(step)
        if isinstance(step, Scaled):
            return self.scaled(step)
        if isinstance(step, Detour):
            return self.detour(step)
        if isinstance(step, Return) and not step.position:
            return rng.choice(HEADING_BACK)
        if isinstance(step, Return):
            text, form = rng.choice(RETURNS)
            return text + (rng.choice(RETURN_HEADING) if step.heading else ""), form + ("h" if step.heading else "")
        if isinstance(step, Retrace):
            # "retrace your path back to the start" is said only of a retrace that gets there
            choices = RETRACE.get(step.moves) or ((f"retrace your last {NUMBER_WORDS[step.moves]} moves", "k12"),
                                                  (f"undo the last {step.moves} moves, newest first", "k13"))
            if step.to_start and (step.moves > 3 or rng.random() < 0.3):
                choices += RETRACE_ALL
            return rng.choice(choices)
        if isinstance(step, FaceBack):
            return rng.choice(FACE_BACK)
        if isinstance(step, Repeat):
            return self.repeat(step)
        raise TypeError(step)

    def _terse_clause(self, step: Step) -> tuple[str, str] | None:
        """A step in the terse register ("north 2", "pivot left 90", "3 m square, clockwise from
        north, nose leading"), or None for a step that has no terse form."""
        rng = self.rng
        if isinstance(step, Drive) and not (step.a and step.b) and not step.compass:
            if step.frame == "body":
                direction = _body_direction(step)
                word = rng.choice(TERSE_BODY_WORDS[direction])
                return f"{word} {self.number(abs(step.a or step.b), terse=True)}", "yb" + direction[0]
            distance, compass = _leg_words(step)
            return rng.choice(((f"{compass} {self.number(distance, terse=True)}", "yw1"),
                               (f"{self.number(distance)} {compass}", "yw2")))
        if isinstance(step, Turn) and step.to is None:
            side, n = "left" if step.by > 0 else "right", _num(abs(step.by))
            return rng.choice(((f"turn {side} {n}", "yt1"), (f"pivot {side} {n}", "yt2"), (f"spin {side} {n}", "yt3"),
                               (f"{side} {n} degrees", "yt4")))
        if isinstance(step, Turn):
            return rng.choice(((f"face {step.to}", "yh1"), (f"point {step.to}", "yh2"), (f"turn to face {step.to}", "yh3")))
        if isinstance(step, Shape) and not step.look:
            return self._terse_shape(step)
        if isinstance(step, Course) and step.name not in ("sweep", "spiral", "zigzag", "figure-8"):
            return self._terse_course(step)
        if isinstance(step, Return) and step.position:
            text, form = rng.choice((("home", "yz1"), ("back to the start", "yz2"), ("straight home", "yz3"),
                                     ("return to start", "yz4")))
            if step.heading:
                return text + rng.choice((", original heading", ", facing the way you started",
                                          " and face the start heading")), form + "h"
            return text, form
        if isinstance(step, Repeat):
            return self._terse_repeat(step)
        return None

    def _terse_shape(self, shape: Shape) -> tuple[str, str]:
        rng = self.rng
        if shape.kind == "zigzag":
            first, other = ("left", "right") if shape.sense > 0 else ("right", "left")
            f, s = (self.number(v, terse=True) for v in shape.sides)
            return rng.choice(((f"zig-zag, {shape.legs} legs, each {f} ahead and {s} sideways, {first} first", "yzz1"),
                               (f"{NUMBER_WORDS[shape.legs]}-leg zig-zag, each leg {f} forward and {s} sideways at once, "
                                f"{first} first, then {other}, alternating", "yzz2")))
        if shape.kind == "rectangle":
            a, b = (self.number(v, terse=True) for v in shape.sides[:2])
            name, form = rng.choice(((f"{a} by {b} rectangle", "ysr1"), (f"rectangle, {a} by {b}", "ysr2"),
                                     (f"rectangle {a} x {b}", "ysr3")))
        else:
            kind = "equilateral triangle" if shape.kind == "triangle" and rng.random() < 0.4 else shape.kind
            side, size = self.number(shape.sides[0]), f"{_num(shape.sides[0])} m"  # "2 m sides", not "2 metres sides"
            name, form = rng.choice(((f"{kind}, {size} sides", "yp1"), (f"{kind}, {side} a side", "yp2"),
                                     (f"{side} {kind}", "yp3"), (f"{kind} of {side}", "yp4"),
                                     (f"{kind}, {size} edges", "yp5")))
        sense = self._rotation(shape.sense)
        if shape.slide:
            hold = rng.choice(("heading held", "no rotation", "holding heading", "no turning"))
            return rng.choice(((f"{name}, {sense}, {hold}, first leg ahead", f"{form}-ys1"),
                               (f"{name}, {hold}, first leg forward, then {sense}", f"{form}-ys2")))
        way, corner = "left" if shape.sense > 0 else "right", _num(360 / len(shape.sides))
        turns, turn_form = rng.choice(((f"{way} turns", "a"), (f"turning {way}", "b"), (sense, "c"),
                                       (f"{way} turns of {corner} degrees", "d"), (f"{corner}-degree {way} turns", "e"),
                                       (f"turning {way} {corner} at each corner", "f")))
        rule = rng.choice(("", "", ", nose leading", ", facing along each side", ", nose first"))
        return f"{name}, {turns}{rule}", f"{form}-yt{turn_form}"

    def _terse_course(self, course: Course) -> tuple[str, str]:
        rng = self.rng
        headings = [h for h, _ in course.legs]
        lengths = [length for _, length in course.legs]
        side, size = self.number(lengths[0]), f"{_num(lengths[0])} m"
        if course.name == "rectangle":
            a, b = (self.number(v, terse=True) for v in lengths[:2])
            names = ((f"{a} by {b} rectangle", "ycs1"), (f"rectangle {a} by {b}", "ycs2"))
        else:
            names = ((f"{course.name}, {size} sides", "ycs3"), (f"{side} {course.name}", "ycs4"),
                     (f"{course.name} of {side}", "ycs5"))
            if self.revision >= 3 and course.name == "square" and headings[0] % 90:
                names += ((f"diamond, {size} sides", "ycs6"),)
        name, form = rng.choice(names)
        # a rectangle's legs listed, so that "3 by 1" cannot be read as width by height
        if all(h % 45 == 0 for h in headings) and (course.name == "rectangle" or rng.random() < 0.4):
            directions = ", ".join(f"{_compass_name(h)} {self.number(length, terse=True)}" for h, length in course.legs)
            direction_form = "l"
        else:
            sense = self._rotation(course.sense)
            first = _compass_name(headings[0])
            directions, direction_form = rng.choice(((f"{sense} from {first}", "f"), (f"{sense}, starting {first}", "s"),
                                                     (f"{sense}, first leg {first}", "g")))
        rule, rule_form = self._pick(COURSE_RULE_WORDS[course.rule][:2], COURSE_RULE_WORDS_ADDED.get(course.rule, ()))
        text, order = rng.choice(((f"{name}, {directions}, {rule}", "a"), (f"{name}, {rule}, {directions}", "b")))
        return text, f"{form}{direction_form}{rule_form}{order}"

    def _terse_repeat(self, repeat: Repeat) -> tuple[str, str]:
        """A repeat said tersely; the terse sequence gives it a sentence of its own, which ends the group."""
        rng = self.rng
        inner = [self._terse_clause(s) or self.clause(s) for s in repeat.steps]
        plain = not any("," in t or ":" in t for t, _ in inner)
        text = (", " if plain else "; then ").join(t for t, _ in inner)
        forms = "&".join(f for _, f in inner)
        times = TIMES[repeat.times]
        if repeat.again:
            more = {1: ("Again", "Once more", "Same again"), 2: ("Twice more", "Two more times"),
                    3: ("Three more times",)}[repeat.times - 1]
            options = tuple((f"{text}. {word}", f"ya{repeat.times}{i}") for i, word in enumerate(more))
        elif not plain:  # the count first: after a clause with commas of its own (every shape's) it could be
            # read as the last part's
            options = ((f"{capitalise(times)}: {text}", "yrp3"),)
        else:
            options = ((f"{text}, {times}", "yrp1"), (f"{text}, {repeat.times} times", "yrp2"),
                       (f"{capitalise(times)}: {text}", "yrp3"))
        text, form = rng.choice(options)
        return text, f"{form}[{forms}]"

    def shape(self, shape: Shape) -> tuple[str, str]:
        rng = self.rng
        if shape.kind == "zigzag":
            first = "left" if shape.sense > 0 else "right"
            other = "right" if shape.sense > 0 else "left"
            f, s = (self.number(v) for v in shape.sides)
            count = NUMBER_WORDS[shape.legs] if rng.random() < 0.5 else str(shape.legs)
            return rng.choice((
                (f"zig-zag forward in {count} legs, each {f} ahead and {s} to the side, first {first} then {other}", "zz1"),
                (f"drive a zigzag of {count} legs: {f} forward and {s} {first}, then {f} forward and {s} {other}, "
                 "and so on", "zz2"),
                (f"weave forward {count} times, {f} ahead with {s} sideways each time, starting to the {first}", "zz3")))
        side = self.number(shape.sides[0])
        if shape.kind == "rectangle":
            a, b = self.number(shape.sides[0]), self.number(shape.sides[1])
            first, then = ("long", "short") if shape.sides[0] > shape.sides[1] else ("short", "long")
            name, form = rng.choice(((f"a {a} by {b} rectangle", "re1"),
                                     (f"a rectangle {a} long and {b} wide", "re2"),
                                     (f"a rectangle with {a} {first} sides first and {b} {then} sides", "re3")))
        else:
            name, form = rng.choice(((f"a {shape.kind} with {side} sides", "po1"), (f"a {side} {shape.kind}", "po2"),
                                     (f"a {shape.kind}, {side} per side", "po3")))
            if shape.kind == "triangle" and rng.random() < 0.5:
                name = name.replace("a triangle", "an equilateral triangle").replace("a " + side + " triangle",
                                                                                       "an equilateral " + side + " triangle")
        verb = rng.choice(("drive", "trace", "do", "drive around"))
        if shape.slide:
            directions = _slide_directions(shape)
            hold = self._pick(("without turning", "keeping your heading", "holding the current heading",
                               "without rotating"), ("heading held", "with no rotation at all"))
            return (f"{verb} {name} {hold}, going {directions}", f"{form}-slide"
                    ) if rng.random() < 0.6 else (f"{hold}, {verb} {name}: {directions}", f"{form}-slide2")
        sense, sense_form = rng.choice(SENSE_WORDS[shape.sense])
        if shape.look:
            way, angle = "left" if shape.look > 0 else "right", self.angle(shape.look)
            look, look_form = rng.choice((
                (f"and at each corner, before turning for the next side, look {way} {angle} and back", "lk1"),
                (f"pausing at each corner, before the turn, to look {angle} {way} and back again", "lk2"),
                (f"checking {way} at each corner before turning: turn {angle} {way}, turn back, then make the corner turn",
                 "lk3")))
            return f"{verb} {name}, {sense}, {look}", f"{form}-{sense_form}-{look_form}"
        return f"{verb} {name}, {sense}", f"{form}-{sense_form}"

    def course(self, course: Course) -> tuple[str, str]:
        rng = self.rng
        lengths = [length for _, length in course.legs]
        side = self.number(lengths[0])
        names = {"square": ((f"a {side} square", "c1"), (f"a square with {side} sides", "c2")),
                 "rectangle": ((f"a {self.number(lengths[0])} by {self.number(lengths[1])} rectangle", "c3"),
                               (f"a rectangle, {self.number(lengths[0])} by {self.number(lengths[1])}", "c4")),
                 "triangle": ((f"an equilateral triangle with {side} sides", "c5"), (f"a {side} triangle", "c6")),
                 "hexagon": ((f"a regular hexagon with {side} sides", "c7"), (f"a {side} hexagon", "c8")),
                 "zigzag": ((f"a zig-zag of {len(lengths)} legs, each {side}", "c9"),
                            (f"{len(lengths)} zig-zag legs of {side}", "c10")),
                 "figure-8": ((f"a figure-8 of two {side} squares that meet at the start", "c11"),
                              (f"a figure eight made of two squares with {side} sides, touching at the start", "c12"))}
        headings = [h for h, _ in course.legs]
        if self.revision >= 3 and course.name == "square" and headings[0] % 90:  # a square on its corner
            names = {**names, "square": names["square"] + ((f"a diamond, {side} per side", "c13"),
                                                           (f"a diamond with {side} sides", "c14"))}
        name, form = rng.choice(names[course.name])
        if all(h % 45 == 0 for h in headings):
            words = [_compass_name(h) for h in headings]
            if course.name == "figure-8":
                directions = f"first {', '.join(words[:3])} and {words[3]}, then {', '.join(words[4:7])} and {words[7]}"
            else:
                directions = ", ".join(words[:-1]) + " and " + words[-1]
        first = _compass_name(headings[0])
        sense = self._rotation(course.sense)
        if not all(h % 45 == 0 for h in headings) or (course.name not in ("zigzag", "figure-8") and rng.random() < 0.4):
            directions = rng.choice((f"{sense}, the first side going {first}", f"{sense}, starting {first}ward",
                                     f"{sense} with the first leg {first}"))
        rule, rule_form = self._pick(COURSE_RULE_WORDS[course.rule], COURSE_RULE_WORDS_ADDED.get(course.rule, ()))
        verb = rng.choice(("drive", "trace", "drive around", "do"))
        text, order = rng.choice(((f"{verb} {name}, going {directions}, {rule}", "a"),
                                  (f"{rule}, {verb} {name}: {directions}", "b"),
                                  (f"{verb} {name} {rule}, legs {directions}", "c")))
        return text, f"{form}{rule_form}{order}"

    def sweep(self, course: Course) -> tuple[str, str]:
        rng = self.rng
        first, length = course.legs[0]
        lanes = (len(course.legs) + 1) // 2
        spacing = course.legs[1][1]
        run, back = _compass_name(first), _compass_name(first + 180)
        shift = _compass_name(course.legs[1][0])
        size = self.number(spacing * (lanes - 1))
        area = rng.choice(("lawn", "patch", "area", "strip", "floor", "field"))
        verb = rng.choice(("mow", "sweep", "cover", "survey", "scan"))
        rule, _ = rng.choice(COURSE_RULE_WORDS[course.rule])
        lane_count = NUMBER_WORDS[lanes] if rng.random() < 0.5 else str(lanes)
        return rng.choice((
            (f"{verb} a {self.number(length)} by {size} {area} in lanes {self.number(spacing)} apart, {rule}: lanes run "
             f"{run} and {back}, the first one {run}, shifting {shift} between them", "sw1"),
            (f"{verb} the {area} lawnmower style, {rule}: run {self.number(length)} {run}, step {self.number(spacing)} "
             f"{shift}, run back {back}, and keep going until {lane_count} lanes are done", "sw2"),
            (f"{verb} {lane_count} lanes of {self.number(length)}, {self.number(spacing)} apart, {rule}, starting "
             f"{run} and moving {shift} from lane to lane", "sw3"),
            (f"{verb} a {size} wide {area} to the {shift} in {lane_count} back-and-forth passes of "
             f"{self.number(length)}, the first pass {run}, {rule}", "sw4")))

    def spiral(self, course: Course) -> tuple[str, str]:
        rng = self.rng
        lengths = [length for _, length in course.legs]
        step = lengths[1] - lengths[0]
        rule, _ = rng.choice(COURSE_RULE_WORDS[course.rule])
        count = NUMBER_WORDS[len(lengths)] if rng.random() < 0.5 else str(len(lengths))
        names = [_compass_name(h) for h, _ in course.legs[:4]]
        sense = ("anticlockwise" if rng.random() < 0.5 else "counter-clockwise") if course.sense > 0 else "clockwise"
        grow = rng.choice((f"each leg {self.number(step)} longer than the one before",
                           f"growing by {self.number(step)} every leg", f"adding {self.number(step)} to each leg"))
        return rng.choice((
            (f"drive an outward square spiral {rule}: legs {', '.join(names[:-1])}, {names[-1]} and round again, "
             f"the first {self.number(lengths[0])} long and {grow}, {count} legs in all", "sp1"),
            (f"do a square spiral outwards, {sense}, starting with {self.number(lengths[0])} {names[0]}, {grow}, "
             f"{count} legs, {rule}", "sp2"),
            (f"spiral out in {count} straight legs, {sense} from {names[0]}, {rule}: the first is "
             f"{self.number(lengths[0])} and {grow}", "sp3")))

    def waypoints(self, waypoints: Waypoints) -> tuple[str, str]:
        rng = self.rng
        form = rng.choice(("wp1", "wp2", "wp3"))
        if form == "wp1":
            points = ", then ".join(f"({_num(x)}, {_num(y)})" for x, y in waypoints.points)
            return (f"visit the odom waypoints {points} in straight lines, coordinates in metres east and north of "
                    f"where you start", form) if rng.random() < 0.5 else \
                (f"drive in straight lines through the points {points}, given as (east, north) from the start", form)

        def said(x: float, y: float) -> str:
            parts = [f"{self.number(abs(x))} {'east' if x > 0 else 'west'}",
                     f"{self.number(abs(y))} {'north' if y > 0 else 'south'}"]
            return " and ".join(parts if rng.random() < 0.6 else parts[::-1])
        places = [said(x, y) for x, y in waypoints.points]
        if form == "wp2":
            return "drive straight to the point " + ", then to the point ".join(f"{p} of the start" for p in places), form
        return "go to the spot " + places[0] + " of your starting point, then " + \
            ", then ".join(f"to {p} of it" for p in places[1:]), form

    def inspect(self, inspect: Inspect) -> tuple[str, str]:
        rng = self.rng
        side = "left" if inspect.by > 0 else "right"
        other = "right" if inspect.by > 0 else "left"
        thing = rng.choice(("the shelf", "the rack", "the gauge", "the wall", "the bay", "it"))
        a, d = self.angle(inspect.by), self.number(inspect.spacing)
        if inspect.stops == 1:
            return rng.choice(((f"drive {d} forward, turn {side} {a} to look at {thing}, then turn back {other} {a}",
                                "in1"),
                               (f"advance {d}, then look {side} ({a}) and turn back to where you were facing", "in2")))
        stops = NUMBER_WORDS[inspect.stops].capitalize() if rng.random() < 0.5 else str(inspect.stops)
        return rng.choice((
            (f"{stops} inspection stops {d} apart along your heading: after each {d}, turn {a} {side} to look at "
             f"{thing}, then turn back {other} {a} before carrying on", "in3"),
            (f"make {stops.lower()} stops, driving {d} forward to each; at every stop turn {side} {a}, then back "
             f"{other} {a}", "in4"),
            (f"inspect {stops.lower()} points spaced {d} straight ahead, glancing {side} by {a} and turning back at "
             "each one", "in5")))

    def scaled(self, scaled: Scaled) -> tuple[str, str]:
        rng = self.rng
        first, first_form = self.clause(scaled.first)
        how = {2.0: ("double that distance", "twice as far"), 0.5: ("half that distance", "half as far"),
               1.0: ("the same distance again", "the same distance"), 3.0: ("three times as far", "triple that distance")}
        amount = rng.choice(how[scaled.factor])
        if scaled.turn is None:
            verb = "again" if scaled.factor == 1.0 else "the same way"
            return rng.choice(((f"{first}, then go {amount} {verb}" if scaled.factor != 1.0 else f"{first}, then "
                                f"{amount} in the same direction", f"sc1[{first_form}]"),
                               (f"{first} and follow it with {amount} in the same direction",
                                f"sc2[{first_form}]")))
        turn, turn_form = self.clause(scaled.turn)
        return rng.choice(((f"{first}, {turn}, then drive forward {amount}", f"sc3[{first_form}&{turn_form}]"),
                           (f"{first}; {turn} and go {amount} straight ahead", f"sc4[{first_form}&{turn_form}]")))

    def detour(self, detour: Detour) -> tuple[str, str]:
        rng = self.rng
        side, other = ("left", "right") if detour.side > 0 else ("right", "left")
        o, length = self.number(detour.offset), self.number(detour.length)
        thing = rng.choice(("an obstacle", "a box", "a chair", "a cone", "a pallet"))
        if detour.turns:
            return rng.choice((
                (f"go around {thing} ahead by turning: turn {side} 90 degrees, drive {o}, turn {other} 90 degrees, "
                 f"drive {length}, turn {other} 90 degrees, drive {o} and turn {side} to face the original heading",
                 "dt1"),
                (f"drive round {thing} with turns: {side} 90, forward {o}, {other} 90, forward {length}, "
                 f"{other} 90, forward {o}, then {side} 90 to face the way you were going", "dt2")))
        if detour.obstacles == 2:
            things = rng.choice(("two boxes", "two cones", "two crates", "two chairs"))
            twice = self.number(2 * detour.offset)
            return rng.choice((
                (f"{things} stand in a row ahead: weave past them by sliding {o} {side}, driving {length} forward, "
                 f"sliding {twice} {other}, driving {length} forward and sliding {o} {side} to get back onto your line", "dw1"),
                (f"slalom round {things} in front: {o} {side}, {length} ahead, {twice} {other}, {length} ahead, "
                 f"then {o} {side} again", "dw2")))
        # the obstacle's distance is said but is not a move of its own
        near = self.number(rng.choice([d for d in (1.0, 1.5, 2.0) if d < detour.length]))
        return rng.choice((
            (f"there is {thing} ahead: go around it by sliding {o} {side}, driving {length} forward, then sliding "
             f"{o} back to the {other}", "d1"),
            (f"pass {thing} sitting {near} ahead of you by sliding {o} {side}, driving {length} forward and sliding "
             f"{o} {other}", "d4"),
            (f"get past {thing} in front: shift {o} to the {side}, drive {length} ahead, and shift {o} {other} again",
             "d2"),
            (f"avoid {thing} by stepping {o} {side}, going {length} forward and stepping {o} {other}", "d3")))

    def repeat(self, repeat: Repeat) -> tuple[str, str]:
        rng = self.rng
        inner = [self.clause(s) for s in repeat.steps]
        text = " and ".join(t for t, _ in inner) if len(inner) > 1 else inner[0][0]
        forms = "&".join(f for _, f in inner)
        if repeat.again and repeat.times > 2:  # drawn only with again_counts, under revision 4
            more = repeat.times - 1
            count = {2: "twice more", 3: "three more times"}[more]
            return rng.choice(((f"{text}, and repeat that {count}", f"ag4[{forms}]"),
                               (f"{text}, then {NUMBER_WORDS[more]} more times", f"ag5[{forms}]"),
                               (f"{text}, then do it again, {count}", f"ag6[{forms}]")))
        if repeat.again:
            return rng.choice(((f"{text}, then do it again", f"ag1[{forms}]"),
                               (f"{text}, and once more", f"ag2[{forms}]"),
                               (f"{text} and repeat that once", f"ag3[{forms}]"))
                              + (((f"{text}, then the same again", f"ag7[{forms}]"),) if self.revision >= 4 else ()))
        times = TIMES[repeat.times]
        digits = f"{repeat.times} times"
        if isinstance(repeat.steps[0], (Shape, Course)):
            laps = {2: "two", 3: "three"}[repeat.times]
            return rng.choice(((f"{text}, {laps} laps in total", f"lp1[{forms}]"),
                               (f"do {laps} laps: {text}", f"lp2[{forms}]"), (f"{text}, {times}", f"rp1[{forms}]")))
        rounds = {2: "two", 3: "three", 4: "four"}[repeat.times]
        # not "...; do that three times" or "..., and repeat that twice more": after "A, then B"
        # they would read as repeating A too
        # a group of two has a sentence of its own (sequence), where a count after it is clear
        grouped = ((f"{text}; do that {times}", f"rp7[{forms}]"), (f"{text}; do both {times}", f"rp8[{forms}]")) \
            if self.revision >= 4 and len(inner) == 2 else ()
        return self._pick(((f"{text}, {times}", f"rp1[{forms}]"), (f"{text} {digits}", f"rp2[{forms}]"),
                           (f"repeat {repeat.times} times: {text}", f"rp3[{forms}]"),
                           (f"do this {times}: {text}", f"rp4[{forms}]")),
                          ((f"{rounds} rounds of: {text}", f"rp5[{forms}]"), (f"{text}, {times} over", f"rp6[{forms}]"))
                          + grouped)

    def _one_verb(self, legs: list[tuple[float, str]]) -> str:
        """"go 2 m north, 2 m east and then 1 m south": compass legs under one verb."""
        said = [f"{self.number(d)} {w}" for d, w in legs]
        verb = self.rng.choice(("go", "drive", "move", "head"))
        return f"{verb} " + ", ".join(said[:-1]) + f"{self.rng.choice((', then', ' and then'))} {said[-1]}"

    def _merged_legs(self, legs: list[tuple[float, str] | None],
                     clauses: list[tuple[str, str]]) -> list[tuple[str, str]]:
        """Runs of two or more compass legs (``legs``: each step's ``_leg_words``), each in a new
        direction, said as one clause under one verb, each run by chance."""
        out: list[tuple[str, str]] = []
        index = 0
        while index < len(legs):
            end = index
            while end < len(legs) and legs[end] and (end == index or legs[end][1] != legs[end - 1][1]):
                end += 1
            if end - index >= 2 and self.rng.random() < 0.7:
                out.append((self._one_verb(legs[index:end]), f"legs{end - index}"))
                index = end
            else:
                out.append(clauses[index])
                index += 1
        return out

    def sequence(self, steps: tuple[Step, ...]) -> tuple[str, str, list[str]]:
        rng = self.rng
        self._terse = bool(self.terse_share) and rng.random() < self.terse_share
        clauses = [self.clause(s) for s in steps]
        if self._terse:
            texts = [t for t, _ in clauses]
            forms = "+".join(f for _, f in clauses)
            if len(texts) > 1 and not any(isinstance(s, (Repeat, Scaled, Inspect)) for s in steps) \
                    and not any("," in t or ":" in t for t in texts) and rng.random() < 0.3:
                return capitalise(", ".join(texts)) + ".", f"terse-commas/{forms}", []
            return " ".join(capitalise(t) + "." for t in texts), f"terse-sentences/{forms}", []
        legs = [_leg_words(s) for s in steps]
        if self.revision >= 2 and len(steps) >= 2:
            clauses = self._merged_legs(legs, clauses)
        texts = [t for t, _ in clauses]
        forms = [f for _, f in clauses]
        tags: list[str] = []
        if len(texts) == 1:
            return capitalise(texts[0]) + ".", f"single/{forms[0]}", tags
        orders = ["then", "first-finally", "sentences", "semicolons", "and-then"]
        if len(texts) == 2 and all(isinstance(s, (Drive, Turn)) for s in steps):
            orders += ["but-first", "before-that", "after-you", "before-you"]
        elif len(texts) == 2 and not isinstance(steps[0], Repeat):
            orders += ["but-first", "before-that"]
        if len(texts) in (2, 3) and not isinstance(steps[0], Repeat):
            orders.append("reversed")
        if len(texts) >= 3:
            orders += ["steps", "last-move", "numbered", "before-all", "ends-first"]
        if self.revision >= 2 and len(steps) >= 2 and all(legs):
            orders.append("bare-sentences")
        if self.revision >= 2 and len(texts) >= 3:
            orders.append("opening-closing")
        if any(isinstance(s, Repeat) and (len(s.steps) > 1 or s.again and s.times > 2) or isinstance(s, (Scaled, Inspect))
               for s in steps):
            orders = ["sentences", "steps"]  # a repeated group ends where its sentence ends
        order = rng.choice(orders)
        if order == "then":
            text = capitalise(", then ".join(texts)) + "."
        elif order == "first-finally":
            middle = "".join(f", then {t}" for t in texts[1:-1])
            text = f"First {texts[0]}{middle}, and finally {texts[-1]}."
        elif order == "sentences":
            text = " ".join(capitalise(t) + "." if i == 0 else rng.choice(("Then ", "After that, ", "Next, ")) + t + "."
                            for i, t in enumerate(texts))
        elif order == "semicolons":
            text = capitalise("; ".join(texts)) + "."
        elif order == "and-then":
            text = capitalise(", ".join(texts[:-1]) + " and then " + texts[-1]) + "."
        elif order == "but-first":
            text, tags = capitalise(f"{texts[1]}, but first {texts[0]}") + ".", ["order"]
        elif order == "before-that":
            text, tags = capitalise(f"{texts[1]}, but before that, {texts[0]}") + ".", ["order"]
        elif order == "after-you":
            text, tags = f"After you {texts[0]}, {texts[1]}.", ["order"]
        elif order == "before-you":
            text, tags = f"Before you {texts[1]}, {texts[0]}.", ["order"]
        elif order == "reversed":  # said last step first, each earlier one "before that"
            text = " ".join([capitalise(texts[-1]) + "."] + [
                f"{rng.choice(('Before that', 'Before doing that', 'Prior to that'))}, {t}." for t in texts[-2::-1]])
            tags = ["order"]
        elif order == "before-all":
            opener = rng.choice(("Before all that", "But before any of that", "Prior to all of this"))
            text, tags = capitalise(", then ".join(texts[1:])) + f". {opener}, {texts[0]}.", ["order"]
        elif order == "ends-first":
            middle = ", then ".join(texts[1:-1])
            text, tags = rng.choice((
                f"Begin with this: {texts[0]}. End with this: {texts[-1]}. Between the two, {middle}.",
                f"The first thing to do is {texts[0]} and the last is {texts[-1]}; between them, {middle}.",
                capitalise(texts[-1]) + f" at the very end. Before it, {texts[0]}, then {middle}.")), ["order"]
        elif order == "bare-sentences":  # "North 1. East 3."
            text = " ".join(f"{capitalise(w)} {self.number(d, terse=True)}." for d, w in legs)
            forms = ["leg"] * len(forms)
        elif order == "opening-closing":
            middle = ", then ".join(texts[1:-1])
            text, tags = (f"Your opening move: {texts[0]}. Your closing move: {texts[-1]}. In between, {middle}.",
                          ["order"])
        elif order == "steps":
            text = " ".join(f"Step {i}: {t}." for i, t in enumerate(texts, start=1))
        elif order == "numbered":
            text = " ".join(f"{i}) {t}" + ("," if i < len(texts) else ".") for i, t in enumerate(texts, start=1))
        else:
            text, tags = capitalise(", ".join(texts[:-1])) + f". As your final move, {texts[-1]}.", ["order"]
        return text, f"{order}/{'+'.join(forms)}", tags

    def instruction(self, spec: RoverSpec) -> tuple[str, str, list[str]]:
        text, form, tags = self.sequence(spec.steps)
        return text, f"plain/{form}", tags

    def scenario(self, spec: RoverSpec) -> tuple[str, str, list[str]]:
        text, form, tags = self.sequence(spec.steps)
        opener, closer = self.rng.choice(OPENERS), self.rng.choice(CLOSERS)
        if self._terse and opener and not opener.endswith(". "):  # not "..., so ahead 2."
            opener = self.rng.choice([o for o in OPENERS if o.endswith(". ")])
        if opener and not opener.endswith(". "):
            text = text[0].lower() + text[1:] if not text.startswith("After") else text
        return opener + text + closer, f"scenario/{form}", tags


def _body_direction(step: Drive) -> str:
    """The direction word (forward, back, left, right) of a body move along one axis."""
    return ("forward" if step.a > 0 else "back") if step.a else ("left" if step.b > 0 else "right")


def _leg_words(step: Step) -> tuple[float, str] | None:
    """(distance, compass word) of a world move along one axis, else None."""
    if not isinstance(step, Drive) or step.frame != "world" or (step.a and step.b) or step.compass:
        return None
    if step.a:
        return abs(step.a), "east" if step.a > 0 else "west"
    return abs(step.b), "north" if step.b > 0 else "south"


def _compass_name(heading: float) -> str:
    """The compass point (east, north-east, ...) a heading in degrees points to."""
    return next(n for n, v in COMPASS.items() if abs(wrap_delta(v - heading)) < 1e-6)


def _slide_directions(shape: Shape) -> str:
    words = []
    for forward, left, _ in shape_legs(shape):
        parts = []
        if abs(forward) > 0.01:
            parts.append("forward" if forward > 0 else "back")
        if abs(left) > 0.01:
            parts.append("left" if left > 0 else "right")
        words.append("-".join(parts) if len(parts) == 2 and len(shape.sides) == 4 else " and ".join(parts))
    return ", ".join(words[:-1]) + " and " + words[-1] if len(shape.sides) == 4 else \
        f"the first leg straight ahead, then {'counter-clockwise' if shape.sense > 0 else 'clockwise'} round the shape"
