"""The grammar-based NLU (method ``grammar_nlu``): sentence -> Earley parse -> frames -> validated command.

The grammar is grammars/nlu.lark (sentence and phrase level, hand-written) plus the frame
templates generated from the lexicon (robocmd/lexicon.py, counted on the training split):
each frame's verbs as one terminal (VERB_F), and per element the signatures seen in
training (a noun phrase, the prepositions that open it as one terminal, single words).

The pipeline of one sentence (each step deterministic):

1. ``tokenize``, then ``WordTagger``: every word carries the set of grammar terminals it
   matches (a word may be "on" and PREP and PREP_BRINGING__GOAL), and each base noun phrase
   (DET* NUMBER? NOUN? WORD*) becomes one NP token, so Earley runs over phrases.
2. Lark Earley (custom lexer slot, ``ambiguity="forest"``) over those tokens, with the
   prediction table cut to the rules whose terminals occur in the sentence (``_Pruner``: the
   same parses, a much smaller chart).
3. ``_Readings``: a best-first beam per node of the shared packed forest, memoized per node.
   Ambiguity (where a noun phrase ends, which frame a verb evokes, which element a phrase
   fills) is resolved by training counts:

    score(frame) = log P(frame | verb) + log P(element set | frame) + sum log P(signature | frame, element)

   with add-``alpha`` smoothing. Equal scores fall back to the smaller reading in Python tuple
   order, so the result never depends on the order in which the parser lists readings.
4. When the whole sentence does not parse: the ``robust`` start symbol (a command, then
   skipped words) from each token that can begin a command; most words covered wins.
5. The shared validator (robocmd.command.validate); results memoized per sentence.

Example:
    nlu = load_grammar_nlu("data/lexicon.json")
    nlu.predict("please go to the kitchen")["output"]
    -> '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
"""

from __future__ import annotations

import copy
import json
import math
import re
import threading
from dataclasses import dataclass
from functools import lru_cache
from itertools import product
from pathlib import Path

from lark import Lark, Token, UnexpectedInput
from lark.lexer import Lexer
from lark.parsers.earley_forest import TokenNode

from robocmd.command import (
    EMPTY_COMMAND,
    GRAMMARS_DIR,
    ActionList,
    CommandError,
    canonical_text,
    load_action_list,
    validate,
)
from robocmd.lexicon import PREPOSITIONS, PRONOUNS, head_word, load_lexicon, signature

# Keywords of grammars/nlu.lark that may also be nouns ("the left of", "the top"), always in NOUN.
NOUN_KEYWORDS = ["left", "right", "front", "top", "back", "side", "close"]
# A state word implies its opposite (training saw "switch the fan off" but not "... on").
ANTONYMS = {"on": "off", "off": "on"}
QUESTION_WORDS = frozenset("what where who whom whose when why how which is are do does did".split())


@dataclass(frozen=True)
class NLUParams:
    """Tunable settings of the grammar NLU (params.yaml ``infer.grammar_nlu``, beside ``lexicon``)."""

    alpha: float = 0.5          # add-alpha smoothing of the lexicon counts; 0.1 .. 2
    min_verb_count: int = 1     # a verb evokes a frame in the grammar when training saw it this often; 1 .. 3
    min_slot_count: int = 1     # an element signature becomes a slot when seen this often; 1 .. 3
    beam: int = 24              # readings kept per parse-tree node; 8 .. 64
    max_words: int = 60         # longer inputs are refused with a reason (HuRIC's longest is ~40)
    head_weight: float = 1.0    # weight of log P(element | frame, head word) / uniform in the score; 0 = off; 0 .. 2
    memo_size: int = 4096       # sentences whose result is kept (a repeated command is not parsed again); 0 = off


# ---------------------------------------------------------------- grammar from lexicon


def _lit(word: str) -> str:
    return json.dumps(word)


def _key(name: str) -> str:
    return name.lower()


