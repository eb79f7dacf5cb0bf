"""Onboard self-correction: draw programs until one passes pre-flight and agrees with the instruction.

The first program is the model's greedy one. When pre-flight rejects it or the consistency check
(``consistency.check``) has findings, up to ``max_candidates`` more are drawn within ``budget_s``.
With ``strategy`` "branch" each is the greedy program overruled at one of its closest calls
(``model.Branch``): the runner-up token is taken at the decision with the k-th smallest margin and
decoding goes on greedily, so each candidate differs from the first at one decision the model was
unsure of. Where the model knows no decisions (or too few), and under ``strategy`` "sample", they
are sampled (temperature ``temperature``, seeds ``seed + 1``, ``seed + 2``, ...), which often
repeats the greedy program when the model is sure of most tokens. Among the candidates
that pass pre-flight with no finding, the action sequence that most of them share is chosen (the
earliest such candidate on a tie); ``agreement`` is the share of those candidates that fly it.
With no such candidate there is no choice, and the findings and rejections say why. Without a check
(a profile that has none), only the greedy program is drawn, and it is chosen if it passes pre-flight.
"""
from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable

from .consistency import Finding, check
from .mission import Rejected
from .rehearsal import Plan

if TYPE_CHECKING:  # model.py reads config, which reads CorrectionSettings from here
    from .model import CodeModel, Generation

STRATEGIES = ("branch", "sample")

# Actions that agree to this many decimals (0.1 m, 0.1 deg) count as the same flight.
AGREEMENT_DECIMALS = 1


@dataclass(frozen=True)
class CorrectionSettings:
    # Programs drawn after a first one that fails; 0 is single pass. Branching with 2 was chosen on
    # the dev suites: 4 fixed nothing more on the drone's and one more task on the rover's, and flew
    # more wrong programs instead of refusing them (docs/results.md, "Self-correction by branching").
    max_candidates: int = 2
    budget_s: float = 15.0
    strategy: str = "branch"
    temperature: float = 0.7
    seed: int = 0

    def __post_init__(self):
        if self.strategy not in STRATEGIES:
            raise ValueError(f"unknown self-correction strategy {self.strategy!r}; choose from {STRATEGIES}")


@dataclass
class Candidate:
    generation: Generation
    plan: Plan | None
    rejection: str | None
    findings: list[Finding] = field(default_factory=list)

    @property
    def clean(self) -> bool:
        return self.plan is not None and not self.findings

    def flight_key(self) -> tuple:
        return tuple(tuple(round(v, AGREEMENT_DECIMALS) for v in action) for action in self.plan.actions)


@dataclass
class Choice:
    candidates: list[Candidate]
    chosen: Candidate | None
    agreement: float

    @property
    def findings(self) -> list[str]:
        """The chosen candidate's findings, or, with no choice, every candidate's problems."""
        if self.chosen is not None:
            return [f.message for f in self.chosen.findings]
        problems = []
        for number, candidate in enumerate(self.candidates, start=1):
            reasons = [candidate.rejection] if candidate.rejection else [f.message for f in candidate.findings]
            problems += [f"candidate {number}: {reason}" for reason in reasons]
        return problems

    def to_dict(self) -> dict[str, Any]:
        return {"candidates": len(self.candidates), "findings": self.findings,
                "agreement": round(self.agreement, 3)}


Check = Callable[[str, Plan], list[Finding]]


def assess(instruction: str, generation: Generation, preflight: Callable[[str], Plan],
           check: Check | None = check) -> Candidate:
    """One drawn program, pre-flighted and checked against the instruction (if there is a check)."""
    try:
        plan = preflight(generation.code)
    except Rejected as err:
        return Candidate(generation, None, str(err))
    return Candidate(generation, plan, None, check(instruction, plan) if check else [])


def choose(instruction: str, model: CodeModel, preflight: Callable[[str], Plan],
           settings: CorrectionSettings, check: Check | None = check) -> Choice:
    """Candidates for ``instruction`` and the one to fly, if any."""
    from .model import Branch  # here, not at the top: model.py imports config, which imports this module

    started = time.monotonic()
    candidates = [assess(instruction, model.generate(instruction), preflight, check)]
    if settings.max_candidates == 0 or check is None:
        only = candidates[0]
        return Choice(candidates, only if only.plan is not None else None, 1.0 if only.plan is not None else 0.0)
    if not candidates[0].clean:
        # read now: the decisions come from the model's latest generation
        decisions = model.decisions(candidates[0].generation) if settings.strategy == "branch" else ()
        closest = sorted(decisions, key=lambda decision: decision.margin)
        for number in range(1, settings.max_candidates + 1):
            if time.monotonic() - started >= settings.budget_s:
                break
            if number <= len(closest):
                generation = model.generate(instruction, branch=Branch.of(decisions, closest[number - 1]))
            else:
                generation = model.generate(instruction, temperature=settings.temperature, seed=settings.seed + number)
            candidates.append(assess(instruction, generation, preflight, check))
    return _select(candidates)


def _select(candidates: list[Candidate]) -> Choice:
    """The clean candidate whose flight most clean candidates share (the earliest on a tie)."""
    clean = [candidate for candidate in candidates if candidate.clean]
    if not clean:
        return Choice(candidates, None, 0.0)
    votes = Counter(candidate.flight_key() for candidate in clean)
    best = max(votes.values())
    chosen = next(candidate for candidate in clean if votes[candidate.flight_key()] == best)
    return Choice(candidates, chosen, best / len(clean))
