//! 3D convolution for candle, as im2col + matrix product.
//!
//! Training: the im2col step is a candle [`CustomOp1`] written here (with
//! its adjoint, col2im, as the backward pass); the product is candle's own
//! `matmul` (the `gemm` crate), so autograd covers weights and bias for free.
//!
//! Inference (no tensor tracks gradients): one fused op, [`FusedConv3d`],
//! the fallback where oneDNN is missing. candle has no Conv3d, and its
//! matmul + broadcast_add + relu would write three output-sized tensors and
//! a whole-layer im2col matrix (conv2 of C3D: 347 MB) per call; the fused op
//! writes im2col a few output frames at a time into one reused buffer,
//! multiplies each block with `gemm` straight into the output (pre-filled
//! with the bias), and applies ReLU while the block is in cache.

use std::cell::RefCell;

use candle_core::{CpuStorage, CustomOp1, CustomOp3, Layout, Module, Shape, Tensor};
use candle_nn::VarBuilder;
use rayon::prelude::*;

/// Padding and stride of a 3D convolution (the kernel comes from the weight).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Conv3dConfig {
    /// (t, h, w) zero padding before (and, unless `padding_after` is set, after).
    pub padding: (usize, usize, usize),
    /// (t, h, w) zero padding after, where it differs from `padding`
    /// (TensorFlow's "SAME", which I3D uses, pads one more after than before
    /// when the total is odd).
    pub padding_after: Option<(usize, usize, usize)>,
    /// (t, h, w) stride.
    pub stride: (usize, usize, usize),
}

impl Default for Conv3dConfig {
    /// Table 3.2: 3x3x3 kernels, stride 1, padding 1 ("same").
    fn default() -> Self {
        Conv3dConfig::padded((1, 1, 1))
    }
}

impl Conv3dConfig {
    /// Stride 1, the same zero padding on both sides of each axis.
    pub fn padded(padding: (usize, usize, usize)) -> Self {
        Conv3dConfig {
            padding,
            padding_after: None,
            stride: (1, 1, 1),
        }
    }

    /// TensorFlow's "SAME" padding for a `kernel` and `stride` on an input of
    /// `(t, h, w)`: output `ceil(n / s)`, total padding `max((out - 1) s + k - n, 0)`,
    /// `floor(total / 2)` before and the rest after.
    pub fn tf_same(
        kernel: (usize, usize, usize),
        stride: (usize, usize, usize),
        input: (usize, usize, usize),
    ) -> Self {
        let (bt, at) = tf_same_pad(kernel.0, stride.0, input.0);
        let (bh, ah) = tf_same_pad(kernel.1, stride.1, input.1);
        let (bw, aw) = tf_same_pad(kernel.2, stride.2, input.2);
        Conv3dConfig {
            padding: (bt, bh, bw),
            padding_after: Some((at, ah, aw)),
            stride,
        }
    }

    fn after(&self) -> (usize, usize, usize) {
        self.padding_after.unwrap_or(self.padding)
    }
}

/// (before, after) padding of TensorFlow's "SAME" for one axis.
pub fn tf_same_pad(k: usize, s: usize, n: usize) -> (usize, usize) {
    let out = n.div_ceil(s);
    let total = ((out.max(1) - 1) * s + k).saturating_sub(n);
    (total / 2, total - total / 2)
}

/// The (output, kernel tap) pairs of one axis whose input index falls inside
/// the input, of a convolution with kernel `k`, stride `s` and `before`
/// padding before an input of `n`, giving `out` outputs: the multiply-adds
/// a direct convolution does along that axis (taps on zero padding need
/// none; an im2col convolution multiplies them too).
pub fn in_bounds_taps(n: usize, k: usize, s: usize, before: usize, out: usize) -> usize {
    (0..out)
        .map(|o| {
            (0..k)
                .filter(|&j| (o * s + j).checked_sub(before).is_some_and(|i| i < n))
                .count()
        })
        .sum()
}

/// A 3D convolution layer: weight `[out, in, kt, kh, kw]` (PyTorch/c3d-pytorch layout), bias `[out]`.
#[derive(Debug, Clone)]
pub struct Conv3d {
    weight: Tensor,
    bias: Option<Tensor>,
    config: Conv3dConfig,
    /// oneDNN's training primitives per input shape, where the layer runs
    /// on them ([`Conv3d::on_onednn`]); else candle's im2col + gemm.
    onednn: Option<std::sync::Arc<crate::dnnl::TrainPlans>>,
}

