//! Results as a data frame (polars): every complete run's long-format
//! metrics in one `DataFrame` (`experiment, variant, seed, step, metric,
//! value`), the group-by queries the reports and baselines share, and the
//! Parquet file `o2a report` writes for notebooks (`reports/metrics.parquet`).
//!
//! polars lives in this crate only: it adds minutes to a cold build, and the
//! hot crates (runner, model, learners) do not need it.

use std::collections::BTreeMap;
use std::path::Path;

use o2a_core::results::MetricRow;
use o2a_experiment::task::{Shift, Task};
use polars::prelude::*;

use crate::{ReportError, SimRun};

fn perr(path: &Path) -> impl FnOnce(PolarsError) -> ReportError + '_ {
    move |e| ReportError::Format {
        path: path.to_path_buf(),
        message: format!("polars: {e}"),
    }
}

/// The long-format rows as a data frame, in their order.
pub fn metrics_frame(rows: &[MetricRow]) -> PolarsResult<DataFrame> {
    let text = |f: fn(&MetricRow) -> &str| rows.iter().map(f).collect::<Vec<&str>>();
    df!(
        "experiment" => text(|r| &r.experiment),
        "variant" => text(|r| &r.variant),
        "seed" => rows.iter().map(|r| r.seed).collect::<Vec<u64>>(),
        "step" => rows.iter().map(|r| r.step).collect::<Vec<u64>>(),
        "metric" => text(|r| &r.metric),
        "value" => rows.iter().map(|r| r.value).collect::<Vec<f64>>(),
    )
}

/// The rows of several runs as one frame, with a `run` column (the run's
/// folder: `seed0`, `seed1`, ...) after `experiment`, so the seeds of one
/// experiment stay apart; runs in their order, rows in theirs.
pub fn runs_frame(runs: &[(String, Vec<MetricRow>)]) -> PolarsResult<DataFrame> {
    let rows: Vec<MetricRow> = runs.iter().flat_map(|(_, r)| r.iter().cloned()).collect();
    let run: Vec<&str> = runs
        .iter()
        .flat_map(|(name, r)| std::iter::repeat_n(name.as_str(), r.len()))
        .collect();
    let mut df = metrics_frame(&rows)?;
    df.insert_column(1, Column::new("run".into(), run))?;
    Ok(df)
}

/// Mean of each (experiment, variant, metric) over its seeds and steps,
/// ignoring NaN and infinite values; sorted by the three keys.
pub fn means(df: &DataFrame) -> PolarsResult<DataFrame> {
    df.clone()
        .lazy()
        .filter(col("value").is_finite())
        .group_by([col("experiment"), col("variant"), col("metric")])
        .agg([col("value").mean()])
        .sort(
            ["experiment", "variant", "metric"],
            SortMultipleOptions::default().with_maintain_order(true),
        )
        .collect()
}

/// [`means`] as `experiment/variant/metric` -> mean, the form baselines use.
pub fn means_by_key(rows: &[MetricRow]) -> PolarsResult<BTreeMap<String, f64>> {
    let m = means(&metrics_frame(rows)?)?;
    let text = |name: &str| -> PolarsResult<Vec<String>> {
        let c = m.column(name)?.str()?;
        Ok((0..c.len())
            .map(|i| c.get(i).unwrap_or_default().to_string())
            .collect())
    };
    let (e, v, k) = (text("experiment")?, text("variant")?, text("metric")?);
    let values = m.column("value")?.f64()?;
    Ok((0..m.height())
        .filter_map(|i| {
            values
                .get(i)
                .map(|x| (crate::compare::key(&e[i], &v[i], &k[i]), x))
        })
        .collect())
}

/// The summary metrics Table 4.5 and Fig 4.7 show.
const SIM_SUMMARY: [&str; 5] = [
    "pearson_mean",
    "pearson_std",
    "completion_mean",
    "completion_std",
    crate::seeds::SEEDS,
];

/// One cell of Table 4.5 / Fig 4.7: task, shift, method, summary metric.
pub(crate) type SimCell = (Task, Shift, String, String);

/// Table 4.5's and Fig 4.7's values, one polars query over `runs` (one per
/// task and shift: the canonical `sim_<task>_<shift>`, or their
/// simulated-demonstration variants): per (task, shift, method, summary
/// metric), the value the run wrote.
pub(crate) fn sim_summary(runs: &[&SimRun]) -> PolarsResult<BTreeMap<SimCell, f64>> {
    let rows: Vec<(&SimRun, &MetricRow)> = runs
        .iter()
        .flat_map(|s| s.rows.iter().map(move |r| (*s, r)))
        .collect();
    let text = |f: &dyn Fn(&SimRun, &MetricRow) -> String| {
        rows.iter().map(|(s, r)| f(s, r)).collect::<Vec<String>>()
    };
    let df = df!(
        "task" => text(&|s, _| s.task.to_string()),
        "shift" => text(&|s, _| s.shift.to_string()),
        "variant" => text(&|_, r| r.variant.clone()),
        "metric" => text(&|_, r| r.metric.clone()),
        "value" => rows.iter().map(|(_, r)| r.value).collect::<Vec<f64>>(),
    )?;
    let wanted = SIM_SUMMARY
        .iter()
        .map(|m| col("metric").eq(lit(*m)))
        .reduce(|a, b| a.or(b))
        .expect("five metrics");
    let cells = df
        .lazy()
        .filter(wanted)
        .group_by_stable([col("task"), col("shift"), col("variant"), col("metric")])
        .agg([col("value").first()])
        .collect()?;
    let get = |name: &str| -> PolarsResult<Vec<String>> {
        let c = cells.column(name)?.str()?;
        Ok((0..c.len())
            .map(|i| c.get(i).unwrap_or_default().to_string())
            .collect())
    };
    let (t, sh, v, m) = (get("task")?, get("shift")?, get("variant")?, get("metric")?);
    let values = cells.column("value")?.f64()?;
    Ok((0..cells.height())
        .filter_map(|i| {
            let key = (
                Task::named(&t[i])?,
                Shift::named(&sh[i])?,
                v[i].clone(),
                m[i].clone(),
            );
            Some((key, values.get(i)?))
        })
        .collect())
}

