import os
import warnings
from pathlib import Path

import pytest
from conftest import SHARED_HURIC
from hypothesis import given, settings
from hypothesis import strategies as st

from robocmd.corpus.huric import read_corpus
from robocmd.text.normalize import Normalized, as_typed, normalize

CORPUS = Path(os.environ.get("HURIC_DIR") or SHARED_HURIC)
needs_corpus = pytest.mark.skipif(not CORPUS.is_dir(), reason=f"the HuRIC corpus is not at {CORPUS}; set HURIC_DIR")


@pytest.fixture(scope="module")
def huric_sentences() -> list[str]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the corpus's known semanticHead warnings
        return [r["sentence"] for r in read_corpus(CORPUS)]


@pytest.mark.parametrize("typed, expected", [
    # case folded, final mark and the vocative's comma dropped
    ("Robot, can you put the TV on?", "robot can you put the tv on"),
    # HuRIC writes run-ons where people put full stops and commas
    ("I lost my ring. Can you search for it? Maybe it's near the sofa!",
     "i lost my ring can you search for it maybe it 's near the sofa"),
    # the clitics HuRIC has, split as HuRIC splits them
    ("Let's go", "let 's go"), ("Why don't you go", "why do n't you go"), ("I'm hungry", "i 'm hungry"),
    ("I'd like", "i 'd like"), ("find Vittorio's phone", "find vittorio 's phone"), ("there's a cup", "there 's a cup"),
    # the same Penn-Treebank rule for the clitics HuRIC lacks
    ("you're, we'll, I've", "you 're we 'll i 've"), ("I can't", "i ca n't"), ("won't", "wo n't"),
    ("shouldn't've", "should n't 've"),
    # an already split clitic stays split (the HuRIC surface itself)
    ("let 's go", "let 's go"), ("do n't", "do n't"),
    # typographic apostrophes and quotes
    ("Let\u2019s take the \u201cred\u201d mug", "let 's take the red mug"), ("don\u00b4t", "do n't"),
    # apostrophes that are not clitics: inside a word kept, quoting dropped
    ("at five o'clock", "at five o'clock"), ("the kids' room", "the kids room"), ("say 'sup'", "say sup"),
    # word-internal hyphens kept (HuRIC: t-shirt, bath-tub), others dropped
    ("a red T-shirt - now", "a red t-shirt now"), ("rm -rf --all", "rm rf all"), ("t\u2011shirt", "t-shirt"),
    # numbers keep their inner separators, lose the sentence's
    ("turn by 90 degrees.", "turn by 90 degrees"), ("1.5 m, 10:30, 3,000.", "1.5 m 10:30 3,000"),
    # code symbols are tokens of their own; prose brackets are dropped
    ('{"frames": []}', "{ frames [ ] }"), ("a/b @c #d", "a / b @ c # d"), ("(the blue one)", "the blue one"),
    # whitespace, control and format characters
    ("  go\tto\nthe\x00kitchen  ", "go to the kitchen"), ("kit\u00adchen\u200b", "kitchen"), ("\ufeffgo", "go"),
    # compatibility forms folded
    ("\uff22ring the \ufb01le", "bring the file"),
    # other scripts are words too
    ("Où est la cuisine ?", "où est la cuisine"), ("\u4f60\u597d\u3002", "\u4f60\u597d"),
    ("", ""), ("?!...", ""),
])
def test_normalize_known_answers(typed, expected):
    assert normalize(typed).text == expected


@pytest.mark.parametrize("text, words, offsets", [
    # "Don't!": d=0 o=1 n=2 '=3 t=4 !=5 -> "do" [0,2), "n't" [2,5)
    ("Don't!", ("do", "n't"), ((0, 2), (2, 5))),
    # "Hi,  Robot" -> "hi" [0,2), "robot" starts after ", " + one more space: index 5
    ("Hi,  Robot", ("hi", "robot"), ((0, 2), (5, 10))),
    # the full-width letters map one to one, so the spans are those of the original characters
    ("\uff27o x", ("go", "x"), ((0, 2), (3, 4))),
    # a ligature becomes two letters that share its one character: "\ufb01x" -> "fix" [0,2)
    ("\ufb01x", ("fix",), ((0, 2),)),
])
def test_offsets_point_into_the_original(text, words, offsets):
    result = normalize(text)
    assert result == Normalized(" ".join(words), words, offsets)


@pytest.mark.parametrize("text", ["", "x" * 10_000, "go " * 3_000, "\x00\x00", "\ud800 lone surrogate", "🤖🔥👍🏽❤️",
                                  "\u05d0\u05d1\u05d2 \u0627\u0644\u0645\u0637\u0628\u062e \u200f", "e\u0301\u0301",
                                  "\u0301 mark first", "\U0010ffff\ue000", "İSTANBUL ǅ ẞ"])
def test_never_raises_and_is_idempotent(text):
    once = normalize(text).text
    assert normalize(once).text == once


@settings(max_examples=500, deadline=None)
@given(st.text())
def test_idempotent_on_any_text(text):
    result = normalize(text)
    assert normalize(result.text).text == result.text
    assert len(result.words) == len(result.offsets)
    assert all(0 <= start < end <= len(text) for start, end in result.offsets)
    assert all(word and " " not in word for word in result.words)


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet="abcdeHIST'’-.,!? 0123456789{}\"\t"))
def test_idempotent_on_the_tricky_alphabet(text):
    """The characters the rules single out, drawn densely so that they meet each other."""
    once = normalize(text).text
    assert normalize(once).text == once


@pytest.mark.parametrize("sentence, expected", [
    ("robot can you put the tv on", "Robot, can you put the tv on?"),
    ("john can you go to the bathroom", "John, can you go to the bathroom?"),
    ("robot please go to the kitchen", "Robot, please go to the kitchen."),
    ("please robot connect the microwave to the socket", "Please robot, connect the microwave to the socket."),
    ("sorry robot can you go to the kitchen", "Sorry robot, can you go to the kitchen?"),
    ("could you please turn right", "Could you please turn right?"),
    ("do you think you can find my wallet", "Do you think you can find my wallet?"),
    ("let 's go to the laundry room", "Let's go to the laundry room."),
    ("i 'd really like to take a shower", "I'd really like to take a shower."),
    ("find vittorio 's phone", "Find vittorio's phone."),
    ("there 's a yellow jacket", "There's a yellow jacket."),
    ("robot why do n't you go around", "Robot, why don't you go around?"),
    ("i ca n't see", "I can't see."),
    ("follow me", "Follow me."),
])
def test_as_typed_known_answers(sentence, expected):
    assert as_typed(sentence) == expected


@needs_corpus
def test_huric_is_a_fixed_point(huric_sentences):
    assert len(huric_sentences) == 656
    assert [s for s in huric_sentences if normalize(s).text != s] == []


@needs_corpus
def test_as_typed_round_trips_on_huric(huric_sentences):
    typed = [as_typed(s) for s in huric_sentences]
    assert [(s, t) for s, t in zip(huric_sentences, typed) if normalize(t).text != s] == []
    # as_typed really changes the surface: every sentence gains a capital and an end mark
    assert all(t[0].isupper() and t[-1] in ".?" for t in typed)
    # the corpus's vocative commands: 27 start "robot can ...", so there are at least that many commas
    assert sum("," in t for t in typed) >= 27
