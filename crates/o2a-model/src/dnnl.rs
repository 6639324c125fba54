//! oneDNN convolutions (Debian's libdnnl 2.6.3) through the C shim in
//! `dnnl/shim.cpp`: a safe handle per convolution shape, weights reordered
//! once into the layout the library picks, activations channels-last
//! (NDHWC) f32, computing in f32 or bf16 (AMX tiles where the CPU has them).
//! Without libdnnl-dev at build time [`available`] is false and
//! [`DnnlConv::new`] says so; callers then use candle.

use candle_core::{Device, Tensor};
pub use o2a_core::config::Precision;

/// One convolution: fixed input dims, weights and bias, optional ReLU.
pub struct DnnlConv {
    #[cfg(o2a_dnnl)]
    ptr: std::ptr::NonNull<ffi::Conv>,
    /// `[n, c, d, h, w]` of the input.
    pub src_dims: [usize; 5],
    /// `[n, oc, d, h, w]` of the output.
    pub dst_dims: [usize; 5],
}

/// Whether this build has the oneDNN backend.
pub fn available() -> bool {
    cfg!(o2a_dnnl)
}

/// `precision` when this build can honour it (`None`, candle, always can).
pub fn require(precision: Option<Precision>) -> crate::Result<Option<Precision>> {
    if precision.is_some() && !available() {
        return Err(crate::ModelError::Config(
            "extractor.backend: onednn, but this build has no oneDNN (install libdnnl-dev: `make setup`, then rebuild)".into(),
        ));
    }
    Ok(precision)
}

/// A network's backend: oneDNN at a precision (`Some`) or candle, and its
/// oneDNN primitives per input shape.
#[derive(Debug)]
pub struct Backend<P> {
    pub onednn: Option<Precision>,
    pub plans: std::sync::Arc<PlanCache<P>>,
}

impl<P> Clone for Backend<P> {
    fn clone(&self) -> Self {
        Backend {
            onednn: self.onednn,
            plans: self.plans.clone(),
        }
    }
}

impl<P> Default for Backend<P> {
    /// oneDNN f32 where this build has it, else candle.
    fn default() -> Self {
        Backend {
            onednn: available().then_some(Precision::F32),
            plans: Default::default(),
        }
    }
}

impl<P> Backend<P> {
    /// oneDNN at `precision` (`Some`) or candle (`None`), with fresh
    /// primitives; an error where this build has no oneDNN.
    pub fn with(precision: Option<Precision>) -> crate::Result<Self> {
        Ok(Backend {
            onednn: require(precision)?,
            plans: Default::default(),
        })
    }
}

/// oneDNN primitives of a network, built once per input shape `[n, c, t, h, w]`.
#[derive(Debug)]
pub struct PlanCache<P>(std::sync::Mutex<std::collections::HashMap<[usize; 5], std::sync::Arc<P>>>);

impl<P> Default for PlanCache<P> {
    fn default() -> Self {
        PlanCache(Default::default())
    }
}

impl<P> PlanCache<P> {
    /// The plan for `dims`, built by `build` on first use.
    pub fn get_or_build(
        &self,
        dims: [usize; 5],
        build: impl FnOnce() -> candle_core::Result<P>,
    ) -> candle_core::Result<std::sync::Arc<P>> {
        let mut plans = self
            .0
            .lock()
            .map_err(|_| candle_core::Error::Msg("oneDNN plan cache poisoned".into()))?;
        if let Some(p) = plans.get(&dims) {
            return Ok(p.clone());
        }
        let p = std::sync::Arc::new(build()?);
        plans.insert(dims, p.clone());
        Ok(p)
    }
}

/// Shape and options of a convolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ConvShape {
    pub src: [usize; 5],
    pub out_channels: usize,
    pub kernel: [usize; 3],
    pub stride: [usize; 3],
    pub pad_before: [usize; 3],
    pub pad_after: [usize; 3],
    pub act: Activation,
    /// 1, or the channel count for a depthwise convolution.
    pub groups: usize,
    pub precision: Precision,
}

