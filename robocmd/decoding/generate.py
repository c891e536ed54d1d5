"""Batched generation from chat messages: the one decoding loop of every LLM method.

One greedy (or seeded sampling) loop with a key/value cache serves zero_shot, finetuned,
hybrid and constrained alike; ``model.generate`` is not used, so there is one set of
stopping, padding and caching rules, and one place where the constraint plugs in.

Prompts are rendered with the tokenizer's chat template (``add_generation_prompt``), sorted
by length and generated in batches, then returned in input order. Speed on a small CPU
comes from these, measured in scripts/bench.py latency and scripts/bench.py infer:
- batching: one forward pass serves ``batch_size`` commands;
- the shared prefix: every prompt starts with the same system turn (~80 of ~100 prompt
  tokens). Its key/value cache is computed once per process and model (``warm_prefix``, or
  the first call) and reused by every later call, batched or one command at a time;
- finished rows leave the batch, so the last long reply does not drag 32 finished ones;
- fast-forward: where the constraint admits exactly one token, that token is appended
  without asking the model (a greedy or sampled choice among one token is that token), and
  all such tokens of a row go into the next forward pass together. The output is token for
  token that of step-by-step decoding (scripts/check_fast_forward.py counts it on HuRIC);
- drafts (greedy speculative decoding, robocmd.decoding.drafts): tokens that the constraint's forced text,
  a draft reply, the command's words or the last replies propose are fed with the next step and kept as far as the model would have chosen them itself, so a right
  guess costs no pass of its own; at most ``SPECULATION_POSITIONS`` a step, so one command drafts
  freely and a full batch does not;
- under a constraint, logits for the allowed tokens only (``_gather_head``).

Padding: the rest of each prompt is padded *after* the shared prefix, and a step's new
tokens are padded on the left of the step; the attention mask hides every pad and the
position ids are the mask's cumulative sum, so each row sees exactly its own tokens at their
own positions, whatever the other rows do.

Each ``Generation`` carries the log-probability of every token it chose: the log-softmax of
the logits the choice was made from (after the constraint's mask, so a token forced by the
constraint has log-probability 0). ``sequence_confidence`` and ``min_token_confidence`` turn
them into a confidence in [0, 1].

A constraint plugs in through ``constraint_for_batch(indices) -> Constraint | None``: see
``Constraint`` (robocmd.decoding.command_grammar.GrammarConstraint is the one the project uses).

Example:
    >>> texts = generate(model, tokenizer, [chat_messages("go to the kitchen")])  # doctest: +SKIP
    >>> texts[0].text                                                              # doctest: +SKIP
    '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import torch

from robocmd.decoding.drafts import CopyIndex, Drafter, ReplyMemory, chain
from robocmd.decoding.forward import _common_prefix, _forward, _gather_head, _prefix_for, _scores, render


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
    tokens: tuple[int, ...] = ()                                      # the generated ids, eos included when finished
    # log p of each token under the distribution it was chosen from (the masked one under a constraint);
    # float rounding differs between batch shapes, so two generations compare equal on their tokens alone
    logprobs: tuple[float, ...] = field(default=(), compare=False)
    forced: tuple[bool, ...] = field(default=(), compare=False)       # True: the constraint admitted only this token


def sequence_confidence(g: Generation) -> float:
    """The probability of the whole reply, exp(sum of its token log-probabilities); 0 without tokens.

    Example: two free tokens at p = 0.9 and 0.5 and a forced one (p = 1) give 0.45.
    """
    return math.exp(sum(g.logprobs)) if g.logprobs else 0.0


def min_token_confidence(g: Generation) -> float:
    """The probability of the least likely free choice (forced tokens have no choice); 0 without tokens.

    Example: free tokens at p = 0.9 and 0.5 and a forced one give 0.5.
    """
    free = [lp for lp, f in zip(g.logprobs, g.forced or [False] * len(g.logprobs)) if not f]
    if not g.logprobs:
        return 0.0
    return math.exp(min(free)) if free else 1.0


def confidence(g: Generation | None) -> float:
    """The confidence every LLM method reports, in [0, 1]: the least probable free token of the reply
    (``min_token_confidence``; ``sequence_confidence`` is kept beside it in each attempt); 0 for no reply."""
    return 0.0 if g is None else min_token_confidence(g)


class Constraint(Protocol):
    """A token constraint for one batch; rows are numbered in the order of the batch's indices."""

    def allowed(self, rows: list[int]) -> torch.Tensor:
        """Bool [len(rows), >= vocab]: the tokens each row may take next (its first call: after the prompt)."""

    def advance(self, row: int, token: int, fast_forward: bool) -> list[int]:
        """Record that ``row`` took ``token``; with ``fast_forward``, the tokens it is then forced to take
        (ending with eos when only eos is left), taken too; else []."""

    def forced_text(self, row: int) -> list[int]:
        """The tokens of the text the constraint forces next, as the model would likely split it (it may split
        it otherwise; speculative decoding checks them), or []: the first source of drafts (robocmd.decoding.drafts).
        Consulted only while ``generate`` speculates, that is, when it is given ``drafts`` or ``copies``."""


