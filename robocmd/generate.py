"""Batched generation from chat messages: the one decoding path of every LLM method.

Prompts are rendered with the tokenizer's chat template (``add_generation_prompt``), sorted
by length and generated in batches, padded on the left, then returned in input order.
Greedy by default (``temperature: 0``), so that runs are reproducible.

Speed on a small CPU comes from two things measured in scripts/bench_infer.py:
- batching (one forward pass serves ``batch_size`` commands), and
- ``share_prefix``: every prompt starts with the same system turn (~80 of ~100 prompt
  tokens). Its key/value cache is computed once per call and copied into each batch; the
  rest of each prompt is padded *after* the shared prefix, where the attention mask hides
  the padding and the position ids (the mask's cumulative sum) stay those of the unpadded
  prompt. The generated tokens equal those of plain left padding up to float rounding.

A constrained decoder plugs in through ``logits_processor`` (one processor for every
batch) or ``processor_for_batch`` (called with the input indices of each batch, in row
order, returning a processor for that batch or None).

Example:
    >>> texts = generate(model, tokenizer, [chat_messages("go to the kitchen")])  # doctest: +SKIP
    >>> texts[0].text                                                              # doctest: +SKIP
    '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
"""

from __future__ import annotations

import copy
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import torch

MIN_SHARED_PREFIX = 8  # tokens; below this a shared cache saves less than its copies cost


@dataclass(frozen=True)
class Decoding:
    """Decoding parameters (params.yaml ``infer.<method>``), the study's four."""

    max_new_tokens: int = 80         # the longest gold command is 68 tokens (SmolLM2); 80..256
    temperature: float = 0.0         # 0 = greedy (reproducible); 0.1..1 samples
    top_p: float = 1.0               # nucleus sampling mass, used only when sampling; 0.8..1
    repetition_penalty: float = 1.0  # 1 = off; >1 discourages repeats (1.0..1.3); it also penalizes copying the command
    seed: int = 42                   # sampling seed (ignored when greedy)

    def __post_init__(self):
        if self.max_new_tokens < 1:
            raise ValueError(f"max_new_tokens must be >= 1, got {self.max_new_tokens}")
        if self.temperature < 0 or not 0 < self.top_p <= 1 or self.repetition_penalty <= 0:
            raise ValueError(f"need temperature >= 0, 0 < top_p <= 1, repetition_penalty > 0; got {self}")


@dataclass(frozen=True)
class Generation:
    text: str           # the decoded reply, special tokens removed, stripped
    new_tokens: int     # tokens generated (up to and including the end-of-turn token)
    finished: bool      # False when the reply was cut at max_new_tokens


def render(tokenizer, conversations: Sequence[list[dict]]) -> list[list[int]]:
    """Token ids of each conversation's prompt, ending with the assistant header."""
    texts = [tokenizer.apply_chat_template(c, tokenize=False, add_generation_prompt=True) for c in conversations]
    # The chat template writes every special token itself.
    return [tokenizer(t, add_special_tokens=False)["input_ids"] for t in texts]


def _common_prefix(rows: Sequence[list[int]]) -> int:
    n = min(len(r) for r in rows)
    first = rows[0]
    for i in range(n):
        token = first[i]
        if any(r[i] != token for r in rows):
            return i
    return n


def _progress(total: int, desc: str, enabled: bool | None):
    from tqdm.auto import tqdm

    # None: show it when the run is long enough for a person to wait on it.
    return tqdm(total=total, desc=desc, unit="cmd", file=sys.stderr,
                disable=(total < 32) if enabled is None else not enabled)


@torch.inference_mode()
def generate(model, tokenizer, conversations: Sequence[list[dict]], decoding: Decoding = Decoding(),
             batch_size: int = 32, logits_processor=None,
             processor_for_batch: Callable[[list[int]], object] | None = None,
             share_prefix: bool = True, progress: bool | None = None, desc: str = "generate") -> list[Generation]:
    """One reply per conversation, in input order."""
    from transformers import GenerationConfig, LogitsProcessorList

    if not conversations:
        return []
    if batch_size < 1:
        raise ValueError(f"batch_size must be >= 1, got {batch_size}")
    eos = tokenizer.eos_token_id
    pad = tokenizer.pad_token_id if tokenizer.pad_token_id is not None else eos
    sampling = decoding.temperature > 0
    config = GenerationConfig(
        max_new_tokens=decoding.max_new_tokens, do_sample=sampling, num_beams=1,
        repetition_penalty=decoding.repetition_penalty, eos_token_id=eos, pad_token_id=pad,
        **({"temperature": decoding.temperature, "top_p": decoding.top_p, "top_k": 0} if sampling else {}))
    if sampling:
        torch.manual_seed(decoding.seed)
    device = next(model.parameters()).device

    rows = render(tokenizer, conversations)
    n_prefix = _common_prefix(rows) if share_prefix and len(rows) > 1 else 0
    n_prefix = min(n_prefix, min(len(r) for r in rows) - 1)  # each prompt keeps >= 1 token of its own
    prefix_cache = None
    if n_prefix >= MIN_SHARED_PREFIX:
        prefix = torch.tensor([rows[0][:n_prefix]], device=device)
        out = model(input_ids=prefix, use_cache=True)
        prefix_cache = out["cache"] if "cache" in out else out["past_key_values"]
    else:
        n_prefix = 0

    order = sorted(range(len(rows)), key=lambda i: -len(rows[i]))
    results: list[Generation | None] = [None] * len(rows)
    bar = _progress(len(rows), desc, progress)
    try:
        for start in range(0, len(order), batch_size):
            idx = order[start:start + batch_size]
            tails = [rows[i][n_prefix:] for i in idx]
            width = max(len(t) for t in tails)
            ids = torch.full((len(idx), n_prefix + width), pad, dtype=torch.long)
            mask = torch.zeros_like(ids)
            for b, (i, tail) in enumerate(zip(idx, tails)):
                ids[b, :n_prefix] = torch.tensor(rows[i][:n_prefix], dtype=torch.long)
                ids[b, n_prefix + width - len(tail):] = torch.tensor(tail, dtype=torch.long)
                mask[b, :n_prefix] = 1
                mask[b, n_prefix + width - len(tail):] = 1
            kwargs = {}
            if prefix_cache is not None:
                cache = copy.deepcopy(prefix_cache)
                cache.batch_repeat_interleave(len(idx))
                kwargs["cache"] = cache
            processors = LogitsProcessorList()
            if logits_processor is not None:
                processors.append(logits_processor)
            if processor_for_batch is not None:
                made = processor_for_batch(list(idx))
                if made is not None:
                    processors.append(made)
            out = model.generate(input_ids=ids.to(device), attention_mask=mask.to(device), generation_config=config,
                                 logits_processor=processors, **kwargs)
            new = out[:, ids.shape[1]:].tolist()
            for i, tokens in zip(idx, new):
                finished = eos in tokens
                if finished:
                    tokens = tokens[:tokens.index(eos) + 1]
                else:
                    tokens = [t for t in tokens if t != pad]
                text = tokenizer.decode(tokens, skip_special_tokens=True).strip()
                results[i] = Generation(text, len(tokens), finished)
            bar.update(len(idx))
    finally:
        bar.close()
    return results  # type: ignore[return-value]
