//! Unit tests of `dnnl.rs`.

use super::*;
use crate::conv3d::{Conv3d, Conv3dConfig};
use candle_core::Module;

fn seq(n: usize, k: usize, scale: f32) -> Vec<f32> {
    (0..n)
        .map(|i| (((i * k) % 23) as f32 - 11.0) * scale)
        .collect()
}

/// candle's convolution of `x` (NCDHW of `src`) followed by ReLU, as NDHWC,
/// with its output dims: the reference the oneDNN convolutions are checked
/// against (candle's im2col is checked against the definition in conv3d.rs).
#[allow(clippy::too_many_arguments)]
fn candle_conv_ndhwc(
    x: &[f32],
    src: [usize; 5],
    wt: &[f32],
    b: &[f32],
    k: [usize; 3],
    s: [usize; 3],
    pl: [usize; 3],
    pr: [usize; 3],
) -> (Vec<f32>, Vec<usize>) {
    let [n, c, d, h, w] = src;
    let dev = Device::Cpu;
    let conv = Conv3d::new(
        Tensor::from_vec(wt.to_vec(), (b.len(), c, k[0], k[1], k[2]), &dev).unwrap(),
        Some(Tensor::from_vec(b.to_vec(), b.len(), &dev).unwrap()),
        Conv3dConfig {
            padding: (pl[0], pl[1], pl[2]),
            padding_after: Some((pr[0], pr[1], pr[2])),
            stride: (s[0], s[1], s[2]),
        },
    );
    let want = conv
        .forward(&Tensor::from_vec(x.to_vec(), (n, c, d, h, w), &dev).unwrap())
        .unwrap()
        .relu()
        .unwrap();
    let dims: Vec<usize> = want.dims().to_vec();
    let want = to_ndhwc(
        &want.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
        [dims[0], dims[1], dims[2], dims[3], dims[4]],
    );
    (want, dims)
}

/// A convolution with a fused ReLU, ungrouped: the shape most tests check.
#[allow(clippy::too_many_arguments)]
fn relu_conv(
    src: [usize; 5],
    out_channels: usize,
    kernel: [usize; 3],
    stride: [usize; 3],
    pad_before: [usize; 3],
    pad_after: [usize; 3],
    precision: Precision,
    io: Dt,
) -> ConvShape {
    ConvShape {
        src,
        out_channels,
        kernel,
        stride,
        pad_before,
        pad_after,
        act: Activation::Relu,
        groups: 1,
        precision,
        io,
    }
}

/// `max |got - want| / max |want|`.
fn rel_err(got: &[f32], want: &[f32]) -> f32 {
    let scale = want.iter().fold(0f32, |m, v| m.max(v.abs()));
    got.iter()
        .zip(want)
        .fold(0f32, |m, (g, w)| m.max((g - w).abs()))
        / scale
}

/// The elements of f32 data.
fn f32s(d: Data) -> Vec<f32> {
    match d.take_f32() {
        Some(v) => v,
        None => panic!("f32 data expected"),
    }
}

/// oneDNN against the candle im2col convolution (itself checked against
/// the naive definition in conv3d.rs), f32 and bf16, strided and padded
/// asymmetrically as I3D's stem is.
#[test]
fn matches_candle_conv3d() {
    for (src, oc, k, s, pl, pr) in [
        (
            [1, 3, 9, 17, 15],
            8,
            [7, 7, 7],
            [2, 2, 2],
            [2, 2, 2],
            [3, 3, 3],
        ),
        (
            [2, 16, 4, 6, 5],
            24,
            [3, 3, 3],
            [1, 1, 1],
            [1, 1, 1],
            [1, 1, 1],
        ),
        (
            [1, 32, 3, 5, 5],
            16,
            [1, 1, 1],
            [1, 1, 1],
            [0, 0, 0],
            [0, 0, 0],
        ),
    ] {
        let [n, c, d, h, w] = src;
        let x = seq(n * c * d * h * w, 7, 0.05);
        let wt = seq(oc * c * k.iter().product::<usize>(), 5, 0.02);
        let b = seq(oc, 3, 0.1);
        let (want, dims) = candle_conv_ndhwc(&x, src, &wt, &b, k, s, pl, pr);
        for (precision, tol) in conv_precisions(1e-5, 2e-2) {
            let shape = relu_conv(src, oc, k, s, pl, pr, precision, Dt::F32);
            let conv = DnnlConv::new(shape, &wt, &b).unwrap();
            assert_eq!(conv.dst_dims.to_vec(), dims);
            let got = f32s(conv.apply(&Data::F32(to_ndhwc(&x, src))).unwrap());
            let err = rel_err(&got, &want);
            assert!(
                err <= tol,
                "{precision:?} {src:?} k{k:?}: relative error {err:.2e} ({})",
                conv.implementation()
            );
        }
    }
}

