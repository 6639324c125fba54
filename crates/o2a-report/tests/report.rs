//! `o2a report` regenerates the same bytes from the same results (a snapshot
//! of determinism), and its README gives verdicts from the metrics.

use std::collections::BTreeMap;
use std::path::Path;

use o2a_core::results::{MetricRow, RunMeta, RunStatus, write_metrics_csv};
use o2a_experiment::task::{Shift, Task};

/// The resolved `config.yaml` a run of the project's experiment `file` writes.
fn resolved_config(file: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../experiments")
        .join(file);
    o2a_experiment::load_experiment(&p, &[]).unwrap().to_yaml()
}

fn metric_row(experiment: &str, variant: &str, seed: u64, metric: &str, value: f64) -> MetricRow {
    MetricRow::summary(experiment, variant, seed, metric, value)
}

/// A finished run's `run.json`.
fn write_run_json(dir: &Path, experiment: &str, started: &str, finished: &str) {
    let meta = RunMeta {
        experiment: experiment.into(),
        run_id: "seed0".into(),
        seed: 0,
        git_commit: "abc".into(),
        status: RunStatus::Complete,
        started: started.into(),
        finished: Some(finished.into()),
        resumed: 0,
        dataset_checksums: BTreeMap::new(),
        config_sha256: "0".into(),
        weights_sha256: Default::default(),
        error: None,
        machines: vec![],
        builds: vec![],
    };
    std::fs::write(dir.join("run.json"), serde_json::to_string(&meta).unwrap()).unwrap();
}

fn fake_sim_run(root: &Path, task: &str, shift: &str, o2a_rho: f64) {
    fake_sim_run_with(root, task, shift, o2a_rho, 0.6);
}

/// A finished simulation run whose O2A (pool5) reached `o2a_completion`.
fn fake_sim_run_with(root: &Path, task: &str, shift: &str, o2a_rho: f64, o2a_completion: f64) {
    fake_sim_run_of(root, task, shift, "o2a_pool5", o2a_rho, o2a_completion);
}

/// The same, with O2A on the tap `o2a` (e.g. `o2a_mixed_5c`).
fn fake_sim_run_of(
    root: &Path,
    task: &str,
    shift: &str,
    o2a: &str,
    o2a_rho: f64,
    o2a_completion: f64,
) {
    let name = format!("sim_{task}_{shift}");
    let dir = root.join(&name).join("seed0");
    std::fs::create_dir_all(&dir).unwrap();
    write_run_json(&dir, &name, "2026-12-13T00:00:00Z", "2026-12-13T00:01:00Z");
    std::fs::write(
        dir.join("config.yaml"),
        resolved_config(&format!("sim_{task}_{shift}.yaml")),
    )
    .unwrap();
    std::fs::write(dir.join("table.md"), format!("# {name}\n")).unwrap();
    std::fs::write(
        dir.join("episodes.csv"),
        "method,run,episode,reward,completion,noise_scale\n",
    )
    .unwrap();
    let mut traj = String::from("method,run,episode,reward,step,x,y\n");
    for m in [o2a, "oracle"] {
        for ep in 0..7 {
            for t in 0..5 {
                traj.push_str(&format!(
                    "{m},1,{ep},{},{t},{},{}\n",
                    -(ep as f64),
                    0.1 * t as f64,
                    0.05 * (ep * t) as f64
                ));
            }
        }
    }
    std::fs::write(dir.join("trajectories.csv"), traj).unwrap();
    let row = |variant: &str, seed: u64, metric: &str, value: f64| {
        metric_row(&name, variant, seed, metric, value)
    };
    let rows = vec![
        row(o2a, 1, "top_completion", o2a_completion),
        row(o2a, 0, "completion_mean", o2a_completion),
        row(o2a, 0, "completion_std", 0.1),
        row(o2a, 0, "pearson_mean", o2a_rho),
        row(o2a, 0, "pearson_std", 0.05),
        row("baseline_1", 0, "completion_mean", 0.2),
        row("baseline_1", 0, "completion_std", 0.1),
        row("baseline_2", 0, "completion_mean", 0.7),
        row("baseline_2", 0, "completion_std", 0.1),
        row("oracle", 1, "top_completion", 0.9),
        row("oracle", 0, "completion_mean", 0.9),
        row("oracle", 0, "completion_std", 0.02),
    ];
    write_metrics_csv(&dir.join("metrics.csv"), &rows).unwrap();
}

