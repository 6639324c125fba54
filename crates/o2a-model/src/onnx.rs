//! Any ONNX model as an extractor (the leaderboard's `onnx:` entries), so a
//! network exported from PyTorch or TensorFlow is scored by the same
//! protocol as ours without being re-implemented here.
//!
//! Runtime: tract-onnx (pure Rust, on crates.io, no library to ship beside
//! the binary). onnxruntime is faster on large 3D CNNs (the C3D bench), but
//! its Rust bindings either download a prebuilt library at build time (not
//! reachable here) or load one at run time whose C API version must match
//! the crate's; tract builds from the registry alone and its output is
//! checked against onnxruntime's in `tests/onnx.rs`. Shapes are fixed at
//! load (batch 1, the entry's frames and size), so tract optimises the
//! graph once.
//!
//! Preprocessing: `frames` sampled uniformly over the clip (the thesis's
//! rule, [`crate::preprocess::sample_indices`]), each resized bilinearly to
//! `size`×`size`, pixel p in 0..255 mapped to `range[0] + (range[1] -
//! range[0]) * p / 255`, then `(x - mean[c]) / std[c]`. Clip layouts
//! (`ncthw`, `nthwc`) run once per clip; frame layouts (`nchw`, `nhwc`) run
//! once per frame and the outputs are averaged, as Baseline-1 averages its
//! frame features.

use std::path::{Path, PathBuf};

use crate::spec::{OnnxLayout, OnnxSpec};
use image::RgbImage;
use tract_onnx::prelude::*;

use crate::preprocess::{resize_bilinear, sample_indices};
use crate::{ModelError, Result};

type Plan = std::sync::Arc<TypedRunnableModel>;

/// A loaded ONNX model with its input contract.
pub struct OnnxNet {
    plan: Plan,
    spec: OnnxSpec,
    /// Length of the output vector.
    len: usize,
}

