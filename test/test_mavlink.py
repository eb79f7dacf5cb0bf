"""The MAVLink backend against a vehicle emulator speaking real MAVLink over loopback UDP."""
import math
import threading

import pytest
from pymavlink import mavutil

from mavlink_emulator import VehicleEmulator
from ro_slm_ros.mission import MissionRunner
from ro_slm_ros.vehicles.mavlink import MavlinkVehicle

mavlink = mavutil.mavlink

PROGRAM = """
import math
aw.takeoff()
aw.set_yaw(90)
x, y, z = aw.get_drone_position()
aw.fly_to([x, y + 3, z - 1])
"""


@pytest.fixture(params=["ardupilot", "px4"])
def flight(request, free_udp_port):
    emulator = VehicleEmulator(request.param, free_udp_port)
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{free_udp_port}", connect_timeout_s=5.0, timeout_margin_s=5.0)
    yield emulator, vehicle
    vehicle.close()
    emulator.stop()


def test_detects_autopilot_and_flies_a_program(flight):
    emulator, vehicle = flight
    assert vehicle.autopilot == emulator.autopilot
    runner = MissionRunner(vehicle)
    outcome = runner.execute(runner.preflight(PROGRAM))
    assert outcome.state == "done", outcome.detail
    assert len(outcome.actions) == 2
    assert outcome.actions[0][3] == pytest.approx(90, abs=3)
    assert outcome.actions[1][:3] == pytest.approx([0, 3, -1], abs=0.35)
    x, y, z = emulator.position
    assert (x, y, z) == pytest.approx((0, 3, -11), abs=0.35)
    assert emulator.mode == ("GUIDED" if emulator.autopilot == "ardupilot" else "OFFBOARD")
    assert {mask for _, _, mask in emulator.setpoints} == {2552}
    assert {frame for _, frame, _ in emulator.setpoints} == {mavlink.MAV_FRAME_LOCAL_NED}
    assert mavlink.MAV_CMD_SET_MESSAGE_INTERVAL in emulator.commands


def test_fly_to_moves_at_the_contract_speed(flight):
    emulator, vehicle = flight
    runner = MissionRunner(vehicle)
    outcome = runner.execute(runner.preflight("aw.fly_to([6, 0, -10])"))
    assert outcome.state == "done", outcome.detail
    assert 2.5 < outcome.duration_s < 6.0  # 6 m at 2 m/s is 3 s; the emulator itself could do 1.5 s


def test_land_sends_nav_land_and_disarms(flight):
    emulator, vehicle = flight
    runner = MissionRunner(vehicle)
    emulator.position[2] = -2.0
    outcome = runner.execute(runner.preflight("aw.land()"))
    assert outcome.state == "done", outcome.detail
    assert mavlink.MAV_CMD_NAV_LAND in emulator.commands
    assert not emulator.armed


@pytest.mark.parametrize("autopilot", ["ardupilot", "px4"])
def test_takeoff_from_the_ground(autopilot, free_udp_port):
    emulator = VehicleEmulator(autopilot, free_udp_port, start=(0.0, 0.0, 0.0, 0.0), armed=False)
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{free_udp_port}", connect_timeout_s=5.0, timeout_margin_s=5.0)
    try:
        vehicle.takeoff()
        assert emulator.armed
        assert emulator.position[2] == pytest.approx(-3.0, abs=0.35)
        if autopilot == "ardupilot":
            assert mavlink.MAV_CMD_NAV_TAKEOFF in emulator.commands
        else:
            assert emulator.mode == "OFFBOARD"
            assert emulator.setpoint_rate_hz() > 2.0
    finally:
        vehicle.close()
        emulator.stop()


def test_denied_ack_fails_the_program_and_reports_it(free_udp_port):
    emulator = VehicleEmulator("ardupilot", free_udp_port, deny=frozenset({mavlink.MAV_CMD_DO_SET_MODE}))
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{free_udp_port}", connect_timeout_s=5.0)
    try:
        runner = MissionRunner(vehicle)
        outcome = runner.execute(runner.preflight("aw.fly_to([3, 0, -10])"))
        assert outcome.state == "failed"
        assert "MAV_CMD_DO_SET_MODE refused by the autopilot: MAV_RESULT_DENIED" in outcome.detail
        assert math.dist(emulator.position, (0, 0, -10)) < 0.05
    finally:
        vehicle.close()
        emulator.stop()


def test_link_loss_aborts_the_program(free_udp_port):
    emulator = VehicleEmulator("px4", free_udp_port)
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{free_udp_port}", connect_timeout_s=5.0, heartbeat_timeout_s=1.0)
    try:
        runner = MissionRunner(vehicle)
        plan = runner.preflight("aw.fly_to([20, 0, -10])")
        link_cut = threading.Timer(2.0, lambda: setattr(emulator, "silent", True))
        link_cut.start()
        outcome = runner.execute(plan)
        assert outcome.state == "failed"
        assert "link lost" in outcome.detail
    finally:
        vehicle.close()
        emulator.stop()
