//! Run directories and the long-format metrics table.
//!
//! Every run writes `results/<experiment>/<run-id>/`:
//! - `config.yaml`: the resolved configuration;
//! - `run.json`: seed, git commit, dataset checksums, start/end time, status;
//! - `metrics.csv`: `experiment, variant, seed, step, metric, value`;
//! - `checkpoints/`: finished units of work, so a killed run resumes.
//!
//! All files are written atomically. A run directory whose `run.json` says
//! `running` is an interrupted run: `open` resumes it when the resolved
//! configuration is identical and refuses otherwise.

use std::collections::BTreeMap;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::atomic::{write_atomic, write_atomic_with};

mod portable;
pub use portable::{portable_data_path, portable_paths};

#[derive(Debug, thiserror::Error)]
pub enum ResultsError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error(
        "{dir} already holds a finished run of this experiment; pass --out to write elsewhere or delete the folder to rerun"
    )]
    AlreadyComplete { dir: PathBuf },
    #[error(
        "{dir} holds an interrupted run with a different configuration; delete the folder or pass --out to start afresh. Resolved config, recorded (-) vs now (+):\n{diff}"
    )]
    ConfigChanged { dir: PathBuf, diff: String },
    #[error(
        "{dir} holds a finished run of a different configuration; its table is not this one's. Pass --force to rerun it, or --out to write elsewhere. Resolved config, recorded (-) vs now (+):\n{diff}"
    )]
    FinishedWithOtherConfig { dir: PathBuf, diff: String },
    #[error("{path} is corrupt ({message}); delete it to recompute that part")]
    Corrupt { path: PathBuf, message: String },
    #[error(
        "{dir} is being written by another o2a ({holder}); wait for it to finish, or stop it first (a lock left by a killed run is taken over automatically)"
    )]
    Locked { dir: PathBuf, holder: String },
    #[error(
        "{dir} holds an interrupted run whose {what} changed since it started ({changes}); its saved results would be stale: rerun with --force to start afresh, or restore the {what}"
    )]
    InputsChanged {
        dir: PathBuf,
        what: &'static str,
        changes: String,
    },
}

/// What a run's results depend on besides its configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inputs {
    /// The dataset's items (`dataset_checksums`).
    Dataset,
    /// A second dataset of the same run (Fig 6.2's supplementary set), its
    /// items recorded in `dataset_checksums` under [`SUPPLEMENTARY`].
    Supplementary,
    /// Weights files (`weights_sha256`).
    Weights,
}

/// The prefix of the supplementary dataset's items in `dataset_checksums`.
pub const SUPPLEMENTARY: &str = "supplementary/";

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> ResultsError + '_ {
    move |source| ResultsError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// One row of the long-format metrics table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricRow {
    pub experiment: String,
    pub variant: String,
    pub seed: u64,
    pub step: u64,
    pub metric: String,
    pub value: f64,
}

