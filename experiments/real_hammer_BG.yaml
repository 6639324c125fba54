extends: base/sto.yaml
description: "Thesis §4.4: hammer learned by STO on the UR5-like arm under domain shift BG, from one real demonstration; Fig 4.24."
produces: [fig-4.24, fig-4.23]
sto:
  task: hammer
  shift: BG
