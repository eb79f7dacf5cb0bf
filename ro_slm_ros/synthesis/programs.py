"""Ground-truth code (F2): task specs compiled to one canonical program style, verified by execution.

The style: ``import math`` first, then one block per step, positions read right before each move,
absolute ``set_yaw`` for stated headings and relative ``set_yaw(aw.get_yaw() +/- a)`` for turns.
The style is chosen so that a small model copies fixed text and only fills in numbers and signs:

* every body-frame move is the same line, ``BODY_TARGET``, after ``forward, right, up = ...``
  (in the ``moves`` style, one ``aw.move(forward, right, up)`` call, and a vertical move too);
* each world square is ``legs = [...]`` and the same ``for side in range(4)`` loop over it; a
  square described by its relation to the one before (the same again, reversed, mirrored) derives
  its ``legs`` from that one's in one fixed line instead of listing them anew (so does a
  figure-8's second square);
* a square that turns to a heading on each leg computes it instead of listing four headings:
  ``atan2(dy, dx)`` of the leg for the travel rule, plus 180 degrees for the opposite rule, and
  ``atan2`` of the *next* leg for the inside rule. The next leg of a square always points into it, so that rule needs no turning
  sense (clockwise or not) to be worked out from the legs.
"""
from __future__ import annotations

import io
import tokenize
from dataclasses import dataclass

from ..codegen import POSITION, shifted
from ..contract import NOISELESS_EPSILON
from ..profiles import DRONE, RobotProfile
from ..prompt import program_text
from ..rehearsal import rehearse
from .tasks import (OPPOSITE, Again, Altitude, Bearing, Land, Move, Offset, Repeat, Retrace, Return, Shape, Square,
                    Step, TakeOff, TaskSpec, Turn, square_leg_headings)

YAW = "yaw = math.radians(aw.get_yaw())"
START_YAW = "yaw0"  # the heading read before the first step, for a turn back to it
BODY_TARGET = ("aw.fly_to([x + forward * math.cos(yaw) - right * math.sin(yaw), "
               "y + forward * math.sin(yaw) + right * math.cos(yaw), z - up])")
LEG_HEADING = {"travel": "math.degrees(math.atan2(dy, dx))", "opposite": "math.degrees(math.atan2(dy, dx)) + 180",
               "inside": "math.degrees(math.atan2(next_dy, next_dx))"}
# A square described by its relation to the square before it derives its legs from that square's.
# A figure-8's second square lies in the opposite quadrant. Flown straight on through the crossing
# (it starts against the first square's second leg) it turns the other way and is the first one's
# legs in reverse order; started against the first square's first leg it is the first one negated.
LEGS_FROM_PREVIOUS = {"repeat": None,
                      "reverse": "legs = [(-dx, -dy) for dx, dy in reversed(legs)]",
                      "mirror-x": "legs = [(dx, -dy) for dx, dy in legs]",
                      "mirror-y": "legs = [(-dx, dy) for dx, dy in legs]",
                      "figure-8 negated": "legs = [(-dx, -dy) for dx, dy in legs]",
                      "figure-8 reversed": "legs = [(dx, dy) for dx, dy in reversed(legs)]"}


def _body_lines(forward: str, right: str, up: str, moves: bool) -> list[str]:
    """One body-frame move: ``aw.move`` in the moves style, the position and ``BODY_TARGET`` otherwise."""
    if moves:
        return [f"aw.move({forward}, {right}, {up})"]
    return [POSITION, YAW, f"forward, right, up = {forward}, {right}, {up}", BODY_TARGET]


def _signed(amount: str, sign: int) -> str:
    return amount if sign > 0 else f"-{amount}"


def _world_xy(direction: str, amount: str) -> tuple[str, str]:
    return {"forward": (f"x + {amount}", "y"), "backward": (f"x - {amount}", "y"),
            "right": ("x", f"y + {amount}"), "left": ("x", f"y - {amount}")}[direction]


def _heading(deg: float) -> str:
    return f"{deg:g}"