impl MetricRow {
    /// A run's summary row: `metric` of `variant` at step 0 (a run's final
    /// figure, as Tables 3.6 and 4.5 report it).
    pub fn summary(experiment: &str, variant: &str, seed: u64, metric: &str, value: f64) -> Self {
        MetricRow {
            experiment: experiment.to_string(),
            variant: variant.to_string(),
            seed,
            step: 0,
            metric: metric.to_string(),
            value,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    Running,
    Complete,
    /// Stopped by an error (recorded in `error`); resumed like an interrupted run.
    Failed,
}

/// `run.json`'s `machines` (or `builds`) entry for the sessions of a run
/// begun before the field existed, or by a program that named no build.
pub const NOT_RECORDED: &str = "not recorded";

/// `run.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunMeta {
    pub experiment: String,
    pub run_id: String,
    pub seed: u64,
    pub git_commit: String,
    pub status: RunStatus,
    pub started: String,
    pub finished: Option<String>,
    pub resumed: u32,
    /// Dataset item -> sha256 of its bytes.
    pub dataset_checksums: BTreeMap<String, String>,
    /// sha256 of the resolved configuration, to refuse resuming a changed run.
    pub config_sha256: String,
    /// Weights file -> sha256 of its bytes (runs before this field: empty).
    #[serde(default)]
    pub weights_sha256: BTreeMap<String, String>,
    /// Why a failed run stopped.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Each machine that worked on the run ([`crate::machine::fingerprint`]),
    /// in order, one entry per change: a run resumed on another machine kind
    /// mixes two kinds' floating point (runs before this field: empty).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub machines: Vec<String>,
    /// Each build of the program that worked on the run
    /// ([`crate::program::build`]: the commit it was compiled from), in
    /// order, one entry per change. A committed result's builds are its
    /// `git_commit`: the code that computed it is the checkout's (runs before
    /// this field, and programs that name no build: empty).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub builds: Vec<String>,
}

/// An open run directory.
#[derive(Debug)]
pub struct RunDir {
    pub dir: PathBuf,
    pub meta: RunMeta,
    /// This process's `.lock` in `dir`, removed when the run is dropped.
    _lock: RunLock,
}

/// An exclusive claim on a run folder: `.lock` holding the writer's pid,
/// host and start time, created with `create_new` so two writers cannot
/// both hold it. A lock whose process is gone (same host, no `/proc/PID`)
/// is stale and taken over.
#[derive(Debug)]
struct RunLock {
    path: PathBuf,
}

fn host_name() -> String {
    fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|_| "unknown".into())
}

