# k-fold cross-validation over all HuRIC commands, every method: `dvc repro cv/dvc.yaml` (not part of the default
# `dvc repro`: on the 2-core CPU it trains one adapter per fold). Reduced: -S cv.folds=[0,1] -S cv.max_commands=40.
vars:
  - ../params.yaml
stages:
  cv_fold:  # fold i: lexicon and LoRA adapter from the other folds (same train params), every method on fold i
    foreach: ${cv.folds}
    do:
      wdir: ..
      cmd: python stages/cv_fold.py ${item}
      params: [cv, lexicon, train, infer, evaluate]
      deps: [stages/cv_fold.py, stages/_params.py, stages/infer.py, robocmd, grammars, data/huric.jsonl,
             data/split/noncommands_train.jsonl, models/base]
      outs: ["data/cv/${item}"]
  cv_report:  # per method: mean over folds, per-fold values, 95 % interval over the pooled commands
    wdir: ..
    cmd: python stages/cv_report.py
    params: [cv, evaluate]
    deps: [stages/cv_report.py, stages/cv_fold.py, stages/_params.py, robocmd, grammars, data/cv]
    outs:
      - metrics/cv.json: {cache: false}
