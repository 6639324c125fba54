//! C3D, the action-vector extractor of thesis Table 3.2, with taps.
//!
//! ```text
//! conv1 64   pool1 (1,2,2)  conv2 128  pool2 (2,2,2)  conv3a/b 256  pool3 (2,2,2)
//! conv4a/b 512  pool4 (2,2,2)  conv5a/b 512  zeropad (0,1,1)  pool5 (2,2,2)
//! flatten 8192  fc6 4096  fc7 4096  fc8 NC
//! ```
//! ReLU after every layer but fc8; dropout .5 after fc6 and fc7 in training.
//! Parameter names follow c3d-pytorch (`conv1.weight`, ..., `fc8.bias`), so its
//! public checkpoints load unchanged.
//!
//! Zero padding before pool5: Table 3.2 lists (2,7,7) -> (2,8,8). After the
//! ReLU every value is >= 0, so padding one zero row/column on the leading side
//! and pooling with floor is identical to c3d-pytorch's `MaxPool3d(padding=(0,1,1))`
//! and to Keras's symmetric ZeroPadding3D followed by a floor pool: the
//! trailing padded row is never reached by a window.

use std::collections::BTreeMap;
use std::sync::Arc;

use candle_core::{Module, Tensor};
use candle_nn::{Linear, VarBuilder};

use crate::conv3d::{Conv3d, Conv3dConfig, conv3d};
use crate::dnnl::{
    Activation, Backend, ConvShape, DnnlConv, DnnlInputConv, DnnlMaxPool, DnnlReorder, Dt,
    Precision,
};
use crate::pool3d::{MaxPool3d, max_pool3d};

pub use crate::spec::Tap;

/// The eight conv layers' names, in order (c3d-pytorch naming).
pub const CONV_NAMES: [&str; 8] = [
    "conv1", "conv2", "conv3a", "conv3b", "conv4a", "conv4b", "conv5a", "conv5b",
];

/// Architecture hyper-parameters: the paper profile (Table 3.2) or a narrower
/// CPU profile.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct C3dConfig {
    /// NC, fc8's width.
    pub num_classes: usize,
    /// Output channels of conv1, conv2, conv3a, conv3b, conv4a, conv4b, conv5a, conv5b.
    pub channels: [usize; 8],
    /// Width of fc6 and fc7.
    pub fc: usize,
    /// N_f, frames per clip.
    pub frames: usize,
    /// Frame side in pixels.
    pub size: usize,
}

impl C3dConfig {
    /// Table 3.2 exactly: 78,409,573 parameters for NC=101 (Table 3.3).
    pub fn paper(num_classes: usize) -> Self {
        C3dConfig {
            num_classes,
            channels: [64, 128, 256, 256, 512, 512, 512, 512],
            fc: 4096,
            frames: 16,
            size: 112,
        }
    }

    /// The CPU profile: channels /8, fc 512 and input 16x56x56 (frames
    /// resized to 56 instead of 112); the layer structure and pooling are the
    /// paper's. Measured on 2 cores: a training step on a batch of 16 takes
    /// 2.0 s at 56x56 against 9.6 s at 112x112, which is what lets
    /// pre-training fit 30 minutes.
    pub fn cpu(num_classes: usize) -> Self {
        C3dConfig {
            num_classes,
            channels: [8, 16, 32, 32, 64, 64, 64, 64],
            fc: 512,
            frames: 16,
            size: 56,
        }
    }

    pub fn validate(&self) -> crate::Result<()> {
        if self.frames < 16 {
            return Err(crate::ModelError::Config(format!(
                "C3D needs at least 16 frames (pools halve time four times); got {}",
                self.frames
            )));
        }
        if self.size < 16 {
            return Err(crate::ModelError::Config(format!(
                "frame size {} is below 16 pixels",
                self.size
            )));
        }
        if self.num_classes == 0 || self.fc == 0 || self.channels.contains(&0) {
            return Err(crate::ModelError::Config(
                "layer widths must be positive".into(),
            ));
        }
        Ok(())
    }

