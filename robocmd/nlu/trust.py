"""Whether the grammar NLU should answer at all, and how sure it is of what it answers.

A robot must not act on "what time is it". The grammar alone cannot tell: HuRIC annotates
scene descriptions as frames ("the sink is in the kitchen" -> Being_located), so the copula
is a lexicon verb and "what time is it" parsed as Being_in_category. ``CommandGate`` decides
before parsing, from the lexicon's own verbs:

- an *action verb* is a lexicon verb that evokes a frame other than the two statement frames
  (``STATEMENT_FRAMES``), not right after a determiner ("my watch", "the close" are nouns);
  a sentence with one is parsed as a command;
- without one, only a *statement* is parsed: a statement verb of the lexicon ("is", "are",
  "'s", "be") after a subject, in a sentence that does not open (after "robot", "please", ...)
  with a question word, in one of the shapes of HuRIC's Being_located / Being_in_category
  sentences: "there / this / these / here" right before the verb ("there are two sinks",
  "this is a bedroom"); a preposition right after it ("the fridge is on your right", "you are
  in the bedroom"); or a noun subject the lexicon saw in an element ("the living room is very
  light": "room"), so that "the weather is nice" or "she is happy" is not read as a scene.
  Anything else is not a command: an abstention, ``{"frames": []}`` as an answer.
- an action verb followed only by words the lexicon and the grammar do not know ("take care",
  "come stai oggi") is not taken for a command either (``knows_nothing_after``): an abstention
  with the lower confidence of an unsure one.

Confidence (``posterior_share``): the readings of the forest are log scores (robocmd.nlu.forest),
so exp(score) normalized over the k best readings (k = the beam) is a posterior over them; the
confidence of the answer is the mass of the readings that give the same command as the best,
times the share of the words the parse covers (1 for a whole-sentence parse). It is monotone in
the best reading's score, 1 when the sentence has one reading, 1/2 for a tie between two.

Example:
    gate = CommandGate(lexicon, tagger.tags)      # tags: word -> the grammar's terminals (robocmd.nlu.tagger)
    gate.action_verb(["go", "to", "the", "kitchen"]) == "go";  gate.action_verb(["what", "time", "is", "it"]) is None
    gate.is_statement(["there", "are", "two", "sinks"]) is True; gate.is_statement(["what", "time", "is", "it"]) is False
"""

from __future__ import annotations

import math
from collections.abc import Callable

from robocmd.nlu.lexicon import PARTICLES

# HuRIC's two frames that describe the scene rather than ask for an action.
STATEMENT_FRAMES = frozenset({"Being_located", "Being_in_category"})
# Words that open a question: a sentence that starts with one is not a statement of the scene.
QUESTION_WORDS = frozenset("what where who whom whose when why how which is are do does did".split())
# Personal pronouns that the grammar does not tag PRON: as a subject, no sign of a scene.
PERSONAL = frozenset("i he she we they".split())
# Words right before a statement verb that make the sentence a statement of the scene.
SCENE_SUBJECTS = frozenset("there this these here".split())
# Address and politeness before the sentence proper (grammars/nlu.lark: PREFIX), skipped to find its first word.
LEADING_WORDS = frozenset("robot hey hi ok okay please sorry so now first , and".split())

OPEN_CLASS = frozenset({"WORD", "NOUN"})  # the tagger's tags of a word no grammar terminal names
ABSTAIN_CONFIDENCE = 0.9       # no action verb, no statement: sure it is not a command ...
UNSEEN_VERB_CONFIDENCE = 0.5   # ... unless it opens like a command with a verb training never saw ("yank the cable")


