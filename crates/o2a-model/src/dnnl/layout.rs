//! Layouts and the primitives between layers: reorders (channel slices,
//! NCDHW to NDHWC, f32 to bf16), the space-to-depth input convolution, concat,
//! and [`Act`], an activation kept in oneDNN's layout.

use super::*;

/// Strides (in elements) of a dense `[n, c, d, h, w]` tensor stored NCDHW.
fn ncdhw_strides([_, c, d, h, w]: [usize; 5]) -> [usize; 5] {
    [c * d * h * w, d * h * w, h * w, w, 1]
}

/// Strides (in elements) of a dense `[n, c, d, h, w]` tensor stored NDHWC.
fn ndhwc_strides([_, c, d, h, w]: [usize; 5]) -> [usize; 5] {
    [d * h * w * c, 1, h * w * c, w * c, c]
}

/// One side of a reorder: the element type, the strides (in elements) of
/// each dim, the buffer's whole length and where the tensor starts in it.
#[derive(Debug, Clone)]
struct Side {
    dt: Dt,
    strides: Vec<usize>,
    len: usize,
    offset: usize,
}

impl Side {
    fn dense(dt: Dt, dims: [usize; 5], strides: [usize; 5]) -> Side {
        Side {
            dt,
            strides: strides.to_vec(),
            len: dims.iter().product(),
            offset: 0,
        }
    }
}

/// A copy between two layouts of a tensor, converting the type: NCDHW f32
/// to NDHWC at a network's input and back at its taps, one channel range
/// of an NDHWC activation into its own dense activation, or a
/// space-to-depth rearrangement ([`DnnlInputConv`]).
pub struct DnnlReorder {
    #[cfg(o2a_dnnl)]
    pub(super) ptr: std::ptr::NonNull<ffi::Reorder>,
    /// Dims of the tensor the source buffer holds (all its channels).
    pub src_dims: [usize; 5],
    /// Dims of the result.
    pub dst_dims: [usize; 5],
    src: Side,
    dst: Side,
    /// Whether the destination has cells the copy does not write (padding),
    /// zeroed first.
    padded: bool,
}

impl DnnlReorder {
    fn new(
        src_dims: [usize; 5],
        dst_dims: [usize; 5],
        dims: &[usize],
        src: Side,
        dst: Side,
    ) -> Result<Self, String> {
        let padded = dims.iter().product::<usize>() < dst.len;
        #[cfg(o2a_dnnl)]
        {
            let i = dims64;
            // SAFETY: three live arrays of dims.len() i64 each, read by the shim.
            let ptr = create(("reorder", dims), |err, len| unsafe {
                ffi::o2a_dnnl_reorder_create(
                    dims.len() as i32,
                    i(dims).as_ptr(),
                    i(&src.strides).as_ptr(),
                    src.dt.flag(),
                    i(&dst.strides).as_ptr(),
                    dst.dt.flag(),
                    err,
                    len,
                )
            })?;
            Ok(DnnlReorder {
                ptr,
                src_dims,
                dst_dims,
                src,
                dst,
                padded,
            })
        }
        #[cfg(not(o2a_dnnl))]
        {
            let _ = (src_dims, dst_dims, dims, src, dst, padded);
            Err(NO_DNNL.into())
        }
    }

    /// NCDHW f32 (a candle tensor's layout) to NDHWC of type `dt`.
    pub fn from_ncdhw(dims: [usize; 5], dt: Dt) -> Result<Self, String> {
        Self::new(
            dims,
            dims,
            &dims,
            Side::dense(Dt::F32, dims, ncdhw_strides(dims)),
            Side::dense(dt, dims, ndhwc_strides(dims)),
        )
    }

    /// NDHWC of type `dt` to NCDHW f32.
    pub fn to_ncdhw(dims: [usize; 5], dt: Dt) -> Result<Self, String> {
        Self::new(
            dims,
            dims,
            &dims,
            Side::dense(dt, dims, ndhwc_strides(dims)),
            Side::dense(Dt::F32, dims, ncdhw_strides(dims)),
        )
    }

    /// Channels `from..from + len` of an NDHWC activation of `dims`, dense.
    pub fn channels(dims: [usize; 5], from: usize, len: usize, dt: Dt) -> Result<Self, String> {
        if from + len > dims[1] {
            return Err(format!(
                "oneDNN channel slice {from}..{} of {} channels",
                from + len,
                dims[1]
            ));
        }
        let out = [dims[0], len, dims[2], dims[3], dims[4]];
        let mut src = Side::dense(dt, dims, ndhwc_strides(dims));
        src.offset = from;
        Self::new(
            dims,
            out,
            &out,
            src,
            Side::dense(dt, out, ndhwc_strides(out)),
        )
    }

