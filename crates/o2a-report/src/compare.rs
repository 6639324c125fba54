//! Metric comparison against a committed baseline (`results/baselines/*.json`),
//! for `o2a compare` and `o2a nightly`.

use std::path::{Path, PathBuf};

use o2a_core::results::{MetricRow, RunMeta, RunStatus, read_metrics_csv};
use serde::{Deserialize, Serialize};

use crate::ReportError;

/// One metric in a baseline, with the tolerance it may move by.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaselineMetric {
    pub experiment: String,
    pub variant: String,
    pub metric: String,
    pub value: f64,
    /// Allowed absolute difference on the machine that measured the baseline
    /// (where a run repeats to the bit, on any thread count).
    pub tolerance: f64,
    /// Allowed absolute difference on another machine, whose Mesa, MuJoCo or
    /// CPU kernels move rendered pixels and so the outcomes of learning;
    /// absent means `tolerance`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cross_machine_tolerance: Option<f64>,
}

impl BaselineMetric {
    /// The tolerance that applies on `same_machine` or another.
    pub fn tolerance_on(&self, same_machine: bool) -> f64 {
        match (same_machine, self.cross_machine_tolerance) {
            (false, Some(t)) => t,
            _ => self.tolerance,
        }
    }
}

/// Relative tolerance of a baseline on the machine that measured it: runs
/// repeat to the bit there (`tests/sim_e2e.rs` checks 1 and 2 threads), so
/// this only absorbs the decimal printing of means.
pub const SAME_MACHINE_REL: f64 = 1e-9;

/// A committed baseline: where and when it was measured, and its metrics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Baseline {
    pub machine: String,
    pub date: String,
    pub commit: String,
    pub metrics: Vec<BaselineMetric>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Pass,
    Regression,
    /// In the baseline, not measured now.
    Missing,
    /// Measured now, not in the baseline (write a new baseline on purpose).
    NotInBaseline,
}

#[derive(Debug, Clone, PartialEq)]
pub struct CompareRow {
    pub key: String,
    pub baseline: f64,
    pub now: Option<f64>,
    pub tolerance: f64,
    pub verdict: Verdict,
}

/// Key of a metric: experiment / variant / metric (seeds averaged).
pub fn key(experiment: &str, variant: &str, metric: &str) -> String {
    format!("{experiment}/{variant}/{metric}")
}

/// Every complete run's metrics under a results root
/// (`<root>/<experiment>/seed<N>/metrics.csv`), sorted by path.
pub fn collect_metrics(root: &Path) -> Result<Vec<MetricRow>, ReportError> {
    let mut rows = Vec::new();
    for dir in run_dirs(root)? {
        rows.extend(read_metrics_csv(&dir.join("metrics.csv"))?);
    }
    Ok(rows)
}

/// Complete run directories under `root`, sorted.
pub fn run_dirs(root: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let mut out = Vec::new();
    let read = |p: &Path| -> Result<Vec<PathBuf>, ReportError> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(p)
            .map_err(ReportError::io(&p))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_dir())
            .collect();
        v.sort();
        Ok(v)
    };
    for exp in read(root)? {
        for run in read(&exp)? {
            let Ok(text) = std::fs::read_to_string(run.join("run.json")) else {
                continue;
            };
            let Ok(meta) = serde_json::from_str::<RunMeta>(&text) else {
                continue;
            };
            if meta.status == RunStatus::Complete && run.join("metrics.csv").exists() {
                out.push(run);
            }
        }
    }
    Ok(out)
}