def _body_offset_exprs(move: Move) -> tuple[str, str, str]:
    """``forward, right, up`` expressions for a body-frame move."""
    d = str(move.distance)
    horizontal = d
    up = "0"
    if move.angle is not None:
        horizontal = f"{d} * math.cos(math.radians({move.angle}))"
        up = _signed(f"{d} * math.sin(math.radians({move.angle}))", 1 if move.vertical == "up" else -1)
    forward = right = "0"
    if move.direction in ("forward", "backward"):
        forward = _signed(horizontal, 1 if move.direction == "forward" else -1)
    else:
        right = _signed(horizontal, 1 if move.direction == "right" else -1)
    return forward, right, up


def _move_lines(move: Move, moves: bool) -> list[str]:
    d = str(move.distance)
    if move.direction in ("up", "down"):
        if moves:
            return [f"aw.move(0, 0, {_signed(d, 1 if move.direction == 'up' else -1)})"]
        return [POSITION, f"aw.fly_to([x, y, {shifted('z', d, -1 if move.direction == 'up' else 1)}])"]
    if move.frame == "body":
        return _body_lines(*_body_offset_exprs(move), moves)
    if move.angle is not None:  # slanted, in the world frame: the horizontal part on its axis
        forward, right, up = _body_offset_exprs(move)
        return [POSITION, f"aw.fly_to([{_axis_term('x', forward)}, {_axis_term('y', right)}, "
                          f"{_axis_term('z', up, down=True)}])"]
    x_expr, y_expr = _world_xy(move.direction, d)
    return [POSITION, f"aw.fly_to([{x_expr}, {y_expr}, z])"]


def _axis_term(base: str, amount: str, down: bool = False) -> str:
    """``base`` plus a signed amount ("-5" subtracts); ``down``: the NED z axis, where up is minus."""
    if amount == "0":
        return base
    negative = amount.startswith("-")
    magnitude = amount[1:] if negative else amount
    return shifted(base, magnitude, (-1 if negative else 1) * (-1 if down else 1))


def _offset_lines(offset: Offset, moves: bool) -> list[str]:
    f, r, u = (str(v) for v in (offset.forward, offset.right, offset.up))
    if offset.frame == "body":
        return _body_lines(f, r, u, moves)
    return [POSITION, f"aw.fly_to([{_axis_term('x', f)}, {_axis_term('y', r)}, {_axis_term('z', u, down=True)}])"]


# the second axis of a shape's legs in the frames that fly it without turning (the first is forward)
PLANE_AXES = {"body": "right", "vertical": "up"}
# the heading rules of shapes other than squares and rectangles, from the leg and the turning sense
SHAPE_HEADING = {"travel": "math.degrees(math.atan2(dy, dx))", "tail": "math.degrees(math.atan2(dy, dx)) + 180"}
# squares and rectangles read theirs from the next leg, as squares always have
RECTANGLE_HEADING = {"travel": LEG_HEADING["travel"], "tail": LEG_HEADING["opposite"], "inward": LEG_HEADING["inside"],
                     "outward": "math.degrees(math.atan2(next_dy, next_dx)) + 180"}


