"""Benchmark suites: JSONL, one task a line (the schema below is a public interface).

``{"id": str, "instruction": str, "expected": [[dx, dy, dz, dyaw], ...], "level": str | null,
"alternatives": [[[dx, dy, dz, dyaw], ...], ...] (optional), "reference": str (optional)}``

``dx, dy, dz`` are NED metres and ``dyaw`` degrees clockwise in (-180, 180], one transition per
significant action from the start state (hovering at [0, 0, -10], yaw 0). ``reference`` is a
ground-truth program.

The built-in suites are made from the CLGSCE benchmark and the Ro-SLM paper's real-world wording
(``python -m ro_slm_ros.evaluation.suites ../shared/benchmark`` rebuilds them; see
``suites/README.md`` for the attribution).
"""
from __future__ import annotations

import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

from ..codegen import program_from_transitions
from ..config import share_dir

BUILT_IN = ("basic", "advanced", "basic_real_world", "advanced_real_world")
LEVELS = ("Low", "Medium", "High", "Very High")
# Assigned from the number of actions and the reasoning each task needs (see suites/README.md).
ADVANCED_LEVELS = (
    "Low", "Low", "Medium", "Medium", "Medium", "Medium", "High", "High", "Very High", "Very High",
    "Low", "Medium", "Medium", "Medium", "Medium", "High", "Medium", "High", "Very High", "Very High",
)
# In the original AirSim runs every advanced task begins with this take-off climb from a hover; here
# aw.takeoff() while airborne does nothing (contract.TAKEOFF_WHILE_AIRBORNE), so it is dropped.
AIRSIM_TAKEOFF_ROW = [0.0, 0.0, -1.5, 0.0]


@dataclass
class Task:
    id: str
    instruction: str
    expected: list[list[float]]
    level: str | None = None
    alternatives: list[list[list[float]]] = field(default_factory=list)
    reference: str | None = None

    @staticmethod
    def from_dict(row: dict, where: str) -> "Task":
        unknown = set(row) - {"id", "instruction", "expected", "level", "alternatives", "reference"}
        if unknown or not isinstance(row.get("id"), str) or not isinstance(row.get("instruction"), str):
            raise ValueError(f"{where}: a task needs string 'id' and 'instruction' and no other keys than the schema's "
                             f"(unknown: {sorted(unknown)})")
        for sequence in [row.get("expected")] + list(row.get("alternatives") or []):
            if not isinstance(sequence, list) or not all(
                    isinstance(t, list) and len(t) == 4 and all(isinstance(v, (int, float)) for v in t) for t in sequence):
                raise ValueError(f"{where}: 'expected' and each alternative must be lists of [dx, dy, dz, dyaw]")
        return Task(row["id"], row["instruction"], [list(map(float, t)) for t in row["expected"]],
                    row.get("level"), [[list(map(float, t)) for t in alt] for alt in row.get("alternatives") or []],
                    row.get("reference"))

    def to_dict(self) -> dict:
        row = {"id": self.id, "instruction": self.instruction, "expected": self.expected, "level": self.level}
        if self.alternatives:
            row["alternatives"] = self.alternatives
        if self.reference is not None:
            row["reference"] = self.reference
        return row


def suites_dir() -> Path:
    return share_dir() / "suites"


def load_suite(name_or_path: str) -> tuple[str, list[Task]]:
    """A shipped suite by name (``suites/<name>.jsonl``: the four benchmark suites, ``dev``, the rover
    suites), or a JSONL file by path. Returns (name, tasks)."""
    shipped = suites_dir() / f"{name_or_path}.jsonl"
    named = "/" not in name_or_path and not name_or_path.endswith(".jsonl") and shipped.is_file()
    path = shipped if named else Path(name_or_path)
    if not path.is_file():
        raise FileNotFoundError(f"no suite '{name_or_path}' (shipped: "
                                f"{', '.join(sorted(p.stem for p in suites_dir().glob('*.jsonl')))})")
    tasks = [Task.from_dict(json.loads(line), f"{path}:{number}")
             for number, line in enumerate(path.read_text().splitlines(), start=1) if line.strip()]
    ids = [task.id for task in tasks]
    if len(set(ids)) != len(ids):
        raise ValueError(f"{path}: task ids are not unique")
    return (name_or_path if named else path.stem), tasks


def read_ground_truth(path: Path) -> list[list[list[float]]]:
    tasks, current = [], []
    for line in path.read_text().split("\n"):
        values = [float(v) for v in line.split()]
        if not values:
            continue
        if values == [2.0] * 5:
            tasks.append(current)
            current = []
        else:
            current.append(values[1:])
    return tasks


def build_suites(benchmark: Path) -> dict[str, list[Task]]:
    suites: dict[str, list[Task]] = {}
    for kind in ("basic", "advanced"):
        instructions = (benchmark / f"clgsce_task_sets_{kind}.txt").read_text().strip().split("\n")
        truths = read_ground_truth(benchmark / f"clgsce_ground_truth_{kind}.txt")
        real_world = [json.loads(line) for line in (benchmark / f"paper_real_world_{kind}.jsonl").read_text().splitlines()]
        if not len(instructions) == len(truths) == len(real_world):
            raise ValueError(f"{kind}: {len(instructions)} instructions, {len(truths)} ground truths, "
                             f"{len(real_world)} real-world rows")
        plain, reworded = [], []
        for index, (instruction, expected, row) in enumerate(zip(instructions, truths, real_world)):
            if kind == "advanced":
                if expected[0] != AIRSIM_TAKEOFF_ROW:
                    raise ValueError(f"advanced task {index} does not start with the AirSim take-off row")
                expected = expected[1:]
            level = ADVANCED_LEVELS[index] if kind == "advanced" else None
            reference = program_from_transitions(expected)
            plain.append(Task(f"{kind}-{index:02d}", instruction.strip(), expected, level, [], reference))
            reworded.append(Task(f"{kind}_real_world-{index:02d}", row["real_world"].strip(), expected, level, [],
                                 reference))
        suites[kind] = plain
        suites[f"{kind}_real_world"] = reworded
    return suites


def write_suites(benchmark: Path, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for name, tasks in build_suites(benchmark).items():
        (out / f"{name}.jsonl").write_text("".join(json.dumps(t.to_dict()) + "\n" for t in tasks))


if __name__ == "__main__":
    write_suites(Path(sys.argv[1]), Path(sys.argv[2]) if len(sys.argv) > 2 else suites_dir())
