# The pipeline, in order. Each stage names the params keys it reads, so a change reruns only what it touches.
# Every stage's code deps are checked against what its command imports and reads (tests/test_dvc_wiring.py).
# Cross-validation is a separate pipeline, cv/dvc.yaml (`dvc repro cv/dvc.yaml`), too long for every `dvc repro`.
vars:
  - adapter: &adapter models/adapters/smollm2-lora   # the LoRA adapter of stage train; every LLM method loads it
  # The one list of methods: infer@<method> and evaluate@<method> are made from it. `option` names the loader
  # argument that receives `model`, the artefact the method loads (robocmd.parser.METHODS documents the loaders).
  - methods:
      grammar_nlu: {option: lexicon, model: data/lexicon.json}
      zero_shot: {option: base_model, model: models/base}
      finetuned: {option: adapter, model: *adapter}
      hybrid: {option: adapter, model: *adapter}
      constrained: {option: adapter, model: *adapter}
  # every method evaluated and reported: the ones above, and guided, which loads two artefacts (stage infer_guided)
  - evaluated: [grammar_nlu, zero_shot, finetuned, hybrid, constrained, guided]

stages:
  convert:  # HuRIC .hrc XML -> one JSON record per command, with its gold command
    cmd: python stages/convert.py
    params: [convert.huric_dir]
    # the corpus folder is not a DVC dep: $HURIC_DIR may point elsewhere; after changing the corpus, `dvc repro -f convert`
    # each stage's deps are the modules its script imports (tests/test_dvc_wiring.py); robocmd/__init__.py loads the
    # parser only on first use, so the data and training stages do not depend on the methods
    deps: [stages/convert.py, stages/_params.py, robocmd/corpus/huric.py, robocmd/corpus/jsonl.py,
           robocmd/__init__.py, robocmd/corpus/__init__.py, robocmd/language/__init__.py, robocmd/config.py,
           robocmd/files.py, robocmd/language/command.py, robocmd/language/semantic_map.py, grammars/actions.yaml,
           grammars/command.lark]
    outs:
      - data/huric.jsonl
      - metrics/details/corpus.json: {cache: false}   # corpus statistics: a committed file, not a metric

  split:  # seeded test split (the study's 66), dev from the rest; the non-command set into train/dev/test parts
    cmd: python stages/split.py
    params: [split]
    deps: [stages/split.py, stages/_params.py, robocmd/corpus/splitting.py, robocmd/corpus/noncommands.py,
           robocmd/corpus/wrapping.py, robocmd/corpus/jsonl.py, robocmd/__init__.py, robocmd/corpus/__init__.py,
           robocmd/text/__init__.py, robocmd/config.py, robocmd/files.py, robocmd/text/normalize.py, data/huric.jsonl,
           "${split.noncommands}"]
    outs: [data/split]

  lexicon:  # the grammar NLU's lexicon (verbs -> frames, phrase shapes -> elements), from the training split only
    cmd: python stages/lexicon.py
    params: [lexicon]
    deps: [stages/lexicon.py, stages/_params.py, robocmd/nlu/lexicon.py, robocmd/corpus/jsonl.py, robocmd/__init__.py,
           robocmd/corpus/__init__.py, robocmd/nlu/__init__.py, robocmd/text/__init__.py, robocmd/config.py,
           robocmd/files.py, robocmd/text/wrappers.py, robocmd/text/word_classes.py, robocmd/text/verb_forms.py,
           robocmd/text/normalize.py, robocmd/language/__init__.py, robocmd/language/command.py,
           robocmd/language/semantic_map.py, robocmd/grounding/__init__.py, robocmd/grounding/type_vocabulary.py,
           robocmd/grounding/words.py, grammars/actions.yaml, grammars/command.lark,
           "${lexicon.train}", "${lexicon.prior_verbs}"]
    outs: ["${lexicon.output}"]

  base_model:  # base.model (embedded GGUF, hub id or local dir) -> a plain safetensors model directory
    cmd: python stages/base_model.py
    params: [base.model]
    deps: [stages/base_model.py, stages/_params.py, robocmd/llm/models.py, robocmd/__init__.py,
           robocmd/llm/__init__.py, robocmd/config.py, robocmd/files.py]
    outs: [models/base]

  train:  # LoRA SFT with TRL on train + the non-commands' train part: only the adapter is written
    cmd: python stages/train.py ${adapter}
    params: [train]
    deps: [stages/train.py, stages/_params.py, robocmd/llm/training.py, robocmd/machine.py, robocmd/llm/prompts.py, robocmd/llm/models.py,
           robocmd/corpus/huric.py, robocmd/corpus/jsonl.py, robocmd/__init__.py, robocmd/corpus/__init__.py,
           robocmd/language/__init__.py, robocmd/llm/__init__.py, robocmd/text/__init__.py, robocmd/config.py,
           robocmd/files.py, robocmd/text/wrappers.py, robocmd/text/word_classes.py, robocmd/text/verb_forms.py,
           robocmd/text/normalize.py, robocmd/language/command.py, robocmd/language/semantic_map.py,
           robocmd/grounding/__init__.py, robocmd/grounding/map_note.py, robocmd/grounding/candidates.py,
           robocmd/grounding/map_index.py, robocmd/grounding/mention.py, robocmd/grounding/words.py,
           robocmd/grounding/relations.py, robocmd/grounding/meaning.py,
           robocmd/grounding/wordnet.py, grammars/actions.yaml, grammars/command.lark, data/split/train.jsonl, data/split/noncommands_train.jsonl,
           models/base]
    outs:
      - "${adapter}"
      - metrics/details/train.json: {cache: false}   # losses, steps, precision: a committed file, not a metric
      - dvclive/metrics.json: {cache: false}
      - dvclive/params.yaml: {cache: false}
    plots:
      - dvclive/plots/metrics: {cache: false, x: step}

  infer:  # every method on the test split (also with each command's map), its as-typed and wrapped variants, the non-commands' test part, and the dev parts
    foreach: ${methods}
    do:
      cmd: python stages/infer.py ${key} ${item.option}=${item.model}
      params: ["infer.${key}"]
      deps: [stages/infer.py, stages/_params.py, robocmd, grammars, data/split, data/lexicon.json, "${item.model}"]
      outs: ["data/predictions/${key}"]

  infer_guided:  # guided = grammar_nlu + constrained: it reads the lexicon and the adapter (robocmd/guided.py)
    cmd: python stages/infer.py guided lexicon=data/lexicon.json adapter=${adapter}
    params: [infer.guided]
    deps: [stages/infer.py, stages/_params.py, robocmd, grammars, data/split, data/lexicon.json, "${adapter}"]
    outs: [data/predictions/guided]

  evaluate:  # per method: exact match, similarity, failed rate, intervals, trust figures -> metrics/details/<method>.json
    foreach: ${evaluated}
    do:
      cmd: python stages/evaluate.py ${item}
      params: [evaluate]
      deps: [stages/evaluate.py, stages/_params.py, robocmd, grammars, data/split, "data/predictions/${item}"]
      outs:
        - "data/scores/${item}"
        - "metrics/details/${item}.json": {cache: false}

  report:  # the headline table (one file per figure, one column per method) and the plots across methods
    cmd: python stages/report.py
    deps: [stages/report.py, stages/_params.py, robocmd, grammars, metrics/details, data/scores]
    metrics:
      - metrics/em.json: {cache: false}
      - metrics/em_low.json: {cache: false}
      - metrics/em_high.json: {cache: false}
      - metrics/sim.json: {cache: false}
      - metrics/sim_low.json: {cache: false}
      - metrics/sim_high.json: {cache: false}
      - metrics/sim_valid.json: {cache: false}
      - metrics/failed.json: {cache: false}
      - metrics/em_typed.json: {cache: false}
      - metrics/em_wrapped.json: {cache: false}          # the test split with "hey robot, ... thanks" (corpus/wrapping.py)
      - metrics/em_map.json: {cache: false}              # the test split parsed with each command's semantic map: frames
      - metrics/grounding_accuracy.json: {cache: false}  # ... and its groundings against the gold atoms (evaluation/metrics.py)
      - metrics/grounded_em.json: {cache: false}         # ... frames exact and every gold atom right
      - metrics/false_action.json: {cache: false}
      - metrics/false_abstain.json: {cache: false}
      - metrics/ece.json: {cache: false}
    # The metrics above are the headline: `dvc metrics show` prints them within 120 columns. The rest is read on
    # demand: every figure of a method in metrics/details/<method>.json (stage evaluate), and the false-action rate
    # per non-command category, one file each with one key per method (`dvc metrics show metrics/false_action_by_category`)
    outs:
      - metrics/false_action_by_category: {cache: false}
      # drawn by the top-level plots below, which name several columns of one file
      - plots/similarity.csv: {cache: false}
      - plots/outcomes.csv: {cache: false}
      - plots/reliability.csv: {cache: false}
    plots:
      - plots/similarity.png: {cache: false}
      - plots/outcomes.png: {cache: false}
      - plots/reliability.png: {cache: false}

  gpsr:  # grammar_nlu and guided on the GPSR paraphrases' train split (1,245 commands), without and with the arena map
    cmd: python stages/gpsr.py
    params: [gpsr, infer.grammar_nlu, infer.guided, trust.policy, lexicon.output, lexicon.prior_verbs]
    # the GPSR folder is not a DVC dep (as convert's corpus): a missing one then fails with the param to set; after
    # changing its files, `dvc repro -f gpsr`
    deps: [stages/gpsr.py, stages/_params.py, robocmd, grammars, data/lexicon.json, "${adapter}", models/base]
    metrics:
      - metrics/gpsr.json: {cache: false}   # the headline row: right action and named things kept, no map, per method
    outs:
      - metrics/gpsr_figures.json: {cache: false}   # every figure of every run (`dvc metrics show metrics/gpsr_figures.json`)

  probe_sets:  # the probes' sets from the splits: maps made ambiguous or incomplete, and two entities fitting a determiner
    cmd: python stages/probe_sets.py
    deps: [robocmd/reading_words.py, robocmd/text/__init__.py, robocmd/text/verb_forms.py, robocmd/text/word_classes.py,
           stages/probe_sets.py, stages/_params.py, robocmd/evaluation/probe_sets.py, robocmd/__init__.py,
           robocmd/config.py, robocmd/files.py, robocmd/corpus/__init__.py, robocmd/corpus/huric.py,
           robocmd/corpus/jsonl.py, robocmd/evaluation/__init__.py, robocmd/grounding/__init__.py,
           robocmd/grounding/describe.py, robocmd/grounding/determiners.py, robocmd/grounding/choice.py,
           robocmd/grounding/map_index.py, robocmd/grounding/meaning.py, robocmd/grounding/mention.py,
           robocmd/grounding/candidates.py, robocmd/grounding/relations.py, robocmd/grounding/status.py,
           robocmd/grounding/type_vocabulary.py, robocmd/grounding/wordnet.py, robocmd/grounding/words.py,
           robocmd/language/__init__.py, robocmd/language/command.py, robocmd/language/semantic_map.py,
           grammars/actions.yaml, grammars/command.lark, data/split/train.jsonl, data/split/dev.jsonl,
           data/split/test.jsonl, data/lexicon.json]
    outs: [data/probes]

  probes:  # the standing probes (about a minute): asking back, determiners, the grounder on gold frames, the realizer
    cmd: python stages/probes.py
    params: [infer.grammar_nlu, lexicon.output]
    deps: [stages/probes.py, stages/_params.py, robocmd, grammars, data/probes, data/split/train.jsonl,
           data/split/dev.jsonl, data/split/test.jsonl, data/lexicon.json]
    metrics:
      - metrics/probes.json: {cache: false}   # counts per probe and split group; docs_tables writes the pages' tables

