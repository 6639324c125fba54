extends: base/sim.yaml
name: sim_reach_ObjV_generic
description: |
  sim_reach_ObjV with O2A on the CPU-profile C3D pre-trained here on the
  generic action set (the NN:UCF101 stand-in: 20 classes,
  pretrain_cpu_generic): the NN:UCF101 panel of Fig 4.13 and §4.3.5's
  comparison of pre-training sets. Baseline-R, the I3D O2A and the oracle
  are sim_reach_ObjV's, from the same demonstration and scene.
produces: ["Fig 4.13 (NN:UCF101 stand-in)", "§4.3.5 (NN:UCF101 stand-in)"]
extractor:
  weights: ../weights/c3d_cpu_generic20.safetensors
  weights_seed: null
  num_classes: 20
sim:
  task: reach
  shift: ObjV
  methods: [o2a_pool5, o2a_fc6]
