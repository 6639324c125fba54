//! The thesis's frame-wise baseline extractors (§4.3.3): a clip is the
//! average of a "static" per-frame representation over its sampled frames.
//!
//! - Baseline-1: the last convolutional block of VGG16 (13 conv layers,
//!   five 2x2 max pools). At 112x112 its output is 512 x 3 x 3 = 4608 values,
//!   the thesis's 4608-d state (Table 4.4). Weights load from safetensors in
//!   torchvision naming (`features.0.weight` ... `features.28.bias`) where a
//!   user has the ImageNet weights. None can be had here, so the project's
//!   default (experiments/base/sim.yaml) is its own stand-in, trained on
//!   frames of the generic action set to recognise the actors' shapes
//!   (`experiments/pretrain_frame_cnn_shapes.yaml`); [`FrameCnn::random`]
//!   gives seeded Glorot-uniform weights. `width_div` narrows every layer
//!   for CPU runs.
//! - Baseline-2: HOG (Dalal & Triggs) through `imageproc::hog`: 9 unsigned
//!   orientations, 8x8-pixel cells, 2x2-cell blocks with stride 1, L2 block
//!   normalisation, on the grey frame resized to `size` x `size`.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use candle_core::{DType, Device, Module, Tensor};
use candle_nn::{Conv2d, Conv2dConfig, VarBuilder};
use image::RgbImage;

use crate::conv3d::{Conv3d, Conv3dConfig};
use crate::preprocess::{resize_bilinear, sample_indices};

/// VGG16's conv widths per block (configuration "D").
pub const VGG16_BLOCKS: [&[usize]; 5] = [
    &[64, 64],
    &[128, 128],
    &[256, 256, 256],
    &[512, 512, 512],
    &[512, 512, 512],
];

/// torchvision's `features.N` indices of VGG16's 13 conv layers.
pub const VGG16_CONV_INDICES: [usize; 13] = [0, 2, 5, 7, 10, 12, 14, 17, 19, 21, 24, 26, 28];

/// ImageNet normalisation (torchvision).
pub const IMAGENET_MEAN: [f32; 3] = [0.485, 0.456, 0.406];
pub const IMAGENET_STD: [f32; 3] = [0.229, 0.224, 0.225];

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VggConfig {
    /// Every layer's width is VGG16's divided by this (1 = VGG16).
    pub width_div: usize,
    /// Frame side (112 gives the thesis's 4608-d features at width_div 1).
    pub size: usize,
    /// Frames sampled per clip (N_f).
    pub frames: usize,
}

impl VggConfig {
    pub fn vgg16() -> Self {
        VggConfig {
            width_div: 1,
            size: 112,
            frames: 16,
        }
    }

    pub fn widths(&self) -> Vec<usize> {
        VGG16_BLOCKS
            .iter()
            .flat_map(|b| b.iter().map(|w| (w / self.width_div).max(1)))
            .collect()
    }

    pub fn param_shapes(&self) -> BTreeMap<String, Vec<usize>> {
        let mut m = BTreeMap::new();
        let mut cin = 3;
        for (&idx, w) in VGG16_CONV_INDICES.iter().zip(self.widths()) {
            m.insert(format!("features.{idx}.weight"), vec![w, cin, 3, 3]);
            m.insert(format!("features.{idx}.bias"), vec![w]);
            cin = w;
        }
        m
    }

    /// Length of the feature vector: last width x (size / 32)^2.
    pub fn feature_len(&self) -> usize {
        let side = self.size / 32;
        self.widths()[12] * side * side
    }
}

/// The VGG16 convolutional trunk.
pub struct FrameCnn {
    pub config: VggConfig,
    convs: Vec<Conv2d>,
    device: Device,
}

impl FrameCnn {
    /// The network over the tensors `vb` holds (torchvision naming), e.g. a
    /// `VarMap`'s for training.
    pub fn new(config: VggConfig, vb: VarBuilder, device: &Device) -> crate::Result<Self> {
        Self::from_vb(config, vb, device)
    }

    fn from_vb(config: VggConfig, vb: VarBuilder, device: &Device) -> crate::Result<Self> {
        let cfg = Conv2dConfig {
            padding: 1,
            ..Default::default()
        };
        let mut convs = Vec::new();
        let mut cin = 3;
        for (&idx, w) in VGG16_CONV_INDICES.iter().zip(config.widths()) {
            convs.push(candle_nn::conv2d(
                cin,
                w,
                3,
                cfg,
                vb.pp(format!("features.{idx}")),
            )?);
            cin = w;
        }
        Ok(FrameCnn {
            config,
            convs,
            device: device.clone(),
        })
    }

