//! Several seeds of one experiment: `results/<experiment>/seed<N>/`, one
//! per `o2a run FILE --seed N` (`make table-4.5 SEEDS="0 1 2"`). §4.3.2's
//! protocol (10 runs, the top 2 kept) is one seed's; its mean over two runs
//! moves far more between seeds than its ± says (the 2026-12-24 reruns on
//! new seed streams moved push M's O2A completion from -0.09 ± 0.08 to
//! -2.78 ± 0.13), so a claim is better judged over several.
//!
//! The report shows the lowest seed's run (its page, reward curves,
//! trajectory maps); for a simulation run, each method's summaries in
//! Table 4.5, Fig 4.7, the verdicts and the leaderboard's cross-reference
//! become the mean and (population) std over the seeds of each seed's mean
//! over its top runs, and its page gets a table of every seed's figures;
//! for an STO run (§4.4), Fig 4.24's and the §4.4 verdict's summaries become
//! the same over each seed's mean over its runs. Other kinds of run are
//! reported from their lowest seed only, and `reports/README.md` lists them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use o2a_core::results::{MetricRow, read_metrics_csv};

use crate::{ReportError, metric, read_text};

/// The per-method summaries a simulation run writes (o2a_runner::sim), each
/// as `<x>_mean` and `<x>_std` over its top runs, and an STO run
/// (o2a_runner::sto) over its runs: `completion` and `initial_completion`.
const SUMMARIES: [&str; 4] = [
    "completion",
    "policy_completion",
    "pearson",
    "initial_completion",
];

/// The metric that says over how many seeds a method's summaries are.
pub(crate) const SEEDS: &str = "seeds";

/// Over how many seeds a run's figures are means: its seeds' count where it
/// ran under several (`per_seed`), else 1.
pub(crate) fn count(per_seed: &[(u64, Vec<MetricRow>)]) -> usize {
    per_seed.len().max(1)
}

/// A table cell's note of the seeds its figure is a mean over, as Table 4.5
/// writes it: " [3 seeds]", nothing for one seed.
pub(crate) fn cell_note(seeds: usize) -> String {
    match seeds {
        0 | 1 => String::new(),
        n => format!(" [{n} seeds]"),
    }
}

/// The seed of a run directory named `seed<N>`.
pub(crate) fn seed_of(dir: &Path) -> Option<u64> {
    dir.file_name()?
        .to_str()?
        .strip_prefix("seed")?
        .parse()
        .ok()
}

