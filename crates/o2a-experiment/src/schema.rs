//! Stage 1: the raw schema, as typed in the file, and the vocabulary
//! (kinds, architectures, taps, methods) shared with the resolved types.

use crate::*;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// What an experiment computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExperimentKind {
    /// Extract action vectors from labelled videos (or read given vectors) and
    /// run the Chapter 3 analyses: K-means ARI (Tables 3.6/3.7), class cosine
    /// similarity (Table 3.8).
    Analysis,
    /// Pre-train the extractor for action recognition (Table 3.3): cross
    /// entropy, Adagrad, a checkpoint with test accuracy each epoch.
    Pretrain,
    /// Observational learning in simulation (§4.3): per domain shift, one
    /// demonstration, DDPG runs per reward method (O2A, baselines, oracle).
    Sim,
    /// The rewards of clips of graded completion against one demonstration
    /// (§4.3.7, Figs 4.18–4.19); uses the `sim:` section, no learning.
    Graded,
    /// The reward-quality leaderboard: every extractor of `leaderboard:`
    /// scored over tasks × shifts × demonstrations (no learning).
    Leaderboard,
    /// The real-robot chapter in simulation (§4.4): per reward method,
    /// Stochastic Trajectory Optimisation runs of one task of Table 4.1 on
    /// the UR5-like arm, from one demonstration (`sto:`).
    Sto,
}

impl ExperimentKind {
    /// The name in experiment files (`kind: sim`).
    pub fn name(self) -> &'static str {
        match self {
            ExperimentKind::Analysis => "analysis",
            ExperimentKind::Pretrain => "pretrain",
            ExperimentKind::Sim => "sim",
            ExperimentKind::Graded => "graded",
            ExperimentKind::Leaderboard => "leaderboard",
            ExperimentKind::Sto => "sto",
        }
    }
}

/// Where the videos or vectors come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DataSource {
    /// The real thesis demonstrations (`thesis-demos/<class>/<video>/NNN.png`),
    /// found through the data search path (`O2A_DATA`, `data/`, `../shared/data`).
    ThesisDemos,
    /// Any folder laid out as `<root>/<class>/<video>/<frames>` or
    /// `<root>/<class>/<video file>`.
    FrameFolders,
    /// Precomputed vectors: a `.npy` matrix (one row per video) and a labels file.
    Npy,
    /// SynthLMD, the simulator-generated stand-in for LMD (reach, push,
    /// reach-push; 17 videos each); generated into `data/synth-lmd` on first use.
    SynthLmd,
    /// The generic action set, the simulator-generated stand-in for UCF101
    /// (20 classes x 100 clips, with its train/test split); generated into
    /// `data/generic-actions` on first use.
    GenericActions,
    /// The narrow manipulation set, the simulator-generated stand-in for
    /// MIME (8 manipulation classes, one arm, 4 fixed viewpoints, with its
    /// train/test split); generated into `data/narrow-manipulation` on first use.
    NarrowManipulation,
    /// The simulator itself (`kind: sim`; the default there).
    Simulator,
    /// The real UCF101 where a user has it (`data.path`, or `ucf101` on the
    /// data search path), for pre-training; `data.split` picks the split.
    Ucf101,
}

/// An analysis the experiment reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// K-means (Table 3.5) then the adjusted Rand index (Eq 3.3).
    Ari,
    /// Mean intra/inter-class cosine similarity matrix (Eq 3.4, Table 3.8).
    Cosine,
    /// PCA keeping at least `analysis.pca_variance` of the variance, then
    /// K-means ARI (appendix 6.5, Table 6.3).
    PcaAri,
    /// ANOVA F-value feature selection fitted on a supplementary two-class
    /// set, then K-means ARI with the top fractions of features (appendix
    /// 6.3, Fig 6.2).
    AnovaAri,
    /// K-means ARI of the extractor's layers from every checkpoint of a
    /// pre-training run (`analysis.checkpoints`), beside the checkpoint's test
    /// accuracy (Table 3.9, Fig 3.13).
    CheckpointAri,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawExperiment {
    /// A base file (relative to this one) whose fields this file overrides.
    pub extends: Option<String>,
    pub name: Option<String>,
    pub description: Option<String>,
    /// Thesis tables/figures this experiment reproduces, e.g. `Table 3.6`.
    pub produces: Option<Vec<String>>,
    pub kind: Option<ExperimentKind>,
    pub seed: Option<u64>,
    pub data: Option<RawData>,
    pub extractor: Option<RawExtractor>,
    pub analysis: Option<RawAnalysis>,
    pub pretrain: Option<RawPretrain>,
    pub sim: Option<RawSim>,
    pub ddpg: Option<RawDdpg>,
    pub leaderboard: Option<RawLeaderboard>,
    pub sto: Option<RawSto>,
}

