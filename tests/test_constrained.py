"""The constrained decoder: its per-command grammar, random walks through it, escaping, batching.

Everything here runs offline on a byte-level BPE tokenizer trained in the test and a tiny Llama
with random weights: even random weights must give valid commands, since validity comes from
the grammar, not from the model.
"""

from __future__ import annotations

import itertools
import random

import pytest
import torch
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

llguidance = pytest.importorskip("llguidance")

from robocmd.decoding.command_grammar import build_grammar, ll_tokenizer, make_constraint, new_matcher, words
from robocmd.language.command import canonical_text, element_values, is_valid, validate
from robocmd.language.results import is_failure
from robocmd.llm.constrained import ConstrainedDecoder, finish, salvage
from robocmd.llm.methods import LLMOptions

CHAT_TEMPLATE = ("{% for m in messages %}<|im_start|>{{ m['role'] }}\n{{ m['content'] }}<|im_end|>\n{% endfor %}"
                 "{% if add_generation_prompt %}<|im_start|>assistant\n{% endif %}")
CORPUS = [
    '{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}]}',
    '{"frames":[{"frame":"Motion","elements":{"Goal":"to the bedroom"}},{"frame":"Taking","elements":{}}]}',
    "bring the book to the kitchen, take the mug and go to the bedroom; find the remote",
    'put the "red" box in C:\\temp next to the café of Zoë',
]


@pytest.fixture(scope="module")
def tokenizer():
    """A ~400-token byte-level BPE: multi-character tokens that cross the grammar's literal boundaries."""
    from tokenizers import Tokenizer, decoders, models, pre_tokenizers, trainers
    from transformers import PreTrainedTokenizerFast

    tok = Tokenizer(models.BPE())
    tok.pre_tokenizer = pre_tokenizers.ByteLevel(add_prefix_space=False)
    tok.decoder = decoders.ByteLevel()
    trainer = trainers.BpeTrainer(vocab_size=400, special_tokens=["<|endoftext|>", "<|im_start|>", "<|im_end|>"],
                                  initial_alphabet=pre_tokenizers.ByteLevel.alphabet(), show_progress=False)
    tok.train_from_iterator(CORPUS * 20, trainer)
    hf = PreTrainedTokenizerFast(tokenizer_object=tok, bos_token="<|im_start|>", eos_token="<|im_end|>",
                                 pad_token="<|im_end|>", unk_token="<|endoftext|>")
    hf.chat_template = CHAT_TEMPLATE
    hf.padding_side = "left"
    return hf


@pytest.fixture(scope="module")
def tiny_model(tokenizer):
    from transformers import LlamaConfig, LlamaForCausalLM

    torch.manual_seed(0)
    config = LlamaConfig(vocab_size=len(tokenizer), hidden_size=32, intermediate_size=64, num_hidden_layers=2,
                         num_attention_heads=2, num_key_value_heads=1, max_position_embeddings=512,
                         eos_token_id=tokenizer.eos_token_id, pad_token_id=tokenizer.pad_token_id,
                         bos_token_id=tokenizer.bos_token_id, initializer_range=0.5)  # 0.5: varied outputs
    return LlamaForCausalLM(config).eval()


def accepts(tokenizer, sentence: str, text: str, **kw) -> bool:
    """Whether the grammar of ``sentence`` admits ``text`` as a complete command, in the model's tokenization."""
    matcher = new_matcher(ll_tokenizer(tokenizer), build_grammar(sentence, **kw))
    ids = tokenizer.encode(text, add_special_tokens=False)
    return matcher.consume_tokens(ids) and matcher.is_accepting()


def allowed_tokens(matcher) -> list[int]:
    """The token ids the matcher's bitmask allows (bit b of byte i is token 8i + b)."""
    mask = matcher.compute_bitmask()
    return [8 * i + bit for i, byte in enumerate(mask) if byte for bit in range(8) if byte >> bit & 1]


def spans(sentence: str) -> list[str]:
    """The oracle of the grammar's values: every contiguous span of whole words, by start then length, no repeats."""
    ws = words(sentence)
    seen: dict[str, None] = {}
    for i in range(len(ws)):
        for j in range(i + 1, len(ws) + 1):
            seen.setdefault(" ".join(ws[i:j]), None)
    return list(seen)


def assert_values_are_spans(command: dict, sentence: str) -> None:
    words = sentence.split()
    for frame in command["frames"]:
        for value in frame["elements"].values():
            for v in element_values(value):
                n = len(v.split())
                assert any(words[i:i + n] == v.split() for i in range(len(words))), (v, sentence)


