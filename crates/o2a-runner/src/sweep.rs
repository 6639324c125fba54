//! Sweeps: one base experiment crossed with a matrix of config overrides.
//!
//! A sweep file (`experiments/sweeps/*.yaml`) names a base experiment, fixed
//! `set:` overrides and a `matrix:` of config paths, each with a list of
//! values; every combination is one *cell*, which is one ordinary `o2a run`
//! of the base with the cell's `--set` overrides, writing the usual run
//! folder under `<root>/sweeps/<name>/cell_<i>/`. Resume, locking and
//! provenance are the run folder's own. Who runs the cells (this machine's
//! processes, or a Slurm array job: [`slurm`]) is the caller's choice; this
//! module only says what the cells are and what state their folders are in.
//!
//! ```yaml
//! name: reach_shifts
//! base: ../sim_reach_V.yaml
//! set: [sim.runs=2]
//! matrix:
//!   sim.shift: [I, V]
//!   seed: [0, 1]
//! throttle: 2        # at most 2 array tasks at once on Slurm
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use o2a_core::config::parse_located;
use o2a_core::locate::locate;
use o2a_experiment::{ConfigError, Experiment, Location, load_experiment};
use serde::Deserialize;

pub mod slurm;

/// A sweep file as written (every field optional, unknown keys refused).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSweep {
    pub name: Option<String>,
    pub description: Option<String>,
    /// The base experiment, relative to the sweep file.
    pub base: Option<PathBuf>,
    /// Overrides applied to every cell before the matrix's.
    #[serde(default)]
    pub set: Vec<String>,
    /// Config path -> values; written order is the cells' order (the last
    /// path varies fastest).
    pub matrix: Option<yaml_serde::Mapping>,
    /// At most this many cells at once (Slurm's `--array=...%N`).
    pub throttle: Option<usize>,
}

/// A loaded, checked sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub name: String,
    pub description: String,
    /// The sweep file.
    pub file: PathBuf,
    /// The base experiment file.
    pub base: PathBuf,
    /// Per axis: the config path and its values (as `--set` writes them).
    pub axes: Vec<(String, Vec<String>)>,
    pub throttle: Option<usize>,
    pub cells: Vec<Cell>,
}

/// One combination of the matrix.
#[derive(Debug, Clone)]
pub struct Cell {
    pub index: usize,
    /// This cell's value of each axis, in the axes' order.
    pub values: Vec<String>,
    /// Every override of the cell: the sweep's `set:` then the axes'.
    pub sets: Vec<String>,
    /// The resolved experiment's name and run id (its folder's last two parts).
    pub experiment: String,
    pub run_id: String,
}

