//! End-to-end run of a tiny real-robot experiment (`kind: sto`, §4.4 in
//! simulation): the metrics are recomputed by executing the saved optimal
//! sequence and the scripted initial one in `o2a-envs` directly; the same
//! seed gives the same bytes on 1 and 2 threads; an interrupted run resumes
//! to the same bytes; the report writes Figs 4.23-4.24; bad sections get
//! located errors.

mod common;

use common::{o2a, run_ok};
use o2a_envs::robot::{self, RobotEnv, RobotTask, Shift};
use std::path::{Path, PathBuf};

const TINY: &str = r#"
kind: sto
name: real_push_V
seed: 5
sto:
  task: push
  shift: V
  demo: simulator
  runs: 2
  iterations: 2
  candidates: 3
  patience: 5
  waypoints: 4
  steps: 16
  render_size: 48
  threads: THREADS
  methods: [baseline_2, oracle]
"#;

fn run(root: &Path, threads: usize) -> PathBuf {
    std::fs::create_dir_all(root).unwrap();
    let p = root.join("tiny_sto.yaml");
    std::fs::write(&p, TINY.replace("THREADS", &threads.to_string())).unwrap();
    run_ok(
        o2a()
            .arg("run")
            .arg(&p)
            .arg("--out")
            .arg(root.join("results")),
    );
    root.join("results").join("real_push_V").join("seed5")
}

/// The value of `metric` for `variant` at seed `seed` in a metrics.csv.
fn metric(csv: &str, variant: &str, seed: u64, metric: &str) -> f64 {
    csv.lines()
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|f| f.len() >= 6 && f[1] == variant && f[2] == seed.to_string() && f[4] == metric)
        .unwrap_or_else(|| panic!("{variant}/{seed}/{metric} missing:\n{csv}"))[5]
        .parse()
        .unwrap()
}

#[test]
fn tiny_sto_run_matches_a_replay_is_deterministic_and_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let a = run(&tmp.path().join("a"), 2);
    let metrics = std::fs::read_to_string(a.join("metrics.csv")).unwrap();

    // Replay, outside the runner: the saved optimal sequence and the
    // scripted initial one, in the learning world of push under V.
    let (_, learn) = robot::domains(RobotTask::Push, Shift::V);
    let mut env = RobotEnv::new(learn).unwrap();
    let init_offset = o2a_envs::robot::default_init_offset(RobotTask::Push);
    let (initial, _) = robot::scripted_waypoints(RobotTask::Push, init_offset, 4);
    let initial_completion = env.execute(&initial, 16, None).unwrap().completion;
    for m in ["baseline_2", "oracle"] {
        for r in 0..2u64 {
            let seq: Vec<Vec<f64>> = serde_json::from_str(
                &std::fs::read_to_string(a.join(format!("checkpoints/{m}/run{r}_sequence.json")))
                    .unwrap(),
            )
            .unwrap();
            let w: Vec<[f64; 6]> = seq.iter().map(|r| std::array::from_fn(|j| r[j])).collect();
            let c = env.execute(&w, 16, None).unwrap().completion;
            assert_eq!(metric(&metrics, m, r, "completion"), c, "{m} run {r}");
            assert_eq!(
                metric(&metrics, m, r, "initial_completion"),
                initial_completion,
                "{m} run {r}"
            );
        }
    }
    // the oracle's cost is (1 - completion)^2, and STO never lets it rise
    let oracle_cost = metric(&metrics, "oracle", 0, "cost");
    let oracle_c = metric(&metrics, "oracle", 0, "completion");
    assert!((oracle_cost - (1.0 - oracle_c).powi(2)).abs() < 1e-12);
    assert!(oracle_cost <= metric(&metrics, "oracle", 0, "initial_cost"));
    // 1 initial + 2 iterations x 3 candidates per run
    assert_eq!(metric(&metrics, "oracle", 1, "executions"), 7.0);
    let iters = std::fs::read_to_string(a.join("iterations.csv")).unwrap();
    assert_eq!(iters.lines().count(), 1 + 2 * 2 * 7);
    for f in ["snapshots/demonstration.png", "snapshots/oracle_run0.png"] {
        let img = image::open(a.join(f)).unwrap();
        assert_eq!(img.height(), 48, "{f}");
    }
    let demo = metric(&metrics, "demonstration", 5, "completion");
    assert!(demo > 0.7, "scripted demonstration completion {demo}");

    // one thread: the same bytes
    let b = run(&tmp.path().join("b"), 1);
    for f in ["metrics.csv", "iterations.csv"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs between 2 threads and 1"
        );
    }

    // interrupt: forget one finished unit and mark the run unfinished
    std::fs::remove_file(b.join("checkpoints/baseline_2/run1.json")).unwrap();
    common::mark_unfinished(&b);
    run(&tmp.path().join("b"), 1);
    assert_eq!(
        std::fs::read(a.join("metrics.csv")).unwrap(),
        std::fs::read(b.join("metrics.csv")).unwrap(),
        "resumed metrics.csv differs"
    );

    // the report: Figs 4.24 and 4.23 and the computed claim
    let reports = tmp.path().join("reports");
    run_ok(
        o2a()
            .args(["report", "--results"])
            .arg(tmp.path().join("a/results"))
            .arg("--out")
            .arg(&reports),
    );
    let page = std::fs::read_to_string(reports.join("real_robot.md")).unwrap();
    assert!(page.contains("| push | V | simulator |"), "{page}");
    for f in ["figures/fig_4_24.png", "figures/fig_4_24.svg"] {
        assert!(reports.join(f).is_file(), "{f}");
    }
    let readme = std::fs::read_to_string(reports.join("README.md")).unwrap();
    assert!(readme.contains("§4.4: O2A's reward"), "{readme}");
}