    /// The reordered `src` (of `src_dims` and the source type).
    pub fn apply(&self, src: &Data) -> Result<Data, String> {
        if src.len() != self.src.len || src.dt() != self.src.dt {
            return Err(format!(
                "oneDNN reorder: {} {:?} elements for {:?} of {:?}",
                src.len(),
                src.dt(),
                self.src_dims,
                self.src.dt
            ));
        }
        #[cfg(o2a_dnnl)]
        {
            let size = |dt| match dt {
                Dt::F32 => 4,
                Dt::Bf16 => 2,
            };
            let exec = |dst: *mut c_void| {
                // SAFETY: the handle is live; src holds the whole source
                // buffer (checked above) and dst the whole destination; the
                // strided reads from src.offset and writes from dst.offset
                // stay inside them (each constructor sizes the buffers to
                // cover its strides' reach).
                with_err(|err, len| unsafe {
                    let s = src
                        .ptr()
                        .cast::<u8>()
                        .add(self.src.offset * size(self.src.dt));
                    let d = dst.cast::<u8>().add(self.dst.offset * size(self.dst.dt));
                    ffi::o2a_dnnl_reorder_exec(self.ptr.as_ptr(), s.cast(), d.cast(), err, len)
                })
            };
            if self.padded {
                let mut out = Data::zeros(self.dst.dt, self.dst.len);
                let ptr = match &mut out {
                    Data::F32(v) => v.as_mut_ptr().cast(),
                    Data::Bf16(v) => v.as_mut_ptr().cast(),
                };
                exec(ptr)?;
                Ok(out)
            } else {
                Data::produce(self.dst.dt, self.dst.len, exec)
            }
        }
        #[cfg(not(o2a_dnnl))]
        {
            Err(NO_DNNL.into())
        }
    }
}

/// A network's first convolution, on its NCDHW f32 input: the input reorder
/// and the convolution. A bf16 convolution with stride 2 in every dim over
/// a 3-channel input (I3D's 7x7x7 stem) keeps AMX tiles mostly empty (its
/// reduction is 3 channels deep); it runs instead as the equivalent stride-1
/// convolution over the space-to-depth input (each 2x2x2 block of pixels
/// becomes 8 x 3 = 24 channels, the kernel ceil(k / 2) wide with the
/// weights rearranged to match), which the reorder writes directly from the
/// NCDHW input (measured: 25 ms -> 6 ms per 16x224x224 clip here; in f32
/// the rearranged convolution is slower, 36 -> 56 ms, so f32 keeps the
/// plain one).
#[derive(Debug)]
pub struct DnnlInputConv {
    pub input: DnnlReorder,
    pub conv: DnnlConv,
}

impl DnnlInputConv {
    /// `weights` `[oc, ic, kd, kh, kw]`, `bias` `[oc]`; `shape.io` is the
    /// type of the output (and of the convolution's input after the reorder).
    pub fn new(shape: ConvShape, weights: &[f32], bias: &[f32]) -> Result<Self, String> {
        if let Some(s2d) = Self::space_to_depth(shape, weights, bias)? {
            return Ok(s2d);
        }
        let input = DnnlReorder::from_ncdhw(shape.src, shape.io)?;
        Ok(DnnlInputConv {
            input,
            conv: DnnlConv::new(shape, weights, bias)?,
        })
    }

    /// [`DnnlInputConv::new`] from candle tensors.
    pub fn from_tensors(
        shape: ConvShape,
        weight: &Tensor,
        bias: Option<&Tensor>,
    ) -> candle_core::Result<Self> {
        let (w, b) = weights_of(&shape, weight, bias)?;
        DnnlInputConv::new(shape, &w, &b).map_err(candle_core::Error::Msg)
    }

