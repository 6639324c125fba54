//! Shared foundation of o2a: the experiment-file schema and its two-stage loader
//! (raw YAML with located errors, then resolved and validated), run directories
//! with atomic writes and resume, and the long-format metrics table every
//! experiment writes.

pub mod atomic;
pub mod config;
pub mod installed;
pub mod locate;
pub mod results;
pub mod task;
pub mod thesis;

pub use config::{Experiment, load_experiment};
pub use installed::installed_weights;
