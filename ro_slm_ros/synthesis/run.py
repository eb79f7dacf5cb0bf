"""``roslm synth``: plans -> verified programs -> plain and scenario wordings -> decontaminated splits."""
from __future__ import annotations

import hashlib
import json
import random
import statistics
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path

import yaml
from tqdm import tqdm

from ..config import settings_dataclass
from ..evaluation.suites import BUILT_IN, load_suite
from ..prompt import chat_messages
from .decontamination import Decontaminator
from .language import Realiser
from .programs import verified_program
from .teacher import Teacher
from .tasks import MIN_ALTITUDE_M, SamplerConfig, TaskSampler, TaskSpec, plan_key

PROMPT_STYLE = "compact"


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
    sampler: SamplerConfig = field(default_factory=SamplerConfig)

    @staticmethod
    def load(path: Path | None) -> "SynthConfig":
        raw = yaml.safe_load(Path(path).read_text()) if path else {}
        raw = raw or {}
        sampler_raw = raw.pop("sampler", {}) or {}
        if "distance_m" in sampler_raw:
            sampler_raw["distance_m"] = tuple(sampler_raw["distance_m"])
        if "diagonal_angles_deg" in sampler_raw:
            sampler_raw["diagonal_angles_deg"] = tuple(sampler_raw["diagonal_angles_deg"])
        if "simple_actions" in sampler_raw:
            sampler_raw["simple_actions"] = {int(k): v for k, v in sampler_raw["simple_actions"].items()}
        sampler = settings_dataclass(SamplerConfig, sampler_raw, "synthesis sampler")
        return settings_dataclass(SynthConfig, {**raw, "sampler": sampler}, "synthesis")


def benchmark_instructions() -> dict[str, str]:
    return {task.id: task.instruction for name in BUILT_IN for task in load_suite(name)[1]}


def is_val(key: str, fraction: float) -> bool:
    digest = hashlib.sha256(key.encode()).digest()
    return int.from_bytes(digest[:8], "big") / 2 ** 64 < fraction


def sample_plans(config: SynthConfig, rng: random.Random) -> tuple[dict[str, list[TaskSpec]], Counter]:
    """Distinct plans (by expected transitions), each with the specs that produced it."""
    sampler = TaskSampler(config.sampler, rng)
    plans: dict[str, list[TaskSpec]] = {}
    rejected: Counter = Counter()
    with tqdm(total=config.plans, desc="plans", unit="plan") as progress:
        attempts = 0
        while len(plans) < config.plans and attempts < config.plans * 50:
            attempts += 1
            spec = sampler.simple() if rng.random() < config.simple_share else sampler.square_task()
            if spec.lowest_altitude_m() < MIN_ALTITUDE_M:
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


def chat_row(instruction: str, code: str, meta: dict) -> dict:
    system = chat_messages("", PROMPT_STYLE)[0]
    return {"messages": [system, {"role": "user", "content": instruction}, {"role": "assistant", "content": code}],
            "meta": meta}


def synthesize(config: SynthConfig, out: Path, seed: int, tokenizer=None, teacher: Teacher | None = None) -> dict:
    rng = random.Random(seed)
    plans, rejected = sample_plans(config, rng)
    realiser = Realiser(rng)
    admission = Admission(Decontaminator(benchmark_instructions(), config.ngram, config.max_containment,
                                         config.max_jaccard))
    rows: dict[str, list[dict]] = {"train": [], "val": []}
    verification_failures: list[dict] = []
    for plan_id, (key, specs) in enumerate(tqdm(plans.items(), desc="pairs", unit="plan")):
        split = "val" if is_val(key, config.val_fraction) else "train"
        for spec in specs:
            code, verification = verified_program(spec, config.keep_comments)
            if not verification.ok:
                verification_failures.append({"plan": key, "family": spec.family, "reason": verification.reason})
                continue
            wordings = [("plain", realiser.instruction(spec)) for _ in range(config.wordings_per_plan)]
            wordings += [("augmented", realiser.scenario(spec)) for _ in range(config.scenarios_per_plan)]
            for source, instruction in wordings:
                if admission.admit(instruction):
                    rows[split].append(chat_row(instruction, code, {
                        "family": spec.family, "complexity": spec.complexity, "wording": source,
                        "plan": spec.transitions, "plan_id": plan_id, "seed": seed}))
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


def _overlap_stats(admission: Admission) -> dict:
    decontaminator = admission.decontaminator
    containment = sorted(c for c, _ in admission.kept) or [0.0]
    jaccard = sorted(j for _, j in admission.kept) or [0.0]
    return {
        "benchmark_instructions": len(decontaminator.benchmark),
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
