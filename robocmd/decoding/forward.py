"""One forward pass of a causal LM for the decoding loop (robocmd.decoding.generate), and the shared prompt prefix.

- ``_forward``: the last positions' logits, or the decoder's hidden states when only some tokens' logits are
  needed (``_gather_head``, ``_scores``: under a constraint, a few dozen rows of the output matrix);
- the shared prefix: every prompt starts with the same system turn. Its key/value cache is computed once per
  process and model (``warm_prefix``, or the first call) and reused by every later call.
"""

from __future__ import annotations

import inspect
import weakref
from collections.abc import Sequence
from dataclasses import dataclass

import torch

MIN_SHARED_PREFIX = 8  # tokens; below this a shared cache saves less than its copies cost


def render(tokenizer, conversations: Sequence[list[dict]]) -> list[list[int]]:
    """Token ids of each conversation's prompt, ending with the assistant header."""
    texts = [tokenizer.apply_chat_template(c, tokenize=False, add_generation_prompt=True) for c in conversations]
    # The chat template writes every special token itself.
    return [tokenizer(t, add_special_tokens=False)["input_ids"] for t in texts]


def _common_prefix(rows: Sequence[Sequence[int]]) -> int:
    n = min(len(r) for r in rows)
    first = rows[0]
    for i in range(n):
        token = first[i]
        if any(r[i] != token for r in rows):
            return i
    return n


# ---------------------------------------------------------------- the shared prefix, once per process

# model -> (prefix ids, [(key, value)] per layer for batch 1); dropped with the model
_PREFIXES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _cache_kwarg(module) -> str:
    """The name of ``module.forward``'s key/value cache argument (transformers 5 renamed past_key_values to cache)."""
    base = module.get_base_model() if hasattr(module, "get_base_model") else module
    return "cache" if "cache" in inspect.signature(base.forward).parameters else "past_key_values"


def _forward(model, ids, mask, positions, cache, keep: int = 1, head=None):
    """The last ``keep`` positions, [rows, keep, ...]: float logits over the vocabulary, or with ``head``
    (``_gather_head``), the decoder's hidden states, whose logits ``_scores`` computes where needed."""
    module = head.decoder if head is not None else model
    name = getattr(module, "_robocmd_cache_kwarg", None)
    if name is None:
        name = _cache_kwarg(module)
        try:
            module._robocmd_cache_kwarg = name
        except AttributeError:
            pass
    kwargs = dict(input_ids=ids, attention_mask=mask, position_ids=positions, use_cache=True, **{name: cache})
    if head is not None:
        return module(**kwargs).last_hidden_state[:, -keep:, :]
    return model(**kwargs, logits_to_keep=keep).logits[:, -keep:, :].float()


# Model types whose logits are a bias-free linear map of the decoder's last hidden state (no scaling or soft-capping).
PLAIN_HEAD_MODELS = {"llama", "mistral", "qwen2", "qwen3"}
GATHER_MAX = 8192  # allowed tokens beyond which the whole vocabulary is scored (the gather then saves little)


@dataclass(frozen=True)
class _Head:
    decoder: torch.nn.Module
    weight: torch.Tensor  # [vocab, hidden]


def _gather_head(model) -> _Head | None:
    """The decoder and output weights of a model whose logits may be computed for some tokens only, else None.

    Under a constraint only the allowed tokens' logits are needed: a few dozen rows of the 49152 x 576
    output matrix instead of all of it, the largest single matrix of SmolLM2's pass. The gathered
    rows' logits are bit for bit those of the whole matrix (scripts/check_fast_forward.py counts it).
    """
    base = model.get_base_model() if hasattr(model, "get_base_model") else model
    config = getattr(base, "config", None)
    out = base.get_output_embeddings() if hasattr(base, "get_output_embeddings") else None
    if getattr(config, "model_type", None) not in PLAIN_HEAD_MODELS or not isinstance(out, torch.nn.Linear) \
            or out.bias is not None or not hasattr(base, "get_decoder"):
        return None
    return _Head(base.get_decoder(), out.weight)


def _scores(states: torch.Tensor, picks: list[tuple[int, int]], allowed: torch.Tensor | None,
            head: _Head | None) -> torch.Tensor:
    """Float scores [len(picks), vocab] at the (row, position) picks of a forward pass's output: its logits,
    or its hidden states times the allowed tokens' output rows; -inf where ``allowed`` is False."""
    vectors = torch.stack([states[p, j] for p, j in picks])
    if head is None or allowed is None:
        scores = vectors if head is None else torch.nn.functional.linear(vectors, head.weight).float()
        return scores if allowed is None else scores.masked_fill(~allowed, float("-inf"))
    cols = allowed.any(0).nonzero().squeeze(-1)
    if len(cols) > GATHER_MAX:
        scores = torch.nn.functional.linear(vectors, head.weight).float()
    else:
        scores = torch.full(allowed.shape, float("-inf"), device=vectors.device)
        scores[:, cols] = torch.nn.functional.linear(vectors, head.weight[cols]).float()
    return scores.masked_fill(~allowed, float("-inf"))


def warm_prefix(model, tokenizer, conversations: Sequence[list[dict]]) -> int:
    """Compute and keep the key/value cache of the conversations' common prompt prefix; returns its length.

    A method calls it once at load with two prompts that differ only in the command, so that
    even one-command calls start from the cached system turn.
    Example: warm_prefix(model, tok, [chat_messages("a"), chat_messages("b")]) -> ~80 (the system turn)
    """
    rows = render(tokenizer, conversations)
    n = min(_common_prefix(rows), min(len(r) for r in rows) - 1)
    return _store_prefix(model, rows[0][:n]) if n >= MIN_SHARED_PREFIX else 0


@torch.inference_mode()
def _store_prefix(model, ids: list[int]) -> int:
    from transformers import DynamicCache

    device = next(model.parameters()).device
    cache = DynamicCache()
    x = torch.tensor([ids], device=device)
    _forward(model, x, torch.ones_like(x), torch.arange(len(ids), device=device)[None], cache)
    _PREFIXES[model] = (list(ids), [(k, v) for k, v, *_ in cache])
    return len(ids)


def _prefix_for(model, rows: list[list[int]], share: bool) -> tuple[int, list | None]:
    """(length, per-layer key/values) of the longest cached prefix all rows share; computes one when none fits."""
    if not share:
        return 0, None
    limit = min(len(r) for r in rows) - 1  # each prompt keeps >= 1 token of its own
    stored = _PREFIXES.get(model)
    if stored is not None:
        n = min(_common_prefix([stored[0], *rows]), limit)
        if n >= MIN_SHARED_PREFIX:
            return n, [(k[:, :, :n], v[:, :, :n]) for k, v in stored[1]]
    if len(rows) > 1:
        n = min(_common_prefix(rows), limit)
        if n >= MIN_SHARED_PREFIX:
            _store_prefix(model, rows[0][:n])
            return n, _PREFIXES[model][1]
    return 0, None