impl Conv3d {
    pub fn new(weight: Tensor, bias: Option<Tensor>, config: Conv3dConfig) -> Self {
        Conv3d {
            weight,
            bias,
            config,
            onednn: None,
        }
    }

    /// Runs forward and backward on oneDNN's training primitives (f32;
    /// [`crate::dnnl::conv3d_train`]); an error where the build lacks oneDNN.
    pub fn on_onednn(mut self) -> crate::Result<Self> {
        crate::dnnl::require(Some(crate::spec::Precision::F32))?;
        self.onednn = Some(Default::default());
        Ok(self)
    }
    pub fn weight(&self) -> &Tensor {
        &self.weight
    }
    pub fn bias(&self) -> Option<&Tensor> {
        self.bias.as_ref()
    }
}

impl Module for Conv3d {
    /// `x`: `[batch, in, t, h, w]` -> `[batch, out, t', h', w']`.
    fn forward(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        self.forward_act(x, false)
    }
}

impl Conv3d {
    /// `relu(conv(x) + bias)`, fused where nothing tracks gradients.
    pub fn forward_relu(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        self.forward_act(x, true)
    }

    fn forward_act(&self, x: &Tensor, relu: bool) -> candle_core::Result<Tensor> {
        let o = self.weight.dim(0)?;
        let inference = self.onednn.is_none()
            && !x.track_op()
            && !self.weight.track_op()
            && !self.bias.as_ref().is_some_and(Tensor::track_op)
            && x.dtype() == candle_core::DType::F32
            && x.device().is_cpu();
        if inference {
            let bias = match &self.bias {
                Some(b) => b.clone(),
                None => Tensor::zeros(o, x.dtype(), x.device())?,
            };
            let op = FusedConv3d {
                im2col: self.im2col_op()?,
                relu,
                block_floats: FusedConv3d::BLOCK_FLOATS,
            };
            return x.contiguous()?.apply_op3_no_bwd(
                &self.weight.contiguous()?,
                &bias.contiguous()?,
                &op,
            );
        }
        let y = self.forward_tracked(x)?;
        if relu { y.relu() } else { Ok(y) }
    }

    fn im2col_op(&self) -> candle_core::Result<Im2Col3d> {
        let (_, _, kt, kh, kw) = self.weight.dims5()?;
        Ok(Im2Col3d {
            kernel: (kt, kh, kw),
            padding: self.config.padding,
            padding_after: self.config.after(),
            stride: self.config.stride,
        })
    }

    /// The autograd path: oneDNN's training primitives, or im2col + matmul.
    fn forward_tracked(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        let (b, _c, _t, _h, _w) = x.dims5()?;
        let (o, ci, kt, kh, kw) = self.weight.dims5()?;
        if let Some(plans) = &self.onednn {
            let bias = match &self.bias {
                Some(b) => b.clone(),
                None => Tensor::zeros(o, x.dtype(), x.device())?,
            };
            let c = &self.config;
            let t3 = |v: (usize, usize, usize)| [v.0, v.1, v.2];
            return crate::dnnl::conv3d_train(
                x,
                &self.weight,
                &bias,
                t3(c.stride),
                t3(c.padding),
                t3(c.after()),
                plans,
            );
        }
        let op = self.im2col_op()?;
        let (to, ho, wo) = op.out_dims(x.dims5()?);
        // A 1x1x1 convolution's im2col is the input itself: a plain GEMM.
        let col = if op.pointwise() {
            x.reshape((b, ci, to * ho * wo))?
        } else {
            x.contiguous()?.apply_op1(op)? // [b, ci*kt*kh*kw, t'*h'*w']
        };
        let wmat = self.weight.reshape((o, ci * kt * kh * kw))?;
        let y = wmat.broadcast_matmul(&col)?; // [b, o, t'*h'*w']
        let y = match &self.bias {
            Some(bias) => y.broadcast_add(&bias.reshape((1, o, 1))?)?,
            None => y,
        };
        y.reshape((b, o, to, ho, wo))
    }
}

/// Builds a Conv3d from `vb` (`weight`, `bias`), candle-nn style.
pub fn conv3d(
    in_channels: usize,
    out_channels: usize,
    kernel: (usize, usize, usize),
    config: Conv3dConfig,
    vb: VarBuilder,
) -> candle_core::Result<Conv3d> {
    let fan_in = in_channels * kernel.0 * kernel.1 * kernel.2;
    let bound = 1.0 / (fan_in as f64).sqrt();
    let init = candle_nn::Init::Uniform {
        lo: -bound,
        up: bound,
    };
    let weight = vb.get_with_hints(
        (out_channels, in_channels, kernel.0, kernel.1, kernel.2),
        "weight",
        init,
    )?;
    let bias = vb.get_with_hints(out_channels, "bias", init)?;
    Ok(Conv3d::new(weight, Some(bias), config))
}

