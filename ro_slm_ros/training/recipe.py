"""``roslm recipe``: the whole curriculum from this commit's code, in one resumable command.

A recipe file (``config/recipe.yaml``) lists stages. Each stage synthesises its dataset (a synthesis
config and seed), trains on it (a training config plus the stage's own settings), and may start from
an earlier stage's adapter; an ``export`` step turns the chosen adapter (or the mean of several) into
the GGUF LoRA that roslm_node loads and checks it against the HF model. Everything lands under one
folder::

    OUT/data/<synth config>-s<seed>/   train.jsonl, val.jsonl, stats.json (with the sha256 hashes)
    OUT/<stage>/                       the training run (checkpoints/, adapter/, loss.png, summary.json)
    OUT/export/model.lora.gguf         and model.lora.export.json
    OUT/recipe.json                    commit, command, datasets and their hashes, stages, export

A rerun with the same OUT skips what is finished (a dataset with its stats.json, a stage with its
summary.json, an export with its report) and resumes an interrupted stage from its newest
checkpoint. A finished stage whose settings no longer match the recipe is an error, not silently
reused: remove its folder, or use another OUT.
"""
from __future__ import annotations

import json
import re
import subprocess
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from .. import config as params_config
from ..profiles import PROFILES
from .common import config_digest, is_hf_base, load_config, setting

STAGE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


@dataclass
class SynthStep:
    config: str = setting("config/synth.yaml", "synthesis YAML (roslm synth --config)")
    seed: int = setting(0, "synthesis seed")
    plans: int = setting(0, "distinct plans (0: the config's)")
    program_style: str = setting("", "the programs' style, blocks, moves or table (empty: the config's)")

    def settings(self):
        """The SynthConfig this step synthesises with."""
        from ..synthesis.run import SynthConfig

        overrides = {"plans": self.plans} if self.plans else {}
        if self.program_style:
            overrides["program_style"] = self.program_style
        return SynthConfig.load(Path(self.config), overrides)


@dataclass
class Stage:
    name: str = setting("", "folder name under OUT, and how later stages and export refer to it")
    kind: str = setting("sft", "sft or grpo")
    synth: dict = setting({}, "the stage's dataset: SynthStep settings (config, seed, plans, program_style)")
    train: str = setting("config/train_sft.yaml", "base training config of the stage")
    init_from: str = setting("", "an earlier stage whose adapter this stage continues (empty: a fresh LoRA)")
    set: dict = setting({}, "settings over the training config, as with --set")


@dataclass
class ExportStep:
    adapters: list[str] = setting([], "stages whose adapters are exported (several: their exact mean)")
    weights: list[float] = setting([], "one weight per adapter (empty: equal)")
    rank: int = setting(0, "re-factor the exported change to this rank by truncated SVD (0: keep the rank)")
    merge: str = setting("", "also write a merged GGUF of this type: f16, q8_0 or q4_k_m (empty: none)")
    out: str = setting("model.lora.gguf", "file name under OUT/export")


@dataclass
class Recipe:
    base: str = setting("", "every stage's base (SFTConfig.base); export wants a GGUF base")
    prompt_style: str = setting("compact", "every stage's prompt style, and export's check")
    profile: str = setting("drone", "the robot the programs are for: export checks them on its shadow vehicle")
    stages: list[dict] = setting([], "the stages, in order (Stage settings)")
    export: dict = setting({}, "the export step (ExportStep settings); empty: no export")


@dataclass
class Plan:
    """A recipe resolved against OUT: each stage with its dataset folder and training config."""
    recipe: Recipe
    out: Path
    stages: list[tuple[Stage, SynthStep, Path, Any]] = field(default_factory=list)
    export: ExportStep | None = None


def load_recipe(path: Path) -> Recipe:
    recipe = load_config(Recipe, path)
    if not recipe.stages:
        raise ValueError(f"{path}: a recipe needs at least one stage")
    if recipe.profile not in PROFILES or recipe.prompt_style not in PROFILES[recipe.profile].prompts:
        raise ValueError(f"{path}: profile {recipe.profile!r} with prompt_style {recipe.prompt_style!r}: "
                         f"profiles {tuple(PROFILES)}, each with its own prompt styles")
    return recipe


