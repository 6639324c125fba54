//! End-to-end run of a tiny leaderboard (`o2a leaderboard`): HOG and an ONNX
//! frame model (the fixture of `scripts/make_onnx_fixtures.py`) over two
//! reach cells. Checked against an independent recomputation: the trials are
//! recorded again here through o2a-envs with the seeds the CSV reports, the
//! rewards recomputed as −‖x_D − x_R‖ with HOG, and Spearman from
//! o2a-analysis (tested against scipy). A second run on the same clip cache
//! records nothing and gives the same bytes; an interrupted run resumes to
//! the same bytes; the report writes the leaderboard and its heatmap.

mod common;

use std::path::{Path, PathBuf};

use common::{o2a, run_ok};
use o2a_envs::demo::DemoStyle;
use o2a_envs::record::record_demo;
use o2a_envs::{Env, Shift, Task};
use o2a_learners::reward::ClipEncoder;
use o2a_model::frames::HogConfig;

fn tiny(dir: &Path) -> PathBuf {
    let onnx = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../o2a-model/tests/fixtures/frame_nhwc.onnx")
        .canonicalize()
        .unwrap();
    let text = format!(
        r#"
name: tiny_board
kind: leaderboard
seed: 5
leaderboard:
  tasks: [reach]
  shifts: [I, V]
  demos: [simulator]
  extents: [0.2, 0.6, 1.0]
  trials_per_extent: 2
  steps: 14
  render_size: 40
  bootstrap: 200
  clustering: []
  extractors:
    - {{name: hog, hog: {{}}}}
    - name: tiny_onnx
      onnx: {{path: {}, input: {{frames: 4, size: 24, layout: nhwc, range: [-1, 1]}}}}
"#,
        onnx.display()
    );
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join("tiny_board.yaml");
    std::fs::write(&p, text).unwrap();
    p
}

fn board(exp: &Path, out: &Path, cache: &Path) -> PathBuf {
    run_ok(
        o2a()
            .arg("leaderboard")
            .arg(exp)
            .arg("--out")
            .arg(out)
            .env("O2A_CLIP_CACHE", cache),
    );
    out.join("tiny_board").join("seed5")
}

fn metric(metrics: &str, variant: &str, name: &str) -> f64 {
    metrics
        .lines()
        .find_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f.len() == 6 && f[1] == variant && f[4] == name).then(|| f[5].parse().unwrap())
        })
        .unwrap_or_else(|| panic!("no {variant} {name} in metrics"))
}

