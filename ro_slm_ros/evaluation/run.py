"""``roslm eval``: score a code source on suites; write results.json, report.md and failure plots."""
from __future__ import annotations

import json
import statistics
from pathlib import Path

from tqdm import tqdm

from ..profiles import DRONE, RobotProfile
from ..rehearsal import rehearse
from ..scoring import RULES, score_flight
from .plots import plot_flight
from .sources import CodeSource
from .suites import LEVELS, load_suite

PAPER_LLAMA_8B = {  # Ro-SLM paper, Llama-3.1-8B fine-tuned: (SR %, Completeness %)
    "basic": (97.7, 98.9), "advanced": (70.0, 83.7),
    "basic_real_world": (93.2, 95.5), "advanced_real_world": (75.0, 87.0),
}


def evaluate(suite_names: list[str], source: CodeSource, runs: int, out: Path, plot_failures: bool = True,
             profile: RobotProfile = DRONE) -> dict:
    """Programs are rehearsed on ``profile``'s shadow vehicle from its start and scored with its rules."""
    out.mkdir(parents=True, exist_ok=True)
    suites = [load_suite(name) for name in suite_names]
    total = sum(len(tasks) for _, tasks in suites) * runs
    latencies: list[dict] = []
    results: dict = {"suites": {}, "source": source.describe(), "runs": runs, "profile": profile.name}
    with tqdm(total=total, desc="eval", unit="task") as progress:
        for name, tasks in suites:
            per_run = []
            for run in range(runs):
                rows = []
                for task in tasks:
                    rows.append(_evaluate_task(task, source, run, out, plot_failures and run == 0, latencies,
                                               profile))
                    progress.update()
                per_run.append(rows)
            results["suites"][name] = _summarise(per_run)
    results["latency"] = _latency(latencies)
    corrected = [row for _, summary in results["suites"].items() for row in summary["tasks"] if "correction" in row]
    if corrected:
        results["self_correction"] = {
            "tasks": len(corrected),
            "resampled": sum(row["correction"]["candidates"] > 1 for row in corrected),
            "rejected": sum(row["correction"]["rejected"] for row in corrected),
            "single_pass_strict_successes": sum(row["correction"]["first_strict_success"] for row in corrected),
            "strict_successes": sum(row["strict"]["success"] for row in corrected),
        }
    (out / "results.json").write_text(json.dumps(results, indent=2))
    (out / "report.md").write_text(render_report(results))
    return results


def _evaluate_task(task, source, run, out, plot, latencies, profile: RobotProfile) -> dict:
    try:
        generation = source.generate(task, run)
    except Exception as err:  # a source failure scores 0 and is reported, never stops the run
        return {"id": task.id, "level": task.level, "error": f"generation failed: {err}",
                **{rule.name: {"success": False, "completeness": 0.0} for rule in RULES}}
    if generation.total_s:
        latencies.append(generation.timings())
    flight = rehearse(generation.code, profile=profile)
    accepted = [task.expected] + task.alternatives
    row = {"id": task.id, "level": task.level, "code": generation.code,
           "error": None if flight.error is None else str(flight.error)}
    for rule in profile.rules:
        score = score_flight(flight, accepted, rule)
        row[rule.name] = {"success": score.success, "completeness": round(score.completeness, 4)}
    if not row["strict"]["success"] and flight.error is None:
        row["reason"] = f"flew {[[round(v, 2) for v in a] for a in flight.call_transitions]}"
    details = getattr(source, "last_details", None)
    if details is not None:
        first = rehearse(details.pop("first_code"), profile=profile)
        details["first_strict_success"] = any(score_flight(first, [e], profile.rules[1]).success for e in accepted)
        row["correction"] = details
    if plot and not row["strict"]["success"]:
        row["plot"] = str(plot_flight(flight, task, out / "plots" / f"{task.id}.png", enu=not profile.flies)
                          .relative_to(out))
    return row


def _rates(rows: list[dict], rule: str) -> dict:
    if not rows:
        return {"sr": 0.0, "completeness": 0.0}
    return {"sr": sum(r[rule]["success"] for r in rows) / len(rows),
            "completeness": sum(r[rule]["completeness"] for r in rows) / len(rows)}


def _mean_rates(per_run: list[list[dict]], rule: str, keep=lambda row: True) -> dict:
    rates = [_rates([r for r in rows if keep(r)], rule) for rows in per_run]
    return {key: round(statistics.mean(rate[key] for rate in rates), 4) for key in ("sr", "completeness")}


def _summarise(per_run: list[list[dict]]) -> dict:
    summary = {"n": len(per_run[0])}
    for rule in RULES:
        summary[f"{rule.name}_rule" if rule.name == "reference" else rule.name] = _mean_rates(per_run, rule.name)
    levels = [level for level in LEVELS if any(r["level"] == level for r in per_run[0])]
    summary["by_level"] = {
        level: {"n": sum(r["level"] == level for r in per_run[0]),
                **{rule.name: _mean_rates(per_run, rule.name, lambda r, l=level: r["level"] == l) for rule in RULES}}
        for level in levels}
    summary["by_category"] = by_category(per_run[0])
    summary["tasks"] = per_run[0]
    return summary