impl RunLock {
    fn take(dir: &Path) -> Result<RunLock, ResultsError> {
        fs::create_dir_all(dir).map_err(io_err(dir))?;
        let path = dir.join(".lock");
        let me = format!(
            "pid {} host {} since {}\n",
            std::process::id(),
            host_name(),
            now_rfc3339()
        );
        for _ in 0..2 {
            match fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    use std::io::Write as _;
                    f.write_all(me.as_bytes()).map_err(io_err(&path))?;
                    return Ok(RunLock { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = fs::read_to_string(&path).unwrap_or_default();
                    let mut words = holder.split_whitespace();
                    let pid = words.nth(1).and_then(|p| p.parse::<u32>().ok());
                    let host = words.nth(1).map(str::to_string);
                    let alive = match (pid, host) {
                        (Some(pid), Some(h)) if h == host_name() => {
                            Path::new(&format!("/proc/{pid}")).exists()
                        }
                        // another host (a shared filesystem) or an unreadable lock: assume live
                        _ => true,
                    };
                    if alive {
                        return Err(ResultsError::Locked {
                            dir: dir.to_path_buf(),
                            holder: holder.trim().to_string(),
                        });
                    }
                    tracing::warn!(dir = %dir.display(), holder = holder.trim(), "taking over a stale run lock");
                    fs::remove_file(&path).map_err(io_err(&path))?;
                }
                Err(e) => return Err(io_err(&path)(e)),
            }
        }
        Err(ResultsError::Locked {
            dir: dir.to_path_buf(),
            holder: "another writer took it while a stale lock was cleared".into(),
        })
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

/// How `open` found the directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Opened {
    Fresh,
    Resumed,
}

/// The lines of `a` and `b` that differ, as `- old` / `+ new` (a line
/// diff by longest common subsequence; at most 40 lines shown).
pub fn line_diff(a: &str, b: &str) -> String {
    let (x, y): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    let (n, m) = (x.len(), y.len());
    let mut lcs = vec![vec![0u32; m + 1]; n + 1];
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            lcs[i][j] = if x[i] == y[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let (mut i, mut j, mut out) = (0, 0, Vec::new());
    while i < n || j < m {
        if i < n && j < m && x[i] == y[j] {
            i += 1;
            j += 1;
        } else if i < n && (j == m || lcs[i + 1][j] >= lcs[i][j + 1]) {
            out.push(format!("- {}", x[i]));
            i += 1;
        } else {
            out.push(format!("+ {}", y[j]));
            j += 1;
        }
    }
    let more = out.len().saturating_sub(40);
    out.truncate(40);
    if more > 0 {
        out.push(format!("({more} more lines)"));
    }
    out.join("\n")
}

/// The diff of a run folder's recorded `config.yaml` against `config_yaml`.
fn recorded_diff(dir: &Path, config_yaml: &str) -> String {
    let old = fs::read_to_string(dir.join("config.yaml")).unwrap_or_default();
    line_diff(&old, config_yaml)
}

/// Temporary files a killed writer left (`.NAME.tmp-PID`, see
/// [`crate::atomic`]) in the run folder and its checkpoints; the caller holds
/// the folder's lock, so no live writer owns them.
fn remove_stale_temporaries(dir: &Path) {
    for d in [dir.to_path_buf(), dir.join("checkpoints")] {
        let Ok(entries) = fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.contains(".tmp-") {
                tracing::info!(file = %e.path().display(), "removing a killed run's temporary file");
                let _ = fs::remove_file(e.path());
            }
        }
    }
}

/// Records that the run in `dir` stopped with `error` (status `failed`),
/// unless it finished; a later run resumes it.
pub fn mark_failed(dir: &Path, error: &str) -> Result<(), ResultsError> {
    let path = dir.join("run.json");
    let Ok(text) = fs::read_to_string(&path) else {
        return Ok(());
    };
    let mut meta: RunMeta = serde_json::from_str(&text).map_err(|e| ResultsError::Corrupt {
        path: path.clone(),
        message: e.to_string(),
    })?;
    if meta.status == RunStatus::Complete {
        return Ok(());
    }
    meta.status = RunStatus::Failed;
    meta.error = Some(error.to_string());
    meta.finished = Some(now_rfc3339());
    let mut text = serde_json::to_string_pretty(&meta).map_err(|e| ResultsError::Corrupt {
        path: path.clone(),
        message: e.to_string(),
    })?;
    text.push('\n');
    write_atomic(&path, text.as_bytes()).map_err(io_err(&path))
}

/// For a finished run in `dir`: refuses when it was run with another
/// resolved configuration than `config_yaml` (a finished folder is shown,
/// not rerun, so its table must be this configuration's).
pub fn check_finished_config(dir: &Path, config_yaml: &str) -> Result<(), ResultsError> {
    let meta_path = dir.join("run.json");
    let text = fs::read_to_string(&meta_path).map_err(io_err(&meta_path))?;
    let meta: RunMeta = serde_json::from_str(&text).map_err(|e| ResultsError::Corrupt {
        path: meta_path.clone(),
        message: e.to_string(),
    })?;
    if !same_config(dir, &meta.config_sha256, config_yaml) {
        return Err(ResultsError::FinishedWithOtherConfig {
            dir: dir.to_path_buf(),
            diff: recorded_diff(dir, config_yaml),
        });
    }
    Ok(())
}

/// Whether the run in `dir`, recorded with `recorded_sha`, was run with
/// `config_yaml`. Its `config.yaml` (when it is the recorded one) may name
/// the installed weights under another checkout's path
/// (`/elsewhere/vendor/weights/x` for `vendor/weights/x`): runs written
/// before those paths were relative did, and the weights' own sha256 is
/// checked apart.
fn same_config(dir: &Path, recorded_sha: &str, config_yaml: &str) -> bool {
    if recorded_sha == sha256_hex(config_yaml.as_bytes()) {
        return true;
    }
    let Ok(recorded) = fs::read_to_string(dir.join("config.yaml")) else {
        return false;
    };
    sha256_hex(recorded.as_bytes()) == recorded_sha && identity(&recorded) == identity(config_yaml)
}

/// What makes two resolved configs the same run: the text, with installed
/// weights named from `vendor/weights/` on and without the sections'
/// `threads:` (`sim.threads`, `sto.threads`: how many of a run's independent
/// units run at once, which never changes a result; o2a_runner::units). So a
/// run started on 2 threads resumes on 16, and `make thesis THREADS=16`
/// shows the committed runs instead of refusing them.
fn identity(text: &str) -> String {
    let kept: String = text
        .lines()
        .filter(|l| {
            !l.strip_prefix("  threads: ")
                .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
        })
        .map(|l| format!("{l}\n"))
        .collect();
    installed_paths_unrooted(&kept)
}

/// Whether two resolved configs are the same run but for the experiment's
/// top-level `seed:` (and, as for a resume, `threads:` and where the
/// installed weights lie): the runs `results/<experiment>/seed<N>/` that a
/// multi-seed protocol (`o2a run --seed N`) puts side by side. Any other
/// difference (the file edited between seeds) makes them different
/// experiments, which no report may average.
pub fn same_run_but_seed(a: &str, b: &str) -> bool {
    let unseeded = |t: &str| -> String {
        identity(t)
            .lines()
            .filter(|l| !l.starts_with("seed: "))
            .map(|l| format!("{l}\n"))
            .collect()
    };
    unseeded(a) == unseeded(b)
}

/// A path through `vendor/weights/` from there on; any other as it is.
fn unrooted(path: &str) -> &str {
    const VENDOR: &str = "vendor/weights/";
    path.rfind(VENDOR).map_or(path, |i| &path[i..])
}

/// `text` with every `path:` value through `vendor/weights/` written from
/// `vendor/weights/` on.
fn installed_paths_unrooted(text: &str) -> String {
    text.lines()
        .map(|line| {
            let indent = line.len() - line.trim_start().len();
            match line[indent..].strip_prefix("path: ") {
                Some(value) => format!("{}path: {}\n", &line[..indent], unrooted(value)),
                None => format!("{line}\n"),
            }
        })
        .collect()
}

pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    let d = sha2::Sha256::digest(bytes);
    d.iter().map(|b| format!("{b:02x}")).collect()
}

