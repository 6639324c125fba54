//! §4.3.5 in the report: which pre-training set makes a good action-vector
//! extractor. Figs 4.10–4.15 set the trajectory maps of Baseline-R, NN:MIME
//! and NN:UCF101 side by side, one figure per domain shift; here the panels
//! come from each canonical run `sim_<task>_<shift>` (Baseline-R, and the
//! Kinetics-400 I3D as the real generic-action network) and its companions
//! `sim_<task>_<shift>_narrow` (the NN:MIME stand-in) and
//! `sim_<task>_<shift>_generic` (the NN:UCF101 stand-in), which learn from
//! the same demonstration in the same scene.

use std::path::Path;

use o2a_experiment::task::{Shift, Task};

use crate::chapter4::{EpisodePath, best_run_paths, episode_paths};
use crate::spread::{self, Gap, Spread};
use crate::verdicts::Claim;
use crate::{ReportError, SimRun, Written, metric, plots, write};

/// Figs 4.10–4.15: the figure of each domain shift.
const FIGURES: [(Shift, &str); 6] = [
    (Shift::I, "4.10"),
    (Shift::V, "4.11"),
    (Shift::Obj, "4.12"),
    (Shift::ObjV, "4.13"),
    (Shift::BG, "4.14"),
    (Shift::M, "4.15"),
];

/// §4.3.5's reading of Figs 4.10–4.15 for NN:MIME: "satisfactory" under I,
/// Obj and BG, but "the rewards failed to identify the required
/// trajectories" under V, Obj+V and M (NN:UCF101 succeeded under all six).
fn thesis_mime_fails(shift: Shift) -> bool {
    matches!(shift, Shift::V | Shift::ObjV | Shift::M)
}

/// The companion runs' names and their panel labels.
const COMPANIONS: [(&str, &str); 2] = [
    ("narrow", "NN:MIME stand-in"),
    ("generic", "NN:UCF101 stand-in"),
];

/// The C3D taps the companion runs learn with (Table 4.5's O2A rows).
const TAPS: [&str; 2] = ["pool5", "fc6"];

/// One network's panel: the best run of its method and that run's episodes.
struct Panel {
    title: String,
    best: usize,
    paths: Vec<EpisodePath>,
    goal: Option<(f64, f64)>,
}

