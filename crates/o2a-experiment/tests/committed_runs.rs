//! Every committed run is the run of its experiment file as it stands: `o2a
//! run` (and so `make thesis`) shows it instead of refusing it as "a
//! finished run of a different configuration", from this checkout, whatever
//! checkout ran it, and computed by committed code (no `+dirty` commit).
//! A run whose file changed since lists here, with why, until it is rerun.

use std::path::Path;

use o2a_core::results::check_finished_config;
use o2a_experiment::load_experiment;

/// Runs whose experiment file changed after they were committed.
const STALE: [(&str, &str); 0] = [];

#[test]
fn every_committed_run_is_its_experiment_file_as_it_stands() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // Paths in a resolved config are as `o2a run` from the checkout's root
    // writes them (this test binary has no other test to disturb).
    std::env::set_current_dir(&root).unwrap();
    let mut files: Vec<_> = std::fs::read_dir("experiments")
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    let (mut checked, mut refused, mut stale_ok) = (0, vec![], vec![]);
    let mut other_seeds = 0;
    for f in &files {
        let exp = load_experiment(f, &[]).unwrap();
        let dir = Path::new("results").join(&exp.name).join("seed0");
        if !dir.join("run.json").is_file() {
            continue;
        }
        checked += 1;
        let ok = check_finished_config(&dir, &exp.to_yaml()).is_ok();
        let stale = STALE.iter().any(|(n, _)| *n == exp.name);
        match (ok, stale) {
            (false, false) => refused.push(exp.name.clone()),
            (true, true) => stale_ok.push(exp.name.clone()),
            _ => {}
        }
        // Its other seeds (`o2a run FILE --seed N`, `make ... SEEDS=`): each
        // the file as it stands under that seed.
        for seed in seeds_of(dir.parent().unwrap())
            .into_iter()
            .filter(|s| *s != 0)
        {
            let d = dir.with_file_name(format!("seed{seed}"));
            other_seeds += 1;
            let seeded = load_experiment(f, &[format!("seed={seed}")]).unwrap();
            if check_finished_config(&d, &seeded.to_yaml()).is_err() {
                refused.push(d.display().to_string());
            }
        }
    }
    eprintln!("{checked} committed runs, and {other_seeds} runs of another seed");
    assert!(checked > 60, "{checked} committed runs");
    // Every committed run, with or without an experiment file, was computed
    // by committed code: its run.json's commit has no `+dirty`, and the
    // program that ran it was built from that commit (each of its `builds`,
    // where run.json names them).
    let mut dirty = vec![];
    let mut other_build = vec![];
    let runs = std::fs::read_dir("results")
        .unwrap()
        .filter_map(|e| std::fs::read_dir(e.ok()?.path()).ok())
        .flatten()
        .filter_map(|r| r.ok());
    for run in runs {
        let meta = run.path().join("run.json");
        if let Ok(text) = std::fs::read_to_string(&meta) {
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            if v["git_commit"]
                .as_str()
                .is_some_and(|c| c.ends_with("+dirty"))
            {
                dirty.push(meta.display().to_string());
            }
            let builds = v["builds"].as_array().map_or(&[][..], Vec::as_slice);
            if builds.iter().any(|b| *b != v["git_commit"]) {
                other_build.push(format!("{}: {}", meta.display(), v["builds"]));
            }
        }
    }
    assert!(
        dirty.is_empty(),
        "committed results from a tree with uncommitted changes (rerun them at a clean commit): {dirty:?}"
    );
    assert!(
        other_build.is_empty(),
        "committed results from a program not built from their commit (rebuild at the commit and rerun them): {other_build:?}"
    );
    assert!(
        refused.is_empty(),
        "committed runs that are not their experiment file as it stands (rerun them, or list them in STALE with why): {refused:?}"
    );
    assert!(
        stale_ok.is_empty(),
        "rerun since: remove from STALE: {stale_ok:?}"
    );
}

/// The seeds of the finished and unfinished runs under `results/<name>/`
/// (its `seed<N>/` folders), in order.
fn seeds_of(dir: &Path) -> Vec<u64> {
    let mut v: Vec<u64> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(|e| {
            e.ok()?
                .file_name()
                .to_str()?
                .strip_prefix("seed")?
                .parse()
                .ok()
        })
        .collect();
    v.sort();
    v
}

/// Runs with their own make target, outside `make thesis`, and why.
const OUTSIDE_THESIS: [(&str, &str); 1] = [(
    "leaderboard",
    "the reward leaderboard, not a thesis table: `make leaderboard`",
)];

