//! `o2a report`, `compare` and `nightly`: reports and regression baselines.

use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};

use o2a_experiment::load_experiment;
use o2a_runner::RunOptions;

use crate::cli::{CompareArgs, NightlyArgs, ReportArgs};
use crate::progress::bar;

pub fn report(ReportArgs { results, out }: ReportArgs) -> Result<ExitCode> {
    let w = o2a_report::generate(&results, &out, &o2a_experiment::thesis::pearson_reference)?;
    println!("wrote {} files under {}", w.files.len(), out.display());
    Ok(ExitCode::SUCCESS)
}

pub fn compare(CompareArgs { results, baseline }: CompareArgs) -> Result<ExitCode> {
    compare_and_print(&results, &baseline)
}

pub fn nightly(args: NightlyArgs) -> Result<ExitCode> {
    let NightlyArgs {
        dir,
        out,
        baseline,
        update_baseline,
        abs_tolerance,
        rel_tolerance,
    } = args;
    if !(abs_tolerance >= 0.0 && rel_tolerance >= 0.0) {
        bail!(
            "--abs-tolerance {abs_tolerance} / --rel-tolerance {rel_tolerance}: tolerances must be non-negative numbers"
        );
    }
    run_nightly(
        &dir,
        &out,
        &baseline,
        update_baseline,
        abs_tolerance,
        rel_tolerance,
    )
}

fn compare_and_print(results: &Path, baseline: &Path) -> Result<ExitCode> {
    let base = o2a_report::compare::read_baseline(baseline)?;
    let now = o2a_report::compare::collect_metrics(results)?;
    let machine = o2a_core::machine::fingerprint();
    let rows = o2a_report::compare::compare(&now, &base, &machine)?;
    println!(
        "baseline {} (machine {}, date {}, commit {})",
        baseline.display(),
        base.machine,
        base.date,
        base.commit
    );
    if base.machine == machine {
        println!("same machine: same-machine tolerances (results repeat to the bit here)\n");
    } else {
        println!("this machine ({machine}) is another: cross-machine tolerances\n");
    }
    print!("{}", o2a_report::compare::render(&rows));
    use o2a_report::compare::Verdict;
    let bad = rows
        .iter()
        .filter(|r| matches!(r.verdict, Verdict::Regression | Verdict::Missing))
        .count();
    let unknown = rows
        .iter()
        .filter(|r| r.verdict == Verdict::NotInBaseline)
        .count();
    if unknown > 0 {
        println!(
            "\n{unknown} metrics measured now are not in the baseline (listed above; not compared: `--update-baseline` adds them)"
        );
    }
    if bad > 0 {
        println!("\n{bad} of {} metrics regressed or are missing", rows.len());
        Ok(ExitCode::from(1))
    } else {
        println!(
            "\nall {} baseline metrics within tolerance",
            rows.len() - unknown
        );
        Ok(ExitCode::SUCCESS)
    }
}

fn run_nightly(
    dir: &Path,
    out: &Path,
    baseline: &Path,
    update: bool,
    abs_tol: f64,
    rel_tol: f64,
) -> Result<ExitCode> {
    let files =
        o2a_runner::experiment_files(dir).with_context(|| format!("reading {}", dir.display()))?;
    if files.is_empty() {
        bail!("{}: no experiment files", dir.display());
    }
    if out.exists() {
        std::fs::remove_dir_all(out).with_context(|| format!("clearing {}", out.display()))?;
    }
    let opts = RunOptions {
        results_root: out.to_path_buf(),
    };
    for f in &files {
        let exp = load_experiment(f, &[])?;
        println!("== {}", f.display());
        o2a_runner::run(&exp, &opts, &bar()).with_context(|| format!("running {}", f.display()))?;
    }
    if update {
        let now = o2a_report::compare::collect_metrics(out)?;
        let machine = o2a_core::machine::fingerprint();
        let b = o2a_report::compare::make_baseline(
            &now,
            &machine,
            &o2a_core::results::now_rfc3339(),
            &o2a_core::results::git_commit(),
            abs_tol,
            rel_tol,
        )?;
        if let Some(p) = baseline.parent() {
            std::fs::create_dir_all(p)?;
        }
        o2a_report::compare::write_baseline(baseline, &b)?;
        println!(
            "wrote baseline {} ({} metrics)",
            baseline.display(),
            b.metrics.len()
        );
        return Ok(ExitCode::SUCCESS);
    }
    compare_and_print(out, baseline)
}
