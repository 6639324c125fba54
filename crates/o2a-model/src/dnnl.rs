//! oneDNN primitives (Debian's libdnnl 2.6.3) through the C shim in
//! `dnnl/shim.cpp`: a safe handle per convolution, pool, reorder and concat
//! shape, weights reordered once into the layout the library picks,
//! activations channels-last (NDHWC), computing in f32 or bf16 (AMX tiles
//! where the CPU has them). Activations between primitives are f32 or, where
//! a network keeps them so ([`Dt::Bf16`]), bf16 from the input's one reorder
//! to the taps: no conversion between layers. Without libdnnl-dev at build
//! time [`available`] is false and the constructors say so; callers then use
//! candle.

use std::os::raw::c_void;

pub use crate::spec::Precision;
use candle_core::{Device, Tensor};

/// The element type of activations between primitives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dt {
    F32,
    Bf16,
}

impl Dt {
    /// bf16 activations for bf16 compute, else f32.
    pub fn of(precision: Precision) -> Dt {
        match precision {
            Precision::F32 => Dt::F32,
            Precision::Bf16 => Dt::Bf16,
        }
    }

    #[cfg(o2a_dnnl)]
    fn flag(self) -> i32 {
        (self == Dt::Bf16) as i32
    }
}

/// The elements of an activation.
#[derive(Debug, Clone)]
pub enum Data {
    F32(Vec<f32>),
    /// bf16 bit patterns (the upper half of an f32).
    Bf16(Vec<u16>),
}

impl Data {
    pub fn dt(&self) -> Dt {
        match self {
            Data::F32(_) => Dt::F32,
            Data::Bf16(_) => Dt::Bf16,
        }
    }

