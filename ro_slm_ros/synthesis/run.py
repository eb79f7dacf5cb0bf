"""``roslm synth``: plans -> verified programs -> plain and scenario wordings -> decontaminated splits."""
from __future__ import annotations

import hashlib
import json
import logging
import random
import re
import statistics
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import yaml
from tqdm import tqdm

from ..config import settings_dataclass, share_dir
from ..evaluation.suites import BUILT_IN, load_suite
from ..profiles import PROFILES
from ..prompt import chat_messages
from . import rover
from .decontamination import Decontaminator
from .language import NUMBER_WORDS, Composer, Realiser
from .programs import PROGRAM_STYLE_PROMPTS, PROGRAM_STYLES, verified_program
from .teacher import Teacher
from .tasks import MIN_ALTITUDE_M, SamplerConfig, TaskSampler, TaskSpec, plan_key

log = logging.getLogger(__name__)


@dataclass
class SynthConfig:
    plans: int = 3000
    simple_share: float = 0.5
    wordings_per_plan: int = 2
    scenarios_per_plan: int = 1
    val_fraction: float = 0.08
    keep_comments: bool = False
    ngram: int = 5
    max_containment: float = 0.5
    max_jaccard: float = 0.35
    teacher_batches: int = 0  # LLM-teacher F1 requests (needs --teacher-url)
    teacher_counts: dict[str, int] = field(default_factory=lambda: {"simple": 3, "complex": 2})
    # share of plans drawn as compositional sequences (tasks.TaskSampler.compositional); at 0 the
    # sampler draws exactly what it drew before compositional tasks existed
    compositional_share: float = 0.0
    # "blocks": one block of code per step (loops for squares, shapes and repetitions), under the
    # "compact" prompt; "moves": the same with each body-frame or vertical move one aw.move call,
    # under the "moves" prompt; "table": one literal table of steps, under the "table" prompt, that
    # the runtime completes with its fixed loop (prompt.TABLE_LOOP). Drone data only.
    program_style: str = "blocks"
    # share of compositional instructions in the terse register ("up 5, north 3, yaw right 40":
    # language.Composer); at 0 the texts are those drawn before it existed
    terse_share: float = 0.0
    # the drone wording's revision (language.Realiser): 2 mends revision 1's faults; 1 keeps the
    # texts of the datasets drawn before revision 2 existed
    wording_revision: int = 1
    # "drone" (the aw tasks above) or "rover" (synthesis/rover.py: gv tasks, drawn by ``rover``)
    profile: str = "drone"
    sampler: SamplerConfig = field(default_factory=SamplerConfig)
    rover: rover.RoverSamplerConfig = field(default_factory=rover.RoverSamplerConfig)

    @staticmethod
    def load(path: Path | None, overrides: dict[str, Any] | None = None) -> "SynthConfig":
        """Defaults, then the YAML file, then ``overrides`` (``sampler.KEY`` for sampler settings)."""
        raw = yaml.safe_load(Path(path).read_text()) if path else {}
        raw = raw or {}
        sampler_raw = raw.pop("sampler", {}) or {}
        rover_raw = raw.pop("rover", {}) or {}
        for key in ("steps", "kinds"):
            if key in rover_raw:
                rover_raw[key] = {int(k) if key == "steps" else k: v for k, v in rover_raw[key].items()}
        for key in ("distances_m", "turns_deg"):
            if key in rover_raw:
                rover_raw[key] = tuple(float(v) for v in rover_raw[key])
        for key in ("repeat_kinds", "lap_counts"):
            if key in rover_raw:
                rover_raw[key] = tuple(rover_raw[key])
        for key, value in (overrides or {}).items():
            section, _, name = key.partition(".")
            if section == "sampler" and name:
                sampler_raw[name] = value
            else:
                raw[key] = value
        if "distance_m" in sampler_raw:
            sampler_raw["distance_m"] = tuple(sampler_raw["distance_m"])
        if "diagonal_angles_deg" in sampler_raw:
            sampler_raw["diagonal_angles_deg"] = tuple(sampler_raw["diagonal_angles_deg"])
        if "simple_actions" in sampler_raw:
            sampler_raw["simple_actions"] = {int(k): v for k, v in sampler_raw["simple_actions"].items()}
        if "composition_steps" in sampler_raw:
            sampler_raw["composition_steps"] = {int(k): v for k, v in sampler_raw["composition_steps"].items()}
        for key in ("composition_heading_rules", "slant_angles_deg", "zigzag_angles_deg", "polygon_sides",
                    "repeat_times", "altitude_m"):
            if key in sampler_raw:
                sampler_raw[key] = tuple(sampler_raw[key])
        sampler = settings_dataclass(SamplerConfig, sampler_raw, "synthesis sampler")
        rover_sampler = settings_dataclass(rover.RoverSamplerConfig, rover_raw, "rover sampler")
        config = settings_dataclass(SynthConfig, {**raw, "sampler": sampler, "rover": rover_sampler}, "synthesis")
        if config.profile not in ("drone", "rover"):
            raise ValueError(f"unknown profile {config.profile!r}; synthesis knows 'drone' and 'rover'")
        if config.program_style not in PROGRAM_STYLES:
            raise ValueError(f"unknown program_style {config.program_style!r}; styles are {', '.join(PROGRAM_STYLES)}")
        if config.profile == "rover" and config.program_style != "blocks":
            raise ValueError("the rover's programs have one style: program_style must stay 'blocks'")
        return config

    def prompt_style(self) -> str:
        """The prompt style the pairs are written under (their system message)."""
        return PROFILES[self.profile].tuned_prompt if self.profile == "rover" else PROGRAM_STYLE_PROMPTS[self.program_style]


