//! Seeded weight initialisation. candle's CPU RNG cannot be seeded, so
//! weights are drawn from our own ChaCha stream and handed to candle.
//!
//! The scheme is Keras's default, which the thesis's Keras code used:
//! Glorot-uniform weights, U(-sqrt(6/(fan_in+fan_out)), +sqrt(6/(fan_in+fan_out)))
//! with fan = channels x kernel volume for convolutions, and zero biases.
//! Baseline-R (thesis §3.4.2) is the network with these random weights.
//! (PyTorch's default, U(+-1/sqrt(fan_in)), shrinks activations by about 6x
//! a layer.)

use std::collections::HashMap;

use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::c3d::C3dConfig;

/// (fan_in, fan_out) of a weight `[out, in, kernel...]`.
fn fans(shape: &[usize]) -> (usize, usize) {
    let receptive: usize = shape[2..].iter().product::<usize>().max(1);
    (shape[1] * receptive, shape[0] * receptive)
}

/// Seeded random parameters for `config`, by name. Each tensor gets its own
/// stream (seed, name) so adding a layer does not shift the others.
pub fn random_params(config: &C3dConfig, seed: u64) -> HashMap<String, Vec<f32>> {
    random_params_for(&config.param_shapes(), seed)
}

/// Weight initialisation schemes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Init {
    /// Keras's default, U(±sqrt(6/(fan_in+fan_out))): the thesis's (and Baseline-R's).
    #[default]
    Glorot,
    /// He (Kaiming) uniform, U(±sqrt(6/fan_in)): keeps the activations' variance
    /// through ReLU layers. In the narrow CPU profile Glorot shrinks it about 3x
    /// per conv layer (cout = 2 cin), leaving pool5 near constant across clips.
    He,
}

/// [`random_params`] for any set of named shapes (`[out, in, kernel...]`
/// weights, `.bias` vectors): Glorot-uniform weights, zero biases.
pub fn random_params_for(
    shapes: &std::collections::BTreeMap<String, Vec<usize>>,
    seed: u64,
) -> HashMap<String, Vec<f32>> {
    random_params_with(shapes, seed, Init::Glorot)
}

/// [`random_params_for`] with the given scheme.
pub fn random_params_with(
    shapes: &std::collections::BTreeMap<String, Vec<usize>>,
    seed: u64,
    init: Init,
) -> HashMap<String, Vec<f32>> {
    let mut out = HashMap::new();
    for (name, shape) in shapes {
        let n: usize = shape.iter().product();
        if name.ends_with(".bias") {
            out.insert(name.clone(), vec![0.0; n]);
            continue;
        }
        let (fi, fo) = fans(shape);
        let bound = match init {
            Init::Glorot => (6.0 / (fi + fo) as f32).sqrt(),
            Init::He => (6.0 / fi as f32).sqrt(),
        };
        let mut h: u64 = seed ^ 0x9E37_79B9_7F4A_7C15;
        for b in name.bytes() {
            h = h.rotate_left(5) ^ u64::from(b);
            h = h.wrapping_mul(0x100_0000_01B3);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(h);
        let v: Vec<f32> = (0..n).map(|_| rng.random_range(-bound..bound)).collect();
        out.insert(name.clone(), v);
    }
    out
}

/// A `VarBuilder` over seeded random weights (inference).
pub fn random_var_builder(
    config: &C3dConfig,
    seed: u64,
    device: &Device,
) -> candle_core::Result<VarBuilder<'static>> {
    let shapes = config.param_shapes();
    let mut tensors = HashMap::new();
    for (name, v) in random_params(config, seed) {
        let t = Tensor::from_vec(v, shapes[&name].as_slice(), device)?;
        tensors.insert(name, t);
    }
    Ok(VarBuilder::from_tensors(tensors, DType::F32, device))
}

/// A trainable `VarMap` over seeded random weights, and a builder on it.
pub fn random_var_map(
    config: &C3dConfig,
    seed: u64,
    device: &Device,
) -> candle_core::Result<(VarMap, VarBuilder<'static>)> {
    random_var_map_with(config, seed, Init::Glorot, device)
}

/// [`random_var_map`] with the given scheme.
pub fn random_var_map_with(
    config: &C3dConfig,
    seed: u64,
    init: Init,
    device: &Device,
) -> candle_core::Result<(VarMap, VarBuilder<'static>)> {
    random_var_map_for(&config.param_shapes(), seed, init, device)
}

/// A trainable `VarMap` of the named shapes, seeded as [`random_params_with`].
pub fn random_var_map_for(
    shapes: &std::collections::BTreeMap<String, Vec<usize>>,
    seed: u64,
    init: Init,
    device: &Device,
) -> candle_core::Result<(VarMap, VarBuilder<'static>)> {
    let varmap = VarMap::new();
    {
        let mut data = varmap
            .data()
            .lock()
            .map_err(|_| candle_core::Error::Msg("var map poisoned".into()))?;
        for (name, v) in random_params_with(shapes, seed, init) {
            let t = Tensor::from_vec(v, shapes[&name].as_slice(), device)?;
            data.insert(name, candle_core::Var::from_tensor(&t)?);
        }
    }
    let vb = VarBuilder::from_varmap(&varmap, DType::F32, device);
    Ok((varmap, vb))
}
