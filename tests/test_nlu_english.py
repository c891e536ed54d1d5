"""grammar_nlu's rules of English (issue 42), each on sentences that HuRIC does not hold: what a phrase can be
whatever training counted. Each test also shows the reading the rule rules out, with the rule taken away."""

from __future__ import annotations

import pytest

import test_nlu
from test_nlu import rec

import robocmd.nlu.forest as forest
import robocmd.nlu.grammar_nlu as grammar_nlu
from robocmd.nlu.forest import is_direction_phrase, modifies_pronoun, receives_nothing
from robocmd.nlu.grammar_nlu import GrammarNLU, _speaker_wish
from robocmd.nlu.lexicon import build_lexicon, signature_count
from robocmd.nlu.tagger import WordTagger, unknown_clause_verb

# test_nlu's training records, and what each rule needs beside them
TRAIN = [
    *test_nlu.TRAIN,
    rec("walk to the door", ("Motion", "walk", [("Goal", "to the door")])),
    rec("walk to the sink", ("Motion", "walk", [("Goal", "to the sink")])),
    rec("walk forward", ("Motion", "walk", [("Direction", "forward")])),
    rec("walk to your right", ("Motion", "walk", [("Direction", "to your right")])),
    rec("carry me the cup", ("Bringing", "carry", [("Beneficiary", "me"), ("Theme", "the cup")])),
    rec("carry the box on the shelf to the porch",
        ("Bringing", "carry", [("Theme", "the box on the shelf"), ("Goal", "to the porch")])),
    rec("could you grab the plate", ("Taking", "grab", [("Agent", "you"), ("Theme", "the plate")])),
    rec("search for the keys", ("Locating", "search", [("Sought_entity", "for the keys")])),
    rec("search the den for the keys",
        ("Locating", "search", [("Ground", "the den"), ("Sought_entity", "for the keys")])),
]


@pytest.fixture(scope="module")
def lexicon() -> dict:
    return build_lexicon(TRAIN)


def parse(lexicon: dict, sentence: str) -> list:
    result = GrammarNLU(lexicon).predict(sentence)
    return [(f["frame"], f["elements"]) for f in result["command"]["frames"]]


def test_a_direction_is_no_place(lexicon, monkeypatch):
    assert parse(lexicon, "walk to your left") == [("Motion", {"Direction": "to your left"})]
    assert parse(lexicon, "walk to the left of the sofa") == [("Motion", {"Goal": "to the left of the sofa"})]
    monkeypatch.setattr(forest, "is_direction_phrase", lambda words: False)
    assert parse(lexicon, "walk to your left") == [("Motion", {"Goal": "to your left"})]


@pytest.mark.parametrize("words, expected", [
    ("left", True), ("to your left", True), ("towards the back", True), ("straight ahead", True),
    ("to the left of the sofa", False), ("to the kitchen", False), ("the left door", False), ("to", False),
])
def test_is_direction_phrase(words, expected):
    assert is_direction_phrase(words.split()) is expected


@pytest.mark.parametrize("sentence, person", [("hand her the cup", "her"), ("hand him the keys", "him"),
                                              ("hand us the plates", "us")])
def test_a_slot_of_me_takes_the_other_persons(lexicon, sentence, person):
    theme = sentence.split(person + " ")[1]
    assert parse(lexicon, sentence) == [("Giving", {"Recipient": person, "Theme": theme})]


def test_a_person_counts_as_me_where_it_takes_its_slot(lexicon):
    # "her" in Bringing's slot of "me", counted as "me" (robocmd.nlu.lexicon.signature_count): a Beneficiary, not the
    # one-example Area an unseen word would otherwise favour
    assert signature_count({"w:me": 12, "np": 3}, "w:her") == 12
    assert parse(lexicon, "carry her the box") == [("Bringing", {"Beneficiary": "her", "Theme": "the box"})]


def test_imperatives_run_on_without_a_separator(lexicon, monkeypatch):
    assert parse(lexicon, "walk to the porch grab the lamp") == [("Motion", {"Goal": "to the porch"}),
                                                                 ("Taking", {"Theme": "the lamp"})]
    # a request run on to a statement, its "you" in the request's frame
    assert parse(lexicon, "the lamp is on the desk could you grab it") == [
        ("Being_located", {"Theme": "the lamp", "Location": "on the desk"}), ("Taking", {"Agent": "you", "Theme": "it"})]
    # a verbless start is no clause of its own
    assert GrammarNLU(lexicon).predict("grab the cup the lamp is on the desk")["attempts"][0]["error"]
    monkeypatch.setattr(grammar_nlu, "grammar_text", lambda *a: grammar_without_run_on(*a))
    assert GrammarNLU(lexicon).predict("walk to the porch grab the lamp")["attempts"][0]["error"]


