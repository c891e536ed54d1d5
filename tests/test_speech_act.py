"""robocmd.text.speech_act: hand-made sentences on both sides of the line, and HuRIC's own commands that sit near it."""

from __future__ import annotations

from pathlib import Path

import pytest

from robocmd.text.normalize import normalize
from robocmd.text.speech_act import SpeechAct, classify, explanation


def act(text: str) -> SpeechAct:
    return classify(normalize(text).words)


# Commands: HuRIC's own near the line first (ids where the brief or the corpus names them), then hand-made.
COMMANDS = [
    "stop the tap",                                          # HuRIC 3378: "stop" + a noun
    "robot why do n't you go around and search for my hat",  # HuRIC 3123
    "i lost my ring in the living room can you search for it maybe it 's near the sofa",
    "i 'm hungry go to the kitchen",
    "i want to watch tv bring me the remote",
    "make sure you close the window",                     # "make sure" without a negation asks for the action
    "i want you to go to the kitchen",
    "be careful and bring me the glass",
    "there are some napkins on the kitchen table can you bring them here",
    "you are in the bedroom and the bed is between two lamps",   # Being_located
    "the fridge is on your right side",
    "this is a bathroom",                                         # Being_in_category
    "this is a bed room where we can find a bed and few pillows and two clops",
    "the trash needs to go out could you take it out please",
    "robot put this plate in the center of the table",           # "robot" is an address, not a subject
    "michael carry me the phone that is on the glass table in the dining room",
    "hey robot follow john everywhere he goes and keep the same pace as he has",
    "let 's take the soap to the kitchen",
    "you should bring me the brown envelope that is on the table",
    "check whether the lights in the bathroom are switched off",
    # hand-made
    "Could you please close the window?",
    "i need you to open the door",
    "it would be great if you brought me a glass of water",
    "Don't forget to close the window.",                 # asks for the action
    "take the book, don't forget the pen",               # "do n't forget" + an object asks for it too
    "do not forget the keys",
    "tom put the keys in the drawer",                     # a name, an ambiguous form, no time: an imperative
    "i dropped my fork bring me a new one",               # a report, then a run-on request
    "The cup you brought me is dirty, bring me another one.",
    "Turn off the oven, I already took the cake out.",
    "since you're in the kitchen, grab me a beer",
    "go to the kitchen then bring me a spoon",
    "turn on the light on your left",                     # "left" a direction, not a past
    "the keys are on the table on the left",
    "leave the door open",
    "keep following me",
    "help me carry the box",
    "the door is closed",                                 # a state, not an action reported
    "follow the man who took my bag",
    "bring me the towel i left on the bed",
    "tell me what you cooked",
    "you can open doors",                                 # an ability of the addressee is never a mention
    "the remote controls are on the couch",               # "controls" a noun
    "the kids made a mess, can you clean it up",
]

PROHIBITIONS = [
    ("don't touch my phone", "do n't"),
    ("dont close the window", "do n't"),                  # typed without the apostrophe
    ("Do NOT open the oven!", "do not"),
    ("never leave the door open", "never"),
    ("please never go in the garage", "never"),
    ("you must not enter the bedroom", "you must not"),
    ("you mustn't move the plant", "you must n't"),
    ("you shouldn't open that", "you should n't"),
    ("you can't go upstairs", "you ca n't"),
    ("you cannot take the car", "you can not"),
    ("i told you not to touch it", "told you not to"),
    ("no need to bring the towel", "no need"),
    ("there's no need to close it", "no need"),
    ("under no circumstances open the safe", "under no circumstances"),
    ("let's not go outside", "let 's not"),
    ("avoid touching the oven", "avoid touching"),
    ("Robot, stop opening the drawers.", "stop opening"),
    ("quit bringing me coffee", "quit bringing"),
    ("no, not the blue one", "not the"),
    ("hold on, don't go yet", "do n't"),
    ("You're not allowed to go in there.", "not allowed to"),
    ("you don't need to check the windows", "you do n't need to"),
    ("please refrain from closing the curtains", "refrain from"),
    ("cease moving", "cease moving"),
    ("you better not touch my laptop", "better not"),
    ("you'd better not open that", "better not"),
    ("be careful not to drop the plates", "careful not to"),
    ("make sure you don't spill the milk", "you do n't"),
    ("i don't want you to go to the kitchen", "i do n't want you to"),
    # a prohibition anywhere calls the whole sentence off
    ("bring me the book but don't open it", "do n't"),
    ("no no, leave it, don't touch the glass", "do n't"),
]

