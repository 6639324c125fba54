//! Training convolutions on oneDNN: forward (training), backward-data and
//! backward-weights primitives of one 3D convolution shape, on candle's
//! NCDHW f32 tensors, as a candle op with its backward pass
//! ([`conv3d_train`]). The pre-training chooses it with `pretrain.backend:
//! onednn`; candle's im2col path (`crate::conv3d`) stays the default, since
//! the committed weights were trained on it and another summation order
//! gives other bits.

use std::sync::Arc;

use candle_core::{CpuStorage, CustomOp2, CustomOp3, Layout, Shape, Tensor};

use super::PlanCache;
use crate::conv3d::contiguous_f32;

#[cfg(o2a_dnnl)]
mod ffi {
    use std::os::raw::{c_char, c_int};

    #[repr(C)]
    pub struct TrainConv {
        _private: [u8; 0],
    }

    unsafe extern "C" {
        pub fn o2a_dnnl_conv_train_create(
            src_dims: *const i64,
            oc: i64,
            kernel: *const i64,
            stride: *const i64,
            pad_l: *const i64,
            pad_r: *const i64,
            err: *mut c_char,
            errlen: usize,
        ) -> *mut TrainConv;
        pub fn o2a_dnnl_conv_train_forward(
            c: *mut TrainConv,
            src: *const f32,
            wei: *const f32,
            bias: *const f32,
            dst: *mut f32,
            err: *mut c_char,
            errlen: usize,
        ) -> c_int;
        pub fn o2a_dnnl_conv_train_backward_data(
            c: *mut TrainConv,
            diff_dst: *const f32,
            wei: *const f32,
            diff_src: *mut f32,
            err: *mut c_char,
            errlen: usize,
        ) -> c_int;
        pub fn o2a_dnnl_conv_train_backward_weights(
            c: *mut TrainConv,
            src: *const f32,
            diff_dst: *const f32,
            diff_wei: *mut f32,
            diff_bias: *mut f32,
            err: *mut c_char,
            errlen: usize,
        ) -> c_int;
        pub fn o2a_dnnl_conv_train_impl(c: *const TrainConv) -> *const c_char;
        pub fn o2a_dnnl_set_threads(n: c_int);
        pub fn o2a_dnnl_conv_train_destroy(c: *mut TrainConv);
    }
}

/// Sets the calling thread's OpenMP thread count, as `OMP_NUM_THREADS` would,
/// for the oneDNN primitives it runs from then on (the training primitives
/// run on a fixed count whatever it is). Neither kind's bits depend on it
/// (tests check both). A no-op without oneDNN.
pub fn set_omp_threads(n: usize) {
    #[cfg(o2a_dnnl)]
    // SAFETY: sets an OpenMP setting of the calling thread; no memory is touched.
    unsafe {
        ffi::o2a_dnnl_set_threads(n.max(1) as std::os::raw::c_int)
    }
    #[cfg(not(o2a_dnnl))]
    let _ = n;
}

/// The geometry of one training convolution: input `[n, c, d, h, w]`,
/// weight `[oc, c, kd, kh, kw]`, stride and padding per axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TrainShape {
    pub src: [usize; 5],
    pub weight: [usize; 5],
    pub stride: [usize; 3],
    pub pad_before: [usize; 3],
    pub pad_after: [usize; 3],
}

impl TrainShape {
    /// `[n, oc, d', h', w']` of the output.
    pub fn dst(&self) -> [usize; 5] {
        let w = self.weight;
        super::conv_dst(
            self.src,
            w[0],
            [w[2], w[3], w[4]],
            self.stride,
            self.pad_before,
            self.pad_after,
        )
    }

    fn weight_len(&self) -> usize {
        self.weight.iter().product()
    }
}

/// One convolution shape's three training primitives.
pub struct DnnlTrainConv {
    #[cfg(o2a_dnnl)]
    ptr: std::ptr::NonNull<ffi::TrainConv>,
    pub shape: TrainShape,
    pub src_dims: [usize; 5],
    pub dst_dims: [usize; 5],
}

/// Checks `data` holds `want` elements.
fn check(what: &str, data: &[f32], want: usize) -> Result<(), String> {
    if data.len() == want {
        Ok(())
    } else {
        Err(format!(
            "oneDNN training conv {what}: {} elements, expected {want}",
            data.len()
        ))
    }
}

