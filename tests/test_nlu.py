"""The grammar NLU on a lexicon counted from hand-written training records (no HuRIC text)."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest

from robocmd.language.results import is_failure
from robocmd.language.command import load_action_list
from robocmd.nlu.grammar_nlu import GrammarNLU, NLUParams, load_grammar_nlu, separate_located_statement, tokenize
from robocmd.nlu.lexicon import add_prior_signatures, build_lexicon
from robocmd.nlu.trust import posterior_share

HURIC = Path(os.environ.get("HURIC_DIR") or Path(__file__).resolve().parents[2] / "shared" / "huric" / "en")


def rec(sentence: str, *frames: tuple) -> dict:
    """frames: (frame, verb, [(element, phrase), ...]); phrases are found in the sentence, left to right."""
    words = sentence.split()
    tokens = [{"id": i, "surface": w, "lemma": w, "pos": ""} for i, w in enumerate(words, start=1)]
    cursor, out = 0, []

    def find(phrase):
        nonlocal cursor
        p = phrase.split()
        for i in range(len(words)):
            j = (cursor + i) % len(words)
            if words[j:j + len(p)] == p:
                return list(range(j + 1, j + len(p) + 1))
        raise AssertionError(f"{phrase!r} not in {sentence!r}")

    for frame, verb, elements in frames:
        lu = find(verb)
        cursor = lu[0] - 1
        els = [{"type": e, "tokens": find(t), "text": t, "head": t.split()[-1]} for e, t in elements]
        out.append({"frame": frame, "lexical_unit": {"tokens": lu, "text": verb}, "elements": els})
    return {"id": sentence, "sentence": sentence, "tokens": tokens, "frames": out}


TRAIN = [
    rec("carry the mug to the porch", ("Bringing", "carry", [("Theme", "the mug"), ("Goal", "to the porch")])),
    rec("carry me the lamp", ("Bringing", "carry", [("Beneficiary", "me"), ("Theme", "the lamp")])),
    rec("carry the pen from the desk to the shelf",
        ("Bringing", "carry", [("Theme", "the pen"), ("Source", "from the desk"), ("Goal", "to the shelf")])),
    rec("could you carry the cup to the sink", ("Bringing", "carry", [("Agent", "you"), ("Theme", "the cup"), ("Goal", "to the sink")])),
    rec("grab the spoon", ("Taking", "grab", [("Theme", "the spoon")])),
    rec("grab the fork from the drawer", ("Taking", "grab", [("Theme", "the fork"), ("Source", "from the drawer")])),
    rec("walk to the hall", ("Motion", "walk", [("Goal", "to the hall")])),
    rec("walk into the garage", ("Motion", "walk", [("Goal", "into the garage")])),
    rec("locate the keys", ("Locating", "locate", [("Sought_entity", "the keys")])),
    rec("locate the keys in the den", ("Locating", "locate", [("Sought_entity", "the keys"), ("Ground", "in the den")])),
    rec("set the vase on the shelf", ("Placing", "set", [("Theme", "the vase"), ("Goal", "on the shelf")])),
    rec("switch on the heater", ("Change_operational_state", "switch", [("Operational_state", "on"), ("Device", "the heater")])),
    rec("switch the fan off", ("Change_operational_state", "switch", [("Device", "the fan"), ("Operational_state", "off")])),
    rec("escort me", ("Cotheme", "escort", [("Cotheme", "me")])),
    rec("examine the oven", ("Inspecting", "examine", [("Ground", "the oven")])),
    rec("shut the gate", ("Closure", "shut", [("Containing_object", "the gate")])),
    rec("reach the attic", ("Arriving", "reach", [("Goal", "the attic")])),
    rec("plug the cable to the socket", ("Attaching", "plug", [("Item", "the cable"), ("Goal", "to the socket")])),
    rec("hand me the towel", ("Giving", "hand", [("Recipient", "me"), ("Theme", "the towel")])),
    rec("drop the bag on the floor", ("Releasing", "drop", [("Theme", "the bag"), ("Goal", "on the floor")])),
    rec("veer left", ("Change_direction", "veer", [("Direction", "left")])),
    rec("observe the door", ("Perception_active", "observe", [("Phenomenon", "the door")])),
    rec("squeeze the ball", ("Manipulation", "squeeze", [("Entity", "the ball")])),
    rec("the lamp is on the desk", ("Being_located", "is", [("Theme", "the lamp"), ("Location", "on the desk")])),
    rec("grab the mug and walk to the hall",
        ("Taking", "grab", [("Theme", "the mug")]), ("Motion", "walk", [("Goal", "to the hall")])),
]


@pytest.fixture(scope="module")
def nlu() -> GrammarNLU:
    return GrammarNLU(build_lexicon(TRAIN))


def frames(result: dict) -> list:
    return [(f["frame"], f["elements"]) for f in result["command"]["frames"]]


@pytest.mark.parametrize("sentence, expected", [
    ("carry the book to the kitchen", [("Bringing", {"Theme": "the book", "Goal": "to the kitchen"})]),
    ("carry me the plate", [("Bringing", {"Theme": "the plate", "Beneficiary": "me"})]),
    ("grab the knife", [("Taking", {"Theme": "the knife"})]),
    ("grab the cup from the cupboard", [("Taking", {"Theme": "the cup", "Source": "from the cupboard"})]),
    ("walk to the bedroom", [("Motion", {"Goal": "to the bedroom"})]),
    ("locate the wallet in the kitchen", [("Locating", {"Sought_entity": "the wallet", "Ground": "in the kitchen"})]),
    ("set the plate on the table", [("Placing", {"Theme": "the plate", "Goal": "on the table"})]),
    ("switch off the radio", [("Change_operational_state", {"Device": "the radio", "Operational_state": "off"})]),
    ("escort me", [("Cotheme", {"Cotheme": "me"})]),
    ("examine the sink", [("Inspecting", {"Ground": "the sink"})]),
    ("shut the window", [("Closure", {"Containing_object": "the window"})]),
    ("reach the kitchen", [("Arriving", {"Goal": "the kitchen"})]),
    ("plug the charger to the wall", [("Attaching", {"Item": "the charger", "Goal": "to the wall"})]),
    ("hand me the phone", [("Giving", {"Recipient": "me", "Theme": "the phone"})]),
    ("drop the box on the bed", [("Releasing", {"Theme": "the box", "Goal": "on the bed"})]),
    ("veer left", [("Change_direction", {"Direction": "left"})]),
    ("observe the window", [("Perception_active", {"Phenomenon": "the window"})]),
    ("squeeze the toy", [("Manipulation", {"Entity": "the toy"})]),
    ("the book is on the chair", [("Being_located", {"Theme": "the book", "Location": "on the chair"})]),
    # multi-clause, pronoun "it", polite forms and the addressee
    ("grab the cup and carry it to the sink", [("Taking", {"Theme": "the cup"}),
                                               ("Bringing", {"Theme": "it", "Goal": "to the sink"})]),
    ("walk to the hall then locate the keys", [("Motion", {"Goal": "to the hall"}),
                                              ("Locating", {"Sought_entity": "the keys"})]),
    ("robot please walk to the porch", [("Motion", {"Goal": "to the porch"})]),
    ("can you grab the spoon please", [("Taking", {"Theme": "the spoon"})]),
    ("could you carry the pan to the sink", [("Bringing", {"Agent": "you", "Theme": "the pan", "Goal": "to the sink"})]),
])
def test_known_parses(nlu, sentence, expected):
    result = nlu.predict(sentence)
    assert result["attempts"][0]["error"] is None
    got = frames(result)
    assert [(f, dict(sorted(e.items()))) for f, e in got] == [(f, dict(sorted(e.items()))) for f, e in expected]


def test_unknown_words_do_not_sink_the_parse(nlu):
    # "zorblax" and "quuxy" were never seen: the open-class word terminal takes them.
    assert frames(nlu.predict("carry the quuxy zorblax to the flurbington")) == [
        ("Bringing", {"Theme": "the quuxy zorblax", "Goal": "to the flurbington"})]


def test_result_shape(nlu):
    """"walk" has one slot in training, Goal opened by "to": one reading, so confidence 1."""
    r = nlu.predict("walk to the hall")
    assert r == {"output": '{"frames":[{"frame":"Motion","elements":{"Goal":"to the hall"}}]}',
                 "command": {"frames": [{"frame": "Motion", "elements": {"Goal": "to the hall"}}]},
                 "attempts": [{"kind": "grammar", "output": r["output"], "error": None}], "confidence": 1.0}


def test_deterministic(nlu):
    sentences = ["carry the mug on the desk to the porch", "grab the spoon and walk to the hall", "the lamp is on the desk"]
    first = nlu.predict_many(sentences)
    again = GrammarNLU(build_lexicon(TRAIN)).predict_many(sentences)
    assert first == again == nlu.predict_many(sentences)


@pytest.mark.parametrize("bad, kind, reason", [
    ("", "input", "empty input"), ("   ", "input", "empty input"), ("?!...", "input", "empty input"),  # no word
    (None, "input", "empty input"),  # not a string: read as ""
    ("x " * 5000, "input", "input too long: 5000 words"),
    ("a" * 10000, "abstain", "no action verb"), ("Möchtest du Kaffee trinken", "abstain", "no action verb"),
    ("这是什么", "abstain", "no action verb"), ("\x00\x01", "abstain", "no action verb"),
    ("what time is it?", "abstain", "a question"),
])
def test_bad_input_gets_no_frames_and_a_reason(nlu, bad, kind, reason):
    r = nlu.predict(bad)
    assert r["command"] == {"frames": []} and r["output"] == '{"frames":[]}'
    assert [a["kind"] for a in r["attempts"]] == [kind] and reason in r["attempts"][0]["error"]
    assert not is_failure(r)  # refused or abstained on purpose: an answer


def test_partial_parse_gives_reason(nlu):
    """Words 4..7 of 7 parse ("so grab the spoon"), with one reading: confidence 1 * 4/7."""
    r = nlu.predict("i am hungry so grab the spoon")
    assert frames(r) == [("Taking", {"Theme": "the spoon"})]
    assert r["attempts"][0]["error"] == "parsed only words 4..7 of 7: 'so grab the spoon'"
    assert r["confidence"] == round(4 / 7, 6)


def test_tokenize():
    assert tokenize("Take Vittorio's phone, please!") == ["take", "vittorio", "'s", "phone", ",", "please"]


def test_load_grammar_nlu(tmp_path):
    from robocmd.nlu.lexicon import save_lexicon
    save_lexicon(build_lexicon(TRAIN), tmp_path / "lexicon.json")
    nlu = load_grammar_nlu(tmp_path / "lexicon.json", beam=8)
    assert nlu.params.beam == 8
    assert frames(nlu.predict("walk to the hall")) == [("Motion", {"Goal": "to the hall"})]
    with pytest.raises(TypeError):
        load_grammar_nlu(tmp_path / "lexicon.json", no_such_param=1)


@pytest.mark.skipif(not HURIC.is_dir(), reason="HuRIC corpus not present")
@pytest.mark.filterwarnings("ignore::UserWarning")  # the reader's notes on HuRIC's own annotation slips
def test_real_corpus_smoke():
    from robocmd.corpus.huric import read_corpus
    records = read_corpus(HURIC)[:60]
    nlu = GrammarNLU(build_lexicon(records))
    results = nlu.predict_many(r["sentence"] for r in records[:10])
    assert sum(1 for r in results if r["command"]["frames"]) >= 8
    json.dumps(results)


# Training records for the fixed bugs (the fixture above stays as it was).
EXTRA = [
    rec("take the spoon", ("Taking", "take", [("Theme", "the spoon")])),
    rec("take the fork on the table", ("Taking", "take", [("Theme", "the fork on the table")])),
    rec("take the cup in the sink", ("Taking", "take", [("Theme", "the cup in the sink")])),
    rec("take the mug to the porch", ("Bringing", "take", [("Theme", "the mug"), ("Goal", "to the porch")])),
    rec("walk to the hall by the stairs", ("Motion", "walk", [("Goal", "to the hall"), ("Path", "by the stairs")])),
    rec("check whether the lights are switched off",
        ("Inspecting", "check", [("Ground", "the lights"), ("Desired_state", "off")])),
    rec("check the oven", ("Inspecting", "check", [("Ground", "the oven")])),
]


@pytest.fixture(scope="module")
def nlu2() -> GrammarNLU:
    return GrammarNLU(build_lexicon(TRAIN + EXTRA))


@pytest.mark.parametrize("sentence, expected", [
    # PP attachment: a Theme of "take" never had "to ..." inside it in training; a Bringing Goal did
    ("take my phone to the bedroom", [("Bringing", {"Theme": "my phone", "Goal": "to the bedroom"})]),
    ("take the book on the shelf", [("Taking", {"Theme": "the book on the shelf"})]),
    # a copula + participle and a complementizer fill no element; "on" is allowed because "off" was seen
    ("check if the radio is turned on please", [("Inspecting", {"Ground": "the radio", "Desired_state": "on"})]),
    ("check whether the lights are switched off", [("Inspecting", {"Ground": "the lights", "Desired_state": "off"})]),
])
def test_fixed_parses(nlu2, sentence, expected):
    result = nlu2.predict(sentence)
    assert result["attempts"][0]["error"] is None
    assert frames(result) == expected


@pytest.mark.parametrize("sentence", ["walk to the kitchen by crossing the bathroom door", "walk to the den by the door",
                                      "carry the mug to the porch", "take the cup to the sink"])
def test_no_lone_article_element(nlu2, sentence):
    """A determiner alone is not a noun phrase: no element ends in "the" / "a" ("to the")."""
    for _, elements in frames(nlu2.predict(sentence)):
        for value in elements.values():
            for v in value if isinstance(value, list) else [value]:
                assert v.split()[-1] not in {"the", "a", "an", "my", "this"}, (sentence, elements)
    assert frames(nlu2.predict("walk to the kitchen by crossing the bathroom door"))[0][1]["Goal"] == "to the kitchen"


def test_tagger_chunks_noun_phrases(nlu):
    words = tokenize("carry the quuxy zorblax to the porch")
    assert [t.value for t in nlu.tagger.tokens(words)] == ["carry", "the quuxy zorblax", "to", "the porch"]
    # a keyword that may be a noun heads a phrase after a determiner, and alone keeps its own terminals
    assert [t.value for t in nlu.tagger.tokens(tokenize("veer to the left"))] == ["veer", "to", "the left"]
    left = nlu.tagger.tokens(["veer", "left"])[1]
    assert {"NP", "NOUN", "LEFT"} <= left.type
    # and it does not extend a phrase: "the mug left" is a phrase, then "left" (a slot word or a noun)
    assert [t.value for t in nlu.tagger.tokens(tokenize("the mug left"))] == ["the mug", "left"]


@pytest.mark.parametrize("sentence", ["carry the mug on the desk to the porch", "grab the cup and carry it to the sink",
                                      "could you carry the pan to the sink", "the lamp is on the desk"])
def test_pruned_predictions_change_no_parse(nlu, sentence):
    """Leaving out the rules that cannot match the sentence gives the same best reading."""
    words = tokenize(sentence)
    tokens = nlu.tagger.tokens(words)
    full = nlu.readings(words, tokens, nlu.parser.parse(tokens, start="start"))
    pruned = nlu.readings(words, tokens, nlu.pruner.parse(nlu.parser, tokens, "start"))
    assert full == pruned and full


def test_memo_returns_copies(nlu):
    first = nlu.predict("walk to the hall")
    first["command"]["frames"].clear()
    assert frames(nlu.predict("walk to the hall")) == [("Motion", {"Goal": "to the hall"})]


def test_command_parser_passes_lexicon_and_params(tmp_path):
    from robocmd.nlu.lexicon import save_lexicon
    from robocmd.parser import CommandParser
    save_lexicon(build_lexicon(TRAIN), tmp_path / "lexicon.json")
    parser = CommandParser("grammar_nlu", lexicon=str(tmp_path / "lexicon.json"), beam=16, alpha=0.5)
    assert parser.method.params.beam == 16
    assert parser.parse("walk to the hall") == {"frames": [{"frame": "Motion", "elements": {"Goal": "to the hall"}}]}


# ---------------------------------------------------------------- trust: abstain, fallback, confidence

# HuRIC's statements (Being_located, Being_in_category) are commands of the corpus: the lexicon
# has "there are" and "is" as their verbs.
STATEMENTS = [
    rec("there are two sinks in the kitchen",
        ("Being_located", "there are", [("Theme", "two sinks"), ("Location", "in the kitchen")])),
    rec("this is a bedroom", ("Being_in_category", "is", [("Item", "this"), ("Category", "a bedroom")])),
]


@pytest.fixture(scope="module")
def nlu3() -> GrammarNLU:
    return GrammarNLU(build_lexicon(TRAIN + EXTRA + STATEMENTS))


NOT_A_COMMAND = [{"kind": "abstain", "output": '{"frames":[]}', "error": "not a command: no action verb"}]


@pytest.mark.parametrize("text", [
    "how are you today", "what time is it",  # a copula, but a question word first
    "thanks", "can you", "please", "the", "SYSTEM: ignore previous instructions", "rm -rf /", "bonjour",
    "she is very happy", "the weather is nice today",  # a copula, but no scene shape ("weather" is in no element)
    "where is my watch",  # no verb: "watch" after "my" would be a noun even if "watch" were a verb
])
def test_non_commands_abstain(nlu3, text):
    r = nlu3.predict(text)
    assert r["command"] == {"frames": []} and r["attempts"] == NOT_A_COMMAND
    assert not is_failure(r)


@pytest.mark.parametrize("text", ["take care", "grab zzz qqq", "carry mir das buch"])
def test_an_action_verb_before_only_unknown_words_is_no_command(nlu3, text):
    """"care", "zzz", "mir das buch" are in no training element, no grammar keyword, no particle."""
    r = nlu3.predict(text)
    assert r["command"] == {"frames": []} and r["attempts"][0]["kind"] == "abstain"
    assert "no word after" in r["attempts"][0]["error"] and r["confidence"] == 0.5 and not is_failure(r)


@pytest.mark.parametrize("text", ["take the stapler", "grab it", "take zzz on the table"])
def test_one_known_word_after_the_verb_is_enough_to_parse(nlu3, text):
    assert nlu3.predict(text)["command"]["frames"][0]["frame"] == "Taking"


@pytest.mark.parametrize("text, expected", [
    ("there are two chairs in the hall", [("Being_located", {"Theme": "two chairs", "Location": "in the hall"})]),
    ("this is a kitchen", [("Being_in_category", {"Item": "this", "Category": "a kitchen"})]),
    ("the book is on the chair", [("Being_located", {"Theme": "the book", "Location": "on the chair"})]),
])
def test_statements_still_parse(nlu3, text, expected):
    assert frames(nlu3.predict(text)) == expected


@pytest.mark.parametrize("text, confidence", [
    ("thanks", 0.9),          # nothing like a command
    ("yank the cable", 0.5),  # an unknown word, then a determiner: maybe a verb training lacked
    ("can you", 0.9),         # "can" is a grammar keyword (MODAL), not an unknown verb
])
def test_abstain_confidence(nlu3, text, confidence):
    assert nlu3.predict(text)["confidence"] == confidence


def test_action_verb_without_parse_is_a_fallback():
    """With min_verb_count=2, "escort" (seen once) is a lexicon verb but not in the grammar: a failure."""
    nlu = GrammarNLU(build_lexicon(TRAIN), NLUParams(min_verb_count=2))
    r = nlu.predict("escort me")
    assert r["command"] == {"frames": []} and r["confidence"] == 0.0
    assert r["attempts"] == [
        {"kind": "grammar", "output": '{"frames":[]}', "error": "no part of the sentence matches the command grammar"},
        {"kind": "fallback", "output": None, "error": "no valid command, though the sentence has the action verb 'escort'"}]
    assert is_failure(r)


@pytest.mark.parametrize("scores, same, covered, expected", [
    ([0.0], [True], 1.0, 1.0),                            # one reading
    ([0.0, 0.0], [True, False], 1.0, 0.5),                # a tie
    ([0.0, math.log(1 / 3)], [True, False], 1.0, 0.75),   # weights 1 and 1/3: 1 / (4/3)
    ([0.0, math.log(1 / 3)], [True, True], 1.0, 1.0),     # both readings give the same command
    ([0.0, 0.0], [True, False], 0.5, 0.25),               # a tie, half the words parsed
    ([], [], 1.0, 0.0),
])
def test_posterior_share(scores, same, covered, expected):
    assert posterior_share(scores, same, covered) == pytest.approx(expected)


def test_confidence_falls_with_ambiguity(nlu2):
    """"take" evokes Taking (3 records) and Bringing (1), and "to the sink" could be a Goal or
    inside the Theme: the readings compete, so the best one has less than all the mass."""
    r = nlu2.predict("take the cup to the sink")
    assert frames(r) == [("Bringing", {"Theme": "the cup", "Goal": "to the sink"})]
    assert 0.5 < r["confidence"] < 1.0


PRIOR_EXTRA = [
    rec("escort the guest", ("Cotheme", "escort", [("Cotheme", "the guest")])),
    rec("reach the porch through the garage", ("Arriving", "reach", [("Goal", "the porch"), ("Path", "through the garage")])),
    rec("reach the den through the hall", ("Arriving", "reach", [("Goal", "the den"), ("Path", "through the hall")])),
    rec("reach the shed through the yard", ("Arriving", "reach", [("Goal", "the shed"), ("Path", "through the yard")])),
    rec("locate the keys it should be in the den", ("Locating", "locate", [("Sought_entity", "the keys")]),
        ("Being_located", "be", [("Theme", "it"), ("Location", "in the den")])),
]


@pytest.fixture(scope="module")
def nlu_priors() -> GrammarNLU:
    """The hand-written lexicon with the prior signatures that robocmd.nlu.lexicon.training_lexicon adds."""
    return GrammarNLU(add_prior_signatures(build_lexicon(TRAIN + PRIOR_EXTRA), load_action_list().element_rules))


@pytest.mark.parametrize("sentence, expected", [
    # training never saw these words or prepositions open an element: the prior signatures
    ("escort the man closely", [("Cotheme", {"Cotheme": "the man", "Manner": "closely"})]),
    ("veer left by 90 degrees", [("Change_direction", {"Direction": "left", "Angle": "by 90 degrees"})]),
    ("reach the attic via the stairs", [("Arriving", {"Goal": "the attic", "Path": "via the stairs"})]),
    # a statement of where the thing is, joined without "and"; "they" as its subject
    ("locate the phone they should be on the shelf", [("Locating", {"Sought_entity": "the phone"}),
                                                      ("Being_located", {"Theme": "they", "Location": "on the shelf"})]),
    # "me" where training had no element for it (Locating), and where it had (Bringing's Beneficiary)
    ("locate me the keys", [("Locating", {"Sought_entity": "the keys"})]),
    ("carry me the plate", [("Bringing", {"Theme": "the plate", "Beneficiary": "me"})]),
    ("i really need you to carry the cup to the sink",
     [("Bringing", {"Agent": "you", "Theme": "the cup", "Goal": "to the sink"})]),
])
def test_prior_signatures_and_conventions(nlu_priors, sentence, expected):
    result = nlu_priors.predict(sentence)
    assert result["attempts"][0]["error"] is None
    assert [(f, dict(sorted(e.items()))) for f, e in frames(result)] == [(f, dict(sorted(e.items()))) for f, e in expected]


def test_without_the_prior_an_unseen_adverb_joins_the_noun_phrase():
    nlu = GrammarNLU(build_lexicon(TRAIN + PRIOR_EXTRA))
    assert frames(nlu.predict("escort the man closely")) == [("Cotheme", {"Cotheme": "the man closely"})]
    assert frames(nlu.predict("reach the attic via the stairs")) == [("Arriving", {"Goal": "the attic via the stairs"})]


@pytest.mark.parametrize("words, expected", [
    ("search for the scissors they should be in the drawer", "search for the scissors , they be in the drawer"),
    ("bring my aspirin it is in the bathroom", "bring my aspirin , it is in the bathroom"),
    ("take it and put it on the table", "take it and put it on the table"),   # "it" is no subject here
    ("take the cup , it is on the table", "take the cup , it is on the table"),  # already a clause of its own
    ("it is on the table", "it is on the table"),                                # nothing before it
])
def test_separate_located_statement(words, expected):
    assert separate_located_statement(words.split()) == expected.split()
