import json
import math
from pathlib import Path

import pytest

from ro_slm_ros.consistency import Finding, _normalize, check, check_actions, summary
from ro_slm_ros.contract import body_to_world
from ro_slm_ros.preflight import dry_run
from ro_slm_ros.vehicles import VehicleState

ROOT = Path(__file__).resolve().parent.parent
START = VehicleState.from_pose(0.0, 0.0, -10.0, 0.0)
SUITES = {name: ROOT / "suites" / f"{name}.jsonl"
          for name in ("basic", "advanced", "basic_real_world", "advanced_real_world", "dev")}
SUITES["operator_dev"] = ROOT.parent / "shared" / "devset" / "operator_dev.jsonl"


def tasks(name):
    path = SUITES[name]
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()] if path.is_file() else []


_SQUARE_5 = "aw.fly_to([5, 0, -10])\naw.fly_to([5, 5, -10])\naw.fly_to([0, 5, -10])\naw.fly_to([0, 0, -10])"
# the same square clockwise from north, facing each leg, and facing away from each leg
_NOSE_FIRST_SQUARE_5 = "aw.fly_to([5, 0, -10])\naw.set_yaw(90)\naw.fly_to([5, 5, -10])\naw.set_yaw(180)\n" \
                       "aw.fly_to([0, 5, -10])\naw.set_yaw(270)\naw.fly_to([0, 0, -10])"
_TAIL_FIRST_SQUARE_5 = "aw.set_yaw(180)\naw.fly_to([5, 0, -10])\naw.set_yaw(270)\naw.fly_to([5, 5, -10])\n" \
                       "aw.set_yaw(0)\naw.fly_to([0, 5, -10])\naw.set_yaw(90)\naw.fly_to([0, 0, -10])"
# a figure-8 of 5 m squares through the start, clockwise from north and then counter-clockwise from
# west, its two westward legs flown as one 10 m move
_FIGURE_8_5 = "aw.fly_to([5, 0, -10])\naw.fly_to([5, 5, -10])\naw.fly_to([0, 5, -10])\naw.fly_to([0, -5, -10])\n" \
              "aw.fly_to([-5, -5, -10])\naw.fly_to([-5, 0, -10])\naw.fly_to([0, 0, -10])"


def plan_of(source):
    return dry_run(source, START)


@pytest.mark.parametrize("name", list(SUITES))
def test_no_finding_on_any_reference_program(name):
    if not SUITES[name].is_file():
        pytest.skip(f"{SUITES[name]} is not there")
    alarms = []
    for task in tasks(name):
        findings = check(task["instruction"], plan_of(task["reference"]))
        for sequence in task.get("alternatives") or []:
            findings += check_actions(task["instruction"], sequence)
        if findings:
            alarms.append(f"{task['id']}: {summary(findings)}")
    assert not alarms, "\n".join(alarms)


def _body(actions):
    """World transitions as (forward, right, dz, dyaw) at the heading each one starts from."""
    yaw, steps = 0.0, []
    for dx, dy, dz, dyaw in actions:
        r = math.radians(yaw)
        steps.append((round(dx * math.cos(r) + dy * math.sin(r), 2), round(-dx * math.sin(r) + dy * math.cos(r), 2),
                      round(dz, 2), round(dyaw, 2)))
        yaw = (yaw + dyaw) % 360.0
    return steps


def _world(steps):
    yaw, actions = 0.0, []
    for forward, right, dz, dyaw in steps:
        dx, dy, _ = body_to_world((forward, right, 0.0), yaw)
        actions.append([dx, dy, dz, dyaw])
        yaw = (yaw + dyaw) % 360.0
    return actions


