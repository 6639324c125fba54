extends: ../leaderboard.yaml
description: "Nightly: the leaderboard's quick grid (reach and push under I, V, M, LR; 4 extents x 2 trials; every extractor; clustering on the real demos and SynthLMD)."
produces: ["nightly"]
leaderboard:
  profile: quick
