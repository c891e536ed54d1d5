"""The LLM methods ``zero_shot``, ``finetuned`` and ``hybrid`` (loaders for robocmd.parser.METHODS).

- ``zero_shot``: the base instruct model with the shared two-role prompt, no adapter.
- ``finetuned``: base model + LoRA adapter; the raw reply must parse as JSON and validate
  as the command language, nothing more (the study's "LLM w/ fine-tuning").
- ``hybrid``: the fine-tuned reply -> canonicalizer (robocmd.language.canonicalize) -> strict
  validation; while that fails, a feedback prompt (``prompts.feedback_messages``: the
  command, the previous reply, the error, the allowed frames) asks again, at most
  ``max_feedback_rounds`` times; then the answer is ``{"frames": []}``.
  ``constrained_first: true`` decodes the first reply under the token-level grammar
  constraint of robocmd.llm.constrained (``make_constraint(tokenizer, sentences)``).
- ``constrained`` (robocmd.llm.constrained) takes the same options and decodes through the same
  ``robocmd.decoding.generate.generate``.

Every result carries ``"confidence"`` in [0, 1]: ``robocmd.decoding.generate.confidence`` of the reply
the method finally used (hybrid: the last round's), 0 for a fallback (no valid command).

Every attempt is kept, in order, in the result's ``attempts``:
``{"kind": "prompt"|"feedback"|"fallback", "round", "output", "error", "notes", "new_tokens", "finished",
"p_sequence", "p_min_token"}`` (the two confidences of that reply; robocmd.decoding.generate).

Run from Python, the CLI or DVC (the same CommandParser):

    robocmd parse --method hybrid --adapter models/adapters/smollm2-lora "bring the book to the kitchen"
    PYTHONPATH=. python stages/infer.py hybrid      # options from params.yaml infer.hybrid
"""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass
from pathlib import Path

from robocmd.config import BASE_MODEL_DIR
from robocmd.decoding.forward import warm_prefix
from robocmd.decoding.generate import Decoding, confidence, generate, min_token_confidence, sequence_confidence
from robocmd.language.canonicalize import canonicalize
from robocmd.language.command import EMPTY_COMMAND, CommandError, load_action_list, validate
from robocmd.language.results import attempt, result
from robocmd.llm.prompts import chat_messages, feedback_messages

MAX_SENTENCE_CHARS = 2000  # the parser refuses beyond 1000; this guards direct callers of predict_many