def benchmark_instructions() -> dict[str, str]:
    return {task.id: task.instruction for name in BUILT_IN for task in load_suite(name)[1]}


def dev_suite_paths(profile: str = "drone") -> dict[str, Path]:
    """The held-out sets that training data is decontaminated against, besides the drone benchmark:
    the project's dev suite and the independent operator dev set (``../shared/devset``); for rover data
    also the rover benchmark and dev suites."""
    root = share_dir()
    paths = {"dev_suite": root / "suites" / "dev.jsonl",
             "operator_devset": root.parent / "shared" / "devset" / "operator_dev.jsonl"}
    if profile == "rover":
        paths.update({name: root / "suites" / f"{name}.jsonl" for name in ("rover_basic", "rover_advanced", "rover_dev")})
    return paths


def held_out_instructions(profile: str = "drone") -> dict[str, dict[str, str]]:
    """Instructions no training pair may resemble, by source: the four benchmark suites, then each dev set
    that exists (an absent one is skipped with a logged note)."""
    sources = {"benchmark": benchmark_instructions()}
    for name, path in dev_suite_paths(profile).items():
        if not path.is_file():
            log.warning("decontamination: %s not found at %s; skipped", name, path)
            continue
        sources[name] = {task.id: task.instruction for task in load_suite(str(path))[1]}
    return sources


def decontamination_instructions() -> dict[str, str]:
    """id -> instruction over every held-out source (benchmark suites, dev suite, operator dev set)."""
    return {key: text for source in held_out_instructions().values() for key, text in source.items()}


def is_val(key: str, fraction: float) -> bool:
    digest = hashlib.sha256(key.encode()).digest()
    return int.from_bytes(digest[:8], "big") / 2 ** 64 < fraction


def sample_plans(config: SynthConfig, rng: random.Random) -> tuple[dict[str, list[TaskSpec]], Counter]:
    """Distinct plans (by expected transitions), each with the specs that produced it."""
    sampler = TaskSampler(config.sampler, rng) if config.profile == "drone" else rover.RoverSampler(config.rover, rng)
    plans: dict[str, list[TaskSpec]] = {}
    rejected: Counter = Counter()
    with tqdm(total=config.plans, desc="plans", unit="plan") as progress:
        attempts = 0
        while len(plans) < config.plans and attempts < config.plans * 50:
            attempts += 1
            if config.profile == "rover":
                spec = sampler.draw()
                reason = spec.rejection()
                if reason:
                    rejected[reason] += 1
                    continue
            elif config.compositional_share and rng.random() < config.compositional_share:
                spec = sampler.compositional()
            else:
                spec = sampler.simple() if rng.random() < config.simple_share else sampler.square_task()
            if config.profile == "drone" and spec.lowest_altitude_m() < MIN_ALTITUDE_M:
                rejected["below minimum altitude"] += 1
                continue
            key = spec.plan_key()
            if key in plans:
                if len(plans[key]) < 2 and spec not in plans[key]:
                    plans[key].append(spec)
                continue
            plans[key] = [spec]
            progress.update(1)
    return plans, rejected


