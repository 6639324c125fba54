//! The action-vector extractor (thesis §3.3): a 3D CNN (C3D, Table 3.2) that
//! turns a 16-frame, 112x112 clip into pool5 (8192-d) / fc6 / fc7 (4096-d) /
//! fc8 (NC) features.
//!
//! candle 0.11 has no Conv3d or MaxPool3d; [`conv3d`] and [`pool3d`] add them in
//! candle's layer style (config + struct + `impl Module` + constructor taking a
//! `VarBuilder`), differentiable for training.

pub mod bench;
pub mod c3d;
pub mod conv3d;
pub mod dnnl;
pub mod extractor;
pub mod frames;
pub mod i3d;
pub mod init;
mod legacy_pth;
pub mod numpy_pickle;
pub mod optim;
pub mod pool3d;
pub mod preprocess;
pub mod weights;

pub use c3d::{C3d, C3dConfig, Tap};
pub use conv3d::{Conv3d, Conv3dConfig, conv3d};
pub use extractor::ActionNet;
pub use i3d::{I3d, I3dConfig};
pub use preprocess::{Preprocess, clip_to_tensor};

#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error(transparent)]
    Candle(#[from] candle_core::Error),
    #[error("{0}")]
    Config(String),
    #[error("weights file {path}: {message}")]
    Weights {
        path: std::path::PathBuf,
        message: String,
    },
    #[error(transparent)]
    Data(#[from] o2a_data::DataError),
}

pub type Result<T> = std::result::Result<T, ModelError>;