def _progress(total: int, desc: str, enabled: bool | None):
    from tqdm.auto import tqdm

    # None: show it when the run is long enough for a person to wait on it.
    return tqdm(total=total, desc=desc, unit="cmd", file=sys.stderr,
                disable=(total < 32) if enabled is None else not enabled)


# ---------------------------------------------------------------- the loop

# Positions one step may feed in all, drafts included. Up to here a pass costs little more than one token (SmolLM2, bf16,
# 2 cores: 1 position 42 ms, 8: 48 ms, 32: 61 ms): one command drafts freely; 33 rows, whose pass is already compute-bound,
# do not draft at all (a batch of 656 HuRIC commands took 92 s with drafts, 68 s without), and a batch's last rows do.
SPECULATION_POSITIONS = 64

# The cost of one forward pass beyond its token positions, in positions (scripts/bench.py latency: a pass of
# one 33-row step costs about as much as ~12 extra positions). A step feeds each row up to ``width``
# of its forced tokens; a wide step pads the rows that have fewer, so the width is the one that
# feeds the most tokens per unit of cost: one command alone takes all its forced tokens at once.
STEP_OVERHEAD = 12


def _step_width(lengths: list[int]) -> int:
    """The step width that feeds the most tokens per cost (``STEP_OVERHEAD`` + rows x width).

    Example: _step_width([5]) == 5 (one row: no padding); _step_width([1] * 32 + [5]) == 1
    (width 5 would feed 36 tokens for 12 + 165 positions, width 1 feeds 33 for 12 + 33).
    """
    best, best_rate = 1, -1.0
    for width in range(1, max(lengths) + 1):
        rate = sum(min(n, width) for n in lengths) / (STEP_OVERHEAD + len(lengths) * width)
        if rate > best_rate:
            best, best_rate = width, rate
    return best


def _choose(scores: torch.Tensor, decoding: Decoding, generator) -> tuple[torch.Tensor, torch.Tensor]:
    """(tokens, log-probabilities) chosen from ``scores`` [rows, vocab] (already penalized and masked)."""
    logp = torch.log_softmax(scores, dim=-1)
    if decoding.temperature <= 0:
        tokens = logp.argmax(dim=-1)
    else:
        probs = torch.softmax(scores / decoding.temperature, dim=-1)
        if decoding.top_p < 1:
            # nucleus: keep the most likely tokens whose mass reaches top_p (at least one)
            sorted_p, order = probs.sort(dim=-1, descending=True)
            drop = sorted_p.cumsum(-1) - sorted_p >= decoding.top_p
            sorted_p = sorted_p.masked_fill(drop, 0.0)
            probs = torch.zeros_like(probs).scatter(-1, order, sorted_p)
        tokens = torch.multinomial(probs, 1, generator=generator).squeeze(-1)
    return tokens, logp.gather(-1, tokens[:, None]).squeeze(-1)


def _penalize(scores: torch.Tensor, seen: list[list[int]], penalty: float) -> torch.Tensor:
    """HF's repetition penalty: a logit of a token already in the row (prompt or reply) is divided by
    ``penalty`` when positive, multiplied when negative."""
    for r, ids in enumerate(seen):
        idx = torch.tensor(sorted(set(ids)), dtype=torch.long, device=scores.device)
        got = scores[r, idx]
        scores[r, idx] = torch.where(got > 0, got / penalty, got * penalty)
    return scores