@dataclass
class LLMOptions:
    """Options of the LLM methods (params.yaml ``infer.<method>``); unknown keys fail loudly."""

    base_model: str = BASE_MODEL_DIR       # materialized base model directory (stage base_model)
    adapter: str | None = None             # LoRA adapter directory; finetuned/hybrid need one
    batch_size: int = 33                   # commands per forward pass; 16..66 on a 2-core CPU (66 = 2 x 33)
    max_new_tokens: int = 80               # reply budget; the longest gold command is 68 tokens (SmolLM2)
    temperature: float = 0.0               # 0 = greedy (reproducible)
    top_p: float = 1.0
    repetition_penalty: float = 1.0
    seed: int = 42
    threads: int | None = None             # torch intra-op threads; null = torch's default
    dtype: str = "float32"                 # "float32" (the same replies on every CPU) or "bfloat16" (faster on
                                           # AVX512-BF16/AMX CPUs, but other replies: params/bf16.yaml)
    device: str | None = None              # None: the CPU; "cuda" (or "cuda:1"): the model and decoding on that GPU
    merge_adapter: bool = True             # fold LoRA into the weights (in fp32, then cast): faster than LoRA layers
    merge_cache: bool = True               # keep the merged weights for the next start (robocmd.llm.models.cache_root())
    share_prefix: bool = True              # the shared system turn's cache, once per process (robocmd.decoding.generate)
    fast_forward: bool = True              # constrained: tokens the grammar forces skip the model (same output)
    draft_hint: bool = True                # guided: grammar_nlu's parse is the constrained decoder's draft, kept where
                                           # the model agrees (speculative decoding: the same greedy output, fewer passes)
    speculative: bool = True               # constrained, guided: drafts checked by the model in one pass (the text the
                                           # grammar forces, the command's next words inside a value, the last replies,
                                           # a draft parse): the same greedy output, fewer forward passes (robocmd.decoding.generate)
    draft_lexicon: str | None = None       # constrained: grammar_nlu's parse with this lexicon is the draft too (one
                                           # command at a time: a fraction of the passes); the output stays the LLM's
    frames_lexicon: str | None = None      # constrained: the grammar names only the frames that this lexicon's verbs
                                           # in the command evoke (every frame where none is there). CV, 590 train
                                           # and dev: constrained_map +8, 0 lost; off in the pipeline, where
                                           # constrained is the LLM side alone (docs/methods.md)
    progress: bool | None = None           # progress bar; None = only for runs of 32+ commands
    # hybrid only
    max_feedback_rounds: int = 2           # feedback re-prompts after the first reply; 0..3
    constrained_first: bool = False        # first reply under robocmd.llm.constrained's grammar constraint
    feedback_temperature: float = 0.0      # > 0 samples the feedback replies (seeded), so a retry can differ from a
                                           # greedy reply that the same prompt would only repeat; 0 = greedy
    ground_values: bool = True             # canonicalizer: snap values to the command's words or drop them

    @classmethod
    def of(cls, method: str, options: dict) -> LLMOptions:
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(options) - known)
        if unknown:
            raise ValueError(f"{method}: unknown option(s) {unknown}; known: {sorted(known)}")
        opts = cls(**options)
        if method != "hybrid" and (opts.constrained_first or opts.max_feedback_rounds != cls.max_feedback_rounds
                                   or opts.feedback_temperature != cls.feedback_temperature):
            raise ValueError(f"{method}: max_feedback_rounds, constrained_first and feedback_temperature are options "
                             "of hybrid only")
        if opts.frames_lexicon and method != "constrained":  # guided's decoder is loaded as constrained
            raise ValueError(f"{method}: frames_lexicon is an option of the grammar-constrained decoder only")
        if opts.draft_lexicon and method != "constrained":
            raise ValueError(f"{method}: draft_lexicon is an option of constrained only (guided drafts with its own parse)")
        if opts.max_feedback_rounds < 0:
            raise ValueError(f"max_feedback_rounds must be >= 0, got {opts.max_feedback_rounds}")
        if opts.dtype not in ("bfloat16", "float32", "float16"):
            raise ValueError(f"dtype must be bfloat16, float32 or float16, got {opts.dtype!r}")
        return opts

    @property
    def decoding(self) -> Decoding:
        return Decoding(self.max_new_tokens, self.temperature, self.top_p, self.repetition_penalty, self.seed)


def load_llm(options: LLMOptions, with_adapter: bool):
    """(model, tokenizer) for the options, in ``options.dtype`` (bfloat16 only where the CPU has it natively;
    the adapter merged in fp32, then cast)."""
    from robocmd.llm.models import configure_threads, load_model, resolve_dtype

    configure_threads(options.threads)
    adapter = None
    if with_adapter:
        if not options.adapter:
            raise ValueError("this method needs an adapter: set infer.<method>.adapter or pass --adapter DIR")
        adapter = Path(options.adapter)
    device = options.device or "cpu"
    model, tokenizer = load_model(Path(options.base_model), adapter=adapter,
                                  dtype=resolve_dtype(options.dtype, device.split(":")[0]),
                                  device=None if device == "cpu" else device,
                                  merge=options.merge_adapter, cache=options.merge_cache)
    return model, tokenizer


def trained_with_map(adapter: str | Path | None) -> bool:
    """Whether the adapter was trained with the map in its prompts (train.map_prompt > 0, its train_config.json):
    then a command that comes with a map is asked with the map line (robocmd.grounding.map_note), as trained."""
    config = Path(adapter) / "train_config.json" if adapter else None
    if config is None or not config.is_file():
        return False
    return float(json.loads(config.read_text(encoding="utf-8")).get("map_prompt", 0.0)) > 0