/// `sim:` — the simulation protocol of §4.3.2.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSim {
    pub task: Option<String>,
    pub shift: Option<String>,
    /// Degree of the shift in [0, 1] (sweeps); absent = the shift's default.
    pub degree: Option<f64>,
    /// `simulator` (the scripted demonstrator in the demonstration domain),
    /// `thesis` (the real demonstration of `thesis-demos` chosen for the task
    /// and shift) or a frame folder / video of a real demonstration.
    pub demo: Option<String>,
    /// `thesis` (default: the thesis's own scene) or `wide`.
    pub scene: Option<String>,
    pub runs: Option<usize>,
    pub episodes: Option<usize>,
    pub steps: Option<usize>,
    pub top_k: Option<usize>,
    pub reward: Option<RewardMode>,
    pub dense_frames: Option<usize>,
    pub state: Option<StateMode>,
    pub render_size: Option<usize>,
    pub threads: Option<usize>,
    pub methods: Option<Vec<String>>,
    pub frame_cnn: Option<RawFrameCnn>,
    /// `kind: graded`: the fractions of the task the graded clips attempt.
    pub extents: Option<Vec<f64>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RewardMode {
    /// One reward at the end of the episode from the whole clip (the thesis).
    Sparse,
    /// A reward at every step from the last `dense_frames` frames (§5.2).
    Dense,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StateMode {
    /// Joint angles, velocities, object position, t/T.
    Proprio,
    /// Frame-CNN features of the current frame (the thesis's VGG16 state).
    Image,
}

/// `sim.frame_cnn:` — Baseline-1's frame CNN (and the image state).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFrameCnn {
    /// `efficientnet_lite0` (default, ImageNet) or `vgg`.
    pub arch: Option<FrameArch>,
    /// `random` or a safetensors file of VGG16 in torchvision naming.
    pub weights: Option<String>,
    pub weights_seed: Option<u64>,
    pub width_div: Option<usize>,
    pub size: Option<usize>,
}

/// A reward method of a simulation experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SimMethod {
    /// O2A with the experiment's extractor at these taps (`o2a_pool5`, `o2a_fc6`, `o2a_pool5+fc6`).
    O2a(Vec<Tap>),
    /// The extractor's architecture with seeded random weights (`baseline_r`, pool5).
    BaselineR(Vec<Tap>),
    /// Frame CNN features averaged over frames (`baseline_1`).
    Baseline1,
    /// HOG averaged over frames (`baseline_2`).
    Baseline2,
    /// Task completion (`oracle`).
    Oracle,
}

impl SimMethod {
    pub const NAMES: [&'static str; 7] = [
        "o2a_pool5",
        "o2a_fc6",
        "o2a_pool5+fc6",
        "baseline_r",
        "baseline_1",
        "baseline_2",
        "oracle",
    ];

