"""Ground-truth code (F2): task specs compiled to one canonical program style, verified by execution.

The style: ``import math`` first, then one block per step, positions read right before each move,
absolute ``set_yaw`` for stated headings and relative ``set_yaw(aw.get_yaw() +/- a)`` for turns.
The style is chosen so that a small model copies fixed text and only fills in numbers and signs:

* every body-frame move is the same line, ``BODY_TARGET``, after ``forward, right, up = ...``;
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

from ..evaluation.scoring import fly
from .tasks import OPPOSITE, Land, Move, Square, Step, TakeOff, TaskSpec, Turn

POSITION = "x, y, z = aw.get_drone_position()"
YAW = "yaw = math.radians(aw.get_yaw())"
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


def _term(base: str, amount: str, sign: int) -> str:
    return f"{base} + {amount}" if sign > 0 else f"{base} - {amount}"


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


def _move_lines(move: Move) -> list[str]:
    d = str(move.distance)
    if move.direction in ("up", "down"):
        return [POSITION, f"aw.fly_to([x, y, {_term('z', d, -1 if move.direction == 'up' else 1)}])"]
    if move.frame == "body":
        return [POSITION, YAW, f"forward, right, up = {', '.join(_body_offset_exprs(move))}", BODY_TARGET]
    x_expr, y_expr = _world_xy(move.direction, d)
    return [POSITION, f"aw.fly_to([{x_expr}, {y_expr}, z])"]


def _leg_offset(direction: str, side: int) -> tuple[int, int]:
    return {"forward": (side, 0), "backward": (-side, 0), "right": (0, side), "left": (0, -side)}[direction]


def _relation(square: Square, previous: Square) -> str | None:
    if square.relation == "figure-8":
        return "figure-8 negated" if square.legs[0] == OPPOSITE[previous.legs[0]] else "figure-8 reversed"
    return square.relation


def _square_lines(square: Square, previous: Square | None) -> list[str]:
    """``previous``: the last world-frame square before this one, whose ``legs`` the program holds."""
    side = str(square.side)
    if square.frame == "body" and square.heading in ("turn-right", "turn-left"):
        sign = "+" if square.heading == "turn-right" else "-"
        return ["for side in range(4):",
                "    if side > 0:",
                f"        aw.set_yaw(aw.get_yaw() {sign} 90)",
                f"    {POSITION}", f"    {YAW}", f"    forward, right, up = {side}, 0, 0", f"    {BODY_TARGET}"]
    offsets = [_leg_offset(leg, square.side) for leg in square.legs]
    if square.frame == "body":
        table = ", ".join(f"({f}, {r})" for f, r in offsets)
        return [YAW, "up = 0", f"for forward, right in [{table}]:", f"    {POSITION}", f"    {BODY_TARGET}"]
    relation = _relation(square, previous) if previous is not None else None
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
    if turn.to is not None:
        return [f"aw.set_yaw({_heading(turn.to)})"]
    return [f"aw.set_yaw({_term('aw.get_yaw()', f'{abs(turn.by):g}', 1 if turn.by > 0 else -1)})"]


def describe(step: Step) -> str:
    """A short English comment for a step (the ``--keep-comments`` variant)."""
    if isinstance(step, TakeOff):
        return "take off"
    if isinstance(step, Land):
        return "land"
    if isinstance(step, Turn):
        if step.to is not None:
            return f"face heading {_heading(step.to)} degrees"
        return f"turn {abs(step.by):g} degrees {'clockwise' if step.by > 0 else 'counterclockwise'}"
    if isinstance(step, Move):
        where = f" at {step.angle} degrees {step.vertical}" if step.angle is not None else ""
        return f"move {step.distance} m {step.direction}{where} in the {step.frame} frame"
    rule = {"none": "", "travel": ", facing the direction of travel", "opposite": ", facing backward",
            "inside": ", facing the inside", "turn-right": ", turning right at corners",
            "turn-left": ", turning left at corners"}[step.heading]
    return f"{step.side} m square in the {step.frame} frame: {', '.join(step.legs)}{rule}"


def compile_program(steps: tuple[Step, ...], comments: bool = False) -> str:
    blocks: list[list[str]] = []
    previous_square: Square | None = None
    for step in steps:
        if isinstance(step, TakeOff):
            lines = ["aw.takeoff()"]
        elif isinstance(step, Land):
            lines = ["aw.land()"]
        elif isinstance(step, Turn):
            lines = _turn_lines(step)
        elif isinstance(step, Move):
            lines = _move_lines(step)
        else:
            lines = _square_lines(step, previous_square)
            if step.frame == "world":
                previous_square = step
        blocks.append(([f"# {describe(step)}"] if comments else []) + lines)
    # Always imported, so that the first token a model writes does not have to anticipate whether
    # some later step needs trigonometry.
    body = ["import math"] + [line for block in blocks for line in block]
    return "\n".join(body) + "\n"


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
    return [a for a in actions if any(abs(v) > 1e-6 for v in a)]


def verify(source: str, expected: list[list[float]], tolerance: float = 1e-3) -> Verification:
    """Run the program on the kinematic simulator; its skill calls must reproduce ``expected`` exactly."""
    flight = fly(source)
    if flight.error is not None:
        return Verification(False, f"program failed: {flight.error}")
    actions = moved_actions(flight.call_actions)
    if len(actions) != len(expected):
        return Verification(False, f"{len(actions)} actions, expected {len(expected)}")
    for index, (action, want) in enumerate(zip(actions, expected)):
        if any(abs(a - w) > tolerance for a, w in zip(action, want)):
            return Verification(False, f"action {index + 1} is {action}, expected {want}")
    return Verification(True)


def verified_program(spec: TaskSpec, comments: bool) -> tuple[str, Verification]:
    source = compile_program(spec.steps, comments=True)
    if not comments:
        source = strip_comments(source)
    return source, verify(source, spec.transitions)