/// oneDNN max pooling against `max_pool3d_same` (checked against the
/// definition in pool3d.rs), with TF "SAME" padding.
#[test]
fn max_pool_matches_the_same_padding_pool() {
    use crate::conv3d::tf_same_pad;
    for (src, k, st) in [
        ([1, 5, 4, 7, 6], [1, 3, 3], [1, 2, 2]),
        ([2, 3, 5, 5, 5], [3, 3, 3], [2, 2, 2]),
        ([1, 4, 3, 4, 5], [3, 3, 3], [1, 1, 1]),
        ([1, 2, 3, 3, 3], [2, 2, 2], [2, 2, 2]),
    ] {
        let [n, c, d, h, w] = src;
        let x: Vec<f32> = seq(n * c * d * h * w, 11, 0.3); // negatives too
        let t = Tensor::from_vec(x.clone(), (n, c, d, h, w), &Device::Cpu).unwrap();
        let want =
            crate::pool3d::max_pool3d_same(&t, (k[0], k[1], k[2]), (st[0], st[1], st[2])).unwrap();
        let wd: Vec<usize> = want.dims().to_vec();
        let want = to_ndhwc(
            &want.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
            [wd[0], wd[1], wd[2], wd[3], wd[4]],
        );
        let pads: Vec<(usize, usize)> = (0..3)
            .map(|i| tf_same_pad(k[i], st[i], src[2 + i]))
            .collect();
        let p = DnnlMaxPool::new(
            src,
            k,
            st,
            [pads[0].0, pads[1].0, pads[2].0],
            [pads[0].1, pads[1].1, pads[2].1],
            Dt::F32,
        )
        .unwrap();
        assert_eq!(p.dst_dims.to_vec(), wd);
        let got = f32s(p.apply(&Data::F32(to_ndhwc(&x, src))).unwrap());
        assert_eq!(got, want, "{src:?} {k:?} {st:?}");
    }
}

/// Two threads running different convolutions at once get the results
/// each gets alone (Debian's oneDNN shares one scratchpad between
/// primitives unless each brings its own).
#[test]
fn concurrent_convolutions_do_not_interfere() {
    let shapes = [
        ([1, 64, 8, 28, 28], 96, bf16_or_f32()),
        ([1, 96, 4, 14, 14], 128, bf16_or_f32()),
        ([1, 64, 8, 28, 28], 64, Precision::F32),
    ];
    let convs: Vec<(DnnlConv, Vec<f32>)> = shapes
        .iter()
        .map(|&(src, oc, precision)| {
            let shape = ConvShape {
                src,
                out_channels: oc,
                kernel: [3, 3, 3],
                stride: [1, 1, 1],
                pad_before: [1, 1, 1],
                pad_after: [1, 1, 1],
                act: Activation::Relu,
                groups: 1,
                precision,
                io: Dt::F32,
            };
            let c =
                DnnlConv::new(shape, &seq(oc * src[1] * 27, 5, 0.02), &seq(oc, 3, 0.1)).unwrap();
            let x = seq(src.iter().product(), 7, 0.05);
            (c, x)
        })
        .collect();
    let alone: Vec<Vec<f32>> = convs
        .iter()
        .map(|(c, x)| f32s(c.apply(&Data::F32(x.clone())).unwrap()))
        .collect();
    std::thread::scope(|s| {
        for ((c, x), want) in convs.iter().zip(&alone) {
            s.spawn(move || {
                for _ in 0..20 {
                    let y = f32s(c.apply(&Data::F32(x.clone())).unwrap());
                    assert_eq!(&y, want);
                }
            });
        }
    });
}