    /// (t, h, w) after pool5: time halves at pool2..pool5, space at every pool,
    /// with pool5 after a one-pixel zero pad (module doc).
    pub fn pool5_dims(&self) -> (usize, usize, usize) {
        let t = self.frames / 2 / 2 / 2 / 2;
        let s = self.size / 2 / 2 / 2 / 2;
        (t, s.div_ceil(2), s.div_ceil(2))
    }

    /// Width of the flattened pool5 output (8192 in the paper profile).
    pub fn pool5_len(&self) -> usize {
        let (t, h, w) = self.pool5_dims();
        self.channels[7] * t * h * w
    }

    /// A tap's width; `None` for taps of another architecture.
    pub fn tap_len(&self, tap: Tap) -> Option<usize> {
        match tap {
            Tap::Pool5 => Some(self.pool5_len()),
            Tap::Fc6 | Tap::Fc7 => Some(self.fc),
            Tap::Fc8 => Some(self.num_classes),
            Tap::Mixed4f | Tap::Mixed5c | Tap::Logits => None,
        }
    }

    /// Input shape (c, t, h, w) of each conv layer (3x3x3, stride 1, pad 1:
    /// the output has the input's t, h, w).
    pub fn conv_input_shapes(&self) -> Vec<(usize, usize, usize, usize)> {
        let c = self.channels;
        let (t, s) = (self.frames, self.size);
        vec![
            (3, t, s, s),
            (c[0], t, s / 2, s / 2),
            (c[1], t / 2, s / 4, s / 4),
            (c[2], t / 2, s / 4, s / 4),
            (c[3], t / 4, s / 8, s / 8),
            (c[4], t / 4, s / 8, s / 8),
            (c[5], t / 8, s / 16, s / 16),
            (c[6], t / 8, s / 16, s / 16),
        ]
    }

    /// Floating-point operations of one clip's forward to `tap`, counting a
    /// multiply-add as two: the convolutions' multiply-adds on inputs inside
    /// the frame ([`crate::conv3d::in_bounds_taps`]: 3x3x3 with padding 1
    /// gives 3n - 2 taps along an axis of n, not 3n) and the fully connected
    /// layers'; pools, biases and ReLUs, outside any multiply-add, are left
    /// out. 65.9 GFLOP to pool5 for the paper profile (77.0 with the
    /// padding's taps). `None` for another architecture's tap.
    pub fn flops(&self, tap: Tap) -> Option<u64> {
        self.tap_len(tap)?;
        let axis = |n: usize| crate::conv3d::in_bounds_taps(n, 3, 1, 1, n);
        let convs: u64 = self
            .conv_input_shapes()
            .iter()
            .zip(self.channels)
            .map(|(&(c, t, h, w), o)| 2 * (c * o * axis(t) * axis(h) * axis(w)) as u64)
            .sum();
        let fc = |i: usize, o: usize| 2 * (i * o) as u64;
        let mut f = convs;
        for (t, (i, o)) in [
            (Tap::Fc6, (self.pool5_len(), self.fc)),
            (Tap::Fc7, (self.fc, self.fc)),
            (Tap::Fc8, (self.fc, self.num_classes)),
        ] {
            if tap < t {
                break;
            }
            f += fc(i, o);
        }
        Some(f)
    }

    /// Expected parameter tensors: name -> shape, c3d-pytorch naming.
    pub fn param_shapes(&self) -> BTreeMap<String, Vec<usize>> {
        let mut m = BTreeMap::new();
        let mut cin = 3;
        for (name, &cout) in CONV_NAMES.iter().zip(&self.channels) {
            m.insert(format!("{name}.weight"), vec![cout, cin, 3, 3, 3]);
            m.insert(format!("{name}.bias"), vec![cout]);
            cin = cout;
        }
        for (name, i, o) in [
            ("fc6", self.pool5_len(), self.fc),
            ("fc7", self.fc, self.fc),
            ("fc8", self.fc, self.num_classes),
        ] {
            m.insert(format!("{name}.weight"), vec![o, i]);
            m.insert(format!("{name}.bias"), vec![o]);
        }
        m
    }

    pub fn num_params(&self) -> usize {
        self.param_shapes()
            .values()
            .map(|s| s.iter().product::<usize>())
            .sum()
    }