fn reference(task: Task, shift: Shift, method: &str) -> Option<(f64, f64)> {
    (task == Task::Reach && shift == Shift::I && method == "o2a_pool5").then_some((0.8567, 0.0079))
}

fn fake_analysis_run(root: &Path) {
    let dir = root.join("table_x").join("seed0");
    std::fs::create_dir_all(&dir).unwrap();
    write_run_json(&dir, "table_x", "s", "f");
    std::fs::write(
        dir.join("config.yaml"),
        resolved_config("table_3_6_thesis_demos_layers.yaml"),
    )
    .unwrap();
    std::fs::write(dir.join("table.md"), "# table_x\n| Layer | ARI |\n").unwrap();
    let row = |variant: &str, seed: u64, metric: &str, value: f64| {
        metric_row("table_x", variant, seed, metric, value)
    };
    // Two clustering seeds (ARI 0.05, 0.07: 0.06 ± 0.01); reach is nearer
    // push (0.95) than itself (0.9): intra > inter fails.
    let rows = vec![
        row("Baseline-R", 0, "data/dim", 8192.0),
        row("Baseline-R", 0, "eval/ari", 0.05),
        row("Baseline-R", 1, "eval/ari", 0.07),
        row("Baseline-R", 0, "eval/cosine/reach/reach", 0.9),
        row("Baseline-R", 0, "eval/cosine/reach/push", 0.95),
        row("Baseline-R", 0, "eval/cosine/push/reach", 0.95),
        row("Baseline-R", 0, "eval/cosine/push/push", 0.97),
        row("fc6+fc7 (random weights)", 0, "eval/ari", 0.2),
    ];
    write_metrics_csv(&dir.join("metrics.csv"), &rows).unwrap();
    std::fs::write(
        dir.join("pca_pool5.csv"),
        "id,class,pc1,pc2,pc3\n# explained variance ratio: 0.5 0.3 0.1\na,reach,1,2,3\nb,push,-1,0.5,2\nc,reach,0.3,-2,1\n",
    )
    .unwrap();
}

