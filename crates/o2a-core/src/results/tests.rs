//! Unit tests of `results.rs`.

use super::*;

/// A checksum record from (name, sha256) pairs.
fn m(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
    pairs
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
}

#[test]
fn interrupted_run_resumes_and_finished_run_refuses() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("exp/seed0");
    let (run, how) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(how, Opened::Fresh);
    assert!(run.meta.weights_sha256.is_empty());
    run.save_checkpoint("unit-1", b"done").unwrap();
    drop(run); // killed here

    let err = RunDir::open(&dir, "exp", "seed0", 0, "a: 2\n").unwrap_err();
    assert!(matches!(err, ResultsError::ConfigChanged { .. }), "{err}");

    let (mut run, how) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(how, Opened::Resumed);
    assert_eq!(run.meta.resumed, 1);
    assert_eq!(
        run.load_checkpoint("unit-1").unwrap().as_deref(),
        Some(&b"done"[..])
    );
    assert_eq!(run.load_checkpoint("unit-2").unwrap(), None);
    let rows = vec![MetricRow {
        experiment: "exp".into(),
        variant: "pool5".into(),
        seed: 0,
        step: 0,
        metric: "eval/ari".into(),
        value: 0.25,
    }];
    run.finish(&rows).unwrap();
    assert_eq!(read_metrics_csv(&dir.join("metrics.csv")).unwrap(), rows);
    drop(run);
    let err = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap_err();
    assert!(
        err.to_string().contains("already holds a finished run"),
        "{err}"
    );
}

#[test]
fn metrics_csv_has_the_long_format_header() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("m.csv");
    write_metrics_csv(
        &p,
        &[MetricRow {
            experiment: "e".into(),
            variant: "v".into(),
            seed: 1,
            step: 2,
            metric: "m".into(),
            value: 0.5,
        }],
    )
    .unwrap();
    assert_eq!(
        fs::read_to_string(&p).unwrap(),
        "experiment,variant,seed,step,metric,value\ne,v,1,2,m,0.5\n"
    );
}

/// A second writer of a live run folder is refused (it used to treat the
/// live run as interrupted and redo its work); a killed writer's lock is
/// taken over.
#[test]
fn a_live_run_folder_is_locked() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("exp/seed0");
    let (first, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    let e = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("being written by another o2a"), "{e}");
    assert!(e.contains(&format!("pid {}", std::process::id())), "{e}");
    drop(first);
    assert!(!dir.join(".lock").exists());
    // a stale lock: a pid that cannot exist on this host
    std::fs::write(
        dir.join(".lock"),
        format!("pid 4294967 host {} since x\n", host_name()),
    )
    .unwrap();
    let (_again, how) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(how, Opened::Resumed);
}

/// Checkpoints (run states, metrics) go through serde_json; a resumed
/// run must read back exactly what it wrote (without serde_json's
/// `float_roundtrip` feature, -0.9840412802847753 came back ...752).
#[test]
fn json_floats_round_trip_bit_identically() {
    let mut v = vec![-0.9840412802847753f64];
    let mut x = 0.123456789f64;
    for _ in 0..10_000 {
        x = (x * 3.9 * (1.0 - x)).fract(); // a logistic map: varied mantissas
        v.push(x - 0.5);
    }
    let text = serde_json::to_string(&v).unwrap();
    let back: Vec<f64> = serde_json::from_str(&text).unwrap();
    for (a, b) in v.iter().zip(&back) {
        assert_eq!(a.to_bits(), b.to_bits(), "{a} came back {b}");
    }
}

