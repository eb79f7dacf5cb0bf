"""The rover's skill contract: the ``gv`` API of a holonomic ground vehicle, in ROS conventions.

A small omnidirectional (mecanum) base such as a Yahboom ROSMASTER X3, driven through
``geometry_msgs/Twist`` on ``cmd_vel`` and localised by ``nav_msgs/Odometry`` on ``odom``.
Everything that names a rover skill derives from ``SKILLS``: the prompt, the executor whitelist
under ``robot.profile: rover``, the kinematic shadow rover, the ROS backend and docs/profiles.md.

Frames and units (REP-103, REP-105)
-----------------------------------
* World frame: ``odom``, ENU (x east, y north, z up), metres; the rover stays on the ground, z = 0.
* Body frame (``base_link``): x forward, y left, z up. ``body_to_odom`` converts a body offset.
* Yaw: degrees, counter-clockwise from +x (east) seen from above. ``gv.get_pose()`` reports it in
  (-180, 180], as ROS tools do; the shared ``VehicleState`` keeps it in [0, 360).
* A state transition is ``[dx, dy, dz, dyaw]`` as for the drone, in odom ENU, with dz = 0.
"""
from __future__ import annotations

import math

from .contract import Param, Skill, SkillApi, skill_table, wrap_delta, wrap_heading

OBJECT = "gv"
Pose = tuple[float, float, float, float]  # x, y, z, yaw_deg
SPEED_M_S = 0.5
YAW_RATE_DEG_S = 60.0
# What the simulated rover can do to change speed; the shadow rover changes speed at once.
ACCELERATION_M_S2 = 1.0
YAW_ACCELERATION_DEG_S2 = 180.0

SKILLS: dict[str, Skill] = {
    skill.name: skill
    for skill in (
        Skill("get_pose", (), "list [x, y, yaw_deg]: m, odom; degrees in (-180, 180]", False,
              "Current position in the odom frame and heading, counter-clockwise from east.", OBJECT),
        Skill("move", (Param("forward_m", "number", "m, body"), Param("left_m", "number", "m, body")),
              "None", True,
              f"Drive in a straight line by forward_m ahead and left_m to the left of the rover at "
              f"{SPEED_M_S:g} m/s, keeping the heading (the base is holonomic). Negative values go "
              "back or right.", OBJECT),
        Skill("move_to", (Param("x", "number", "m, odom"), Param("y", "number", "m, odom")), "None", True,
              f"Drive in a straight line to the absolute odom point (x, y) at {SPEED_M_S:g} m/s, "
              "keeping the heading.", OBJECT),
        Skill("turn", (Param("deg", "number", "degrees, relative"),), "None", True,
              f"Turn in place by deg at {YAW_RATE_DEG_S:g} deg/s, counter-clockwise (left) positive. "
              "Like turn_to it takes the short way to the resulting heading: turn(270) is turn(-90).",
              OBJECT),
        Skill("turn_to", (Param("deg", "number", "degrees, absolute"),), "None", True,
              f"Turn in place to the absolute heading deg (0 = east, 90 = north), the short way "
              f"round, at {YAW_RATE_DEG_S:g} deg/s.", OBJECT),
        Skill("stop", (), "None", True, "Stop and stand still.", OBJECT),
    )
}
API = SkillApi(OBJECT, SKILLS)


def body_to_odom(forward_m: float, left_m: float, yaw_deg: float) -> tuple[float, float]:
    """Body offset (forward, left) at heading yaw_deg -> odom offset (dx, dy)."""
    yaw = math.radians(yaw_deg)
    return (forward_m * math.cos(yaw) - left_m * math.sin(yaw),
            forward_m * math.sin(yaw) + left_m * math.cos(yaw))


def skill_end_pose(name: str, args: tuple, pose: Pose) -> Pose:
    """The (x, y, z, yaw) that motion skill ``name`` called with ``args`` at ``pose`` ends at."""
    x, y, z, yaw = pose
    if name == "move":
        dx, dy = body_to_odom(args[0], args[1], yaw)
        return (x + dx, y + dy, z, yaw)
    if name == "move_to":
        return (args[0], args[1], z, yaw)
    if name == "turn":
        return (x, y, z, wrap_heading(yaw + args[0]))
    if name == "turn_to":
        return (x, y, z, wrap_heading(args[0]))
    if name == "stop":
        return pose
    raise ValueError(f"{name} is not a rover motion skill")


def drive_time_s(start: Pose, end: Pose) -> float:
    """How long the rover takes from ``start`` to ``end`` at the contract speeds."""
    return max(math.dist(start[:2], end[:2]) / SPEED_M_S, abs(wrap_delta(end[3] - start[3])) / YAW_RATE_DEG_S)


def api_reference_markdown() -> str:
    """The rover's skill table, for its system prompt and docs/profiles.md."""
    return skill_table(SKILLS)


def frame_rules() -> str:
    return (
        "World frame: odom, ENU. x points east, y points north, z points up, in metres; the rover "
        "stays on the ground. Body frame: x forward, y left. "
        "Yaw is in degrees counter-clockwise from east: 0 = east, 90 = north, 180 = west, -90 = south; "
        "turning left (counter-clockwise) is positive. "
        "A body offset (forward f, left l) at heading yaw is the world offset "
        "dx = f*cos(yaw) - l*sin(yaw), dy = f*sin(yaw) + l*cos(yaw)."
    )
