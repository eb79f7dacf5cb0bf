"""Abort latency: from publishing /roslm/abort to the 'aborted' status, and to the sim vehicle stopping.

    .venv/bin/python scripts/bench_abort.py [--trials 5]
"""
from __future__ import annotations

import argparse
import statistics
import time

from std_msgs.msg import Empty, String

from ro_slm_ros.composition import LocalGraph


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--trials", type=int, default=5)
    args = parser.parse_args()
    statuses: list[tuple[float, dict]] = []
    graph = LocalGraph({"audit_log": ""}, on_status=lambda status: statuses.append((time.monotonic(), status)))
    sim, programs, aborts = graph.sim, graph.programs, graph.aborts
    to_status, to_stop = [], []
    for trial in range(args.trials):
        statuses.clear()
        x0 = sim.state().position[0]
        programs.publish(String(data=f"aw.fly_to([{x0 + 20 * (1 if trial % 2 == 0 else -1)}, 0, -10])"))
        graph.spin_until(lambda: abs(sim.state().position[0] - x0) > 2.0, 15, period_s=0.005)
        sent = time.monotonic()
        aborts.publish(Empty())
        # Stopped: the last moment the position changed, judged over the following half second
        # (the simulator steps every 20 ms, so single samples can repeat while it still moves).
        last_change, previous = sent, sim.state().position[0]
        while time.monotonic() - last_change < 0.5 or not any(s["state"] == "aborted" for _, s in statuses):
            graph.executor.spin_once(timeout_sec=0.005)
            now = sim.state().position[0]
            if abs(now - previous) > 1e-9:
                last_change, previous = time.monotonic(), now
            if time.monotonic() - sent > 5:
                raise SystemExit("no 'aborted' status within 5 s")
        to_status.append(next(t for t, s in statuses if s["state"] == "aborted") - sent)
        to_stop.append(last_change - sent)
    print(f"trials: {args.trials}")
    print(f"abort -> 'aborted' status: median {1000 * statistics.median(to_status):.0f} ms, max {1000 * max(to_status):.0f} ms")
    print(f"abort -> vehicle stopped:  median {1000 * statistics.median(to_stop):.0f} ms, max {1000 * max(to_stop):.0f} ms")
    graph.close()


if __name__ == "__main__":
    main()