def _shape_lines(shape: Shape, moves: bool) -> list[str]:
    """Every shape is ``legs = [...]`` and one ``for side in range(n)`` loop over it."""
    n = shape.count
    if shape.heading == "turn":
        sign = "+" if shape.sense > 0 else "-"
        return [f"legs = [{', '.join(str(length) for length in shape.lengths)}]",
                f"for side in range({n}):",
                "    if side > 0:",
                f"        aw.set_yaw(aw.get_yaw() {sign} {shape.exterior:g})",
                *(f"    {line}" for line in _body_lines("legs[side]", "0", "0", moves))]
    if shape.along_body_axes:  # a table of the legs on the drone's own axes, as body-frame squares have
        axis = PLANE_AXES[shape.frame]
        table = ", ".join(f"({a:g}, {b:g})" for a, b in shape.leg_offsets())
        right, up = ("right", "0") if axis == "right" else ("0", "up")
        return [f"for forward, {axis} in [{table}]:",
                *(f"    {line}" for line in _body_lines("forward", right, up, moves))]
    if shape.axis_aligned:
        offsets = [(int(north), int(east)) for north, east in shape.leg_offsets()]
        lines = ["legs = [" + ", ".join(f"({dx}, {dy})" for dx, dy in offsets) + "]"]
        heading = RECTANGLE_HEADING.get(shape.heading)
    else:
        length = shape.lengths[0]
        if shape.computed:  # start + side * exterior: three numbers to write instead of a bearing per leg
            bearing = f"{shape.start:g} {'+' if shape.sense > 0 else '-'} {shape.exterior:g} * side"
            lines = [f"legs = [({length} * math.cos(math.radians({bearing})), {length} * math.sin(math.radians({bearing})))"
                     f" for side in range({n})]"]
        else:
            bearings = ", ".join(f"{b:g}" for b in shape.bearings())
            lines = [f"legs = [({length} * math.cos(math.radians(bearing)), {length} * math.sin(math.radians(bearing)))"
                     f" for bearing in [{bearings}]]"]
        heading = SHAPE_HEADING.get(shape.heading)
        if shape.heading in ("inward", "outward"):  # the inside is to the right of a clockwise shape
            plus = (shape.heading == "inward") == (shape.sense > 0)
            heading = f"{SHAPE_HEADING['travel']} {'+' if plus else '-'} 90"
    lines += [f"for side in range({n}):", "    dx, dy = legs[side]"]
    if heading and "next_dx" in heading:
        lines.append(f"    next_dx, next_dy = legs[(side + 1) % {n}]")
    if heading:
        lines.append(f"    aw.set_yaw({heading})")
    return lines + [f"    {POSITION}", "    aw.fly_to([x + dx, y + dy, z])"]


def _leg_offset(direction: str, side: int) -> tuple[int, int]:
    return {"forward": (side, 0), "backward": (-side, 0), "right": (0, side), "left": (0, -side)}[direction]


def _relation(square: Square, previous: Square) -> str | None:
    if square.relation == "figure-8":
        return "figure-8 negated" if square.legs[0] == OPPOSITE[previous.legs[0]] else "figure-8 reversed"
    return square.relation


def _square_lines(square: Square, previous: Square | None, moves: bool) -> list[str]:
    """``previous``: the last world-frame square before this one, whose ``legs`` the program holds."""
    side = str(square.side)
    if square.frame == "body" and square.heading in ("turn-right", "turn-left"):
        sign = "+" if square.heading == "turn-right" else "-"
        return ["for side in range(4):",
                "    if side > 0:",
                f"        aw.set_yaw(aw.get_yaw() {sign} 90)",
                *(f"    {line}" for line in _body_lines(side, "0", "0", moves))]
    offsets = [_leg_offset(leg, square.side) for leg in square.legs]
    if square.frame == "body":
        table = ", ".join(f"({f}, {r})" for f, r in offsets)
        if moves:
            return [f"for forward, right in [{table}]:", "    aw.move(forward, right, 0)"]
        return [YAW, "up = 0", f"for forward, right in [{table}]:", f"    {POSITION}", f"    {BODY_TARGET}"]
    relation = _relation(square, previous) if previous is not None and not square.spelled else None
    if relation in LEGS_FROM_PREVIOUS:
        lines = [LEGS_FROM_PREVIOUS[relation]] if LEGS_FROM_PREVIOUS[relation] else []
    else:
        lines = ["legs = [" + ", ".join(f"({dx}, {dy})" for dx, dy in offsets) + "]"]
    lines += ["for side in range(4):", "    dx, dy = legs[side]"]
    if square.heading == "inside":
        lines.append("    next_dx, next_dy = legs[(side + 1) % 4]")
    if square.heading != "none":
        lines.append(f"    aw.set_yaw({LEG_HEADING[square.heading]})")
    return lines + [f"    {POSITION}", "    aw.fly_to([x + dx, y + dy, z])"]


def _turn_lines(turn: Turn) -> list[str]:
    if turn.back == "start":
        return [f"aw.set_yaw({START_YAW})"]
    if turn.to is not None:
        return [f"aw.set_yaw({_heading(turn.to)})"]
    return [f"aw.set_yaw({shifted('aw.get_yaw()', f'{abs(turn.by):g}', 1 if turn.by > 0 else -1)})"]