/// im2col for 3D: `[b, c, t, h, w]` -> `[b, c*kt*kh*kw, t'*h'*w']`, rows
/// ordered (c, kt, kh, kw) to match the weight layout.
#[derive(Debug, Clone, Copy)]
pub struct Im2Col3d {
    pub kernel: (usize, usize, usize),
    /// Zero padding before each axis.
    pub padding: (usize, usize, usize),
    /// Zero padding after each axis.
    pub padding_after: (usize, usize, usize),
    pub stride: (usize, usize, usize),
}

impl Im2Col3d {
    /// A 1x1x1 kernel at stride 1 without padding: im2col is the identity.
    fn pointwise(&self) -> bool {
        self.kernel == (1, 1, 1)
            && self.stride == (1, 1, 1)
            && self.padding == (0, 0, 0)
            && self.padding_after == (0, 0, 0)
    }

    fn out_dims(
        &self,
        (_, _, t, h, w): (usize, usize, usize, usize, usize),
    ) -> (usize, usize, usize) {
        let (kt, kh, kw) = self.kernel;
        let (pt, ph, pw) = self.padding;
        let (qt, qh, qw) = self.padding_after;
        let (st, sh, sw) = self.stride;
        let out = |n: usize, k: usize, s: usize| match n.checked_sub(k) {
            Some(r) => r / s + 1,
            None => 0,
        };
        (
            out(t + pt + qt, kt, st),
            out(h + ph + qh, kh, sh),
            out(w + pw + qw, kw, sw),
        )
    }
}

/// Source index for output index `o` at kernel tap `k` with stride `s` and
/// padding `p`, if inside `n`.
#[inline]
fn src(o: usize, k: usize, s: usize, p: usize, n: usize) -> Option<usize> {
    (o * s + k).checked_sub(p).filter(|&i| i < n)
}

/// Range of output columns `ow` whose source `ow * s + kw - pw` lies in `0..w`.
#[inline]
fn valid_cols(wo: usize, w: usize, kw: usize, s: usize, pw: usize) -> (usize, usize) {
    let lo = pw.saturating_sub(kw).div_ceil(s);
    let hi = (w + pw).saturating_sub(kw).div_ceil(s).min(wo);
    (lo.min(hi), hi)
}

/// Visits the valid spans of one (batch, channel) slice's im2col block
/// `[kt*kh*kw, |ots|*h'*w']` for the output frames `ots`: `f(col, src, len)`
/// says columns `col..col+len` of the block read input elements `src,
/// src+sw, ..` (`len` of them, `sw` the width stride) of the slice. Columns
/// not visited read zero padding. im2col (whole or a few frames at a time)
/// and its adjoint col2im share this walk.
fn for_each_span(
    dims: (usize, usize, usize, usize, usize),
    op: &Im2Col3d,
    ots: std::ops::Range<usize>,
    mut f: impl FnMut(usize, usize, usize),
) {
    let (_b, _c, t, h, w) = dims;
    let (kt, kh, kw) = op.kernel;
    let (pt, ph, pw) = op.padding;
    let (st, sh, sw) = op.stride;
    let (_, ho, wo) = op.out_dims(dims);
    let n = ots.len() * ho * wo;
    for a in 0..kt {
        for bb in 0..kh {
            for cc in 0..kw {
                let row = ((a * kh + bb) * kw + cc) * n;
                let (lo, hi) = valid_cols(wo, w, cc, sw, pw);
                if hi <= lo {
                    continue;
                }
                for ot in ots.clone() {
                    for oh in 0..ho {
                        if let (Some(it), Some(ih)) =
                            (src(ot, a, st, pt, t), src(oh, bb, sh, ph, h))
                        {
                            f(
                                row + ((ot - ots.start) * ho + oh) * wo + lo,
                                (it * h + ih) * w + lo * sw + cc - pw,
                                hi - lo,
                            );
                        }
                    }
                }
            }
        }
    }
}

