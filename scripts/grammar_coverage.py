"""How many of an evaluation's programs the program grammar accepts, and where it refuses the rest.

    .venv/bin/python scripts/grammar_coverage.py results/dev_compositional/results.json [--profile drone]

Under greedy decoding the grammar only masks tokens, so a first program that is already in the
grammar is exactly what the model writes with ``model.grammar`` on; only the refused ones can
change. That bounds what the grammar can do to the evaluation's single-pass score without running it.
The evaluation records each program with its markdown fences and surrounding whitespace stripped,
which the model's raw answer may still have; the shipped models write neither.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from llama_cpp import Llama

from ro_slm_ros import config
from ro_slm_ros.grammar import GrammarMatcher, program_grammar
from ro_slm_ros.profiles import PROFILES


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="an evaluation's results.json (roslm eval --out)")
    parser.add_argument("--profile", choices=tuple(PROFILES), default="drone")
    args = parser.parse_args()

    choice = config.model_choice(dict(config.DEFAULTS, **{"robot.profile": args.profile}))
    matcher = GrammarMatcher(Llama(model_path=str(choice.path), vocab_only=True, verbose=False),
                             program_grammar(PROFILES[args.profile].api))
    results = json.loads(args.results.read_text())
    for suite, scored in results["suites"].items():
        refused = []
        for task in scored["tasks"]:
            correction = task.get("correction") or {}
            first = correction.get("candidate_codes", [task["code"]])[0]
            if (where := matcher.first_refused(first or "")) is not None:
                refused.append((task["id"], correction.get("first_strict_success", task["strict"]["success"]),
                                where[-80:]))
        print(f"{suite}: {len(scored['tasks']) - len(refused)} of {len(scored['tasks'])} first programs in the grammar")
        for task_id, success, where in refused:
            print(f"  {task_id} ({'single-pass success' if success else 'failed'}) refused at: {where!r}")


if __name__ == "__main__":
    main()