/// Compares `now` with `base`, under the same-machine tolerances when
/// `machine` is the one that measured the baseline and the cross-machine ones
/// otherwise; a metric missing now is a failure too; one measured now that the
/// baseline does not hold is listed as such (it used to be dropped silently),
/// not compared.
pub fn compare(
    now: &[MetricRow],
    base: &Baseline,
    machine: &str,
) -> Result<Vec<CompareRow>, ReportError> {
    let same = base.machine == machine;
    let agg = crate::frame::means_by_key(now)?;
    let mut rows: Vec<CompareRow> = base
        .metrics
        .iter()
        .map(|m| {
            let k = key(&m.experiment, &m.variant, &m.metric);
            let v = agg.get(&k).copied();
            let tolerance = m.tolerance_on(same);
            let verdict = match v {
                None => Verdict::Missing,
                Some(x) if (x - m.value).abs() <= tolerance => Verdict::Pass,
                Some(_) => Verdict::Regression,
            };
            CompareRow {
                key: k,
                baseline: m.value,
                now: v,
                tolerance,
                verdict,
            }
        })
        .collect();
    let known: std::collections::BTreeSet<String> = rows.iter().map(|r| r.key.clone()).collect();
    for (k, v) in &agg {
        if !known.contains(k) {
            rows.push(CompareRow {
                key: k.clone(),
                baseline: f64::NAN,
                now: Some(*v),
                tolerance: f64::NAN,
                verdict: Verdict::NotInBaseline,
            });
        }
    }
    Ok(rows)
}

/// The default cross-machine tolerance of a metric: `abs + rel * |value|` for
/// the analysis metrics (deterministic up to floating point), and a wide 0.3
/// for the outcomes of learning (task completion, correlations, rewards),
/// which another machine's Mesa or MuJoCo build moves through the rendered
/// pixels. On the baseline's own machine [`SAME_MACHINE_REL`] applies.
pub fn cross_machine_tolerance(metric: &str, value: f64, abs: f64, rel: f64) -> f64 {
    let learned = ["completion", "pearson", "reward"]
        .iter()
        .any(|k| metric.contains(k));
    if learned {
        (0.3f64).max(abs + rel * value.abs())
    } else {
        abs + rel * value.abs()
    }
}

/// A baseline from current metrics measured on `machine`: same-machine
/// tolerances of [`SAME_MACHINE_REL`] and [`cross_machine_tolerance`]s.
pub fn make_baseline(
    now: &[MetricRow],
    machine: &str,
    date: &str,
    commit: &str,
    abs: f64,
    rel: f64,
) -> Result<Baseline, ReportError> {
    let metrics = crate::frame::means_by_key(now)?
        .into_iter()
        .map(|(k, value)| {
            let mut parts = k.splitn(3, '/');
            BaselineMetric {
                experiment: parts.next().unwrap_or_default().to_string(),
                variant: parts.next().unwrap_or_default().to_string(),
                metric: parts.next().unwrap_or_default().to_string(),
                tolerance: SAME_MACHINE_REL * (1.0 + value.abs()),
                cross_machine_tolerance: Some(cross_machine_tolerance(&k, value, abs, rel)),
                value,
            }
        })
        .collect();
    Ok(Baseline {
        machine: machine.into(),
        date: date.into(),
        commit: commit.into(),
        metrics,
    })
}

pub fn read_baseline(path: &Path) -> Result<Baseline, ReportError> {
    let text = std::fs::read_to_string(path).map_err(ReportError::io(&path))?;
    let b: Baseline = serde_json::from_str(&text).map_err(|e| ReportError::Format {
        path: path.to_path_buf(),
        message: format!("{e} (a baseline is JSON with machine, date, commit and metrics [experiment, variant, metric, value, tolerance])"),
    })?;
    let bad = |message: String| ReportError::Format {
        path: path.to_path_buf(),
        message,
    };
    if b.metrics.is_empty() {
        return Err(bad(
            "the baseline holds no metrics; write one with `o2a nightly --update-baseline`".into(),
        ));
    }
    if let Some(m) = b.metrics.iter().find(|m| {
        let ok = |t: f64| t.is_finite() && t >= 0.0;
        !(ok(m.tolerance) && m.cross_machine_tolerance.is_none_or(ok) && m.value.is_finite())
    }) {
        return Err(bad(format!(
            "metric {}/{}/{}: value {} and tolerance {} must be finite, the tolerance not negative",
            m.experiment, m.variant, m.metric, m.value, m.tolerance
        )));
    }
    Ok(b)
}

pub fn write_baseline(path: &Path, b: &Baseline) -> Result<(), ReportError> {
    let text = serde_json::to_string_pretty(b).expect("serialise");
    o2a_core::atomic::write_atomic(path, text.as_bytes()).map_err(ReportError::io(&path))
}

