//! 3D max pooling for candle.
//!
//! - [`MaxPool3d`]: kernel = stride, no padding, floor (C3D, Table 3.2), built
//!   from candle ops (narrow, reshape, max over a dimension), so candle's
//!   autograd gives the backward pass.
//! - [`max_pool3d_same`]: any kernel and stride with TensorFlow's "SAME"
//!   padding, where padded cells never win (I3D); inference only.

use candle_core::{Module, Tensor};
use rayon::prelude::*;

use crate::conv3d::tf_same_pad;

/// Max over windows along one axis of `x` viewed as `[outer, n, inner]`:
/// output `[outer, ceil(n / s), inner]`, window `o` covering
/// `o * s - pad .. o * s - pad + k` clipped to `0..n`.
fn max_axis(x: &[f32], outer: usize, n: usize, inner: usize, k: usize, s: usize) -> Vec<f32> {
    let (pad, _) = tf_same_pad(k, s, n);
    let on = n.div_ceil(s);
    let mut out = vec![f32::NEG_INFINITY; outer * on * inner];
    out.par_chunks_mut(on * inner)
        .zip(x.par_chunks(n * inner))
        .for_each(|(dst, src)| {
            for o in 0..on {
                let lo = (o * s).saturating_sub(pad);
                let hi = (o * s + k).saturating_sub(pad).min(n);
                let row = &mut dst[o * inner..(o + 1) * inner];
                for j in lo..hi {
                    for (d, v) in row.iter_mut().zip(&src[j * inner..(j + 1) * inner]) {
                        *d = d.max(*v);
                    }
                }
            }
        });
    out
}

