"""Scoring the grammar NLU's parse forest: the best readings of a sentence, by training counts.

Ambiguity (where a noun phrase ends, which frame a verb evokes, which element a phrase fills)
is resolved by the lexicon (robocmd/nlu/lexicon.py), one frame at a time (``FrameScorer``):

    score(frame) = log P(frame | verb) + log P(element set | frame) + sum log P(signature | frame, element)
                   + head_weight * sum log [P(element | frame, head word) / uniform]

with add-``alpha`` smoothing. ``Readings`` runs a best-first beam per node of Lark's shared
packed forest, memoized per node, so a sub-phrase shared by many readings is scored once
(polynomial in the sentence, where expanding every tree is not). Equal scores fall back to the
smaller reading in Python tuple order, so the result never depends on the order in which the
parser lists readings.

Example:
    readings = Readings(FrameScorer(lexicon), frame_names, element_names, 24, words, tokens)
    score, items = readings.readings(forest)[0]     # items: (("frame", "Motion", ...), ...)
"""

from __future__ import annotations

import math
from itertools import product

from lark import Token
from lark.parsers.earley_forest import TokenNode

from robocmd.nlu.lexicon import PREPOSITIONS, head_word, signature, signature_count

# A reading that English rules out, whatever training counted: its score drops far below any count-based one, so it
# wins only where every reading is ruled out.
RULED_OUT = -20.0
# Words that name a way relative to the one who moves, not a place: "to your left", "back", "straight ahead".
DIRECTIONS = frozenset("left right back forward forwards backward backwards ahead straight".split())
DIRECTION_OPENERS = frozenset("to towards toward".split())
DIRECTION_OWNERS = frozenset("the your my".split())
# Words that join two phrases of one element
COORDINATORS = frozenset({"and", "or", ",", "then"})
# Pronouns, which no phrase modifies, and the words that open a modifier
PERSONAL_PRONOUNS = frozenset("me him her us you them it".split())
MODIFIER_OPENERS = PREPOSITIONS | {"that", "which", "who"}
# The elements of a person who receives something (Beneficiary, Recipient)
RECEIVERS = frozenset({"Beneficiary", "Recipient"})


def modifies_pronoun(words: list[str]) -> bool:
    """Whether a span has a personal pronoun that a phrase modifies ("me to the laundry room", "it on the table",
    "you in the bathroom"): English pronouns take no modifier, so the phrase after one is an element of its own.

    Example: modifies_pronoun(["me", "to", "the", "laundry", "room"]) is True; modifies_pronoun(["her", "book"]) is
             False
    """
    words = [w.lower() for w in words]
    return any(w in PERSONAL_PRONOUNS and after in MODIFIER_OPENERS for w, after in zip(words, words[1:]))


def receives_nothing(spans: list, slots: dict) -> bool:
    """Whether a reading makes a person the one something is brought or given to ("take [me] to the laundry room" as
    a Beneficiary) in a frame that has a Theme but reads none: the person of "bring me X" receives X; with no X, the
    person is the one taken."""
    return "Theme" in slots and all(e != "Theme" for e, _, _ in spans) and any(
        e in RECEIVERS and len(words) == 1 and words[0].lower() in PERSONAL_PRONOUNS for e, words, _ in spans)


def is_direction_phrase(words: list[str]) -> bool:
    """Whether a span names a direction and nothing else: "left", "to your right", "towards the back".
    "to the left of the table" names a place (a Goal): the phrase goes on after the direction word.

    Example: is_direction_phrase(["to", "your", "left"]) is True; is_direction_phrase(["to", "the", "left", "of",
             "the", "sofa"]) is False
    """
    words = [w.lower() for w in words]
    if words and words[0] in DIRECTION_OPENERS and len(words) > 1:
        words = words[1:]
    if len(words) == 2 and words[0] in DIRECTION_OWNERS:
        words = words[1:]
    return all(w in DIRECTIONS for w in words) and bool(words)


