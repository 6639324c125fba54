//! End-to-end run of a tiny simulation experiment (`kind: sim`): every method
//! of Fig 4.7 / Table 4.5 runs, the same seed gives the same metrics and
//! trajectories whatever the thread count, and an interrupted experiment
//! resumes to the same results.

mod common;

use common::{o2a, run_ok};
use std::path::{Path, PathBuf};
use std::process::Command;

const TINY: &str = r#"
kind: sim
seed: 3
extractor: {arch: c3d, profile: cpu, weights: random, num_classes: 20, size: 32}
sim:
  task: reach
  shift: V
  runs: 2
  episodes: 3
  steps: 12
  top_k: 1
  render_size: 48
  threads: THREADS
  methods: [o2a_pool5, o2a_fc6, baseline_1, baseline_2, oracle]
  frame_cnn: {arch: vgg, weights: random, width_div: 16, size: 64}
ddpg: {hidden: [16, 12], batch_size: 8, buffer_size: 100}
"#;

fn write_exp(dir: &Path, threads: usize) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join("tiny_sim.yaml");
    std::fs::write(&p, TINY.replace("THREADS", &threads.to_string())).unwrap();
    p
}

fn run(exp: &Path, out: &Path) -> PathBuf {
    run_ok(o2a().arg("run").arg(exp).arg("--out").arg(out));
    out.join("tiny_sim").join("seed3")
}

#[test]
fn tiny_sim_experiment_runs_deterministically_and_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let a = run(&write_exp(&tmp.path().join("a"), 2), &tmp.path().join("ra"));
    let metrics = std::fs::read_to_string(a.join("metrics.csv")).unwrap();
    for m in [
        "o2a_pool5",
        "o2a_fc6",
        "baseline_1",
        "baseline_2",
        "oracle",
        "demonstration",
    ] {
        assert!(metrics.contains(m), "{m} missing from metrics:\n{metrics}");
    }
    let table = std::fs::read_to_string(a.join("table.md")).unwrap();
    assert!(
        table.contains("| oracle |") && table.contains("Table 4.5"),
        "{table}"
    );
    // the oracle's reward is its completion: Pearson exactly 1
    assert!(
        metrics.contains("oracle,0,0,top_pearson,1")
            || metrics.contains("oracle,1,0,top_pearson,1"),
        "{metrics}"
    );
    let traj = std::fs::read_to_string(a.join("trajectories.csv")).unwrap();
    // top-1 run x 3 episodes x 13 positions x 5 methods + header
    assert_eq!(traj.lines().count(), 1 + 5 * 3 * 13);

    // one thread: identical results, to the byte
    let b = run(&write_exp(&tmp.path().join("b"), 1), &tmp.path().join("rb"));
    for f in ["metrics.csv", "episodes.csv", "trajectories.csv"] {
        let x = std::fs::read_to_string(a.join(f)).unwrap();
        let y = std::fs::read_to_string(b.join(f)).unwrap();
        assert_eq!(x, y, "{f} differs between sim.threads 2 and 1");
    }

    // interrupt: forget one finished unit and mark the run unfinished
    std::fs::remove_file(b.join("checkpoints/baseline_2/run1.json")).unwrap();
    let meta = std::fs::read_to_string(b.join("run.json")).unwrap();
    std::fs::write(
        b.join("run.json"),
        meta.replace("\"complete\"", "\"running\"")
            .replace("\"Complete\"", "\"Running\""),
    )
    .unwrap();
    let before = std::fs::read_to_string(b.join("metrics.csv")).unwrap();
    run(&write_exp(&tmp.path().join("b"), 1), &tmp.path().join("rb"));
    let after = std::fs::read_to_string(b.join("metrics.csv")).unwrap();
    assert_eq!(before, after, "resumed metrics.csv differs");
}

fn both(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    assert!(!out.status.success());
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

#[test]
fn sim_config_errors_name_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("bad.yaml");
    std::fs::write(
        &p,
        "kind: sim\nsim:\n  task: reach\n  methods: [o2a_pool6]\n",
    )
    .unwrap();
    let out = o2a().arg("validate").arg(&p).output().unwrap();
    let err = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!out.status.success());
    assert!(
        err.contains("sim.methods.0") && err.contains("o2a_pool5"),
        "{err}"
    );
    std::fs::write(
        &p,
        "kind: sim\nsim:\n  task: reach\n  methods: [oracle]\nddpg:\n  gama: 0.9\n",
    )
    .unwrap();
    let err = both(o2a().arg("validate").arg(&p));
    assert!(err.contains("gama") && err.contains("gamma"), "{err}");
    std::fs::write(
        &p,
        "kind: sim\nsim:\n  task: reach\n  methods: [oracle]\nddpg:\n  gamma: 1.5\n",
    )
    .unwrap();
    let err = both(o2a().arg("validate").arg(&p));
    assert!(
        err.contains("ddpg.gamma") && err.contains("[0, 1]"),
        "{err}"
    );
    std::fs::write(
        &p,
        "kind: sim\nsim:\n  task: reach\n  methods: [o2a_pool5]\n",
    )
    .unwrap();
    let err = both(o2a().arg("validate").arg(&p));
    assert!(err.contains("extractor"), "{err}");
}

