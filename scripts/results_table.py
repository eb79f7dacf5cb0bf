"""Print the README results rows (SR / Completeness %) from roslm eval output directories.

    .venv/bin/python scripts/results_table.py results/untuned_smollm2_gsce results/ro_slm_sft ...
"""
import json
import sys
from pathlib import Path

SUITES = ("basic", "advanced", "basic_real_world", "advanced_real_world")
LEVELS = ("Low", "Medium", "High", "Very High")


def cell(rates: dict | None) -> str:
    return "–" if rates is None else f"{100 * rates['sr']:.1f} / {100 * rates['completeness']:.1f}"


def main(directories: list[str]) -> None:
    print("| run | rule | " + " | ".join(SUITES) + " |")
    print("|---|---|" + "---|" * len(SUITES))
    levels = []
    for directory in directories:
        results = json.loads((Path(directory) / "results.json").read_text())
        suites = results["suites"]
        for rule, key in (("reference", "reference_rule"), ("strict", "strict")):
            cells = [cell(suites[s][key]) if s in suites else "–" for s in SUITES]
            print(f"| {Path(directory).name} | {rule} | " + " | ".join(cells) + " |")
        for suite in ("advanced", "advanced_real_world"):
            if suite in suites:
                by_level = suites[suite]["by_level"]
                for rule in ("reference", "strict"):
                    levels.append(f"| {Path(directory).name} | {suite} | {rule} | " + " | ".join(
                        cell(by_level.get(level, {}).get(rule)) for level in LEVELS) + " |")
    print()
    print("| run | suite | rule | " + " | ".join(LEVELS) + " |")
    print("|---|---|---|" + "---|" * len(LEVELS))
    print("\n".join(levels))


if __name__ == "__main__":
    main(sys.argv[1:])
