"""GRPO rewards: execution on the kinematic simulator (default) or the paper's LLM judge.

``REWARDS`` names the reward functions that ``roslm train grpo`` can use (``reward: NAME``). Each
maker returns a function in TRL's reward signature, ``f(completions, **columns) -> list[float]``,
called with the prompt dataset's columns (``plan``, ``instruction``, ``reference``).
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass, field

from ..chat_endpoint import ChatEndpoint, ChatEndpointError
from ..executor import strip_code_fences
from ..prompt import program_text
from ..rehearsal import rehearse
from ..scoring import STRICT, score_flight

PARTIAL_CREDIT = 0.8  # a partial match earns at most this much, so a full match always ranks first


def execution_reward(program: str, expected: list[list[float]]) -> float:
    """1 for a full strict match, PARTIAL_CREDIT x Completeness otherwise, 0 for code that fails."""
    flight = rehearse(program)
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


def completion_program(completion, prompt_style: str) -> str:
    """The program of a TRL completion (plain text, or a conversational list of messages: the
    assistant's turn) written under ``prompt_style``."""
    if isinstance(completion, list):
        completion = "".join(message.get("content") or "" for message in completion)
    return program_text(completion, prompt_style)


def _execution(config):
    def execution(completions, plan, **_) -> list[float]:
        return [execution_reward(completion_program(c, config.prompt_style), json.loads(p) if isinstance(p, str) else p)
                for c, p in zip(completions, plan)]

    return execution, None


def _judge(config):
    judge = JudgeReward(ChatEndpoint.from_env(config.judge_base_url or None, config.judge_model,
                                              config.judge_api_key or None))

    def llm_judge(completions, instruction, reference, **_) -> list[float]:
        return [judge(i, program_text(r, config.prompt_style), completion_program(c, config.prompt_style))
                for c, i, r in zip(completions, instruction, reference)]

    return llm_judge, judge


REWARDS = {"execution": _execution, "judge": _judge}


def make_reward(config):
    """The reward function that ``config.reward`` names, and the judge (for its counters) or None."""
    if config.reward not in REWARDS:
        raise ValueError(f"unknown reward {config.reward!r}: use one of {sorted(REWARDS)}")
    return REWARDS[config.reward](config)
