"""reply_logprobs: a reply's teacher-forced log-probability, batched and cached, against one plain forward pass."""

from __future__ import annotations

import pytest
import torch
from fixtures.tiny_llama import build_tiny_model_dir

from robocmd.decoding.generate import render
from robocmd.decoding.score import reply_logprobs
from robocmd.llm.models import load_model
from robocmd.llm.prompts import chat_messages

REPLY = '{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}]}'
SENTENCES = ["bring the book to the kitchen", "go", "take the mug and go to the bedroom please"]
REPLIES = [REPLY, '{"frames":[]}', '{"frames":[{"frame":"Motion","elements":{"Goal":"to the bedroom"}}]}']


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    return load_model(build_tiny_model_dir(tmp_path_factory.mktemp("score") / "m", [*SENTENCES, *REPLIES]))


def plain(model, tokenizer, sentence: str, reply: str) -> float:
    """One unpadded, uncached forward pass over prompt + reply + end of turn."""
    prompt = render(tokenizer, [chat_messages(sentence)])[0]
    answer = tokenizer(reply, add_special_tokens=False)["input_ids"] + [tokenizer.eos_token_id]
    with torch.no_grad():
        logp = torch.log_softmax(model(torch.tensor([prompt + answer])).logits[0].float(), dim=-1)
    return float(logp[len(prompt) - 1:-1].gather(-1, torch.tensor(answer)[:, None]).sum())


def test_batched_cached_scores_are_those_of_a_plain_forward_pass(tiny):
    model, tokenizer = tiny
    pairs = [(s, r) for s in SENTENCES for r in REPLIES]  # rows of different widths share each batch
    got = reply_logprobs(model, tokenizer, [chat_messages(s) for s, _ in pairs], [r for _, r in pairs], batch_size=4)
    for (s, r), lp in zip(pairs, got):
        assert lp == pytest.approx(plain(model, tokenizer, s, r), abs=1e-3)
        assert lp < 0


def test_one_at_a_time_equals_batched(tiny):
    model, tokenizer = tiny
    conv = [chat_messages(s) for s in SENTENCES]
    batched = reply_logprobs(model, tokenizer, conv, REPLIES, batch_size=3)
    single = [reply_logprobs(model, tokenizer, [c], [r], batch_size=1)[0] for c, r in zip(conv, REPLIES)]
    assert batched == pytest.approx(single, abs=1e-4)


def test_mismatched_lengths_and_empty_input(tiny):
    model, tokenizer = tiny
    assert reply_logprobs(model, tokenizer, [], []) == []
    with pytest.raises(ValueError, match="2 conversations but 1 replies"):
        reply_logprobs(model, tokenizer, [chat_messages("a"), chat_messages("b")], ["x"])
