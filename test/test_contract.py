"""Everything that names a skill agrees with the one definition in ro_slm_ros.contract."""
import inspect
from pathlib import Path

import pytest

from ro_slm_ros import contract, executor, prompt
from ro_slm_ros.preflight import dry_run
from ro_slm_ros.vehicles import Vehicle
from ro_slm_ros.vehicles.kinematic import BENCHMARK_START, SimulatedVehicle
from ro_slm_ros.vehicles.mavlink import MavlinkVehicle
from ro_slm_ros.vehicles.ros_sim import RosSimVehicle

README = Path(__file__).resolve().parent.parent / "README.md"


@pytest.mark.parametrize("backend", [SimulatedVehicle, RosSimVehicle, MavlinkVehicle])
def test_every_backend_implements_every_skill_with_the_contract_arity(backend):
    for skill in contract.SKILLS.values():
        method = getattr(backend, skill.name)
        assert len(inspect.signature(method).parameters) - 1 == len(skill.params), skill.name
    assert not inspect.isabstract(backend)
    assert issubclass(backend, Vehicle)


def test_executor_accepts_exactly_the_contract_skills():
    for name, skill in contract.SKILLS.items():
        args = ", ".join("[0, 0, -10]" if p.kind == "vector3" else "0" for p in skill.params)
        executor.parse_program(f"x = aw.{name}({args})")
    with pytest.raises(executor.ProgramRejected):
        executor.parse_program("aw.move_by(1)")


def test_prompt_lists_every_skill_and_its_examples_are_valid_programs():
    system = prompt.gsce_system_prompt()
    for skill in contract.SKILLS.values():
        assert skill.signature in system
    for _, code in prompt.WORKED_EXAMPLES:
        assert dry_run(code, BENCHMARK_START).actions


def test_worked_examples_do_what_their_instructions_say():
    (_, ccw_forward), (_, climb_west_right) = prompt.WORKED_EXAMPLES
    assert dry_run(ccw_forward, BENCHMARK_START).actions == [[0, 0, 0, -90], [0, -5, 0, 0]]
    assert dry_run(climb_west_right, BENCHMARK_START).actions == [[0, 0, -3, 0], [0, 0, 0, -90], [6, 0, 0, 0]]


def test_readme_api_section_is_the_contract_table():
    text = README.read_text()
    assert contract.api_reference_markdown() in text
    assert contract.TAKEOFF_WHILE_AIRBORNE in text


@pytest.mark.parametrize("yaw, body, world", [
    (0, (1, 0, 0), (1, 0, 0)),
    (90, (1, 0, 0), (0, 1, 0)),
    (90, (0, 1, 0), (-1, 0, 0)),
    (180, (0, -1, 0), (0, 1, 0)),
    (0, (0, 0, 1), (0, 0, -1)),
])
def test_body_to_world(yaw, body, world):
    assert contract.body_to_world(body, yaw) == pytest.approx(world, abs=1e-9)


def test_angle_wrapping():
    assert contract.wrap_delta(180) == 180 and contract.wrap_delta(-180) == 180
    assert contract.wrap_delta(190) == -170 and contract.wrap_heading(-90) == 270