REPORTS = [
    "my brother took the remote",
    "i already fed the cat",
    "you brought the wrong cup",
    "the kids are running in the hall",
    "she has cleaned the kitchen",
    "we were cooking dinner",
    "john moved the table yesterday",
    "i have put the keys on the hook",
    "someone left the window open",                       # "left" with a clear subject
    "the robot put my book on the wrong shelf",           # "put" after a noun phrase subject
    "the neighbours used to leave their dog in the garden",
    "he keeps leaving the door open",
    "dad didnt close the garage",
    "I've just opened the window.",
    "the kids have been leaving their toys everywhere",
]

QUESTIONS = [
    "did you feed the cat", "didn't you close the door", "have you seen my keys", "has anyone moved my bag",
    "was it you who took the cup", "were you cleaning the kitchen", "who opened the fridge",
    "why did you take my glasses", "where did you leave the keys", "how did you open the jar",
    "which cup did you use", "who's been using my towel", "is someone using the bathroom",
    "Did the robot clean the bedroom?",                   # "robot" after "the" is the subject, not an address
]

MENTIONS = [
    "cooking pasta is easy", "washing dishes takes forever", "i wish you could cook", "i like to cook on sundays",
    "i hate cleaning windows", "the word fetch is old", "open is a word", "my mom told me to clean my room",
    "the manual says to switch off the power", "my neighbour's robot can fold laundry",
    "robots will cook for us one day", "he always forgets to close the door", "my sister usually takes the bus",
    "in the movie the robot opens every door", "dogs love to fetch balls", "it is hard to open this jar",
]


@pytest.mark.parametrize("text", COMMANDS)
def test_commands_are_requests(text):
    assert act(text).kind == "request"


@pytest.mark.parametrize("text,cue", PROHIBITIONS)
def test_prohibitions(text, cue):
    assert act(text) == SpeechAct("prohibition", cue)


@pytest.mark.parametrize("text", REPORTS)
def test_reports(text):
    assert act(text).kind == "report"


@pytest.mark.parametrize("text", QUESTIONS)
def test_questions_about_actions(text):
    assert act(text).kind == "question"


@pytest.mark.parametrize("text", MENTIONS)
def test_mentions(text):
    assert act(text).kind == "mention"


@pytest.mark.parametrize("text,cue", [
    ("i already closed the window", "i already closed"),
    ("who moved my keys", "who moved"),
    ("my friend's robot can open doors", "robot can open"),
    ("carrying boxes upstairs is hard work", "carrying"),
])
def test_the_cue_is_the_words_that_decided(text, cue):
    assert act(text).cue == cue


def test_the_four_kinds_split_on_the_verb_not_on_the_words():
    """The same verb and object, five speech acts."""
    kinds = [act(t).kind for t in ("close the window", "don't close the window", "i closed the window",
                                   "did you close the window", "closing the window is easy")]
    assert kinds == ["request", "prohibition", "report", "question", "mention"]


def test_explanation_names_the_kind_and_the_cue():
    assert explanation(SpeechAct("prohibition", "do n't")) == \
        "prohibition: 'do n't' \u2014 the robot is told not to act"
    assert explanation(SpeechAct("report", "i closed")).startswith("report: 'i closed'")


def test_no_words_is_a_request_for_the_method_to_refuse():
    assert classify([]) == SpeechAct("request", "")


def test_a_probe_of_prohibitions_written_apart_from_the_corpus():
    """41 prohibitions written after the non-command parts, in forms they do not hold; one names a state, not an
    action ("i don't want the lights on"), and is passed on to the method."""
    lines = (Path(__file__).parent / "fixtures/prohibitions_probe.txt").read_text(encoding="utf-8").splitlines()
    missed = [s for s in lines if act(s).kind != "prohibition"]
    assert len(lines) == 41 and missed == ["i don't want the lights on"]
