"""PX4 or ArduPilot multirotor through pymavlink.

Mapping of the skill contract:

* connect: wait for a HEARTBEAT, read the autopilot from ``HEARTBEAT.autopilot``, request
  LOCAL_POSITION_NED and ATTITUDE at 20 Hz (each request confirmed by COMMAND_ACK).
* ``takeoff``: ArduPilot: GUIDED, arm, ``MAV_CMD_NAV_TAKEOFF``. PX4: stream setpoints for a second
  (well above the 2 Hz OFFBOARD minimum), switch to OFFBOARD, arm. Nothing happens when airborne.
* ``fly_to`` / ``set_yaw``: ``SET_POSITION_TARGET_LOCAL_NED`` in ``MAV_FRAME_LOCAL_NED`` with
  type_mask 2552 (position + yaw), streamed at 10 Hz for as long as the vehicle is controlled. The
  streamed point moves along the straight line at the contract speed, so both autopilots fly at
  2 m/s. The skill returns once LOCAL_POSITION_NED and ATTITUDE have settled within tolerance.
* ``land``: ``MAV_CMD_NAV_LAND``.
* Every COMMAND_ACK is checked; a denied one raises ``SkillError``, and so does a link with no
  heartbeat for ``heartbeat_timeout_s``.
"""
from __future__ import annotations

import math
import threading
import time

from pymavlink import mavutil

from ..contract import FLY_SPEED_M_S, TAKEOFF_ALTITUDE_M, VERTICAL_SPEED_M_S, YAW_RATE_DEG_S, wrap_delta, wrap_heading
from ..executor import SkillError
from . import AIRBORNE_MIN_ALTITUDE_M, POLL_PERIOD_S, Tolerance, Vehicle, VehicleState

mavlink = mavutil.mavlink

POSITION_YAW_TYPE_MASK = 2552  # ignore velocity, acceleration and yaw rate
SETPOINT_RATE_HZ = 10.0
STREAM_RATE_HZ = 20.0
ARDUPILOT_GUIDED = 4
PX4_MAIN_MODE_OFFBOARD = 6
PX4_OFFBOARD_PRIMING_S = 1.0
ACK_TIMEOUT_S = 1.5
ACK_RETRIES = 3


def px4_main_mode(custom_mode: int) -> int:
    return (custom_mode >> 16) & 0xFF