# ---------------------------------------------------------------- grammar generation, known answers


def test_spans_of_a_short_command_listed_exactly():
    """3 words have 3 + 2 + 1 = 6 spans, by start then length."""
    assert spans("bring the book") == ["bring", "bring the", "bring the book", "the", "the book", "book"]


def test_the_grammar_admits_as_values_exactly_the_spans(tokenizer):
    """Every sequence of 1..3 of the command's words (3 + 9 + 27 = 39) is a value iff it is one of the 6 spans."""
    sentence = "bring the book"
    ws = sentence.split()
    candidates = [" ".join(seq) for n in (1, 2, 3) for seq in itertools.product(ws, repeat=n)]
    admitted = [v for v in candidates
                if accepts(tokenizer, sentence, canonical_text({"frames": [{"frame": "Bringing", "elements": {"Theme": v}}]}))]
    assert sorted(admitted) == sorted(spans(sentence))


def test_spans_drop_repeats_and_keep_punctuation_words():
    """'to the X the': spans starting at the second 'the' repeat the one-word span 'the'."""
    assert spans("a b a") == ["a", "a b", "a b a", "b", "b a"]
    assert spans("go , now") == ["go", "go ,", "go , now", ",", ", now", "now"]
    assert spans("   ") == []


@pytest.mark.parametrize("text, ok", [
    ('{"frames":[]}', True),
    ('{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}]}', True),
    ('{"frames":[{"frame":"Bringing","elements":{}}]}', True),
    ('{"frames":[{"frame":"Motion","elements":{"Goal":["to the kitchen","the book"]}}]}', True),
    # elements out of action-list order (Goal before Theme)
    ('{"frames":[{"frame":"Bringing","elements":{"Goal":"to the kitchen","Theme":"the book"}}]}', False),
    # an element the frame does not allow
    ('{"frames":[{"frame":"Motion","elements":{"Theme":"the book","Beneficiary":"the book"}}]}', False),
    # an element twice
    ('{"frames":[{"frame":"Motion","elements":{"Goal":"the book","Goal":"the kitchen"}}]}', False),
    # a value that is not a span of whole words of the command
    ('{"frames":[{"frame":"Bringing","elements":{"Theme":"the kitchen book"}}]}', False),
    ('{"frames":[{"frame":"Bringing","elements":{"Theme":"he book"}}]}', False),
    ('{"frames":[{"frame":"Bringing","elements":{"Theme":"the books"}}]}', False),
    # an unknown frame; whitespace (not canonical); a one-item list (canonical form is a plain string)
    ('{"frames":[{"frame":"Fetch","elements":{}}]}', False),
    ('{"frames": []}', False),
    ('{"frames":[{"frame":"Motion","elements":{"Goal":["to the kitchen"]}}]}', False),
])
def test_grammar_admits_the_command_language_for_this_command(tokenizer, text, ok):
    assert accepts(tokenizer, "bring the book to the kitchen", text) is ok


def test_grammar_bounds_frames(tokenizer):
    """max_frames=3 (HuRIC's most): three frames are members, a fourth is not."""
    frame = '{"frame":"Motion","elements":{"Goal":"go"}}'
    assert accepts(tokenizer, "go", '{"frames":[' + ",".join([frame] * 3) + "]}")
    assert not accepts(tokenizer, "go", '{"frames":[' + ",".join([frame] * 4) + "]}")


def test_licensed_frames_are_the_only_frames_the_grammar_names(tokenizer):
    """frames=[...]: the frames listed (robocmd.nlu.lexicon.licensed_frames), their elements as before, and the empty
    command; an unknown frame name is an error, not a grammar that silently names nothing."""
    sentence, licensed = "take the book to the kitchen", ["Bringing", "Taking"]
    assert accepts(tokenizer, sentence, '{"frames":[{"frame":"Taking","elements":{"Theme":"the book"}}]}',
                   frames=licensed)
    assert accepts(tokenizer, sentence, '{"frames":[{"frame":"Bringing","elements":{"Theme":"the book",'
                                        '"Goal":"to the kitchen"}}]}', frames=licensed)
    assert accepts(tokenizer, sentence, '{"frames":[]}', frames=licensed)
    motion = '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
    assert accepts(tokenizer, sentence, motion) and not accepts(tokenizer, sentence, motion, frames=licensed)
    assert accepts(tokenizer, sentence, motion, frames=[])  # none licensed: every frame
    with pytest.raises(ValueError, match="Fetch"):
        build_grammar(sentence, frames=["Fetch"])


