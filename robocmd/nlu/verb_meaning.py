"""Verbs by meaning: a verb the lexicon does not list, read as a listed verb that means the same, by WordNet 3.0.

The lexicon knows the verbs training saw and FrameNet's lexical units of each frame (grammars/frame_verbs.tsv). People
use others: "trail the man", "lead her to the sofa", "hand me the cup". WordNet groups verbs into senses (synsets)
and links each sense to the more general one it is a way of doing (its hypernym): "trail" (chase, go after) is a
way to "follow"; "hand" (pass, give) shares a sense with "give". A verb the lexicon does not list is read as the
listed verb it is linked to, when

- one of its first ``MAX_SENSES`` senses (WordNet orders them most frequent first) is, or reaches within ``MAX_STEPS``
  hypernym step, a sense of a listed verb, and
- that sense is what the listed verb means first (``KNOWN_SENSES``): "take" has 42 senses, and "lead" shares its third
  ("take somebody somewhere"), "understand" shares the second of "see": neither is read as that verb;
- the link does not go up through a sense as general as "move" (more than ``MAX_SPREAD`` senses below it).

The closest link wins: fewest senses down the unknown verb's list, then fewest steps, then fewest down the listed
verb's. The read is reported (``VerbMatch``), so the trace can say how a verb was understood.

The database is Debian's wordnet-base (/usr/share/wordnet, installed by scripts/install.sh) or ``$WORDNET_DIR``; only
index.verb, data.verb and verb.exc are read. Without them no verb is matched by meaning, and the grammar reads the
verbs the lexicon lists, as before.

    >>> meaning = VerbMeaning.default({"follow", "give", "take"})     # doctest: +SKIP
    >>> meaning.match("trail")                                        # doctest: +SKIP
    VerbMatch(verb='trail', known='follow', how='hypernym, 1 step')
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

DEFAULT_DIR = Path("/usr/share/wordnet")
FILES = ("index.verb", "data.verb", "verb.exc")
MAX_SENSES = 3   # the senses of the unknown verb that count: WordNet's first three, by frequency
KNOWN_SENSES = 1  # the senses of the listed verb that count: its most frequent one, what it means first
MAX_STEPS = 1    # hypernym steps from the unknown verb's sense to the listed verb's
MAX_SPREAD = 40  # the most senses below a listed verb's sense that a hypernym link may go through
# WordNet's verb endings (morphy): ending -> what replaces it, tried in order ("carries" -> "carry", "guided" -> "guide")
VERB_DETACHMENT = (("ies", "y"), ("es", "e"), ("es", ""), ("ed", "e"), ("ed", ""), ("ing", "e"), ("ing", ""), ("s", ""))


@dataclass(frozen=True)
class VerbMatch:
    """An unknown ``verb`` read as the listed verb ``known``; ``how`` says by which link."""
    verb: str
    known: str
    how: str


class WordNetVerbs:
    """The verb part of a WordNet database folder: a verb's senses, a sense's words and its hypernyms."""

    def __init__(self, folder: str | Path):
        folder = Path(folder)
        missing = [name for name in FILES if not (folder / name).is_file()]
        if missing:
            raise FileNotFoundError(f"WordNet: {folder} has no {', '.join(missing)}; install Debian's wordnet-base "
                                    "(bash scripts/install.sh does it), or set WORDNET_DIR to a WordNet 3.0 folder")
        self.index: dict[str, tuple[str, ...]] = {}
        for line in (folder / "index.verb").read_text(encoding="utf-8").splitlines():
            if line.startswith(" "):  # the licence header
                continue
            parts = line.split()
            n_pointers = int(parts[3])
            self.index[parts[0]] = tuple(parts[6 + n_pointers:])  # lemma pos synset_cnt p_cnt [ptr...] sense_cnt tagsense_cnt offsets
        self.exceptions: dict[str, str] = {}
        for line in (folder / "verb.exc").read_text(encoding="utf-8").splitlines():
            parts = line.split()
            if len(parts) >= 2:
                self.exceptions.setdefault(parts[0], parts[1])
        # every sense: its words and its hypernyms (13.8 k lines, read whole: the spread below needs all of them)
        self.synsets: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {}
        for line in (folder / "data.verb").read_text(encoding="utf-8").splitlines():
            if line.startswith(" "):
                continue
            parts = line.split()
            n_words = int(parts[3], 16)
            words = tuple(parts[4 + 2 * k].lower() for k in range(n_words))
            at = 4 + 2 * n_words
            pointers = [parts[at + 1 + 4 * k: at + 5 + 4 * k] for k in range(int(parts[at]))]
            self.synsets[parts[0]] = (words, tuple(p[1] for p in pointers if p[0] == "@" and p[2] == "v"))
        self.spread = _spread(self.synsets)

    def lemma(self, word: str) -> str | None:
        """The base form WordNet lists for ``word`` ("carried" -> "carry"), or None when it lists none."""
        if word in self.index:
            return word
        if word in self.exceptions:
            return self.exceptions[word]
        for ending, base in VERB_DETACHMENT:
            if word.endswith(ending) and word[: -len(ending)] + base in self.index:
                return word[: -len(ending)] + base
        return None

    def senses(self, word: str) -> tuple[str, ...]:
        lemma = self.lemma(word)
        return self.index.get(lemma, ()) if lemma else ()

    def hypernyms(self, offset: str) -> tuple[str, ...]:
        return self.synsets[offset][1] if offset in self.synsets else ()


class VerbMeaning:
    """Reads an unknown verb as one of ``known`` (the lexicon's verbs) by WordNet (module docstring)."""

    def __init__(self, known: set[str], wordnet: WordNetVerbs | None):
        self.known = frozenset(v for v in known if " " not in v)
        self.wordnet = wordnet
        self._memo: dict[tuple[str, bool], VerbMatch | None] = {}
        # each listed verb's own first senses: a link counts only through one of them
        self._known_senses: dict[str, dict[str, int]] = {}
        if wordnet:
            for verb in self.known:
                for rank, offset in enumerate(wordnet.senses(verb)[:KNOWN_SENSES]):
                    self._known_senses.setdefault(offset, {})[verb] = rank

    @classmethod
    def default(cls, known: set[str]) -> VerbMeaning:
        return cls(known, _default_wordnet(os.environ.get("WORDNET_DIR") or str(DEFAULT_DIR)))

    def match(self, word: str, first_sense: bool = False) -> VerbMatch | None:
        """The listed verb that ``word`` means, or None (a listed verb itself, a word WordNet has no verb for, or
        one no close sense links). ``first_sense``: only through the word's most frequent sense, as a sense it
        shares (a phrasal verb, "go_after", whose other senses are its words' own)."""
        if self.wordnet is None or word in self.known or word not in self.wordnet.index:
            return None  # a listed verb, or not a verb's base form: a command's verb is ("bringing" names no action)
        key = (word, first_sense)
        if key not in self._memo:
            self._memo[key] = self._match(word, 1 if first_sense else MAX_SENSES, 0 if first_sense else MAX_STEPS)
        return self._memo[key]

    def _match(self, word: str, senses: int, max_steps: int) -> VerbMatch | None:
        best = None
        for rank, offset in enumerate(self.wordnet.senses(word)[:senses]):
            frontier, seen = [offset], {offset}
            for steps in range(max_steps + 1):
                for sense in frontier:
                    if steps and self.wordnet.spread.get(sense, 0) > MAX_SPREAD:
                        continue  # a sense as general as "move" or "go" is no evidence of one action
                    for verb, known_rank in self._known_senses.get(sense, {}).items():
                        key = (steps, rank, known_rank, verb)
                        if best is None or key < best:
                            best = key
                frontier = [h for sense in frontier for h in self.wordnet.hypernyms(sense) if h not in seen]
                seen.update(frontier)
        if best is None:
            return None
        steps, rank, _, verb = best
        how = "a shared sense" if steps == 0 else f"hypernym, {steps} step{'s' * (steps > 1)}"
        return VerbMatch(word, verb, f"WordNet: {how} (its sense {rank + 1})")


def _spread(synsets: dict[str, tuple[tuple[str, ...], tuple[str, ...]]]) -> dict[str, int]:
    """Per sense, how many senses lie below it (its hyponyms, theirs, ...): how general it is."""
    below: dict[str, set[str]] = {}
    for offset, (_, hypernyms) in synsets.items():
        for h in hypernyms:
            below.setdefault(h, set()).add(offset)
    sizes: dict[str, int] = {}

    def size(offset: str, path: frozenset = frozenset()) -> int:
        if offset not in sizes:
            kids = below.get(offset, set()) - path
            sizes[offset] = len(kids) + sum(size(k, path | {offset}) for k in kids)
        return sizes[offset]

    for offset in synsets:
        size(offset)
    return sizes


@lru_cache(maxsize=None)
def _default_wordnet(folder: str) -> WordNetVerbs | None:
    try:
        return WordNetVerbs(folder)
    except FileNotFoundError:
        return None
