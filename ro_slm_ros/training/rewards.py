"""GRPO rewards: execution on the kinematic simulator (default) or the paper's LLM judge."""
from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..evaluation.scoring import STRICT, fly, score_flight
from ..evaluation.sources import ChatEndpoint, ChatEndpointError
from ..executor import strip_code_fences

PARTIAL_CREDIT = 0.8  # a partial match earns at most this much, so a full match always ranks first


def execution_reward(completion: str, expected: list[list[float]]) -> float:
    """1 for a full strict match, PARTIAL_CREDIT x Completeness otherwise, 0 for code that fails."""
    flight = fly(strip_code_fences(completion))
    if flight.error is not None:
        return 0.0
    score = score_flight(flight, [expected], STRICT)
    return 1.0 if score.success else PARTIAL_CREDIT * score.completeness


JUDGE_SYSTEM = (
    "You check drone programs. Given an instruction, a ground-truth program and a candidate program, "
    "answer 1 if the candidate makes the drone perform the same sequence of movements and turns as the "
    "ground truth, otherwise 0. Reply with the single digit only."
)
_VERDICT = re.compile(r"\b([01])\b")


@dataclass
class JudgeReward:
    """The paper's reward: an LLM over an OpenAI-compatible endpoint answers 0 or 1."""
    endpoint: ChatEndpoint
    unparsed: int = 0
    failed_calls: int = 0
    rejected: list[str] = field(default_factory=list)

    def __call__(self, instruction: str, reference_code: str, completion: str) -> float:
        messages = [{"role": "system", "content": JUDGE_SYSTEM},
                    {"role": "user", "content": f"Instruction:\n{instruction}\n\nGround truth:\n```python\n"
                                                f"{reference_code}```\n\nCandidate:\n```python\n"
                                                f"{strip_code_fences(completion)}\n```\n\nAnswer 0 or 1."}]
        try:
            text, _ = self.endpoint.chat(messages, temperature=0.0, max_tokens=4)
        except ChatEndpointError:
            self.failed_calls += 1
            return 0.0
        verdict = _VERDICT.search(text)
        if verdict is None:
            self.unparsed += 1
            self.rejected.append(text[:200])
            return 0.0
        return float(verdict.group(1))
