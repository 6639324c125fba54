//! Timings of the extractors, with their onnxruntime peers measured on the
//! same weights and input:
//! - `o2a bench c3d` (results/bench/c3d.csv): each conv3d layer shape and the
//!   whole clip; peer scripts/bench_onnx.py.
//! - `o2a bench i3d` (results/bench/i3d.csv): each block of the Kinetics-400
//!   I3D and the whole clip to mixed_5c and to the logits; peer
//!   scripts/bench_onnx_i3d.py.
//! - `o2a bench peak` (results/bench/peak.csv): this machine's f32 FMA peak
//!   ([`peak`]) and each whole clip's floor under it.

use std::time::Instant;

use candle_core::{Device, Module, Tensor};

use crate::ActionNet;
use crate::c3d::{C3d, C3dConfig, CONV_NAMES, Tap};
use crate::conv3d::{Conv3d, Conv3dConfig};
use crate::i3d::I3d;

pub mod peak;

/// One measurement.
#[derive(Debug, Clone)]
pub struct Timing {
    pub case: String,
    pub shape: String,
    pub median_secs: f64,
    pub repeats: usize,
}

/// The median (the upper one of an even count).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Median seconds of `repeats` calls of `f` after one warm-up call.
pub fn time<E, F: FnMut() -> Result<(), E>>(repeats: usize, mut f: F) -> Result<f64, E> {
    f()?; // warm-up
    let mut t = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let s = Instant::now();
        f()?;
        t.push(s.elapsed().as_secs_f64());
    }
    Ok(median(t))
}

/// Median seconds of `f` and of `g` over `repeats` rounds, each round one
/// call of `f` then one of `g` (after one warm-up call of each): a drift of
/// the machine (other tenants, clock changes) falls on both alike, so their
/// ratio is fair where separate runs of each would not be.
pub fn time_alternating<E, F, G>(repeats: usize, mut f: F, mut g: G) -> Result<(f64, f64), E>
where
    F: FnMut() -> Result<(), E>,
    G: FnMut() -> Result<(), E>,
{
    f()?;
    g()?;
    let (mut tf, mut tg) = (Vec::with_capacity(repeats), Vec::with_capacity(repeats));
    for _ in 0..repeats {
        let s = Instant::now();
        f()?;
        tf.push(s.elapsed().as_secs_f64());
        let s = Instant::now();
        g()?;
        tg.push(s.elapsed().as_secs_f64());
    }
    Ok((median(tf), median(tg)))
}

/// `1x3x16x112x112`, as the CSVs write shapes.
fn shape_name(dims: &[usize]) -> String {
    dims.iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join("x")
}

/// Times every conv layer of `net` on its input shape, then the whole clip to pool5 and to fc6.
pub fn time_c3d(net: &C3d, x: &Tensor, repeats: usize) -> candle_core::Result<Vec<Timing>> {
    let cfg = &net.config;
    let mut out = Vec::new();
    let dev = Device::Cpu;
    for (i, &(c, t, h, w)) in cfg.conv_input_shapes().iter().enumerate() {
        let o = cfg.channels[i];
        let input = Tensor::rand(0f32, 1.0, (1, c, t, h, w), &dev)?;
        let weight = Tensor::rand(-0.05f32, 0.05, (o, c, 3, 3, 3), &dev)?;
        let bias = Tensor::zeros(o, candle_core::DType::F32, &dev)?;
        let conv = Conv3d::new(weight, Some(bias), Conv3dConfig::default());
        let secs = time(repeats, || conv.forward(&input).map(|_| ()))?;
        out.push(Timing {
            case: CONV_NAMES[i].to_string(),
            shape: format!("{c}x{t}x{h}x{w}->{o}"),
            median_secs: secs,
            repeats,
        });
    }
    for (name, taps) in [
        ("clip_pool5", vec![Tap::Pool5]),
        ("clip_fc6", vec![Tap::Fc6]),
    ] {
        let secs = time(repeats, || net.forward_taps(x, &taps).map(|_| ()))?;
        out.push(Timing {
            case: name.to_string(),
            shape: shape_name(x.dims()),
            median_secs: secs,
            repeats,
        });
    }
    Ok(out)
}

