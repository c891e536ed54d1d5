"""The grammar of one command, and the token constraint it becomes (robocmd.llm.constrained's decoder uses it).

For each command a grammar is generated that admits exactly the commands the robot could be
given for it: the frame names of the action list, per frame only its allowed elements, each at
most once and in canonical (action-list) order, every value a contiguous span of whole words of
the input, at most ``max_frames`` frames, and ``{"frames":[]}`` always a member. The grammar is
a refinement of ``grammars/command.lark`` (same rules: command, frame, element, value as one
string or a list), written in the compact canonical form ``canonical_text`` produces, so what
the decoder emits is already canonical and passes ``robocmd.language.command.validate`` unchanged.

The token mask is computed on CPU by llguidance (Lark grammars as they are, ~0.2 ms a mask,
the model's own tokenization of forced text). Two of its traps are avoided here: its torch
mask helper is wrapped in ``torch.compile`` (a 20 s cold compile), so the bitmask is unpacked
with plain torch; and grammar errors never raise, so the matcher's error state is checked.
``make_constraint`` is the ``robocmd.decoding.generate.Constraint`` of a batch (constrained, and hybrid's
``constrained_first``).
"""

from __future__ import annotations

import json
import re
import time

import torch

from robocmd.language.command import ActionList, load_action_list

MAX_FRAMES = 3        # HuRIC has at most 3 frames per command; 1 .. 5 (each adds a frame to the grammar)
MAX_LIST = 3          # most values of one repeated element (HuRIC: 2); 1 disables lists
MASK_THREADS = 1      # llguidance mask threads; on 2 shared cores one thread beats two


# ---------------------------------------------------------------- the per-command grammar


def words(sentence: str) -> list[str]:
    """The whole words of a command: whitespace-separated, as ``normalize_value`` sees them."""
    return sentence.split()


def quoted(text: str) -> str:
    """``text`` as the JSON string canonical_text writes (quotes and backslashes escaped, UTF-8 kept), which is
    also the Lark string literal matching ``text`` exactly (llguidance reads JSON string escapes)."""
    return json.dumps(text, ensure_ascii=False)


def _rule(name: str) -> str:
    return re.sub(r"[^a-z0-9_]", "_", name.lower())


def build_grammar(sentence: str, actions: ActionList | None = None, max_frames: int = MAX_FRAMES,
                  max_list: int = MAX_LIST, frames: list[str] | None = None) -> str:
    """The Lark grammar (llguidance dialect) of the commands whose values are spans of ``sentence``.

    ``frames``: the frames it may name (robocmd.nlu.lexicon.licensed_frames); None or empty: every frame of the
    action list.

    Elements of a frame come in action-list order, each at most once: with allowed elements
    e1..ek, ``fK_i`` derives every ordered, comma-separated subset whose first element is e_i
    or later, in O(k) rules.
    """
    if not 1 <= max_frames <= 5:
        raise ValueError(f"max_frames must be in 1..5, got {max_frames}")
    actions = actions or load_action_list()
    ws = words(sentence)
    lines = ['start: command', 'command: "{\\"frames\\":[" frames? "]}"']
    unknown = sorted(set(frames or ()) - set(actions.element_rules))
    if unknown:
        raise ValueError(f"build_grammar: frames {unknown} are not in the action list")
    rules = [(frame, allowed) for frame, allowed in actions.element_rules.items() if not frames or frame in frames]
    listed = "frame"
    for _ in range(max_frames - 1):
        listed = f'frame ("," {listed})?'
    lines.append(f"frames: {listed}")
    lines.append("frame: " + " | ".join(f"f{n}" for n in range(len(rules))))
    used: set[str] = set()
    for n, (frame, allowed) in enumerate(rules):
        head = quoted('{"frame":' + quoted(frame) + ',"elements":{')
        if not ws or not allowed:  # no words: frames without elements, and the empty command
            lines.append(f'f{n}: {head} "}}}}"')
            continue
        lines.append(f'f{n}: {head} f{n}_0? "}}}}"')
        k = len(allowed)
        for i, element in enumerate(allowed):
            used.add(element)
            el = f"el_{_rule(element)}"
            if i == k - 1:
                lines.append(f"f{n}_{i}: {el}")
            else:
                lines.append(f'f{n}_{i}: {el} ("," f{n}_{i + 1})? | f{n}_{i + 1}')
    for element in sorted(used):
        lines.append(f"el_{_rule(element)}: {quoted(quoted(element) + ':')} value")
    if ws:
        several = " | ".join('"[" SPAN' + ' "," SPAN' * (m - 1) + ' "]"' for m in range(2, max_list + 1))
        lines.append("value: SPAN" + (f" | {several}" if several else ""))
        lines.extend(_span_lexeme(ws))
    return "\n".join(lines) + "\n"


