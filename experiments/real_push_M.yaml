extends: base/sto.yaml
description: "Thesis §4.4: push learned by STO on the UR5-like arm under domain shift M, from one real demonstration; Fig 4.24."
produces: [fig-4.24, fig-4.23]
sto:
  task: push
  shift: M