    /// The index of a method's seed streams (`stream_seed(seed, index,
    /// run)`), distinct for every name: its place in [`Self::NAMES`] for
    /// the seven names of the C3D era, 99 for I3D's default tap
    /// `o2a_mixed_5c`, and [`Self::HASHED_SEED_INDEX`] plus the 32-bit
    /// FNV-1a hash of the name for every other one.
    ///
    /// Until 2026-12-24 every name outside `NAMES` had 99, so the methods
    /// outside it shared their streams (`o2a_mixed_5c` and `o2a_logits` in
    /// 33 sim runs; experiments/README.md, "Seeds"). `o2a_mixed_5c` keeps
    /// that index, so its rows, and every STO run's, stay what they were; a
    /// hash rather than a table, because a method's taps (`o2a_mixed_4f+logits`,
    /// `baseline_r_fc7`) are open-ended. FNV-1a is written out (not std's
    /// `DefaultHasher`, whose output may change between Rust releases).
    pub fn seed_index(name: &str) -> u64 {
        if let Some(i) = Self::NAMES.iter().position(|n| *n == name) {
            return i as u64;
        }
        if name == "o2a_mixed_5c" {
            return 99;
        }
        let mut h: u32 = 0x811C_9DC5;
        for b in name.bytes() {
            h ^= u32::from(b);
            h = h.wrapping_mul(0x0100_0193);
        }
        Self::HASHED_SEED_INDEX + u64::from(h)
    }

    /// Where the hashed seed indexes of [`Self::seed_index`] begin, clear of
    /// the places of `NAMES` and of 99.
    pub const HASHED_SEED_INDEX: u64 = 1000;

    pub fn parse(s: &str) -> Option<SimMethod> {
        match s {
            "baseline_1" => Some(SimMethod::Baseline1),
            "baseline_2" => Some(SimMethod::Baseline2),
            "oracle" => Some(SimMethod::Oracle),
            "baseline_r" => Some(SimMethod::BaselineR(vec![Tap::Pool5])),
            _ => {
                let (random, taps) = if let Some(t) = s.strip_prefix("o2a_") {
                    (false, t)
                } else {
                    (true, s.strip_prefix("baseline_r_")?)
                };
                let taps = taps
                    .split('+')
                    .map(Tap::parse)
                    .collect::<Option<Vec<_>>>()?;
                Some(if random {
                    SimMethod::BaselineR(taps)
                } else {
                    SimMethod::O2a(taps)
                })
            }
        }
    }