#[test]
fn reports_are_deterministic_and_judge_the_claims() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    fake_analysis_run(&results);
    fake_sim_run(&results, "reach", "I", 0.8);
    fake_sim_run(&results, "reach", "V", 0.3);
    // The simulated-demonstration variants of I, Obj+V and Obj: judged
    // apart, their shifts in the thesis's order (Obj before Obj+V, though
    // `sim_reach_ObjV_simdemo` sorts before `sim_reach_Obj_simdemo`).
    fake_sim_run(&results, "reach", "I_simdemo", 0.9);
    fake_sim_run(&results, "reach", "ObjV_simdemo", 0.2);
    fake_sim_run(&results, "reach", "Obj_simdemo", 0.6);
    let a = tmp.path().join("a");
    let b = tmp.path().join("b");
    let wa = o2a_report::generate(&results, &a, &reference).unwrap();
    o2a_report::generate(&results, &b, &reference).unwrap();
    assert!(wa.files.len() >= 8, "{:?}", wa.files);
    for f in &wa.files {
        let rel = f.strip_prefix(&a).unwrap();
        assert_eq!(
            std::fs::read(f).unwrap(),
            std::fs::read(b.join(rel)).unwrap(),
            "{} differs between two generations",
            rel.display()
        );
    }
    assert!(
        std::fs::read_to_string(a.join("table_x.md"))
            .unwrap()
            .starts_with("# table_x")
    );
    for f in [
        "figures/pca_table_x_pool5_2d.png",
        "figures/pca_table_x_pool5_3d.svg",
        "figures/fig_4_7_reach.png",
        "figures/fig_4_7_reach.svg",
        "figures/traj_sim_reach_I_o2a_pool5.png",
        "figures/rewards_sim_reach_I.svg",
    ] {
        assert!(a.join(f).exists(), "{f} missing");
    }
    let png = image_size(&a.join("figures/fig_4_7_reach.png"));
    assert_eq!(png, (900, 520));
    let readme = std::fs::read_to_string(a.join("README.md")).unwrap();
    // rho 0.8 under I but 0.3 under V: the ρ > 0.5 claim does not hold, 1 of 2
    assert!(
        readme.contains("does not hold (ours, o2a_pool5: 1 of 2 shifts above 0.5; I 0.80, V 0.30)"),
        "{readme}"
    );
    // o2a 0.6 vs baseline_2 0.7: not better than both under any shift
    assert!(
        readme.contains("(ours, o2a_pool5: better than both under 0 of 2 shifts)"),
        "{readme}"
    );
    assert!(
        readme.contains("| reach, from the simulator's demonstration: O2A rewards correlate with the oracle, ρ > 0.5 under every shift (Table 4.5) | does not hold (ours, o2a_pool5: 2 of 3 shifts above 0.5; I 0.90, Obj 0.60, ObjV 0.20) |"),
        "{readme}"
    );
    assert!(
        readme.contains("push: O2A vs baselines and oracle (Fig 4.7, Table 4.5) | not yet run"),
        "{readme}"
    );
    // One file per thesis table, the thesis's numbers first.
    let t36 = std::fs::read_to_string(a.join("table_3_6.md")).unwrap();
    assert!(t36.contains("| Baseline-R | 8192 | 0.07 |"), "{t36}");
    assert!(
        t36.contains("| table_x | thesis-demos (real): reach, push | C3D (paper profile, 16 frames), seeded random weights (seed 0): Baseline-R, no pre-training | Baseline-R (pool5, random weights) | 8192 | 0.06 ± 0.01 | 0.07 |"),
        "{t36}"
    );
    assert!(
        !t36.contains("fc6+fc7"),
        "concatenations are Table 3.7's: {t36}"
    );
    let t37 = std::fs::read_to_string(a.join("table_3_7.md")).unwrap();
    assert!(
        t37.contains("| fc6+fc7 (random weights) | — | 0.20 ± 0.00 | — |"),
        "{t37}"
    );
    let t38 = std::fs::read_to_string(a.join("table_3_8.md")).unwrap();
    assert!(
        t38.contains("| reach | 0.9873 | 0.9870 | 0.9870 |"),
        "{t38}"
    );
    assert!(t38.contains("intra > inter does not hold"), "{t38}");
    assert!(
        readme.contains("| table_x: intra-class cosine similarity exceeds inter-class (Table 3.8) | does not hold (ours: 0 of 1 taps) |"),
        "{readme}"
    );
    assert!(t38.contains("| reach | 0.9000 | 0.9500 |"), "{t38}");
    assert!(readme.contains("[Table 3.6](table_3_6.md)"), "{readme}");
    let t45 = std::fs::read_to_string(a.join("table_4_5.md")).unwrap();
    assert!(
        t45.contains("| o2a_pool5 | 0.800 ± 0.050 / 0.857 ± 0.008 | 0.300 ± 0.050 / — |"),
        "{t45}"
    );
    // The simulated-demonstration variant stands in its own section, after
    // the real demonstrations' tables, with the shifts it ran.
    let (real, simulated) = t45
        .split_once("# The same, learning from the simulator's demonstration")
        .expect("a simulated-demonstration section");
    assert!(!real.contains("0.900 ± 0.050"), "{t45}");
    assert!(
        simulated.contains("## reach, from the simulator's demonstration (`sim_reach_<shift>_simdemo`)\n\n| method | I | Obj | ObjV |\n"),
        "{t45}"
    );
    assert!(
        simulated.contains(
            "| o2a_pool5 | 0.900 ± 0.050 / 0.857 ± 0.008 | 0.600 ± 0.050 / — | 0.200 ± 0.050 / — |"
        ),
        "{t45}"
    );
    let csv = std::fs::read_to_string(a.join("table_4_5.csv")).unwrap();
    assert!(
        csv.contains(
            "reach,o2a_pool5,I,0.800000,0.050000,0.600000,0.100000,0.856700,0.007900,real,1\n"
        ) && csv.contains(
            "reach,o2a_pool5,I,0.900000,0.050000,0.600000,0.100000,0.856700,0.007900,simulated,1\n"
        ),
        "{csv}"
    );
}

