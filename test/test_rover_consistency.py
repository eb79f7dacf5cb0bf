"""The rover's instruction–plan consistency check (ro_slm_ros/rover_consistency.py): silent on correct
programs, every rover suite reference included, and it finds planted faults."""
import math
from pathlib import Path

import pytest

from ro_slm_ros.evaluation.suites import load_suite
from ro_slm_ros.profiles import ROVER
from ro_slm_ros.rehearsal import rehearse
from ro_slm_ros.rover_consistency import Finding, check, check_actions, read, summary

ROOT = Path(__file__).resolve().parent.parent
SUITES = {name: ROOT / "suites" / f"{name}.jsonl" for name in ("rover_basic", "rover_advanced", "rover_dev")}


def plan_of(program):
    plan = rehearse(program, profile=ROVER)
    assert plan.error is None, plan.error
    return plan


def suite_tasks(name):
    if not SUITES[name].is_file():
        pytest.skip(f"{SUITES[name].relative_to(ROOT)} is not there (the rover suites are written separately)")
    return load_suite(str(SUITES[name]))[1]


# Correct programs for rover instructions in varied operator speech, written apart from the suites.
CORRECT = [
    ("Drive 2 m north, then face back the way you came.", "gv.move_to(0, 2)\ngv.turn_to(-90)"),
    ("Turn around to face the way you came, then drive 2 m forward.", "gv.turn(180)\ngv.move(2, 0)"),
    ("Go north 3 m and east 3 m, then come home.", "gv.move_to(0, 3)\ngv.move_to(3, 3)\ngv.move_to(0, 0)"),
    ("Drive 2 m forward and 1 m left at the same time.", "gv.move(2, 1)"),
    ("Drive 2 m forward.", "gv.move(2, 0)"),
    ("Strafe left one metre.", "gv.move(0, 1)"),
    ("Turn right 90 degrees.", "gv.turn(-90)"),
    ("Face north.", "gv.turn_to(90)"),
    ("Go 1.5 m west.", "x, y, yaw = gv.get_pose()\ngv.move_to(x - 1.5, y)"),
    ("Drive a 2 m square, turning left at each corner.", "for i in range(4):\n    gv.move(2, 0)\n    gv.turn(90)"),
    ("Drive forward 1 m three times.", "for i in range(3):\n    gv.move(1, 0)"),
    ("Drive 2 m north, then come back to where you started.",
     "x, y, yaw = gv.get_pose()\ngv.turn_to(90)\ngv.move(2, 0)\ngv.move_to(x, y)"),
    ("Back up half a metre.", "gv.move(-0.5, 0)"),
    ("Slide 0.8 m to the right, then drive forward 1.2 m.", "gv.move(0, -0.8)\ngv.move(1.2, 0)"),
    ("Turn left 45 degrees and drive 2 metres.", "gv.turn(45)\ngv.move(2, 0)"),
    ("Rotate 30 degrees clockwise.", "gv.turn(-30)"),
    ("Do a U-turn, then drive 1 m.", "gv.turn(180)\ngv.move(1, 0)"),
    ("Drive a 1.5 m by 1 m rectangle, turning right at each corner.",
     "gv.move(1.5, 0)\ngv.turn(-90)\ngv.move(1, 0)\ngv.turn(-90)\ngv.move(1.5, 0)\ngv.turn(-90)\ngv.move(1, 0)"),
    ("Drive an equilateral triangle with 1 m sides, turning left.",
     "for i in range(3):\n    gv.move(1, 0)\n    gv.turn(120)"),
    ("Move 1 m east and then 1 m north.", "gv.move_to(1, 0)\ngv.move_to(1, 1)"),
    ("Go one metre north-east.", "gv.move_to(0.7071, 0.7071)"),
    ("Turn to face west, then drive 2 m.", "gv.turn_to(180)\ngv.move(2, 0)"),
    ("Strafe right 0.5 m, twice.", "for i in range(2):\n    gv.move(0, -0.5)"),
    ("Drive 1 m forward and turn left 90 degrees. Do that four times.",
     "for i in range(4):\n    gv.move(1, 0)\n    gv.turn(90)"),
    ("Repeat three times: drive 1 m forward, then turn right 120 degrees.",
     "for i in range(3):\n    gv.move(1, 0)\n    gv.turn(-120)"),
    ("Drive 3 m forward, turn around and come back to the start.", "gv.move(3, 0)\ngv.turn(180)\ngv.move(3, 0)"),
    ("Please reverse 1 metre, then face south.", "gv.move(-1, 0)\ngv.turn_to(-90)"),
    ("Drive two metres ahead, strafe left one and a half metres, then return to the starting point.",
     "x, y, yaw = gv.get_pose()\ngv.move(2, 0)\ngv.move(0, 1.5)\ngv.move_to(x, y)"),
    ("Face east and strafe 1 m to your left.", "gv.turn_to(0)\ngv.move(0, 1)"),
    ("Turn left, then drive 1 m forward.", "gv.turn(90)\ngv.move(1, 0)"),
    ("Make a quarter turn to the right and roll forward 0.7 m.", "gv.turn(-90)\ngv.move(0.7, 0)"),
    ("Drive south 1.2 m.", "gv.move_to(0, -1.2)"),
    ("Go forward 1 m, then 1 m to the left, then 1 m back.", "gv.move(1, 0)\ngv.move(0, 1)\ngv.move(-1, 0)"),
    ("Drive a 1 m square clockwise without turning.", "gv.move(1, 0)\ngv.move(0, -1)\ngv.move(-1, 0)\ngv.move(0, 1)"),
    ("Turn right 90 degrees twice, then drive 2 m.", "gv.turn(-90)\ngv.turn(-90)\ngv.move(2, 0)"),
    ("Sidestep left 0.6 m and then sidestep right 0.6 m.", "gv.move(0, 0.6)\ngv.move(0, -0.6)"),
    ("Drive 1 m forward, then do it again.", "for i in range(2):\n    gv.move(1, 0)"),
    ("Head west for 2 metres, then come home.", "gv.move_to(-2, 0)\ngv.move_to(0, 0)"),
    ("Drive 1.5 m forward, turn left 90 degrees, drive 1 m, turn left 90 degrees, and drive 1.5 m.",
     "gv.move(1.5, 0)\ngv.turn(90)\ngv.move(1, 0)\ngv.turn(90)\ngv.move(1.5, 0)"),
    ("Turn to face north-west.", "gv.turn_to(135)"),
    ("Drive 2 meters forward, slide 1 meter to the right, then go back to where you started and face north.",
     "x, y, yaw = gv.get_pose()\ngv.move(2, 0)\ngv.move(0, -1)\ngv.move_to(x, y)\ngv.turn_to(90)"),
    ("Drive a square with 1.5 meter sides, turning left at each corner.",
     "for i in range(4):\n    gv.move(1.5, 0)\n    gv.turn(90)"),
    ("Go 1 m west, then 1 m south, then back to the start.", "gv.move_to(-1, 0)\ngv.move_to(-1, -1)\ngv.move_to(0, 0)"),
    ("Rotate 45 degrees counter-clockwise, then move 1 m forward twice.",
     "gv.turn(45)\nfor i in range(2):\n    gv.move(1, 0)"),
    ("Drive forward 2 m and then 2 m backward.", "gv.move(2, 0)\ngv.move(-2, 0)"),
    ("Go 1 m to the left.", "gv.turn(90)\ngv.move(1, 0)"),  # "go left" also read as a quarter turn and a drive
    ("Face north, then drive 1 m east.", "gv.turn_to(90)\ngv.move(0, -1)"),
    ("Turn left 90 degrees, then strafe right 1 m.", "gv.turn(90)\ngv.move(0, -1)"),
    ("Turn right 270 degrees.", "gv.turn(90)"),  # the short way round
    ("Drive a 1 m square, then turn to face south.",
     "for i in range(4):\n    gv.move(1, 0)\n    gv.turn(90)\ngv.turn_to(-90)"),
    ("Okay rover, nice and slowly, go forward one metre.", "gv.move(1, 0)"),
    ("Three times: strafe left 0.5 m, then drive forward 0.5 m.",
     "for i in range(3):\n    gv.move(0, 0.5)\n    gv.move(0.5, 0)"),
    ("Drive 2 m forward. Turn right. Drive 1 m. Then come back to where you started.",
     "gv.move(2, 0)\ngv.turn(-90)\ngv.move(1, 0)\ngv.move_to(0, 0)"),
    ("Go north 1 m and east 1 m in one move.", "gv.move_to(1, 1)"),
    ("Turn 90 degrees.", "gv.turn(-90)"),  # no side said: either way
    ("Drive 1 m forward, turn around, drive 1 m forward again.", "gv.move(1, 0)\ngv.turn(180)\ngv.move(1, 0)"),
    ("Drive the 2 m by 1 m rectangle counter-clockwise.",
     "gv.move(2, 0)\ngv.move(0, 1)\ngv.move(-2, 0)\ngv.move(0, -1)"),
    ("Left 90, forward 2, right 1.", "gv.turn(90)\ngv.move(2, 0)\ngv.move(0, -1)"),  # bare numbers
    ("Two laps of a 1 m square, nose first, left turns.", "for i in range(8):\n    gv.move(1, 0)\n    gv.turn(90)"),
    ("Rotate to a yaw of -90, then creep ahead 1.5 metres.", "gv.turn_to(-90)\ngv.move(1.5, 0)"),
    # other correct ways to drive the same instruction
    ("Go 1.5 m west.", "gv.turn_to(180)\ngv.move(1.5, 0)"),
    ("Turn right 90 degrees.", "gv.turn_to(-90)"),
    ("Drive a 2 m square, turning left at each corner.",
     "for i in range(3):\n    gv.move(2, 0)\n    gv.turn(90)\ngv.move(2, 0)"),
    ("Drive a 1 m square clockwise without turning.", "gv.move(0, -1)\ngv.move(-1, 0)\ngv.move(0, 1)\ngv.move(1, 0)"),
    ("Drive 2 m north, then come back to where you started.", "gv.move(0, 2)\ngv.move(0, -2)"),
    ("Drive 2 m forward and 1 m left at the same time.", "gv.move(2, 1)"),
    ("Drive 2 m forward and 1 m left.", "gv.move(2, 0)\ngv.move(0, 1)"),
    ("Back up 1 m.", "gv.turn(180)\ngv.move(1, 0)"),  # turning round and driving forward also backs up
    ("Turn around and drive 2 m back.", "gv.turn(180)\ngv.move(2, 0)"),  # "back" the way it came
    ("Turn around and drive 2 m back.", "gv.turn(180)\ngv.move(-2, 0)"),  # or backwards
    ("Drive 3 m forward and come straight back.", "gv.move(3, 0)\ngv.move(-3, 0)"),
    ("Strafe left 1 m, come back, then strafe right 1 m.", "gv.move(0, 1)\ngv.move(0, -1)\ngv.move(0, -1)"),
    ("Turn right to face north.", "gv.turn_to(90)"),  # the short way is left: the side is not checked
    ("Drive forward 1 m and turn left. Repeat that three times.",
     "for i in range(4):\n    gv.move(1, 0)\n    gv.turn(90)"),  # three more, or three in all
    ("Drive to the spot 3 m east and 1 m north of here in one straight move.", "gv.move_to(3, 1)"),
    ("Make a 90 degree left turn, then roll 1 m.", "gv.turn(90)\ngv.move(1, 0)"),
    ("Spin 180, then reverse 2 m.", "gv.turn(-180)\ngv.move(-2, 0)"),
    ("Drive forward 1 m, turn left 90 degrees, and repeat that three more times.",
     "for i in range(4):\n    gv.move(1, 0)\n    gv.turn(90)"),
    ("Twice: drive 1 m forward, then turn around.", "for i in range(2):\n    gv.move(1, 0)\n    gv.turn(180)"),
    ("Strafe left 1 m. Twice more.", "for i in range(3):\n    gv.move(0, 1)"),
    ("Three times, drive 1 m forward and turn right 120 degrees.",
     "for i in range(3):\n    gv.move(1, 0)\n    gv.turn(-120)"),
    ("Drive forward 2 m, then back 2 m, then do the whole thing again.",
     "for i in range(2):\n    gv.move(2, 0)\n    gv.move(-2, 0)"),
    ("Roll forward 1 m, slide right 1 m, roll back 1 m and slide left 1 m: a 1 m square.",
     "gv.move(1, 0)\ngv.move(0, -1)\ngv.move(-1, 0)\ngv.move(0, 1)"),
    ("Drive a zig-zag of five 1 m legs that alternate between north-east and south-east.",
     "import math\nr = math.sqrt(0.5)\nx, y, yaw = gv.get_pose()\nfor i in range(5):\n"
     "    y = y - r if i % 2 == 0 else y + r\n    x = x + r\n    gv.move_to(x, y)"),  # starting south-east
    ("Visit the waypoints (2, 1) and then (2, 3), then come home.",
     "gv.move_to(2, 1)\ngv.move_to(2, 3)\ngv.move_to(0, 0)"),
    ("Drive to the points (1, 0), (1, -1.5) and (-1, -1.5) in turn.",
     "gv.move(1, 0)\ngv.move(0, -1.5)\ngv.move_to(-1, -1.5)"),
    ("Drive 2 m forward, then face north.", "gv.move(2, 0)\ngv.turn_to(90)"),
    ("Face north, then drive 2 m forward.", "gv.turn_to(90)\ngv.move(2, 0)"),
    ("Drive through the points (1, 0), (2, 0) and (3, 0).", "gv.move(3, 0)"),  # on the way, not stops
    ("Visit the points (0, 1) and (1, 0) in any order, then come home.",
     "gv.move_to(1, 0)\ngv.move_to(0, 1)\ngv.move_to(0, 0)"),
    ("Go to the spot (0, 2) north of the start.", "gv.move_to(0, 2)"),  # a spot, not a list of points
    # places given from the start: reached, not driven as moves of those lengths
    ("Drive straight to the point 2 m east and 2 m south of the start, then to the point 4 m east and 1.5 m "
     "north of the start.", "gv.move_to(2, -2)\ngv.move_to(4, 1.5)"),
    ("Drive to the point 3 m north-east of where you started.", "gv.move_to(2.1213, 2.1213)"),
    ("Drive a 2 m triangle, turning left, and at each corner, before turning for the next side, look right 90 "
     "and back.", "for i in range(3):\n    gv.move(2, 0)\n    gv.turn(-90)\n    gv.turn(90)\n    gv.turn(120)"),
    ("Drive 2 m left.", "gv.turn(90)\ngv.move(2, 0)\ngv.turn(-90)"),  # turned to, and back
    ("Drive a 2 m square without turning around.", "for i in range(4):\n    gv.move(2, 0)\n    gv.turn(90)"),
    ("Drive a 2 m triangle, turning left at each corner, and stop at each corner to look around.",
     "gv.move(2, 0)\ngv.turn(-90)\ngv.turn(180)\ngv.turn(-90)\ngv.turn(120)\n"
     "for i in range(2):\n    gv.move(2, 0)\n    gv.turn(120)"),
    ("Drive a 2 m square, turning left at each corner, and face north at the end.",
     "for i in range(4):\n    gv.move(2, 0)\n    gv.turn(90)\ngv.turn_to(90)"),
    ("Turn left 45 degrees once you've gone 2 m west.", "x, y, yaw = gv.get_pose()\ngv.move_to(x - 2, y)\ngv.turn(45)"),
]

