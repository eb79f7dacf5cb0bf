"""PX4 or ArduPilot multirotor through pymavlink.

Link and supervision (the same for both autopilots):

* The constructor opens the link and returns; three threads do the rest. ``mavlink_rx`` parses
  what arrives, ``mavlink_tx`` sends the 1 Hz GCS heartbeat and the setpoint stream, and
  ``mavlink_supervisor`` configures every new autopilot session: SET_MESSAGE_INTERVAL for
  LOCAL_POSITION_NED, ATTITUDE, EKF_STATUS_REPORT and EXTENDED_SYS_STATE (each confirmed by
  COMMAND_ACK), then the landing speed parameter.
* A session starts with the first heartbeat, after a heartbeat gap longer than
  ``heartbeat_timeout_s``, after a reconnect, when heartbeats come from a new UDP address, and
  after a reboot (``time_boot_ms`` going backwards, or heartbeats going on while the requested
  ATTITUDE stream has stopped). A new session drops all telemetry and the streamed target, so
  nothing planned against the old session is ever sent to the new one; a skill that began in an
  older session fails with "link lost".
* ``readiness()`` is None once there is a heartbeat, LOCAL_POSITION_NED and ATTITUDE younger than
  ``stale_after_s`` and (ArduPilot, which reports it) an EKF with an absolute horizontal position.
  ``state()`` raises ``SkillError`` with that reason otherwise.
* ``udpin:``/``udp:`` answers only the address the autopilot's heartbeats come from, so every
  message goes out once after the autopilot restarts on a new port. ``tcp:`` reconnects with
  exponential backoff and logs each change of link state once.

Mapping of the skill contract:

* ``takeoff``: ArduPilot: GUIDED, arm, ``MAV_CMD_NAV_TAKEOFF``. PX4: stream setpoints for a second
  (well above the 2 Hz OFFBOARD minimum), switch to OFFBOARD, arm. Nothing happens when airborne.
* ``fly_to`` / ``set_yaw``: ``SET_POSITION_TARGET_LOCAL_NED`` in ``MAV_FRAME_LOCAL_NED`` with
  type_mask 2552 (position + yaw), streamed at 10 Hz for as long as the vehicle is controlled. The
  streamed point moves along the straight line at the contract speed. The skill returns once the
  pose is within tolerance and the autopilot's own velocity (LOCAL_POSITION_NED vx, vy, vz) and
  yaw rate (ATTITUDE yawspeed) say it has stopped.
* ``land``: ``MAV_CMD_NAV_LAND``; done when EXTENDED_SYS_STATE reports ON_GROUND and the
  autopilot has disarmed. The deadline is the height over the landing speed read from the
  autopilot (ArduPilot LAND_SPEED, PX4 MPC_LAND_SPEED; 0.5 m/s when it does not answer).
* ``hold``: the current pose as the streamed target, switching to GUIDED/OFFBOARD if needed.
"""
from __future__ import annotations

import logging
import math
import select
import socket
import threading
import time
from dataclasses import dataclass, field

from pymavlink import mavutil
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from ..contract import (FLY_SPEED_M_S, GROUND_Z_M, TAKEOFF_ALTITUDE_M, VERTICAL_SPEED_M_S, YAW_RATE_DEG_S,
                        wrap_delta, wrap_heading)
from ..errors import SkillError
from . import AIRBORNE_MIN_ALTITUDE_M, POLL_PERIOD_S, Tolerance, Vehicle, VehicleState

log = logging.getLogger(__name__)