    /// Seeded Glorot-uniform weights, zero biases (as [`crate::init`]).
    pub fn random(config: VggConfig, seed: u64, device: &Device) -> crate::Result<Self> {
        let shapes = config.param_shapes();
        let mut tensors = HashMap::new();
        for (name, v) in crate::init::random_params_for(&shapes, seed) {
            tensors.insert(
                name.clone(),
                Tensor::from_vec(v, shapes[&name].as_slice(), device)?,
            );
        }
        Self::from_vb(
            config,
            VarBuilder::from_tensors(tensors, DType::F32, device),
            device,
        )
    }

    /// Weights from a safetensors/PyTorch file in torchvision naming
    /// (`classifier.*` tensors, if present, are ignored).
    pub fn load(config: VggConfig, path: &Path, device: &Device) -> crate::Result<Self> {
        let mut tensors = crate::weights::read_tensors(path, device)?;
        tensors.retain(|k, _| k.starts_with("features."));
        crate::weights::check_shapes(
            path,
            &config.param_shapes(),
            &tensors,
            "VGG16 features (torchvision naming)",
        )?;
        crate::weights::check_finite(path, &tensors)?;
        Self::from_vb(
            config,
            VarBuilder::from_tensors(tensors, DType::F32, device),
            device,
        )
    }

    /// `[b, 3, s, s]` -> `[b, feature_len]`, through candle's conv2d.
    pub fn forward(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        self.trunk(x, |conv, x| conv.forward(x))
    }

    /// The same function as [`Self::forward`] (equal up to float rounding),
    /// for training: each 3x3 convolution runs as this crate's [`Conv3d`]
    /// with a 1x3x3 kernel, whose backward (col2im) is many times faster than
    /// candle's CPU conv2d backward. Inference keeps candle's conv2d, so the
    /// committed Baseline-1 features stay bit-identical.
    pub fn forward_train(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        self.trunk(x, |conv, x| {
            let w = conv.weight();
            let (o, i, kh, kw) = w.dims4()?;
            let c3 = Conv3d::new(
                w.reshape((o, i, 1, kh, kw))?,
                conv.bias().cloned(),
                Conv3dConfig::padded((0, 1, 1)),
            );
            c3.forward(&x.unsqueeze(2)?)?.squeeze(2)
        })
    }

    fn trunk(
        &self,
        x: &Tensor,
        conv: impl Fn(&Conv2d, &Tensor) -> candle_core::Result<Tensor>,
    ) -> candle_core::Result<Tensor> {
        let mut x = x.clone();
        let mut i = 0;
        for block in VGG16_BLOCKS {
            for _ in 0..block.len() {
                x = conv(&self.convs[i], &x)?.relu()?;
                i += 1;
            }
            x = x.max_pool2d(2)?;
        }
        x.flatten_from(1)
    }

    /// ImageNet-normalised `[n, 3, s, s]` from frames.
    pub fn frames_tensor(&self, frames: &[&RgbImage]) -> candle_core::Result<Tensor> {
        let s = self.config.size;
        let plane = s * s;
        let mut data = Vec::with_capacity(frames.len() * 3 * plane);
        for f in frames {
            let chw = resize_bilinear(f, s, s);
            for c in 0..3 {
                data.extend(
                    chw[c * plane..(c + 1) * plane]
                        .iter()
                        .map(|v| (v / 255.0 - IMAGENET_MEAN[c]) / IMAGENET_STD[c]),
                );
            }
        }
        Tensor::from_vec(data, (frames.len(), 3, s, s), &self.device)
    }

    /// Features of each frame, `[n, feature_len]`.
    pub fn frame_features(&self, frames: &[&RgbImage]) -> candle_core::Result<Vec<Vec<f32>>> {
        self.forward(&self.frames_tensor(frames)?)?.to_vec2()
    }

    /// Baseline-1's clip vector: the mean over N_f uniformly sampled frames.
    pub fn clip_vector(&self, frames: &[RgbImage]) -> candle_core::Result<Vec<f32>> {
        let picked: Vec<&RgbImage> = sample_indices(frames.len(), self.config.frames)
            .into_iter()
            .map(|i| &frames[i])
            .collect();
        Ok(mean_rows(&self.frame_features(&picked)?))
    }
}