    /// One row per layer: name, output shape (c, t, h, w or features), parameters.
    pub fn summary(&self) -> Vec<(String, String, usize)> {
        let shapes = self.param_shapes();
        let params = |n: &str| -> usize {
            ["weight", "bias"]
                .iter()
                .filter_map(|s| shapes.get(&format!("{n}.{s}")))
                .map(|s| s.iter().product::<usize>())
                .sum()
        };
        let (mut t, mut s) = (self.frames, self.size);
        let mut rows = vec![("input".to_string(), format!("(3, {t}, {s}, {s})"), 0)];
        let c = &self.channels;
        let pools: [(&str, usize, bool); 8] = [
            ("pool1", 0, false),
            ("pool2", 1, true),
            ("", 2, false),
            ("pool3", 3, true),
            ("", 4, false),
            ("pool4", 5, true),
            ("", 6, false),
            ("pool5", 7, true),
        ];
        for (i, (pool, ci, halve_t)) in pools.iter().enumerate() {
            rows.push((
                CONV_NAMES[i].into(),
                format!("({}, {t}, {s}, {s})", c[*ci]),
                params(CONV_NAMES[i]),
            ));
            if !pool.is_empty() {
                if *pool == "pool5" {
                    s += 1;
                    rows.push(("zeropad5".into(), format!("({}, {t}, {s}, {s})", c[*ci]), 0));
                }
                if *halve_t {
                    t /= 2;
                }
                s /= 2;
                rows.push(((*pool).into(), format!("({}, {t}, {s}, {s})", c[*ci]), 0));
            }
        }
        rows.push(("flatten".into(), format!("({})", self.pool5_len()), 0));
        for (n, w) in [
            ("fc6", self.fc),
            ("fc7", self.fc),
            ("fc8", self.num_classes),
        ] {
            rows.push((n.into(), format!("({w})"), params(n)));
        }
        rows
    }
}

/// The network.
#[derive(Debug, Clone)]
pub struct C3d {
    pub config: C3dConfig,
    convs: Vec<Conv3d>,
    pools: Vec<MaxPool3d>,
    fc6: Linear,
    fc7: Linear,
    fc8: Linear,
    /// Inference convolutions and pools on oneDNN at a precision, or on
    /// candle (training runs on candle unless [`C3d::train_on_onednn`]).
    backend: Backend<Plan>,
}

/// The oneDNN primitives of one input shape: eight convolutions with fused
/// bias and ReLU, five pools.
#[derive(Debug)]
struct Plan {
    /// conv1 from the NCDHW f32 input (activations then stay NDHWC, bf16 at
    /// bf16 precision).
    conv1: DnnlInputConv,
    /// conv2 .. conv5b.
    convs: Vec<DnnlConv>,
    pools: Vec<DnnlMaxPool>,
    /// pool5 back to NCDHW f32.
    output: DnnlReorder,
}

impl C3d {
    /// Builds the network from `vb` (names as in [`C3dConfig::param_shapes`]).
    pub fn new(config: C3dConfig, vb: VarBuilder) -> crate::Result<Self> {
        config.validate()?;
        let mut convs = Vec::new();
        let mut cin = 3;
        for (name, &cout) in CONV_NAMES.iter().zip(&config.channels) {
            convs.push(conv3d(
                cin,
                cout,
                (3, 3, 3),
                Conv3dConfig::default(),
                vb.pp(*name),
            )?);
            cin = cout;
        }
        let pools = vec![
            max_pool3d((1, 2, 2)),
            max_pool3d((2, 2, 2)),
            max_pool3d((2, 2, 2)),
            max_pool3d((2, 2, 2)),
            max_pool3d((2, 2, 2)),
        ];
        let fc6 = candle_nn::linear(config.pool5_len(), config.fc, vb.pp("fc6"))?;
        let fc7 = candle_nn::linear(config.fc, config.fc, vb.pp("fc7"))?;
        let fc8 = candle_nn::linear(config.fc, config.num_classes, vb.pp("fc8"))?;
        Ok(C3d {
            config,
            convs,
            pools,
            fc6,
            fc7,
            fc8,
            backend: Backend::default(),
        })
    }

    /// Runs inference convolutions and pools on oneDNN at `precision`
    /// (`Some`) or on candle (`None`); an error where this build has no oneDNN.
    pub fn with_onednn(mut self, precision: Option<Precision>) -> crate::Result<Self> {
        self.backend = Backend::with(precision)?;
        Ok(self)
    }

