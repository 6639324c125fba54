//! The simulated worlds of thesis Chapter 4 (appendix 6.6): a planar arm above
//! a white table that reaches a blue target zone or pushes a red disc into it,
//! the domain shifts of Table 4.3 as configuration, headless rendering through
//! EGL, the task completion measures of Table 4.1 (the oracle reward), and
//! scripted demonstrators; and the real-robot tasks of §4.4 on a UR5-like
//! arm (`robot`).

pub mod demo;
pub mod env;
pub mod generate;
pub mod generic;
pub mod kinematics;
pub mod narrow;
pub mod record;
pub mod robot;
pub mod task;
pub mod world;

pub use env::{Env, Info, Observation};
pub use world::{Scene, Shift, Task, WorldSpec};

#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    #[error("MuJoCo rejected the generated model: {0}")]
    Model(String),
    #[error("rendering: {0}")]
    Render(String),
    #[error("action has {got} entries but the arm has {want} motors")]
    ActionLen { got: usize, want: usize },
    #[error("action entry {index} is {value}: actions must be finite")]
    NonFinite { index: usize, value: f64 },
    #[error("invalid world: {0}")]
    Spec(String),
    #[error("{path}: {source}")]
    Io {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl EnvError {
    /// Wraps an I/O error with the path it concerns (`.map_err(EnvError::io(p))`).
    pub fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |source| Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