#[test]
fn pretraining_sets_set_the_networks_side_by_side_and_judge_section_4_3_5() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    fake_sim_run(&results, "reach", "V", 0.3);
    // Under V the generic set's network completes more (0.5 vs 0.2), under
    // M less (0.3 vs 0.4); under I only the narrow companion exists.
    fake_sim_run_with(&results, "reach", "V_narrow", 0.1, 0.2);
    fake_sim_run_with(&results, "reach", "V_generic", 0.4, 0.5);
    fake_sim_run_with(&results, "reach", "M_narrow", 0.2, 0.4);
    fake_sim_run_with(&results, "reach", "M_generic", 0.2, 0.3);
    fake_sim_run_with(&results, "reach", "I_narrow", 0.7, 0.9);
    let out = tmp.path().join("out");
    o2a_report::generate(&results, &out, &reference).unwrap();
    let md = std::fs::read_to_string(out.join("pretraining_sets.md")).unwrap();
    assert!(
        md.contains(
            "| V (Fig 4.11) | — | 0.200 / 0.100 | — | 0.500 / 0.400 | — | 0.600 / 0.300 | fails |"
        ),
        "{md}"
    );
    assert!(
        md.contains(
            "| M (Fig 4.15) | not yet run | 0.400 / 0.200 | — | 0.300 / 0.200 | — | — | fails |"
        ),
        "{md}"
    );
    assert!(
        md.contains("| I (Fig 4.10) | not yet run | 0.900 / 0.700 | — | not yet run | not yet run | — | satisfactory |"),
        "{md}"
    );
    assert!(!md.contains("## push"), "{md}");
    // Fig 4.11: the narrow, the generic and the canonical O2A panels.
    assert_eq!(
        image_size(&out.join("figures/fig_4_11_reach.png")),
        (3 * 480, 480)
    );
    assert_eq!(
        image_size(&out.join("figures/fig_4_10_reach.png")),
        (480, 480)
    );
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains("| reach: pre-training on a generic action set beats a manipulation set under V, Obj+V and M (§4.3.5, Figs 4.11, 4.13, 4.15), task completion with pool5 | does not hold (ours, the CPU-profile C3D stand-ins, generic vs narrow: V 0.50 vs 0.20, M 0.30 vs 0.40; generic ahead under 1 of the 2 shifts run) |"),
        "{readme}"
    );
    // The fake runs learned with pool5 only: no fc6 verdict.
    assert!(!readme.contains("task completion with fc6"), "{readme}");
    // A companion's own taps get their trajectory maps and reward curves
    // (they are not Table 4.5's methods).
    assert!(
        readme.contains(
            "- sim_reach_V_narrow: [o2a_pool5](figures/traj_sim_reach_V_narrow_o2a_pool5.png)"
        ),
        "{readme}"
    );
    assert!(
        out.join("figures/traj_sim_reach_V_narrow_o2a_pool5.png")
            .is_file()
    );
    // The companions are not canonical: Table 4.5 has reach V only.
    let t45 = std::fs::read_to_string(out.join("table_4_5.md")).unwrap();
    assert!(t45.contains("| method | V |"), "{t45}");
}

/// A companion run's own taps (pool5 of a C3D stand-in beside the canonical
/// run's I3D mixed_5c) get their trajectory maps, though Table 4.5 lists
/// the canonical run's methods only.
#[test]
fn a_companion_runs_own_taps_get_their_trajectory_maps() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    fake_sim_run_of(&results, "reach", "V", "o2a_mixed_5c", 0.3, 0.6);
    fake_sim_run_of(&results, "reach", "V_narrow", "o2a_pool5", 0.1, 0.2);
    let out = tmp.path().join("reports");
    o2a_report::generate(&results, &out, &reference).unwrap();
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains(
            "- sim_reach_V_narrow: [o2a_pool5](figures/traj_sim_reach_V_narrow_o2a_pool5.png)"
        ),
        "{readme}"
    );
    assert!(readme.contains("- sim_reach_V: [o2a_mixed_5c]"), "{readme}");
    assert!(
        out.join("figures/traj_sim_reach_V_narrow_o2a_pool5.png")
            .is_file()
    );
}