POSITION_YAW_TYPE_MASK = 2552  # ignore velocity, acceleration and yaw rate
SETPOINT_RATE_HZ = 10.0
STREAM_RATES_HZ = {
    mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED: 20.0,
    mavlink.MAVLINK_MSG_ID_ATTITUDE: 20.0,
    mavlink.MAVLINK_MSG_ID_EKF_STATUS_REPORT: 2.0,
    mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: 5.0,
}
ARDUPILOT_GUIDED = 4
PX4_MAIN_MODE_OFFBOARD = 6
PX4_OFFBOARD_PRIMING_S = 1.0
ACK_TIMEOUT_S = 1.5
ACK_RETRIES = 3
PARAM_TIMEOUT_S = 1.0
MODE_TIMEOUT_S = 5.0
LAND_SPEED_PARAMS = {"ardupilot": ("LAND_SPEED", 0.01), "px4": ("MPC_LAND_SPEED", 1.0)}  # name, to m/s
# ArduCopter's LAND_SPEED default; also the speed assumed when the parameter cannot be read.
ASSUMED_LAND_SPEED_M_S = 0.5
# After touchdown both autopilots need about a second to detect the landing, then disarm.
TOUCHDOWN_TO_DISARM_S = 5.0
EKF_HORIZONTAL_OK = mavlink.EKF_POS_HORIZ_ABS
EKF_UNUSABLE = mavlink.EKF_CONST_POS_MODE | mavlink.EKF_UNINITIALIZED
# time_boot_ms stepping back more than this is a reboot, not reordered packets.
REBOOT_BACKSTEP_MS = 1000
# Heartbeats without the requested streams: an autopilot that restarted faster than the heartbeat
# timeout and before its first time_boot_ms reached us (ArduPilot streams nothing unrequested).
STREAMS_FORGOTTEN_S = 2.0
RECONNECT_BACKOFF_S = (0.5, 8.0)
SUPERVISOR_RETRY_S = 1.0


class CommandRefused(SkillError):
    """The autopilot answered a command with a COMMAND_ACK other than ACCEPTED."""


class NoAck(SkillError):
    """The autopilot never answered a command."""


def px4_main_mode(custom_mode: int) -> int:
    return (custom_mode >> 16) & 0xFF


# Links: recv(timeout) -> (bytes, peer address or None) or None; write(bytes); connected; generation
# (counts connections); peer (where writes go, UDP server only).
class UdpServer:
    """``udpin:host:port``: listens, and replies only to the autopilot's latest address."""

    generation = 0
    connected = True

    def __init__(self, host: str, port: int):
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._sock.bind((host, port))
        self.peer: tuple[str, int] | None = None

    def recv(self, timeout: float) -> tuple[bytes, tuple[str, int]] | None:
        if not select.select([self._sock], [], [], timeout)[0]:
            return None
        try:
            return self._sock.recvfrom(65535)
        except OSError:  # ICMP port unreachable from a peer that went away
            return None

    def write(self, buf: bytes) -> None:
        if self.peer is not None:
            try:
                self._sock.sendto(buf, self.peer)
            except OSError:
                pass  # the peer's port is gone until the autopilot is heard again

    def close(self) -> None:
        self._sock.close()


class TcpClient:
    """``tcp:host:port``: reconnects after EOF or errors, backing off exponentially."""

    def __init__(self, host: str, port: int, connect_timeout_s: float):
        self._address = (host, port)
        self._connect_timeout_s = connect_timeout_s
        self._sock: socket.socket | None = None
        self._lock = threading.Lock()
        self._backoff_s = RECONNECT_BACKOFF_S[0]
        self._next_attempt = 0.0
        self._failing = False
        self.generation = 0
        self.peer = None

    @property
    def connected(self) -> bool:
        return self._sock is not None

    def recv(self, timeout: float) -> tuple[bytes, None] | None:
        if self._sock is None:
            wait = self._next_attempt - time.monotonic()
            if wait > 0:
                time.sleep(min(wait, timeout))
                return None
            self._connect()
            return None
        if not select.select([self._sock], [], [], timeout)[0]:
            return None
        try:
            data = self._sock.recv(65535)
        except OSError as err:
            self._drop(f"{err.strerror or err}")
            return None
        if not data:
            self._drop("closed by the autopilot")
            return None
        return data, None

    def _connect(self) -> None:
        try:
            sock = socket.create_connection(self._address, timeout=self._connect_timeout_s)
        except OSError as err:
            if not self._failing:
                log.warning("MAVLink tcp:%s:%d: cannot connect (%s); retrying with backoff",
                            *self._address, err.strerror or err)
                self._failing = True
            self._next_attempt = time.monotonic() + self._backoff_s
            self._backoff_s = min(2 * self._backoff_s, RECONNECT_BACKOFF_S[1])
            return
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        with self._lock:
            self._sock = sock
            self.generation += 1
        self._backoff_s, self._failing = RECONNECT_BACKOFF_S[0], False
        log.info("MAVLink tcp:%s:%d connected", *self._address)

    def _drop(self, why: str) -> None:
        log.warning("MAVLink tcp:%s:%d link lost (%s); reconnecting", *self._address, why)
        with self._lock:
            if self._sock is not None:
                self._sock.close()
            self._sock = None
        self._next_attempt = time.monotonic() + self._backoff_s
        self._failing = True

    def write(self, buf: bytes) -> None:
        with self._lock:
            if self._sock is None:
                return
            try:
                self._sock.sendall(buf)
            except OSError:
                pass  # the receive side notices and reconnects

    def close(self) -> None:
        with self._lock:
            if self._sock is not None:
                self._sock.close()
            self._sock = None