/// `make thesis` regenerates every committed run: each results/<name> is
/// the output of an experiment file that `make -n thesis` names (dry run:
/// make prints the commands, running only its own recursive calls).
#[test]
fn make_thesis_regenerates_every_committed_run() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::process::Command::new("make")
        .args(["-n", "thesis", "O2A=o2a"])
        .current_dir(&root)
        .output()
        .expect("make (CI installs it)");
    assert!(
        out.status.success(),
        "make -n thesis: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let named: std::collections::BTreeSet<&str> = text
        .split(|c: char| c.is_whitespace() || c == ';' || c == '&')
        .filter_map(|w| w.strip_prefix("experiments/")?.strip_suffix(".yaml"))
        .collect();
    assert!(
        named.len() > 60,
        "make -n thesis names {} experiment files",
        named.len()
    );
    let mut missing = vec![];
    for e in std::fs::read_dir(root.join("results"))
        .unwrap()
        .filter_map(|e| e.ok())
    {
        let name = e.file_name().to_string_lossy().into_owned();
        if !e.path().join("seed0/run.json").is_file()
            || OUTSIDE_THESIS.iter().any(|(n, _)| *n == name)
        {
            continue;
        }
        if !named.contains(name.as_str()) {
            missing.push(name.clone());
        }
        // Another seed's run: a line of the dry run runs the file with it.
        for seed in seeds_of(&e.path()).into_iter().filter(|s| *s != 0) {
            let file = format!("experiments/{name}.yaml");
            let flag = format!("\"--seed {seed}\"");
            if !text.lines().any(|l| l.contains(&file) && l.contains(&flag)) {
                missing.push(format!("{name} seed {seed}"));
            }
        }
    }
    missing.sort();
    assert!(
        missing.is_empty(),
        "committed runs that `make thesis` does not regenerate: {missing:?}"
    );
}

/// The oracle's reward is task completion in the learner's world, so its
/// units learn the same wherever only what the reward sees differs: the
/// demonstration, the other methods, the shifts that change the
/// demonstrator or what a camera sees (I, V, Obj, Obj+V, BG and M leave the
/// learner's dynamics as they are; L-L and L-R move its goal, which
/// `world.json` records). Committed sim runs that share the learner's world
/// (`world.json`), seed and learning settings must hold the same oracle rows
/// in `episodes.csv`: a run whose rows differ from its peers' was not
/// computed by the code that computed theirs. (Thirteen `*_simdemo` runs of
/// 2026-12-21 were such runs: every method moved, the oracle included.)
#[test]
fn the_oracle_learns_the_same_where_only_the_reward_s_inputs_differ() {
    use o2a_experiment::{Spec, StateMode};
    use std::collections::BTreeMap;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut groups: BTreeMap<String, Vec<(String, String)>> = BTreeMap::new();
    for e in std::fs::read_dir(root.join("experiments")).unwrap() {
        let f = e.unwrap().path();
        if f.extension().is_none_or(|x| x != "yaml") {
            continue;
        }
        let file_exp = load_experiment(&f, &[]).unwrap();
        // Each committed seed of it (seed0 and any `--seed N`'s).
        for seed in seeds_of(&root.join("results").join(&file_exp.name)) {
            let exp = load_experiment(&f, &[format!("seed={seed}")]).unwrap();
            let Spec::Sim(s) = &exp.spec else { continue };
            let dir = root
                .join("results")
                .join(&exp.name)
                .join(format!("seed{seed}"));
            let (Ok(world), Ok(episodes)) = (
                std::fs::read_to_string(dir.join("world.json")),
                std::fs::read_to_string(dir.join("episodes.csv")),
            ) else {
                continue;
            };
            let oracle: String = episodes
                .lines()
                .filter(|l| l.starts_with("oracle,"))
                .map(|l| format!("{l}\n"))
                .collect();
            if oracle.is_empty() {
                continue;
            }
            // What the oracle's units depend on, and nothing else.
            let frames = match s.state {
                StateMode::Image => format!("{:?}", s.frame_cnn),
                StateMode::Proprio => String::new(),
            };
            let key = format!(
                "{world} seed {} {:?} {frames} {:?}",
                exp.seed,
                (
                    s.task,
                    s.degree,
                    s.scene,
                    s.runs,
                    s.episodes,
                    s.steps,
                    s.reward,
                    s.dense_frames,
                    s.state,
                    s.render_size
                ),
                s.ddpg
            );
            groups
                .entry(key)
                .or_default()
                .push((format!("{} seed {seed}", exp.name), oracle));
        }
    }
    let shared: Vec<_> = groups.values().filter(|g| g.len() > 1).collect();
    assert!(
        shared.iter().map(|g| g.len()).sum::<usize>() >= 30,
        "committed sim runs that share a learner: {shared:?}"
    );
    let mut odd = vec![];
    for g in shared {
        let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
        for (_, rows) in g {
            *counts.entry(rows).or_default() += 1;
        }
        if counts.len() == 1 {
            continue;
        }
        let names: Vec<&str> = g.iter().map(|(n, _)| n.as_str()).collect();
        // The runs off the rows most of the group holds; without a strict
        // majority, the group as a whole.
        let top = *counts.values().max().unwrap();
        let most: Vec<&str> = counts
            .iter()
            .filter(|(_, c)| **c == top)
            .map(|(r, _)| *r)
            .collect();
        if most.len() > 1 {
            odd.push(format!("{names:?} disagree"));
            continue;
        }
        for (name, rows) in g {
            if rows != most[0] {
                odd.push(format!("{name} (against {names:?})"));
            }
        }
    }
    odd.sort();
    assert!(
        odd.is_empty(),
        "committed runs whose oracle learned otherwise than in their peers (rerun them at a clean commit: scripts/rerun_committed.sh): {odd:?}"
    );
}

