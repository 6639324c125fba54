//! The leaderboard's outputs: its metric rows (mean over cells, bootstrap
//! intervals), the landscape and cost CSVs, and table.md.

use o2a_analysis::stats::{bootstrap_ci, bootstrap_mean_ci};
use o2a_core::results::MetricRow;

use super::*;

/// A landscape cell: (task, shift, demo name, completions, rewards per row).
pub(super) struct Cell<'a> {
    task: Task,
    shift: Shift,
    demo: &'a str,
    real: bool,
    completion: Vec<f64>,
    rewards: &'a [Vec<f64>],
}

pub(super) fn cells(groups: &[Group]) -> Vec<Cell<'_>> {
    let mut out = Vec::new();
    for g in groups {
        let completion: Vec<f64> = g.trials.iter().map(|t| t.completion).collect();
        for d in &g.demos {
            out.push(Cell {
                task: g.task,
                shift: g.shift,
                demo: &d.name,
                real: d.completion.is_none(),
                completion: completion.clone(),
                rewards: &d.rewards,
            });
        }
    }
    out
}

/// Mean of `stat` over `cells` for row `r` and its bootstrap interval (the
/// cells whose statistic is undefined, e.g. all completions equal, are left
/// out and counted).
pub(super) fn mean_over(
    cells: &[&Cell],
    r: usize,
    stat: fn(&[f64], &[f64]) -> Option<f64>,
    l: &LeaderboardSpec,
    seed: u64,
) -> Option<(f64, usize, Option<(f64, f64)>)> {
    let defined: Vec<&&Cell> = cells
        .iter()
        .filter(|c| stat(&c.rewards[r], &c.completion).is_some_and(f64::is_finite))
        .collect();
    if defined.is_empty() {
        return None;
    }
    let mean = defined
        .iter()
        .map(|c| stat(&c.rewards[r], &c.completion).unwrap_or(0.0))
        .sum::<f64>()
        / defined.len() as f64;
    let pairs: Vec<(&[f64], &[f64])> = defined
        .iter()
        .map(|c| (c.rewards[r].as_slice(), c.completion.as_slice()))
        .collect();
    let ci = bootstrap_mean_ci(&pairs, stat, l.bootstrap, LEVEL, seed);
    Some((mean, defined.len(), ci))
}

pub(super) fn metric_rows(
    exp: &Experiment,
    l: &LeaderboardSpec,
    groups: &[Group],
    clusterings: &[Clustering],
) -> Vec<MetricRow> {
    let mut out = Vec::new();
    let row = |variant: &str, metric: String, value: f64| {
        crate::metric_row(exp, variant, exp.seed, &metric, value)
    };
    for g in groups {
        let c: Vec<f64> = g.trials.iter().map(|t| t.completion).collect();
        let (m, s) = mean_std(&c);
        let key = format!("{}/{}", g.task.name(), g.shift.name());
        out.push(row("trials", format!("trials/{key}/completion_mean"), m));
        out.push(row("trials", format!("trials/{key}/completion_std"), s));
        for d in &g.demos {
            if let Some(dc) = d.completion {
                out.push(row(
                    "demonstration",
                    format!("demo/{key}/{}/completion", d.name),
                    dc,
                ));
            }
        }
    }
    let cells = cells(groups);
    for (r, (_, name)) in rows(l).iter().enumerate() {
        for c in &cells {
            let key = format!("cell/{}/{}/{}", c.task.name(), c.shift.name(), c.demo);
            for (stat, f) in STATS {
                let Some(v) = f(&c.rewards[r], &c.completion) else {
                    continue;
                };
                out.push(row(name, format!("{key}/{stat}"), v));
                let seed = name_seed(exp.seed, &format!("{key}/{stat}"));
                if let Some((lo, hi)) =
                    bootstrap_ci(&c.rewards[r], &c.completion, f, l.bootstrap, LEVEL, seed)
                {
                    out.push(row(name, format!("{key}/{stat}_ci95_lo"), lo));
                    out.push(row(name, format!("{key}/{stat}_ci95_hi"), hi));
                }
            }
        }
        let all: Vec<&Cell> = cells.iter().collect();
        let mut summary =
            |prefix: String,
             subset: Vec<&Cell>,
             stats: &[(&str, fn(&[f64], &[f64]) -> Option<f64>)]| {
                for (stat, f) in stats {
                    if let Some((m, n, ci)) =
                        mean_over(&subset, r, *f, l, name_seed(exp.seed, &prefix))
                    {
                        out.push(row(name, format!("{prefix}/{stat}"), m));
                        out.push(row(name, format!("{prefix}/{stat}_cells"), n as f64));
                        if let Some((lo, hi)) = ci {
                            out.push(row(name, format!("{prefix}/{stat}_ci95_lo"), lo));
                            out.push(row(name, format!("{prefix}/{stat}_ci95_hi"), hi));
                        }
                    }
                }
            };
        summary("score".into(), all, &STATS);
        let spearman_only = &STATS[..1];
        for &shift in &l.shifts {
            let sub = cells.iter().filter(|c| c.shift == shift).collect();
            summary(format!("shift/{}", shift.name()), sub, spearman_only);
            for (kind, real) in [("simulator", false), ("real", true)] {
                let sub = cells
                    .iter()
                    .filter(|c| c.shift == shift && c.real == real)
                    .collect();
                summary(
                    format!("shift_demo/{}/{kind}", shift.name()),
                    sub,
                    spearman_only,
                );
            }
        }
        for &task in &l.tasks {
            let sub = cells.iter().filter(|c| c.task == task).collect();
            summary(format!("task/{}", task.name()), sub, spearman_only);
        }
        for (kind, real) in [("simulator", false), ("real", true)] {
            let sub = cells.iter().filter(|c| c.real == real).collect();
            summary(format!("demo_kind/{kind}"), sub, spearman_only);
        }
        for c in clusterings {
            let [ari, ari_std, intra, inter] = c.scores[r];
            let set = c.set.name();
            out.push(row(name, format!("cluster/{set}/ari"), ari));
            out.push(row(name, format!("cluster/{set}/ari_std"), ari_std));
            out.push(row(name, format!("cluster/{set}/cosine_intra"), intra));
            out.push(row(name, format!("cluster/{set}/cosine_inter"), inter));
        }
    }
    out
}