@dataclass
class Admission:
    """Deduplication and decontamination of instructions, with the figures stats.json reports."""
    decontaminator: Decontaminator
    sources: dict[str, int] = field(default_factory=dict)  # held-out source -> instructions it holds
    seen: set[str] = field(default_factory=set)
    excluded: Counter = field(default_factory=Counter)
    kept: list[tuple[float, float]] = field(default_factory=list)
    examples: list[dict] = field(default_factory=list)

    def admit(self, instruction: str) -> bool:
        if instruction in self.seen:
            self.excluded["duplicate wording"] += 1
            return False
        self.seen.add(instruction)
        overlap = self.decontaminator.worst_overlap(instruction)
        reason = self.decontaminator.contaminated(overlap)
        if reason:
            self.excluded[reason] += 1
            if len(self.examples) < 20:
                self.examples.append({"instruction": instruction, "benchmark_id": overlap.benchmark_id,
                                      "containment": round(overlap.containment, 3),
                                      "jaccard": round(overlap.jaccard, 3), "reason": reason})
            return False
        self.kept.append((overlap.containment, overlap.jaccard))
        return True


def chat_row(instruction: str, code: str, meta: dict, prompt_style: str = "compact") -> dict:
    system = chat_messages("", prompt_style)[0]
    return {"messages": [system, {"role": "user", "content": instruction}, {"role": "assistant", "content": code}],
            "meta": meta}


