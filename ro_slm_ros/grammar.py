"""The program language as a GBNF grammar, for grammar-constrained decoding in llama.cpp.

``program_grammar(api)`` derives it from a profile's skill contract (each skill's name and arity)
and the executor's whitelists and operator tables (``math`` functions and constants, builtins,
arithmetic and comparisons), so decoding can only
write calls that exist. It covers the syntax of docs/program-language.md that the fine-tuned models
write, in at most ``MAX_BLOCK_DEPTH`` indentation levels and one statement per line; the executor
still checks everything (names, bounds, the rest of the whitelist) after decoding.
"""
from __future__ import annotations

import ast
import ctypes
import os
import weakref

import numpy as np

from .contract import SkillApi
from .executor import BINARY_OPERATIONS, BUILTINS, COMPARISONS, MATH_CONSTANTS, MATH_FUNCTIONS

MAX_BLOCK_DEPTH = 4
INDENT = "    "
_TOKEN_DATA = np.dtype([("id", np.intc), ("logit", np.single), ("p", np.single)], align=True)  # llama_token_data


def _symbol(operator: ast.AST) -> str:
    """How Python writes an operator node (``ast.FloorDiv()`` -> ``//``)."""
    a, b = ast.Name("a"), ast.Name("b")
    if isinstance(operator, ast.operator):
        expression = ast.BinOp(a, operator, b)
    elif isinstance(operator, ast.boolop):
        expression = ast.BoolOp(operator, [a, b])
    else:
        expression = ast.Compare(a, [operator], [b])
    return ast.unparse(expression).split()[1]


# the operators the executor evaluates, as they are written
ARITHMETIC = tuple(_symbol(operator()) for operator in BINARY_OPERATIONS)
AUGMENTED_OPERATORS = tuple(f"{symbol}=" for symbol in ARITHMETIC)
BINARY_OPERATORS = (*ARITHMETIC, *(_symbol(operator()) for operator in COMPARISONS),
                    _symbol(ast.And()), _symbol(ast.Or()))


