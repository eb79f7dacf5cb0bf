#!/usr/bin/env python3
"""Build the rover's suites, ``suites/rover_basic.jsonl``, ``suites/rover_advanced.jsonl`` and
``suites/rover_dev.jsonl``, from structured step lists.

Each task below is an operator instruction and the steps it asks for, in driving order. A small
planner drives the steps from the rover's start state (``ROVER_START``: at the odom origin, yaw 0,
facing east) and writes one transition per action, so no expected transition is typed by hand. The
conventions are those of ``ro_slm_ros/rover_contract.py`` (REP-103): odom ENU, x east, y north; yaw in
degrees counter-clockwise from east (90 = north), turning left positive; a transition is
``[dx, dy, 0, dyaw]`` with dyaw in (-180, 180] (exactly 180 is +180).

* ``("body", f, l)``: a move in the body frame at the heading held at that moment (forward, left;
  the base is holonomic, so it slides without turning); ``("world", dx, dy)``: an odom move (east,
  north); ``("bearing", deg, dist)``: an odom move along a heading (0 = east, 90 = north, 45 =
  north-east). A move on two axes at once is one transition.
* ``("turn", deg)``: relative, counter-clockwise (left) positive.
* ``face``, ``home``, ``home_yaw``, ``retrace``, ``face_back``, ``hold`` and shapes (``poly``): as in
  ``scripts/suite_planner.py``, the planner this script shares with ``make_dev_suite.py``.

Every stated move component is 0.5-4 m, every move has an odom component above 0.3 m, every turn is
at least 45 degrees, every planned position is within 8 m of the origin (the rover geofence is
10 m), the path is at most 60 m and a task has at most 30 actions.

``level``: null in ``rover_basic`` (1-2 actions); by the action count in ``rover_advanced`` (Low <= 6,
Medium <= 10, High <= 16, Very High above); in ``rover_dev`` null for tasks of at most 4 actions
outside the ``square`` and ``shape`` categories, otherwise by the count. ``reference`` reads the
start pose with ``gv.get_pose()``, then drives absolute targets with ``gv.move_to`` and absolute
headings with ``gv.turn_to``.

    .venv/bin/python scripts/make_rover_suites.py          # write the three suites
    .venv/bin/python scripts/make_rover_suites.py --check  # exit 1 if a committed file differs
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "scripts")]

from ro_slm_ros.contract import wrap_delta  # noqa: E402
from ro_slm_ros.rover_contract import body_to_odom  # noqa: E402
from suite_planner import (FACE, FACE_BACK, HOME, HOME_YAW, RETRACE, Frame, Planner, TaskError,  # noqa: E402
                           legs, level, offset, r3, rect, rep, ring, row)

SUITES_DIR = ROOT / "suites"
SUITES = ("rover_basic", "rover_advanced", "rover_dev")
START = (0.0, 0.0, 0.0)  # x, y, yaw: ROVER_START
DEV_CATEGORIES = ("single", "sequence", "repetition", "return", "order", "frames", "heading", "diagonal",
                  "square", "shape", "detour", "mission")
SHAPE_CATEGORIES = {"square", "shape"}
MIN_COMPONENT_M, MAX_COMPONENT_M = 0.5, 4.0  # each stated component of a move
MIN_ODOM_COMPONENT_M = 0.3  # the larger odom component of every move is above this
MIN_TURN_DEG = 45.0
GEOFENCE_M = 8.0
MAX_PATH_M = 60.0
MAX_ACTIONS = 30
MAX_BASIC_ACTIONS = 2


# ---------------------------------------------------------------- step shorthands
ROVER = Frame("left", north=1, vertical=False)
F, B, L, R, N, S, E, W, TL, TR = ROVER.shorthands()
poly = ROVER.poly
def BODY(f, l): return ("body", f, l)
def WORLD(dx, dy): return ("world", dx, dy)
def BR(heading, dist): return ("bearing", heading, dist)
# headings: 0 east, 90 north, 180 west, 270 south
EAST, NORTH, WEST, SOUTH = 0, 90, 180, 270
NE, NW, SW, SE = 45, 135, 225, 315


# ---------------------------------------------------------------- planner
def _stated(*components: float) -> None:
    for c in components:
        if c != 0 and not MIN_COMPONENT_M - 1e-9 <= abs(c) <= MAX_COMPONENT_M + 1e-9:
            raise TaskError(f"a stated component of {c:g} m is outside {MIN_COMPONENT_M:g}-{MAX_COMPONENT_M:g} m")


class Driven(Planner):
    """Positions and headings are kept rounded to 3 decimals, so each transition is the difference of
    the rounded poses that the reference program drives to."""

    start = START
    min_turn_deg = MIN_TURN_DEG

    def move(self, *delta):
        moved = [r3(p + d) for p, d in zip(self.position, delta)]
        delta = [r3(m - p) for m, p in zip(moved, self.position)]
        if max(abs(delta[0]), abs(delta[1])) <= MIN_ODOM_COMPONENT_M:
            raise TaskError(f"a move of {delta} has no odom component above {MIN_ODOM_COMPONENT_M:g} m")
        self.position = moved
        self.moves.append(tuple(delta))
        self.record("move", delta + [0.0, 0.0])

    def step(self, kind, args):
        if kind == "body":
            _stated(*args)
            self.move(*body_to_odom(args[0], args[1], self.yaw))
        elif kind == "world":
            _stated(*args)
            self.move(*args)
        elif kind == "bearing":
            heading, dist = args
            _stated(dist)
            self.move(dist * math.cos(math.radians(heading)), dist * math.sin(math.radians(heading)))
        else:
            super().step(kind, args)

    def check(self):
        if not self.transitions or len(self.transitions) > MAX_ACTIONS:
            raise TaskError(f"{len(self.transitions)} actions")
        path, last = 0.0, START[:2]
        for x, y, _ in self.poses:
            if math.hypot(x, y) > GEOFENCE_M + 1e-9:
                raise TaskError(f"({x:.2f}, {y:.2f}) is more than {GEOFENCE_M:g} m from the origin")
            path += math.dist(last, (x, y))
            last = (x, y)
        if path > MAX_PATH_M + 1e-9:
            raise TaskError(f"path {path:.1f} m is longer than {MAX_PATH_M:g} m")


def drive_steps(steps) -> Driven:
    return Driven(steps)


def reference_program(driven: Driven) -> str:
    lines = ["x0, y0, yaw0 = gv.get_pose()"]
    for kind, (x, y, yaw) in zip(driven.kinds, driven.poses):
        if kind == "move":
            lines.append(f"gv.move_to({offset('x0', x - START[0])}, {offset('y0', y - START[1])})")
        else:
            lines.append(f"gv.turn_to({offset('yaw0', wrap_delta(yaw - START[2]))})")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- the tasks
TASKS: dict[str, list[tuple[str | None, str, list, list]]] = {suite: [] for suite in SUITES}


def basic(instruction: str, steps, alternatives=()) -> None:
    TASKS["rover_basic"].append((None, instruction, list(steps), [list(a) for a in alternatives]))


def advanced(instruction: str, steps, alternatives=()) -> None:
    TASKS["rover_advanced"].append((None, instruction, list(steps), [list(a) for a in alternatives]))


def dev(category: str, instruction: str, steps, alternatives=()) -> None:
    TASKS["rover_dev"].append((category, instruction, list(steps), [list(a) for a in alternatives]))


# ======================================================== rover_basic: 1-2 actions
basic("Drive 2 meters forward in the rover's body frame.", [F(2)])
basic("Drive 1.5 meters backward in the rover's body frame.", [B(1.5)])
basic("Drive 1 meter left in the rover's body frame.", [L(1)])
basic("Drive 3 meters right in the rover's body frame.", [R(3)])
basic("Drive four meters forward in the rover's body frame.", [F(4)])
basic("Drive 2 meters north in the odom frame without turning.", [N(2)])
basic("Drive 3 meters south in the odom frame without turning.", [S(3)])
basic("Drive 2.5 meters east in the odom frame without turning.", [E(2.5)])
basic("Drive one meter west in the odom frame without turning.", [W(1)])
basic("Turn 90 degrees counterclockwise.", [TL(90)])
basic("Turn 90 degrees clockwise.", [TR(90)])
basic("Turn 45 degrees counterclockwise.", [TL(45)])
basic("Turn 135 degrees clockwise.", [TR(135)])
basic("Turn 180 degrees.", [TR(180)])
basic("Turn to face north.", [FACE(NORTH)])
basic("Turn to face south.", [FACE(SOUTH)])
basic("Turn to face west.", [FACE(WEST)])
basic("Turn to face north-west.", [FACE(NW)])
basic("Turn to face south-east.", [FACE(SE)])
basic("Drive 2 meters forward and 1 meter left at the same time in the rover's body frame.", [BODY(2, 1)])
basic("Drive 1.5 meters forward and 1 meter right at the same time in the rover's body frame.", [BODY(1.5, -1)])
basic("Drive 1 meter backward and 2 meters left at the same time in the rover's body frame.", [BODY(-1, 2)])
basic("Drive 2 meters north-east in a straight line in the odom frame without turning.", [BR(NE, 2)])
basic("Drive 3 meters south-west in a straight line in the odom frame without turning.", [BR(SW, 3)])
basic("Drive 2 meters forward in the rover's body frame, then turn 90 degrees counterclockwise.",
      [F(2), TL(90)])
basic("Drive 1 meter left in the rover's body frame, then turn 45 degrees clockwise.", [L(1), TR(45)])
basic("Drive 3 meters north in the odom frame without turning, then turn to face north.",
      [N(3), FACE(NORTH)])
basic("Drive two meters backward in the rover's body frame, then turn 180 degrees.", [B(2), TR(180)])
for turn_words, turn in (("Turn 90 degrees counterclockwise", TL(90)), ("Turn 90 degrees clockwise", TR(90)),
                         ("Turn to face west", FACE(WEST)), ("Turn to face south", FACE(SOUTH))):
    for direction, step in (("forward", F(2)), ("backward", B(2)), ("left", L(2)), ("right", R(2))):
        basic(f"{turn_words}, then drive 2 meters {direction} in the rover's body frame.", [turn, step])
basic("Turn 45 degrees counterclockwise, then drive 2 meters forward in the rover's body frame.", [TL(45), F(2)])
basic("Turn 45 degrees counterclockwise, then drive 2 meters left in the rover's body frame.", [TL(45), L(2)])
basic("Turn to face north, then drive 3 meters east in the odom frame without turning.", [FACE(NORTH), E(3)])
basic("Turn 180 degrees, then drive 2 meters north in the odom frame without turning.", [TR(180), N(2)])


# ======================================================== rover_advanced: reasoning over many actions
advanced("Drive in a square pattern with 2-meter sides by moving forward, left, backward, and right in the "
         "rover's body frame, keeping the heading.", [F(2), L(2), B(2), R(2)])
advanced("Drive in a rectangle 3 meters long and 2 meters wide by moving east, north, west, and south in the "
         "odom frame without turning.", poly(rect(3, 2, EAST)))
advanced("Drive in an equilateral triangle with 3-meter sides without turning: the first side goes east, "
         "and the triangle is traced counterclockwise.", poly(ring(3, 3, EAST)))
advanced("Drive 3 meters forward and 2 meters left in the rover's body frame, one after the other, then come "
         "back to where you started in a straight line.", [F(3), L(2), HOME])
advanced("There is an obstacle 2 meters ahead of the rover. Drive around it while keeping the heading: go 1 "
         "meter left, 3 meters forward, and then 1 meter right.", [L(1), F(3), R(1)])
advanced("Drive in a square pattern with 2-meter sides by driving forward in the rover's body frame and "
         "turning 90 degrees counterclockwise at each corner.", poly(ring(4, 2, EAST), "travel"),
         [poly(ring(4, 2, EAST), "travel", final=EAST)])
advanced("Drive in a square pattern with 3-meter sides clockwise, moving east, south, west, and north in the "
         "odom frame, and keep the rover facing its direction of travel.", poly(ring(4, 3, EAST, False), "travel"))
advanced("Drive a zig-zag of four 2-meter legs that alternate between north-east and south-east, and turn "
         "the rover to face along each leg before driving it.",
         poly(legs((NE, 2), (SE, 2), (NE, 2), (SE, 2)), "travel"))
advanced("There is an obstacle 2 meters ahead of the rover. Drive around it by turning: turn 90 degrees "
         "counterclockwise, drive 1 meter forward, turn 90 degrees clockwise, drive 3 meters forward, turn 90 "
         "degrees clockwise, drive 1 meter forward, and then turn 90 degrees counterclockwise to face the "
         "original heading.", [TL(90), F(1), TR(90), F(3), TR(90), F(1), TL(90)])
advanced("Drive 3 meters east, 2 meters north, and 1 meter west, facing the direction of travel on each leg. "
         "Then drive straight back to where you started without turning, and finally face east again.",
         poly(legs((EAST, 3), (NORTH, 2), (WEST, 1)), "travel") + [HOME, HOME_YAW])
advanced("Drive two laps of a square with 2-meter sides, driving forward in the rover's body frame and "
         "turning 90 degrees counterclockwise at each corner.", poly(ring(4, 2, EAST) * 2, "travel"),
         [poly(ring(4, 2, EAST) * 2, "travel", final=EAST)])
advanced("Drive in a regular hexagon with 1.5-meter sides, counterclockwise with the first side going east, "
         "facing the direction of travel on each side.", poly(ring(6, 1.5, EAST), "travel"),
         [poly(ring(6, 1.5, EAST), "travel", final=EAST)])
advanced("Drive a figure-8 made of two squares with 2-meter sides whose corners touch at the start: the "
         "first square goes east, north, west, and south, the second goes south, west, north, and east. Face "
         "the direction of travel on each leg.",
         poly(legs(*ring(4, 2, EAST), *ring(4, 2, SOUTH, False)), "travel"),
         [poly(legs(*ring(4, 2, EAST)[:3], (SOUTH, 4), *ring(4, 2, SOUTH, False)[1:]), "travel")])
advanced("Drive 1 meter forward in the rover's body frame and then turn 45 degrees clockwise; do this "
         "eight times in total.", rep(8, F(1), TR(45)))
advanced("Drive three laps of a square with 1.5-meter sides, driving forward in the rover's body frame and "
         "turning 90 degrees clockwise at each corner.", poly(ring(4, 1.5, EAST, False) * 3, "travel"),
         [poly(ring(4, 1.5, EAST, False) * 3, "travel", final=EAST)])
advanced("Drive a zig-zag of ten 1-meter legs that alternate between north-east and south-east, and turn the "
         "rover to face along each leg before driving it.",
         poly(legs(*[(NE, 1), (SE, 1)] * 5), "travel"))
advanced("Drive two laps of a regular pentagon with 1.5-meter sides, counterclockwise with the first side "
         "going east, turning 72 degrees counterclockwise at each corner to face the direction of travel.",
         poly(ring(5, 1.5, EAST) * 2, "travel"), [poly(ring(5, 1.5, EAST) * 2, "travel", final=EAST)])


# ======================================================== rover_dev: the development suite
# single: one action
dev("single", "Roll ahead 3 m.", [F(3)])
dev("single", "creep forwards half a metre", [F(0.5)])
dev("single", "Back up one and a half meters.", [B(1.5)])
dev("single", "Reverse 2 m please", [B(2)])
dev("single", "Strafe left one metre.", [L(1)])
dev("single", "Slide to the right by two and a half metres, no turning.", [R(2.5)])
dev("single", "Without rotating, go north 2 m.", [N(2)])
dev("single", "Go 3.5 metres west but keep the nose pointed east.", [W(3.5)])
dev("single", "Rotate left ninety degrees.", [TL(90)])
dev("single", "Spin right 45.", [TR(45)])
dev("single", "Pivot so you're looking west.", [FACE(WEST)])
dev("single", "Point yourself south.", [FACE(SOUTH)])
dev("single", "Pivot clockwise by 135°.", [TR(135)])

# sequence: 2 to 8 steps of every kind in every position
dev("sequence", "Roll forward 2 m, then spin left 90.", [F(2), TL(90)])
dev("sequence", "Rotate clockwise a quarter turn, and after that creep ahead 1.5 metres.", [TR(90), F(1.5)])
dev("sequence", "Face north, go ahead 1 m, strafe right 2 m.", [FACE(NORTH), F(1), R(2)])
dev("sequence", "East 2 m, north 2 m, then pivot towards the south-west.", [E(2), N(2), FACE(SW)])
dev("sequence", "Reverse one metre, slide left three metres, spin 45 degrees to the right and roll ahead two "
    "metres.", [B(1), L(3), TR(45), F(2)])
dev("sequence", "Forward 2 and left 1 in one go, then rotate 90 right, then back up 1.5.",
    [BODY(2, 1), TR(90), B(1.5)])
dev("sequence", "Swing round to west, drive 2 m, slide one metre north-east as a single diagonal, point east "
    "again, then reverse a metre.", [FACE(WEST), F(2), BR(NE, 1), FACE(EAST), B(1)])
dev("sequence", "Strafe right 1 m, rotate left 90°, drive 3 m, slide left 2 m, pivot right 90°, reverse 2 m.",
    [R(1), TL(90), F(3), L(2), TR(90), B(2)])
dev("sequence", "North 1 m; east 2 m; rotate left 45; ahead 2 m; face south; ahead 1 m; west 1 m.",
    [N(1), E(2), TL(45), F(2), FACE(SOUTH), F(1), W(1)])
dev("sequence", "Eight moves: ahead 1 m, spin left 90, ahead 1 m, spin left 90, ahead 2 m, strafe right 1 m, "
    "swing to face east, back up 1 m.", [F(1), TL(90), F(1), TL(90), F(2), R(1), FACE(EAST), B(1)])
dev("sequence", "Diagonally forward and left, 1.5 m each way at once, then roll south 2 m, then rotate 180.",
    [BODY(1.5, 1.5), S(2), TR(180)])
dev("sequence", "Slide west 2 metres and then look north.", [W(2), FACE(NORTH)])
dev("sequence", "Spin left 90, back up 2 m, then slide 1 m forward and 1 m right in a single move.",
    [TL(90), B(2), BODY(1, -1)])

# repetition: N times, twice, again, repeat
dev("repetition", "Drive forward 1 m three times.", rep(3, F(1)))
dev("repetition", "Rotate left 90 degrees, four times over.", rep(4, TL(90)))
dev("repetition", "Strafe right 1.5 m. Again.", rep(2, R(1.5)))
dev("repetition", "Twice: go ahead two metres and then spin right 90.", rep(2, F(2), TR(90)))
dev("repetition", "Go north a metre, and repeat that twice more.", rep(3, N(1)))
dev("repetition", "Spin 45 degrees clockwise, eight times.", rep(8, TR(45)))
dev("repetition", "Back up 1 m twice, then slide left 2 m twice.", rep(2, B(1)) + rep(2, L(2)))
dev("repetition", "Three rounds of: roll east 1 m, roll north 1 m.", rep(3, E(1), N(1)))
dev("repetition", "Pivot left 120 and creep forward one metre; do it three times.", rep(3, TL(120), F(1)))
dev("repetition", "Reverse two meters. Do that once more, then turn around.", rep(2, B(2)) + [TR(180)])
dev("repetition", "Slide 1 m north-east, and then the same again.", rep(2, BR(NE, 1)))

# return: straight back to the start, back to the start heading, retrace, face the way you came
dev("return", "Drive 3 m forward and come straight back.", [F(3), HOME])
dev("return", "Go 2 m north, 2 m east, then head in a straight line for your start point.", [N(2), E(2), HOME])
dev("return", "Slide left 2 m, roll forward 3 m, then retrace your path home.", [L(2), F(3), RETRACE(2)])
dev("return", "Spin right 90, drive ahead 2 m, then spin back until you're pointing the original way.",
    [TR(90), F(2), HOME_YAW])
dev("return", "Roll 2 m north keeping your heading, then face back the way you came.", [N(2), FACE_BACK])
dev("return", "Turn left 90, go forward 3, turn left 90, go forward 2, then make a beeline home.",
    [TL(90), F(3), TL(90), F(2), HOME])
dev("return", "Reverse 1.5 m, strafe right 2 m, then undo the strafe.", [B(1.5), R(2), RETRACE(1)])
dev("return", "Go to the spot 3 m east and 1 m north of here in one straight move, and then drive back to your "
    "starting spot the same way.", [WORLD(3, 1), HOME])
dev("return", "Face south-east, drive 2 m, then drive back to the start and face east again.",
    [FACE(SE), F(2), HOME, HOME_YAW])
dev("return", "Drive ahead 2 m, then left 2 m, then back 2 m, and after that retrace all three moves.",
    [F(2), L(2), B(2), RETRACE(3)])
dev("return", "Pivot left 135 degrees, then pivot back to your original heading.", [TL(135), HOME_YAW])
dev("return", "Go north 3 metres and east 3 metres, then go home.", [N(3), E(3), HOME], [[N(3), E(3), RETRACE(2)]])

# order: before, after, first, finally, resolved into driving order
dev("order", "Before you drive forward 2 m, turn left 90.", [TL(90), F(2)])
dev("order", "Slide right 1 m after rotating to face north.", [FACE(NORTH), R(1)])
dev("order", "First reverse 2 m, next strafe left 1 m, and finally spin right 45.", [B(2), L(1), TR(45)])
dev("order", "Finally face west; before that, roll 2 metres north.", [N(2), FACE(WEST)])
dev("order", "Go 3 m forward. Before that, go 1 m right. Before both, turn around.", [TR(180), R(1), F(3)])
dev("order", "As the last step, back up 1 m; start by pivoting right 90°, then drive 2 m.",
    [TR(90), F(2), B(1)])
dev("order", "Turn left 45 degrees once you've gone 2 m west.", [W(2), TL(45)])
dev("order", "Drive east 2 m, but beforehand slide 1 m to the left, and afterwards turn to face south.",
    [L(1), E(2), FACE(SOUTH)])
dev("order", "Your opening move: rotate right 90. Your closing move: roll forward 1.5 m. In between, strafe "
    "left 2 m.", [TR(90), L(2), F(1.5)])
dev("order", "Creep back 1 m, after which forward 3 m. Actually, scratch that, the forward one goes first.",
    [F(3), B(1)])
dev("order", "After facing north and driving 2 m, turn left 90; prior to all that, move 1 m east.",
    [E(1), FACE(NORTH), F(2), TL(90)])

# frames: body and world moves mixed at headings other than east
dev("frames", "Face north, then drive forward 2 m.", [FACE(NORTH), F(2)])
dev("frames", "Turn left 90 and slide 1 m to your right.", [TL(90), R(1)])
dev("frames", "Spin to face west, then move 2 m east on the map without turning.", [FACE(WEST), E(2)])
dev("frames", "Turn right 90; forward 2 m; north 1 m.", [TR(90), F(2), N(1)])
dev("frames", "Rotate to south-west, go 2 m ahead, then 1.5 m due south in odom.", [FACE(SW), F(2), S(1.5)])
dev("frames", "Pivot left 45 degrees, strafe left 2 m, then slide east 2 m.", [TL(45), L(2), E(2)])
dev("frames", "Face south. Left 2. West 2. Back 1. North 1. Metres throughout.",
    [FACE(SOUTH), L(2), W(2), B(1), N(1)])
dev("frames", "Turn around, then in world terms go west 3 m, then in your own frame go right 1 m.",
    [TR(180), W(3), R(1)])
dev("frames", "With the nose on north-east, drive forward 2 m and then 2 m southward in odom.",
    [FACE(NE), F(2), S(2)])
dev("frames", "Rotate right 135°, reverse 1 m, slide left 1 m, go north 2 m.", [TR(135), B(1), L(1), N(2)])

# heading: names and degrees, relative and absolute
dev("heading", "Turn until you face north.", [FACE(NORTH)])
dev("heading", "Rotate to a yaw of 180 degrees, then to a yaw of -90.", [FACE(180), FACE(-90)])
dev("heading", "Look south, then rotate 45 degrees to the left.", [FACE(SOUTH), TL(45)])
dev("heading", "Spin right 90 twice, then face east again.", [TR(90), TR(90), FACE(EAST)])
dev("heading", "Point north-west, drive 2 m, point south-west.", [FACE(NW), F(2), FACE(SW)])
dev("heading", "Quarter turn right, followed by one eighth turn left.", [TR(90), TL(45)])
dev("heading", "Pivot counter-clockwise by 150 degrees.", [TL(150)])
dev("heading", "Turn till your yaw reads 60, then roll forward 2 metres.", [FACE(60), F(2)])
dev("heading", "Face west, slide left 1 m, face north, slide left 1 m.",
    [FACE(WEST), L(1), FACE(NORTH), L(1)])
dev("heading", "About-face, then turn right by 90 degrees.", [TR(180), TR(90)])
dev("heading", "Look south-east, then look north-east.", [FACE(SE), FACE(NE)])

# diagonal: two axes in one move, compass diagonals
dev("diagonal", "Drive 2 m forward and 1 m left simultaneously.", [BODY(2, 1)])
dev("diagonal", "Go north-east 2 m in a straight line.", [BR(NE, 2)])
dev("diagonal", "Slide back-right: 1 m back and 1 m right as one move.", [BODY(-1, -1)])
dev("diagonal", "In a single motion move 3 m east and 1.5 m south.", [WORLD(3, -1.5)])
dev("diagonal", "Head south-west two and a half metres, one diagonal, nose unchanged.", [BR(SW, 2.5)])
dev("diagonal", "Face north, then drive 2 m ahead and 2 m right together.", [FACE(NORTH), BODY(2, -2)])
dev("diagonal", "Roll diagonally north-west for 3 m, then south-west for 3 m.", [BR(NW, 3), BR(SW, 3)])
dev("diagonal", "Move 1 m north and 2 m west in one go, then rotate left 90.", [WORLD(-2, 1), TL(90)])
dev("diagonal", "One straight slide: 0.5 m forward and 2 m left.", [BODY(0.5, 2)])
dev("diagonal", "Go 2 m forward and 1 m right all at once, and then undo it with one move.",
    [BODY(2, -1), RETRACE(1)])
dev("diagonal", "Spin right 45 degrees, then travel forward 1 m and left 1 m at once.", [TR(45), BODY(1, 1)])

# square: squares under every heading rule
dev("square", "Drive a 2 m square, turning left at every corner.", poly(ring(4, 2, EAST), "travel"),
    [poly(ring(4, 2, EAST), "travel", final=EAST)])
dev("square", "Square with 1.5 m sides, holding the heading: forward, left, back, right.",
    [F(1.5), L(1.5), B(1.5), R(1.5)])
dev("square", "Trace a 3 metre square clockwise, nose first, starting eastward.",
    poly(ring(4, 3, EAST, False), "travel"))
dev("square", "Square, 2 m a side, anticlockwise, opening with the northward leg, heading kept east.",
    poly(ring(4, 2, NORTH)))
dev("square", "Draw a 2.5 m square on the floor, tail first, right-hand turns, first leg east.",
    poly(ring(4, 2.5, EAST, False), "tail"))
dev("square", "Go round a 2 m square counter-clockwise looking at its centre, opening leg to the east.",
    poly(ring(4, 2, EAST), "inward", inside="left"))
dev("square", "Square of 3 m, clockwise from north, facing outward throughout.",
    poly(ring(4, 3, NORTH, False), "outward", inside="right"))
dev("square", "Face north, then without turning again do a 2 m square: east, north, west, south.",
    [FACE(NORTH)] + poly(ring(4, 2, EAST)))
dev("square", "Do two laps of a 1.5 m square, left turn at every corner, looking where you go.",
    poly(ring(4, 1.5, EAST) * 2, "travel"), [poly(ring(4, 1.5, EAST) * 2, "travel", final=EAST)])
dev("square", "A diamond with 4 m sides: first leg north-east, then north-west, south-west, south-east, "
    "heading held.", poly(ring(4, 4, NE)))
dev("square", "Rotate left 90, then drive a 2 m square on your body axes: ahead, right, back, left, no "
    "more turning.", [TL(90), F(2), R(2), B(2), L(2)])
dev("square", "Square loop, 2 metre legs, left turns, and finish by turning back to east.",
    poly(ring(4, 2, EAST), "travel", final=EAST))

# shape: rectangles, triangles, zig-zags, other polygons
dev("shape", "Rectangle 3 m by 1.5 m, heading held: 3 east, 1.5 north, 3 west, 1.5 south.",
    poly(rect(3, 1.5, EAST)))
dev("shape", "Drive a 3 by 2 metre rectangle, long side first, turning left at the corners.",
    poly(rect(3, 2, EAST), "travel"), [poly(rect(3, 2, EAST), "travel", final=EAST)])
dev("shape", "Equilateral triangle, 2 m sides, left turns of 120 degrees, nose leading.",
    poly(ring(3, 2, EAST), "travel"), [poly(ring(3, 2, EAST), "travel", final=EAST)])
dev("shape", "Three-metre triangle, clockwise, opening leg east, no rotation at all.",
    poly(ring(3, 3, EAST, False)))
dev("shape", "Zig-zag forward: 1.5 m north-east, 1.5 m south-east, twice over, heading kept.",
    poly(legs((NE, 1.5), (SE, 1.5)) * 2))
dev("shape", "Zig-zag east, facing along each leg: 2 m north-east, 2 m south-east, 2 m north-east.",
    poly(legs((NE, 2), (SE, 2), (NE, 2)), "travel"))
dev("shape", "Hexagon, 1.5 m per side, anticlockwise, starting east, heading held.", poly(ring(6, 1.5, EAST)))
dev("shape", "An L: 3 m forward, pivot left 90, 2 m forward.", [F(3), TL(90), F(2)])
dev("shape", "Pentagon, 2 m edges, left turns, nose leading.", poly(ring(5, 2, EAST), "travel"),
    [poly(ring(5, 2, EAST), "travel", final=EAST)])
dev("shape", "Right-angled triangle: 3 m east, 2 m north, then directly home to the first corner.", [E(3), N(2), HOME])
dev("shape", "Rectangle 4 by 2 m, clockwise, tail first, first leg west.", poly(rect(4, 2, WEST, False), "tail"))
dev("shape", "Octagon with 1 m sides, counter-clockwise from east, holding heading.", poly(ring(8, 1, EAST)))

# detour: around an obstacle as explicit moves
dev("detour", "Obstacle 2 m ahead. Go around it: slide left 1 m, drive forward 3 m, slide right 1 m.",
    [L(1), F(3), R(1)])
dev("detour", "There's a crate in front of you. Strafe right 1 m, roll ahead 2.5 m, strafe left 1 m to get back "
    "on your line.", [R(1), F(2.5), L(1)])
dev("detour", "Pass the cone on its left by turning: left 90, forward 1 m, right 90, forward 3 m, "
    "right 90, forward 1 m, left 90.", [TL(90), F(1), TR(90), F(3), TR(90), F(1), TL(90)])
dev("detour", "Box blocking the way north. Face north first, then sidestep right 1 m, forward 3 m, left 1 m.",
    [FACE(NORTH), R(1), F(3), L(1)])
dev("detour", "Skirt the pallet with one diagonal out and one back: 2 m forward and 1 m left together, then 2 m "
    "forward and 1 m right together.", [BODY(2, 1), BODY(2, -1)])
dev("detour", "Someone parked a cart 1.5 m ahead; go round it to the right: right 1.5, forward 3, left 1.5, then "
    "carry on forward 1.", [R(1.5), F(3), L(1.5), F(1)])
dev("detour", "A barrier lies to the east. Avoid it by going north 1 m, east 3 m, then south 1 m.",
    [N(1), E(3), S(1)])
dev("detour", "Back off 1 m from the wall, then go round the pillar: left 1.5 m, ahead 3 m, right 1.5 m.",
    [B(1), L(1.5), F(3), R(1.5)])
dev("detour", "Two boxes in a row ahead, weave round them: left 1 m, ahead 2 m, right 2 m, ahead 2 m, left 1 m.",
    [L(1), F(2), R(2), F(2), L(1)])
dev("detour", "Go round the chair in front (left 1, forward 3, right 1) and then return directly to where you set off.",
    [L(1), F(3), R(1), HOME])
dev("detour", "Get past the bin by turning: right 90, ahead 1 m, left 90, ahead 2 m, left 90, ahead 1 m, right 90.",
    [TR(90), F(1), TL(90), F(2), TL(90), F(1), TR(90)])

# mission: reasoning-heavy jobs of many actions, where the legs, counts or distances must be worked out
dev("mission", "Mow a 4 m by 3 m lawn in lanes one metre apart, turning to face along each lane: run 4 m east, "
    "step 1 m north, run back west, and keep going until the far edge is done.",
    poly(legs((EAST, 4), (NORTH, 1), (WEST, 4), (NORTH, 1), (EAST, 4), (NORTH, 1), (WEST, 4)), "travel"))
dev("mission", "Patrol the yard: two laps of a 3 m square, anticlockwise from east, nose leading, and end up facing "
    "east.", poly(ring(4, 3, EAST) * 2, "travel", final=EAST))
dev("mission", "Visit three odom waypoints in straight lines: (2, 1), then (4, 3), then (1, 3). After the last one, "
    "head directly home and turn to face north.",
    [WORLD(2, 1), WORLD(2, 2), WORLD(-3, 0), HOME, FACE(NORTH)])
dev("mission", "Drive an outward square spiral without turning: legs east, north, west, south and round again, "
    "the first 1 m long and each one half a metre longer than the one before, six legs in all.",
    poly(legs((EAST, 1), (NORTH, 1.5), (WEST, 2), (SOUTH, 2.5), (EAST, 3), (NORTH, 3.5))))
dev("mission", "Drive forward 1.5 m, turn left 90, drive double that distance, turn left 90 again, cover the first "
    "distance once more, and then return directly to your starting point.", [F(1.5), TL(90), F(3), TL(90), F(1.5), HOME])
dev("mission", "Three inspection stops 2 m apart along your heading: after each 2 m, turn 90 left to look at the "
    "shelf, then turn back right 90 before carrying on.", rep(3, F(2), TL(90), TR(90)))
dev("mission", "Look around before you go: face north, then south, then west, then east again, and then slide 2 m "
    "to the north-east in one diagonal.", [FACE(NORTH), FACE(SOUTH), FACE(WEST), FACE(EAST), BR(NE, 2)])
dev("mission", "A figure-eight of two 2 m squares that share your start corner, heading held: the first one's legs "
    "run east, north, west, then south; the other's run west, south, east, then north.",
    poly(legs((EAST, 2), (NORTH, 2), (WEST, 2), (SOUTH, 2), (WEST, 2), (SOUTH, 2), (EAST, 2), (NORTH, 2))))
dev("mission", "Sweep a 3 m by 2 m strip ahead of you in lanes half a metre apart, without turning: lanes run east "
    "and west, shifting north between them, first lane east. When the strip is done, go straight home.",
    [E(3), N(0.5), W(3), N(0.5), E(3), N(0.5), W(3), N(0.5), E(3), HOME])
dev("mission", "Weave down the corridor with four diagonal slides, each 1 m ahead and 1.5 m sideways at once, "
    "alternating left then right and starting left; then turn around and return directly to the start.",
    [BODY(1, 1.5), BODY(1, -1.5), BODY(1, 1.5), BODY(1, -1.5), TR(180), HOME])
dev("mission", "Drive 3 m north, 2 m east and 1 m south, face west, then retrace those three moves to the start, "
    "newest first, and turn to face east again.", [N(3), E(2), S(1), FACE(WEST), RETRACE(3), FACE(EAST)])
dev("mission", "Take the parcel to the bench: forward 3 m, then slide 2 m left to reach it and turn 90 left to face "
    "it. Then turn back right 90 and come home the way you came, last move first.",
    [F(3), L(2), TL(90), TR(90), RETRACE(2)])
dev("mission", "Drive a 2 m triangle twice round with left turns, facing along every side, and finish pointing the "
    "way you started.", poly(ring(3, 2, EAST) * 2, "travel") + [HOME_YAW])
dev("mission", "Back out of the garage: reverse 3 m, spin round to face west, drive 4 m, then go around the planter "
    "by driving north 2 m, east 2 m and south 2 m, and finally face back towards the garage, which is east.",
    [B(3), TR(180), F(4), N(2), E(2), S(2), FACE(EAST)])
dev("mission", "Guard duty: circle a 2 m square three times anticlockwise, starting east, always facing out of the "
    "square.", poly(ring(4, 2, EAST) * 3, "outward"))
dev("mission", "Cover a 4 m by 2 m bay in lanes a metre apart, first lane east, shifting north, nose along every "
    "lane; when it is covered, make a beeline home and face north.",
    poly(legs((EAST, 4), (NORTH, 1), (WEST, 4), (NORTH, 1), (EAST, 4)), "travel") + [HOME, FACE(NORTH)])
dev("mission", "Inspection round of a 3 m square: drive it anticlockwise nose first, and at each corner, as you "
    "arrive, look right 90 degrees and turn back before turning left for the next side.",
    rep(4, F(3), TR(90), TL(90), TL(90)))


# ---------------------------------------------------------------- output
def task_id(suite: str, category: str | None, number: int) -> str:
    if suite == "rover_dev":
        return f"rover_dev-{category}-{number:03d}"
    return f"{suite}-{number:02d}"


def build_rows(suite: str) -> list[dict]:
    rows = []
    start = 1 if suite == "rover_dev" else 0
    for number, (category, instruction, steps, alternatives) in enumerate(TASKS[suite], start=start):
        if suite == "rover_dev" and category not in DEV_CATEGORIES:
            raise TaskError(f"unknown category {category}")
        tid = task_id(suite, category, number)
        short_is_null = suite == "rover_dev" and category not in SHAPE_CATEGORIES
        rows.append(row(tid, instruction, steps, alternatives, drive_steps,
                        lambda n: None if suite == "rover_basic" else level(n, short_is_null), reference_program))
        if suite == "rover_basic" and len(rows[-1]["expected"]) > MAX_BASIC_ACTIONS:
            raise TaskError(f"{tid} ({instruction!r}): {len(rows[-1]['expected'])} actions in a basic task")
    return rows


def render(suite: str) -> str:
    return "".join(json.dumps(row) + "\n" for row in build_rows(suite))


def render_all() -> dict[str, str]:
    return {suite: render(suite) for suite in SUITES}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if a committed suite differs from a rebuild")
    parser.add_argument("--out-dir", type=Path, default=SUITES_DIR)
    args = parser.parse_args()
    texts = render_all()
    status = 0
    for suite, text in texts.items():
        path = args.out_dir / f"{suite}.jsonl"
        if args.check:
            if not path.is_file() or path.read_text() != text:
                print(f"{path} differs from a rebuild: run scripts/make_rover_suites.py", file=sys.stderr)
                status = 1
            else:
                print(f"{path} matches a rebuild ({text.count(chr(10))} tasks)")
        else:
            path.write_text(text)
            print(f"wrote {text.count(chr(10))} tasks to {path}")
    return status


if __name__ == "__main__":
    sys.exit(main())