/// Writes `df` as Parquet to `path`, atomically (a temporary sibling,
/// renamed), so a reader never sees half a file.
pub fn write_parquet(df: &mut DataFrame, path: &Path) -> Result<(), ReportError> {
    let mut bytes = Vec::new();
    ParquetWriter::new(&mut bytes)
        .finish(df)
        .map_err(perr(path))?;
    o2a_core::atomic::write_atomic(path, &bytes).map_err(ReportError::io(path))
}

/// Reads a Parquet file written by [`write_parquet`].
pub fn read_parquet(path: &Path) -> Result<DataFrame, ReportError> {
    let file = std::fs::File::open(path).map_err(ReportError::io(path))?;
    ParquetReader::new(file).finish().map_err(perr(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn means_group_by_run_variant_and_metric_and_skip_nan() {
        let rows = [
            MetricRow::summary("e", "a", 0, "ari", 0.5),
            MetricRow::summary("e", "a", 1, "ari", 0.7),
            MetricRow::summary("e", "a", 2, "ari", f64::NAN),
            MetricRow::summary("e", "b", 0, "ari", 0.25),
            MetricRow::summary("d", "a", 0, "rho", -1.0),
            MetricRow::summary("d", "a", 1, "rho", f64::INFINITY),
        ];
        let m = means_by_key(&rows).unwrap();
        // worked by hand: (0.5 + 0.7) / 2, 0.25, -1
        assert_eq!(m.len(), 3);
        assert!((m["e/a/ari"] - 0.6).abs() < 1e-15);
        assert_eq!(m["e/b/ari"], 0.25);
        assert_eq!(m["d/a/rho"], -1.0);
        // a metric whose every value is NaN has no mean
        assert!(
            !means_by_key(&[MetricRow::summary("e", "a", 0, "x", f64::NAN)])
                .unwrap()
                .contains_key("e/a/x")
        );
    }

    #[test]
    fn runs_frame_keeps_each_seed_folder_apart() {
        // Two seed folders of one experiment, whose repeats both count from 0.
        let runs = [
            (
                "seed0".to_string(),
                vec![
                    MetricRow::summary("e", "a", 0, "top_pearson", 0.5),
                    MetricRow::summary("e", "a", 1, "top_pearson", 0.7),
                ],
            ),
            (
                "seed1".to_string(),
                vec![MetricRow::summary("e", "a", 0, "top_pearson", -0.25)],
            ),
        ];
        let df = runs_frame(&runs).unwrap();
        let names: Vec<&str> = df.get_column_names().iter().map(|s| s.as_str()).collect();
        assert_eq!(
            names,
            [
                "experiment",
                "run",
                "variant",
                "seed",
                "step",
                "metric",
                "value"
            ]
        );
        let run = df.column("run").unwrap().str().unwrap();
        let value = df.column("value").unwrap().f64().unwrap();
        let got: Vec<(&str, f64)> = (0..df.height())
            .map(|i| (run.get(i).unwrap(), value.get(i).unwrap()))
            .collect();
        assert_eq!(got, [("seed0", 0.5), ("seed0", 0.7), ("seed1", -0.25)]);
        // the repeat index alone does not tell the two 0s apart; the folder does
        let seed = df.column("seed").unwrap().u64().unwrap();
        assert_eq!((seed.get(0), seed.get(2)), (Some(0), Some(0)));
        assert_eq!(runs_frame(&[]).unwrap().height(), 0);
    }

    #[test]
    fn parquet_round_trips_the_frame() {
        let rows = [
            MetricRow::summary("e", "a", 3, "ari", 0.5),
            MetricRow::summary("e", "b", 4, "rho", -0.25),
        ];
        let mut df = metrics_frame(&rows).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("m.parquet");
        write_parquet(&mut df, &p).unwrap();
        let back = read_parquet(&p).unwrap();
        assert!(back.equals(&df), "{back:?}");
        // the same frame gives the same bytes (reports are byte-reproducible)
        let first = std::fs::read(&p).unwrap();
        write_parquet(&mut df, &p).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), first);
        let e = read_parquet(&dir.path().join("none.parquet")).unwrap_err();
        assert!(e.to_string().contains("none.parquet"), "{e}");
    }
}