def dataset_dir(out: Path, synth: SynthStep) -> Path:
    name = f"{Path(synth.config).stem}-s{synth.seed}" + (f"-p{synth.plans}" if synth.plans else "") + \
        (f"-{synth.program_style}" if synth.program_style else "")
    return out / "data" / name


def resolve(recipe: Recipe, out: Path) -> Plan:
    """Every stage's settings checked and resolved before anything runs (a typo fails in a second, not
    after an hour of training)."""
    from .grpo import GRPOConfig
    from .sft import SFTConfig

    plan = Plan(recipe, out)
    names: list[str] = []
    for raw in recipe.stages:
        stage = load_config(Stage, None, raw)
        if not STAGE_NAME.match(stage.name) or stage.name in names or stage.name in ("data", "export"):
            raise ValueError(f"stage name {stage.name!r}: unique, letters, digits, '_', '-', '.', "
                             f"and not 'data' or 'export'")
        if stage.init_from and stage.init_from not in names:
            raise ValueError(f"stage {stage.name}: init_from {stage.init_from!r} is not an earlier stage")
        if stage.kind == "grpo" and not stage.init_from:
            raise ValueError(f"stage {stage.name}: a grpo stage starts from an earlier stage (init_from)")
        synth = load_config(SynthStep, None, stage.synth)
        synth_config = synth.settings()
        if synth_config.profile != recipe.profile:
            raise ValueError(f"stage {stage.name}: {synth.config} synthesises {synth_config.profile} programs, "
                             f"the recipe is for the {recipe.profile}")
        if synth_config.prompt_style() != recipe.prompt_style:
            raise ValueError(f"stage {stage.name}: its pairs are written under prompt style "
                             f"{synth_config.prompt_style()!r}, the recipe trains {recipe.prompt_style!r}")
        if stage.kind == "grpo" and recipe.profile != "drone":
            raise ValueError(f"stage {stage.name}: the GRPO execution reward scores drone programs only")
        data = dataset_dir(out, synth)
        run = {"dataset": str(data), "out": str(out / stage.name), "base": recipe.base,
               "prompt_style": recipe.prompt_style}
        if stage.kind == "sft":
            if stage.init_from:
                run["init_adapter"] = str(out / stage.init_from / "adapter")
            config = load_config(SFTConfig, Path(stage.train), {**stage.set, **run})
        elif stage.kind == "grpo":
            run["adapter"] = str(out / stage.init_from / "adapter")
            config = load_config(GRPOConfig, Path(stage.train), {**stage.set, **run})
        else:
            raise ValueError(f"stage {stage.name}: kind {stage.kind!r}, use sft or grpo")
        names.append(stage.name)
        plan.stages.append((stage, synth, data, config))
    if recipe.export:
        export = load_config(ExportStep, None, recipe.export)
        unknown = [name for name in export.adapters if name not in names]
        if not export.adapters or unknown:
            raise ValueError(f"export: adapters {export.adapters} must name stages of the recipe")
        if export.weights and len(export.weights) != len(export.adapters):
            raise ValueError("export: one weight per adapter")
        if export.merge not in ("", "f16", "q8_0", "q4_k_m"):
            raise ValueError(f"export: merge {export.merge!r}, use f16, q8_0 or q4_k_m")
        if is_hf_base(recipe.base):
            raise ValueError("export wants a GGUF base (llama.cpp runs it); leave export empty for an HF base")
        plan.export = export
    return plan


def git_state() -> dict:
    """The commit the recipe ran from, and whether the work tree had changes."""
    root = params_config.share_dir()
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True,
                                check=True).stdout.strip()
        dirty = bool(subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                                    capture_output=True, text=True, check=True).stdout.strip())
    except (OSError, subprocess.CalledProcessError):
        return {"commit": None, "dirty": None}
    return {"commit": commit, "dirty": dirty}


class Log:
    """Progress lines between the trainers' own progress bars."""

    def __init__(self, total: int):
        self.total = total
        self.started = time.monotonic()

    def __call__(self, index: int, name: str, message: str) -> None:
        minutes = (time.monotonic() - self.started) / 60
        print(f"[recipe {minutes:6.1f} min] {index}/{self.total} {name}: {message}", flush=True)


