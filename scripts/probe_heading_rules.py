"""How often a GGUF adapter gets synthetic square tasks right, by heading rule, task family and
how a second square is derived.

The rule (travel, opposite, inside or none) and the derivation (the ``LEGS_FROM_PREVIOUS`` line, if
any) are read from the ground-truth program; a task counts as right when the generated program
reproduces the task's plan exactly (``synthesis.programs.verify``). Plans found in any ``--exclude``
training file are left out, so the probe only sees unseen plans.

    .venv/bin/python scripts/probe_heading_rules.py models/ro-slm-smollm2-135m-sft6.lora.gguf --n 60
    .venv/bin/python scripts/probe_heading_rules.py models/ro-slm-smollm2-135m-sft8.lora.gguf \
        --val data/synth_pairs/val.jsonl --family figure-8 --n 30
"""
from __future__ import annotations

import argparse
import collections
import random

from tqdm import tqdm

from ro_slm_ros import config
from ro_slm_ros.model import LlamaCppModel
from ro_slm_ros.synthesis.programs import LEG_HEADING, LEGS_FROM_PREVIOUS, verify
from ro_slm_ros.training.common import read_jsonl


def heading_rule(program: str) -> str:
    # opposite before travel: the travel heading is the start of the opposite one
    for rule in ("inside", "opposite", "travel"):
        if LEG_HEADING[rule] in program:
            return rule
    return "none"


def derivation(program: str) -> str:
    lines = [name for name, line in LEGS_FROM_PREVIOUS.items() if line and line + "\n" in program + "\n"]
    return f"derived: {lines[0]}" if lines else "derived: none"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("lora", help="GGUF LoRA adapter")
    parser.add_argument("--val", default="data/synth/val.jsonl")
    parser.add_argument("--exclude", action="append", default=["data/synth/train.jsonl", "data/synth_squares/train.jsonl",
                                 "data/synth_squares_s2/train.jsonl", "data/synth_pairs/train.jsonl",
                                 "data/synth_diagonals/train.jsonl", "data/synth_diagonals_s5/train.jsonl"],
                        help="a training file whose plans are not probed (repeatable; added to the defaults)")
    parser.add_argument("--family", help="probe only this task family (figure-8, square-mirror, ...)")
    parser.add_argument("--n", type=int, default=60)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    seen = {repr(row["meta"]["plan"]) for path in args.exclude for row in read_jsonl(path)}
    rows = [row for row in read_jsonl(args.val)
            if row["meta"]["family"] != "simple" and repr(row["meta"]["plan"]) not in seen
            and args.family in (None, row["meta"]["family"])]
    random.Random(args.seed).shuffle(rows)
    shipped = config.model_choice(config.load_params())  # the base and prompt style of models/default.yaml
    model = LlamaCppModel(shipped.path, args.lora, shipped.prompt_style)
    right, total = collections.Counter(), collections.Counter()
    for row in tqdm(rows[:args.n], unit="task"):
        truth = row["messages"][2]["content"]
        groups = (heading_rule(truth), row["meta"]["family"], derivation(truth))
        ok = verify(model.generate(row["messages"][1]["content"]).code, row["meta"]["plan"]).ok
        for group in groups:
            total[group] += 1
            right[group] += ok
    rules = ("travel", "opposite", "inside", "none")
    for group in rules + tuple(sorted(g for g in total if g not in rules)):
        print(f"{group:17s} {right[group]:3d} / {total[group]:3d}")
    print(f"{'all':17s} {sum(right[r] for r in rules):3d} / {sum(total[r] for r in rules):3d}")


if __name__ == "__main__":
    main()
