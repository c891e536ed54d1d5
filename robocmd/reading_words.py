"""What a reading holds of the sentence's words: the nouns it reads, the content words it leaves out, the pronouns it
leaves with nothing to stand for.

The act-or-ask policy (robocmd.policy) and the verifier (robocmd.verifier) read a result through these: a reading that
leaves a content word out of every element, or a pronoun of no antecedent, is one the robot asks about, never acts
on in silence. "bring the mug slowly and carefully to the kitchen" read as Theme "the mug" and Manner "slowly" leaves
"carefully" and "kitchen" out; "put it on the table" leaves "it" standing for nothing.
"""

from __future__ import annotations

from robocmd.grounding.wordnet import WordNet
from robocmd.grounding.words import PRONOUNS, ROBOT_WORDS, SPEAKER_WORDS
from robocmd.text.verb_forms import ACTION_VERBS
from robocmd.text.word_classes import ADVERBS, DETERMINERS, FILLERS, MODALS, PREPOSITIONS

# Words of a hedge or of politeness that no noun is ("could you maybe possibly ...", "kindly")
HEDGES = frozenset("maybe perhaps possibly probably kindly somehow".split())
CLOSED = DETERMINERS | FILLERS | MODALS | PREPOSITIONS | ADVERBS | HEDGES   # words of no noun
# A sentence's words a reading need not hold: its action verbs, and the pronouns (read_share)
NOT_READ = ACTION_VERBS | PRONOUNS | ROBOT_WORDS | SPEAKER_WORDS
# Words that no element need hold besides NOT_READ and CLOSED: "there are", the verbs of a want ("i would like you to").
# Chosen on the gold commands of train and dev: with them, 15 of the 590 gold commands leave a content word out of
# every element (HuRIC leaves a second clause unannotated), 39 without.
NOT_CONTENT = frozenset("there here is are am was were be been being do does did done has have had as why like likes "
                        "want wants need needs think wish would".split())
# Elements that name a person or a thing (a reading whose such element names none is not offered).
NAMING_ELEMENTS = frozenset({"Agent", "Theme", "Goal", "Beneficiary", "Recipient", "Sought_entity", "Phenomenon",
                             "Containing_object", "Container_portal", "Device", "Item", "Ground", "Location",
                             "Cotheme", "Person", "Donor", "Perceiver", "Cognizer", "Inspector"})
# Pronouns that stand for a thing said elsewhere: without an antecedent and without the caller's referent, a question
THING_PRONOUNS = frozenset({"it", "them", "this", "that", "these", "those"})


def names_a_thing(value: str) -> bool:
    """A pronoun, or a word WordNet knows as a noun (robocmd.grounding.wordnet); without WordNet, a word of no
    closed class that is no "-ly" adverb."""
    wordnet = WordNet.default()
    for word in value.split():
        if word in PRONOUNS or word in SPEAKER_WORDS or word in ROBOT_WORDS:
            return True
        if word in CLOSED or word.endswith("ly"):
            continue
        if wordnet is None or wordnet.senses(word):
            return True
    return False


def holds_no_noun(word: str) -> bool:
    """Whether a word of an element names nothing at all: a hedge ("maybe") or an "-ly" adverb WordNet knows no noun
    for ("possibly"; not "jelly"). Closed-class words stay the grounder's to read ("the can", "this")."""
    if word in HEDGES:
        return True
    wordnet = WordNet.default()
    return word.endswith("ly") and not (wordnet is not None and wordnet.senses(word))


def values(command: dict):
    """(frame index, element, value index, value) of every value of a command."""
    for i, frame in enumerate(command.get("frames") or []):
        for element, raw in frame["elements"].items():
            for k, value in enumerate(raw if isinstance(raw, list) else [raw]):
                yield i, element, k, value


def _said(command: dict) -> set[str]:
    return {w for *_, value in values(command) for w in value.split()}


def read_share(command: dict, sentence: str) -> float:
    """The share of the sentence's nouns that the reading's elements hold: "bring the mug slowly and carefully to
    the kitchen" read as Theme and Manner alone leaves "kitchen" unread (1 of 2). Nouns as ``names_a_thing`` reads
    them, less the action verbs (robocmd.text.verb_forms: "take" is a noun too) and the pronouns (the "you" of
    "could you" names the addressee, which HuRIC annotates in some frames only); no nouns: 1."""
    said = _said(command)
    nouns = [w for w in sentence.split() if w not in NOT_READ and names_a_thing(w)]
    return sum(w in said for w in nouns) / len(nouns) if nouns else 1.0


def left_out(command: dict, sentence: str) -> list[str]:
    """The content words of ``sentence`` that no element of ``command`` holds: nouns (``names_a_thing``) and "-ly"
    adverbs, less the action verbs, pronouns and closed-class words. "bring the mug slowly and carefully to the
    kitchen" read as Theme "the mug" and Manner "slowly" leaves ["carefully", "kitchen"]."""
    said = _said(command)
    return [w for w in (sentence or "").split() if w not in said and w not in NOT_READ and w not in CLOSED
            and w not in NOT_CONTENT and not w.isdigit() and (w.endswith("ly") or names_a_thing(w))]


def offerable(command: dict) -> bool:
    """Whether every element that names a thing holds a word that can name one: "maybe possibly" read as an Agent
    holds no noun, so the reading is not offered (nor asked about: "I can't see a maybe possibly here")."""
    return all(names_a_thing(v) for _, element, _, v in values(command) if element in NAMING_ELEMENTS)


def unresolved_pronouns(command: dict, references: list[dict], sentence: str) -> list[tuple[int, str, int, str]]:
    """The values of ``command`` that are a bare pronoun of a thing ("it", "them") with no antecedent: no word of
    another element before it in the sentence names a thing, and the grounding found none for it (no entry in
    ``references``). "put it on the table": [(0, "Theme", 0, "it")]; "take the mug and bring it to me": []."""
    found = {(r["frame"], r["element"], r["index"]) for r in references or [] if r.get("status") == "grounded"}
    every = list(values(command))
    padded = f" {sentence} "
    out = []
    for i, element, k, value in every:
        words = [w for w in value.split() if w not in DETERMINERS and w not in PREPOSITIONS]
        if element not in NAMING_ELEMENTS or not words or any(w not in THING_PRONOUNS for w in words) \
                or (i, element, k) in found:
            continue
        at = padded.find(f" {value} ")
        before = [v for j, e, m, v in every if (j, e, m) != (i, element, k) and 0 <= padded.find(f" {v} ") < at]
        if not any(names_a_thing(w) and w not in PRONOUNS for v in before for w in v.split()):
            out.append((i, element, k, value))
    return out
