"""An OpenAI-compatible chat endpoint: the client (with retries), and the GSCE way of writing a
program with it (the GSCE-style prompt, optionally the corrective loop). The evaluation's openai
source, the synthesis teacher and the GRPO judge reward all talk to endpoints through it."""
from __future__ import annotations

import json
import os
import re
import time
import urllib.error
import urllib.request
from dataclasses import dataclass

from .contract import MOVE_EPSILON_M, TURN_EPSILON_DEG
from .prompt import chat_messages
from .rehearsal import rehearse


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
            if abs(value) >= MOVE_EPSILON_M:
                parts.append(f"{abs(value):.1f} m {positive if value > 0 else negative}")
        if parts:
            lines.append(f"{number}. moved " + ", ".join(parts) + " (world frame)")
        if abs(dyaw) >= TURN_EPSILON_DEG:
            lines.append(f"{number}. turned {abs(dyaw):.0f} degrees {'clockwise' if dyaw > 0 else 'counterclockwise'}")
    return "\n".join(lines)


EVALUATOR_PROMPT = (
    "You check drone programs. Given an instruction and the moves a program made, starting from "
    "heading north, answer YES if the moves do exactly what the instruction asks, in order, and NO "
    "otherwise. After NO, list the differences in one short paragraph."
)
_VERDICT = re.compile(r"\b(YES|NO)\b", re.IGNORECASE)


@dataclass
class GsceAnswer:
    text: str  # the last program the endpoint wrote, as it wrote it
    transcript: list[dict]  # each round's program, or its moves, verdict and whether it was accepted
    prompt_tokens: int
    completion_tokens: int


def gsce_program(endpoint: ChatEndpoint, instruction: str, temperature: float = 0.0, rounds: int = 0,
                 max_tokens: int = 512) -> GsceAnswer:
    """A program for ``instruction`` from the GSCE-style system prompt; ``rounds`` > 0 adds the
    corrective loop (generate, rehearse, describe, evaluate YES/NO, refine)."""
    tokens = {"prompt_tokens": 0, "completion_tokens": 0}

    def chat(messages: list[dict], temperature: float, max_tokens: int) -> str:
        text, usage = endpoint.chat(messages, temperature, max_tokens)
        for key in tokens:
            tokens[key] += usage.get(key, 0)
        return text

    messages = chat_messages(instruction, "gsce")
    text = chat(messages, temperature, max_tokens)
    transcript: list[dict] = [{"round": 0, "program": text}]
    for round_number in range(1, rounds + 1):
        flight = rehearse(text)  # parse_program strips markdown fences
        moves = (f"The program failed: {flight.error}" if flight.error is not None
                 else describe_actions(flight.call_transitions))
        verdict_text = chat([{"role": "system", "content": EVALUATOR_PROMPT},
                             {"role": "user", "content": f"Instruction: {instruction}\nMoves:\n{moves}"}],
                            0.0, 200)
        verdict = _VERDICT.search(verdict_text)
        accepted = verdict is not None and verdict.group(1).upper() == "YES" and flight.error is None
        transcript.append({"round": round_number, "moves": moves, "verdict": verdict_text, "accepted": accepted})
        if accepted:
            break
        messages = messages + [
            {"role": "assistant", "content": text},
            {"role": "user", "content": f"That program made these moves:\n{moves}\nA reviewer said: "
                                        f"{verdict_text.strip()}\nWrite the corrected program."}]
        text = chat(messages, temperature, max_tokens)
        transcript.append({"round": round_number, "program": text})
    return GsceAnswer(text, transcript, tokens["prompt_tokens"], tokens["completion_tokens"])
