"""LoRA SFT on a tiny random Llama: what trains, what is masked, what is saved, what survives a crash."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import torch
from fixtures.tiny_llama import build_tiny_model_dir
from trl import SFTTrainer

from robocmd.corpus.huric import gold_command
from robocmd.llm.models import load_model
from robocmd.llm.prompts import chat_messages, target_text
from robocmd.llm.training import TrainConfig, build_trainer, completion_loss, epoch_plan, train


def record(sentence, frame, element, text):
    return {"sentence": sentence, "frames": [{"frame": frame, "elements": [{"type": element, "text": text}]}]}


RECORDS = [record("go to the kitchen", "Motion", "Goal", "to the kitchen"),
           record("take the book", "Taking", "Theme", "the book"),
           record("bring the cup", "Bringing", "Theme", "the cup"),
           record("move to the table", "Motion", "Goal", "to the table")]


@pytest.fixture(scope="module")
def tiny_dir(tmp_path_factory) -> Path:
    texts = [r["sentence"] for r in RECORDS] + [target_text(gold_command(r)) for r in RECORDS]
    return build_tiny_model_dir(tmp_path_factory.mktemp("tiny") / "model", texts)


def config(tiny_dir, **kw) -> TrainConfig:
    base = dict(base_model=str(tiny_dir), max_steps=3, batch_size=2, learning_rate=1e-2, lora_r=4, lora_alpha=8,
                lora_dropout=0.0, precision="fp32", threads=1, save_steps=2, logging_steps=1, warmup=0)
    return TrainConfig(**{**base, **kw})


def test_from_params_nests_lora_and_rejects_unknown_keys():
    c = TrainConfig.from_params({"lora": {"r": 4, "target_modules": ["q_proj"]}, "epochs": 2})
    assert (c.lora_r, c.target_modules, c.epochs) == (4, ["q_proj"], 2.0)
    with pytest.raises(ValueError, match="unknown train params"):
        TrainConfig.from_params({"learning_rte": 1e-3})


def test_labels_cover_only_the_assistant_reply(tiny_dir, tmp_path):
    trainer = build_trainer(config(tiny_dir), RECORDS, tmp_path / "ckpt")
    tokenizer = trainer.processing_class
    example = trainer.train_dataset[0]
    ids, labels = example["input_ids"], example["labels"]
    start = next(i for i, label in enumerate(labels) if label != -100)
    first = next(r for r in RECORDS if r["sentence"] in tokenizer.decode(ids[:start]))  # the plan's first example
    prompt = tokenizer.apply_chat_template(chat_messages(first["sentence"]), add_generation_prompt=True,
                                           tokenize=False)
    # the tokens before the first label are exactly the inference prompt, and none of them is trained on
    assert tokenizer.decode(ids[:start]) == prompt
    assert all(label == -100 for label in labels[:start]) and all(label != -100 for label in labels[start:])
    reply = tokenizer.decode(ids[start:])
    assert reply.startswith(target_text(gold_command(first)) + "<|im_end|>")
    batch = trainer.data_collator([example])
    assert (batch["labels"][0][:start] == -100).all() and (batch["labels"][0][start:len(ids)] != -100).all()


def test_train_changes_adapter_not_base_and_reloads_identically(tiny_dir, tmp_path):
    out = tmp_path / "adapters" / "tiny"
    result = train(config(tiny_dir), RECORDS, out)
    assert {"adapter_config.json", "adapter_model.safetensors"} <= {p.name for p in out.iterdir()}
    assert not (out / "model.safetensors").exists()                       # adapter only
    assert not list(out.parent.glob(".tiny.*"))                          # temp dir and checkpoints cleaned
    assert result["metrics"]["steps"] == 3 and len(result["history"]) == 3
    assert result["run"]["tokens_per_s"] > 0 and result["run"]["matmul_reference_gflops"] > 0
    assert result["metrics"]["precision_used"] == "fp32" and "train_time_s" not in result["metrics"]   # timings: run only

    base, _ = load_model(tiny_dir)
    tuned, tokenizer = load_model(tiny_dir, adapter=out)
    lora_b = {n: p for n, p in tuned.named_parameters() if "lora_B" in n}
    assert lora_b and any(p.abs().sum() > 0 for p in lora_b.values())  # LoRA B starts at zero: it moved
    base_state = base.state_dict()
    for name, p in tuned.get_base_model().named_parameters():
        if "lora_" not in name:
            key = name.replace("base_layer.", "")
            assert torch.equal(p, base_state[key]), name                 # base weights untouched
    ids = torch.tensor([[5, 6, 7, 8, 9]])
    again, _ = load_model(tiny_dir, adapter=out)
    with torch.no_grad():
        assert torch.equal(tuned(ids).logits, again(ids).logits)
        assert not torch.equal(tuned(ids).logits, base(ids).logits)


def test_interrupted_run_leaves_no_adapter_and_resumes(tiny_dir, tmp_path, monkeypatch):
    from transformers import Trainer

    out = tmp_path / "adapters" / "tiny"
    real_step = Trainer.training_step
    calls = {"n": 0}

    def crash_after_two(self, *a, **kw):
        calls["n"] += 1
        if calls["n"] > 2:
            raise KeyboardInterrupt
        return real_step(self, *a, **kw)

    monkeypatch.setattr(Trainer, "training_step", crash_after_two)
    with pytest.raises(KeyboardInterrupt):
        train(config(tiny_dir, max_steps=4), RECORDS, out)
    assert not out.exists()
    checkpoints = out.with_name(".tiny.checkpoints")
    assert (checkpoints / "checkpoint-2").is_dir()
    monkeypatch.setattr(Trainer, "training_step", real_step)
    result = train(config(tiny_dir, max_steps=4, resume=True), RECORDS, out)
    assert result["metrics"]["resumed"] and result["metrics"]["steps"] == 4
    assert [row["step"] for row in result["history"]] == [3, 4]     # steps 1-2 were not redone
    assert json.loads((out / "train_config.json").read_text())["resume"] is True


def test_4bit_without_cuda_fails_clearly(tiny_dir, tmp_path):
    if torch.cuda.is_available():
        pytest.skip("CUDA present")
    with pytest.raises(RuntimeError, match="need a CUDA GPU"):
        build_trainer(config(tiny_dir, quantize_4bit=True), RECORDS, tmp_path / "ckpt")


NONCOMMANDS = [{"sentence": f"hello number {i}", "frames": []} for i in range(6)]


def test_epoch_plan_repeats_every_command_and_draws_fresh_noncommands():
    records = RECORDS + NONCOMMANDS
    plan = epoch_plan(records, 3, 2, seed=7)
    assert len(plan) == 3 * (4 + 2)
    blocks = [plan[i:i + 6] for i in range(0, 18, 6)]
    for block in blocks:   # each epoch: every command once, and 2 of the 6 non-commands
        assert sorted(r["sentence"] for r in block if r["frames"]) == sorted(r["sentence"] for r in RECORDS)
        assert sum(1 for r in block if not r["frames"]) == 2
    drawn = [frozenset(r["sentence"] for r in block if not r["frames"]) for block in blocks]
    assert len(set(drawn)) > 1                                           # a fresh sample each epoch
    assert plan == epoch_plan(records, 3, 2, seed=7) != epoch_plan(records, 3, 2, seed=8)
    assert len(epoch_plan(records, 1.5, None, seed=7)) == 10 + 5        # half of the second shuffled block
    with pytest.raises(ValueError, match="epochs"):
        epoch_plan(records, 0, None, seed=7)


def test_padding_free_batches_give_the_padded_loss(tiny_dir, tmp_path):
    # One row of examples end to end, each attending only to itself, must score exactly as padded rows do:
    # a leak across examples would change the loss of every example after the first.
    # Our completion loss (LM head on the reply positions only) must equal TRL's own, in both layouts.
    records = RECORDS + NONCOMMANDS[:2]
    losses = {}
    for padding_free in (False, True):
        trainer = build_trainer(config(tiny_dir, padding_free=padding_free, epochs=1), records, tmp_path / "ckpt")
        batch = trainer.data_collator([trainer.train_dataset[i] for i in range(len(records))])
        assert ("attention_mask" in batch) != padding_free
        trainer.model.eval()
        with torch.no_grad():
            losses["trl", padding_free] = float(SFTTrainer.compute_loss(trainer, trainer.model, dict(batch)))
            losses["ours", padding_free] = float(completion_loss(trainer.model, dict(batch)))
    assert max(losses.values()) - min(losses.values()) <= 1e-5 * max(losses.values()), losses


def test_adapter_config_lists_target_modules_in_sorted_order(tmp_path):
    """PEFT writes target_modules in a set's order, which changes from process to process: sorted, the same weights
    give the same adapter_config.json, so the same DVC hash. A config that names them by a regex is left alone."""
    from robocmd.llm.training import sort_target_modules

    (tmp_path / "adapter_config.json").write_text(json.dumps({"r": 8, "target_modules": ["v_proj", "k_proj", "q_proj"]}))
    sort_target_modules(tmp_path)
    text = (tmp_path / "adapter_config.json").read_text()
    assert json.loads(text)["target_modules"] == ["k_proj", "q_proj", "v_proj"]
    assert text == json.dumps({"r": 8, "target_modules": ["k_proj", "q_proj", "v_proj"]}, indent=2, sort_keys=True)
    (tmp_path / "adapter_config.json").write_text(json.dumps({"target_modules": ".*proj"}))
    sort_target_modules(tmp_path)
    assert json.loads((tmp_path / "adapter_config.json").read_text()) == {"target_modules": ".*proj"}
