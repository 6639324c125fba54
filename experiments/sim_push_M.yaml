extends: base/sim.yaml
description: "Thesis §4.3: push learned by DDPG under domain shift M (Table 4.3); Fig 4.7 and Table 4.5."
produces: [table-4.5, fig-4.7]
sim:
  task: push
  shift: M