    /// The space-to-depth form where it applies (bf16 activations, stride 2
    /// everywhere, at most 4 input channels, even leading pads and even
    /// input sizes, one group), else `None`.
    fn space_to_depth(
        shape: ConvShape,
        weights: &[f32],
        bias: &[f32],
    ) -> Result<Option<Self>, String> {
        const S: usize = 2;
        let [n, c, d, h, w] = shape.src;
        let fits = shape.io == Dt::Bf16
            && shape.groups == 1
            && c <= 4
            && shape.stride == [S; 3]
            && (0..3).all(|i| {
                shape.pad_before[i].is_multiple_of(S) && shape.src[2 + i].is_multiple_of(S)
            });
        let whole = shape.out_channels * c * shape.kernel.iter().product::<usize>();
        if !fits || weights.len() != whole {
            return Ok(None); // the plain path reports wrong weights
        }
        let out = shape.dst();
        let k2 = shape.kernel.map(|k| k.div_ceil(S));
        // The space-to-depth input: blocks of S^3 pixels, as many as the
        // stride-1 convolution needs for `out` (output + kernel - 1 each).
        let blocks = [out[2] + k2[0] - 1, out[3] + k2[1] - 1, out[4] + k2[2] - 1];
        let lead = shape.pad_before.map(|p| p / S);
        let data = [d / S, h / S, w / S];
        if (0..3).any(|i| lead[i] + data[i] > blocks[i]) {
            return Ok(None);
        }
        let c2 = c * S * S * S;
        let s2d_dims = [n, c2, blocks[0], blocks[1], blocks[2]];
        // Channel (a, b, e, ci) of block (D, H, W) holds input pixel
        // (S D + a - pad, S H + b - pad, S W + e - pad) of channel ci.
        let nh = ndhwc_strides(s2d_dims);
        let nc = ncdhw_strides(shape.src);
        let dims = [n, data[0], data[1], data[2], S, S, S, c];
        let src = Side {
            dt: Dt::F32,
            strides: vec![nc[0], S * nc[2], S * nc[3], S, nc[2], nc[3], 1, nc[1]],
            len: shape.src.iter().product(),
            offset: 0,
        };
        let dst = Side {
            dt: Dt::Bf16,
            strides: vec![nh[0], nh[2], nh[3], nh[4], S * S * c, S * c, c, 1],
            len: s2d_dims.iter().product(),
            offset: lead[0] * nh[2] + lead[1] * nh[3] + lead[2] * nh[4],
        };
        let input = DnnlReorder::new(shape.src, s2d_dims, &dims, src, dst)?;
        // w2[o][(a, b, e, ci)][kd][kh][kw] = w[o][ci][S kd + a][S kh + b][S kw + e]
        // (zero past the kernel).
        let [kd, kh, kw] = shape.kernel;
        let oc = shape.out_channels;
        let mut w2 = vec![0f32; oc * c2 * k2.iter().product::<usize>()];
        for o in 0..oc {
            for ci in 0..c {
                for z in 0..kd {
                    for y in 0..kh {
                        for x in 0..kw {
                            let ch = (((z % S) * S + y % S) * S + x % S) * c + ci;
                            let at =
                                (((o * c2 + ch) * k2[0] + z / S) * k2[1] + y / S) * k2[2] + x / S;
                            w2[at] = weights[(((o * c + ci) * kd + z) * kh + y) * kw + x];
                        }
                    }
                }
            }
        }
        let conv = DnnlConv::new(
            ConvShape {
                src: s2d_dims,
                kernel: k2,
                stride: [1; 3],
                pad_before: [0; 3],
                pad_after: [0; 3],
                ..shape
            },
            &w2,
            bias,
        )?;
        debug_assert_eq!(conv.dst_dims, out);
        Ok(Some(DnnlInputConv { input, conv }))
    }

    /// The convolution of `x` (an NCDHW tensor of `shape.src`).
    pub fn apply(&self, x: &Tensor) -> candle_core::Result<Act> {
        Act::from_tensor(x, &self.input)?.conv(&self.conv)
    }
}

/// Concatenation of NDHWC activations along the channels.
pub struct DnnlConcat {
    #[cfg(o2a_dnnl)]
    pub(super) ptr: std::ptr::NonNull<ffi::Concat>,
    parts: Vec<[usize; 5]>,
    /// The first part's dims (for Debug).
    pub src_dims: [usize; 5],
    pub dst_dims: [usize; 5],
    pub dt: Dt,
}

impl DnnlConcat {
    /// Parts of these dims (equal but for the channels), of type `dt`.
    pub fn new(parts: &[[usize; 5]], dt: Dt) -> Result<Self, String> {
        let Some(&first) = parts.first() else {
            return Err("oneDNN concat of no parts".into());
        };
        let mut dst = first;
        dst[1] = parts.iter().map(|p| p[1]).sum();
        #[cfg(o2a_dnnl)]
        {
            let flat: Vec<i64> = parts.iter().flat_map(|p| dims64(p)).collect();
            // SAFETY: `flat` holds 5 i64 per part, as the shim reads.
            let ptr = create(("concat", parts), |err, len| unsafe {
                ffi::o2a_dnnl_concat_create(parts.len() as i64, flat.as_ptr(), dt.flag(), err, len)
            })?;
            Ok(DnnlConcat {
                ptr,
                parts: parts.to_vec(),
                src_dims: first,
                dst_dims: dst,
                dt,
            })
        }
        #[cfg(not(o2a_dnnl))]
        {
            let _ = (dst, dt);
            Err(NO_DNNL.into())
        }
    }

