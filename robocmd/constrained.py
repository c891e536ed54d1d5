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

import torch

from robocmd.command import EMPTY_COMMAND, ActionList, CommandError, load_action_list, validate
from robocmd.drafts import COPY_DRAFT, DRAFT_MATCH, CopyIndex, ReplyMemory
from robocmd.forward import warm_prefix
from robocmd.generate import confidence, generate, min_token_confidence, sequence_confidence

MAX_FRAMES = 3        # HuRIC has at most 3 frames per command; 1 .. 5 (each adds a frame to the grammar)
MAX_LIST = 3          # most values of one repeated element (HuRIC: 2); 1 disables lists
MASK_THREADS = 1      # llguidance mask threads; on 2 shared cores one thread beats two
RECENT_REPLIES = 16   # replies kept as drafts of the command language's structure ('"}}]}' after a last value, ...)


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
    """The per-row grammars of one batch, as a ``robocmd.generate.Constraint``; greedy or sampled.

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
                    mask_threads: int = MASK_THREADS) -> GrammarConstraint:
    """The constraint of one batch for ``robocmd.generate.generate``: row i under the grammar of sentences[i].

    Example: generate(model, tok, convs, constraint_for_batch=lambda idx: make_constraint(tok, [s[i] for i in idx]))
    """
    return GrammarConstraint(ll_tokenizer(tokenizer), [build_grammar(s, max_frames=max_frames) for s in sentences],
                             mask_threads=mask_threads)


# ---------------------------------------------------------------- drafts from the command

_VALUE = re.compile(r'"([A-Za-z_]+)":"((?:[^"\\]|\\.)*)"')  # "Element":"value" in the reply so far (frame names too)


class CommandCopies(CopyIndex):
    """The command's words as drafts (``robocmd.drafts.CopyIndex`` over ``ConstrainedDecoder._copies``),
    and at a value's start, the words after the previous value: a command's values mostly come in
    its word order ("take | the box | from the table | to the kitchen"), the first after the first word
    (the verb, most often). On dev this took the mean forward passes of one command from 8.3 to 7.7."""

    def __init__(self, sequences: list[list[int]], sentence_words: list[str], lltok, fallback=None):
        super().__init__(sequences, fallback)
        self.starts = sequences[:-1]  # one per word: that word, then the ones after it
        self.words = [_json(w)[1:-1] for w in sentence_words]
        self.lltok = lltok

    def continuation(self, reply, limit: int) -> list[int]:
        if self.starts and reply and self.lltok.decode_bytes(list(reply[-3:])).endswith(b'":"'):
            after = self._after_last_value(self.lltok.decode_bytes(list(reply)).decode("utf-8", errors="replace"))
            if after is not None:
                return self.starts[after][:max(limit, 0)]
        return super().continuation(reply, limit)

    def _after_last_value(self, text: str) -> int | None:
        """The index of the word after the reply's last complete value (each found in word order), or None."""
        end = None
        for key, value in _VALUE.findall(text):
            if key == "frame":
                continue
            span = value.split(" ")
            places = [i for i in range(len(self.words) - len(span) + 1) if self.words[i:i + len(span)] == span]
            if places:
                later = [i for i in places if end is None or i >= end]
                end = (later or places)[0] + len(span)
        if end is None:  # the first value: not the first word, most often the verb or an address
            end = 1
        return end if end < len(self.words) else None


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
    """The ``constrained`` method: the (fine-tuned) LLM decoding under the per-command grammar.

    It decodes through ``robocmd.generate.generate``, the loop of every LLM method (same
    dtype, batching and shared-prefix cache), with a ``GrammarConstraint`` per batch.
    """

    def __init__(self, model, tokenizer, options=None, max_frames: int = MAX_FRAMES, mask_threads: int = MASK_THREADS,
                 drafter=None):
        from robocmd.llm import LLMOptions
        from robocmd.prompts import chat_messages

        self.options = options or LLMOptions()
        if self.options.max_new_tokens < 16:
            raise ValueError(f"constrained: max_new_tokens must be >= 16, got {self.options.max_new_tokens}")
        self.model, self.tokenizer = model, tokenizer
        self.max_frames, self.mask_threads = max_frames, mask_threads
        self.drafter = drafter  # a method whose outputs are the drafts (options.draft_lexicon: grammar_nlu), or None
        self.memory = ReplyMemory(RECENT_REPLIES)  # the last replies, drafts of the command language's structure
        self.lltok = ll_tokenizer(tokenizer)  # the ~0.6 s build happens once, at load
        if self.options.share_prefix:
            warm_prefix(model, tokenizer, [chat_messages("a"), chat_messages("b")])
        self.stats = {"commands": 0, "steps": 0, "forced_tokens": 0, "mask_seconds": 0.0}

    def generate(self, sentences: list[str], constrained: bool = True, fast_forward: bool | None = None,
                 drafts: list[str] | None = None, speculative: bool | None = None):
        """Generations for the sentences (input order), under their grammars unless ``constrained=False``,
        and the constraint of each batch. With ``speculative`` (default: the options'), every drafter is
        checked by speculative decoding (robocmd.generate): ``drafts``, the reply text expected per sentence
        (robocmd.guided: the grammar's parse), the command's words (``_copies``), the last replies and the text
        the grammar forces (``GrammarConstraint.forced_text``). Without it, none is consulted: one token a
        forward pass, plus fast-forward's forced tokens."""
        from robocmd.prompts import chat_messages

        made: dict[int, GrammarConstraint] = {}  # sentence index -> its batch's constraint
        rows: dict[int, int] = {}                # sentence index -> its row in that batch

        def constraint_for(idx: list[int]) -> GrammarConstraint:
            c = make_constraint(self.tokenizer, [sentences[i] for i in idx], self.max_frames, self.mask_threads)
            for r, i in enumerate(idx):
                made[i], rows[i] = c, r
            return c

        o = self.options
        speculative = o.speculative if speculative is None else speculative
        copies = None
        if not speculative:  # the flag gates every drafter, the caller's drafts too (generate speculates on any)
            drafts = None
        elif constrained:
            copies = [CommandCopies(self._copies(s), words(s), self.lltok, fallback=self.memory) for s in sentences]
        generations = generate(self.model, self.tokenizer, [chat_messages(s) for s in sentences], o.decoding,
                               batch_size=o.batch_size, constraint_for_batch=constraint_for if constrained else None,
                               share_prefix=o.share_prefix,
                               fast_forward=o.fast_forward if fast_forward is None else fast_forward,
                               progress=o.progress, desc="constrained",
                               drafts=None if drafts is None else [self._draft(d) for d in drafts],
                               copies=copies, memory=self.memory if copies else None)
        for c in {id(c): c for c in made.values()}.values():
            self.stats["steps"] += c.steps
            self.stats["forced_tokens"] += c.forced
            self.stats["mask_seconds"] += c.mask_seconds
        return generations, [(made.get(i), rows.get(i)) for i in range(len(sentences))]

    def _draft(self, text: str) -> list[int]:
        return self.tokenizer(text, add_special_tokens=False)["input_ids"] + [self.lltok.eos_token]

    def _copies(self, sentence: str) -> list[list[int]]:
        """The token sequences a value of ``sentence`` is made of (``robocmd.drafts.CopyIndex``).

        A value is words i..j as JSON writes them: word i with no space before it, then " word" each.
        Byte-level BPE tokenizes each word on its own, so the reply's tokens are these words' tokens:
        one sequence per starting word (cut where a draft would stop), then the whole command.
        """
        ws = [_json(w)[1:-1] for w in words(sentence)]
        if not ws:
            return []
        spaced = self.tokenizer([" " + w for w in ws], add_special_tokens=False)["input_ids"]
        bare = self.tokenizer(ws, add_special_tokens=False)["input_ids"]
        whole = [t for word in spaced for t in word]
        starts = []
        for i, first in enumerate(bare):
            seq = list(first)
            for word in spaced[i + 1:]:
                if len(seq) >= DRAFT_MATCH + COPY_DRAFT:
                    break
                seq += word
            starts.append(seq)
        return [*starts, whole]

    def predict_many(self, sentences: list[str], drafts: list[str] | None = None) -> list[dict]:
        """Per sentence ``{"output", "command", "attempts", "confidence"}`` (``drafts``: see ``generate``)."""
        self.stats["commands"] += len(sentences)
        if drafts is None and self.drafter is not None and self.options.speculative:
            drafts = [d["output"] for d in self.drafter.predict_many(sentences)]
        generations, where = self.generate(sentences, drafts=drafts)
        results = []
        for g, (c, r) in zip(generations, where):
            body = [t for t in g.tokens if t != self.lltok.eos_token]
            # llguidance's bytes, not tokenizer.decode: its clean-up would turn "kitchen ." into "kitchen."
            text = self.lltok.decode_bytes(body).decode("utf-8", errors="replace")
            command, attempt = finish(text, c.accepted(r), c.errors[r])
            attempt.update(new_tokens=g.new_tokens, finished=g.finished, forced_tokens=sum(g.forced),
                           **_confidences(g))
            results.append({"output": text, "command": command, "attempts": [attempt], "confidence": confidence(g)})
        return results


def _confidences(g) -> dict:
    return {"p_sequence": round(sequence_confidence(g), 6), "p_min_token": round(min_token_confidence(g), 6)}


def load_constrained(**options) -> ConstrainedDecoder:
    """Load the model (LoRA adapter merged) once; options are robocmd.llm.LLMOptions (params.yaml
    ``infer.constrained``): base_model, adapter, batch_size, max_new_tokens, threads, dtype, ..."""
    from robocmd.llm import LLMOptions, load_llm

    opts = LLMOptions.of("constrained", options)
    drafter = None
    if opts.draft_lexicon:
        from robocmd.nlu import load_grammar_nlu

        drafter = load_grammar_nlu(opts.draft_lexicon)
    model, tokenizer = load_llm(opts, with_adapter=bool(opts.adapter))
    return ConstrainedDecoder(model, tokenizer, opts, drafter=drafter)