    /// Trains on oneDNN: the eight convolutions' forward and backward passes
    /// on its training primitives (`pretrain.backend: onednn`); pools and
    /// the fully connected layers stay on candle.
    pub fn train_on_onednn(mut self) -> crate::Result<Self> {
        self.convs = self
            .convs
            .into_iter()
            .map(Conv3d::on_onednn)
            .collect::<crate::Result<_>>()?;
        Ok(self)
    }

    /// The windows of pool1..pool5 (kernel = stride), and pool5's leading
    /// one-pixel pad (module doc).
    const POOLS: [[usize; 3]; 5] = [[1, 2, 2], [2, 2, 2], [2, 2, 2], [2, 2, 2], [2, 2, 2]];

    fn plan(&self, dims: [usize; 5], precision: Precision) -> candle_core::Result<Arc<Plan>> {
        self.backend
            .plans
            .get_or_build(dims, || self.build_plan(dims, precision))
    }

    fn build_plan(&self, dims: [usize; 5], precision: Precision) -> candle_core::Result<Plan> {
        let msg = candle_core::Error::Msg;
        let dt = Dt::of(precision);
        let (mut conv1, mut convs, mut pools) = (None, Vec::new(), Vec::new());
        let mut d = dims;
        for (i, c) in self.convs.iter().enumerate() {
            let shape = ConvShape {
                src: d,
                out_channels: c.weight().dim(0)?,
                kernel: [3, 3, 3],
                stride: [1, 1, 1],
                pad_before: [1, 1, 1],
                pad_after: [1, 1, 1],
                act: Activation::Relu,
                groups: 1,
                precision,
                io: dt,
            };
            if i == 0 {
                let c = DnnlInputConv::from_tensors(shape, c.weight(), c.bias())?;
                d = c.conv.dst_dims;
                conv1 = Some(c);
            } else {
                let c = DnnlConv::from_tensors(shape, c.weight(), c.bias())?;
                d = c.dst_dims;
                convs.push(c);
            }
            // pools follow conv1, conv2, conv3b, conv4b, conv5b
            let p = match i {
                0 => 0,
                1 => 1,
                3 => 2,
                5 => 3,
                7 => 4,
                _ => continue,
            };
            let k = Self::POOLS[p];
            let lead = if p == 4 { [0, 1, 1] } else { [0, 0, 0] };
            let pool = DnnlMaxPool::new(d, k, k, lead, [0, 0, 0], dt).map_err(msg)?;
            d = pool.dst_dims;
            pools.push(pool);
        }
        let output = DnnlReorder::to_ncdhw(d, dt).map_err(msg)?;
        Ok(Plan {
            conv1: conv1.ok_or_else(|| msg("C3D without conv1".into()))?,
            convs,
            pools,
            output,
        })
    }

    /// pool5 on oneDNN, clip by clip (see [`crate::dnnl::clip_by_clip`]).
    fn features_onednn(&self, x: &Tensor, precision: Precision) -> candle_core::Result<Tensor> {
        let mut pool5 = crate::dnnl::clip_by_clip(x, |clip| {
            Ok(vec![self.clip_features_onednn(clip, precision)?])
        })?;
        pool5
            .pop()
            .ok_or_else(|| candle_core::Error::Msg("C3D: no pool5".into()))
    }

    /// One clip's pool5 on oneDNN: channels-last from the input's one
    /// reorder, back to NCDHW before the flatten so fc6 sees c3d-pytorch's
    /// order.
    fn clip_features_onednn(
        &self,
        x: &Tensor,
        precision: Precision,
    ) -> candle_core::Result<Tensor> {
        let (n, c, t, h, w) = x.dims5()?;
        let plan = self.plan([n, c, t, h, w], precision)?;
        let mut a = plan.conv1.apply(x)?;
        let mut pools = plan.pools.iter();
        for i in 0..8 {
            if i > 0 {
                a = a.conv(&plan.convs[i - 1])?;
            }
            if matches!(i, 0 | 1 | 3 | 5 | 7) {
                let p = pools
                    .next()
                    .ok_or_else(|| candle_core::Error::Msg("C3D plan: missing pool".into()))?;
                a = a.pool(p)?;
            }
        }
        a.to_tensor(&plan.output, x.device())?.flatten_from(1)
    }