/// A changed source file makes the record dirty; a rewritten result does
/// not. A build's record (`git::BUILD_SOURCES`) is dirty only for the
/// sources it compiles, not for an edited README.
#[test]
fn dirty_means_the_code_differs() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let git = |args: &[&str]| crate::git::git_in(d, args).expect("git");
    git(&["init", "-q"]);
    std::fs::create_dir_all(d.join("results/x")).unwrap();
    std::fs::create_dir_all(d.join("crates")).unwrap();
    std::fs::write(d.join("crates/src.rs"), "a").unwrap();
    std::fs::write(d.join("README.md"), "a").unwrap();
    std::fs::write(d.join("results/x/run.json"), "1").unwrap();
    git(&["add", "."]);
    git(&[
        "-c",
        "user.name=t",
        "-c",
        "user.email=t@t",
        "commit",
        "-qm",
        "c",
    ]);
    let head = git(&["rev-parse", "HEAD"]);
    let build = || crate::git::checkout_commit(d, &crate::git::BUILD_SOURCES).unwrap();
    assert_eq!(git_commit_in(d), head);
    assert_eq!(build(), head);
    std::fs::remove_file(d.join("results/x/run.json")).unwrap();
    assert_eq!(
        git_commit_in(d),
        head,
        "a rewritten result is not dirty code"
    );
    std::fs::write(d.join("README.md"), "b").unwrap();
    assert_eq!(git_commit_in(d), format!("{head}+dirty"));
    assert_eq!(build(), head, "the build compiles no README");
    std::fs::write(d.join("crates/src.rs"), "b").unwrap();
    assert_eq!(build(), format!("{head}+dirty"));
    // Outside a checkout there is no commit.
    let bare = tempfile::tempdir().unwrap();
    assert_eq!(
        crate::git::checkout_commit(bare.path(), &crate::git::BUILD_SOURCES),
        None
    );
}

#[test]
fn line_diff_shows_changed_lines_only() {
    let d = line_diff("a: 1\nb: 2\nc: 3\n", "a: 1\nb: 5\nc: 3\nd: 4\n");
    assert_eq!(d, "- b: 2\n+ b: 5\n+ d: 4");
}

/// A finished run shown for a changed config would print another
/// config's table (the run used to exit 0 with the old table).
#[test]
fn a_finished_run_of_another_config_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("exp/seed0");
    let (mut run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\nb: 2\n").unwrap();
    run.finish(&[]).unwrap();
    check_finished_config(&dir, "a: 1\nb: 2\n").unwrap();
    let e = check_finished_config(&dir, "a: 1\nb: 3\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("finished run of a different configuration"),
        "{e}"
    );
    assert!(e.contains("- b: 2\n+ b: 3"), "{e}");
    assert!(e.contains("--force"), "{e}");
}

#[test]
fn a_resume_refuses_changed_inputs() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("exp/seed0");
    {
        let (mut run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
        run.check_and_record(
            Inputs::Dataset,
            m(&[("reach/a", "aaaa"), ("push/b", "bbbb")]),
        )
        .unwrap();
        run.check_and_record(Inputs::Weights, m(&[("w.safetensors", "1111")]))
            .unwrap();
    } // killed before finishing
    let (mut run, how) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(how, Opened::Resumed);
    // Unchanged inputs resume.
    run.check_and_record(
        Inputs::Dataset,
        m(&[("reach/a", "aaaa"), ("push/b", "bbbb")]),
    )
    .unwrap();
    let e = run
        .check_and_record(
            Inputs::Dataset,
            m(&[("reach/a", "cccc"), ("push/c", "dddd")]),
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("data changed"), "{e}");
    assert!(e.contains("reach/a: sha256 aaaa -> cccc"), "{e}");
    assert!(
        e.contains("push/b removed") && e.contains("push/c added"),
        "{e}"
    );
    assert!(e.contains("--force"), "{e}");
    let e = run
        .check_and_record(Inputs::Weights, m(&[("w.safetensors", "2222")]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("weights changed"), "{e}");
    assert!(e.contains("w.safetensors: sha256 1111 -> 2222"), "{e}");
    // Another weights file (a checkpoint) is added to the record.
    run.check_and_record(Inputs::Weights, m(&[("epoch_001.safetensors", "3333")]))
        .unwrap();
    assert_eq!(run.meta.weights_sha256.len(), 2);
    // The record still names what the run started with.
    let meta: RunMeta =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(meta.dataset_checksums["reach/a"], "aaaa");
    assert_eq!(meta.weights_sha256["w.safetensors"], "1111");
    assert_eq!(meta.weights_sha256["epoch_001.safetensors"], "3333");
}

#[test]
fn a_run_with_two_datasets_checks_each_against_its_own_record() {
    // Fig 6.2: the main set, then the supplementary set, in one run.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("exp/seed0");
    {
        let (mut run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
        run.check_and_record(Inputs::Dataset, m(&[("reach/a", "aaaa")]))
            .unwrap();
        run.check_and_record(Inputs::Supplementary, m(&[("move/x", "xxxx")]))
            .unwrap();
    }
    let meta = std::fs::read_to_string(dir.join("run.json")).unwrap();
    assert!(
        meta.contains("\"reach/a\": \"aaaa\"")
            && meta.contains("\"supplementary/move/x\": \"xxxx\""),
        "{meta}"
    );
    let (mut run, how) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(how, Opened::Resumed);
    run.check_and_record(Inputs::Dataset, m(&[("reach/a", "aaaa")]))
        .unwrap();
    run.check_and_record(Inputs::Supplementary, m(&[("move/x", "xxxx")]))
        .unwrap();
    let e = run
        .check_and_record(Inputs::Supplementary, m(&[("move/x", "yyyy")]))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("supplementary data changed") && e.contains("move/x: sha256 xxxx -> yyyy"),
        "{e}"
    );
    // The main set's record is untouched by the supplementary check.
    let e = run
        .check_and_record(
            Inputs::Dataset,
            m(&[("reach/a", "aaaa"), ("push/b", "bbbb")]),
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("push/b added") && !e.contains("move/x"), "{e}");
}

/// A run committed from another checkout names the installed weights under
/// that checkout's path; it is the same configuration here, while any other
/// difference (or a hand-edited `config.yaml`) is still refused.
#[test]
fn a_finished_run_from_another_checkout_is_recognised() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("exp/seed0");
    let there =
        "a: 1\nframe_cnn:\n  weights:\n    path: /tmp/rerunC/vendor/weights/e.safetensors\n";
    let (mut run, _) = RunDir::open(&dir, "exp", "seed0", 0, there).unwrap();
    run.finish(&[]).unwrap();
    let here = "a: 1\nframe_cnn:\n  weights:\n    path: vendor/weights/e.safetensors\n";
    check_finished_config(&dir, here).unwrap();
    let other_file = here.replace("e.safetensors", "f.safetensors");
    assert!(check_finished_config(&dir, &other_file).is_err());
    let other_field = here.replace("a: 1", "a: 2");
    assert!(check_finished_config(&dir, &other_field).is_err());
    // config.yaml is no longer the one run.json recorded
    std::fs::write(dir.join("config.yaml"), here).unwrap();
    assert!(check_finished_config(&dir, here).is_err());
}

