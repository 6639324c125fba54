//! The verdicts' comparisons over seeds. A Chapter 4 verdict compares means
//! over a few seeds, and one seed's figure moves far between seeds (§4.3.5's
//! stand-in networks: reach V generic pool5 completed 0.33, -1.33 and -1.54
//! on seeds 0, 1, 2), so a difference of means alone does not say whether a
//! claim holds. Each comparison here is one *gap* per shift and seed, signed
//! so that a positive gap is the claim's side (O2A's completion minus the
//! better baseline's, ρ − 0.5, generic minus narrow, half the oracle's
//! completion minus O2A's), and its 95% Student-t interval over the seeds
//! ([`o2a_analysis::t_interval`]): *holds* where the interval lies above
//! zero, *fails* where below, *not separated* where it spans zero. With
//! three seeds the interval's half-width is 4.30 standard errors, so only a
//! gap that is large against its spread is separated; `seed_spread.md`
//! also says how many seeds the same mean and spread would need.

use std::collections::BTreeSet;
use std::path::Path;

use o2a_core::results::MetricRow;

use crate::SimRun;

/// The intervals' confidence level.
pub(crate) const LEVEL: f64 = 0.95;

/// The most seeds [`values_to_separate`](o2a_analysis::values_to_separate)
/// looks for.
const SEEDS_CAP: usize = 1000;

/// One shift's (or layout's) gap of a comparison, per seed.
pub(crate) struct Gap {
    /// The shift, e.g. "V" or "push LR".
    pub label: String,
    /// (seed, gap): positive on the claim's side.
    pub seeds: Vec<(u64, f64)>,
}

/// Where a gap's interval over the seeds lies.
#[derive(Debug, PartialEq)]
pub(crate) enum Side {
    /// Wholly above zero: the claim's side.
    Holds,
    /// Wholly below zero.
    Fails,
    /// Spanning zero.
    Open,
    /// Under two seeds: no interval.
    OneSeed,
}

impl Gap {
    fn values(&self) -> Vec<f64> {
        self.seeds.iter().map(|(_, g)| *g).collect()
    }

    /// The 95% interval of the mean gap, with two seeds or more.
    pub(crate) fn interval(&self) -> Option<(f64, f64)> {
        o2a_analysis::t_interval(&self.values(), LEVEL)
    }

    pub(crate) fn side(&self) -> Side {
        match self.interval() {
            None => Side::OneSeed,
            Some((lo, _)) if lo > 0.0 => Side::Holds,
            Some((_, hi)) if hi < 0.0 => Side::Fails,
            Some(_) => Side::Open,
        }
    }
}

/// One verdict's comparison: what its gap is and one [`Gap`] per shift.
pub(crate) struct Spread {
    /// The gap in words, e.g. "O2A's completion minus the better baseline's".
    pub quantity: String,
    pub gaps: Vec<Gap>,
}

impl Spread {
    /// The verdict table's cell: "holds under Obj; fails under V; not
    /// separated under I, BG", each part only where a shift falls in it;
    /// "one seed" where no shift has two.
    pub(crate) fn cell(&self) -> String {
        let of = |side: Side| -> Vec<&str> {
            self.gaps
                .iter()
                .filter(|g| g.side() == side)
                .map(|g| g.label.as_str())
                .collect()
        };
        let mut parts = Vec::new();
        for (side, words) in [
            (Side::Holds, "holds under"),
            (Side::Fails, "fails under"),
            (Side::Open, "not separated under"),
            (Side::OneSeed, "one seed:"),
        ] {
            let labels = of(side);
            if !labels.is_empty() {
                parts.push(format!("{words} {}", labels.join(", ")));
            }
        }
        if parts.len() == 1 && parts[0].starts_with("one seed") {
            return "one seed".into();
        }
        parts.join("; ")
    }

