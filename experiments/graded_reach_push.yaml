extends: base/sim.yaml
kind: graded
description: "§4.3.7, Figs 4.18-4.19: rewards of 5 reach-push clips of graded completion against one demonstration (learning domain under the viewpoint shift V), in the thesis scene."
produces: ["Fig 4.18", "Fig 4.19"]
sim:
  # reach-push has no real recording (thesis-demos holds reach and push
  # only): the scripted demonstrator shows the task, in the thesis scene.
  demo: simulator
  task: reach_push
  shift: V
  extents: [0.2, 0.4, 0.6, 0.8, 1.0]