/// The commit of the working tree (`+dirty` when it has changes), or `unknown`.
pub fn git_commit() -> String {
    git_commit_in(Path::new("."))
}

/// The commit of the checkout holding `dir`, with `+dirty` when tracked
/// files differ from it. What runs write (`results/`, `reports/`) does not
/// count: rerunning a committed result deletes and rewrites its own folder,
/// which says nothing about the code that produced it.
pub fn git_commit_in(dir: &Path) -> String {
    crate::git::checkout_commit(
        dir,
        &[":/", ":(top,exclude)results", ":(top,exclude)reports"],
    )
    .unwrap_or_else(|| "unknown".to_string())
}

/// Says when the program was not compiled from the checkout it runs in, or
/// from uncommitted sources: its results are not what the checkout's commit
/// computes. (A checkout dirty outside the compiled sources, an edited
/// README, is the same code.)
fn warn_other_build(build: &str, checkout: &str) {
    let commit = |c: &str| c.trim_end_matches("+dirty").to_string();
    if build.ends_with("+dirty") {
        tracing::warn!(
            build,
            "this program was built from uncommitted sources (run.json records it): its results are no commit's"
        );
    } else if commit(build) != commit(checkout) {
        tracing::warn!(
            build,
            checkout,
            "this program was not built from the checkout it runs in (run.json records both): rebuild it here for results of the checkout's commit"
        );
    }
}

pub fn now_rfc3339() -> String {
    chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true)
}

