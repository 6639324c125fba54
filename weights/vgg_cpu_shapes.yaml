# Trained by `o2a pretrain experiments/pretrain_frame_cnn_shapes.yaml --install weights/vgg_cpu_shapes.safetensors`; regenerate with `make pretrain`.
sha256: f67dbee3e383fa5ff230ca8071d0969b89aa9bec7197fe86287a4b417713bb0d
bytes: 956888
final_test_accuracy: 0.2800
run: |
  {
    "experiment": "pretrain_frame_cnn_shapes",
    "run_id": "seed0",
    "seed": 0,
    "git_commit": "70c8319c9b1e4a287a7915ec309d3c0d7c711ec5",
    "status": "complete",
    "started": "2026-12-18T21:34:16Z",
    "finished": "2026-12-18T21:48:01Z",
    "resumed": 0,
    "dataset_checksums": {
      "meta.tsv": "a500a4b3921c46abf14b316cafa639b40dd111fdeb7b2dc293a5a761f1b2fa89"
    },
    "config_sha256": "409f8747e9472463d557821f3aa366fe835453d4644fbb6e68244b59ec1bb925",
    "weights_sha256": {}
  }
config: |
  name: pretrain_frame_cnn_shapes
  description: |
    Baseline-1's default frame CNN (§4.3.3), the stand-in for ImageNet VGG16:
    VGG16's 13 conv layers at widths /8 on 112x112 frames (sim.frame_cnn's
    defaults), trained on frames of the generic action set to recognise what
    they show, the actors' shapes (14 labels: one or two of box, cylinder,
    ellipsoid, sphere, as an unordered set), as ImageNet trained VGG16 to
    recognise objects. A linear layer on the mean of the features of 4
    uniformly sampled frames classifies each clip. The generic set's action
    classes are no use for a frame network: they differ by motion while
    appearance is drawn independently of the class (pretrain_frame_cnn_generic
    stayed at chance). Convolutions train through the Conv3d op with 1x3x3
    kernels (FrameCnn::forward_train), whose backward is fast.
  produces:
  - Baseline-1 frame CNN (stand-in for ImageNet VGG16)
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
    num_classes: 14
    frames: 16
    size: null
    layers:
    - - pool5
    mean: null
    scale: null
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
    epochs: 4
    batch_size: 16
    lr: 0.001
    dropout: 0.5
    network: !frame_cnn
      width_div: 8
      size: 112
      frames: 4
    label: shapes
  sim: null