# Correct programs for instructions with parts the check leaves unread, on purpose: no finding, and
# no fault planted in them (what is unread cannot catch one).
PARTLY_READ = [
    ("Go to the spot one metre west and four metres south of your starting point, then to one metre south "
     "and 2.5 m east of it.", "gv.move_to(-1, -4)\ngv.move_to(2.5, -1)"),  # "of it": the start, or the spot?
    ("Drive an outward square spiral facing the direction of travel: legs west, north, east, south and round "
     "again, the first one metre long and each leg 0.5 m longer than the one before, 5 legs in all.",
     "for heading, length in [(180, 1), (90, 1.5), (0, 2), (-90, 2.5), (180, 3)]:\n    gv.turn_to(heading)\n"
     "    gv.move(length, 0)"),  # a change of length, not a move of 0.5 m
]


@pytest.mark.parametrize("instruction, program", CORRECT + PARTLY_READ)
def test_a_correct_program_has_no_finding(instruction, program):
    assert check(instruction, plan_of(program)) == []


# (instruction, faulty program, the finding kind it must give)
FAULTS = [
    ("Drive 2 m north, then face back the way you came.", "gv.move_to(0, 2)\ngv.turn_to(0)", "heading"),
    ("Go north 3 m and east 3 m, then come home.", "gv.move_to(3, 3)\ngv.move_to(0, 0)", "joint"),
    ("Drive 2 m forward.", "gv.move(3, 0)", "distance"),
    ("Drive 2 m forward.", "gv.move(-2, 0)", "direction"),
    ("Strafe left one metre.", "gv.move(0, -1)", "direction"),  # left and right swapped
    ("Back up half a metre.", "gv.move(0.5, 0)", "direction"),  # forward and back swapped
    ("Go forward 1 m, then 1 m to the left.", "gv.move(-1, 0)\ngv.move(0, 1)", "direction"),
    ("Slide 0.8 m to the right, then drive forward 1.2 m.", "gv.move(0, 0.8)\ngv.move(1.2, 0)", "direction"),
    ("Turn right 90 degrees.", "gv.turn(90)", "turn"),  # the turn the wrong way
    ("Rotate 30 degrees clockwise.", "gv.turn(-45)", "turn"),
    ("Turn left, then drive 1 m forward.", "gv.turn(-90)\ngv.move(1, 0)", "turn"),
    ("Face north.", "gv.turn_to(-90)", "heading"),
    ("Turn to face west, then drive 2 m.", "gv.turn_to(0)\ngv.move(2, 0)", "heading"),
    ("Go 1.5 m west.", "gv.move_to(1.5, 0)", "direction"),
    ("Face north, then drive 1 m east.", "gv.turn_to(90)\ngv.move(1, 0)", "direction"),
    ("Turn left 90 degrees, then strafe right 1 m.", "gv.turn(90)\ngv.move(0, 1)", "direction"),
    ("Drive 2 m north, then come back to where you started.", "gv.turn_to(90)\ngv.move(2, 0)", "return"),  # no return
    ("Head west for 2 metres, then come home.", "gv.move_to(-2, 0)\ngv.move_to(-0.5, 0)", "return"),
    ("Drive forward 1 m three times.", "for i in range(2):\n    gv.move(1, 0)", "repetition"),  # too few
    ("Drive forward 1 m three times.", "for i in range(4):\n    gv.move(1, 0)", "steps"),  # too many
    ("Strafe right 0.5 m, twice.", "gv.move(0, -0.5)", "repetition"),
    ("Drive 1 m forward and turn left 90 degrees. Do that four times.",
     "for i in range(3):\n    gv.move(1, 0)\n    gv.turn(90)", "repetition"),
    ("Drive a 2 m square, turning left at each corner.",
     "for i in range(4):\n    gv.move(2, 0)\n    gv.turn(-90)", "turn"),
    ("Drive a 2 m square, turning left at each corner.",
     "for i in range(3):\n    gv.move(2, 0)\n    gv.turn(90)", "repetition"),
    ("Drive a square with 1.5 meter sides, turning left at each corner.",
     "for i in range(4):\n    gv.move(2, 0)\n    gv.turn(90)", "distance"),
    ("Drive a 1 m square clockwise without turning.",
     "gv.move(1, 0)\ngv.move(0, 1)\ngv.move(-1, 0)\ngv.move(0, -1)", "shape"),  # the other way round
    ("Drive a 1 m square clockwise without turning.",
     "gv.move(1, 0)\ngv.move(0, -1)\ngv.move(1, 0)\ngv.move(0, 1)", "shape"),  # a leg reversed: open
    ("Drive an equilateral triangle with 1 m sides, turning left.",
     "for i in range(3):\n    gv.move(1, 0)\n    gv.turn(-120)", "turn"),
    ("Drive straight to the point 2 m east and 2 m south of the start, then to the point 4 m east and 1.5 m "
     "north of the start.", "gv.move_to(4, 1.5)\ngv.move_to(2, -2)", "waypoint"),  # out of order
    ("Drive to the point 2 m east and 1 m north of the start.", "gv.move_to(1, 2)", "waypoint"),  # axes swapped
    ("Pentagon, 2 m edges, left turns, nose leading.",  # two turns at each corner: a pentagram
     "for i in range(5):\n    gv.move(2, 0)\n    gv.turn(72)\n    gv.turn(72)", "shape"),
    ("Go north 1 m and east 1 m in one move.", "gv.move_to(1, -1)", "direction"),
    ("Turn left 90 degrees.", "gv.turn(90)\ngv.move(1, 0)", "steps"),  # a move nobody asked for
    ("Left 90, forward 2, right 1.", "gv.turn(90)\ngv.move(2, 0)\ngv.move(0, 1)", "direction"),
    ("Rotate to a yaw of -90, then creep ahead 1.5 metres.", "gv.turn_to(90)\ngv.move(1.5, 0)", "heading"),
    ("Visit the waypoints (2, 1) and then (2, 3), then come home.",
     "gv.move_to(2, 1)\ngv.move_to(3, 2)\ngv.move_to(0, 0)", "waypoint"),  # a point with its axes swapped
    ("Visit the points (1, 0), then (1, 1).", "gv.move_to(1, 1)\ngv.move_to(1, 0)", "waypoint"),  # out of order
    ("Drive 1 m forward, face north, drive 1 m forward and face west.",  # west on the way, not at the end
     "gv.move(1, 0)\ngv.turn_to(90)\ngv.move(1, 0)\ngv.turn_to(180)\ngv.turn_to(90)", "heading"),
    ("Hexagon with 1 m sides, anticlockwise, heading held.",  # turns at the corners of a held heading
     "for i in range(6):\n    gv.move(1, 0)\n    gv.turn(60)", "steps"),
    ("Triangle, 2 m sides, left turns, nose leading.",  # a look aside and back that nobody asked for
     "for i in range(3):\n    gv.move(2, 0)\n    gv.turn(90)\n    gv.turn(-90)\n    gv.turn(120)", "steps"),
    ("Turn left 45 degrees once you've gone 2 m west.", "for i in range(2):\n    gv.turn(45)", "distance"),
]