def describe(step: Step) -> str:
    """A short English comment for a step (the ``--keep-comments`` variant)."""
    if isinstance(step, TakeOff):
        return "take off"
    if isinstance(step, Land):
        return "land"
    if isinstance(step, Turn):
        if step.back == "start":
            return "turn back to the start heading"
        if step.to is not None:
            return f"face heading {_heading(step.to)} degrees"
        return f"turn {abs(step.by):g} degrees {'clockwise' if step.by > 0 else 'counterclockwise'}"
    if isinstance(step, Move):
        where = f" at {step.angle} degrees {step.vertical}" if step.angle is not None else ""
        return f"move {step.distance} m {step.direction}{where} in the {step.frame} frame"
    if isinstance(step, Offset):
        return f"move ({step.forward}, {step.right}, {step.up}) m at once in the {step.frame} frame"
    if isinstance(step, Shape) and step.along_body_axes:
        return f"{step.kind} of legs {', '.join(map(str, step.lengths))} m in the {step.frame} frame, without turning"
    if isinstance(step, Shape):
        turning = "clockwise" if step.sense > 0 else "counterclockwise"
        return f"{step.kind} of legs {', '.join(map(str, step.lengths))} m in the {step.frame} frame, {turning}, heading {step.heading}"
    if isinstance(step, Repeat):
        return f"{step.times} times: " + "; ".join(describe(s) for s in step.body)
    if isinstance(step, Return):
        return "back to the start" if step.target is None else f"back to the point after step {step.target + 1}"
    if isinstance(step, Retrace):
        return "back the way it came: steps " + ", ".join(str(i + 1) for i in step.moves)
    if isinstance(step, Again):
        return f"step {step.index + 1} again"
    if isinstance(step, Bearing):
        return f"move {step.distance:g} m at bearing {step.bearing} in the {step.frame} frame"
    if isinstance(step, Altitude):
        return "back to the start height" if step.height is None else f"to {step.height:g} m above home"
    rule = {"none": "", "travel": ", facing the direction of travel", "opposite": ", facing backward",
            "inside": ", facing the inside", "turn-right": ", turning right at corners",
            "turn-left": ", turning left at corners"}[step.heading]
    return f"{step.side} m square in the {step.frame} frame: {', '.join(step.legs)}{rule}"


def _point_name(index: int | None) -> str:
    """The variable that holds the position after top-level step ``index`` (None: the start)."""
    return "start" if index is None else f"point{index + 1}"


def _points_needed(steps: tuple[Step, ...]) -> set[int | None]:
    needed: set[int | None] = set()
    for step in steps:
        if isinstance(step, Return):
            needed.add(step.target)
        elif isinstance(step, Retrace):
            needed.update(index - 1 if index else None for index in step.moves)
        elif isinstance(step, Altitude) and step.height is None:
            needed.add(None)
    return needed