/// im2col of the output frames `ots` of every (batch, channel) slice of
/// `x`. Padding columns are left untouched: `out` must be zeroed, or
/// `zero` set to zero it here (in parallel, by channel).
fn im2col_f32(
    x: &[f32],
    dims: (usize, usize, usize, usize, usize),
    op: &Im2Col3d,
    ots: std::ops::Range<usize>,
    zero: bool,
    out: &mut [f32],
) {
    let (_b, _c, t, h, w) = dims;
    let (kt, kh, kw) = op.kernel;
    let (_, ho, wo) = op.out_dims(dims);
    let block = kt * kh * kw * ots.len() * ho * wo;
    let vol = t * h * w;
    let sw = op.stride.2;
    out.par_chunks_mut(block)
        .enumerate()
        .for_each(|(bc, chunk)| {
            let s = &x[bc * vol..(bc + 1) * vol];
            if zero {
                chunk.fill(0.0);
            }
            for_each_span(dims, op, ots.clone(), |col, src, len| {
                if sw == 1 {
                    chunk[col..col + len].copy_from_slice(&s[src..src + len])
                } else {
                    for (o, i) in chunk[col..col + len]
                        .iter_mut()
                        .zip(s[src..].iter().step_by(sw))
                    {
                        *o = *i;
                    }
                }
            });
        });
}

/// The adjoint of [`im2col_f32`]: scatter-adds columns back to the input
/// (`out` must be zeroed).
fn col2im_f32(
    col: &[f32],
    dims: (usize, usize, usize, usize, usize),
    op: &Im2Col3d,
    out: &mut [f32],
) {
    let (_b, _c, t, h, w) = dims;
    let (kt, kh, kw) = op.kernel;
    let (to, ho, wo) = op.out_dims(dims);
    let block = kt * kh * kw * to * ho * wo;
    let vol = t * h * w;
    let sw = op.stride.2;
    out.par_chunks_mut(vol).enumerate().for_each(|(bc, g)| {
        let chunk = &col[bc * block..(bc + 1) * block];
        for_each_span(dims, op, 0..to, |c, src, len| {
            for (gi, ci) in g[src..].iter_mut().step_by(sw).zip(&chunk[c..c + len]) {
                *gi += ci;
            }
        });
    });
}

pub(crate) fn contiguous_f32<'a>(
    storage: &'a CpuStorage,
    layout: &Layout,
    name: &str,
) -> candle_core::Result<&'a [f32]> {
    let data = match storage {
        CpuStorage::F32(v) => v.as_slice(),
        _ => candle_core::bail!("{name}: only f32 is supported"),
    };
    match layout.contiguous_offsets() {
        Some((a, b)) => Ok(&data[a..b]),
        None => candle_core::bail!("{name}: input must be contiguous"),
    }
}

impl CustomOp1 for Im2Col3d {
    fn name(&self) -> &'static str {
        "im2col3d"
    }

    fn cpu_fwd(
        &self,
        storage: &CpuStorage,
        layout: &Layout,
    ) -> candle_core::Result<(CpuStorage, Shape)> {
        let x = contiguous_f32(storage, layout, self.name())?;
        let dims = layout.shape().dims5()?;
        let (b, c, ..) = dims;
        let (to, ho, wo) = self.out_dims(dims);
        if to * ho * wo == 0 {
            candle_core::bail!(
                "im2col3d: input {dims:?} is smaller than the kernel {:?}",
                self.kernel
            );
        }
        let k = c * self.kernel.0 * self.kernel.1 * self.kernel.2;
        let mut out = vec![0f32; b * k * to * ho * wo];
        im2col_f32(x, dims, self, 0..to, false, &mut out);
        Ok((CpuStorage::F32(out), Shape::from((b, k, to * ho * wo))))
    }

    fn bwd(
        &self,
        arg: &Tensor,
        _res: &Tensor,
        grad_res: &Tensor,
    ) -> candle_core::Result<Option<Tensor>> {
        let op = Col2Im3d {
            im2col: *self,
            input_dims: arg.dims5()?,
        };
        Ok(Some(grad_res.contiguous()?.apply_op1_no_bwd(&op)?))
    }
}

/// Backward of [`Im2Col3d`].
#[derive(Debug, Clone, Copy)]
struct Col2Im3d {
    im2col: Im2Col3d,
    input_dims: (usize, usize, usize, usize, usize),
}

impl CustomOp1 for Col2Im3d {
    fn name(&self) -> &'static str {
        "col2im3d"
    }

    fn cpu_fwd(
        &self,
        storage: &CpuStorage,
        layout: &Layout,
    ) -> candle_core::Result<(CpuStorage, Shape)> {
        let col = contiguous_f32(storage, layout, self.name())?;
        let (b, c, t, h, w) = self.input_dims;
        let mut out = vec![0f32; b * c * t * h * w];
        col2im_f32(col, self.input_dims, &self.im2col, &mut out);
        Ok((CpuStorage::F32(out), Shape::from(self.input_dims)))
    }
}