@pytest.mark.parametrize("instruction, program, kind", FAULTS)
def test_a_planted_fault_gives_a_finding(instruction, program, kind):
    findings = check(instruction, plan_of(program))
    assert kind in {f.kind for f in findings}, summary(findings)
    assert all(isinstance(f, Finding) and f.message for f in findings)


@pytest.mark.parametrize("instruction", [
    "Do the thing we talked about.",  # nothing it can read
    "Drive over to the charging dock.",
    "Drive 2 m forward. No, make it 3 m.",  # it corrects itself
    "Don't drive 2 m forward; strafe 1 m left instead.",
    "Drive 50 cm forward.",  # a unit it does not read
    "Drive forward until you're 2 m from the wall.",
    "Turn to 90 degrees.",  # a heading in a convention it does not know (compass or yaw)
    "Drive a zig-zag across the room.",
    "Drive 2 m toward the start.",  # towards, not back to
    "Drive forward twice as far as before.",
])
def test_what_it_cannot_read_gives_no_finding(instruction):
    assert check(instruction, plan_of("gv.move(0.7, 0.3)\ngv.turn(33)")) == []


def test_a_clause_it_cannot_read_states_nothing_and_turns_the_whole_plan_checks_off():
    reading = read("Drive 2 m forward, then park next to the red bin.")
    assert [m.describe() for m in reading.moves] == ["2 m forward"] and not reading.complete
    # the extra move is not a finding: the unread clause may ask for it
    assert check("Drive 2 m forward, then park next to the red bin.", plan_of("gv.move(2, 0)\ngv.move(0, 1)")) == []
    assert check("Drive 2 m forward.", plan_of("gv.move(2, 0)\ngv.move(0, 1)"))  # read in full: one move too many
    reading = read("Back up 1 m, then do the same to the left.")
    assert [m.describe() for m in reading.moves] == ["1 m back"] and not reading.complete


