//! The Slurm backend of a sweep: one `sbatch --array` job, one array task
//! per cell, each running `o2a sweep cell FILE INDEX`; nothing of ours runs
//! on the cluster but `o2a` itself. The job ids go to `<dir>/jobs.tsv` (one
//! line per submission: job id, then the cells it holds), which is how
//! `status` finds the cells in `squeue` and `resubmit` knows what ran.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use super::{Cell, Sweep, SweepError, io};

/// `sbatch` options a user may give (each left to the cluster's default
/// when absent).
#[derive(Debug, Clone, Default)]
pub struct SlurmOptions {
    pub partition: Option<String>,
    /// `--time`, e.g. `02:00:00`.
    pub time: Option<String>,
    pub cpus_per_task: Option<usize>,
    /// `--mem`, e.g. `8G`.
    pub mem: Option<String>,
    /// At most this many array tasks at once (`%N`); the sweep file's
    /// `throttle:` when absent.
    pub throttle: Option<usize>,
}

/// `0-3` style ranges of sorted cell indices: `0-3,5,7-8`.
pub fn array_spec(indices: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut i = 0;
    while i < indices.len() {
        let start = indices[i];
        let mut end = start;
        while i + 1 < indices.len() && indices[i + 1] == end + 1 {
            i += 1;
            end = indices[i];
        }
        parts.push(if start == end {
            start.to_string()
        } else {
            format!("{start}-{end}")
        });
        i += 1;
    }
    parts.join(",")
}

/// Single-quotes `s` for bash.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// The batch script for `cells`: one array task per cell, each running
/// `o2a sweep cell` (with `o2a` the binary at `exe`, `file` the sweep file and
/// `root` the results root, all absolute so the script runs from any
/// directory of the shared filesystem), its log at [`Sweep::log`].
pub fn script(
    sweep: &Sweep,
    cells: &[&Cell],
    exe: &Path,
    file: &Path,
    root: &Path,
    opts: &SlurmOptions,
) -> String {
    let indices: Vec<usize> = cells.iter().map(|c| c.index).collect();
    let mut array = array_spec(&indices);
    if let Some(t) = opts.throttle.or(sweep.throttle) {
        array.push_str(&format!("%{t}"));
    }
    let logs = sweep.dir(root).join("logs");
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!(
        "# o2a sweep {}: written by `o2a sweep run --backend slurm`\n",
        sweep.name
    ));
    s.push_str(&format!("#SBATCH --job-name=o2a-{}\n", sweep.name));
    s.push_str(&format!("#SBATCH --array={array}\n"));
    s.push_str(&format!(
        "#SBATCH --output={}/cell_%a.log\n",
        logs.display()
    ));
    s.push_str("#SBATCH --open-mode=append\n");
    if let Some(p) = &opts.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &opts.time {
        s.push_str(&format!("#SBATCH --time={t}\n"));
    }
    if let Some(c) = opts.cpus_per_task {
        s.push_str(&format!("#SBATCH --cpus-per-task={c}\n"));
    }
    if let Some(m) = &opts.mem {
        s.push_str(&format!("#SBATCH --mem={m}\n"));
    }
    s.push_str("set -euo pipefail\n");
    s.push_str(&format!(
        "exec {} sweep cell {} \"$SLURM_ARRAY_TASK_ID\" --root {}\n",
        quote(&exe.display().to_string()),
        quote(&file.display().to_string()),
        quote(&root.display().to_string()),
    ));
    s
}