impl Cell {
    /// `sim.shift=I seed=0`.
    pub fn label(&self, sweep: &Sweep) -> String {
        sweep
            .axes
            .iter()
            .zip(&self.values)
            .map(|((k, _), v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// What can be wrong with a sweep file or a sweep folder.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("{at}: {message}")]
    Invalid { at: Location, message: String },
    #[error("{at}: cell {index} ({label}) is not a valid experiment: {source}")]
    Cell {
        /// The matrix line of the axis the error names (else `matrix:`'s).
        at: Location,
        index: usize,
        label: String,
        #[source]
        source: ConfigError,
    },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{0}")]
    Slurm(String),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A matrix value as `--set` writes it (`I`, `0`, `1e-4`, `[a, b]`).
fn set_value(v: &yaml_serde::Value) -> String {
    match v {
        yaml_serde::Value::String(s) => s.clone(),
        yaml_serde::Value::Bool(b) => b.to_string(),
        yaml_serde::Value::Number(n) => n.to_string(),
        other => yaml_serde::to_string(other)
            .map(|s| s.trim().replace('\n', " "))
            .unwrap_or_default(),
    }
}

/// Loads and checks a sweep file: unknown keys and wrong types are located
/// like an experiment file's; an empty or missing matrix, an empty axis and a
/// missing base are errors at their line; every cell is resolved as the
/// experiment it will run, so an impossible combination fails here, naming
/// the cell, not hours later on the cluster.
pub fn load(path: &Path) -> Result<Sweep, SweepError> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let raw: RawSweep = parse_located(path, &text)?;
    let at = |keys: &[&str]| Location {
        file: path.to_path_buf(),
        line_col: locate(&text, keys),
    };
    let invalid = |keys: &[&str], message: String| SweepError::Invalid {
        at: at(keys),
        message,
    };
    let name = raw.name.clone().ok_or_else(|| {
        invalid(
            &[],
            "no `name:` (the sweep's folder under <root>/sweeps/)".into(),
        )
    })?;
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-".contains(c))
    {
        return Err(invalid(
            &["name"],
            format!("name '{name}': use letters, digits, '_' and '-' only (it names a folder)"),
        ));
    }
    let base_rel = raw.base.clone().ok_or_else(|| {
        invalid(
            &[],
            "no `base:` (the experiment file each cell runs, relative to this file)".into(),
        )
    })?;
    let base = path.parent().unwrap_or(Path::new(".")).join(&base_rel);
    if !base.is_file() {
        return Err(invalid(
            &["base"],
            format!("base {}: no such file", base.display()),
        ));
    }
    let matrix = raw.matrix.clone().unwrap_or_default();
    if matrix.is_empty() {
        return Err(invalid(
            &["matrix"],
            "an empty or missing `matrix:` (config path -> list of values)".into(),
        ));
    }
    let mut axes = Vec::new();
    for (k, v) in &matrix {
        let key = set_value(k);
        let values = match v {
            yaml_serde::Value::Sequence(s) => s.iter().map(set_value).collect::<Vec<_>>(),
            _ => {
                return Err(invalid(
                    &["matrix", &key],
                    format!("matrix.{key}: a list of values, e.g. [a, b]"),
                ));
            }
        };
        if values.is_empty() {
            return Err(invalid(
                &["matrix", &key],
                format!("matrix.{key}: an empty axis makes no cells; give it at least one value"),
            ));
        }
        if axes.iter().any(|(a, _): &(String, Vec<String>)| a == &key) {
            return Err(invalid(&["matrix", &key], format!("matrix.{key} twice")));
        }
        axes.push((key, values));
    }
    if raw.throttle == Some(0) {
        return Err(invalid(
            &["throttle"],
            "throttle 0 runs nothing; leave it out for no limit".into(),
        ));
    }
    let mut sweep = Sweep {
        name,
        description: raw.description.unwrap_or_default(),
        file: path.to_path_buf(),
        base,
        axes,
        throttle: raw.throttle,
        cells: Vec::new(),
    };
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for (index, values) in combinations(&sweep.axes).into_iter().enumerate() {
        let mut sets = raw.set.clone();
        sets.extend(
            sweep
                .axes
                .iter()
                .zip(&values)
                .map(|((k, _), v)| format!("{k}={v}")),
        );
        let mut cell = Cell {
            index,
            values,
            sets,
            experiment: String::new(),
            run_id: String::new(),
        };
        let exp = cell_experiment(&sweep, &cell).map_err(|source| {
            // The axis the error is about: named in full, else by its last
            // part (an unknown key is reported by its own name); not from
            // the list of every override a `--set` error repeats.
            let text_of = match &source {
                ConfigError::Set { message, .. } => message.clone(),
                other => other.to_string(),
            };
            let keys = || sweep.axes.iter().map(|(k, _)| k.as_str());
            let axis = keys()
                .find(|k| text_of.contains(k))
                .or_else(|| keys().find(|k| text_of.contains(k.rsplit('.').next().unwrap_or(k))));
            SweepError::Cell {
                at: match axis {
                    Some(k) => at(&["matrix", k]),
                    None => at(&["matrix"]),
                },
                index,
                label: cell.label(&sweep),
                source,
            }
        })?;
        cell.experiment = exp.name.clone();
        cell.run_id = crate::run_id(&exp);
        if let Some(other) = seen.insert(exp.to_yaml(), index) {
            return Err(invalid(
                &["matrix"],
                format!(
                    "cells {other} and {index} resolve to the same experiment (an axis that changes nothing?)"
                ),
            ));
        }
        sweep.cells.push(cell);
    }
    Ok(sweep)
}

/// Every combination of the axes' values, the last axis varying fastest.
fn combinations(axes: &[(String, Vec<String>)]) -> Vec<Vec<String>> {
    let mut out = vec![vec![]];
    for (_, values) in axes {
        out = out
            .into_iter()
            .flat_map(|prefix| {
                values.iter().map(move |v| {
                    let mut p = prefix.clone();
                    p.push(v.clone());
                    p
                })
            })
            .collect();
    }
    out
}

/// The experiment a cell runs.
pub fn cell_experiment(sweep: &Sweep, cell: &Cell) -> Result<Experiment, ConfigError> {
    load_experiment(&sweep.base, &cell.sets)
}

impl Sweep {
    /// `<root>/sweeps/<name>`: the cells' folders, logs, job ids and the
    /// collected tables.
    pub fn dir(&self, root: &Path) -> PathBuf {
        root.join("sweeps").join(&self.name)
    }

    /// The results root a cell's `o2a run` writes under.
    pub fn cell_root(&self, root: &Path, cell: &Cell) -> PathBuf {
        self.dir(root).join(format!("cell_{}", cell.index))
    }

    /// A cell's run folder.
    pub fn run_dir(&self, root: &Path, cell: &Cell) -> PathBuf {
        self.cell_root(root, cell)
            .join(&cell.experiment)
            .join(&cell.run_id)
    }

    /// A cell's log (the same name under both backends; Slurm's `%a`).
    pub fn log(&self, root: &Path, cell: &Cell) -> PathBuf {
        self.dir(root)
            .join("logs")
            .join(format!("cell_{}.log", cell.index))
    }
}

/// Where a cell stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum CellState {
    /// Its run folder says complete.
    Done,
    /// Slurm has it running.
    Running,
    /// Slurm has it queued.
    Pending,
    /// Started (a log or a run folder exists), not complete and not queued:
    /// killed, failed or interrupted; a resubmission resumes it.
    Failed,
    /// Never started.
    NotStarted,
}

impl CellState {
    pub fn name(self) -> &'static str {
        match self {
            CellState::Done => "done",
            CellState::Running => "running",
            CellState::Pending => "pending",
            CellState::Failed => "failed",
            CellState::NotStarted => "not started",
        }
    }
}

/// The state of each cell, from the run folders and, for cells that are not
/// done, `queued` (cell index -> Slurm's state letter, e.g. from
/// [`slurm::queued`]; empty for the local backend).
pub fn states(
    sweep: &Sweep,
    root: &Path,
    queued: &BTreeMap<usize, String>,
) -> Vec<(usize, CellState)> {
    sweep
        .cells
        .iter()
        .map(|c| {
            let state = if crate::is_complete(&sweep.run_dir(root, c)) {
                CellState::Done
            } else if let Some(s) = queued.get(&c.index) {
                if s == "R" || s == "CG" {
                    CellState::Running
                } else {
                    CellState::Pending
                }
            } else if sweep.log(root, c).exists() || sweep.cell_root(root, c).exists() {
                CellState::Failed
            } else {
                CellState::NotStarted
            };
            (c.index, state)
        })
        .collect()
}

/// Writes `<dir>/metrics.csv` (every done cell's long-format metrics, with
/// the cell and its axis values in front) and `<dir>/summary.md` (one row per
/// cell: its values, state and table), atomically; returns how many cells
/// were collected.
pub fn collect(
    sweep: &Sweep,
    root: &Path,
    states: &[(usize, CellState)],
) -> Result<usize, SweepError> {
    let dir = sweep.dir(root);
    let axes: Vec<&str> = sweep.axes.iter().map(|(k, _)| k.as_str()).collect();
    // Axis columns are prefixed (`axis.seed`): an axis may share its name
    // with a metrics column.
    let axis_cols: Vec<String> = axes.iter().map(|a| format!("axis.{a}")).collect();
    let mut csv = format!("cell,{},", axis_cols.join(","));
    let mut header_done = false;
    let mut md = format!(
        "# sweep {}\n\n{}\n\nBase experiment: `{}`; {} cells. Generated by `o2a sweep collect {}`.\n\n| cell | {} | state | run folder |\n|---:|{}---|---|\n",
        sweep.name,
        sweep.description.trim(),
        sweep.base.display(),
        sweep.cells.len(),
        sweep.file.display(),
        axes.join(" | "),
        "---|".repeat(axes.len()),
    );
    let mut n = 0;
    for (cell, (_, state)) in sweep.cells.iter().zip(states) {
        let run = sweep.run_dir(root, cell);
        let rel = run.strip_prefix(&dir).unwrap_or(&run).display().to_string();
        md.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            cell.index,
            cell.values.join(" | "),
            state.name(),
            if *state == CellState::Done {
                rel.as_str()
            } else {
                "—"
            }
        ));
        if *state != CellState::Done {
            continue;
        }
        let path = run.join("metrics.csv");
        let text = std::fs::read_to_string(&path).map_err(io(&path))?;
        let mut lines = text.lines();
        let header = lines.next().unwrap_or_default();
        if !header_done {
            csv.push_str(header);
            csv.push('\n');
            header_done = true;
        }
        let prefix = format!("{},{}", cell.index, cell.values.join(","));
        for line in lines {
            csv.push_str(&prefix);
            csv.push(',');
            csv.push_str(line);
            csv.push('\n');
        }
        n += 1;
    }
    if !header_done {
        csv.push_str("experiment,variant,seed,step,metric,value\n");
    }
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let out = dir.join("metrics.csv");
    o2a_core::atomic::write_atomic(&out, csv.as_bytes()).map_err(io(&out))?;
    let out = dir.join("summary.md");
    o2a_core::atomic::write_atomic(&out, md.as_bytes()).map_err(io(&out))?;
    Ok(n)
}

#[cfg(test)]
mod tests;