def test_numbers_in_words_and_digits_and_units_read_the_same():
    for instruction in ("Drive two metres forward.", "Drive 2 m forward.", "drive 2.0 meters forward",
                        "Drive forward 2.", "Drive 2-metre forward"):
        assert [m.describe() for m in read(instruction).moves] == ["2 m forward"], instruction
    assert [m.describe() for m in read("Slide a metre and a half to the left.").moves] == ["1.5 m left"]
    assert [t.describe() for t in read("Rotate ninety degrees anticlockwise.").turns] == ["turn left 90 degrees"]


def test_one_move_may_account_for_two_perpendicular_statements_but_not_two_parallel_ones():
    assert check("Drive 2 m forward and 1 m left at the same time.", plan_of("gv.move(2, 1)")) == []
    assert check("Drive 1 m forward, then 1 m forward again.", plan_of("gv.move(1, 0)\ngv.move(0, 1)"))


def test_check_on_a_plan_and_on_its_actions_agree():
    instruction = "Turn left 90, then drive 1.5 m forward and come back to the start."
    plan = plan_of("gv.turn(90)\ngv.move(1.5, 0)\ngv.move_to(0, 0)")
    assert check(instruction, plan) == check_actions(instruction, plan.actions) == []
    assert check_actions(instruction, [[0, 0, 0, 90], [0, 1.5, 0, 0]], start=(1.0, 1.0, 0.0, 0.0))