/// The activation fused after a convolution's bias.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Activation {
    None,
    Relu,
    /// min(max(x, 0), 6) (MobileNet / EfficientNet-Lite).
    Relu6,
}

impl ConvShape {
    pub fn dst(&self) -> [usize; 5] {
        let mut d = [self.src[0], self.out_channels, 0, 0, 0];
        for i in 0..3 {
            let span = (self.src[2 + i] + self.pad_before[i] + self.pad_after[i])
                .saturating_sub(self.kernel[i]);
            d[2 + i] = span / self.stride[i].max(1) + 1;
        }
        d
    }
}

#[cfg(o2a_dnnl)]
mod ffi {
    use std::os::raw::{c_char, c_int};

    #[repr(C)]
    pub struct Conv {
        _private: [u8; 0],
    }

    #[repr(C)]
    pub struct Pool {
        _private: [u8; 0],
    }

    unsafe extern "C" {
        pub fn o2a_dnnl_conv_create(
            src_dims: *const i64,
            oc: i64,
            kernel: *const i64,
            stride: *const i64,
            pad_l: *const i64,
            pad_r: *const i64,
            w: *const f32,
            b: *const f32,
            act: c_int,
            groups: i64,
            bf16: c_int,
            err: *mut c_char,
            errlen: usize,
        ) -> *mut Conv;
        pub fn o2a_dnnl_conv_exec(
            c: *mut Conv,
            src: *const f32,
            dst: *mut f32,
            err: *mut c_char,
            errlen: usize,
        ) -> c_int;
        pub fn o2a_dnnl_conv_impl(c: *const Conv) -> *const c_char;
        pub fn o2a_dnnl_conv_destroy(c: *mut Conv);
        pub fn o2a_dnnl_pool_create(
            src_dims: *const i64,
            kernel: *const i64,
            stride: *const i64,
            pad_l: *const i64,
            pad_r: *const i64,
            err: *mut c_char,
            errlen: usize,
        ) -> *mut Pool;
        pub fn o2a_dnnl_pool_exec(
            p: *mut Pool,
            src: *const f32,
            dst: *mut f32,
            err: *mut c_char,
            errlen: usize,
        ) -> c_int;
        pub fn o2a_dnnl_pool_destroy(p: *mut Pool);
    }
}

/// The buffers hold exactly the elements of the primitive's dims.
fn check_buffers(
    what: &str,
    src_dims: [usize; 5],
    dst_dims: [usize; 5],
    src: &[f32],
    dst: &[f32],
) -> Result<(), String> {
    if src.len() != src_dims.iter().product::<usize>()
        || dst.len() != dst_dims.iter().product::<usize>()
    {
        return Err(format!(
            "oneDNN {what}: buffers of {} and {} for {src_dims:?} -> {dst_dims:?}",
            src.len(),
            dst.len()
        ));
    }
    Ok(())
}

/// Runs a shim call that reports failure as non-zero with a message in the
/// buffer it is given.
#[cfg(o2a_dnnl)]
fn with_err(
    f: impl FnOnce(*mut std::os::raw::c_char, usize) -> std::os::raw::c_int,
) -> Result<(), String> {
    let mut err = vec![0u8; 512];
    let rc = f(err.as_mut_ptr().cast(), err.len());
    if rc == 0 { Ok(()) } else { Err(message(&err)) }
}

#[cfg(o2a_dnnl)]
fn message(buf: &[u8]) -> String {
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    String::from_utf8_lossy(&buf[..end]).into_owned()
}