class FrameScorer:
    """The log score of one frame reading under the lexicon's counts (see the module docstring).

    Example: FrameScorer(lex)("Motion", "go", [("Goal", ["to", "the", "kitchen"], False)])
             is higher than the same span read as ("Theme", ...) when training saw "to" open Goals.
    """

    def __init__(self, lexicon: dict, alpha: float = 0.5, head_weight: float = 1.0):
        self.lexicon, self.alpha, self.head_weight = lexicon, alpha, head_weight

    def __call__(self, frame: str, verb: str, spans: list[tuple[str, list[str], bool]]) -> float:
        a, lex = self.alpha, self.lexicon
        verbs = lex["verbs"].get(verb, {})
        score = math.log((verbs.get(frame, 0) + a) / (sum(verbs.values()) + a * (len(verbs) + 1)))
        sets = lex["element_sets"].get(frame, {})
        key = "|".join(sorted(e for e, _, _ in spans))
        score += math.log((sets.get(key, 0) + a) / (sum(sets.values()) + a * (len(sets) + 1)))
        heads = lex["heads"].get(frame, {})
        n_elements = max(1, len(lex["slots"].get(frame, {})))
        has_direction = "Direction" in lex["slots"].get(frame, {})
        if receives_nothing(spans, lex["slots"].get(frame, {})):
            score += RULED_OUT
        for element, words, before in spans:
            if has_direction and element != "Direction" and is_direction_phrase(words):
                score += RULED_OUT  # English, not a count: "go to your left" goes a way, it reaches no place
            if modifies_pronoun(words):
                score += RULED_OUT
            sigs = lex["slots"].get(frame, {}).get(element, {})
            sig = signature(words, before)
            score += math.log((signature_count(sigs, sig) + a) / (sum(sigs.values()) + a * (len(sigs) + 1)))
            # which element a phrase with this head filled in training: log of P(element |
            # frame, head) against uniform (head_weight chosen by 5-fold CV on train); 0 for a
            # head training never saw with this frame
            seen = heads.get(head_word(words))
            if seen and self.head_weight:
                p = (seen.get(element, 0) + a) / (sum(seen.values()) + a * n_elements)
                score += self.head_weight * math.log(p * n_elements)
        return score


class Readings:
    """Lark's shared packed parse forest (``ambiguity="forest"``) -> a list of (score, items)
    readings per forest node, best first, at most ``beam`` of them, memoized per node.

    Items: ("w", i) a word, ("span", s, e) words s..e-1, ("el", element, s, e), ("verb", s, e),
    ("you", i), ("frame", frame, elements, verb_span), ("cover", first, end) at a start symbol.
    ``frame_names`` / ``element_names``: generated rule name -> frame / element
    (robocmd.nlu.grammar.rule_names).
    """

    def __init__(self, score_frame: FrameScorer, frame_names: dict[str, str], element_names: dict[str, str],
                 beam: int, words: list[str], tokens: list[Token]):
        self.score_frame, self.frame_names, self.element_names = score_frame, frame_names, element_names
        self.beam, self.words, self.tokens = beam, words, tokens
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
        return ranked[: self.beam]

    def _node(self, name: str, alts: list) -> list:
        if name == "np" or name.startswith("pp__"):
            return self._best((s, (_span(items),)) for s, items in alts)
        if name.startswith(("el__", "preel__")):
            element = self.element_names[name.removeprefix("pre")]
            return self._best((s, (("el", element, *_span(items)[1:]),)) for s, items in alts)
        if name.startswith("verb__"):
            return self._best((s, (("verb", *_span(items)[1:]),)) for s, items in alts)
        if name.startswith(("frame__", "vframe__")):
            frame = self.frame_names[name.removeprefix("v")]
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
        score += self.score_frame(frame, verb_text, spans) + RULED_OUT * self._uncoordinated(elements)
        return score, (("frame", frame, elements, verb[1:]),)

    def _uncoordinated(self, elements: tuple) -> int:
        """How many of a frame's elements take a second phrase that no coordinator joins to the one before: in
        English two phrases fill one role only when joined ("the mug and the plate", "to the kitchen and then in
        the bathroom"); "search [the bedroom] [for my phone]" is a Ground and a Sought_entity, not two of either."""
        seen: set[str] = set()
        found = 0
        for element, start, _ in sorted(elements, key=lambda e: e[1]):
            found += element in seen and self.words[start - 1] not in COORDINATORS
            seen.add(element)
        return found


def _span(items: tuple) -> tuple:
    positions = [p for i in items for p in ((i[1],) if i[0] == "w" else (i[-2], i[-1] - 1))]
    return ("span", min(positions), max(positions) + 1)