/// Each sim run's page says which episode each top run's completion comes
/// from (the first highest-reward one) and counts those from episode 0.
#[test]
fn a_sim_page_names_the_episode_behind_each_completion_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    fake_sim_run_of(&results, "reach", "I", "o2a_pool5", 0.8, 0.6);
    // o2a_pool5's run 1: episodes 1 and 2 share the highest reward, the
    // first is kept (completion 0.6); the oracle's best is its episode 0.
    std::fs::write(
        results.join("sim_reach_I/seed0/episodes.csv"),
        "method,run,episode,reward,completion,noise_scale\n\
         o2a_pool5,1,0,-1.0,0.100000,1.0\n\
         o2a_pool5,1,1,-0.5,0.600000,0.9\n\
         o2a_pool5,1,2,-0.5,0.300000,0.8\n\
         o2a_pool5,0,0,-0.1,0.950000,1.0\n\
         oracle,1,0,-0.1,0.900000,1.0\n\
         oracle,1,1,-0.2,0.500000,0.9\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    o2a_report::generate(&results, &out, &reference).unwrap();
    let page = std::fs::read_to_string(out.join("sim_reach_I.md")).unwrap();
    assert!(
        page.contains("| o2a_pool5 | run 1: episode 1 (0.600) | 0 of 1 |"),
        "{page}"
    );
    assert!(
        page.contains("| oracle | run 1: episode 0 (0.900) | 1 of 1 |"),
        "{page}"
    );
    assert!(
        page.contains("1 of these 2 figures come from episode 0."),
        "{page}"
    );
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains("1 of 2 from episode 0 in the runs from the real demonstrations, 0 of 0 in those from the simulator's."),
        "{readme}"
    );
    // A figure its episodes do not bear out is said so, not counted.
    std::fs::write(
        results.join("sim_reach_I/seed0/episodes.csv"),
        "method,run,episode,reward,completion,noise_scale\n\
         o2a_pool5,1,0,-1.0,0.100000,1.0\n",
    )
    .unwrap();
    o2a_report::generate(&results, &out, &reference).unwrap();
    let page = std::fs::read_to_string(out.join("sim_reach_I.md")).unwrap();
    assert!(
        page.contains("run 1: episode 0 of completion 0.100, but the table's figure is 0.600"),
        "{page}"
    );
    assert!(
        page.contains("| oracle | run 1: not in episodes.csv | 0 of 1 |"),
        "{page}"
    );
}

#[test]
fn the_layout_verdict_names_each_task_and_counts_the_failures() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    // The oracle completes 0.9: O2A at 0.6 is no failure, at 0.2 it is one.
    fake_sim_run_with(&results, "reach", "LL", 0.1, 0.6);
    fake_sim_run_with(&results, "push", "LR", 0.1, 0.2);
    let out = tmp.path().join("out");
    o2a_report::generate(&results, &out, &reference).unwrap();
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains("| Layout shifts L-L / L-R: O2A fails (§4.3.6; failing: O2A's completion below half the oracle's) | does not hold (ours: 1 of 2 fail; push LR o2a_pool5 0.200 vs oracle 0.900, reach LL o2a_pool5 0.600 vs oracle 0.900) |"),
        "{readme}"
    );
    // No simulated-demonstration layout run: no line for them.
    assert!(
        !readme.contains("L-L / L-R, from the simulator's"),
        "{readme}"
    );
    // A layout run from the simulator's demonstration is judged apart.
    fake_sim_run_with(&results, "push", "LL_simdemo", 0.1, 0.3);
    o2a_report::generate(&results, &out, &reference).unwrap();
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains("| Layout shifts L-L / L-R, from the simulator's demonstration: O2A fails (§4.3.6; failing: O2A's completion below half the oracle's) | holds (ours: 1 of 1 fail; push LL o2a_pool5 0.300 vs oracle 0.900) |"),
        "{readme}"
    );
    assert!(readme.contains("| Layout shifts L-L / L-R: O2A fails (§4.3.6; failing: O2A's completion below half the oracle's) | does not hold (ours: 1 of 2 fail;"), "{readme}");
    // Push L-R under two more seeds, completing 0.8 each: over the three
    // seeds O2A's completion is (0.2 + 0.8 + 0.8) / 3 = 0.6, above half the
    // oracle's 0.9, so L-R no longer fails, and the line says over how many.
    fake_sim_seed(&results, "push", "LR", 1, 0.1, 0.8);
    fake_sim_seed(&results, "push", "LR", 2, 0.1, 0.8);
    o2a_report::generate(&results, &out, &reference).unwrap();
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains("| Layout shifts L-L / L-R: O2A fails (§4.3.6; failing: O2A's completion below half the oracle's) | does not hold (ours: 0 of 2 fail; push LR o2a_pool5 0.600 vs oracle 0.900, reach LL o2a_pool5 0.600 vs oracle 0.900; means over 3 seeds: push LR) | not separated under push LR; one seed: reach LL |"),
        "{readme}"
    );
    // Against the seeds' spread: push LR's gap, half the oracle's 0.9 minus
    // O2A's completion, is 0.25, -0.35, -0.35 (mean -0.15, sample std
    // sqrt(0.24 / 2) = 0.346); its 95% interval -0.15 ± 4.303 · 0.346 / √3
    // = [-1.011, 0.711] spans zero, and scipy says 23 seeds at this mean and
    // spread would separate it.
    let spread = std::fs::read_to_string(out.join("seed_spread.md")).unwrap();
    assert!(
        spread.contains(
            "| push LR | 0.250 | -0.350 | -0.350 | -0.150 | [-1.011, 0.711] | not separated | 23 |"
        ),
        "{spread}"
    );
    assert!(
        spread.contains("| reach LL | -0.150 | — | — | -0.150 | — | one seed | — |"),
        "{spread}"
    );
    assert!(
        readme.contains("[seed_spread.md](seed_spread.md)"),
        "{readme}"
    );
}