@torch.inference_mode()
def generate(model, tokenizer, conversations: Sequence[list[dict]], decoding: Decoding = Decoding(),
             batch_size: int = 32, constraint_for_batch: Callable[[list[int]], Constraint | None] | None = None,
             share_prefix: bool = True, fast_forward: bool = True, progress: bool | None = None,
             desc: str = "generate", drafts: Sequence[list[int]] | None = None,
             copies: Sequence[CopyIndex] | None = None, memory: ReplyMemory | None = None) -> list[Generation]:
    """One reply per conversation, in input order.

    ``constraint_for_batch`` is called with the input indices of each batch (in row order) and
    returns that batch's constraint, or None. ``fast_forward=False`` feeds forced tokens one
    step at a time (the reference that scripts/check_fast_forward.py compares with).
    ``drafts``: per conversation, the reply it is expected to be (token ids), or []. Greedy decoding
    then feeds the rest of a draft with the next step and keeps the part the model would have chosen
    itself (speculative decoding; the output is the greedy output, with fewer forward passes).
    ``copies``: per conversation, the token sequences its reply may copy (a ``CopyIndex``), drafted where
    ``drafts`` propose nothing, at most ``COPY_DRAFT`` tokens at a time; ``memory``, where one is given
    (the copies' fallback), receives each reply as its batch ends.
    """
    if not conversations:
        return []
    if batch_size < 1:
        raise ValueError(f"batch_size must be >= 1, got {batch_size}")
    rows = render(tokenizer, conversations)
    n_prefix, prefix = _prefix_for(model, rows, share_prefix)
    generator = torch.Generator().manual_seed(decoding.seed) if decoding.temperature > 0 else None
    order = sorted(range(len(rows)), key=lambda i: -len(rows[i]))
    results: list[Generation | None] = [None] * len(rows)
    bar = _progress(len(rows), desc, progress)
    try:
        for start in range(0, len(order), batch_size):
            idx = order[start:start + batch_size]
            constraint = constraint_for_batch(list(idx)) if constraint_for_batch is not None else None
            drafters = None if drafts is None and copies is None else \
                [chain(None if drafts is None else drafts[i], None if copies is None else copies[i]) for i in idx]
            for i, g in zip(idx, _generate_batch(model, tokenizer, [rows[i] for i in idx], n_prefix, prefix, decoding,
                                                 constraint, fast_forward, generator, drafters)):
                results[i] = g
                if memory is not None:
                    memory.add(g.tokens)
            bar.update(len(idx))
    finally:
        bar.close()
    return results  # type: ignore[return-value]


def _fit(allowed: torch.Tensor, vocab: int) -> torch.Tensor:
    """A constraint's mask cut or padded to the logits' width (tokens beyond the tokenizer's vocabulary: never)."""
    if allowed.shape[-1] < vocab:
        allowed = torch.nn.functional.pad(allowed, (0, vocab - allowed.shape[-1]), value=False)
    return allowed[..., :vocab]


