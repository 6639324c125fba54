//! Chapter 4 in the report: Table 4.5, Fig 4.7's bars, reward curves,
//! trajectory maps and the graded clips of Figs 4.18-4.19, with the claims of
//! §4.3.3-4.3.4 they decide.

use std::collections::BTreeMap;
use std::path::Path;

use o2a_core::results::MetricRow;
use o2a_experiment::task::{Shift, Task};

use crate::spread::{self, Gap, Spread};
use crate::verdicts::Claim;
use crate::{
    METHODS, ReportError, SimRun, Written, metric, metric_at, plots, pm, read_text, write,
};

/// Writes Chapter 4's files and README section; returns its verdicts.
pub(crate) fn write_chapter(
    out: &Path,
    sims: &[SimRun],
    graded: &[(String, Vec<MetricRow>, String)],
    thesis_pearson: &dyn Fn(Task, Shift, &str) -> Option<(f64, f64)>,
    readme: &mut String,
    written: &mut Written,
) -> Result<Vec<Claim>, ReportError> {
    // Chapter 4.
    readme.push_str("## Chapter 4: observational learning in simulation\n\n");
    let mut table45 = String::from(
        "# Table 4.5 — Pearson correlation of per-episode rewards with the oracle (top runs)\n\nOurs (mean ± std over the top runs; a cell marked [n seeds] is the mean ± std over n seeds of each seed's mean over its top runs, reports/README.md's Seeds) / thesis.\n\n",
    );
    let mut csv = String::from(
        "task,method,shift,pearson_mean,pearson_std,completion_mean,completion_std,thesis_pearson_mean,thesis_pearson_std,demonstration,seeds\n",
    );
    let mut claims: Vec<Claim> = Vec::new();
    let canonical: Vec<&SimRun> = sims.iter().filter(|s| s.canonical).collect();
    let summary = crate::frame::sim_summary(&canonical)?;
    let simdemo_runs: Vec<&SimRun> = sims.iter().filter(|s| s.simulated_demo()).collect();
    let simdemo_summary = crate::frame::sim_summary(&simdemo_runs)?;
    let mut simdemo_table = String::new();
    for task in [Task::Reach, Task::Push] {
        let runs: Vec<&SimRun> = sims
            .iter()
            .filter(|s| s.task == task && s.canonical)
            .collect();
        let all_runs: Vec<&SimRun> = sims.iter().filter(|s| s.task == task).collect();
        let shifts: Vec<Shift> = Shift::ALL
            .into_iter()
            .filter(|s| runs.iter().any(|r| r.shift == *s))
            .collect();
        let methods: Vec<String> = METHODS
            .iter()
            .filter(|m| {
                runs.iter().any(|r| {
                    summary.contains_key(&(task, r.shift, m.to_string(), "completion_mean".into()))
                })
            })
            .map(|m| m.to_string())
            .collect();
        if shifts.is_empty() {
            readme.push_str(&format!(
                "- {task}: not yet run (`make fig-4.7` runs `experiments/sim_{task}_*.yaml`).\n"
            ));
            continue;
        }
        let values = table45_section(
            &mut table45,
            &mut csv,
            &Section {
                heading: task.to_string(),
                demonstration: "real",
                task,
                shifts: &shifts,
                methods: &methods,
                summary: &summary,
                thesis_pearson,
            },
        );
        // The same table from the simulator's demonstration, where those
        // variants ran (`sim_<task>_<shift>_simdemo`).
        let demo_shifts: Vec<Shift> = Shift::ALL
            .into_iter()
            .filter(|s| simdemo_runs.iter().any(|r| r.task == task && r.shift == *s))
            .collect();
        if !demo_shifts.is_empty() {
            table45_section(
                &mut simdemo_table,
                &mut csv,
                &Section {
                    heading: format!(
                        "{task}, from the simulator's demonstration (`sim_{task}_<shift>_simdemo`)"
                    ),
                    demonstration: "simulated",
                    task,
                    shifts: &demo_shifts,
                    methods: &methods,
                    summary: &simdemo_summary,
                    thesis_pearson,
                },
            );
        }
        let title = format!("Fig 4.7 ({task}): task completion, top runs, mean ± std");
        let files = plots::bars(
            &out.join("figures").join(format!("fig_4_7_{task}")),
            &plots::Bars {
                title: &title,
                y_label: "task completion",
                groups: &shifts.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
                series: &methods,
                values: &values,
            },
        )?;
        readme.push_str(&format!(
            "### {task}\n\n![Fig 4.7 {task}](figures/fig_4_7_{task}.png)\n\n"
        ));
        written.files.extend(files);

        // Claims (§4.3.3-4.3.4): from the real demonstrations (the
        // canonical runs) and, where they ran, from the simulator's.
        claims.extend(o2a_claims(task, &runs, ""));
        let simdemo: Vec<&SimRun> = simdemo_runs
            .iter()
            .copied()
            .filter(|s| s.task == task)
            .collect();
        claims.extend(o2a_claims(
            task,
            &simdemo,
            ", from the simulator's demonstration",
        ));

        // Reward curves: each method's per-episode reward, min-max normalised
        // within the method and averaged over its runs (rewards of different
        // extractors have different scales), and the oracle's completion.
        for r in &all_runs {
            let mut acc: BTreeMap<(String, usize), (f64, usize)> = BTreeMap::new();
            let mut per_method: BTreeMap<String, Vec<(usize, f64)>> = BTreeMap::new();
            for e in read_episodes(r)? {
                per_method
                    .entry(e.method)
                    .or_default()
                    .push((e.episode, e.reward));
            }
            for (m, v) in &per_method {
                let (lo, hi) = v.iter().fold((f64::MAX, f64::MIN), |(a, b), (_, x)| {
                    (a.min(*x), b.max(*x))
                });
                for (ep, x) in v {
                    let e = acc.entry((m.clone(), *ep)).or_default();
                    e.0 += if hi > lo { (x - lo) / (hi - lo) } else { 0.0 };
                    e.1 += 1;
                }
            }
            // This run's methods in Table 4.5's order (a companion run's
            // taps, e.g. o2a_pool5 beside a canonical o2a_mixed_5c, too).
            let run_methods = in_table_order(per_method.keys());
            let series: Vec<(String, Vec<(f64, f64)>)> = run_methods
                .iter()
                .map(|m| {
                    let pts = acc
                        .iter()
                        .filter(|((mm, _), _)| mm == m)
                        .map(|((_, ep), (s, n))| (*ep as f64 + 1.0, s / *n as f64))
                        .collect();
                    (m.clone(), pts)
                })
                .collect();
            let title = format!(
                "{}: reward per episode (normalised per method, mean over runs)",
                r.name
            );
            written.files.extend(plots::lines(
                &out.join("figures").join(format!("rewards_{}", r.name)),
                &plots::Lines {
                    title: &title,
                    x_label: "episode",
                    y_label: "normalised reward",
                    series: &series,
                },
            )?);
        }
        readme.push_str(&format!(
            "Reward curves: {}\n\n",
            all_runs
                .iter()
                .map(|r| {
                    let label = if r.canonical { r.shift.name() } else { &r.name };
                    format!("[{label}](figures/rewards_{}.png)", r.name)
                })
                .collect::<Vec<_>>()
                .join(", ")
        ));

        // Trajectory maps of the best run of each method (Figs 4.10-4.17).
        readme.push_str("Trajectory maps (Figs 4.10–4.17: the best run of O2A, and of the oracle for reference; every episode drawn, the top-5 by reward in red):\n\n");
        for r in &all_runs {
            let (by, goal) = episode_paths(r)?;
            let mut cells = Vec::new();
            // The thesis draws the maps of O2A (Figs 4.10-4.17); the oracle's for reference.
            let run_methods = in_table_order(by.keys().map(|(m, _, _)| m));
            for m in run_methods
                .iter()
                .filter(|m| m.starts_with("o2a_") || *m == "oracle")
            {
                let Some((br, paths)) = best_run_paths(r, &by, m) else {
                    continue;
                };
                let stem = out.join("figures").join(format!("traj_{}_{m}", r.name));
                let title = format!("{} {m} (run {br})", r.name);
                written.files.extend(plots::trajectory_map(
                    &stem,
                    &plots::TrajectoryMap {
                        title: &title,
                        paths: &paths,
                        goal,
                        bounds: None,
                    },
                )?);
                cells.push(format!("[{m}](figures/traj_{}_{m}.png)", r.name));
            }
            readme.push_str(&format!("- {}: {}\n", r.name, cells.join(", ")));
        }
        readme.push('\n');
    }
    // Figs 4.18-4.19: rewards of graded clips.
    for (name, rows, md) in graded {
        let p = out.join(format!("{name}.md"));
        write(&p, md)?;
        written.files.push(p);
        let mut clips: Vec<(u64, f64)> = rows
            .iter()
            .filter(|r| r.variant == "clips" && r.metric == "completion")
            .map(|r| (r.seed, r.value))
            .collect();
        clips.sort_by_key(|c| c.0);
        let groups: Vec<String> = clips
            .iter()
            .map(|(i, c)| format!("clip {} ({c:.2})", i + 1))
            .collect();
        let methods: Vec<String> = METHODS
            .iter()
            .filter(|m| {
                rows.iter()
                    .any(|r| &r.variant == *m && r.metric == "reward")
            })
            .map(|m| m.to_string())
            .collect();
        let values: Vec<Vec<Option<(f64, f64)>>> = methods
            .iter()
            .map(|m| {
                let rs: Vec<f64> = clips
                    .iter()
                    .map(|(i, _)| metric_at(rows, m, "reward", *i).unwrap_or(f64::NAN))
                    .collect();
                let (lo, hi) = rs
                    .iter()
                    .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
                rs.iter()
                    .map(|v| (hi > lo).then(|| ((v - lo) / (hi - lo), 0.0)))
                    .collect()
            })
            .collect();
        let title = format!(
            "Figs 4.18-4.19 ({name}): reward of graded clips, min-max normalised per method"
        );
        written.files.extend(plots::bars(
            &out.join("figures").join(format!("graded_{name}")),
            &plots::Bars {
                title: &title,
                y_label: "normalised reward",
                groups: &groups,
                series: &methods,
                values: &values,
            },
        )?);
        readme.push_str(&format!(
            "### Graded clips ({name}, Figs 4.18–4.19)\n\n![graded](figures/graded_{name}.png)\n\n[table]({name}.md)\n\n"
        ));
    }
    if !simdemo_table.is_empty() {
        table45.push_str(
            "# The same, learning from the simulator's demonstration\n\nThe runs of each shift again, with the scripted demonstrator's clip rendered in the demonstration domain in place of the real recording (the thesis learned from the real one; these rows separate the reward from the gap between real video and rendered scene). Ours / thesis, the thesis's numbers being its real-demonstration ones.\n\n",
        );
        table45.push_str(&simdemo_table);
    }
    let p = out.join("table_4_5.md");
    write(&p, &table45)?;
    written.files.push(p);
    let p = out.join("table_4_5.csv");
    write(&p, &csv)?;
    written.files.push(p);
    readme.push_str("Tables: [Table 4.5](table_4_5.md) ([CSV](table_4_5.csv)).\n\n");
    let mut pages = String::new();
    // (from episode 0, figures) of the canonical runs and of their
    // simulated-demonstration variants: Fig 4.7's bars.
    let (mut real, mut simulated) = ((0, 0), (0, 0));
    for s in sims {
        let p = out.join(format!("{}.md", s.name));
        let (section, first, total) = best_episodes_section(s)?;
        let seeds = crate::seeds::page_section(&s.name, &s.rows, &s.per_seed);
        write(&p, &format!("{}{section}{seeds}", s.table_md))?;
        written.files.push(p);
        pages.push_str(&format!("- [{}]({}.md)\n", s.name, s.name));
        let acc = if s.canonical {
            Some(&mut real)
        } else if s.simulated_demo() {
            Some(&mut simulated)
        } else {
            None
        };
        if let Some(acc) = acc {
            acc.0 += first;
            acc.1 += total;
        }
    }
    if real.1 + simulated.1 > 0 {
        readme.push_str(&format!(
            "Where Fig 4.7's completion figures come from (each top run's highest-reward episode; each page below lists them): {} of {} from episode 0 in the runs from the real demonstrations, {} of {} in those from the simulator's. Under the sparse reward, episode 0 is taken before any reward reaches the learner, so those figures do not depend on the reward.\n\n",
            real.0, real.1, simulated.0, simulated.1
        ));
    }
    readme.push_str("Per-experiment tables:\n\n");
    readme.push_str(&pages);

    Ok(claims)
}