def synthesize(config: SynthConfig, out: Path, seed: int, tokenizer=None, teacher: Teacher | None = None) -> dict:
    if teacher is not None and (config.profile != "drone" or config.program_style != "blocks"):
        raise ValueError("the LLM teacher writes and verifies whole drone programs only: "
                         "use it with profile: drone and program_style: blocks")
    rng = random.Random(seed)
    plans, rejected = sample_plans(config, rng)
    realiser = Realiser(rng, config.wording_revision)
    # the same random stream; used for compositional specs only
    composer = Composer(rng, config.terse_share, config.wording_revision)
    rover_wording = rover.RoverWording(rng, config.wording_revision, config.terse_share)
    held_out = held_out_instructions(config.profile)
    admission = Admission(Decontaminator({k: t for source in held_out.values() for k, t in source.items()},
                                         config.ngram, config.max_containment, config.max_jaccard),
                          {name: len(source) for name, source in held_out.items()})
    rows: dict[str, list[dict]] = {"train": [], "val": []}
    verification_failures: list[dict] = []
    for plan_id, (key, specs) in enumerate(tqdm(plans.items(), desc="pairs", unit="plan")):
        split = "val" if is_val(key, config.val_fraction) else "train"
        for spec in specs:
            code, verification = rover.verified_program(spec) if config.profile == "rover" else \
                verified_program(spec, config.keep_comments, config.program_style)
            if not verification.ok:
                verification_failures.append({"plan": key, "family": spec.family, "reason": verification.reason})
                continue
            if config.profile == "rover":
                wordings = [("plain", *rover_wording.instruction(spec)) for _ in range(config.wordings_per_plan)]
                wordings += [("augmented", *rover_wording.scenario(spec)) for _ in range(config.scenarios_per_plan)]
            elif spec.family == "compositional":
                wordings = [("plain", *composer.instruction(spec)) for _ in range(config.wordings_per_plan)]
                wordings += [("augmented", *composer.scenario(spec)) for _ in range(config.scenarios_per_plan)]
            else:
                wordings = [("plain", realiser.instruction(spec), None, ()) for _ in range(config.wordings_per_plan)]
                wordings += [("augmented", realiser.scenario(spec), None, ()) for _ in range(config.scenarios_per_plan)]
            for source, instruction, form, tags in wordings:
                if admission.admit(instruction):
                    meta = {"family": spec.family, "complexity": spec.complexity, "wording": source,
                            "plan": spec.transitions, "plan_id": plan_id, "seed": seed}
                    if form is not None:  # compositional rows name their wording form and what they contain
                        meta["form"] = form
                        meta["forms"] = sorted(set(spec.forms) | set(tags))
                    rows[split].append(chat_row(instruction, code, meta, config.prompt_style()))
    teacher_stats = _teach(teacher, config, rows, admission, rng, seed, len(plans)) if teacher else None
    out.mkdir(parents=True, exist_ok=True)
    for split, items in rows.items():
        with open(out / f"{split}.jsonl", "w") as handle:
            for item in items:
                handle.write(json.dumps(item) + "\n")
    stats = {
        "seed": seed,
        "config": asdict(config),
        "plans": len(plans),
        "plans_rejected": dict(rejected),
        "pairs": {split: len(items) for split, items in rows.items()},
        "val_plans_in_train": len({plan_key(r["meta"]["plan"]) for r in rows["train"]}
                                  & {plan_key(r["meta"]["plan"]) for r in rows["val"]}),
        "by_family": {s: dict(Counter(r["meta"]["family"] for r in items)) for s, items in rows.items()},
        "by_complexity": {s: dict(Counter(r["meta"]["complexity"] for r in items)) for s, items in rows.items()},
        "by_wording": {s: dict(Counter(r["meta"]["wording"] for r in items)) for s, items in rows.items()},
        "verification": {"checked": sum(len(s) for s in plans.values()),
                         "failed": len(verification_failures), "failures": verification_failures[:20]},
        "decontamination": _overlap_stats(admission),
        "templates": template_stats(rows["train"] + rows["val"]),
        "sha256": {split: hashlib.sha256((out / f"{split}.jsonl").read_bytes()).hexdigest() for split in rows},
    }
    if teacher_stats is not None:
        stats["teacher"] = teacher_stats
    if tokenizer is not None:
        stats["tokens"] = {split: _token_stats(items, tokenizer) for split, items in rows.items()}
    (out / "stats.json").write_text(json.dumps(stats, indent=2) + "\n")
    return stats


def _teach(teacher: Teacher, config: SynthConfig, rows: dict[str, list[dict]], admission: Admission,
           rng: random.Random, seed: int, first_plan_id: int) -> dict:
    pool = [r["messages"][1]["content"] for r in rows["train"] if r["meta"]["wording"] == "plain"]
    proposed = accepted = 0
    for _ in tqdm(range(config.teacher_batches), desc="teacher", unit="batch"):
        for instruction in teacher.instructions(config.teacher_counts, pool, rng):
            proposed += 1
            if not admission.admit(instruction):
                continue
            result = teacher.program(instruction)
            if result is None:
                continue
            code, plan = result
            split = "val" if is_val(plan_key(plan), config.val_fraction) else "train"
            meta = {"family": "teacher", "complexity": "teacher", "plan": plan,
                    "plan_id": first_plan_id + accepted, "seed": seed}
            rows[split].append(chat_row(instruction, code, {**meta, "wording": "teacher"}))
            accepted += 1
            rewrite = teacher.augment(instruction)
            if rewrite and admission.admit(rewrite):
                rows[split].append(chat_row(rewrite, code, {**meta, "wording": "teacher-augmented"}))
                accepted += 1
    return {"batches": config.teacher_batches, "instructions_proposed": proposed, "pairs_accepted": accepted,
            **teacher.stats()}


_MASKS = [(re.compile(r"\d+(\.\d+)?"), "#"),
          (re.compile(r"\b(" + "|".join(sorted(set(NUMBER_WORDS.values()), key=len, reverse=True)) + r")\b"), "#"),
          (re.compile(r"(?<=#)( ?-?(m|meters?|metres?|degrees?|deg|°))"), " U"),
          (re.compile(r"\b(north|south|east|west|forwards?|backwards?|back|ahead|left|right|up|upwards?|down|"
                      r"downward|clockwise|counterclockwise|counter-clockwise|anticlockwise)\b"), "D")]


