"""Safety limits, and the guard that enforces them in front of every vehicle backend.

Pre-flight checks a whole plan against ``SafetyLimits`` (the drone) or ``RoverSafetyLimits``.
``SafetyGuard`` and ``RoverSafetyGuard`` check each motion command again, on their own, just before
it reaches the vehicle, so that no target outside the limits is ever commanded, whatever the plan
said.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from . import rover_contract
from .contract import GROUND_Z_M, skill_end_pose, wrap_delta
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


@dataclass(frozen=True)
class RoverSafetyLimits:
    geofence_radius_m: float = 10.0  # around the odom origin
    max_speed_m_s: float = rover_contract.SPEED_M_S
    max_yaw_rate_deg_s: float = rover_contract.YAW_RATE_DEG_S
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
    return radius_violation(limits.geofence_radius_m, x, y)


def radius_violation(radius_m: float, x: float, y: float) -> str | None:
    """Why (x, y) is farther than ``radius_m`` from home (the drone's, or the rover's odom origin), or None."""
    distance = math.hypot(x, y)
    if distance > radius_m:
        return (f"point ({x:.1f}, {y:.1f}) is {exact(distance, radius_m)} m from home, "
                f"beyond the {radius_m:g} m geofence")
    return None


def speed_violation(limits: RoverSafetyLimits,
                    trajectory: list[tuple[float, float, float, float, float]]) -> str | None:
    """Why a leg of the (time, x, y, z, yaw) trajectory drives or turns faster than the limits, or None."""
    for number, (a, b) in enumerate(zip(trajectory, trajectory[1:]), start=1):
        dt = b[0] - a[0]
        if dt <= 0:
            continue
        speed = math.dist(a[1:3], b[1:3]) / dt
        yaw_rate = abs(wrap_delta(b[4] - a[4])) / dt
        if speed > limits.max_speed_m_s * (1 + 1e-9):
            return f"leg {number} drives at {speed:.2f} m/s, over the {limits.max_speed_m_s:g} m/s speed limit"
        if yaw_rate > limits.max_yaw_rate_deg_s * (1 + 1e-9):
            return (f"leg {number} turns at {yaw_rate:.1f} deg/s, over the "
                    f"{limits.max_yaw_rate_deg_s:g} deg/s turn-rate limit")
    return None


def altitude_violation(limits: SafetyLimits, z: float) -> str | None:
    altitude = GROUND_Z_M - z
    if limits.min_altitude_m <= altitude <= limits.max_altitude_m:
        return None
    bound = limits.min_altitude_m if altitude < limits.min_altitude_m else limits.max_altitude_m
    return (f"altitude {exact(altitude, bound)} m is outside "
            f"[{limits.min_altitude_m:g}, {limits.max_altitude_m:g}] m")


class _Guard:
    """What both guards share: the reading that the next motion is resolved from."""

    def __init__(self, vehicle: Any):
        self.vehicle = vehicle
        self._read: Any = None

    def state(self):
        """The vehicle's state. The recorder reads it just before each motion call, and the
        mission checks that call against the plan from this reading; the next motion's target is
        resolved from the same reading, so that the target checked here, the target checked against
        the plan and the target sent are one target."""
        self._read = self.vehicle.state()
        return self._read

    def _reading(self):
        """The state the next motion is resolved from, used once: the recorder's reading, or a fresh one."""
        state, self._read = self._read or self.vehicle.state(), None
        return state


class SafetyGuard(_Guard):
    """Stands in front of a vehicle and refuses any motion whose target breaks the limits.

    Both the geofence (a disc or a box) and the altitude band are convex, so a straight leg between
    two points inside them stays inside: checking the target of each command is enough.
    """

    def __init__(self, vehicle: Any, limits: SafetyLimits):
        super().__init__(vehicle)
        self.limits = limits

    def get_yaw(self) -> float:
        return self.vehicle.get_yaw()

    def get_drone_position(self) -> list[float]:
        return self.vehicle.get_drone_position()

    def takeoff(self) -> None:
        self._check("takeoff", ())
        self.vehicle.takeoff()

    def land(self) -> None:
        self._read = None
        self.vehicle.land()

    def fly_to(self, point: list[float]) -> None:
        self._check("fly_to", (point,))
        self.vehicle.fly_to(point)

    def move(self, forward: float, right: float, up: float) -> None:
        # A relative move is sent as the world point it was checked as: resolving it again from a
        # later reading could send a target that neither check saw.
        self.vehicle.fly_to(self._check("move", (forward, right, up)))

    def set_yaw(self, deg: float) -> None:
        self._read = None
        self.vehicle.set_yaw(deg)

    def _check(self, name: str, args: tuple[Any, ...]) -> list[float]:
        """The checked target position of motion ``name``; SkillError if it breaks the limits."""
        state = self._reading()
        if name == "move" and not state.airborne:
            raise SkillError("aw.move() needs the vehicle airborne; call aw.takeoff() first")
        x, y, z, _ = skill_end_pose(name, args, state.pose, state.airborne)
        problem = geofence_violation(self.limits, x, y) or altitude_violation(self.limits, z)
        if problem:
            raise SkillError(f"safety guard refused aw.{name}: {problem}")
        return [x, y, z]


class RoverSafetyGuard(_Guard):
    """Stands in front of a rover and refuses any move whose target leaves the geofence (a disc, so
    checking the end of each straight leg is enough). The backend caps the speed. Relative motions
    are sent as the absolute target they were checked as (``move`` as ``move_to``, ``turn`` as
    ``turn_to``), resolved from one reading."""

    def __init__(self, rover: Any, limits: RoverSafetyLimits):
        super().__init__(rover)
        self.limits = limits

    def get_pose(self) -> list[float]:
        return self.vehicle.get_pose()

    def move(self, forward_m: float, left_m: float) -> None:
        x, y, _, _ = self._check("move", (forward_m, left_m))
        self.vehicle.move_to(x, y)

    def move_to(self, x: float, y: float) -> None:
        self._check("move_to", (x, y))
        self.vehicle.move_to(x, y)

    def turn(self, deg: float) -> None:
        self.vehicle.turn_to(self._check("turn", (deg,))[3])

    def turn_to(self, deg: float) -> None:
        self._read = None
        self.vehicle.turn_to(deg)

    def stop(self) -> None:
        self._read = None
        self.vehicle.stop()

    def _check(self, name: str, args: tuple[float, ...]) -> tuple[float, float, float, float]:
        """The checked end pose of motion ``name``; SkillError if it leaves the geofence."""
        end = rover_contract.skill_end_pose(name, args, self._reading().pose)
        problem = radius_violation(self.limits.geofence_radius_m, end[0], end[1])
        if problem:
            raise SkillError(f"safety guard refused {rover_contract.OBJECT}.{name}: {problem}")
        return end
