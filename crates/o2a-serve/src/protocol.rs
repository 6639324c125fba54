//! The messages of the reward service, as JSON bodies (schema version
//! [`SCHEMA`]). Thesis §4.4.2 names four messages between its server and
//! its execution system; each is one endpoint here:
//!
//! | thesis message | endpoint | body here |
//! |---|---|---|
//! | *Ready* (extractor loaded) | `GET /v1/ready` | [`Ready`] |
//! | *Image* (a trial's frames) | `POST /v1/runs/{run}/trials/{trial}/frames` | PNG/JPEG or a video file; answers [`FramesAccepted`] |
//! | *Action_completed* (end of a trial) | `POST /v1/runs/{run}/trials/{trial}/completed` | answers [`RewardMessage`] |
//! | *Reward* (server → execution) | the answer to *Action_completed* | [`RewardMessage`] |
//!
//! plus what a service needs around them: `POST /v1/runs` ([`NewRun`] →
//! [`RunCreated`]), `POST /v1/runs/{run}/trials` ([`TrialCreated`]),
//! `GET /v1/runs/{run}` ([`RunSummary`]), `DELETE /v1/runs/{run}`,
//! `GET /health` ([`Health`]) and `GET /metrics` (Prometheus text). Every
//! error is an [`ErrorBody`] with an HTTP 4xx or 5xx status.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// The version of these bodies; a request naming another is refused.
pub const SCHEMA: u32 = 1;

pub(crate) fn schema() -> u32 {
    SCHEMA
}

/// `GET /health`, the one call that needs no token.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Health {
    pub schema: u32,
    pub status: String,
    /// Whether the extractor is loaded (the thesis's *Ready*).
    pub ready: bool,
}

/// The demonstration the server holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Demonstration {
    /// Where the server read it (as given on its command line).
    pub source: String,
    /// sha256 over its frames' bytes in order (`o2a_data::dataset::video_sha256`).
    pub sha256: String,
    pub frames: usize,
    /// ‖x_D‖₂, the norm of its action vector.
    pub norm: f64,
}

/// *Ready*: the extractor is loaded and the demonstration encoded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Ready {
    pub schema: u32,
    /// The reward method, as experiment files name it (`o2a_mixed_5c`, `baseline_r`, ...).
    pub method: String,
    /// The network in words (architecture, input, weights).
    pub extractor: String,
    /// N_f, the frames sampled uniformly from each trial.
    pub frames: usize,
    /// Length of an action vector.
    pub dim: usize,
    pub demonstration: Demonstration,
    /// sha256 of each weights file the extractor read, by path.
    pub weights: BTreeMap<String, String>,
}

/// `POST /v1/runs`: one learning run of one client.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewRun {
    #[serde(default = "schema")]
    #[schema(minimum = 1, maximum = 1)]
    pub schema: u32,
    /// A name for logs (say `real_push_V/o2a_mixed_5c/run0`).
    #[serde(default)]
    pub label: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct RunCreated {
    pub schema: u32,
    pub run: u64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct TrialCreated {
    pub schema: u32,
    pub run: u64,
    pub trial: u64,
}

/// The answer to *Image*.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct FramesAccepted {
    pub schema: u32,
    pub run: u64,
    pub trial: u64,
    /// Frames this upload added (1 for an image, all of a video's).
    pub added: usize,
    /// Frames the trial holds now.
    pub frames: usize,
}

/// *Reward*, the answer to *Action_completed*.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct RewardMessage {
    pub schema: u32,
    pub run: u64,
    pub trial: u64,
    /// r = −‖x_D − x_R‖₂ (Eq 4.1).
    pub reward: f64,
    /// ‖x_R‖₂, the trial's action-vector norm.
    pub norm: f64,
    /// Frames the trial held.
    pub frames: usize,
    /// Seconds the extractor took.
    pub seconds: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct TrialSummary {
    pub trial: u64,
    pub frames: usize,
    /// Its reward, once completed.
    pub reward: Option<f64>,
}

/// `GET /v1/runs/{run}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct RunSummary {
    pub schema: u32,
    pub run: u64,
    pub label: Option<String>,
    pub trials: Vec<TrialSummary>,
}

/// Every error: a stable code, and a sentence that says what to do.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct ErrorBody {
    pub schema: u32,
    /// `unauthorized`, `not_found`, `bad_json`, `bad_schema`, `bad_frame`,
    /// `unsupported_media_type`, `too_large`, `too_many_frames`,
    /// `incomplete_upload`, `conflict`, `no_frames`, `busy`, `not_ready`,
    /// `extractor_failed`.
    pub error: String,
    pub message: String,
}

/// A frame (PNG or JPEG) or a video file, as the body's bytes.
#[derive(utoipa::ToSchema)]
#[schema(value_type = String, format = Binary)]
pub struct FrameBytes(pub Vec<u8>);
