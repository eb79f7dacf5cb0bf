"""Deterministic kinematic vehicles: straight lines at the contract speed, turns at the yaw rate.
``SimulatedVehicle`` is the drone, ``SimulatedRover`` the rover (the rover contract's speeds)."""
from __future__ import annotations

import math
import threading
import time

from .. import rover_contract
from ..contract import (FLY_SPEED_M_S, GROUND_Z_M, TAKEOFF_ALTITUDE_M, VERTICAL_SPEED_M_S,
                        YAW_RATE_DEG_S, wrap_delta, wrap_heading)
from ..errors import ProgramAborted
from . import POLL_PERIOD_S, Robot, Rover, Tolerance, Vehicle, VehicleState

BENCHMARK_START = VehicleState((0.0, 0.0, -10.0), 0.0, True)
ROVER_START = VehicleState((0.0, 0.0, 0.0), 0.0, False)


class KinematicModel:
    """Point-mass model that moves toward one setpoint. Not thread-safe; callers hold a lock."""

    def __init__(self, start: VehicleState = BENCHMARK_START):
        self.position = list(start.position)
        self.yaw_deg = start.yaw_deg
        self.time_s = 0.0
        self._target_position: list[float] | None = None
        self._target_yaw: float | None = None
        self._speed = FLY_SPEED_M_S
        self._yaw_rate = YAW_RATE_DEG_S

    def state(self) -> VehicleState:
        return VehicleState.from_pose(*self.position, self.yaw_deg)

    def command(self, position: list[float] | None = None, yaw_deg: float | None = None,
                speed_m_s: float = FLY_SPEED_M_S, yaw_rate_deg_s: float = YAW_RATE_DEG_S) -> None:
        self._target_position = list(position) if position is not None else None
        self._target_yaw = wrap_heading(yaw_deg) if yaw_deg is not None else None
        self._speed = speed_m_s
        self._yaw_rate = yaw_rate_deg_s

    def command_takeoff(self) -> bool:
        """Start a take-off; False (and nothing changes) when already airborne."""
        if self.state().airborne:
            return False
        self.command([self.position[0], self.position[1], GROUND_Z_M - TAKEOFF_ALTITUDE_M],
                     None, VERTICAL_SPEED_M_S)
        return True

    def command_land(self) -> None:
        self.command([self.position[0], self.position[1], GROUND_Z_M], None, VERTICAL_SPEED_M_S)

    def hold(self) -> None:
        self.command(None, None)

    def remaining_time_s(self) -> float:
        move = 0.0
        if self._target_position is not None:
            move = math.dist(self.position, self._target_position) / self._speed
        turn = 0.0
        if self._target_yaw is not None:
            turn = abs(wrap_delta(self._target_yaw - self.yaw_deg)) / self._yaw_rate
        return max(move, turn)

    def step(self, dt: float) -> None:
        self.time_s += dt
        if self._target_position is not None:
            distance = math.dist(self.position, self._target_position)
            travel = self._speed * dt
            if distance <= travel:
                self.position = list(self._target_position)
            else:
                self.position = [p + (t - p) * travel / distance
                                 for p, t in zip(self.position, self._target_position)]
        if self._target_yaw is not None:
            error = wrap_delta(self._target_yaw - self.yaw_deg)
            turn = self._yaw_rate * dt
            self.yaw_deg = self._target_yaw if abs(error) <= turn else wrap_heading(
                self.yaw_deg + math.copysign(turn, error))

    def settle(self) -> None:
        """Jump to the end of the current motion, advancing the clock by the time it takes."""
        self.time_s += self.remaining_time_s()
        if self._target_position is not None:
            self.position = list(self._target_position)
        if self._target_yaw is not None:
            self.yaw_deg = self._target_yaw


class KinematicRobot(Robot):
    """In-process robot on ``KinematicModel``. ``realtime=False`` completes every skill at once."""

    def __init__(self, start: VehicleState = BENCHMARK_START, realtime: bool = False,
                 tolerance: Tolerance = Tolerance(position_m=1e-6, yaw_deg=1e-6)):
        super().__init__()
        self.model = KinematicModel(start)
        self.realtime = realtime
        self.tolerance = tolerance
        self.trajectory: list[tuple[float, float, float, float, float]] = []
        self._lock = threading.Lock()
        self._record()

    def state(self) -> VehicleState:
        with self._lock:
            return self.model.state()

    def hold(self) -> None:
        with self._lock:
            self.model.hold()
            self._record()

    def _complete(self, what: str) -> None:
        if not self.realtime:
            with self._lock:
                self.model.settle()
                self._record()
            return
        last = time.monotonic()
        while True:
            if self.cancel.is_set():
                self.hold()
                raise ProgramAborted(f"aborted during {what}")
            time.sleep(POLL_PERIOD_S)
            now = time.monotonic()
            with self._lock:
                self.model.step(now - last)
                self._record()
                if self.model.remaining_time_s() == 0.0:
                    return
            last = now

    def _record(self) -> None:
        self.trajectory.append((self.model.time_s, *self.model.position, self.model.yaw_deg))


class SimulatedVehicle(KinematicRobot, Vehicle):
    """The drone on ``KinematicModel``."""

    def takeoff(self) -> None:
        with self._lock:
            started = self.model.command_takeoff()
        if started:
            self._complete("take-off")

    def land(self) -> None:
        self._require_airborne("aw.land()")
        with self._lock:
            self.model.command_land()
        self._complete("landing")

    def fly_to(self, point: list[float]) -> None:
        self._require_airborne("aw.fly_to()")
        with self._lock:
            self.model.command(point, None)
        self._complete("fly_to")

    def set_yaw(self, deg: float) -> None:
        self._require_airborne("aw.set_yaw()")
        with self._lock:
            self.model.command(None, deg)
        self._complete("set_yaw")


class SimulatedRover(KinematicRobot, Rover):
    """The rover on ``KinematicModel``, at the rover contract's speed and turn rate."""

    def __init__(self, start: VehicleState = ROVER_START, realtime: bool = False,
                 tolerance: Tolerance = Tolerance(position_m=1e-6, yaw_deg=1e-6)):
        super().__init__(start, realtime, tolerance)

    def _drive(self, target: tuple[float, float, float, float], expected_s: float, what: str) -> None:
        with self._lock:
            self.model.command(list(target[:3]), target[3], rover_contract.SPEED_M_S, rover_contract.YAW_RATE_DEG_S)
        self._complete(what)
