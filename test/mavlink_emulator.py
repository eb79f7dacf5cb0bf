"""A multirotor that speaks real MAVLink over loopback UDP or TCP, as ArduPilot or as PX4 would.

It sends heartbeats (mode and arming state) and the streams a ground station asks for with
SET_MESSAGE_INTERVAL (as PX4, position and attitude at 4 Hz before that; as ArduPilot nothing, and
again nothing after a reboot), answers COMMAND_LONG with
COMMAND_ACK and PARAM_REQUEST_READ with PARAM_VALUE, and flies toward
SET_POSITION_TARGET_LOCAL_NED setpoints. It keeps the rules and habits of the real autopilots that
matter to a ground station (as ArduCopter SITL showed them):

* ArduPilot arms and takes off only in GUIDED; PX4 enters OFFBOARD only while setpoints stream
  above 2 Hz, and falls back to HOLD when the stream stops.
* The position controller lags: velocity follows the position error with a gain and an
  acceleration limit, so the vehicle is still moving when it first comes within tolerance.
* No LOCAL_POSITION_NED, and EKF_STATUS_REPORT without EKF_POS_HORIZ_ABS, until ``ekf_delay_s``.
* LAND descends at ``land_speed_m_s`` (ArduCopter's LAND_SPEED: 0.5 m/s), EXTENDED_SYS_STATE says
  ON_GROUND at touchdown, and the vehicle disarms a second later.
* ``reboot()`` restarts it from a new UDP port (or drops the TCP client), on the ground, with its
  boot clock back at zero; ``drop_tcp()`` closes the TCP connection (EOF at the ground station).
"""
from __future__ import annotations

import math
import socket
import threading
import time

from pymavlink.dialects.v20 import ardupilotmega as mavlink

ARDU_MODES = {"GUIDED": 4, "LOITER": 5, "LAND": 9}
PX4_MODES = {"OFFBOARD": 6 << 16, "HOLD": (4 << 16) | (3 << 24), "LAND": (4 << 16) | (6 << 24)}
MAX_SPEED_M_S = 4.0
ACCEL_M_S2 = 3.0
POSITION_GAIN = 1.5  # 1/s: speed asked per metre of error, so a 2 m/s target trails by 1.3 m
YAW_RATE_DEG_S = 60.0
YAW_GAIN = 2.0
DISARM_AFTER_TOUCHDOWN_S = 1.0
EKF_READY_FLAGS = 0x33F  # what ArduCopter SITL reports once it uses GPS
EKF_WAITING_FLAGS = 0x0A7  # attitude and velocity, constant position mode, no absolute position


class _Udp:
    def __init__(self, port: int):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.setblocking(False)
        self.destination = ("127.0.0.1", port)

    def write(self, buf: bytes) -> None:
        try:
            self.sock.sendto(buf, self.destination)
        except OSError:
            pass  # nobody listening yet

    def read(self) -> bytes:
        try:
            return self.sock.recv(65535)
        except OSError:
            return b""

    def close(self) -> None:
        self.sock.close()


class _TcpServer:
    def __init__(self, port: int):
        self.server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.server.bind(("127.0.0.1", port))
        self.server.listen(1)
        self.server.setblocking(False)
        self.client: socket.socket | None = None
        self.connections = 0

    def write(self, buf: bytes) -> None:
        if self.client is not None:
            try:
                self.client.sendall(buf)
            except OSError:
                self.drop()

    def read(self) -> bytes:
        if self.client is None:
            try:
                self.client, _ = self.server.accept()
                self.client.setblocking(False)
                self.connections += 1
            except BlockingIOError:
                return b""
        try:
            data = self.client.recv(65535)
        except BlockingIOError:
            return b""
        except OSError:
            data = b""
        if not data:
            self.drop()
        return data

    def drop(self) -> None:
        if self.client is not None:
            self.client.close()
            self.client = None

    def close(self) -> None:
        self.drop()
        self.server.close()


