//! Loading an experiment file: o2a-core's layered loader, then resolution.

use std::path::Path;

use o2a_core::config::load_layered;

use crate::*;

/// Loads, merges, overrides and resolves an experiment file.
///
/// `sets` are `key.path=value` overrides (the CLI's `--set`), applied after
/// `extends:` merging; values are parsed as YAML scalars (`10`, `1e-4`, `[a, b]`).
pub fn load_experiment(path: &Path, sets: &[String]) -> Result<Experiment, ConfigError> {
    let (raw, files) = load_layered::<RawExperiment>(path, sets)?;
    resolve(raw, path, &files, sets)
}
