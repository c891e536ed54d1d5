"""Expected peak GPU memory of a LoRA / QLoRA training run, from a model config and the train params.

    python scripts/estimate_vram.py --config tests/fixtures/llama3_8b_config.json \
        --params params/llama3-8b.yaml

Counted (bytes): base weights (4-bit NF4 + double-quantization constants for the linear
layers when quantize_4bit, embeddings and LM head kept in bf16; else 2 or 4 bytes/param);
LoRA weights in fp32 with their gradients and optimizer state (8 bytes/param for AdamW,
2 for 8-bit); activations (with gradient checkpointing: each layer's input kept, one layer
recomputed at a time; without: every layer's, ~34 h bytes/token/layer after Korthikanti et
al. 2022, SDPA attention so no s^2 term); one linear layer de-quantized to bf16 at a time;
the logits in fp32 with their gradient; the CUDA context. An estimate: check it with
scripts/qlora_8b_check.py on a real GPU.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from robocmd.config import PARAMS_FILE, load, section

GIB = 2**30
CUDA_CONTEXT = 0.5 * GIB   # CUDA/cuBLAS context and allocator slack


def linear_shapes(cfg: dict) -> dict[str, tuple[int, int]]:
    """(in, out) of each linear module of one decoder layer of a Llama-style model."""
    h, i = cfg["hidden_size"], cfg["intermediate_size"]
    head = cfg.get("head_dim") or h // cfg["num_attention_heads"]
    q, kv = cfg["num_attention_heads"] * head, cfg["num_key_value_heads"] * head
    return {"q_proj": (h, q), "k_proj": (h, kv), "v_proj": (h, kv), "o_proj": (q, h),
            "gate_proj": (h, i), "up_proj": (h, i), "down_proj": (i, h)}


def estimate(cfg: dict, train: dict) -> dict[str, float]:
    """Peak bytes by component. ``train``: the params.yaml train section.

    Example (Llama-3-8B, QLoRA r=16 on q,k,v, batch 2 x 256 tokens): about 7 GiB; see the test.
    """
    layers, h, vocab = cfg["num_hidden_layers"], cfg["hidden_size"], cfg["vocab_size"]
    shapes = linear_shapes(cfg)
    lora = train.get("lora", {})
    targets = lora.get("target_modules", "all-linear")
    targets = list(shapes) if targets == "all-linear" else list(targets)
    r = lora.get("r", 16)
    quant = train.get("quantize_4bit", False)
    bf16 = train.get("precision", "bf16") == "bf16"
    batch, seq = train.get("batch_size", 8), train.get("max_length", 256)

    linear_params = layers * sum(a * b for a, b in shapes.values())
    embed_params = vocab * h * (1 if cfg.get("tie_word_embeddings") else 2)
    weight_bytes = 2 if bf16 else 4
    if quant:   # NF4: 4 bits + 8-bit absmax per 64 + fp32 per 256 absmax blocks ~ 4.127 bits
        base = linear_params * 4.127 / 8 + embed_params * 2
    else:
        base = (linear_params + embed_params) * weight_bytes
    lora_params = layers * sum(r * (shapes[t][0] + shapes[t][1]) for t in targets)
    optim_bytes = 2 if "8bit" in train.get("optim", "adamw_torch") else 8
    lora_bytes = lora_params * (4 + 4 + optim_bytes)   # fp32 weights + grads + optimizer state

    tokens = batch * seq
    act = 2 if bf16 else 4
    per_layer_full = tokens * h * 17 * act   # 34 h bytes/token in 16-bit, SDPA (no s^2 scores)
    if train.get("gradient_checkpointing", False):
        activations = layers * tokens * h * act + per_layer_full
    else:
        activations = layers * per_layer_full
    dequant = max(a * b for a, b in shapes.values()) * 2 if quant else 0
    logits = tokens * vocab * 4 * 2           # fp32 logits and their gradient
    parts = {"base_weights": base, "lora_weights_grads_optimizer": lora_bytes, "activations": activations,
             "dequantized_layer": dequant, "logits": logits, "cuda_context": CUDA_CONTEXT}
    parts["total"] = sum(parts.values())
    parts["lora_params"] = lora_params
    return parts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=Path("tests/fixtures/llama3_8b_config.json"),
                        help="a model config.json (Hugging Face format)")
    parser.add_argument("--params", type=Path, default=Path("params/llama3-8b.yaml"),
                        help="a profile (params/*.yaml), applied to --base; or a whole params file")
    parser.add_argument("--base", type=Path, default=PARAMS_FILE, help="the params file a profile applies to")
    parser.add_argument("--batch-size", type=int)
    parser.add_argument("--max-length", type=int)
    args = parser.parse_args()
    cfg = json.loads(args.config.read_text(encoding="utf-8"))
    train = section(load(args.base, profile=args.params), "train")  # the profile over params.yaml: every value set
    if args.batch_size:
        train["batch_size"] = args.batch_size
    if args.max_length:
        train["max_length"] = args.max_length
    parts = estimate(cfg, train)
    print(f"model {args.config}, params {args.params}: batch {train.get('batch_size')} x {train.get('max_length')} "
          f"tokens, LoRA r={train.get('lora', {}).get('r')} on {train.get('lora', {}).get('target_modules')} "
          f"({parts['lora_params'] / 1e6:.1f} M params), 4-bit={train.get('quantize_4bit', False)}")
    for name, value in parts.items():
        if name not in ("total", "lora_params"):
            print(f"  {name:30} {value / GIB:6.2f} GiB")
    print(f"expected peak VRAM: {parts['total'] / GIB:.2f} GiB ({parts['total'] / 1e9:.2f} GB)")


if __name__ == "__main__":
    main()