pub(super) fn landscape_csv(l: &LeaderboardSpec, groups: &[Group]) -> String {
    let mut s =
        String::from("extractor,task,shift,demo,trial,extent,noise_seed,completion,reward\n");
    for (r, (_, name)) in rows(l).iter().enumerate() {
        for g in groups {
            for d in &g.demos {
                for (i, (t, rew)) in g.trials.iter().zip(&d.rewards[r]).enumerate() {
                    s.push_str(&format!(
                        "{name},{},{},{},{i},{},{},{},{rew}\n",
                        g.task.name(),
                        g.shift.name(),
                        d.name,
                        t.extent,
                        t.noise_seed,
                        t.completion
                    ));
                }
            }
        }
    }
    s
}

/// Wall-clock seconds per clip of each entry (over every landscape clip it
/// encoded; one forward pass serves all rows of an entry).
pub(super) fn costs_csv(l: &LeaderboardSpec, groups: &[Group]) -> String {
    let mut s = String::from("extractor,clips,seconds,seconds_per_clip\n");
    for (i, e) in l.extractors.iter().enumerate() {
        let secs: f64 = groups.iter().map(|g| g.seconds[i]).sum();
        let clips: usize = groups.iter().map(|g| g.clips).sum();
        s.push_str(&format!(
            "{},{clips},{secs:.3},{:.5}\n",
            e.name,
            secs / clips.max(1) as f64
        ));
    }
    s
}

/// The run's own summary: the ranking by mean Spearman.
pub(super) fn table(exp: &Experiment, l: &LeaderboardSpec, m: &[MetricRow]) -> String {
    let get = |variant: &str, metric: &str| {
        m.iter()
            .find(|r| r.variant == variant && r.metric == metric)
            .map(|r| r.value)
    };
    let mut ranked: Vec<(String, f64)> = rows(l)
        .into_iter()
        .map(|(_, n)| {
            let s = get(&n, "score/spearman").unwrap_or(f64::NEG_INFINITY);
            (n, s)
        })
        .collect();
    ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let fmt = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.3}"));
    let mut t = format!(
        "# {} — reward-quality leaderboard\n\nTasks {}; shifts {}; {} extents × {} trials per task × shift; score = mean Spearman ρ of −‖x_D − x_R‖ against completion over the cells, [95% bootstrap interval].\n\n| rank | extractor | score | Pearson | ranking accuracy |",
        exp.name,
        l.tasks
            .iter()
            .map(|t| t.name())
            .collect::<Vec<_>>()
            .join(", "),
        l.shifts
            .iter()
            .map(|s| s.name())
            .collect::<Vec<_>>()
            .join(", "),
        l.extents.len(),
        l.trials_per_extent
    );
    for s in &l.shifts {
        t.push_str(&format!(" ρ {} |", s.name()));
    }
    t.push_str("\n|---:|---|---:|---:|---:|");
    t.push_str(&"---:|".repeat(l.shifts.len()));
    t.push('\n');
    for (i, (n, _)) in ranked.iter().enumerate() {
        let ci = match (
            get(n, "score/spearman_ci95_lo"),
            get(n, "score/spearman_ci95_hi"),
        ) {
            (Some(a), Some(b)) => format!(" [{a:.2}, {b:.2}]"),
            _ => String::new(),
        };
        t.push_str(&format!(
            "| {} | {n} | {}{ci} | {} | {} |",
            i + 1,
            fmt(get(n, "score/spearman")),
            fmt(get(n, "score/pearson")),
            fmt(get(n, "score/ranking_accuracy"))
        ));
        for s in &l.shifts {
            t.push_str(&format!(
                " {} |",
                fmt(get(n, &format!("shift/{}/spearman", s.name())))
            ));
        }
        t.push('\n');
    }
    t
}
