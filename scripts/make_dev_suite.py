#!/usr/bin/env python3
"""Build ``suites/dev.jsonl``, the project's own development suite, from structured step lists.

Each task below is an operator instruction and the steps it asks for, in flight order. A small
planner flies the steps from the suite's start state (hovering at [0, 0, -10], heading 0) and writes
one transition per action, so no expected transition is typed by hand. The conventions are those of
``../shared/devset/README.md``:

* ``("body", f, r, u)``: a move in the body frame at the heading held at that moment;
  ``("world", dn, de, dd)``: a world NED move; ``("bearing", deg, dist, up)``: a world move along a
  compass bearing, optionally climbing ``up`` metres in the same move;
  ``("slant", frame, direction, dist, elevation)``: one move of ``dist`` metres along the line of
  flight, ``elevation`` degrees above (+) or below (-) the horizontal, towards ``direction``
  (degrees from the nose for ``body``, a compass bearing for ``world``).
* ``("turn", deg)``: relative, clockwise positive; ``("alt", h)``: climb or descend to ``h`` metres
  above home; ``("home_alt",)``: back to the start height; ``("hold",)``: hover (a photo).
* ``face``, ``home``, ``home_yaw``, ``retrace``, ``face_back`` and shapes (``poly``): as in
  ``scripts/suite_planner.py``, the planner this script shares with ``make_rover_suites.py``.

``level`` is null for tasks of at most 4 actions outside the shape categories; otherwise Low <= 6,
Medium <= 10, High <= 16, Very High above. ``reference`` reads the start pose, then flies absolute
targets with ``fly_to`` and absolute headings with ``set_yaw``.

    .venv/bin/python scripts/make_dev_suite.py          # write suites/dev.jsonl
    .venv/bin/python scripts/make_dev_suite.py --check  # exit 1 if the committed file differs
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "scripts")]

from ro_slm_ros.contract import body_to_world, wrap_delta, wrap_heading  # noqa: E402
from suite_planner import (FACE, FACE_BACK, HOLD, HOME, HOME_YAW, RETRACE, Frame, Planner, TaskError,  # noqa: E402
                           legs, level, offset, r3, rect, rep, ring, row)

OUT = ROOT / "suites" / "dev.jsonl"
START = (0.0, 0.0, -10.0, 0.0)
CATEGORIES = ("single", "sequence", "repetition", "return", "order", "frames", "heading", "diagonal",
              "square", "shape", "two-squares")
SHAPE_CATEGORIES = {"square", "shape", "two-squares"}
MIN_MOVE_M, MAX_MOVE_M = 1.0, 20.0
MIN_ALT_M, MAX_ALT_M = 1.0, 30.0
GEOFENCE_M = 50.0
MAX_PATH_M = 300.0
MAX_ACTIONS = 40


# ---------------------------------------------------------------- step shorthands
DRONE = Frame("right", north=0, vertical=True)
F, B, L, R, N, S, E, W, TL, TR = DRONE.shorthands()
poly = DRONE.poly
def U(d): return ("world", 0, 0, -d)
def D(d): return ("world", 0, 0, d)
def BODY(f, r, u): return ("body", f, r, u)
def WORLD(dn, de, dd): return ("world", dn, de, dd)
def BR(bearing, dist, up=0.0): return ("bearing", bearing, dist, up)
def SL(frame, direction, dist, elevation): return ("slant", frame, direction, dist, elevation)
def ALT(h): return ("alt", h)
HOME_ALT = ("home_alt",)


# ---------------------------------------------------------------- planner
class Flown(Planner):
    start = START

    def move(self, *delta):
        length = math.hypot(*delta)
        if not MIN_MOVE_M - 1e-6 <= length <= MAX_MOVE_M + 1e-6:
            raise TaskError(f"a move of {length:.3f} m is outside {MIN_MOVE_M:g}-{MAX_MOVE_M:g} m")
        self.position = [p + d for p, d in zip(self.position, delta)]
        self.moves.append(delta)
        self.record("move", [r3(d) for d in delta] + [0.0])

    def step(self, kind, args):
        z = self.position[2]
        if kind == "body":
            self.move(*body_to_world(tuple(args), self.yaw))
        elif kind == "world":
            self.move(*args)
        elif kind == "bearing":
            bearing, dist, up = args
            self.move(dist * math.cos(math.radians(bearing)), dist * math.sin(math.radians(bearing)), -up)
        elif kind == "slant":
            frame, direction, dist, elevation = args
            bearing = self.yaw + direction if frame == "body" else direction
            horizontal = dist * math.cos(math.radians(elevation))
            self.move(horizontal * math.cos(math.radians(bearing)), horizontal * math.sin(math.radians(bearing)),
                      -dist * math.sin(math.radians(elevation)))
        elif kind == "alt":
            self.move(0.0, 0.0, -args[0] - z)
        elif kind == "home_alt":
            self.move(0.0, 0.0, START[2] - z)
        else:
            super().step(kind, args)

    def check(self):
        if not self.transitions or len(self.transitions) > MAX_ACTIONS:
            raise TaskError(f"{len(self.transitions)} actions")
        path, last = 0.0, START[:3]
        for x, y, z, _ in self.poses:
            altitude = -z
            if not MIN_ALT_M - 1e-6 <= altitude <= MAX_ALT_M + 1e-6:
                raise TaskError(f"altitude {altitude:.2f} m outside {MIN_ALT_M:g}-{MAX_ALT_M:g} m")
            if math.hypot(x, y) > GEOFENCE_M:
                raise TaskError(f"({x:.1f}, {y:.1f}) is beyond the {GEOFENCE_M:g} m geofence")
            path += math.dist(last, (x, y, z))
            last = (x, y, z)
        if path > MAX_PATH_M:
            raise TaskError(f"path {path:.1f} m is longer than {MAX_PATH_M:g} m")


def reference_program(flown: Flown) -> str:
    lines = ["x0, y0, z0 = aw.get_drone_position()", "yaw0 = aw.get_yaw()"]
    for kind, (x, y, z, yaw) in zip(flown.kinds, flown.poses):
        if kind == "move":
            lines.append(f"aw.fly_to([{offset('x0', x - START[0])}, {offset('y0', y - START[1])}, "
                         f"{offset('z0', z - START[2])}])")
        else:
            heading = offset("yaw0", wrap_delta(yaw - START[3]))
            lines.append(f"aw.set_yaw(({heading}) % 360)" if heading != "yaw0" else "aw.set_yaw(yaw0 % 360)")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- the tasks
TASKS: list[tuple[str, str, list, list]] = []


def add(category: str, instruction: str, steps, alternatives=()) -> None:
    TASKS.append((category, instruction, list(steps), [list(a) for a in alternatives]))


# single: one action
add("single", "Climb 5 m.", [U(5)])
add("single", "go up three metres", [U(3)])
add("single", "Please lose four metres of height.", [D(4)])
add("single", "Descend 7 m", [D(7)])
add("single", "Move ahead twelve metres.", [F(12)])
add("single", "Back up 6 m.", [B(6)])
add("single", "Reverse by eight meters.", [B(8)])
add("single", "Slide to your left 4 m.", [L(4)])
add("single", "Sidestep right, 5 metres.", [R(5)])
add("single", "Strafe left eleven meters.", [L(11)])
add("single", "Head north 15 m.", [N(15)])
add("single", "Go south for nine metres.", [S(9)])
add("single", "East 10 m.", [E(10)])
add("single", "Fly west twenty metres, keeping your nose where it is.", [W(20)])
add("single", "Yaw right 90 degrees.", [TR(90)])
add("single", "Rotate to the left by forty-five degrees.", [TL(45)])
add("single", "Turn around.", [TR(180)])
add("single", "Face east.", [FACE(90)])
add("single", "Point the nose south-west.", [FACE(225)])
add("single", "Rotate clockwise 120°.", [TR(120)])
add("single", "Could you please take the drone up to an altitude of 18 metres?", [ALT(18)])
add("single", "Bring it down to 4 m above the ground.", [ALT(4)])
add("single", "Nudge forward 1.5 metres.", [F(1.5)])
add("single", "Counter-clockwise turn, 60 degrees.", [TL(60)])
add("single", "Turn to a heading of 300.", [FACE(300)])

# sequence: 2 to 8 steps of every kind in every position
add("sequence", "Go up 4 m, then forward 10 m.", [U(4), F(10)])
add("sequence", "Turn left 90 and then fly forward six metres.", [TL(90), F(6)])
add("sequence", "Move east 7 metres and then descend 3.", [E(7), D(3)])
add("sequence", "Back off five metres, then face north-east.", [B(5), FACE(45)])
add("sequence", "Right 4 m, up 2 m, forward 9 m.", [R(4), U(2), F(9)])
add("sequence", "Rotate 180°, fly ahead for 8 metres, and then climb to 14 metres.", [TR(180), F(8), ALT(14)])
add("sequence", "Fly south 6 m, turn right 45 degrees, go left 5 m.", [S(6), TR(45), L(5)])
add("sequence", "Descend two metres, face west, fly forward twelve metres.", [D(2), FACE(270), F(12)])
add("sequence", "Climb 6, go north 10, turn right 90, go forward 10.", [U(6), N(10), TR(90), F(10)])
add("sequence", "Strafe left 3 metres, back up 4 metres, rotate 30 degrees counterclockwise, and go down 5 metres.",
    [L(3), B(4), TL(30), D(5)])
add("sequence", "Face south, move west 8 m, advance 5 m, then climb 3 m.", [FACE(180), W(8), F(5), U(3)])
add("sequence", "Head east 12 metres, drop to 6 metres altitude, turn left 90°, then back up 7 metres.",
    [E(12), ALT(6), TL(90), B(7)])
add("sequence", "Ahead 5 m, right 4 m, up 5 m, yaw right 90°, ahead 5 m.", [F(5), R(4), U(5), TR(90), F(5)])
add("sequence", "Please rotate to face east, climb to twelve metres, fly forward 15 metres, sidestep left "
    "4 metres and come down 3 metres.", [FACE(90), ALT(12), F(15), L(4), D(3)])
add("sequence", "Go south 5 m. Go east 5 m. Turn left 45°. Go up 1 m. Then go forward 10 m.",
    [S(5), E(5), TL(45), U(1), F(10)])
add("sequence", "Descend 4 metres, turn right 60 degrees, move backwards 6 metres, move right 6 metres, "
    "then face north.", [D(4), TR(60), B(6), R(6), FACE(0)])
add("sequence", "Up 3 m, north for 8 m, east for 8 m, down 3 m, turn right 90°, back 5 m.",
    [U(3), N(8), E(8), D(3), TR(90), B(5)])
add("sequence", "Turn to face west, fly forward 10 metres, turn left 90 degrees, fly forward 10 metres, "
    "climb 4 metres, and to finish, turn around.", [FACE(270), F(10), TL(90), F(10), U(4), TR(180)])
add("sequence", "Slide right 7 meters, go forward 3 meters, rotate left 120 degrees, move forward 6 meters, "
    "descend 2 meters, then fly east 4 meters.", [R(7), F(3), TL(120), F(6), D(2), E(4)])
add("sequence", "North 5 m, turn right 90°, forward 5 m, up 5 m, face south, forward 5 m, west 5 m.",
    [N(5), TR(90), F(5), U(5), FACE(180), F(5), W(5)])
add("sequence", "Climb to 20 metres, fly west 15 metres, turn left 45 degrees, back up 5 metres, go down "
    "6 metres, face north, then fly south 10 metres.", [ALT(20), W(15), TL(45), B(5), D(6), FACE(0), S(10)])
add("sequence", "Right six metres. Turn left ninety. Forward nine. Down two. Turn right thirty. Back four. Up two.",
    [R(6), TL(90), F(9), D(2), TR(30), B(4), U(2)])
add("sequence", "Go up 2 m, forward 6 m, turn right 90°, forward 6 m, down 2 m, turn right 90°, forward 6 m, "
    "then go east 3 m.", [U(2), F(6), TR(90), F(6), D(2), TR(90), F(6), E(3)])
add("sequence", "Face north-east, move ahead 10 metres, climb 5 metres, face south, strafe right 4 metres, "
    "fly north 7 metres, rotate right 90 degrees, and descend 8 metres.",
    [FACE(45), F(10), U(5), FACE(180), R(4), N(7), TR(90), D(8)])
add("sequence", "Eight steps: back 3 m, left 3 m, climb 3 m, turn left 90°, forward 12 m, turn left 90°, "
    "forward 12 m, down 6 m.", [B(3), L(3), U(3), TL(90), F(12), TL(90), F(12), D(6)])
add("sequence", "Turn right 135 degrees, then move forward 10 metres.", [TR(135), F(10)])
add("sequence", "Climb to 25 m, fly forward 20 m, and drop to 15 m.", [ALT(25), F(20), ALT(15)])
add("sequence", "Hold position for a moment, then go left 6 metres, forward 6 metres, and finally yaw right 90.",
    [HOLD, L(6), F(6), TR(90)])
add("sequence", "West 4 m, south 4 m, face east, forward 4 m, take a photo, right 4 m, turn left 45°.",
    [W(4), S(4), FACE(90), F(4), HOLD, R(4), TL(45)])
add("sequence", "Go forward 9 m, yaw 90 degrees to the right, move left 9 m, go up 6 m and turn to heading 180.",
    [F(9), TR(90), L(9), U(6), FACE(180)])

# repetition: N times, twice, again, repeat
add("repetition", "Strafe right 5 m, three times.", rep(3, R(5)))
add("repetition", "Climb 2 metres, twice.", rep(2, U(2)))
add("repetition", "Go forward 4 m. Do that again.", rep(2, F(4)))
add("repetition", "Turn right 90 degrees four times.", rep(4, TR(90)))
add("repetition", "Move north 3 m, and repeat that two more times.", rep(3, N(3)))
add("repetition", "Descend one metre five times.", rep(5, D(1)))
add("repetition", "Fly backwards 6 meters twice, then climb 4 meters.", rep(2, B(6)) + [U(4)])
add("repetition", "Go east 5 m then north 5 m; do this pair of moves three times in total.", rep(3, E(5), N(5)))
add("repetition", "Rotate 45 degrees anticlockwise, then forward 5 m, and repeat the pair once more.",
    rep(2, TL(45), F(5)))
add("repetition", "Three times over: up 2 m, then forward 3 m.", rep(3, U(2), F(3)))
add("repetition", "Sidestep left 4 metres. Again. One more time.", rep(3, L(4)))
add("repetition", "Fly south 7 m. Then climb 3 m and repeat that southward leg.", [S(7), U(3), S(7)])
add("repetition", "Move forward 8 m and turn left 90°, repeated three times.", rep(3, F(8), TL(90)))
add("repetition", "Twice: turn right 60° and fly ahead 6 metres.", rep(2, TR(60), F(6)))
add("repetition", "Go up three metres, go down three metres, and repeat both twice more.", rep(3, U(3), D(3)))
add("repetition", "Fly 10 metres west. Repeat. Then 10 metres north, two times.", rep(2, W(10)) + rep(2, N(10)))
add("repetition", "Hop forward in three 5-metre steps.", rep(3, F(5)))
add("repetition", "Back 2 m, back 2 m again, then left 2 m twice.", [B(2), B(2), L(2), L(2)])
add("repetition", "Make four 90 degree left turns, climbing 1.5 metres after each one.", rep(4, TL(90), U(1.5)))
add("repetition", "Do the following 2 times: face east, go forward 6 m, face north, go forward 6 m.",
    rep(2, FACE(90), F(6), FACE(0), F(6)))
add("repetition", "Rotate right by thirty degrees, six times over.", rep(6, TR(30)))
add("repetition", "Move north-east 5 m, then do it again.", rep(2, BR(45, 5)))
add("repetition", "Descend 2 m. Fly forward 7 m. Repeat the descent.", [D(2), F(7), D(2)])
add("repetition", "Go 3 m to the right and 3 m ahead, one after the other; four rounds of that.", rep(4, R(3), F(3)))
add("repetition", "Climb 5 m, and once you're up there, go forward 5 m twice.", [U(5), F(5), F(5)])

# return: come back, straight back to the start, retrace, undo, original heading or height
add("return", "Fly north 10 m, then come straight back.", [N(10), HOME])
add("return", "Go forward 8 m and right 6 m, then make a beeline for your starting point.", [F(8), R(6), HOME])
add("return", "Climb 6 m, move east 12 m, then return to the start point in one straight line.", [U(6), E(12), HOME])
add("return", "Move south 9 m, then west 4 m, and retrace both legs to get home.",
    [S(9), W(4), RETRACE(2)])
add("return", "Back up 5 m, sidestep left 5 m, then undo the last move.", [B(5), L(5), RETRACE(1)])
add("return", "Rise 8 metres, then go back down to your starting height.", [U(8), HOME_ALT])
add("return", "Turn right 90°, fly forward 10 m, and then swing back to the heading you started with.",
    [TR(90), F(10), HOME_YAW])
add("return", "Go west 7 m, then point your nose back toward where you came from.", [W(7), FACE_BACK])
add("return", "Head forward 15 metres, spin round 180, and cover those 15 metres again on the way back.",
    [F(15), TR(180), F(15)])
add("return", "Fly to a point 5 m north and 5 m east of here, one axis after the other, then come home along "
    "the same route in reverse.", [N(5), E(5), RETRACE(2)])
add("return", "Climb 4, forward 6, right 6, and then go straight back to the start.", [U(4), F(6), R(6), HOME])
add("return", "Move forward 7 metres, come back, then do the same to the right.", [F(7), B(7), R(7), L(7)])
add("return", "Descend to 5 metres, fly east 10 metres, then climb back to the height you began at.",
    [ALT(5), E(10), HOME_ALT])
add("return", "Yaw left 120 degrees, then yaw back to where you were pointing at the start.", [TL(120), HOME_YAW])
add("return", "Fly south 6 m, east 6 m and north 6 m; after that, return to where you started.",
    [S(6), E(6), N(6), HOME], [[S(6), E(6), N(6), RETRACE(3)]])
add("return", "Move left 4 m, forward 4 m, up 4 m, then reverse all three moves, last one first.",
    [L(4), F(4), U(4), RETRACE(3)])
add("return", "Go north 12 m and come home.", [N(12), HOME])
add("return", "Face east, cover 9 metres forward, and come straight home without turning.", [FACE(90), F(9), HOME])
add("return", "Turn right 45°, climb 3 m, go 10 m forward, then head directly back to the start position "
    "and point the way you were pointing at the beginning.", [TR(45), U(3), F(10), HOME, HOME_YAW])
add("return", "Go east 8 m, south 8 m, then undo both moves.", [E(8), S(8), RETRACE(2)])
add("return", "Fly ten metres forward, then the same distance backwards.", [F(10), B(10)])
add("return", "Move right 6 metres and up 2 metres, then face the direction you came from.",
    [R(6), U(2), FACE_BACK])
add("return", "Go west 10, then north 10, then come straight back to the start, then climb 5.",
    [W(10), N(10), HOME, U(5)])
add("return", "Head south-east 8 metres, then undo that leg to come back.", [BR(135, 8), RETRACE(1)])
add("return", "Descend 3 m, move back 5 m, come back up to your original altitude, then return to the start.",
    [D(3), B(5), HOME_ALT, HOME])

# order: before, after, first, finally, as the last move
add("order", "Before you climb 5 m, turn right 90 degrees.", [TR(90), U(5)])
add("order", "Fly forward 10 m after you descend 2 m.", [D(2), F(10)])
add("order", "Go east 6 metres, though you should climb 3 metres beforehand.", [U(3), E(6)])
add("order", "As your last move, turn left 45°; before that, fly north 8 m and then west 8 m.",
    [N(8), W(8), TL(45)])
add("order", "First face south. Next, 7 m ahead. Finally, go up 4 m.", [FACE(180), F(7), U(4)])
add("order", "Strafe right 5 m once you are pointing west.", [FACE(270), R(5)])
add("order", "After moving back 4 metres, drop 3 metres, and after that rotate right 60 degrees.",
    [B(4), D(3), TR(60)])
add("order", "Climb 2 m. Before doing so, fly forward 6 m. Prior to both, do a 180.",
    [TR(180), F(6), U(2)])
add("order", "Finally fly south 5 metres, but start by going east 5 metres and then north 10 metres.",
    [E(5), N(10), S(5)])
add("order", "Turn right 90 degrees, having first moved left 6 metres.", [L(6), TR(90)])
add("order", "Descend 5 m as the final step. Ahead of that: forward 5 m, and after it a 5 m sidestep right.",
    [F(5), R(5), D(5)])
add("order", "Go up 4 metres, and only after that fly north 12 metres, then end by facing east.",
    [U(4), N(12), FACE(90)])
add("order", "Before anything else, climb to 15 metres; after that, go west 9 metres; last of all, turn to "
    "face north-west.", [ALT(15), W(9), FACE(315)])
add("order", "Fly back 8 m. Prior to that, rotate left 90 degrees.", [TL(90), B(8)])
add("order", "Sidestep right 3 m, then go ahead 3 m. No wait, do the forward move first.", [F(3), R(3)])
add("order", "Once you've gone up 6 meters and ahead 4 meters, come down 6 meters, and then, to wrap up, "
    "turn 180.", [U(6), F(4), D(6), TR(180)])
add("order", "Yaw left 30°, then go forward 9 m. Before all of that, go south 3 m.", [S(3), TL(30), F(9)])
add("order", "After the first move, which is north 10 m, face east; after facing east, fly forward 10 m; "
    "your final action is to descend 4 m.", [N(10), FACE(90), F(10), D(4)])
add("order", "Go down 2 m after you've flown east 7 m, and fly east 7 m only after you've turned right 45°.",
    [TR(45), E(7), D(2)])
add("order", "Start with a 90° right turn, end with a 3 m climb, and in between fly forward 5 m and left 5 m.",
    [TR(90), F(5), L(5), U(3)])
add("order", "Sidestep left 8 metres. But before the sidestep, face south, and before facing south, "
    "climb 2 metres.", [U(2), FACE(180), L(8)])
add("order", "Your closing move is north 6 m. Your opening move is a 3 m descent. Between them, "
    "turn right 90° and fly forward 6 m.", [D(3), TR(90), F(6), N(6)])
add("order", "Fly forward 12 m, then right 4 m, but before the right move climb 3 m, and after it turn "
    "left 90°.", [F(12), U(3), R(4), TL(90)])
add("order", "Ending at heading 270, first fly south 8 metres and then east 8 metres.", [S(8), E(8), FACE(270)])
add("order", "Do a 5 m climb after a 5 m move to the left, which itself comes after a left turn of 90 degrees.",
    [TL(90), L(5), U(5)])

# frames: world and body moves mixed, at headings other than north
add("frames", "Face east, then go forward 8 m.", [FACE(90), F(8)])
add("frames", "Rotate right 90°, then fly north 6 m on the map.", [TR(90), N(6)])
add("frames", "Rotate to heading 180 and move left 5 metres relative to the drone.", [FACE(180), L(5)])
add("frames", "With your nose pointing west, fly 10 metres to your right.", [FACE(270), R(10)])
add("frames", "Turn left 90 degrees, then fly east 7 metres in world coordinates, then forward 7 metres.",
    [TL(90), E(7), F(7)])
add("frames", "Face south-east, go forward 10 m, then go north 5 m.", [FACE(135), F(10), N(5)])
add("frames", "Turn around, fly backwards 6 m, then fly south 6 m.", [TR(180), B(6), S(6)])
add("frames", "Yaw right 45 degrees, strafe right 8 meters, then move west 8 meters along the world axis.",
    [TR(45), R(8), W(8)])
add("frames", "Face west. Forward 5. North 5. Right 5. East 5. All in metres.", [FACE(270), F(5), N(5), R(5), E(5)])
add("frames", "Turn to bearing 090; in the drone's own frame go forward 6, left 6 and back 6 metres.",
    [FACE(90), F(6), L(6), B(6)])
add("frames", "Rotate right 60°, move forward 10 m, then cover 10 m westward in the world frame.",
    [TR(60), F(10), W(10)])
add("frames", "Point north-west. Move ahead 8 metres, then move 8 metres to the south on the map, then slide "
    "left 4 metres.", [FACE(315), F(8), S(8), L(4)])
add("frames", "Face south and fly forward 9 metres, then fly north 9 metres using compass directions.",
    [FACE(180), F(9), N(9)])
add("frames", "Turn left 90°, go up 3 m, then fly right 7 m and east 7 m.", [TL(90), U(3), R(7), E(7)])
add("frames", "Rotate 180 degrees, then move forward 4 metres, west 4 metres, back 4 metres and east 4 metres.",
    [TR(180), F(4), W(4), B(4), E(4)])
add("frames", "Face east; move left 6 m, then move north 6 m.", [FACE(90), L(6), N(6)])
add("frames", "Yaw to 270°, fly backwards 10 m, then north 5 m, and last 5 m ahead.", [FACE(270), B(10), N(5), F(5)])
add("frames", "Turn right 30 degrees and go forward 12 m, then go south 6 m in world terms.",
    [TR(30), F(12), S(6)])
add("frames", "Heading 135: go right 6 metres, then go east 6 metres.", [FACE(135), R(6), E(6)])
add("frames", "Turn left 45°, then go forward 8 m and down 2 m, then 8 m south on the map.",
    [TL(45), F(8), D(2), S(8)])
add("frames", "Face south. Move to your left 10 m, then to the west 10 m.", [FACE(180), L(10), W(10)])
add("frames", "Rotate right 90 degrees, fly forward 5 m, rotate right another 90 degrees, fly forward 5 m, then "
    "fly north 10 m relative to the world.", [TR(90), F(5), TR(90), F(5), N(10)])
add("frames", "Face west and fly 6 m backwards, then 6 m to the east.", [FACE(270), B(6), E(6)])
add("frames", "Point the nose north-east, strafe left 10 metres, and go 10 metres west on the map.",
    [FACE(45), L(10), W(10)])

# heading: headings by name, relative and absolute turns
add("heading", "Turn to face south-east, and proceed 6 m forward.", [FACE(135), F(6)])
add("heading", "Rotate to heading 270, then rotate to heading 90.", [FACE(270), FACE(90)])
add("heading", "Face west, then turn right 45 degrees.", [FACE(270), TR(45)])
add("heading", "Turn left 90 degrees, then face north again.", [TL(90), FACE(0)])
add("heading", "Point north-west, fly forward 7 metres, then point south-west.", [FACE(315), F(7), FACE(225)])
add("heading", "Turn right by a quarter turn, then by an eighth of a turn.", [TR(90), TR(45)])
add("heading", "Face south, then turn left 90° and go forward 5 m.", [FACE(180), TL(90), F(5)])
add("heading", "Yaw 150 degrees clockwise.", [TR(150)])
add("heading", "Spin 90 degrees counterclockwise twice.", rep(2, TL(90)))
add("heading", "Bearing 200, then forward 10 m.", [FACE(200), F(10)])
add("heading", "Face the direction of north-east, advance 5 m, yaw right 90, advance 5 m, face north.",
    [FACE(45), F(5), TR(90), F(5), FACE(0)])
add("heading", "Do an about-turn, and then a second about-turn.", [TR(180), TR(180)])
add("heading", "Rotate left 135 degrees, then right 45 degrees.", [TL(135), TR(45)])
add("heading", "Look east, then look west.", [FACE(90), FACE(270)])
add("heading", "Face south-west and climb 4 m, then face north-east.", [FACE(225), U(4), FACE(45)])
add("heading", "Set heading 010, fly forward 10 metres.", [FACE(10), F(10)])
add("heading", "Turn 90 degrees right, fly forward 8 m, turn 90 degrees left, fly forward 8 m.",
    [TR(90), F(8), TL(90), F(8)])
add("heading", "Swing the nose to the east, then 30 degrees further clockwise.", [FACE(90), TR(30)])
add("heading", "Face west, go right 5 m, face east, go right 5 m.", [FACE(270), R(5), FACE(90), R(5)])
add("heading", "Yaw left to heading 315.", [FACE(315)])
add("heading", "Turn to point at south, fly forward 9 metres, then turn to point at north.",
    [FACE(180), F(9), FACE(0)])
add("heading", "Rotate clockwise to 60 degrees, then counterclockwise to 330 degrees.", [FACE(60), FACE(330)])
add("heading", "Turn a full half-circle to the left, then fly 6 m forward.", [TL(180), F(6)])
add("heading", "Face north-east, fly 6 m forward, face south-east, fly 6 m forward, face north, climb 3 m.",
    [FACE(45), F(6), FACE(135), F(6), FACE(0), U(3)])
add("heading", "Quarter turn left, forward 4 m, quarter turn left, forward 4 m.", [TL(90), F(4), TL(90), F(4)])

# diagonal: two or three axes in one move, compass diagonals, climbs and descents at an angle
add("diagonal", "Move 8 m north plus 3 m east at once, in one straight line.", [WORLD(8, 3, 0)])
add("diagonal", "Go forward 5 and up 5 together, as a single diagonal climb.", [BODY(5, 0, 5)])
add("diagonal", "Fly north-east 10 metres.", [BR(45, 10)])
add("diagonal", "Head south-west for 8 m.", [BR(225, 8)])
add("diagonal", "Climb straight ahead on a path 30 degrees above horizontal, 10 metres long.", [SL("body", 0, 10, 30)])
add("diagonal", "Glide forward and down along a line 30 degrees under the horizontal, 12 metres of travel.",
    [SL("body", 0, 12, -30)])
add("diagonal", "Fly 5 m east and, simultaneously, 5 m south.", [WORLD(-5, 5, 0)])
add("diagonal", "In one smooth move, go 6 m forward, 3 m right and 2 m up.", [BODY(6, 3, 2)])
add("diagonal", "Move north-west 12 metres while climbing 4 metres, all in one go.", [BR(315, 12, 4)])
add("diagonal", "Rotate right 90°, then go 8 m forward and 6 m left at the same time.", [TR(90), BODY(8, -6, 0)])
add("diagonal", "Climb at 45 degrees toward the east over 8 metres of flight.", [SL("world", 90, 8, 45)])
add("diagonal", "Drop 3 metres while sliding left 4 metres, as one move.", [BODY(0, -4, -3)])
add("diagonal", "Go 10 m south and 10 m west together, then climb 2 m.", [WORLD(-10, -10, 0), U(2)])
add("diagonal", "Fly 7 m north and 7 m east in a straight diagonal, then 7 m south and 7 m east the same way.",
    [WORLD(7, 7, 0), WORLD(-7, 7, 0)])
add("diagonal", "Back up 4 m and go down 4 m at once.", [BODY(-4, 0, -4)])
add("diagonal", "Face east, then dive ahead on a 60 degree downward line for 6 metres.",
    [FACE(90), SL("body", 0, 6, -60)])
add("diagonal", "Head north-east 6 m, then south-east 6 m.", [BR(45, 6), BR(135, 6)])
add("diagonal", "Move along the north-west diagonal for 9 metres and then straight up for 3 metres.",
    [BR(315, 9), U(3)])
add("diagonal", "Climb 20 degrees above horizontal while flying 15 metres west.", [SL("world", 270, 15, 20)])
add("diagonal", "At the same time, move 9 m east, 12 m north and 4 m higher.", [WORLD(12, 9, -4)])
add("diagonal", "Forward-right diagonal, 5 metres on each axis.", [BODY(5, 5, 0)])
add("diagonal", "Slide diagonally back-left, 3 m back and 3 m left in one motion, then rise 5 m.",
    [BODY(-3, -3, 0), U(5)])
add("diagonal", "Turn left 90 degrees, then fly forward 10 metres and up 3 metres simultaneously.",
    [TL(90), BODY(10, 0, 3)])
add("diagonal", "Go 6 m south, 8 m east and 2 m down, all as one straight move.", [WORLD(-6, 8, 2)])
add("diagonal", "Heading north, lose height on a line 45 degrees below the horizontal, 7 metres long.", [SL("world",
    0, 7, -45)])

# square: squares under every heading rule
add("square", "Fly a 10 m square, north first, then east, south and west, keeping the nose pointing north "
    "throughout.", poly(ring(4, 10, 0)))
add("square", "Trace a square with 8 metre sides by flying forward, turning right 90° at each corner.",
    poly(ring(4, 8, 0), "travel"), [poly(ring(4, 8, 0), "travel", final=0)])
add("square", "Square, 6 m a side, counter-clockwise, nose along each leg, starting to the north.",
    poly(ring(4, 6, 0, False), "travel"))
add("square", "Fly a square of side twelve metres, starting eastwards and going clockwise, facing the direction "
    "you fly on every leg.", poly(ring(4, 12, 90), "travel"))
add("square", "Box pattern, 5 m sides, heading held: forward, right, back, left.", [F(5), R(5), B(5), L(5)])
add("square", "Face east, and holding that heading, fly a 10 metre square: north, east, south, west.",
    [FACE(90)] + poly(ring(4, 10, 0)))
add("square", "Fly a square with 7 m sides going clockwise from a start leg to the north, keeping the nose "
    "pointed at the middle of the square.", poly(ring(4, 7, 0), "inward"))
add("square", "9 m square, clockwise, opening leg to the north, nose facing outward the whole way.",
    poly(ring(4, 9, 0), "outward"))
add("square", "Fly a square tail-first: 8 m legs, clockwise, opening leg northward, tail leading on every leg.",
    poly(ring(4, 8, 0), "tail"))
add("square", "Rotate right 90°, then trace a 6 m square by going forward, left, back and right "
    "without turning.", [TR(90), F(6), L(6), B(6), R(6)])
add("square", "Draw a 15 metre square on the map: start by heading west and go counter-clockwise, heading held.",
    poly(ring(4, 15, 270, False)))
add("square", "Fly a square in the vertical plane, 5 m on a side: up, forward, down, back.",
    [U(5), F(5), D(5), B(5)])
add("square", "Square, side four metres, left turns at the corners, nose first.",
    poly(ring(4, 4, 0, False), "travel"), [poly(ring(4, 4, 0, False), "travel", final=0)])
add("square", "Fly a 10 m square clockwise starting eastwards, holding your heading, at 15 m altitude; "
    "climb there first.", [ALT(15)] + poly(ring(4, 10, 90)))
add("square", "Fly a diamond: a square with 8 m sides whose first leg runs north-east, going clockwise, "
    "heading held.", poly(ring(4, 8, 45)))
add("square", "Do a square with twenty-metre sides: north, west, south, east, heading unchanged.",
    poly(ring(4, 20, 0, False)))
add("square", "Face north-east, then trace a 6 m-legged square along the drone's own axes (forward, right, "
    "back, left) without yawing.", [FACE(45), F(6), R(6), B(6), L(6)])
add("square", "Square pattern, eleven metres a side, counter-clockwise from the first leg heading south, "
    "facing into the square.", poly(ring(4, 11, 180, False), "inward", inside="left"))
add("square", "Square, 8 m sides, clockwise from a first leg to the east, nose pointing out of the square on "
    "every leg.", poly(ring(4, 8, 90), "outward"))
add("square", "Swing round to south, then fly a 9 metre square nose-first, turning left at each corner; make a "
    "final left turn after the last leg so you face south again.",
    [FACE(180)] + poly(ring(4, 9, 180, False), "travel", final=180))
add("square", "Climb 3 m; then a 7 m square with your heading held (north, east, south, west); then come "
    "back down 3 m.", [U(3)] + poly(ring(4, 7, 0)) + [D(3)])
add("square", "Fly a square with 10 metre sides, right-hand turns, tail first, beginning with a leg to the west.",
    poly(ring(4, 10, 270), "tail"))
add("square", "Square, 5 m, twice round, heading held: north, east, south, west, and the same again.",
    poly(ring(4, 5, 0) * 2))
add("square", "Fly forward 12 m, turn right 90°, forward 12 m, turn right 90°, forward 12 m, turn right 90°, "
    "forward 12 m, to close the square.", poly(ring(4, 12, 0), "travel"))

# shape: rectangles, triangles, polygons, zig-zags and other figures
add("shape", "Fly a 10 m by 5 m rectangle: 10 m north, 5 m east, 10 m south, 5 m west, heading held.",
    poly(rect(10, 5, 0)))
add("shape", "Rectangle, 12 m long and 6 m wide, clockwise, nose along each leg, long side first heading north.",
    poly(rect(12, 6, 0), "travel"))
add("shape", "Equilateral triangle, 9 metres per side, clockwise, beginning northwards, heading held.",
    poly(ring(3, 9, 0)))
add("shape", "Triangle of 8 m legs, facing travel, turning right 120 degrees at each corner, first leg "
    "straight ahead.", poly(ring(3, 8, 0), "travel"), [poly(ring(3, 8, 0), "travel", final=0)])
add("shape", "Zig-zag north: alternate 5 m north-east and 5 m north-west legs, four legs in total, heading held.",
    poly(legs((45, 5), (315, 5), (45, 5), (315, 5))))
add("shape", "Fly a hexagon with 6 m sides, clockwise, starting north, without turning.", poly(ring(6, 6, 0)))
add("shape", "Fly a regular hexagon with 5 m edges, nose leading, turning left 60° at each corner, first leg "
    "forward.",
    poly(ring(6, 5, 0, False), "travel"), [poly(ring(6, 5, 0, False), "travel", final=0)])
add("shape", "Fly an L: forward 10 m, turn right 90°, forward 6 m.", [F(10), TR(90), F(6)])
add("shape", "Rectangle 8 m wide and 14 m deep, going counter-clockwise from a first leg to the west along the "
    "8 m side, heading held.", poly(rect(8, 14, 270, False)))
add("shape", "Pentagon with 7 m sides, clockwise, heading held, first leg to the north.", poly(ring(5, 7, 0)))
add("shape", "Zig-zag eastwards: 6 m south-east, 6 m north-east, 6 m south-east, 6 m north-east, 6 m south-east, "
    "facing the way you travel.", poly(legs((135, 6), (45, 6), (135, 6), (45, 6), (135, 6)), "travel"))
add("shape", "Fly a rectangle 16 m by 8 m in the vertical plane: 8 m up, 16 m forward, 8 m down, 16 m back.",
    [U(8), F(16), D(8), B(16)])
add("shape", "Trace a right triangle: 8 m north, 6 m east, then straight back to the first corner.",
    [N(8), E(6), HOME])
add("shape", "Octagon, 4 m sides, clockwise from north, heading held.", poly(ring(8, 4, 0)))
add("shape", "Fly a rectangle with 9 m and 4 m sides, tail first, clockwise, starting with a 9 m leg to the east.",
    poly(rect(9, 4, 90), "tail"))
add("shape", "Triangle, 10 m sides, counter-clockwise, first leg north, facing travel.",
    poly(ring(3, 10, 0, False), "travel"))
add("shape", "Make a staircase of four steps, each 3 m forward and then 2 m up.", rep(4, F(3), U(2)))
add("shape", "Fly a zig-zag with legs of 8 m: forward-right 45° diagonal, forward-left diagonal, then "
    "forward-right again, keeping your heading.", poly(legs((45, 8), (315, 8), (45, 8))))
add("shape", "Rectangle 10 m by 6 m, counter-clockwise, first leg 10 m north, nose pointing into the rectangle.",
    poly(rect(10, 6, 0, False), "inward", inside="left"))
add("shape", "Hexagon, 4 m sides, counter-clockwise starting west, facing outward.",
    poly(ring(6, 4, 270, False), "outward", inside="left"))
add("shape", "Fly a triangle in the vertical plane: 8 m forward while climbing 6 m as one move, then 8 m "
    "forward while descending 6 m, then 16 m straight back.", [BODY(8, 0, 6), BODY(8, 0, -6), B(16)])
add("shape", "Rectangle, 6 m by 3 m, heading held, twice round: north 6, east 3, south 6, west 3, repeated.",
    poly(rect(6, 3, 0) * 2))
add("shape", "Zig-zag down in three legs: 5 m right with 2 m of descent, 5 m left with 2 m of descent, 5 m right "
    "with 2 m of descent, each leg one straight move.", [BODY(0, 5, -2), BODY(0, -5, -2), BODY(0, 5, -2)])
add("shape", "Fly a parallelogram, heading held: 10 m north, 6 m north-east, 10 m south, 6 m south-west.",
    poly(legs((0, 10), (45, 6), (180, 10), (225, 6))))
add("shape", "Fly a rectangle 20 m by 10 m, clockwise starting north, turning to face each leg, and face north "
    "again at the end.", poly(rect(20, 10, 0), "travel", final=0))


# two-squares: figure-8s, side by side, stacked, nested, reversed, with each heading rule
def eight(side, rule, first=0):
    """Figure-8: a clockwise square, then a counter-clockwise one through the same crossing corner."""
    a = ring(4, side, first)
    b = ring(4, side, wrap_heading(first - 90), False)
    return poly(a, rule) + poly(b, rule, inside="left")


def eight_merged(side, rule, first=0):
    """The same figure-8 with the two collinear legs through the crossing flown as one move."""
    a = ring(4, side, first)
    b = ring(4, side, wrap_heading(first - 90), False)
    return poly(a[:3] + [(a[3][0], 2 * side)] + b[1:], rule)


def side_by_side(side, rule):
    """A clockwise square, then its mirror image counter-clockwise, sharing the first leg."""
    return poly(ring(4, side, 0), rule) + poly(ring(4, side, 0, False), rule, inside="left")


add("two-squares", "Fly a figure-8 made of two 8 m squares whose corners touch at your start point: the first square "
    "north, then east, south and west; the second carries on west, then south, east and north. Keep your "
    "heading fixed.", eight(8, "held"), [eight_merged(8, "held")])
add("two-squares", "Figure-eight: two 6 metre squares joined at the start corner, nose along every leg: "
    "first square clockwise starting north, second counter-clockwise starting west.",
    eight(6, "travel"), [eight_merged(6, "travel")])
add("two-squares", "Two 5 m squares forming a figure 8 through the start, first clockwise from north, then "
    "counter-clockwise from west, facing the centre of whichever square you are on.", eight(5, "inward"))
add("two-squares", "Figure eight, 7 m squares, crossing where you are now: clockwise from north, then "
    "counter-clockwise from west, with the nose pointing out of the current square on each leg.",
    eight(7, "outward"))
add("two-squares", "Tail-first figure-8 using a pair of 6 m squares: the first clockwise from north, the "
    "second counter-clockwise from west.", eight(6, "tail"), [eight_merged(6, "tail")])
add("two-squares", "Fly two 10 metre squares side by side, heading held: first north, east, south, west; after "
    "that north, west, south, east.", side_by_side(10, "held"))
add("two-squares", "Two 6 m squares next to each other sharing the leg that starts here, facing your direction "
    "of travel: clockwise from north, then counter-clockwise from north.", side_by_side(6, "travel"))
add("two-squares", "Fly a 7 m square clockwise from north with heading held, climb 4 m, and repeat that square up "
    "there.", poly(ring(4, 7, 0)) + [U(4)] + poly(ring(4, 7, 0)))
add("two-squares", "Nose-first, clockwise from north, fly a 6 m square; then climb 5 m and fly it again the same "
    "way.", poly(ring(4, 6, 0), "travel") + [U(5)] + poly(ring(4, 6, 0), "travel"),
    [poly(ring(4, 6, 0), "travel") + [FACE(0), U(5)] + poly(ring(4, 6, 0), "travel")])
add("two-squares", "Fly a 10 m square and then a 5 m square, both clockwise from your start point, starting "
    "north, heading held.", poly(ring(4, 10, 0)) + poly(ring(4, 5, 0)))
add("two-squares", "Fly a 9 m square going north, east, south, west, then fly it again in the opposite "
    "direction: east, north, west, south. Hold the heading.", poly(ring(4, 9, 0)) + poly(ring(4, 9, 90, False)))
add("two-squares", "Fly an 8 m square north-east-south-west, then a second 8 m square rotated by 45 degrees: "
    "north-east, south-east, south-west, north-west. Heading held.", poly(ring(4, 8, 0)) + poly(ring(4, 8, 45)))
add("two-squares", "Two 6 m squares side by side, the first clockwise from north and the second its mirror "
    "image counter-clockwise from north, nose always pointing to the middle of the square being flown.",
    side_by_side(6, "inward"))
add("two-squares", "Without turning, move 5 m each way in the order forward, right, back, left. Next, turn right 90° "
    "and do the same four moves again.", [F(5), R(5), B(5), L(5), TR(90), F(5), R(5), B(5), L(5)])
add("two-squares", "Face east, then, holding that heading, fly a figure-8 whose two 5 m squares cross at "
    "the start: north, east, south, west, then west, south, east, north.",
    [FACE(90)] + eight(5, "held"), [[FACE(90)] + eight_merged(5, "held")])
add("two-squares", "Two side-by-side 8 m squares, clockwise from north and then counter-clockwise from north, "
    "with the nose facing away from the inside of each square.", side_by_side(8, "outward"))
add("two-squares", "Fly a 6 m square clockwise from north, heading held, then move 8 m east and repeat that "
    "square there.", poly(ring(4, 6, 0)) + [E(8)] + poly(ring(4, 6, 0)))
add("two-squares", "Trace a 5 m square (north, east, south, west), climb 5 m, then fly the square the other way "
    "round: east, north, west, south. Heading fixed.", poly(ring(4, 5, 0)) + [U(5)] + poly(ring(4, 5, 90, False)))
add("two-squares", "Without changing heading, fly a figure-8 of 7 m squares: east, south, west, north for the "
    "first, then north, west, south, east for the second.", eight(7, "held", first=90),
    [eight_merged(7, "held", first=90)])
add("two-squares", "Two 4 m squares, one after the other at the same spot, the first with the nose kept on north, "
    "the second nose-first with right turns at the corners.", poly(ring(4, 4, 0)) + poly(ring(4, 4, 0), "travel"),
    [poly(ring(4, 4, 0)) + poly(ring(4, 4, 0), "travel", final=0)])
add("two-squares", "Go round a 5 m square clockwise from north facing its centre, climb 3 m, and repeat the square "
    "facing the centre again.", poly(ring(4, 5, 0), "inward") + [U(3)] + poly(ring(4, 5, 0), "inward"),
    [poly(ring(4, 5, 0), "inward") + [FACE(90), U(3)] + poly(ring(4, 5, 0), "inward")])
add("two-squares", "Fly a 10 m square and a 6 m square nested, both counter-clockwise starting west, facing the "
    "direction of travel.", poly(ring(4, 10, 270, False) + ring(4, 6, 270, False), "travel"))
add("two-squares", "Without turning, fly forward 6, right 6, back 6, left 6, then left 6, back 6, right 6, "
    "forward 6 (metres): a figure-8 of two squares.", eight(6, "held"), [eight_merged(6, "held")])


# ---------------------------------------------------------------- output
def build_rows() -> list[dict]:
    rows = []
    for number, (category, instruction, steps, alternatives) in enumerate(TASKS, start=1):
        if category not in CATEGORIES:
            raise TaskError(f"unknown category {category}")
        rows.append(row(f"dev-{category}-{number:03d}", instruction, steps, alternatives, Flown,
                        lambda actions: level(actions, category not in SHAPE_CATEGORIES), reference_program))
    return rows


def render() -> str:
    return "".join(json.dumps(row) + "\n" for row in build_rows())


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if suites/dev.jsonl differs from a rebuild")
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args()
    text = render()
    if args.check:
        if not args.out.is_file() or args.out.read_text() != text:
            print(f"{args.out} differs from a rebuild: run scripts/make_dev_suite.py", file=sys.stderr)
            return 1
        print(f"{args.out} matches a rebuild ({text.count(chr(10))} tasks)")
        return 0
    args.out.write_text(text)
    print(f"wrote {text.count(chr(10))} tasks to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