def _attempt(kind: str, round_: int, generation, error: str | None, notes=()) -> dict:
    return attempt(kind, generation.text if generation else None, error, round=round_,
                   notes=list(notes), new_tokens=generation.new_tokens if generation else 0,
                   finished=generation.finished if generation else None,
                   p_sequence=round(sequence_confidence(generation), 6) if generation else 0.0,
                   p_min_token=round(min_token_confidence(generation), 6) if generation else 0.0)


def strict_parse(reply: str) -> dict:
    """The study's plain check: the reply parses as JSON and validates; raises CommandError otherwise."""
    try:
        json.loads(reply)
    except json.JSONDecodeError as err:
        raise CommandError(f"not JSON: {err.msg}", err.pos) from None
    return validate(reply)


class LLMMethod:
    """zero_shot and finetuned: a loaded model (with or without the adapter) asked once; its reply is parsed
    strictly, nothing more. ``HybridMethod`` adds the canonicalizer and feedback rounds."""

    def __init__(self, name: str, model, tokenizer, options: LLMOptions, generator=None):
        self.name, self.model, self.tokenizer, self.options = name, model, tokenizer, options
        self.actions = load_action_list()
        # ``generator(conversations, processor_for_batch=None) -> [Generation]``; tests pass a scripted one.
        self.generator = generator or self._generate
        self.stats = {"commands": 0, "generate_seconds": 0.0, "feedback_rounds": 0}
        self.map_prompt = trained_with_map(options.adapter)  # the parser then passes map lines as ``notes``
        if model is not None and options.share_prefix:
            warm_prefix(model, tokenizer, [chat_messages("a"), chat_messages("b")])

    def _generate(self, conversations, constraint_for_batch=None, desc="generate", round_=0):
        decoding = self.options.decoding
        if round_ > 0 and self.options.feedback_temperature > 0:
            decoding = dataclasses.replace(decoding, temperature=self.options.feedback_temperature,
                                           seed=decoding.seed + round_)
        return generate(self.model, self.tokenizer, conversations, decoding,
                        batch_size=self.options.batch_size, constraint_for_batch=constraint_for_batch,
                        share_prefix=self.options.share_prefix, fast_forward=self.options.fast_forward,
                        progress=self.options.progress, desc=desc)

    def _run(self, conversations, **kwargs):
        start = time.perf_counter()
        try:
            return self.generator(conversations, **kwargs), None
        except Exception as err:  # noqa: BLE001 -- one failed batch must not lose the others' answers
            return [None] * len(conversations), f"generation failed: {type(err).__name__}: {err}"
        finally:
            self.stats["generate_seconds"] += time.perf_counter() - start

    def _prepared(self, sentences: list[str]) -> list[str]:
        self.stats["commands"] += len(sentences)
        return [" ".join(str(s).split())[:MAX_SENTENCE_CHARS] for s in sentences]

    def predict_many(self, sentences: list[str], notes: list[str | None] | None = None) -> list[dict]:
        """``notes``: a line after each command (the map line, when ``map_prompt``), or None for none."""
        sentences = self._prepared(sentences)
        notes = notes or [None] * len(sentences)
        generations, failure = self._run([chat_messages(s, n) for s, n in zip(sentences, notes)], desc=self.name)
        results = []
        for g in generations:
            if g is None:
                results.append(self._fallback([], failure))
                continue
            try:
                command, error = strict_parse(g.text), None
            except CommandError as err:
                command, error = None, err.feedback()
            attempts = [_attempt("prompt", 0, g, error)]
            results.append(result(g.text, command, attempts, confidence(g))
                           if command is not None else self._fallback(attempts, "the reply is not a valid command", g.text))
        return results

    def _fallback(self, attempts: list[dict], reason: str | None, output: str | None = None) -> dict:
        attempts = [*attempts, attempt("fallback", None, reason, round=None, notes=[], new_tokens=0, finished=None)]
        return result(output, EMPTY_COMMAND, attempts, 0.0)


