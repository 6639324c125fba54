extends: base/sim.yaml
name: sim_push_I_narrow
description: |
  sim_push_I with O2A on the CPU-profile C3D pre-trained here on the narrow
  manipulation set (the NN:MIME stand-in: 8 classes of one arm from 4 fixed
  viewpoints, pretrain_cpu_narrow): the NN:MIME panel of Fig 4.10 and
  §4.3.5's comparison of pre-training sets. Baseline-R, the I3D O2A and the
  oracle are sim_push_I's, from the same demonstration and scene.
produces: ["Fig 4.10 (NN:MIME stand-in)", "§4.3.5 (NN:MIME stand-in)"]
extractor:
  weights: ../weights/c3d_cpu_narrow8.safetensors
  weights_seed: null
  num_classes: 8
sim:
  task: push
  shift: I
  methods: [o2a_pool5, o2a_fc6]