class CommandGate:
    """The lexicon's action and statement verbs, and the tests of the module docstring.

    ``tags``: a word's grammar terminals (robocmd.nlu.tagger.WordTagger.tags), for DET and PRON.
    """

    def __init__(self, lexicon: dict, tags: Callable[[str], frozenset]):
        self.tags = tags
        self.action_verbs: list[tuple[str, ...]] = sorted(
            tuple(v.split()) for v, frames in lexicon["verbs"].items() if set(frames) - STATEMENT_FRAMES)
        # the copula of each statement-only verb: "is", and "are" of "there are"
        self.statement_verbs = frozenset(
            v.split()[-1] for v, frames in lexicon["verbs"].items() if set(frames) <= STATEMENT_FRAMES)
        self.span_words = frozenset(lexicon["span_words"])

    def action_verb(self, words: list[str]) -> str | None:
        """The first action verb in ``words`` (a multi-word one as its words joined), or None.

        Example: action_verb(["please", "pick", "up", "the", "cup"]) == "pick" ("pick" is a verb too);
                 action_verb(["where", "is", "my", "watch"]) is None
        """
        for i in range(len(words)):
            if i and self._determiner(words[i - 1]):
                continue
            for verb in self.action_verbs:
                if tuple(words[i:i + len(verb)]) == verb:
                    return " ".join(verb)
        return None

    def knows_nothing_after(self, words: list[str], verb: str) -> bool:
        """Whether words follow the action verb and not one of them is known: no word of a training
        element, no grammar keyword (determiner, pronoun, preposition, ...), no particle. The verb is
        then most likely not a command's ("take care", "see ya tomorrow", "come stai oggi").

        Example: knows_nothing_after(["take", "care"], "take") is True ("care" was in no element);
                 knows_nothing_after(["take", "the", "stapler"], "take") is False ("the" is a determiner);
                 knows_nothing_after(["stop"], "stop") is False (nothing follows)
        """
        n = len(verb.split())
        start = next(i for i in range(len(words)) if " ".join(words[i:i + n]) == verb
                     and not (i and self._determiner(words[i - 1])))
        rest = words[start + n:]
        return bool(rest) and not any(w in self.span_words or w in PARTICLES or self.tags(w) - OPEN_CLASS for w in rest)

    def is_statement(self, words: list[str]) -> bool:
        """A statement verb after a subject, no question word first, and one of the scene shapes.

        Example: is_statement(["the", "sink", "is", "in", "the", "kitchen"]) is True (a preposition);
                 is_statement(["is", "it", "raining"]) is False (no subject before the verb);
                 is_statement(["she", "is", "very", "happy"]) is False (no scene shape)
        """
        body = _body(words)
        if not body or body[0] in QUESTION_WORDS:
            return False
        for i in range(1, len(body)):
            if body[i] not in self.statement_verbs:
                continue
            before, after = body[i - 1], body[i + 1] if i + 1 < len(body) else ""
            if before in SCENE_SUBJECTS or "PREP" in self.tags(after):
                return True
            if before in self.span_words and not self.tags(before) & {"PRON", "DET", "NUMBER"} and before not in PERSONAL:
                return True
        return False

    def abstain_confidence(self, words: list[str]) -> float:
        """How sure an abstention is: less when the sentence has the shape of an imperative whose
        verb training lacked: first (after the address and an optional "can you" / "could you
        please") an open-class word, no keyword of the grammar nor a question word ("do"), then a
        determiner, a pronoun, a preposition or a particle ("yank the cable", "shut off the tv").

        Example: abstain_confidence(["thanks"]) == 0.9; abstain_confidence(["yank", "the", "cable"]) == 0.5
        """
        body = _body(words)
        if len(body) > 2 and "MODAL" in self.tags(body[0]) and body[1] == "you":
            body = _body(body[2:])
        if len(body) > 1 and self.tags(body[0]) == OPEN_CLASS and body[0] not in QUESTION_WORDS and (
                self.tags(body[1]) & {"DET", "PRON", "PREP"} or body[1] in PARTICLES):
            return UNSEEN_VERB_CONFIDENCE
        return ABSTAIN_CONFIDENCE

    def _determiner(self, word: str) -> bool:
        tags = self.tags(word)
        return "DET" in tags and "PRON" not in tags  # "the", "my"; not "this", "her" ("help her close ...")


def _body(words: list[str]) -> list[str]:
    i = 0
    while i < len(words) and words[i] in LEADING_WORDS:
        i += 1
    return words[i:]


def posterior_share(scores: list[float], same: list[bool], covered: float = 1.0) -> float:
    """The confidence of the best reading: its command's share of exp(score) over the readings.

    ``scores``: the k best readings' log scores, best first; ``same[j]``: whether reading j gives
    the best reading's command (``same[0]`` is True); ``covered``: the share of words parsed.
    Example: posterior_share([0.0, 0.0], [True, False]) == 0.5;
             posterior_share([0.0, math.log(1 / 3)], [True, False]) == 0.75
    """
    if not scores:
        return 0.0
    top = scores[0]
    weights = [math.exp(s - top) for s in scores]
    return covered * sum(w for w, s in zip(weights, same) if s) / sum(weights)