#[test]
fn wrong_buffers_are_errors_not_crashes() {
    let shape = ConvShape {
        src: [1, 2, 3, 3, 3],
        out_channels: 2,
        kernel: [3, 3, 3],
        stride: [1, 1, 1],
        pad_before: [1, 1, 1],
        pad_after: [1, 1, 1],
        act: Activation::None,
        groups: 1,
        precision: Precision::F32,
        io: Dt::F32,
    };
    assert!(DnnlConv::new(shape, &[0.0; 5], &[0.0; 2]).is_err());
    let conv = DnnlConv::new(shape, &[0.0; 108], &[0.0; 2]).unwrap();
    assert!(
        conv.apply(&Data::F32(vec![0.0; 10]))
            .unwrap_err()
            .contains("10 F32 elements for [1, 2, 3, 3, 3]")
    );
}

#[test]
fn bf16_rounding_matches_hand_worked_values() {
    // 1 + 2^-8 is halfway between bf16 1.0 and 1 + 2^-7: ties to even (1.0);
    // 1 + 3 * 2^-8 ties up to 1 + 2^-6 (even mantissa 2).
    for (x, bits) in [
        (1.0f32, 0x3f80u16),
        (1.0 + 1.0 / 256.0, 0x3f80),
        (1.0 + 3.0 / 256.0, 0x3f82),
        (-2.5, 0xc020),
        (0.0, 0x0000),
    ] {
        assert_eq!(f32_to_bf16(x), bits, "{x}");
    }
    assert_eq!(bf16_to_f32(0x3f82), 1.0 + 1.0 / 64.0);
    assert!(bf16_to_f32(f32_to_bf16(f32::NAN)).is_nan());
}

fn bf16s(x: &[f32]) -> Vec<u16> {
    x.iter().map(|&v| f32_to_bf16(v)).collect()
}

/// Reorders at a network's ends and channel slices, f32 and bf16, against
/// `to_ndhwc` and plain indexing.
#[test]
fn reorders_change_layout_type_and_slice_channels() {
    let dims = [2, 5, 3, 4, 3];
    let x = seq(dims.iter().product(), 7, 0.3);
    let nh = to_ndhwc(&x, dims);
    let r = DnnlReorder::from_ncdhw(dims, Dt::F32).unwrap();
    let Some(got) = r.apply(&Data::F32(x.clone())).unwrap().take_f32() else {
        panic!("f32 expected")
    };
    assert_eq!(got, nh);
    let r = DnnlReorder::from_ncdhw(dims, Dt::Bf16).unwrap();
    let Some(got) = r.apply(&Data::F32(x.clone())).unwrap().take_bf16() else {
        panic!("bf16 expected")
    };
    assert_eq!(got, bf16s(&nh));
    let back = DnnlReorder::to_ncdhw(dims, Dt::Bf16).unwrap();
    let Some(got) = back.apply(&Data::Bf16(bf16s(&nh))).unwrap().take_f32() else {
        panic!("f32 expected")
    };
    let want: Vec<f32> = x.iter().map(|&v| bf16_to_f32(f32_to_bf16(v))).collect();
    assert_eq!(got, want);
    for dt in [Dt::F32, Dt::Bf16] {
        let s = DnnlReorder::channels(dims, 1, 3, dt).unwrap();
        assert_eq!(s.dst_dims, [2, 3, 3, 4, 3]);
        let want: Vec<f32> = nh
            .chunks_exact(5)
            .flat_map(|px| px[1..4].to_vec())
            .collect();
        let src = match dt {
            Dt::F32 => Data::F32(nh.clone()),
            Dt::Bf16 => Data::Bf16(bf16s(&nh)),
        };
        let want = match dt {
            Dt::F32 => want,
            Dt::Bf16 => Data::Bf16(bf16s(&want)).to_f32(),
        };
        let got = s.apply(&src).unwrap();
        assert_eq!(got.dt(), dt);
        assert_eq!(got.to_f32(), want, "{dt:?}");
    }
    assert!(DnnlReorder::channels(dims, 3, 3, Dt::F32).is_err());
    assert!(
        r.apply(&Data::F32(vec![0.0; 3]))
            .unwrap_err()
            .contains("elements")
    );
}

