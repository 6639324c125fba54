//! Arguments of `o2a serve`, `o2a execute` and `o2a bench serve` (the
//! reward service of §4.4.2), beside cli.rs to keep each file short.

use std::net::SocketAddr;
use std::path::PathBuf;

use crate::cli::{ArchArg, PrecisionArg, TapArg};

#[derive(clap::Args, Debug)]
pub struct ServeArgs {
    /// The demonstration: a folder of frames or a video file.
    #[arg(long)]
    pub demo: PathBuf,
    /// The extractor of the O2A reward: i3d (the installed Kinetics-400
    /// I3D) or c3d (needs --config for its weights).
    #[arg(long, value_enum, default_value = "i3d")]
    pub extractor: ArchArg,
    /// Its tap (default: mixed_5c for I3D, pool5 for C3D).
    #[arg(long, value_enum)]
    pub tap: Option<TapArg>,
    #[arg(long, value_enum)]
    pub precision: Option<PrecisionArg>,
    /// Take the extractor and frame-CNN sections from this experiment file
    /// (with --method), as `o2a run` would build them.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// With --config: the method to serve (o2a_<taps>, baseline_r, baseline_1, baseline_2).
    #[arg(long, requires = "config")]
    pub method: Option<String>,
    /// Override a field of --config (repeatable).
    #[arg(long = "set", value_name = "KEY.PATH=VALUE", requires = "config")]
    pub set: Vec<String>,
    #[arg(long, default_value = "127.0.0.1:8787")]
    pub listen: SocketAddr,
    /// Allow --listen on an address other than loopback.
    #[arg(long)]
    pub allow_remote: bool,
    /// Read the bearer token from this file (its first line); without it a
    /// token is generated and printed once.
    #[arg(long)]
    pub token_file: Option<PathBuf>,
    /// The one folder the server writes in (reward logs, videos being decoded).
    #[arg(long, default_value = "serve-state")]
    pub state: PathBuf,
    /// Frames one trial may hold.
    #[arg(long, default_value_t = 1024)]
    pub max_frames: usize,
    /// Largest image upload, in MiB.
    #[arg(long, default_value_t = 16)]
    pub max_frame_mib: usize,
    /// Largest video upload, in MiB.
    #[arg(long, default_value_t = 256)]
    pub max_video_mib: usize,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum OptimiserArg {
    /// Stochastic trajectory optimisation (§4.4.1), the real robot's optimiser.
    Sto,
}

#[derive(clap::Args, Debug)]
pub struct ExecuteArgs {
    /// The reward server, http://host:port.
    #[arg(long)]
    pub server: String,
    /// The token file (else the environment variable O2A_TOKEN).
    #[arg(long)]
    pub token_file: Option<PathBuf>,
    /// §4.4's task: push, hammer, sweep or strike (runs experiments/real_<task>_<shift>.yaml).
    #[arg(long, required_unless_present = "config")]
    pub task: Option<String>,
    /// The domain shift: I, V, Obj, BG, M (sweep and strike: I, V, M).
    #[arg(long, default_value = "I")]
    pub shift: String,
    /// A `kind: sto` experiment file instead of --task/--shift.
    #[arg(long, conflicts_with = "task")]
    pub config: Option<PathBuf>,
    #[arg(long, value_enum, default_value = "sto")]
    pub optimiser: OptimiserArg,
    /// Override a field (repeatable).
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub set: Vec<String>,
    /// Results root.
    #[arg(long, default_value = "results/execute")]
    pub out: PathBuf,
    /// Delete an earlier run of the same experiment in --out and start afresh.
    #[arg(long)]
    pub force: bool,
    /// Seconds to wait for the server's extractor to load.
    #[arg(long, default_value_t = 600)]
    pub wait: u64,
}

#[derive(clap::Args, Debug)]
pub struct ServeBenchArgs {
    /// The served method: hog (HOG, Baseline-2: the service's own cost) or
    /// i3d (the Kinetics-400 I3D at mixed_5c).
    #[arg(long, default_value = "i3d")]
    pub extractor: String,
    /// Trials timed one after another.
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    /// Concurrent clients in the throughput case.
    #[arg(long, default_value_t = 8)]
    pub clients: usize,
    /// Trials per client in the throughput case.
    #[arg(long, default_value_t = 4)]
    pub per_client: usize,
    /// Frames per trial, and their side in pixels.
    #[arg(long, default_value_t = 32)]
    pub frames: usize,
    #[arg(long, default_value_t = 112)]
    pub size: u32,
    #[arg(long, default_value = "results/bench/serve.csv")]
    pub out: PathBuf,
}
