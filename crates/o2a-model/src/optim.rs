//! Adagrad (Duchi et al., 2011), the optimiser of thesis Table 3.3; candle-nn
//! 0.11 has SGD and AdamW only.
//!
//! `G += g^2; theta -= lr * g / (sqrt(G) + eps)`, with Keras's defaults
//! (initial accumulator 0, eps 1e-7), as the thesis's Keras code used.

use candle_core::{Tensor, Var};
use candle_nn::Optimizer;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamsAdagrad {
    pub lr: f64,
    pub eps: f64,
    pub initial_accumulator: f64,
}

impl Default for ParamsAdagrad {
    /// Table 3.3: learning rate 0.001.
    fn default() -> Self {
        ParamsAdagrad {
            lr: 0.001,
            eps: 1e-7,
            initial_accumulator: 0.0,
        }
    }
}

#[derive(Debug)]
pub struct Adagrad {
    vars: Vec<(Var, Var)>,
    params: ParamsAdagrad,
}

impl Adagrad {
    /// The accumulators, in the order of the variables (for checkpoints).
    pub fn accumulators(&self) -> Vec<&Tensor> {
        self.vars.iter().map(|(_, g)| g.as_tensor()).collect()
    }

    /// Restores accumulators saved by [`Adagrad::accumulators`].
    pub fn set_accumulators(&mut self, acc: &[Tensor]) -> candle_core::Result<()> {
        if acc.len() != self.vars.len() {
            candle_core::bail!(
                "{} accumulators for {} variables",
                acc.len(),
                self.vars.len()
            );
        }
        for ((_, g), a) in self.vars.iter().zip(acc) {
            g.set(a)?;
        }
        Ok(())
    }
}

impl Optimizer for Adagrad {
    type Config = ParamsAdagrad;

    fn new(vars: Vec<Var>, params: ParamsAdagrad) -> candle_core::Result<Self> {
        let vars = vars
            .into_iter()
            .filter(|v| v.dtype().is_float())
            .map(|v| {
                let acc = (v.as_tensor().zeros_like()? + params.initial_accumulator)?;
                Ok((v, Var::from_tensor(&acc)?))
            })
            .collect::<candle_core::Result<Vec<_>>>()?;
        Ok(Adagrad { vars, params })
    }

    fn learning_rate(&self) -> f64 {
        self.params.lr
    }

    fn set_learning_rate(&mut self, lr: f64) {
        self.params.lr = lr;
    }

    fn step(&mut self, grads: &candle_core::backprop::GradStore) -> candle_core::Result<()> {
        for (var, acc) in &self.vars {
            if let Some(g) = grads.get(var) {
                let new_acc = (acc.as_tensor() + g.sqr()?)?;
                let update = (g / (new_acc.sqrt()? + self.params.eps)?)?;
                var.set(&(var.as_tensor() - (update * self.params.lr)?)?)?;
                acc.set(&new_acc)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;

    /// Hand-worked: one parameter x = 1, loss x^2 (gradient 2x), lr 0.1:
    /// step 1: G = 4, x = 1 - 0.1 * 2 / 2 = 0.9;
    /// step 2: g = 1.8, G = 7.24, x = 0.9 - 0.1 * 1.8 / sqrt(7.24) = 0.833104...
    #[test]
    fn hand_worked_steps() {
        let x = Var::new(&[1.0f64], &Device::Cpu).unwrap();
        let mut opt = Adagrad::new(
            vec![x.clone()],
            ParamsAdagrad {
                lr: 0.1,
                eps: 0.0,
                initial_accumulator: 0.0,
            },
        )
        .unwrap();
        for want in [0.9, 0.9 - 0.1 * 1.8 / 7.24f64.sqrt()] {
            let loss = x.as_tensor().sqr().unwrap().sum_all().unwrap();
            opt.backward_step(&loss).unwrap();
            let got = x.as_tensor().to_vec1::<f64>().unwrap()[0];
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }

    #[test]
    fn minimises_a_quadratic() {
        let x = Var::new(&[3.0f32, -2.0], &Device::Cpu).unwrap();
        let mut opt = Adagrad::new(
            vec![x.clone()],
            ParamsAdagrad {
                lr: 0.5,
                ..Default::default()
            },
        )
        .unwrap();
        for _ in 0..500 {
            let loss = x.as_tensor().sqr().unwrap().sum_all().unwrap();
            opt.backward_step(&loss).unwrap();
        }
        let v = x.as_tensor().to_vec1::<f32>().unwrap();
        assert!(v.iter().all(|a| a.abs() < 1e-2), "{v:?}");
    }
}