    /// The comparison's table on `seed_spread.md`: a row per shift with its
    /// gap per seed, the mean, the 95% interval, the verdict and how many
    /// seeds the same mean and spread would need to be separated.
    pub(crate) fn page_section(&self, claim: &str) -> String {
        let seeds: BTreeSet<u64> = self
            .gaps
            .iter()
            .flat_map(|g| g.seeds.iter().map(|(s, _)| *s))
            .collect();
        let mut t = format!(
            "## {claim}\n\nGap per seed: {}; the claim's side is above zero.\n\n| shift | {} | mean | 95% interval | over the seeds | seeds to separate at this spread |\n|---|{}---:|---|---|---:|\n",
            self.quantity,
            seeds
                .iter()
                .map(|s| format!("seed {s}"))
                .collect::<Vec<_>>()
                .join(" | "),
            "---:|".repeat(seeds.len())
        );
        for g in &self.gaps {
            let cells: Vec<String> = seeds
                .iter()
                .map(|s| {
                    g.seeds
                        .iter()
                        .find(|(k, _)| k == s)
                        .map_or("—".into(), |(_, v)| format!("{v:.3}"))
                })
                .collect();
            let v = g.values();
            let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
            let side = g.side();
            let (interval, needed) = match g.interval() {
                None => ("—".to_string(), "—".to_string()),
                Some((lo, hi)) => {
                    let needed = if side == Side::Open {
                        o2a_analysis::values_to_separate(&v, 0.0, LEVEL, SEEDS_CAP)
                            .map_or(format!("> {SEEDS_CAP}"), |n| n.to_string())
                    } else {
                        "separated".to_string()
                    };
                    (format!("[{lo:.3}, {hi:.3}]"), needed)
                }
            };
            let verdict = match side {
                Side::Holds => "holds",
                Side::Fails => "fails",
                Side::Open => "not separated",
                Side::OneSeed => "one seed",
            };
            t.push_str(&format!(
                "| {} | {} | {mean:.3} | {interval} | {verdict} | {needed} |\n",
                g.label,
                cells.join(" | ")
            ));
        }
        t.push('\n');
        t
    }
}

/// A method's `metric` per seed of `run`: each seed's where it ran under
/// several, else its one run's, under the seed its folder names.
pub(crate) fn per_seed(run: &SimRun, method: &str, metric: &str) -> Vec<(u64, f64)> {
    seed_values(&run.dir, &run.rows, &run.per_seed, method, metric)
}

/// [`per_seed`] of any run: its directory, its rows and every seed's
/// (empty for a run of one seed).
pub(crate) fn seed_values(
    dir: &Path,
    rows: &[MetricRow],
    per_seed: &[(u64, Vec<MetricRow>)],
    method: &str,
    metric: &str,
) -> Vec<(u64, f64)> {
    if per_seed.is_empty() {
        let seed = crate::seeds::seed_of(dir).unwrap_or(0);
        return crate::metric(rows, method, metric)
            .map(|v| vec![(seed, v)])
            .unwrap_or_default();
    }
    per_seed
        .iter()
        .filter_map(|(s, rows)| Some((*s, crate::metric(rows, method, metric)?)))
        .collect()
}

/// `f` of the values of the seeds that every one of `series` has, in seed
/// order: the gap of a comparison between methods, or runs, of one seed.
pub(crate) fn paired(series: &[Vec<(u64, f64)>], f: impl Fn(&[f64]) -> f64) -> Vec<(u64, f64)> {
    let Some(first) = series.first() else {
        return vec![];
    };
    first
        .iter()
        .filter_map(|(s, _)| {
            let v: Option<Vec<f64>> = series
                .iter()
                .map(|x| x.iter().find(|(k, _)| k == s).map(|(_, v)| *v))
                .collect();
            Some((*s, f(&v?)))
        })
        .collect()
}

