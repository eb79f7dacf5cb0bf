"""Where programs come from during evaluation: the suite's references, a GGUF model, or any
OpenAI-compatible chat endpoint (optionally with the corrective GSCE loop)."""
from __future__ import annotations

import json
import os
import re
import time
import urllib.error
import urllib.request
from dataclasses import dataclass
from typing import Protocol

from ..correction import CorrectionSettings, choose
from ..executor import strip_code_fences
from ..mission import MissionRunner
from ..model import Generation, LlamaCppModel
from ..vehicles.kinematic import BENCHMARK_START, SimulatedVehicle
from ..prompt import chat_messages
from .scoring import fly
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
                "prompt_style": self.model.prompt_style, "temperature": self.model.temperature}


class SelfCorrectingSource:
    """A GGUF model with the node's self-correction (``correction.choose``), pre-flight from the
    suites' start pose. ``last_details`` describes the candidates of the latest task."""
    name = "gguf"

    def __init__(self, model: LlamaCppModel, settings: CorrectionSettings):
        self.model = model
        self.settings = settings
        self._runner = MissionRunner(SimulatedVehicle(BENCHMARK_START))
        self.last_details: dict | None = None

    def generate(self, task: Task, run: int) -> Generation:
        started = time.monotonic()
        choice = choose(task.instruction, self.model, self._runner.preflight, self.settings)
        first = choice.candidates[0].generation
        self.last_details = {**choice.to_dict(), "rejected": choice.chosen is None, "first_code": first.code,
                             "candidate_codes": [c.generation.code for c in choice.candidates],
                             "candidate_clean": [c.clean for c in choice.candidates]}
        text = choice.chosen.generation.text if choice.chosen is not None else ""
        return Generation(text, first.prompt_tokens, sum(c.generation.completion_tokens for c in choice.candidates),
                          first.prefill_s, time.monotonic() - started)

    def describe(self) -> dict:
        return {**GgufSource(self.model).describe(), "self_correction": vars(self.settings)}


class ChatEndpointError(Exception):
    pass


@dataclass
class ChatEndpoint:
    """Minimal OpenAI-compatible ``/chat/completions`` client with retries."""
    base_url: str
    model: str
    api_key: str = ""
    timeout_s: float = 120.0
    retries: int = 3

    @staticmethod
    def from_env(base_url: str | None, model: str | None, api_key: str | None) -> "ChatEndpoint":
        url = base_url or os.environ.get("OPENAI_BASE_URL")
        if not url:
            raise ValueError("the openai source needs --base-url or OPENAI_BASE_URL")
        return ChatEndpoint(url.rstrip("/"), model or os.environ.get("OPENAI_MODEL", "default"),
                            api_key if api_key is not None else os.environ.get("OPENAI_API_KEY", ""))

    def chat(self, messages: list[dict], temperature: float, max_tokens: int = 512) -> tuple[str, dict]:
        body = json.dumps({"model": self.model, "messages": messages, "temperature": temperature,
                           "max_tokens": max_tokens}).encode()
        headers = {"Content-Type": "application/json"}
        if self.api_key:
            headers["Authorization"] = f"Bearer {self.api_key}"
        last_error = None
        for attempt in range(self.retries):
            request = urllib.request.Request(f"{self.base_url}/chat/completions", body, headers)
            try:
                with urllib.request.urlopen(request, timeout=self.timeout_s) as response:
                    document = json.loads(response.read())
                return document["choices"][0]["message"]["content"] or "", document.get("usage", {})
            except urllib.error.HTTPError as err:
                last_error = f"HTTP {err.code}: {err.read()[:200]!r}"
                if err.code < 500 and err.code != 429:
                    break
            except (urllib.error.URLError, TimeoutError, KeyError, IndexError, ValueError) as err:
                last_error = repr(err)
            time.sleep(0.5 * 2 ** attempt)
        raise ChatEndpointError(f"{self.base_url}: {last_error}")


def describe_actions(actions: list[list[float]]) -> str:
    """The flown actions in words, for the corrective evaluator."""
    if not actions:
        return "The drone did not move."
    lines = []
    for number, (dx, dy, dz, dyaw) in enumerate(actions, start=1):
        parts = []
        for value, positive, negative in ((dx, "north", "south"), (dy, "east", "west"), (dz, "down", "up")):
            if abs(value) >= 0.05:
                parts.append(f"{abs(value):.1f} m {positive if value > 0 else negative}")
        if parts:
            lines.append(f"{number}. moved " + ", ".join(parts) + " (world frame)")
        if abs(dyaw) >= 0.5:
            lines.append(f"{number}. turned {abs(dyaw):.0f} degrees {'clockwise' if dyaw > 0 else 'counterclockwise'}")
    return "\n".join(lines)


EVALUATOR_PROMPT = (
    "You check drone programs. Given an instruction and the moves a program made, starting from "
    "heading north, answer YES if the moves do exactly what the instruction asks, in order, and NO "
    "otherwise. After NO, list the differences in one short paragraph."
)
_VERDICT = re.compile(r"\b(YES|NO)\b", re.IGNORECASE)


class OpenAISource:
    """GSCE baseline: the GSCE-style system prompt on a chat endpoint; ``rounds`` > 0 adds the
    corrective loop (generate, dry-run, describe, evaluate YES/NO, refine)."""
    name = "openai"

    def __init__(self, endpoint: ChatEndpoint, temperature: float = 0.0, rounds: int = 0, max_tokens: int = 512):
        self.endpoint = endpoint
        self.temperature = temperature
        self.rounds = rounds
        self.max_tokens = max_tokens
        self.last_transcript: list[dict] = []

    def generate(self, task: Task, run: int) -> Generation:
        started = time.monotonic()
        tokens = {"prompt_tokens": 0, "completion_tokens": 0}

        def chat(messages: list[dict], temperature: float, max_tokens: int) -> str:
            text, usage = self.endpoint.chat(messages, temperature, max_tokens)
            for key in tokens:
                tokens[key] += usage.get(key, 0)
            return text

        messages = chat_messages(task.instruction, "gsce")
        text = chat(messages, self.temperature, self.max_tokens)
        self.last_transcript = [{"round": 0, "program": text}]
        for round_number in range(1, self.rounds + 1):
            flight = fly(strip_code_fences(text))
            moves = f"The program failed: {flight.error}" if flight.error else describe_actions(flight.call_actions)
            verdict_text = chat([{"role": "system", "content": EVALUATOR_PROMPT},
                                 {"role": "user", "content": f"Instruction: {task.instruction}\nMoves:\n{moves}"}],
                                0.0, 200)
            verdict = _VERDICT.search(verdict_text)
            accepted = verdict is not None and verdict.group(1).upper() == "YES" and flight.error is None
            self.last_transcript.append({"round": round_number, "moves": moves, "verdict": verdict_text,
                                         "accepted": accepted})
            if accepted:
                break
            messages = messages + [
                {"role": "assistant", "content": text},
                {"role": "user", "content": f"That program made these moves:\n{moves}\nA reviewer said: "
                                            f"{verdict_text.strip()}\nWrite the corrected program."}]
            text = chat(messages, self.temperature, self.max_tokens)
            self.last_transcript.append({"round": round_number, "program": text})
        return Generation(text, tokens["prompt_tokens"], tokens["completion_tokens"], 0.0, time.monotonic() - started)

    def describe(self) -> dict:
        return {"kind": "openai", "base_url": self.endpoint.base_url, "model": self.endpoint.model,
                "temperature": self.temperature, "corrective_rounds": self.rounds, "prompt_style": "gsce"}
