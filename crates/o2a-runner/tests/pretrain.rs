//! Pre-training end to end on a tiny generated set: it learns (loss falls),
//! writes a checkpoint per epoch, and a run killed after an epoch resumes to
//! the same weights and metrics as an uninterrupted one.

use std::path::Path;

use o2a_experiment::load_experiment;
use o2a_runner::{NoProgress, RunOptions};

fn experiment(dir: &Path, data: &Path, epochs: usize) -> o2a_experiment::Experiment {
    let f = dir.join("pt.yaml");
    std::fs::write(
        &f,
        format!(
            "name: pt\nkind: pretrain\nseed: 2\ndata:\n  source: frame_folders\n  path: {}\n\
             extractor:\n  profile: cpu\n  weights: random\n  num_classes: 20\n  size: 32\n  mean: [120, 121, 122]\n  scale: 60\n\
             pretrain:\n  epochs: {epochs}\n  batch_size: 8\n  lr: 0.01\n",
            data.display()
        ),
    )
    .unwrap();
    load_experiment(&f, &[]).unwrap()
}

#[test]
fn pretraining_checkpoints_and_resumes_identically() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("generic");
    o2a_envs::generic::generate_generic(&data, 1, 3, 32, |_, _| {}).unwrap();
    let exp = experiment(tmp.path(), &data, 3);

    let full = o2a_runner::run(
        &exp,
        &RunOptions {
            results_root: tmp.path().join("a"),
        },
        &NoProgress,
    )
    .unwrap();
    let metrics = std::fs::read_to_string(full.dir.join("metrics.csv")).unwrap();
    let weights = std::fs::read(full.dir.join("weights.safetensors")).unwrap();
    let losses: Vec<f64> = metrics
        .lines()
        .filter(|l| l.contains(",train/loss,"))
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(losses.len(), 3);
    assert!(losses[2] < losses[0], "loss did not fall: {losses:?}");
    for e in 1..=3 {
        assert!(
            full.dir
                .join(format!("checkpoints/epoch_{e:03}_weights.safetensors"))
                .is_file()
        );
    }
    assert!(full.table_md.contains("| 3 |"), "{}", full.table_md);
    // The weights record the input normalisation they were trained with.
    let meta = o2a_model::weights::read_metadata(&full.dir.join("weights.safetensors")).unwrap();
    assert_eq!(
        meta[o2a_model::weights::META_NORMALISATION],
        "mean=120,121,122;scale=60"
    );

    // Table 3.9: ARI along the checkpoints, each beside its test accuracy,
    // equal to a plain analysis with that checkpoint's weights.
    let ck = full.dir.join("checkpoints");
    let analysis = |name: &str, weights: &Path, extra: &str| {
        let f = tmp.path().join(format!("{name}.yaml"));
        std::fs::write(
            &f,
            format!(
                "name: {name}\nkind: analysis\nseed: 1\ndata:\n  source: frame_folders\n  path: {}\n\
                 extractor:\n  profile: cpu\n  weights: {}\n  num_classes: 20\n  size: 32\n  layers: [pool5, fc6]\n\
                 analysis:\n  clustering_seeds: 2\n{extra}",
                data.display(),
                weights.display()
            ),
        )
        .unwrap();
        let exp = load_experiment(&f, &[]).unwrap();
        let out = o2a_runner::run(
            &exp,
            &RunOptions {
                results_root: tmp.path().join("an"),
            },
            &NoProgress,
        )
        .unwrap();
        o2a_core::results::read_metrics_csv(&out.dir.join("metrics.csv")).unwrap()
    };
    let along = analysis(
        "t39",
        &full.dir.join("weights.safetensors"),
        &format!(
            "  metrics: [ari, checkpoint_ari]\n  checkpoints: {}\n",
            ck.display()
        ),
    );
    let accs: Vec<(u64, f64)> = along
        .iter()
        .filter(|r| r.metric == "eval/test_accuracy")
        .map(|r| (r.step, r.value))
        .collect();
    let trained: Vec<(u64, f64)> =
        o2a_core::results::read_metrics_csv(&full.dir.join("metrics.csv"))
            .unwrap()
            .into_iter()
            .filter(|r| r.metric == "eval/test_accuracy")
            .map(|r| (r.step, r.value))
            .collect();
    assert_eq!(accs, trained);
    let plain = analysis(
        "plain2",
        &ck.join("epoch_002_weights.safetensors"),
        "  metrics: [ari]\n",
    );
    for layer in ["pool5", "fc6"] {
        let a: Vec<f64> = along
            .iter()
            .filter(|r| {
                r.step == 2 && r.variant == format!("checkpoint/{layer}") && r.metric == "eval/ari"
            })
            .map(|r| r.value)
            .collect();
        let b: Vec<f64> = plain
            .iter()
            .filter(|r| r.variant == layer && r.metric == "eval/ari")
            .map(|r| r.value)
            .collect();
        assert_eq!(a.len(), 2);
        assert_eq!(a, b, "{layer}");
    }

    // Kill after epoch 1: later checkpoints and final files gone, status running.
    let b = tmp.path().join("b");
    let r = o2a_runner::run(
        &exp,
        &RunOptions {
            results_root: b.clone(),
        },
        &NoProgress,
    )
    .unwrap();
    for e in 2..=3 {
        for what in ["weights.safetensors", "adagrad.safetensors", "metrics.csv"] {
            std::fs::remove_file(r.dir.join(format!("checkpoints/epoch_{e:03}_{what}"))).unwrap();
        }
    }
    std::fs::remove_file(r.dir.join("metrics.csv")).unwrap();
    std::fs::remove_file(r.dir.join("weights.safetensors")).unwrap();
    let meta = std::fs::read_to_string(r.dir.join("run.json")).unwrap();
    std::fs::write(
        r.dir.join("run.json"),
        meta.replace("\"complete\"", "\"running\""),
    )
    .unwrap();
    let resumed = o2a_runner::run(&exp, &RunOptions { results_root: b }, &NoProgress).unwrap();
    assert!(resumed.resumed);
    assert_eq!(
        std::fs::read_to_string(resumed.dir.join("metrics.csv")).unwrap(),
        metrics
    );
    assert_eq!(
        std::fs::read(resumed.dir.join("weights.safetensors")).unwrap(),
        weights
    );
}