#[test]
fn concat_puts_channels_side_by_side() {
    let parts = [[1, 2, 2, 3, 1], [1, 3, 2, 3, 1], [1, 1, 2, 3, 1]];
    let data: Vec<Vec<f32>> = parts
        .iter()
        .enumerate()
        .map(|(i, d)| seq(d.iter().product(), 3 + i, 0.25))
        .collect();
    let px = 6;
    let mut want = Vec::new();
    for p in 0..px {
        for (d, v) in parts.iter().zip(&data) {
            want.extend_from_slice(&v[p * d[1]..(p + 1) * d[1]]);
        }
    }
    for dt in [Dt::F32, Dt::Bf16] {
        let c = DnnlConcat::new(&parts, dt).unwrap();
        assert_eq!(c.dst_dims, [1, 6, 2, 3, 1]);
        let owned: Vec<Data> = data
            .iter()
            .map(|v| match dt {
                Dt::F32 => Data::F32(v.clone()),
                Dt::Bf16 => Data::Bf16(bf16s(v)),
            })
            .collect();
        let got = c.apply(&owned.iter().collect::<Vec<_>>()).unwrap();
        let want = match dt {
            Dt::F32 => Data::F32(want.clone()),
            Dt::Bf16 => Data::Bf16(bf16s(&want)),
        };
        assert_eq!(got.to_f32(), want.to_f32(), "{dt:?}");
        assert!(c.apply(&owned.iter().take(2).collect::<Vec<_>>()).is_err());
    }
}

/// bf16 activations end to end give the bits of bf16 compute on f32
/// activations rounded once at the output (the same rounding, done by the
/// primitive instead of the next layer's input conversion), and a bf16 max
/// pool the rounded f32 pool (max commutes with monotone rounding).
#[test]
fn bf16_activations_equal_rounded_f32_activations() {
    let src = [1, 16, 4, 6, 5];
    let (oc, n) = (24, src.iter().product::<usize>());
    let x = seq(n, 7, 0.05);
    let shape = |io| ConvShape {
        src,
        out_channels: oc,
        kernel: [3, 3, 3],
        stride: [1, 1, 1],
        pad_before: [1, 1, 1],
        pad_after: [1, 1, 1],
        act: Activation::Relu,
        groups: 1,
        precision: Precision::Bf16,
        io,
    };
    let (w, b) = (seq(oc * 16 * 27, 5, 0.02), seq(oc, 3, 0.1));
    if !bf16_supported() {
        // Nothing to compare on a CPU without bf16 kernels; what such a
        // CPU must do instead is checked by
        // `bf16_is_refused_exactly_where_the_cpu_lacks_avx512_core`.
        eprintln!("NOTE: this CPU has no oneDNN bf16 kernels; bf16 activations not compared here");
        return;
    }
    let f = DnnlConv::new(shape(Dt::F32), &w, &b).unwrap();
    let h = DnnlConv::new(shape(Dt::Bf16), &w, &b).unwrap();
    let xb: Vec<f32> = x.iter().map(|&v| bf16_to_f32(f32_to_bf16(v))).collect();
    let Some(yf) = f.apply(&Data::F32(xb)).unwrap().take_f32() else {
        panic!()
    };
    let Some(yh) = h.apply(&Data::Bf16(bf16s(&x))).unwrap().take_bf16() else {
        panic!()
    };
    assert_eq!(yh, bf16s(&yf));
    assert!(h.apply(&Data::F32(x.clone())).is_err(), "type is checked");
    let d = h.dst_dims;
    let pf = DnnlMaxPool::new(d, [2, 2, 2], [2, 2, 2], [0; 3], [0; 3], Dt::F32).unwrap();
    let ph = DnnlMaxPool::new(d, [2, 2, 2], [2, 2, 2], [0; 3], [0; 3], Dt::Bf16).unwrap();
    let Some(pooled) = pf.apply(&Data::F32(yf)).unwrap().take_f32() else {
        panic!()
    };
    let Some(got) = ph.apply(&Data::Bf16(yh)).unwrap().take_bf16() else {
        panic!()
    };
    assert_eq!(got, bf16s(&pooled));
    let shape_f32 = ConvShape {
        precision: Precision::F32,
        ..shape(Dt::Bf16)
    };
    assert!(DnnlConv::new(shape_f32, &w, &b).is_err());
}