impl DnnlConv {
    /// `weights` `[oc, ic, kd, kh, kw]` (PyTorch layout), `bias` `[oc]`.
    pub fn new(shape: ConvShape, weights: &[f32], bias: &[f32]) -> Result<Self, String> {
        let ic = shape.src[1] / shape.groups.max(1);
        let want = shape.out_channels * ic * shape.kernel.iter().product::<usize>();
        if weights.len() != want || bias.len() != shape.out_channels {
            return Err(format!(
                "oneDNN conv: {} weights and {} biases for {want} and {}",
                weights.len(),
                bias.len(),
                shape.out_channels
            ));
        }
        #[cfg(o2a_dnnl)]
        {
            let i = |v: &[usize]| v.iter().map(|&x| x as i64).collect::<Vec<i64>>();
            let mut err = vec![0u8; 512];
            // SAFETY: every pointer refers to a live buffer of the length the
            // shim reads (5 dims, 3 per kernel/stride/pads, the checked
            // weights and bias); the shim copies what it keeps.
            let ptr = unsafe {
                ffi::o2a_dnnl_conv_create(
                    i(&shape.src).as_ptr(),
                    shape.out_channels as i64,
                    i(&shape.kernel).as_ptr(),
                    i(&shape.stride).as_ptr(),
                    i(&shape.pad_before).as_ptr(),
                    i(&shape.pad_after).as_ptr(),
                    weights.as_ptr(),
                    bias.as_ptr(),
                    match shape.act {
                        Activation::None => 0,
                        Activation::Relu => 1,
                        Activation::Relu6 => 2,
                    },
                    shape.groups as i64,
                    (shape.precision == Precision::Bf16) as i32,
                    err.as_mut_ptr().cast(),
                    err.len(),
                )
            };
            match std::ptr::NonNull::new(ptr) {
                Some(ptr) => Ok(DnnlConv {
                    ptr,
                    src_dims: shape.src,
                    dst_dims: shape.dst(),
                }),
                None => Err(format!("oneDNN conv {shape:?}: {}", message(&err))),
            }
        }
        #[cfg(not(o2a_dnnl))]
        {
            let _ = shape;
            Err("this build has no oneDNN backend (install libdnnl-dev: `make setup`)".into())
        }
    }

    /// [`DnnlConv::new`] from candle tensors (weight `[oc, ic/groups, ...]`;
    /// no bias: zeros), as the networks hold them.
    pub fn from_tensors(
        shape: ConvShape,
        weight: &Tensor,
        bias: Option<&Tensor>,
    ) -> candle_core::Result<Self> {
        let w = weight.flatten_all()?.to_vec1::<f32>()?;
        let b = match bias {
            Some(b) => b.to_vec1::<f32>()?,
            None => vec![0.0; shape.out_channels],
        };
        DnnlConv::new(shape, &w, &b).map_err(candle_core::Error::Msg)
    }

    /// Runs on `src` (f32 NDHWC, `src_dims`) into `dst` (f32 NDHWC, `dst_dims`).
    pub fn run(&self, src: &[f32], dst: &mut [f32]) -> Result<(), String> {
        check_buffers("conv", self.src_dims, self.dst_dims, src, dst)?;
        #[cfg(o2a_dnnl)]
        {
            // SAFETY: the handle is live (owned by self); src and dst hold
            // exactly the elements of the dims the primitive was created for.
            with_err(|err, len| unsafe {
                ffi::o2a_dnnl_conv_exec(self.ptr.as_ptr(), src.as_ptr(), dst.as_mut_ptr(), err, len)
            })
        }
        #[cfg(not(o2a_dnnl))]
        {
            Err("this build has no oneDNN backend".into())
        }
    }

    /// The implementation oneDNN chose (e.g. `brgconv:avx512_core_amx_bf16`).
    pub fn implementation(&self) -> String {
        #[cfg(o2a_dnnl)]
        {
            // SAFETY: the handle is live; the shim returns a NUL-terminated
            // string owned by the handle, copied here.
            unsafe {
                std::ffi::CStr::from_ptr(ffi::o2a_dnnl_conv_impl(self.ptr.as_ptr()))
                    .to_string_lossy()
                    .into_owned()
            }
        }
        #[cfg(not(o2a_dnnl))]
        {
            String::new()
        }
    }
}

#[cfg(o2a_dnnl)]
impl Drop for DnnlConv {
    fn drop(&mut self) {
        // SAFETY: created by o2a_dnnl_conv_create, destroyed once here.
        unsafe { ffi::o2a_dnnl_conv_destroy(self.ptr.as_ptr()) }
    }
}

// SAFETY: the shim serialises executions of one primitive with a mutex and
// oneDNN primitives and memories may be used from any thread.
unsafe impl Send for DnnlConv {}
unsafe impl Sync for DnnlConv {}