def synthesize_once(synth: SynthStep, data: Path, git: dict) -> dict:
    """The dataset, synthesised unless its stats.json says it is there; returns its stats."""
    from ..synthesis.run import base_tokenizer, synthesize
    from .common import base_gguf

    stats_file = data / "stats.json"
    config = synth.settings()
    if stats_file.is_file():
        stats = json.loads(stats_file.read_text())
        if stats.get("config") != json.loads(json.dumps(asdict(config))) or stats.get("seed") != synth.seed:
            raise ValueError(f"{data} was synthesised with other settings than {synth.config} seed {synth.seed}; "
                             f"remove it or use another --out")
        return stats
    marker = {"synth": asdict(synth), **git}
    stats = synthesize(config, data, synth.seed, base_tokenizer(base_gguf("")))
    (data / "recipe_dataset.json").write_text(json.dumps(marker, indent=2) + "\n")
    return stats


def stage_done(config, out: Path) -> dict | None:
    """The stage's summary if it finished with these settings; an error if it ran with others."""
    saved = out / "roslm_config.json"
    if saved.is_file() and json.loads(saved.read_text())["digest"] != config_digest(config):
        raise ValueError(f"{out} was trained with other settings than the recipe now gives; "
                         f"remove it or use another --out")
    summary = out / "summary.json"
    if summary.is_file() and (out / "adapter" / "adapter_model.safetensors").is_file():
        return json.loads(summary.read_text())
    return None


def run(recipe_path: Path, out: Path, callbacks: list | None = None) -> dict:
    """Run (or resume) the recipe into ``out``; returns the manifest written to ``out/recipe.json``."""
    from accelerate import PartialState

    recipe = load_recipe(recipe_path)
    plan = resolve(recipe, out)
    state = PartialState()  # under accelerate launch: synthesis and export on the main process only
    git = git_state()
    manifest_file = out / "recipe.json"
    previous = json.loads(manifest_file.read_text()) if manifest_file.is_file() else {}
    manifest: dict[str, Any] = {
        "recipe_file": str(recipe_path), "recipe": asdict(recipe),
        "command": f"roslm recipe {recipe_path} --out {out}",
        **git, "earlier_runs": previous.get("earlier_runs", []) + ([{k: previous.get(k) for k in ("commit", "dirty")}]
                                                                  if previous else []),
        "datasets": {}, "dataset_sha256": {}, "stages": [], "export": None}
    if git["dirty"]:
        print("[recipe] warning: the work tree has uncommitted changes; recipe.json records the commit only",
              flush=True)
    log = Log(len(plan.stages) + (1 if plan.export else 0))

    def save_manifest() -> None:
        if state.is_main_process:
            out.mkdir(parents=True, exist_ok=True)
            manifest_file.write_text(json.dumps(manifest, indent=2) + "\n")

    for index, (stage, synth, data, config) in enumerate(plan.stages, start=1):
        with state.main_process_first():
            if state.is_main_process:
                reused = (data / "stats.json").is_file()
                log(index, stage.name, f"dataset {data.name} ({'reused' if reused else 'synthesising'})")
                stats = synthesize_once(synth, data, git)
            else:
                stats = json.loads((data / "stats.json").read_text())
        built = data / "recipe_dataset.json"
        manifest["datasets"][data.name] = {
            "path": str(data), "synth_config": synth.config, "seed": synth.seed, "plans": stats.get("plans"),
            "program_style": stats.get("config", {}).get("program_style", "blocks"),
            "pairs": stats.get("pairs"), "sha256": stats.get("sha256"),
            "built_at_commit": json.loads(built.read_text()).get("commit") if built.is_file() else None}
        manifest["dataset_sha256"] = {name: (d["sha256"] or {}).get("train") for name, d in manifest["datasets"].items()}
        done = stage_done(config, Path(config.out))
        if done is None:
            log(index, stage.name, f"training ({stage.kind}, {config_steps(config, data)} steps) -> {config.out}")
            started = time.monotonic()
            train_stage(stage.kind, config, callbacks)
            done = json.loads((Path(config.out) / "summary.json").read_text())
            log(index, stage.name, f"done in {(time.monotonic() - started) / 60:.1f} min, "
                                   f"{done.get('steps')} steps")
        else:
            log(index, stage.name, f"finished earlier ({done.get('steps')} steps), skipped")
        manifest["stages"].append({"name": stage.name, "kind": stage.kind, "dataset": data.name,
                                   "init_from": stage.init_from or None, "config": asdict(config),
                                   "config_digest": config_digest(config), "summary": done})
        save_manifest()
    if plan.export is not None:
        manifest["export"] = export_once(plan, log) if state.is_main_process else None
        save_manifest()
    state.wait_for_everyone()
    return manifest