def test_a_command_without_words_for_any_element_still_has_the_empty_command(tokenizer):
    assert accepts(tokenizer, "hello", '{"frames":[]}')
    assert accepts(tokenizer, "", '{"frames":[]}')
    assert accepts(tokenizer, "", '{"frames":[{"frame":"Motion","elements":{}}]}')


def test_grammar_is_a_valid_llguidance_grammar_for_every_frame_count(tokenizer):
    for n in range(1, 6):
        new_matcher(ll_tokenizer(tokenizer), build_grammar("bring the book", max_frames=n))
    with pytest.raises(ValueError, match="max_frames"):
        build_grammar("x", max_frames=0)


def test_a_broken_grammar_raises_instead_of_failing_silently(tokenizer):
    with pytest.raises(ValueError, match="does not compile"):
        new_matcher(ll_tokenizer(tokenizer), 'start: "a" (')


# ---------------------------------------------------------------- escaping


@pytest.mark.parametrize("word", ['"red"', "C:\\temp", "café", "Zoë's", "\\\"", "😀", "a/b", "{}"])
def test_values_are_escaped_as_canonical_json(tokenizer, word):
    """The value is written as json.dumps writes it (ensure_ascii=False); the raw form is not a member."""
    sentence = f"put the {word} here"
    command = {"frames": [{"frame": "Placing", "elements": {"Theme": f"the {word}"}}]}
    text = canonical_text(command)
    assert accepts(tokenizer, sentence, text)
    assert validate(text) == command
    raw = '{"frames":[{"frame":"Placing","elements":{"Theme":"the ' + word + '"}}]}'
    if raw != text:
        assert not accepts(tokenizer, sentence, raw)


# ---------------------------------------------------------------- random walks of the decoder


WORD = st.text(alphabet=st.sampled_from(list("abkt") + ['"', "\\", "é", "ü", ",", "'", "😀", "/"]),
               min_size=1, max_size=5)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(words=st.lists(WORD, min_size=0, max_size=7), seed=st.integers(0, 2**32 - 1))
def test_random_walks_of_the_constrained_decoder_only_produce_valid_commands(tokenizer, words, seed):
    """Any token choice among the allowed ones ends in a valid command whose values are spans of the input."""
    rng = random.Random(seed)
    sentence = " ".join(words)
    lltok = ll_tokenizer(tokenizer)
    matcher = new_matcher(lltok, build_grammar(sentence))
    eos = tokenizer.eos_token_id
    tokens: list[int] = []
    for _ in range(2000):
        allowed = allowed_tokens(matcher)
        assert allowed, f"dead end after {lltok.decode_str(tokens)!r}"
        # lean towards eos and closing brackets half the time, or walks ramble through long spans
        token = eos if eos in allowed and rng.random() < 0.5 else rng.choice(allowed)
        assert matcher.consume_token(token), matcher.get_error()
        if token == eos:
            break
        tokens.append(token)
    text = lltok.decode_bytes(tokens).decode("utf-8")
    assert matcher.is_stopped() and not matcher.is_error(), text
    command = validate(text)
    assert canonical_text(command) == text  # already canonical
    assert len(command["frames"]) <= 3
    assert_values_are_spans(command, sentence)


def test_salvage_keeps_the_complete_frames_of_a_cut_generation():
    frame = '{"frame":"Motion","elements":{"Goal":"to }}, here"}}'
    assert salvage('{"frames":[' + frame + ',{"frame":"Tak') == validate('{"frames":[' + frame + "]}")
    assert salvage('{"frames":[{"frame":"Mot') == {"frames": []}
    assert salvage("") == {"frames": []}


# ---------------------------------------------------------------- the decoder with a tiny random Llama


SENTENCES = ["bring the book to the kitchen", "hello", 'put the "red" box in C:\\temp', "go to the café of Zoë",
             "take the mug and go to the bedroom please"]


