"""How often a profile's consistency check flags a correct program: the share of a synthetic
dataset's pairs (each program execution-verified against its plan) with a finding, by kind.

    .venv/bin/roslm synth --config config/synth_rover5.yaml --seed 90 --set plans=400 --out /tmp/r5
    .venv/bin/python scripts/consistency_false_alarms.py /tmp/r5/train.jsonl --profile rover [--show 10]

Every finding on such a pair is a false alarm: with self-correction it costs a resample, and a
refusal where every candidate is flagged.
"""
from __future__ import annotations

import argparse
import collections
import json
from pathlib import Path

from ro_slm_ros.profiles import PROFILES
from ro_slm_ros.prompt import program_text
from ro_slm_ros.rehearsal import rehearse


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset", type=Path, help="a train.jsonl or val.jsonl written by roslm synth")
    parser.add_argument("--profile", choices=tuple(PROFILES), default="drone")
    parser.add_argument("--prompt-style", default="", help="the dataset's prompt style where it is a table style")
    parser.add_argument("--show", type=int, default=0, help="print this many flagged pairs")
    args = parser.parse_args()

    profile = PROFILES[args.profile]
    kinds: collections.Counter[str] = collections.Counter()
    flagged, pairs = [], 0
    for line in args.dataset.read_text().splitlines():
        row = json.loads(line)
        instruction = row["messages"][1]["content"]
        plan = rehearse(program_text(row["messages"][2]["content"], args.prompt_style), profile=profile)
        if plan.error is not None:
            continue
        pairs += 1
        findings = profile.consistency(instruction, plan)
        if findings:
            kinds.update({finding.kind for finding in findings})
            flagged.append((instruction, findings[0].message))
    print(f"{args.dataset}: {len(flagged)} of {pairs} correct pairs flagged "
          f"({100 * len(flagged) / max(pairs, 1):.1f}%); by kind: {dict(kinds.most_common())}")
    for instruction, message in flagged[:args.show]:
        print(f"- {instruction}\n  {message}")


if __name__ == "__main__":
    main()
