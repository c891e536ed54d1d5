# The pipeline, in order. Each stage names the params keys it reads, so a change reruns only what it touches.
stages:
  convert:  # HuRIC .hrc XML -> one JSON record per command, with its gold command
    cmd: python stages/convert.py
    params: [convert.huric_dir]
    # the corpus folder is not a DVC dep: $HURIC_DIR may point elsewhere; after changing the corpus, `dvc repro -f convert`
    deps: [stages/convert.py, robocmd/huric.py, robocmd/command.py, grammars/actions.yaml, grammars/command.lark]
    outs: [data/huric.jsonl]
    metrics: [metrics/corpus.json: {cache: false}]

  split:  # seeded 90/10 split (and optional k folds)
    cmd: python stages/split.py
    params: [base.seed, split.test_size, split.folds, split.max_commands]
    deps: [stages/split.py, robocmd/splitting.py, data/huric.jsonl]
    outs: [data/split]

  lexicon:  # the grammar NLU's lexicon (verbs -> frames, phrase shapes -> elements), from the training split only
    cmd: python stages/lexicon.py
    params: [lexicon.train, lexicon.output]
    deps: [stages/lexicon.py, robocmd/lexicon.py, "${lexicon.train}"]
    outs: ["${lexicon.output}"]

  base_model:  # base.model (embedded GGUF, hub id or local dir) -> a plain safetensors model directory
    cmd: python stages/base_model.py --out models/base
    params: [base.model]
    deps: [stages/base_model.py, robocmd/models.py]
    outs: [models/base]

  train:  # LoRA SFT with TRL: only the adapter is written
    cmd: >-
      python stages/train.py --train data/split/train.jsonl --base models/base
      --out models/adapters/${train.name} --metrics metrics/train.json --plot plots/train_loss.tsv
    params: [base.seed, train]
    deps: [stages/train.py, robocmd/training.py, robocmd/prompts.py, robocmd/models.py, robocmd/command.py,
           data/split/train.jsonl, models/base]
    outs: ["models/adapters/${train.name}"]
    metrics: [metrics/train.json: {cache: false}]
    plots:
      - plots/train_loss.tsv: {cache: false, x: step, y: loss, title: training loss}

  infer_grammar_nlu:  # method grammar_nlu: Lark Earley grammar over the sentence -> frames
    cmd: python stages/infer.py grammar_nlu
    params: [infer.grammar_nlu]
    deps: [stages/infer.py, robocmd/parser.py, robocmd/nlu.py, robocmd/lexicon.py, robocmd/command.py,
           grammars/nlu.lark, grammars/actions.yaml, "${infer.grammar_nlu.lexicon}", data/split/test.jsonl]
    outs: [data/predictions/grammar_nlu.jsonl]

  infer_zero_shot:  # method zero_shot: the base instruct model with the shared two-role prompt
    cmd: python stages/infer.py zero_shot
    params: [infer.zero_shot]
    deps: [stages/infer.py, robocmd/parser.py, robocmd/llm.py, robocmd/generate.py, robocmd/canonicalize.py,
           robocmd/prompts.py, robocmd/models.py, robocmd/command.py, grammars/command.lark, grammars/actions.yaml,
           models/base, data/split/test.jsonl]
    outs: [data/predictions/zero_shot.jsonl]

  infer_finetuned:  # method finetuned: base + adapter; the raw reply parsed and validated, nothing more
    cmd: python stages/infer.py finetuned adapter=models/adapters/${train.name}
    params: [infer.finetuned]
    deps: [stages/infer.py, robocmd/parser.py, robocmd/llm.py, robocmd/generate.py, robocmd/canonicalize.py,
           robocmd/prompts.py, robocmd/models.py, robocmd/command.py, grammars/command.lark, grammars/actions.yaml,
           models/base, data/split/test.jsonl, "models/adapters/${train.name}"]
    outs: [data/predictions/finetuned.jsonl]

  infer_hybrid:  # method hybrid: finetuned -> canonicalizer -> grammar validation -> feedback re-prompts
    cmd: python stages/infer.py hybrid adapter=models/adapters/${train.name}
    params: [infer.hybrid]
    deps: [stages/infer.py, robocmd/parser.py, robocmd/llm.py, robocmd/generate.py, robocmd/canonicalize.py,
           robocmd/prompts.py, robocmd/models.py, robocmd/command.py, grammars/command.lark, grammars/actions.yaml,
           models/base, data/split/test.jsonl, robocmd/constrained.py, "models/adapters/${train.name}"]
    outs: [data/predictions/hybrid.jsonl]

  infer_constrained:  # method constrained: token-level grammar; valid by construction, values are spans of the command
    cmd: python stages/infer.py constrained adapter=models/adapters/${train.name}
    params: [infer.constrained]
    deps: [stages/infer.py, robocmd/parser.py, robocmd/constrained.py, robocmd/prompts.py, robocmd/models.py,
           robocmd/command.py, grammars/command.lark, grammars/actions.yaml, models/base, data/split/test.jsonl,
           "models/adapters/${train.name}"]
    outs: [data/predictions/constrained.jsonl]

  evaluate:  # exact match, JSON similarity, success rate per method; plots across methods
    cmd: python stages/evaluate.py
    params: [evaluate.methods]
    deps: [stages/evaluate.py, robocmd/metrics.py, robocmd/evaluation.py, robocmd/plots.py, data/split/test.jsonl,
           data/predictions/grammar_nlu.jsonl, data/predictions/zero_shot.jsonl, data/predictions/finetuned.jsonl,
           data/predictions/hybrid.jsonl, data/predictions/constrained.jsonl]
    outs: [data/scores]
    metrics:
      - metrics/grammar_nlu.json: {cache: false}
      - metrics/zero_shot.json: {cache: false}
      - metrics/finetuned.json: {cache: false}
      - metrics/hybrid.json: {cache: false}
      - metrics/constrained.json: {cache: false}
    plots:
      - plots/similarity.png: {cache: false}
      - plots/outcomes.png: {cache: false}
      - plots/outcomes.csv: {cache: false}
      - plots/similarity.csv: {cache: false, x: share_of_commands, title: JSON similarity per command (sorted),
                               y_label: similarity, x_label: share of test commands}
