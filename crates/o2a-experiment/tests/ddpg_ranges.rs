//! The `ddpg:` section of an experiment file and the learner's own
//! `DdpgConfig::validate` accept exactly the same values (they once
//! disagreed: `ou_theta: 1.5` passed the learner and failed the file; the
//! file is now checked by that one rule, and this guards the path from the
//! file's YAML to it), a refused value is located at its `ddpg.` key, and
//! the file's defaults are the learner's (Table 4.4) for 20 episodes.

use std::path::Path;

use o2a_experiment::load_experiment;
use o2a_learners::ddpg::DdpgConfig;
use proptest::prelude::*;

fn sim_file(dir: &Path) -> std::path::PathBuf {
    let p = dir.join("s.yaml");
    std::fs::write(
        &p,
        "name: s\nkind: sim\nsim: {task: reach, episodes: 20, methods: [oracle]}\n",
    )
    .unwrap();
    p
}

/// `field = value` through the experiment file, and through the learner.
fn both(field: &str, value: f64) -> (bool, bool) {
    let dir = tempfile::tempdir().unwrap();
    let file = sim_file(dir.path());
    let set = format!("ddpg.{field}={value}");
    let by_file = load_experiment(&file, &[set]).is_ok();
    let mut c = DdpgConfig::default();
    match field {
        "actor_lr" => c.actor_lr = value,
        "critic_lr" => c.critic_lr = value,
        "gamma" => c.gamma = value,
        "tau" => c.tau = value,
        "ou_theta" => c.ou_theta = value,
        "ou_sigma" => c.ou_sigma = value,
        "noise_decay_episodes" => c.noise_decay_episodes = value,
        "noise_final" => c.noise_final = value,
        "batch_size" => c.batch_size = value as usize,
        "buffer_size" => c.buffer_size = value as usize,
        "updates_per_step" => c.updates_per_step = value as usize,
        other => panic!("{other}"),
    }
    (by_file, c.validate().is_ok())
}

const REAL: [&str; 8] = [
    "actor_lr",
    "critic_lr",
    "gamma",
    "tau",
    "ou_theta",
    "ou_sigma",
    "noise_decay_episodes",
    "noise_final",
];
const COUNTS: [&str; 3] = ["batch_size", "buffer_size", "updates_per_step"];

#[test]
fn the_edges_agree() {
    for f in REAL {
        for v in [
            -1.0,
            0.0,
            1e-9,
            0.5,
            1.0,
            1.0 + 1e-9,
            1.5,
            10.0,
            10.5,
            1e9,
            2e9,
        ] {
            let (a, b) = both(f, v);
            assert_eq!(a, b, "ddpg.{f} = {v}: experiment file {a}, learner {b}");
        }
    }
    for f in COUNTS {
        for v in [0.0, 1.0, 64.0, 100.0, 101.0, 10_000.0, 10_000_001.0] {
            let (a, b) = both(f, v);
            assert_eq!(a, b, "ddpg.{f} = {v}: experiment file {a}, learner {b}");
        }
    }
}

#[test]
fn the_files_defaults_are_the_learners() {
    let dir = tempfile::tempdir().unwrap();
    let exp = load_experiment(&sim_file(dir.path()), &[]).unwrap();
    // 20 episodes: the file's noise decay over them is the learner's 20.
    assert_eq!(exp.sim().unwrap().ddpg, DdpgConfig::default());
    let exp = load_experiment(&sim_file(dir.path()), &["sim.episodes=7".into()]).unwrap();
    assert_eq!(exp.sim().unwrap().ddpg.noise_decay_episodes, 7.0);
}

#[test]
fn a_refused_value_is_located_at_its_key_with_the_learners_range() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.yaml");
    std::fs::write(
        &p,
        "name: s\nkind: sim\nsim: {task: reach, methods: [oracle]}\nddpg:\n  gamma: 0.9\n  ou_theta: 1.5\n",
    )
    .unwrap();
    let e = load_experiment(&p, &[]).unwrap_err().to_string();
    assert!(
        e.contains("'ddpg.ou_theta'")
            && e.contains("s.yaml:6:3")
            && e.contains("1.5 must be in [0, 1]"),
        "{e}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 512,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261215),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn any_value_is_judged_alike(i in 0usize..8, v in -2.0f64..12.0) {
        let (a, b) = both(REAL[i], v);
        prop_assert_eq!(a, b, "ddpg.{} = {}", REAL[i], v);
    }
}
