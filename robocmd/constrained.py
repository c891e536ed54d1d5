"""Token-level grammar-constrained decoding: valid by construction, values copied from the command.

For each command a grammar is generated that admits exactly the commands the robot could be
given for it: the frame names of the action list, per frame only its allowed elements, each at
most once and in canonical (action-list) order, every value a contiguous span of whole words of
the input, at most ``max_frames`` frames, and ``{"frames":[]}`` always a member. The grammar is
a refinement of ``grammars/command.lark`` (same rules: command, frame, element, value as one
string or a list), written in the compact canonical form ``canonical_text`` produces, so what
the decoder emits is already canonical and passes ``robocmd.command.validate`` unchanged.

The token mask is computed on CPU by llguidance (Lark grammars as they are, ~0.2 ms a mask,
the model's own tokenization of forced text). Two of its traps are avoided here: its torch
mask helper is wrapped in ``torch.compile`` (a 20 s cold compile), so the bitmask is unpacked
with plain torch; and grammar errors never raise, so the matcher's error state is checked.

Example:
    >>> spans("go to the kitchen")[:4]
    ['go', 'go to', 'go to the', 'go to the kitchen']
    >>> method = load_constrained(base_model="models/base")                  # doctest: +SKIP
    >>> method.predict_many(["go to the kitchen"])[0]["output"]              # doctest: +SKIP
    '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
"""

from __future__ import annotations

import json
import re
import time
from pathlib import Path

import torch
from transformers import LogitsProcessor, LogitsProcessorList

from robocmd.command import EMPTY_COMMAND, ActionList, CommandError, load_action_list, validate

MAX_FRAMES = 3        # HuRIC has at most 3 frames per command; 1 .. 5 (each adds a frame to the grammar)
MAX_LIST = 3          # most values of one repeated element (HuRIC: 2); 1 disables lists
MASK_THREADS = 1      # llguidance mask threads; on 2 shared cores one thread beats two


# ---------------------------------------------------------------- the per-command grammar


def words(sentence: str) -> list[str]:
    """The whole words of a command: whitespace-separated, as ``normalize_value`` sees them."""
    return sentence.split()


def spans(sentence: str) -> list[str]:
    """Every contiguous span of whole words, by start then length, without repeats.

    Example: spans("a b a") == ["a", "a b", "a b a", "b", "b a"]  ("a" at 3 repeats "a" at 1)
    """
    ws = words(sentence)
    seen: dict[str, None] = {}
    for i in range(len(ws)):
        for j in range(i + 1, len(ws) + 1):
            seen.setdefault(" ".join(ws[i:j]), None)
    return list(seen)


def _lit(text: str) -> str:
    """A Lark string literal matching ``text`` exactly (llguidance reads JSON string escapes)."""
    return json.dumps(text, ensure_ascii=False)


def _json(text: str) -> str:
    """``text`` as the JSON string canonical_text writes: quotes and backslashes escaped, UTF-8 kept."""
    return json.dumps(text, ensure_ascii=False)


def _rule(name: str) -> str:
    return re.sub(r"[^a-z0-9_]", "_", name.lower())


def build_grammar(sentence: str, actions: ActionList | None = None, max_frames: int = MAX_FRAMES,
                  max_list: int = MAX_LIST) -> str:
    """The Lark grammar (llguidance dialect) of the commands whose values are spans of ``sentence``.

    Elements of a frame come in action-list order, each at most once: with allowed elements
    e1..ek, ``fK_i`` derives every ordered, comma-separated subset whose first element is e_i
    or later, in O(k) rules.
    """
    if not 1 <= max_frames <= 5:
        raise ValueError(f"max_frames must be in 1..5, got {max_frames}")
    actions = actions or load_action_list()
    ws = words(sentence)
    lines = ['start: command', 'command: "{\\"frames\\":[" frames? "]}"']
    frames = "frame"
    for _ in range(max_frames - 1):
        frames = f'frame ("," {frames})?'
    lines.append(f"frames: {frames}")
    lines.append("frame: " + " | ".join(f"f{n}" for n in range(len(actions.frames))))
    used: set[str] = set()
    for n, (frame, allowed) in enumerate(actions.element_rules.items()):
        head = _lit('{"frame":' + _json(frame) + ',"elements":{')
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
        lines.append(f"el_{_rule(element)}: {_lit(_json(element) + ':')} value")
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
    out = [f"W{i}: {_lit(_json(w)[1:-1])}" + (f' (" " W{i + 1})?' if i < n - 1 else "") for i, w in enumerate(ws)]
    out.append('SPAN: "\\"" (' + " | ".join(f"W{i}" for i in range(n)) + ') "\\""')
    return out


# ---------------------------------------------------------------- llguidance: tokenizer and matchers

_LL_TOKENIZERS: dict[int, tuple[object, object]] = {}


