"""Benchmark decontamination: exact and near-duplicate checks of instructions against every suite.

Text is normalised (lower case, number words to digits, unit and spelling variants folded,
punctuation dropped). A candidate is contaminated when its normalised text equals a benchmark
instruction's, when most of its word n-grams appear in one benchmark instruction (containment), or
when the two n-gram sets are close (Jaccard).
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from .language import NUMBER_WORDS

_FOLD = {"metres": "meters", "metre": "meters", "meter": "meters", "m": "meters", "deg": "degrees",
         "°": " degrees", "anticlockwise": "counterclockwise", "counter-clockwise": "counterclockwise",
         "backwards": "backward", "forwards": "forward", "upwards": "upward", "the": "", "a": "", "an": ""}
_WORDS_TO_DIGITS = {word: str(n) for n, word in NUMBER_WORDS.items() if " " not in word and "-" not in word}


def normalise(text: str) -> list[str]:
    text = text.lower().replace("°", " degrees ").replace("-", " ")
    words = re.findall(r"[a-z]+|\d+(?:\.\d+)?", text)
    out = []
    for word in words:
        word = _WORDS_TO_DIGITS.get(word, word)
        word = _FOLD.get(word, word)
        if word:
            out.append(word)
    return out


def ngrams(words: list[str], n: int) -> set[tuple[str, ...]]:
    if len(words) < n:
        return {tuple(words)} if words else set()
    return {tuple(words[i:i + n]) for i in range(len(words) - n + 1)}


@dataclass(frozen=True)
class Overlap:
    benchmark_id: str
    containment: float  # share of the candidate's n-grams found in that benchmark instruction
    jaccard: float
    exact: bool


@dataclass
class Decontaminator:
    benchmark: dict[str, str]  # id -> instruction
    n: int = 5
    max_containment: float = 0.5
    max_jaccard: float = 0.35

    def __post_init__(self):
        self._normalised = {key: " ".join(normalise(text)) for key, text in self.benchmark.items()}
        self._grams = {key: ngrams(normalise(text), self.n) for key, text in self.benchmark.items()}
        self._index: dict[tuple[str, ...], set[str]] = {}
        for key, grams in self._grams.items():
            for gram in grams:
                self._index.setdefault(gram, set()).add(key)

    def worst_overlap(self, text: str) -> Overlap:
        words = normalise(text)
        normalised = " ".join(words)
        grams = ngrams(words, self.n)
        shared: dict[str, int] = {}
        for gram in grams:
            for key in self._index.get(gram, ()):
                shared[key] = shared.get(key, 0) + 1
        exact = [key for key, value in self._normalised.items() if value == normalised]
        if exact:
            return Overlap(exact[0], 1.0, 1.0, True)
        if not shared:
            return Overlap("", 0.0, 0.0, False)
        # Each figure is the worst over the benchmark; ties go to the first id, so runs agree whatever
        # the hash seed (set iteration order) is.
        jaccard = max(count / max(len(grams | self._grams[k]), 1) for k, count in shared.items())
        key = min(shared, key=lambda k: (-shared[k], k))
        return Overlap(key, shared[key] / max(len(grams), 1), jaccard, False)

    def contaminated(self, overlap: Overlap) -> str | None:
        """The reason a candidate is excluded, or None."""
        if overlap.exact:
            return "exact"
        if overlap.containment >= self.max_containment:
            return "containment"
        if overlap.jaccard >= self.max_jaccard:
            return "jaccard"
        return None
