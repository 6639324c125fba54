//! Clip preprocessing as the thesis did it (§3.3.4, Fig 3.5): N_f frames
//! sampled uniformly over the whole clip, each resized bilinearly straight to
//! `size` x `size`, RGB scaled to [0, 1]; optional resize-then-centre-crop and
//! mean subtraction (the Sports-1M C3D weights expect a 128x171 resize, a
//! centre crop to 112 and their mean).
//!
//! Temporal sampling: frame `i` of `N_f` is `round(i * (n - 1) / (N_f - 1))`,
//! so the first and last frames are always included (the end of a
//! demonstration carries the task's outcome). A clip shorter than N_f repeats
//! frames uniformly by the same formula.

use candle_core::{Device, Tensor};
use image::RgbImage;

use o2a_data::Clip;

/// Preprocessing options.
#[derive(Debug, Clone, PartialEq)]
pub struct Preprocess {
    /// N_f (thesis: 16).
    pub frames: usize,
    /// Output side (thesis: 112).
    pub size: usize,
    /// Resize to (height, width) before a centre crop to `size`; `None`
    /// resizes straight to `size` (the thesis's default).
    pub resize_then_crop: Option<(usize, usize)>,
    /// Per-channel mean subtracted after scaling to [0, 255] / `scale`.
    pub mean: Option<[f32; 3]>,
    /// Pixel values are divided by this (255 gives [0, 1]; 1 keeps 0..255 as
    /// the Sports-1M weights expect).
    pub scale: f32,
}

impl Default for Preprocess {
    fn default() -> Self {
        Preprocess {
            frames: 16,
            size: 112,
            resize_then_crop: None,
            mean: None,
            scale: 255.0,
        }
    }
}

/// Indices of the `nf` frames sampled from a clip of `n` frames.
pub fn sample_indices(n: usize, nf: usize) -> Vec<usize> {
    if n == 0 || nf == 0 {
        return vec![];
    }
    if nf == 1 {
        return vec![0];
    }
    (0..nf)
        .map(|i| ((i * (n - 1)) as f64 / (nf - 1) as f64).round() as usize)
        .collect()
}

/// Bilinear resize with half-pixel centres and no antialiasing (OpenCV's
/// `INTER_LINEAR`), returning `[3][h][w]` floats in 0..255.
pub fn resize_bilinear(img: &RgbImage, out_h: usize, out_w: usize) -> Vec<f32> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let mut out = vec![0f32; 3 * out_h * out_w];
    let sy = h as f32 / out_h as f32;
    let sx = w as f32 / out_w as f32;
    let raw = img.as_raw();
    for oy in 0..out_h {
        let fy = ((oy as f32 + 0.5) * sy - 0.5).max(0.0);
        let y0 = (fy.floor() as usize).min(h - 1);
        let y1 = (y0 + 1).min(h - 1);
        let dy = fy - y0 as f32;
        for ox in 0..out_w {
            let fx = ((ox as f32 + 0.5) * sx - 0.5).max(0.0);
            let x0 = (fx.floor() as usize).min(w - 1);
            let x1 = (x0 + 1).min(w - 1);
            let dx = fx - x0 as f32;
            for c in 0..3 {
                let p = |x: usize, y: usize| raw[(y * w + x) * 3 + c] as f32;
                let top = p(x0, y0) * (1.0 - dx) + p(x1, y0) * dx;
                let bot = p(x0, y1) * (1.0 - dx) + p(x1, y1) * dx;
                out[(c * out_h + oy) * out_w + ox] = top * (1.0 - dy) + bot * dy;
            }
        }
    }
    out
}