class MavlinkVehicle(Vehicle):
    def __init__(self, url: str, tolerance: Tolerance = Tolerance(), connect_timeout_s: float = 10.0,
                 timeout_margin_s: float = 10.0, heartbeat_timeout_s: float = 3.0):
        super().__init__()
        self._tolerance = tolerance
        self._margin_s = timeout_margin_s
        self._heartbeat_timeout_s = heartbeat_timeout_s
        self._conn = mavutil.mavlink_connection(url, source_system=255,
                                                source_component=mavlink.MAV_COMP_ID_MISSIONPLANNER)
        self._send_lock = threading.Lock()
        self._state_lock = threading.Condition()
        self._position: tuple[float, float, float] | None = None
        self._yaw_deg: float | None = None
        self._armed = False
        self._custom_mode = -1
        self._last_heartbeat = 0.0
        self._acks: dict[int, int] = {}
        self._stream_target: tuple[float, float, float, float] | None = None
        self._line: tuple[tuple[float, float, float], tuple[float, float, float], float] | None = None
        self._running = True

        heartbeat = self._first_heartbeat(connect_timeout_s)
        self.target = (heartbeat.get_srcSystem(), heartbeat.get_srcComponent())
        if heartbeat.autopilot == mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA:
            self.autopilot = "ardupilot"
        elif heartbeat.autopilot == mavlink.MAV_AUTOPILOT_PX4:
            self.autopilot = "px4"
        else:
            self._conn.close()
            raise SkillError(f"unsupported autopilot type {heartbeat.autopilot} (need ArduPilot or PX4)")
        self._note_heartbeat(heartbeat)
        self._threads = [threading.Thread(target=self._receive, daemon=True, name="mavlink_rx"),
                         threading.Thread(target=self._transmit, daemon=True, name="mavlink_tx")]
        for thread in self._threads:
            thread.start()
        for message_id in (mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED, mavlink.MAVLINK_MSG_ID_ATTITUDE):
            self._command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, message_id, 1e6 / STREAM_RATE_HZ)
        self._wait_until(lambda: self._position is not None and self._yaw_deg is not None,
                         connect_timeout_s, "first LOCAL_POSITION_NED and ATTITUDE")

    # link
    def _first_heartbeat(self, timeout_s: float):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self._send_heartbeat()
            message = self._conn.recv_match(type="HEARTBEAT", blocking=True, timeout=0.5)
            if message is not None and message.type != mavlink.MAV_TYPE_GCS:
                return message
        self._conn.close()
        raise SkillError(f"no vehicle heartbeat within {timeout_s:g} s")

    def _send_heartbeat(self) -> None:
        with self._send_lock:
            self._conn.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)

    def _note_heartbeat(self, message) -> None:
        with self._state_lock:
            self._armed = bool(message.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
            self._custom_mode = message.custom_mode
            self._last_heartbeat = time.monotonic()
            self._state_lock.notify_all()

    def _receive(self) -> None:
        while self._running:
            try:
                message = self._conn.recv_match(blocking=True, timeout=0.1)
            except OSError:
                return
            if message is None or message.get_srcSystem() != self.target[0]:
                continue
            kind = message.get_type()
            if kind == "HEARTBEAT" and message.get_srcComponent() == self.target[1]:
                self._note_heartbeat(message)
            elif kind == "LOCAL_POSITION_NED":
                with self._state_lock:
                    self._position = (message.x, message.y, message.z)
            elif kind == "ATTITUDE":
                with self._state_lock:
                    self._yaw_deg = wrap_heading(math.degrees(message.yaw))
            elif kind == "COMMAND_ACK":
                with self._state_lock:
                    self._acks[message.command] = message.result
                    self._state_lock.notify_all()

    def _transmit(self) -> None:
        period = 1.0 / SETPOINT_RATE_HZ
        last_heartbeat = 0.0
        while self._running:
            now = time.monotonic()
            if now - last_heartbeat >= 1.0:
                self._send_heartbeat()
                last_heartbeat = now
            setpoint = self._current_setpoint(now)
            if setpoint is not None:
                x, y, z, yaw = setpoint
                with self._send_lock:
                    self._conn.mav.set_position_target_local_ned_send(
                        0, *self.target, mavlink.MAV_FRAME_LOCAL_NED, POSITION_YAW_TYPE_MASK,
                        x, y, z, 0, 0, 0, 0, 0, 0, math.radians(yaw), 0)
            time.sleep(period)

    def _current_setpoint(self, now: float) -> tuple[float, float, float, float] | None:
        with self._state_lock:
            target, line = self._stream_target, self._line
        if target is None or line is None:
            return target
        start, end, started_at = line
        length = math.dist(start, end)
        fraction = 1.0 if length == 0 else min(1.0, FLY_SPEED_M_S * (now - started_at) / length)
        return (*(s + (e - s) * fraction for s, e in zip(start, end)), target[3])

    def _stream(self, pose: tuple[float, float, float, float] | None, line_from: tuple[float, float, float] | None = None) -> None:
        with self._state_lock:
            self._stream_target = pose
            self._line = (line_from, pose[:3], time.monotonic()) if pose and line_from else None

    def _command(self, command: int, *params: float) -> None:
        padded = list(params) + [0.0] * (7 - len(params))
        name = mavlink.enums["MAV_CMD"][command].name
        for confirmation in range(ACK_RETRIES):
            with self._state_lock:
                self._acks.pop(command, None)
            with self._send_lock:
                self._conn.mav.command_long_send(*self.target, command, confirmation, *padded)
            deadline = time.monotonic() + ACK_TIMEOUT_S
            with self._state_lock:
                while time.monotonic() < deadline:
                    result = self._acks.get(command)
                    if result is not None and result != mavlink.MAV_RESULT_IN_PROGRESS:
                        break
                    self._state_lock.wait(timeout=POLL_PERIOD_S)
                else:
                    continue
            if result == mavlink.MAV_RESULT_ACCEPTED:
                return
            result_name = mavlink.enums["MAV_RESULT"][result].name
            raise SkillError(f"{name} refused by the autopilot: {result_name}")
        raise SkillError(f"{name}: no COMMAND_ACK after {ACK_RETRIES} tries")

    # state
    def state(self) -> VehicleState:
        with self._state_lock:
            age = time.monotonic() - self._last_heartbeat
            position, yaw, armed = self._position, self._yaw_deg, self._armed
        if age > self._heartbeat_timeout_s:
            raise SkillError(f"MAVLink link lost: no heartbeat for {age:.1f} s")
        if position is None or yaw is None:
            raise SkillError("no LOCAL_POSITION_NED/ATTITUDE from the vehicle yet")
        return VehicleState(position, yaw, armed and -position[2] > AIRBORNE_MIN_ALTITUDE_M)

    def _in_control_mode(self) -> bool:
        with self._state_lock:
            mode = self._custom_mode
        if self.autopilot == "ardupilot":
            return mode == ARDUPILOT_GUIDED
        return px4_main_mode(mode) == PX4_MAIN_MODE_OFFBOARD

    def _take_control(self, hold_pose: tuple[float, float, float, float]) -> None:
        """Put the autopilot in GUIDED/OFFBOARD with the stream holding ``hold_pose``."""
        if self._stream_target is None:
            self._stream(hold_pose)
        if self._in_control_mode():
            return
        if self.autopilot == "ardupilot":
            self._command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, ARDUPILOT_GUIDED)
        else:
            time.sleep(PX4_OFFBOARD_PRIMING_S)
            self._command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                          PX4_MAIN_MODE_OFFBOARD)
        self._wait_until(lambda: self.state() and self._in_control_mode(), 5.0, "control mode")

    # skills
    def takeoff(self) -> None:
        now = self.state()
        if now.airborne:
            return
        x, y, z = now.position
        climb_to = (x, y, z - TAKEOFF_ALTITUDE_M, now.yaw_deg)
        if self.autopilot == "ardupilot":
            self._take_control(now.pose)
            self._command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
            self._wait_until(lambda: self._armed, 5.0, "arming")
            self._stream(None)
            self._command(mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, math.nan, 0, 0, TAKEOFF_ALTITUDE_M)
        else:
            self._stream(climb_to)
            self._take_control(climb_to)
            self._command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
        self._wait_for_pose(self._tolerance, climb_to[:3], None,
                            TAKEOFF_ALTITUDE_M / VERTICAL_SPEED_M_S + self._margin_s, "take-off")
        self._stream(climb_to)

    def land(self) -> None:
        self._require_airborne("aw.land()")
        altitude = -self.state().position[2]
        self._stream(None)
        self._command(mavlink.MAV_CMD_NAV_LAND, 0, 0, 0, math.nan, 0, 0, 0)
        self._wait_until(self._landed, altitude / VERTICAL_SPEED_M_S + self._margin_s, "landing and disarming")

    def _landed(self) -> bool:
        """Landed means disarmed: both autopilots disarm once their land detector has triggered."""
        self.state()  # raises on link loss
        return not self._armed

    def fly_to(self, point: list[float]) -> None:
        self._require_airborne("aw.fly_to()")
        now = self.state()
        target = (*point, now.yaw_deg)
        self._take_control(now.pose)
        self._stream(target, line_from=now.position)
        expected_s = math.dist(now.position, point) / FLY_SPEED_M_S
        self._wait_for_pose(self._tolerance, tuple(point), now.yaw_deg, expected_s + self._margin_s, "fly_to")

    def set_yaw(self, deg: float) -> None:
        self._require_airborne("aw.set_yaw()")
        now = self.state()
        self._take_control(now.pose)
        self._stream((*now.position, wrap_heading(deg)))
        expected_s = abs(wrap_delta(deg - now.yaw_deg)) / YAW_RATE_DEG_S
        self._wait_for_pose(self._tolerance, None, deg, expected_s + self._margin_s, "set_yaw")

    def hold(self) -> None:
        with self._state_lock:
            position, yaw = self._position, self._yaw_deg
        if position is not None and yaw is not None and self._stream_target is not None:
            self._stream((*position, yaw))

    def close(self) -> None:
        self._running = False
        for thread in self._threads:
            thread.join(timeout=1.0)
        self._conn.close()
