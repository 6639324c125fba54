//! Unit tests of `dnnl.rs`.

use super::*;
use crate::conv3d::{Conv3d, Conv3dConfig};
use candle_core::Module;

fn seq(n: usize, k: usize, scale: f32) -> Vec<f32> {
    (0..n)
        .map(|i| (((i * k) % 23) as f32 - 11.0) * scale)
        .collect()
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
        let dev = Device::Cpu;
        let conv = Conv3d::new(
            Tensor::from_vec(wt.clone(), (oc, c, k[0], k[1], k[2]), &dev).unwrap(),
            Some(Tensor::from_vec(b.clone(), oc, &dev).unwrap()),
            Conv3dConfig {
                padding: (pl[0], pl[1], pl[2]),
                padding_after: Some((pr[0], pr[1], pr[2])),
                stride: (s[0], s[1], s[2]),
            },
        );
        let want = conv
            .forward(&Tensor::from_vec(x.clone(), (n, c, d, h, w), &dev).unwrap())
            .unwrap()
            .relu()
            .unwrap();
        let dims: Vec<usize> = want.dims().to_vec();
        let want = to_ndhwc(
            &want.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
            [dims[0], dims[1], dims[2], dims[3], dims[4]],
        );
        let scale = want.iter().fold(0f32, |m, v| m.max(v.abs()));
        for (precision, tol) in [(Precision::F32, 1e-5), (Precision::Bf16, 2e-2)] {
            let shape = ConvShape {
                src,
                out_channels: oc,
                kernel: k,
                stride: s,
                pad_before: pl,
                pad_after: pr,
                act: Activation::Relu,
                groups: 1,
                precision,
            };
            let conv = DnnlConv::new(shape, &wt, &b).unwrap();
            assert_eq!(conv.dst_dims.to_vec(), dims);
            let mut got = vec![0f32; want.len()];
            conv.run(&to_ndhwc(&x, src), &mut got).unwrap();
            let err = got
                .iter()
                .zip(&want)
                .fold(0f32, |m, (g, w)| m.max((g - w).abs()))
                / scale;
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
        )
        .unwrap();
        assert_eq!(p.dst_dims.to_vec(), wd);
        let mut got = vec![0f32; want.len()];
        p.run(&to_ndhwc(&x, src), &mut got).unwrap();
        assert_eq!(got, want, "{src:?} {k:?} {st:?}");
    }
}

/// Two threads running different convolutions at once get the results
/// each gets alone (Debian's oneDNN shares one scratchpad between
/// primitives unless each brings its own).
#[test]
fn concurrent_convolutions_do_not_interfere() {
    let shapes = [
        ([1, 64, 8, 28, 28], 96, Precision::Bf16),
        ([1, 96, 4, 14, 14], 128, Precision::Bf16),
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
            };
            let c =
                DnnlConv::new(shape, &seq(oc * src[1] * 27, 5, 0.02), &seq(oc, 3, 0.1)).unwrap();
            let x = seq(src.iter().product(), 7, 0.05);
            (c, x)
        })
        .collect();
    let alone: Vec<Vec<f32>> = convs
        .iter()
        .map(|(c, x)| {
            let mut y = vec![0f32; c.dst_dims.iter().product()];
            c.run(x, &mut y).unwrap();
            y
        })
        .collect();
    std::thread::scope(|s| {
        for ((c, x), want) in convs.iter().zip(&alone) {
            s.spawn(move || {
                for _ in 0..20 {
                    let mut y = vec![0f32; c.dst_dims.iter().product()];
                    c.run(x, &mut y).unwrap();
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
    };
    assert!(DnnlConv::new(shape, &[0.0; 5], &[0.0; 2]).is_err());
    let conv = DnnlConv::new(shape, &[0.0; 108], &[0.0; 2]).unwrap();
    let mut out = vec![0f32; 54];
    assert!(
        conv.run(&[0.0; 10], &mut out)
            .unwrap_err()
            .contains("buffers")
    );
}
