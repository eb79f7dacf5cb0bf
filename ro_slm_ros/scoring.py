"""Completeness and Success Rate over the vehicle's state transitions.

Two rules score the same flight (one rehearsal of the program from the benchmark start):

* ``reference`` (CLGSCE / Ro-SLM ``evaluate.py``): after each executed statement, the state change
  that statement caused is an action if |dx| > 2 m, |dy| > 2 m, |dz| > 1 m or |dyaw| > 30 deg.
  Actions are walked in order; one that matches the next expected transition (every position error
  < 1.5 m, yaw error < 6 deg) advances the match. Completeness = matched / expected; success =
  completeness 1. Extra actions cost nothing.
* ``strict`` (ours): one action per skill call that moves the vehicle more than 0.5 m on an axis or
  turns it more than 5 deg. Matching is the same in-order walk with tolerances of 0.5 m per axis and
  5 deg. Completeness = matched / expected; success also needs exactly as many significant actions
  as expected, so extra, missing and reordered actions all fail.

With ``alternatives``, each accepted sequence is scored and the best one counts. The benchmark
evaluation and the GRPO execution reward both score with these rules. The rover profile scores with
the same two rules at its own scale (``ROVER_RULES``: significant above 0.25 m / 30 deg and matched
within 0.2 m / 6 deg; strict 0.1 m / 5 deg).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from .contract import wrap_delta

if TYPE_CHECKING:  # rehearsal imports the profiles, which carry these rules
    from .rehearsal import Plan


@dataclass(frozen=True)
class Rule:
    name: str
    significant_m: tuple[float, float, float]
    significant_deg: float
    match_m: float
    match_deg: float
    forbid_extra: bool

    def significant(self, action: list[float]) -> bool:
        return any(abs(d) > limit for d, limit in zip(action[:3], self.significant_m)) or \
            abs(action[3]) > self.significant_deg

    def matches(self, action: list[float], expected: list[float]) -> bool:
        return all(abs(a - e) < self.match_m for a, e in zip(action[:3], expected[:3])) and \
            abs(wrap_delta(action[3] - expected[3])) < self.match_deg


REFERENCE = Rule("reference", (2.0, 2.0, 1.0), 30.0, 1.5, 6.0, forbid_extra=False)
STRICT = Rule("strict", (0.5, 0.5, 0.5), 5.0, 0.5, 5.0, forbid_extra=True)
RULES = (REFERENCE, STRICT)
# The same two rules at the rover's scale: its legs are 0.5-4 m where the drone's are 2-20 m, so the
# distances shrink; the angles stay.
ROVER_REFERENCE = Rule("reference", (0.25, 0.25, 0.25), 30.0, 0.2, 6.0, forbid_extra=False)
ROVER_STRICT = Rule("strict", (0.1, 0.1, 0.1), 5.0, 0.1, 5.0, forbid_extra=True)
ROVER_RULES = (ROVER_REFERENCE, ROVER_STRICT)


@dataclass(frozen=True)
class Score:
    completeness: float
    success: bool
    actions: list[list[float]]


def score_actions(candidates: list[list[float]], expected: list[list[float]], rule: Rule) -> Score:
    actions = [a for a in candidates if rule.significant(a)]
    matched = 0
    for action in actions:
        if matched < len(expected) and rule.matches(action, expected[matched]):
            matched += 1
    completeness = matched / len(expected) if expected else float(not actions)
    success = completeness == 1.0 and (not rule.forbid_extra or len(actions) == len(expected))
    return Score(completeness, success, actions)


def score_flight(flight: Plan, accepted: list[list[list[float]]], rule: Rule) -> Score:
    """Best score over the accepted sequences (expected first, then alternatives); 0 if the program failed."""
    if flight.error is not None:
        return Score(0.0, False, [])
    candidates = flight.statement_transitions if rule.name == "reference" else flight.call_transitions
    scores = [score_actions(candidates, sequence, rule) for sequence in accepted]
    return max(scores, key=lambda s: (s.success, s.completeness))
