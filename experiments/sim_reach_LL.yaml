extends: base/sim.yaml
description: "Thesis §4.3: reach learned by DDPG under domain shift LL (Table 4.3); Fig 4.7 and Table 4.5."
produces: [fig-4.16, fig-4.17]
sim:
  task: reach
  shift: LL