def planted_faults(actions):
    """(kind, faulty actions): each step dropped, each doubled, each move's length scaled, each
    horizontal move reversed or flown along the other axis, each turn to the other side (bar a half
    turn), and each immediately repeated block of
    steps (compared in the body frame) flown once instead of twice."""
    for i, action in enumerate(actions):
        yield "dropped step", actions[:i] + actions[i + 1:]
        yield "doubled step", actions[:i + 1] + actions[i:]
        if math.hypot(*action[:3]) > 0.05:
            for factor in (0.5, 1.5):
                yield "wrong distance", actions[:i] + [[v * factor for v in action[:3]] + [action[3]]] + actions[i + 1:]
        if math.hypot(*action[:2]) > 0.05:
            dx, dy, dz, dyaw = action
            for wrong in ([-dx, -dy, dz, dyaw], [dy, dx, dz, dyaw]):
                yield "wrong direction", actions[:i] + [wrong] + actions[i + 1:]
        if 1.0 < abs(action[3]) < 179.0:
            yield "wrong turn side", actions[:i] + [action[:3] + [-action[3]]] + actions[i + 1:]
    steps, seen = _body(actions), set()
    for period in range(1, len(steps) // 2 + 1):
        for first in range(len(steps) - 2 * period + 1):
            if steps[first:first + period] == steps[first + period:first + 2 * period]:
                fewer = tuple(steps[:first + period] + steps[first + 2 * period:])
                if fewer not in seen:
                    seen.add(fewer)
                    yield "missing repetition", _world(list(fewer))


def _same(a, b):
    return len(a) == len(b) and all(abs(x - y) < 0.05 for u, v in zip(a, b) for x, y in zip(u, v))


@pytest.fixture(scope="module")
def catch_rates():
    """kind -> (caught, planted) over every reference of every suite, and over the four benchmark suites."""
    rates = {}
    for name in SUITES:
        for task in tasks(name):
            accepted = [task["expected"]] + (task.get("alternatives") or [])
            for kind, faulty in planted_faults(plan_of(task["reference"]).actions):
                if any(_same(faulty, sequence) for sequence in accepted):
                    continue
                caught = bool(check_actions(task["instruction"], faulty))
                for key in [kind, (name, kind)]:
                    hits, total = rates.get(key, (0, 0))
                    rates[key] = (hits + caught, total + 1)
    return rates


# Floors a little under the rates measured when each rule was written (all suites, dev suite included):
# dropped step 40%, doubled step 23%, wrong distance 42%, missing repetition 29%, wrong direction 24%,
# wrong turn side 30%.
# Squares and other shapes, whose legs repeat the same size, hide most faults: the basic suites' one- and
# two-step tasks show the check's reach without them.
@pytest.mark.parametrize("kind, floor", [("dropped step", 0.35), ("doubled step", 0.20), ("wrong distance", 0.38),
                                         ("missing repetition", 0.25), ("wrong direction", 0.20),
                                         ("wrong turn side", 0.25)])
def test_planted_faults_are_caught(catch_rates, kind, floor):
    hits, total = catch_rates[kind]
    per_suite = {name: catch_rates.get((name, kind)) for name in SUITES if (name, kind) in catch_rates}
    print(f"{kind}: {hits}/{total} = {hits / total:.0%}; " +
          ", ".join(f"{name} {h}/{n}" for name, (h, n) in per_suite.items()))
    assert hits / total >= floor


def test_swapped_steps_in_ordered_instructions_are_caught():
    """Two neighbouring steps of a reference swapped, on the tasks whose text reorders its steps ("before
    that", "after you", "finally"): 43 of 88 caught when the order check was written. The rest are
    swaps other findings catch (a body move flown before the turn it follows) or that it cannot tie to
    one clause ("the first move, which is north 10 m")."""
    caught = planted = 0
    for name in ("dev", "operator_dev"):
        for task in tasks(name):
            if "-order-" not in task["id"]:
                continue
            actions = task["expected"]
            for i in range(len(actions) - 1):
                swapped = actions[:i] + [actions[i + 1], actions[i]] + actions[i + 2:]
                if not _same(swapped, actions):
                    planted += 1
                    caught += any(f.kind == "order" for f in check_actions(task["instruction"], swapped))
    if not planted:
        pytest.skip("no ordered tasks")
    print(f"swapped steps: {caught}/{planted}")
    assert caught / planted >= 0.4


@pytest.mark.parametrize("name", ["basic", "basic_real_world"])
def test_every_dropped_step_and_wrong_distance_is_caught_on_the_basic_suites(catch_rates, name):
    for kind in ("dropped step", "wrong distance"):
        hits, total = catch_rates[(name, kind)]
        assert hits >= total - 1, f"{name} {kind}: {hits}/{total}"


@pytest.mark.parametrize("instruction, program, kind", [
    ("Fly 8 m north.", "aw.fly_to([6, 0, -10])", "distance"),
    ("Strafe right 5 m, three times.", "aw.fly_to([0, 5, -10])", "repetition"),
    ("Turn 90 degrees twice.", "aw.set_yaw(90)", "repetition"),
    ("Climb to 15 m.", "aw.fly_to([0, 0, -12])", "height"),
    ("Bring it down to 4 m above the ground.", "aw.fly_to([0, 0, -6])", "height"),
    ("Level off at 20 m, then fly north 5 m.", "aw.fly_to([0, 0, -30])\naw.fly_to([5, 0, -30])", "height"),
    ("Up 3, then climb to 18.", "aw.fly_to([0, 0, -13])\naw.fly_to([0, 0, -21])", "height"),
    ("Make an eighth of a turn to the right.", "aw.set_yaw(90)", "turn"),
    ("Face west, then fly forward 4 m.", "aw.set_yaw(90)\naw.fly_to([0, 4, -10])", "heading"),
    ("Turn right 45 degrees.", "aw.set_yaw(90)", "turn"),
    ("Descend at 30 degrees below the horizontal for 10 m.", "aw.fly_to([7.07, 0, -2.93])", "slope"),
    ("Fly a square with 5 m sides, heading held.",
     "aw.fly_to([5, 0, -10])\naw.fly_to([5, 5, -10])\naw.fly_to([0, 5, -10])", "shape"),
    ("Fly 5 m east, then 5 m north.", "aw.fly_to([0, 5, -10])", "distance"),
    ("Rotate 180 degrees, then fly 4 m forward.", "aw.set_yaw(180)\naw.set_yaw(0)\naw.set_yaw(180)\n"
                                                 "aw.fly_to([-4, 0, -10])", "steps"),
    ("Forward eight.", "aw.fly_to([6, 0, -10])", "distance"),
    ("Fly 8 m west.", "aw.fly_to([-8, 0, -10])", "direction"),
    ("Face east, then go forward 8 m.", "aw.set_yaw(90)\naw.fly_to([8, 0, -10])", "direction"),
    ("Fly north-east 10 metres.", "aw.fly_to([10, 0, -10])", "direction"),
    ("Descend 3 m.", "aw.fly_to([0, 0, -13])", "direction"),
    ("Go north 12 m and come home.", "aw.fly_to([12, 0, -10])", "return"),
    ("Fly a 10 m by 5 m rectangle, heading held.",
     "aw.fly_to([10, 0, -10])\naw.fly_to([10, 10, -10])\naw.fly_to([0, 10, -10])\naw.fly_to([0, 0, -10])", "shape"),
    ("Fly a hexagon with 6 m sides, without turning.",
     "aw.fly_to([6, 0, -10])\naw.fly_to([6, 6, -10])\naw.fly_to([0, 6, -10])\naw.fly_to([0, 0, -10])", "shape"),
    ("Fly south 6 m, then east 6 m, then return to where you started.",
     "aw.fly_to([-6, 0, -10])\naw.fly_to([-6, 6, -10])\naw.fly_to([-6, 0, -10])", "return"),
    ("Go forward 5 m and up 5 m together.", "aw.fly_to([5, 0, -10])\naw.fly_to([5, 0, -15])", "joint"),
    ("Turn left 90 degrees, then fly forward 10 m and up 3 m simultaneously.",
     "aw.set_yaw(270)\naw.fly_to([0, -10, -10])\naw.fly_to([0, -10, -13])", "joint"),
    ("Fly 6 m east, then climb 3 m.", "aw.fly_to([0, 6, -13])", "joint"),  # two moves flown as one
    ("Back 3 m, then left 3 m.", "aw.fly_to([-8, 0, -10])\naw.fly_to([-8, -3, -10])", "direction"),
    ("Forward 5 m, then a 5 m sidestep right.", "aw.fly_to([5, 0, -10])\naw.fly_to([10, 0, -10])", "direction"),
    ("Face east, then 30 degrees further clockwise.", "aw.set_yaw(90)\naw.fly_to([0, 30, -10])", "turn"),
    ("Do a 180, then fly forward 6 m.", "aw.fly_to([6, 0, -10])", "turn"),
    ("Fly a 5 m square twice round, heading held.", _SQUARE_5, "shape"),
    ("Fly a 5 m square with heading held, climb 4 m, and repeat that square up there.",
     _SQUARE_5 + "\naw.fly_to([0, 0, -14])", "shape"),
    ("Square, side 5 m, heading held.", "aw.fly_to([5, 0, -10])\naw.fly_to([5, 5, -10])\naw.fly_to([0, 5, -10])",
     "shape"),
    ("Fly forward 12 m, turn right 90, forward 12 m, turn right 90, forward 12 m, turn right 90, forward 12 m, "
     "to close the square.", "aw.fly_to([12, 0, -10])\naw.set_yaw(90)\naw.fly_to([12, 12, -10])\naw.set_yaw(180)\n"
                             "aw.fly_to([0, 12, -10])\naw.set_yaw(270)", "distance"),
    # the order of clauses
    ("Fly 7 m east, though climb 2 m beforehand.", "aw.fly_to([0, 7, -10])\naw.fly_to([0, 7, -12])", "order"),
    ("Descend 4 m. Before that, turn right 90 degrees.", "aw.fly_to([0, 0, -6])\naw.set_yaw(90)", "order"),
    ("Fly forward 6 m after you climb 3 m.", "aw.fly_to([6, 0, -10])\naw.fly_to([6, 0, -13])", "order"),
    ("Turn left 45 degrees once you have flown north 6 m.", "aw.set_yaw(315)\naw.fly_to([6, 0, -10])", "order"),
    ("Fly 5 m south, but first turn to face west.", "aw.fly_to([-5, 0, -10])\naw.set_yaw(270)", "order"),
    ("As your final move, climb 2 m; before that, fly 8 m south.",
     "aw.fly_to([0, 0, -12])\naw.fly_to([-8, 0, -12])", "order"),
    ("Start by turning right 90 degrees. Fly 4 m east after that.", "aw.fly_to([0, 4, -10])\naw.set_yaw(90)",
     "order"),
    ("Climb 3 m. Before doing so, fly 4 m west. Prior to both, turn around.",
     "aw.set_yaw(180)\naw.fly_to([0, 0, -13])\naw.fly_to([0, -4, -13])", "order"),
    # a joint phrase's distances are one move; a turn's side; facing back; a return after one-axis moves
    ("Go forward 4 and up 4 together.", "aw.fly_to([4, 0, -14])\naw.fly_to([4, 0, -18])", "steps"),
    ("Back up 3 m and go down 3 m at once.", "aw.fly_to([-3, 0, -7])\naw.fly_to([-3, 0, -4])", "steps"),
    ("Turn left 60 degrees.", "aw.set_yaw(60)", "turn"),
    ("Fly 6 m east, then face back the way you came.", "aw.fly_to([0, 6, -10])\naw.set_yaw(180)", "heading"),
    ("Fly 5 m north and 5 m east, then return to the start.", "aw.fly_to([5, 5, -10])\naw.fly_to([0, 0, -10])",
     "joint"),
    # legs: a move of the side's length, flown nose or tail first where the text says so
    ("Fly a rectangle, 10 m long and 4 m wide, heading held.",
     "aw.fly_to([10, 0, -10])\naw.fly_to([10, 10, -10])\naw.fly_to([0, 10, -10])\naw.fly_to([0, 0, -10])", "shape"),
    ("Fly a 5 m square nose first, clockwise from north.", _SQUARE_5, "heading"),
    ("Fly a 5 m square tail first, clockwise from north.", _NOSE_FIRST_SQUARE_5, "heading"),
    ("Turn right 90, fly 5 m forward, turn right 90, fly 5 m forward.",
     "aw.set_yaw(90)\naw.fly_to([0, 5, -10])\naw.fly_to([0, 10, -10])", "turn"),
    ("Fly a 5 m square with the heading held, then climb 3 m and fly it again.",
     _SQUARE_5 + "\naw.fly_to([0, 0, -13])", "shape"),
    ("Fly a 4 m by 2 m rectangle in the vertical plane: 2 m up, 4 m forward, 2 m down, 4 m back.",
     "aw.fly_to([0, 0, -14])\naw.fly_to([2, 0, -14])\naw.fly_to([2, 0, -10])\naw.fly_to([0, 0, -10])", "direction"),
    ("Rotate 90 left, fly forward 7 m, then come back to the start point and face your original direction.",
     "aw.set_yaw(270)\naw.move(7, 0, 0)\naw.fly_to([0, 0, -10])\naw.set_yaw(180)", "heading"),
    # a retrace: the last moves flown back, newest first
    ("Up 4, north 5, east 5. Now undo those three moves in reverse order.",
     "aw.fly_to([0, 0, -14])\naw.fly_to([5, 0, -14])\naw.fly_to([5, 5, -14])\naw.fly_to([5, 0, -14])", "return"),
    ("Go right 3, forward 6, then come back to the start by reversing those moves.",
     "aw.fly_to([0, 3, -10])\naw.fly_to([6, 3, -10])\naw.fly_to([0, 0, -10])", "return"),
    # a square's legs in world terms: a list of compass legs, or a first leg and a way round
    ("Fly a 5 m square counter-clockwise from north, heading held.", _SQUARE_5, "shape"),
    ("Box of 5 m sides, legs north, west, south, east, nose held north.", _SQUARE_5, "shape"),
    ("Square, 5 m sides, starting east and turning right, heading held.", _SQUARE_5, "shape"),
    ("Figure-8 of two 5 m squares, heading held: the first clockwise from north, then counter-clockwise from west.",
     _SQUARE_5 + "\n" + _SQUARE_5, "shape"),
    ("Fly a 5 m square north, east, south, west, then the same square west, south, east, north. Heading held.",
     _SQUARE_5 + "\naw.fly_to([0, 0, -10])", "shape"),
])
def test_specific_faults_are_caught(instruction, program, kind):
    findings = check(instruction, plan_of(program))
    assert kind in {f.kind for f in findings}, summary(findings)
    assert all(isinstance(f, Finding) and f.message for f in findings)


@pytest.mark.parametrize("instruction, program", [
    ("Fly 8 m north.", "aw.fly_to([8, 0, -10])"),
    ("Strafe right 5 m, three times.", "for i in range(3):\n    p = aw.get_drone_position()\n"
                                       "    aw.fly_to([p[0], p[1] + 5, p[2]])"),
    ("Turn 90 degrees twice.", "aw.set_yaw(90)\naw.set_yaw(180)"),
    ("Climb to 15 m.", "aw.fly_to([0, 0, -15])"),
    ("Bring it down to 4 m above the ground.", "aw.fly_to([0, 0, -4])"),
    ("Level off at 20 m, then fly north 5 m.", "aw.fly_to([0, 0, -20])\naw.fly_to([5, 0, -20])"),
    ("Change altitude to 12 metres. Gain height until you are 14 m up.", "aw.fly_to([0, 0, -12])\naw.fly_to([0, 0, -14])"),
    ("Up 3, then climb to 18.", "aw.fly_to([0, 0, -13])\naw.fly_to([0, 0, -18])"),
    ("Fly north up to 5 m.", "aw.fly_to([5, 0, -10])"),  # a bound, not a height
    ("Repeat up to 3 times: fly north 2 m.", "for i in range(3):\n    p = aw.get_drone_position()\n"
                                             "    aw.fly_to([p[0] + 2, p[1], p[2]])"),
    ("Make an eighth of a turn to the right.", "aw.set_yaw(45)"),
    ("1) turn clockwise one hundred twenty degrees 2) fly 5 m north.", "aw.set_yaw(120)\naw.fly_to([5, 0, -10])"),
    ("Face west, then fly forward 4 m.", "aw.set_yaw(270)\naw.fly_to([0, -4, -10])"),
    ("Climb one and a half metres, then go forward twelve.", "aw.fly_to([0, 0, -11.5])\naw.fly_to([12, 0, -11.5])"),
    ("Heading zero-niner-zero. Forward one-two metres.", "aw.set_yaw(90)\naw.fly_to([0, 12, -10])"),
    ("In one move, go to the point 3 m north and 3 m east.", "aw.fly_to([3, 3, -10])"),
    ("Fly north-east 10 metres.", "aw.fly_to([7.071, 7.071, -10])"),
    ("Turn left 90 degrees, then fly east 7 metres in world coordinates, then forward 7 metres.",
     "aw.set_yaw(270)\naw.fly_to([0, 7, -10])\naw.fly_to([0, 0, -10])"),
    ("Face east, then move backwards 8 m in the global frame.", "aw.set_yaw(90)\naw.fly_to([-8, 0, -10])"),
    ("Yaw left 120 degrees, then yaw back to where you were pointing at the start.",  # a heading, not a place
     "aw.set_yaw(240)\naw.set_yaw(0)"),
    ("Fly 10 m in the top-right direction at 30 degrees above the horizontal.",  # not along one axis
     "aw.fly_to([0, 8.66, -15])"),
    ("Go north 12 m and come home.", "aw.fly_to([12, 0, -10])\naw.fly_to([0, 0, -10])"),
    ("Fly a rectangle 10 m by 5 m, heading held.",
     "aw.fly_to([10, 0, -10])\naw.fly_to([10, 5, -10])\naw.fly_to([0, 5, -10])\naw.fly_to([0, 0, -10])"),
    ("Go forward 5 m and up 5 m together.", "aw.fly_to([5, 0, -15])"),
    ("Turn left 90 degrees, then fly forward 10 m and up 3 m simultaneously.",
     "aw.set_yaw(270)\naw.fly_to([0, -10, -13])"),
    ("Fly 6 m east, then climb 3 m.", "aw.fly_to([0, 6, -10])\naw.fly_to([0, 6, -13])"),
    ("Back 3 m, then left 3 m.", "aw.fly_to([-3, 0, -10])\naw.fly_to([-3, -3, -10])"),
    ("Do a 180, then fly forward 6 m.", "aw.set_yaw(180)\naw.fly_to([-6, 0, -10])"),
    ("Fly a 5 m square twice round, heading held.", _SQUARE_5 + "\n" + _SQUARE_5),
    # moves that may span two axes, and counts and words that are not laps, turns or moves
    ("Fly 10 m north, descending 2 m as it goes.", "aw.fly_to([10, 0, -8])"),
    ("Fly to 5 m north and 5 m east of here.", "aw.fly_to([5, 5, -10])"),
    ("Fly a 5 m square, then three laps of a 3 m square.",
     _SQUARE_5 + "\n" + "\n".join([_SQUARE_5.replace("5", "3")] * 3)),
    ("Fly a 5 m square, then spin twice around on the spot.", _SQUARE_5 + "\naw.set_yaw(180)\naw.set_yaw(0)" * 2),
    ("Drop 3 m, then go back up 3 m.", "aw.fly_to([0, 0, -7])\naw.fly_to([0, 0, -10])"),
    ("Do a 90-second hover, then fly 5 m north.", "aw.fly_to([5, 0, -10])"),
    ("Fly north over the square, 30 m, then climb 5 m.", "aw.fly_to([30, 0, -10])\naw.fly_to([30, 0, -15])"),
    # two collinear legs flown as one move: the figure-8's middle
    ("Two 5 m squares as a figure-8 through the start, heading held: north, east, south, west, then west, south, "
     "east, north.", _SQUARE_5.replace("\naw.fly_to([0, 0, -10])", "") +
     "\naw.fly_to([0, -5, -10])\naw.fly_to([-5, -5, -10])\naw.fly_to([-5, 0, -10])\naw.fly_to([0, 0, -10])"),
    # ordered clauses flown in their order, and order words that say less than they seem to
    ("Fly 7 m east, though climb 2 m beforehand.", "aw.fly_to([0, 0, -12])\naw.fly_to([0, 7, -12])"),
    ("Descend 4 m. Before that, turn right 90 degrees.", "aw.set_yaw(90)\naw.fly_to([0, 0, -6])"),
    ("Fly forward 6 m after you climb 3 m.", "aw.fly_to([0, 0, -13])\naw.fly_to([6, 0, -13])"),
    ("Climb 3 m. Before doing so, fly 4 m west. Prior to both, turn around.",
     "aw.set_yaw(180)\naw.fly_to([0, -4, -10])\naw.fly_to([0, -4, -13])"),
    ("Fly east 5 m; finally face north.", "aw.fly_to([0, 5, -10])"),  # it already faces north
    ("After flying 6 m south, first slide 3 m left, then climb 2 m.",  # "first" after the "after"
     "aw.fly_to([-6, 0, -10])\naw.fly_to([-6, -3, -10])\naw.fly_to([-6, -3, -12])"),
    ("Ending at heading 270, first fly south 8 m and then east 8 m.",
     "aw.fly_to([-8, 0, -10])\naw.fly_to([-8, 8, -10])\naw.set_yaw(270)"),
    ("Right 3 m, then forward 5 m; actually, do the forward move first.",  # it corrects itself
     "aw.fly_to([5, 0, -10])\naw.fly_to([5, 3, -10])"),
    ("Go forward 4 and up 4 together.", "aw.fly_to([4, 0, -14])"),
    ("Turn left 60 degrees.", "aw.set_yaw(300)"),
    ("Turn left onto 270.", "aw.set_yaw(270)"),  # a heading, not a turn of 270 to the left
    ("Fly 6 m east, then face back the way you came.", "aw.fly_to([0, 6, -10])\naw.set_yaw(270)"),
    ("Fly 5 m north and 5 m east, then return to the start.",
     "aw.fly_to([5, 0, -10])\naw.fly_to([5, 5, -10])\naw.fly_to([0, 0, -10])"),
    ("Fly a rectangle, 10 m long and 4 m wide, heading held.",
     "aw.fly_to([10, 0, -10])\naw.fly_to([10, 4, -10])\naw.fly_to([0, 4, -10])\naw.fly_to([0, 0, -10])"),
    ("Fly a 5 m square nose first, clockwise from north.", _NOSE_FIRST_SQUARE_5),
    ("Fly a 5 m square tail first, clockwise from north.", _TAIL_FIRST_SQUARE_5),
    ("Fly a 5 m square nose first, then a 5 m square with the heading held.",  # two facing rules
     _NOSE_FIRST_SQUARE_5 + "\n" + _SQUARE_5),
    # a review's false alarms: "nose first" is not "do this first", "it" may be the drone, a clause
    # after "then after" holds the main one, "the way you came" needs a move before it, sides spelt apart
    ("Climb 3 m, then fly 8 m north nose first.", "aw.fly_to([0, 0, -13])\naw.fly_to([8, 0, -13])"),
    ("Turn left 90 degrees and then back up 4 m tail first.", "aw.set_yaw(270)\naw.fly_to([0, 4, -10])"),
    ("Fly 5 m north, then after turning right 90 degrees fly 3 m forward.",
     "aw.fly_to([5, 0, -10])\naw.set_yaw(90)\naw.fly_to([5, 3, -10])"),
    ("Climb 2 m and after you reach the new height fly 6 m north.", "aw.fly_to([0, 0, -12])\naw.fly_to([6, 0, -12])"),
    ("Fly forward 6 m after it turns left 45 degrees.", "aw.set_yaw(315)\naw.move(6, 0, 0)"),
    ("Descend 3 m once it's flown 8 m north.", "aw.fly_to([8, 0, -10])\naw.fly_to([8, 0, -7])"),
    ("Fly 8 m east, then face north while flying back the way you came.",
     "aw.fly_to([0, 8, -10])\naw.fly_to([0, 0, -10])"),
    ("Turn around to face the way you came, then fly 10 m forward.", "aw.set_yaw(180)\naw.move(10, 0, 0)"),
    ("Turn 90 degrees counter clockwise.", "aw.set_yaw(270)"),
    ("Turn right 90 degrees, to end up facing east. Then fly 5 m forward.",
     "aw.set_yaw(90)\naw.fly_to([0, 5, -10])"),
    ("Fly 10 m north. At the end of the 10 m run, turn right 90 degrees. Then fly 5 m forward.",
     "aw.fly_to([10, 0, -10])\naw.set_yaw(90)\naw.fly_to([10, 5, -10])"),
    ("Fly 6 m east. Finally, descend 4 m. Hold there until told otherwise, then fly 2 m back.",
     "aw.fly_to([0, 6, -10])\naw.fly_to([0, 6, -6])\naw.move(-2, 0, 0)"),
    ("Fly a 5 m square clockwise from north, flying the first leg nose first.", _SQUARE_5),
    ("Turn right 90, fly 5 m forward, turn right 90, fly 5 m forward.",
     "aw.set_yaw(90)\naw.fly_to([0, 5, -10])\naw.set_yaw(180)\naw.fly_to([-5, 5, -10])"),
    ("Fly a 5 m square with the heading held, then climb 3 m and fly it again.",
     _SQUARE_5 + "\naw.fly_to([0, 0, -13])\n" + _SQUARE_5.replace("-10", "-13")),
    ("Fly a 4 m by 2 m rectangle in the vertical plane: 2 m up, 4 m forward, 2 m down, 4 m back.",
     "aw.fly_to([0, 0, -12])\naw.fly_to([4, 0, -12])\naw.fly_to([4, 0, -10])\naw.fly_to([0, 0, -10])"),
    ("Figure-8 of two 5 m squares, heading held: the first clockwise from north, then counter-clockwise from west.",
     _FIGURE_8_5),
    ("Fly a figure eight of 5 m squares, north, east, south, west, then west, south, east, north, heading held.",
     _FIGURE_8_5),
    ("Square, 5 m sides, first leg north, turning right at the corners, nose first.", _NOSE_FIRST_SQUARE_5),
    ("Up 4, north 5, east 5. Now undo those three moves in reverse order.",
     "aw.fly_to([0, 0, -14])\naw.fly_to([5, 0, -14])\naw.fly_to([5, 5, -14])\naw.fly_to([5, 0, -14])\n"
     "aw.fly_to([0, 0, -14])\naw.fly_to([0, 0, -10])"),
    ("Climb 6 m, fly 15 m north, then 8 m west, then fly back along those two horizontal legs in reverse order "
     "and descend 6 m.", "aw.fly_to([0, 0, -16])\naw.fly_to([15, 0, -16])\naw.fly_to([15, -8, -16])\n"
                         "aw.fly_to([15, 0, -16])\naw.fly_to([0, 0, -16])\naw.fly_to([0, 0, -10])"),
    ("Turn right 90, fly forward 10 m, and then swing back to the heading you started with.",
     "aw.set_yaw(90)\naw.move(10, 0, 0)\naw.set_yaw(0)"),
    ("Fly 10 m north, then turn 180 degrees to face the opposite direction along the original heading.",
     "aw.fly_to([10, 0, -10])\naw.set_yaw(180)"),
    # compass points to look at are not legs; squares of two sizes: which leg is whose is not read
    ("Look north, east, south, west, then fly a 5 m square clockwise from north with the heading held.",
     "aw.set_yaw(90)\naw.set_yaw(180)\naw.set_yaw(270)\naw.set_yaw(0)\n" + _SQUARE_5),
    ("Fly a 5 m square and then a 2 m square, both clockwise from north, heading held.",
     _SQUARE_5 + "\naw.fly_to([0, 2, -10])\naw.fly_to([2, 2, -10])\naw.fly_to([2, 0, -10])\naw.fly_to([0, 0, -10])"),
])
def test_the_right_plan_has_no_finding(instruction, program):
    assert check(instruction, plan_of(program)) == []


_N, _E, _S, _W = [5, 0, 0, 0], [0, 5, 0, 0], [-5, 0, 0, 0], [0, -5, 0, 0]


@pytest.mark.parametrize("instruction, actions", [
    # a review's false alarms of the square-legs rule: axes, corners, things named by compass points,
    # moves of another length, a turn or a first move that is not the square's, an order word
    ("Fly a 5 m box aligned north-south and east-west, clockwise from north.", [_N, _E, _S, _W]),
    ("Fly a 5 m square clockwise from the south-west corner.", [_N, _E, _S, _W]),
    ("Fly a 5 m square around the mast, filming its north, east, south and west faces in turn.", [_E, _S, _W, _N]),
    ("Fly a 5 m box counter-clockwise from north and photograph the north, east, south and west faces.",
     [_N, _W, _S, _E]),
    ("Fly a 5 m square counter-clockwise from east and aim the camera north, east, south, west at each corner.",
     [_E, _N, _W, _S]),
    ("Nudge 1 m north, east, south and west to test the controls, then fly a 5 m box clockwise from north.",
     [[1, 0, 0, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, -1, 0, 0], _N, _E, _S, _W]),
    ("Turn right 90 deg and fly a 5 m square starting north, heading held.", [[0, 0, 0, 90], _N, _W, _S, _E]),
    ("Start by flying north 10 m and fly a 5 m box counter-clockwise.", [[10, 0, 0, 0], _W, _S, _E, _N]),
    ("Fly a 5 m square clockwise, starting north of the pad.", [_E, _S, _W, _N]),
    ("Fly a 5 m square clockwise from east, but first fly one counter-clockwise from north.",
     [_N, _W, _S, _E, _E, _S, _W, _N]),
    ("Fly a 5 m square centred on the start, visiting the north-east, south-east, south-west and north-west "
     "corners.", [[2.5, 2.5, 0, 0], _S, _W, _N, _E]),
])
def test_square_legs_are_read_only_where_they_are_the_squares(instruction, actions):
    assert check_actions(instruction, actions) == []


def test_two_squares_with_the_same_way_round_are_two_courses():
    assert check_actions("Fly one 5 m square clockwise from north and one clockwise from south, heading held.",
                         [_N, _E, _S, _W] * 2)[0].kind == "shape"


@pytest.mark.parametrize("instruction", [
    "Do the thing we talked about.",  # nothing it can read
    "Fly over to the tower and have a look.",
    "Fly the same box again.",  # a repetition whose antecedent is a shape
    "Rise 3 metres for every 4 metres forward.",  # a ratio, not a length
])
def test_what_it_cannot_read_gives_no_finding(instruction):
    assert check(instruction, plan_of("aw.fly_to([1, 2, -12])")) == []


def test_numbers_in_words_and_digits_read_the_same():
    assert _normalize("five metres, 2.5 meters, twenty-five m, a hundred metres") == "5 m, 2.5 m, 25 m, 100 m"
    assert _normalize("one and a half metres, a metre and a half, half a metre") == "1.5 m, 1.5 m, 0.5 m"
    assert _normalize("turn 30° then forty-five degrees") == "turn 30 deg then 45 deg"
    assert _normalize("the right one, in one go") == "the right one, in one go"
    assert _normalize("1) one hundred twenty degrees 2) a hundred and five metres") == "; 120 deg ; 105 m"
    assert _normalize("the waypoints (2, 1) and (4, 3)") == "the waypoints (2, 1) and (4, 3)"


def test_summary_says_how_many_and_what():
    assert "accounts for everything" in summary([])
    text = summary([Finding("distance", "a"), Finding("turn", "b")])
    assert text.startswith("2 findings") and "a; b" in text


def test_a_plan_from_start_pose_and_actions_reads_the_same_as_a_dry_run():
    instruction = "Turn right 90, then fly forward 6 metres."
    plan = plan_of("aw.set_yaw(90)\naw.fly_to([0, 6, -10])")
    assert check(instruction, plan) == check_actions(instruction, plan.actions) == []
    assert check_actions(instruction, [[0, 0, 0, 90], [0, 4, 0, 0]], start=(5.0, 5.0, -8.0, 0.0))