def ll_tokenizer(tokenizer):
    """The llguidance view of a fast HF tokenizer (~1 s to build; cached per tokenizer object)."""
    import llguidance.hf

    key = id(tokenizer)
    if key not in _LL_TOKENIZERS:
        if tokenizer.eos_token_id is None:
            raise ValueError("the tokenizer has no eos token; the constrained decoder needs one to end a command")
        _LL_TOKENIZERS[key] = (tokenizer, llguidance.hf.from_tokenizer(tokenizer, eos_token=tokenizer.eos_token_id))
    return _LL_TOKENIZERS[key][1]


def new_matcher(lltok, grammar: str):
    """A matcher for ``grammar``; raises on a grammar error (llguidance itself never does)."""
    import llguidance

    matcher = llguidance.LLMatcher(lltok, grammar, log_level=0)
    if matcher.is_error():
        raise ValueError(f"constrained decoder: the generated grammar does not compile: {matcher.get_error()}")
    return matcher


class GrammarLogitsProcessor(LogitsProcessor):
    """Masks every token the row's grammar forbids; one matcher per batch row, greedy or sampled.

    The first call sees the prompts; every later call first feeds each row's last sampled
    token to its matcher. A finished row (eos consumed) or a row whose matcher failed is
    allowed only eos, so generation ends cleanly either way; ``errors`` says which failed.
    """

    def __init__(self, lltok, grammars: list[str], mask_threads: int = MASK_THREADS):
        import llguidance

        self.matchers = [new_matcher(lltok, g) for g in grammars]
        self.eos = lltok.eos_token
        self.vocab = lltok.vocab_size
        self.words = (self.vocab + 31) // 32
        self.bitmask = torch.full((len(grammars), self.words), -1, dtype=torch.int32)
        self.executor = llguidance.LLExecutor(num_threads=mask_threads)
        self.shifts = torch.arange(32, dtype=torch.int32)
        self.done = [False] * len(grammars)
        self.errors: list[str | None] = [None] * len(grammars)
        self.steps = 0
        self.mask_seconds = 0.0

    def __call__(self, input_ids: torch.LongTensor, scores: torch.FloatTensor) -> torch.FloatTensor:
        batch = input_ids.shape[0]
        if batch != len(self.matchers):
            raise ValueError(f"constrained decoder: {batch} rows but {len(self.matchers)} grammars "
                             "(beam search and num_return_sequences > 1 are not supported)")
        start = time.perf_counter()
        if self.steps:
            for i, token in enumerate(input_ids[:, -1].tolist()):
                if self.done[i]:
                    continue
                matcher = self.matchers[i]
                if not matcher.consume_token(token):
                    self.errors[i] = matcher.get_error() or f"token {token} rejected"
                    self.done[i] = True
                elif matcher.is_stopped():
                    self.done[i] = True
        self.steps += 1
        active = [(m, i) for i, m in enumerate(self.matchers) if not self.done[i]]
        if active:
            self.executor.unsafe_compute_mask_ptr(active, self.bitmask.data_ptr(), self.words * 4, batch)
        for i in range(batch):
            if self.done[i]:
                self.bitmask[i].zero_()
                self.bitmask[i, self.eos // 32] = 1 << (self.eos % 32) if self.eos % 32 != 31 else -(1 << 31)
        allowed = ((self.bitmask.unsqueeze(-1) >> self.shifts) & 1).view(batch, -1).bool()
        width = scores.shape[-1]
        if width > allowed.shape[1]:
            allowed = torch.nn.functional.pad(allowed, (0, width - allowed.shape[1]), value=False)
        scores = scores.masked_fill(~allowed[:, :width].to(scores.device), float("-inf"))
        self.mask_seconds += time.perf_counter() - start
        return scores

    def accepted(self, i: int) -> bool:
        """Whether row ``i`` ended as a complete command (not cut by max_new_tokens, no error)."""
        return self.errors[i] is None and self.matchers[i].is_accepting()


def make_logits_processor(tokenizer, sentences: list[str], max_frames: int = MAX_FRAMES,
                          mask_threads: int = MASK_THREADS) -> GrammarLogitsProcessor:
    """A transformers LogitsProcessor for a batch of prompts, row i constrained by the grammar of sentences[i].

    Pass it to ``model.generate(..., logits_processor=LogitsProcessorList([proc]))`` with
    ``eos_token_id=tokenizer.eos_token_id``; build a fresh one for each ``generate`` call.
    """
    return GrammarLogitsProcessor(ll_tokenizer(tokenizer), [build_grammar(s, max_frames=max_frames) for s in sentences],
                                  mask_threads=mask_threads)


# ---------------------------------------------------------------- output -> command


def salvage(text: str) -> dict:
    """The longest run of complete frames in a grammar prefix cut by max_new_tokens, else no frames.

    Example: salvage('{"frames":[{"frame":"Motion","elements":{}},{"fra') == {"frames": [{"frame": "Motion", "elements": {}}]}
    """
    for match in sorted(re.finditer(r"\}\}(?=[,\]])", text), key=lambda m: -m.end()):
        try:
            return validate(text[:match.end()] + "]}")
        except CommandError:
            continue
    return EMPTY_COMMAND


def finish(text: str, accepted: bool, error: str | None) -> tuple[dict, dict]:
    """(command, attempt) for one decoded row."""
    if accepted:
        try:
            return validate(text), {"kind": "constrained", "output": text, "error": None}
        except CommandError as err:  # would be a bug in build_grammar: say so rather than hide it
            return EMPTY_COMMAND, {"kind": "constrained", "output": text, "error": f"grammar admitted an invalid command: {err}"}
    why = error or "cut by max_new_tokens before the command was complete; kept its complete frames"
    return salvage(text), {"kind": "constrained", "output": text, "error": why}


# ---------------------------------------------------------------- the method


class ConstrainedDecoder:
    """The ``constrained`` method: the (fine-tuned) LLM decoding under the per-command grammar, greedy."""

    def __init__(self, model, tokenizer, batch_size: int = 8, max_new_tokens: int = 160,
                 max_frames: int = MAX_FRAMES, mask_threads: int = MASK_THREADS):
        if batch_size < 1 or max_new_tokens < 16:
            raise ValueError(f"batch_size must be >= 1 and max_new_tokens >= 16; got {batch_size}, {max_new_tokens}")
        self.model, self.tokenizer = model, tokenizer
        self.batch_size, self.max_new_tokens = batch_size, max_new_tokens
        self.max_frames, self.mask_threads = max_frames, mask_threads
        self.lltok = ll_tokenizer(tokenizer)  # the ~1 s build happens once, at load

    def prompt_ids(self, sentence: str) -> list[int]:
        from robocmd.generate import render
        from robocmd.prompts import chat_messages

        return render(self.tokenizer, [chat_messages(sentence)])[0]

    def generate(self, sentences: list[str], constrained: bool = True, min_new_tokens: int | None = None,
                 max_new_tokens: int | None = None) -> tuple[list[list[int]], GrammarLogitsProcessor | None]:
        """One batch: generated token ids per row (eos and padding dropped) and the processor used."""
        prompts = [self.prompt_ids(s) for s in sentences]
        width = max(len(p) for p in prompts)
        pad = self.tokenizer.pad_token_id if self.tokenizer.pad_token_id is not None else self.tokenizer.eos_token_id
        input_ids = torch.tensor([[pad] * (width - len(p)) + p for p in prompts])
        attention = torch.tensor([[0] * (width - len(p)) + [1] * len(p) for p in prompts])
        proc = GrammarLogitsProcessor(self.lltok, [build_grammar(s, max_frames=self.max_frames) for s in sentences],
                                      self.mask_threads) if constrained else None
        extra = {"min_new_tokens": min_new_tokens} if min_new_tokens else {}
        with torch.inference_mode():
            out = self.model.generate(
                input_ids=input_ids, attention_mask=attention, max_new_tokens=max_new_tokens or self.max_new_tokens,
                do_sample=False, temperature=None, top_p=None, top_k=None,
                eos_token_id=self.tokenizer.eos_token_id, pad_token_id=pad,
                logits_processor=LogitsProcessorList([proc] if proc else []), **extra)
        rows = []
        for seq in out[:, width:].tolist():
            if self.tokenizer.eos_token_id in seq and not min_new_tokens:
                seq = seq[:seq.index(self.tokenizer.eos_token_id)]
            rows.append(seq)
        return rows, proc

    def predict_many(self, sentences: list[str]) -> list[dict]:
        """Per sentence ``{"output", "command", "attempts"}``; batches grouped by prompt length."""
        order = sorted(range(len(sentences)), key=lambda i: len(sentences[i]))
        results: list[dict | None] = [None] * len(sentences)
        for b in range(0, len(order), self.batch_size):
            idx = order[b:b + self.batch_size]
            rows, proc = self.generate([sentences[i] for i in idx])
            for r, i in enumerate(idx):
                # llguidance's bytes, not tokenizer.decode: its clean-up would turn "kitchen ." into "kitchen."
                text = self.lltok.decode_bytes(rows[r]).decode("utf-8", errors="replace")
                command, attempt = finish(text, proc.accepted(r), proc.errors[r])
                results[i] = {"output": text, "command": command, "attempts": [attempt]}
        return results  # type: ignore[return-value]


def load_constrained(base_model: str | Path = "models/base", adapter: str | Path | None = None, batch_size: int = 8,
                     max_new_tokens: int = 160, threads: int | None = 1, max_frames: int = MAX_FRAMES,
                     mask_threads: int = MASK_THREADS, merge: bool = True) -> ConstrainedDecoder:
    """Load the model (LoRA adapter merged for speed) once; options are params.yaml ``infer.constrained``."""
    from robocmd.models import configure_threads, load_model

    configure_threads(threads)
    model, tokenizer = load_model(Path(base_model), adapter=Path(adapter) if adapter else None, merge=merge)
    return ConstrainedDecoder(model, tokenizer, batch_size=batch_size, max_new_tokens=max_new_tokens,
                              max_frames=max_frames, mask_threads=mask_threads)