impl std::fmt::Debug for DnnlConv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DnnlConv")
            .field("src_dims", &self.src_dims)
            .field("dst_dims", &self.dst_dims)
            .finish()
    }
}

/// Max pooling on f32 NDHWC with explicit padding, where padded cells never
/// win (TensorFlow's "SAME" with [`crate::conv3d::tf_same_pad`]).
pub struct DnnlMaxPool {
    #[cfg(o2a_dnnl)]
    ptr: std::ptr::NonNull<ffi::Pool>,
    pub src_dims: [usize; 5],
    pub dst_dims: [usize; 5],
}

impl DnnlMaxPool {
    pub fn new(
        src: [usize; 5],
        kernel: [usize; 3],
        stride: [usize; 3],
        pad_before: [usize; 3],
        pad_after: [usize; 3],
    ) -> Result<Self, String> {
        let shape = ConvShape {
            src,
            out_channels: src[1],
            kernel,
            stride,
            pad_before,
            pad_after,
            act: Activation::None,
            groups: 1,
            precision: Precision::F32,
        };
        #[cfg(o2a_dnnl)]
        {
            let i = |v: &[usize]| v.iter().map(|&x| x as i64).collect::<Vec<i64>>();
            let mut err = vec![0u8; 512];
            // SAFETY: each pointer refers to a live array of the length the
            // shim reads (5 dims, 3 per window/stride/pads).
            let ptr = unsafe {
                ffi::o2a_dnnl_pool_create(
                    i(&src).as_ptr(),
                    i(&kernel).as_ptr(),
                    i(&stride).as_ptr(),
                    i(&pad_before).as_ptr(),
                    i(&pad_after).as_ptr(),
                    err.as_mut_ptr().cast(),
                    err.len(),
                )
            };
            match std::ptr::NonNull::new(ptr) {
                Some(ptr) => Ok(DnnlMaxPool {
                    ptr,
                    src_dims: src,
                    dst_dims: shape.dst(),
                }),
                None => Err(format!("oneDNN max pool {shape:?}: {}", message(&err))),
            }
        }
        #[cfg(not(o2a_dnnl))]
        {
            let _ = shape;
            Err("this build has no oneDNN backend (install libdnnl-dev: `make setup`)".into())
        }
    }

    /// Runs on `src` (f32 NDHWC, `src_dims`) into `dst` (f32 NDHWC, `dst_dims`).
    pub fn run(&self, src: &[f32], dst: &mut [f32]) -> Result<(), String> {
        check_buffers("max pool", self.src_dims, self.dst_dims, src, dst)?;
        #[cfg(o2a_dnnl)]
        {
            // SAFETY: the handle is live; the buffers hold exactly the
            // elements of the dims the primitive was created for.
            with_err(|err, len| unsafe {
                ffi::o2a_dnnl_pool_exec(self.ptr.as_ptr(), src.as_ptr(), dst.as_mut_ptr(), err, len)
            })
        }
        #[cfg(not(o2a_dnnl))]
        {
            Err("this build has no oneDNN backend".into())
        }
    }
}

#[cfg(o2a_dnnl)]
impl Drop for DnnlMaxPool {
    fn drop(&mut self) {
        // SAFETY: created by o2a_dnnl_pool_create, destroyed once here.
        unsafe { ffi::o2a_dnnl_pool_destroy(self.ptr.as_ptr()) }
    }
}

// SAFETY: as for DnnlConv: the shim serialises executions per primitive.
unsafe impl Send for DnnlMaxPool {}
unsafe impl Sync for DnnlMaxPool {}

impl std::fmt::Debug for DnnlMaxPool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DnnlMaxPool")
            .field("src_dims", &self.src_dims)
            .field("dst_dims", &self.dst_dims)
            .finish()
    }
}

/// An NDHWC activation and its `[n, c, t, h, w]` dims, as the networks'
/// oneDNN paths pass them between primitives.
pub struct Act {
    pub v: Vec<f32>,
    pub d: [usize; 5],
}