/// Times each block of `net` (median over `repeats` forwards after a
/// warm-up), then the whole clip to mixed_5c and to the logits.
pub fn time_i3d(net: &I3d, x: &Tensor, repeats: usize) -> candle_core::Result<Vec<Timing>> {
    let shape = shape_name;
    net.forward_timed(x)?; // warm-up
    let mut runs = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        runs.push(net.forward_timed(x)?);
    }
    let mut out = Vec::new();
    for (i, (name, dims, _)) in runs[0].iter().enumerate() {
        out.push(Timing {
            case: name.clone(),
            shape: shape(dims),
            median_secs: median(runs.iter().map(|r| r[i].2).collect()),
            repeats,
        });
    }
    for (name, tap) in [
        ("clip_mixed_5c", Tap::Mixed5c),
        ("clip_logits", Tap::Logits),
    ] {
        let secs = time(repeats, || net.forward_taps(x, &[tap]).map(|_| ()))?;
        out.push(Timing {
            case: name.to_string(),
            shape: shape(x.dims()),
            median_secs: secs,
            repeats,
        });
    }
    Ok(out)
}

/// Clips per batch in the batched cases of [`time_onednn`] (as analysis
/// and the leaderboard extract many clips at once).
pub const BATCH: usize = 8;

/// One row per (oneDNN precision, case): the whole clip to each `cases`
/// tap on oneDNN f32 and bf16, then the same taps for [`BATCH`] copies of
/// the clip at once (case `<case>_batch8`, seconds per clip; each timed in
/// alternation with its single clip, [`time_alternating`]), with the
/// relative difference of `check` from candle's on the same input
/// (`max |a - b| / max |b|`). Empty where this build has no oneDNN.
pub fn time_onednn(
    net: &ActionNet,
    x: &Tensor,
    check: Tap,
    cases: &[(&str, Tap)],
    repeats: usize,
) -> crate::Result<Vec<(&'static str, Timing, f32)>> {
    use crate::dnnl::Precision;
    if !crate::dnnl::available() {
        return Ok(vec![]);
    }
    let want = net.clone().with_onednn(None)?.forward_taps(x, &[check])?[&check]
        .flatten_all()?
        .to_vec1::<f32>()?;
    let scale = want.iter().fold(0f32, |m, v| m.max(v.abs()));
    let shape = shape_name(x.dims());
    let mut out = Vec::new();
    for (p, label) in [
        (Precision::F32, "o2a-onednn-f32"),
        (Precision::Bf16, "o2a-onednn-bf16"),
    ] {
        if p == Precision::Bf16 && !crate::dnnl::bf16_supported() {
            tracing::warn!("{}; no bf16 rows", crate::dnnl::BF16_UNSUPPORTED);
            continue;
        }
        let n = net.clone().with_onednn(Some(p))?;
        let got = n.forward_taps(x, &[check])?[&check]
            .flatten_all()?
            .to_vec1::<f32>()?;
        let err = got
            .iter()
            .zip(&want)
            .fold(0f32, |m, (a, b)| m.max((a - b).abs()))
            / scale;
        // Single clip and batch in alternation: their ratio is the goal
        // (a batch at least as efficient per clip), so the machine's drift
        // must not fall on one of them only.
        let batch = Tensor::cat(&[x; BATCH], 0)?;
        let mut batched = Vec::new();
        for (case, tap) in cases {
            let (single, whole) = time_alternating(
                repeats,
                || n.forward_taps(x, &[*tap]).map(|_| ()),
                || n.forward_taps(&batch, &[*tap]).map(|_| ()),
            )?;
            let timing = |case: String, shape: String, median_secs: f64| Timing {
                case,
                shape,
                median_secs,
                repeats,
            };
            out.push((label, timing(case.to_string(), shape.clone(), single), err));
            batched.push((
                label,
                timing(
                    format!("{case}_batch{BATCH}"),
                    shape_name(batch.dims()),
                    whole / BATCH as f64,
                ),
                err,
            ));
        }
        out.extend(batched);
    }
    Ok(out)
}