impl DnnlTrainConv {
    pub fn new(shape: TrainShape) -> Result<Self, String> {
        if shape.src[1] != shape.weight[1] {
            return Err(format!(
                "oneDNN training conv: input has {} channels, the weight {}",
                shape.src[1], shape.weight[1]
            ));
        }
        #[cfg(o2a_dnnl)]
        {
            let i = super::dims64;
            // SAFETY: each pointer refers to a live array of the length the
            // shim reads (5 dims, 3 per kernel/stride/pads).
            let ptr = super::create(("training conv", shape), |err, len| unsafe {
                ffi::o2a_dnnl_conv_train_create(
                    i(&shape.src).as_ptr(),
                    shape.weight[0] as i64,
                    i(&shape.weight[2..]).as_ptr(),
                    i(&shape.stride).as_ptr(),
                    i(&shape.pad_before).as_ptr(),
                    i(&shape.pad_after).as_ptr(),
                    err,
                    len,
                )
            })?;
            Ok(DnnlTrainConv {
                ptr,
                shape,
                src_dims: shape.src,
                dst_dims: shape.dst(),
            })
        }
        #[cfg(not(o2a_dnnl))]
        {
            Err(super::NO_DNNL.into())
        }
    }

    fn src_len(&self) -> usize {
        self.src_dims.iter().product()
    }

    fn dst_len(&self) -> usize {
        self.dst_dims.iter().product()
    }

    /// `conv(src, weight) + bias`, NCDHW.
    pub fn forward(&self, src: &[f32], weight: &[f32], bias: &[f32]) -> Result<Vec<f32>, String> {
        check("input", src, self.src_len())?;
        check("weight", weight, self.shape.weight_len())?;
        check("bias", bias, self.shape.weight[0])?;
        let mut dst = vec![0f32; self.dst_len()];
        #[cfg(o2a_dnnl)]
        // SAFETY: the handle is live and every slice has the length of the
        // shape it was created for (checked above).
        super::with_err(|err, len| unsafe {
            ffi::o2a_dnnl_conv_train_forward(
                self.ptr.as_ptr(),
                src.as_ptr(),
                weight.as_ptr(),
                bias.as_ptr(),
                dst.as_mut_ptr(),
                err,
                len,
            )
        })?;
        Ok(dst)
    }

    /// The input's gradient for the output's gradient `diff_dst`.
    pub fn backward_data(&self, diff_dst: &[f32], weight: &[f32]) -> Result<Vec<f32>, String> {
        check("output gradient", diff_dst, self.dst_len())?;
        check("weight", weight, self.shape.weight_len())?;
        let mut diff_src = vec![0f32; self.src_len()];
        #[cfg(o2a_dnnl)]
        // SAFETY: as in `forward`.
        super::with_err(|err, len| unsafe {
            ffi::o2a_dnnl_conv_train_backward_data(
                self.ptr.as_ptr(),
                diff_dst.as_ptr(),
                weight.as_ptr(),
                diff_src.as_mut_ptr(),
                err,
                len,
            )
        })?;
        Ok(diff_src)
    }

    /// The weight's and the bias's gradients, in one vector (weight first).
    pub fn backward_weights(&self, src: &[f32], diff_dst: &[f32]) -> Result<Vec<f32>, String> {
        check("input", src, self.src_len())?;
        check("output gradient", diff_dst, self.dst_len())?;
        let wl = self.shape.weight_len();
        let mut out = vec![0f32; wl + self.shape.weight[0]];
        #[cfg(o2a_dnnl)]
        {
            let (dw, db) = out.split_at_mut(wl);
            // SAFETY: as in `forward`; dw and db have the weight's and the
            // bias's lengths.
            super::with_err(|err, len| unsafe {
                ffi::o2a_dnnl_conv_train_backward_weights(
                    self.ptr.as_ptr(),
                    src.as_ptr(),
                    diff_dst.as_ptr(),
                    dw.as_mut_ptr(),
                    db.as_mut_ptr(),
                    err,
                    len,
                )
            })?;
        }
        Ok(out)
    }

    /// The implementations oneDNN chose: forward / backward-data / backward-weights.
    pub fn implementation(&self) -> String {
        #[cfg(o2a_dnnl)]
        {
            // SAFETY: the handle is live; the shim returns a NUL-terminated
            // string owned by the handle.
            unsafe { super::owned_str(ffi::o2a_dnnl_conv_train_impl(self.ptr.as_ptr())) }
        }
        #[cfg(not(o2a_dnnl))]
        {
            String::new()
        }
    }
}

handle!(DnnlTrainConv, o2a_dnnl_conv_train_destroy);