/// `seed_spread.md`: every comparison's table, in the verdicts' order.
pub(crate) fn page(spreads: &[(&str, &Spread)]) -> String {
    let mut md = String::from(
        "# The verdicts' comparisons over seeds\n\n\
         Generated by `o2a report` from `results/`. A Chapter 4 verdict compares means over the seeds each run has; this page tests each of its comparisons \
         against the spread of those seeds. Per shift, the *gap* is signed so that the claim's side is above zero; its 95% Student-t interval over the seeds \
         (the mean ± t(0.975, n − 1) · s / √n, s the sample standard deviation; scipy's `stats.t.interval`) *holds* where it lies above zero, *fails* where below, \
         and is *not separated* where it spans zero. With three seeds t = 4.30. The last column is the fewest seeds at which the same mean and sample spread \
         would give an interval clear of zero: a planning figure, since more seeds move both.\n\n",
    );
    for (claim, s) in spreads {
        md.push_str(&s.page_section(claim));
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gap(label: &str, v: &[f64]) -> Gap {
        Gap {
            label: label.into(),
            seeds: v.iter().enumerate().map(|(i, x)| (i as u64, *x)).collect(),
        }
    }

    #[test]
    fn sides_follow_the_interval_and_the_cell_lists_them() {
        // 1.0, 1.1, 0.9: mean 1, s = 0.1, half-width 4.303 · 0.1 / √3 = 0.248.
        let holds = gap("I", &[1.0, 1.1, 0.9]);
        let (lo, hi) = holds.interval().unwrap();
        assert!((lo - (1.0 - 4.302652729749462 * 0.1 / 3f64.sqrt())).abs() < 1e-9);
        assert!((hi - (1.0 + 4.302652729749462 * 0.1 / 3f64.sqrt())).abs() < 1e-9);
        assert_eq!(holds.side(), Side::Holds);
        // The same gaps negated fail; a mean of 0.33 over 1, -1, 1 is open.
        assert_eq!(gap("V", &[-1.0, -1.1, -0.9]).side(), Side::Fails);
        assert_eq!(gap("M", &[1.0, -1.0, 1.0]).side(), Side::Open);
        assert_eq!(gap("BG", &[0.5]).side(), Side::OneSeed);
        let s = Spread {
            quantity: "q".into(),
            gaps: vec![
                gap("I", &[1.0, 1.1, 0.9]),
                gap("V", &[-1.0, -1.1, -0.9]),
                gap("Obj", &[1.0, -1.0, 1.0]),
                gap("M", &[1.0, -1.0, 1.0]),
                gap("BG", &[0.5]),
            ],
        };
        assert_eq!(
            s.cell(),
            "holds under I; fails under V; not separated under Obj, M; one seed: BG"
        );
        let one = Spread {
            quantity: "q".into(),
            gaps: vec![gap("I", &[0.2]), gap("V", &[-0.2])],
        };
        assert_eq!(one.cell(), "one seed");
    }

    #[test]
    fn the_page_gives_each_seed_the_interval_and_the_seeds_needed() {
        let s = Spread {
            quantity: "generic minus narrow".into(),
            gaps: vec![
                gap("V", &[0.98, -1.18, -1.56]),
                Gap {
                    label: "M".into(),
                    seeds: vec![(0, 0.5), (2, 0.7)],
                },
            ],
        };
        let md = s.page_section("claim");
        assert!(
            md.contains("| shift | seed 0 | seed 1 | seed 2 | mean |"),
            "{md}"
        );
        // scipy (scripts/make_t_interval_fixtures.py, case 0): interval
        // [-3.990, 2.817], 24 seeds to separate at this mean and spread.
        assert!(
            md.contains(
                "| V | 0.980 | -1.180 | -1.560 | -0.587 | [-3.990, 2.817] | not separated | 24 |"
            ),
            "{md}"
        );
        // M lacks seed 1; its two seeds 0.5, 0.7: s = 0.1414, half-width
        // 12.706 · 0.1414 / √2 = 1.271 around 0.6.
        assert!(
            md.contains("| M | 0.500 | — | 0.700 | 0.600 | [-0.671, 1.871] | not separated |"),
            "{md}"
        );
    }

    #[test]
    fn pairing_keeps_the_seeds_every_series_has() {
        let a = vec![(0, 1.0), (1, 2.0), (2, 3.0)];
        let b = vec![(0, 0.5), (2, 1.0)];
        let got = paired(&[a, b], |v| v[0] - v[1]);
        assert_eq!(got, vec![(0, 0.5), (2, 2.0)]);
        assert!(paired(&[], |v| v[0]).is_empty());
    }
}
