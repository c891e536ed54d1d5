"""The ``constrained`` method: token-level grammar-constrained decoding, valid by construction, values copied
from the command.

Each command is decoded under its own grammar (robocmd.decoding.command_grammar: every value a span of the command's
words, only the action list's frames and elements, canonical order), through the one decoding loop
(robocmd.decoding.generate), with the command's own words and the last replies as speculative drafts
(``CommandCopies``, robocmd.decoding.drafts). What is decoded is canonical and valid; ``finish`` turns it into the
method's result, and ``salvage`` keeps what can be kept of a reply cut by ``max_new_tokens``.

Example:
    >>> method = load_constrained(base_model="models/base")                  # doctest: +SKIP
    >>> method.predict_many(["go to the kitchen"])[0]["output"]              # doctest: +SKIP
    '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
"""

from __future__ import annotations

import re

from robocmd.decoding.command_grammar import (
    MASK_THREADS,
    MAX_FRAMES,
    GrammarConstraint,
    ll_tokenizer,
    make_constraint,
    quoted,
    words,
)
from robocmd.decoding.drafts import COPY_DRAFT, DRAFT_MATCH, CopyIndex, ReplyMemory
from robocmd.decoding.forward import warm_prefix
from robocmd.decoding.generate import confidence, generate, min_token_confidence, sequence_confidence
from robocmd.language.command import EMPTY_COMMAND, CommandError, validate
from robocmd.language.results import Attempt, attempt, result

RECENT_REPLIES = 16   # replies kept as drafts of the command language's structure ('"}}]}' after a last value, ...)


# ---------------------------------------------------------------- drafts from the command

_VALUE = re.compile(r'"([A-Za-z_]+)":"((?:[^"\\]|\\.)*)"')  # "Element":"value" in the reply so far (frame names too)


class CommandCopies(CopyIndex):
    """The command's words as drafts (``robocmd.decoding.drafts.CopyIndex`` over ``ConstrainedDecoder._copies``),
    and at a value's start, the words after the previous value: a command's values mostly come in
    its word order ("take | the box | from the table | to the kitchen"), the first after the first word
    (the verb, most often). On dev this took the mean forward passes of one command from 8.3 to 7.7."""

    def __init__(self, sequences: list[list[int]], sentence_words: list[str], lltok, fallback=None):
        super().__init__(sequences, fallback)
        self.starts = sequences[:-1]  # one per word: that word, then the ones after it
        self.words = [quoted(w)[1:-1] for w in sentence_words]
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


def finish(text: str, accepted: bool, error: str | None) -> tuple[dict, Attempt]:
    """(command, attempt) for one decoded row."""
    if accepted:
        try:
            return validate(text), attempt("constrained", text)
        except CommandError as err:  # would be a bug in build_grammar: say so rather than hide it
            return EMPTY_COMMAND, attempt("constrained", text, f"grammar admitted an invalid command: {err}")
    why = error or "cut by max_new_tokens before the command was complete; kept its complete frames"
    return salvage(text), attempt("constrained", text, why)


# ---------------------------------------------------------------- the method