/// Writes `pretraining_sets.md` and Figs 4.10–4.15 where the companion runs
/// exist; returns the verdicts on §4.3.5's claim.
pub(crate) fn write_section(
    out: &Path,
    sims: &[SimRun],
    readme: &mut String,
    written: &mut Written,
) -> Result<Vec<Claim>, ReportError> {
    let find = |name: &str| sims.iter().find(|s| s.name == name);
    let mut md = String::from(
        "# §4.3.5 and Figs 4.10–4.15 — the pre-training set of the action-vector extractor\n\n\
         Per task and domain shift: the task completion (Fig 4.7's measure, mean over the top runs) / the Pearson correlation with the oracle (Table 4.5's) \
         of O2A with each network. Baseline-R (C3D, seeded random weights) and the Kinetics-400 I3D come from the canonical run `sim_<task>_<shift>`; \
         the CPU-profile C3D pre-trained here on the narrow manipulation set (stand-in for NN:MIME) and on the generic action set (stand-in for NN:UCF101) \
         from `sim_<task>_<shift>_narrow` and `_generic`, with the same demonstration, scene and protocol. \
         The thesis column is §4.3.5's reading of its trajectory maps for NN:MIME; it gives no numbers (NN:UCF101 succeeded under every shift).\n\n",
    );
    let mut claims = Vec::new();
    let mut figures = Vec::new();
    let mut any = false;
    for task in [Task::Reach, Task::Push] {
        let mut rows = String::new();
        // (tap, shift, narrow completion, generic completion, their seeds,
        // generic minus narrow per seed)
        let mut pairs: Vec<(&str, Shift, f64, f64, [usize; 2], Vec<(u64, f64)>)> = Vec::new();
        for (shift, fig) in FIGURES {
            let base = format!("sim_{task}_{shift}");
            let canonical = find(&base);
            let companions: Vec<Option<&SimRun>> = COMPANIONS
                .iter()
                .map(|(suffix, _)| find(&format!("{base}_{suffix}")))
                .collect();
            if companions.iter().all(Option::is_none) {
                continue;
            }
            any = true;
            let cell = |run: Option<&SimRun>, method: &str| -> String {
                let Some(r) = run else {
                    return "not yet run".into();
                };
                // Means over the seeds where the run has several (Table 4.5's note).
                let over = crate::seeds::cell_note(r.seeds());
                match (
                    metric(&r.rows, method, "completion_mean"),
                    metric(&r.rows, method, "pearson_mean"),
                ) {
                    (Some(c), Some(p)) => format!("{c:.3} / {p:.3}{over}"),
                    _ => "—".into(),
                }
            };
            let i3d = canonical.and_then(|r| crate::primary_o2a(&r.rows));
            rows.push_str(&format!(
                "| {shift} (Fig {fig}) | {} | {} | {} | {} | {} | {} | {} |\n",
                cell(canonical, "baseline_r"),
                cell(companions[0], "o2a_pool5"),
                cell(companions[0], "o2a_fc6"),
                cell(companions[1], "o2a_pool5"),
                cell(companions[1], "o2a_fc6"),
                i3d.map_or("—".into(), |m| cell(canonical, m)),
                if thesis_mime_fails(shift) {
                    "fails"
                } else {
                    "satisfactory"
                },
            ));
            for tap in TAPS {
                let completion = |r: Option<&SimRun>| {
                    r.and_then(|r| metric(&r.rows, &format!("o2a_{tap}"), "completion_mean"))
                };
                if let (Some(n), Some(g), Some(nr), Some(gr)) = (
                    completion(companions[0]),
                    completion(companions[1]),
                    companions[0],
                    companions[1],
                ) {
                    let seeds = [nr.seeds(), gr.seeds()];
                    let per =
                        |r: &SimRun| spread::per_seed(r, &format!("o2a_{tap}"), "completion_mean");
                    let gap = spread::paired(&[per(gr), per(nr)], |v| v[0] - v[1]);
                    pairs.push((tap, shift, n, g, seeds, gap));
                }
            }

            // The figure: one panel per network, the best run of each.
            let mut panels: Vec<Panel> = Vec::new();
            let mut add = |label: &str, run: Option<&SimRun>, method: Option<&str>| {
                let (Some(r), Some(m)) = (run, method) else {
                    return Ok::<(), ReportError>(());
                };
                let (by, goal) = episode_paths(r)?;
                if let Some((best, paths)) = best_run_paths(r, &by, m) {
                    // "Baseline-R", "NN:MIME stand-in (pool5)", "I3D Kinetics-400 (mixed_5c)".
                    let title = match m.strip_prefix("o2a_") {
                        Some(tap) => format!("{label} ({tap})"),
                        None => label.to_string(),
                    };
                    panels.push(Panel {
                        title,
                        best,
                        paths,
                        goal,
                    });
                }
                Ok(())
            };
            add("Baseline-R", canonical, Some("baseline_r"))?;
            for ((_, label), run) in COMPANIONS.iter().zip(&companions) {
                add(label, *run, Some("o2a_pool5"))?;
            }
            // The canonical run's O2A: the Kinetics-400 I3D unless its file
            // chose another extractor.
            let i3d_tap = i3d
                .and_then(o2a_experiment::SimMethod::parse)
                .is_some_and(|m| {
                    matches!(&m, o2a_experiment::SimMethod::O2a(t)
                    if t.iter().all(|t| t.arch() == o2a_experiment::Arch::I3d))
                });
            let label = if i3d_tap { "I3D Kinetics-400" } else { "O2A" };
            add(label, canonical, i3d)?;
            if panels.is_empty() {
                continue;
            }
            let titles: Vec<String> = panels
                .iter()
                .map(|p| format!("{}, run {}", p.title, p.best))
                .collect();
            let mut maps: Vec<plots::TrajectoryMap> = panels
                .iter()
                .zip(&titles)
                .map(|(p, title)| plots::TrajectoryMap {
                    title,
                    paths: &p.paths,
                    goal: p.goal,
                    bounds: None,
                })
                .collect();
            // One extent for every panel, so that the networks compare.
            let bounds = maps
                .iter()
                .filter_map(|m| m.extent())
                .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1), a.2.min(b.2), a.3.max(b.3)));
            for m in &mut maps {
                m.bounds = bounds;
            }
            let stem = format!("fig_{}_{task}", fig.replace('.', "_"));
            written.files.extend(plots::trajectory_panels(
                &out.join("figures").join(&stem),
                &maps,
            )?);
            figures.push(format!("[Fig {fig} {task} {shift}](figures/{stem}.png)"));
        }
        if rows.is_empty() {
            continue;
        }
        md.push_str(&format!(
            "## {task}\n\n| shift | Baseline-R | NN:MIME stand-in pool5 | NN:MIME stand-in fc6 | NN:UCF101 stand-in pool5 | NN:UCF101 stand-in fc6 | O2A of the canonical run (I3D Kinetics-400 by default) | thesis: NN:MIME |\n|---|---|---|---|---|---|---|---|\n{rows}\n"
        ));
        // §4.3.5: the generic set beats the manipulation set where the
        // latter lacks variation (viewpoint, manipulator).
        for tap in TAPS {
            let hard: Vec<(Shift, f64, f64, [usize; 2], &Vec<(u64, f64)>)> = pairs
                .iter()
                .filter(|(t, s, ..)| *t == tap && thesis_mime_fails(*s))
                .map(|(_, s, n, g, k, gap)| (*s, *n, *g, *k, gap))
                .collect();
            if hard.is_empty() {
                continue;
            }
            let wins = hard.iter().filter(|(_, n, g, ..)| g > n).count();
            // A shift's two runs count as one where their seeds agree.
            let seeds = crate::seeds::means_over(hard.iter().flat_map(|(s, .., [n, g], _)| {
                if n == g {
                    vec![(s.to_string(), *n)]
                } else {
                    vec![(format!("{s} narrow"), *n), (format!("{s} generic"), *g)]
                }
            }));
            claims.push(Claim::with_spread(
                format!(
                    "{task}: pre-training on a generic action set beats a manipulation set under V, Obj+V and M (§4.3.5, Figs 4.11, 4.13, 4.15), task completion with {tap}"
                ),
                format!(
                    "{} (ours, the CPU-profile C3D stand-ins, generic vs narrow: {}; generic ahead under {wins} of the {} shifts run{seeds})",
                    if wins == hard.len() {
                        "holds"
                    } else {
                        "does not hold"
                    },
                    hard.iter()
                        .map(|(s, n, g, ..)| format!("{s} {g:.2} vs {n:.2}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    hard.len()
                ),
                Spread {
                    quantity: format!(
                        "the generic-set network's task completion minus the narrow-set one's, O2A with {tap}"
                    ),
                    gaps: hard
                        .iter()
                        .map(|(s, .., gap)| Gap {
                            label: s.to_string(),
                            seeds: gap.to_vec(),
                        })
                        .collect(),
                },
            ));
        }
    }
    if !any {
        return Ok(claims);
    }
    let p = out.join("pretraining_sets.md");
    write(&p, &md)?;
    written.files.push(p);
    readme.push_str(&format!(
        "### The pre-training set (§4.3.5, Figs 4.10–4.15)\n\n[Completion and Pearson per network and shift](pretraining_sets.md). Trajectory maps, one panel per network: {}.\n\n",
        if figures.is_empty() {
            "none yet".to_string()
        } else {
            figures.join(", ")
        }
    ));
    Ok(claims)
}