/// One pre-training step of `config`'s C3D on a batch of `batch` clips
/// (logits with dropout, cross-entropy, backward, Adagrad update), on
/// candle and, where this build has oneDNN, on oneDNN's training
/// primitives ([`C3d::train_on_onednn`]): `(implementation, timing,
/// relative difference of the oneDNN step's first-conv weight gradient from
/// candle's)` rows, same weights, input and labels for both.
pub fn time_training(
    config: &C3dConfig,
    batch: usize,
    repeats: usize,
) -> crate::Result<Vec<(&'static str, Timing, f32)>> {
    use candle_nn::Optimizer;
    let dev = Device::Cpu;
    let (t, s) = (config.frames, config.size);
    let x = Tensor::rand(-1f32, 1.0, (batch, 3, t, s, s), &dev)?;
    let y = Tensor::from_vec(
        (0..batch as u32)
            .map(|i| i % config.num_classes as u32)
            .collect::<Vec<_>>(),
        batch,
        &dev,
    )?;
    let mask = Tensor::ones((batch, config.fc), candle_core::DType::F32, &dev)?;
    let shape = shape_name(x.dims());
    let mut backends = vec![("o2a-candle", false)];
    if crate::dnnl::available() {
        backends.push(("o2a-onednn-f32", true));
    }
    let mut out = Vec::new();
    let mut reference: Option<Vec<f32>> = None;
    for (label, onednn) in backends {
        let (varmap, vb) =
            crate::init::random_var_map_with(config, 0, crate::init::Init::Glorot, &dev)?;
        let net = C3d::new(config.clone(), vb)?;
        let net = if onednn { net.train_on_onednn()? } else { net };
        let conv1 = varmap
            .data()
            .lock()
            .map_err(|_| crate::ModelError::Config("var map poisoned".into()))?
            .get("conv1.weight")
            .cloned()
            .ok_or_else(|| crate::ModelError::Config("no conv1.weight".into()))?;
        let grads = candle_nn::loss::cross_entropy(&net.logits(&x, Some((&mask, &mask)))?, &y)?
            .backward()?;
        let g = grads
            .get(conv1.as_tensor())
            .ok_or_else(|| crate::ModelError::Config("no conv1 gradient".into()))?
            .flatten_all()?
            .to_vec1::<f32>()?;
        let err = match &reference {
            None => {
                reference = Some(g);
                0.0
            }
            Some(want) => {
                let scale = want.iter().fold(0f32, |m, v| m.max(v.abs()));
                g.iter()
                    .zip(want)
                    .fold(0f32, |m, (a, b)| m.max((a - b).abs()))
                    / scale
            }
        };
        let mut opt =
            crate::optim::Adagrad::new(varmap.all_vars(), crate::optim::ParamsAdagrad::default())?;
        let secs = time(repeats, || -> crate::Result<()> {
            let logits = net.logits(&x, Some((&mask, &mask)))?;
            let loss = candle_nn::loss::cross_entropy(&logits, &y)?;
            opt.backward_step(&loss)?;
            Ok(())
        })?;
        out.push((
            label,
            Timing {
                case: format!("train_step_batch{batch}"),
                shape: shape.clone(),
                median_secs: secs,
                repeats,
            },
            err,
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alternating_timing_calls_each_once_per_round_after_one_warm_up() {
        let calls = std::cell::RefCell::new(String::new());
        let (tf, tg) = time_alternating::<(), _, _>(
            3,
            || {
                calls.borrow_mut().push('f');
                Ok(())
            },
            || {
                calls.borrow_mut().push('g');
                std::thread::sleep(std::time::Duration::from_millis(2));
                Ok(())
            },
        )
        .unwrap();
        assert_eq!(calls.into_inner(), "fgfgfgfg");
        // g sleeps 2 ms each call, f returns at once: the medians are theirs.
        assert!(tg >= 0.002 && tf < tg, "{tf} {tg}");
    }

    #[test]
    fn an_error_stops_the_timing() {
        let mut n = 0;
        let r = time_alternating(
            5,
            || Ok(()),
            || {
                n += 1;
                if n == 3 { Err("third") } else { Ok(()) }
            },
        );
        assert_eq!(r, Err("third"));
        assert_eq!(n, 3);
    }
}
