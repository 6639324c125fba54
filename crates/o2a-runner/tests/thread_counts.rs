//! The same config and seed give the same results on any thread count: a
//! DDPG (sim) and an STO run, each at 1 and 3 threads, write the same bytes
//! (the units are independent; o2a_runner::units). What lets a run's
//! identity leave `threads:` out (o2a_core::results).

use std::path::Path;

use o2a_experiment::load_experiment;
use o2a_runner::{NoProgress, RunOptions};

/// Runs `yaml` with `<section>.threads=<threads>` under `root` and returns
/// its run folder.
fn run(root: &Path, yaml: &str, section: &str, threads: usize) -> std::path::PathBuf {
    let f = root.join("exp.yaml");
    std::fs::write(&f, yaml).unwrap();
    let exp = load_experiment(&f, &[format!("{section}.threads={threads}")]).unwrap();
    let opts = RunOptions {
        results_root: root.join(format!("results{threads}")),
    };
    o2a_runner::run(&exp, &opts, &NoProgress).unwrap().dir
}

fn same_outputs(a: &Path, b: &Path, files: &[&str]) {
    for f in files {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs between 1 and 3 threads");
    }
}

#[test]
fn a_sim_run_is_the_same_on_one_and_three_threads() {
    // Reach, the scripted demonstration, HOG and the oracle (no weights);
    // DDPG updates from the 17th transition on.
    let yaml = "name: t\nkind: sim\nseed: 3\nsim:\n  task: reach\n  shift: V\n  demo: simulator\n  runs: 3\n  top_k: 2\n  episodes: 2\n  steps: 40\n  methods: [baseline_2, oracle]\nddpg:\n  batch_size: 16\n";
    let tmp = tempfile::tempdir().unwrap();
    let one = run(tmp.path(), yaml, "sim", 1);
    let three = run(tmp.path(), yaml, "sim", 3);
    same_outputs(
        &one,
        &three,
        &["episodes.csv", "metrics.csv", "trajectories.csv"],
    );
}

#[test]
fn an_sto_run_is_the_same_on_one_and_three_threads() {
    let yaml = "name: o\nkind: sto\nseed: 3\nsto:\n  task: push\n  shift: I\n  demo: simulator\n  runs: 3\n  candidates: 3\n  iterations: 2\n  waypoints: 3\n  steps: 8\n  methods: [baseline_2, oracle]\n";
    let tmp = tempfile::tempdir().unwrap();
    let one = run(tmp.path(), yaml, "sto", 1);
    let three = run(tmp.path(), yaml, "sto", 3);
    same_outputs(&one, &three, &["iterations.csv", "metrics.csv"]);
}
