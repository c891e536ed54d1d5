"""The grammar-based NLU (method ``grammar_nlu``): sentence -> Earley parse -> frames -> validated command.

This module is the method: it puts the parts together, in the order one sentence meets them
(each step deterministic):

0. ``CommandGate`` (robocmd/nlu/trust.py): a sentence with neither an action verb of the
   lexicon nor the shape of a HuRIC statement ("there are ...", "this is ...") is not a
   command: an abstention, ``{"frames": []}`` as the answer, without parsing. So is one whose
   action verb is followed only by words neither the lexicon nor the grammar knows ("take care").
1. ``tokenize`` (and ``separate_located_statement``, robocmd/nlu/being_located.py: a "," before "it should be on
   the table" joined to the command without "and"), then ``WordTagger`` (robocmd/nlu/tagger.py): every word
   carries the set of grammar terminals it matches (a word may be "on" and PREP and PREP_BRINGING__GOAL), and
   each base noun phrase becomes one NP token, so Earley runs over phrases.
2. Lark Earley over those tokens (robocmd/nlu/earley.py), on the grammar of
   robocmd/nlu/grammar.py: grammars/nlu.lark plus the frame templates generated from the
   lexicon, with the prediction table cut to the rules this sentence can match.
3. ``Readings`` (robocmd/nlu/forest.py): a best-first beam over the packed forest, scored by
   the lexicon's training counts.
4. When the whole sentence does not parse: the ``robust`` start symbol (a command, then
   skipped words) from each token that can begin a command; most words covered wins.
   With the robot's semantic map (``predict(sentence, semantic_map)``), the k best readings are
   rescored first: score + map_weight * the reading's map consistency (robocmd/grounding/map_fit.py: a
   phrase inside an element names something near its head, a Source is near the Theme, a Goal far
   from it), so the map decides between "take [the mug on the table]" and "take [the mug] [on the table]".
5. The shared validator (robocmd.language.command.validate); results memoized per sentence. Every
   result carries a ``confidence`` (robocmd/nlu/trust.py: the posterior share of the best
   reading's command among the k best readings, times the share of words parsed).

Example:
    nlu = load_grammar_nlu("data/lexicon.json")
    nlu.predict("please go to the kitchen")["output"]
    -> '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path

from lark import Token, UnexpectedInput

from robocmd.config import LEXICON_FILE
from robocmd.grounding.map_fit import MapFit
from robocmd.language.command import (
    EMPTY_COMMAND,
    ActionList,
    CommandError,
    canonical_text,
    is_valid,
    load_action_list,
    validate,
)
from robocmd.language.results import attempt, result
from robocmd.nlu.being_located import COPULAS, located_clauses, separate_located_statement
from robocmd.nlu.earley import build_parser, first_terminals
from robocmd.nlu.forest import FrameScorer, Readings
from robocmd.nlu.grammar import grammar_text, rule_names
from robocmd.nlu.lexicon import load_lexicon
from robocmd.nlu.rewording import Reworded, Rewording, is_thing
from robocmd.nlu.tagger import WordTagger, tokenize, unknown_clause_verb
from robocmd.nlu.trust import QUESTION_WORDS, UNSEEN_VERB_CONFIDENCE, CommandGate, posterior_share
from robocmd.text.unable import unable_part

__all__ = ["GrammarNLU", "NLUParams", "load_grammar_nlu", "tokenize"]

MAX_ALTERNATIVES = 3   # the other readings a result keeps: a question offers at most three readings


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
    pool_prepositions: tuple[str, ...] = ("Path",)  # elements whose prepositions in one frame open them in the
                                # others too (robocmd.nlu.grammar.lexicon_rules); () = none. Chosen on the CV
    lone_words: bool = True     # a word seen only as a whole one-word element ("quickly") is no noun; chosen on the CV
    map_weight: float = 3.0     # weight of the map consistency (robocmd.grounding.map_fit) when a map is given; 0 = ignore the map; 1 .. 5

    def __post_init__(self):  # params.yaml gives a list
        object.__setattr__(self, "pool_prepositions", tuple(self.pool_prepositions))


class GrammarNLU:
    """Lark Earley grammar of commands + lexicon scores -> valid commands. Never raises on input."""

    def __init__(self, lexicon: dict, params: NLUParams | None = None, actions: ActionList | None = None):
        self.params = params or NLUParams()
        self.actions = actions or load_action_list()
        self.lexicon = lexicon
        self.grammar_text = grammar_text(lexicon, self.actions, self.params.min_verb_count, self.params.min_slot_count,
                                         self.params.pool_prepositions, self.params.lone_words)
        self.parser, self.pruner = build_parser(self.grammar_text)
        self.tagger = WordTagger(self.parser.terminals)
        self.frame_names, self.element_names = rule_names(self.actions)
        self.frame_score = FrameScorer(lexicon, self.params.alpha, self.params.head_weight)
        # a fallback command starts where a clause or an address can, not at a noun phrase
        self.first_terminals = first_terminals(self.parser.rules, "start") - {"NP", "PRON"}
        self.gate = CommandGate(lexicon, self.tagger.tags)
        self.rewording = Rewording.from_lexicon(lexicon, self.tagger.tags, is_thing=is_thing)
        self._memo: dict[str, dict] = {}

    @classmethod
    def from_lexicon(cls, lexicon: dict | str | Path, **params) -> GrammarNLU:
        lexicon = lexicon if isinstance(lexicon, dict) else load_lexicon(lexicon)
        return cls(lexicon, NLUParams(**params))

    # -- parsing

    def readings(self, words: list[str], tokens: list[Token], forest) -> list:
        """The (score, items) readings of a parse forest, best first (robocmd.nlu.forest.Readings); an
        existential "there" ("there is a radio next to the bed") is never an element (``_names_there``)."""
        readings = Readings(self.frame_score, self.frame_names, self.element_names, self.params.beam,
                            words, tokens).readings(forest)
        kept = [r for r in readings if not _names_there(words, r[1])]
        return kept or readings

    def _parse(self, words: list[str], tokens: list[Token] | None = None, start: str = "start") -> list:
        """The readings of ``words`` (score, items), best first; [] when the grammar rejects them."""
        tokens = self.tagger.tokens(words) if tokens is None else tokens
        try:
            forest = self.pruner.parse(self.parser, tokens, start)
        except UnexpectedInput:
            return []
        return self.readings(words, tokens, forest)

    def _fallback(self, words: list[str]):
        """The readings that cover the most words when the whole sentence does not parse.

        Candidates begin at a token that can begin a command (its terminals meet FIRST(start)),
        left to right; each is one Earley parse of ``robust`` (a command, then skipped words).
        Most coverage wins, then the earlier start; a start that cannot beat the best so far is
        not parsed. Returns (readings, first, end) or None; readings[0] is the best.
        """
        tokens = self.tagger.tokens(words)
        best = None
        for k, token in enumerate(tokens):
            if best is not None and len(words) - token.start_pos <= best[2] - best[1]:
                break
            if not token.type & self.first_terminals or _speaker_wish(words[:token.start_pos]):
                continue
            readings = self._parse(words, tokens[k:], start="robust")
            if not readings:
                continue
            first, end = _cover(readings[0])
            if best is None or end - first > best[2] - best[1]:
                best = (readings, first, end)
        return best

    def _confidence(self, words: list[str], readings: list, covered: float = 1.0) -> tuple[float, list]:
        """The posterior share of the best reading's command among the readings (robocmd.nlu.trust), and the
        other commands the readings give, [(command, share)] by share, at most MAX_ALTERNATIVES: the readings a
        robot may offer when it asks (robocmd.policy). In a partial parse only the readings with the best one's
        coverage compete."""
        cover = _cover(readings[0])
        readings = [r for r in readings if _cover(r) == cover]
        commands = [self._command(words, i) for _, i in readings]
        scores = [s for s, _ in readings]
        distinct: list[dict] = []
        for command in commands:
            if command not in distinct:
                distinct.append(command)
        shares = [(other, posterior_share(scores, [c == other for c in commands], covered))
                  for other in distinct[1:MAX_ALTERNATIVES + 1]]
        best = posterior_share(scores, [c == commands[0] for c in commands], covered)
        return best, sorted(shares, key=lambda pair: -pair[1])

    def _command(self, words: list[str], items: tuple) -> dict:
        # the addressee's word: "you" ("can you take ..."), or the "'s" of "let 's go", which HuRIC annotates alike
        # fills the frame after it: the first ("can you take ..."), or one run on to the statement before it ("there
        # are plastic bags in the drawer can you take one")
        frames, addressee = [], None
        for item in items:
            if item[0] == "you":
                addressee = words[item[1]]
            if item[0] != "frame":
                continue
            _, name, elements, _ = item
            values: dict[str, list[str]] = {}
            if addressee:
                counts = self.lexicon["addressee"].get(name, {})
                if counts:
                    values[max(sorted(counts), key=counts.get)] = [addressee]
                addressee = None
            heads = self.lexicon["heads"].get(name, {})
            for element, s, e in elements:
                if words[s:e] == ["me"] and "me" not in heads:
                    # the "me" of "find me the knife": HuRIC annotates it only in frames that have an element for
                    # it (Bringing's Beneficiary, Giving's Recipient, Cotheme); a frame whose training never had
                    # "me" in an element leaves it out (Locating: 4 of 4 "find me" in the 590 train and dev commands)
                    continue
                values.setdefault(element, []).append(" ".join(words[s:e]))
            frames.append({"frame": name, "elements": values})
            frames.extend(located_clauses(values))
        return {"frames": frames}

    def _names_someone(self, words: list[str], verb: str) -> bool:
        """Whether the one word after a verb of going with someone is that someone's name ("follow jordan"): a word
        the lexicon does not know is a name in a person's slot, while two or more such words are no command ("come
        stai oggi")."""
        n = len(verb.split())
        frames = self.lexicon["verbs"].get(verb, {})
        return ("Cotheme" in frames and len(words) >= n + 1 and words[-n - 1:-1] == verb.split()
                and self.tagger.tags(words[-1]) == _OPEN)

    def _unknown_action_after(self, words: list[str], end: int) -> bool:
        """Whether the words after ``end`` are "and" (or "then") and a clause whose verb is an action the grammar
        does not know (robocmd.nlu.tagger.unknown_clause_verb): a command the robot has no frame for."""
        return end + 1 < len(words) and unknown_clause_verb(words, end + 1, self.tagger.tags(words[end + 1]))

    def predict(self, sentence: str, semantic_map=None) -> dict:
        """One command: {"output", "command", "attempts": [{"kind", "output", "error"}, ...], "confidence"}.

        The attempt kinds: "grammar" (a parse, whole or partial: error says which), "abstain"
        (not a command: a question, or no action verb; ``{"frames": []}`` is the answer),
        "input" (empty or too long), and "fallback" after "grammar" when the sentence has an
        action verb but nothing valid came out of the grammar (robocmd.parser counts that as
        failed). ``confidence`` in [0, 1]: how sure the answer is right (robocmd.nlu.trust);
        0 for a fallback. Memoized per sentence (up to ``memo_size`` sentences; the result is a
        pure function of it). ``semantic_map`` (a SemanticMap or its JSON): the readings are rescored
        by their fit to it (module docstring, step 3); such a result is not memoized (the map is part of it).
        """
        key = sentence if isinstance(sentence, str) else ""
        if semantic_map is not None and self.params.map_weight:
            return self._predict_uncached(key, MapFit(semantic_map))
        hit = self._memo.get(key)
        if hit is None:
            hit = self._predict_uncached(key)
            if len(self._memo) >= self.params.memo_size:
                self._memo.clear()
            if self.params.memo_size > 0:
                self._memo[key] = hit
        return copy.deepcopy(hit)

    def _predict_uncached(self, sentence: str, fit: MapFit | None = None) -> dict:
        said = self.rewording.read(tokenize(sentence))  # the lexicon's words for what people say (rewording)
        command, kind, error, confidence, *others = self._predict(sentence, said, fit)
        try:
            command = validate(canonical_text(command), self.actions)
        except CommandError as err:
            command, kind, error, others = EMPTY_COMMAND, "fallback", f"the parse is not a valid command: {err}", []
        output = canonical_text(command)
        alternatives = [{"output": canonical_text(validate(canonical_text(c), self.actions)), "confidence": round(share, 6)}
                        for c, share in (others[0] if others else []) if is_valid(c, self.actions)]
        attempts = [attempt("grammar" if kind == "fallback" else kind, output, error,
                            **({"alternatives": alternatives} if alternatives else {}),
                            **({"reworded": said.notes} if said.notes else {}))]
        if kind == "fallback":  # the gate saw an action verb, so {"frames": []} here is a failure, not an answer
            verb = self.gate.action_verb(tokenize(sentence))
            attempts.append(attempt("fallback", None, f"no valid command, though the sentence has the action verb {verb!r}"))
            confidence = 0.0
        # the clause of an action the grammar has no frame for, said (robocmd.text.unable); guided keeps this answer
        unable = {"unable": others[1:]} if kind != "fallback" and len(others) > 1 else {}
        return {**result(output, command, attempts, round(confidence, 6)), **unable}

    def predict_many(self, sentences, maps=None) -> list[dict]:
        """``maps``: one semantic map (or None) per sentence; robocmd.parser passes them when it has them."""
        if maps is None:
            return [self.predict(s) for s in sentences]
        return [self.predict(s, m) for s, m in zip(sentences, maps, strict=True)]

    def _rescored(self, words: list[str], readings: list, fit: MapFit | None) -> list:
        """The readings re-ranked by score + map_weight * fit (robocmd.grounding.map_fit); as they are without a map.
        Most words covered still comes first (a partial parse's readings differ in coverage)."""
        if fit is None:
            return readings
        scored = [(score + self.params.map_weight * fit(self._command(words, items)), items) for score, items in readings]
        return sorted(scored, key=lambda r: (-(_cover(r)[1] - _cover(r)[0]), -r[0], r[1]))

    def _predict(self, sentence: str, said: Reworded, fit: MapFit | None = None) -> tuple:
        """(command, attempt kind, error, confidence[, the other readings' (command, share)]) before validation;
        ``said``: the sentence's words reworded (robocmd.nlu.rewording)."""
        words = said.words
        if not words:
            return EMPTY_COMMAND, "input", "empty input: no words to parse", 1.0
        if len(words) > self.params.max_words:
            return (EMPTY_COMMAND, "input",
                    f"input too long: {len(words)} words, more than nlu.max_words={self.params.max_words}", 0.0)
        if sentence.strip().endswith("?") and words[0] in QUESTION_WORDS:
            return EMPTY_COMMAND, "abstain", "not a command: a question", self.gate.abstain_confidence(words)
        verb = self.gate.action_verb(words)
        if verb is None and not self.gate.is_statement(words):
            return EMPTY_COMMAND, "abstain", "not a command: no action verb", self.gate.abstain_confidence(words)
        if verb is not None and self.gate.knows_nothing_after(words, verb) and not self._names_someone(words, verb):
            return (EMPTY_COMMAND, "abstain", f"not a command: no word after {verb!r} is one the grammar knows",
                    UNSEEN_VERB_CONFIDENCE)
        words, shown = separate_located_statement(words), separate_located_statement(said.shown)
        if len(shown) != len(words):
            shown = words
        readings = self._rescored(shown, self._parse(words), fit)
        if readings:
            return (self._command(shown, readings[0][1]), "grammar", None) + self._confidence(shown, readings)
        # The whole sentence does not parse: the reading that skips the fewest words around it.
        found = self._fallback(words)
        if found is not None:
            readings, first, end = found
            readings = self._rescored(shown, readings, fit)
            first, end = _cover(readings[0])
            # a last clause of an action the grammar has no frame for ("... and clean the mirror") is read, not missed
            unknown = self._unknown_action_after(words, end)
            read = len(words) if unknown else end
            return ((self._command(shown, readings[0][1]), "grammar",
                     f"parsed only words {first + 1}..{end} of {len(words)}: {' '.join(shown[first:end])!r}")
                    + self._confidence(shown, readings, (read - first) / len(words))
                    + ((unable_part(shown[end + 1:]),) if unknown else ()))
        if verb is None:  # a statement's shape, but the grammar reads no statement in it
            return EMPTY_COMMAND, "abstain", "not a command: no action verb", self.gate.abstain_confidence(words)
        return EMPTY_COMMAND, "fallback", "no part of the sentence matches the command grammar", 0.0