/// Weights recorded under another checkout's path are checked here too.
#[test]
fn a_resume_checks_weights_recorded_under_another_checkout() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("exp/seed0");
    {
        let (mut run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
        run.check_and_record(
            Inputs::Weights,
            m(&[("/tmp/rerunC/vendor/weights/e.safetensors", "1111")]),
        )
        .unwrap();
    }
    // as runs recorded them before the keys were unrooted
    let meta = dir.join("run.json");
    let text = std::fs::read_to_string(&meta).unwrap();
    let old = text.replace("\"vendor/weights/", "\"/tmp/rerunC/vendor/weights/");
    assert_ne!(old, text);
    std::fs::write(&meta, old).unwrap();
    let (mut run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    run.check_and_record(
        Inputs::Weights,
        m(&[("vendor/weights/e.safetensors", "1111")]),
    )
    .unwrap();
    let e = run
        .check_and_record(
            Inputs::Weights,
            m(&[("vendor/weights/e.safetensors", "2222")]),
        )
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("vendor/weights/e.safetensors: sha256 1111 -> 2222"),
        "{e}"
    );
}

/// A thread count only schedules a run's independent units: a finished run
/// is shown, and an interrupted one resumes, on another count; any other
/// change to the section is still refused, and so is a `threads:` line
/// deeper in the file (another field of that name, not the section's).
#[test]
fn another_thread_count_is_the_same_run() {
    let tmp = tempfile::tempdir().unwrap();
    let two = "kind: sim\nsim:\n  runs: 10\n  threads: 2\n  methods:\n  - oracle\n";
    let done = tmp.path().join("done/seed0");
    let (mut run, _) = RunDir::open(&done, "done", "seed0", 0, two).unwrap();
    run.finish(&[]).unwrap();
    check_finished_config(&done, &two.replace("threads: 2", "threads: 16")).unwrap();
    assert!(check_finished_config(&done, &two.replace("runs: 10", "runs: 9")).is_err());
    let nested = two.replace("  threads: 2\n", "  x:\n    threads: 2\n");
    let (mut run, _) = RunDir::open(&tmp.path().join("n/seed0"), "n", "seed0", 0, &nested).unwrap();
    run.finish(&[]).unwrap();
    assert!(
        check_finished_config(
            &tmp.path().join("n/seed0"),
            &nested.replace("threads: 2", "threads: 3")
        )
        .is_err()
    );

    let part = tmp.path().join("part/seed0");
    drop(RunDir::open(&part, "part", "seed0", 0, two).unwrap());
    let (_, opened) = RunDir::open(
        &part,
        "part",
        "seed0",
        0,
        &two.replace("threads: 2", "threads: 1"),
    )
    .unwrap();
    assert_eq!(opened, Opened::Resumed);
}