#[test]
fn graded_clips_score_against_the_demonstration() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("tiny_graded.yaml");
    std::fs::write(
        &p,
        "kind: graded\nsim:\n  task: reach\n  shift: V\n  render_size: 48\n  extents: [0.0, 1.0]\n  methods: [baseline_2, oracle]\n",
    )
    .unwrap();
    let out = tmp.path().join("r");
    let text = run_ok(o2a().arg("run").arg(&p).arg("--out").arg(&out));
    assert!(
        text.contains("| baseline_2 |") && text.contains("| oracle |"),
        "{text}"
    );
    let m = std::fs::read_to_string(out.join("tiny_graded/seed0/metrics.csv")).unwrap();
    // the clip that attempts nothing completes nothing; the full one completes the reach
    let get = |variant: &str, seed: u64, metric: &str| -> f64 {
        m.lines()
            .find(|l| l.starts_with(&format!("tiny_graded,{variant},{seed},0,{metric},")))
            .and_then(|l| l.rsplit(',').next())
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!(get("clips", 0, "completion").abs() < 0.05);
    assert!(get("clips", 1, "completion") > 0.5);
    assert_eq!(get("oracle", 1, "reward"), get("clips", 1, "completion"));
    // HOG of the finished reach is nearer the demonstration than the unmoved arm
    assert!(get("baseline_2", 1, "reward") > get("baseline_2", 0, "reward"));
}

#[test]
fn compare_exits_non_zero_on_a_regression() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = write_exp(&tmp.path().join("e"), 2);
    // a finished run to compare
    let text = std::fs::read_to_string(&exp)
        .unwrap()
        .replace("runs: 2", "runs: 1")
        .replace("top_k: 1", "top_k: 1")
        .replace(
            "[o2a_pool5, o2a_fc6, baseline_1, baseline_2, oracle]",
            "[oracle]",
        );
    std::fs::write(&exp, text).unwrap();
    let results = tmp.path().join("res");
    run(&exp, &results);
    let metrics = std::fs::read_to_string(results.join("tiny_sim/seed3/metrics.csv")).unwrap();
    let line = metrics
        .lines()
        .find(|l| l.contains(",pearson_mean,"))
        .unwrap();
    let value: f64 = line.rsplit(',').next().unwrap().parse().unwrap();
    let baseline = |v: f64| {
        format!(
            r#"{{"machine": "test", "date": "d", "commit": "c", "metrics": [{{"experiment": "tiny_sim", "variant": "oracle", "metric": "pearson_mean", "value": {v}, "tolerance": 0.01}}]}}"#
        )
    };
    let b = tmp.path().join("baseline.json");
    std::fs::write(&b, baseline(value + 0.005)).unwrap();
    let ok = o2a().arg("compare").arg(&results).arg(&b).output().unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stdout)
    );
    std::fs::write(&b, baseline(value + 0.5)).unwrap();
    let bad = o2a().arg("compare").arg(&results).arg(&b).output().unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stdout).contains("REGRESSION"));
}

#[test]
fn a_real_demonstration_drives_the_thesis_scene() {
    // The human-hand recording under M (§4.3.2), a reduced protocol.
    if o2a_data::search::thesis_demos_for_tests().is_none() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("tiny_real.yaml");
    let body = TINY
        .replace("THREADS", "2")
        .replace(
            "  shift: V\n",
            "  shift: M\n  demo: thesis\n  scene: thesis\n",
        )
        .replace(
            "  methods: [o2a_pool5, o2a_fc6, baseline_1, baseline_2, oracle]",
            "  methods: [o2a_pool5, baseline_2, oracle]",
        );
    std::fs::write(&p, body).unwrap();
    let out = tmp.path().join("r");
    run_ok(o2a().arg("run").arg(&p).arg("--out").arg(&out));
    let dir = out.join("tiny_real").join("seed3");
    let table = std::fs::read_to_string(dir.join("table.md")).unwrap();
    assert!(
        table.contains("thesis-demos/reach/human_0deg")
            && table.contains("shift I of the thesis scene"),
        "{table}"
    );
    // No scripted demonstration, so no demonstration completion row.
    let metrics = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
    assert!(!metrics.contains("demonstration,"), "{metrics}");
    // The recording's checksum is recorded under its data-relative name.
    let meta = std::fs::read_to_string(dir.join("run.json")).unwrap();
    assert!(meta.contains("\"thesis-demos/reach/human_0deg\""), "{meta}");
    let cfg = std::fs::read_to_string(dir.join("config.yaml")).unwrap();
    assert!(
        cfg.contains("scene: thesis") && cfg.contains("demo: Thesis"),
        "{cfg}"
    );

    // Reach-push has no recording: the error names the file and the fix.
    std::fs::write(
        &p,
        "kind: sim\nsim:\n  task: reach_push\n  demo: thesis\n  methods: [oracle]\n  runs: 1\n  top_k: 1\n  episodes: 1\n  steps: 4\n",
    )
    .unwrap();
    let err = both(o2a().arg("run").arg(&p).arg("--out").arg(&out));
    assert!(
        err.contains("tiny_real.yaml") && err.contains("reach_push") && err.contains("simulator"),
        "{err}"
    );
}