#[test]
fn tiny_leaderboard_matches_a_recomputation_caches_and_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = tiny(tmp.path());
    let cache = tmp.path().join("clips");
    let a = board(&exp, &tmp.path().join("ra"), &cache);
    let metrics = std::fs::read_to_string(a.join("metrics.csv")).unwrap();
    let landscape = std::fs::read_to_string(a.join("landscape.csv")).unwrap();

    // Recompute the HOG rewards of cell reach/V/simulator.
    let (demo_world, learn_world) =
        o2a_runner::sim::domains(o2a_envs::Scene::Thesis, Task::Reach, Shift::V, None);
    let mut env = Env::new(demo_world).unwrap();
    let cam = env.spec.camera;
    let (demo, _) = record_demo(&mut env, DemoStyle::default(), 14, &cam, 40).unwrap();
    let hog = HogConfig::default();
    let x_d = hog.encode(&demo.frames).unwrap();
    let (mut rewards, mut completions) = (Vec::new(), Vec::new());
    for line in landscape
        .lines()
        .filter(|l| l.starts_with("hog,reach,V,simulator,"))
    {
        let f: Vec<&str> = line.split(',').collect();
        let (extent, seed): (f64, u64) = (f[5].parse().unwrap(), f[6].parse().unwrap());
        let mut env = Env::new(learn_world.clone()).unwrap();
        let style = DemoStyle {
            extent,
            torque_noise: 0.1,
            seed,
            ..Default::default()
        };
        // The learning domain's own camera: under V it is the shifted viewpoint.
        let trial_cam = env.spec.camera;
        let (clip, completion) = record_demo(&mut env, style, 14, &trial_cam, 40).unwrap();
        let x = hog.encode(&clip.frames).unwrap();
        let r = -x_d
            .iter()
            .zip(&x)
            .map(|(a, b)| (f64::from(*a) - f64::from(*b)).powi(2))
            .sum::<f64>()
            .sqrt();
        assert_eq!(completion, f[7].parse::<f64>().unwrap(), "{line}");
        assert_eq!(r, f[8].parse::<f64>().unwrap(), "{line}");
        rewards.push(r);
        completions.push(completion);
    }
    assert_eq!(rewards.len(), 6, "3 extents x 2 trials");
    let rho = o2a_analysis::spearman(&rewards, &completions).unwrap();
    assert_eq!(
        rho,
        metric(&metrics, "hog", "cell/reach/V/simulator/spearman")
    );
    // The score is the mean over the two cells.
    let i = metric(&metrics, "hog", "cell/reach/I/simulator/spearman");
    let score = metric(&metrics, "hog", "score/spearman");
    assert!(
        (score - (i + rho) / 2.0).abs() < 1e-15,
        "{score} vs {i}, {rho}"
    );
    let (lo, hi) = (
        metric(&metrics, "hog", "score/spearman_ci95_lo"),
        metric(&metrics, "hog", "score/spearman_ci95_hi"),
    );
    assert!(lo <= hi && lo >= -1.0 && hi <= 1.0, "{lo} {hi}");
    // The ONNX row is scored too.
    metric(&metrics, "tiny_onnx", "score/spearman");

    // Same cache, another results root: nothing recorded, same bytes.
    let clips = std::fs::read_dir(&cache).unwrap().count();
    // Two cells of 6 trials, and one demonstration: I and V share the
    // demonstration domain (world I), so its clip is recorded once.
    assert_eq!(clips, 2 * 6 + 1);
    let stamp = |p: &Path| std::fs::metadata(p).unwrap().modified().unwrap();
    let first = std::fs::read_dir(&cache)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let t0 = stamp(&first);
    let b = board(&exp, &tmp.path().join("rb"), &cache);
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), clips);
    assert_eq!(stamp(&first), t0, "a cached clip was rewritten");
    for f in ["metrics.csv", "landscape.csv"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs on the second run"
        );
    }

    // Interrupt: forget one finished cell and mark the run unfinished.
    std::fs::remove_file(b.join("checkpoints/group__reach__V.json")).unwrap();
    common::mark_unfinished(&b);
    board(&exp, &tmp.path().join("rb"), &cache);
    assert_eq!(
        std::fs::read(a.join("metrics.csv")).unwrap(),
        std::fs::read(b.join("metrics.csv")).unwrap(),
        "resumed metrics.csv differs"
    );

    // The report: leaderboard page, long-format CSV and heatmap.
    let reports = tmp.path().join("reports");
    run_ok(
        o2a()
            .args(["report", "--results"])
            .arg(tmp.path().join("ra"))
            .arg("--out")
            .arg(&reports),
    );
    let md = std::fs::read_to_string(reports.join("tiny_board.md")).unwrap();
    assert!(md.contains("| 1 |") && md.contains("tiny_onnx"), "{md}");
    // The board says which scene its trials were rendered in (the default).
    assert!(md.contains("Scene: the thesis's own scene"), "{md}");
    let csv = std::fs::read_to_string(reports.join("tiny_board.csv")).unwrap();
    assert!(
        csv.contains(&format!("hog,reach,V,simulator,spearman,{rho},")),
        "{csv}"
    );
    for ext in ["png", "svg"] {
        assert!(
            reports
                .join(format!("figures/tiny_board_heatmap.{ext}"))
                .is_file()
        );
    }
}
