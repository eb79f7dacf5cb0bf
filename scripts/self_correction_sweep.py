"""How self-correction would have chosen with fewer candidates, from one ``roslm eval --self-correct`` run.

    .venv/bin/python scripts/self_correction_sweep.py RESULTS_DIR/results.json

The run records every candidate program it drew (greedy first, then its branches or samples). For each
k = 0..K this replays them through ``correction.choose`` with ``max_candidates`` k (no time
budget) and scores the chosen program with the strict rule. It prints, per suite and k: strict
successes, rejections, single-pass failures fixed or turned into rejections, and single-pass
successes lost.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from ro_slm_ros.correction import CorrectionSettings, choose
from ro_slm_ros.evaluation.run import by_category
from ro_slm_ros.evaluation.suites import load_suite
from ro_slm_ros.mission import MissionRunner
from ro_slm_ros.model import Generation
from ro_slm_ros.rehearsal import rehearse
from ro_slm_ros.scoring import STRICT, score_flight
from ro_slm_ros.vehicles.kinematic import BENCHMARK_START, SimulatedVehicle


class Replay:
    """A code model that writes the recorded candidates again, in their order. Past the last one
    (the recorded run's time budget stopped it) it writes an empty program, which pre-flight
    refuses: a candidate that was never drawn counts as one that failed."""

    def __init__(self, codes: list[str]):
        self._codes = iter(codes)

    def generate(self, instruction, temperature=None, seed=None, branch=None) -> Generation:
        return Generation(next(self._codes, ""), 0, 0, 0.0, 0.0)

    def decisions(self, generation):
        return ()  # none: the recorded candidates come back in their order either way


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", type=Path)
    parser.add_argument("--suite", action="append", help="suite file or name (default: those in the results)")
    args = parser.parse_args()
    results = json.loads(args.results.read_text())
    preflight = MissionRunner(SimulatedVehicle(BENCHMARK_START)).preflight
    for name, summary in results["suites"].items():
        tasks = {task.id: task for task in load_suite(next((s for s in args.suite or [] if Path(s).stem == name), name))[1]}
        rows = [row for row in summary["tasks"] if "correction" in row]
        most = max(len(row["correction"]["candidate_codes"]) for row in rows)
        print(f"{name}: {len(rows)} tasks")
        outcomes = {k: {} for k in range(most)}
        for k in range(most):
            successes = rejected = fixed_or_refused = lost = 0
            for row in rows:
                task = tasks[row["id"]]
                settings = CorrectionSettings(max_candidates=k, budget_s=math.inf)
                replay = Replay(row["correction"]["candidate_codes"])
                chosen = choose(task.instruction, replay, preflight, settings).chosen
                success = chosen is not None and any(
                    score_flight(rehearse(chosen.generation.code), [e], STRICT).success
                    for e in [task.expected] + task.alternatives)
                single = row["correction"]["first_strict_success"]
                successes += success
                rejected += chosen is None
                fixed_or_refused += (not single) and (success or chosen is None)
                lost += single and not success
                outcomes[k][row["id"]] = success
            print(f"  max_candidates={k}: strict {successes}/{len(rows)}, rejected {rejected}, single-pass failures "
                  f"fixed or refused {fixed_or_refused}, single-pass successes lost {lost}")
        categories = by_category([{"id": row_id, "strict": {"success": ok}} for row_id, ok in outcomes[0].items()])
        if categories:
            print("  strict successes by category, " + " / ".join(f"max_candidates={k}" for k in outcomes) + ":")
            for category, row in categories.items():
                counts = [sum(ok for row_id, ok in outcomes[k].items() if f"-{category}-" in row_id) for k in outcomes]
                print(f"    {category:12s} n={row['n']:3d}  " + " / ".join(map(str, counts)))

if __name__ == "__main__":
    main()