class ConstrainedDecoder:
    """The ``constrained`` method: the (fine-tuned) LLM decoding under the per-command grammar.

    It decodes through ``robocmd.decoding.generate.generate``, the loop of every LLM method (same
    dtype, batching and shared-prefix cache), with a ``GrammarConstraint`` per batch.
    """

    def __init__(self, model, tokenizer, options=None, max_frames: int = MAX_FRAMES, mask_threads: int = MASK_THREADS,
                 drafter=None, frames_of=None):
        from robocmd.llm.methods import LLMOptions, trained_with_map
        from robocmd.llm.prompts import chat_messages

        self.options = options or LLMOptions()
        if self.options.max_new_tokens < 16:
            raise ValueError(f"constrained: max_new_tokens must be >= 16, got {self.options.max_new_tokens}")
        self.model, self.tokenizer = model, tokenizer
        self.max_frames, self.mask_threads = max_frames, mask_threads
        self.drafter = drafter  # a method whose outputs are the drafts (options.draft_lexicon: grammar_nlu), or None
        self.frames_of = frames_of  # sentence -> the frames its grammar may name ([]: all), or None: all, always
        self.memory = ReplyMemory(RECENT_REPLIES)  # the last replies, drafts of the command language's structure
        self.lltok = ll_tokenizer(tokenizer)  # the ~0.6 s build happens once, at load
        if self.options.share_prefix:
            warm_prefix(model, tokenizer, [chat_messages("a"), chat_messages("b")])
        self.stats = {"commands": 0, "steps": 0, "forced_tokens": 0, "mask_seconds": 0.0}
        self.map_prompt = trained_with_map(self.options.adapter)  # the parser then passes map lines as ``notes``

    def generate(self, sentences: list[str], constrained: bool = True, fast_forward: bool | None = None,
                 drafts: list[str] | None = None, speculative: bool | None = None,
                 notes: list[str | None] | None = None):
        """Generations for the sentences (input order), under their grammars unless ``constrained=False``,
        and the constraint of each batch. With ``speculative`` (default: the options'), every drafter is
        checked by speculative decoding (robocmd.decoding.generate): ``drafts``, the reply text expected per sentence
        (robocmd.guided: the grammar's parse), the command's words (``_copies``), the last replies and the text
        the grammar forces (``GrammarConstraint.forced_text``). Without it, none is consulted: one token a
        forward pass, plus fast-forward's forced tokens."""
        from robocmd.llm.prompts import chat_messages

        made: dict[int, GrammarConstraint] = {}  # sentence index -> its batch's constraint
        rows: dict[int, int] = {}                # sentence index -> its row in that batch

        def constraint_for(idx: list[int]) -> GrammarConstraint:
            frames = [self.frames_of(sentences[i]) for i in idx] if self.frames_of else None
            c = make_constraint(self.tokenizer, [sentences[i] for i in idx], self.max_frames, self.mask_threads, frames)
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
        notes = notes or [None] * len(sentences)
        generations = generate(self.model, self.tokenizer, [chat_messages(s, n) for s, n in zip(sentences, notes)],
                               o.decoding,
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
        """The token sequences a value of ``sentence`` is made of (``robocmd.decoding.drafts.CopyIndex``).

        A value is words i..j as JSON writes them: word i with no space before it, then " word" each.
        Byte-level BPE tokenizes each word on its own, so the reply's tokens are these words' tokens:
        one sequence per starting word (cut where a draft would stop), then the whole command.
        """
        ws = [quoted(w)[1:-1] for w in words(sentence)]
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

    def predict_many(self, sentences: list[str], drafts: list[str] | None = None,
                     notes: list[str | None] | None = None) -> list[dict]:
        """Per sentence ``{"output", "command", "attempts", "confidence"}`` (``drafts``, ``notes``: see ``generate``)."""
        self.stats["commands"] += len(sentences)
        if drafts is None and self.drafter is not None and self.options.speculative:
            drafts = [d["output"] for d in self.drafter.predict_many(sentences)]
        generations, where = self.generate(sentences, drafts=drafts, notes=notes)
        results = []
        for g, (c, r) in zip(generations, where):
            body = [t for t in g.tokens if t != self.lltok.eos_token]
            # llguidance's bytes, not tokenizer.decode: its clean-up would turn "kitchen ." into "kitchen."
            text = self.lltok.decode_bytes(body).decode("utf-8", errors="replace")
            command, step = finish(text, c.accepted(r), c.errors[r])
            step.update(new_tokens=g.new_tokens, finished=g.finished, forced_tokens=sum(g.forced), **_confidences(g))
            results.append(result(text, command, [step], confidence(g)))
        return results


def _confidences(g) -> dict:
    return {"p_sequence": round(sequence_confidence(g), 6), "p_min_token": round(min_token_confidence(g), 6)}


def load_constrained(**options) -> ConstrainedDecoder:
    """Load the model (LoRA adapter merged) once; options are robocmd.llm.methods.LLMOptions (params.yaml
    ``infer.constrained``): base_model, adapter, batch_size, max_new_tokens, threads, dtype, ..."""
    from robocmd.llm.methods import LLMOptions, load_llm

    opts = LLMOptions.of("constrained", options)
    drafter = None
    if opts.draft_lexicon:
        from robocmd.nlu.grammar_nlu import load_grammar_nlu

        drafter = load_grammar_nlu(opts.draft_lexicon)
    frames_of = None
    if opts.frames_lexicon:
        from robocmd.nlu.lexicon import licensed_frames, load_lexicon
        from robocmd.nlu.tagger import tokenize

        lexicon = load_lexicon(opts.frames_lexicon)
        frames_of = lambda sentence: licensed_frames(lexicon, tokenize(sentence))  # noqa: E731
    model, tokenizer = load_llm(opts, with_adapter=bool(opts.adapter))
    return ConstrainedDecoder(model, tokenizer, opts, drafter=drafter, frames_of=frames_of)