/// The space-to-depth stem against candle's convolution of the same input:
/// stride 2 everywhere with TF "SAME" pads (even leading pads, as I3D's
/// stem on 16x224x224), where it applies, and the plain path where it does
/// not (an odd size).
#[test]
fn space_to_depth_input_conv_matches_candle() {
    use crate::conv3d::tf_same_pad;
    for (src, k, s2d) in [
        ([1, 3, 8, 12, 10], 7, true),
        ([2, 3, 4, 6, 8], 3, true),
        ([1, 3, 8, 11, 10], 7, false),
    ] {
        let [n, c, d, h, w] = src;
        let oc = 16;
        let x = seq(n * c * d * h * w, 7, 0.05);
        let wt = seq(oc * c * k * k * k, 5, 0.02);
        let b = seq(oc, 3, 0.1);
        let pads: Vec<(usize, usize)> = (0..3).map(|i| tf_same_pad(k, 2, src[2 + i])).collect();
        let (pl, pr) = (
            [pads[0].0, pads[1].0, pads[2].0],
            [pads[0].1, pads[1].1, pads[2].1],
        );
        let xt = Tensor::from_vec(x.clone(), (n, c, d, h, w), &Device::Cpu).unwrap();
        let (want, wd) = candle_conv_ndhwc(&x, src, &wt, &b, [k; 3], [2; 3], pl, pr);
        for (precision, tol) in conv_precisions(1e-5, 2e-2) {
            let shape = relu_conv(
                src,
                oc,
                [k; 3],
                [2; 3],
                pl,
                pr,
                precision,
                Dt::of(precision),
            );
            let conv = DnnlInputConv::new(shape, &wt, &b).unwrap();
            let rearranged = conv.conv.src_dims[1] == 8 * c;
            assert_eq!(
                rearranged,
                s2d && precision == Precision::Bf16,
                "{src:?} {precision:?}"
            );
            let got = conv.apply(&xt).unwrap();
            assert_eq!(got.d.to_vec(), wd);
            let err = rel_err(&got.v.to_f32(), &want);
            assert!(
                err <= tol,
                "{src:?} k{k} {precision:?}: relative error {err:.2e}"
            );
        }
    }
}

/// f32, and bf16 where this CPU has oneDNN's bf16 kernels (elsewhere a bf16
/// convolution must be refused, which
/// `bf16_is_refused_exactly_where_the_cpu_lacks_avx512_core` checks).
fn conv_precisions(f32_tol: f32, bf16_tol: f32) -> Vec<(Precision, f32)> {
    let mut v = vec![(Precision::F32, f32_tol)];
    if bf16_supported() {
        v.push((Precision::Bf16, bf16_tol));
    } else {
        eprintln!("NOTE: this CPU has no oneDNN bf16 kernels; bf16 cases not compared here");
    }
    v
}

fn bf16_or_f32() -> Precision {
    if bf16_supported() {
        Precision::Bf16
    } else {
        Precision::F32
    }
}

/// oneDNN 2.6 has bf16 convolutions from AVX-512 (avx512_core: F, BW, VL,
/// DQ) up: the probe must agree with the CPU's own flags, and where they are
/// missing a bf16 network is refused with the message that names the fix.
#[test]
fn bf16_is_refused_exactly_where_the_cpu_lacks_avx512_core() {
    #[cfg(target_arch = "x86_64")]
    let core = std::arch::is_x86_feature_detected!("avx512f")
        && std::arch::is_x86_feature_detected!("avx512bw")
        && std::arch::is_x86_feature_detected!("avx512vl")
        && std::arch::is_x86_feature_detected!("avx512dq");
    #[cfg(not(target_arch = "x86_64"))]
    let core = false;
    assert_eq!(
        bf16_supported(),
        core,
        "probe vs CPU flags (avx512_core {core})"
    );
    match crate::dnnl::require(Some(Precision::Bf16)) {
        Ok(p) => assert!(core && p == Some(Precision::Bf16)),
        Err(e) => {
            assert!(!core);
            let m = e.to_string();
            assert!(m.contains("precision: f32") && m.contains("AVX-512"), "{m}");
        }
    }
    assert!(crate::dnnl::require(Some(Precision::F32)).is_ok());
}

