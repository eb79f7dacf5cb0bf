"""Code models: instruction in, program text out. ``LlamaCppModel`` runs a GGUF on the CPU."""
from __future__ import annotations

import contextlib
import io
import logging
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from . import config
from .grammar import GrammarMatcher, program_grammar
from .profiles import PROFILES
from .prompt import chat_messages, program_text, untemplated_chat_format


@dataclass(frozen=True)
class Decision:
    """One token of a greedy generation: at completion token ``step`` (0 is the first; the last
    one ends the answer) it took ``token`` over ``runner_up`` by ``margin``, their logit
    difference (small: a close call)."""
    step: int
    token: int
    runner_up: int
    margin: float


@dataclass(frozen=True)
class Branch:
    """A greedy generation to decode again with one decision overruled: it takes ``prefix`` (the
    tokens before ``at``) again, ``at.runner_up`` instead of ``at.token``, and then goes on greedily."""
    prefix: tuple[int, ...]
    at: Decision

    @classmethod
    def of(cls, decisions: tuple[Decision, ...], at: Decision) -> "Branch":
        return cls(tuple(decision.token for decision in decisions[:at.step]), at)


@dataclass(frozen=True)
class Generation:
    text: str
    prompt_tokens: int
    completion_tokens: int
    prefill_s: float
    total_s: float
    prompt_style: str = ""  # the style the text was written under: a table style's text is not yet a program
    sampled: bool = False  # drawn at a temperature above 0, so it has no greedy decisions

    @property
    def code(self) -> str:
        return program_text(self.text, self.prompt_style)

    @property
    def decode_s(self) -> float:
        return max(self.total_s - self.prefill_s, 0.0)

    def timings(self) -> dict[str, float]:
        return {
            "generation_s": round(self.total_s, 3),
            "prefill_s": round(self.prefill_s, 3),
            "prompt_tokens": self.prompt_tokens,
            "completion_tokens": self.completion_tokens,
            "prefill_tokens_per_s": round(self.prompt_tokens / self.prefill_s, 1) if self.prefill_s else 0.0,
            "decode_tokens_per_s": round(self.completion_tokens / self.decode_s, 1) if self.decode_s else 0.0,
        }


class CodeModel(Protocol):
    def generate(self, instruction: str, temperature: float | None = None, seed: int | None = None,
                 branch: Branch | None = None) -> Generation:
        """One program; ``temperature`` and ``seed`` override the model's own for this call. With
        ``branch`` (made from this model's ``decisions``), the greedy program that it describes."""

    def decisions(self, generation: Generation) -> tuple[Decision, ...]:
        """The greedy decisions behind ``generation``, the model's latest; () where they are
        unknown (a sampled generation, or a model that cannot tell)."""


class _Follow:
    """A llama.cpp logits processor that steers one greedy generation along a ``Branch``: at
    completion step k it leaves only the branch's k-th token (its prefix, then the runner-up), and
    after the branch it changes nothing. Taking the prefix again, rather than trusting the second
    decoding to repeat it, keeps the candidate one decision away from the first program even where
    llama.cpp's arithmetic differs between the two runs."""

    def __init__(self, branch: Branch):
        self.tokens = (*branch.prefix, branch.at.runner_up)
        self.prompt_tokens: int | None = None

    def __call__(self, input_ids: np.ndarray, scores: np.ndarray) -> np.ndarray:
        if self.prompt_tokens is None:
            self.prompt_tokens = len(input_ids)
        step = len(input_ids) - self.prompt_tokens
        if step < len(self.tokens):
            token = self.tokens[step]
            kept = scores[token]
            scores[:] = -np.inf
            scores[token] = kept
        return scores


def _decision(step: int, scores: np.ndarray, token: int) -> Decision:
    """The decision of ``token`` among ``scores`` (the logits it was drawn from)."""
    others = scores.copy()
    others[token] = -np.inf
    runner_up = int(np.argmax(others))
    return Decision(step, token, runner_up, float(scores[token] - others[runner_up]))


_GGML_LOG_LEVEL_ERROR = 4
_llama_log_callback = None  # kept referenced: llama.cpp holds a pointer to it


