"""The paper's LLM-teacher path, over any OpenAI-compatible endpoint (optional).

* F1: instructions from a system prompt with the paper's structure: role, policies,
  k demonstrations and the count wanted per complexity.
* F2: code through the corrective GSCE loop (generate, interpret, evaluate, correct), then our own
  simulator check (it runs, it moves, it passes the pre-flight limits).
* F3: a real-world rewrite with the paper's rules, re-checked so that it keeps every number of the
  original (a proxy for "no action added or lost") and states a frame.

Everything the teacher returns is parsed defensively; each rejection is counted by reason.
"""
from __future__ import annotations

import json
import random
import re
from collections import Counter
from dataclasses import dataclass, field

from ..chat_endpoint import ChatEndpoint, ChatEndpointError, gsce_program
from ..executor import strip_code_fences
from ..preflight import PlanRejected, check_plan
from ..rehearsal import rehearse
from ..safety import SafetyLimits
from .decontamination import normalise
from .programs import moved_actions, strip_comments

POLICIES = (
    "Move and rotate are the only actions.",
    "Every movement states its frame: the world frame or the drone's body frame.",
    "Rotation angles are multiples of 30 degrees, given as clockwise/counterclockwise or as face north/east/south/west.",
    "Distances are integers from 3 to 9 meters.",
    "Simple tasks have 1 to 5 actions; complex tasks fly square patterns (repeated, reversed, mirrored, shifted, "
    "at two altitudes, figure-8) with heading rules (face the direction of travel, face opposite, face the inside, "
    "or hold a fixed heading).",
)
AUGMENT_RULES = (
    "Rewrite the instruction as a real-world application scenario (an inspection, a survey, a patrol).",
    "Keep exactly the same actions in the same order, with the same numbers; add no action and drop none.",
    "State the frame (world frame or body frame) for every movement.",
    "Use plain words and write one paragraph.",
)
FRAME_WORDS = ("world", "body", "global")


def instruction_prompt(counts: dict[str, int], demonstrations: list[str]) -> list[dict]:
    wanted = ", ".join(f"{n} {level}" for level, n in counts.items())
    demos = "\n".join(f"- {d}" for d in demonstrations)
    system = ("You are an expert drone mission designer who writes task instructions for a drone that is already "
              "hovering.\nPolicies:\n" + "\n".join(f"- {p}" for p in POLICIES))
    user = (f"Examples:\n{demos}\n\nWrite new instructions: {wanted}. Reply with a JSON list of objects with "
            f"keys \"complexity\" and \"instruction\", and nothing else.")
    return [{"role": "system", "content": system}, {"role": "user", "content": user}]


def augment_prompt(instruction: str) -> list[dict]:
    system = "You rewrite drone instructions.\nRules:\n" + "\n".join(f"- {r}" for r in AUGMENT_RULES)
    return [{"role": "system", "content": system}, {"role": "user", "content": f"Instruction: {instruction}\nRewrite:"}]


_JSON_LIST = re.compile(r"\[.*\]", re.DOTALL)
_LINE_ITEM = re.compile(r"^\s*(?:\d+[.)]|[-*])\s+(.+)$", re.MULTILINE)


def parse_instructions(text: str) -> list[str]:
    """A JSON list of {"instruction": ...} or of strings; failing that, a numbered or bulleted list."""
    match = _JSON_LIST.search(text)
    if match:
        try:
            items = json.loads(match.group(0))
            found = [item.get("instruction") if isinstance(item, dict) else item for item in items]
            return [s.strip() for s in found if isinstance(s, str) and s.strip()]
        except (json.JSONDecodeError, AttributeError):
            pass
    return [m.strip().strip('"') for m in _LINE_ITEM.findall(text)]


def numbers_in(text: str) -> Counter:
    return Counter(word for word in normalise(text) if re.fullmatch(r"\d+(\.\d+)?", word))


@dataclass
class Teacher:
    endpoint: ChatEndpoint
    corrective_rounds: int = 2
    demonstrations: int = 3
    temperature: float = 0.7
    max_tokens: int = 1024
    rejected: Counter = field(default_factory=Counter)
    examples: list[dict] = field(default_factory=list)

    def _reject(self, reason: str, text: str) -> None:
        self.rejected[reason] += 1
        if len(self.examples) < 20:
            self.examples.append({"reason": reason, "text": text[:300]})

    def instructions(self, counts: dict[str, int], pool: list[str], rng: random.Random) -> list[str]:
        demos = rng.sample(pool, min(self.demonstrations, len(pool)))
        try:
            text, _ = self.endpoint.chat(instruction_prompt(counts, demos), self.temperature, self.max_tokens)
        except ChatEndpointError as err:
            self._reject("endpoint error", str(err))
            return []
        found = parse_instructions(text)
        if not found:
            self._reject("unparsable instruction list", text)
        good = []
        for instruction in found:
            if not 3 <= len(instruction.split()) <= 200:
                self._reject("instruction length", instruction)
            else:
                good.append(instruction)
        return good

    def program(self, instruction: str) -> tuple[str, list[list[float]]] | None:
        """Code from the corrective loop, accepted only if the evaluator agreed and our checks pass."""
        try:
            answer = gsce_program(self.endpoint, instruction, temperature=0.0, rounds=self.corrective_rounds,
                                  max_tokens=min(self.max_tokens, 512))
        except ChatEndpointError as err:
            self._reject("endpoint error", str(err))
            return None
        if not any(entry.get("accepted") for entry in answer.transcript):
            self._reject("corrective loop did not converge", answer.text)
            return None
        try:
            code = strip_comments(strip_code_fences(answer.text) + "\n")
        except (SyntaxError, ValueError):
            self._reject("code does not tokenize", answer.text)
            return None
        plan = rehearse(code)
        if plan.error is not None:
            self._reject("code fails in the simulator", str(plan.error))
            return None
        actions = moved_actions(plan.call_transitions)
        if not actions:
            self._reject("code does not move the drone", code)
            return None
        try:
            check_plan(plan, SafetyLimits())
        except PlanRejected as err:
            self._reject("pre-flight limits", str(err))
            return None
        return code, actions

    def augment(self, instruction: str) -> str | None:
        try:
            text, _ = self.endpoint.chat(augment_prompt(instruction), self.temperature, min(self.max_tokens, 400))
        except ChatEndpointError as err:
            self._reject("endpoint error", str(err))
            return None
        rewrite = " ".join(text.strip().strip('"').split())
        if len(rewrite.split()) < len(instruction.split()):
            self._reject("rewrite shorter than the instruction", rewrite)
        elif numbers_in(rewrite) != numbers_in(instruction):
            self._reject("rewrite changes the numbers", rewrite)
        elif not any(word in rewrite.lower() for word in FRAME_WORDS):
            self._reject("rewrite states no frame", rewrite)
        else:
            return rewrite
        return None

    def stats(self) -> dict:
        return {"rejected": dict(self.rejected), "rejected_examples": self.examples}