/// oneDNN's training convolution against candle's im2col path (checked
/// against the definition, scipy and finite differences in conv3d.rs):
/// the output and the gradients of input, weight and bias of a non-linear
/// scalar loss, for C3D's 3x3x3 "same" layer, a TF-SAME stride-2 stem with
/// asymmetric padding, and a 1x1x1 layer.
#[test]
fn training_conv_matches_candles_forward_and_gradients() {
    use candle_core::Var;
    let dev = Device::Cpu;
    let cases: [([usize; 5], usize, [usize; 3], Conv3dConfig); 3] = [
        ([2, 3, 4, 6, 5], 4, [3, 3, 3], Conv3dConfig::default()),
        (
            [1, 3, 5, 7, 8],
            8,
            [3, 3, 3],
            Conv3dConfig::tf_same((3, 3, 3), (2, 2, 2), (5, 7, 8)),
        ),
        (
            [3, 16, 2, 3, 3],
            8,
            [1, 1, 1],
            Conv3dConfig::padded((0, 0, 0)),
        ),
    ];
    for (src, oc, k, cfg) in cases {
        let [n, c, d, h, w] = src;
        let x = Var::from_vec(seq(n * c * d * h * w, 7, 0.05), src.to_vec(), &dev).unwrap();
        let wt = Var::from_vec(
            seq(oc * c * k.iter().product::<usize>(), 5, 0.03),
            (oc, c, k[0], k[1], k[2]),
            &dev,
        )
        .unwrap();
        let b = Var::from_vec(seq(oc, 3, 0.1), oc, &dev).unwrap();
        let candle = Conv3d::new(wt.as_tensor().clone(), Some(b.as_tensor().clone()), cfg);
        let onednn = candle.clone().on_onednn().unwrap();
        let run = |conv: &Conv3d| {
            let y = conv.forward(x.as_tensor()).unwrap();
            let probe = Tensor::from_vec(seq(y.elem_count(), 11, 0.02), y.dims(), &dev).unwrap();
            let loss = (y.sqr().unwrap() * probe).unwrap().sum_all().unwrap();
            let g = loss.backward().unwrap();
            let flat = |t: &Tensor| t.flatten_all().unwrap().to_vec1::<f32>().unwrap();
            let grad = |v: &Var| flat(g.get(v.as_tensor()).expect("a gradient"));
            (y.dims().to_vec(), flat(&y), grad(&x), grad(&wt), grad(&b))
        };
        let want = run(&candle);
        let got = run(&onednn);
        assert_eq!(got.0, want.0, "{src:?}: output dims");
        for (what, g, e) in [
            ("output", &got.1, &want.1),
            ("input gradient", &got.2, &want.2),
            ("weight gradient", &got.3, &want.3),
            ("bias gradient", &got.4, &want.4),
        ] {
            let r = rel_err(g, e);
            assert!(r < 1e-5, "{src:?} {cfg:?}: {what} relative error {r}");
        }
    }
}

/// A training convolution refuses an input of another channel count than
/// its weight's, naming both.
#[test]
fn training_conv_refuses_mismatched_channels() {
    let e = DnnlTrainConv::new(TrainShape {
        src: [1, 3, 2, 4, 4],
        weight: [4, 2, 1, 1, 1],
        stride: [1; 3],
        pad_before: [0; 3],
        pad_after: [0; 3],
    })
    .unwrap_err();
    assert!(
        e.contains("3 channels") && e.contains("the weight 2"),
        "{e}"
    );
}

/// The training primitives give the same bits on 1 and 2 OpenMP threads
/// (they pin their own count): backward-weights splits its sums between
/// threads, and unpinned, 1 and 2 threads gave pre-trainings that differed
/// from the first epoch.
#[test]
fn training_conv_bits_do_not_depend_on_the_thread_count() {
    let shape = TrainShape {
        src: [4, 16, 8, 14, 14],
        weight: [32, 16, 3, 3, 3],
        stride: [1; 3],
        pad_before: [1; 3],
        pad_after: [1; 3],
    };
    let x = seq(shape.src.iter().product(), 7, 0.05);
    let w = seq(shape.weight.iter().product(), 5, 0.03);
    let b = seq(32, 3, 0.1);
    let run = |threads: usize| {
        set_omp_threads(threads);
        let conv = DnnlTrainConv::new(shape).unwrap();
        let y = conv.forward(&x, &w, &b).unwrap();
        let dx = conv.backward_data(&y, &w).unwrap();
        let dw = conv.backward_weights(&x, &y).unwrap();
        set_omp_threads(2);
        (y, dx, dw)
    };
    let one = run(1);
    let two = run(2);
    let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&one.0), bits(&two.0), "forward");
    assert_eq!(bits(&one.1), bits(&two.1), "backward data");
    assert_eq!(bits(&one.2), bits(&two.2), "backward weights");
}

