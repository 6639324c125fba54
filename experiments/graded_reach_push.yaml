extends: base/sim.yaml
kind: graded
description: "§4.3.7, Figs 4.18-4.19: rewards of 5 reach-push clips of graded completion against one demonstration (learning domain under the viewpoint shift V)."
produces: ["Fig 4.18", "Fig 4.19"]
sim:
  task: reach_push
  shift: V
  extents: [0.2, 0.4, 0.6, 0.8, 1.0]
