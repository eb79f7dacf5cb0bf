"""Where programs come from during evaluation: the suite's references, a GGUF model, or any
OpenAI-compatible chat endpoint (optionally with the corrective GSCE loop)."""
from __future__ import annotations

import time
from typing import Protocol

from ..chat_endpoint import ChatEndpoint, gsce_program
from ..correction import CorrectionSettings, choose
from ..mission import MissionRunner
from ..model import Generation, LlamaCppModel
from ..profiles import DRONE, RobotProfile
from .suites import Task


class CodeSource(Protocol):
    name: str

    def generate(self, task: Task, run: int) -> Generation: ...

    def describe(self) -> dict: ...


class ReferenceSource:
    name = "reference"

    def generate(self, task: Task, run: int) -> Generation:
        if task.reference is None:
            raise ValueError(f"task {task.id} has no reference program")
        return Generation(task.reference, 0, 0, 0.0, 0.0)

    def describe(self) -> dict:
        return {"kind": "reference"}


class GgufSource:
    name = "gguf"

    def __init__(self, model: LlamaCppModel):
        self.model = model

    def generate(self, task: Task, run: int) -> Generation:
        return self.model.generate(task.instruction)

    def describe(self) -> dict:
        return {"kind": "gguf", "model": self.model.model_path.name,
                "lora": self.model.lora_path.name if self.model.lora_path else None,
                "prompt_style": self.model.prompt_style, "temperature": self.model.temperature,
                "grammar": bool(self.model.grammar)}


class SelfCorrectingSource:
    """A GGUF model with the node's self-correction (``correction.choose`` with ``profile``'s
    consistency check), pre-flight from the suites' start pose. ``last_details`` describes the
    candidates of the latest task."""
    name = "gguf"

    def __init__(self, model: LlamaCppModel, settings: CorrectionSettings, profile: RobotProfile = DRONE):
        self.model = model
        self.settings = settings
        self.profile = profile
        self._runner = MissionRunner(profile.shadow(profile.start), profile=profile)
        self.last_details: dict | None = None

    def generate(self, task: Task, run: int) -> Generation:
        started = time.monotonic()
        choice = choose(task.instruction, self.model, self._runner.preflight, self.settings, self.profile.consistency)
        first = choice.candidates[0].generation
        self.last_details = {**choice.to_dict(), "rejected": choice.chosen is None, "first_code": first.code,
                             "candidate_codes": [c.generation.code for c in choice.candidates],
                             "candidate_clean": [c.clean for c in choice.candidates]}
        chosen = choice.chosen.generation if choice.chosen is not None else Generation("", 0, 0, 0.0, 0.0)
        tokens = sum(c.generation.completion_tokens for c in choice.candidates)
        return Generation(chosen.text, first.prompt_tokens, tokens, first.prefill_s, time.monotonic() - started,
                          chosen.prompt_style)

    def describe(self) -> dict:
        return {**GgufSource(self.model).describe(), "self_correction": vars(self.settings)}


class OpenAISource:
    """GSCE baseline (``chat_endpoint.gsce_program``): the GSCE-style system prompt on a chat
    endpoint; ``rounds`` > 0 adds the corrective loop."""
    name = "openai"

    def __init__(self, endpoint: ChatEndpoint, temperature: float = 0.0, rounds: int = 0, max_tokens: int = 512):
        self.endpoint = endpoint
        self.temperature = temperature
        self.rounds = rounds
        self.max_tokens = max_tokens
        self.last_transcript: list[dict] = []

    def generate(self, task: Task, run: int) -> Generation:
        started = time.monotonic()
        answer = gsce_program(self.endpoint, task.instruction, self.temperature, self.rounds, self.max_tokens)
        self.last_transcript = answer.transcript
        return Generation(answer.text, answer.prompt_tokens, answer.completion_tokens, 0.0, time.monotonic() - started)

    def describe(self) -> dict:
        return {"kind": "openai", "base_url": self.endpoint.base_url, "model": self.endpoint.model,
                "temperature": self.temperature, "corrective_rounds": self.rounds, "prompt_style": "gsce"}
