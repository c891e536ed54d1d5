"""The GPU path in one short run (at most ~8 min on one GPU): for the day a GPU is lent.

On the embedded model (models/base; if it cannot travel, a random model of its config: memory and speed
depend on the shapes, not the values), on CUDA:
1. LoRA training in bf16 through robocmd.llm.training (the train stage's code), ``--steps`` steps on the real
   training commands: loss per step, tokens/s, peak VRAM against scripts/estimate_vram.py for the same settings;
2. the 4-bit path (QLoRA: NF4 + paged 8-bit AdamW, needs bitsandbytes): the same, its peak against the estimate;
3. constrained and guided decoding on CUDA with the adapter of step 1 (``device: cuda``): dev commands parsed,
   how many got frames, commands/s.
Prints one JSON object per part and writes them all to ``--out`` (for the device tool: $OUT/gpu_check.json).

    python scripts/gpu_check.py --steps 20 --out "$OUT/gpu_check.json"
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

import torch  # noqa: E402

from robocmd import config as params_config  # noqa: E402
from robocmd.corpus.jsonl import read_jsonl  # noqa: E402
from robocmd.options import train_config  # noqa: E402

TRAIN_FILES = ("data/split/train.jsonl", "data/split/noncommands_train.jsonl")


def base_model(out: Path) -> Path:
    """models/base when it is there, else a random model of its config.json (no weights travel)."""
    base = ROOT / "models/base"
    if (base / "model.safetensors").is_file():
        return base
    from transformers import AutoConfig, AutoModelForCausalLM, AutoTokenizer

    cfg = AutoConfig.from_pretrained(base)
    model = AutoModelForCausalLM.from_config(cfg).to(torch.bfloat16)
    model.save_pretrained(out)
    AutoTokenizer.from_pretrained(base).save_pretrained(out)
    return out


def train_part(name: str, base: Path, overrides: dict, steps: int, records: list[dict], out: Path) -> dict:
    from estimate_vram import estimate

    from robocmd.llm.training import train

    params = params_config.load()
    config = replace(train_config(params, base_model=str(base)), max_steps=steps, save_steps=10**6, **overrides)
    torch.cuda.reset_peak_memory_stats()
    start = time.perf_counter()
    result = train(config, records, out)
    seconds = time.perf_counter() - start
    cfg = json.loads((base / "config.json").read_text())
    train_params = {**params["train"], **{k: v for k, v in overrides.items() if not k.startswith("lora_")}}
    expected = sum(estimate(cfg, train_params).values())
    peak = torch.cuda.max_memory_allocated()
    return {"part": name, "steps": result["metrics"]["steps"], "losses": [r["loss"] for r in result["history"]],
            "seconds": round(seconds, 1), "tokens_per_s": result["run"]["tokens_per_s"],
            "peak_vram_gib": round(peak / 2**30, 3), "estimated_gib": round(expected / 2**30, 3),
            "peak_over_estimate": round(peak / expected, 3), "precision_used": result["metrics"]["precision_used"]}


def decode_part(method: str, base: Path, adapter: Path, sentences: list[str]) -> dict:
    from robocmd.parser import CommandParser

    options = {"base_model": str(base), "adapter": str(adapter), "device": "cuda", "dtype": "bfloat16",
               "progress": False}
    if method == "guided":
        options["lexicon"] = str(ROOT / "data/lexicon.json")
    parser = CommandParser(method, **options)
    start = time.perf_counter()
    results = parser.predict_many(sentences)
    seconds = time.perf_counter() - start
    acted = sum(1 for r in results if r["command"]["frames"])   # every answer is valid by construction
    return {"part": f"decode {method}", "commands": len(sentences), "with_frames": acted,
            "commands_per_s": round(len(sentences) / seconds, 2)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--commands", type=int, default=59, help="dev commands decoded per method")
    ap.add_argument("--work", type=Path, default=Path("/tmp/robocmd-gpu-check"))
    ap.add_argument("--out", type=Path, default=Path("gpu_check.json"))
    args = ap.parse_args()
    if not torch.cuda.is_available():
        sys.exit("gpu_check: no CUDA GPU here; this script is for a GPU machine (scripts/estimate_vram.py runs anywhere)")
    args.work.mkdir(parents=True, exist_ok=True)
    base = base_model(args.work / "base")
    records = [r for name in TRAIN_FILES for r in read_jsonl(ROOT / name, required=("sentence", "frames"))]
    sentences = [r["sentence"] for r in read_jsonl(ROOT / "data/split/dev.jsonl")][:args.commands]
    parts: list[dict] = [{"part": "machine", "gpu": torch.cuda.get_device_name(0), "torch": torch.__version__,
                          "base": str(base.relative_to(ROOT) if base.is_relative_to(ROOT) else "random, models/base's config")}]
    runs = [("bf16 LoRA", {"precision": "bf16"}),
            ("4-bit QLoRA", {"precision": "bf16", "quantize_4bit": True, "optim": "paged_adamw_8bit",
                             "gradient_checkpointing": True})]
    for name, overrides in runs:
        try:
            parts.append(train_part(name, base, overrides, args.steps, records, args.work / name.replace(" ", "_")))
        except Exception as err:  # one part failing (bitsandbytes missing) must not hide the others
            parts.append({"part": name, "error": f"{type(err).__name__}: {err}"[:500]})
        print(json.dumps(parts[-1]), flush=True)
    for method in ("constrained", "guided"):
        try:
            parts.append(decode_part(method, base, args.work / "bf16_LoRA", sentences))
        except Exception as err:
            parts.append({"part": f"decode {method}", "error": f"{type(err).__name__}: {err}"[:500]})
        print(json.dumps(parts[-1]), flush=True)
    args.out.write_text(json.dumps(parts, indent=2) + "\n")
    return 0 if not any("error" in p for p in parts) else 1


if __name__ == "__main__":
    sys.exit(main())
