extends: base/sim.yaml
name: sim_reach_V_pretrained
description: |
  sim_reach_V with the O2A rewards computed by the CPU-profile C3D that this
  project pre-trained on the generic action set (stand-in for UCF101,
  weights/c3d_cpu_generic20.*), instead of seeded random weights: does
  pre-training move the O2A reward's correlation with the oracle (Table 4.5)
  and the task completion (Fig 4.7)? The oracle row is the same as
  sim_reach_V's.
produces: ["Table 4.5 (pre-trained extractor)", "Fig 4.7 (pre-trained extractor)"]
extractor:
  weights: ../weights/c3d_cpu_generic20.safetensors
  weights_seed: null   # the base sets one for its random weights
sim:
  # As its committed results were run, before issue 18's rerun: the wide
  # scene and the scripted demonstrator.
  scene: wide
  demo: simulator
  task: reach
  shift: V
  methods: [o2a_pool5, o2a_fc6, oracle]