/// The comparison as a Markdown table.
pub fn render(rows: &[CompareRow]) -> String {
    let mut t =
        String::from("| metric | baseline | now | tolerance | verdict |\n|---|---|---|---|---|\n");
    for r in rows {
        t.push_str(&format!(
            "| {} | {:.4} | {} | {:.2e} | {} |\n",
            r.key,
            r.baseline,
            r.now
                .map(|v| format!("{v:.4}"))
                .unwrap_or_else(|| "missing".into()),
            r.tolerance,
            match r.verdict {
                Verdict::Pass => "ok",
                Verdict::Regression => "REGRESSION",
                Verdict::Missing => "MISSING",
                Verdict::NotInBaseline => "NOT IN BASELINE",
            }
        ));
    }
    t
}

#[cfg(test)]
mod tests {

    use super::*;

    fn row(metric: &str, seed: u64, value: f64) -> MetricRow {
        MetricRow::summary("e", "v", seed, metric, value)
    }

    #[test]
    fn compare_flags_moves_beyond_tolerance_only() {
        let base = make_baseline(
            &[row("ari", 0, 0.5), row("ari", 1, 0.7), row("rho", 0, 0.9)],
            "m",
            "d",
            "c",
            0.05,
            0.0,
        )
        .unwrap();
        assert_eq!(base.metrics[0].value, 0.6, "seeds averaged");
        // on the baseline's machine the tolerance is tight: 1e-6 is a regression
        let c = compare(&[row("ari", 0, 0.6 + 1e-6), row("rho", 0, 0.9)], &base, "m").unwrap();
        assert_eq!(c[0].verdict, Verdict::Regression);
        assert!(
            (c[0].tolerance - 1.6e-9).abs() < 1e-15,
            "{}",
            c[0].tolerance
        );
        let c = compare(
            &[row("ari", 0, 0.6 + 1e-12), row("rho", 0, 0.9)],
            &base,
            "m",
        )
        .unwrap();
        assert!(c.iter().all(|r| r.verdict == Verdict::Pass));
        // elsewhere the cross-machine one applies: 0.05 for ari, 0.3 for rho
        // within tolerance
        let now = [row("ari", 0, 0.64), row("rho", 0, 0.86)];
        assert!(
            compare(&now, &base, "other")
                .unwrap()
                .iter()
                .all(|r| r.verdict == Verdict::Pass)
        );
        // ari moved by 0.1 > 0.05
        let now = [row("ari", 0, 0.5), row("rho", 0, 0.9)];
        let c = compare(&now, &base, "other").unwrap();
        assert_eq!(c[0].verdict, Verdict::Regression);
        assert_eq!(c[1].verdict, Verdict::Pass);
        assert!(render(&c).contains("REGRESSION"));
        // a metric that disappeared fails
        let c = compare(&[row("ari", 0, 0.6)], &base, "other").unwrap();
        assert_eq!(c[1].verdict, Verdict::Missing);
        // and one the baseline does not know is listed, not ignored
        let c = compare(
            &[row("ari", 0, 0.6), row("rho", 0, 0.9), row("new", 0, 1.0)],
            &base,
            "other",
        )
        .unwrap();
        assert_eq!(c.len(), 3);
        assert_eq!(c[2].verdict, Verdict::NotInBaseline);
    }

    #[test]
    fn empty_or_negative_tolerance_baselines_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.json");
        std::fs::write(
            &p,
            r#"{"machine":"m","date":"d","commit":"c","metrics":[]}"#,
        )
        .unwrap();
        assert!(
            read_baseline(&p)
                .unwrap_err()
                .to_string()
                .contains("holds no metrics")
        );
        std::fs::write(
            &p,
            r#"{"machine":"m","date":"d","commit":"c","metrics":[{"experiment":"e","variant":"v","metric":"ari","value":0.5,"tolerance":-0.1}]}"#,
        )
        .unwrap();
        assert!(
            read_baseline(&p)
                .unwrap_err()
                .to_string()
                .contains("tolerance not negative")
        );
    }
}
