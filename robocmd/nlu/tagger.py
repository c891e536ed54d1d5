"""Sentence -> words -> tagged tokens, the grammar NLU's lexer.

The Earley parser does not lex: ``tokenize`` splits a sentence as HuRIC does, and
``WordTagger`` turns the words into tokens that each carry the *set* of grammar terminals
they match (robocmd/nlu/earley.py teaches the scanner to read a set). Base noun phrases
become one token each, so Earley runs over phrases, not words.

Example:
    tagger = WordTagger(parser.terminals)
    [t.value for t in tagger.tokens(tokenize("carry the red mug to the porch"))]
    -> ["carry", "the red mug", "to", "the porch"]
"""

from __future__ import annotations

import re

from lark import Token

from robocmd.text.verb_forms import ACTION_VERBS

_PUNCT = re.compile(r"[.!?;:\"()\[\]{}]+")


def tokenize(sentence: str) -> list[str]:
    """Lower-cased words as HuRIC splits them: commas kept as words, "'s" and "'d" split off.

    Example: tokenize("Take Vittorio's phone, please!") == ["take", "vittorio", "'s", "phone", ",", "please"]
    """
    text = _PUNCT.sub(" ", sentence.lower())
    text = re.sub(r"(\w)('s|'d|'ll|'re|'m|'ve|n't)\b", r"\1 \2", text)
    text = text.replace(",", " , ")
    return text.split()


_OPEN = frozenset({"WORD", "NOUN"})  # the tags of an open-class word
# Words before a determiner in one noun phrase: "all the plates", "both the books"
PREDETERMINERS = frozenset({"all", "both", "half"})
# Words after which a new clause begins ("and clean the mirror"), and the words that open its object
_CLAUSE_JOINS = frozenset({"and", "then"})
_OBJECT_OPENERS = frozenset({"the", "a", "an", "my", "your", "his", "her", "our", "their", "this", "that", "these",
                             "those", "it", "them", "some"})


def unknown_clause_verb(words: list[str], k: int, tags: frozenset) -> bool:
    """Whether ``words[k]`` is an action verb the grammar does not know that opens a clause of its own: after
    "and" or "then", before its object ("go to the hall and clean the mirror"). English puts no bare noun there,
    so it is no noun phrase ("the hall and clean"); the parse stops before it and the clause is skipped, as the
    command of an action the robot has no frame for.

    Example: unknown_clause_verb("go to the hall and clean the mirror".split(), 5, frozenset({"WORD", "NOUN"})) is True
    """
    return (tags == _OPEN and words[k] in ACTION_VERBS and k > 0 and words[k - 1] in _CLAUSE_JOINS
            and k + 1 < len(words) and words[k + 1] in _OBJECT_OPENERS)


class WordTagger:
    """Words -> tokens for the Earley parser, each carrying a set of the grammar's terminals.

    A word carries every terminal whose pattern matches the whole word; WORD (the open class)
    goes only to a word no other terminal matches, as Lark's basic lexer would retype a
    keyword, and a WORD word also carries NOUN. Then each maximal run DET* NUMBER? NOUN? WORD*
    with a head (NUMBER or a noun) becomes one NP token, a base noun phrase; a keyword noun
    may head a run only after a determiner or number ("the can"), and a word that is DET and
    PRON, like "her", opens a run only when a noun follows it directly, and a predeterminer ("all")
    opens one before a determiner ("all the plates"). A one-word NP keeps its word's own terminals;
    an action verb the grammar does not know, opening a clause after "and", keeps none
    (``unknown_clause_verb``). Tags are memoized per word; they depend on the grammar only.
    """

    def __init__(self, terminals):
        self.patterns = [(t.name, re.compile(t.pattern.to_regexp())) for t in terminals
                         if t.name not in ("WORD", "NP", "ANY")]
        self.cache: dict[str, frozenset] = {}

    def tags(self, word: str) -> frozenset:
        tags = self.cache.get(word)
        if tags is None:
            tags = frozenset(n for n, rx in self.patterns if rx.fullmatch(word)) or frozenset({"WORD"})
            if tags == {"WORD"}:
                tags = frozenset({"WORD", "NOUN"})
            self.cache[word] = tags
        return tags

    def word_tags(self, words: list[str]) -> list[frozenset]:
        """Each word's terminals in its sentence: ``tags``, but none for an unknown action verb that opens a clause
        (``unknown_clause_verb``), so that no rule of the grammar reads it."""
        return [frozenset() if unknown_clause_verb(words, k, t) else t
                for k, t in enumerate(self.tags(w) for w in words)]

    def chunks(self, words: list[str], tags: list[frozenset] | None = None) -> list[tuple[int, int]]:
        """The (start, end) word spans of the tokens: NP runs and single words, in order. ``tags``: ``word_tags(words)``,
        when the caller has them."""
        tags = self.word_tags(words) if tags is None else tags
        out, i, n = [], 0, len(words)
        while i < n:
            j = i
            while j < n and ("DET" in tags[j] and not (j + 1 < n and "PRON" in tags[j] and "DET" in tags[j + 1])
                             or words[j] in PREDETERMINERS and j + 1 < n and "DET" in tags[j + 1]):
                j += 1
            k = j
            if k < n and "NUMBER" in tags[k]:
                k += 1
            if k < n and "NOUN" in tags[k] and (k > i or tags[k] == _OPEN):  # "the left", "the can"
                k += 1
            while k < n and tags[k] == _OPEN:
                k += 1
            if k > j:  # a head: NUMBER and/or NOUNs after the determiners
                out.append((i, k))
                i = k
            else:
                out.append((i, i + 1))
                i += 1
        return out

    def tokens(self, words: list[str]) -> list[Token]:
        tokens, tags = [], self.word_tags(words)
        for s, e in self.chunks(words, tags):
            head = tags[s]
            if e - s > 1:
                kind = frozenset({"NP"})
            elif head & {"NOUN", "NUMBER"}:
                kind = head | {"NP"}
            else:
                kind = head
            tokens.append(Token(kind | {"ANY"}, " ".join(words[s:e]), start_pos=s, end_pos=e))
        return tokens
