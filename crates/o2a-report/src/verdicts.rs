//! The README's verdicts on the thesis's claims, each computed from the
//! runs it names.

use std::path::{Path, PathBuf};

use o2a_core::results::{MetricRow, read_metrics_csv};
use o2a_experiment::task::{Shift, Task};

use crate::spread::{self, Gap, Spread};
use crate::{SimRun, Written, metric};

/// One claim of the thesis and its verdict, computed from the runs; where
/// the verdict compares means over seeds, the same comparison against the
/// seeds' spread (crate::spread).
pub(crate) struct Claim {
    pub claim: String,
    pub verdict: String,
    pub spread: Option<Spread>,
}

impl Claim {
    pub(crate) fn with_spread(claim: String, verdict: String, spread: Spread) -> Self {
        Claim {
            claim,
            verdict,
            spread: Some(spread),
        }
    }
}

impl From<(String, String)> for Claim {
    fn from((claim, verdict): (String, String)) -> Self {
        Claim {
            claim,
            verdict,
            spread: None,
        }
    }
}

/// Appends the verdicts table to `readme`: Chapter 4's `claims` first, then
/// Table 3.6's, Fig 6.2's (`anova_claims`) and Figs 4.18-4.19's; writes
/// `seed_spread.md` where a verdict compares runs of several seeds.
pub(crate) fn write_verdicts(
    out: &Path,
    sims: &[SimRun],
    analyses: &[(String, PathBuf, String)],
    graded: &[(String, Vec<MetricRow>, String)],
    mut claims: Vec<Claim>,
    anova_claims: Vec<(String, String)>,
    readme: &mut String,
    written: &mut Written,
) -> Result<(), crate::ReportError> {
    for (name, dir, _) in analyses {
        let rows = read_metrics_csv(&dir.join("metrics.csv"))?;
        let aris: Vec<f64> = rows
            .iter()
            .filter(|r| r.variant == "Baseline-R" && r.metric == "eval/ari")
            .map(|r| r.value)
            .collect();
        if !aris.is_empty() {
            let m = o2a_analysis::mean_std(&aris).0;
            claims.push(Claim::from((
                format!("{name}: random weights give action vectors that do not cluster by task (Baseline-R ARI 0.07, Table 3.6)"),
                format!("{} (ours: ARI {m:.2} over {} clustering seeds)", if m < 0.2 { "holds" } else { "does not hold" }, aris.len()),
            )));
        }
    }
    // Table 3.6's central comparison: pre-trained pool5 against random weights
    // of the same network (our CPU-profile control).
    let ari_of = |run: &str, variant: &str| -> Option<f64> {
        let (_, dir, _) = analyses.iter().find(|(n, _, _)| n == run)?;
        let rows = read_metrics_csv(&dir.join("metrics.csv")).ok()?;
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r.variant == variant && r.metric == "eval/ari")
            .map(|r| r.value)
            .collect();
        (!v.is_empty()).then(|| o2a_analysis::mean_std(&v).0)
    };
    if let (Some(p), Some(r)) = (
        ari_of("table_3_6_synth_lmd_pretrained", "pool5"),
        ari_of("table_3_6_synth_lmd_cpu_random", "Baseline-R"),
    ) {
        claims.push(Claim::from((
            "pre-training for action recognition makes pool5 cluster the tasks better than random weights (Table 3.6: 0.26 vs 0.07)".to_string(),
            format!(
                "{} (ours, SynthLMD, CPU profile pre-trained on the generic set: {p:.2} vs {r:.2} with random weights)",
                if p > r { "holds" } else { "does not hold" }
            ),
        )));
    }
    // §4.3.5 / Table 4.7: pre-training on a generic action set transfers
    // better than on a narrow manipulation set (NN:UCF101 over NN:MIME).
    if let (Some(g), Some(n)) = (
        ari_of("table_3_6_synth_lmd_pretrained", "pool5"),
        ari_of("table_3_6_synth_lmd_narrow", "pool5"),
    ) {
        claims.push(Claim::from((
            "pre-training on a generic action set gives better action vectors than on a narrow manipulation set (§4.3.5, NN:UCF101 over NN:MIME), pool5 ARI".to_string(),
            format!(
                "{} (ours, SynthLMD, CPU profile: generic-set pre-training {g:.2} vs narrow-set {n:.2}; the narrow set and SynthLMD come from the same simulator)",
                if g > n { "holds" } else { "does not hold" }
            ),
        )));
    }
    // Table 3.8: each class is nearer itself than any other class.
    for (name, dir, _) in analyses {
        let rows = read_metrics_csv(&dir.join("metrics.csv"))?;
        let mut taps: Vec<String> = Vec::new();
        for r in &rows {
            if r.metric.starts_with("eval/cosine/")
                && !r.variant.contains('+')
                && !r.variant.starts_with("checkpoint")
                && !taps.contains(&r.variant)
            {
                taps.push(r.variant.clone());
            }
        }
        if taps.is_empty() {
            continue;
        }
        let holds: Vec<&String> = taps
            .iter()
            .filter(|t| {
                let get = |a: &str, b: &str| {
                    rows.iter()
                        .find(|r| &r.variant == *t && r.metric == format!("eval/cosine/{a}/{b}"))
                        .map(|r| r.value)
                };
                let classes: std::collections::BTreeSet<&str> = rows
                    .iter()
                    .filter(|r| &r.variant == *t)
                    .filter_map(|r| r.metric.strip_prefix("eval/cosine/")?.split('/').next())
                    .collect();
                classes.iter().all(|a| {
                    let d = get(a, a).unwrap_or(f64::NAN);
                    classes
                        .iter()
                        .filter(|b| *b != a)
                        .all(|b| get(a, b).is_some_and(|x| d > x))
                })
            })
            .collect();
        claims.push(Claim::from((
            format!("{name}: intra-class cosine similarity exceeds inter-class (Table 3.8)"),
            format!(
                "{} (ours: {} of {} taps{})",
                if holds.len() == taps.len() {
                    "holds"
                } else {
                    "does not hold"
                },
                holds.len(),
                taps.len(),
                if holds.is_empty() {
                    String::new()
                } else {
                    format!(
                        ": {}",
                        holds
                            .iter()
                            .map(|s| s.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                }
            ),
        )));
    }
    // The same claim with a real pre-trained network, on the real
    // demonstrations: Kinetics-400 I3D against its own random weights.
    for tap in ["mixed_5c", "logits"] {
        if let (Some(p), Some(r)) = (
            ari_of("table_3_6_thesis_demos_i3d", tap),
            ari_of(
                "table_3_6_thesis_demos_i3d_random",
                &format!("{tap} (random weights)"),
            ),
        ) {
            claims.push(Claim::from((
                format!("pre-training for action recognition makes the action vector cluster the tasks better than random weights (Table 3.6: 0.26 vs 0.07), I3D {tap}"),
                format!(
                    "{} (ours, the 9 real thesis demonstrations, reach vs push, I3D pre-trained on Kinetics-400: {p:.2} vs {r:.2} with random weights)",
                    if p > r { "holds" } else { "does not hold" }
                ),
            )));
        }
    }
    claims.extend(anova_claims.into_iter().map(Claim::from));
    for (name, rows, _) in graded {
        if let Some(rho) = crate::primary_o2a(rows).and_then(|m| metric(rows, m, "pearson")) {
            claims.push(Claim::from((
                format!("{name}: the O2A reward rises with task completion (Figs 4.18–4.19)"),
                format!(
                    "{} (ours: Pearson r = {rho:.2} over the graded clips)",
                    if rho > 0.5 { "holds" } else { "does not hold" }
                ),
            )));
        }
    }
    for task in [Task::Reach, Task::Push] {
        if !sims.iter().any(|s| s.task == task) {
            claims.push(Claim::from((
                format!("{task}: O2A vs baselines and oracle (Fig 4.7, Table 4.5)"),
                "not yet run".to_string(),
            )));
        }
    }
    claims.extend(layout_claims(sims));
    let spreads: Vec<(&str, &Spread)> = claims
        .iter()
        .filter_map(|c| Some((c.claim.as_str(), c.spread.as_ref()?)))
        .filter(|(_, s)| s.gaps.iter().any(|g| g.seeds.len() > 1))
        .collect();
    readme.push_str("\n## Verdicts on the thesis's claims\n\nEach verdict is computed from the runs it names; which network each run used is in **Extractors** above, and each Chapter 4 verdict names the O2A method it read.");
    if !spreads.is_empty() {
        readme.push_str(" The last column tests a verdict's comparison per shift against the spread of its seeds: *holds* or *fails* where the 95% Student-t interval of the gap over the seeds lies on one side of zero, *not separated* where it spans zero ([seed_spread.md](seed_spread.md): each seed's gap, the interval, and how many seeds would separate it); — where the verdict reads runs of one seed or no seeds.");
        let p = out.join("seed_spread.md");
        crate::write(&p, &spread::page(&spreads))?;
        written.files.push(p);
    }
    readme.push_str("\n\n| claim | verdict | over the seeds |\n|---|---|---|\n");
    for c in &claims {
        let over = c.spread.as_ref().map_or("—".to_string(), Spread::cell);
        readme.push_str(&format!("| {} | {} | {over} |\n", c.claim, c.verdict));
    }
    Ok(())
}

/// §4.3.6: under a changed layout the demonstration shows another task, so
/// O2A should fail: we call a run a failure where O2A's completion is below
/// half the oracle's under the same layout. Judged on the runs from the real
/// demonstrations, and apart on those from the simulator's.
fn layout_claims(sims: &[SimRun]) -> Vec<Claim> {
    let mut claims = Vec::new();
    let kinds: [(&str, fn(&SimRun) -> bool); 2] = [
        ("", |s| s.canonical),
        (
            ", from the simulator's demonstration",
            SimRun::simulated_demo,
        ),
    ];
    for (label, kind) in kinds {
        // (task, layout, O2A method, its completion, the oracle's, over how
        // many seeds: a run with several has means over them, crate::seeds;
        // half the oracle's completion minus O2A's, per seed).
        let mut layout: Vec<(Task, Shift, &str, f64, f64, usize, Vec<(u64, f64)>)> = sims
            .iter()
            .filter(|s| kind(s) && s.shift.is_layout())
            .filter_map(|s| {
                let m = crate::primary_o2a(&s.rows)?;
                let c = |m: &str| spread::per_seed(s, m, "completion_mean");
                Some((
                    s.task,
                    s.shift,
                    m,
                    metric(&s.rows, m, "completion_mean")?,
                    metric(&s.rows, "oracle", "completion_mean")?,
                    s.seeds(),
                    spread::paired(&[c("oracle"), c(m)], |v| 0.5 * v[0] - v[1]),
                ))
            })
            .collect();
        // The simulated-demonstration line only where such runs exist.
        if layout.is_empty() && !label.is_empty() {
            continue;
        }
        layout.sort_by_key(|(t, s, ..)| (t.name(), s.name()));
        let claim = format!(
            "Layout shifts L-L / L-R{label}: O2A fails (§4.3.6; failing: O2A's completion below half the oracle's)"
        );
        if layout.is_empty() {
            claims.push(Claim::from((claim, "not yet run".to_string())));
            continue;
        }
        let fails = layout
            .iter()
            .filter(|(_, _, _, o, k, ..)| *o < 0.5 * k)
            .count();
        let seeds = crate::seeds::means_over(
            layout
                .iter()
                .map(|(t, s, .., n, _)| (format!("{t} {s}"), *n)),
        );
        let verdict = format!(
            "{} (ours: {fails} of {} fail; {}{seeds})",
            if fails == layout.len() {
                "holds"
            } else {
                "does not hold"
            },
            layout.len(),
            layout
                .iter()
                .map(|(t, s, m, o, k, ..)| format!("{t} {s} {m} {o:.3} vs oracle {k:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let gaps = layout
            .iter()
            .map(|(t, s, .., gap)| Gap {
                label: format!("{t} {s}"),
                seeds: gap.clone(),
            })
            .collect();
        claims.push(Claim::with_spread(
            claim,
            verdict,
            Spread {
                quantity: "half the oracle's task completion minus O2A's".into(),
                gaps,
            },
        ));
    }
    claims
}