class MavutilLink:
    """Anything else pymavlink opens (``udpout:``, serial devices): bytes in and out."""

    generation = 0
    connected = True
    peer = None

    def __init__(self, url: str):
        self._conn = mavutil.mavlink_connection(url, source_system=255)

    def recv(self, timeout: float) -> tuple[bytes, None] | None:
        self._conn.select(timeout)
        data = self._conn.recv()
        return (bytes(data), None) if data else None

    def write(self, buf: bytes) -> None:
        self._conn.write(buf)

    def close(self) -> None:
        self._conn.close()


def open_link(url: str, connect_timeout_s: float):
    kind, _, address = url.partition(":")
    if kind in ("udpin", "udp"):
        host, _, port = address.rpartition(":")
        return UdpServer(host, int(port))
    if kind == "tcp":
        host, _, port = address.rpartition(":")
        return TcpClient(host, int(port), connect_timeout_s)
    return MavutilLink(url)


@dataclass
class Session:
    """Everything known about one run of the autopilot; replaced when it restarts."""

    number: int
    generation: int
    armed: bool = False
    custom_mode: int = -1
    configured: bool = False
    land_speed_m_s: float = ASSUMED_LAND_SPEED_M_S
    boot_ms: int | None = None
    position: tuple[float, float, float] | None = None
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    position_at: float = 0.0
    yaw_deg: float | None = None
    yaw_rate_deg_s: float = 0.0
    attitude_at: float = 0.0
    ekf_flags: int | None = None
    landed_state: int | None = None
    acks: dict[int, int] = field(default_factory=dict)
    params: dict[str, float] = field(default_factory=dict)


