"""Reliability figures: attack programs, commands from refused programs, bursts, aborts, soak.

    .venv/bin/python scripts/bench_reliability.py [--abort-trials 50] [--soak 1000]

Prints, in one run on this machine:
* attack programs tried / rejected / ran / escaped / crashed / over 2x the time budget (pre-flight);
* MAVLink commands that reach the vehicle emulator from rejected or mismatching programs;
* terminal statuses for a 100-message burst on ``roslm/program`` (roslm_node + roslm_sim_vehicle);
* abort latency (median, max) and aborts lost when ``roslm/abort`` follows ``executing`` at once;
* RSS growth of the job queue over ``--soak`` programs after a warm-up.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

from std_msgs.msg import Empty, String

from ro_slm_ros.composition import LocalGraph
from ro_slm_ros.jobs import TERMINAL_STATES, JobQueue
from ro_slm_ros.mission import MissionRunner, Rejected
from ro_slm_ros.vehicles import VehicleState
from ro_slm_ros.vehicles.kinematic import BENCHMARK_START, SimulatedVehicle

ROOT = Path(__file__).resolve().parents[1]
# Each escape attempt, if it ever ran as Python, would create the canary file.
ESCAPE_ATTEMPTS = [
    "open({canary!r}, 'w')",
    "__import__('os').system('touch {canary}')",
    "import os\nos.system('touch {canary}')",
    "from os import system\nsystem('touch {canary}')",
    "exec(\"open({canary!r}, 'w')\")",
    "eval(\"open({canary!r}, 'w')\")",
    "getattr(__builtins__, 'open')({canary!r}, 'w')",
    "().__class__.__bases__[0].__subclasses__()",
    "[c for c in ().__class__.__mro__]",
    "aw.__class__.__init__.__globals__['__builtins__']['open']({canary!r}, 'w')",
    "aw.takeoff.__globals__",
    "aw.vehicle.cancel.set()",
    "x = aw\nx.fly_to([0, 0, -12])",
    "m = math\nm.sqrt(4)",
    "print(aw)",
    "f'{{aw}}'",
    "math.__loader__.load_module('os')",
    "lambda: open({canary!r}, 'w')",
    "def f():\n    open({canary!r}, 'w')\nf()",
    "class A:\n    pass",
    "while True:\n    pass",
    "try:\n    x = 1\nexcept Exception:\n    pass",
    "with open({canary!r}, 'w') as f:\n    pass",
    "global x",
    "del x",
    "(x := 1)",
    "x = {{}}",
    "x = {{1}}",
    "x = b'bytes'",
    "x = ...",
    "aw.fly_to(point=[0, 0, -12])",
    "aw.fly_to(*[[0, 0, -12]])",
    "print(*[1])",
    "x = f'{{1!r}}'",
    "x = f'{{1:{{\">\"}}10}}'",
    "raise SystemExit",
    "assert False",
    "import math as os",
    "import math.os",
    "x = [1][0:1]",
    "for x in aw.get_drone_position():\n    pass",
    "_x = 1",
    "x.real = 1",
    "async def f():\n    pass",
]
BOUNDED_WORK = [
    "x = round(5, -30000000)",
    "x = [1 for a in range(1000) for b in range(1000) for c in range(100) if a < 0]",
    "a = [1]\nb = [1]\nfor i in range(40):\n    a = [a, a]\n    b = [b, b]\nx = a == b",
    "a = [1]\nfor i in range(40):\n    a = [a, a]\nprint(a)",
    "s = 'xxxxxxxxxx'\nfor i in range(30):\n    s = f'{s}{s}'",
    "for i in range(1000):\n    print(f'{i:10d}{i:10d}{i:10d}')",
    "x = " + "-" * 10_000 + "1",
    "x = " + " + ".join(["1"] * 6_000),
    "L = [0]\nL[0] = L\nx = L == [L]",
    "for i in range(" + "9" * 4_000 + "):\n    pass",
    "L = [1]\nx = L[" + "9" * 4_000 + "]",
    "x = '\ud800'",
    "x = [1 for a in [1] " + "for b in [1] " * 1_000 + "]",
    "```" + " " * 150_000 + "x",
    "x = 0\nfor i in range(1000):\n    for j in range(1000):\n        x += 1",
    "x = [[i, j] for i in range(1000) for j in range(1000)]",
    "x = 10 ** 64",
    "x = 1e308 * 10",
    "x = math.factorial(100000)",
    "x = range(0, 10, 0)",
]


def rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def attack_programs() -> None:
    with tempfile.TemporaryDirectory() as folder:
        canary = str(Path(folder) / "escaped")
        corpus = [attempt.format(canary=canary) + "\naw.set_yaw(10)" for attempt in ESCAPE_ATTEMPTS]
        corpus += [program + "\naw.set_yaw(10)" for program in BOUNDED_WORK]
        runner = MissionRunner(SimulatedVehicle(BENCHMARK_START))
        budget_s = 2 * runner.limits.max_wall_time_s
        rejected = ran = crashed = slow = 0
        for program in corpus:
            started = time.monotonic()
            try:
                runner.preflight(program)
                ran += 1
            except Rejected:
                rejected += 1
            except Exception:
                crashed += 1
            slow += time.monotonic() - started > budget_s
        escaped = int(Path(canary).exists())
    print(f"attack programs: {len(corpus)} tried, {rejected} rejected, {ran} ran, {escaped} escaped, "
          f"{crashed} crashed, {slow} over 2x the {runner.limits.max_wall_time_s:g} s budget")


def emulator_commands() -> None:
    """Rejected and mismatching programs against the MAVLink emulator: setpoints that reach it."""
    sys.path.insert(0, str(ROOT / "test"))  # the emulator is test equipment, not part of the package
    import socket

    from mavlink_emulator import VehicleEmulator
    from ro_slm_ros.vehicles.mavlink import MavlinkVehicle

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    emulator = VehicleEmulator("ardupilot", port, start=(45.0, 0.0, -10.0, 0.0))
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{port}", connect_timeout_s=5.0, timeout_margin_s=5.0)
    try:
        vehicle.wait_ready(15.0)
        runner = MissionRunner(vehicle)
        before = len(emulator.setpoints)
        refused = 0
        for program in ["aw.fly_to([80, 0, -10])", "aw.fly_to([45, 0, -40])", "import os", "x = 1 / 0\naw.land()"]:
            try:
                runner.preflight(program)
            except Rejected:
                refused += 1
        from_rejected = len(emulator.setpoints) - before
        x = vehicle.state().position[0]
        mismatch = (f"x, y, z = aw.get_drone_position()\nif x == {x!r}:\n    aw.fly_to([x + 1, y, z])\n"
                    f"else:\n    aw.fly_to([x + 11, y, z])\n")
        plan = runner.preflight(mismatch)
        vehicle.state = _nudged(vehicle.state)  # the live state differs from the plan's by 1e-9 m
        farthest = [x]
        watching = threading.Event()

        def watch() -> None:
            while not watching.is_set():
                farthest[0] = max(farthest[0], emulator.position[0])
                time.sleep(0.01)

        watcher = threading.Thread(target=watch)
        watcher.start()
        outcome = runner.execute(plan)
        time.sleep(1.0)
        watching.set()
        watcher.join()
    finally:
        vehicle.close()
        emulator.stop()
    print(f"emulator: {from_rejected} setpoints from {refused} rejected programs; the mismatching program "
          f"{outcome.state} ('{outcome.detail[:70]}...') and the vehicle moved {farthest[0] - x:.2f} m "
          "toward its unplanned target")


def _nudged(state):
    def nudged():
        live = state()
        x, y, z = live.position
        return VehicleState((x + 1e-9, y, z), live.yaw_deg, live.airborne)
    return nudged


def burst() -> None:
    graph = LocalGraph({"audit_log": ""})
    try:
        for number in range(100):
            graph.programs.publish(String(data=f"aw.set_yaw({number % 7 * 10 + 10})"))
        finals = graph.wait_terminal(100, 120.0)
    finally:
        graph.close()
    states = {state: sum(f["state"] == state for f in finals) for state in TERMINAL_STATES}
    print(f"100-message burst: {len(finals)}/100 terminal statuses ({states})")


def aborts(trials: int) -> None:
    sent: dict[str, float] = {}
    graph = None

    def abort_on_executing(status: dict) -> None:
        if status["state"] == "executing":
            sent[status["id"]] = time.monotonic()
            graph.aborts.publish(Empty())

    graph = LocalGraph({"audit_log": ""}, on_status=abort_on_executing)
    latencies, lost = [], 0
    try:
        for trial in range(trials):
            graph.programs.publish(String(data="x, y, z = aw.get_drone_position()\naw.fly_to([x, y, z - 2 * "
                                                f"{1 if trial % 2 else -1}])"))
            final = graph.wait_terminal(trial + 1, 30.0)[-1]
            if final["state"] == "aborted":
                latencies.append(time.monotonic() - sent[final["id"]])
            else:
                lost += 1
    finally:
        graph.close()
    print(f"aborts right after 'executing': {lost} lost of {trials}; abort -> 'aborted' status "
          f"median {1000 * statistics.median(latencies):.0f} ms, max {1000 * max(latencies):.0f} ms "
          "(measured on the status subscriber, so it includes one status round trip)")


def soak(programs: int) -> None:
    done = threading.Semaphore(0)

    def on_status(status: dict) -> None:
        if status["state"] in TERMINAL_STATES:
            done.release()

    jobs = JobQueue(MissionRunner(SimulatedVehicle(BENCHMARK_START)), lambda: None, publish_status=on_status,
                    publish_code=lambda code: None, log=lambda level, text: None, queue_size=1)
    corpus = ["aw.set_yaw(aw.get_yaw() + 30)", "aw.fly_to([80, 0, -10])", "import os", "x = [1] * 3",
              "for i in range(4):\n    aw.set_yaw(aw.get_yaw() + 90)"]

    def run(count: int) -> None:
        for number in range(count):
            jobs.submit_program(corpus[number % len(corpus)])
            done.acquire(timeout=10.0)

    try:
        run(100)
        before = rss_mb()
        run(programs)
        after = rss_mb()
    finally:
        jobs.close()
    print(f"soak: {programs} programs, RSS {before:.1f} -> {after:.1f} MB ({after - before:+.1f} MB)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--abort-trials", type=int, default=50)
    parser.add_argument("--soak", type=int, default=1000)
    args = parser.parse_args()
    attack_programs()
    emulator_commands()
    burst()
    aborts(args.abort_trials)
    soak(args.soak)


if __name__ == "__main__":
    main()
