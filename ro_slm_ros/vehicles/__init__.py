"""Vehicle backends. Each one carries out its profile's skills and blocks until they are done.

``Robot`` is what every backend has; ``Vehicle`` is the drone (``contract.py``), ``Rover`` the
ground vehicle (``rover_contract.py``).

* ``kinematic.SimulatedVehicle``, ``kinematic.SimulatedRover``: in-process kinematic models,
  instant or real time.
* ``ros_sim.RosSimVehicle``: flies the ``roslm_sim_vehicle`` node over ROS topics and services.
* ``mavlink.MavlinkVehicle``: PX4 or ArduPilot through pymavlink.
* ``ros_rover.RosRover``: drives any rover on ``cmd_vel``/``odom``, ``roslm_sim_rover`` included.
"""
from __future__ import annotations

import abc
import math
import threading
import time
from dataclasses import dataclass
from typing import Callable

from .. import rover_contract
from ..contract import AIRBORNE_MIN_ALTITUDE_M, GROUND_Z_M, skill_end_pose, wrap_delta, wrap_heading
from ..errors import ProgramAborted, SkillError

POLL_PERIOD_S = 0.02
# A pose counts as reached once it is within tolerance and has stopped moving faster than this.
SETTLED_SPEED_M_S = 0.1
SETTLED_YAW_RATE_DEG_S = 2.0


@dataclass(frozen=True)
class VehicleState:
    """In the profile's world frame: the drone's NED with yaw clockwise from north, the rover's
    odom ENU with yaw counter-clockwise from east."""
    position: tuple[float, float, float]  # world, metres
    yaw_deg: float  # [0, 360)
    airborne: bool
    # As the vehicle reports them (not differenced from polls): world m/s and deg/s.
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    yaw_rate_deg_s: float = 0.0

    @property
    def pose(self) -> tuple[float, float, float, float]:
        return (*self.position, self.yaw_deg)

    @property
    def speed(self) -> float:
        return math.hypot(*self.velocity)

    @property
    def settled(self) -> bool:
        return self.speed < SETTLED_SPEED_M_S and abs(self.yaw_rate_deg_s) < SETTLED_YAW_RATE_DEG_S

    @staticmethod
    def from_pose(x: float, y: float, z: float, yaw_deg: float) -> "VehicleState":
        return VehicleState((x, y, z), wrap_heading(yaw_deg), GROUND_Z_M - z > AIRBORNE_MIN_ALTITUDE_M)


@dataclass(frozen=True)
class Tolerance:
    position_m: float = 0.3
    yaw_deg: float = 3.0

    def reached(self, state: VehicleState, position: tuple[float, float, float] | None,
                yaw_deg: float | None) -> bool:
        if position is not None:
            error = sum((a - b) ** 2 for a, b in zip(state.position, position)) ** 0.5
            if error > self.position_m:
                return False
        return yaw_deg is None or abs(wrap_delta(state.yaw_deg - yaw_deg)) <= self.yaw_deg


class Robot(abc.ABC):
    """What every backend has: a state, readiness, hold, a cancel event and the waits of its skills."""

    def __init__(self) -> None:
        self.cancel = threading.Event()

    @abc.abstractmethod
    def state(self) -> VehicleState:
        """The latest reported state; raises ``SkillError`` when it is missing or stale."""

    def readiness(self) -> str | None:
        """None when the vehicle can be planned against and flown, otherwise why not.

        Cheap and non-blocking: the node calls it from a timer before every pre-flight."""
        return None

    @abc.abstractmethod
    def hold(self) -> None:
        """Stop and hold the current pose (used after an abort; never raises ProgramAborted)."""

    def close(self) -> None:
        pass

    def _wait_until(self, reached: Callable[[], bool], timeout_s: float, what: str, abortable: bool = True) -> None:
        deadline = time.monotonic() + timeout_s
        while not reached():
            if abortable and self.cancel.is_set():
                raise ProgramAborted(f"aborted during {what}")
            if time.monotonic() > deadline:
                raise SkillError(f"{what} not reached within {timeout_s:g} s")
            time.sleep(POLL_PERIOD_S)


class Vehicle(Robot):
    """The drone: the skill target of the executor under the drone profile. Motion skills block
    until reached, aborted or timed out."""

    @abc.abstractmethod
    def takeoff(self) -> None: ...

    @abc.abstractmethod
    def land(self) -> None: ...

    @abc.abstractmethod
    def fly_to(self, point: list[float]) -> None: ...

    @abc.abstractmethod
    def set_yaw(self, deg: float) -> None: ...

    def move(self, forward: float, right: float, up: float) -> None:
        """The body offset resolved once, from the current state, and flown as ``fly_to`` of that
        point, so that every backend flies it the way it flies any straight leg."""
        self._require_airborne("aw.move()")
        state = self.state()
        self.fly_to(list(skill_end_pose("move", (forward, right, up), state.pose, state.airborne)[:3]))

    def get_yaw(self) -> float:
        return self.state().yaw_deg

    def get_drone_position(self) -> list[float]:
        return list(self.state().position)

    def _wait_for_pose(self, tolerance: Tolerance, position: tuple[float, float, float] | None,
                       yaw_deg: float | None, timeout_s: float, what: str,
                       while_waiting: Callable[[], None] = lambda: None) -> None:
        def settled() -> bool:
            while_waiting()
            state = self.state()
            return state.settled and tolerance.reached(state, position, yaw_deg)

        self._wait_until(settled, timeout_s, what)

    def _require_airborne(self, skill: str) -> None:
        if not self.state().airborne:
            raise SkillError(f"{skill} needs the vehicle airborne; call aw.takeoff() first")


class Rover(Robot):
    """The ground vehicle: the skill target under the rover profile. Each motion skill drives to the
    pose that ``rover_contract.skill_end_pose`` gives, through ``_drive``, and blocks until it is
    reached, aborted or timed out; ``stop`` is ``hold``."""

    def get_pose(self) -> list[float]:
        x, y, _, yaw = self.state().pose
        return [x, y, wrap_delta(yaw)]

    def move(self, forward_m: float, left_m: float) -> None:
        self._skill("move", forward_m, left_m)

    def move_to(self, x: float, y: float) -> None:
        self._skill("move_to", x, y)

    def turn(self, deg: float) -> None:
        self._skill("turn", deg)

    def turn_to(self, deg: float) -> None:
        self._skill("turn_to", deg)

    def stop(self) -> None:
        self.hold()

    def _skill(self, name: str, *args: float) -> None:
        start = self.state().pose
        target = rover_contract.skill_end_pose(name, args, start)
        self._drive(target, rover_contract.drive_time_s(start, target), f"{rover_contract.OBJECT}.{name}")

    @abc.abstractmethod
    def _drive(self, target: tuple[float, float, float, float], expected_s: float, what: str) -> None:
        """Drive to ``target`` (x, y, z, yaw) in about ``expected_s``; block until it is reached."""