#[test]
fn class_count_mismatch_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("generic");
    o2a_envs::generic::generate_generic(&data, 1, 1, 32, |_, _| {}).unwrap();
    let f = tmp.path().join("bad.yaml");
    std::fs::write(
        &f,
        format!(
            "name: bad\nkind: pretrain\ndata:\n  source: frame_folders\n  path: {}\nextractor:\n  profile: cpu\n  weights: random\n  num_classes: 7\n  size: 32\n",
            data.display()
        ),
    )
    .unwrap();
    let exp = load_experiment(&f, &[]).unwrap();
    let err = o2a_runner::run(
        &exp,
        &RunOptions {
            results_root: tmp.path().join("r"),
        },
        &NoProgress,
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .contains("num_classes is 7 but the data have 20 classes"),
        "{err}"
    );
}

#[test]
fn baseline_1_frame_cnn_trains_and_loads_as_baseline_1() {
    // Baseline-1's frame CNN trained as a clip classifier on the mean of its
    // frame features: the loss falls, and the saved weights load through
    // FrameCnn::load (torchvision naming; the classifier is ignored there).
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("generic");
    o2a_envs::generic::generate_generic(&data, 1, 3, 32, |_, _| {}).unwrap();
    let f = tmp.path().join("fc.yaml");
    std::fs::write(
        &f,
        format!(
            "name: fc\nkind: pretrain\nseed: 2\ndata:\n  source: frame_folders\n  path: {}\n\
             extractor:\n  profile: cpu\n  weights: random\n  num_classes: 20\n  size: 32\n\
             pretrain:\n  network: frame_cnn\n  frame_cnn: {{width_div: 16, size: 32, frames: 2}}\n  init: he\n  epochs: 3\n  batch_size: 8\n  lr: 0.01\n",
            data.display()
        ),
    )
    .unwrap();
    let exp = load_experiment(&f, &[]).unwrap();
    let out = o2a_runner::run(
        &exp,
        &RunOptions {
            results_root: tmp.path().join("r"),
        },
        &NoProgress,
    )
    .unwrap();
    let rows = o2a_core::results::read_metrics_csv(&out.dir.join("metrics.csv")).unwrap();
    let losses: Vec<f64> = rows
        .iter()
        .filter(|r| r.metric == "train/loss")
        .map(|r| r.value)
        .collect();
    assert_eq!(losses.len(), 3);
    assert!(losses[2] < losses[0], "loss did not fall: {losses:?}");
    assert!(rows.iter().all(|r| r.variant == "frame_cnn"));
    assert!(
        out.table_md.contains("Baseline-1's frame CNN"),
        "{}",
        out.table_md
    );
    let cfg = o2a_model::frames::VggConfig {
        width_div: 16,
        size: 32,
        frames: 16,
    };
    let cnn = o2a_model::frames::FrameCnn::load(
        cfg,
        &out.dir.join("weights.safetensors"),
        &candle_core::Device::Cpu,
    )
    .unwrap();
    let clip: Vec<image::RgbImage> = (0..4)
        .map(|i| image::RgbImage::from_pixel(40, 40, image::Rgb([i * 50, 100, 200])))
        .collect();
    let v = cnn.clip_vector(&clip).unwrap();
    assert_eq!(v.len(), cnn.config.feature_len());
}