def grammar_without_run_on(*args) -> str:
    """The grammar without run-on clauses."""
    from robocmd.nlu.grammar import grammar_text
    return grammar_text(*args).replace(" | run_on)*", ")*")


@pytest.mark.parametrize("before, wish", [
    ("i want to", True), ("i really want to", True), ("we used to", True), ("she needs to", True),
    ("i want you to", False), ("go to", False), ("", False), ("i want", False),
])
def test_speaker_wish(before, wish):
    assert _speaker_wish(before.split()) is wish


def test_the_speakers_wish_is_no_command(lexicon):
    assert parse(lexicon, "i want to walk to the hall grab the cup") == [("Taking", {"Theme": "the cup"})]


def test_a_person_with_nothing_to_receive_is_the_one_taken(lexicon, monkeypatch):
    assert parse(lexicon, "carry me to the porch") == [("Bringing", {"Theme": "me", "Goal": "to the porch"})]
    monkeypatch.setattr(forest, "modifies_pronoun", lambda words: False)
    monkeypatch.setattr(forest, "receives_nothing", lambda spans, slots: False)
    assert parse(lexicon, "carry me to the porch") != [("Bringing", {"Theme": "me", "Goal": "to the porch"})]


def test_pronoun_and_receiver_checks():
    assert modifies_pronoun("me to the laundry room".split()) and modifies_pronoun("it on the table".split())
    assert not modifies_pronoun("her book".split()) and not modifies_pronoun("the one on the table".split())
    slots = {"Theme": {}, "Beneficiary": {}, "Goal": {}}
    assert receives_nothing([("Beneficiary", ["me"], False), ("Goal", ["to", "the", "porch"], False)], slots)
    assert not receives_nothing([("Beneficiary", ["me"], False), ("Theme", ["the", "cup"], False)], slots)
    assert not receives_nothing([("Beneficiary", ["me"], False)], {"Beneficiary": {}})  # a frame without a Theme


def test_a_locative_phrase_counts_as_every_locative_one_of_a_place():
    ground = {"pp:in": 20, "pp:on": 1, "pp:on+in": 2, "np": 2}
    assert signature_count(ground, "pp:on") == 21 and signature_count(ground, "pp:under") == 21
    assert signature_count(ground, "pp:on+in") == 2 and signature_count(ground, "np") == 2
    source = {"pp:from": 11, "pp:on": 1}   # mostly "from": not a place, each preposition as counted
    assert signature_count(source, "pp:on") == 1 and signature_count(source, "pp:under") == 0


def test_an_unknown_action_after_and_begins_a_clause(lexicon):
    tags = WordTagger(GrammarNLU(lexicon).parser.terminals).tags
    words = "walk to the hall and wash the dishes".split()
    assert unknown_clause_verb(words, 5, tags("wash"))
    assert not unknown_clause_verb("grab the salt and pepper".split(), 4, tags("pepper"))   # no action verb
    assert not unknown_clause_verb("walk to the hall and wash".split(), 5, tags("wash"))    # no object after it
    result = GrammarNLU(lexicon).predict(" ".join(words))
    assert [(f["frame"], f["elements"]) for f in result["command"]["frames"]] == [("Motion", {"Goal": "to the hall"})]
    assert "parsed only words 1..4" in result["attempts"][0]["error"]
    # the clause is read, as one the robot has no frame for: the confidence is not cut for it
    assert result["confidence"] == pytest.approx(GrammarNLU(lexicon).predict("walk to the hall")["confidence"])


def test_a_predeterminer_stays_in_its_noun_phrase(lexicon):
    assert parse(lexicon, "grab all the plates") == [("Taking", {"Theme": "all the plates"})]
    assert parse(lexicon, "grab both the cups") == [("Taking", {"Theme": "both the cups"})]


def test_two_phrases_of_one_element_need_a_coordinator(lexicon, monkeypatch):
    assert parse(lexicon, "search the garage for the phone") == [
        ("Locating", {"Ground": "the garage", "Sought_entity": "for the phone"})]
    words = "search the garage for the phone".split()
    readings = forest.Readings(None, {}, {}, 8, words, [])
    assert readings._uncoordinated((("Sought_entity", 1, 3), ("Sought_entity", 3, 6))) == 1
    assert forest.Readings(None, {}, {}, 8, "grab the cup and the plate".split(), [])._uncoordinated(
        (("Theme", 1, 3), ("Theme", 4, 6))) == 0
