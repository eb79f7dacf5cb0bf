import pytest

from ro_slm_ros.mission import MissionRunner, Rejected
from ro_slm_ros.preflight import PlanRejected, SafetyLimits, check_plan, dry_run
from ro_slm_ros.vehicles import VehicleState
from ro_slm_ros.vehicles.kinematic import BENCHMARK_START, SimulatedVehicle


def plan_of(source, start=BENCHMARK_START):
    return dry_run(source, start)


@pytest.mark.parametrize("source, limits, reason", [
    ("aw.fly_to([0, 0, -40])", SafetyLimits(), "altitude 40.0 m"),
    ("aw.fly_to([0, 0, -0.5])", SafetyLimits(), "altitude 0.5 m"),
    ("aw.fly_to([40, 40, -10])", SafetyLimits(), "beyond the 50 m geofence"),
    ("aw.fly_to([0, 12, -10])", SafetyLimits(geofence_box=(-5, 5, -5, 5)), "geofence box"),
    ("for i in range(10):\n    aw.fly_to([20, 0, -10])\n    aw.fly_to([0, 0, -10])", SafetyLimits(max_path_length_m=100), "path of"),
    ("for i in range(5):\n    aw.set_yaw(i * 40)", SafetyLimits(max_actions=3), "actions exceed"),
    ("x = aw.get_yaw()", SafetyLimits(), "does nothing"),
])
def test_limits_reject_with_the_reason(source, limits, reason):
    with pytest.raises(PlanRejected, match=reason):
        check_plan(plan_of(source), limits)


def test_landing_is_allowed_below_the_altitude_band():
    plan = plan_of("aw.land()")
    check_plan(plan, SafetyLimits())
    assert plan.actions == [[0, 0, 10, 0]]
    with pytest.raises(PlanRejected, match="altitude 0.0 m"):
        check_plan(plan_of("aw.fly_to([0, 0, 0])"), SafetyLimits())


def test_plan_starts_from_the_real_vehicle_state():
    start = VehicleState((30.0, 0.0, -5.0), 90.0, True)
    plan = plan_of("p = aw.get_drone_position()\naw.fly_to([p[0], p[1] + 45, p[2]])", start)
    with pytest.raises(PlanRejected, match="geofence"):
        check_plan(plan, SafetyLimits())


def test_rejected_program_sends_nothing_to_the_vehicle():
    vehicle = SimulatedVehicle()
    runner = MissionRunner(vehicle)
    with pytest.raises(Rejected):
        runner.preflight("aw.set_yaw(90)\naw.fly_to([100, 0, -10])")
    assert vehicle.trajectory == [(0.0, 0.0, 0.0, -10.0, 0.0)]


def test_deviation_from_the_plan_aborts():
    vehicle = SimulatedVehicle()
    runner = MissionRunner(vehicle)
    plan = runner.preflight("p = aw.get_drone_position()\naw.fly_to([p[0] + 5, p[1], p[2]])")
    vehicle.model.position = [0.0, 3.0, -10.0]  # pushed by a gust between pre-flight and flight
    outcome = runner.execute(plan)
    assert outcome.state == "failed"
    assert "is 3.00 m and 0.0 deg from the plan" in outcome.detail and "nothing was sent" in outcome.detail
    assert vehicle.state().position == (0.0, 3.0, -10.0)


def test_a_vehicle_that_ends_off_the_plan_fails_the_program():
    class Drifting(SimulatedVehicle):
        def fly_to(self, point):
            super().fly_to([point[0], point[1] + 2, point[2]])

    runner = MissionRunner(Drifting())
    outcome = runner.execute(runner.preflight("aw.fly_to([5, 0, -10])\naw.set_yaw(90)"))
    assert outcome.state == "failed"
    assert "after skill call 1 (aw.fly_to) the vehicle is 2.00 m" in outcome.detail
    assert outcome.actions == [[5, 2, 0, 0]]


def test_plan_reports_duration_and_path_at_contract_speed():
    plan = plan_of("aw.fly_to([4, 0, -10])\naw.set_yaw(90)")
    assert plan.path_length_m == pytest.approx(4.0)
    assert plan.duration_s == pytest.approx(4.0 / 2.0 + 90.0 / 45.0)