def wording_skeleton(text: str) -> str:
    """An instruction with numbers, units and directions masked: the template it was written from,
    for rows whose realiser records none (the sentence-template families)."""
    skeleton = text.lower()
    for pattern, mask in _MASKS:
        skeleton = pattern.sub(mask, skeleton)
    return skeleton


def template_stats(rows: list[dict]) -> dict:
    """How much of the data its most common templates cover. A compositional row's template is its
    recorded form id (wrapper, ordering form and each clause's template); any other row's is its
    wording skeleton."""
    if not rows:
        return {"max_template_share": 0.0}
    forms = Counter(r["meta"].get("form") or "skeleton:" + wording_skeleton(r["messages"][1]["content"]) for r in rows)
    skeletons = Counter(wording_skeleton(r["messages"][1]["content"]) for r in rows)
    composed = [r["meta"] for r in rows if "form" in r["meta"]]
    out = {"rows": len(rows), "distinct_templates": len(forms),
           "max_template_share": round(forms.most_common(1)[0][1] / len(rows), 4),
           "most_common": [[form, round(count / len(rows), 4)] for form, count in forms.most_common(5)],
           # the same measure for every row, recorded form or not: the share of the commonest skeleton
           "max_skeleton_share": round(skeletons.most_common(1)[0][1] / len(rows), 4),
           "compositional_rows": len(composed)}
    if composed:
        orders = Counter(m["form"].split("/")[-2] for m in composed)
        clauses = Counter(c for m in composed for c in m["form"].split("/")[-1].split("+"))
        out.update({
            "max_ordering_form_share": round(orders.most_common(1)[0][1] / len(composed), 4),
            "max_clause_template_share": round(clauses.most_common(1)[0][1] / sum(clauses.values()), 4),
            "forms": dict(sorted(Counter(f for m in composed for f in m["forms"]).items()))})
    return out


def _overlap_stats(admission: Admission) -> dict:
    decontaminator = admission.decontaminator
    containment = sorted(c for c, _ in admission.kept) or [0.0]
    jaccard = sorted(j for _, j in admission.kept) or [0.0]
    return {
        "benchmark_instructions": admission.sources.get("benchmark", len(decontaminator.benchmark)),
        "held_out_instructions": dict(admission.sources) or {"benchmark": len(decontaminator.benchmark)},
        "ngram": decontaminator.n,
        "thresholds": {"containment": decontaminator.max_containment, "jaccard": decontaminator.max_jaccard},
        "excluded": dict(admission.excluded),
        "kept_containment": {"mean": round(statistics.fmean(containment), 4),
                             "p99": containment[int(0.99 * (len(containment) - 1))], "max": containment[-1]},
        "kept_jaccard": {"mean": round(statistics.fmean(jaccard), 4),
                         "p99": jaccard[int(0.99 * (len(jaccard) - 1))], "max": jaccard[-1]},
        "excluded_examples": admission.examples,
    }


def _token_stats(items: list[dict], tokenizer) -> dict:
    def summary(values: list[int]) -> dict:
        if not values:
            return {}
        values = sorted(values)
        return {"mean": round(statistics.fmean(values), 1), "p50": values[len(values) // 2],
                "p95": values[int(0.95 * (len(values) - 1))], "max": values[-1], "total": sum(values)}

    instruction = [len(tokenizer(r["messages"][1]["content"])) for r in items]
    code = [len(tokenizer(r["messages"][2]["content"])) for r in items]
    return {"instruction": summary(instruction), "code": summary(code)}


def base_tokenizer(model_path: Path):
    """Token counter in the base model's own vocabulary (llama.cpp, vocabulary only)."""
    from llama_cpp import Llama

    llm = Llama(model_path=str(model_path), vocab_only=True, verbose=False)
    return lambda text: llm.tokenize(text.encode(), add_bos=False, special=False)