def test_it_never_raises_on_odd_text():
    for text in ["", "   ", "....", "turn turn turn", "drive -2 m", "9" * 80 + " m", "square square",
                 "repeat: repeat: repeat", "a 0 m square", "turn left 1e9 degrees", "x" * 5000, "(((",
                 "go home " * 200]:
        assert isinstance(check(text, plan_of("gv.move(1, 0)")), list)


# the rover suites
@pytest.mark.parametrize("name", list(SUITES))
def test_no_false_alarm_on_any_rover_suite_reference(name):
    alarms = []
    for task in suite_tasks(name):
        findings = check(task.instruction, plan_of(task.reference))
        for sequence in task.alternatives:
            findings += check_actions(task.instruction, sequence)
        if findings:
            alarms.append(f"{task.id}: {task.instruction}\n    {summary(findings)}")
    assert not alarms, f"{len(alarms)} false alarms:\n" + "\n".join(alarms)


def _body(actions):
    """Odom transitions as (forward, left, dyaw) at the heading each one starts from."""
    yaw, steps = 0.0, []
    for dx, dy, _, dyaw in actions:
        r = math.radians(yaw)
        steps.append([dx * math.cos(r) + dy * math.sin(r), -dx * math.sin(r) + dy * math.cos(r), dyaw])
        yaw += dyaw
    return steps