impl RunDir {
    /// Opens `dir` for a run of `experiment` with the given resolved config.
    pub fn open(
        dir: &Path,
        experiment: &str,
        run_id: &str,
        seed: u64,
        config_yaml: &str,
    ) -> Result<(RunDir, Opened), ResultsError> {
        let config_sha256 = sha256_hex(config_yaml.as_bytes());
        let meta_path = dir.join("run.json");
        let lock = RunLock::take(dir)?;
        if meta_path.exists() {
            let text = fs::read_to_string(&meta_path).map_err(io_err(&meta_path))?;
            let mut meta: RunMeta =
                serde_json::from_str(&text).map_err(|e| ResultsError::Corrupt {
                    path: meta_path.clone(),
                    message: e.to_string(),
                })?;
            if meta.status == RunStatus::Complete {
                return Err(ResultsError::AlreadyComplete {
                    dir: dir.to_path_buf(),
                });
            }
            if !same_config(dir, &meta.config_sha256, config_yaml) {
                return Err(ResultsError::ConfigChanged {
                    dir: dir.to_path_buf(),
                    diff: recorded_diff(dir, config_yaml),
                });
            }
            meta.resumed += 1;
            meta.status = RunStatus::Running;
            meta.error = None;
            let machine = crate::machine::fingerprint();
            if meta.machines.is_empty() {
                // Started before run.json named its machines.
                meta.machines.push(NOT_RECORDED.into());
            }
            if meta.machines.last() != Some(&machine) {
                meta.machines.push(machine);
            }
            if let Some(build) = crate::program::build() {
                if meta.builds.is_empty() {
                    // Started before run.json named its builds.
                    meta.builds.push(NOT_RECORDED.into());
                }
                if meta.builds.last().map(String::as_str) != Some(build) {
                    meta.builds.push(build.to_string());
                }
                warn_other_build(build, &git_commit());
            }
            remove_stale_temporaries(dir);
            let run = RunDir {
                dir: dir.to_path_buf(),
                meta,
                _lock: lock,
            };
            run.write_meta()?;
            tracing::info!(dir = %dir.display(), "resuming interrupted run");
            return Ok((run, Opened::Resumed));
        }
        fs::create_dir_all(dir.join("checkpoints")).map_err(io_err(dir))?;
        let cfg_path = dir.join("config.yaml");
        write_atomic(&cfg_path, config_yaml.as_bytes()).map_err(io_err(&cfg_path))?;
        let run = RunDir {
            dir: dir.to_path_buf(),
            meta: RunMeta {
                experiment: experiment.to_string(),
                run_id: run_id.to_string(),
                seed,
                git_commit: git_commit(),
                status: RunStatus::Running,
                started: now_rfc3339(),
                finished: None,
                resumed: 0,
                dataset_checksums: BTreeMap::new(),
                config_sha256,
                weights_sha256: BTreeMap::new(),
                error: None,
                machines: vec![crate::machine::fingerprint()],
                builds: crate::program::build()
                    .map(String::from)
                    .into_iter()
                    .collect(),
            },
            _lock: lock,
        };
        if let Some(build) = crate::program::build() {
            warn_other_build(build, &run.meta.git_commit);
        }
        run.write_meta()?;
        Ok((run, Opened::Fresh))
    }

    /// Records the checksums of a run's inputs, or, when the run already
    /// recorded them (a resumed run), refuses if any changed: results saved
    /// from the old inputs would otherwise be reused and the record would
    /// name the new ones. The dataset must match exactly (an item appearing
    /// or disappearing changes the result); weights files accumulate, since
    /// one run may use several (`checkpoint_ari` reads each checkpoint), and
    /// a file recorded before must keep its checksum.
    pub fn check_and_record(
        &mut self,
        which: Inputs,
        now: BTreeMap<String, String>,
    ) -> Result<(), ResultsError> {
        // The part of the record this call checks: each dataset compares
        // against its own items only.
        let part = |k: &String| k.starts_with(SUPPLEMENTARY);
        let (recorded, what): (BTreeMap<String, String>, &str) = match which {
            Inputs::Dataset => (
                self.meta
                    .dataset_checksums
                    .iter()
                    .filter(|(k, _)| !part(k))
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect(),
                "data",
            ),
            Inputs::Supplementary => (
                self.meta
                    .dataset_checksums
                    .iter()
                    .filter_map(|(k, v)| {
                        Some((k.strip_prefix(SUPPLEMENTARY)?.to_string(), v.clone()))
                    })
                    .collect(),
                "supplementary data",
            ),
            // Keyed from `vendor/weights/` on, so a record of another
            // checkout's installed weights still checks them.
            Inputs::Weights => (
                self.meta
                    .weights_sha256
                    .iter()
                    .map(|(k, v)| (unrooted(k).to_string(), v.clone()))
                    .collect(),
                "weights",
            ),
        };
        let now: BTreeMap<String, String> = match which {
            Inputs::Weights => now
                .into_iter()
                .map(|(k, v)| (unrooted(&k).to_string(), v))
                .collect(),
            _ => now,
        };
        let changed = match which {
            Inputs::Dataset | Inputs::Supplementary => !recorded.is_empty() && recorded != now,
            Inputs::Weights => now
                .iter()
                .any(|(k, v)| recorded.get(k).is_some_and(|r| r != v)),
        };
        if changed {
            let short = |s: &str| s.chars().take(12).collect::<String>();
            let whole = which != Inputs::Weights;
            let mut changes = Vec::new();
            for (k, v) in recorded.iter() {
                match now.get(k) {
                    None if whole => changes.push(format!("{k} removed")),
                    None => {}
                    Some(n) if n != v => {
                        changes.push(format!("{k}: sha256 {} -> {}", short(v), short(n)))
                    }
                    Some(_) => {}
                }
            }
            if whole {
                for k in now.keys().filter(|k| !recorded.contains_key(*k)) {
                    changes.push(format!("{k} added"));
                }
            }
            return Err(ResultsError::InputsChanged {
                dir: self.dir.clone(),
                what,
                changes: changes.join("; "),
            });
        }
        let d = &mut self.meta.dataset_checksums;
        match which {
            Inputs::Dataset => {
                d.retain(|k, _| part(k));
                d.extend(now);
            }
            Inputs::Supplementary => {
                d.retain(|k, _| !part(k));
                d.extend(
                    now.into_iter()
                        .map(|(k, v)| (format!("{SUPPLEMENTARY}{k}"), v)),
                );
            }
            Inputs::Weights => self.meta.weights_sha256.extend(now),
        }
        self.write_meta()
    }