fn err(path: &Path, e: impl std::fmt::Display) -> ModelError {
    ModelError::Weights {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

impl OnnxNet {
    /// Loads and optimises the model for the spec's fixed input shape.
    pub fn load(spec: &OnnxSpec) -> Result<Self> {
        let path: &PathBuf = &spec.path;
        if !path.is_file() {
            return Err(err(
                path,
                "no such ONNX file (leaderboard entry `onnx.path`, relative to the experiment file)",
            ));
        }
        let mut model = tract_onnx::onnx()
            .model_for_path(path)
            .map_err(|e| err(path, format!("not a readable ONNX model: {e:#}")))?;
        let n_inputs = model.input_outlets().map_err(|e| err(path, e))?.len();
        if n_inputs != 1 {
            return Err(err(
                path,
                format!("the model has {n_inputs} inputs; an extractor takes one (the frames)"),
            ));
        }
        let shape = input_shape(spec);
        model
            .set_input_fact(0, f32::fact(shape.clone()).into())
            .map_err(|e| err(path, e))?;
        if let Some(name) = &spec.output {
            model.select_outputs_by_name([name]).map_err(|e| {
                err(
                    path,
                    format!("{e}; set `onnx.output` to one of the model's tensor names"),
                )
            })?;
        }
        let plan = model
            .into_optimized()
            .and_then(|m| m.into_runnable())
            .map_err(|e| {
                err(
                    path,
                    format!(
                        "cannot run with input shape {shape:?} (layout {:?}): {e:#}; check `onnx.input`",
                        spec.input.layout
                    ),
                )
            })?;
        let mut net = OnnxNet {
            plan,
            spec: spec.clone(),
            len: 0,
        };
        // One run on zeros fixes the output length (and shows a broken model now).
        let zeros = vec![0f32; shape.iter().product()];
        net.len = net.run(zeros)?.len();
        tracing::info!(path = %path.display(), len = net.len, "ONNX extractor loaded");
        Ok(net)
    }

    /// N_f, the frames sampled from a clip.
    pub fn frames(&self) -> usize {
        self.spec.input.frames
    }

    /// Length of the vector.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The model's first (or named) output on `data`, already in the input
    /// layout and shape (for benchmarks on a given tensor).
    pub fn forward(&self, data: Vec<f32>) -> Result<Vec<f32>> {
        self.run(data)
    }

    fn run(&self, data: Vec<f32>) -> Result<Vec<f32>> {
        let shape = input_shape(&self.spec);
        let t = Tensor::from_shape(&shape, &data).map_err(|e| err(&self.spec.path, e))?;
        let out = self
            .plan
            .run(tvec!(t.into_tvalue()))
            .map_err(|e| err(&self.spec.path, format!("inference failed: {e:#}")))?;
        let v = out[0]
            .cast_to::<f32>()
            .map_err(|e| err(&self.spec.path, e))?;
        let a = v
            .to_plain_array_view::<f32>()
            .map_err(|e| err(&self.spec.path, e))?;
        Ok(a.iter().copied().collect())
    }

    /// The clip's vector: the model's output on the sampled frames (clip
    /// layouts) or the mean of its outputs over them (frame layouts).
    pub fn clip_vector(&self, frames: &[RgbImage]) -> Result<Vec<f32>> {
        if frames.is_empty() {
            return Err(ModelError::Config("the clip has no frames".into()));
        }
        let inp = &self.spec.input;
        let picked: Vec<Vec<f32>> = sample_indices(frames.len(), inp.frames)
            .into_iter()
            .map(|i| self.normalised(&frames[i]))
            .collect();
        let (s, t) = (inp.size, inp.frames);
        let plane = s * s;
        match inp.layout {
            OnnxLayout::Ncthw | OnnxLayout::Nthwc => {
                let mut data = vec![0f32; 3 * t * plane];
                for (ti, chw) in picked.iter().enumerate() {
                    for c in 0..3 {
                        for p in 0..plane {
                            let dst = if inp.layout == OnnxLayout::Ncthw {
                                (c * t + ti) * plane + p
                            } else {
                                (ti * plane + p) * 3 + c
                            };
                            data[dst] = chw[c * plane + p];
                        }
                    }
                }
                self.run(data)
            }
            OnnxLayout::Nchw | OnnxLayout::Nhwc => {
                let mut sum = vec![0f64; self.len];
                for chw in picked {
                    let data = if inp.layout == OnnxLayout::Nchw {
                        chw
                    } else {
                        let mut hwc = vec![0f32; 3 * plane];
                        for c in 0..3 {
                            for p in 0..plane {
                                hwc[p * 3 + c] = chw[c * plane + p];
                            }
                        }
                        hwc
                    };
                    for (a, v) in sum.iter_mut().zip(self.run(data)?) {
                        *a += v as f64;
                    }
                }
                Ok(sum.iter().map(|v| (v / t as f64) as f32).collect())
            }
        }
    }

    /// One frame resized and normalised, `[3][size][size]`.
    fn normalised(&self, img: &RgbImage) -> Vec<f32> {
        let inp = &self.spec.input;
        let plane = inp.size * inp.size;
        let [lo, hi] = inp.range;
        let mut v = resize_bilinear(img, inp.size, inp.size);
        for c in 0..3 {
            for x in &mut v[c * plane..(c + 1) * plane] {
                *x = ((lo + (hi - lo) * *x / 255.0) - inp.mean[c]) / inp.std[c];
            }
        }
        v
    }
}

fn input_shape(spec: &OnnxSpec) -> Vec<usize> {
    let i = &spec.input;
    match i.layout {
        OnnxLayout::Ncthw => vec![1, 3, i.frames, i.size, i.size],
        OnnxLayout::Nthwc => vec![1, i.frames, i.size, i.size, 3],
        OnnxLayout::Nchw => vec![1, 3, i.size, i.size],
        OnnxLayout::Nhwc => vec![1, i.size, i.size, 3],
    }
}