def lexicon_rules(lexicon: dict, actions: ActionList, params: NLUParams) -> str:
    """The generated part of the grammar: frame templates, verbs and slots (Lark text)."""
    frames = [f for f in sorted(lexicon["frames"]) if f in actions.element_rules]
    keywords: set[str] = set()
    lines, frame_alts = [], []
    for frame in frames:
        verbs = sorted(v for v, c in lexicon["verbs"].items() if c.get(frame, 0) >= params.min_verb_count)
        if not verbs:
            continue
        f = _key(frame)
        keywords.update(w for v in verbs for w in v.split())
        single = [v for v in verbs if len(v.split()) == 1]
        alts = [" ".join(_lit(w) for w in v.split()) for v in verbs if len(v.split()) > 1]
        if single:
            lines.append(f"VERB_{f.upper()}: " + " | ".join(_lit(v) for v in single))
            alts.insert(0, f"VERB_{f.upper()}")
        lines.append(f"verb__{f}: " + " | ".join(alts))
        slot_rules, pre_rules = [], []
        for element, sigs in sorted(lexicon["slots"].get(frame, {}).items()):
            if element not in actions.element_rules[frame]:
                continue
            alts, pre, el_preps = [], False, []
            for sig, n in sorted(sigs.items()):
                if n < params.min_slot_count:
                    continue
                base = sig.split("+")[0]
                if base == "pre:np":
                    pre = True
                    continue
                if base == "np":
                    alt = "np"
                elif base.startswith("pp:"):
                    prep = base[3:]
                    if re.fullmatch(r"[a-z]+", prep) and prep not in el_preps:
                        el_preps.append(prep)
                    continue
                else:  # w:WORD; an operational state seen as "on" also allows "off", and back
                    word = base[2:]
                    for w in [word] + ([ANTONYMS[word]] if word in ANTONYMS else []):
                        keywords.add(w)
                        if _lit(w) not in alts:
                            alts.append(_lit(w))
                    continue
                if alt not in alts:
                    alts.append(alt)
            if el_preps:  # one terminal for the prepositions that open this element
                term = f"PREP_{f.upper()}__{_key(element).upper()}"
                lines.append(f"{term}: " + " | ".join(_lit(p) for p in el_preps))
                lines.append(f"pp__{f}__{_key(element)}: {term} ptail? np")
                alts.append(f"pp__{f}__{_key(element)}")
                keywords.update(el_preps)
            rule = f"el__{f}__{_key(element)}"
            if alts:
                lines.append(f"{rule}: " + " | ".join(alts))
                slot_rules.append(rule)
            if pre:  # an element before the verb is always a noun phrase ("the bed is ...")
                lines.append(f"pre{rule}: np")
                pre_rules.append(f"pre{rule}")
        # frame__F: head__F slots__F?  (head: [pre__F] verb__F; slots: a left-recursive list, so
        # Earley predicts two items per frame at a clause start, not one per optional combination)
        head = f"verb__{f}"
        if pre_rules:
            lines.append(f"pre__{f}: " + " | ".join(pre_rules))
            lines.append(f"head__{f}: verb__{f} | pre__{f} verb__{f}")
            head = f"head__{f}"
        if slot_rules:
            lines.append(f"slot__{f}: " + " | ".join(slot_rules + ["gap"]))
            lines.append(f"slots__{f}: slot__{f} | slots__{f} slot__{f}")
            lines.append(f"frame__{f}: {head} | {head} slots__{f}")
        else:
            lines.append(f"frame__{f}: {head}")
        frame_alts.append(f"frame__{f}")
    closed = PREPOSITIONS | PRONOUNS | {"and", "or", "the", "a", "an", "is", "are", "left", "right", "front", "top",
                                         "back", "side", "close"}
    nouns = sorted(w for w in keywords if w in lexicon["span_words"] and w not in closed and re.fullmatch(r"[a-z]+", w))
    lines.append("NOUN: " + " | ".join(_lit(w) for w in NOUN_KEYWORDS + [w for w in nouns if w not in NOUN_KEYWORDS]))
    lines.append("frame: " + (" | ".join(frame_alts) if frame_alts else '"frame__never__"'))
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- readings