/// Inference convolution `act(conv(x, weight) + bias)` on (x, weight,
/// bias), without backward (module doc): im2col a block of output frames at
/// a time into a reused per-thread buffer, `gemm` into the output that
/// holds the bias, ReLU while the block is in cache. Blocks depend on the
/// shapes alone, and `gemm` splits rows and columns (never the sum) between
/// threads, so the bits do not depend on the thread count.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FusedConv3d {
    im2col: Im2Col3d,
    relu: bool,
    /// Target size of one im2col block, in floats (at least one frame).
    block_floats: usize,
}

impl FusedConv3d {
    /// 4 Mi floats (16 MiB): conv2 of C3D (1728 rows x 3136 columns per
    /// frame) takes one frame a block, conv5 its whole output.
    const BLOCK_FLOATS: usize = 4 << 20;
}

thread_local! {
    /// The im2col block, reused across layers and calls on this thread.
    static IM2COL_BLOCK: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

impl CustomOp3 for FusedConv3d {
    fn name(&self) -> &'static str {
        "fused-conv3d"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
        s3: &CpuStorage,
        l3: &Layout,
    ) -> candle_core::Result<(CpuStorage, Shape)> {
        let x = contiguous_f32(s1, l1, self.name())?;
        let w = contiguous_f32(s2, l2, self.name())?;
        let bias = contiguous_f32(s3, l3, self.name())?;
        let dims = l1.shape().dims5()?;
        let (b, c, ..) = dims;
        let (o, wc, kt, kh, kw) = l2.shape().dims5()?;
        let op = &self.im2col;
        if wc != c || (kt, kh, kw) != op.kernel || bias.len() != o {
            candle_core::bail!(
                "fused-conv3d: input {dims:?}, weight {:?}, bias [{}] do not agree",
                l2.dims(),
                bias.len()
            );
        }
        let (to, ho, wo) = op.out_dims(dims);
        let n = to * ho * wo;
        if n == 0 {
            candle_core::bail!(
                "fused-conv3d: input {dims:?} is smaller than the kernel {:?}",
                op.kernel
            );
        }
        let k = c * kt * kh * kw;
        let vol = c * dims.2 * dims.3 * dims.4;
        // The output starts as the bias: gemm adds the products to it.
        let mut out = Vec::with_capacity(b * o * n);
        for _ in 0..b {
            for &v in bias {
                out.resize(out.len() + n, v);
            }
        }
        // The current rayon pool's threads (0), as im2col uses.
        let par = if rayon::current_num_threads() > 1 {
            gemm::Parallelism::Rayon(0)
        } else {
            gemm::Parallelism::None
        };
        let frame = ho * wo;
        let per_block = (self.block_floats / (k * frame).max(1)).clamp(1, to);
        IM2COL_BLOCK.with_borrow_mut(|col| {
            for bi in 0..b {
                let xb = &x[bi * vol..(bi + 1) * vol];
                let one = (1, c, dims.2, dims.3, dims.4);
                let mut t0 = 0;
                while t0 < to {
                    let ots = t0..(t0 + per_block).min(to);
                    let cols = ots.len() * frame;
                    // The right-hand side and its row stride: the input
                    // itself (the whole frame axis), or the im2col block.
                    let (rhs, rhs_rs) = if op.pointwise() {
                        (&xb[t0 * frame..], n)
                    } else {
                        // Grown to the largest block seen, never shrunk;
                        // im2col zeroes the part it fills.
                        if col.len() < k * cols {
                            col.resize(k * cols, 0.0);
                        }
                        im2col_f32(xb, one, op, ots.clone(), true, &mut col[..k * cols]);
                        (&col[..], cols)
                    };
                    let dst = &mut out[bi * o * n + t0 * frame..];
                    // SAFETY: dst holds o rows of n floats from the block's
                    // first column (row stride n, the block `cols` wide,
                    // cols <= n - t0 * frame); lhs is the [o, k] weight and
                    // rhs [k, cols] with row stride rhs_rs, both in bounds.
                    unsafe {
                        gemm::gemm(
                            o,
                            cols,
                            k,
                            dst.as_mut_ptr(),
                            1,
                            n as isize,
                            true,
                            w.as_ptr(),
                            1,
                            k as isize,
                            rhs.as_ptr(),
                            1,
                            rhs_rs as isize,
                            1.0,
                            1.0,
                            false,
                            false,
                            false,
                            par,
                        );
                    }
                    if self.relu {
                        for r in 0..o {
                            for v in &mut dst[r * n..r * n + cols] {
                                *v = v.max(0.0);
                            }
                        }
                    }
                    t0 = ots.end;
                }
            }
        });
        Ok((CpuStorage::F32(out), Shape::from((b, o, to, ho, wo))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{DType, Device, Var};

    fn seq(shape: &[usize], scale: f32) -> Tensor {
        let n: usize = shape.iter().product();
        let v: Vec<f32> = (0..n)
            .map(|i| ((i * 37 % 17) as f32 - 8.0) * scale)
            .collect();
        Tensor::from_vec(v, shape, &Device::Cpu).unwrap()
    }

    /// Direct (naive) 3D convolution, the definition: an independent check.
    fn naive(x: &Tensor, w: &Tensor, b: &Tensor, cfg: Conv3dConfig) -> Vec<f32> {
        let (bn, c, t, h, ww) = x.dims5().unwrap();
        let (o, _, kt, kh, kw) = w.dims5().unwrap();
        let xv = x.flatten_all().unwrap().to_vec1::<f32>().unwrap();
        let wv = w.flatten_all().unwrap().to_vec1::<f32>().unwrap();
        let bv = b.to_vec1::<f32>().unwrap();
        let (p, q, st) = (cfg.padding, cfg.after(), cfg.stride);
        let (to, ho, wo) = (
            (t + p.0 + q.0 - kt) / st.0 + 1,
            (h + p.1 + q.1 - kh) / st.1 + 1,
            (ww + p.2 + q.2 - kw) / st.2 + 1,
        );
        let mut out = vec![];
        for bi in 0..bn {
            for oc in 0..o {
                for ot in 0..to {
                    for oh in 0..ho {
                        for ow in 0..wo {
                            let mut s = bv[oc] as f64;
                            for ic in 0..c {
                                for a in 0..kt {
                                    for bb in 0..kh {
                                        for cc in 0..kw {
                                            let (it, ih, iw) =
                                                (ot * st.0 + a, oh * st.1 + bb, ow * st.2 + cc);
                                            if it < p.0 || ih < p.1 || iw < p.2 {
                                                continue;
                                            }
                                            let (it, ih, iw) = (it - p.0, ih - p.1, iw - p.2);
                                            if it >= t || ih >= h || iw >= ww {
                                                continue;
                                            }
                                            let xi = (((bi * c + ic) * t + it) * h + ih) * ww + iw;
                                            let wi = (((oc * c + ic) * kt + a) * kh + bb) * kw + cc;
                                            s += xv[xi] as f64 * wv[wi] as f64;
                                        }
                                    }
                                }
                            }
                            out.push(s as f32);
                        }
                    }
                }
            }
        }
        out
    }

    /// The fused inference op against the autograd path (im2col + matmul,
    /// taken because the weight is a Var) and the naive definition: with and
    /// without ReLU, whole and in blocks of one output frame, pointwise and
    /// strided TF-SAME kernels, batch 2.
    #[test]
    fn fused_inference_matches_the_autograd_path_and_the_definition() {
        for (cfg, shape, kernel) in [
            (Conv3dConfig::default(), [2, 3, 5, 6, 7], 3),
            (
                Conv3dConfig::tf_same((3, 3, 3), (2, 2, 2), (7, 9, 8)),
                [2, 2, 7, 9, 8],
                3,
            ),
            (Conv3dConfig::padded((0, 0, 0)), [2, 5, 4, 3, 6], 1),
        ] {
            let x = seq(&shape, 0.1);
            let w = seq(&[4, shape[1], kernel, kernel, kernel], 0.05);
            let b = seq(&[4], 0.3);
            let tracked = Conv3d::new(
                Var::from_tensor(&w).unwrap().as_tensor().clone(),
                Some(b.clone()),
                cfg,
            );
            let fused = Conv3d::new(w.clone(), Some(b.clone()), cfg);
            let want = naive(&x, &w, &b, cfg);
            for relu in [false, true] {
                let slow = if relu {
                    tracked.forward_relu(&x)
                } else {
                    tracked.forward(&x)
                }
                .unwrap();
                assert!(slow.track_op(), "the Var weight takes the autograd path");
                let slow = slow.flatten_all().unwrap().to_vec1::<f32>().unwrap();
                for block_floats in [1, FusedConv3d::BLOCK_FLOATS] {
                    let op = FusedConv3d {
                        im2col: fused.im2col_op().unwrap(),
                        relu,
                        block_floats,
                    };
                    let y = x.apply_op3_no_bwd(&w, &b, &op).unwrap();
                    assert_eq!(y.dims(), &tracked.forward(&x).unwrap().dims()[..]);
                    let got = y.flatten_all().unwrap().to_vec1::<f32>().unwrap();
                    for ((g, s), d) in got.iter().zip(&slow).zip(&want) {
                        let d = if relu { d.max(0.0) } else { *d };
                        assert!((g - s).abs() < 1e-5, "{cfg:?} relu {relu}: {g} vs {s}");
                        assert!((g - d).abs() < 1e-4, "{cfg:?} relu {relu}: {g} vs {d}");
                    }
                }
            }
            // forward_relu on plain tensors takes the fused op.
            let y = fused.forward_relu(&x).unwrap();
            assert!(!y.track_op());
            let v = y.flatten_all().unwrap().to_vec1::<f32>().unwrap();
            assert!(v.iter().all(|v| *v >= 0.0) && v.iter().any(|v| *v > 0.0));
        }
    }

    #[test]
    fn fused_inference_bits_do_not_depend_on_the_thread_count() {
        let x = seq(&[1, 8, 6, 20, 20], 0.01);
        let w = seq(&[32, 8, 3, 3, 3], 0.02);
        let b = seq(&[32], 0.1);
        let conv = Conv3d::new(w, Some(b), Conv3dConfig::default());
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| conv.forward_relu(&x).unwrap())
                .flatten_all()
                .unwrap()
                .to_vec1::<f32>()
                .unwrap()
        };
        let one = run(1);
        assert_eq!(one, run(2));
        assert_eq!(one, run(3));
    }

    #[test]
    fn hand_worked_all_ones() {
        // 1 channel, 3x3x3 input of ones, 3x3x3 kernel of ones, padding 1:
        // the centre output sees all 27 inputs, a corner sees 2x2x2 = 8.
        let x = Tensor::ones((1, 1, 3, 3, 3), DType::F32, &Device::Cpu).unwrap();
        let w = Tensor::ones((1, 1, 3, 3, 3), DType::F32, &Device::Cpu).unwrap();
        let conv = Conv3d::new(w, None, Conv3dConfig::default());
        let y = conv.forward(&x).unwrap();
        assert_eq!(y.dims(), &[1, 1, 3, 3, 3]);
        let v = y.flatten_all().unwrap().to_vec1::<f32>().unwrap();
        assert_eq!(v[13], 27.0);
        assert_eq!(v[0], 8.0);
        assert_eq!(v[1], 12.0); // an edge: 2x2x3
        assert_eq!(v[4], 18.0); // a face centre: 2x3x3
    }

    #[test]
    fn matches_the_naive_definition() {
        let strided = |p, q, s| Conv3dConfig {
            padding: p,
            padding_after: Some(q),
            stride: s,
        };
        for (p, shape) in [
            (Conv3dConfig::padded((1, 1, 1)), [2, 3, 4, 5, 6]),
            (Conv3dConfig::padded((0, 1, 2)), [1, 2, 3, 4, 4]),
            (Conv3dConfig::padded((0, 0, 0)), [1, 1, 3, 3, 3]),
            // I3D's stem: stride 2 everywhere, TF "SAME" (one more after).
            (strided((1, 1, 0), (1, 2, 1), (2, 2, 2)), [1, 2, 5, 7, 6]),
            (strided((0, 2, 1), (1, 0, 2), (1, 3, 2)), [2, 1, 4, 9, 8]),
            (
                Conv3dConfig::tf_same((3, 3, 3), (2, 2, 2), (6, 7, 9)),
                [1, 2, 6, 7, 9],
            ),
        ] {
            let x = seq(&shape, 0.1);
            let w = seq(&[4, shape[1], 3, 3, 3], 0.05);
            let b = seq(&[4], 0.3);
            let conv = Conv3d::new(w.clone(), Some(b.clone()), p);
            let got = conv
                .forward(&x)
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1::<f32>()
                .unwrap();
            let want = naive(&x, &w, &b, p);
            assert_eq!(got.len(), want.len(), "{p:?}");
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-4, "{g} vs {w} (padding {p:?})");
            }
        }
    }

    /// Expected values from PyTorch-equivalent numpy (scipy.signal.correlate
    /// is a cross-correlation, as conv3d is):
    ///
    /// ```python
    /// import numpy as np; from scipy.signal import correlate
    /// x = np.arange(2*4*4*4).reshape(2,4,4,4).astype(np.float64) / 10
    /// w = (np.arange(2*3*3*3).reshape(2,3,3,3) % 5 - 2).astype(np.float64)
    /// y = sum(correlate(np.pad(x[c], 1), w[c], mode="valid") for c in range(2)) + 0.5
    /// print(y[0,0,0], y[1,2,3], y[3,3,3], y.sum())
    /// ```
    #[test]
    fn matches_scipy_correlate() {
        let x: Vec<f32> = (0..128).map(|i| i as f32 / 10.0).collect();
        let x = Tensor::from_vec(x, (1, 2, 4, 4, 4), &Device::Cpu).unwrap();
        let w: Vec<f32> = (0..54).map(|i| (i % 5) as f32 - 2.0).collect();
        let w = Tensor::from_vec(w, (1, 2, 3, 3, 3), &Device::Cpu).unwrap();
        let b = Tensor::new(&[0.5f32], &Device::Cpu).unwrap();
        let y = Conv3d::new(w, Some(b), Conv3dConfig::default())
            .forward(&x)
            .unwrap();
        let y = y.reshape((4, 4, 4)).unwrap();
        let at = |t: usize, h: usize, w: usize| {
            y.get(t)
                .unwrap()
                .get(h)
                .unwrap()
                .get(w)
                .unwrap()
                .to_scalar::<f32>()
                .unwrap()
        };
        let total = y.sum_all().unwrap().to_scalar::<f32>().unwrap();
        let want = SCIPY;
        for (g, w) in [at(0, 0, 0), at(1, 2, 3), at(3, 3, 3), total]
            .iter()
            .zip(want)
        {
            assert!((g - w).abs() < 1e-3 * w.abs().max(1.0), "{g} vs {w}");
        }
    }
    const SCIPY: [f32; 4] = [5.5, 0.4, -26.9, 123.0];

    #[test]
    fn tf_same_padding_hand_worked() {
        // TF: out = ceil(n / s), total = (out - 1) s + k - n, floor half before.
        assert_eq!(tf_same_pad(7, 2, 224), (2, 3)); // 111*2+7-224 = 5
        assert_eq!(tf_same_pad(7, 2, 16), (2, 3)); // 7*2+7-16 = 5
        assert_eq!(tf_same_pad(3, 2, 112), (0, 1)); // 55*2+3-112 = 1
        assert_eq!(tf_same_pad(3, 1, 28), (1, 1));
        assert_eq!(tf_same_pad(1, 1, 28), (0, 0));
        assert_eq!(tf_same_pad(2, 2, 14), (0, 0));
        assert_eq!(tf_same_pad(2, 2, 3), (0, 1));
    }

    /// Central finite differences of a scalar loss against autograd through
    /// im2col/col2im, for the input, the weight and the bias.
    #[test]
    fn gradient_check() {
        let x = Var::from_tensor(&seq(&[1, 2, 3, 4, 3], 0.1)).unwrap();
        let w = Var::from_tensor(&seq(&[3, 2, 3, 3, 3], 0.07)).unwrap();
        let b = Var::from_tensor(&seq(&[3], 0.2)).unwrap();
        let probe = seq(&[1, 3, 3, 4, 3], 0.01);
        let loss = |x: &Tensor, w: &Tensor, b: &Tensor| -> Tensor {
            let y = Conv3d::new(w.clone(), Some(b.clone()), Conv3dConfig::default())
                .forward(x)
                .unwrap();
            // a non-linear scalar so every gradient entry matters
            (y.sqr().unwrap() * &probe).unwrap().sum_all().unwrap()
        };
        let grads = loss(x.as_tensor(), w.as_tensor(), b.as_tensor())
            .backward()
            .unwrap();
        let eps = 1e-2f64;
        for (var, which) in [(&x, 0), (&w, 1), (&b, 2)] {
            let g = grads
                .get(var.as_tensor())
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1::<f32>()
                .unwrap();
            let base = var
                .as_tensor()
                .flatten_all()
                .unwrap()
                .to_vec1::<f32>()
                .unwrap();
            for i in (0..base.len()).step_by(base.len().div_ceil(12)) {
                let f = |d: f64| {
                    let mut v = base.clone();
                    v[i] += d as f32;
                    let t = Tensor::from_vec(v, var.as_tensor().dims(), &Device::Cpu).unwrap();
                    let l = match which {
                        0 => loss(&t, w.as_tensor(), b.as_tensor()),
                        1 => loss(x.as_tensor(), &t, b.as_tensor()),
                        _ => loss(x.as_tensor(), w.as_tensor(), &t),
                    };
                    l.to_scalar::<f32>().unwrap() as f64
                };
                let num = (f(eps) - f(-eps)) / (2.0 * eps);
                let ana = g[i] as f64;
                assert!(
                    (num - ana).abs() < 2e-3 * num.abs().max(1.0),
                    "param {which} idx {i}: numeric {num} vs autograd {ana}"
                );
            }
        }
    }
}
