# Trained by `o2a pretrain experiments/pretrain_cpu_generic.yaml --install weights/c3d_cpu_generic20.safetensors`; regenerate with `make pretrain`.
sha256: f73cb8f54571b4af69f456a041649795b907bd56749c9848118fc85fd1d326c8
bytes: 3351760
final_test_accuracy: 0.0975
run: |
  {
    "experiment": "pretrain_cpu_generic",
    "run_id": "seed0",
    "seed": 0,
    "git_commit": "cb971920bad1fb1a552de3e93bfc79dbb77ae198",
    "status": "complete",
    "started": "2026-12-18T19:35:55Z",
    "finished": "2026-12-18T20:02:46Z",
    "resumed": 0,
    "dataset_checksums": {
      "meta.tsv": "a500a4b3921c46abf14b316cafa639b40dd111fdeb7b2dc293a5a761f1b2fa89"
    },
    "config_sha256": "8bdea7cd2e27d00ad9a7206fda6aa2bc21ec5597e2335e0f99d75835a5401611",
    "weights_sha256": {}
  }
config: |
  name: pretrain_cpu_generic
  description: |
    Pre-training the CPU-profile C3D for action recognition on the generic
    action set (the simulator-generated stand-in for UCF101), as Table 3.3
    did on UCF101: cross-entropy, Adagrad, batch 16, dropout .5, a checkpoint
    with test accuracy each epoch (Fig 3.6; kept for Table 3.9).
    He initialisation instead of Keras's Glorot: with Glorot the narrow CPU
    profile's activations shrink about 3x per conv layer and the loss stayed
    at ln(20) (ln(8) on the narrow set); with He it starts to fall (narrow
    set: test accuracy 0.125 -> 0.375 in 6 epochs). lr 0.01 diverges.
  produces:
  - Table 3.3 (stand-in)
  - Fig 3.6 (stand-in)
  kind: pretrain
  seed: 0
  data:
    source: generic_actions
    path: null
    classes: []
    vectors: null
    labels: null
    split: null
  extractor:
    arch: c3d
    profile: cpu
    weights:
      kind: random
      seed: 0
    num_classes: 20
    frames: 16
    size: null
    layers:
    - - pool5
    mean:
    - 132.4
    - 135.6
    - 133.4
    scale: 72.9
    backend: auto
    precision: f32
  analysis:
    metrics:
    - ari
    kmeans:
      k: null
      n_init: 10
      max_iter: 300
      tol: 0.0001
    clustering_seeds: 5
    pca_variance: 0.7
    anova_fractions:
    - 0.2
    - 0.4
    - 0.6
    - 0.8
    - 1.0
    supplementary: null
    checkpoints: null
  pretrain:
    init: he
    epochs: 8
    batch_size: 16
    lr: 0.001
    dropout: 0.5
    network: c3d
    label: class
  sim: null