"""Flown path against the expected path: top view and altitude, as a PNG."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

def expected_path(transitions: list[list[float]], start: tuple[float, float, float]) -> list[tuple[float, float, float]]:
    x, y, z = start
    path = [(x, y, z)]
    for dx, dy, dz, _ in transitions:
        x, y, z = x + dx, y + dy, z + dz
        path.append((x, y, z))
    return path


MIN_SPAN_M = 6.0


def _square_limits(axes, xs: list[float], ys: list[float]) -> None:
    """Equal scales on both axes, at least MIN_SPAN_M wide, so a pure turn still gives a readable plot."""
    span = max(max(xs) - min(xs), max(ys) - min(ys), MIN_SPAN_M) / 2 + 1.0
    cx, cy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2
    axes.set_xlim(cx - span, cx + span)
    axes.set_ylim(cy - span, cy + span)
    axes.set_aspect("equal")


def plot_flight(flight, task, path: Path, enu: bool = False) -> Path:
    """``enu``: positions are (east, north, up), as the rover's odom; otherwise NED, as the drone's."""
    path.parent.mkdir(parents=True, exist_ok=True)
    expected = expected_path(task.expected, flight.start.position)
    flown = [(p[1], p[2], p[3]) for p in flight.trajectory]
    if enu:  # to (north, east, down), the axes drawn below
        expected, flown = ([(p[1], p[0], -p[2]) for p in points] for points in (expected, flown))
    figure, (top, side) = plt.subplots(1, 2, figsize=(10, 4.5))
    for points, style, label in ((expected, "o--", "expected"), (flown, ".-", "flown")):
        top.plot([p[1] for p in points], [p[0] for p in points], style, label=label)
        side.plot(range(len(points)), [-p[2] for p in points], style, label=label)
    top.set(xlabel="east (m)", ylabel="north (m)", title="top view")
    _square_limits(top, [p[1] for p in expected + flown], [p[0] for p in expected + flown])
    side.set(xlabel="action", ylabel="altitude (m)", title="altitude")
    top.legend()
    figure.suptitle(f"{task.id}: {task.instruction[:90]}{'...' if len(task.instruction) > 90 else ''}", fontsize=9)
    figure.tight_layout()
    figure.savefig(path, dpi=80)
    plt.close(figure)
    return path
