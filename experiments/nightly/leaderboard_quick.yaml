extends: ../leaderboard.yaml
description: "Nightly: the leaderboard's quick grid (reach and push under I, V, M, LR; 4 extents x 2 trials; every extractor; clustering on the real demos and SynthLMD)."
produces: ["nightly"]
leaderboard:
  profile: quick
  # The scene results/baselines/nightly.json was run in; moving it to the
  # thesis scene means `make nightly-baseline` on purpose.
  scene: wide