class MavlinkVehicle(Vehicle):
    def __init__(self, url: str, tolerance: Tolerance = Tolerance(), connect_timeout_s: float = 10.0,
                 timeout_margin_s: float = 10.0, heartbeat_timeout_s: float = 3.0, stale_after_s: float = 1.0):
        super().__init__()
        self.url = url
        self.autopilot: str | None = None
        self.target: tuple[int, int] | None = None
        self._tolerance = tolerance
        self._connect_timeout_s = connect_timeout_s
        self._margin_s = timeout_margin_s
        self._heartbeat_timeout_s = heartbeat_timeout_s
        self._stale_after_s = stale_after_s
        self._link = open_link(url, connect_timeout_s)
        self._mav = mavlink.MAVLink(self._link, srcSystem=255, srcComponent=mavlink.MAV_COMP_ID_MISSIONPLANNER)
        self._mav.robust_parsing = True
        self._send_lock = threading.Lock()
        self._lock = threading.Condition()
        self._session: Session | None = None
        self._sessions = 0
        self._last_heartbeat = 0.0
        self._unsupported: int | None = None
        self._stream_target: tuple[float, float, float, float] | None = None
        self._line: tuple[tuple[float, float, float], tuple[float, float, float], float] | None = None
        self._closed = threading.Event()
        self._threads = [threading.Thread(target=loop, daemon=True, name=name) for loop, name in (
            (self._receive, "mavlink_rx"), (self._transmit, "mavlink_tx"), (self._supervise, "mavlink_supervisor"))]
        for thread in self._threads:
            thread.start()

    # readiness
    def readiness(self) -> str | None:
        now = time.monotonic()
        with self._lock:
            session, heartbeat_age = self._session, now - self._last_heartbeat
        if not self._link.connected:
            return f"link lost: reconnecting to {self.url}"
        if session is None:
            if self._unsupported is not None:
                return f"unsupported autopilot type {self._unsupported} (need ArduPilot or PX4)"
            return "no heartbeat from the autopilot"
        if heartbeat_age > self._heartbeat_timeout_s:
            return f"link lost: no heartbeat for {heartbeat_age:.1f} s"
        ekf_ok = session.ekf_flags is not None and session.ekf_flags & EKF_HORIZONTAL_OK \
            and not session.ekf_flags & EKF_UNUSABLE
        if self.autopilot == "ardupilot" and not ekf_ok:
            return "EKF has no usable horizontal position yet"
        if session.position is None or session.yaw_deg is None:
            return "no LOCAL_POSITION_NED and ATTITUDE from the autopilot yet"
        for what, at in (("position", session.position_at), ("attitude", session.attitude_at)):
            if now - at > self._stale_after_s:
                return f"link lost: {what} is {now - at:.1f} s old"
        return None

    def wait_ready(self, timeout_s: float | None = None) -> bool:
        """True once ready, False when cancelled or closed; ``SkillError`` after ``timeout_s``."""
        timeout_s = self._connect_timeout_s if timeout_s is None else timeout_s
        deadline = time.monotonic() + timeout_s
        while (reason := self.readiness()) is not None:
            if self.cancel.is_set() or self._closed.is_set():
                return False
            if time.monotonic() > deadline:
                raise SkillError(f"vehicle not ready within {timeout_s:g} s: {reason}")
            self._closed.wait(POLL_PERIOD_S)
        return True

    # receiving
    def _receive(self) -> None:
        while not self._closed.is_set():
            try:
                received = self._link.recv(0.1)
            except (OSError, ValueError):  # closed under us by close()
                return
            if received is None:
                continue
            data, peer = received
            for message in self._mav.parse_buffer(data) or ():
                self._dispatch(message, peer)

    def _dispatch(self, message, peer) -> None:
        kind = message.get_type()
        if kind == "BAD_DATA":
            return
        if kind == "HEARTBEAT":
            self._on_heartbeat(message, peer)
            return
        now = time.monotonic()
        with self._lock:
            session = self._session
            if session is None or (message.get_srcSystem(), message.get_srcComponent()) != self.target:
                return
            session = self._follow_peer(session, peer)
            if hasattr(message, "time_boot_ms") and kind in ("LOCAL_POSITION_NED", "ATTITUDE", "SYSTEM_TIME"):
                if session.boot_ms is not None and message.time_boot_ms < session.boot_ms - REBOOT_BACKSTEP_MS:
                    session = self._new_session("the autopilot rebooted")
                session.boot_ms = message.time_boot_ms
            if kind == "LOCAL_POSITION_NED":
                session.position = (message.x, message.y, message.z)
                session.velocity = (message.vx, message.vy, message.vz)
                session.position_at = now
            elif kind == "ATTITUDE":
                session.yaw_deg = wrap_heading(math.degrees(message.yaw))
                session.yaw_rate_deg_s = math.degrees(message.yawspeed)
                session.attitude_at = now
            elif kind == "EKF_STATUS_REPORT":
                session.ekf_flags = message.flags
            elif kind == "EXTENDED_SYS_STATE":
                session.landed_state = message.landed_state
            elif kind == "COMMAND_ACK":
                session.acks[message.command] = message.result
            elif kind == "PARAM_VALUE":
                session.params[message.param_id] = message.param_value
            self._lock.notify_all()

    def _on_heartbeat(self, message, peer) -> None:
        if message.type == mavlink.MAV_TYPE_GCS:
            return
        source = (message.get_srcSystem(), message.get_srcComponent())
        kinds = {mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA: "ardupilot", mavlink.MAV_AUTOPILOT_PX4: "px4"}
        with self._lock:
            if self.target is None:
                if message.autopilot not in kinds:
                    if message.autopilot != mavlink.MAV_AUTOPILOT_INVALID:
                        self._unsupported = message.autopilot
                    return
                self.target, self.autopilot = source, kinds[message.autopilot]
                log.info("MAVLink: %s autopilot, system %d component %d", self.autopilot, *source)
            elif source != self.target:
                return
            now = time.monotonic()
            session = self._session
            if session is None:
                session = self._new_session("first heartbeat")
            elif now - self._last_heartbeat > self._heartbeat_timeout_s:
                session = self._new_session(f"heartbeat back after {now - self._last_heartbeat:.1f} s")
            elif session.generation != self._link.generation:
                session = self._new_session("reconnected")
            session = self._follow_peer(session, peer)
            session.armed = bool(message.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
            session.custom_mode = message.custom_mode
            self._last_heartbeat = now
            self._lock.notify_all()

    def _follow_peer(self, session: Session, peer) -> Session:
        """Caller holds the lock. The autopilot sending from a new UDP address has restarted."""
        if peer is None or peer == self._link.peer:
            return session
        moved = self._link.peer is not None
        self._link.peer = peer
        return self._new_session(f"the autopilot now sends from {peer[0]}:{peer[1]}") if moved else session

    def _new_session(self, why: str) -> Session:
        """Caller holds the lock. Forgets the old session's telemetry and target."""
        self._sessions += 1
        self._session = Session(self._sessions, self._link.generation)
        self._stream_target, self._line = None, None
        if self._sessions > 1:
            log.warning("MAVLink: new autopilot session (%s): streams re-requested, target dropped", why)
        return self._session

    # sending
    def _send(self, message) -> None:
        with self._send_lock:
            self._mav.send(message)

    def _transmit(self) -> None:
        period = 1.0 / SETPOINT_RATE_HZ
        last_heartbeat = 0.0
        while not self._closed.is_set():
            now = time.monotonic()
            if now - last_heartbeat >= 1.0:
                self._send(mavlink.MAVLink_heartbeat_message(
                    mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0, 3))
                last_heartbeat = now
            setpoint = self._current_setpoint(now)
            if setpoint is not None:
                x, y, z, yaw = setpoint
                self._send(mavlink.MAVLink_set_position_target_local_ned_message(
                    0, *self.target, mavlink.MAV_FRAME_LOCAL_NED, POSITION_YAW_TYPE_MASK,
                    x, y, z, 0, 0, 0, 0, 0, 0, math.radians(yaw), 0))
            self._closed.wait(period)

    def _current_setpoint(self, now: float) -> tuple[float, float, float, float] | None:
        with self._lock:
            target, line = self._stream_target, self._line
            alive = now - self._last_heartbeat <= self._heartbeat_timeout_s
        if target is None or not alive:
            return None
        if line is None:
            return target
        start, end, started_at = line
        length = math.dist(start, end)
        fraction = 1.0 if length == 0 else min(1.0, FLY_SPEED_M_S * (now - started_at) / length)
        return (*(s + (e - s) * fraction for s, e in zip(start, end)), target[3])

    def _stream(self, pose: tuple[float, float, float, float] | None,
                line_from: tuple[float, float, float] | None = None) -> None:
        with self._lock:
            self._stream_target = pose
            self._line = (line_from, pose[:3], time.monotonic()) if pose and line_from else None

    def _command(self, command: int, *params: float) -> None:
        padded = list(params) + [0.0] * (7 - len(params))
        name = mavlink.enums["MAV_CMD"][command].name
        for confirmation in range(ACK_RETRIES):
            with self._lock:
                session = self._session
                if session is None:
                    raise NoAck(f"{name}: no autopilot")
                session.acks.pop(command, None)
            self._send(mavlink.MAVLink_command_long_message(*self.target, command, confirmation, *padded))
            deadline = time.monotonic() + ACK_TIMEOUT_S
            with self._lock:
                while (result := session.acks.get(command)) in (None, mavlink.MAV_RESULT_IN_PROGRESS):
                    if time.monotonic() > deadline or self._closed.is_set():
                        break
                    self._lock.wait(timeout=POLL_PERIOD_S)
            if result == mavlink.MAV_RESULT_ACCEPTED:
                return
            if result not in (None, mavlink.MAV_RESULT_IN_PROGRESS):
                result_name = mavlink.enums["MAV_RESULT"][result].name
                raise CommandRefused(f"{name} refused by the autopilot: {result_name}")
        raise NoAck(f"{name}: no COMMAND_ACK after {ACK_RETRIES} tries")

    def _read_param(self, name: str) -> float | None:
        for _ in range(ACK_RETRIES):
            with self._lock:
                session = self._session
            self._send(mavlink.MAVLink_param_request_read_message(*self.target, name.encode(), -1))
            deadline = time.monotonic() + PARAM_TIMEOUT_S
            with self._lock:
                while name not in session.params and time.monotonic() < deadline and not self._closed.is_set():
                    self._lock.wait(timeout=POLL_PERIOD_S)
                if name in session.params:
                    return session.params[name]
        return None

    # supervision
    def _supervise(self) -> None:
        while not self._closed.is_set():
            with self._lock:
                session = self._session
                silent_s = time.monotonic() - session.attitude_at if session and session.attitude_at else 0.0
                if silent_s > STREAMS_FORGOTTEN_S and not self._heartbeat_lost():
                    session = self._new_session(f"heartbeats but no ATTITUDE for {silent_s:.1f} s")
            if session is None or session.configured or self._heartbeat_lost():
                self._closed.wait(0.1)
                continue
            try:
                self._configure(session)
            except NoAck as err:
                log.warning("MAVLink: session %d not configured yet (%s); retrying", session.number, err)
                self._closed.wait(SUPERVISOR_RETRY_S)

    def _heartbeat_lost(self) -> bool:
        return time.monotonic() - self._last_heartbeat > self._heartbeat_timeout_s

    def _configure(self, session: Session) -> None:
        for message_id, rate_hz in STREAM_RATES_HZ.items():
            if self._session is not session:
                return
            try:
                self._command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, message_id, 1e6 / rate_hz)
            except CommandRefused as err:
                log.info("MAVLink: %s", err)  # optional streams (EKF_STATUS_REPORT on PX4) may be refused
        name, to_m_s = LAND_SPEED_PARAMS[self.autopilot]
        value = self._read_param(name)
        with self._lock:
            if value is not None and value > 0:
                session.land_speed_m_s = value * to_m_s
            session.configured = True

    # state
    def state(self) -> VehicleState:
        if (reason := self.readiness()) is not None:
            raise SkillError(reason)
        with self._lock:
            s = self._session
        return VehicleState(s.position, s.yaw_deg, s.armed and GROUND_Z_M - s.position[2] > AIRBORNE_MIN_ALTITUDE_M,
                            s.velocity, s.yaw_rate_deg_s)

    def _begin(self, skill: str | None = None) -> tuple[Session, VehicleState]:
        """The session a skill runs in and the state it starts from."""
        now = self.state()
        with self._lock:
            session = self._session
        if skill is not None and not now.airborne:
            raise SkillError(f"{skill} needs the vehicle airborne; call aw.takeoff() first")
        return session, now

    def _same_session(self, session: Session) -> None:
        if self._session is not session:
            raise SkillError("link lost: the autopilot restarted or reconnected during the skill")
        if (reason := self.readiness()) is not None:
            raise SkillError(reason)

    def _await(self, done, session: Session, timeout_s: float, what: str, abortable: bool = True) -> None:
        def reached() -> bool:
            self._same_session(session)
            return done(session)

        self._wait_until(reached, timeout_s, what, abortable)

    def _settle(self, session: Session, position, yaw_deg, timeout_s: float, what: str) -> None:
        self._wait_for_pose(self._tolerance, position, yaw_deg, timeout_s, what,
                            lambda: self._same_session(session))

    def _in_control_mode(self, session: Session) -> bool:
        if self.autopilot == "ardupilot":
            return session.custom_mode == ARDUPILOT_GUIDED
        return px4_main_mode(session.custom_mode) == PX4_MAIN_MODE_OFFBOARD

    def _take_control(self, session: Session, hold_pose: tuple[float, float, float, float] | None) -> None:
        """Put the autopilot in GUIDED/OFFBOARD; the stream holds ``hold_pose`` unless it has a target."""
        if hold_pose is not None and self._stream_target is None:
            self._stream(hold_pose)
        if self._in_control_mode(session):
            return
        if self.autopilot == "ardupilot":
            self._command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, ARDUPILOT_GUIDED)
        else:
            self._closed.wait(PX4_OFFBOARD_PRIMING_S)
            self._command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                          PX4_MAIN_MODE_OFFBOARD)
        self._await(self._in_control_mode, session, MODE_TIMEOUT_S, "control mode", abortable=False)

    # skills
    def takeoff(self) -> None:
        session, now = self._begin()
        if now.airborne:
            return
        x, y, _ = now.position
        climb_to = (x, y, GROUND_Z_M - TAKEOFF_ALTITUDE_M, now.yaw_deg)
        if self.autopilot == "ardupilot":
            self._take_control(session, None)  # no stream: a position target would cut the take-off short
            self._command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
            self._await(lambda s: s.armed, session, MODE_TIMEOUT_S, "arming")
            self._command(mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, math.nan, 0, 0, TAKEOFF_ALTITUDE_M)
        else:
            self._stream(climb_to)
            self._take_control(session, climb_to)
            self._command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
        self._settle(session, climb_to[:3], None, TAKEOFF_ALTITUDE_M / VERTICAL_SPEED_M_S + self._margin_s,
                     "take-off")
        self._stream(climb_to)

    def land(self) -> None:
        session, now = self._begin("aw.land()")
        height = GROUND_Z_M - now.position[2]
        self._stream(None)
        self._command(mavlink.MAV_CMD_NAV_LAND, 0, 0, 0, math.nan, 0, 0, 0)
        self._await(lambda s: s.landed_state == mavlink.MAV_LANDED_STATE_ON_GROUND or not s.armed, session,
                    height / session.land_speed_m_s + self._margin_s, "touchdown")
        self._await(lambda s: not s.armed, session, TOUCHDOWN_TO_DISARM_S + self._margin_s, "disarming")

    def fly_to(self, point: list[float]) -> None:
        session, now = self._begin("aw.fly_to()")
        target = (*point, now.yaw_deg)
        self._take_control(session, now.pose)
        self._stream(target, line_from=now.position)
        expected_s = math.dist(now.position, point) / FLY_SPEED_M_S
        self._settle(session, tuple(point), now.yaw_deg, expected_s + self._margin_s, "fly_to")

    def set_yaw(self, deg: float) -> None:
        session, now = self._begin("aw.set_yaw()")
        self._take_control(session, now.pose)
        self._stream((*now.position, wrap_heading(deg)))
        expected_s = abs(wrap_delta(deg - now.yaw_deg)) / YAW_RATE_DEG_S
        self._settle(session, None, deg, expected_s + self._margin_s, "set_yaw")

    def hold(self) -> None:
        session, now = self._begin()
        if not now.airborne:
            raise SkillError("the vehicle is on the ground: nothing to hold")
        self._stream(now.pose)
        self._take_control(session, now.pose)
        self._stream(self.state().pose)  # where PX4's second of priming has taken it

    def close(self) -> None:
        self._closed.set()
        for thread in self._threads:
            thread.join(timeout=2.0)
        self._link.close()