/// Writes the script into the sweep folder and submits it with `sbatch
/// --parsable`; records and returns the job id.
pub fn submit(
    sweep: &Sweep,
    cells: &[&Cell],
    exe: &Path,
    root: &Path,
    opts: &SlurmOptions,
) -> Result<String, SweepError> {
    let dir = sweep.dir(root);
    let logs = dir.join("logs");
    std::fs::create_dir_all(&logs).map_err(io(&logs))?;
    let abs = |p: &Path| -> Result<PathBuf, SweepError> { std::path::absolute(p).map_err(io(p)) };
    let (file, root_abs, exe) = (abs(&sweep.file)?, abs(root)?, abs(exe)?);
    let text = script(sweep, cells, &exe, &file, &root_abs, opts);
    let n = read_jobs(&dir)?.len();
    let path = dir.join(format!("submit_{n}.sbatch"));
    o2a_core::atomic::write_atomic(&path, text.as_bytes()).map_err(io(&path))?;
    let out = Command::new("sbatch")
        .arg("--parsable")
        .arg(&path)
        .output()
        .map_err(|e| {
            SweepError::Slurm(format!("cannot run sbatch ({e}): is Slurm installed here?"))
        })?;
    if !out.status.success() {
        return Err(SweepError::Slurm(format!(
            "sbatch {} failed: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    // `--parsable` prints `jobid` or `jobid;cluster`.
    let stdout = String::from_utf8_lossy(&out.stdout);
    let id = stdout
        .trim()
        .split(';')
        .next()
        .unwrap_or_default()
        .to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(SweepError::Slurm(format!(
            "sbatch printed no job id: {stdout:?}"
        )));
    }
    let jobs = dir.join("jobs.tsv");
    let mut all = std::fs::read_to_string(&jobs).unwrap_or_default();
    all.push_str(&format!(
        "{id}\t{}\n",
        cells
            .iter()
            .map(|c| c.index.to_string())
            .collect::<Vec<_>>()
            .join(",")
    ));
    o2a_core::atomic::write_atomic(&jobs, all.as_bytes()).map_err(io(&jobs))?;
    tracing::info!(job = %id, cells = cells.len(), "submitted");
    Ok(id)
}

/// The submissions recorded in `<dir>/jobs.tsv`: (job id, cells).
pub fn read_jobs(dir: &Path) -> Result<Vec<(String, Vec<usize>)>, SweepError> {
    let path = dir.join("jobs.tsv");
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => return Err(io(&path)(e)),
    };
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let (id, cells) = l.split_once('\t').unwrap_or((l, ""));
            let cells = cells
                .split(',')
                .filter(|c| !c.is_empty())
                .map(|c| c.parse::<usize>())
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| {
                    SweepError::Slurm(format!("{}: bad line {l:?}: {e}", path.display()))
                })?;
            Ok((id.to_string(), cells))
        })
        .collect()
}

/// Cells of this sweep's recorded jobs that `squeue` still lists, with
/// their state letter (`R` running, `PD` pending, ...). A pending array
/// whose tasks are not split out yet (`123_[0-3%2]`) counts for each cell
/// of its range.
pub fn queued(dir: &Path) -> Result<BTreeMap<usize, String>, SweepError> {
    let jobs = read_jobs(dir)?;
    let mut out = BTreeMap::new();
    if jobs.is_empty() {
        return Ok(out);
    }
    let ids: Vec<&str> = jobs.iter().map(|(id, _)| id.as_str()).collect();
    let res = Command::new("squeue")
        .args(["-h", "-r", "-o", "%i %t", "-j"])
        .arg(ids.join(","))
        .output()
        .map_err(|e| SweepError::Slurm(format!("cannot run squeue ({e})")))?;
    // squeue exits non-zero for job ids it no longer knows: nothing queued.
    for line in String::from_utf8_lossy(&res.stdout).lines() {
        let Some((id, state)) = line.trim().split_once(' ') else {
            continue;
        };
        let Some((_, task)) = id.split_once('_') else {
            continue;
        };
        let task = task.trim_start_matches('[').trim_end_matches(']');
        let task = task.split('%').next().unwrap_or_default();
        for part in task.split(',') {
            let range = match part.split_once('-') {
                Some((a, b)) => a.parse::<usize>().ok().zip(b.parse::<usize>().ok()),
                None => part.parse::<usize>().ok().map(|a| (a, a)),
            };
            if let Some((a, b)) = range {
                for i in a..=b {
                    out.insert(i, state.to_string());
                }
            }
        }
    }
    Ok(out)
}