/// Inference convolutions give the same bits on 1, 2 and 3 OpenMP threads
/// (forward convolutions split no sums between threads): a unit of a sim
/// run may run its reward's network on fewer threads than the machine has
/// (THREADS=N beside OMP_NUM_THREADS) without changing a result. I3D's
/// shapes: the strided 7x7x7 stem, a 3x3x3 and a 1x1x1 of Mixed_5c.
#[test]
fn inference_conv_bits_do_not_depend_on_the_thread_count() {
    for (src, oc, k, s, pl, pr) in [
        (
            [1, 3, 8, 32, 32],
            64,
            [7, 7, 7],
            [2, 2, 2],
            [2, 2, 2],
            [3, 3, 3],
        ),
        (
            [1, 48, 2, 7, 7],
            128,
            [3, 3, 3],
            [1, 1, 1],
            [1, 1, 1],
            [1, 1, 1],
        ),
        (
            [1, 832, 2, 7, 7],
            384,
            [1, 1, 1],
            [1, 1, 1],
            [0, 0, 0],
            [0, 0, 0],
        ),
    ] {
        let [n, c, d, h, w] = src;
        let x = to_ndhwc(&seq(n * c * d * h * w, 7, 0.05), src);
        let wt = seq(oc * c * k.iter().product::<usize>(), 5, 0.02);
        let b = seq(oc, 3, 0.1);
        let run = |threads: usize| {
            set_omp_threads(threads);
            let conv = DnnlConv::new(
                relu_conv(src, oc, k, s, pl, pr, Precision::F32, Dt::F32),
                &wt,
                &b,
            )
            .unwrap();
            let y = f32s(conv.apply(&Data::F32(x.clone())).unwrap());
            set_omp_threads(2);
            y.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        };
        let one = run(1);
        assert!(
            one == run(2) && one == run(3),
            "{src:?} k{k:?}: the bits depend on the thread count"
        );
    }
}

/// Threads creating primitives at once get primitives that compute the
/// convolution: the shim's creation lock (`creation_mu` in dnnl/shim.cpp,
/// which gives the failure rates without it). The stems are 3-channel, the
/// shape of C3D's and I3D's first layer. Every shape here is new, so each
/// creation generates its kernels (no primitive-cache hit).
#[test]
fn concurrent_creation_gives_correct_primitives() {
    const ITERS: usize = 12;
    let precisions: Vec<(Precision, f32)> = conv_precisions(1e-5, 2e-2);
    std::thread::scope(|s| {
        for t in 0..6 {
            let precisions = &precisions;
            s.spawn(move || {
                for i in 0..ITERS {
                    let w = 9 + t * ITERS + i; // a shape no other creation has
                    if i % 3 == 2 {
                        // a training convolution, its forward against candle
                        let src = [1, 4, 3, 5, w];
                        let shape = TrainShape {
                            src,
                            weight: [8, 4, 3, 3, 3],
                            stride: [1; 3],
                            pad_before: [1; 3],
                            pad_after: [1; 3],
                        };
                        let x = seq(src.iter().product(), 7, 0.05);
                        let wt = seq(8 * 4 * 27, 5, 0.03);
                        let b = seq(8, 3, 0.1);
                        let (want, dims) =
                            candle_conv_ndhwc(&x, src, &wt, &b, [3; 3], [1; 3], [1; 3], [1; 3]);
                        let y = DnnlTrainConv::new(shape)
                            .unwrap()
                            .forward(&x, &wt, &b)
                            .unwrap();
                        let y: Vec<f32> = y.iter().map(|v| v.max(0.0)).collect();
                        let got = to_ndhwc(&y, [dims[0], dims[1], dims[2], dims[3], dims[4]]);
                        let err = rel_err(&got, &want);
                        assert!(err <= 1e-5, "training {src:?}: relative error {err:.2e}");
                        continue;
                    }
                    let (precision, tol) = precisions[(t + i) % precisions.len()];
                    let src = [1, 3, 9, 17, w];
                    let x = seq(3 * 9 * 17 * w, 7, 0.05);
                    let wt = seq(8 * 3 * 343, 5, 0.02);
                    let b = seq(8, 3, 0.1);
                    let (k, st, pl, pr) = ([7; 3], [2; 3], [2; 3], [3; 3]);
                    let (want, _) = candle_conv_ndhwc(&x, src, &wt, &b, k, st, pl, pr);
                    let shape = relu_conv(src, 8, k, st, pl, pr, precision, Dt::of(precision));
                    let conv = DnnlInputConv::new(shape, &wt, &b).unwrap();
                    let xt = Tensor::from_vec(x, (1, 3, 9, 17, w), &Device::Cpu).unwrap();
                    let err = rel_err(&conv.apply(&xt).unwrap().v.to_f32(), &want);
                    assert!(
                        err <= tol,
                        "{precision:?} stem {src:?}: relative error {err:.2e}"
                    );
                }
            });
        }
    });
}

