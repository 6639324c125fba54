//! Experiment files: one YAML file is one reproducible experiment.
//!
//! This crate is the experiment vocabulary above the crates that own its
//! sections: it reads a file through o2a-core's layered loader
//! ([`o2a_core::config::load_layered`]: located errors, `extends:`, `--set`),
//! then resolves the raw experiment into a typed [`Experiment`], whose
//! `spec: Spec` is the kind together with its one section. Each section is
//! deserialised beside the type it configures and only assembled here:
//! - the extractor, Baseline-1's frame CNN and ONNX models in `o2a-model`
//!   ([`o2a_model::spec`]);
//! - tasks, shifts, scenes and §4.4's robot tasks in `o2a-envs`
//!   ([`o2a_envs::task`]);
//! - DDPG's Table 4.4 in `o2a-learners` ([`o2a_learners::ddpg::DdpgConfig`],
//!   with its one `validate`).
//!
//! What stays here is what only an experiment has: its kind, data, analysis,
//! pre-training, simulation, leaderboard and STO sections, their resolution,
//! and the thesis's own numbers that runs and reports print beside ours
//! ([`thesis`]).

mod leaderboard;
mod load;
mod resolve;
mod resolve_sections;
mod resolved;
mod schema;
mod sto;
pub mod thesis;

pub use leaderboard::*;
pub use load::load_experiment;
use resolve::*;
use resolve_sections::*;
pub use resolved::*;
pub use schema::*;
pub use sto::*;

pub use o2a_core::config::{ConfigError, Location};
use o2a_core::config::{Resolver, SourceFile, suggestion};
pub use o2a_envs::task;
pub use o2a_learners::ddpg::{DdpgConfig, RawDdpg};
pub use o2a_model::spec::*;
