"""aw.move: one straight leg by a body offset, checked and flown like the fly_to of its world point."""
import math

import pytest

from ro_slm_ros.errors import SkillError
from ro_slm_ros.executor import ProgramError, ProgramRejected, parse_program
from ro_slm_ros.mission import MissionRunner, Rejected
from ro_slm_ros.preflight import PlanRejected, SafetyLimits, check_plan, dry_run
from ro_slm_ros.rehearsal import rehearse
from ro_slm_ros.safety import SafetyGuard
from ro_slm_ros.vehicles import VehicleState
from ro_slm_ros.vehicles.kinematic import SimulatedVehicle


@pytest.mark.parametrize("yaw", [0, 37, 90, 200, 315])
def test_move_is_the_body_to_world_line_at_every_heading(yaw):
    start = VehicleState.from_pose(1, 2, -10, yaw)
    by_move = dry_run("aw.move(4, -3, 2)", start).actions
    by_line = dry_run(
        "import math\nx, y, z = aw.get_drone_position()\nyaw = math.radians(aw.get_yaw())\n"
        "forward, right, up = 4, -3, 2\n"
        "aw.fly_to([x + forward * math.cos(yaw) - right * math.sin(yaw), "
        "y + forward * math.sin(yaw) + right * math.cos(yaw), z - up])", start).actions
    assert by_move == by_line
    rad = math.radians(yaw)  # written out here, not through contract.body_to_world
    assert by_move[0][:3] == pytest.approx([4 * math.cos(rad) + 3 * math.sin(rad),
                                            4 * math.sin(rad) - 3 * math.cos(rad), -2], abs=1e-3)


def test_move_in_literal_numbers():
    start = VehicleState.from_pose(0, 0, -10, 90)
    assert dry_run("aw.move(5, 0, 0)\naw.move(0, 0, -3)\naw.move(0, 2, 0)", start).actions == [
        [0, 5, 0, 0], [0, 0, 3, 0], [-2, 0, 0, 0]]


def test_preflight_refuses_a_move_by_where_it_lands():
    start = VehicleState.from_pose(45, 0, -10, 0)
    with pytest.raises(PlanRejected, match="beyond the 50 m geofence"):
        check_plan(dry_run("aw.move(6, 0, 0)", start), SafetyLimits())
    with pytest.raises(PlanRejected, match="altitude 31.0 m"):
        check_plan(dry_run("aw.move(0, 0, 21)", start), SafetyLimits())


class Swaying(SimulatedVehicle):
    """Reports a heading 10 degrees further round at every reading, and records what it is sent."""

    def __init__(self, start):
        super().__init__(start)
        self.readings, self.sent = 0, []

    def state(self):
        self.readings += 1
        self.model.yaw_deg = (self.model.yaw_deg + 10) % 360
        return super().state()

    def fly_to(self, point):
        self.sent.append(list(point))
        super().fly_to(point)


def test_the_guard_refuses_a_move_by_where_it_lands():
    vehicle = SimulatedVehicle(VehicleState.from_pose(45, 0, -10, 0))
    guard = SafetyGuard(vehicle, SafetyLimits())
    with pytest.raises(SkillError, match="safety guard refused aw.move: .*51.0 m from home"):
        guard.move(6, 0, 0)
    assert vehicle.state().position == (45, 0, -10)
    guard.move(0, 3, 1)  # heading north: right is east
    assert vehicle.state().position == pytest.approx((45, 3, -11))


def test_the_guard_sends_the_move_from_the_reading_the_plan_check_saw():
    vehicle = Swaying(VehicleState.from_pose(0, 0, -10, 0))
    guard = SafetyGuard(vehicle, SafetyLimits())
    seen = guard.state()  # what the recorder reads and the mission checks the call against
    guard.move(10, 0, 0)
    expected = [10 * math.cos(math.radians(seen.yaw_deg)), 10 * math.sin(math.radians(seen.yaw_deg)), -10]
    assert vehicle.sent == [pytest.approx(expected)]


def test_a_move_on_the_ground_is_refused_before_anything_is_sent():
    vehicle = SimulatedVehicle(VehicleState.from_pose(0, 0, 0, 0))
    with pytest.raises(SkillError, match=r"aw.move\(\) needs the vehicle airborne"):
        SafetyGuard(vehicle, SafetyLimits()).move(1, 0, 0)
    with pytest.raises(Rejected, match=r"aw.move\(\) needs the vehicle airborne"):
        MissionRunner(vehicle).preflight("aw.move(1, 0, 0)")
    assert vehicle.trajectory == [(0.0, 0.0, 0.0, 0.0, 0.0)]


def test_move_takes_three_numbers():
    with pytest.raises(ProgramRejected, match="takes 3 argument"):
        parse_program("aw.move(1, 2)")
    with pytest.raises(ProgramError, match="expected a number"):
        dry_run_error("aw.move([1, 2, 3], 0, 0)")


def test_a_move_pushed_off_the_plan_before_flight_is_stopped_with_nothing_sent():
    vehicle = SimulatedVehicle()
    runner = MissionRunner(vehicle)
    plan = runner.preflight("aw.move(5, 0, 0)")
    vehicle.model.yaw_deg = 90.0  # the same body offset now points east
    outcome = runner.execute(plan)
    assert outcome.state == "failed"
    assert "skill call 1 (aw.move) targets a pose" in outcome.detail and "nothing was sent" in outcome.detail
    assert vehicle.state().position == (0.0, 0.0, -10.0)


def dry_run_error(source):
    plan = rehearse(source)
    raise plan.error
