"""What the executor accepts, and that it computes what Python would."""
import pytest

from ro_slm_ros.executor import Interpreter, parse_program, strip_code_fences
from ro_slm_ros.recording import SkillRecorder
from ro_slm_ros.vehicles.kinematic import SimulatedVehicle


def run(source):
    vehicle = SimulatedVehicle()
    recorder = SkillRecorder(vehicle)
    result = Interpreter(recorder).run(parse_program(source))
    return vehicle, recorder, result


def test_strips_markdown_fences_and_prefers_python_blocks():
    text = "Here you go:\n```text\nnot code\n```\n```python\naw.land()\n```\nDone."
    assert strip_code_fences(text) == "aw.land()"
    assert strip_code_fences("```\naw.takeoff()\n```") == "aw.takeoff()"
    assert strip_code_fences("```python\naw.takeoff()\n") == "aw.takeoff()"  # unterminated fence
    assert strip_code_fences("aw.land()") == "aw.land()"


def test_body_frame_move_with_math_and_loops():
    source = """
import math
aw.set_yaw(aw.get_yaw() + 90)
for i in range(2):
    p = aw.get_drone_position()
    h = math.radians(aw.get_yaw())
    aw.fly_to([p[0] + 3 * math.cos(h), p[1] + 3 * math.sin(h), p[2]])
if aw.get_drone_position()[1] > 5 and not False:
    aw.set_yaw(0)
else:
    aw.set_yaw(180)
"""
    vehicle, recorder, result = run(source)
    assert recorder.actions() == [[0, 0, 0, 90], [0, 3, 0, 0], [0, 3, 0, 0], [0, 0, 0, -90]]
    assert vehicle.state().pose == pytest.approx((0, 6, -10, 0))
    assert result.skill_calls == 10


def test_loop_over_a_literal_table_of_legs():
    _, recorder, _ = run(
        "for heading, dx, dy in [(90, 5, 0), (180, 0, 5)]:\n"
        "    aw.set_yaw(heading)\n"
        "    x, y, z = aw.get_drone_position()\n"
        "    aw.fly_to([x + dx, y + dy, z])")
    assert recorder.actions() == [[0, 0, 0, 90], [5, 0, 0, 0], [0, 0, 0, 90], [0, 5, 0, 0]]


def test_list_comprehension_derives_a_second_square_from_the_first():
    _, recorder, result = run(
        "legs = [(5, 0), (0, 5)]\n"
        "dx = 'kept'\n"
        "mirrored = [(dx, -dy) for dx, dy in legs if dx > 0]\n"
        "legs = [(-dx, -dy) for dx, dy in reversed(legs)]\n"
        "for side in range(2):\n"
        "    x, y, z = aw.get_drone_position()\n"
        "    aw.fly_to([x + legs[side][0], y + legs[side][1], z])\n"
        "aw.fly_to([x + mirrored[0][0], y + mirrored[0][1], z])\n"
        "print(dx)")
    assert recorder.actions() == [[0, -5, 0, 0], [-5, 0, 0, 0], [10, 0, 0, 0]]
    assert result.output == ["kept"]


def test_list_item_assignment_unpacking_and_print():
    _, recorder, result = run(
        "x, y, z = aw.get_drone_position()\np = [x, y, z]\np[2] -= 2\naw.fly_to(p)\nprint(f'z={p[2]:.1f}', min(1, 2))")
    assert recorder.actions() == [[0, 0, -2, 0]]
    assert result.output == ["z=-12.0 1"]


def test_takeoff_while_airborne_records_no_action():
    vehicle, recorder, _ = run("aw.takeoff()")
    assert recorder.actions() == []
    assert vehicle.state().pose == (0.0, 0.0, -10.0, 0.0)


def test_yaw_transitions_wrap_to_plus_minus_180():
    _, recorder, _ = run("aw.set_yaw(180)\naw.set_yaw(-30)\naw.set_yaw(720 + 10)")
    assert recorder.actions() == [[0, 0, 0, 180], [0, 0, 0, 150], [0, 0, 0, 40]]
