# A small sweep: reach under shifts I and V, two experiment seeds, on a
# reduced protocol (2 runs of 6 episodes, O2A pool5 and the oracle). The
# Slurm test (scripts/test_slurm.sh) runs it on a one-node cluster and on
# this machine's processes and checks both give the same metrics.
name: reach_smoke
description: |
  Reach under shifts I and V, experiment seeds 0 and 1, on a reduced
  protocol (2 DDPG runs of 6 episodes; O2A pool5 and the oracle reward).
base: ../sim_reach_V.yaml
set: [sim.runs=2, sim.episodes=6, "sim.methods=[o2a_pool5, oracle]", sim.threads=1]
matrix:
  sim.shift: [I, V]
  seed: [0, 1]
throttle: 2