_OPEN = frozenset({"WORD", "NOUN"})  # the tagger's tags of a word no grammar terminal names

SPEAKERS = frozenset({"i", "we", "he", "she", "they"})


def _speaker_wish(before: list[str]) -> bool:
    """Whether ``before`` ends with a subject's own infinitive, "i want to", "we used to", "she needs to": the verb
    after it is what that subject does, not a command ("i want to watch tv bring me the remote"). "i want you to"
    makes the addressee the subject, and is a command (the grammar's prefix).

    Example: _speaker_wish("i really want to".split()) is True; _speaker_wish("i want you to".split()) is False
    """
    if not before or before[-1] != "to":
        return False
    subject = max((k for k, w in enumerate(before) if w in SPEAKERS), default=None)
    return subject is not None and "you" not in before[subject:]


def _names_there(words: list[str], items: tuple) -> bool:
    """Whether a reading makes the "there" of "there is / are / 's" an element of its own. HuRIC never does: the
    11 train and dev commands that open so are all Being_located, the thing as Theme ("there is [a radio] [next to
    the bed]"), while the grammar's Being_in_category template also reads "[there] is [a radio next to the bed]"."""
    for k in range(len(words) - 1):
        if words[k] == "there" and words[k + 1] in COPULAS:
            if any(item[0] == "frame" and any(s == k and e == k + 1 for _, s, e in item[2]) for item in items):
                return True
    return False


def _cover(reading: tuple) -> tuple[int, int]:
    """The (first, end) words a reading of a start symbol covers."""
    return next(i[1:] for i in reading[1] if i[0] == "cover")


# The lexicon is a pipeline output (stage `lexicon`), never package data: the default is the
# stage's output path relative to the current directory, so it works in the checkout, and an
# installed robocmd elsewhere says which path it tried and how to fix it (load_lexicon).
DEFAULT_LEXICON = Path(LEXICON_FILE)


def load_grammar_nlu(lexicon: str | Path = DEFAULT_LEXICON, **params) -> GrammarNLU:
    """The parser registry's entry point (robocmd.parser METHODS["grammar_nlu"]).

    ``lexicon``: the lexicon file (stage `lexicon`; default data/lexicon.json in the current directory);
    ``params``: NLUParams fields (params.yaml `infer.grammar_nlu`), an unknown one is a TypeError.
    Example: load_grammar_nlu("data/lexicon.json", beam=16).predict("go to the kitchen")
    """
    return GrammarNLU.from_lexicon(Path(lexicon), **params)