def _span_lexeme(ws: list[str]) -> list[str]:
    """SPAN, one lexeme: a JSON string of words i..j. ``W<i>`` is "word i, then optionally W<i+1>",
    so the grammar grows linearly with the command (listing all n(n+1)/2 spans grew quadratically:
    180 words took 0.86 s to compile, this 0.15 s; 21 words, HuRIC's longest, ~7 ms).
    """
    n = len(ws)
    out = [f"W{i}: {quoted(quoted(w)[1:-1])}" + (f' (" " W{i + 1})?' if i < n - 1 else "") for i, w in enumerate(ws)]
    out.append('SPAN: "\\"" (' + " | ".join(f"W{i}" for i in range(n)) + ') "\\""')
    return out


# ---------------------------------------------------------------- llguidance: tokenizer and matchers

_LL_TOKENIZERS: dict[int, tuple[object, object]] = {}


def ll_tokenizer(tokenizer):
    """The llguidance view of a fast HF tokenizer (cached per tokenizer object).

    Built from the tokenizer's own JSON, without llguidance.hf's defensive copy (which only clears
    padding and truncation, unset here) and without its token "slices" (a mask speed-up for free
    text; this grammar's masks take ~0.04 ms either way): 0.19 s of a start instead of 0.34 s.
    """
    import llguidance
    import llguidance.hf

    key = id(tokenizer)
    if key not in _LL_TOKENIZERS:
        if tokenizer.eos_token_id is None:
            raise ValueError("the tokenizer has no eos token; the constrained decoder needs one to end a command")
        backend = getattr(tokenizer, "backend_tokenizer", None)
        if backend is not None and backend.padding is None and backend.truncation is None:
            lltok = llguidance.LLTokenizer(backend.to_str(), eos_token=tokenizer.eos_token_id, slices=[])
        else:
            lltok = llguidance.hf.from_tokenizer(tokenizer, eos_token=tokenizer.eos_token_id)
        _LL_TOKENIZERS[key] = (tokenizer, lltok)
    return _LL_TOKENIZERS[key][1]


def new_matcher(lltok, grammar: str):
    """A matcher for ``grammar``; raises on a grammar error (llguidance itself never does)."""
    import llguidance

    matcher = llguidance.LLMatcher(lltok, grammar, log_level=0)
    if matcher.is_error():
        raise ValueError(f"constrained decoder: the generated grammar does not compile: {matcher.get_error()}")
    return matcher


