"""Speed and memory of the shipped model on benchmark instructions. Prints its figures.

    .venv/bin/python scripts/bench_model.py [--n 8] [--suite basic] [--prompt-style gsce]
"""
from __future__ import annotations

import argparse
import resource
import statistics
import time

from ro_slm_ros import config
from ro_slm_ros.evaluation.suites import load_suite
from ro_slm_ros.model import LlamaCppModel


def rss_mb() -> float:
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return 0.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--n", type=int, default=8)
    parser.add_argument("--suite", default="basic")
    parser.add_argument("--prompt-style", default="")
    parser.add_argument("--lora", default="", help="a GGUF LoRA adapter instead of the shipped one")
    args = parser.parse_args()
    params = dict(config.DEFAULTS, **{"model.prompt_style": args.prompt_style, "model.lora_path": args.lora})
    started = time.monotonic()
    model = LlamaCppModel.from_params(params)
    load_s = time.monotonic() - started
    _, tasks = load_suite(args.suite)
    timings = [model.generate(task.instruction).timings() for task in tasks[:args.n]]
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"model: {model.model_path.name}  adapter: {model.lora_path.name if model.lora_path else '-'}  "
          f"prompt: {model.prompt_style}  threads: {params['model.n_threads']}")
    print(f"load: {load_s:.2f} s   RSS after runs: {rss_mb():.0f} MB   peak RSS: {peak_mb:.0f} MB")
    for key in ("generation_s", "prompt_tokens", "completion_tokens", "prefill_tokens_per_s", "decode_tokens_per_s"):
        values = [t[key] for t in timings]
        print(f"{key:22s} median {statistics.median(values):8.2f}   min {min(values):8.2f}   max {max(values):8.2f}")


if __name__ == "__main__":
    main()