/// One task's rows of Table 4.5 from one kind of demonstration.
struct Section<'a> {
    heading: String,
    /// `real` or `simulated`, the CSV's last column.
    demonstration: &'a str,
    task: Task,
    shifts: &'a [Shift],
    methods: &'a [String],
    summary: &'a BTreeMap<crate::frame::SimCell, f64>,
    thesis_pearson: &'a dyn Fn(Task, Shift, &str) -> Option<(f64, f64)>,
}

/// Appends a section's Markdown table (Pearson, ours / thesis) and CSV
/// rows; returns each method's completion per shift (Fig 4.7's bars).
fn table45_section(md: &mut String, csv: &mut String, s: &Section) -> Vec<Vec<Option<(f64, f64)>>> {
    md.push_str(&format!(
        "## {}\n\n| method | {} |\n|---|{}\n",
        s.heading,
        s.shifts
            .iter()
            .map(|s| s.name())
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(s.shifts.len())
    ));
    let mut values = Vec::new();
    for m in s.methods {
        let mut cells = Vec::new();
        let mut bars = Vec::new();
        for sh in s.shifts {
            let get = |n: &str| {
                s.summary
                    .get(&(s.task, *sh, m.clone(), n.to_string()))
                    .copied()
            };
            let rho = get("pearson_mean").zip(get("pearson_std"));
            let comp = get("completion_mean").zip(get("completion_std"));
            let th = (s.thesis_pearson)(s.task, *sh, m);
            let seeds = get(crate::seeds::SEEDS).unwrap_or(1.0);
            let over = crate::seeds::cell_note(seeds as usize);
            cells.push(format!("{}{over} / {}", pm(rho), pm(th)));
            bars.push(comp);
            let f = |v: Option<(f64, f64)>| {
                v.map(|(a, b)| format!("{a:.6},{b:.6}"))
                    .unwrap_or_else(|| ",".into())
            };
            csv.push_str(&format!(
                "{},{m},{sh},{},{},{},{},{seeds}\n",
                s.task,
                f(rho),
                f(comp),
                f(th),
                s.demonstration
            ));
        }
        md.push_str(&format!("| {m} | {} |\n", cells.join(" | ")));
        values.push(bars);
    }
    md.push('\n');
    values
}

