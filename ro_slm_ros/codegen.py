"""Plans (lists of world transitions) compiled to programs in one canonical, readable style; the
pieces of that style that the synthesis compiler (``synthesis.programs``) writes too."""
from __future__ import annotations

POSITION = "x, y, z = aw.get_drone_position()"


def shifted(base: str, magnitude: str, sign: int) -> str:
    """``base + magnitude``, or ``base - magnitude`` for a negative ``sign``."""
    return f"{base} + {magnitude}" if sign > 0 else f"{base} - {magnitude}"


def _offset(name: str, delta: float) -> str:
    delta = round(delta, 3)
    if delta == 0:
        return name
    return shifted(name, f"{abs(delta):g}", 1 if delta > 0 else -1)


def program_from_transitions(transitions: list[list[float]]) -> str:
    """One skill call per transition: a relative ``fly_to`` for a move, a relative ``set_yaw`` for a turn."""
    lines: list[str] = []
    for dx, dy, dz, dyaw in transitions:
        if any(round(d, 3) for d in (dx, dy, dz)):
            lines.append(POSITION)
            lines.append(f"aw.fly_to([{_offset('x', dx)}, {_offset('y', dy)}, {_offset('z', dz)}])")
        if round(dyaw, 3):
            lines.append(f"aw.set_yaw({_offset('aw.get_yaw()', dyaw)})")
    return "\n".join(lines) + "\n"
