//! Observational learning (thesis Chapter 4): the rewards every learner uses
//! (O2A's action-vector distance, Eq 4.1; the frame-wise baselines; the
//! oracle of Table 4.1), DDPG (appendix 6.7, Table 4.4) and the simulation
//! protocol of §4.3.2, Stochastic Trajectory Optimisation (§4.4.1) for the
//! real-robot tasks, and the `Optimiser` trait the two share for
//! checkpointing.

pub mod bench;
pub mod ddpg;
pub mod glibc_f32;
pub mod nn;
pub mod optimiser;
pub mod protocol;
pub mod reward;
pub mod sto;

use std::path::PathBuf;

/// Errors of the learners crate.
#[derive(Debug, thiserror::Error)]
pub enum LearnError {
    #[error("DDPG hyper-parameter '{field}': {message}")]
    Hyper {
        field: &'static str,
        message: String,
    },
    #[error("{what} has {got} values, the agent expects {want}")]
    Shape {
        what: &'static str,
        want: usize,
        got: usize,
    },
    #[error("{what}[{index}] is not finite (NaN or infinite)")]
    NonFinite { what: &'static str, index: usize },
    #[error(transparent)]
    Env(#[from] o2a_envs::EnvError),
    #[error(transparent)]
    Model(#[from] o2a_model::ModelError),
    #[error("extractor: {0}")]
    Candle(#[from] candle_core::Error),
    #[error("{path}: {message}")]
    Input { path: PathBuf, message: String },
}
