//! A resolved experiment written as `config.yaml` reads back as the same
//! typed experiment, so reports read run configs as types, never by
//! searching their text; every committed run's config reads back too.

use std::path::{Path, PathBuf};

use o2a_experiment::{Experiment, load_experiment};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn yaml_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_experiment_round_trips_through_its_resolved_yaml() {
    let root = workspace().join("experiments");
    let mut files = yaml_files(&root);
    files.extend(yaml_files(&root.join("nightly")));
    assert!(files.len() > 30, "{} experiment files", files.len());
    for f in &files {
        let mut exp = load_experiment(f, &[]).unwrap();
        let text = exp.to_yaml();
        let back = Experiment::from_resolved_yaml(f, &text)
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        exp.source_file = PathBuf::new();
        assert_eq!(back, exp, "{}", f.display());
        assert_eq!(back.to_yaml(), text, "{}", f.display());
    }
}

#[test]
fn every_committed_run_config_reads_as_an_experiment() {
    let results = workspace().join("results");
    let mut n = 0;
    let mut bad = vec![];
    for exp in std::fs::read_dir(&results).unwrap().filter_map(|e| e.ok()) {
        let Ok(runs) = std::fs::read_dir(exp.path()) else {
            continue;
        };
        for run in runs.filter_map(|e| e.ok()) {
            let p = run.path().join("config.yaml");
            if let Ok(text) = std::fs::read_to_string(&p) {
                if let Err(e) = Experiment::from_resolved_yaml(&p, &text) {
                    bad.push(e.to_string());
                }
                n += 1;
            }
        }
    }
    assert!(n > 20, "{n} run configs");
    assert!(bad.is_empty(), "{} of {n}:\n{}", bad.len(), bad.join("\n"));
}

#[test]
fn a_config_of_another_version_names_the_file_and_the_fix() {
    let e = Experiment::from_resolved_yaml(Path::new("r/config.yaml"), "name: x\nkind: sim\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("r/config.yaml") && e.contains("--force"), "{e}");
}

/// A schema addition must not change the `config.yaml` of experiments that
/// do not use it, or every finished run of them would be refused as "run
/// with another config" (`o2a run` compares the two): the leaderboard
/// section is written only by leaderboard experiments.
#[test]
fn only_leaderboards_write_a_leaderboard_section() {
    let root = workspace().join("experiments");
    for f in yaml_files(&root) {
        let exp = load_experiment(&f, &[]).unwrap();
        let is_board = exp.leaderboard().is_some();
        assert_eq!(
            exp.to_yaml().lines().any(|l| l.starts_with("leaderboard:")),
            is_board,
            "{}",
            f.display()
        );
    }
}

/// Reading a committed run's `config.yaml` and writing it again keeps every
/// line it had, in order (the typed [`Experiment`] loses nothing); a config
/// written before a field existed gains that field's default and nothing
/// else. Most runs rewrite byte-identically.
#[test]
fn committed_run_configs_rewrite_without_losing_a_line() {
    let results = workspace().join("results");
    let (mut same, mut grown) = (0, 0);
    for exp in std::fs::read_dir(&results).unwrap().filter_map(|e| e.ok()) {
        let Ok(runs) = std::fs::read_dir(exp.path()) else {
            continue;
        };
        for run in runs.filter_map(|e| e.ok()) {
            let p = run.path().join("config.yaml");
            let Ok(text) = std::fs::read_to_string(&p) else {
                continue;
            };
            let again = Experiment::from_resolved_yaml(&p, &text).unwrap().to_yaml();
            if again == text {
                same += 1;
                continue;
            }
            let mut new = again.lines();
            for line in text.lines() {
                assert!(
                    new.any(|l| l == line),
                    "{}: the rewritten config lost or moved `{line}`",
                    p.display()
                );
            }
            grown += 1;
        }
    }
    assert!(
        same > 20 && same > 4 * grown,
        "{same} identical, {grown} grown"
    );
}

/// The kind and its section travel together: a `config.yaml` whose kind
/// does not match its sections is refused, naming the section.
#[test]
fn a_config_whose_kind_and_section_disagree_is_refused() {
    let f = workspace().join("experiments/sim_reach_I.yaml");
    let text = load_experiment(&f, &[]).unwrap().to_yaml();
    assert!(text.contains("\nkind: sim\n"));
    let p = Path::new("r/config.yaml");
    let e = Experiment::from_resolved_yaml(p, &text.replace("\nkind: sim\n", "\nkind: analysis\n"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("r/config.yaml") && e.contains("`kind: analysis` experiment has a sim section"),
        "{e}"
    );
    let graded =
        Experiment::from_resolved_yaml(p, &text.replace("\nkind: sim\n", "\nkind: graded\n"))
            .unwrap();
    assert_eq!(graded.kind(), o2a_experiment::ExperimentKind::Graded);
    assert!(graded.sim().is_some());
    let e = Experiment::from_resolved_yaml(p, &text.replace("\nkind: sim\n", "\nkind: pretrain\n"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("pretrain"), "{e}");
}