/// The verdicts of §4.3.3-4.3.4 over `runs` (one per shift), each run read
/// through its O2A method (the I3D's mixed_5c where it ran, else C3D's
/// pool5); `label` qualifies the claim (which demonstrations).
fn o2a_claims(task: Task, runs: &[&SimRun], label: &str) -> Vec<Claim> {
    let mut claims = Vec::new();
    if runs.is_empty() {
        return claims;
    }
    // Shifts in the thesis's order (Table 4.3, `Shift`'s), whatever order
    // the run names sort in (`sim_reach_ObjV_simdemo` before
    // `sim_reach_Obj_simdemo`).
    let mut runs = runs.to_vec();
    runs.sort_by_key(|r| r.shift);
    let o2a_names: Vec<&str> = runs
        .iter()
        .filter(|r| !r.shift.is_layout())
        .filter_map(|r| crate::primary_o2a(&r.rows))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let o2a_rhos: Vec<(Shift, f64)> = runs
        .iter()
        .filter(|r| !r.shift.is_layout())
        .filter_map(|r| {
            let m = crate::primary_o2a(&r.rows)?;
            Some((r.shift, metric(&r.rows, m, "pearson_mean")?))
        })
        .collect();
    // Where a shift's run has several seeds, its figures are means over
    // them (crate::seeds), and the verdict says over how many.
    let seeds = crate::seeds::means_over(
        runs.iter()
            .filter(|r| !r.shift.is_layout())
            .map(|r| (r.shift.to_string(), r.seeds())),
    );
    // The same comparisons per seed, against the seeds' spread (crate::spread).
    let non_layout = || runs.iter().filter(|r| !r.shift.is_layout());
    let rho_gaps = non_layout()
        .filter_map(|r| {
            let m = crate::primary_o2a(&r.rows)?;
            Some(Gap {
                label: r.shift.to_string(),
                seeds: spread::paired(&[spread::per_seed(r, m, "pearson_mean")], |v| v[0] - 0.5),
            })
        })
        .filter(|g| !g.seeds.is_empty())
        .collect();
    let completion_gaps = non_layout()
        .filter_map(|r| {
            let m = crate::primary_o2a(&r.rows)?;
            let c = |m: &str| spread::per_seed(r, m, "completion_mean");
            Some(Gap {
                label: r.shift.to_string(),
                seeds: spread::paired(&[c(m), c("baseline_1"), c("baseline_2")], |v| {
                    v[0] - v[1].max(v[2])
                }),
            })
        })
        .filter(|g| !g.seeds.is_empty())
        .collect();
    if !o2a_rhos.is_empty() {
        let holds = o2a_rhos.iter().all(|(_, r)| *r > 0.5);
        claims.push(Claim::with_spread(
            format!("{task}{label}: O2A rewards correlate with the oracle, ρ > 0.5 under every shift (Table 4.5)"),
            format!(
                "{} (ours, {}: {} of {} shifts above 0.5; {}{seeds})",
                if holds { "holds" } else { "does not hold" },
                o2a_names.join(", "),
                o2a_rhos.iter().filter(|(_, r)| *r > 0.5).count(),
                o2a_rhos.len(),
                o2a_rhos
                    .iter()
                    .map(|(s, r)| format!("{s} {r:.2}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Spread {
                quantity: "O2A's Pearson ρ with the oracle minus 0.5".into(),
                gaps: rho_gaps,
            },
        ));
    }
    let mut wins = 0;
    let mut total = 0;
    for r in runs.iter().filter(|r| !r.shift.is_layout()) {
        let c = |m: &str| metric(&r.rows, m, "completion_mean");
        let Some(o2a) = crate::primary_o2a(&r.rows) else {
            continue;
        };
        if let (Some(o), Some(b1), Some(b2)) = (c(o2a), c("baseline_1"), c("baseline_2")) {
            total += 1;
            if o > b1 && o > b2 {
                wins += 1;
            }
        }
    }
    if total > 0 {
        claims.push(Claim::with_spread(
            format!("{task}{label}: O2A outperforms both baselines in task completion (Fig 4.7)"),
            format!(
                "{} (ours, {}: better than both under {wins} of {total} shifts{seeds})",
                if wins == total {
                    "holds"
                } else {
                    "does not hold"
                },
                o2a_names.join(", ")
            ),
            Spread {
                quantity: "O2A's task completion minus the better of Baseline-1's and Baseline-2's"
                    .into(),
                gaps: completion_gaps,
            },
        ));
    }
    claims
}

/// The distinct method names of `names`: those of [`METHODS`] in its
/// order, then any other alphabetically.
pub(crate) fn in_table_order<'a>(names: impl Iterator<Item = &'a String>) -> Vec<String> {
    let distinct: std::collections::BTreeSet<&String> = names.collect();
    let mut v: Vec<String> = distinct.into_iter().cloned().collect();
    v.sort_by_key(|m| METHODS.iter().position(|x| x == m).unwrap_or(METHODS.len()));
    v
}

/// Per episode of a run, keyed by (method, run, episode): its reward and its
/// manipulator path, from `trajectories.csv`; and the learning world's goal
/// from `world.json`.
pub(crate) type EpisodePaths = BTreeMap<(String, usize, usize), EpisodePath>;

/// One row of a sim run's `episodes.csv`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct EpisodeRow {
    pub method: String,
    pub run: usize,
    pub episode: usize,
    pub reward: f64,
    pub completion: f64,
}