    pub fn len(&self) -> usize {
        match self {
            Data::F32(v) => v.len(),
            Data::Bf16(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The elements as f32 (bf16 widened exactly).
    pub fn to_f32(&self) -> Vec<f32> {
        match self {
            Data::F32(v) => v.clone(),
            Data::Bf16(v) => v.iter().map(|&b| bf16_to_f32(b)).collect(),
        }
    }

    #[cfg(o2a_dnnl)]
    fn ptr(&self) -> *const c_void {
        match self {
            Data::F32(v) => v.as_ptr().cast(),
            Data::Bf16(v) => v.as_ptr().cast(),
        }
    }

    /// `len` elements of `dt` written by `write`, which must write every one
    /// of them (a oneDNN primitive writes its whole dense destination): the
    /// buffer is not zeroed first, since at a clip's sizes zeroing costs as
    /// much as the copy primitives themselves. It comes from [`buffers`],
    /// where dropped activations go, so a forward reuses the pages the last
    /// one touched.
    #[cfg(o2a_dnnl)]
    fn produce(
        dt: Dt,
        len: usize,
        write: impl FnOnce(*mut c_void) -> Result<(), String>,
    ) -> Result<Data, String> {
        let mut d = buffers::take(dt, len);
        write(d.ptr().cast_mut())?;
        // SAFETY: `write` succeeded, so all `len` elements within the
        // capacity are initialised (the contract above).
        unsafe {
            match &mut d {
                Data::F32(v) => v.set_len(len),
                Data::Bf16(v) => v.set_len(len),
            }
        }
        Ok(d)
    }

    /// The f32 elements of `x` (contiguous or not), copied into a buffer
    /// from [`buffers`]: a clip's input is 10 MB at 16x224x224, whose fresh
    /// pages would fault as the activations' did.
    fn copy_of(x: &Tensor) -> candle_core::Result<Data> {
        let x = x.to_dtype(candle_core::DType::F32)?.contiguous()?;
        let (storage, layout) = x.storage_and_layout();
        let candle_core::Storage::Cpu(cpu) = &*storage else {
            candle_core::bail!("oneDNN reads CPU tensors only");
        };
        let Some((start, end)) = layout.contiguous_offsets() else {
            candle_core::bail!("a contiguous tensor without contiguous offsets");
        };
        let src = &cpu.as_slice::<f32>()?[start..end];
        let mut d = buffers::take(Dt::F32, src.len());
        if let Data::F32(v) = &mut d {
            v.extend_from_slice(src);
        }
        Ok(d)
    }

    /// `len` zeros of `dt` (from [`buffers`], zeroed).
    #[cfg(o2a_dnnl)]
    fn zeros(dt: Dt, len: usize) -> Data {
        let mut d = buffers::take(dt, len);
        match &mut d {
            Data::F32(v) => v.resize(len, 0.0),
            Data::Bf16(v) => v.resize(len, 0),
        }
        d
    }

    /// The f32 elements, taken out (`Data` returns its buffer when dropped,
    /// so its elements cannot be moved out by a pattern).
    pub fn take_f32(mut self) -> Option<Vec<f32>> {
        match &mut self {
            Data::F32(v) => Some(std::mem::take(v)),
            Data::Bf16(_) => None,
        }
    }

    /// The bf16 bit patterns, taken out (as [`Data::take_f32`]).
    pub fn take_bf16(mut self) -> Option<Vec<u16>> {
        match &mut self {
            Data::Bf16(v) => Some(std::mem::take(v)),
            Data::F32(_) => None,
        }
    }
}

impl Drop for Data {
    /// The buffer goes back to [`buffers`] for the next activation.
    fn drop(&mut self) {
        buffers::give(self);
    }
}

/// Activation buffers kept between forwards. A fresh buffer's pages fault
/// on first touch, and the kernel zeroes each one: on these 2-core VMs 100 MB
/// of first touches take about 65 ms, and a C3D paper-profile clip touches
/// about 100 MB of activations (an I3D clip more), about a tenth of its
/// forward. Buffers dropped go here, up to [`buffers::KEEP`] bytes, and each
/// new activation takes the smallest one that holds it: the same writes
/// into pages already mapped, so the same bits. The standard allocator
/// hands such sizes back to the system on free (mmap), so it cannot keep
/// them itself.
mod buffers {
    use super::{Data, Dt};
    use std::sync::Mutex;

    /// Bytes kept at most (beyond that, dropped buffers are freed).
    pub const KEEP: usize = 1 << 30;

    struct Kept {
        f32: Vec<Vec<f32>>,
        bf16: Vec<Vec<u16>>,
        bytes: usize,
    }

    static KEPT: Mutex<Kept> = Mutex::new(Kept {
        f32: Vec::new(),
        bf16: Vec::new(),
        bytes: 0,
    });

    /// The smallest kept buffer of at least `len`, and at most 4x it (a
    /// small activation does not pin a large buffer), else none.
    fn best<T>(kept: &mut Vec<Vec<T>>, len: usize) -> Option<Vec<T>> {
        let i = kept
            .iter()
            .enumerate()
            .filter(|(_, v)| v.capacity() >= len && v.capacity() <= len.saturating_mul(4))
            .min_by_key(|(_, v)| v.capacity())?
            .0;
        Some(kept.swap_remove(i))
    }

    /// An empty buffer of `dt` with room for `len` elements.
    pub(super) fn take(dt: Dt, len: usize) -> Data {
        let mut k = KEPT.lock().unwrap_or_else(|e| e.into_inner());
        match dt {
            Dt::F32 => {
                let v = best(&mut k.f32, len);
                if let Some(v) = &v {
                    k.bytes -= v.capacity() * 4;
                }
                Data::F32(v.unwrap_or_else(|| Vec::with_capacity(len)))
            }
            Dt::Bf16 => {
                let v = best(&mut k.bf16, len);
                if let Some(v) = &v {
                    k.bytes -= v.capacity() * 2;
                }
                Data::Bf16(v.unwrap_or_else(|| Vec::with_capacity(len)))
            }
        }
    }

    /// Keeps `d`'s buffer, emptied, if it fits under [`KEEP`].
    pub(super) fn give(d: &mut Data) {
        let bytes = match d {
            Data::F32(v) => v.capacity() * 4,
            Data::Bf16(v) => v.capacity() * 2,
        };
        if bytes == 0 {
            return;
        }
        let mut k = KEPT.lock().unwrap_or_else(|e| e.into_inner());
        if k.bytes + bytes > KEEP {
            return;
        }
        k.bytes += bytes;
        match d {
            Data::F32(v) => {
                let mut v = std::mem::take(v);
                v.clear();
                k.f32.push(v);
            }
            Data::Bf16(v) => {
                let mut v = std::mem::take(v);
                v.clear();
                k.bf16.push(v);
            }
        }
    }
}

/// bf16 bits to f32 (exact).
pub fn bf16_to_f32(b: u16) -> f32 {
    f32::from_bits((b as u32) << 16)
}

/// f32 to bf16 bits, rounding to nearest even (as oneDNN does).
pub fn f32_to_bf16(x: f32) -> u16 {
    let b = x.to_bits();
    if x.is_nan() {
        return ((b >> 16) | 0x40) as u16;
    }
    let round = 0x7fff + ((b >> 16) & 1);
    ((b + round) >> 16) as u16
}

/// One convolution: fixed input dims, weights and bias, optional ReLU.
pub struct DnnlConv {
    #[cfg(o2a_dnnl)]
    ptr: std::ptr::NonNull<ffi::Conv>,
    /// `[n, c, d, h, w]` of the input.
    pub src_dims: [usize; 5],
    /// `[n, oc, d, h, w]` of the output.
    pub dst_dims: [usize; 5],
    /// The element type of its input and output.
    pub io: Dt,
}

/// Whether this build has the oneDNN backend.
pub fn available() -> bool {
    cfg!(o2a_dnnl)
}

/// Whether [`cap_isa_at_avx2`] capped this process's kernels (or why it could not).
static CAPPED: std::sync::OnceLock<Result<bool, String>> = std::sync::OnceLock::new();

/// The environment variables through which oneDNN itself takes a cap on its
/// kernels' ISA; where one is set, [`cap_isa_at_avx2`] leaves the choice to it.
pub const ISA_ENV: [&str; 2] = ["ONEDNN_MAX_CPU_ISA", "DNNL_MAX_CPU_ISA"];

/// Caps oneDNN's kernels at AVX2 (with FMA) for the rest of the process, so
/// f32 results come out the same, to the byte, on every x86-64 CPU with
/// AVX2: on an AVX-512 CPU oneDNN otherwise picks avx512_core kernels,
/// whose other summation order moves the last bits of every action vector,
/// and DDPG turns those into other learning outcomes. Measured with
/// `o2a run experiments/sim_reach_I.yaml` on an AVX-512 AMD EPYC (family 26
/// model 2): every file byte-identical to the committed run of the AVX2 Zen 3
/// with the cap (and gemm without its AVX-512 kernels, Cargo.toml), the
/// rows of every network-rewarded method moved without it.
///
/// Call it before any oneDNN primitive exists (the binary does, first
/// thing, for every command but `bench` and bf16 experiments: bf16 kernels
/// need AVX-512). Returns whether the cap was set: not where this build has
/// no oneDNN, or where one of [`ISA_ENV`] is set (oneDNN then follows it).
/// Calling it again is a no-op that returns the first answer.
pub fn cap_isa_at_avx2() -> crate::Result<bool> {
    CAPPED
        .get_or_init(|| {
            if !available() || ISA_ENV.iter().any(|v| std::env::var_os(v).is_some()) {
                return Ok(false);
            }
            cap_isa_ffi().map(|()| true)
        })
        .clone()
        .map_err(crate::ModelError::Config)
}

#[cfg(o2a_dnnl)]
fn cap_isa_ffi() -> Result<(), String> {
    let mut err = vec![0u8; 512];
    // SAFETY: the buffer outlives the call, which writes at most its length
    // (NUL-terminated) into it.
    let rc = unsafe { ffi::o2a_dnnl_cap_isa_avx2(err.as_mut_ptr().cast(), err.len()) };
    if rc == 0 {
        return Ok(());
    }
    Err(format!(
        "capping oneDNN's kernels at AVX2: {} (the cap must come before the first oneDNN primitive)",
        message(&err)
    ))
}

#[cfg(not(o2a_dnnl))]
fn cap_isa_ffi() -> Result<(), String> {
    Ok(())
}

/// What a bf16 network on a CPU without bf16 kernels is told.
pub const BF16_UNSUPPORTED: &str = "extractor.precision: bf16, but oneDNN 2.6 has no bf16 kernels on this CPU (they need AVX-512, avx512_core, and run fast on AMX); set `precision: f32` (the default)";

/// Whether oneDNN can run bf16 convolutions on this CPU: oneDNN 2.6 has bf16
/// kernels only from AVX-512 (avx512_core) up, so an AVX2 machine has none.
/// Probed once, by creating a small bf16 convolution.
pub fn bf16_supported() -> bool {
    static SUPPORTED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *SUPPORTED.get_or_init(|| {
        let shape = ConvShape {
            src: [1, 16, 2, 4, 4],
            out_channels: 16,
            kernel: [1, 1, 1],
            stride: [1, 1, 1],
            pad_before: [0; 3],
            pad_after: [0; 3],
            act: Activation::None,
            groups: 1,
            precision: Precision::Bf16,
            io: Dt::Bf16,
        };
        available() && DnnlConv::new(shape, &[0.0; 256], &[0.0; 16]).is_ok()
    })
}

/// `precision` when this build and CPU can honour it (`None`, candle, always can).
pub fn require(precision: Option<Precision>) -> crate::Result<Option<Precision>> {
    if precision.is_some() && !available() {
        return Err(crate::ModelError::Config(
            "extractor.backend: onednn, but this build has no oneDNN (install libdnnl-dev: `make setup`, then rebuild)".into(),
        ));
    }
    if precision == Some(Precision::Bf16) && !bf16_supported() {
        if matches!(CAPPED.get(), Some(Ok(true))) {
            return Err(crate::ModelError::Config(
                "extractor.precision: bf16, but this process capped oneDNN's kernels at AVX2 (reproducible f32 results), and bf16 kernels need AVX-512: `o2a run` leaves an experiment whose extractor is bf16 uncapped; elsewhere set ONEDNN_MAX_CPU_ISA=ALL to lift the cap".into(),
            ));
        }
        return Err(crate::ModelError::Config(BF16_UNSUPPORTED.into()));
    }
    Ok(precision)
}

/// Runs a network's oneDNN layers on a batch `[n, ...]` clip by clip, through
/// the primitives of one clip's shape, and stacks what `f` gives for each
/// clip (its outputs in a fixed order, each `[1, ...]`) along the batch axis.
///
/// Why not one batch primitive: with two threads, oneDNN 2.6 gained nothing
/// from running 8 clips in one call: 0.96-1.08x a single clip's time per
/// clip, six rows of eight above 1 (`python3 scripts/bench_table.py DIR
/// batch` on `results/bench` and `results/bench/5ceb0e6-repeat`, AVX2 EPYC;
/// f32 0.89-1.02x in `results/bench/sapphire-rapids`). One clip's conv1 output (C3D,
/// 64x16x112x112 f32, 51 MB) is already far past the caches, so a batch only
/// multiplies the working set. The bits are a batch primitive's: each clip's
/// pool5 and mixed_5c were the same floats either way (tests
/// `a_batch_on_onednn_gives_each_clip_the_bits_it_gets_alone`). Layers after
/// the trunk (fc6, the logits) still see the whole batch.
pub fn clip_by_clip<F>(x: &Tensor, mut f: F) -> candle_core::Result<Vec<Tensor>>
where
    F: FnMut(&Tensor) -> candle_core::Result<Vec<Tensor>>,
{
    let n = x.dim(0)?;
    if n == 1 {
        return f(x);
    }
    let mut per_clip = Vec::with_capacity(n);
    for i in 0..n {
        per_clip.push(f(&x.narrow(0, i, 1)?)?);
    }
    let outputs = per_clip.first().map_or(0, Vec::len);
    (0..outputs)
        .map(|k| {
            let parts: Vec<&Tensor> = per_clip.iter().map(|clip| &clip[k]).collect();
            Tensor::cat(&parts, 0)
        })
        .collect()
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
    /// The type of the input and output activations (bf16 only with bf16
    /// compute; f32 activations with bf16 compute convert the input on
    /// each run).
    pub io: Dt,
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
        conv_dst(
            self.src,
            self.out_channels,
            self.kernel,
            self.stride,
            self.pad_before,
            self.pad_after,
        )
    }
}

/// `[n, out_channels, d', h', w']` of a convolution (or pool) of `src`.
fn conv_dst(
    src: [usize; 5],
    out_channels: usize,
    kernel: [usize; 3],
    stride: [usize; 3],
    pad_before: [usize; 3],
    pad_after: [usize; 3],
) -> [usize; 5] {
    let mut d = [src[0], out_channels, 0, 0, 0];
    for i in 0..3 {
        let span = (src[2 + i] + pad_before[i] + pad_after[i]).saturating_sub(kernel[i]);
        d[2 + i] = span / stride[i].max(1) + 1;
    }
    d
}

#[cfg(o2a_dnnl)]
mod ffi {
    use std::os::raw::{c_char, c_int, c_void};

    macro_rules! opaque {
        ($($name:ident),*) => {$(
            #[repr(C)]
            pub struct $name {
                _private: [u8; 0],
            }
        )*};
    }
    opaque!(Conv, Pool, Reorder, Concat);

    unsafe extern "C" {
        pub fn o2a_dnnl_cap_isa_avx2(err: *mut c_char, errlen: usize) -> c_int;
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
            act_bf16: c_int,
            err: *mut c_char,
            errlen: usize,
        ) -> *mut Conv;
        pub fn o2a_dnnl_conv_exec(
            c: *mut Conv,
            src: *const c_void,
            dst: *mut c_void,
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
            bf16: c_int,
            err: *mut c_char,
            errlen: usize,
        ) -> *mut Pool;
        pub fn o2a_dnnl_pool_exec(
            p: *mut Pool,
            src: *const c_void,
            dst: *mut c_void,
            err: *mut c_char,
            errlen: usize,
        ) -> c_int;
        pub fn o2a_dnnl_pool_destroy(p: *mut Pool);
        pub fn o2a_dnnl_reorder_create(
            ndims: c_int,
            dims: *const i64,
            src_strides: *const i64,
            src_bf16: c_int,
            dst_strides: *const i64,
            dst_bf16: c_int,
            err: *mut c_char,
            errlen: usize,
        ) -> *mut Reorder;
        pub fn o2a_dnnl_reorder_exec(
            r: *mut Reorder,
            src: *const c_void,
            dst: *mut c_void,
            err: *mut c_char,
            errlen: usize,
        ) -> c_int;
        pub fn o2a_dnnl_reorder_destroy(r: *mut Reorder);
        pub fn o2a_dnnl_concat_create(
            n: i64,
            dims: *const i64,
            bf16: c_int,
            err: *mut c_char,
            errlen: usize,
        ) -> *mut Concat;
        pub fn o2a_dnnl_concat_exec(
            c: *mut Concat,
            srcs: *const *const c_void,
            dst: *mut c_void,
            err: *mut c_char,
            errlen: usize,
        ) -> c_int;
        pub fn o2a_dnnl_concat_destroy(c: *mut Concat);
    }
}

#[cfg(not(o2a_dnnl))]
const NO_DNNL: &str = "this build has no oneDNN backend (install libdnnl-dev: `make setup`)";

/// `data` holds exactly `dims`' elements of type `dt`.
fn check_data(what: &str, dims: [usize; 5], dt: Dt, data: &Data) -> Result<(), String> {
    let want = dims.iter().product::<usize>();
    if data.len() != want || data.dt() != dt {
        return Err(format!(
            "oneDNN {what}: {} {:?} elements for {dims:?} of {dt:?}",
            data.len(),
            data.dt()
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

/// Runs a shim constructor that reports failure as null with a message.
#[cfg(o2a_dnnl)]
fn create<T>(
    what: impl std::fmt::Debug,
    f: impl FnOnce(*mut std::os::raw::c_char, usize) -> *mut T,
) -> Result<std::ptr::NonNull<T>, String> {
    let mut err = vec![0u8; 512];
    let ptr = f(err.as_mut_ptr().cast(), err.len());
    std::ptr::NonNull::new(ptr).ok_or_else(|| format!("oneDNN {what:?}: {}", message(&err)))
}

/// A copy of the shim's NUL-terminated string at `p`.
///
/// # Safety
/// `p` points to a NUL-terminated string that lives for the call.
#[cfg(o2a_dnnl)]
unsafe fn owned_str(p: *const std::os::raw::c_char) -> String {
    // SAFETY: the caller's contract.
    unsafe { std::ffi::CStr::from_ptr(p) }
        .to_string_lossy()
        .into_owned()
}

#[cfg(o2a_dnnl)]
fn message(buf: &[u8]) -> String {
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    String::from_utf8_lossy(&buf[..end]).into_owned()
}

#[cfg(o2a_dnnl)]
fn dims64(v: &[usize]) -> Vec<i64> {
    v.iter().map(|&x| x as i64).collect()
}

/// A network's weight and bias tensors as the flat f32 arrays the
/// convolutions take (no bias: zeros).
fn weights_of(
    shape: &ConvShape,
    weight: &Tensor,
    bias: Option<&Tensor>,
) -> candle_core::Result<(Vec<f32>, Vec<f32>)> {
    let w = weight.flatten_all()?.to_vec1::<f32>()?;
    let b = match bias {
        Some(b) => b.to_vec1::<f32>()?,
        None => vec![0.0; shape.out_channels],
    };
    Ok((w, b))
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
        if shape.io == Dt::Bf16 && shape.precision == Precision::F32 {
            return Err("oneDNN conv: bf16 activations need bf16 compute".into());
        }
        #[cfg(o2a_dnnl)]
        {
            let i = dims64;
            // SAFETY: every pointer refers to a live buffer of the length the
            // shim reads (5 dims, 3 per kernel/stride/pads, the checked
            // weights and bias); the shim copies what it keeps.
            let ptr = create(shape, |err, len| unsafe {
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
                    shape.io.flag(),
                    err,
                    len,
                )
            })?;
            Ok(DnnlConv {
                ptr,
                src_dims: shape.src,
                dst_dims: shape.dst(),
                io: shape.io,
            })
        }
        #[cfg(not(o2a_dnnl))]
        {
            let _ = shape;
            Err(NO_DNNL.into())
        }
    }

    /// [`DnnlConv::new`] from candle tensors (weight `[oc, ic/groups, ...]`;
    /// no bias: zeros), as the networks hold them.
    pub fn from_tensors(
        shape: ConvShape,
        weight: &Tensor,
        bias: Option<&Tensor>,
    ) -> candle_core::Result<Self> {
        let (w, b) = weights_of(&shape, weight, bias)?;
        DnnlConv::new(shape, &w, &b).map_err(candle_core::Error::Msg)
    }

    /// The output of this convolution on `src` (NDHWC of `src_dims`, of type `io`).
    pub fn apply(&self, src: &Data) -> Result<Data, String> {
        check_data("conv", self.src_dims, self.io, src)?;
        #[cfg(o2a_dnnl)]
        {
            Data::produce(self.io, self.dst_dims.iter().product(), |dst| {
                // SAFETY: the handle is live (owned by self); src holds exactly
                // the elements of the dims and type the primitive was created
                // for, dst has room for its whole output.
                with_err(|err, len| unsafe {
                    ffi::o2a_dnnl_conv_exec(self.ptr.as_ptr(), src.ptr(), dst, err, len)
                })
            })
        }
        #[cfg(not(o2a_dnnl))]
        {
            Err(NO_DNNL.into())
        }
    }

    /// The implementation oneDNN chose (e.g. `brgconv:avx512_core_amx_bf16`).
    pub fn implementation(&self) -> String {
        #[cfg(o2a_dnnl)]
        {
            // SAFETY: the handle is live; the shim returns a NUL-terminated
            // string owned by the handle.
            unsafe { owned_str(ffi::o2a_dnnl_conv_impl(self.ptr.as_ptr())) }
        }
        #[cfg(not(o2a_dnnl))]
        {
            String::new()
        }
    }
}

/// Drop, Send, Sync and Debug of a shim handle: destroyed once by its
/// `destroy`; Send and Sync because the shim serialises executions of one
/// primitive with a mutex and oneDNN primitives and memories may be used from
/// any thread.
macro_rules! handle {
    ($t:ty, $destroy:ident) => {
        #[cfg(o2a_dnnl)]
        impl Drop for $t {
            fn drop(&mut self) {
                // SAFETY: created by the shim's create, destroyed once here.
                unsafe { ffi::$destroy(self.ptr.as_ptr()) }
            }
        }
        // SAFETY: see the macro's doc.
        unsafe impl Send for $t {}
        unsafe impl Sync for $t {}
        impl std::fmt::Debug for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct(stringify!($t))
                    .field("src_dims", &self.src_dims)
                    .field("dst_dims", &self.dst_dims)
                    .finish()
            }
        }
    };
}

handle!(DnnlConv, o2a_dnnl_conv_destroy);
handle!(DnnlMaxPool, o2a_dnnl_pool_destroy);
handle!(DnnlReorder, o2a_dnnl_reorder_destroy);
handle!(DnnlConcat, o2a_dnnl_concat_destroy);

/// Max pooling on NDHWC with explicit padding, where padded cells never
/// win (TensorFlow's "SAME" with [`crate::conv3d::tf_same_pad`]).
pub struct DnnlMaxPool {
    #[cfg(o2a_dnnl)]
    ptr: std::ptr::NonNull<ffi::Pool>,
    pub src_dims: [usize; 5],
    pub dst_dims: [usize; 5],
    pub dt: Dt,
}

impl DnnlMaxPool {
    pub fn new(
        src: [usize; 5],
        kernel: [usize; 3],
        stride: [usize; 3],
        pad_before: [usize; 3],
        pad_after: [usize; 3],
        dt: Dt,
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
            io: Dt::F32,
        };
        #[cfg(o2a_dnnl)]
        {
            let i = dims64;
            // SAFETY: each pointer refers to a live array of the length the
            // shim reads (5 dims, 3 per window/stride/pads).
            let ptr = create(("max pool", shape), |err, len| unsafe {
                ffi::o2a_dnnl_pool_create(
                    i(&src).as_ptr(),
                    i(&kernel).as_ptr(),
                    i(&stride).as_ptr(),
                    i(&pad_before).as_ptr(),
                    i(&pad_after).as_ptr(),
                    dt.flag(),
                    err,
                    len,
                )
            })?;
            Ok(DnnlMaxPool {
                ptr,
                src_dims: src,
                dst_dims: shape.dst(),
                dt,
            })
        }
        #[cfg(not(o2a_dnnl))]
        {
            let _ = (shape, dt);
            Err(NO_DNNL.into())
        }
    }

    /// The pooled `src` (NDHWC of `src_dims`, of type `dt`).
    pub fn apply(&self, src: &Data) -> Result<Data, String> {
        check_data("max pool", self.src_dims, self.dt, src)?;
        #[cfg(o2a_dnnl)]
        {
            Data::produce(self.dt, self.dst_dims.iter().product(), |dst| {
                // SAFETY: the handle is live; src holds exactly the elements
                // of the primitive's dims and type, dst has room for its output.
                with_err(|err, len| unsafe {
                    ffi::o2a_dnnl_pool_exec(self.ptr.as_ptr(), src.ptr(), dst, err, len)
                })
            })
        }
        #[cfg(not(o2a_dnnl))]
        {
            Err(NO_DNNL.into())
        }
    }
}

mod layout;
pub use layout::*;

#[cfg(all(test, o2a_dnnl))]
mod tests;

mod train;
pub use train::{DnnlTrainConv, TrainPlans, TrainShape, conv3d_train, set_omp_threads};
