"""Fly the MAVLink backend against ArduCopter SITL and print what it measured, as JSON.

    .venv/bin/python scripts/bench_sitl.py [--speedup 1] [--sitl ../shared/sitl]

It re-runs itself inside a private network namespace (``unshare -n``, as root) that has only
``lo``, because SITL listens on all interfaces. There it starts ``arducopter``, puts a relay
between SITL and the vehicle backend (the relay is a second MAVLink listener: it counts every
message the backend sends), and flies through ``MissionRunner``: a geofence rejection on the
ground, take-off, a 10 m square at 10 m with position reads, two turns, a landing from 10 m, an
abort mid-leg, and a SITL kill during a leg followed by a restart and a take-off and landing.
Then the same autopilot is flown through ``roslm_node`` (``vehicle.backend: mavlink``) over real
topics: a geofence rejection that sends nothing, a flight, a SITL kill that the node reports as
``waiting_for_vehicle``, and after the restart the next program.
``test/test_sitl_ardupilot.py`` runs it and checks the JSON; the numbers in ``docs/mavlink.md``
come from ``--speedup 1``.
"""
from __future__ import annotations

import argparse
import json
import logging
import math
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from pymavlink.dialects.v20 import ardupilotmega as mavlink

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from std_msgs.msg import String  # noqa: E402

from ro_slm_ros.composition import LocalGraph  # noqa: E402
from ro_slm_ros.mission import MissionRunner, Rejected  # noqa: E402
from ro_slm_ros.vehicles.mavlink import MavlinkVehicle  # noqa: E402

NETNS_ENV = "ROSLM_SITL_NETNS"
VEHICLE_PORT = 14540
RELAY_PORT = 14541
HOME = "-35.363261,149.165230,584,353"
COMMAND_TYPES = ("COMMAND_LONG", "SET_POSITION_TARGET_LOCAL_NED")

SQUARE = """
aw.takeoff()
x, y, z = aw.get_drone_position()
aw.fly_to([x, y, -10])
for dx, dy in [(10, 0), (0, 10), (-10, 0), (0, -10)]:
    x, y, z = aw.get_drone_position()
    aw.fly_to([x + dx, y + dy, z])
aw.set_yaw(90)
aw.set_yaw(180)
"""
OUTSIDE_GEOFENCE = "aw.takeoff()\naw.fly_to([80, 0, -3])"
LONG_LEG = "aw.takeoff()\nx, y, z = aw.get_drone_position()\naw.fly_to([x + 30, y, z])"
TAKEOFF_AND_LAND = "aw.takeoff()\naw.land()"
NODE_FLIGHT = "aw.takeoff()\nx, y, z = aw.get_drone_position()\naw.fly_to([x + 5, y, z])\naw.land()"


class Relay:
    """Forwards UDP between SITL and the backend and counts what the backend sends, by type."""

    def __init__(self):
        self.from_sitl = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.from_sitl.bind(("127.0.0.1", RELAY_PORT))
        self.to_vehicle = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.to_vehicle.bind(("127.0.0.1", 0))
        self.sitl_address: tuple[str, int] | None = None
        self.sent: dict[str, int] = {}
        self._parser = mavlink.MAVLink(None)
        self._parser.robust_parsing = True
        self._lock = threading.Lock()
        threading.Thread(target=self._forward_up, daemon=True).start()
        threading.Thread(target=self._forward_down, daemon=True).start()

    def commands(self) -> int:
        with self._lock:
            return sum(self.sent.get(kind, 0) for kind in COMMAND_TYPES)

    def _forward_up(self) -> None:
        while True:
            data, self.sitl_address = self.from_sitl.recvfrom(65535)
            self.to_vehicle.sendto(data, ("127.0.0.1", VEHICLE_PORT))

    def _forward_down(self) -> None:
        while True:
            data = self.to_vehicle.recv(65535)
            with self._lock:
                for message in self._parser.parse_buffer(data) or ():
                    self.sent[message.get_type()] = self.sent.get(message.get_type(), 0) + 1
            if self.sitl_address is not None:
                try:
                    self.from_sitl.sendto(data, self.sitl_address)
                except OSError:
                    pass  # SITL restarting


