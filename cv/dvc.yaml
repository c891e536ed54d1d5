# k-fold cross-validation over all HuRIC commands, every method: `dvc repro cv/dvc.yaml` (not part of the default
# `dvc repro`: on the 2-core CPU it trains one adapter per fold). Reduced: -S cv.folds=[0,1] -S cv.max_commands=40.
# Training and inference are stages of their own, so that a change to a method reruns only the folds' inference.
vars:
  - ../params.yaml
stages:
  cv_train:  # fold i's LoRA adapter, trained on the other folds (same train params as the main pipeline)
    foreach: ${cv.folds}
    do:
      wdir: ..
      cmd: python stages/cv_train.py ${item}
      params: [cv.folds, cv.seed, cv.max_commands, train]
      deps: [stages/cv_train.py, stages/_cv.py, stages/_params.py, robocmd/llm/training.py, robocmd/machine.py, robocmd/llm/prompts.py,
             robocmd/llm/models.py, robocmd/corpus/huric.py, robocmd/corpus/jsonl.py, robocmd/__init__.py,
             robocmd/corpus/__init__.py, robocmd/language/__init__.py, robocmd/llm/__init__.py,
             robocmd/text/__init__.py, robocmd/config.py, robocmd/files.py, robocmd/corpus/splitting.py,
             robocmd/text/wrappers.py, robocmd/text/word_classes.py, robocmd/text/verb_forms.py,
             robocmd/text/normalize.py, robocmd/language/command.py, robocmd/language/semantic_map.py,
             robocmd/grounding/__init__.py, robocmd/grounding/map_note.py, robocmd/grounding/candidates.py,
             robocmd/grounding/map_index.py, robocmd/grounding/mention.py, robocmd/grounding/words.py,
             robocmd/grounding/relations.py, robocmd/grounding/meaning.py,
             robocmd/grounding/wordnet.py,
             grammars/actions.yaml, grammars/command.lark, data/huric.jsonl, data/split/noncommands_train.jsonl,
             models/base]
      outs: ["models/cv/${item}"]   # the adapter (where and how fast it ran: metrics/runs/cv_train_<i>.json, untracked)
  cv_infer:  # fold i: the lexicon from the other folds, then every method (and each map method with the map) on fold i
    foreach: ${cv.folds}
    do:
      wdir: ..
      cmd: python stages/cv_infer.py ${item}
      params: [cv, lexicon, infer, evaluate]
      deps: [stages/cv_infer.py, stages/_cv.py, stages/_params.py, robocmd, grammars, data/huric.jsonl,
             models/base, "models/cv/${item}"]
      outs: ["data/cv/${item}"]
  cv_report:  # per method: mean over folds, per-fold values, 95 % interval; cross-fitted calibration; every pair compared
    wdir: ..
    cmd: python stages/cv_report.py
    params: [cv, evaluate, trust.epsilon, trust.methods]
    deps: [stages/cv_report.py, stages/_cv.py, stages/_params.py, stages/_trust.py, robocmd, grammars, data/cv,
           data/huric.jsonl, data/split/test.jsonl]
    outs:
      - metrics/cv.json: {cache: false}
      - metrics/cv_errors.json: {cache: false}   # the error taxonomy of the out-of-fold answers outside the test split
      - data/cv_pooled   # every method's out-of-fold predictions, one file each: `robocmd compare` reads them
      - plots/cv_reliability.csv: {cache: false}
    plots:
      - plots/cv_reliability.png: {cache: false}   # accuracy against cross-fitted confidence, per method
  cv_replay:  # guided replayed on the stored decoder replies: its decoder gate chosen out of fold, and the replay check
    wdir: ..
    cmd: python stages/cv_replay.py
    params: [cv, infer.guided, infer.grammar_nlu, lexicon.prior_verbs]
    deps: [stages/cv_replay.py, stages/_cv.py, stages/_params.py, robocmd, grammars, data/cv, data/huric.jsonl,
           data/split/test.jsonl, data/split/noncommands_dev.jsonl, data/split/noncommands_test.jsonl,
           data/lexicon.json]
    metrics:
      - metrics/cv_replay.json: {cache: false}   # the gate per fold, out of fold, shipped; stored against replayed
  cv_verifier:  # act or ask on the CV: the verifier trained out of fold (nested), each form cross-fitted; the shipped verifier
    wdir: ..
    cmd: python stages/cv_verifier.py
    params: [cv, trust.epsilon, trust.methods, trust.policy.guided.offer_min]
    deps: [stages/cv_verifier.py, stages/_verifier.py, stages/_cv.py, stages/_params.py, stages/_trust.py, robocmd,
           grammars, data/cv,
           data/huric.jsonl, data/split/test.jsonl]
    outs:
      - models/verifier.json: {cache: false}   # git-tracked: CommandParser.from_params reads it (trust.policy.guided)
      - plots/cv_verifier_risk.csv: {cache: false}   # error among acted against the share acted, per score
    metrics:
      - metrics/cv_verifier.json: {cache: false}
    plots:
      - plots/cv_verifier_risk.png: {cache: false}
      - plots/cv_verifier_epsilon.png: {cache: false}  # help rate, success and error against trust.epsilon
  act_or_ask:  # the shipped policy on dev and test, as a robot integrator runs it (from_params("guided"), with maps)
    wdir: ..
    cmd: python stages/act_or_ask.py
    params: [trust.policy, infer.guided, lexicon]
    deps: [stages/act_or_ask.py, stages/_params.py, stages/_trust.py, robocmd, grammars, models/verifier.json, data/lexicon.json,
           data/split/dev.jsonl, data/split/test.jsonl, data/split/noncommands_dev.jsonl,
           data/split/noncommands_test.jsonl, models/base, models/adapters/smollm2-lora]
    metrics:
      - metrics/act_or_ask.json: {cache: false}
