//! The machinery of layered YAML files (experiment files, sweep files):
//! one YAML file is one reproducible experiment, and what its sections mean
//! is owned by the crate of each concept, resolved by `o2a-experiment`.
//!
//! Loading is two-stage (ripgrep's "low"/"high" arguments):
//! 1. each file is deserialised on its own into its raw type (every field
//!    optional, `deny_unknown_fields`), so malformed YAML, unknown keys and
//!    wrong types are reported with the file, line, column and field path;
//! 2. the base file named by `extends:` (one level) and the child are merged,
//!    `--set key.path=value` overrides are applied ([`load_layered`]), and the
//!    owner resolves the result: defaults filled in, ranges and cross-field
//!    rules checked, errors located back in the file that wrote the offending
//!    key ([`Resolver`]).
//!
//! YAML crate: `yaml_serde`, the YAML organisation's maintained continuation of
//! `serde_yaml` (archived and deprecated by its author), same API and error
//! locations; `serde_yml` is avoided for its RustSec advisory.

use std::fmt;
use std::path::PathBuf;

use crate::locate::LineCol;

mod load;
mod resolver;

pub use load::*;
pub use resolver::Resolver;

/// Where in which file something was written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub file: PathBuf,
    pub line_col: Option<LineCol>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = self.file.display();
        match self.line_col {
            Some(lc) => write!(f, "{name}:{}:{}", lc.line, lc.column),
            None => write!(f, "{name}"),
        }
    }
}

/// Everything that can be wrong with an experiment file.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read experiment file {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("malformed YAML at {at}: {message}")]
    Syntax { at: Location, message: String },
    #[error("unknown field '{field}' at {at} (in '{parent}'){hint}")]
    UnknownField {
        field: String,
        parent: String,
        at: Location,
        /// `, did you mean 'x'?` or the list of valid keys.
        hint: String,
    },
    #[error("wrong type for '{field}' at {at}: {message}")]
    WrongType {
        field: String,
        at: Location,
        message: String,
    },
    #[error("invalid value for '{field}' at {at}: {message}")]
    Invalid {
        field: String,
        at: Location,
        message: String,
    },
    #[error("missing field '{field}' in {file}: {fix}")]
    Missing {
        field: String,
        file: PathBuf,
        fix: String,
    },
    #[error(
        "{path}: not a resolved experiment of this version of o2a ({message}); rerun the experiment (--force) to rewrite it"
    )]
    Resolved { path: PathBuf, message: String },
    #[error("--set {arg}: {message}")]
    Set { arg: String, message: String },
    #[error(
        "{file}: its base {base} has `extends:` too; only one level of extends is allowed (merge the two bases into one file)"
    )]
    NestedExtends { file: PathBuf, base: PathBuf },
}

impl ConfigError {
    /// Wraps an I/O error with the path it concerns (`.map_err(ConfigError::io(p))`).
    pub fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |source| Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
