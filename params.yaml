# Every tunable number of the pipeline, one section per stage (dvc.yaml names the keys each reads).
base:
  seed: 42

convert:
  huric_dir: ../shared/huric/en   # the en/ folder of a HuRIC checkout; $HURIC_DIR overrides

split:
  test_size: 0.1   # 656 commands -> 590 train / 66 test
  folds: 0         # 0 = off; k >= 2 also writes data/split/folds/<i>/{train,test}.jsonl
  max_commands: null  # null = the whole corpus; a number = a seeded sample of that size (reduced CI runs)

lexicon:
  train: data/split/train.jsonl   # the grammar NLU's lexicon is counted on the TRAINING split only
  output: data/lexicon.json

infer:
  grammar_nlu:
    lexicon: data/lexicon.json
    alpha: 0.5          # add-alpha smoothing of the training counts; 0.1 .. 2
    min_verb_count: 1   # training count for a verb -> frame entry; 1 .. 3
    min_slot_count: 1   # training count for an element signature to become a slot (2 costs 3 EM points in CV)
    beam: 24            # readings kept per parse-forest node; 16 scores the same, 8 is worse
    head_weight: 1.0    # weight of P(element | frame, head word); 0 = off (chosen by 5-fold CV on train)
    max_words: 60       # longer inputs -> {"frames": []} with a reason
    memo_size: 4096     # per-sentence result cache

evaluate:
  methods: [grammar_nlu]   # the methods scored by `evaluate`, each with an infer stage
