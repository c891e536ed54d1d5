"""How likely a causal LM finds given replies: the teacher-forced log-probability of each, for reranking.

``reply_logprobs(model, tokenizer, conversations, replies)`` feeds each conversation's prompt (the chat
template's, as ``generate`` renders it) and then the reply's tokens and the end-of-turn token, and sums the
log-softmax of each of those tokens. The reply is tokenized on its own, as training's completions are
(robocmd.llm.training), so a reply that ``generate`` would produce greedily scores its own tokens. The shared
system turn's key/value cache (robocmd.decoding.forward) is reused, so a row costs its user turn and reply only.

Example:
    >>> reply_logprobs(model, tok, [chat_messages("go to the kitchen")] * 2,
    ...                ['{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}',
    ...                 '{"frames":[]}'])                                          # doctest: +SKIP
    [-0.4, -9.7]
"""

from __future__ import annotations

from collections.abc import Sequence

import torch

from robocmd.decoding.forward import _forward, _prefix_for, render


@torch.inference_mode()
def reply_logprobs(model, tokenizer, conversations: Sequence[list[dict]], replies: Sequence[str],
                   batch_size: int = 16, share_prefix: bool = True) -> list[float]:
    """The log-probability (natural log, summed over the reply's tokens and the end of turn) of each reply."""
    from transformers import DynamicCache

    if len(conversations) != len(replies):
        raise ValueError(f"reply_logprobs: {len(conversations)} conversations but {len(replies)} replies")
    if not replies:
        return []
    if batch_size < 1:
        raise ValueError(f"batch_size must be >= 1, got {batch_size}")
    prompts = render(tokenizer, conversations)
    eos = tokenizer.eos_token_id
    pad = tokenizer.pad_token_id if tokenizer.pad_token_id is not None else eos
    answers = [tokenizer(r, add_special_tokens=False)["input_ids"] + [eos] for r in replies]
    n_prefix, prefix = _prefix_for(model, prompts, share_prefix)
    device = next(model.parameters()).device
    out: list[float] = [0.0] * len(replies)
    order = sorted(range(len(replies)), key=lambda i: -(len(prompts[i]) + len(answers[i])))  # alike widths batch
    for start in range(0, len(order), batch_size):
        idx = order[start:start + batch_size]
        tails = [prompts[i][n_prefix:] + answers[i] for i in idx]
        width = max(len(t) for t in tails)
        ids = torch.full((len(idx), width), pad, dtype=torch.long)
        mask = torch.zeros((len(idx), n_prefix + width), dtype=torch.long)
        mask[:, :n_prefix] = 1
        for b, tail in enumerate(tails):  # right padding: the pads come after every real token, so they change none
            ids[b, :len(tail)] = torch.tensor(tail, dtype=torch.long)
            mask[b, n_prefix:n_prefix + len(tail)] = 1
        positions = torch.arange(n_prefix, n_prefix + width)[None].expand(len(idx), -1)
        cache = DynamicCache(ddp_cache_data=[(k.expand(len(idx), -1, -1, -1).contiguous(),
                                              v.expand(len(idx), -1, -1, -1).contiguous()) for k, v in prefix]) \
            if prefix else DynamicCache()
        logits = _forward(model, ids.to(device), mask.to(device), positions.to(device), cache, keep=width)
        logp = torch.log_softmax(logits, dim=-1)
        for b, i in enumerate(idx):
            first = len(prompts[i]) - n_prefix  # the reply's first token, predicted by the position before it
            targets = torch.tensor(answers[i], device=logp.device)
            picked = logp[b, first - 1:first - 1 + len(answers[i])].gather(-1, targets[:, None])
            out[i] = float(picked.sum())
    return out
