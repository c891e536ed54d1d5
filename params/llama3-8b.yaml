# Profile: the study's model, Meta-Llama-3-8B-Instruct, QLoRA on one 10 GB GPU.
# A profile is a file of overrides of params.yaml: every key must exist there (robocmd.config checks it).
# Use, from the project root (DVC then tracks each changed param exactly, as with `dvc exp run -S key=value`):
#   python -m robocmd.config exp-run params/llama3-8b.yaml          # dvc exp run -S base.model=... -S train.epochs=3 ...
#   python -m robocmd.config exp-args params/llama3-8b.yaml         # only print those -S arguments
# Expected peak: `python scripts/estimate_vram.py --params params/llama3-8b.yaml` (< 10 GB).
base:
  model: meta-llama/Meta-Llama-3-8B-Instruct   # gated: accept the licence on the hub, set HF_TOKEN

train:
  epochs: 3
  learning_rate: 2.0e-4
  batch_size: 2
  grad_accum: 4              # effective batch 8
  max_length: 256            # HuRIC commands + Llama 3 chat template: < 150 tokens
  precision: bf16
  quantize_4bit: true        # NF4 + double quantization (bitsandbytes)
  gradient_checkpointing: true
  optim: paged_adamw_8bit
  save_steps: 50
  lora:
    r: 16
    alpha: 32
    dropout: 0.05
    target_modules: [q_proj, k_proj, v_proj]   # the study's choice
