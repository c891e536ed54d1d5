"""Train a few QLoRA steps of a Llama-3-8B-sized model on one GPU and print the real peak VRAM.

The weights are random (the architecture comes from tests/fixtures/llama3_8b_config.json),
so no gated download is needed: memory depends on the shapes, not on the values. The run
goes through robocmd.llm.training.build_trainer with the params profile, exactly as the train
stage would, on the real training commands.

    python scripts/qlora_8b_check.py --params params/llama3-8b.yaml --steps 4
    python scripts/estimate_vram.py --params params/llama3-8b.yaml   # the estimate beside it

Needs CUDA and bitsandbytes (`pip install bitsandbytes`), ~20 GB of disk and ~20 GB of RAM
for the temporary bf16 model the 4-bit one is loaded from.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
from pathlib import Path

import torch


def main() -> None:
    from robocmd import config

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=Path("tests/fixtures/llama3_8b_config.json"))
    parser.add_argument("--params", type=Path, default=Path("params/llama3-8b.yaml"))
    parser.add_argument("--base", type=Path, default=config.PARAMS_FILE, help="the params file the profile applies to")
    parser.add_argument("--tokenizer", default=config.BASE_MODEL_DIR, help="any chat tokenizer (ids are clipped to the vocab)")
    parser.add_argument("--train", type=Path, default=Path("data/split/train.jsonl"))
    parser.add_argument("--steps", type=int, default=4)
    args = parser.parse_args()

    if not torch.cuda.is_available():
        sys.exit("qlora_8b_check: needs a CUDA GPU (torch.cuda.is_available() is False here); "
                 "run it on a machine with an NVIDIA GPU, torch built with CUDA and `pip install bitsandbytes`. "
                 "Without one, scripts/estimate_vram.py gives the expected figure.")
    try:
        import bitsandbytes  # noqa: F401
    except ImportError:
        sys.exit("qlora_8b_check: needs bitsandbytes for 4-bit NF4 and paged 8-bit AdamW: pip install bitsandbytes")

    from transformers import AutoTokenizer, LlamaConfig, LlamaForCausalLM

    from robocmd.corpus.jsonl import read_jsonl
    from robocmd.llm.training import TrainConfig, build_trainer

    cfg = {k: v for k, v in json.loads(args.config.read_text()).items() if not k.startswith("_")}
    section = config.section(config.load(args.base, profile=args.params), "train")
    workdir = Path(tempfile.mkdtemp(prefix="qlora8b-"))
    try:
        tokenizer = AutoTokenizer.from_pretrained(args.tokenizer)
        cfg["vocab_size"] = max(cfg["vocab_size"], len(tokenizer))
        config = LlamaConfig(**cfg)
        print(f"building a random {config.num_hidden_layers}-layer, hidden {config.hidden_size} model...", flush=True)
        torch.manual_seed(0)
        with torch.device("cuda"):   # fast init on the GPU, then saved to disk and freed
            model = LlamaForCausalLM(config).to(torch.bfloat16)
        model.save_pretrained(workdir / "model")
        del model
        torch.cuda.empty_cache()
        tokenizer.save_pretrained(workdir / "model")
        train_config = TrainConfig.from_params({**section, "base_model": str(workdir / "model"),
                                                "max_steps": args.steps, "save_steps": 10**6})
        trainer = build_trainer(train_config, read_jsonl(args.train), workdir / "ckpt")
        torch.cuda.reset_peak_memory_stats()
        trainer.train()
        peak = torch.cuda.max_memory_allocated()
        reserved = torch.cuda.max_memory_reserved()
        print(f"real peak VRAM: {peak / 2**30:.2f} GiB allocated, {reserved / 2**30:.2f} GiB reserved "
              f"(+ CUDA context ~0.5 GiB), {args.steps} steps of batch {train_config.batch_size} x "
              f"max {train_config.max_length} tokens on {torch.cuda.get_device_name()}")
    finally:
        shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    main()
