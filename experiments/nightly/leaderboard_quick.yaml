extends: ../leaderboard.yaml
description: "Nightly: the leaderboard's quick grid (reach and push under I, V, M, LR; 4 extents x 2 trials; every extractor; clustering on the real demos and SynthLMD)."
produces: ["nightly"]
leaderboard:
  profile: quick
  # The thesis scene of experiments/leaderboard.yaml, as the canonical runs
  # (results/baselines/nightly.json was written in it on purpose, by
  # `make nightly-baseline`).