/// The frame network of Baseline-1 (features averaged over the clip's
/// frames, §4.3.3) and of the image state (the current frame's features,
/// Table 4.4).
pub enum FrameNet {
    /// VGG16's conv trunk (the thesis's architecture; here at reduced widths).
    Vgg(FrameCnn),
    /// EfficientNet-Lite0 pre-trained on ImageNet (1280-d pooled features).
    EfficientNet(crate::efficientnet::EfficientNetLite0),
}

impl FrameNet {
    /// N_f, the frames a clip vector averages.
    pub fn frames(&self) -> usize {
        match self {
            FrameNet::Vgg(c) => c.config.frames,
            FrameNet::EfficientNet(_) => 16,
        }
    }

    /// The side frames are rendered at for this network.
    pub fn input_size(&self) -> usize {
        match self {
            FrameNet::Vgg(c) => c.config.size,
            FrameNet::EfficientNet(_) => crate::efficientnet::SIZE,
        }
    }

    /// Features of each frame.
    pub fn frame_features(&self, frames: &[&RgbImage]) -> candle_core::Result<Vec<Vec<f32>>> {
        match self {
            FrameNet::Vgg(c) => c.frame_features(frames),
            FrameNet::EfficientNet(e) => e.frame_features(frames),
        }
    }

    /// Baseline-1's clip vector: the mean over N_f uniformly sampled frames.
    pub fn clip_vector(&self, frames: &[RgbImage]) -> candle_core::Result<Vec<f32>> {
        let picked: Vec<&RgbImage> = sample_indices(frames.len(), self.frames())
            .into_iter()
            .map(|i| &frames[i])
            .collect();
        Ok(mean_rows(&self.frame_features(&picked)?))
    }
}

/// The mean of equally long rows.
pub fn mean_rows(rows: &[Vec<f32>]) -> Vec<f32> {
    let Some(first) = rows.first() else {
        return vec![];
    };
    let mut out = vec![0f32; first.len()];
    for r in rows {
        for (o, v) in out.iter_mut().zip(r) {
            *o += v;
        }
    }
    let n = rows.len() as f32;
    out.iter_mut().for_each(|o| *o /= n);
    out
}

/// Baseline-2: HOG of each frame, averaged over N_f sampled frames.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HogConfig {
    pub size: usize,
    pub frames: usize,
    pub orientations: usize,
    pub cell_side: usize,
    pub block_side: usize,
}

impl Default for HogConfig {
    fn default() -> Self {
        HogConfig {
            size: 112,
            frames: 16,
            orientations: 9,
            cell_side: 8,
            block_side: 2,
        }
    }
}

impl HogConfig {
    fn options(&self) -> imageproc::hog::HogOptions {
        imageproc::hog::HogOptions {
            orientations: self.orientations,
            signed: false,
            cell_side: self.cell_side,
            block_side: self.block_side,
            block_stride: 1,
        }
    }

    /// HOG of one frame (grey = ITU-R 601 luma of the bilinear resize).
    pub fn frame(&self, img: &RgbImage) -> crate::Result<Vec<f32>> {
        let s = self.size;
        let chw = resize_bilinear(img, s, s);
        let plane = s * s;
        let grey = image::GrayImage::from_fn(s as u32, s as u32, |x, y| {
            let i = y as usize * s + x as usize;
            let l = 0.299 * chw[i] + 0.587 * chw[plane + i] + 0.114 * chw[2 * plane + i];
            image::Luma([l.round().clamp(0.0, 255.0) as u8])
        });
        imageproc::hog::hog(&grey, self.options())
            .map_err(|message| crate::ModelError::Config(format!("HOG: {message}")))
    }