class VehicleEmulator:
    def __init__(self, autopilot: str, port: int, start=(0.0, 0.0, -10.0, 0.0), armed: bool = True,
                 deny: frozenset[int] = frozenset(), transport: str = "udp", ekf_delay_s: float = 0.0,
                 land_speed_m_s: float = 1.5):
        self.autopilot = autopilot
        self.modes = ARDU_MODES if autopilot == "ardupilot" else PX4_MODES
        self.port = port
        self.transport = transport
        self.link = _Udp(port) if transport == "udp" else _TcpServer(port)
        self.old_links: list[_Udp] = []  # sockets of earlier boots, still open, to catch stray sends
        self.stray_messages = 0
        self.mav = mavlink.MAVLink(self.link, srcSystem=1, srcComponent=1)
        self.ekf_delay_s = ekf_delay_s
        self.land_speed_m_s = land_speed_m_s
        self.deny = deny
        self.setpoints: list[tuple[float, int, int]] = []  # (time, frame, type_mask)
        self.commands: list[int] = []
        self.silent = False
        self.muted: set[int] = set()  # message ids not sent even when requested
        self._lock = threading.Lock()
        self._boot(start, armed)
        self._running = True
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _boot(self, start, armed: bool) -> None:
        self.booted_at = time.monotonic()
        self.position = list(start[:3])
        self.velocity = [0.0, 0.0, 0.0]
        self.yaw_deg = start[3]
        self.yaw_rate_deg_s = 0.0
        self.armed = armed
        self.mode = "LOITER" if self.autopilot == "ardupilot" else "HOLD"
        self.target: list[float] | None = None
        self.touchdown_at: float | None = None
        # message id -> period (s). PX4 streams position and attitude unasked; ArduPilot nothing.
        self.intervals: dict[int, float] = {} if self.autopilot == "ardupilot" else {
            mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED: 0.25, mavlink.MAVLINK_MSG_ID_ATTITUDE: 0.25}
        self._next_send: dict[int, float] = {}

    def stop(self) -> None:
        self._running = False
        self._thread.join(timeout=2.0)
        self.link.close()
        for link in self.old_links:
            link.close()

    def reboot(self, offline_s: float = 0.0) -> None:
        """Restart on the ground with a fresh boot clock, from a new UDP port or TCP connection."""
        with self._lock:
            self.silent = True
        time.sleep(offline_s)
        with self._lock:
            if self.transport == "udp":
                self.old_links.append(self.link)
                self.link = _Udp(self.port)
                self.mav = mavlink.MAVLink(self.link, srcSystem=1, srcComponent=1)
            else:
                self.link.drop()
            self._boot((0.0, 0.0, 0.0, 0.0), False)
            self.silent = False

    def drop_tcp(self) -> None:
        with self._lock:
            self.link.drop()

    def setpoint_rate_hz(self, window_s: float = 1.0) -> float:
        now = time.monotonic()
        return sum(1 for t, _, _ in self.setpoints if now - t <= window_s) / window_s

    @property
    def speed(self) -> float:
        return math.hypot(*self.velocity)

    @property
    def on_ground(self) -> bool:
        return self.position[2] >= -0.01

    # loop
    def _loop(self) -> None:
        last = time.monotonic()
        next_heartbeat = 0.0
        while self._running:
            with self._lock:
                for old in self.old_links:
                    if old.read():
                        self.stray_messages += 1
                while data := self.link.read():
                    for message in self.mav.parse_buffer(data) or ():
                        self._handle(message)
                now = time.monotonic()
                self._step(now, now - last)
                last = now
                if not self.silent:
                    if now >= next_heartbeat:
                        self._heartbeat()
                        next_heartbeat = now + 0.5
                    self._telemetry(now)
            time.sleep(0.01)

    def _heartbeat(self) -> None:
        base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (mavlink.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0)
        kind = mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA if self.autopilot == "ardupilot" else mavlink.MAV_AUTOPILOT_PX4
        self.mav.heartbeat_send(mavlink.MAV_TYPE_QUADROTOR, kind, base, self.modes[self.mode],
                                mavlink.MAV_STATE_ACTIVE)

    def _telemetry(self, now: float) -> None:
        ms = int((now - self.booted_at) * 1000)
        ekf_ready = now - self.booted_at >= self.ekf_delay_s
        for message_id, period in self.intervals.items():
            if now < self._next_send.get(message_id, 0.0) or message_id in self.muted:
                continue
            self._next_send[message_id] = now + period
            if message_id == mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED and ekf_ready:
                self.mav.local_position_ned_send(ms, *self.position, *self.velocity)
            elif message_id == mavlink.MAVLINK_MSG_ID_ATTITUDE:
                yaw = math.radians(self.yaw_deg)
                self.mav.attitude_send(ms, 0, 0, math.atan2(math.sin(yaw), math.cos(yaw)), 0, 0,
                                       math.radians(self.yaw_rate_deg_s))
            elif message_id == mavlink.MAVLINK_MSG_ID_EKF_STATUS_REPORT:
                self.mav.ekf_status_report_send(EKF_READY_FLAGS if ekf_ready else EKF_WAITING_FLAGS,
                                                0, 0, 0, 0, 0)
            elif message_id == mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE:
                landed = mavlink.MAV_LANDED_STATE_ON_GROUND if self.on_ground else (
                    mavlink.MAV_LANDED_STATE_LANDING if self.mode == "LAND" else mavlink.MAV_LANDED_STATE_IN_AIR)
                self.mav.extended_sys_state_send(mavlink.MAV_VTOL_STATE_MC, landed)

    def _step(self, now: float, dt: float) -> None:
        if self.autopilot == "px4" and self.mode == "OFFBOARD" and self.setpoint_rate_hz(0.5) < 2.0:
            self.mode, self.target = "HOLD", [*self.position, self.yaw_deg]  # PX4's offboard-loss failsafe
        if self.mode == "LAND" and self.armed:
            self.velocity = [0.0, 0.0, self.land_speed_m_s]
            self.position[2] = min(0.0, self.position[2] + self.land_speed_m_s * dt)
            if self.on_ground:
                self.velocity = [0.0, 0.0, 0.0]
                self.touchdown_at = self.touchdown_at or now
                if now - self.touchdown_at >= DISARM_AFTER_TOUCHDOWN_S:
                    self.armed = False
            return
        if not self.armed or self.target is None:
            self.velocity, self.yaw_rate_deg_s = [0.0, 0.0, 0.0], 0.0
            return
        x, y, z, yaw = self.target
        wanted = [POSITION_GAIN * (t - p) for t, p in zip((x, y, z), self.position)]
        wanted_speed = math.hypot(*wanted)
        if wanted_speed > MAX_SPEED_M_S:
            wanted = [w * MAX_SPEED_M_S / wanted_speed for w in wanted]
        change = [w - v for w, v in zip(wanted, self.velocity)]
        change_size = math.hypot(*change)
        if change_size > ACCEL_M_S2 * dt:
            change = [c * ACCEL_M_S2 * dt / change_size for c in change]
        self.velocity = [v + c for v, c in zip(self.velocity, change)]
        self.position = [p + v * dt for p, v in zip(self.position, self.velocity)]
        error = (yaw - self.yaw_deg + 180.0) % 360.0 - 180.0
        self.yaw_rate_deg_s = max(-YAW_RATE_DEG_S, min(YAW_RATE_DEG_S, YAW_GAIN * error))
        self.yaw_deg = (self.yaw_deg + self.yaw_rate_deg_s * dt) % 360.0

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
                self.mav.command_ack_send(message.command, result)
        elif kind == "PARAM_REQUEST_READ" and not self.silent:
            name, value = ("LAND_SPEED", self.land_speed_m_s * 100) if self.autopilot == "ardupilot" \
                else ("MPC_LAND_SPEED", self.land_speed_m_s)
            if message.param_id == name:
                self.mav.param_value_send(name.encode(), value, mavlink.MAV_PARAM_TYPE_REAL32, 1, 0)

    def _command(self, message) -> int:
        command, accepted, denied = message.command, mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_DENIED
        if command == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL:
            if self.autopilot == "px4" and int(message.param1) == mavlink.MAVLINK_MSG_ID_EKF_STATUS_REPORT:
                return mavlink.MAV_RESULT_UNSUPPORTED  # PX4 has ESTIMATOR_STATUS instead
            self.intervals[int(message.param1)] = max(message.param2 / 1e6, 0.01)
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
            self.mode, self.target, self.touchdown_at = "LAND", None, None
            return accepted
        return mavlink.MAV_RESULT_UNSUPPORTED