    /// `x`: `[b, 3, 16, 112, 112]` -> pool5 `[b, 8192]` (paper profile).
    fn features(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        let c = &self.convs;
        let p = &self.pools;
        let x = p[0].forward(&c[0].forward_relu(x)?)?; // [b, 64, 16, 56, 56]
        let x = p[1].forward(&c[1].forward_relu(&x)?)?; // [b, 128, 8, 28, 28]
        let x = c[2].forward_relu(&x)?;
        let x = p[2].forward(&c[3].forward_relu(&x)?)?; // [b, 256, 4, 14, 14]
        let x = c[4].forward_relu(&x)?;
        let x = p[3].forward(&c[5].forward_relu(&x)?)?; // [b, 512, 2, 7, 7]
        let x = c[6].forward_relu(&x)?;
        let x = c[7].forward_relu(&x)?;
        let x = x.pad_with_zeros(3, 1, 0)?.pad_with_zeros(4, 1, 0)?; // [b, 512, 2, 8, 8]
        let x = p[4].forward(&x)?; // [b, 512, 1, 4, 4]
        x.flatten_from(1) // [b, 8192]
    }

    /// One forward returning the requested taps (inference: no dropout);
    /// nothing past the deepest requested tap is computed.
    pub fn forward_taps(
        &self,
        x: &Tensor,
        taps: &[Tap],
    ) -> candle_core::Result<BTreeMap<Tap, Tensor>> {
        let mut out = BTreeMap::new();
        let Some(deepest) = taps.iter().max().copied() else {
            return Ok(out);
        };
        if let Some(t) = taps.iter().find(|t| self.config.tap_len(**t).is_none()) {
            candle_core::bail!("C3D has no tap {} (pool5, fc6, fc7, fc8)", t.name());
        }
        let pool5 = match self.backend.onednn {
            Some(p) => self.features_onednn(x, p)?,
            None => self.features(x)?,
        };
        if taps.contains(&Tap::Pool5) {
            out.insert(Tap::Pool5, pool5.clone());
        }
        if deepest == Tap::Pool5 {
            return Ok(out);
        }
        let fc6 = self.fc6.forward(&pool5)?.relu()?;
        if taps.contains(&Tap::Fc6) {
            out.insert(Tap::Fc6, fc6.clone());
        }
        if deepest == Tap::Fc6 {
            return Ok(out);
        }
        let fc7 = self.fc7.forward(&fc6)?.relu()?;
        if taps.contains(&Tap::Fc7) {
            out.insert(Tap::Fc7, fc7.clone());
        }
        if deepest == Tap::Fc7 {
            return Ok(out);
        }
        out.insert(Tap::Fc8, self.fc8.forward(&fc7)?);
        Ok(out)
    }

    /// Concatenation of taps along the feature axis, in the order given (Table 3.7).
    pub fn action_vector(&self, x: &Tensor, taps: &[Tap]) -> candle_core::Result<Tensor> {
        let mut outs = self.forward_taps(x, taps)?;
        let parts: Vec<Tensor> = taps.iter().filter_map(|t| outs.remove(t)).collect();
        Tensor::cat(&parts, 1)
    }

    /// Class logits (fc8, before softmax) with dropout .5 after fc6 and fc7
    /// when `train` (Table 3.2). `dropout_masks` come from the caller's seeded
    /// RNG (candle's CPU RNG cannot be seeded).
    pub fn logits(
        &self,
        x: &Tensor,
        dropout_masks: Option<(&Tensor, &Tensor)>,
    ) -> candle_core::Result<Tensor> {
        let pool5 = self.features(x)?;
        let mut fc6 = self.fc6.forward(&pool5)?.relu()?;
        if let Some((m6, _)) = dropout_masks {
            fc6 = (fc6 * m6)?;
        }
        let mut fc7 = self.fc7.forward(&fc6)?.relu()?;
        if let Some((_, m7)) = dropout_masks {
            fc7 = (fc7 * m7)?;
        }
        self.fc8.forward(&fc7)
    }
}