def test_random_weights_still_give_valid_commands(tokenizer, tiny_model):
    decoder = ConstrainedDecoder(tiny_model, tokenizer, options(batch_size=3, max_new_tokens=48))
    results = decoder.predict_many(SENTENCES)
    assert len({r["output"] for r in results}) > 2  # the model's choices differ by input: the test is not vacuous
    for sentence, result in zip(SENTENCES, results):
        assert is_valid(result["command"]), result
        assert_values_are_spans(result["command"], sentence)
        attempt = result["attempts"][0]
        chosen = attempt["p_min_token"]
        assert 0 <= result["confidence"] <= 1 and result["confidence"] == pytest.approx(chosen, abs=1e-6)
        if attempt["error"] is None:  # complete: the output is the command, already canonical
            assert result["output"] == canonical_text(result["command"])
        else:  # cut by max_new_tokens: the output is a prefix, the command its complete frames
            assert "max_new_tokens" in attempt["error"]


def test_batch_and_single_decoding_give_identical_outputs(tokenizer, tiny_model):
    batched = ConstrainedDecoder(tiny_model, tokenizer, options(batch_size=5, max_new_tokens=40)).predict_many(SENTENCES)
    single = ConstrainedDecoder(tiny_model, tokenizer, options(batch_size=1, max_new_tokens=40)).predict_many(SENTENCES)
    assert [r["output"] for r in batched] == [r["output"] for r in single]


def options(**kw) -> LLMOptions:
    return LLMOptions.of("constrained", {"dtype": "float32", **kw})


def test_constraint_masks_a_row_to_its_grammar(tokenizer):
    """First step: only tokens that begin '{"frames":[' are allowed."""
    constraint = make_constraint(tokenizer, ["go"])
    kept = constraint.allowed([0])[0].nonzero().flatten().tolist()
    assert kept and all('{"frames":['.startswith(tokenizer.decode([t])) for t in kept)


def test_constraint_fast_forwards_exactly_the_forced_tokens(tokenizer):
    """After '{"frames":[{"frame":"Tak' the grammar of "take it" forces at least 'ing"' (Taking is the only
    frame that starts so); every forced token is the only one its mask allows, and the run stops at the
    first mask that allows more than one."""
    text = '{"frames":[{"frame":"Tak'
    ids = tokenizer.encode(text, add_special_tokens=False)
    constraint = make_constraint(tokenizer, ["take it"])
    for token in ids[:-1]:
        constraint.allowed([0])
        constraint.advance(0, token, fast_forward=False)
    constraint.allowed([0])
    forced = constraint.advance(0, ids[-1], fast_forward=True)
    assert tokenizer.decode(ids + forced).startswith(text + 'ing"')
    check = new_matcher(ll_tokenizer(tokenizer), build_grammar("take it"))
    assert check.consume_tokens(ids)
    for token in forced:
        assert allowed_tokens(check) == [token]
        assert check.consume_token(token)
    assert len(allowed_tokens(check)) > 1


def test_the_empty_command_is_an_answer_not_a_failure():
    """'{"frames":[]}' is in every grammar: decoded, it is a valid answer with no error, so neither
    the parser nor the metrics count it as failed."""
    command, attempt = finish('{"frames":[]}', True, None)
    assert command == {"frames": []} and attempt["error"] is None
    assert not is_failure({"command": command, "attempts": [attempt]})


def test_parser_loads_the_constrained_method(tokenizer, tiny_model, tmp_path):
    from robocmd.parser import CommandParser

    tiny_model.save_pretrained(tmp_path)
    tokenizer.save_pretrained(tmp_path)
    parser = CommandParser("constrained", base_model=str(tmp_path), batch_size=2, max_new_tokens=32, threads=1)
    results = parser.predict_many(["go to the kitchen", "", "hello"])
    assert all(is_valid(r["command"]) for r in results)
    assert results[1]["command"] == {"frames": []}



# ---------------------------------------------------------------- speculative drafts


def test_speculative_drafts_change_nothing(tokenizer, tiny_model):
    """The grammar's forced text, the command's words and a draft parse, checked by the model: the greedy
    output of plain step-by-step decoding, token for token, batched and one at a time."""
    hint = '{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}]}'
    for batch_size in (5, 1):
        decoder = ConstrainedDecoder(tiny_model, tokenizer, options(batch_size=batch_size, max_new_tokens=48))
        plain, _ = decoder.generate(SENTENCES, fast_forward=False, speculative=False)
        for drafts in (None, [hint] * len(SENTENCES)):
            fast, _ = decoder.generate(SENTENCES, drafts=drafts)
            assert [g.tokens for g in fast] == [g.tokens for g in plain]