/// The rows of `episodes.csv` (`method,run,episode,reward,completion,...`);
/// a line that does not parse is left out.
pub(crate) fn read_episodes(r: &SimRun) -> Result<Vec<EpisodeRow>, ReportError> {
    let text = read_text(&r.dir.join("episodes.csv"))?;
    Ok(text
        .lines()
        .skip(1)
        .filter_map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            Some(EpisodeRow {
                method: f.first()?.to_string(),
                run: f.get(1)?.parse().ok()?,
                episode: f.get(2)?.parse().ok()?,
                reward: f.get(3)?.parse().ok()?,
                completion: f.get(4)?.parse().ok()?,
            })
        })
        .collect())
}

/// Which episode each top run's completion figure comes from: its
/// highest-reward episode (the first of equals, as the learner keeps it),
/// for the runs `metrics.csv` lists as top (`top_completion`). Under the
/// sparse reward, episode 0 is taken wholly before its one reward arrives,
/// so the reward cannot have shaped it (with the same seed it repeats under
/// every shift that leaves the learner's world as it is); the section says
/// how many figures come from it. Returns the section and (figures from
/// episode 0, figures) where the reward is sparse, else (0, 0).
fn best_episodes_section(r: &SimRun) -> Result<(String, usize, usize), ReportError> {
    let episodes = read_episodes(r)?;
    let mut body = String::new();
    let (mut from_first, mut total) = (0, 0);
    for method in in_table_order(r.rows.iter().map(|x| &x.variant)) {
        let top: Vec<&MetricRow> = r
            .rows
            .iter()
            .filter(|x| x.variant == method && x.metric == "top_completion")
            .collect();
        if top.is_empty() {
            continue;
        }
        let mut cells = vec![];
        let mut first_here = 0;
        for t in &top {
            let best = episodes
                .iter()
                .filter(|e| e.method == method && e.run == t.seed as usize)
                .fold(None::<&EpisodeRow>, |b, e| match b {
                    Some(b) if b.reward >= e.reward => Some(b),
                    _ => Some(e),
                });
            let Some(best) = best else {
                cells.push(format!("run {}: not in episodes.csv", t.seed));
                continue;
            };
            // episodes.csv rounds to 6 decimals.
            if (best.completion - t.value).abs() > 1e-5 {
                cells.push(format!(
                    "run {}: episode {} of completion {:.3}, but the table's figure is {:.3}",
                    t.seed, best.episode, best.completion, t.value
                ));
                continue;
            }
            first_here += usize::from(best.episode == 0);
            cells.push(format!(
                "run {}: episode {} ({:.3})",
                t.seed, best.episode, best.completion
            ));
        }
        from_first += first_here;
        total += top.len();
        body.push_str(&format!(
            "| {method} | {} | {first_here} of {} |\n",
            cells.join("; "),
            top.len()
        ));
    }
    if body.is_empty() {
        return Ok((String::new(), 0, 0));
    }
    let mut md = String::from(
        "\n## Where the completion figures come from\n\nEach top run's task completion is that of its highest-reward episode (§4.3.2). Those episodes:\n\n| method | top run: best episode (completion) | from episode 0 |\n|---|---|---|\n",
    );
    md.push_str(&body);
    if r.sparse && from_first > 0 {
        md.push_str(&format!(
            "\n{from_first} of these {total} figures come from episode 0. Under the sparse reward every action of episode 0 is taken before its one reward reaches the learner, so the reward cannot have shaped it: such a figure measures the initial actor and its exploration noise, not what the reward taught.\n"
        ));
    }
    let counts = if r.sparse {
        (from_first, total)
    } else {
        (0, 0)
    };
    Ok((md, counts.0, counts.1))
}

