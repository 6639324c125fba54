extends: base/sim.yaml
name: sim_reach_V_baseline1_vgg
description: |
  sim_reach_V_baseline1 with the earlier Baseline-1 stand-in: VGG16's trunk
  at widths /8 on 112x112 frames, trained by this project on the generic
  action set's frames to recognise the actors' shapes (28% test accuracy).
  Everything else as sim_reach_V_baseline1 (3 runs x 10 episodes).
produces: ["Baseline-1 on the VGG16/8 stand-in (reduced)"]
sim:
  # As its committed results were run, before issue 18's rerun: the wide
  # scene and the scripted demonstrator.
  scene: wide
  demo: simulator
  task: reach
  shift: V
  runs: 3
  episodes: 10
  methods: [baseline_1, oracle]
  frame_cnn:
    arch: vgg
    weights: ../weights/vgg_cpu_shapes.safetensors
    width_div: 8
    size: 112
