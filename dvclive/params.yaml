output_dir: models/adapters/.smollm2-lora.checkpoints
per_device_train_batch_size: 8
num_train_epochs: 1
max_steps: -1
learning_rate: 0.001
lr_scheduler_type: cosine
lr_scheduler_kwargs:
warmup_steps: 0.05
optim: adamw_torch
optim_args:
weight_decay: 0.0
adam_beta1: 0.9
adam_beta2: 0.999
adam_epsilon: 1e-08
optim_target_modules:
gradient_accumulation_steps: 1
average_tokens_across_devices: true
max_grad_norm: 1.0
label_smoothing_factor: 0.0
bf16: false
fp16: false
bf16_full_eval: false
fp16_full_eval: false
tf32:
activation_checkpointing: false
activation_checkpointing_kwargs:
gradient_checkpointing: false
gradient_checkpointing_kwargs:
torch_compile: false
torch_compile_backend:
torch_compile_mode:
use_liger_kernel: false
liger_kernel_config:
use_cache: false
neftune_noise_alpha:
torch_empty_cache_steps:
auto_find_batch_size: false
logging_strategy: steps
logging_steps: 1
logging_first_step: true
log_on_each_node: true
logging_nan_inf_filter: true
include_num_input_tokens_seen: no
log_level: passive
log_level_replica: warning
disable_tqdm: false
report_to: []
run_name:
project: huggingface
trackio_space_id:
trackio_bucket_id:
trackio_static_space_id:
eval_strategy: no
eval_steps:
eval_delay: 0
per_device_eval_batch_size: 8
prediction_loss_only: false
eval_on_start: false
eval_do_concat_batches: true
eval_use_gather_object: false
eval_accumulation_steps:
include_for_metrics: []
batch_eval_metrics: false
save_only_model: false
save_strategy: steps
save_steps: 50
save_on_each_node: false
save_total_limit: 1
enable_jit_checkpoint: false
push_to_hub: false
hub_token: <HUB_TOKEN>
hub_private_repo:
hub_model_id:
hub_strategy: every_save
hub_always_push: false
hub_revision:
load_best_model_at_end: false
metric_for_best_model:
greater_is_better:
ignore_data_skip: false
restore_callback_states_from_checkpoint: false
full_determinism: false
seed: 42
data_seed: 42
use_cpu: true
accelerator_config:
  split_batches: false
  dispatch_batches:
  even_batches: true
  use_seedable_sampler: true
  non_blocking: false
  gradient_accumulation_kwargs:
parallelism_config:
dataloader_drop_last: false
dataloader_num_workers: 0
dataloader_pin_memory: false
dataloader_persistent_workers: false
dataloader_prefetch_factor:
dataloader_multiprocessing_context:
dataloader_in_order: true
remove_unused_columns: true
label_names:
train_sampling_strategy: sequential
length_column_name: length
ddp_find_unused_parameters:
ddp_bucket_cap_mb:
ddp_broadcast_buffers:
ddp_static_graph:
ddp_backend:
ddp_timeout: 1800
fsdp:
fsdp_config:
deepspeed:
debug: []
skip_memory_metrics: true
do_train: false
do_eval: false
do_predict: false
resume_from_checkpoint:
local_rank: -1
model_init_kwargs:
trust_remote_code: false
router_aux_loss_coef:
chat_template_path:
dataset_text_field: text
dataset_kwargs:
dataset_num_proc:
eos_token: <EOS_TOKEN>
max_length: 256
truncation_mode: keep_start
shuffle_dataset: false
packing: false
packing_strategy: bfd
padding_free: true
pad_to_multiple_of:
eval_packing:
completion_only_loss: true
assistant_only_loss: false
loss_type: nll
activation_offloading: false
pad_token: <PAD_TOKEN>
