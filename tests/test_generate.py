"""The one decoding loop: its cache and padding against a full forward pass, fast-forward, confidences,
sampling and the shared prefix, on a tiny random Llama (and on the real base model when it is built)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import torch
from fixtures.tiny_llama import build_tiny_model_dir

from robocmd.decoding import drafts
from robocmd.decoding import forward as fwd
from robocmd.decoding import generate as gen
from robocmd.decoding.generate import Decoding, Generation, generate, min_token_confidence, render, sequence_confidence
from robocmd.llm.models import load_model
from robocmd.llm.prompts import chat_messages

ROOT = Path(__file__).resolve().parent.parent
SENTENCES = ["bring the book to the kitchen", "go", "take the mug and go to the bedroom please", "hello",
             "find the remote"]
TEXTS = [*SENTENCES, '{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}]}']


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    model, tokenizer = load_model(build_tiny_model_dir(tmp_path_factory.mktemp("gen") / "m", TEXTS))
    return model, tokenizer


def conversations(sentences=SENTENCES):
    return [chat_messages(s) for s in sentences]


# ---------------------------------------------------------------- confidences, known answers


@pytest.mark.parametrize("probs, forced, seq, least", [
    ([0.9, 0.5, 1.0], [False, False, True], 0.45, 0.5),   # 0.9 * 0.5 * 1; the forced 1.0 is no choice
    ([1.0, 1.0], [True, True], 1.0, 1.0),                 # every token forced: nothing was in doubt
    ([0.2], [False], 0.2, 0.2),
    ([], [], 0.0, 0.0),                                   # no reply, no confidence
])
def test_confidences_known_answers(probs, forced, seq, least):
    g = Generation("x", len(probs), True, tuple(range(len(probs))), tuple(math.log(p) for p in probs), tuple(forced))
    assert sequence_confidence(g) == pytest.approx(seq)
    assert min_token_confidence(g) == pytest.approx(least)


# ---------------------------------------------------------------- the loop against a full forward pass


def test_logprobs_are_those_of_one_full_forward_pass(tiny):
    """Teacher forcing prompt + reply in one pass (no cache, no padding) gives each chosen token's
    log-probability; the batched, cached, padded loop must agree, and greedy picks each argmax."""
    model, tokenizer = tiny
    out = generate(model, tokenizer, conversations(), Decoding(max_new_tokens=12), batch_size=3)
    for row, g in zip(render(tokenizer, conversations()), out):
        ids = torch.tensor([row + list(g.tokens)])
        with torch.no_grad():
            logp = torch.log_softmax(model(ids).logits[0].float(), dim=-1)
        at = logp[len(row) - 1:-1]   # the distribution each reply token was chosen from
        expected = at.gather(-1, torch.tensor(g.tokens)[:, None]).squeeze(-1)
        assert torch.allclose(torch.tensor(g.logprobs), expected, atol=1e-4)
        assert list(g.tokens) == at.argmax(-1).tolist()
        assert 0 <= sequence_confidence(g) <= 1
        assert sequence_confidence(g) == pytest.approx(math.exp(sum(g.logprobs)))


def test_batches_and_single_commands_give_the_same_tokens(tiny):
    model, tokenizer = tiny
    decoding = Decoding(max_new_tokens=10)
    batched = generate(model, tokenizer, conversations(), decoding, batch_size=5)
    single = [generate(model, tokenizer, [c], decoding)[0] for c in conversations()]
    plain = generate(model, tokenizer, conversations(), decoding, batch_size=2, share_prefix=False)
    assert batched == single == plain


# ---------------------------------------------------------------- the shared prefix


def test_the_shared_prefix_is_computed_once_per_process(tiny, monkeypatch):
    model, tokenizer = tiny
    fwd._PREFIXES.pop(model, None)
    stored = []
    real = fwd._store_prefix
    monkeypatch.setattr(fwd, "_store_prefix", lambda m, ids: stored.append(len(ids)) or real(m, ids))
    n = fwd.warm_prefix(model, tokenizer, conversations(["a", "b"]))
    for batch in (conversations(), conversations(SENTENCES[:1]), conversations(SENTENCES[2:])):
        generate(model, tokenizer, batch, Decoding(max_new_tokens=3))
        assert fwd._prefix_for(model, render(tokenizer, batch), True)[0] == n  # one command too
    assert stored == [n] and n >= fwd.MIN_SHARED_PREFIX


# ---------------------------------------------------------------- sampling and the repetition penalty


def test_sampling_is_seeded_and_a_tiny_top_p_is_greedy(tiny):
    """top_p -> 0 keeps only the most likely token, so sampling then equals greedy decoding."""
    model, tokenizer = tiny
    greedy = generate(model, tokenizer, conversations(), Decoding(max_new_tokens=8))
    hot = Decoding(max_new_tokens=8, temperature=1.5, seed=7)
    assert generate(model, tokenizer, conversations(), hot) == generate(model, tokenizer, conversations(), hot)
    assert generate(model, tokenizer, conversations(), Decoding(max_new_tokens=8, temperature=1.0, top_p=1e-9)) == greedy


def test_repetition_penalty_matches_transformers():
    from transformers import RepetitionPenaltyLogitsProcessor

    torch.manual_seed(0)
    scores = torch.randn(2, 50)
    seen = [[3, 7, 7, 10], [0, 49]]
    expected = RepetitionPenaltyLogitsProcessor(1.3)(torch.tensor([[3, 7, 7, 10], [0, 49, 49, 49]]), scores.clone())
    assert torch.allclose(gen._penalize(scores.clone(), seen, 1.3), expected)


# ---------------------------------------------------------------- fast-forward of forced tokens


def _both_ways(model, tokenizer, sentences, max_new_tokens):
    from robocmd.decoding.command_grammar import make_constraint

    made = []

    def constraint(idx):
        made.append(make_constraint(tokenizer, [sentences[i] for i in idx]))
        return made[-1]

    convs = conversations(sentences)
    fast = generate(model, tokenizer, convs, Decoding(max_new_tokens=max_new_tokens), batch_size=3,
                    constraint_for_batch=constraint)
    forced = sum(c.forced for c in made)
    step = generate(model, tokenizer, convs, Decoding(max_new_tokens=max_new_tokens), batch_size=3,
                    constraint_for_batch=constraint, fast_forward=False)
    return fast, step, forced


def test_fast_forward_gives_the_tokens_of_step_by_step_decoding(tiny):
    pytest.importorskip("llguidance")
    model, tokenizer = tiny
    fast, step, forced = _both_ways(model, tokenizer, SENTENCES, 40)
    assert forced > 0  # '{"frames":[' alone is several forced tokens: the test is not vacuous
    assert [g.tokens for g in fast] == [g.tokens for g in step]
    for f, s in zip(fast, step):
        # forced tokens have probability 1 under the constraint, however they were taken
        assert all(lp == 0.0 for lp, was in zip(f.logprobs, f.forced) if was)
        assert f.forced == s.forced
        assert min_token_confidence(f) == pytest.approx(min_token_confidence(s), abs=1e-4)


@pytest.mark.skipif(not (ROOT / "models/base/config.json").is_file(), reason="models/base not built")
def test_fast_forward_is_token_identical_with_the_base_model():
    """SmolLM2 in bfloat16 on three HuRIC-like commands (scripts/check_fast_forward.py does all 656)."""
    pytest.importorskip("llguidance")
    model, tokenizer = load_model(ROOT / "models/base", dtype=torch.bfloat16)
    fast, step, forced = _both_ways(model, tokenizer, ["go to the kitchen", "find the remote", "turn on the tv"], 20)
    assert forced > 0
    assert [g.tokens for g in fast] == [g.tokens for g in step]


@pytest.mark.parametrize("lengths, width", [
    ([5], 5),              # one command: every forced token in one pass, no padding
    ([1] * 32 + [5], 1),   # width 5: 36 tokens for 12 + 165 positions (0.20); width 1: 33 for 12 + 33 (0.73)
    ([3, 3], 3),           # no padding at any width: the widest feeds most per pass (6 / 18)
    ([1, 4], 4),           # width 4: 5 / 20 = 0.25 beats width 1: 2 / 14 = 0.14
])
def test_step_width_feeds_the_most_tokens_per_cost(lengths, width):
    assert gen.STEP_OVERHEAD == 12
    assert gen._step_width(lengths) == width


# ---------------------------------------------------------------- drafts (speculative decoding)


def _counting(monkeypatch):
    passes = [0]
    real = gen._forward

    def counted(*args, **kwargs):
        passes[0] += 1
        return real(*args, **kwargs)

    monkeypatch.setattr(gen, "_forward", counted)
    return passes


def test_a_right_draft_gives_the_same_tokens_in_fewer_passes(tiny, monkeypatch):
    model, tokenizer = tiny
    decoding = Decoding(max_new_tokens=12)
    passes = _counting(monkeypatch)
    plain = generate(model, tokenizer, conversations(), decoding, batch_size=3)
    without = passes[0]
    passes[0] = 0
    drafted = generate(model, tokenizer, conversations(), decoding, batch_size=3, drafts=[g.tokens for g in plain])
    assert [g.tokens for g in drafted] == [g.tokens for g in plain]
    for d, p in zip(drafted, plain):
        assert torch.allclose(torch.tensor(d.logprobs), torch.tensor(p.logprobs), atol=1e-4)
    # two batches: one prefill and one pass that checks each whole draft (vs one pass per token)
    assert passes[0] == 4 and without > 10


def test_a_wrong_draft_is_corrected_and_the_reply_is_unchanged(tiny):
    """Drafts that agree for a few tokens and then go wrong, or are wrong from the start: greedy output anyway."""
    model, tokenizer = tiny
    decoding = Decoding(max_new_tokens=12)
    plain = generate(model, tokenizer, conversations(), decoding, batch_size=3)
    bad = [list(g.tokens[:2]) + [5, 6, 7] + list(g.tokens[2:]) for g in plain[:3]] + [[9, 9, 9], []]
    drafted = generate(model, tokenizer, conversations(), decoding, batch_size=3, drafts=bad)
    assert [g.tokens for g in drafted] == [g.tokens for g in plain]
    single = [generate(model, tokenizer, [c], decoding, drafts=[d])[0] for c, d in zip(conversations(), bad)]
    assert [g.tokens for g in single] == [g.tokens for g in plain]


def test_drafts_under_the_grammar_constraint_change_nothing(tiny):
    pytest.importorskip("llguidance")
    from robocmd.decoding.command_grammar import make_constraint

    model, tokenizer = tiny
    decoding = Decoding(max_new_tokens=40)

    def constraint(idx):
        return make_constraint(tokenizer, [SENTENCES[i] for i in idx])

    plain = generate(model, tokenizer, conversations(), decoding, batch_size=3, constraint_for_batch=constraint)
    hint = tokenizer('{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}]}',
                     add_special_tokens=False)["input_ids"] + [tokenizer.eos_token_id]
    for given in ([list(g.tokens) for g in plain], [hint] * len(SENTENCES)):
        drafted = generate(model, tokenizer, conversations(), decoding, batch_size=3, constraint_for_batch=constraint,
                           drafts=given)
        assert [g.tokens for g in drafted] == [g.tokens for g in plain]
        assert [g.forced for g in drafted] == [g.forced for g in plain]


# ---------------------------------------------------------------- copies (prompt lookup)


def test_copy_index_proposes_what_follows_the_longest_matching_suffix():
    index = drafts.CopyIndex([[1, 2, 3, 4], [9, 2, 3, 7, 8]])
    assert index.continuation([5, 2, 3], 9) == [4]          # 2 3 first appears in the first sequence
    assert index.continuation([9, 2, 3], 9) == [7, 8]       # 9 2 3 only in the second: the longer match wins
    assert index.continuation([5, 7], 1) == [8]             # at most limit tokens
    assert index.continuation([5, 6], 9) == [] and index.continuation([], 9) == []
    assert index.continuation([5, 4], 9) == []              # 4 ends its sequence: nothing follows it


def test_copies_give_the_same_tokens_in_fewer_passes(tiny, monkeypatch):
    """Copies that hold the reply itself: the lookup drafts most of it, and the output is still the greedy one."""
    model, tokenizer = tiny
    decoding = Decoding(max_new_tokens=12)
    passes = _counting(monkeypatch)
    plain = generate(model, tokenizer, conversations(), decoding, batch_size=1)
    without = passes[0]
    passes[0] = 0
    copied = generate(model, tokenizer, conversations(), decoding, batch_size=1,
                      copies=[drafts.CopyIndex([g.tokens]) for g in plain])
    assert [g.tokens for g in copied] == [g.tokens for g in plain]
    assert passes[0] < without


def test_reply_memory_drafts_from_the_newest_replies_it_was_given():
    memory = drafts.ReplyMemory(2)
    for reply in ([1, 2, 3], [1, 2, 4], [1, 2, 5]):
        memory.add(reply)
    assert memory.continuation([9, 1, 2], 5) == [5]       # the newest reply holding 1 2 first
    assert memory.continuation([9, 2, 3], 5) == []        # [1, 2, 3] was dropped: two are kept
    assert drafts.CopyIndex([[7, 8]], fallback=memory).continuation([1, 2], 5) == [5]   # asked when the copies fail