/// `fake_sim_run_of`'s run, as `o2a run --seed SEED` writes it: under
/// `seed<SEED>/`, its config's `seed:` set.
fn fake_sim_seed(root: &Path, task: &str, shift: &str, seed: u64, rho: f64, completion: f64) {
    let scratch = tempfile::tempdir().unwrap();
    fake_sim_run_of(scratch.path(), task, shift, "o2a_pool5", rho, completion);
    let name = format!("sim_{task}_{shift}");
    let from = scratch.path().join(&name).join("seed0");
    let config = std::fs::read_to_string(from.join("config.yaml")).unwrap();
    assert!(config.contains("\nseed: 0\n"));
    std::fs::write(
        from.join("config.yaml"),
        config.replace("\nseed: 0\n", &format!("\nseed: {seed}\n")),
    )
    .unwrap();
    let to = root.join(&name).join(format!("seed{seed}"));
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::rename(&from, &to).unwrap();
}

#[test]
fn the_pre_training_verdict_says_over_how_many_seeds_its_means_are() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    // V: both companions under seeds 0 and 1 (narrow completes 0.2 and 0.4,
    // mean 0.3; generic 0.5 and 0.7, mean 0.6). Obj+V: narrow under three
    // seeds (0.1, 0.2, 0.3: 0.2), generic under one (0.5). M: one seed each.
    for (seed, n, g) in [(0, 0.2, 0.5), (1, 0.4, 0.7)] {
        fake_sim_seed(&results, "reach", "V_narrow", seed, 0.1, n);
        fake_sim_seed(&results, "reach", "V_generic", seed, 0.4, g);
    }
    for (seed, n) in [(0, 0.1), (1, 0.2), (2, 0.3)] {
        fake_sim_seed(&results, "reach", "ObjV_narrow", seed, 0.1, n);
    }
    fake_sim_seed(&results, "reach", "ObjV_generic", 0, 0.4, 0.5);
    fake_sim_seed(&results, "reach", "M_narrow", 0, 0.2, 0.4);
    fake_sim_seed(&results, "reach", "M_generic", 0, 0.2, 0.3);
    let out = tmp.path().join("out");
    o2a_report::generate(&results, &out, &reference).unwrap();
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains("task completion with pool5 | does not hold (ours, the CPU-profile C3D stand-ins, generic vs narrow: V 0.60 vs 0.30, ObjV 0.50 vs 0.20, M 0.30 vs 0.40; generic ahead under 2 of the 3 shifts run; means over 2 seeds: V; over 3 seeds: ObjV narrow) | holds under V; one seed: ObjV, M |"),
        "{readme}"
    );
    // V's gap is 0.3 in both seeds: no spread, so its interval is the point
    // 0.3 and holds; Obj+V pairs only the seed both runs have, 0 (0.5 - 0.1).
    let spread = std::fs::read_to_string(out.join("seed_spread.md")).unwrap();
    assert!(
        spread.contains("| V | 0.300 | 0.300 | 0.300 | [0.300, 0.300] | holds | separated |"),
        "{spread}"
    );
    assert!(
        spread.contains("| ObjV | 0.400 | — | 0.400 | — | one seed | — |"),
        "{spread}"
    );
    let md = std::fs::read_to_string(out.join("pretraining_sets.md")).unwrap();
    assert!(
        md.contains("| V (Fig 4.11) | not yet run | 0.300 / 0.100 [2 seeds] | — | 0.600 / 0.400 [2 seeds] | — | — | fails |"),
        "{md}"
    );
    assert!(
        md.contains(
            "| M (Fig 4.15) | not yet run | 0.400 / 0.200 | — | 0.300 / 0.200 | — | — | fails |"
        ),
        "{md}"
    );
}