def by_category(rows: list[dict]) -> dict:
    """Strict successes per category, for ids of the form ``<suite>-<category>-<number>`` (the dev
    suites); empty for suites whose ids have no category."""
    groups: dict[str, list[dict]] = {}
    for row in rows:
        parts = row["id"].split("-")
        if len(parts) >= 3 and parts[-1].isdigit():
            groups.setdefault("-".join(parts[1:-1]), []).append(row)
    return {name: {"n": len(group), "strict_successes": sum(r["strict"]["success"] for r in group)}
            for name, group in groups.items()}


def _latency(latencies: list[dict]) -> dict:
    if not latencies:
        return {}
    def median(key):
        return round(statistics.median(l[key] for l in latencies), 3)
    return {"n": len(latencies), "time_to_program_s": median("generation_s"),
            "time_to_program_p90_s": round(sorted(l["generation_s"] for l in latencies)[int(0.9 * (len(latencies) - 1))], 3),
            "prefill_tokens_per_s": median("prefill_tokens_per_s"), "decode_tokens_per_s": median("decode_tokens_per_s"),
            "prompt_tokens": median("prompt_tokens"), "completion_tokens": median("completion_tokens")}


def _pct(value: float) -> str:
    return f"{100 * value:.1f}"


def render_report(results: dict) -> str:
    suites = results["suites"]
    source = results["source"]
    lines = [f"# Evaluation: {source.get('kind')} {source.get('model', '')}".rstrip(), "",
             f"Source: `{json.dumps(source)}`; runs: {results['runs']} (rates are means over runs).", "",
             "## Results (SR / Completeness, %)", "",
             "| suite | n | reference rule | strict rule | paper Llama-3.1-8B (reference rule) |", "|---|---|---|---|---|"]
    for name, summary in suites.items():
        ref, strict = summary["reference_rule"], summary["strict"]
        paper = PAPER_LLAMA_8B.get(name)
        lines.append(f"| {name} | {summary['n']} | {_pct(ref['sr'])} / {_pct(ref['completeness'])} | "
                     f"{_pct(strict['sr'])} / {_pct(strict['completeness'])} | "
                     f"{f'{paper[0]} / {paper[1]}' if paper else '-'} |")
    for name, summary in suites.items():
        if summary["by_level"]:
            lines += ["", f"## {name} by complexity level", "", "| level | n | reference rule | strict rule |",
                      "|---|---|---|---|"]
            for level, row in summary["by_level"].items():
                lines.append(f"| {level} | {row['n']} | {_pct(row['reference']['sr'])} / {_pct(row['reference']['completeness'])} | "
                             f"{_pct(row['strict']['sr'])} / {_pct(row['strict']['completeness'])} |")
    for name, summary in suites.items():
        if summary.get("by_category"):
            lines += ["", f"## {name} by category (strict rule)", "", "| category | n | strict successes |",
                      "|---|---|---|"]
            lines += [f"| {category} | {row['n']} | {row['strict_successes']} |"
                      for category, row in summary["by_category"].items()]
    corrected = results.get("self_correction")
    if corrected:
        lines += ["", "## Self-correction", "",
                  f"- tasks: {corrected['tasks']}; resampled: {corrected['resampled']}; rejected with findings: "
                  f"{corrected['rejected']}",
                  f"- strict successes: {corrected['strict_successes']} (single pass: "
                  f"{corrected['single_pass_strict_successes']})"]
    latency = results.get("latency")
    if latency:
        lines += ["", "## Latency (medians)", "",
                  f"- time to program: {latency['time_to_program_s']} s (p90 {latency['time_to_program_p90_s']} s)",
                  f"- prefill: {latency['prefill_tokens_per_s']} prompt tokens/s over {latency['prompt_tokens']} prompt tokens "
                  "(effective: llama.cpp reuses the cached prefix that consecutive prompts share)",
                  f"- decode: {latency['decode_tokens_per_s']} tokens/s, {latency['completion_tokens']} tokens per program"]
    for name, summary in suites.items():
        lines += ["", f"## {name}: tasks (first run)", "", "| task | level | ref. rule | strict | why it failed |",
                  "|---|---|---|---|---|"]
        for row in summary["tasks"]:
            why = row.get("error") or row.get("reason") or ""
            if row.get("plot"):
                why += f" ([plot]({row['plot']}))"
            lines.append(f"| {row['id']} | {row['level'] or '-'} | {_pct(row['reference']['completeness'])} | "
                         f"{'pass' if row['strict']['success'] else _pct(row['strict']['completeness'])} | "
                         f"{why.replace('|', '/')[:300] if not row['strict']['success'] else ''} |")
    return "\n".join(lines) + "\n"
