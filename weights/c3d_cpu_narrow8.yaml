# Trained by `o2a pretrain experiments/pretrain_cpu_narrow.yaml --install weights/c3d_cpu_narrow8.safetensors`; regenerate with `make pretrain`.
sha256: 4791145e756d7f4ba9c164e8558d1ea1cbe9d1d0177e4d985954d463cbae7bf2
bytes: 3327136
final_test_accuracy: 1.0000
run: |
  {
    "experiment": "pretrain_cpu_narrow",
    "run_id": "seed0",
    "seed": 0,
    "git_commit": "400c4d6d4ef070a8890acf4d9528a405a6e5f0b7",
    "status": "complete",
    "started": "2026-12-18T16:16:48Z",
    "finished": "2026-12-18T16:22:13Z",
    "resumed": 0,
    "dataset_checksums": {
      "meta.tsv": "08ccaab1f68367ccb6a8d2d7f455d20ce1964de8f7795f5beeb20bed15bb52c0"
    },
    "config_sha256": "5c9c3008cffa7668bcd36559fb34365810ae257ea00d086bf433c9272729b6bf",
    "weights_sha256": {}
  }
config: |
  name: pretrain_cpu_narrow
  description: |
    The NN:MIME counterpart of pretrain_cpu_generic (§4.3.5): the CPU-profile
    C3D pre-trained for recognition on the narrow manipulation set (the
    simulator-generated stand-in for MIME: 8 classes, one arm, 4 fixed
    viewpoints), with Table 3.3's settings.
  produces:
  - §4.3.5 NN:MIME (stand-in)
  kind: pretrain
  seed: 0
  data:
    source: narrow_manipulation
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
    num_classes: 8
    frames: 16
    size: null
    layers:
    - - pool5
    mean:
    - 244.2
    - 244.1
    - 244.6
    scale: 29.6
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
    epochs: 10
    batch_size: 16
    lr: 0.001
    dropout: 0.5
    network: c3d
    label: class
  sim: null