/// A run killed (SIGKILL) while a unit's per-iteration checkpoint exists
/// resumes from it to the bytes of a run never interrupted.
#[test]
fn a_killed_sto_run_resumes_from_its_checkpoint_bit_identically() {
    let tmp = tempfile::tempdir().unwrap();
    let slow = TINY
        .replace("iterations: 2", "iterations: 6")
        .replace("patience: 5", "patience: 50")
        .replace("methods: [baseline_2, oracle]", "methods: [baseline_2]")
        .replace("THREADS", "1");
    let write = |root: &Path| {
        std::fs::create_dir_all(root).unwrap();
        let p = root.join("tiny_sto.yaml");
        std::fs::write(&p, &slow).unwrap();
        p
    };
    let whole = tmp.path().join("whole");
    run_ok(
        o2a()
            .arg("run")
            .arg(write(&whole))
            .arg("--out")
            .arg(whole.join("results")),
    );
    let killed = tmp.path().join("killed");
    let exp = write(&killed);
    let dir = killed.join("results/real_push_V/seed5");
    let ckpt = dir.join("checkpoints/baseline_2/run0.bin");
    let mut child = o2a()
        .arg("run")
        .arg(&exp)
        .arg("--out")
        .arg(killed.join("results"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while !ckpt.exists() {
        assert!(
            t0.elapsed().as_secs() < 120,
            "no checkpoint appeared in 120 s"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before a checkpoint was seen"
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !dir.join("checkpoints/baseline_2/run1.json").exists(),
        "killed too late to test a resume"
    );
    run_ok(
        o2a()
            .arg("run")
            .arg(&exp)
            .arg("--out")
            .arg(killed.join("results")),
    );
    let meta = std::fs::read_to_string(dir.join("run.json")).unwrap();
    assert!(meta.contains("\"resumed\": 1"), "{meta}");
    let whole_dir = whole.join("results/real_push_V/seed5");
    for f in ["metrics.csv", "iterations.csv"] {
        assert_eq!(
            std::fs::read(whole_dir.join(f)).unwrap(),
            std::fs::read(dir.join(f)).unwrap(),
            "{f}: resumed run differs"
        );
    }
}

#[test]
fn sto_sections_get_located_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("bad.yaml");
    let check = |text: &str, want: &[&str]| {
        std::fs::write(&p, text).unwrap();
        let out = o2a().arg("validate").arg(&p).output().unwrap();
        let err = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!out.status.success(), "{text}");
        for w in want {
            assert!(err.contains(w), "missing '{w}' in:\n{err}");
        }
    };
    // sweep runs only I, V and M (§4.4)
    check(
        "kind: sto\nsto:\n  task: sweep\n  shift: Obj\n  methods: [oracle]\n",
        &["bad.yaml", "sto.shift", "I, V, M"],
    );
    check(
        "kind: sto\nsto:\n  task: hammr\n  methods: [oracle]\n",
        &["sto.task", "hammer"],
    );
    check(
        "kind: sto\nsto:\n  task: push\n  noise_std: -1\n  methods: [oracle]\n",
        &["sto.noise_std"],
    );
    check(
        "kind: sto\nsto:\n  task: push\n  candidate: 8\n",
        &["candidate", "candidates"],
    );
    check("kind: sto\n", &["sto", "task"]);
    check(
        "kind: sim\nsim:\n  task: reach\n  methods: [oracle]\nsto:\n  task: push\n",
        &["only `kind: sto`"],
    );
}

#[test]
fn every_real_robot_experiment_file_validates() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments");
    let mut n = 0;
    for e in std::fs::read_dir(&root).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if name.starts_with("real_") && name.ends_with(".yaml") {
            run_ok(o2a().arg("validate").arg(&p));
            n += 1;
        }
    }
    // 6 shifts for push and hammer, 3 for sweep and strike (§4.4)
    assert_eq!(n, 18);
}
