extends: base/sim.yaml
name: sim_reach_ObjV_narrow
description: |
  sim_reach_ObjV with O2A on the CPU-profile C3D pre-trained here on the
  narrow manipulation set (the NN:MIME stand-in: 8 classes of one arm from 4
  fixed viewpoints, pretrain_cpu_narrow): the NN:MIME panel of Fig 4.13 and
  §4.3.5's comparison of pre-training sets. Baseline-R, the I3D O2A and the
  oracle are sim_reach_ObjV's, from the same demonstration and scene.
produces: ["Fig 4.13 (NN:MIME stand-in)", "§4.3.5 (NN:MIME stand-in)"]
extractor:
  weights: ../weights/c3d_cpu_narrow8.safetensors
  weights_seed: null
  num_classes: 8
sim:
  task: reach
  shift: ObjV
  methods: [o2a_pool5, o2a_fc6]
