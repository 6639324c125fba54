//! The experiment runner: turns a resolved [`o2a_experiment::Experiment`] into a
//! finished run directory (`results/<experiment>/seed<N>/`) holding the
//! resolved config, run metadata, checkpoints, the long-format metrics table
//! and a Markdown table with the thesis's numbers beside ours.
//!
//! The runner reports progress through [`Progress`] so that only the binary
//! draws progress bars.

pub mod analysis;
pub mod clip_cache;
pub mod datasets;
pub mod graded;
pub mod leaderboard;
pub mod npy;
pub mod pretrain;
pub mod sim;
pub mod sto;
pub mod sweep;

pub mod units;

use std::path::{Path, PathBuf};

use o2a_experiment::Experiment;
use o2a_experiment::Spec;

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Results(#[from] o2a_core::results::ResultsError),
    #[error(transparent)]
    Data(#[from] o2a_data::DataError),
    #[error(transparent)]
    Model(#[from] o2a_model::ModelError),
    #[error("extractor: {0}")]
    Candle(#[from] candle_core::Error),
    #[error("clustering: {0}")]
    KMeans(#[from] o2a_analysis::KMeansError),
    #[error(transparent)]
    Env(#[from] o2a_envs::EnvError),
    #[error(transparent)]
    Learn(#[from] o2a_learners::LearnError),
    #[error("{path}: {message}")]
    Input { path: PathBuf, message: String },
}

impl RunError {
    /// An I/O error on `path` (`.map_err(RunError::io(p))`).
    pub fn io(path: &Path) -> impl Fn(std::io::Error) -> RunError + '_ {
        move |e| RunError::Input {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}

/// Progress reporting hooks (the binary draws them with indicatif).
pub trait Progress {
    fn start(&self, _what: &str, _total: u64) {}
    fn inc(&self) {}
    fn finish(&self) {}
}

/// Reports nothing.
pub struct NoProgress;
impl Progress for NoProgress {}

/// Where and how to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The results root; the run goes to `<root>/<experiment>/seed<N>/`.
    pub results_root: PathBuf,
}

/// What a finished run produced.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub dir: PathBuf,
    pub resumed: bool,
    /// The Markdown table written to `table.md`.
    pub table_md: String,
}

/// The run directory of an experiment.
pub fn run_dir(exp: &Experiment, opts: &RunOptions) -> PathBuf {
    opts.results_root.join(&exp.name).join(run_id(exp))
}

pub fn run_id(exp: &Experiment) -> String {
    format!("seed{}", exp.seed)
}

/// Runs an experiment to completion (resuming an interrupted run).
pub fn run(
    exp: &Experiment,
    opts: &RunOptions,
    progress: &dyn Progress,
) -> Result<RunOutcome, RunError> {
    let dir = run_dir(exp, opts);
    let result = match &exp.spec {
        Spec::Analysis => analysis::run(exp, &dir, progress),
        Spec::Pretrain(p) => pretrain::run(exp, p, &dir, progress),
        Spec::Sim(s) => sim::run(exp, s, &dir, progress),
        Spec::Graded(s) => graded::run(exp, s, &dir, progress),
        Spec::Leaderboard(l) => leaderboard::run(exp, l, &dir, progress),
        Spec::Sto(_) => sto::run(exp, &dir, progress),
    };
    record_failure(&dir, result)
}

/// Runs a `kind: sto` experiment with its rewards from `rewards` (a reward
/// server, §4.4.2), resuming an interrupted run.
pub fn run_remote_sto(
    exp: &Experiment,
    opts: &RunOptions,
    progress: &dyn Progress,
    rewards: &dyn sto::RewardSource,
) -> Result<RunOutcome, RunError> {
    let dir = run_dir(exp, opts);
    let result =
        open_run(exp, &dir).and_then(|open| sto::run_with(exp, &dir, progress, rewards, open));
    record_failure(&dir, result)
}

/// A run this process opened and that stopped on an error says so in its
/// run.json (it said "running" forever). Errors raised before the folder
/// was ours (another writer, another config) leave it alone.
fn record_failure(
    dir: &Path,
    result: Result<RunOutcome, RunError>,
) -> Result<RunOutcome, RunError> {
    if let Err(e) = &result {
        use o2a_core::results::ResultsError as R;
        let not_ours = matches!(
            e,
            RunError::Results(
                R::Locked { .. }
                    | R::AlreadyComplete { .. }
                    | R::ConfigChanged { .. }
                    | R::FinishedWithOtherConfig { .. }
            )
        );
        if !not_ours && let Err(m) = o2a_core::results::mark_failed(dir, &e.to_string()) {
            tracing::warn!(dir = %dir.display(), error = %m, "could not record the failure");
        }
    }
    result
}

/// A metrics row of `exp` at step 0.
pub fn metric_row(
    exp: &Experiment,
    variant: &str,
    seed: u64,
    metric: &str,
    value: f64,
) -> o2a_core::results::MetricRow {
    o2a_core::results::MetricRow::summary(&exp.name, variant, seed, metric, value)
}

/// Opens (or resumes) the run directory of `exp` at `dir`.
pub fn open_run(
    exp: &Experiment,
    dir: &Path,
) -> Result<(o2a_core::results::RunDir, o2a_core::results::Opened), RunError> {
    Ok(o2a_core::results::RunDir::open(
        dir,
        &exp.name,
        &run_id(exp),
        exp.seed,
        &exp.to_yaml(),
    )?)
}

/// Whether `dir` holds a finished run.
pub fn is_complete(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<o2a_core::results::RunMeta>(&t).ok())
        .is_some_and(|m| m.status == o2a_core::results::RunStatus::Complete)
}

/// Finds experiment files in a folder (sorted).
pub fn experiment_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml" || e == "yml"))
        .collect();
    v.sort();
    Ok(v)
}

/// sha256 of each weights file among `specs` (random weights have none), by path.
pub fn weights_checksums(
    specs: &[&o2a_experiment::WeightsSpec],
) -> Result<std::collections::BTreeMap<String, String>, RunError> {
    let mut out = std::collections::BTreeMap::new();
    for spec in specs {
        if let o2a_experiment::WeightsSpec::File { path } = spec {
            let bytes = std::fs::read(path).map_err(|e| RunError::Input {
                path: path.clone(),
                message: format!("cannot read the weights file ({e})"),
            })?;
            out.insert(
                path.display().to_string(),
                o2a_core::results::sha256_hex(&bytes),
            );
        }
    }
    Ok(out)
}