plots:
  - similarity:
      template: simple
      x: share_of_commands
      y:
        plots/similarity.csv: [grammar_nlu, zero_shot, finetuned, hybrid, constrained, guided]   # the methods above
      title: JSON similarity per command (sorted)
      x_label: share of test commands
      y_label: JSON similarity
  # one bar chart per outcome, one bar per method (DVC's bar templates colour by revision, not by method)
  - outcome_exact:
      {template: bar_horizontal, x: exact, y: {plots/outcomes.csv: method}, title: exact matches (test commands), x_label: commands}
  - outcome_similar:
      {template: bar_horizontal, x: similar, y: {plots/outcomes.csv: method}, title: "not exact, similarity >= 0.75 (test commands)", x_label: commands}
  - outcome_dissimilar:
      {template: bar_horizontal, x: dissimilar, y: {plots/outcomes.csv: method}, title: similarity < 0.75 (test commands), x_label: commands}
  - outcome_failed:
      {template: bar_horizontal, x: failed, y: {plots/outcomes.csv: method}, title: failed outputs (test commands), x_label: commands}
  - reliability:
      template: scatter
      x: bin_center
      y: {plots/reliability.csv: accuracy}
      title: exact match per confidence bin (calibrated = diagonal; plots/reliability.png per method)
      x_label: mean confidence in bin
      y_label: exact match in bin
