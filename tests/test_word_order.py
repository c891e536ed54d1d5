"""Word orders HuRIC never has (issue 46, robocmd.nlu.word_order): a place, a group or a thing said first, what is
done first said after, going somewhere with someone, helping someone find a place, "let me have", "make your way";
and "go with" a person mid-sentence, a bare noun moved, a Being_located Location opened by any locative
(robocmd.nlu.rewording, robocmd.nlu.grammar).

Every sentence here is written for the test: neither HuRIC nor the GPSR paraphrases hold it. The lexicon is
test_rewording's, counted from hand-written records (its Cotheme verb is "escort", its Giving verb "hand").
"""

from __future__ import annotations

import pytest
from test_rewording import TRAIN, parse, real_wordnet

from robocmd.nlu.grammar_nlu import GrammarNLU
from robocmd.nlu.lexicon import build_lexicon


@pytest.fixture(scope="module")
def nlu() -> GrammarNLU:
    return GrammarNLU(build_lexicon(TRAIN))


def notes(nlu: GrammarNLU, sentence: str) -> list[dict]:
    return nlu.rewording.read(sentence.split()).notes


def test_a_place_said_first_is_read_after_the_command(nlu):
    assert parse(nlu, "in the den , escort the guest") == [("Cotheme", {"Cotheme": "the guest in the den"})]
    said = nlu.rewording.read("next to the den grab the crate and carry it to the cupboard".split())
    assert said.words == "grab the crate next to the den and carry it to the cupboard".split()
    assert said.words == said.shown
    assert said.notes == [{"said": "next to the den", "read_as": "after the command",
                           "how": "a place said first: read after the command, as HuRIC says it"}]


@pytest.mark.parametrize("sentence", [
    "in french you say carry for bring",              # no determiner: a language, no place
    "in the story the butler had to find the keys",   # a clause, not a place
    "in the den there is a crate",                    # no command after the place
])
def test_no_place_said_first(nlu, sentence):
    assert notes(nlu, sentence) == []


def test_going_to_a_place_with_someone_is_cotheme(nlu):
    assert parse(nlu, "walk to the porch with zorblax") == [
        ("Cotheme", {"Cotheme": "with zorblax", "Goal": "to the porch"})]
    assert notes(nlu, "walk to the porch with her")[0]["how"] == "going to a place with someone: Cotheme"
    assert notes(nlu, "walk to the porch with the crate") == []      # "the room with the red door": a place
    assert notes(nlu, "come to the den with me") == []               # the lexicon's own Cotheme order


def test_helping_someone_find_a_place_is_going_there_with_them(nlu):
    assert parse(nlu, "help zorblax find the porch") == [("Cotheme", {"Cotheme": "zorblax", "Goal": "to the porch"})]
    said = nlu.rewording.read("help zorblax to get to the porch".split())
    assert said.words == "escort zorblax to the porch".split()
    assert said.notes == [{"said": "help zorblax to get", "read_as": "escort ... to",
                           "how": "helping someone find or reach a place: going there with them, Cotheme"}]
    assert nlu.rewording.read("help her find her way to the porch".split()).words == "escort her to the porch".split()
    assert parse(nlu, "help me find the keys") == [("Locating", {"Sought_entity": "the keys"})]   # the speaker's
    assert notes(nlu, "help zorblax") == []


def test_let_me_have_is_giving_to_the_speaker(nlu):
    assert parse(nlu, "find the crate and let me have it") == [
        ("Locating", {"Sought_entity": "the crate"}), ("Giving", {"Recipient": "me", "Theme": "it"})]
    assert notes(nlu, "let me have the crate")[0]["read_as"] == "hand me"


@real_wordnet
def test_let_me_have_no_thing_is_the_speakers(nlu):
    assert notes(nlu, "let me have a look") == []


def test_where_someone_is_opens_with_any_locative(nlu):
    assert parse(nlu, "zorblax is by the porch , carry him the crate") == [
        ("Being_located", {"Theme": "zorblax", "Location": "by the porch"}),
        ("Bringing", {"Theme": "the crate", "Beneficiary": "him"})]


@real_wordnet
def test_what_is_done_first_is_read_first(nlu):
    said = nlu.rewording.read("escort the guest after meeting her at the gate".split())
    assert said.words[:5] == "find her at the gate".split() and said.words[5:] == "and escort the guest".split()
    assert said.notes[0] == {"said": "after meeting her at the gate", "read_as": "meet ... and",
                             "how": "a clause of what is done first, said after: read first"}
    assert notes(nlu, "after lunch escort the guest") == []      # no gerund: a time, not a clause


def test_going_with_someone_mid_sentence(nlu):
    assert parse(nlu, "find zorblax in the den go with him")[-1] == ("Cotheme", {"Cotheme": "with him"})
    assert notes(nlu, "the blue one will go with the crate") == []   # no one to go with


def test_moving_a_bare_noun_moves_the_thing(nlu):
    carried = GrammarNLU({**nlu.lexicon, "verbs": {**nlu.lexicon["verbs"], "walk": {"Motion": 3, "Bringing": 1}}})
    assert carried.rewording.read("walk crates to the garage".split()).words[0] == "carry"
    assert carried.rewording.read("walk quux".split()).notes == []   # nothing said of where to: no thing moved


def test_the_group_said_first_is_read_after_the_command(nlu):
    said = nlu.rewording.read("of the crates in the den carry two to the porch".split())
    assert said.words == "carry two to the porch of the crates in the den".split()
    assert said.notes[0]["how"] == "a group to choose from said first: read after the command, as HuRIC says it"
    assert notes(nlu, "of course carry the crate") == []


def test_making_ones_way_is_motion(nlu):
    said = nlu.rewording.read("make your way to the den and grab the crate".split())
    assert said.words == "walk to the den and grab the crate".split()
    assert said.notes == [{"said": "make your way", "read_as": "walk", "how": "making one's way: Motion"}]
    assert notes(nlu, "make way for the guest") == []


def test_a_thing_said_first_is_read_where_its_pronoun_stands(nlu):
    said = nlu.rewording.read("the red crate , could you carry it to the porch".split())
    assert said.words == "could you carry the red crate to the porch".split()
    assert said.notes == [{"said": "the red crate", "read_as": "for 'it'",
                           "how": "a thing said first, then its pronoun: read where the pronoun stands"}]
    assert parse(nlu, "the crates in the den carry them to the porch") == [
        ("Bringing", {"Theme": "the crates in the den", "Goal": "to the porch"})]
    assert notes(nlu, "the crate needs to go out could you carry it to the porch") == []   # a clause, no thing
    assert notes(nlu, "the crate , carry the box to the porch") == []                      # no pronoun of it
