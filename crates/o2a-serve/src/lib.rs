//! The reward service of thesis §4.4.2. The real-robot system there is two
//! programs: a *server* that holds the pre-trained action-vector extractor
//! and the demonstration, and an *execution system* that runs STO, drives
//! the arm, records each trial and asks for its reward. Here:
//!
//! - [`server`]: `o2a serve`, HTTP on axum/tokio, one endpoint per thesis
//!   message ([`protocol`]), bearer token, bounded uploads;
//! - [`client`]: `o2a execute`'s side, a blocking client and the reward
//!   source that lets `o2a-runner`'s STO run take its rewards from a server;
//! - [`load`]: the served reward, built by the same code that builds an
//!   experiment's rewards, so a served reward equals the in-process one.

pub mod client;
pub mod protocol;
pub mod server;

use std::net::SocketAddr;
use std::path::{Path, PathBuf};

use candle_core::Device;
use o2a_experiment::{ExtractorSpec, FrameCnnSpec, SimMethod};
use o2a_learners::reward::{PerceptualReward, l2};

pub use client::{Client, RemoteRewards};
pub use server::{Limits, Loaded, Loader, ServeConfig, Server};

#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error(
        "refusing to listen on {addr}: it is not a loopback address; pass --allow-remote to serve other machines (and put TLS in front)"
    )]
    NotLoopback { addr: SocketAddr },
    #[error("token file {path}: {message}")]
    Token { path: PathBuf, message: String },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{0}")]
    Config(String),
    #[error("extractor: {0}")]
    Extractor(String),
    #[error("{url}: {message}")]
    Http { url: String, message: String },
    #[error("{url}: HTTP {status} {code}: {message}")]
    Remote {
        url: String,
        status: u16,
        code: String,
        message: String,
    },
    #[error(transparent)]
    Run(#[from] o2a_runner::RunError),
}

/// What the server scores trials with.
#[derive(Debug, Clone)]
pub struct ServedMethod {
    /// A perceptual method (`o2a_<taps>`, `baseline_r`, `baseline_1`, `baseline_2`).
    pub method: SimMethod,
    /// The extractor section its taps read (`None`: the installed Kinetics-400 I3D for I3D taps).
    pub extractor: Option<ExtractorSpec>,
    /// Baseline-1's frame network (only it reads one).
    pub frame_cnn: Option<FrameCnnSpec>,
    /// The file these came from, for errors (or `command line`).
    pub source: PathBuf,
    /// The demonstration: a frame folder or a video file.
    pub demo: PathBuf,
}

/// Builds the served reward: the demonstration read and encoded once, and
/// *Ready*'s description of it.
pub fn load(m: &ServedMethod) -> Result<Loaded, ServeError> {
    let name = m.method.name();
    let device = Device::Cpu;
    let encoder = o2a_runner::sim::method_encoder(
        m.extractor.as_ref(),
        m.frame_cnn.as_ref(),
        &m.source,
        &m.method,
        &device,
    )?
    .ok_or_else(|| {
        ServeError::Config(
            "the oracle needs no server: it is the task completion, measured where the task runs"
                .into(),
        )
    })?;
    let frames = encoder.frames();
    let demo = o2a_data::read_frame_folder(&m.demo).map_err(o2a_runner::RunError::from)?;
    let sha256 = o2a_data::dataset::video_sha256(&m.demo).map_err(o2a_runner::RunError::from)?;
    let reward = PerceptualReward::new(name.clone(), encoder, &demo.frames)
        .map_err(o2a_runner::RunError::from)?;
    // the one file this method reads: the frame CNN's, or its 3D CNN's
    let weights: Vec<_> = match &m.method {
        SimMethod::Baseline1 => m.frame_cnn.iter().map(|f| f.weights.clone()).collect(),
        _ => m
            .served_extractor()
            .map(|x| x.weights)
            .into_iter()
            .collect(),
    };
    let weights = o2a_runner::weights_checksums(&weights.iter().collect::<Vec<_>>())?;
    let extractor = match (&m.method, &m.extractor) {
        (SimMethod::Baseline1, _) => match &m.frame_cnn {
            Some(fc) => format!("frame CNN {:?} averaged over frames", fc.arch),
            None => "frame CNN".into(),
        },
        (SimMethod::Baseline2, _) => "HOG averaged over frames".into(),
        _ => m
            .served_extractor()
            .map(|x| x.describe())
            .unwrap_or_default(),
    };
    let ready = protocol::Ready {
        schema: protocol::SCHEMA,
        method: name,
        extractor,
        frames,
        dim: reward.demo.len(),
        demonstration: protocol::Demonstration {
            source: portable(&m.demo),
            sha256,
            frames: demo.frames.len(),
            norm: l2(&reward.demo, None),
        },
        weights: weights
            .into_iter()
            .map(|(k, v)| (o2a_core::results::portable_paths(&k), v))
            .collect(),
    };
    Ok(Loaded { reward, ready })
}

impl ServedMethod {
    /// The 3D CNN an O2A or Baseline-R method reads: the extractor section
    /// when its architecture is the taps', else the installed Kinetics-400
    /// I3D (as `o2a-runner` resolves it).
    fn served_extractor(&self) -> Option<ExtractorSpec> {
        let arch = match &self.method {
            SimMethod::O2a(t) | SimMethod::BaselineR(t) => t.first()?.arch(),
            _ => return None,
        };
        Some(match &self.extractor {
            Some(x) if x.arch == arch => x.clone(),
            other => ExtractorSpec::kinetics_i3d(other.as_ref()),
        })
    }
}

fn portable(p: &Path) -> String {
    o2a_core::results::portable_paths(&p.display().to_string())
}