class _Readings:
    """The shared packed parse forest (Lark ``ambiguity="forest"``) -> a list of (score, items)
    readings per forest node, best first, memoized per node (so a sub-phrase shared by many
    readings is scored once: polynomial in the sentence, where expanding every tree is not).

    Items: ("w", i) a word, ("span", s, e) words s..e-1, ("el", element, s, e), ("verb", s, e),
    ("you", i), ("frame", frame, elements, verb_span).
    """

    def __init__(self, nlu: GrammarNLU, words: list[str], tokens: list[Token]):
        self.nlu, self.words, self.tokens = nlu, words, tokens
        self.memo: dict[int, list] = {}

    def readings(self, node) -> list:
        if isinstance(node, TokenNode):
            return [(0.0, (("span", node.token.start_pos, node.token.end_pos),))]
        key = id(node)
        if key not in self.memo:
            self.memo[key] = None  # a cycle guard; the grammar has no empty or unit cycles
            alts = []
            for packed in node.children:
                alts.extend(self._packed(packed))
            alts = self._best(alts)
            if not node.is_intermediate:
                name = node.s.name
                if name == "skipped":
                    alts = [(0.0, ())]
                elif name == "start":  # the words covered: (first, end)
                    first, end = self.tokens[node.start].start_pos, self.tokens[node.end - 1].end_pos
                    alts = [(sc, items + (("cover", first, end),)) for sc, items in alts]
                elif name == "robust":  # the fallback: most words covered first, then the score
                    cover = {items: next(i[2] - i[1] for i in items if i[0] == "cover") for _, items in alts}
                    alts = sorted(alts, key=lambda a: (-cover[a[1]], -a[0], a[1]))
                else:
                    alts = self._node(name, alts)
            self.memo[key] = alts
        return self.memo[key] or []

    def _packed(self, packed) -> list:
        alts = [(0.0, ())]
        for child in (packed.left, packed.right):
            if child is None:
                continue
            alts = self._best((s1 + s2, i1 + i2) for (s1, i1), (s2, i2) in product(alts, self.readings(child)))
        return alts

    def _best(self, alts) -> list:
        kept: dict = {}
        for score, items in alts:
            if items not in kept or score > kept[items]:
                kept[items] = score
        ranked = sorted(((s, i) for i, s in kept.items()), key=lambda a: (-a[0], a[1]))
        return ranked[: self.nlu.params.beam]

    def _node(self, name: str, alts: list) -> list:
        if name == "np" or name.startswith("pp__"):
            return self._best((s, (_span(items),)) for s, items in alts)
        if name.startswith(("el__", "preel__")):
            element = self.nlu.element_names[name.removeprefix("pre")]
            return self._best((s, (("el", element, *_span(items)[1:]),)) for s, items in alts)
        if name.startswith("verb__"):
            return self._best((s, (("verb", *_span(items)[1:]),)) for s, items in alts)
        if name.startswith("frame__"):
            frame = self.nlu.frame_names[name]
            return self._best(self._frame(frame, s, items) for s, items in alts)
        if name == "addressee":
            return [(s, (("you", items[0][1]),)) for s, items in alts]
        if name in ("prefix", "suffix", "sep", "lead", "modal"):
            return self._best((s, tuple(i for i in items if i[0] == "you")) for s, items in alts)
        return alts

    def _frame(self, frame: str, score: float, items: tuple):
        verb = next(i for i in items if i[0] == "verb")
        elements = tuple(i[1:] for i in items if i[0] == "el")
        verb_text = " ".join(self.words[verb[1]:verb[2]])
        spans = [(e, self.words[s:t], t <= verb[1]) for e, s, t in elements]
        return score + self.nlu.frame_score(frame, verb_text, spans), (("frame", frame, elements, verb[1:]),)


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


_OPEN = frozenset({"WORD", "NOUN"})  # the tags of an open-class word