impl Act {
    /// From an NCDHW tensor (the one reorder at a network's input).
    pub fn from_tensor(x: &Tensor) -> candle_core::Result<Act> {
        let (n, c, t, h, w) = x.dims5()?;
        let d = [n, c, t, h, w];
        Ok(Act {
            v: to_ndhwc(&x.flatten_all()?.to_vec1::<f32>()?, d),
            d,
        })
    }

    /// Back to an NCDHW tensor.
    pub fn to_tensor(&self, device: &Device) -> candle_core::Result<Tensor> {
        let [n, c, t, h, w] = self.d;
        let vol = t * h * w;
        let mut nc = vec![0f32; self.v.len()];
        for b in 0..n {
            for p in 0..vol {
                for ch in 0..c {
                    nc[(b * c + ch) * vol + p] = self.v[(b * vol + p) * c + ch];
                }
            }
        }
        Tensor::from_vec(nc, (n, c, t, h, w), device)
    }

    /// This activation through a convolution.
    pub fn conv(&self, conv: &DnnlConv) -> candle_core::Result<Act> {
        let mut v = vec![0f32; conv.dst_dims.iter().product()];
        conv.run(&self.v, &mut v).map_err(candle_core::Error::Msg)?;
        Ok(Act {
            v,
            d: conv.dst_dims,
        })
    }

    /// This activation through a max pool.
    pub fn pool(&self, p: &DnnlMaxPool) -> candle_core::Result<Act> {
        let mut v = vec![0f32; p.dst_dims.iter().product()];
        p.run(&self.v, &mut v).map_err(candle_core::Error::Msg)?;
        Ok(Act { v, d: p.dst_dims })
    }

    /// Channels `from..from + len` as their own contiguous activation.
    pub fn channels(&self, from: usize, len: usize) -> Act {
        let c = self.d[1];
        let mut v = Vec::with_capacity(self.v.len() / c * len);
        for px in self.v.chunks_exact(c) {
            v.extend_from_slice(&px[from..from + len]);
        }
        Act {
            v,
            d: [self.d[0], len, self.d[2], self.d[3], self.d[4]],
        }
    }

    /// The mean over time and space per channel: `[n, c]`.
    pub fn mean(&self, device: &Device) -> candle_core::Result<Tensor> {
        let [n, c, t, h, w] = self.d;
        let vol = t * h * w;
        let mut out = vec![0f32; n * c];
        for b in 0..n {
            let mut acc = vec![0f64; c];
            for px in self.v[b * vol * c..(b + 1) * vol * c].chunks_exact(c) {
                for (a, v) in acc.iter_mut().zip(px) {
                    *a += *v as f64;
                }
            }
            for (o, a) in out[b * c..(b + 1) * c].iter_mut().zip(&acc) {
                *o = (*a / vol as f64) as f32;
            }
        }
        Tensor::from_vec(out, (n, c), device)
    }
}

/// Concatenates NDHWC activations along the channels.
pub fn concat(parts: &[&Act]) -> Act {
    let c: usize = parts.iter().map(|p| p.d[1]).sum();
    let px = parts[0].v.len() / parts[0].d[1];
    let mut v = Vec::with_capacity(px * c);
    for i in 0..px {
        for p in parts {
            let pc = p.d[1];
            v.extend_from_slice(&p.v[i * pc..(i + 1) * pc]);
        }
    }
    let mut d = parts[0].d;
    d[1] = c;
    Act { v, d }
}

/// `[n, c, d, h, w]` (NCDHW) -> NDHWC.
pub fn to_ndhwc(x: &[f32], [n, c, d, h, w]: [usize; 5]) -> Vec<f32> {
    let vol = d * h * w;
    let mut out = vec![0f32; x.len()];
    for b in 0..n {
        let (src, dst) = (
            &x[b * c * vol..(b + 1) * c * vol],
            &mut out[b * c * vol..(b + 1) * c * vol],
        );
        for ch in 0..c {
            for p in 0..vol {
                dst[p * c + ch] = src[ch * vol + p];
            }
        }
    }
    out
}

#[cfg(all(test, o2a_dnnl))]
mod tests;