/// The commit from which each method name has its own seed streams
/// (`SimMethod::seed_index`); before it every name outside
/// `SimMethod::NAMES` had index 99, `o2a_logits` (and `baseline_r_mixed_5c`)
/// on `o2a_mixed_5c`'s streams (experiments/README.md, "Seeds").
const DISTINCT_STREAMS_SINCE: &str = "5678d52450486304356a67b0f03299179c0ba638";

/// Committed runs computed before that commit with a learner whose seed index
/// it changed: their rows of that method are not independent samples. Each
/// leaves the list when rerun (`scripts/rerun_committed.sh --take`). Empty
/// since 2026-12-24: all 33 were rerun (README, "Using it").
const SHARED_STREAMS: [&str; 0] = [];

/// The committed sim runs with a learner whose seed index changed at
/// [`DISTINCT_STREAMS_SINCE`] when it landed (every run with `o2a_logits`,
/// and `sim_reach_V_i3d`): the test must find at least these, or it reads
/// nothing.
const REINDEXED_RUNS: usize = 33;

/// Every committed sim or STO run whose methods' seed indexes changed at
/// [`DISTINCT_STREAMS_SINCE`] and whose commit comes before it is listed in
/// [`SHARED_STREAMS`], and no run computed since is.
#[test]
fn runs_seeded_on_shared_streams_are_listed_until_rerun() {
    use o2a_experiment::{SimMethod, Spec};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // The index each name had before: its place in NAMES, else 99.
    let before = |n: &str| {
        SimMethod::NAMES
            .iter()
            .position(|m| *m == n)
            .map_or(99, |i| i as u64)
    };
    let (mut changed, mut unlisted, mut rerun) = (0, vec![], vec![]);
    for e in std::fs::read_dir(root.join("experiments")).unwrap() {
        let f = e.unwrap().path();
        if f.extension().is_none_or(|x| x != "yaml") {
            continue;
        }
        let exp = load_experiment(&f, &[]).unwrap();
        let methods = match &exp.spec {
            Spec::Sim(s) => &s.methods,
            Spec::Sto(s) => &s.methods,
            _ => continue,
        };
        if methods
            .iter()
            .all(|m| SimMethod::seed_index(&m.name()) == before(&m.name()))
        {
            continue;
        }
        let meta = root.join("results").join(&exp.name).join("seed0/run.json");
        let Ok(text) = std::fs::read_to_string(&meta) else {
            continue;
        };
        changed += 1;
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        let commit = v["git_commit"].as_str().unwrap().to_string();
        let out = std::process::Command::new("git")
            .args([
                "merge-base",
                "--is-ancestor",
                DISTINCT_STREAMS_SINCE,
                &commit,
            ])
            .current_dir(&root)
            .output()
            .expect("git (CI clones the repository)");
        let since = match out.status.code() {
            Some(0) => true,
            Some(1) => false,
            _ => panic!(
                "git merge-base {DISTINCT_STREAMS_SINCE} {commit} ({}): {}; a shallow clone lacks the history this test reads",
                meta.display(),
                String::from_utf8_lossy(&out.stderr)
            ),
        };
        let listed = SHARED_STREAMS.contains(&exp.name.as_str());
        if !since && !listed {
            unlisted.push(exp.name.clone());
        } else if since && listed {
            rerun.push(exp.name.clone());
        }
    }
    assert!(
        changed >= REINDEXED_RUNS,
        "only {changed} committed runs with a learner whose seed index changed, {REINDEXED_RUNS} expected: are experiments/ and results/ there?"
    );
    assert!(
        unlisted.is_empty(),
        "committed runs on the shared seed streams, not listed in SHARED_STREAMS (rerun them, or list them): {unlisted:?}"
    );
    assert!(
        rerun.is_empty(),
        "rerun since: remove from SHARED_STREAMS: {rerun:?}"
    );
}