def compile_program(steps: tuple[Step, ...], comments: bool = False, moves: bool = False) -> str:
    """The program of ``steps``; ``moves``: the moves style, each body-frame or vertical move one
    ``aw.move`` call."""
    blocks: list[list[str]] = []
    previous_square: Square | None = None
    needed = _points_needed(steps)

    def step_lines(step: Step) -> list[str]:
        nonlocal previous_square
        if isinstance(step, TakeOff):
            return ["aw.takeoff()"]
        if isinstance(step, Land):
            return ["aw.land()"]
        if isinstance(step, Turn):
            return _turn_lines(step)
        if isinstance(step, Move):
            return _move_lines(step, moves)
        if isinstance(step, Offset):
            return _offset_lines(step, moves)
        if isinstance(step, Shape):
            return _shape_lines(step, moves)
        if isinstance(step, Repeat):
            inner = [line for s in step.body for line in step_lines(s)]
            return [f"for repeat in range({step.times}):"] + [f"    {line}" for line in inner]
        if isinstance(step, Again):
            return step_lines(steps[step.index])
        if isinstance(step, Return):
            return [f"aw.fly_to({_point_name(step.target)})"]
        if isinstance(step, Retrace):
            return [f"aw.fly_to({_point_name(index - 1 if index else None)})" for index in step.moves]
        if isinstance(step, Bearing):
            north = f"{step.distance:g} * math.cos(math.radians({step.bearing}))"
            east = f"{step.distance:g} * math.sin(math.radians({step.bearing}))"
            if step.frame == "world":
                return [POSITION, f"aw.fly_to([x + {north}, y + {east}, z])"]
            return _body_lines(north, east, "0", moves)
        if isinstance(step, Altitude):  # NED: the height above home is -z
            z = f"{_point_name(None)}[2]" if step.height is None else f"{-step.height:g}"
            return [POSITION, f"aw.fly_to([x, y, {z}])"]
        lines = _square_lines(step, previous_square, moves)
        if step.frame == "world":
            previous_square = step
        return lines

    if any(isinstance(s, Turn) and s.back == "start" for s in steps):
        blocks.append([f"{START_YAW} = aw.get_yaw()"])
    if None in needed and not (steps and isinstance(steps[0], TakeOff)):
        blocks.append([f"{_point_name(None)} = aw.get_drone_position()"])
    for index, step in enumerate(steps):
        lines = step_lines(step)
        if index == 0 and isinstance(step, TakeOff) and None in needed:
            lines = lines + [f"{_point_name(None)} = aw.get_drone_position()"]
        if index in needed:
            lines = lines + [f"{_point_name(index)} = aw.get_drone_position()"]
        blocks.append(([f"# {describe(step)}"] if comments else []) + lines)
    # Always imported, so that the first token a model writes does not have to anticipate whether
    # some later step needs trigonometry.
    body = ["import math"] + [line for block in blocks for line in block]
    return "\n".join(body) + "\n"


# The table-of-steps style: the model's answer is one literal list of (kind, a, b, c) steps, and
# the runtime completes it with prompt.TABLE_LOOP (whose comment lists the kinds).


def _entry(kind: str, a="0", b="0", c="0") -> str:
    return f'("{kind}", {a}, {b}, {c})'


def _table_move(move: Move) -> str:
    if move.direction in ("up", "down"):
        return _entry(move.frame, "0", "0", str(move.distance) if move.direction == "up" else f"-{move.distance}")
    return _entry(move.frame, *_body_offset_exprs(move))


def table_entries(steps: tuple[Step, ...]) -> list[str]:
    """The table rows of ``steps``; a return or a retrace names the row whose start it flies back to."""
    entries: list[str] = []
    first: list[int] = []  # the first row of each top-level step
    start_point = 1 if steps and isinstance(steps[0], TakeOff) else 0

    def rows(step: Step) -> list[str]:
        if isinstance(step, TakeOff):
            return [_entry("takeoff")]
        if isinstance(step, Land):
            return [_entry("land")]
        if isinstance(step, Turn) and step.back == "start":
            raise ValueError("the table style has no row for a turn back to the start heading")
        if isinstance(step, Altitude):
            raise ValueError("the table style has no row for a height above home")
        if isinstance(step, Bearing):
            raise ValueError("the table style has no row for a move along a bearing")
        if isinstance(step, Turn):
            return [_entry("face", _heading(step.to))] if step.to is not None else [_entry("turn", f"{step.by:g}")]
        if isinstance(step, Move):
            return [_table_move(step)]
        if isinstance(step, Offset):
            return [_entry(step.frame, str(step.forward), str(step.right), str(step.up))]
        if isinstance(step, Square):
            if step.frame == "body" and step.heading in ("turn-right", "turn-left"):
                turn = _entry("turn", "90" if step.heading == "turn-right" else "-90")
                legs = [_entry("body", str(step.side))] * 4
                return [legs[0], turn, legs[1], turn, legs[2], turn, legs[3]]
            out = []
            for leg, heading in zip(step.legs, square_leg_headings(step)):
                if heading is not None:
                    out.append(_entry("face", _heading(heading)))
                north, east = _leg_offset(leg, step.side)
                out.append(_entry(step.frame, str(north), str(east)))
            return out
        if isinstance(step, Shape):
            out = []
            if step.along_body_axes:
                return [_entry("body", *(f"{v:g}" for v in offset)) for offset in step.body_offsets()]
            if step.heading == "turn":
                for i, length in enumerate(step.lengths):
                    if i:
                        out.append(_entry("turn", f"{step.exterior * step.sense:g}"))
                    out.append(_entry("body", str(length)))
                return out
            for bearing, length, (north, east), heading in zip(step.bearings(), step.lengths, step.leg_offsets(),
                                                               step.leg_headings()):
                if heading is not None:
                    out.append(_entry("face", _heading(heading)))
                if bearing % 90 == 0:
                    out.append(_entry("world", str(int(north)), str(int(east))))
                else:
                    out.append(_entry("world", f"{length} * math.cos(math.radians({bearing:g}))",
                                      f"{length} * math.sin(math.radians({bearing:g}))"))
            return out
        if isinstance(step, Repeat):
            return [row for _ in range(step.times) for s in step.body for row in rows(s)]
        if isinstance(step, Again):
            return rows(steps[step.index])
        if isinstance(step, Return):
            return [_entry("goto", str(start_point if step.target is None else first[step.target + 1]))]
        if isinstance(step, Retrace):
            return [_entry("goto", str(first[index])) for index in step.moves]
        raise TypeError(step)

    for step in steps:
        first.append(len(entries))
        entries += rows(step)
    return entries