/// The name of a run's folder under its experiment's (`seed0`, `seed1`, ...).
pub(crate) fn run_folder(dir: &Path) -> String {
    dir.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The experiment a run directory belongs to: its parent folder's name.
pub(crate) fn experiment_of(dir: &Path) -> String {
    dir.parent().map(run_folder).unwrap_or_default()
}

/// A verdict's note of the runs whose figures are means over several seeds,
/// the runs of one seed count together in the order they come:
/// "; means over 3 seeds: I, V; over 2 seeds: BG" from ("I", 3), ("V", 3),
/// ("BG", 2), ("M", 1); empty when none has more than one.
pub(crate) fn means_over(counts: impl IntoIterator<Item = (String, usize)>) -> String {
    let mut by_count: Vec<(usize, Vec<String>)> = Vec::new();
    for (run, n) in counts.into_iter().filter(|(_, n)| *n > 1) {
        match by_count.iter_mut().find(|(m, _)| *m == n) {
            Some((_, runs)) => runs.push(run),
            None => by_count.push((n, vec![run])),
        }
    }
    let parts: Vec<String> = by_count
        .iter()
        .enumerate()
        .map(|(i, (n, runs))| {
            let lead = if i == 0 { "means over" } else { "over" };
            format!("{lead} {n} seeds: {}", runs.join(", "))
        })
        .collect();
    if parts.is_empty() {
        String::new()
    } else {
        format!("; {}", parts.join("; "))
    }
}

/// The run directories of each experiment (the parent folder's name) that
/// are named `seed<N>`, sorted by seed.
pub(crate) fn group(dirs: &[PathBuf]) -> BTreeMap<String, Vec<(u64, PathBuf)>> {
    let mut by: BTreeMap<String, Vec<(u64, PathBuf)>> = BTreeMap::new();
    for d in dirs {
        let Some(seed) = seed_of(d) else {
            continue;
        };
        by.entry(experiment_of(d))
            .or_default()
            .push((seed, d.clone()));
    }
    for v in by.values_mut() {
        v.sort_by_key(|(s, _)| *s);
    }
    by
}

/// Every seed's metrics of the experiment whose lowest seed's run is
/// `primary` (with `primary_rows`), in seed order; empty when it has one
/// seed. A seed whose resolved config differs from `primary`'s beyond its
/// `seed:` is an error naming both files.
pub(crate) fn per_seed(
    primary: &Path,
    primary_rows: &[MetricRow],
    seeds: &[(u64, PathBuf)],
) -> Result<Vec<(u64, Vec<MetricRow>)>, ReportError> {
    if seeds.len() < 2 {
        return Ok(vec![]);
    }
    let primary_config = primary.join("config.yaml");
    let want = read_text(&primary_config)?;
    let mut out = Vec::with_capacity(seeds.len());
    for (seed, dir) in seeds {
        if dir == primary {
            out.push((*seed, primary_rows.to_vec()));
            continue;
        }
        let config = dir.join("config.yaml");
        let text = read_text(&config)?;
        if !o2a_core::results::same_run_but_seed(&want, &text) {
            return Err(ReportError::Format {
                path: config,
                message: format!(
                    "differs from {} beyond its `seed:`, so the two cannot be averaged:\n{}\nrerun this seed from the same experiment file (`o2a run FILE --seed {seed} --force`) or remove {}",
                    primary_config.display(),
                    o2a_core::results::line_diff(&want, &text),
                    dir.display()
                ),
            });
        }
        out.push((*seed, read_metrics_csv(&dir.join("metrics.csv"))?));
    }
    Ok(out)
}

/// `primary`'s rows with each method's `<x>_mean` and `<x>_std` replaced by
/// the mean and population std over `per_seed` of each seed's `<x>_mean`,
/// and after each method's `completion_mean` a [`SEEDS`] row: over how many
/// seeds. A seed's NaN (a Pearson of constant rewards) stays in: the mean
/// is then NaN, shown as such, not the mean of the others.
pub(crate) fn across(primary: &[MetricRow], per_seed: &[(u64, Vec<MetricRow>)]) -> Vec<MetricRow> {
    let mut out = Vec::with_capacity(primary.len() + 8);
    for r in primary {
        let summary = SUMMARIES.iter().find_map(|x| {
            let rest = r.metric.strip_prefix(x)?;
            match rest {
                "_mean" => Some((*x, true)),
                "_std" => Some((*x, false)),
                _ => None,
            }
        });
        let Some((x, is_mean)) = summary else {
            out.push(r.clone());
            continue;
        };
        let v: Vec<f64> = per_seed
            .iter()
            .filter_map(|(_, rows)| metric(rows, &r.variant, &format!("{x}_mean")))
            .collect();
        let (m, s) = o2a_analysis::mean_std(&v);
        out.push(MetricRow {
            value: if is_mean { m } else { s },
            ..r.clone()
        });
        if is_mean && x == "completion" {
            out.push(MetricRow::summary(
                &r.experiment,
                &r.variant,
                r.seed,
                SEEDS,
                v.len() as f64,
            ));
        }
    }
    out
}

/// The section a multi-seed run's page ends with: each method's completion
/// and Pearson (means over the top runs) per seed, and over the seeds.
pub(crate) fn page_section(
    name: &str,
    rows: &[MetricRow],
    per_seed: &[(u64, Vec<MetricRow>)],
) -> String {
    if per_seed.is_empty() {
        return String::new();
    }
    let seeds: Vec<String> = per_seed.iter().map(|(s, _)| s.to_string()).collect();
    let mut t = format!(
        "\n## Seeds\n\nThe tables above are seed {}'s run; `results/{name}/` holds seeds {}. Each cell: task completion / Pearson r(reward, oracle), each the mean over that seed's top runs. The last column, which Table 4.5, Fig 4.7 and the verdicts use, is the mean ± std (population) over the seeds.\n\n| method | {} | over the seeds |\n|---|{}---|\n",
        per_seed[0].0,
        seeds.join(", "),
        seeds
            .iter()
            .map(|s| format!("seed {s}"))
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(seeds.len())
    );
    let f = |v: Option<f64>| v.map_or_else(|| "—".into(), |x| format!("{x:.3}"));
    let methods = crate::chapter4::in_table_order(
        rows.iter()
            .filter(|r| r.metric == "completion_mean")
            .map(|r| &r.variant),
    );
    for m in methods {
        let cells: Vec<String> = per_seed
            .iter()
            .map(|(_, rs)| {
                format!(
                    "{} / {}",
                    f(metric(rs, &m, "completion_mean")),
                    f(metric(rs, &m, "pearson_mean"))
                )
            })
            .collect();
        let both = |x: &str| {
            crate::pm(metric(rows, &m, &format!("{x}_mean")).zip(metric(
                rows,
                &m,
                &format!("{x}_std"),
            )))
        };
        t.push_str(&format!(
            "| {m} | {} | {} / {} |\n",
            cells.join(" | "),
            both("completion"),
            both("pearson")
        ));
    }
    t
}

/// How the report reads an experiment's seeds.
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Kind {
    /// A DDPG simulation run: its summaries are averaged over the seeds.
    Sim,
    /// An STO run (§4.4): its summaries are averaged over the seeds.
    Sto,
    /// Any other run: read from its lowest seed.
    Other,
}

/// The report's paragraph on the experiments run under several seeds
/// (experiment, its seeds, its [`Kind`]): see this module.
pub(crate) fn readme_note(multi: &[(String, Vec<u64>, Kind)]) -> String {
    let mut s = String::from("**Seeds.** ");
    if multi.is_empty() {
        s.push_str(
            "Every experiment in `results/` ran under one seed (the seed its file names). `o2a run FILE --seed N` runs another into `results/<experiment>/seed<N>/` (`make table-4.5 SEEDS=\"0 1 2\"`: every canonical simulation run under each); a simulation run's Table 4.5, Fig 4.7 and verdict figures are then the mean ± std over its seeds.\n\n",
        );
        return s;
    }
    let list = |kind: Kind| {
        multi
            .iter()
            .filter(|m| m.2 == kind)
            .map(|(n, seeds, _)| {
                let seeds: Vec<String> = seeds.iter().map(u64::to_string).collect();
                format!("`{n}` (seeds {})", seeds.join(", "))
            })
            .collect::<Vec<_>>()
    };
    let (sims, stos, others) = (list(Kind::Sim), list(Kind::Sto), list(Kind::Other));
    if !sims.is_empty() {
        s.push_str(&format!(
            "Simulation runs under several seeds: {}. Their figures in Table 4.5, Fig 4.7, the verdicts and the leaderboard's cross-reference are each method's mean ± std (population) over the seeds of that seed's mean over its top runs (§4.3.2's protocol, once per seed; a cell over several seeds says how many); the run's page, reward curves and trajectory maps are its lowest seed's, and the page ends with every seed's figures. ",
            sims.join(", ")
        ));
    }
    if !stos.is_empty() {
        s.push_str(&format!(
            "STO runs (§4.4) under several seeds: {}. Their figures in Fig 4.24, `real_robot.md` and the §4.4 verdict are each method's mean ± std (population) over the seeds of that seed's mean over its runs; Fig 4.23's snapshots are the lowest seed's. ",
            stos.join(", ")
        ));
    }
    if !others.is_empty() {
        s.push_str(&format!(
            "Reported from their lowest seed only: {}. ",
            others.join(", ")
        ));
    }
    s.push_str("Any other experiment ran under one seed.\n\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(variant: &str, seed: u64, metric: &str, value: f64) -> MetricRow {
        MetricRow::summary("e", variant, seed, metric, value)
    }

    /// A seed's summary rows of one method, as o2a_runner::sim writes them.
    fn seed_rows(seed: u64, completion: f64, pearson: f64) -> Vec<MetricRow> {
        vec![
            row("o2a", 1, "top_completion", 9.0),
            row("o2a", seed, "completion_mean", completion),
            row("o2a", seed, "completion_std", 0.5),
            row("o2a", seed, "pearson_mean", pearson),
            row("o2a", seed, "pearson_std", 0.25),
        ]
    }

    #[test]
    fn means_over_groups_the_runs_by_their_seed_count() {
        let c = |v: &[(&str, usize)]| means_over(v.iter().map(|(r, n)| (r.to_string(), *n)));
        assert_eq!(
            c(&[("I", 3), ("V", 3), ("BG", 2), ("M", 1), ("Obj", 3)]),
            "; means over 3 seeds: I, V, Obj; over 2 seeds: BG"
        );
        assert_eq!(c(&[("push LR", 3)]), "; means over 3 seeds: push LR");
        assert_eq!(c(&[("I", 1), ("V", 1)]), "");
        assert_eq!(c(&[]), "");
    }

    #[test]
    fn summaries_become_mean_and_std_over_seeds() {
        let s0 = seed_rows(0, -1.0, 0.2);
        let per = vec![
            (0, s0.clone()),
            (1, seed_rows(1, -2.0, 0.4)),
            (2, seed_rows(2, -4.5, 0.9)),
        ];
        let got = across(&s0, &per);
        // By hand: completion mean (-1 - 2 - 4.5)/3 = -2.5; deviations 1.5,
        // 0.5, -2 -> variance (2.25 + 0.25 + 4)/3 = 6.5/3.
        let m = |k: &str| metric(&got, "o2a", k).unwrap();
        assert!((m("completion_mean") + 2.5).abs() < 1e-12);
        assert!((m("completion_std") - (6.5f64 / 3.0).sqrt()).abs() < 1e-12);
        // Pearson mean 0.5; deviations -0.3, -0.1, 0.4 -> variance 0.26/3.
        assert!((m("pearson_mean") - 0.5).abs() < 1e-12);
        assert!((m("pearson_std") - (0.26f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(m(SEEDS), 3.0);
        // The per-run rows stay the lowest seed's.
        assert_eq!(m("top_completion"), 9.0);
        assert_eq!(got.len(), s0.len() + 1);
    }

    #[test]
    fn a_seed_without_a_pearson_makes_the_mean_nan() {
        let s0 = seed_rows(0, -1.0, 0.2);
        let per = vec![(0, s0.clone()), (1, seed_rows(1, -2.0, f64::NAN))];
        let got = across(&s0, &per);
        assert!(metric(&got, "o2a", "pearson_mean").unwrap().is_nan());
        assert!((metric(&got, "o2a", "completion_mean").unwrap() + 1.5).abs() < 1e-12);
    }

    #[test]
    fn run_dirs_group_by_experiment_in_seed_order() {
        let d = |s: &str| PathBuf::from(format!("results/{s}"));
        let g = group(&[
            d("a/seed10"),
            d("a/seed2"),
            d("a/seed0"),
            d("b/seed0"),
            d("bench/zen4"),
        ]);
        let seeds: Vec<u64> = g["a"].iter().map(|(s, _)| *s).collect();
        assert_eq!(seeds, [0, 2, 10]);
        assert_eq!(g["b"].len(), 1);
        assert!(!g.contains_key("bench"));
    }
}