    pub fn write_meta(&self) -> Result<(), ResultsError> {
        let path = self.dir.join("run.json");
        let mut text =
            serde_json::to_string_pretty(&self.meta).map_err(|e| ResultsError::Corrupt {
                path: path.clone(),
                message: e.to_string(),
            })?;
        text.push('\n');
        write_atomic(&path, text.as_bytes()).map_err(io_err(&path))
    }

    pub fn checkpoint_path(&self, unit: &str) -> PathBuf {
        self.dir.join("checkpoints").join(unit)
    }

    /// A finished unit's bytes, if it finished in an earlier attempt.
    pub fn load_checkpoint(&self, unit: &str) -> Result<Option<Vec<u8>>, ResultsError> {
        let p = self.checkpoint_path(unit);
        match fs::read(&p) {
            Ok(b) => Ok(Some(b)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(io_err(&p)(e)),
        }
    }

    pub fn save_checkpoint(&self, unit: &str, bytes: &[u8]) -> Result<(), ResultsError> {
        let p = self.checkpoint_path(unit);
        write_atomic(&p, bytes).map_err(io_err(&p))
    }

    /// Writes `metrics.csv` and marks the run complete.
    pub fn finish(&mut self, rows: &[MetricRow]) -> Result<(), ResultsError> {
        let path = self.dir.join("metrics.csv");
        write_metrics_csv(&path, rows)?;
        self.meta.status = RunStatus::Complete;
        self.meta.finished = Some(now_rfc3339());
        self.write_meta()
    }

    /// Writes an extra artefact (a table, a figure) atomically.
    pub fn write_file(&self, name: &str, bytes: &[u8]) -> Result<PathBuf, ResultsError> {
        let p = self.dir.join(name);
        write_atomic(&p, bytes).map_err(io_err(&p))?;
        Ok(p)
    }
}

pub fn write_metrics_csv(path: &Path, rows: &[MetricRow]) -> Result<(), ResultsError> {
    write_atomic_with(path, |f| {
        let mut w = csv::Writer::from_writer(Vec::new());
        for r in rows {
            w.serialize(r).map_err(std::io::Error::other)?;
        }
        let bytes = w
            .into_inner()
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        f.write_all(&bytes)
    })
    .map_err(io_err(path))
}

pub fn read_metrics_csv(path: &Path) -> Result<Vec<MetricRow>, ResultsError> {
    let mut r = csv::Reader::from_path(path).map_err(|e| ResultsError::Corrupt {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    r.deserialize()
        .collect::<Result<Vec<MetricRow>, _>>()
        .map_err(|e| ResultsError::Corrupt {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
}

#[cfg(test)]
mod tests;