/// A clip as the network's input: `[3, N_f, size, size]` (no batch dimension).
pub fn clip_to_tensor(clip: &Clip, p: &Preprocess, device: &Device) -> candle_core::Result<Tensor> {
    if clip.is_empty() {
        candle_core::bail!("{}: the clip has no frames", clip.source.display());
    }
    let s = p.size;
    let plane = s * s;
    let mut data = vec![0f32; 3 * p.frames * plane];
    for (ti, &fi) in sample_indices(clip.len(), p.frames).iter().enumerate() {
        let img = &clip.frames[fi];
        let chw = match p.resize_then_crop {
            None => resize_bilinear(img, s, s),
            Some((rh, rw)) => {
                let big = resize_bilinear(img, rh, rw);
                let (oy, ox) = ((rh.saturating_sub(s)) / 2, (rw.saturating_sub(s)) / 2);
                let mut v = vec![0f32; 3 * plane];
                for c in 0..3 {
                    for y in 0..s.min(rh) {
                        for x in 0..s.min(rw) {
                            v[(c * s + y) * s + x] = big[(c * rh + y + oy) * rw + x + ox];
                        }
                    }
                }
                v
            }
        };
        for c in 0..3 {
            let m = p.mean.map(|m| m[c]).unwrap_or(0.0);
            let dst = &mut data[(c * p.frames + ti) * plane..][..plane];
            for (d, v) in dst.iter_mut().zip(&chw[c * plane..(c + 1) * plane]) {
                *d = (*v - m) / p.scale;
            }
        }
    }
    Tensor::from_vec(data, (3, p.frames, s, s), device)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_sampling_covers_the_clip() {
        assert_eq!(
            sample_indices(31, 16),
            (0..16).map(|i| 2 * i).collect::<Vec<_>>()
        );
        let idx = sample_indices(142, 16);
        assert_eq!((idx[0], idx[15]), (0, 141));
        // round(i*141/15): 9.4 -> 9, 18.8 -> 19
        assert_eq!(&idx[..3], &[0, 9, 19]);
        // shorter clips repeat frames uniformly
        assert_eq!(sample_indices(4, 8), vec![0, 0, 1, 1, 2, 2, 3, 3]);
        assert_eq!(sample_indices(1, 3), vec![0, 0, 0]);
    }

    #[test]
    fn bilinear_hand_worked() {
        // 2x1 image, left 0, right 100, upsampled to 4x1: half-pixel centres give
        // x = -0.25 (clamped to 0), 0.25, 0.75, 1.25 (clamped) -> 0, 25, 75, 100.
        let mut img = RgbImage::new(2, 1);
        img.put_pixel(0, 0, image::Rgb([0, 0, 0]));
        img.put_pixel(1, 0, image::Rgb([100, 50, 10]));
        let v = resize_bilinear(&img, 1, 4);
        assert_eq!(&v[0..4], &[0.0, 25.0, 75.0, 100.0]);
        assert_eq!(&v[4..8], &[0.0, 12.5, 37.5, 50.0]);
        // downsampling 4 -> 2 averages pixel pairs (x = 0.5, 2.5)
        let mut img = RgbImage::new(4, 1);
        for (x, g) in [0u8, 10, 20, 30].iter().enumerate() {
            img.put_pixel(x as u32, 0, image::Rgb([*g, 0, 0]));
        }
        assert_eq!(&resize_bilinear(&img, 1, 2)[0..2], &[5.0, 25.0]);
    }

    #[test]
    fn tensor_layout_and_scaling() {
        let frames: Vec<RgbImage> = (0..3u8)
            .map(|i| RgbImage::from_pixel(4, 4, image::Rgb([i * 100, 51, 255])))
            .collect();
        let clip = Clip {
            frames,
            source: "mem".into(),
        };
        let p = Preprocess {
            frames: 5,
            size: 2,
            ..Default::default()
        };
        let t = clip_to_tensor(&clip, &p, &Device::Cpu).unwrap();
        assert_eq!(t.dims(), &[3, 5, 2, 2]);
        let v = t.flatten_all().unwrap().to_vec1::<f32>().unwrap();
        // red channel, frames sampled 0,1(0.5 rounds to 1... round(0.5)=1),1,2(1.5->2),2
        let reds: Vec<f32> = (0..5).map(|f| v[f * 4]).collect();
        let want: Vec<f32> = [0u8, 1, 1, 2, 2]
            .iter()
            .map(|&i| (i as f32 * 100.0) / 255.0)
            .collect();
        assert_eq!(reds, want);
        assert_eq!(v[5 * 4], 51.0 / 255.0); // green
        assert_eq!(v[2 * 5 * 4], 1.0); // blue
        let pm = Preprocess {
            mean: Some([10.0, 20.0, 30.0]),
            scale: 1.0,
            ..p
        };
        let v = clip_to_tensor(&clip, &pm, &Device::Cpu)
            .unwrap()
            .flatten_all()
            .unwrap()
            .to_vec1::<f32>()
            .unwrap();
        assert_eq!(v[5 * 4], 31.0);
    }
}
