"""The drone's skill contract: the one definition of the ``aw`` API that programs are written against.

Everything that names a skill derives from ``SKILLS``: the system prompt, the executor whitelist,
the kinematic simulator, the ROS and MAVLink backends and the README's API section (checked by
``test/test_contract.py``). ``Param``, ``Skill`` and ``SkillApi`` are shared with the rover's
contract (``rover_contract.py``); ``profiles.py`` pairs each contract with its robot.

Frames and units
----------------
* World frame: local NED (x north, y east, z down), metres, origin at home on the ground.
* Body frame: x forward, y right, z up, metres. ``body_to_world`` converts a body offset, and
  ``aw.move`` flies one.
* Yaw: degrees in [0, 360), 0 = north, positive clockwise seen from above.
* A state transition is ``[dx, dy, dz, dyaw]``: NED metres and degrees wrapped to (-180, 180].
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

FLY_SPEED_M_S = 2.0
YAW_RATE_DEG_S = 45.0
VERTICAL_SPEED_M_S = 1.0
TAKEOFF_ALTITUDE_M = 3.0
GROUND_Z_M = 0.0
AIRBORNE_MIN_ALTITUDE_M = 0.2
# A skill call is an action when it moves the vehicle more than MOVE_EPSILON_M or turns it more
# than TURN_EPSILON_DEG; less is a backend settling on its target, not a step of the program.
MOVE_EPSILON_M = 0.05
TURN_EPSILON_DEG = 0.5
# Synthesis checks exactly, on plan geometry and the noiseless kinematic vehicle: there a smaller
# change (metres or degrees) is float rounding, and a larger one, however small, a step.
NOISELESS_EPSILON = 1e-6

TAKEOFF_WHILE_AIRBORNE = (
    "If the vehicle is already airborne, aw.takeoff() does nothing: it holds the current pose and "
    "records no action. The benchmark's recorded 1.5 m AirSim take-off climb is therefore not an "
    "expected action in this project's suites."
)


@dataclass(frozen=True)
class Param:
    name: str
    kind: str  # "vector3" or "number"
    unit: str


@dataclass(frozen=True)
class Skill:
    name: str
    params: tuple[Param, ...]
    returns: str
    moves: bool
    summary: str
    api: str = "aw"  # the object that programs call the skill on

    @property
    def signature(self) -> str:
        return f"{self.api}.{self.name}({', '.join(p.name for p in self.params)})"


@dataclass(frozen=True)
class SkillApi:
    """The object that a profile's programs call (``aw``, ``gv``) and its skills, for the executor
    and the recording layer."""
    object_name: str
    skills: dict[str, Skill]

    @cached_property
    def motion_skills(self) -> frozenset[str]:
        return frozenset(name for name, skill in self.skills.items() if skill.moves)

    @cached_property
    def queries(self) -> frozenset[str]:
        return frozenset(name for name, skill in self.skills.items() if not skill.moves)


SKILLS: dict[str, Skill] = {
    skill.name: skill
    for skill in (
        Skill("takeoff", (), "None", True,
              f"Arm and climb vertically {TAKEOFF_ALTITUDE_M:g} m from the ground. "
              "Does nothing if already airborne."),
        Skill("land", (), "None", True,
              f"Descend vertically at {VERTICAL_SPEED_M_S:g} m/s and land below the current position."),
        Skill("fly_to", (Param("point", "vector3", "m, world NED"),), "None", True,
              f"Fly in a straight line to the absolute world NED point [x, y, z] at "
              f"{FLY_SPEED_M_S:g} m/s, keeping the heading. z is down: z = -10 is 10 m above home."),
        Skill("move", (Param("forward", "number", "m, body"), Param("right", "number", "m, body"),
                       Param("up", "number", "m, body")), "None", True,
              f"Fly in a straight line by the body-frame offset (forward, right, up) from the current "
              f"position at {FLY_SPEED_M_S:g} m/s, keeping the heading: aw.fly_to of that world point."),
        Skill("get_yaw", (), "float, degrees in [0, 360)", False,
              "Current heading: 0 = north, 90 = east, clockwise positive."),
        Skill("set_yaw", (Param("deg", "number", "degrees, absolute"),), "None", True,
              f"Turn in place to the absolute heading deg, the short way round, at "
              f"{YAW_RATE_DEG_S:g} deg/s."),
        Skill("get_drone_position", (), "list [x, y, z], m, world NED", False,
              "Current position in the world NED frame."),
    )
}
MOTION_SKILLS = frozenset(name for name, skill in SKILLS.items() if skill.moves)
API = SkillApi("aw", SKILLS)


def wrap_heading(deg: float) -> float:
    """Heading in [0, 360)."""
    heading = math.fmod(deg, 360.0)
    if heading < 0:
        heading += 360.0
    return 0.0 if heading >= 360.0 else heading


def wrap_delta(deg: float) -> float:
    """Angle difference in (-180, 180]."""
    delta = math.fmod(deg, 360.0)
    if delta <= -180.0:
        delta += 360.0
    elif delta > 180.0:
        delta -= 360.0
    return delta


def body_to_world(offset_frd_up: tuple[float, float, float], yaw_deg: float) -> tuple[float, float, float]:
    """Body offset (forward, right, up) at heading yaw_deg -> world NED offset (dx, dy, dz)."""
    forward, right, up = offset_frd_up
    yaw = math.radians(yaw_deg)
    return (forward * math.cos(yaw) - right * math.sin(yaw),
            forward * math.sin(yaw) + right * math.cos(yaw),
            -up)


def transition(before: tuple[float, float, float, float], after: tuple[float, float, float, float]) -> list[float]:
    """[dx, dy, dz, dyaw] between two (x, y, z, yaw) states."""
    return [after[0] - before[0], after[1] - before[1], after[2] - before[2],
            wrap_delta(after[3] - before[3])]


def skill_end_pose(name: str, args: tuple, pose: tuple[float, float, float, float],
                   airborne: bool) -> tuple[float, float, float, float]:
    """The (x, y, z, yaw) that motion skill ``name`` called with ``args`` at ``pose`` ends at."""
    x, y, z, yaw = pose
    if name == "fly_to":
        return (*args[0], yaw)
    if name == "move":
        dx, dy, dz = body_to_world((args[0], args[1], args[2]), yaw)
        return (x + dx, y + dy, z + dz, yaw)
    if name == "set_yaw":
        return (x, y, z, wrap_heading(args[0]))
    if name == "takeoff":
        return pose if airborne else (x, y, GROUND_Z_M - TAKEOFF_ALTITUDE_M, yaw)
    if name == "land":
        return (x, y, GROUND_Z_M, yaw)
    raise ValueError(f"{name} is not a motion skill")


def skill_table(skills: dict[str, Skill]) -> str:
    """A markdown table of ``skills``: call, what it returns, what it does."""
    lines = ["| call | returns | what it does |", "|---|---|---|"]
    lines += [f"| `{s.signature}` | {s.returns} | {s.summary} |" for s in skills.values()]
    return "\n".join(lines)


def api_reference_markdown() -> str:
    """The skill table used by the system prompt and the README's API section."""
    return skill_table(SKILLS)


def frame_rules() -> str:
    return (
        "World frame: NED. x points north, y points east, z points down, in metres. "
        "Body frame: x forward, y right, z up. "
        "Yaw is in degrees: 0 = north, 90 = east, 180 = south, 270 = west; clockwise is positive. "
        "To move by a body offset (forward f, right r, up u) at heading yaw: "
        "dx = f*cos(yaw) - r*sin(yaw), dy = f*sin(yaw) + r*cos(yaw), dz = -u. "
        "'Up' in the world frame is negative z."
    )
