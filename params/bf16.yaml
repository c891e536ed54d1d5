# Profile: bf16, for speed on a CPU with native bf16 (AVX512-BF16 or AMX) or a GPU. Not the default: bf16 rounds
# differently from fp32, so its adapter and replies are not the committed ones (issue 31: on an AVX512-BF16 CPU it
# moved 3-4 of 66 test commands for every LLM method and gave finetuned 4 invalid replies; the default fp32 run on
# that CPU matched the committed figures command for command). On a CPU without native bf16 it runs as fp32
# (emulated bf16 is 10-25x slower), and metrics/details/train.json records precision_used: fp32.
# A profile is a file of overrides of params.yaml (robocmd.config checks every key exists there). Use:
#   python -m robocmd.config exp-run params/bf16.yaml      # dvc exp run -S train.precision=bf16 -S ...dtype=bfloat16
train:
  precision: bf16
infer:
  zero_shot: {dtype: bfloat16}
  finetuned: {dtype: bfloat16}
  hybrid: {dtype: bfloat16}
  constrained: {dtype: bfloat16}
  guided: {dtype: bfloat16}
