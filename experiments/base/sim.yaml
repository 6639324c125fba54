# Shared settings of the simulation experiments (thesis §4.3.2, Table 4.4).
# Each experiments/sim_<task>_<shift>.yaml extends this file and sets
# sim.task and sim.shift.
kind: sim
seed: 0
extractor:
  arch: c3d
  # CPU profile (channels /8, fc 512, 16x56x56 input). No pre-trained
  # CPU-profile weights exist yet (see the extractor issue), so the O2A rows
  # use seeded random weights; point `weights:` at a pre-trained
  # .safetensors (e.g. from `make pretrain`) to use one.
  profile: cpu
  weights: random
  weights_seed: 0
  num_classes: 20
sim:
  demo: simulator
  runs: 10          # §4.3.2: 10 runs
  episodes: 20      # of 20 episodes
  top_k: 2          # the top-2 runs are kept
  reward: sparse    # one reward per episode, from its whole clip
  state: proprio
  render_size: 112
  threads: 2
  methods: [o2a_pool5, o2a_fc6, baseline_1, baseline_2, oracle]
  frame_cnn:
    weights: random   # VGG16 ImageNet weights (torchvision naming) where a user has them
    width_div: 8
    size: 112
ddpg:               # Table 4.4
  actor_lr: 0.0001
  critic_lr: 0.001
  gamma: 0.99
  tau: 0.001
  batch_size: 64
  buffer_size: 10000
  hidden: [400, 300]
