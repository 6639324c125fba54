//! The action-vector extractor an experiment names (`extractor:` in its
//! file): C3D (Table 3.2) or the Kinetics-400 I3D, with its weights and its
//! preprocessing, behind one interface.

use std::collections::BTreeMap;
use std::path::Path;

use crate::spec::{Arch, Backend, ExtractorSpec, Precision, Profile, Tap, WeightsSpec};
use candle_core::{Device, Tensor};

use crate::{C3d, C3dConfig, I3d, I3dConfig, Preprocess, Result, i3d, init, weights};

/// A network turning a preprocessed clip `[b, 3, t, h, w]` into taps.
#[derive(Debug, Clone)]
pub enum ActionNet {
    C3d(C3d),
    I3d(I3d),
}

impl ActionNet {
    pub fn arch(&self) -> Arch {
        match self {
            ActionNet::C3d(_) => Arch::C3d,
            ActionNet::I3d(_) => Arch::I3d,
        }
    }

    /// A tap's width; `None` where the network has no such tap.
    pub fn tap_len(&self, tap: Tap) -> Option<usize> {
        match self {
            ActionNet::C3d(n) => n.config.tap_len(tap),
            ActionNet::I3d(n) => n.config.tap_len(tap),
        }
    }

    pub fn forward_taps(
        &self,
        x: &Tensor,
        taps: &[Tap],
    ) -> candle_core::Result<BTreeMap<Tap, Tensor>> {
        match self {
            ActionNet::C3d(n) => n.forward_taps(x, taps),
            ActionNet::I3d(n) => n.forward_taps(x, taps),
        }
    }

    /// Taps concatenated in the order given.
    pub fn action_vector(&self, x: &Tensor, taps: &[Tap]) -> candle_core::Result<Tensor> {
        match self {
            ActionNet::C3d(n) => n.action_vector(x, taps),
            ActionNet::I3d(n) => n.action_vector(x, taps),
        }
    }

    /// The same network with its inference convolutions on oneDNN at
    /// `precision` (`Some`) or on candle (`None`).
    pub fn with_onednn(self, precision: Option<Precision>) -> Result<ActionNet> {
        Ok(match self {
            ActionNet::C3d(n) => ActionNet::C3d(n.with_onednn(precision)?),
            ActionNet::I3d(n) => ActionNet::I3d(n.with_onednn(precision)?),
        })
    }
}

/// C3D's layer widths and input for `spec` (its profile, frames, size).
pub fn c3d_config(spec: &ExtractorSpec) -> C3dConfig {
    let mut cfg = match spec.profile {
        Profile::Paper => C3dConfig::paper(spec.num_classes),
        Profile::Cpu => C3dConfig::cpu(spec.num_classes),
    };
    cfg.frames = spec.frames;
    if let Some(size) = spec.size {
        cfg.size = size;
    }
    cfg
}

/// The network of `spec` with its preprocessing. `random_seed` replaces the
/// weights with seeded random ones of the same architecture (Baseline-R).
pub fn build(
    spec: &ExtractorSpec,
    random_seed: Option<u64>,
    device: &Device,
) -> Result<(ActionNet, Preprocess)> {
    let weights = match random_seed {
        Some(seed) => WeightsSpec::Random { seed },
        None => spec.weights.clone(),
    };
    let file = match &weights {
        WeightsSpec::File { path } => Some(path.as_path()),
        WeightsSpec::Random { .. } => None,
    };
    match spec.arch {
        Arch::C3d => {
            let cfg = c3d_config(spec);
            let vb = match &weights {
                WeightsSpec::Random { seed } => init::random_var_builder(&cfg, *seed, device)?,
                WeightsSpec::File { path } => weights::load_var_builder(path, &cfg, device)?,
            };
            let pre = weights::preprocess_for(file, &cfg, spec.mean, spec.scale)?;
            let net = C3d::new(cfg, vb)?.with_onednn(onednn(spec)?)?;
            Ok((ActionNet::C3d(net), pre))
        }
        Arch::I3d => {
            let cfg = I3dConfig {
                frames: spec.frames,
                size: spec.size.unwrap_or(224),
                num_classes: spec.num_classes,
            };
            let pre = i3d_preprocess(file, &cfg, spec.mean, spec.scale)?;
            let net = match &weights {
                WeightsSpec::Random { seed } => I3d::random(cfg, *seed, device)?,
                WeightsSpec::File { path } => I3d::load(cfg, path, device)?,
            };
            let net = net.with_onednn(onednn(spec)?)?;
            Ok((ActionNet::I3d(net), pre))
        }
    }
}

/// The oneDNN precision `spec` asks for (`None`: candle).
fn onednn(spec: &ExtractorSpec) -> Result<Option<Precision>> {
    Ok(match (spec.backend, spec.precision) {
        (Backend::Candle, Precision::F32) => None,
        (Backend::Onednn, p) => Some(p),
        (Backend::Auto, p) if crate::dnnl::available() => Some(p),
        (Backend::Auto, Precision::F32) => None,
        (_, Precision::Bf16) => {
            return Err(crate::ModelError::Config(
                "extractor.precision: bf16 needs the oneDNN backend, which this build lacks (install libdnnl-dev: `make setup`)".into(),
            ));
        }
    })
}

/// I3D's preprocessing: explicit values, else the file's, else `x / 127.5 - 1`.
pub fn i3d_preprocess(
    file: Option<&Path>,
    cfg: &I3dConfig,
    mean: Option<[f32; 3]>,
    scale: Option<f32>,
) -> Result<Preprocess> {
    let (m, s) = i3d::NORMALISATION;
    weights::preprocess_with(file, (cfg.frames, cfg.size), mean, scale, (Some(m), s))
}