def config_steps(config, data: Path) -> int | str:
    """Optimiser steps a stage will take (for the progress line)."""
    if hasattr(config, "steps"):
        return config.steps
    if config.max_steps:
        return config.max_steps
    pairs = sum(1 for _ in open(data / "train.jsonl"))
    if config.max_train_examples:
        pairs = min(pairs, config.max_train_examples)
    per_step = config.batch_size * config.grad_accum
    return f"about {max(1, int(-(-pairs // per_step) * config.epochs))}"


def train_stage(kind: str, config, callbacks: list | None) -> None:
    if kind == "sft":
        from .sft import train
    else:
        from .grpo import train
    train(config, callbacks)


def export_once(plan: Plan, log: Log) -> dict:
    from ..cli import EXPORT_CHECK_INSTRUCTIONS
    from .export import average_adapters, export, truncate_adapter

    step, out = plan.export, plan.out / "export"
    target = out / step.out
    report_file = target.with_suffix(".export.json")
    adapters = [plan.out / name / "adapter" for name in step.adapters]
    weights = step.weights or [1.0] * len(adapters)
    settings = {"export": asdict(step), "adapter_digests": [
        json.loads((a / "roslm_config.json").read_text())["digest"] if (a / "roslm_config.json").is_file() else None
        for a in adapters]}
    index = len(plan.stages) + 1
    if report_file.is_file() and (out / "settings.json").is_file() \
            and json.loads((out / "settings.json").read_text()) == settings:
        log(index, "export", f"finished earlier: {target}, skipped")
        return summarise_export(json.loads(report_file.read_text()), target)
    log(index, "export", f"{' + '.join(step.adapters)} -> {target}")
    adapter, sources = adapters[0], None
    if len(adapters) > 1:
        adapter = average_adapters(adapters, weights, out / "mean_adapter")
        sources = {"adapters": [str(a) for a in adapters], "weights": weights}
    if step.rank:
        adapter = truncate_adapter(adapter, step.rank, out / "truncated_adapter")
        sources = dict(sources or {"adapters": [str(a) for a in adapters]}, rank=step.rank)
    report = export(adapter, plan.recipe.base, target, step.merge or None,
                    list(EXPORT_CHECK_INSTRUCTIONS[plan.recipe.profile]), plan.recipe.prompt_style, sources,
                    profile=PROFILES[plan.recipe.profile])
    (out / "settings.json").write_text(json.dumps(settings, indent=2) + "\n")
    summary = summarise_export(report, target)
    log(index, "export", f"done: {summary['check_adapter']}")
    return summary


def summarise_export(report: dict, target: Path) -> dict:
    check = report["check_adapter"]
    return {"adapter": str(target), "merged": report.get("merged"), "averaged_from": report.get("averaged_from"),
            "check_adapter": f"{check['identical']}/{check['n']} identical programs, "
                             f"{check['same_actions']}/{check['n']} with the same actions as the HF model"}


def describe(recipe_path: Path) -> str:
    """The recipe's stages, one line each (``roslm recipe --dry-run``)."""
    plan = resolve(load_recipe(recipe_path), Path("OUT"))
    lines = []
    for stage, synth, data, config in plan.stages:
        size = (f"{config.steps} steps" if hasattr(config, "steps") else
                f"{config.max_train_examples or 'all'} pairs x {config.epochs:g} epochs, batch "
                f"{config.batch_size * config.grad_accum}, lr {config.learning_rate:g}")
        lines.append(f"{stage.name}: {stage.kind} on {synth.config} seed {synth.seed}"
                     f"{' from ' + stage.init_from if stage.init_from else ''}: {size}")
    if plan.export:
        lines.append(f"export: {' + '.join(plan.export.adapters)} -> export/{plan.export.out}")
    return "\n".join(lines)