#[test]
fn several_seeds_of_a_sim_run_are_averaged_in_table_4_5_and_the_verdicts() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    // Reach I under three seeds: O2A's Pearson 0.8, 0.2, 0.5 (mean 0.5, by
    // hand population std sqrt(0.18/3) = 0.245) and completion 0.6, 0.9,
    // 0.9 (mean 0.8, std sqrt(0.06/3) = 0.141); V under one.
    fake_sim_seed(&results, "reach", "I", 0, 0.8, 0.6);
    fake_sim_seed(&results, "reach", "I", 1, 0.2, 0.9);
    fake_sim_seed(&results, "reach", "I", 2, 0.5, 0.9);
    fake_sim_seed(&results, "reach", "V", 0, 0.7, 0.8);
    let out = tmp.path().join("out");
    o2a_report::generate(&results, &out, &reference).unwrap();
    let t45 = std::fs::read_to_string(out.join("table_4_5.md")).unwrap();
    assert!(
        t45.contains("| o2a_pool5 | 0.500 ± 0.245 [3 seeds] / 0.857 ± 0.008 | 0.700 ± 0.050 / — |"),
        "{t45}"
    );
    let csv = std::fs::read_to_string(out.join("table_4_5.csv")).unwrap();
    assert!(
        csv.contains(
            "reach,o2a_pool5,I,0.500000,0.244949,0.800000,0.141421,0.856700,0.007900,real,3\n"
        ),
        "{csv}"
    );
    // Baseline-2 completes 0.7 in each seed: over the seeds O2A (0.8) beats
    // both baselines under I, where seed 0 alone (0.6) did not.
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains(
            "(ours, o2a_pool5: better than both under 2 of 2 shifts; means over 3 seeds: I)"
        ),
        "{readme}"
    );
    assert!(
        readme.contains("does not hold (ours, o2a_pool5: 1 of 2 shifts above 0.5; I 0.50, V 0.70; means over 3 seeds: I) | not separated under I; one seed: V |"),
        "{readme}"
    );
    // I's ρ − 0.5 per seed: 0.3, -0.3, 0: mean 0, sample std 0.3, interval
    // ± 4.303 · 0.3 / √3 = ± 0.745; no number of seeds separates a mean of 0.
    let spread = std::fs::read_to_string(out.join("seed_spread.md")).unwrap();
    assert!(
        spread.contains(
            "| I | 0.300 | -0.300 | 0.000 | 0.000 | [-0.745, 0.745] | not separated | > 1000 |"
        ),
        "{spread}"
    );
    assert!(
        readme.contains("Simulation runs under several seeds: `sim_reach_I` (seeds 0, 1, 2)."),
        "{readme}"
    );
    // The page is seed 0's, and lists every seed.
    let page = std::fs::read_to_string(out.join("sim_reach_I.md")).unwrap();
    assert!(
        page.contains("| o2a_pool5 | 0.600 / 0.800 | 0.900 / 0.200 | 0.900 / 0.500 | 0.800 ± 0.141 / 0.500 ± 0.245 |"),
        "{page}"
    );
    assert!(
        !std::fs::read_to_string(out.join("sim_reach_V.md"))
            .unwrap()
            .contains("## Seeds")
    );
    // metrics.parquet keeps each seed's own rows, told apart by `run`: O2A's
    // pearson_mean is 0.8, 0.2 and 0.5 in seed0, seed1 and seed2.
    let df = o2a_report::frame::read_parquet(&out.join("metrics.parquet")).unwrap();
    let text = |c: &str| df.column(c).unwrap().str().unwrap().clone();
    let (exp, run, variant, metric) = (
        text("experiment"),
        text("run"),
        text("variant"),
        text("metric"),
    );
    let value = df.column("value").unwrap().f64().unwrap().clone();
    let got: Vec<(&str, f64)> = (0..df.height())
        .filter(|&i| {
            exp.get(i) == Some("sim_reach_I")
                && variant.get(i) == Some("o2a_pool5")
                && metric.get(i) == Some("pearson_mean")
        })
        .map(|i| (run.get(i).unwrap(), value.get(i).unwrap()))
        .collect();
    assert_eq!(got, [("seed0", 0.8), ("seed1", 0.2), ("seed2", 0.5)]);
    assert!(
        readme.contains(
            "(`experiment, run, variant, seed, step, metric, value`; `run` is the run's folder"
        ),
        "{readme}"
    );

    // A seed run from an edited file is refused, naming it and the fix.
    let c = results.join("sim_reach_I/seed2/config.yaml");
    let text = std::fs::read_to_string(&c).unwrap();
    std::fs::write(&c, text.replace("runs: 10", "runs: 3")).unwrap();
    let e = o2a_report::generate(&results, &out, &reference)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sim_reach_I/seed2/config.yaml") && e.contains("runs: 3"),
        "{e}"
    );
    assert!(e.contains("--seed 2 --force"), "{e}");
}

