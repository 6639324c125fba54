//! 3D max pooling for candle (kernel = stride, no padding, floor), built from
//! candle ops (narrow, reshape, max over a dimension), so candle's autograd
//! gives the backward pass.

use candle_core::{Module, Tensor};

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