/// Max pooling `[b, c, t, h, w]` with window `kernel`, `stride` and
/// TensorFlow's "SAME" padding (output `ceil(n / s)` per axis; padded cells
/// act as -inf), as `flax.linen.max_pool(..., padding="SAME")`. The window is
/// a box, so it pools one axis at a time.
pub fn max_pool3d_same(
    x: &Tensor,
    kernel: (usize, usize, usize),
    stride: (usize, usize, usize),
) -> candle_core::Result<Tensor> {
    let (b, c, t, h, w) = x.dims5()?;
    if [kernel.0, kernel.1, kernel.2, stride.0, stride.1, stride.2].contains(&0) {
        candle_core::bail!("max_pool3d_same: zero kernel or stride");
    }
    let v = x.flatten_all()?.to_vec1::<f32>()?;
    let v = max_axis(&v, b * c * t * h, w, 1, kernel.2, stride.2);
    let wo = w.div_ceil(stride.2);
    let v = max_axis(&v, b * c * t, h, wo, kernel.1, stride.1);
    let ho = h.div_ceil(stride.1);
    let v = max_axis(&v, b * c, t, ho * wo, kernel.0, stride.0);
    let to = t.div_ceil(stride.0);
    Tensor::from_vec(v, (b, c, to, ho, wo), x.device())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MaxPool3dConfig {
    /// (t, h, w) window; the stride equals the window (all C3D pools, Table 3.2).
    pub kernel: (usize, usize, usize),
}

#[derive(Debug, Clone, Copy)]
pub struct MaxPool3d {
    pub config: MaxPool3dConfig,
}

pub fn max_pool3d(kernel: (usize, usize, usize)) -> MaxPool3d {
    MaxPool3d {
        config: MaxPool3dConfig { kernel },
    }
}

impl Module for MaxPool3d {
    /// `[b, c, t, h, w]` -> `[b, c, t/kt, h/kh, w/kw]` (floor).
    fn forward(&self, x: &Tensor) -> candle_core::Result<Tensor> {
        let (b, c, t, h, w) = x.dims5()?;
        let (kt, kh, kw) = self.config.kernel;
        let (to, ho, wo) = (t / kt, h / kh, w / kw);
        if to == 0 || ho == 0 || wo == 0 {
            candle_core::bail!(
                "max_pool3d: input {:?} smaller than window {:?}",
                x.dims(),
                self.config.kernel
            );
        }
        // Floor semantics: drop the remainder, as Keras/PyTorch do without padding.
        let x = x
            .narrow(2, 0, to * kt)?
            .narrow(3, 0, ho * kh)?
            .narrow(4, 0, wo * kw)?;
        let x = x
            .contiguous()?
            .reshape(vec![b * c, to, kt, ho, kh, wo, kw])?;
        x.max(6)?.max(4)?.max(2)?.reshape((b, c, to, ho, wo))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{Device, Var};

    #[test]
    fn hand_worked_2x2x2() {
        // values 0..16 in a 2x2x4 (t,h,w) block: windows over w pairs
        let x = Tensor::arange(0f32, 16.0, &Device::Cpu)
            .unwrap()
            .reshape((1, 1, 2, 2, 4))
            .unwrap();
        let y = max_pool3d((2, 2, 2)).forward(&x).unwrap();
        assert_eq!(
            y.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
            vec![13.0, 15.0]
        );
        let y = max_pool3d((1, 2, 2)).forward(&x).unwrap();
        assert_eq!(
            y.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
            vec![5.0, 7.0, 13.0, 15.0]
        );
    }

    #[test]
    fn odd_sizes_floor() {
        let x = Tensor::arange(0f32, 27.0, &Device::Cpu)
            .unwrap()
            .reshape((1, 1, 3, 3, 3))
            .unwrap();
        let y = max_pool3d((2, 2, 2)).forward(&x).unwrap();
        assert_eq!(y.dims(), &[1, 1, 1, 1, 1]);
        assert_eq!(
            y.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
            vec![13.0]
        ); // max of [0..2)^3
    }

    /// The definition: max over the window's cells inside the input.
    fn naive_same(x: &[f32], d: [usize; 3], k: [usize; 3], s: [usize; 3]) -> Vec<f32> {
        let pads: Vec<usize> = (0..3).map(|i| tf_same_pad(k[i], s[i], d[i]).0).collect();
        let o: Vec<usize> = (0..3).map(|i| d[i].div_ceil(s[i])).collect();
        let mut out = vec![];
        for a in 0..o[0] {
            for bb in 0..o[1] {
                for cc in 0..o[2] {
                    let mut m = f32::NEG_INFINITY;
                    for i in 0..k[0] {
                        for j in 0..k[1] {
                            for l in 0..k[2] {
                                let (p, q, r) = (
                                    (a * s[0] + i) as isize - pads[0] as isize,
                                    (bb * s[1] + j) as isize - pads[1] as isize,
                                    (cc * s[2] + l) as isize - pads[2] as isize,
                                );
                                if p >= 0 && q >= 0 && r >= 0 {
                                    let (p, q, r) = (p as usize, q as usize, r as usize);
                                    if p < d[0] && q < d[1] && r < d[2] {
                                        m = m.max(x[(p * d[1] + q) * d[2] + r]);
                                    }
                                }
                            }
                        }
                    }
                    out.push(m);
                }
            }
        }
        out
    }

    #[test]
    fn same_padding_matches_the_definition() {
        for (d, k, s) in [
            ([4, 7, 6], [1, 3, 3], [1, 2, 2]),
            ([5, 5, 5], [3, 3, 3], [2, 2, 2]),
            ([3, 4, 5], [2, 2, 2], [2, 2, 2]),
            ([4, 6, 3], [3, 3, 3], [1, 1, 1]),
        ] {
            let n = d[0] * d[1] * d[2];
            // negative values too, so a padded zero would be caught
            let v: Vec<f32> = (0..n).map(|i| ((i * 53 % 29) as f32) - 20.0).collect();
            let x = Tensor::from_vec(v.clone(), (1, 1, d[0], d[1], d[2]), &Device::Cpu).unwrap();
            let y = max_pool3d_same(&x, (k[0], k[1], k[2]), (s[0], s[1], s[2])).unwrap();
            let got = y.flatten_all().unwrap().to_vec1::<f32>().unwrap();
            assert_eq!(got, naive_same(&v, d, k, s), "{d:?} {k:?} {s:?}");
        }
    }

    #[test]
    fn same_padding_hand_worked() {
        // 1x1x4 row [-1, -5, -2, -7], window 3, stride 2: pad (0, 1):
        // windows {-1,-5,-2} and {-2,-7,pad}: -1 and -2 (a zero pad would give 0).
        let x = Tensor::new(&[-1f32, -5.0, -2.0, -7.0], &Device::Cpu)
            .unwrap()
            .reshape((1, 1, 1, 1, 4))
            .unwrap();
        let y = max_pool3d_same(&x, (1, 1, 3), (1, 1, 2)).unwrap();
        assert_eq!(
            y.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
            vec![-1.0, -2.0]
        );
    }

    #[test]
    fn gradient_flows_to_the_maximum_only() {
        let x = Var::from_tensor(
            &Tensor::arange(0f32, 8.0, &Device::Cpu)
                .unwrap()
                .reshape((1, 1, 2, 2, 2))
                .unwrap(),
        )
        .unwrap();
        let y = max_pool3d((2, 2, 2)).forward(x.as_tensor()).unwrap();
        let g = y.sum_all().unwrap().backward().unwrap();
        let gx = g
            .get(x.as_tensor())
            .unwrap()
            .flatten_all()
            .unwrap()
            .to_vec1::<f32>()
            .unwrap();
        assert_eq!(gx, vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    }
}