/// An episode's reward and its manipulator path.
pub(crate) type EpisodePath = (f64, Vec<(f64, f64)>);

pub(crate) fn episode_paths(r: &SimRun) -> Result<(EpisodePaths, Option<(f64, f64)>), ReportError> {
    let traj = read_text(&r.dir.join("trajectories.csv"))?;
    let goal = std::fs::read_to_string(r.dir.join("world.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| Some((v["goal"][0].as_f64()?, v["goal"][1].as_f64()?)));
    let mut by = EpisodePaths::new();
    for line in traj.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 7 {
            continue;
        }
        let (Ok(run), Ok(ep), Ok(rw), Ok(x), Ok(y)) = (
            f[1].parse::<usize>(),
            f[2].parse::<usize>(),
            f[3].parse::<f64>(),
            f[5].parse::<f64>(),
            f[6].parse::<f64>(),
        ) else {
            continue;
        };
        let e = by
            .entry((f[0].to_string(), run, ep))
            .or_insert((rw, vec![]));
        e.1.push((x, y));
    }
    Ok((by, goal))
}

/// The best run of `method` (the first of its top runs) and the (reward,
/// path) of each of its episodes; `None` where the run has none.
pub(crate) fn best_run_paths(
    r: &SimRun,
    by: &EpisodePaths,
    method: &str,
) -> Option<(usize, Vec<EpisodePath>)> {
    let best = r
        .rows
        .iter()
        .find(|x| x.variant == method && x.metric == "top_completion")
        .map(|x| x.seed as usize)?;
    let paths: Vec<EpisodePath> = by
        .iter()
        .filter(|((m, run, _), _)| m == method && *run == best)
        .map(|(_, v)| v.clone())
        .collect();
    (!paths.is_empty()).then_some((best, paths))
}
