# Base for analyses of the real thesis demonstrations (reach vs push), found
# through the data search path at ../shared/data/thesis-demos.
kind: analysis
seed: 0
data:
  source: thesis_demos
  classes: [reach, push]
extractor:
  arch: c3d
  profile: paper        # Table 3.2
  frames: 16            # N_f, Fig 3.5
analysis:
  metrics: [ari, cosine]
  kmeans:               # Table 3.5
    n_init: 10
    max_iter: 300
    tol: 1.0e-4
  clustering_seeds: 10
