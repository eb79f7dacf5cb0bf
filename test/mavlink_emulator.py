"""A multirotor that speaks real MAVLink over loopback UDP, as ArduPilot or as PX4 would.

It sends heartbeats (mode and arming state), LOCAL_POSITION_NED and ATTITUDE streams, answers
COMMAND_LONG with COMMAND_ACK, and flies toward SET_POSITION_TARGET_LOCAL_NED setpoints. It keeps
the rules that matter to a ground station: ArduPilot arms and takes off only in GUIDED; PX4 enters
OFFBOARD only while setpoints stream above 2 Hz, and falls back to HOLD when the stream stops.
"""
from __future__ import annotations

import math
import threading
import time

from pymavlink import mavutil

mavlink = mavutil.mavlink

ARDU_MODES = {"GUIDED": 4, "LOITER": 5, "LAND": 9}
PX4_MODES = {"OFFBOARD": 6 << 16, "HOLD": (4 << 16) | (3 << 24), "LAND": (4 << 16) | (6 << 24)}
MAX_SPEED_M_S = 4.0
CLIMB_SPEED_M_S = 1.5
YAW_RATE_DEG_S = 120.0


class VehicleEmulator:
    def __init__(self, autopilot: str, port: int, start=(0.0, 0.0, -10.0, 0.0), armed: bool = True,
                 deny: frozenset[int] = frozenset()):
        self.autopilot = autopilot
        self.modes = ARDU_MODES if autopilot == "ardupilot" else PX4_MODES
        self.conn = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=1, source_component=1)
        self.position = list(start[:3])
        self.yaw_deg = start[3]
        self.armed = armed
        self.mode = "LOITER" if autopilot == "ardupilot" else "HOLD"
        self.deny = deny
        self.target: list[float] | None = None
        self.setpoints: list[tuple[float, int, int]] = []  # (time, frame, type_mask)
        self.commands: list[int] = []
        self.silent = False
        self._stream_period = 0.25
        self._running = True
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._running = False
        self._thread.join(timeout=2.0)
        self.conn.close()

    def setpoint_rate_hz(self, window_s: float = 1.0) -> float:
        now = time.monotonic()
        return sum(1 for t, _, _ in self.setpoints if now - t <= window_s) / window_s

    # loop
    def _loop(self) -> None:
        last = time.monotonic()
        next_heartbeat = next_stream = 0.0
        while self._running:
            while (message := self.conn.recv_match(blocking=False)) is not None:
                self._handle(message)
            now = time.monotonic()
            self._step(now - last)
            last = now
            if not self.silent:
                if now >= next_heartbeat:
                    self._heartbeat()
                    next_heartbeat = now + 0.5
                if now >= next_stream:
                    self._telemetry(now)
                    next_stream = now + self._stream_period
            time.sleep(0.01)

    def _heartbeat(self) -> None:
        base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (mavlink.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0)
        kind = mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA if self.autopilot == "ardupilot" else mavlink.MAV_AUTOPILOT_PX4
        self.conn.mav.heartbeat_send(mavlink.MAV_TYPE_QUADROTOR, kind, base, self.modes[self.mode],
                                     mavlink.MAV_STATE_ACTIVE)

    def _telemetry(self, now: float) -> None:
        ms = int(now * 1000) & 0xFFFFFFFF
        self.conn.mav.local_position_ned_send(ms, *self.position, 0, 0, 0)
        yaw = math.radians(self.yaw_deg)
        self.conn.mav.attitude_send(ms, 0, 0, math.atan2(math.sin(yaw), math.cos(yaw)), 0, 0, 0)

    def _step(self, dt: float) -> None:
        if self.autopilot == "px4" and self.mode == "OFFBOARD" and self.setpoint_rate_hz(0.5) < 2.0:
            self.mode, self.target = "HOLD", None  # PX4's offboard-loss failsafe
        if self.mode == "LAND":
            self.position[2] = min(0.0, self.position[2] + CLIMB_SPEED_M_S * dt)
            if self.position[2] >= 0.0:
                self.armed = False
            return
        if not self.armed or self.target is None:
            return
        x, y, z, yaw = self.target
        delta = [x - self.position[0], y - self.position[1], z - self.position[2]]
        distance = math.hypot(*delta)
        travel = MAX_SPEED_M_S * dt
        if distance <= travel:
            self.position = [x, y, z]
        else:
            self.position = [p + d * travel / distance for p, d in zip(self.position, delta)]
        error = (yaw - self.yaw_deg + 180.0) % 360.0 - 180.0
        turn = YAW_RATE_DEG_S * dt
        self.yaw_deg = yaw if abs(error) <= turn else self.yaw_deg + math.copysign(turn, error)

    # messages
    def _handle(self, message) -> None:
        kind = message.get_type()
        if kind == "SET_POSITION_TARGET_LOCAL_NED":
            self.setpoints.append((time.monotonic(), message.coordinate_frame, message.type_mask))
            if message.coordinate_frame == mavlink.MAV_FRAME_LOCAL_NED and message.type_mask == 2552 \
                    and self.mode in ("GUIDED", "OFFBOARD"):
                self.target = [message.x, message.y, message.z, math.degrees(message.yaw)]
        elif kind == "COMMAND_LONG":
            self.commands.append(message.command)
            result = mavlink.MAV_RESULT_DENIED if message.command in self.deny else self._command(message)
            if not self.silent:
                self.conn.mav.command_ack_send(message.command, result)

    def _command(self, message) -> int:
        command, accepted, denied = message.command, mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_DENIED
        if command == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL:
            self._stream_period = max(message.param2 / 1e6, 0.01)
            return accepted
        if command == mavlink.MAV_CMD_DO_SET_MODE:
            wanted = [name for name, value in self.modes.items() if value == int(message.param2) << (16 if self.autopilot == "px4" else 0)]
            if not wanted:
                return denied
            if wanted[0] == "OFFBOARD" and self.setpoint_rate_hz() <= 2.0:
                return denied
            self.mode = wanted[0]
            self.target = [*self.position, self.yaw_deg] if self.mode != "LAND" else None
            return accepted
        if command == mavlink.MAV_CMD_COMPONENT_ARM_DISARM:
            if self.mode not in ("GUIDED", "OFFBOARD"):
                return denied
            self.armed = bool(message.param1)
            return accepted
        if command == mavlink.MAV_CMD_NAV_TAKEOFF:
            if self.autopilot != "ardupilot" or self.mode != "GUIDED" or not self.armed:
                return denied
            self.target = [self.position[0], self.position[1], -message.param7, self.yaw_deg]
            return accepted
        if command == mavlink.MAV_CMD_NAV_LAND:
            self.mode, self.target = "LAND", None
            return accepted
        return mavlink.MAV_RESULT_UNSUPPORTED