/// A dropped activation's buffer is what the next activation of its type
/// and about its size gets (no fresh pages), the smallest one that holds it,
/// and never one more than 4x too large.
#[test]
fn dropped_buffers_are_reused_best_fit() {
    // Sizes no other test uses, so that concurrent tests take none of these.
    let (small, large) = (1_234_567, 2_345_678);
    let a = buffers::take(Dt::F32, small);
    let b = buffers::take(Dt::F32, large);
    let ptr = |d: &Data| d.ptr() as usize;
    let (pa, pb) = (ptr(&a), ptr(&b));
    drop(a);
    drop(b);
    let c = buffers::take(Dt::F32, small - 7);
    assert_eq!(ptr(&c), pa, "the smallest kept buffer that holds it");
    let d = buffers::take(Dt::F32, large - 7);
    assert_eq!(ptr(&d), pb);
    let e = buffers::take(Dt::Bf16, small);
    assert_ne!(ptr(&e), pa, "another element type never shares");
    drop(d);
    let tiny = buffers::take(Dt::F32, large / 5);
    assert_ne!(ptr(&tiny), pb, "more than 4x its size: not pinned");
    assert!(
        c.is_empty() && tiny.is_empty(),
        "taken buffers hold nothing yet"
    );
}

/// A convolution into a reused buffer (one that held another input's
/// output) gives the bits it gives into a fresh one: every destination
/// element is written, none read.
#[test]
fn a_reused_buffer_gives_the_bits_of_a_fresh_one() {
    let src = [1, 16, 4, 6, 5];
    let (oc, k) = (24, [3, 3, 3]);
    let [n, c, d, h, w] = src;
    let wt = seq(oc * c * 27, 5, 0.02);
    let b = seq(oc, 3, 0.1);
    let shape = relu_conv(src, oc, k, [1; 3], [1; 3], [1; 3], Precision::F32, Dt::F32);
    let conv = DnnlConv::new(shape, &wt, &b).unwrap();
    let x = to_ndhwc(&seq(n * c * d * h * w, 7, 0.05), src);
    let other = to_ndhwc(&seq(n * c * d * h * w, 11, 0.5), src);
    let first = f32s(conv.apply(&Data::F32(x.clone())).unwrap());
    for _ in 0..3 {
        drop(conv.apply(&Data::F32(other.clone())).unwrap());
        let again = f32s(conv.apply(&Data::F32(x.clone())).unwrap());
        assert!(
            first
                .iter()
                .zip(&again)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
    }
    let (want, _) = candle_conv_ndhwc(
        &seq(n * c * d * h * w, 7, 0.05),
        src,
        &wt,
        &b,
        k,
        [1; 3],
        [1; 3],
        [1; 3],
    );
    assert!(rel_err(&first, &want) <= 1e-5);
}

/// An input tensor's elements reach oneDNN in row-major order, whether the
/// tensor is contiguous, a transposed view or a narrowed one.
#[test]
fn a_tensors_elements_are_copied_in_row_major_order() {
    let dev = Device::Cpu;
    let x = Tensor::arange(0f32, 24.0, &dev)
        .unwrap()
        .reshape((2, 3, 4))
        .unwrap();
    for t in [
        x.clone(),
        x.transpose(1, 2).unwrap(),
        x.narrow(2, 1, 2).unwrap(),
    ] {
        let want = t.flatten_all().unwrap().to_vec1::<f32>().unwrap();
        assert_eq!(f32s(Data::copy_of(&t).unwrap()), want);
    }
}
