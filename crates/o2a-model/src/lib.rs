//! The action-vector extractors (thesis §3.3): 3D CNNs that turn a clip into
//! action vectors: C3D (Table 3.2; 16x112x112 -> pool5 8192-d / fc6 / fc7
//! 4096-d / fc8 NC) and the Kinetics-400 I3D (16x224x224 -> mixed_4f 832 /
//! mixed_5c 1024 / logits 400).
//!
//! candle 0.11 has no Conv3d or MaxPool3d; [`conv3d`] and [`pool3d`] add them in
//! candle's layer style (config + struct + `impl Module` + constructor taking a
//! `VarBuilder`), differentiable for training. [`i3d`] is the Kinetics-400
//! I3D, [`extractor`] picks C3D or I3D for an experiment, [`dnnl`] runs their
//! inference convolutions on oneDNN, [`efficientnet`] is the ImageNet frame
//! network of Baseline-1, [`onnx`] runs any ONNX model a user exports.

pub mod bench;
pub mod c3d;
pub mod conv3d;
pub mod dnnl;
pub mod efficientnet;
pub mod extractor;
pub mod frames;
pub mod i3d;
pub mod init;
mod legacy_pth;
pub mod numpy_pickle;
pub mod onnx;
pub mod optim;
pub mod pool3d;
pub mod preprocess;
pub mod spec;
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