class Sitl:
    def __init__(self, sitl_dir: Path, speedup: float):
        self._binary = sitl_dir / "arducopter"
        self._defaults = sitl_dir / "copter.parm"
        self._speedup = speedup
        self._workdir = Path(tempfile.mkdtemp(prefix="roslm_sitl_"))
        (self._workdir / "extra.parm").write_text("ARMING_CHECK 0\n")
        self.process: subprocess.Popen | None = None

    def start(self) -> float:
        self.process = subprocess.Popen(
            [str(self._binary), "--model", "+", "--speedup", str(self._speedup), "-I0", "-w", "--home", HOME,
             "--defaults", f"{self._defaults},{self._workdir / 'extra.parm'}",
             "--serial0", f"udpclient:127.0.0.1:{RELAY_PORT}"],
            cwd=self._workdir, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return time.monotonic()

    def kill(self) -> float:
        self.process.kill()
        self.process.wait()
        return time.monotonic()


class MeasuredVehicle(MavlinkVehicle):
    """Records, for every skill that returns, how far from its target and how fast the vehicle was
    in the telemetry sample that ended the skill: the last one its own thread read (a fresh read
    could be a later sample, and other threads read state too)."""

    def __init__(self, *args, **kwargs):
        self._last_read = threading.local()
        super().__init__(*args, **kwargs)
        self.ends: list[dict] = []

    def state(self):
        self._last_read.state = super().state()
        return self._last_read.state

    def _measure(self, skill: str, target_position, target_yaw, started: float) -> None:
        state = self._last_read.state
        end = {"skill": skill, "duration_s": round(time.monotonic() - started, 2),
               "speed_m_s": state.speed, "yaw_rate_deg_s": state.yaw_rate_deg_s}
        if target_position is not None:
            end["distance_m"] = round(math.dist(state.position, target_position), 3)
        if target_yaw is not None:
            end["yaw_error_deg"] = round(abs((state.yaw_deg - target_yaw + 180) % 360 - 180), 2)
        self.ends.append(end)

    def takeoff(self) -> None:
        started, before = time.monotonic(), self.state()
        super().takeoff()
        if not before.airborne:
            self._measure("takeoff", (*before.position[:2], -3.0), None, started)

    def fly_to(self, point) -> None:
        started = time.monotonic()
        super().fly_to(point)
        self._measure("fly_to", point, None, started)

    def set_yaw(self, deg) -> None:
        started = time.monotonic()
        super().set_yaw(deg)
        self._measure("set_yaw", None, deg % 360, started)

    def land(self) -> None:
        started, height = time.monotonic(), -self.state().position[2]
        super().land()
        self.ends.append({"skill": "land", "from_height_m": round(height, 2),
                          "duration_s": round(time.monotonic() - started, 2)})


def wait_ready(vehicle: MavlinkVehicle, since: float, timeout_s: float) -> float:
    vehicle.wait_ready(timeout_s)
    return round(time.monotonic() - since, 2)


def fly(sitl_dir: Path, results: dict) -> None:
    """Fly the whole scenario, filling ``results`` as it goes (so a failure still reports the rest)."""
    speedup = results["speedup"]
    relay, sitl = Relay(), Sitl(sitl_dir, speedup)
    boot_timeout_s = 120.0 / speedup + 30.0
    started = sitl.start()
    vehicle = MeasuredVehicle(f"udpin:127.0.0.1:{VEHICLE_PORT}", connect_timeout_s=5.0)
    try:
        results["boot_to_ready_s"] = wait_ready(vehicle, started, boot_timeout_s)
        runner = MissionRunner(vehicle)
        time.sleep(1.0)  # let the supervisor finish its parameter read
        before = relay.commands()
        try:
            runner.preflight(OUTSIDE_GEOFENCE)
            results["geofence"] = "accepted"
        except Rejected as err:
            results["geofence"] = str(err)
        time.sleep(1.0)
        results["geofence_commands_seen"] = relay.commands() - before

        outcome = runner.execute(runner.preflight(SQUARE))
        results["square"] = outcome.to_dict()
        outcome = runner.execute(runner.preflight("aw.land()"))
        results["land"] = outcome.to_dict()

        results["abort"] = abort_mid_leg(vehicle, runner, runner.preflight(LONG_LEG))

        plan = runner.preflight("x, y, z = aw.get_drone_position()\naw.fly_to([x - 30, y, z])")
        killed = {}

        def kill_mid_leg() -> None:
            wait_until_moved(vehicle)
            killed["at"] = sitl.kill()

        killer = threading.Thread(target=kill_mid_leg)
        killer.start()
        outcome = runner.execute(plan)
        failed_at = time.monotonic()
        killer.join()
        results["link_loss"] = {**outcome.to_dict(), "kill_to_failed_s": round(failed_at - killed["at"], 2),
                                "readiness_after": vehicle.readiness()}
        restarted = sitl.start()
        results["restart_to_ready_s"] = wait_ready(vehicle, restarted, boot_timeout_s)
        outcome = runner.execute(runner.preflight(TAKEOFF_AND_LAND))
        results["after_restart"] = outcome.to_dict()
        vehicle.close()
        results["node"] = fly_through_the_node(sitl, relay, boot_timeout_s)
    finally:
        results["skill_ends"] = vehicle.ends
        results["relay_sent"] = relay.sent
        vehicle.close()
        if sitl.process.poll() is None:
            sitl.kill()


def fly_through_the_node(sitl: Sitl, relay: Relay, boot_timeout_s: float) -> dict:
    """roslm_node with the MAVLink backend, driven over its topics."""
    node_results: dict = {}
    graph = LocalGraph({"audit_log": "", "vehicle.backend": "mavlink",
                        "vehicle.mavlink_url": f"udpin:127.0.0.1:{VEHICLE_PORT}"}, ready_timeout_s=boot_timeout_s)
    try:
        def vehicle_states() -> list[str]:
            return [s["state"] for s in graph.statuses if s["source"] == "vehicle"]

        def run(program: str, count: int) -> dict:
            graph.programs.publish(String(data=program))
            finals = graph.wait_terminal(count, boot_timeout_s)
            return finals[-1] if len(finals) >= count else {"state": "no terminal status", "detail": ""}

        graph.spin_until(lambda: "ready" in vehicle_states(), 10.0)
        node_results["ready_at_start"] = "ready" in vehicle_states()
        before = relay.commands()
        rejected = run(OUTSIDE_GEOFENCE, 1)
        graph.spin_until(lambda: False, 1.0)
        node_results["geofence"] = {"state": rejected["state"], "detail": rejected["detail"],
                                    "commands_seen": relay.commands() - before}
        flown = run(NODE_FLIGHT, 2)
        node_results["flight"] = {key: flown.get(key) for key in ("state", "detail", "actions")}
        killed_at = sitl.kill()
        graph.spin_until(lambda: vehicle_states()[-1] == "waiting_for_vehicle", 10.0)
        node_results["kill_to_waiting_s"] = round(time.monotonic() - killed_at, 2)
        node_results["waiting_detail"] = [s["detail"] for s in graph.statuses if s["source"] == "vehicle"][-1]
        while_down = run(TAKEOFF_AND_LAND, 3)
        node_results["while_down"] = {"state": while_down["state"], "detail": while_down["detail"]}
        restarted_at = sitl.start()
        graph.spin_until(lambda: vehicle_states()[-1] == "ready", boot_timeout_s)
        node_results["restart_to_ready_s"] = round(time.monotonic() - restarted_at, 2)
        after = run(TAKEOFF_AND_LAND, 4)
        node_results["after_restart"] = {"state": after["state"], "detail": after["detail"]}
    finally:
        graph.close()
    return node_results


def wait_until_moved(vehicle: MavlinkVehicle, metres: float = 1.0, timeout_s: float = 60.0) -> None:
    start = vehicle.state().position
    deadline = time.monotonic() + timeout_s
    while math.dist(vehicle.state().position, start) < metres and time.monotonic() < deadline:
        time.sleep(0.02)


def abort_mid_leg(vehicle: MavlinkVehicle, runner: MissionRunner, plan) -> dict:
    marks: dict = {}

    def abort_when_moving() -> None:
        while not (vehicle.ends and vehicle.ends[-1]["skill"] == "takeoff"):
            time.sleep(0.02)
        wait_until_moved(vehicle)
        marks["position"] = vehicle.state().position
        marks["at"] = time.monotonic()
        runner.abort()

    aborter = threading.Thread(target=abort_when_moving)
    aborter.start()
    outcome = runner.execute(plan)
    returned_at = time.monotonic()
    aborter.join()
    time.sleep(3.0)
    held = vehicle.state()
    return {**outcome.to_dict(), "abort_to_outcome_s": round(returned_at - marks["at"], 3),
            "stopped_within_m": round(math.dist(held.position, marks["position"]), 2),
            "speed_3s_later_m_s": round(held.speed, 3)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speedup", type=float, default=1.0)
    parser.add_argument("--sitl", type=Path, default=ROOT.parent / "shared" / "sitl")
    args = parser.parse_args()
    if os.environ.get(NETNS_ENV) != "1":
        env = {**os.environ, NETNS_ENV: "1"}
        sys.exit(subprocess.call(["unshare", "-n", sys.executable, __file__, *sys.argv[1:]], env=env))
    subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
    logging.basicConfig(level=logging.INFO, format="%(relativeCreated)8.0f ms %(message)s", stream=sys.stderr)
    results: dict = {"speedup": args.speedup}
    try:
        fly(args.sitl.resolve(), results)
    finally:
        print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