def _route_llama_log() -> None:
    """Send llama.cpp's own log to Python logging, errors only. Its ``verbose=False`` mode would
    instead point the process's fd 1 and 2 at /dev/null while a model loads, and with them every
    other thread's output (the node's log lines)."""
    global _llama_log_callback
    if _llama_log_callback is not None:
        return
    import llama_cpp

    @llama_cpp.llama_log_callback
    def forward(level, text, user_data):
        if level == _GGML_LOG_LEVEL_ERROR:
            logging.getLogger("llama_cpp").error(text.decode("utf-8", "replace").rstrip())

    _llama_log_callback = forward
    llama_cpp.llama_log_set(forward, None)


class LlamaCppModel:
    """A GGUF model (with an optional GGUF LoRA adapter) run by llama.cpp."""

    def __init__(self, model_path: Path, lora_path: Path | None = None, prompt_style: str = "gsce",
                 n_threads: int = 2, n_ctx: int = 2048, temperature: float = 0.0,
                 max_tokens: int = 384, seed: int = 0, prompt_lookup_tokens: int = 0, grammar: str = ""):
        """``prompt_lookup_tokens``: draft this many tokens by prompt lookup (n-gram matches in the
        text so far; the model verifies them, so greedy output is unchanged); 0 drafts none.
        ``grammar``: GBNF text that every answer must match (``grammar.program_grammar``); empty: none."""
        from llama_cpp import Llama, LlamaGrammar
        from llama_cpp.llama_speculative import LlamaPromptLookupDecoding

        for path in (model_path, lora_path):
            if path is not None and not Path(path).is_file():
                raise FileNotFoundError(f"model file not found: {path}")
        self.model_path = Path(model_path)
        self.lora_path = Path(lora_path) if lora_path else None
        self.prompt_style = prompt_style
        self.temperature = temperature
        self.max_tokens = max_tokens
        self.grammar = grammar
        self._grammar = LlamaGrammar.from_string(grammar) if grammar else None
        _route_llama_log()
        with contextlib.redirect_stderr(io.StringIO()):  # the Python side of the verbose load report
            self._llm = Llama(model_path=str(model_path), lora_path=str(lora_path) if lora_path else None,
                              n_threads=n_threads, n_ctx=n_ctx, seed=seed, verbose=True,
                              draft_model=LlamaPromptLookupDecoding(num_pred_tokens=prompt_lookup_tokens)
                              if prompt_lookup_tokens > 0 else None)
        self._llm.verbose = False
        self._grammar_matcher = GrammarMatcher(self._llm, grammar) if grammar else None
        if "tokenizer.chat_template" not in self._llm.metadata:
            self._llm.chat_handler = self._untemplated_chat_handler()

    def _untemplated_chat_handler(self):
        """The chat format of a base GGUF that carries no template (``prompt.UNTEMPLATED_CHAT_FORMATS``),
        rather than llama-cpp-python's llama-2 fallback, which the fine-tune never saw."""
        from llama_cpp.llama_chat_format import Jinja2ChatFormatter

        template = untemplated_chat_format(self._llm.metadata.get("general.architecture"), self.model_path)
        token_text = self._llm._model.token_get_text
        return Jinja2ChatFormatter(template,
                                   eos_token=token_text(self._llm.token_eos()),
                                   bos_token=token_text(self._llm.token_bos())).to_chat_handler()

    @classmethod
    def from_params(cls, params: dict[str, Any]) -> "LlamaCppModel":
        """The model that the ``model.*`` parameters choose (see ``config.model_choice``): with
        ``model.merge_adapter``, the base with the adapter merged in (``merge.ensure_merged``), built
        first if the cache lacks it."""
        choice = config.model_choice(params)
        path, lora_path = choice.path, choice.lora_path
        if choice.merge_adapter and lora_path is not None:
            from .merge import ensure_merged
            # a warning: a build delays the first program by seconds, and it shows with no logging set up
            path = ensure_merged(path, lora_path, log=logging.getLogger(__name__).warning)
            lora_path = None
        return cls(path, lora_path, choice.prompt_style, params["model.n_threads"],
                   params["model.n_ctx"], params["model.temperature"], params["model.max_tokens"],
                   params["model.seed"], params["model.prompt_lookup_tokens"],
                   program_grammar(PROFILES[params["robot.profile"]].api) if params["model.grammar"] else "")

    def generation_tokens(self, generation: Generation) -> tuple[list[int], int] | None:
        """The last generation's tokens as llama.cpp evaluated them, the prompt and then the completion
        that detokenizes to its text, and the prompt's length; None where they cannot be told apart.
        ``Generation.completion_tokens`` counts streamed pieces, which are not always tokens (text
        that may begin a stop string is held back and sent with the next piece), a run cut at
        ``max_tokens`` leaves its last token unevaluated, and prompt lookup leaves rejected draft
        tokens after the completion."""
        context = list(self._llm.input_ids[:self._llm.n_tokens])
        wanted, pieces = generation.text.encode(), generation.completion_tokens
        for end in range(len(context), max(len(context) - 40, 0), -1):
            guess = end - pieces
            for start in sorted(range(max(guess - 8, 1), min(guess + 8, end) + 1), key=lambda k: abs(k - guess)):
                if self._llm.detokenize(context[start:end]) == wanted:
                    return context[:end], start
        return None

    def decisions(self, generation: Generation) -> tuple[Decision, ...]:
        """The decisions of a greedy ``generation``, the latest (one per completion token, and the
        end): its completion is evaluated again, ``n_batch`` tokens at a time, with the logits of
        every position kept, so a generation pays for this only when self-correction asks. () for
        a sampled generation, one cut at ``max_tokens`` (it has no end), under prompt lookup (a
        branch cannot be followed under drafting) or the grammar (the raw logits are not what it
        chose from), or where the tokens cannot be told apart or llama.cpp refuses the replay."""
        if (generation.sampled or generation.completion_tokens >= self.max_tokens
                or self._llm.draft_model is not None or self._grammar is not None):
            return ()
        found = self.generation_tokens(generation)
        if found is None:
            return ()
        tokens, start = found
        context, batch, size = self._llm._ctx, self._llm._batch, self._llm.n_batch
        if not context.kv_cache_seq_rm(-1, start - 1, -1):
            return ()
        self._llm.n_tokens = start - 1  # what the cache holds until the replay is done
        vocabulary = self._llm.n_vocab()
        decisions = []
        for first in range(start - 1, len(tokens), size):
            chunk = tokens[first:first + size]
            batch.set_batch(chunk, n_past=first, logits_all=True)
            try:
                context.decode(batch)
            except RuntimeError:
                return ()
            self._llm.n_tokens = first + len(chunk)
            for row in range(len(chunk)):  # row ``row`` predicts the token at first + row + 1
                scores = np.ctypeslib.as_array(context.get_logits_ith(row), shape=(vocabulary,))
                position = first + row + 1
                token = tokens[position] if position < len(tokens) else int(np.argmax(scores))
                decisions.append(_decision(position - start, scores, token))
        return tuple(decisions)

    def generate(self, instruction: str, temperature: float | None = None, seed: int | None = None,
                 branch: Branch | None = None) -> Generation:
        from llama_cpp import LogitsProcessorList

        started = time.monotonic()
        first_token_at = None
        pieces: list[str] = []
        completion_tokens = 0
        temperature = 0.0 if branch is not None else self.temperature if temperature is None else temperature
        processors = [_Follow(branch)] if branch is not None else []
        constraint = {}
        if self._grammar is not None:
            if temperature == 0 and self._llm.draft_model is None:
                processors.append(self._grammar_matcher.greedy_first())
            else:  # a sampled or drafted token is not the best one alone: mask every token
                constraint["grammar"] = self._grammar
        if processors:
            constraint["logits_processor"] = LogitsProcessorList(processors)
        stream = self._llm.create_chat_completion(
            messages=chat_messages(instruction, self.prompt_style), temperature=temperature,
            max_tokens=self.max_tokens, seed=seed, stream=True, **constraint)
        for chunk in stream:
            delta = chunk["choices"][0]["delta"].get("content")
            if delta:
                if first_token_at is None:
                    first_token_at = time.monotonic()
                pieces.append(delta)
                completion_tokens += 1
        finished = time.monotonic()
        prompt_tokens = self._llm.n_tokens - completion_tokens
        return Generation("".join(pieces), max(prompt_tokens, 0), completion_tokens,
                          (first_token_at or finished) - started, finished - started, self.prompt_style,
                          temperature > 0)