class WordTagger:
    """Words -> tokens for the Earley parser, each carrying a set of the grammar's terminals.

    A word carries every terminal whose pattern matches the whole word; WORD (the open class)
    goes only to a word no other terminal matches, as Lark's basic lexer would retype a
    keyword, and a WORD word also carries NOUN. Then each maximal run DET* NUMBER? NOUN? WORD*
    with a head (NUMBER or a noun) becomes one NP token, a base noun phrase; a keyword noun
    may head a run only after a determiner or number ("the can"), and a word that is DET and
    PRON, like "her", opens a run only when a noun follows it directly. A one-word NP keeps its
    word's own terminals. Tags are memoized per word; they depend on the grammar only.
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

    def chunks(self, words: list[str]) -> list[tuple[int, int]]:
        """The (start, end) word spans of the tokens: NP runs and single words, in order."""
        tags = [self.tags(w) for w in words]
        out, i, n = [], 0, len(words)
        while i < n:
            j = i
            while j < n and "DET" in tags[j] and not (j + 1 < n and "PRON" in tags[j] and "DET" in tags[j + 1]):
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
        tokens = []
        for s, e in self.chunks(words):
            head = self.tags(words[s])
            if e - s > 1:
                kind = frozenset({"NP"})
            elif head & {"NOUN", "NUMBER"}:
                kind = head | {"NP"}
            else:
                kind = head
            tokens.append(Token(kind | {"ANY"}, " ".join(words[s:e]), start_pos=s, end_pos=e))
        return tokens


@lru_cache(maxsize=8)
def _build(grammar_text: str) -> tuple[Lark, _Pruner]:
    """One Lark instance (and its pruner) per grammar text: building costs ~0.1 s; parsers share it."""
    parser = _lark(grammar_text)
    return parser, _Pruner(parser.parser.parser)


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


class _Pruner:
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


def _first_terminals(rules, symbol: str) -> frozenset:
    """The terminals that can begin ``symbol`` (the grammar has no empty rules)."""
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


def _span(items: tuple) -> tuple:
    positions = [p for i in items for p in ((i[1],) if i[0] == "w" else (i[-2], i[-1] - 1))]
    return ("span", min(positions), max(positions) + 1)


# ---------------------------------------------------------------- the parser


class GrammarNLU:
    """Lark Earley grammar of commands + lexicon scores -> valid commands. Never raises on input."""

    def __init__(self, lexicon: dict, params: NLUParams | None = None, actions: ActionList | None = None):
        self.params = params or NLUParams()
        self.actions = actions or load_action_list()
        self.lexicon = lexicon
        self.grammar_text = (GRAMMARS_DIR / "nlu.lark").read_text(encoding="utf-8") + "\n" + lexicon_rules(
            lexicon, self.actions, self.params)
        self.parser, self.pruner = _build(self.grammar_text)
        self.tagger = WordTagger(self.parser.terminals)
        self.frame_names = {f"frame__{_key(f)}": f for f in self.actions.element_rules}
        self.element_names = {f"el__{_key(f)}__{_key(e)}": e for f, es in self.actions.element_rules.items() for e in es}
        # a fallback command starts where a clause or an address can, not at a noun phrase
        self.first_terminals = _first_terminals(self.parser.rules, "start") - {"NP", "PRON"}
        self._memo: dict[str, dict] = {}

    @classmethod
    def from_lexicon(cls, lexicon: dict | str | Path, **params) -> GrammarNLU:
        lexicon = lexicon if isinstance(lexicon, dict) else load_lexicon(lexicon)
        return cls(lexicon, NLUParams(**params))

    # -- scoring

    def frame_score(self, frame: str, verb: str, spans: list[tuple[str, list[str], bool]]) -> float:
        a, lex = self.params.alpha, self.lexicon
        verbs = lex["verbs"].get(verb, {})
        score = math.log((verbs.get(frame, 0) + a) / (sum(verbs.values()) + a * (len(verbs) + 1)))
        sets = lex["element_sets"].get(frame, {})
        key = "|".join(sorted(e for e, _, _ in spans))
        score += math.log((sets.get(key, 0) + a) / (sum(sets.values()) + a * (len(sets) + 1)))
        heads = lex["heads"].get(frame, {})
        n_elements = max(1, len(lex["slots"].get(frame, {})))
        for element, words, before in spans:
            sigs = lex["slots"].get(frame, {}).get(element, {})
            sig = signature(words, before)
            score += math.log((sigs.get(sig, 0) + a) / (sum(sigs.values()) + a * (len(sigs) + 1)))
            # which element a phrase with this head filled in training: log of P(element |
            # frame, head) against uniform (head_weight chosen by 5-fold CV on train); 0 for a
            # head training never saw with this frame
            seen = heads.get(head_word(words))
            if seen and self.params.head_weight:
                p = (seen.get(element, 0) + a) / (sum(seen.values()) + a * n_elements)
                score += self.params.head_weight * math.log(p * n_elements)
        return score

    # -- parsing

    def _parse(self, words: list[str], tokens: list[Token] | None = None, start: str = "start"):
        """Best reading of ``words`` (a list of items) or None when the grammar rejects them."""
        tokens = self.tagger.tokens(words) if tokens is None else tokens
        try:
            forest = self.pruner.parse(self.parser, tokens, start)
        except UnexpectedInput:
            return None
        readings = _Readings(self, words, tokens).readings(forest)
        return readings[0] if readings else None

    def _fallback(self, words: list[str]):
        """The reading that covers the most words when the whole sentence does not parse.

        Candidates begin at a token that can begin a command (its terminals meet FIRST(start)),
        left to right; each is one Earley parse of ``robust`` (a command, then skipped words).
        Most coverage wins, then the earlier start; a start that cannot beat the best so far is
        not parsed. Returns (reading, first, end) or None.
        """
        tokens = self.tagger.tokens(words)
        best = None
        for k, token in enumerate(tokens):
            if best is not None and len(words) - token.start_pos <= best[2] - best[1]:
                break
            if not token.type & self.first_terminals:
                continue
            reading = self._parse(words, tokens[k:], start="robust")
            if reading is None:
                continue
            first, end = next(i[1:] for i in reading[1] if i[0] == "cover")
            if best is None or end - first > best[2] - best[1]:
                best = (reading, first, end)
        return best

    def _command(self, words: list[str], items: tuple, shift: int) -> dict:
        frames, you_seen, first = [], any(i[0] == "you" for i in items), True
        for item in items:
            if item[0] != "frame":
                continue
            _, name, elements, _ = item
            values: dict[str, list[str]] = {}
            if first and you_seen:
                counts = self.lexicon["addressee"].get(name, {})
                if counts:
                    values[max(sorted(counts), key=counts.get)] = ["you"]
            for element, s, e in elements:
                values.setdefault(element, []).append(" ".join(words[s:e]))
            frames.append({"frame": name, "elements": values})
            first = False
        return {"frames": frames}

    def predict(self, sentence: str) -> dict:
        """One command: {"output", "command", "attempts": [{"kind": "grammar", "output", "error"}]}.

        Memoized per sentence (up to ``memo_size`` sentences; the result is a pure function of it).
        """
        key = sentence if isinstance(sentence, str) else ""
        hit = self._memo.get(key)
        if hit is None:
            hit = self._predict_uncached(key)
            if len(self._memo) >= self.params.memo_size:
                self._memo.clear()
            if self.params.memo_size > 0:
                self._memo[key] = hit
        return copy.deepcopy(hit)

    def _predict_uncached(self, sentence: str) -> dict:
        command, error = self._predict(sentence)
        try:
            command = validate(canonical_text(command), self.actions)
        except CommandError as err:
            command, error = EMPTY_COMMAND, f"the parse is not a valid command: {err}"
        output = canonical_text(command)
        return {"output": output, "command": command, "attempts": [{"kind": "grammar", "output": output, "error": error}]}

    def predict_many(self, sentences) -> list[dict]:
        return [self.predict(s) for s in sentences]

    def _predict(self, sentence: str) -> tuple[dict, str | None]:
        words = tokenize(sentence)
        if not words:
            return EMPTY_COMMAND, "empty input: no words to parse"
        if len(words) > self.params.max_words:
            return EMPTY_COMMAND, f"input too long: {len(words)} words, more than nlu.max_words={self.params.max_words}"
        if sentence.strip().endswith("?") and words[0] in QUESTION_WORDS:
            return EMPTY_COMMAND, "a question, not a command"
        best = self._parse(words)
        if best is not None:
            return self._command(words, best[1], 0), None
        # The whole sentence does not parse: the reading that skips the fewest words around it.
        found = self._fallback(words)
        if found is not None:
            best, first, end = found
            return (self._command(words, best[1], 0),
                    f"parsed only words {first + 1}..{end} of {len(words)}: {' '.join(words[first:end])!r}")
        return EMPTY_COMMAND, "no part of the sentence matches the command grammar"


_PUNCT = re.compile(r"[.!?;:\"()\[\]{}]+")


def tokenize(sentence: str) -> list[str]:
    """Lower-cased words as HuRIC splits them: commas kept as words, "'s" and "'d" split off.

    Example: tokenize("Take Vittorio's phone, please!") == ["take", "vittorio", "'s", "phone", ",", "please"]
    """
    text = _PUNCT.sub(" ", sentence.lower())
    text = re.sub(r"(\w)('s|'d|'ll|'re|'m|'ve|n't)\b", r"\1 \2", text)
    text = text.replace(",", " , ")
    return text.split()


# The lexicon is a pipeline output (stage `lexicon`), never package data: the default is the
# stage's output path relative to the current directory, so it works in the checkout, and an
# installed robocmd elsewhere says which path it tried and how to fix it (load_lexicon).
DEFAULT_LEXICON = Path("data/lexicon.json")


def load_grammar_nlu(lexicon: str | Path = DEFAULT_LEXICON, **params) -> GrammarNLU:
    """The parser registry's entry point (robocmd.parser METHODS["grammar_nlu"]).

    ``lexicon``: the lexicon file (stage `lexicon`; default data/lexicon.json in the current directory);
    ``params``: NLUParams fields (params.yaml `infer.grammar_nlu`), an unknown one is a TypeError.
    Example: load_grammar_nlu("data/lexicon.json", beam=16).predict("go to the kitchen")
    """
    return GrammarNLU.from_lexicon(Path(lexicon), **params)