    /// The parts (NDHWC, of the dims given at creation) side by side.
    pub fn apply(&self, parts: &[&Data]) -> Result<Data, String> {
        if parts.len() != self.parts.len() {
            return Err(format!(
                "oneDNN concat of {} parts given {}",
                self.parts.len(),
                parts.len()
            ));
        }
        for (p, d) in parts.iter().zip(&self.parts) {
            check_data("concat", *d, self.dt, p)?;
        }
        #[cfg(o2a_dnnl)]
        {
            let srcs: Vec<*const c_void> = parts.iter().map(|p| p.ptr()).collect();
            Data::produce(self.dt, self.dst_dims.iter().product(), |dst| {
                // SAFETY: the handle is live; `srcs` holds one pointer per
                // part, each to exactly that part's elements; dst has room
                // for the concatenation.
                with_err(|err, len| unsafe {
                    ffi::o2a_dnnl_concat_exec(self.ptr.as_ptr(), srcs.as_ptr(), dst, err, len)
                })
            })
        }
        #[cfg(not(o2a_dnnl))]
        {
            Err(NO_DNNL.into())
        }
    }
}

/// An NDHWC activation and its `[n, c, t, h, w]` dims, as the networks'
/// oneDNN paths pass them between primitives.
#[derive(Debug, Clone)]
pub struct Act {
    pub v: Data,
    pub d: [usize; 5],
}

fn msg(e: String) -> candle_core::Error {
    candle_core::Error::Msg(e)
}

impl Act {
    /// From an NCDHW tensor through `input` (the one reorder at a network's
    /// input, [`DnnlReorder::from_ncdhw`]).
    pub fn from_tensor(x: &Tensor, input: &DnnlReorder) -> candle_core::Result<Act> {
        let v = Data::copy_of(x)?;
        Ok(Act {
            v: input.apply(&v).map_err(msg)?,
            d: input.dst_dims,
        })
    }

    /// Back to an NCDHW f32 tensor through `output` ([`DnnlReorder::to_ncdhw`]).
    pub fn to_tensor(&self, output: &DnnlReorder, device: &Device) -> candle_core::Result<Tensor> {
        match output.apply(&self.v).map_err(msg)?.take_f32() {
            Some(v) => Tensor::from_vec(v, self.d.to_vec(), device),
            None => candle_core::bail!("oneDNN output reorder must give f32"),
        }
    }

    /// This activation through a convolution.
    pub fn conv(&self, conv: &DnnlConv) -> candle_core::Result<Act> {
        Ok(Act {
            v: conv.apply(&self.v).map_err(msg)?,
            d: conv.dst_dims,
        })
    }

    /// This activation through a max pool.
    pub fn pool(&self, p: &DnnlMaxPool) -> candle_core::Result<Act> {
        Ok(Act {
            v: p.apply(&self.v).map_err(msg)?,
            d: p.dst_dims,
        })
    }

    /// This activation through a reorder (a channel slice).
    pub fn reorder(&self, r: &DnnlReorder) -> candle_core::Result<Act> {
        Ok(Act {
            v: r.apply(&self.v).map_err(msg)?,
            d: r.dst_dims,
        })
    }

    /// The mean over time and space per channel: `[n, c]`.
    pub fn mean(&self, device: &Device) -> candle_core::Result<Tensor> {
        let [n, c, t, h, w] = self.d;
        let vol = t * h * w;
        let mut out = vec![0f32; n * c];
        let mut acc = vec![0f64; c];
        for b in 0..n {
            acc.iter_mut().for_each(|a| *a = 0.0);
            let range = b * vol * c..(b + 1) * vol * c;
            match &self.v {
                Data::F32(v) => {
                    for px in v[range].chunks_exact(c) {
                        for (a, v) in acc.iter_mut().zip(px) {
                            *a += *v as f64;
                        }
                    }
                }
                Data::Bf16(v) => {
                    for px in v[range].chunks_exact(c) {
                        for (a, v) in acc.iter_mut().zip(px) {
                            *a += bf16_to_f32(*v) as f64;
                        }
                    }
                }
            }
            for (o, a) in out[b * c..(b + 1) * c].iter_mut().zip(&acc) {
                *o = (*a / vol as f64) as f32;
            }
        }
        Tensor::from_vec(out, (n, c), device)
    }
}

/// Concatenates activations along the channels.
pub fn concat(c: &DnnlConcat, parts: &[&Act]) -> candle_core::Result<Act> {
    let data: Vec<&Data> = parts.iter().map(|p| &p.v).collect();
    Ok(Act {
        v: c.apply(&data).map_err(msg)?,
        d: c.dst_dims,
    })
}

/// `[n, c, d, h, w]` (NCDHW) -> NDHWC (the tests' reference layout change).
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
