"""Ground-truth code (F2): task specs compiled to one canonical program style, verified by execution.

The style: ``import math`` first, then one block per step, positions read right before each move, body-frame offsets turned
into world offsets with the current yaw at run time, absolute ``set_yaw`` for stated headings and
relative ``set_yaw(aw.get_yaw() +/- a)`` for turns, and each square as one loop over a table of its
legs.
"""
from __future__ import annotations

import io
import tokenize
from dataclasses import dataclass

from ..evaluation.scoring import fly
from .tasks import Land, Move, Square, Step, TakeOff, TaskSpec, Turn, square_leg_headings

POSITION = "x, y, z = aw.get_drone_position()"
YAW = "yaw = math.radians(aw.get_yaw())"
BODY_TARGET = "aw.fly_to([x + {f} * math.cos(yaw) - {r} * math.sin(yaw), y + {f} * math.sin(yaw) + {r} * math.cos(yaw), z])"


def _term(base: str, amount: str, sign: int) -> str:
    return f"{base} + {amount}" if sign > 0 else f"{base} - {amount}"


def _body_xy(direction: str, amount: str) -> tuple[str, str]:
    """World x and y expressions for ``amount`` m in a body direction at heading ``yaw``."""
    return {
        "forward": (f"x + {amount} * math.cos(yaw)", f"y + {amount} * math.sin(yaw)"),
        "backward": (f"x - {amount} * math.cos(yaw)", f"y - {amount} * math.sin(yaw)"),
        "right": (f"x - {amount} * math.sin(yaw)", f"y + {amount} * math.cos(yaw)"),
        "left": (f"x + {amount} * math.sin(yaw)", f"y - {amount} * math.cos(yaw)"),
    }[direction]


def _world_xy(direction: str, amount: str) -> tuple[str, str]:
    return {"forward": (f"x + {amount}", "y"), "backward": (f"x - {amount}", "y"),
            "right": ("x", f"y + {amount}"), "left": ("x", f"y - {amount}")}[direction]


def _heading(deg: float) -> str:
    return f"{deg:g}"


def _move_lines(move: Move) -> list[str]:
    d = str(move.distance)
    if move.direction in ("up", "down"):
        return [POSITION, f"aw.fly_to([x, y, {_term('z', d, -1 if move.direction == 'up' else 1)}])"]
    if move.angle is not None:
        vertical_sign = -1 if move.vertical == "up" else 1
        part = "side" if move.plane == "YZ" else "ahead"
        x_expr, y_expr = _body_xy(move.direction, part)
        return [POSITION, YAW, f"angle = math.radians({move.angle})",
                f"{part} = {d} * math.cos(angle)",
                f"aw.fly_to([{x_expr}, {y_expr}, {_term('z', f'{d} * math.sin(angle)', vertical_sign)}])"]
    if move.frame == "body":
        x_expr, y_expr = _body_xy(move.direction, d)
        return [POSITION, YAW, f"aw.fly_to([{x_expr}, {y_expr}, z])"]
    x_expr, y_expr = _world_xy(move.direction, d)
    return [POSITION, f"aw.fly_to([{x_expr}, {y_expr}, z])"]


def _leg_offset(direction: str, side: int) -> tuple[int, int]:
    return {"forward": (side, 0), "backward": (-side, 0), "right": (0, side), "left": (0, -side)}[direction]


def _square_lines(square: Square) -> list[str]:
    side = str(square.side)
    if square.frame == "body" and square.heading in ("turn-right", "turn-left"):
        sign = "+" if square.heading == "turn-right" else "-"
        return ["for side in range(4):",
                "    if side > 0:",
                f"        aw.set_yaw(aw.get_yaw() {sign} 90)",
                f"    {POSITION}", f"    {YAW}",
                f"    aw.fly_to([x + {side} * math.cos(yaw), y + {side} * math.sin(yaw), z])"]
    offsets = [_leg_offset(leg, square.side) for leg in square.legs]
    if square.frame == "body":
        table = ", ".join(f"({f}, {r})" for f, r in offsets)
        return [YAW, f"for f, r in [{table}]:", f"    {POSITION}", f"    {BODY_TARGET.format(f='f', r='r')}"]
    headings = square_leg_headings(square)
    if headings[0] is None:
        table = ", ".join(f"({dx}, {dy})" for dx, dy in offsets)
        return [f"for dx, dy in [{table}]:", f"    {POSITION}", "    aw.fly_to([x + dx, y + dy, z])"]
    table = ", ".join(f"({_heading(h)}, {dx}, {dy})" for h, (dx, dy) in zip(headings, offsets))
    return [f"for heading, dx, dy in [{table}]:", "    aw.set_yaw(heading)", f"    {POSITION}",
            "    aw.fly_to([x + dx, y + dy, z])"]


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
            lines = _square_lines(step)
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