def _odom(steps):
    yaw, actions = 0.0, []
    for forward, left, dyaw in steps:
        r = math.radians(yaw)
        dx, dy = forward * math.cos(r) - left * math.sin(r), forward * math.sin(r) + left * math.cos(r)
        actions.append([dx, dy, 0.0, dyaw])
        yaw += dyaw
    return actions


def planted_faults(actions):
    """(kind, faulty actions), as a slip in the program would make them: each move negated, each move
    scaled by 1.5, each turn's sign swapped (not a half turn, which is the same either way). The
    program's later body moves follow the faulty turn."""
    steps = _body(actions)
    for i, (forward, left, dyaw) in enumerate(steps):
        if math.hypot(forward, left) > 0.05:
            yield "negated move", _odom(steps[:i] + [[-forward, -left, dyaw]] + steps[i + 1:])
            yield "scaled move", _odom(steps[:i] + [[1.5 * forward, 1.5 * left, dyaw]] + steps[i + 1:])
        if abs(dyaw) > 0.5 and abs(abs(dyaw) - 180.0) > 2.0:
            yield "swapped turn", _odom(steps[:i] + [[forward, left, -dyaw]] + steps[i + 1:])


def _same(a, b):
    return len(a) == len(b) and all(abs(x - y) < 0.05 for u, v in zip(a, b) for x, y in zip(u, v))


