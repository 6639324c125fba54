# Shared settings of the real-robot chapter in simulation (thesis §4.4):
# STO (§4.4.1) of the UR5-like arm's joint waypoints, from one real
# demonstration (thesis-real-robot-demos/, chosen per task and shift: see
# experiments/README.md). Each experiments/real_<task>_<shift>.yaml extends
# this file and sets sto.task and sto.shift.
kind: sto
seed: 0
extractor:
  # Baseline-R: the C3D of Table 3.2 with seeded random weights (pool5).
  # The O2A method o2a_mixed_5c uses the installed Kinetics-400 I3D.
  arch: c3d
  profile: paper
  weights: random
  weights_seed: 0
sto:
  demo: thesis
  runs: 2            # §4.4.3: "Each experiment is run twice"
  candidates: 8      # §4.4.1: 8 noisy sequences per iteration
  iterations: 6      # 35 min for the 18 files at f32 on 2 AVX2 cores (10: about 1 h)
  patience: 3
  waypoints: 6
  steps: 32          # 32 control steps of 50 ms, one frame each
  render_size: 112
  methods: [o2a_mixed_5c, baseline_r]