def _literal(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _factored(words: dict[str, str]) -> str:
    """One GBNF group for literal ``words``, each followed by its continuation (GBNF text, or
    empty), factored by shared prefixes: llama.cpp's grammar engine keeps one parse stack per open
    alternative and tests every vocabulary token against each, so a prefix tree keeps one stack
    where a flat list of words would keep one per word."""
    ends = [continuation for word, continuation in words.items() if not word]
    rest = {word: continuation for word, continuation in words.items() if word}
    alternatives = [continuation for continuation in ends if continuation]
    for first in sorted({word[0] for word in rest}):
        group = {word: continuation for word, continuation in rest.items() if word[0] == first}
        prefix = os.path.commonprefix(list(group))
        tail = _factored({word[len(prefix):]: continuation for word, continuation in group.items()})
        alternatives.append(f"{_literal(prefix)} {tail}".strip())
    optional = any(not continuation for continuation in ends)
    if not alternatives:
        return ""
    if len(alternatives) == 1 and not optional:
        return alternatives[0]
    return "(" + " | ".join(alternatives) + ")" + ("?" if optional else "")


def _skill_calls(api: SkillApi) -> str:
    return _literal(f"{api.object_name}.") + " " + _factored({
        f"{name}(": " ".join([' "," ws '.join(["expr"] * len(skill.params)), '")"']).strip()
        for name, skill in api.skills.items()})


def _block_rules(depth: int) -> list[str]:
    """Statements at ``depth``, each after its indentation: ``stmt-N`` ends with its newline,
    ``last-N`` is the program's last and may end without one (the model's end of text comes right
    after its last character)."""
    if depth == MAX_BLOCK_DEPTH - 1:
        return [f"stmt-{depth} ::= simple nl", f"last-{depth} ::= simple nl?"]
    inner = depth + 1
    here, indent = (_literal(INDENT * depth) + " " if depth else ""), _literal(INDENT * inner)
    branch = f"{here}elif-header nl body-{inner}"
    return [
        f"stmt-{depth} ::= simple nl | header nl body-{inner} ({branch})* ({here}\"else:\" nl body-{inner})?",
        f"last-{depth} ::= simple nl? | header nl last-body-{inner}"
        f" | header nl body-{inner} ({branch})* ({here}elif-header | {here}\"else:\") nl last-body-{inner}",
        f"body-{inner} ::= ({indent} stmt-{inner})+",
        f"last-body-{inner} ::= ({indent} stmt-{inner})* {indent} last-{inner}",
    ]


def program_grammar(api: SkillApi) -> str:
    """The GBNF text: root is a whole program for ``api``'s object (``aw``, ``gv``)."""
    call_rest = 'ws arguments? ws ")"'
    math_members = _factored({**{f"{name}(": call_rest for name in MATH_FUNCTIONS},
                              **{name: "" for name in MATH_CONSTANTS}})
    rules = [
        "root ::= blank* (stmt-0 blank*)* last-0",
        "blank ::= nl",
        "nl ::= \"\\n\"",
        "ws ::= \" \"?",
        "simple ::= \"import math\" | \"pass\" | \"break\" | \"continue\" | call | targets ws \"=\" ws arguments"
        f" | target ws {_factored({op: '' for op in AUGMENTED_OPERATORS})} ws expr",
        "header ::= \"for \" targets \" in \" expr \":\" | \"if \" expr \":\"",
        "elif-header ::= \"elif \" expr \":\"",
        "targets ::= target (\",\" ws target)* | \"(\" target (\",\" ws target)* \")\"",
        "target ::= name (\"[\" expr \"]\")*",
        "expr ::= disjunction (\" if \" disjunction \" else \" expr)?",
        f"disjunction ::= unary (ws {_factored({op: '' for op in BINARY_OPERATORS})} ws unary)*",
        "unary ::= (\"-\" | \"+\" | \"not \")* postfix",
        "postfix ::= atom (\"[\" expr \"]\")*",
        "atom ::= number | string | fstring | call | name | \"(\" (expr items?)? \")\" | \"[\" (expr (items | loops)?)? \"]\"",
        "items ::= (\",\" ws expr)+ \",\"? | \",\"",
        "loops ::= (\" for \" targets \" in \" disjunction (\" if \" disjunction)*)+",
        f"call ::= {_skill_calls(api)} | \"math.\" {math_members} | "
        f"{_factored({f'{name}(': call_rest for name in BUILTINS})}",
        "arguments ::= expr (\",\" ws expr)*",
        "name ::= [a-zA-Z] [a-zA-Z0-9_]*",
        "number ::= ((\"0\" | [1-9] [0-9]*) (\".\" [0-9]*)? | \".\" [0-9]+) ([eE] [-+]? [0-9]+)?",  # 090 is a syntax error in Python
        "string ::= \"\\\"\" [^\"\\\\\\n]* \"\\\"\" | \"'\" [^'\\\\\\n]* \"'\"",
        "fstring ::= \"f\\\"\" ([^\"{}\\\\\\n] | \"{\" expr format-spec? \"}\")* \"\\\"\"",
        "format-spec ::= \":\" [<>^]? [0-9]? [0-9]? (\".\" [0-9] [0-9]?)? [fdeg%]?",
    ]
    for depth in range(MAX_BLOCK_DEPTH):
        rules += _block_rules(depth)
    return "\n".join(rules) + "\n"


class GrammarMatcher:
    """A grammar in llama.cpp's own grammar engine, on a model's vocabulary: whether a text is in it
    (``first_refused``), and greedy decoding under it (``greedy_first``). Tokens go one by one
    through a grammar sampler, which gives a token the grammar forbids logit -inf."""

    def __init__(self, llm, grammar: str):
        """``llm``: a ``llama_cpp.Llama`` (``vocab_only`` is enough to match texts)."""
        import llama_cpp

        self._api = llama_cpp
        self._llm = llm
        self._vocab = self._api.llama_model_get_vocab(llm.model)
        self._grammar = grammar.encode()
        probe = self._sampler()
        if not probe:
            raise ValueError("llama.cpp could not parse the grammar")
        self._api.llama_sampler_free(probe)

    def _sampler(self):
        return self._api.llama_sampler_init_grammar(self._vocab, self._grammar, b"root")

    def _allowed(self, sampler, token: int) -> bool:
        data = (self._api.llama_token_data * 1)(self._api.llama_token_data(token, 0.0, 0.0))
        candidates = self._api.llama_token_data_array(data, 1, -1, False)
        self._api.llama_sampler_apply(sampler, ctypes.byref(candidates))
        return data[0].logit != float("-inf")

    def _masked(self, sampler, scores: np.ndarray) -> np.ndarray:
        """``scores`` with -inf on every token the grammar refuses next."""
        data = (self._api.llama_token_data * len(scores))()
        view = np.frombuffer(data, dtype=_TOKEN_DATA)
        view["id"] = np.arange(len(scores))
        view["logit"] = scores
        self._api.llama_sampler_apply(sampler, ctypes.byref(self._api.llama_token_data_array(data, len(scores), -1, False)))
        return view["logit"].copy()

    def greedy_first(self) -> "GreedyFirst":
        """A logits processor for one greedy generation under the grammar (``GreedyFirst``)."""
        return GreedyFirst(self)

    def first_refused(self, text: str) -> str | None:
        """None if the grammar accepts the whole of ``text`` and then the end of text; else the text up
        to and including the first refused token (``<end>`` for the end)."""
        sampler = self._sampler()
        try:
            done = ""
            for token in self._llm.tokenize(text.encode(), add_bos=False, special=False):
                piece = self._llm.detokenize([token]).decode("utf-8", "replace")
                if not self._allowed(sampler, token):
                    return done + piece
                self._api.llama_sampler_accept(sampler, token)
                done += piece
            return None if self._allowed(sampler, self._llm.token_eos()) else done + "<end>"
        finally:
            self._api.llama_sampler_free(sampler)


class GreedyFirst:
    """Greedy decoding under a grammar at almost the unconstrained rate, as llama.cpp's own common
    sampler does it: the model's best token is checked alone, and only a refused one makes the
    grammar mask the whole vocabulary. llama-cpp-python's ``grammar=`` masks the whole vocabulary
    before every token: 0.17 to 0.22 of the merged model's decode rate here, against 0.81 this way
    (docs/results.md). Both give the same greedy program (``argmax`` of the masked scores is the
    best token whenever the grammar allows it).

    A ``llama_cpp.LogitsProcessor`` for one generation, without a draft model: at each call the
    model has evaluated exactly the prompt and the tokens chosen so far, which it accepts into the
    grammar before choosing.
    """

    def __init__(self, matcher: GrammarMatcher):
        self._matcher = matcher
        self._sampler = matcher._sampler()
        weakref.finalize(self, matcher._api.llama_sampler_free, self._sampler)
        self._accepted_up_to: int | None = None  # input_ids before this index are the prompt or accepted
        self.masked_tokens = 0  # the tokens where the grammar refused the best one

    def __call__(self, input_ids: np.ndarray, scores: np.ndarray) -> np.ndarray:
        if self._accepted_up_to is None:
            self._accepted_up_to = len(input_ids)
        for token in input_ids[self._accepted_up_to:]:
            self._matcher._api.llama_sampler_accept(self._sampler, int(token))
        self._accepted_up_to = len(input_ids)
        if self._matcher._allowed(self._sampler, int(np.argmax(scores))):
            return scores
        self.masked_tokens += 1
        return self._matcher._masked(self._sampler, scores)