def _rates(cases):
    """kind -> (caught, planted) over (instruction, reference actions, accepted sequences)."""
    rates = {}
    for instruction, actions, accepted in cases:
        for kind, faulty in planted_faults(actions):
            if any(_same(faulty, sequence) for sequence in accepted):
                continue  # the slip gives another correct sequence
            hits, total = rates.get(kind, (0, 0))
            rates[kind] = (hits + bool(check_actions(instruction, faulty)), total + 1)
    return rates


@pytest.fixture(scope="module")
def suite_rates():
    """Per suite, and for the rover dev suite its mission category apart from the rest."""
    rates = {}
    for name in SUITES:
        if SUITES[name].is_file():
            tasks = load_suite(str(SUITES[name]))[1]
            groups = {name: tasks} if name != "rover_dev" else {
                name: [t for t in tasks if "-mission-" not in t.id],
                "rover_dev missions": [t for t in tasks if "-mission-" in t.id]}
            for group, chosen in groups.items():
                rates[group] = _rates([(t.instruction, plan_of(t.reference).actions, [t.expected] + t.alternatives)
                                       for t in chosen])
    return rates


# Floors a little under the rates measured when the check was written (a fault is caught when the faulty
# sequence has a finding): rover_basic 97% / 100% / 100% (negated move / scaled move / swapped turn),
# rover_advanced 92% / 92% / 92%, rover_dev 92% / 92% / 93%. What it misses: faults in moves whose
# direction the text leaves to a heading rule or a shape it does not read (a figure-8 of two squares, "the
# same way"), a swapped final corner turn, and the order of moves, which it does not check. The rover dev
# suite's mission category, added later, is floored apart: the check reads few of its words (lanes,
# "double that distance", laps; waypoint coordinates only as points to reach, which the faults before a
# return do not test), and catches 40% / 49% / 15% there (the rest of the suite: 92% / 92% / 94%).
SUITE_FLOORS = {
    "rover_basic": {"negated move": 0.92, "scaled move": 0.95, "swapped turn": 0.95},
    "rover_advanced": {"negated move": 0.85, "scaled move": 0.85, "swapped turn": 0.85},
    "rover_dev": {"negated move": 0.85, "scaled move": 0.85, "swapped turn": 0.85},
    "rover_dev missions": {"negated move": 0.35, "scaled move": 0.45, "swapped turn": 0.1},
}


@pytest.mark.parametrize("name, kind", [(name, kind) for name in SUITE_FLOORS for kind in SUITE_FLOORS[name]])
def test_planted_faults_in_the_rover_suites_are_caught(suite_rates, name, kind):
    if name not in suite_rates:
        pytest.skip(f"{SUITES[name.split()[0]].relative_to(ROOT)} is not there")
    hits, total = suite_rates[name][kind]
    print(f"{name} {kind}: {hits}/{total} = {hits / total:.0%}")
    assert hits / total >= SUITE_FLOORS[name][kind]


def test_planted_faults_in_the_own_cases_are_caught():
    rates = _rates([(instruction, plan_of(program).actions, [plan_of(program).actions])
                    for instruction, program in CORRECT])
    print({kind: f"{hits}/{total}" for kind, (hits, total) in rates.items()})
    # measured: 170/183, 173/183, 63/76
    for kind, floor in {"negated move": 0.88, "scaled move": 0.93, "swapped turn": 0.75}.items():
        hits, total = rates[kind]
        assert hits / total >= floor, (kind, hits, total)