    /// The name used in results (`o2a_pool5`, `baseline_1`, ...).
    pub fn name(&self) -> String {
        match self {
            SimMethod::O2a(t) => format!("o2a_{}", layer_name(t)),
            SimMethod::BaselineR(t) if t == &[Tap::Pool5] => "baseline_r".into(),
            // (I3D's `baseline_r` resolves to mixed_5c and keeps its full name.)
            SimMethod::BaselineR(t) => format!("baseline_r_{}", layer_name(t)),
            SimMethod::Baseline1 => "baseline_1".into(),
            SimMethod::Baseline2 => "baseline_2".into(),
            SimMethod::Oracle => "oracle".into(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum DemoSource {
    /// The scripted demonstrator in the demonstration domain.
    Simulator,
    /// The thesis's real demonstration for the task and shift
    /// (`o2a_runner::sim::thesis_demo`).
    Thesis,
    /// A recorded demonstration (frame folder or video file).
    Path(PathBuf),
}

/// The resolved `sim:` and `ddpg:` sections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimSpec {
    pub task: crate::task::Task,
    pub shift: crate::task::Shift,
    pub degree: Option<f64>,
    pub demo: DemoSource,
    /// Absent in configs resolved before scenes existed: wide, their scene;
    /// written only when it is not wide, so that those configs stay as they
    /// were and their finished runs are still recognised.
    #[serde(
        default = "crate::task::Scene::wide",
        skip_serializing_if = "crate::task::Scene::is_wide"
    )]
    pub scene: crate::task::Scene,
    pub runs: usize,
    pub episodes: usize,
    /// Steps per episode; `None` = the task's (60 reach, 160 push).
    pub steps: Option<usize>,
    pub top_k: usize,
    pub reward: RewardMode,
    pub dense_frames: usize,
    pub state: StateMode,
    pub render_size: usize,
    pub threads: usize,
    pub methods: Vec<SimMethod>,
    pub frame_cnn: FrameCnnSpec,
    pub ddpg: DdpgConfig,
    pub extents: Vec<f64>,
}

/// Pre-training hyper-parameters (Table 3.3).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPretrain {
    /// `glorot` (Keras's default, the thesis's) or `he`.
    pub init: Option<String>,
    pub epochs: Option<usize>,
    /// Table 3.3: 16.
    pub batch_size: Option<usize>,
    /// Adagrad learning rate (Table 3.3: 0.001).
    pub lr: Option<f64>,
    /// Dropout after fc6 and fc7 (Table 3.2: 0.5).
    pub dropout: Option<f64>,
    /// `c3d` (default) or `frame_cnn`: Baseline-1's VGG16 frame CNN
    /// (§4.3.3), trained as a clip classifier on the mean of its frame
    /// features, with a linear layer on top.
    pub network: Option<String>,
    /// `network: frame_cnn` only.
    pub frame_cnn: Option<RawPretrainFrames>,
    /// The `meta.tsv` column whose value is the training label (default
    /// `class`). Values made of `+`-joined parts (the generic set's
    /// `shapes`, e.g. `box+sphere`) are compared as unordered sets. An
    /// appearance label such as `shapes` trains Baseline-1's frame CNN as a
    /// recognition network, as ImageNet trained VGG16.
    pub label: Option<String>,
    /// `candle` (default: im2col + gemm, the committed weights' backend) or
    /// `onednn` (oneDNN's training primitives; C3D's convolutions only).
    pub backend: Option<TrainBackend>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPretrainFrames {
    /// VGG16's widths divided by this (sim.frame_cnn's default: 8).
    pub width_div: Option<usize>,
    /// Frame side (default 112, Table 4.4's input).
    pub size: Option<usize>,
    /// Frames sampled uniformly per clip in training (default 4; extraction
    /// averages N_f = 16).
    pub frames: Option<usize>,
}

/// Which network `kind: pretrain` trains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PretrainNetwork {
    C3d,
    FrameCnn(PretrainFrames),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PretrainFrames {
    pub width_div: usize,
    pub size: usize,
    pub frames: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PretrainSpec {
    /// `glorot` or `he`.
    pub init: String,
    pub epochs: usize,
    pub batch_size: usize,
    pub lr: f64,
    pub dropout: f64,
    /// Runs written before the field existed pre-trained C3D.
    #[serde(default = "c3d_network")]
    pub network: PretrainNetwork,
    /// The `meta.tsv` column giving the label (`class` by default, and in
    /// runs written before the field existed).
    #[serde(default = "class_label")]
    pub label: String,
    /// Left out of `config.yaml` at its default (candle), as in runs
    /// written before the field existed.
    #[serde(default, skip_serializing_if = "TrainBackend::is_candle")]
    pub backend: TrainBackend,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawData {
    pub source: Option<DataSource>,
    /// Root folder (frame_folders) or override of the thesis-demos folder.
    pub path: Option<String>,
    /// Class sub-folders to use, in label order.
    pub classes: Option<Vec<String>>,
    /// `.npy` matrix of vectors (source: npy).
    pub vectors: Option<String>,
    /// Labels file, one label per line (source: npy).
    pub labels: Option<String>,
    /// UCF101: `official1`, `official2`, `official3` or `thesis_random` (default).
    pub split: Option<String>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawExtractor {
    pub arch: Option<Arch>,
    pub profile: Option<Profile>,
    /// `random` (Baseline-R: seeded random weights) or a weights file.
    pub weights: Option<String>,
    /// Seed of the random weights when `weights: random`.
    pub weights_seed: Option<u64>,
    /// NC, the number of classes of fc8.
    pub num_classes: Option<usize>,
    /// N_f, frames sampled uniformly over the clip (Fig 3.5).
    pub frames: Option<usize>,
    /// Frame side after the bilinear resize (Table 3.2: 112).
    pub size: Option<usize>,
    /// Taps to extract: pool5, fc6, fc7, fc8 or concatenations like `pool5+fc6`.
    pub layers: Option<Vec<String>>,
    /// Per-channel mean in 0..255 units subtracted from the pixels before
    /// they are divided by `scale` (default none: the thesis fed pixels
    /// without a mean; the Sports-1M weights expect theirs).
    pub mean: Option<[f32; 3]>,
    /// Pixels are divided by this (default 255: values in [0, 1]).
    pub scale: Option<f32>,
    /// `auto` (oneDNN where built, else candle), `candle` or `onednn`.
    pub backend: Option<Backend>,
    /// `f32` (default, for reproduction) or `bf16` (oneDNN).
    pub precision: Option<Precision>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAnalysis {
    pub metrics: Option<Vec<Metric>>,
    pub kmeans: Option<RawKMeans>,
    /// Clustering seeds: the ARI is reported as mean ± std over them.
    pub clustering_seeds: Option<u32>,
    /// Fraction of variance PCA keeps for `pca_ari` (Table 6.3: 0.7).
    pub pca_variance: Option<f64>,
    /// `anova_ari`: fractions of features kept (Fig 6.2: 0.2 to 1.0).
    pub anova_fractions: Option<Vec<f64>>,
    /// `anova_ari`: the supplementary set `<root>/<class>/<video>`; default
    /// the generated stand-in `synth-lmd-sup` (move vs displace).
    pub supplementary: Option<String>,
    /// `checkpoint_ari`: a pre-training run's `checkpoints/` folder, holding
    /// `epoch_NNN_weights.safetensors` and `epoch_NNN_metrics.csv`.
    pub checkpoints: Option<String>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawKMeans {
    /// K; defaults to the number of classes (Table 3.5).
    pub k: Option<usize>,
    /// Runs with different centroid seeds; the lowest inertia wins (Table 3.5: 10).
    pub n_init: Option<usize>,
    /// Table 3.5: 300.
    pub max_iter: Option<usize>,
    /// Relative tolerance (Table 3.5: 1e-4), scaled by the mean feature variance as scikit-learn does.
    pub tol: Option<f64>,
}

fn c3d_network() -> PretrainNetwork {
    PretrainNetwork::C3d
}

/// The `meta.tsv` column that labels a video by default.
pub(super) fn class_label() -> String {
    "class".into()
}

#[cfg(test)]
mod tests {
    use super::SimMethod;

    /// The committed sim and STO runs were seeded by these indexes: the
    /// seven names of `NAMES` by their place, `o2a_mixed_5c` by 99, other
    /// names by 1000 + FNV-1a (hand-worked below: "a" is 0xE40C292C, the
    /// published FNV-1a test value). A change here changes those runs.
    #[test]
    fn seed_indexes_of_the_committed_runs() {
        let of = |n: &str| SimMethod::seed_index(n);
        assert_eq!(of("o2a_pool5"), 0);
        assert_eq!(of("o2a_pool5+fc6"), 2);
        assert_eq!(of("baseline_r"), 3);
        assert_eq!(of("baseline_1"), 4);
        assert_eq!(of("oracle"), 6);
        assert_eq!(of("o2a_mixed_5c"), 99);
        assert_eq!(of("a"), 1000 + 0xE40C_292C);
        assert_eq!(of(""), 1000 + 0x811C_9DC5);
    }

    /// No two methods a run can name share streams: the names of the
    /// committed runs and the taps of both networks, alone and fused.
    #[test]
    fn every_method_has_its_own_seed_streams() {
        let taps = [
            "pool5", "fc6", "fc7", "fc8", "mixed_4f", "mixed_5c", "logits",
        ];
        let mut names: Vec<String> = SimMethod::NAMES.iter().map(|n| n.to_string()).collect();
        for a in taps {
            for prefix in ["o2a_", "baseline_r_"] {
                names.push(format!("{prefix}{a}"));
                for b in taps {
                    if a != b {
                        names.push(format!("{prefix}{a}+{b}"));
                    }
                }
            }
        }
        names.sort();
        names.dedup();
        let mut seen = std::collections::BTreeMap::new();
        for n in &names {
            if let Some(other) = seen.insert(SimMethod::seed_index(n), n) {
                panic!(
                    "{n} and {other} share seed index {}",
                    SimMethod::seed_index(n)
                );
            }
        }
        assert!(seen.len() > 90, "{} names", seen.len());
    }
}
