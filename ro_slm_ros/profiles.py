"""Robot profiles: everything that makes the runtime drive one kind of robot, in one place.

A profile pairs a skill contract (``contract.py`` for the drone's ``aw``, ``rover_contract.py`` for
the rover's ``gv``) with what derives from it: the shadow vehicle that rehearsal plans on, where
each skill call ends, the safety limits and their guard, the system prompts, the vehicle backends
the node may use and the simulator node. ``robot.profile`` chooses one; ``drone`` is the default,
and everything that takes a profile defaults to it. See docs/profiles.md.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from . import consistency, contract, rover_consistency, rover_contract
from .contract import SkillApi
from .prompt import PROMPT_STYLES, ROVER_PROMPT_STYLES
from .scoring import ROVER_RULES, RULES, Rule
from .safety import RoverSafetyGuard, RoverSafetyLimits, SafetyGuard, SafetyLimits
from .vehicles import Robot, VehicleState
from .vehicles.kinematic import BENCHMARK_START, ROVER_START, SimulatedRover, SimulatedVehicle

Pose = tuple[float, float, float, float]


@dataclass(frozen=True)
class RobotProfile:
    name: str
    api: SkillApi
    start: VehicleState  # where rehearsal starts when it is given no state
    shadow: Callable[[VehicleState], Robot]  # an instant kinematic vehicle at a state
    end_pose: Callable[[str, tuple, VehicleState], Pose]  # where a motion call from a state ends
    limits: SafetyLimits | RoverSafetyLimits  # the defaults
    guard: Callable[[Robot, Any], Any]  # the per-command safety check in front of the backend
    prompts: dict[str, Callable[[], str]]
    tuned_prompt: str  # the style of ``prompts`` that fine-tuned models are trained and run with
    backends: tuple[str, ...]  # the vehicle.backend values the node accepts
    simulator: Callable[..., Any]  # the simulator node (rclpy Node keyword arguments)
    flies: bool  # hold-or-land after an abort; a ground vehicle just stops
    # the instruction-plan check for self-correction (None: the greedy program only)
    consistency: Callable[[str, Any], list] | None
    rules: tuple[Rule, Rule]  # the reference and strict scoring rules at the robot's scale


def _drone_end_pose(name: str, args: tuple, state: VehicleState) -> Pose:
    return contract.skill_end_pose(name, args, state.pose, state.airborne)


def _rover_end_pose(name: str, args: tuple, state: VehicleState) -> Pose:
    return rover_contract.skill_end_pose(name, args, state.pose)


# The simulator nodes are imported when a composition asks for one, so that rehearsal (which the
# offline tools use) does not load rclpy.
def _drone_simulator(**kwargs: Any) -> Any:
    from .sim_vehicle_node import SimVehicleNode
    return SimVehicleNode(**kwargs)


def _rover_simulator(**kwargs: Any) -> Any:
    from .sim_rover_node import SimRoverNode
    return SimRoverNode(**kwargs)


DRONE = RobotProfile("drone", contract.API, BENCHMARK_START, SimulatedVehicle, _drone_end_pose,
                     SafetyLimits(), SafetyGuard, PROMPT_STYLES, "moves", ("sim", "mavlink"), _drone_simulator,
                     flies=True, consistency=consistency.check, rules=RULES)
ROVER = RobotProfile("rover", rover_contract.API, ROVER_START, SimulatedRover, _rover_end_pose,
                     RoverSafetyLimits(), RoverSafetyGuard, ROVER_PROMPT_STYLES, "rover-compact", ("cmd_vel",),
                     _rover_simulator, flies=False, consistency=rover_consistency.check, rules=ROVER_RULES)
PROFILES: dict[str, RobotProfile] = {profile.name: profile for profile in (DRONE, ROVER)}
