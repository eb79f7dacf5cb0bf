"""Safety limits, and the guard that enforces them in front of every vehicle backend.

Pre-flight checks a whole plan against ``SafetyLimits``. ``SafetyGuard`` checks each motion command
again, on its own, just before it reaches the vehicle, so that no target outside the limits is ever
commanded, whatever the plan said.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from .contract import GROUND_Z_M, skill_end_pose
from .errors import SkillError


@dataclass(frozen=True)
class SafetyLimits:
    min_altitude_m: float = 1.0
    max_altitude_m: float = 30.0
    geofence_radius_m: float = 50.0
    # (x_min, x_max, y_min, y_max) in world NED metres; replaces the radius when set.
    geofence_box: tuple[float, float, float, float] | None = None
    max_path_length_m: float = 300.0
    max_actions: int = 40


def exact(value: float, limit: float) -> str:
    """``value`` with as many decimals as it takes to tell it from ``limit`` (50.0001, not 50.0)."""
    for decimals in range(1, 10):
        text = f"{value:.{decimals}f}"
        if float(text) != limit:
            return text
    return repr(value)


def geofence_violation(limits: SafetyLimits, x: float, y: float) -> str | None:
    """Why the horizontal point (x, y) is outside the geofence, or None."""
    if limits.geofence_box is not None:
        x_min, x_max, y_min, y_max = limits.geofence_box
        if not (x_min <= x <= x_max and y_min <= y <= y_max):
            return f"point ({x:.1f}, {y:.1f}) leaves the geofence box {list(limits.geofence_box)}"
        return None
    distance = math.hypot(x, y)
    if distance > limits.geofence_radius_m:
        return (f"point ({x:.1f}, {y:.1f}) is {exact(distance, limits.geofence_radius_m)} m from home, "
                f"beyond the {limits.geofence_radius_m:g} m geofence")
    return None


def altitude_violation(limits: SafetyLimits, z: float) -> str | None:
    altitude = GROUND_Z_M - z
    if limits.min_altitude_m <= altitude <= limits.max_altitude_m:
        return None
    bound = limits.min_altitude_m if altitude < limits.min_altitude_m else limits.max_altitude_m
    return (f"altitude {exact(altitude, bound)} m is outside "
            f"[{limits.min_altitude_m:g}, {limits.max_altitude_m:g}] m")


class SafetyGuard:
    """Stands in front of a vehicle and refuses any motion whose target breaks the limits.

    Both the geofence (a disc or a box) and the altitude band are convex, so a straight leg between
    two points inside them stays inside: checking the target of each command is enough.
    """

    def __init__(self, vehicle: Any, limits: SafetyLimits):
        self.vehicle = vehicle
        self.limits = limits

    def state(self):
        return self.vehicle.state()

    def get_yaw(self) -> float:
        return self.vehicle.get_yaw()

    def get_drone_position(self) -> list[float]:
        return self.vehicle.get_drone_position()

    def takeoff(self) -> None:
        self._check("takeoff", ())
        self.vehicle.takeoff()

    def land(self) -> None:
        self.vehicle.land()

    def fly_to(self, point: list[float]) -> None:
        self._check("fly_to", (point,))
        self.vehicle.fly_to(point)

    def set_yaw(self, deg: float) -> None:
        self.vehicle.set_yaw(deg)

    def _check(self, name: str, args: tuple[Any, ...]) -> None:
        state = self.vehicle.state()
        x, y, z, _ = skill_end_pose(name, args, state.pose, state.airborne)
        problem = geofence_violation(self.limits, x, y) or altitude_violation(self.limits, z)
        if problem:
            raise SkillError(f"safety guard refused aw.{name}: {problem}")
