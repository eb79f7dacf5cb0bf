"""Speed of the node's model against what llama.cpp does on this CPU, in one process and one run.

    .venv/bin/python scripts/bench_speed.py [--n 12] [--threads 2] [--merge-type q8_0] [--json speed.json]

Configurations: ``raw`` (the base GGUF with no adapter and no sampling, replaying the tokens the
node configurations wrote: each generation's prompt in one batch, then its completion one token per
decode call, as generation does, so that it measures llama.cpp's decode alone on the same tokens at
the same context positions), ``raw-merged`` (the same on the merged GGUF that ``merged`` runs: what
its weight type costs llama.cpp, apart from anything the node does), ``merged`` (the node's
default: the adapter merged into the base, as Q8_0 or ``--merge-type``), ``adapter`` (base +
adapter at run time, ``model.merge_adapter: false``), ``lookup`` (the merged model drafting
``--lookup-tokens`` tokens by prompt lookup, ``model.prompt_lookup_tokens``) and ``grammar`` (the
merged model decoding under the program grammar, ``model.grammar``). Each configuration is loaded in
turn, for its load time (for the merged ones, hashing the base and the adapter to find the cached
merge included) and its peak RSS (the process's RSS before any model, plus the rise of its peak
while this one loads and decodes once, untimed; for a node configuration that is one program, which
also puts the system prompt in the KV cache, as in a running node). Then each of the first N basic
and advanced tasks runs on every node configuration, in an order that rotates from task to task,
and right after them each raw row replays what they wrote for that task (in an order that rotates
too), so that a busy machine slows all of them alike. Each node configuration's decode rate is
set against the raw rows' rate on its own tokens. A task's time is the node's time to a verified
program: ``correction.choose`` with the node's settings (generation, pre-flight, the consistency
check and any extra candidates).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import time
from pathlib import Path

from ro_slm_ros import config
from ro_slm_ros.correction import choose
from ro_slm_ros.evaluation.suites import load_suite
from ro_slm_ros.merge import MERGE_TYPES, QUANT, ensure_merged
from ro_slm_ros.mission import MissionRunner
from ro_slm_ros.model import LlamaCppModel
from ro_slm_ros.vehicles.kinematic import BENCHMARK_START, SimulatedVehicle

SUITES = ("basic", "advanced")
NODE_CONFIGS = ("merged", "adapter", "lookup", "grammar")
RAW_ROWS = ("raw", "raw-merged")
WARM_UP = "Climb 2 m, then turn right 90 degrees."  # in no suite


class Recording:
    """A node model that keeps, for each generation, the tokens llama.cpp evaluated and how many of
    them were the prompt, for the raw rows to replay (``unmatched`` counts the generations whose
    tokens could not be told apart, which are not replayed)."""

    def __init__(self, model: LlamaCppModel):
        self.model = model
        self.model_path = model.model_path
        self.replays: list[tuple[list[int], int]] = []
        self.unmatched = 0

    def generate(self, instruction: str, temperature: float | None = None, seed: int | None = None,
                 branch=None):
        generation = self.model.generate(instruction, temperature, seed, branch)
        replay = self.model.generation_tokens(generation)
        if replay is None:
            self.unmatched += 1
        else:
            self.replays.append(replay)
        return generation

    def decisions(self, generation):
        return self.model.decisions(generation)


class RawDecoder:
    """A GGUF in plain llama.cpp, without sampling or an adapter: ``replay`` evaluates a prompt in
    one batch, then the completion that followed it one token per decode call, as generation does."""

    def __init__(self, path: Path, threads: int, n_ctx: int):
        from llama_cpp import Llama

        self.model_path = path
        self.llm = Llama(model_path=str(path), n_threads=threads, n_ctx=n_ctx, verbose=False)

    def replay(self, tokens: list[int], prompt_length: int) -> tuple[int, float]:
        """Tokens decoded after the prompt, and the seconds they took."""
        self.llm.reset()
        self.llm.eval(tokens[:prompt_length])
        started = time.perf_counter()
        for token in tokens[prompt_length:]:
            self.llm.eval([token])
        return len(tokens) - prompt_length, time.perf_counter() - started


def reset_peak_rss() -> None:
    with open("/proc/self/clear_refs", "w") as refs:  # "5" resets VmHWM to the current RSS
        refs.write("5")


def rss_mb(key: str) -> float:
    """``VmRSS`` (now) or ``VmHWM`` (the peak) of this process."""
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith(key + ":"):
                return int(line.split()[1]) / 1024
    raise KeyError(key)


def p90(values: list[float]) -> float:
    return statistics.quantiles(values, n=10, method="inclusive")[-1] if len(values) > 1 else values[0]


def node_task(model: Recording, runner: MissionRunner, params: dict, instruction: str) -> dict:
    model.replays = []
    started = time.perf_counter()
    choice = choose(instruction, model, runner.preflight, config.correction_settings(params))
    elapsed = time.perf_counter() - started
    generations = [candidate.generation for candidate in choice.candidates]
    return {"time_s": elapsed, "verified": choice.chosen is not None, "candidates": len(generations),
            "replays": model.replays,
            "completion_tokens": sum(g.completion_tokens for g in generations),
            "decode_s": sum(g.decode_s for g in generations), "prefill_s": generations[0].prefill_s}


def summarise(rows: list[dict]) -> dict:
    times = [row["time_s"] for row in rows]
    decode_s = sum(row["decode_s"] for row in rows)
    return {"n": len(rows), "verified": sum(row["verified"] for row in rows),
            "median_s": statistics.median(times), "p90_s": p90(times),
            "decode_tokens_per_s": sum(row["completion_tokens"] for row in rows) / decode_s if decode_s else 0.0,
            "median_completion_tokens": statistics.median(row["completion_tokens"] for row in rows),
            "median_prefill_s": statistics.median(row["prefill_s"] for row in rows)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--n", type=int, default=12, help="first N tasks of each suite (default 12)")
    parser.add_argument("--threads", type=int, help="llama.cpp threads (default: model.n_threads)")
    parser.add_argument("--params", type=Path, help="ROS params file (default: the shipped config/roslm.yaml)")
    parser.add_argument("--lookup-tokens", type=int, default=10,
                        help="prompt-lookup draft length of the lookup configuration (default 10)")
    parser.add_argument("--configs", default=",".join(NODE_CONFIGS),
                        help=f"node configurations to alternate, comma-separated (default {','.join(NODE_CONFIGS)})")
    parser.add_argument("--merge-type", choices=MERGE_TYPES, default=QUANT,
                        help=f"the merged rows' weight type (default {QUANT}, the node's)")
    parser.add_argument("--json", type=Path, help="also write the figures to this file")
    args = parser.parse_args()
    requested = args.configs.split(",")
    configs = tuple(name for name in NODE_CONFIGS if name in requested)
    if not configs or set(requested) - set(NODE_CONFIGS):
        parser.error(f"--configs takes names from {', '.join(NODE_CONFIGS)}")

    params = config.load_params(args.params)
    if args.threads:
        params["model.n_threads"] = args.threads
    choice = config.model_choice(params)
    if choice.lora_path is None:
        parser.error("the configured model has no adapter to merge or apply")
    started = time.perf_counter()
    built = []
    merged_file = ensure_merged(choice.path, choice.lora_path, log=built.append, quant=args.merge_type)
    build_s = time.perf_counter() - started if built else None
    tasks = {suite: load_suite(suite)[1][:args.n] for suite in SUITES}

    def merged_model(**extra) -> Recording:
        """The merged model as the node finds it (hashing the base and the adapter), of ``--merge-type``."""
        path = ensure_merged(choice.path, choice.lora_path, quant=args.merge_type)
        return Recording(LlamaCppModel.from_params(dict(params, **{"model.path": str(path), "model.lora_path": "",
                                                                   "model.prompt_style": choice.prompt_style,
                                                                   "model.merge_adapter": False}, **extra)))

    loaders = {
        "raw": lambda: RawDecoder(choice.path, params["model.n_threads"], params["model.n_ctx"]),
        "raw-merged": lambda: RawDecoder(merged_file, params["model.n_threads"], params["model.n_ctx"]),
        "merged": merged_model,
        "adapter": lambda: Recording(LlamaCppModel.from_params(dict(params, **{"model.merge_adapter": False}))),
        "lookup": lambda: merged_model(**{"model.prompt_lookup_tokens": args.lookup_tokens}),
        "grammar": lambda: merged_model(**{"model.grammar": True}),
    }
    runner = MissionRunner(SimulatedVehicle(BENCHMARK_START), config.safety_limits(params),
                           config.execution_limits(params))
    figures: dict = {"machine": {"cpu": _cpu_name(), "cores": os.cpu_count(), "system": platform.platform()},
                     "threads": params["model.n_threads"], "n": args.n, "merge_type": args.merge_type, "merge_build_s": build_s,
                     "base": str(choice.path), "adapter": str(choice.lora_path),
                     "configs": {name: {} for name in (*RAW_ROWS, *configs)}}

    baseline_mb = figures["baseline_rss_mb"] = rss_mb("VmRSS")
    models = {}
    warm_up: tuple[list[int], int] | None = None  # the first program a node configuration wrote
    for name in (*configs, *RAW_ROWS):  # the raw rows warm up on it
        before_mb = rss_mb("VmRSS")
        reset_peak_rss()
        loading = time.perf_counter()
        models[name] = loaders[name]()
        load_s = time.perf_counter() - loading
        if name not in RAW_ROWS:
            replays = node_task(models[name], runner, params, WARM_UP)["replays"]
            warm_up = warm_up or next(iter(replays), None)
        elif warm_up is not None:
            models[name].replay(*warm_up)
        figures["configs"][name].update({"file": str(models[name].model_path), "load_s": load_s,
                                         "peak_rss_mb": baseline_mb + rss_mb("VmHWM") - before_mb})

    # raw[raw row][node configuration]: [tokens, seconds] of the raw row replaying that configuration's generations
    raw = {row: {name: [0, 0.0] for name in configs} for row in RAW_ROWS}
    rows: dict[str, dict[str, list[dict]]] = {name: {suite: [] for suite in SUITES} for name in configs}
    for suite in SUITES:
        for number, task in enumerate(tasks[suite]):
            shift = number % len(configs)
            for name in configs[shift:] + configs[:shift]:
                rows[name][suite].append(node_task(models[name], runner, params, task.instruction))
            turn = number % len(RAW_ROWS)
            for row in RAW_ROWS[turn:] + RAW_ROWS[:turn]:
                for name in configs:
                    for replay in rows[name][suite][-1]["replays"]:
                        tokens, seconds = models[row].replay(*replay)
                        raw[row][name][0] += tokens
                        raw[row][name][1] += seconds

    def raw_rate(row: str, names=configs) -> float:
        return sum(raw[row][name][0] for name in names) / sum(raw[row][name][1] for name in names)

    for row in RAW_ROWS:
        figures["configs"][row]["decode_tokens_per_s"] = raw_rate(row)
        figures["configs"][row]["decode_ratio_to_raw"] = raw_rate(row) / raw_rate("raw")
    for name in configs:
        entry = figures["configs"][name]
        entry["suites"] = {suite: summarise(rows[name][suite]) for suite in SUITES}
        entry["decode_tokens_per_s"] = summarise(rows[name]["basic"] + rows[name]["advanced"])["decode_tokens_per_s"]
        entry["raw_decode_tokens_per_s"] = raw_rate("raw", [name])  # raw llama.cpp on this configuration's tokens
        entry["unreplayed_generations"] = models[name].unmatched
        entry["decode_ratio_to_raw"] = entry["decode_tokens_per_s"] / entry["raw_decode_tokens_per_s"]
    figures["process_peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    print(f"{figures['machine']['cpu']}, {figures['machine']['cores']} cores, {figures['threads']} threads, "
          f"first {args.n} tasks of {' and '.join(SUITES)}, alternated in one run; merged as {args.merge_type}")
    if build_s is not None:
        print(f"merged model built first, in {build_s:.1f} s")
    print(f"{'config':10s} {'load s':>7s} {'peak MB':>8s} {'decode t/s':>10s} {'/ raw':>6s}   "
          + "   ".join(f"{suite + ' median s':>15s} {'p90 s':>6s} {'verified':>8s} {'tokens':>6s}" for suite in SUITES))
    for name, entry in figures["configs"].items():
        line = (f"{name:10s} {entry['load_s']:7.2f} {entry['peak_rss_mb']:8.0f} {entry['decode_tokens_per_s']:10.1f} "
                f"{entry['decode_ratio_to_raw']:6.2f}")
        for suite, summary in entry.get("suites", {}).items():
            line += (f"   {summary['median_s']:15.2f} {summary['p90_s']:6.2f} "
                     f"{summary['verified']:>3d}/{summary['n']:<4d} {summary['median_completion_tokens']:6.0f}")
        print(line)
    print(f"peak MB: the process before any model ({baseline_mb:.0f} MB) plus the configuration's own rise; "
          f"with all loaded: {figures['process_peak_rss_mb']:.0f} MB")
    if args.json:
        args.json.write_text(json.dumps(figures, indent=2) + "\n")
        print(f"wrote {args.json}")


def _cpu_name() -> str:
    with open("/proc/cpuinfo") as cpuinfo:
        for line in cpuinfo:
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return platform.processor() or "unknown CPU"


if __name__ == "__main__":
    main()