/// run.json names the machine a run began on, once per change: a resume
/// on the same machine adds nothing, one after another machine (or after a
/// run.json from before the field) adds this one.
#[test]
fn run_json_records_each_machine_that_worked_on_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("exp/seed0");
    let here = crate::machine::fingerprint();
    let (run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(run.meta.machines, vec![here.clone()]);
    drop(run);
    let (run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(run.meta.machines, vec![here.clone()]);
    let read = |d: &Path| -> RunMeta {
        serde_json::from_str(&fs::read_to_string(d.join("run.json")).unwrap()).unwrap()
    };
    assert_eq!(read(&dir).machines, vec![here.clone()]);

    // As if the run had begun on another machine.
    let mut meta = run.meta.clone();
    meta.machines = vec!["x86_64, another CPU, 64 cores".into()];
    drop(run);
    fs::write(dir.join("run.json"), serde_json::to_string(&meta).unwrap()).unwrap();
    let (run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(
        run.meta.machines,
        vec!["x86_64, another CPU, 64 cores".to_string(), here.clone()]
    );
    drop(run);

    // A run.json from before the field: the earlier sessions' machine is unknown.
    let mut text: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    text.as_object_mut().unwrap().remove("machines");
    fs::write(dir.join("run.json"), text.to_string()).unwrap();
    assert!(read(&dir).machines.is_empty());
    let (run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(run.meta.machines, vec![NOT_RECORDED.to_string(), here]);
}

/// run.json names the build of the program that computed a run, once per
/// change, like its machines: a resume by the same build adds nothing, one
/// by another build (or after a run.json from before the field) adds it.
/// The build is process-wide, so this is the one test that names one.
#[test]
fn run_json_records_each_build_that_worked_on_the_run() {
    let this = "0123456789abcdef0123456789abcdef01234567";
    crate::program::set_build(this);
    assert_eq!(crate::program::build(), Some(this));
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("exp/seed0");
    let (run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(run.meta.builds, vec![this.to_string()]);
    drop(run);
    let (run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(run.meta.builds, vec![this.to_string()]);

    // As if another build (an edited tree's) had begun the run.
    let mut meta = run.meta.clone();
    meta.builds = vec![format!("{this}+dirty")];
    drop(run);
    fs::write(dir.join("run.json"), serde_json::to_string(&meta).unwrap()).unwrap();
    let (run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(
        run.meta.builds,
        vec![format!("{this}+dirty"), this.to_string()]
    );
    drop(run);

    // A run.json from before the field: the earlier sessions' build is unknown.
    let mut text: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    text.as_object_mut().unwrap().remove("builds");
    fs::write(dir.join("run.json"), text.to_string()).unwrap();
    let (run, _) = RunDir::open(&dir, "exp", "seed0", 0, "a: 1\n").unwrap();
    assert_eq!(
        run.meta.builds,
        vec![NOT_RECORDED.to_string(), this.to_string()]
    );
}

#[test]
fn runs_differing_only_in_their_seed_are_one_experiment() {
    let a = "kind: sim\nseed: 0\nextractor:\n  weights:\n    kind: random\n    seed: 0\nsim:\n  threads: 2\n  frame_cnn:\n    path: /tmp/x/vendor/weights/e.safetensors\n";
    // Another seed, thread count and checkout: the same experiment.
    let b = a
        .replace("\nseed: 0\n", "\nseed: 7\n")
        .replace("threads: 2", "threads: 16")
        .replace("/tmp/x/vendor", "vendor");
    assert!(same_run_but_seed(a, &b));
    // The network's own seed is part of the experiment, not the run's seed.
    let c = a.replace("    seed: 0\n", "    seed: 1\n");
    assert_ne!(a, c);
    assert!(!same_run_but_seed(a, &c));
    // Any other edit too.
    assert!(!same_run_but_seed(a, &a.replace("kind: sim", "kind: sto")));
}