def compile_table(steps: tuple[Step, ...], comments: bool = False) -> str:
    """The table answer (not yet a program: ``prompt.program_text`` completes it)."""
    notes = [f"# {i + 1}. {describe(step)}" for i, step in enumerate(steps)] if comments else []
    return "\n".join([*notes, "steps = [" + ", ".join(table_entries(steps)) + "]"]) + "\n"


# Each program style and the prompt style its models are trained and run with
PROGRAM_STYLE_PROMPTS = {"blocks": "compact", "moves": "moves", "table": "table"}
PROGRAM_STYLES = tuple(PROGRAM_STYLE_PROMPTS)


def strip_comments(source: str) -> str:
    """Remove every comment (the paper's step 4); lines left empty by a removed comment go too."""
    lines = source.splitlines()
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type == tokenize.COMMENT:
            row, col = token.start
            lines[row - 1] = lines[row - 1][:col].rstrip() or "\0"
    return "\n".join(line for line in lines if line != "\0") + "\n"


@dataclass(frozen=True)
class Verification:
    ok: bool
    reason: str = ""


def moved_actions(actions: list[list[float]]) -> list[list[float]]:
    """The transitions that changed the pose at all (a turn to the current heading does not)."""
    return [a for a in actions if any(abs(v) > NOISELESS_EPSILON for v in a)]


def verify(source: str, expected: list[list[float]], tolerance: float = 1e-3,
           profile: RobotProfile = DRONE) -> Verification:
    """Run the program on ``profile``'s shadow vehicle; its skill calls must reproduce ``expected`` exactly."""
    flight = rehearse(source, profile=profile)
    if flight.error is not None:
        return Verification(False, f"program failed: {flight.error}")
    actions = moved_actions(flight.call_transitions)
    if len(actions) != len(expected):
        return Verification(False, f"{len(actions)} actions, expected {len(expected)}")
    for index, (action, want) in enumerate(zip(actions, expected)):
        if any(abs(a - w) > tolerance for a, w in zip(action, want)):
            return Verification(False, f"action {index + 1} is {action}, expected {want}")
    return Verification(True)


def verified_program(spec: TaskSpec, comments: bool, style: str = "blocks") -> tuple[str, Verification]:
    if style not in PROGRAM_STYLES:
        raise ValueError(f"unknown program style {style!r}; styles are {', '.join(PROGRAM_STYLES)}")
    if style == "table":
        source = compile_table(spec.steps, comments=True)
    else:
        source = compile_program(spec.steps, comments=True, moves=style == "moves")
    if not comments:
        source = strip_comments(source)
    return source, verify(program_text(source, PROGRAM_STYLE_PROMPTS[style]), spec.transitions)

