# Every tunable number of the pipeline, one section per stage (dvc.yaml names the keys each reads).
base:
  seed: 42

convert:
  huric_dir: ../shared/huric/en   # the en/ folder of a HuRIC checkout; $HURIC_DIR overrides

split:
  test_size: 0.1   # 656 commands -> 590 train / 66 test
  folds: 0         # 0 = off; k >= 2 also writes data/split/folds/<i>/{train,test}.jsonl
  max_commands: null  # null = the whole corpus; a number = a seeded sample of that size (reduced CI runs)

evaluate:
  methods: []      # the methods scored by `evaluate`, each with an infer stage