class HybridMethod(LLMMethod):
    """hybrid, the study's: the reply goes through the canonicalizer and validator; an invalid one is asked again
    with the validator's feedback (``max_feedback_rounds``), then answered with no frames."""

    def _processor_for(self, sentences: list[str]):
        if not self.options.constrained_first:
            return None
        # lazily: llguidance loads only when hybrid decodes constrained first
        from robocmd.decoding import command_grammar

        return lambda idx: command_grammar.make_constraint(self.tokenizer, [sentences[i] for i in idx])

    def predict_many(self, sentences: list[str], notes: list[str | None] | None = None) -> list[dict]:
        sentences = self._prepared(sentences)
        notes = notes or [None] * len(sentences)
        rounds = self.options.max_feedback_rounds
        attempts: list[list[dict]] = [[] for _ in sentences]
        commands: list[dict | None] = [None] * len(sentences)
        replies: list[str | None] = [None] * len(sentences)
        used: list = [None] * len(sentences)   # the generation each command's answer came from
        errors: list[str | None] = [None] * len(sentences)
        try:
            processor = self._processor_for(sentences)
        except Exception as err:  # noqa: BLE001 -- a missing or broken constrained decoder: say so, decode unconstrained
            processor = None
            for a in attempts:
                a.append(attempt("constrained", None,
                                 f"constrained decoding unavailable, decoding unconstrained: {type(err).__name__}: {err}",
                                 round=0, notes=[], new_tokens=0, finished=None))
        todo = list(range(len(sentences)))
        for round_ in range(rounds + 1):
            if not todo:
                break
            if round_ == 0:
                # round 0 asks for every command, so batch indices are sentence indices
                conversations = [chat_messages(s, n) for s, n in zip(sentences, notes)]
                kwargs, desc = {"constraint_for_batch": processor}, "hybrid"
            else:
                self.stats["feedback_rounds"] += len(todo)
                conversations = [feedback_messages(sentences[i], replies[i] or "", errors[i] or "", self.actions,
                                                   notes[i]) for i in todo]
                kwargs, desc = ({"round_": round_} if self.options.feedback_temperature > 0 else {},
                                f"hybrid feedback {round_}")
            generations, failure = self._run(conversations, desc=desc, **kwargs)
            if failure:
                for i in todo:
                    errors[i] = failure
                break
            still = []
            for i, g in zip(todo, generations):
                fixed = canonicalize(g.text, sentences[i] if self.options.ground_values else None, self.actions)
                error = fixed.error.feedback() if fixed.error else None
                if not g.finished and error:
                    error += f" (the reply was cut at {self.options.max_new_tokens} tokens)"
                attempts[i].append(_attempt("prompt" if round_ == 0 else "feedback", round_, g, error, fixed.notes))
                replies[i], errors[i] = g.text, error
                if fixed.command is not None:
                    commands[i], used[i] = fixed.command, g
                else:
                    still.append(i)
            todo = still
        results = []
        for i in range(len(sentences)):
            if commands[i] is not None:
                results.append(result(replies[i], commands[i], attempts[i], confidence(used[i])))
            else:
                results.append(self._fallback(attempts[i], f"no valid command after {rounds} feedback round(s): "
                                              f"{errors[i]}; answered with no frames", replies[i]))
        return results


def _load(method: str, with_adapter: bool, options: dict, kind: type[LLMMethod] = LLMMethod) -> LLMMethod:
    opts = LLMOptions.of(method, options)
    if not with_adapter and opts.adapter:
        raise ValueError("zero_shot uses the base model only; remove its adapter option")
    model, tokenizer = load_llm(opts, with_adapter)
    return kind(method, model, tokenizer, opts)


def load_zero_shot(**options) -> LLMMethod:
    return _load("zero_shot", False, options)


def load_finetuned(**options) -> LLMMethod:
    return _load("finetuned", True, options)


def load_hybrid(**options) -> HybridMethod:
    return _load("hybrid", True, options, HybridMethod)


__all__ = ["HybridMethod", "LLMMethod", "LLMOptions", "load_finetuned", "load_hybrid", "load_zero_shot", "strict_parse"]
