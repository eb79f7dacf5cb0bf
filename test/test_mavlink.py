"""The MAVLink backend against a vehicle emulator speaking real MAVLink over loopback UDP and TCP."""
import math
import socket
import threading
import time

import pytest
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from mavlink_emulator import VehicleEmulator
from ro_slm_ros.errors import SkillError
from ro_slm_ros.mission import MissionRunner
from ro_slm_ros.vehicles.mavlink import MavlinkVehicle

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
    vehicle.wait_ready(5)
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
    # 6 m at 2 m/s is 3 s (the emulator itself could do 1.5 s), then the controller's lag and settling,
    # and for PX4 a second of setpoints before OFFBOARD.
    assert 2.5 < outcome.duration_s < 8.0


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
        vehicle.wait_ready(5)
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
        vehicle.wait_ready(5)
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
        vehicle.wait_ready(5)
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


# Faults that ArduCopter SITL showed (issue 15), reproduced by the emulator.

@pytest.fixture
def free_tcp_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def wait_for(condition, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, "condition not met in time"
        time.sleep(0.02)


def test_skills_return_only_once_the_autopilot_reports_it_has_stopped(flight):
    emulator, vehicle = flight
    vehicle.fly_to([6.0, 0.0, -10.0])
    assert math.dist(emulator.position, (6, 0, -10)) < 0.3
    assert emulator.speed < 0.15  # the emulator's own velocity, not a difference of polls
    vehicle.set_yaw(90)
    assert abs(emulator.yaw_deg - 90) < 3
    assert abs(emulator.yaw_rate_deg_s) < 3


@pytest.mark.parametrize("autopilot", ["ardupilot", "px4"])
def test_land_waits_for_touchdown_at_the_autopilots_landing_speed(autopilot, free_udp_port):
    emulator = VehicleEmulator(autopilot, free_udp_port, start=(0.0, 0.0, -3.0, 0.0), land_speed_m_s=0.5)
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{free_udp_port}", timeout_margin_s=1.0)
    try:
        vehicle.wait_ready(5)
        started = time.monotonic()
        vehicle.land()  # 3 m at 0.5 m/s: 6 s, longer than 3 m at the contract's 1 m/s plus the margin
        assert time.monotonic() - started > 6.0
        assert emulator.on_ground and not emulator.armed
    finally:
        vehicle.close()
        emulator.stop()


@pytest.mark.parametrize("autopilot", ["ardupilot", "px4"])
def test_constructor_returns_at_once_and_readiness_waits_for_the_ekf(autopilot, free_udp_port):
    started = time.monotonic()
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{free_udp_port}", connect_timeout_s=0.5)
    emulator = None
    try:
        assert time.monotonic() - started < 0.5
        assert vehicle.readiness() == "no heartbeat from the autopilot"
        with pytest.raises(SkillError, match="no heartbeat"):
            vehicle.state()
        emulator = VehicleEmulator(autopilot, free_udp_port, ekf_delay_s=1.5)
        wait_for(lambda: vehicle.autopilot == autopilot, 2.0)
        reasons = set()
        wait_for(lambda: reasons.add(vehicle.readiness()) or vehicle.readiness() is None, 5.0)
        assert time.monotonic() - emulator.booted_at > 1.5
        if autopilot == "ardupilot":
            assert "EKF has no usable horizontal position yet" in reasons
        else:
            assert "no LOCAL_POSITION_NED and ATTITUDE from the autopilot yet" in reasons
    finally:
        vehicle.close()
        if emulator is not None:
            emulator.stop()


def test_stale_position_is_not_flown_on(flight):
    emulator, vehicle = flight
    emulator.muted.add(mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED)
    wait_for(lambda: vehicle.readiness() is not None, 2.0)
    assert vehicle.readiness().startswith("link lost: position is")
    with pytest.raises(SkillError, match="position is"):
        vehicle.state()
    with pytest.raises(SkillError, match="position is"):
        vehicle.fly_to([3.0, 0.0, -10.0])


def test_hold_commands_a_hold_or_says_why_it_cannot(flight):
    emulator, vehicle = flight
    vehicle.fly_to([1.0, 0.0, -10.0])
    emulator.mode, emulator.target = "LAND", None  # stream running, autopilot no longer following it
    time.sleep(0.6)  # a heartbeat (2 Hz) has reported LAND
    vehicle.hold()
    assert emulator.mode in ("GUIDED", "OFFBOARD")
    held_at = emulator.position[2]
    time.sleep(1.0)
    assert emulator.position[2] == pytest.approx(held_at, abs=0.3)
    emulator.silent = True
    wait_for(lambda: vehicle.readiness() is not None, 4.0)
    with pytest.raises(SkillError, match="^link lost"):
        vehicle.hold()


def test_hold_on_the_ground_is_refused(free_udp_port):
    emulator = VehicleEmulator("ardupilot", free_udp_port, start=(0.0, 0.0, 0.0, 0.0), armed=False)
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{free_udp_port}")
    try:
        vehicle.wait_ready(5)
        with pytest.raises(SkillError, match="on the ground"):
            vehicle.hold()
    finally:
        vehicle.close()
        emulator.stop()


def test_link_loss_is_reported_and_nothing_claims_to_hold(free_udp_port):
    emulator = VehicleEmulator("ardupilot", free_udp_port)
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{free_udp_port}")
    try:
        vehicle.wait_ready(5)
        runner = MissionRunner(vehicle)
        plan = runner.preflight("aw.fly_to([20, 0, -10])")
        threading.Timer(1.0, lambda: setattr(emulator, "silent", True)).start()
        outcome = runner.execute(plan)
        assert outcome.state == "failed"
        assert "link lost" in outcome.detail and "holding" not in outcome.detail
    finally:
        vehicle.close()
        emulator.stop()


@pytest.mark.parametrize("autopilot", ["ardupilot", "px4"])
def test_reboot_fails_the_program_then_streams_resume_without_the_old_target(autopilot, free_udp_port):
    # PX4 streams unasked, so its reboot shows as time_boot_ms going backwards; ArduPilot streams
    # nothing until asked again, so its reboot shows as heartbeats without ATTITUDE.
    emulator = VehicleEmulator(autopilot, free_udp_port)
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{free_udp_port}")
    try:
        vehicle.wait_ready(5)
        runner = MissionRunner(vehicle)
        plan = runner.preflight("aw.fly_to([20, 0, -10])")
        threading.Timer(1.5, emulator.reboot, kwargs={"offline_s": 0.3}).start()
        outcome = runner.execute(plan)
        assert outcome.state == "failed"
        assert "link lost" in outcome.detail and "holding" not in outcome.detail
        requests_before = emulator.commands.count(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL)
        rebooted_at = emulator.booted_at
        vehicle.wait_ready(8)
        assert emulator.booted_at == rebooted_at  # ready again on the rebooted autopilot
        assert emulator.commands.count(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL) >= requests_before
        assert mavlink.MAV_CMD_SET_MESSAGE_INTERVAL in emulator.commands
        assert vehicle.state().position == pytest.approx((0, 0, 0), abs=0.05)
        strays = emulator.stray_messages
        time.sleep(1.0)
        assert emulator.stray_messages == strays  # each message goes to the new port only
        assert [t for t, _, _ in emulator.setpoints if t > rebooted_at] == []
    finally:
        vehicle.close()
        emulator.stop()


def test_tcp_eof_reconnects_with_backoff_without_spinning_or_spamming(free_tcp_port, capfd, caplog):
    emulator = VehicleEmulator("ardupilot", free_tcp_port, transport="tcp")
    vehicle = MavlinkVehicle(f"tcp:127.0.0.1:{free_tcp_port}")
    try:
        vehicle.wait_ready(5)
        emulator.stop()  # EOF, and the port refuses connections
        wait_for(lambda: vehicle.readiness() is not None, 2.0)
        cpu_before = time.process_time()
        time.sleep(3.0)
        assert time.process_time() - cpu_before < 0.6
        assert vehicle.readiness().startswith("link lost")
        emulator = VehicleEmulator("ardupilot", free_tcp_port, transport="tcp")
        vehicle.wait_ready(10)
        runner = MissionRunner(vehicle)
        assert runner.execute(runner.preflight("aw.fly_to([1, 0, -10])")).state == "done"
        out, err = capfd.readouterr()
        assert len(out) + len(err) < 2000
        assert len(caplog.records) < 10
    finally:
        vehicle.close()
        emulator.stop()


def test_move_flies_the_body_offset_on_both_autopilots(flight):
    emulator, vehicle = flight
    runner = MissionRunner(vehicle)
    outcome = runner.execute(runner.preflight("aw.set_yaw(90)\naw.move(3, 0, 1)"))
    assert outcome.state == "done", outcome.detail
    assert outcome.actions[1][:3] == pytest.approx([0, 3, -1], abs=0.35)
    assert emulator.position == pytest.approx((0, 3, -11), abs=0.35)
