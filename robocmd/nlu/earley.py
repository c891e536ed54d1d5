"""The grammar NLU's use of Lark's Earley parser, including the two internals it patches.

Lark 1.3.1 (pinned in pyproject.toml: re-check both patches before upgrading):

1. The scanner's terminal test (``earley.term_matcher``) is replaced by ``_match_tagged``: a
   token from the WordTagger carries a *set* of terminals, and the Earley scanner accepts a
   terminal when the set holds it. Lark's own test compares one token type.
2. The prediction table (``earley.predictions``) is swapped per sentence for one cut to the
   rules whose terminals occur in the sentence (``Pruner``): the same parses, a much smaller
   chart. The swap happens under a lock, since the parser is shared.

The lexer and post-lexer slots are Lark's public extension points: ``_PreTagged`` passes the
tagged tokens through, ``_KeepClasses`` keeps the word-class terminals no rule names.

Example:
    parser, pruner = build_parser(grammar_text)          # cached per grammar text
    forest = pruner.parse(parser, tokens, "start")      # Lark's packed forest (ambiguity="forest")
"""

from __future__ import annotations

import threading
from functools import lru_cache

from lark import Lark
from lark.lexer import Lexer


class _PreTagged(Lexer):
    """Lark's lexer slot: the words arrive already tagged (WordTagger), one token each."""

    def __init__(self, lexer_conf):
        pass

    def lex(self, tokens):  # Lark hands a custom lexer the parse() argument: our token list
        yield from tokens


def _match_tagged(term, token) -> bool:
    """Earley's terminal test: the token carries the terminal (a word may carry several)."""
    return term.name in token.type


class _KeepClasses:
    """Lark post-lexer slot, used only so that the word-class terminals that no rule names
    (DET, NUMBER, NOUN: the tagger's input for NP chunks) stay in the compiled grammar."""

    always_accept = ("DET", "NUMBER", "NOUN", "NP", "ANY")  # NP and ANY: made by the tagger

    def process(self, stream):
        return stream


@lru_cache(maxsize=8)
def build_parser(grammar_text: str) -> tuple[Lark, Pruner]:
    """One Lark instance (and its pruner) per grammar text: building costs ~0.1 s; parsers share it."""
    parser = _lark(grammar_text)
    return parser, Pruner(parser.parser.parser)


def _lark(grammar_text: str) -> Lark:
    parser = Lark(grammar_text, parser="earley", lexer=_PreTagged, postlex=_KeepClasses(), ambiguity="forest",
                  ordered_sets=False,  # plain sets: faster; readings are ranked by a total order, so still deterministic
                  start=["start", "robust"])
    parser.parser.parser.term_matcher = _match_tagged  # the Earley scanner's terminal test
    return parser


class _ViablePredictions(dict):
    """Earley's prediction table, restricted to the rules that can match this sentence.

    A rule can match only if every terminal it names is carried by some token of the sentence
    and every nonterminal in it can too (a fixpoint). The others can never complete, so
    leaving them out changes no parse; it only keeps the chart small: a sentence with "bring"
    and "to" predicts the frames of "bring" and the slots opened by "to", not all 18 frames.
    Filled lazily per nonterminal, from Lark's full table.
    """

    def __init__(self, full: dict, viable: set):
        super().__init__()
        self.full, self.viable = full, viable

    def __missing__(self, symbol):
        rules = [r for r in self.full[symbol] if r in self.viable]
        self[symbol] = rules
        return rules


class Pruner:
    """Per set of terminals present: the viable rules (a worklist fixpoint), memoized."""

    def __init__(self, earley):
        self.earley, self.full = earley, earley.predictions
        rules = {r for rs in self.full.values() for r in rs}
        self.rules = sorted(rules, key=lambda r: (r.origin.name, r.order, [x.name for x in r.expansion]))
        self.terms = {r: frozenset(x.name for x in r.expansion if x.is_term) for r in self.rules}
        self.users: dict[str, list] = {}
        for r in self.rules:
            for x in {x.name for x in r.expansion if not x.is_term}:
                self.users.setdefault(x, []).append(r)
        self.cache: dict[frozenset, _ViablePredictions] = {}
        self.lock = threading.Lock()

    def table(self, present: frozenset) -> _ViablePredictions:
        table = self.cache.get(present)
        if table is None:
            missing = {r: len({x.name for x in r.expansion if not x.is_term}) for r in self.rules
                       if self.terms[r] <= present}
            todo = [r for r, n in missing.items() if n == 0]
            viable, done = set(), set()
            while todo:
                rule = todo.pop()
                viable.add(rule)
                name = rule.origin.name
                if name in done:
                    continue
                done.add(name)
                for user in self.users.get(name, ()):
                    if user in missing:
                        missing[user] -= 1
                        if missing[user] == 0:
                            todo.append(user)
            table = _ViablePredictions(self.full, viable)
            if len(self.cache) > 4096:
                self.cache.clear()
            self.cache[present] = table
        return table

    def parse(self, parser: Lark, tokens: list, start: str):
        """Lark's parse with the table of this sentence's terminals (one parse at a time: the
        Earley parser is shared, so the table is swapped in under a lock)."""
        present = frozenset().union(*(t.type for t in tokens))
        with self.lock:
            self.earley.predictions = self.table(present)
            try:
                return parser.parse(tokens, start=start)
            finally:
                self.earley.predictions = self.full


def first_terminals(rules, symbol: str) -> frozenset:
    """The terminals that can begin ``symbol`` (the grammar has no empty rules).

    Example: first_terminals(parser.rules, "start") holds "PREFIX" and every VERB_F.
    """
    by_origin: dict[str, list] = {}
    for rule in rules:
        by_origin.setdefault(rule.origin.name, []).append(rule.expansion)
    first: set[str] = set()
    seen, todo = set(), [symbol]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        for expansion in by_origin.get(name, []):
            head = expansion[0]
            (first.add if head.is_term else todo.append)(head.name)
    return frozenset(first)