def test_forced_text_drafts_the_quote_the_model_takes(tokenizer):
    """After an element's name the grammar forces '":' (a string or a list follows), after "elements": a '{'
    (an element or the frame's end): the draft adds the quote, so ':"' and '{"' are drafted whole."""
    constraint = make_constraint(tokenizer, ["shut off the boiler"])
    text = '{"frames":[{"frame":"Change_operational_state","elements":'
    for prefix, drafted in ((text, '{"'), (text + '{"Device', '":"')):
        constraint = make_constraint(tokenizer, ["shut off the boiler"])
        for token in tokenizer.encode(prefix, add_special_tokens=False):
            constraint.advance(0, token, fast_forward=False)
        assert tokenizer.decode(constraint.forced_text(0)) == drafted


def test_copies_are_the_command_words_as_a_value_tokenizes(tokenizer, tiny_model):
    from robocmd.decoding.drafts import CopyIndex

    decoder = ConstrainedDecoder(tiny_model, tokenizer, options())
    copies = decoder._copies('put the "red" box')
    assert [tokenizer.decode(c) for c in copies] == ['put the \\"red\\" box', 'the \\"red\\" box',
                                                    '\\"red\\" box', "box", ' put the \\"red\\" box']
    reply = tokenizer.encode('{"frames":[{"frame":"Placing","elements":{"Theme":"the', add_special_tokens=False)
    assert tokenizer.decode(CopyIndex(copies).continuation(reply, 8)) == ' \\"red\\" box'


def test_draft_lexicon_makes_the_grammar_parse_the_draft(tokenizer, tiny_model):
    class Drafter:
        def predict_many(self, sentences):
            return [{"output": f"draft of {s}"} for s in sentences]

    decoder = ConstrainedDecoder(tiny_model, tokenizer, options(max_new_tokens=32), drafter=Drafter())
    seen = {}
    real = decoder.generate

    def spy(sentences, drafts=None, **kw):
        seen["drafts"] = drafts
        return real(sentences, drafts=drafts, **kw)

    decoder.generate = spy
    decoder.predict_many(["go to the kitchen"])
    assert seen["drafts"] == ["draft of go to the kitchen"]
    with pytest.raises(ValueError, match="draft_lexicon"):
        LLMOptions.of("finetuned", {"draft_lexicon": "data/lexicon.json"})


def test_frames_of_bounds_the_frames_the_reply_names(tokenizer, tiny_model):
    """A random model under the grammar of only Taking: every reply names Taking or no frame, though "go to the
    kitchen" offers Motion's words; and frames_lexicon is refused where no grammar constrains the reply."""
    decoder = ConstrainedDecoder(tiny_model, tokenizer, options(max_new_tokens=40), frames_of=lambda s: ["Taking"])
    for reply in decoder.predict_many(["go to the kitchen", "take the cup", "the kitchen"]):
        assert {f["frame"] for f in reply["command"]["frames"]} <= {"Taking"}
    with pytest.raises(ValueError, match="frames_lexicon"):
        LLMOptions.of("finetuned", {"frames_lexicon": "data/lexicon.json"})


def test_ll_tokenizer_is_llguidances_view_of_the_tokenizer(tokenizer):
    """Built from the tokenizer's JSON without llguidance.hf's copy: the same vocabulary and tokenization."""
    import llguidance.hf

    ours = ll_tokenizer(tokenizer)
    theirs = llguidance.hf.from_tokenizer(tokenizer, eos_token=tokenizer.eos_token_id)
    for text in CORPUS:
        assert ours.tokenize_str(text) == theirs.tokenize_str(text) == tokenizer.encode(text, add_special_tokens=False)
    assert (ours.vocab_size, ours.eos_token) == (theirs.vocab_size, theirs.eos_token)


def test_a_value_start_drafts_the_words_after_the_previous_value(tokenizer, tiny_model):
    from robocmd.decoding.command_grammar import words
    from robocmd.llm.constrained import CommandCopies

    sentence = "take the box from the table to the kitchen"
    decoder = ConstrainedDecoder(tiny_model, tokenizer, options())
    copies = CommandCopies(decoder._copies(sentence), words(sentence), ll_tokenizer(tokenizer))

    def after(text):
        return tokenizer.decode(copies.continuation(tokenizer.encode(text, add_special_tokens=False), 40))

    head = '{"frames":[{"frame":"Taking","elements":{"Theme":"'
    assert after(head).startswith("the box from")                              # the first value: after the verb
    assert after(head + 'the box","Source":"').startswith("from the table")    # after "the box"
    assert after(head + 'the box","Source":"from the table","Goal":"').startswith("to the kitchen")
    assert after(head + "the box").startswith(" from the table")                # inside a value: the next words