/// Width and height from a PNG's IHDR chunk.
fn image_size(p: &Path) -> (u32, u32) {
    let b = std::fs::read(p).unwrap();
    assert_eq!(&b[1..4], b"PNG");
    let w = u32::from_be_bytes([b[16], b[17], b[18], b[19]]);
    let h = u32::from_be_bytes([b[20], b[21], b[22], b[23]]);
    (w, h)
}

/// An STO run `real_<task>_<shift>` (§4.4) under `seed<SEED>/`, as
/// o2a_runner::sto writes its summaries: O2A's and Baseline-R's completion
/// (mean, std over the runs) and the initial sequence's.
fn fake_sto_seed(root: &Path, task: &str, shift: &str, seed: u64, o2a: f64, baseline_r: f64) {
    let name = format!("real_{task}_{shift}");
    let dir = root.join(&name).join(format!("seed{seed}"));
    std::fs::create_dir_all(&dir).unwrap();
    write_run_json(&dir, &name, "2026-12-25T00:00:00Z", "2026-12-25T00:01:00Z");
    let config = resolved_config(&format!("{name}.yaml"));
    assert!(config.contains("\nseed: 0\n"));
    std::fs::write(
        dir.join("config.yaml"),
        config.replace("\nseed: 0\n", &format!("\nseed: {seed}\n")),
    )
    .unwrap();
    let row =
        |variant: &str, metric: &str, value: f64| metric_row(&name, variant, 0, metric, value);
    let mut rows = Vec::new();
    for (m, c) in [("o2a_mixed_5c", o2a), ("baseline_r", baseline_r)] {
        rows.push(row(m, "completion_mean", c));
        rows.push(row(m, "completion_std", 0.1));
        rows.push(row(m, "initial_completion_mean", 0.5));
    }
    write_metrics_csv(&dir.join("metrics.csv"), &rows).unwrap();
}

#[test]
fn sto_runs_under_several_seeds_are_averaged_and_tested_against_their_spread() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    // push I under three seeds: O2A completes 0.8, 0.7, 0.9 from an initial
    // 0.5 (gaps 0.3, 0.2, 0.4: mean 0.3, sample std 0.1, 95% interval
    // 0.3 ± 4.303 · 0.1 / √3 = [0.052, 0.548], clear of zero); Baseline-R
    // 0.2, 0.4, 0.6 (mean 0.4, population std 0.163). hammer V under one.
    for (seed, o, b) in [(0, 0.8, 0.2), (1, 0.7, 0.4), (2, 0.9, 0.6)] {
        fake_sto_seed(&results, "push", "I", seed, o, b);
    }
    fake_sto_seed(&results, "hammer", "V", 0, 0.4, 0.3);
    let out = tmp.path().join("out");
    o2a_report::generate(&results, &out, &reference).unwrap();
    let page = std::fs::read_to_string(out.join("real_robot.md")).unwrap();
    assert!(
        page.contains("| push | I | real | 0.800 ± 0.082 [3 seeds] | 0.500 | 0.400 ± 0.163 [3 seeds] | 0.500 |"),
        "{page}"
    );
    assert!(
        page.contains("| hammer | V | real | 0.400 ± 0.100 | 0.500 | 0.300 ± 0.100 | 0.500 |"),
        "{page}"
    );
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains("better than the initial one in 1 of 2 task × shift cells, and better than Baseline-R's in 2; push I: o2a_mixed_5c 0.800 from 0.500, Baseline-R 0.400; hammer V: o2a_mixed_5c 0.400 from 0.500, Baseline-R 0.300; means over 3 seeds: push I) | holds under push I; one seed: hammer V |"),
        "{readme}"
    );
    assert!(
        readme.contains("STO runs (§4.4) under several seeds: `real_push_I` (seeds 0, 1, 2)."),
        "{readme}"
    );
    let spread = std::fs::read_to_string(out.join("seed_spread.md")).unwrap();
    assert!(
        spread.contains(
            "| push I | 0.300 | 0.200 | 0.400 | 0.300 | [0.052, 0.548] | holds | separated |"
        ),
        "{spread}"
    );
}