/// The training primitives of one layer, per input shape.
pub type TrainPlans = PlanCache<DnnlTrainConv>;

fn msg(e: String) -> candle_core::Error {
    candle_core::Error::Msg(e)
}

/// `conv3d(x, weight) + bias` on oneDNN, differentiable in all three:
/// `x` `[n, c, d, h, w]`, `weight` `[oc, c, kd, kh, kw]`, `bias` `[oc]`.
/// `plans` caches the primitives per input shape (build it once per layer).
pub fn conv3d_train(
    x: &Tensor,
    weight: &Tensor,
    bias: &Tensor,
    stride: [usize; 3],
    pad_before: [usize; 3],
    pad_after: [usize; 3],
    plans: &Arc<TrainPlans>,
) -> candle_core::Result<Tensor> {
    let (n, c, d, h, w) = x.dims5()?;
    let wd = weight.dims5()?;
    let shape = TrainShape {
        src: [n, c, d, h, w],
        weight: [wd.0, wd.1, wd.2, wd.3, wd.4],
        stride,
        pad_before,
        pad_after,
    };
    let conv = plans.get_or_build(shape.src, || DnnlTrainConv::new(shape).map_err(msg))?;
    if conv.shape != shape {
        candle_core::bail!(
            "oneDNN training conv: one layer's plans serve one weight shape and geometry"
        )
    }
    let x = x.contiguous()?;
    let weight = weight.contiguous()?;
    let bias = bias.contiguous()?;
    x.apply_op3(&weight, &bias, Forward(conv))
}

/// The forward op; its backward runs the two [`Backward`] passes.
struct Forward(Arc<DnnlTrainConv>);

impl CustomOp3 for Forward {
    fn name(&self) -> &'static str {
        "onednn-conv3d-train"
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
        let y = self
            .0
            .forward(
                contiguous_f32(s1, l1, "oneDNN training conv: input")?,
                contiguous_f32(s2, l2, "oneDNN training conv: weight")?,
                contiguous_f32(s3, l3, "oneDNN training conv: bias")?,
            )
            .map_err(msg)?;
        Ok((CpuStorage::F32(y), Shape::from(self.0.dst_dims.to_vec())))
    }

    fn bwd(
        &self,
        x: &Tensor,
        weight: &Tensor,
        _bias: &Tensor,
        _res: &Tensor,
        grad: &Tensor,
    ) -> candle_core::Result<(Option<Tensor>, Option<Tensor>, Option<Tensor>)> {
        let grad = grad.contiguous()?;
        let dx = grad.apply_op2_no_bwd(weight, &Backward(self.0.clone(), Pass::Data))?;
        let dwb = x.apply_op2_no_bwd(&grad, &Backward(self.0.clone(), Pass::Weights))?;
        let wl = self.0.shape.weight_len();
        let dw = dwb
            .narrow(0, 0, wl)?
            .reshape(self.0.shape.weight.to_vec())?;
        let db = dwb.narrow(0, wl, self.0.shape.weight[0])?;
        Ok((Some(dx), Some(dw), Some(db)))
    }
}

/// Which backward pass a [`Backward`] op runs.
#[derive(Clone, Copy)]
enum Pass {
    /// `(diff_dst, weight) -> diff_src`.
    Data,
    /// `(src, diff_dst) -> [diff_weight.., diff_bias..]`.
    Weights,
}

/// One backward pass of a training convolution, as a candle op.
struct Backward(Arc<DnnlTrainConv>, Pass);

impl CustomOp2 for Backward {
    fn name(&self) -> &'static str {
        match self.1 {
            Pass::Data => "onednn-conv3d-backward-data",
            Pass::Weights => "onednn-conv3d-backward-weights",
        }
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> candle_core::Result<(CpuStorage, Shape)> {
        let c = &self.0;
        let (out, shape) = match self.1 {
            Pass::Data => (
                c.backward_data(
                    contiguous_f32(s1, l1, "oneDNN backward data: output gradient")?,
                    contiguous_f32(s2, l2, "oneDNN backward data: weight")?,
                ),
                Shape::from(c.src_dims.to_vec()),
            ),
            Pass::Weights => (
                c.backward_weights(
                    contiguous_f32(s1, l1, "oneDNN backward weights: input")?,
                    contiguous_f32(s2, l2, "oneDNN backward weights: output gradient")?,
                ),
                Shape::from(c.shape.weight_len() + c.shape.weight[0]),
            ),
        };
        Ok((CpuStorage::F32(out.map_err(msg)?), shape))
    }
}
