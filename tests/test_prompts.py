"""The one chat prompt: two roles, the canonical target, and the same text in training and inference."""

from __future__ import annotations

import pytest

from robocmd.language.command import canonical_text
from robocmd.llm.prompts import SYSTEM_PROMPT, chat_messages, feedback_messages, target_text
from robocmd.llm.training import sft_examples

RECORD = {"sentence": "bring the book  to the kitchen", "frames": [{"frame": "Bringing", "elements": [
    {"type": "Theme", "text": "the book"}, {"type": "Goal", "text": "to the kitchen"}]}]}


def test_two_roles_system_then_user():
    messages = chat_messages("go to the kitchen")
    assert [m["role"] for m in messages] == ["system", "user"]
    assert messages[0]["content"] == SYSTEM_PROMPT
    assert messages[1]["content"] == "go to the kitchen"


@pytest.mark.parametrize("sentence, user", [("go  to\tthe kitchen ", "go to the kitchen"), ("stop", "stop")])
def test_user_turn_collapses_whitespace(sentence, user):
    assert chat_messages(sentence)[1]["content"] == user


def test_target_is_canonical_text():
    command = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}
    assert target_text(command) == canonical_text(command) == '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'


def test_training_prompt_equals_inference_prompt():
    example = sft_examples([RECORD])[0]
    assert example["prompt"] == chat_messages(RECORD["sentence"])
    assert example["completion"] == [{"role": "assistant", "content":
                                      '{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}]}'}]


def test_feedback_prompt_extends_the_first_prompt():
    msgs = feedback_messages("go to the kitchen", '{"frames":[', "the text ends too early")
    assert msgs[:2] == chat_messages("go to the kitchen")
    assert msgs[2] == {"role": "assistant", "content": '{"frames":['}
    assert "the text ends too early" in msgs[3]["content"] and "Motion(Theme, Source, Goal" in msgs[3]["content"]