    pub fn clip_vector(&self, frames: &[RgbImage]) -> crate::Result<Vec<f32>> {
        let rows = sample_indices(frames.len(), self.frames)
            .into_iter()
            .map(|i| self.frame(&frames[i]))
            .collect::<crate::Result<Vec<_>>>()?;
        Ok(mean_rows(&rows))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vgg16_shapes_give_the_thesis_4608_features() {
        let c = VggConfig::vgg16();
        assert_eq!(c.feature_len(), 4608, "Table 4.4 state size");
        // VGG16's conv trunk has 14,714,688 parameters (torchvision).
        let n: usize = c
            .param_shapes()
            .values()
            .map(|s| s.iter().product::<usize>())
            .sum();
        assert_eq!(n, 14_714_688);
    }

    #[test]
    fn training_forward_equals_inference_forward_and_its_gradients() {
        // forward_train (Conv3d with 1x3x3 kernels) must compute forward's
        // function, and backpropagate the gradients candle's own conv2d does.
        let cfg = VggConfig {
            width_div: 16,
            size: 64,
            frames: 2,
        };
        // Seeded weights and a fixed input: with candle's unseeded ones a
        // 1e-3 gradient bound failed about once in 100 runs (1.4e-3); with
        // these the ratio is 6e-7 (1.6e-6 over seeds 0-7), so the bound is
        // 1e-4.
        let dev = Device::Cpu;
        let seed = 0;
        let (varmap, vb) = crate::init::random_var_map_for(
            &cfg.param_shapes(),
            seed,
            crate::init::Init::Glorot,
            &dev,
        )
        .unwrap();
        let net = FrameCnn::new(cfg, vb, &dev).unwrap();
        let n = 3 * 3 * 64 * 64;
        let x: Vec<f32> = (0..n).map(|i| (i as f32 * 0.7311).sin() * 1.7).collect();
        let x = Tensor::from_vec(x, (3, 3, 64, 64), &dev).unwrap();
        let a = net.forward(&x).unwrap();
        let b = net.forward_train(&x).unwrap();
        let max_abs = |t: &Tensor| -> f32 {
            t.abs()
                .unwrap()
                .max_all()
                .unwrap()
                .to_scalar::<f32>()
                .unwrap()
        };
        let (diff, scale) = (max_abs(&(&a - &b).unwrap()), max_abs(&a));
        assert!(scale > 0.0);
        assert!(diff <= 1e-4 * scale, "{diff} of {scale}");
        let ga = a.sqr().unwrap().sum_all().unwrap().backward().unwrap();
        let gb = b.sqr().unwrap().sum_all().unwrap().backward().unwrap();
        for var in varmap.all_vars() {
            let (da, db) = (ga.get(&var).unwrap(), gb.get(&var).unwrap());
            let (d, m) = (max_abs(&(da - db).unwrap()), max_abs(da));
            assert!(m > 0.0);
            assert!(d <= 1e-4 * m, "{d} of {m}");
        }
    }

    #[test]
    fn narrow_vgg_runs_and_averages_frames() {
        let cfg = VggConfig {
            width_div: 16,
            size: 64,
            frames: 4,
        };
        let net = FrameCnn::random(cfg.clone(), 0, &Device::Cpu).unwrap();
        let a = RgbImage::from_fn(80, 60, |x, y| {
            image::Rgb([(x * 3) as u8, (y * 4) as u8, 100])
        });
        let b = RgbImage::from_fn(80, 60, |x, _| image::Rgb([255 - x as u8, 0, 50]));
        let fa = net.frame_features(&[&a]).unwrap().remove(0);
        let fb = net.frame_features(&[&b]).unwrap().remove(0);
        assert_eq!(fa.len(), cfg.feature_len());
        let clip = net.clip_vector(&[a.clone(), a, b.clone(), b]).unwrap();
        for i in 0..fa.len() {
            assert!((clip[i] - 0.5 * (fa[i] + fb[i])).abs() < 1e-4);
        }
    }

    #[test]
    fn hog_length_and_edges() {
        let c = HogConfig::default();
        // 14x14 cells -> 13x13 blocks of 2x2 cells x 9 bins = 6084
        let flat = RgbImage::from_pixel(112, 112, image::Rgb([128, 128, 128]));
        let v = c.frame(&flat).unwrap();
        assert_eq!(v.len(), 13 * 13 * 4 * 9);
        assert!(v.iter().all(|x| *x == 0.0), "a flat image has no gradients");
        // a vertical edge: all gradient energy in the horizontal-gradient bin
        let edge = RgbImage::from_fn(112, 112, |x, _| {
            image::Rgb(if x < 60 { [0; 3] } else { [255; 3] })
        });
        let v = c.frame(&edge).unwrap();
        let mut per_bin = [0f32; 9];
        for (i, x) in v.iter().enumerate() {
            per_bin[i % 9] += x;
        }
        let best = per_bin.iter().cloned().fold(0.0, f32::max);
        assert_eq!(per_bin[0], best, "{per_bin:?}");
    }
}