class GrammarConstraint:
    """The per-row grammars of one batch, as a ``robocmd.decoding.generate.Constraint``; greedy or sampled.

    Each row's bitmask is computed once per position: ``advance`` computes the mask after the
    token just taken and, while that mask admits exactly one token, takes it too (a choice
    among one token is that token, whatever the logits), so the forced tokens go into one
    forward pass. A row whose matcher stopped (or failed, see ``errors``) admits only eos.
    """

    def __init__(self, lltok, grammars: list[str], mask_threads: int = MASK_THREADS):
        import llguidance

        self.lltok = lltok
        self.matchers = [new_matcher(lltok, g) for g in grammars]
        self.eos = lltok.eos_token
        self.vocab = lltok.vocab_size
        self.words = (self.vocab + 31) // 32
        self.bitmask = torch.zeros((len(grammars), self.words), dtype=torch.int32)
        self.executor = llguidance.LLExecutor(num_threads=mask_threads)
        self.shifts = torch.arange(32, dtype=torch.int32)
        self.fresh = [False] * len(grammars)   # the row's bitmask is its current mask
        self.errors: list[str | None] = [None] * len(grammars)
        self.steps = 0          # allowed() calls: forward passes under this constraint
        self.forced = 0         # tokens taken without a forward pass
        self.mask_seconds = 0.0

    def _eos_only(self, row: int) -> None:
        self.bitmask[row].zero_()
        bit = 1 << (self.eos % 32)
        self.bitmask[row, self.eos // 32] = bit - (1 << 32) if bit >= 1 << 31 else bit  # int32 holds bit 31 negative
        self.fresh[row] = True

    def _fill(self, row: int) -> None:
        matcher = self.matchers[row]
        if self.errors[row] is not None or matcher.is_stopped():
            self._eos_only(row)
        else:
            matcher.unsafe_compute_mask_ptr(self.bitmask[row].data_ptr(), self.words * 4)
            self.fresh[row] = True

    def _single(self, row: int) -> int | None:
        """The one token row's mask admits, or None (bit b of word w is token 32 w + b)."""
        nonzero = self.bitmask[row].nonzero()
        if len(nonzero) != 1:
            return None
        w = int(nonzero[0, 0])
        bits = int(self.bitmask[row, w]) & 0xFFFFFFFF
        return 32 * w + bits.bit_length() - 1 if bits & (bits - 1) == 0 else None

    def allowed(self, rows: list[int]) -> torch.Tensor:
        start = time.perf_counter()
        self.steps += 1
        stale = [r for r in rows if not self.fresh[r]]
        todo = [(self.matchers[r], r) for r in stale if self.errors[r] is None and not self.matchers[r].is_stopped()]
        if todo:
            self.executor.unsafe_compute_mask_ptr(todo, self.bitmask.data_ptr(), self.words * 4, len(self.matchers))
        for r in stale:
            if self.errors[r] is not None or self.matchers[r].is_stopped():
                self._eos_only(r)
        for r in rows:
            self.fresh[r] = False  # each row takes a token next, so its mask goes stale
        picked = self.bitmask[rows]
        out = ((picked.unsqueeze(-1) >> self.shifts) & 1).view(len(rows), -1).bool()
        self.mask_seconds += time.perf_counter() - start
        return out

    def advance(self, row: int, token: int, fast_forward: bool) -> list[int]:
        start = time.perf_counter()
        forced: list[int] = []
        if not self._consume(row, token):
            forced = [self.eos] if fast_forward else []
        elif fast_forward:
            while True:
                self._fill(row)
                single = self._single(row)
                if single is None:
                    break
                forced.append(single)
                if single == self.eos or not self._consume(row, single):
                    break
            self.forced += len(forced)
        self.mask_seconds += time.perf_counter() - start
        return forced

    def forced_text(self, row: int) -> list[int]:
        """The tokens of the text the grammar forces next, as a draft (the model may split it otherwise).

        After an element's name the grammar forces ``":`` and then a value: a string (``"``) or, rarely, a
        list (``[``); after ``"elements":`` it forces ``{`` and then an element's name (``"``) or the frame's end.
        llguidance's canonical tokens stop short of the ``":"`` and ``{"`` tokens the model takes there, so
        the draft goes on with the quote, which is right as often as the more common branch is taken.
        """
        matcher = self.matchers[row]
        if self.errors[row] is not None or matcher.is_stopped():
            return []
        forced = matcher.compute_ff_bytes()
        if forced.endswith((b":", b"{")):
            return list(self.lltok.tokenize_bytes(forced + b'"'))
        return list(matcher.compute_ff_tokens())

    def _consume(self, row: int, token: int) -> bool:
        matcher = self.matchers[row]
        if self.errors[row] is None and not matcher.consume_token(token):
            self.errors[row] = matcher.get_error() or f"token {token} rejected"
        return self.errors[row] is None

    def accepted(self, i: int) -> bool:
        """Whether row ``i`` ended as a complete command (not cut by max_new_tokens, no error)."""
        return self.errors[i] is None and self.matchers[i].is_accepting()


def make_constraint(tokenizer, sentences: list[str], max_frames: int = MAX_FRAMES,
                    mask_threads: int = MASK_THREADS, frames: list[list[str] | None] | None = None) -> GrammarConstraint:
    """The constraint of one batch for ``robocmd.decoding.generate.generate``: row i under the grammar of sentences[i]
    (naming only the frames of ``frames[i]``, when given).

    Example: generate(model, tok, convs, constraint_for_batch=lambda idx: make_constraint(tok, [s[i] for i in idx]))
    """
    frames = frames or [None] * len(sentences)
    return GrammarConstraint(ll_tokenizer(tokenizer),
                             [build_grammar(s, max_frames=max_frames, frames=f) for s, f in zip(sentences, frames)],
                             mask_threads=mask_threads)
