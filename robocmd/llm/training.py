"""LoRA fine-tuning with TRL SFT: sentence -> canonical command text, loss on the reply only.

Each training example is a conversational prompt-completion pair: the prompt is
``prompts.chat_messages(sentence)`` (the same turns inference sends), the completion the
assistant turn ``prompts.target_text(gold_command(record))``. TRL masks the prompt in the
labels from that form alone (SmolLM2's chat template has no generation markers, so
``assistant_only_loss`` cannot be used).

The default precision is fp32, the one that computes the same thing on every CPU: bf16 autocast on a CPU with
native bf16 moved 3-4 test commands of every LLM method against the fp32 run (issue 31), so it is a named speed
profile (params/bf16.yaml), never what a CPU's features pick. The other CPU defaults are the measured fast ones
(scripts/bench_train_cpu.py): a short system prompt (tokens per step are the cost),
no gradient checkpointing (TRL turns it on by default), no eval, no dataloader workers.
Batches are drawn at random, not grouped by length: grouping saves padding, but it fills whole
batches with the short non-commands, and the model then learns a bias for ``{"frames":[]}``
instead of telling commands from non-commands (measured: the same P(no frames) ~0.5 for every input).

On CUDA, ``quantize_4bit``, ``gradient_checkpointing`` and ``optim: paged_adamw_8bit`` make Llama-3-8B fit in 10 GB
(params/llama3-8b.yaml).

Run it through DVC (``dvc repro train``) or directly:

    PYTHONPATH=. python stages/train.py                          # the params.yaml run
    dvc exp run -S train.lora.r=8 -S train.lora.target_modules=[q_proj,k_proj,v_proj]

Example:
    >>> config = TrainConfig.from_params({"epochs": 1, "lora": {"r": 8}})
    >>> (config.epochs, config.lora_r, config.lora_alpha)
    (1.0, 8, 32)
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import random
import resource
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import torch

from robocmd.config import BASE_MODEL_DIR
from robocmd.corpus.huric import gold_command
from robocmd.files import atomic_dir
from robocmd.grounding.map_note import sampled_map_notes
from robocmd.llm.models import configure_threads, resolve_dtype
from robocmd.llm.prompts import chat_messages, target_text
from robocmd.text.normalize import normalize
from robocmd.text.wrappers import strip_wrappers

OOM_ADVICE = ("out of GPU memory. Lower, in params.yaml (train section): batch_size (raise grad_accum to keep the "
              "effective batch), max_length, lora.r; or set quantize_4bit: true, gradient_checkpointing: true, "
              "optim: paged_adamw_8bit (see params/llama3-8b.yaml)")


@dataclass
class TrainConfig:
    """Every setting of one LoRA training run (params.yaml ``train:``; ``lora:`` keys nest as ``lora_*``)."""

    base_model: str = BASE_MODEL_DIR      # materialized base model directory (stage base_model)
    # LoRA
    lora_r: int = 16                      # adapter rank; 4..64
    lora_alpha: int = 32                  # scale = alpha / r; usually 2 r
    lora_dropout: float = 0.0             # 0..0.1; 0.05 made CPU training 1.27x slower (a random mask on every LoRA input)
    target_modules: str | list[str] = "all-linear"  # "all-linear" or module names, e.g. [q_proj, k_proj, v_proj]
    # optimisation
    learning_rate: float = 1e-3           # LoRA on a 135M model: 2e-4..2e-3
    epochs: float = 3.0                   # passes over the training commands (docs/training.md, "The recipe")
    max_steps: int = -1                   # > 0 stops early (tests, benchmarks); -1: epochs decide
    batch_size: int = 8                   # commands per device step
    grad_accum: int = 1                   # steps per optimizer update (effective batch = batch_size * grad_accum)
    warmup: float = 0.05                  # linear warmup, fraction of all steps (or whole steps when >= 1)
    lr_scheduler: str = "cosine"          # transformers scheduler name: cosine, linear, constant, ...
    weight_decay: float = 0.0
    max_length: int = 256                 # tokens per example (prompt + reply); longer ones are truncated
    seed: int = 42
    # speed and memory
    precision: str = "fp32"               # "fp32" (the same figures on every CPU) or "bf16" (autocast: a speed
                                          # profile for CPUs with AVX512-BF16/AMX and for GPUs, params/bf16.yaml)
    threads: int | None = None            # CPU intra-op threads; null = one per core. On a 2-core machine shared
                                          # with other jobs, 1 thread ran 3-4x faster than 2
    group_by_length: bool = False         # True batches similar lengths (less padding), but then batches of short
                                          # non-commands only teach a bias for no frames, not how to tell them apart
    padding_free: bool = True             # a batch is one row of its examples end to end, each attending only to
                                          # itself (position ids restart per example): no pad tokens are computed
    noncommands_per_epoch: int | None = 300   # non-commands drawn afresh each epoch (seeded); None: all of them
    map_prompt: float = 0.0               # share of the examples with the map line (robocmd.grounding.map_note),
                                          # seeded; 0 = never. Inference reads it from the adapter's train_config.json
    gradient_checkpointing: bool = False  # recompute activations in backward: less memory, ~30 % slower
    quantize_4bit: bool = False           # QLoRA: NF4 base weights via bitsandbytes (CUDA only)
    optim: str = "adamw_torch"            # or "paged_adamw_8bit" (CUDA, bitsandbytes) for big models
    # faults and logging
    save_steps: int = 50                  # checkpoint every N optimizer steps (kept beside the adapter, last one only)
    resume: bool = False                  # continue from the last checkpoint of an interrupted run
    logging_steps: int = 1                # loss recorded every N steps

    @classmethod
    def from_params(cls, params: dict) -> "TrainConfig":
        """From the params.yaml ``train`` section; an unknown key is an error, not a silent default."""
        flat = {}
        for key, value in params.items():
            if key == "lora":
                flat.update({f"lora_{k}" if k != "target_modules" else k: v for k, v in value.items()})
            else:
                flat[key] = value
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(flat) - names)
        if unknown:
            raise ValueError(f"unknown train params {unknown}; known: {sorted(names)}")
        config = cls(**flat)
        config.epochs = float(config.epochs)
        if config.precision not in ("bf16", "fp32"):
            raise ValueError(f"train.precision must be bf16 or fp32, got {config.precision!r}")
        if not 0.0 <= config.map_prompt <= 1.0:
            raise ValueError(f"train.map_prompt is a share of the examples, 0 .. 1; got {config.map_prompt}")
        return config


def lora_config(config: TrainConfig):
    """The PEFT ``LoraConfig`` of a run."""
    from peft import LoraConfig

    return LoraConfig(r=config.lora_r, lora_alpha=config.lora_alpha, lora_dropout=config.lora_dropout,
                      target_modules=config.target_modules, bias="none", task_type="CAUSAL_LM")


def sft_examples(records: list[dict], map_prompt: float = 0.0, seed: int = 42) -> list[dict]:
    """Records -> TRL conversational prompt-completion examples.

    The sentence goes through ``robocmd.text.normalize`` and ``robocmd.text.wrappers.strip_wrappers``, as every
    method's input does at inference (robocmd.parser); a record with no frames (a non-command) gets the
    target ``{"frames":[]}``. Stripping drops only words HuRIC never annotates, so the target is unchanged.
    With ``map_prompt`` > 0, that share of the examples (drawn per position, seeded) gets the map line
    (robocmd.grounding.map_note.sampled_map_notes). Without ``map_prompt``, the examples are those of the runs before it, text for text.

    Example:
        >>> ex = sft_examples([{"sentence": "go to the kitchen", "frames": [{"frame": "Motion",
        ...     "elements": [{"type": "Goal", "text": "to the kitchen"}]}]}])[0]
        >>> ex["completion"][0]["content"]
        '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
        >>> sft_examples([{"sentence": "Robot, go to the kitchen, please!", "frames": []}])[0]["prompt"][-1]["content"]
        'go to the kitchen'
    """
    sentences = [" ".join(strip_wrappers(normalize(r["sentence"]).words)) for r in records]
    notes = sampled_map_notes(records, sentences, map_prompt, seed) if map_prompt > 0 else [None] * len(records)
    return [{"prompt": chat_messages(sentence, note),
             "completion": [{"role": "assistant", "content": target_text(gold_command(r))}]}
            for r, sentence, note in zip(records, sentences, notes)]


def resolved_precision(precision: str) -> str:
    """``precision`` as it runs here: bf16 becomes fp32 on a CPU without native bf16 (AVX512-BF16 or AMX).

    Inference's rule (``robocmd.llm.models.resolve_dtype``), applied to training's precision names: emulated bf16 ran 10-25x slower than fp32
    on an AVX2-only CPU (a 69 s step against 5 s), while on an AMX CPU it is 1.4x faster.
    """
    device = "cuda" if torch.cuda.is_available() else "cpu"
    return "fp32" if precision == "bf16" and resolve_dtype(torch.bfloat16, device) == torch.float32 else precision


def epoch_plan(records: list[dict], epochs: float, noncommands_per_epoch: int | None, seed: int) -> list[dict]:
    """Every training example of the run, in the order it is trained on: one shuffled block per epoch.

    Each block holds every command and, with ``noncommands_per_epoch``, a fresh seeded sample of that many
    non-commands (records without frames): the non-command set is large and its examples are easy, so
    drawing a share of them each epoch costs less than repeating all, and every one is still seen. A block
    is shuffled as a whole, so commands and non-commands stay mixed in every batch (never grouped). A
    fractional last epoch (3.5) is the first half of its shuffled block.

    Example:
        >>> recs = [{"frames": [1]}, {"frames": [2]}, {"frames": []}, {"frames": []}]
        >>> plan = epoch_plan(recs, 2, 1, seed=0)
        >>> (len(plan), sum(1 for r in plan if r["frames"]))
        (6, 4)
    """
    if epochs <= 0:
        raise ValueError(f"train.epochs must be > 0, got {epochs}")
    commands = [r for r in records if r.get("frames")]
    noncommands = [r for r in records if not r.get("frames")]
    per_epoch = len(noncommands) if noncommands_per_epoch is None else min(noncommands_per_epoch, len(noncommands))
    plan: list[dict] = []
    for epoch in range(math.ceil(epochs)):
        rng = random.Random(f"{seed}/epoch/{epoch}")
        block = commands + rng.sample(noncommands, per_epoch)
        rng.shuffle(block)
        share = min(1.0, epochs - epoch)
        plan.extend(block[:round(len(block) * share)])
    return plan


def _checkpoint_dir(out_dir: Path) -> Path:
    # Beside the adapter, not in it: DVC tracks out_dir only, and `dvc repro` deletes it before a run.
    return out_dir.with_name(f".{out_dir.name}.checkpoints")


class _History:
    """A TrainerCallback collecting the logged loss per step (built lazily: transformers imports late)."""

    def __new__(cls):
        from transformers import TrainerCallback

        class History(TrainerCallback):
            def __init__(self):
                self.rows: list[dict] = []

            def on_log(self, args, state, control, logs=None, **kwargs):
                if logs and "loss" in logs:
                    self.rows.append({"step": state.global_step, "epoch": round(state.epoch or 0.0, 4),
                                      "loss": round(float(logs["loss"]), 5),
                                      "learning_rate": float(logs.get("learning_rate", 0.0))})

        return History()


def completion_loss(model, inputs: dict, num_items_in_batch=None) -> torch.Tensor:
    """Mean cross-entropy of the reply tokens, with the LM head applied to those positions only.

    The 49,152-word LM head is a fifth of the model's multiply-adds per token, and the prompt (system turn,
    user turn) is 60 % of a training example's tokens, none of them trained on: the logits of just the
    positions whose next token has a label cut the head's cost by that share. TRL's own fused head does the
    same on a GPU, but its torch fallback on a CPU makes ~20 passes over every (token, vocabulary) tile
    (entropy, top-1 and the like, for its logs): half of a training step here.
    """
    inputs = dict(inputs)
    labels = inputs.pop("labels")
    targets = labels[:, 1:]
    positions = (targets != -100).any(0).nonzero().flatten()   # positions whose next token is trained on, any row
    logits = model(**inputs, use_cache=False, logits_to_keep=positions).logits
    picked = targets[:, positions]
    total = torch.nn.functional.cross_entropy(logits.float().flatten(0, 1), picked.flatten(), ignore_index=-100,
                                              reduction="sum")
    count = (picked != -100).sum() if num_items_in_batch is None else num_items_in_batch
    return total / torch.as_tensor(count, device=total.device).clamp(min=1)


def _completion_loss_trainer():
    """SFTTrainer with ``completion_loss`` (built lazily: TRL imports late)."""
    from trl import SFTTrainer

    class CompletionLossTrainer(SFTTrainer):
        def compute_loss(self, model, inputs, return_outputs=False, num_items_in_batch=None):
            if return_outputs or not model.training:   # evaluation and logits for metrics: TRL's own path
                return super().compute_loss(model, inputs, return_outputs, num_items_in_batch)
            mask = inputs.get("attention_mask")
            self._total_train_tokens += int(mask.sum() if mask is not None else inputs["input_ids"].numel())
            self._metrics["train"]["num_tokens"] = [self._total_train_tokens]
            loss = completion_loss(model, inputs, num_items_in_batch)
            if self.args.average_tokens_across_devices and num_items_in_batch is not None:
                # num_items_in_batch counts every process's reply tokens, and DDP averages the gradients over the
                # processes: scaled back by their number, the loss and its gradient are the one-process ones
                # (Trainer.compute_loss does the same; with one process this multiplies by 1)
                loss = loss * self.accelerator.num_processes
            return loss

    return CompletionLossTrainer


def build_trainer(config: TrainConfig, train_records: list[dict], checkpoint_dir: Path, callbacks=()):
    """The ``SFTTrainer`` of a run (model loaded, LoRA attached, dataset tokenized)."""
    from datasets import Dataset
    from transformers import AutoModelForCausalLM, AutoTokenizer
    from trl import SFTConfig

    cuda = torch.cuda.is_available()
    if not cuda:
        configure_threads(config.threads)
    if (config.quantize_4bit or "paged" in config.optim or "8bit" in config.optim) and not cuda:
        raise RuntimeError("train.quantize_4bit and 8-bit/paged optimizers need a CUDA GPU with bitsandbytes; "
                           "set quantize_4bit: false and optim: adamw_torch for CPU training")
    bf16 = resolved_precision(config.precision) == "bf16"
    if bf16 and cuda and not torch.cuda.is_bf16_supported():
        raise RuntimeError("this GPU has no bf16; set train.precision: fp32")

    tokenizer = AutoTokenizer.from_pretrained(config.base_model)
    tokenizer.padding_side = "right"
    if tokenizer.pad_token is None:
        tokenizer.pad_token = tokenizer.eos_token
    load_kwargs: dict = {"dtype": torch.bfloat16 if (cuda and bf16) else torch.float32}
    if config.quantize_4bit:
        from transformers import BitsAndBytesConfig

        load_kwargs["quantization_config"] = BitsAndBytesConfig(
            load_in_4bit=True, bnb_4bit_quant_type="nf4", bnb_4bit_use_double_quant=True,
            bnb_4bit_compute_dtype=torch.bfloat16 if bf16 else torch.float32)
        load_kwargs["device_map"] = {"": int(os.environ.get("LOCAL_RANK", 0))}
    model = AutoModelForCausalLM.from_pretrained(config.base_model, **load_kwargs)

    plan = epoch_plan(train_records, config.epochs, config.noncommands_per_epoch, config.seed)
    args = SFTConfig(
        output_dir=str(checkpoint_dir),
        num_train_epochs=1, max_steps=config.max_steps,   # the plan holds every epoch, in its order
        per_device_train_batch_size=config.batch_size, gradient_accumulation_steps=config.grad_accum,
        learning_rate=config.learning_rate, lr_scheduler_type=config.lr_scheduler, warmup_steps=config.warmup,
        weight_decay=config.weight_decay, optim=config.optim, seed=config.seed, data_seed=config.seed,
        max_length=config.max_length, completion_only_loss=True, packing=False, padding_free=config.padding_free,
        bf16=bf16, use_cpu=not cuda,
        gradient_checkpointing=config.gradient_checkpointing,
        gradient_checkpointing_kwargs={"use_reentrant": False} if config.gradient_checkpointing else None,
        train_sampling_strategy="group_by_length" if config.group_by_length else "sequential",
        logging_steps=config.logging_steps, logging_first_step=True, report_to="none",
        save_strategy="steps", save_steps=config.save_steps, save_total_limit=1,
        eval_strategy="no", dataloader_num_workers=0, dataloader_pin_memory=cuda,
        disable_tqdm=False,
    )
    examples = sft_examples(plan, config.map_prompt, config.seed)
    return _completion_loss_trainer()(model=model, args=args, train_dataset=Dataset.from_list(examples),
                      processing_class=tokenizer, peft_config=lora_config(config), callbacks=list(callbacks))


def is_main_process() -> bool:
    """Whether this is rank 0 of an ``accelerate launch`` / ``torchrun`` run (or the only process): the one that writes."""
    return int(os.environ.get("RANK", "0")) == 0


def sort_target_modules(adapter_dir: str | Path) -> None:
    """Write the adapter config's ``target_modules`` in sorted order.

    PEFT keeps them as a set and writes the set's order, which Python's string hashing changes from one process to
    the next: the same weights got another adapter_config.json, so another DVC hash, on every run (seen: two runs,
    bit-identical weights, two hashes).
    """
    path = Path(adapter_dir) / "adapter_config.json"
    config = json.loads(path.read_text())
    if isinstance(config.get("target_modules"), list):
        config["target_modules"] = sorted(config["target_modules"])
        path.write_text(json.dumps(config, indent=2, sort_keys=True))


def train(config: TrainConfig, train_records: list[dict], out_dir: Path, callbacks=()) -> dict:
    """Train a LoRA adapter and save it (adapter only) to ``out_dir``; returns the run's figures.

    The adapter is written to a temporary sibling and renamed at the end: an interrupted
    run leaves no adapter at all. Checkpoints go to ``.<name>.checkpoints`` beside it;
    ``config.resume`` continues from the last one. Under several processes (``accelerate launch``) only rank 0
    writes. The returned dict holds ``metrics`` (what the run computed: the same on every machine of one kind,
    so tracked in git), ``run`` (where and how fast it ran: time, tokens/s, memory, threads, the CPU, and the
    share of this machine's matmul reference it reached) and ``history`` (loss per step, for the plot).
    """
    from robocmd.machine import machine_info, matmul_reference

    out_dir = Path(out_dir)
    checkpoints = _checkpoint_dir(out_dir)
    history = _History()
    trainer = build_trainer(config, train_records, checkpoints, callbacks=[history, *callbacks])
    resume = config.resume and any(checkpoints.glob("checkpoint-*"))
    if config.resume and not resume:
        print(f"train.resume is set but {checkpoints} holds no checkpoint: starting from scratch", flush=True)
    if torch.cuda.is_available():
        torch.cuda.reset_peak_memory_stats()
    start = time.perf_counter()
    try:
        result = trainer.train(resume_from_checkpoint=True if resume else None)
    except torch.cuda.OutOfMemoryError as err:
        raise RuntimeError(f"{OOM_ADVICE} ({err})".replace("\n", " ")) from None
    seconds = time.perf_counter() - start

    if trainer.is_world_process_zero():
        with atomic_dir(out_dir) as tmp:
            trainer.model.save_pretrained(tmp)   # a PeftModel: the adapter weights and config only
            sort_target_modules(tmp)
            (tmp / "train_config.json").write_text(json.dumps(dataclasses.asdict(config), indent=2) + "\n")
        shutil.rmtree(checkpoints, ignore_errors=True)

    processes = trainer.args.world_size
    tokens = int(getattr(trainer, "_total_train_tokens", 0))   # this process's share
    if processes > 1:
        tokens = int(trainer.accelerator.gather(torch.tensor([tokens])).sum())
    trainable = sum(p.numel() for p in trainer.model.parameters() if p.requires_grad)
    peak_mb = (torch.cuda.max_memory_allocated() if torch.cuda.is_available()
               else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024) / 2**20
    losses = [row["loss"] for row in history.rows]
    metrics = {
        "train_loss": round(float(result.training_loss), 5),
        "final_loss": losses[-1] if losses else None,
        "last10_loss": round(sum(losses[-10:]) / len(losses[-10:]), 5) if losses else None,
        "steps": int(result.global_step), "epochs": config.epochs, "examples": len(train_records),
        "examples_trained": len(trainer.train_dataset), "seed": config.seed,
        "precision": config.precision, "precision_used": resolved_precision(config.precision),
        "processes": processes, "trainable_params": trainable, "resumed": bool(resume),
    }
    # Trainer's FLOP count (6 x parameters x tokens) over the time, against this machine's matmul at the
    # model's shapes measured now: a speed that can be compared across CPUs, unlike seconds.
    flops_per_s = float(getattr(trainer.state, "total_flos", 0.0)) / seconds if seconds > 0 else 0.0
    reference = matmul_reference(dtype=torch.bfloat16 if metrics["precision_used"] == "bf16" else torch.float32,
                                 device="cuda" if torch.cuda.is_available() else "cpu")
    run = {
        **machine_info(), "train_time_s": round(seconds, 1), "tokens": tokens,
        "tokens_per_s": round(tokens / seconds, 1) if seconds > 0 and not resume else None,
        "achieved_gflops": round(flops_per_s / 1e9, 1), "matmul_reference_gflops": round(reference, 1),
        "share_of_reference": round(flops_per_s / 1e9 / reference, 3) if reference else None,
        "peak_memory_mb": round(peak_mb, 1),
        "peak_memory_kind": "cuda_allocated" if torch.cuda.is_available() else "cpu_max_rss",
    }
    return {"metrics": metrics, "run": run, "history": history.rows}