def _generate_batch(model, tokenizer, prompts: list[list[int]], n_prefix: int, prefix, decoding: Decoding,
                    constraint: Constraint | None, fast_forward: bool, generator,
                    drafters: list[Drafter] | None = None) -> list[Generation]:
    from transformers import DynamicCache

    device = next(model.parameters()).device
    eos = tokenizer.eos_token_id
    pad = tokenizer.pad_token_id if tokenizer.pad_token_id is not None else eos
    batch = len(prompts)
    tails = [p[n_prefix:] for p in prompts]
    width = max(len(t) for t in tails)
    ids = torch.full((batch, width), pad, dtype=torch.long)
    mask = torch.zeros((batch, n_prefix + width), dtype=torch.long)
    mask[:, :n_prefix] = 1
    for b, tail in enumerate(tails):
        ids[b, width - len(tail):] = torch.tensor(tail, dtype=torch.long)
        mask[b, n_prefix + width - len(tail):] = 1
    cache = DynamicCache(ddp_cache_data=[(k.expand(batch, -1, -1, -1).contiguous(), v.expand(batch, -1, -1, -1).contiguous())
                                         for k, v in prefix]) if prefix else DynamicCache()
    positions = (mask.cumsum(-1) - 1).clamp(min=0)[:, n_prefix:]
    head = _gather_head(model) if constraint is not None else None
    states = _forward(model, ids.to(device), mask.to(device), positions.to(device), cache, head=head)
    vocab = head.weight.shape[0] if head is not None else states.shape[-1]

    out_tokens: list[list[int]] = [[] for _ in range(batch)]
    out_logp: list[list[float]] = [[] for _ in range(batch)]
    out_forced: list[list[bool]] = [[] for _ in range(batch)]
    finished = [False] * batch
    live = list(range(batch))       # rows still in the cache, in cache order
    pending = {r: [] for r in live}  # tokens taken but not yet fed to the model
    proposed = {r: [] for r in live}  # draft tokens fed after the pending ones in the last step, not yet verified
    budget = decoding.max_new_tokens
    speculate = drafters is not None and decoding.temperature <= 0 and decoding.repetition_penalty == 1.0

    forced_text = constraint.forced_text if constraint is not None else None

    def propose(r: int, room: int) -> list[int]:
        """What comes next after row r's pending tokens, as far as the constraint forces its text, then as its
        drafters say (robocmd.decoding.drafts): what the next step feeds after its pending tokens, at most ``room``."""
        limit = min(budget - 1 - len(out_tokens[r]), room)
        if limit <= 0:
            return []
        forced = forced_text(r)[:limit] if forced_text is not None else []
        return forced + drafters[r].continuation(out_tokens[r] + forced, limit - len(forced))

    def take(r: int, token: int, lp: float, single: bool) -> list[int]:
        """Record row r's chosen token and the tokens the constraint then forces; returns them."""
        new = [token]
        if constraint is not None and token != eos:
            new += constraint.advance(r, token, fast_forward)
        new = new[:budget - len(out_tokens[r])]
        out_tokens[r] += new
        out_logp[r] += [lp] + [0.0] * (len(new) - 1)
        out_forced[r] += [single] + [True] * (len(new) - 1)
        finished[r] = eos in new
        return new

    def choose_one(r: int, p: int, j: int) -> tuple[int, float, bool]:
        """Row r's greedy choice at position j of cache row p under the constraint (the draft walk)."""
        allowed = _fit(constraint.allowed([r]).to(device), vocab) if constraint is not None else None
        tokens, logps = _choose(_scores(states, [(p, j)], allowed, head), decoding, generator)
        return tokens.item(), logps.item(), allowed is not None and allowed.sum().item() == 1

    while live:
        # rows that fed everything they took choose their next token from the logits after their last
        # pending token; a row that also fed draft tokens then walks on through them while they agree
        ready = [p for p, r in enumerate(live) if not pending[r]]
        rows = [live[p] for p in ready]
        firsts = []
        if rows:
            allowed = _fit(constraint.allowed(rows).to(device), vocab) if constraint is not None else None
            scores = _scores(states, [(p, states.shape[1] - 1 - len(proposed[live[p]])) for p in ready], allowed, head)
            if decoding.repetition_penalty != 1.0:  # a masked -inf stays -inf
                scores = _penalize(scores, [prompts[r] + out_tokens[r] for r in rows], decoding.repetition_penalty)
            tokens, logps = _choose(scores, decoding, generator)
            singles = (allowed.sum(-1) == 1).tolist() if allowed is not None else [False] * len(rows)
            firsts = list(zip(tokens.tolist(), logps.tolist(), singles))
        for (p, r), first in zip(zip(ready, rows), firsts):
            draft = proposed[r]
            made = take(r, *first)
            # draft[:i] matched what was chosen: their cache entries are right, the logits after them are used
            while (draft and not finished[r] and len(out_tokens[r]) < budget and len(made) <= len(draft)
                   and made == draft[:len(made)]):
                made += take(r, *choose_one(r, p, states.shape[1] - 1 - len(draft) + len(made)))
            agree = _common_prefix([made, draft]) if draft else 0
            if len(draft) > agree:  # the draft tokens after the first disagreement were never said: hide them
                mask[p, mask.shape[1] - (len(draft) - agree):] = 0
            pending[r], proposed[r] = made[agree:], []
        keep = [p for p, r in enumerate(live) if not finished[r] and len(out_tokens[r]) < budget]
        if not keep:
            break
        if len(keep) < len(live):
            cache.batch_select_indices(torch.tensor(keep, device=device))
            mask = mask[keep]
            live = [live[p] for p in keep]
        # this step's tokens, padded on the left: every row's last fed token is in the last column
        step = _step_width([len(pending[r]) for r in live])
        if speculate:  # a row feeds the rest of its draft after its pending tokens, to be checked next step
            room = SPECULATION_POSITIONS // len(live)
            for r in live:
                if len(pending[r]) <= step:
                    proposed[r] = propose(r, room - len(pending[r]))
            step = max([step] + [len(pending[r]) + len(proposed[r]) for r in live if proposed[r]])
        ids = torch.full((len(live), step), pad, dtype=torch.long)
        grow = torch.zeros((len(live), step), dtype=torch.long)
        for b, r in enumerate(live):
            fed, pending[r] = pending[r][:step], pending[r][step:]
            fed += proposed[r]
            if fed:
                ids[b, step - len(fed):] = torch.tensor(fed, dtype=torch.long)
                grow[b, step - len(fed):] = 1
        mask = torch.cat([mask, grow], dim=1)
        positions = (mask.cumsum(-1) - 1).clamp(min=0)[:, -step:]
        width = 1 + max(len(proposed[r]) for r in live)
        states = _forward(model, ids.to(device), mask.to(device), positions.to(device), cache, keep=width, head=head)

    results = []
    for r in range(batch):
        tokens = out_tokens[r]
        text = tokenizer.decode(tokens, skip_special_tokens=True).strip()
        results.append(Generation(text, len(tokens), finished[r], tuple(tokens), tuple(out_logp[r]), tuple(out_forced[r])))
    return results
