//! Small fully connected networks with hand-written backward passes and Adam,
//! for DDPG's actor and critic (thesis Figs 4.4–4.5).
//!
//! Why not candle: at DDPG's sizes (batch 64, 400 and 300 units) candle's
//! per-op dispatch and allocation dominate; a prototype on this machine
//! measured about 15 ms per DDPG update, and the Chapter 4 protocol runs tens
//! of thousands of updates per experiment. These layers are plain `ndarray`
//! matrix products (the `matrixmultiply` kernels) with the backward written
//! out; `o2a bench ddpg` measures one update, and the tests check the
//! gradients by finite differences.

use ndarray::{Array1, Array2, ArrayView2, Axis, s};

/// `a · b` through the `gemm` crate (the kernels candle uses, with the
/// `x86-v4` feature), single-threaded: the learner parallelises over runs.
/// Strides are passed through, so transposed views cost nothing.
pub fn mm(a: ArrayView2<f32>, b: ArrayView2<f32>) -> Array2<f32> {
    let (m, k) = a.dim();
    let (k2, n) = b.dim();
    assert_eq!(k, k2, "matmul shapes {:?} x {:?}", a.dim(), b.dim());
    let mut out = Array2::<f32>::zeros((m, n));
    if m == 0 || n == 0 {
        return out;
    }
    let (a_rs, a_cs) = (a.strides()[0], a.strides()[1]);
    let (b_rs, b_cs) = (b.strides()[0], b.strides()[1]);
    // SAFETY: the pointers and strides describe the live views `a`, `b` and
    // the freshly allocated row-major `out` of the asserted shapes.
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            out.as_mut_ptr(),
            1,
            n as isize,
            false,
            a.as_ptr(),
            a_cs,
            a_rs,
            b.as_ptr(),
            b_cs,
            b_rs,
            0.0,
            1.0,
            false,
            false,
            false,
            gemm::Parallelism::None,
        );
    }
    out
}
use rand::Rng;
use serde::{Deserialize, Serialize};

/// `y = x W + b`, `W` is `[in, out]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dense {
    pub w: Array2<f32>,
    pub b: Array1<f32>,
}

/// Gradients of a [`Dense`] layer.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseGrad {
    pub w: Array2<f32>,
    pub b: Array1<f32>,
}

impl Dense {
    /// Uniform ±`bound` weights and biases (DDPG's fan-in initialisation
    /// uses `bound = 1/sqrt(fan_in)`; its output layers ±3e-3).
    pub fn uniform(n_in: usize, n_out: usize, bound: f32, rng: &mut impl Rng) -> Self {
        let w = Array2::from_shape_fn((n_in, n_out), |_| rng.random_range(-bound..=bound));
        let b = Array1::from_shape_fn(n_out, |_| rng.random_range(-bound..=bound));
        Dense { w, b }
    }

    /// Fan-in initialisation, ±1/sqrt(n_in).
    pub fn fan_in(n_in: usize, n_out: usize, rng: &mut impl Rng) -> Self {
        Self::uniform(n_in, n_out, 1.0 / (n_in as f32).sqrt(), rng)
    }

    pub fn forward(&self, x: ArrayView2<f32>) -> Array2<f32> {
        let mut y = mm(x, self.w.view());
        y += &self.b;
        y
    }

    /// Backward of `forward(x)` given `dy`: parameter gradients and `dx`.
    pub fn backward(&self, x: ArrayView2<f32>, dy: ArrayView2<f32>) -> (DenseGrad, Array2<f32>) {
        let gw = mm(x.t(), dy);
        let gb = dy.sum_axis(Axis(0));
        let dx = mm(dy, self.w.t());
        (DenseGrad { w: gw, b: gb }, dx)
    }

    /// `dx` only (when the layer's parameters are not being trained).
    pub fn backward_input(&self, dy: ArrayView2<f32>) -> Array2<f32> {
        mm(dy, self.w.t())
    }

    /// Soft update towards `src`: `θ' ← τ θ + (1 − τ) θ'` (Eqs 4.5–4.6).
    pub fn soft_update(&mut self, src: &Dense, tau: f32) {
        match (self.w.as_slice_mut(), src.w.as_slice()) {
            (Some(t), Some(s)) => elementwise::soft(t, s, tau),
            _ => self.w.zip_mut_with(&src.w, |t, &s| soft_element(t, s, tau)),
        }
        match (self.b.as_slice_mut(), src.b.as_slice()) {
            (Some(t), Some(s)) => elementwise::soft(t, s, tau),
            _ => self.b.zip_mut_with(&src.b, |t, &s| soft_element(t, s, tau)),
        }
    }

    pub fn num_params(&self) -> usize {
        self.w.len() + self.b.len()
    }
}

/// Softplus, `ln(1 + e^x) = max(x, 0) + ln(1 + e^-|x|)`, computed stably.
/// (`ln(1 + e)` rather than `ln_1p(e)`: glibc's `log1pf` took half of a DDPG
/// update; the absolute error of the plain form is below 1e-7.)
pub fn softplus(x: f32) -> f32 {
    x.max(0.0) + (1.0 + (-x.abs()).exp()).ln()
}

/// Softplus of every element and its derivative (the sigmoid), sharing one
/// exponential per element (four lanes at a time where `make setup` built
/// glibc's expf/logf in: [`crate::glibc_f32`], the same bits).
pub fn softplus_with_grad(z: &Array2<f32>) -> (Array2<f32>, Array2<f32>) {
    let mut h = Array2::zeros(z.raw_dim());
    let mut d = Array2::zeros(z.raw_dim());
    match (z.as_slice(), h.as_slice_mut(), d.as_slice_mut()) {
        (Some(zs), Some(hs), Some(ds)) => crate::glibc_f32::softplus_grad_into(zs, hs, ds),
        _ => ndarray::Zip::from(&mut h)
            .and(&mut d)
            .and(z)
            .for_each(|h, d, &x| (*h, *d) = crate::glibc_f32::softplus_and_grad(x)),
    }
    (h, d)
}

/// Softplus of every element (as [`softplus_with_grad`], without the
/// derivative).
pub fn softplus_all(mut z: Array2<f32>) -> Array2<f32> {
    match z.as_slice_mut() {
        Some(zs) => crate::glibc_f32::softplus_in_place(zs),
        None => z.mapv_inplace(softplus),
    }
    z
}

/// d softplus / dx = sigmoid(x).
pub fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

/// Adam (Kingma & Ba) for one [`Dense`] layer; β1 0.9, β2 0.999, ε 1e-8.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Adam {
    pub lr: f32,
    m_w: Array2<f32>,
    v_w: Array2<f32>,
    m_b: Array1<f32>,
    v_b: Array1<f32>,
    t: i32,
}

impl Adam {
    pub const BETA1: f32 = 0.9;
    pub const BETA2: f32 = 0.999;
    pub const EPS: f32 = 1e-8;

    pub fn new(layer: &Dense, lr: f32) -> Self {
        Adam {
            lr,
            m_w: Array2::zeros(layer.w.raw_dim()),
            v_w: Array2::zeros(layer.w.raw_dim()),
            m_b: Array1::zeros(layer.b.raw_dim()),
            v_b: Array1::zeros(layer.b.raw_dim()),
            t: 0,
        }
    }

    /// One descent step on `layer` with gradient `g` (of the loss to minimise).
    pub fn step(&mut self, layer: &mut Dense, g: &DenseGrad) {
        self.t += 1;
        let c1 = 1.0 - Self::BETA1.powi(self.t);
        let c2 = 1.0 - Self::BETA2.powi(self.t);
        let lr = self.lr;
        adam_update(&mut layer.w, &mut self.m_w, &mut self.v_w, &g.w, lr, c1, c2);
        adam_update(&mut layer.b, &mut self.m_b, &mut self.v_b, &g.b, lr, c1, c2);
    }
}

/// The Adam update, element-wise over arrays of any layout.
fn adam_update<D: ndarray::Dimension>(
    p: &mut ndarray::Array<f32, D>,
    m: &mut ndarray::Array<f32, D>,
    v: &mut ndarray::Array<f32, D>,
    g: &ndarray::Array<f32, D>,
    lr: f32,
    c1: f32,
    c2: f32,
) {
    if let (Some(ps), Some(ms), Some(vs), Some(gs)) = (
        p.as_slice_mut(),
        m.as_slice_mut(),
        v.as_slice_mut(),
        g.as_slice(),
    ) {
        return elementwise::adam(ps, ms, vs, gs, AdamStep { lr, c1, c2 });
    }
    ndarray::Zip::from(p)
        .and(m)
        .and(v)
        .and(g)
        .for_each(|p, m, v, &g| adam_element(p, m, v, g, AdamStep { lr, c1, c2 }));
}

/// One Adam step's learning rate and bias corrections `1 - β^t`.
#[derive(Debug, Clone, Copy)]
struct AdamStep {
    lr: f32,
    c1: f32,
    c2: f32,
}

#[inline(always)]
fn adam_element(p: &mut f32, m: &mut f32, v: &mut f32, g: f32, k: AdamStep) {
    let (b1, b2) = (Adam::BETA1, Adam::BETA2);
    let AdamStep { lr, c1, c2 } = k;
    *m = b1 * *m + (1.0 - b1) * g;
    *v = b2 * *v + (1.0 - b2) * g * g;
    *p -= lr * (*m / c1) / ((*v / c2).sqrt() + Adam::EPS);
}

#[inline(always)]
fn soft_element(t: &mut f32, s: f32, tau: f32) {
    *t = tau * s + (1.0 - tau) * *t;
}

/// Adam's and the soft update's element loops over contiguous slices,
/// compiled a second time for AVX2 (eight lanes where the baseline build has
/// four) and chosen at run time. Only IEEE additions, products, quotients
/// and square roots, never fused: the same bits at any width.
mod elementwise {
    use super::{AdamStep, adam_element, soft_element};

    #[inline(always)]
    fn adam_body(p: &mut [f32], m: &mut [f32], v: &mut [f32], g: &[f32], k: AdamStep) {
        for (((p, m), v), &g) in p.iter_mut().zip(m.iter_mut()).zip(v.iter_mut()).zip(g) {
            adam_element(p, m, v, g, k);
        }
    }

    #[inline(always)]
    fn soft_body(t: &mut [f32], s: &[f32], tau: f32) {
        for (t, &s) in t.iter_mut().zip(s) {
            soft_element(t, s, tau);
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn adam_avx2(p: &mut [f32], m: &mut [f32], v: &mut [f32], g: &[f32], k: AdamStep) {
        adam_body(p, m, v, g, k)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn soft_avx2(t: &mut [f32], s: &[f32], tau: f32) {
        soft_body(t, s, tau)
    }

    fn avx2() -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            std::arch::is_x86_feature_detected!("avx2")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    pub(super) fn adam(p: &mut [f32], m: &mut [f32], v: &mut [f32], g: &[f32], k: AdamStep) {
        assert!(p.len() == m.len() && p.len() == v.len() && p.len() == g.len());
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: AVX2 was detected.
            return unsafe { adam_avx2(p, m, v, g, k) };
        }
        adam_body(p, m, v, g, k)
    }

    pub(super) fn soft(t: &mut [f32], s: &[f32], tau: f32) {
        assert_eq!(t.len(), s.len());
        #[cfg(target_arch = "x86_64")]
        if avx2() {
            // SAFETY: AVX2 was detected.
            return unsafe { soft_avx2(t, s, tau) };
        }
        soft_body(t, s, tau)
    }
}

/// The actor of Fig 4.5: state → hidden1 (softplus) → hidden2 (softplus) →
/// action (tanh).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Actor {
    pub l1: Dense,
    pub l2: Dense,
    pub l3: Dense,
}

/// What the actor's backward needs from its forward.
pub struct ActorCache {
    x: Array2<f32>,
    /// softplus'(z1), softplus'(z2)
    d1: Array2<f32>,
    h1: Array2<f32>,
    d2: Array2<f32>,
    h2: Array2<f32>,
    a: Array2<f32>,
}

impl ActorCache {
    /// The actions the cached forward produced.
    pub fn action(&self) -> &Array2<f32> {
        &self.a
    }
}

impl Actor {
    pub fn new(n_state: usize, n_action: usize, hidden: [usize; 2], rng: &mut impl Rng) -> Self {
        Actor {
            l1: Dense::fan_in(n_state, hidden[0], rng),
            l2: Dense::fan_in(hidden[0], hidden[1], rng),
            l3: Dense::uniform(hidden[1], n_action, 3e-3, rng),
        }
    }

    pub fn forward(&self, x: ArrayView2<f32>) -> Array2<f32> {
        let h1 = softplus_all(self.l1.forward(x));
        let h2 = softplus_all(self.l2.forward(h1.view()));
        self.l3.forward(h2.view()).mapv(f32::tanh)
    }

    pub fn forward_cached(&self, x: ArrayView2<f32>) -> ActorCache {
        let (h1, d1) = softplus_with_grad(&self.l1.forward(x));
        let (h2, d2) = softplus_with_grad(&self.l2.forward(h1.view()));
        let a = self.l3.forward(h2.view()).mapv(f32::tanh);
        ActorCache {
            x: x.to_owned(),
            d1,
            h1,
            d2,
            h2,
            a,
        }
    }

    /// Parameter gradients given d(loss)/d(action).
    pub fn backward(&self, c: &ActorCache, da: ArrayView2<f32>) -> [DenseGrad; 3] {
        let dz3 = &da * &c.a.mapv(|a| 1.0 - a * a);
        let (g3, dh2) = self.l3.backward(c.h2.view(), dz3.view());
        let dz2 = dh2 * &c.d2;
        let (g2, dh1) = self.l2.backward(c.h1.view(), dz2.view());
        let dz1 = dh1 * &c.d1;
        let (g1, _) = self.l1.backward(c.x.view(), dz1.view());
        [g1, g2, g3]
    }

    pub fn layers_mut(&mut self) -> [&mut Dense; 3] {
        [&mut self.l1, &mut self.l2, &mut self.l3]
    }

    pub fn layers(&self) -> [&Dense; 3] {
        [&self.l1, &self.l2, &self.l3]
    }
}

/// The critic of Fig 4.4: a two-stream network, state → hidden1 (softplus);
/// [hidden1, action] → hidden2 (softplus) → Q (linear). The action enters at
/// the second layer, as the thesis describes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Critic {
    pub l1: Dense,
    pub l2: Dense,
    pub l3: Dense,
}

pub struct CriticCache {
    x: Array2<f32>,
    d1: Array2<f32>,
    cat: Array2<f32>,
    d2: Array2<f32>,
    h2: Array2<f32>,
}

impl Critic {
    pub fn new(n_state: usize, n_action: usize, hidden: [usize; 2], rng: &mut impl Rng) -> Self {
        Critic {
            l1: Dense::fan_in(n_state, hidden[0], rng),
            l2: Dense::fan_in(hidden[0] + n_action, hidden[1], rng),
            l3: Dense::uniform(hidden[1], 1, 3e-3, rng),
        }
    }

    fn concat(h1: &Array2<f32>, a: ArrayView2<f32>) -> Array2<f32> {
        let n = h1.nrows();
        let mut cat = Array2::zeros((n, h1.ncols() + a.ncols()));
        cat.slice_mut(s![.., ..h1.ncols()]).assign(h1);
        cat.slice_mut(s![.., h1.ncols()..]).assign(&a);
        cat
    }

    /// Q values `[n, 1]`.
    pub fn forward(&self, x: ArrayView2<f32>, a: ArrayView2<f32>) -> Array2<f32> {
        let h1 = softplus_all(self.l1.forward(x));
        let cat = Self::concat(&h1, a);
        let h2 = softplus_all(self.l2.forward(cat.view()));
        self.l3.forward(h2.view())
    }

    pub fn forward_cached(
        &self,
        x: ArrayView2<f32>,
        a: ArrayView2<f32>,
    ) -> (Array2<f32>, CriticCache) {
        let (h1, d1) = softplus_with_grad(&self.l1.forward(x));
        let cat = Self::concat(&h1, a);
        let (h2, d2) = softplus_with_grad(&self.l2.forward(cat.view()));
        let q = self.l3.forward(h2.view());
        (
            q,
            CriticCache {
                x: x.to_owned(),
                d1,
                cat,
                d2,
                h2,
            },
        )
    }

    /// Parameter gradients given d(loss)/dQ, and d(loss)/d(action).
    pub fn backward(&self, c: &CriticCache, dq: ArrayView2<f32>) -> ([DenseGrad; 3], Array2<f32>) {
        let (g3, dh2) = self.l3.backward(c.h2.view(), dq);
        let dz2 = dh2 * &c.d2;
        let (g2, dcat) = self.l2.backward(c.cat.view(), dz2.view());
        let n_h1 = c.d1.ncols();
        let da = dcat.slice(s![.., n_h1..]).to_owned();
        let dz1 = &dcat.slice(s![.., ..n_h1]) * &c.d1;
        let (g1, _) = self.l1.backward(c.x.view(), dz1.view());
        ([g1, g2, g3], da)
    }

    /// d(sum of Q)/d(action) only, scaled by `dq` (the actor's update needs
    /// no critic parameter gradients).
    pub fn action_gradient(&self, c: &CriticCache, dq: ArrayView2<f32>) -> Array2<f32> {
        let dh2 = self.l3.backward_input(dq);
        let dz2 = dh2 * &c.d2;
        let dcat = self.l2.backward_input(dz2.view());
        dcat.slice(s![.., c.d1.ncols()..]).to_owned()
    }

    pub fn layers_mut(&mut self) -> [&mut Dense; 3] {
        [&mut self.l1, &mut self.l2, &mut self.l3]
    }

    pub fn layers(&self) -> [&Dense; 3] {
        [&self.l1, &self.l2, &self.l3]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// Finite-difference check of the critic's and actor's backward passes
    /// (f64 reference via perturbing single weights).
    #[test]
    fn gradients_match_finite_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut critic = Critic::new(4, 2, [7, 5], &mut rng);
        // larger output weights so the check is not dominated by rounding
        critic.l3 = Dense::uniform(5, 1, 0.5, &mut rng);
        let x = Array2::from_shape_fn((6, 4), |_| rng.random_range(-1.0..1.0f32));
        let a = Array2::from_shape_fn((6, 2), |_| rng.random_range(-1.0..1.0f32));
        // loss = sum(Q^2)/2 -> dQ = Q
        let loss = |c: &Critic, a: &Array2<f32>| -> f64 {
            c.forward(x.view(), a.view())
                .iter()
                .map(|&q| 0.5 * (q as f64).powi(2))
                .sum()
        };
        let (q, cache) = critic.forward_cached(x.view(), a.view());
        let (grads, da) = critic.backward(&cache, q.view());
        let eps = 1e-2f32;
        for (li, (i, j)) in [(0, (1, 2)), (1, (8, 3)), (1, (3, 0)), (2, (4, 0))] {
            let mut c2 = critic.clone();
            c2.layers_mut()[li].w[[i, j]] += eps;
            let up = loss(&c2, &a);
            c2.layers_mut()[li].w[[i, j]] -= 2.0 * eps;
            let down = loss(&c2, &a);
            let fd = (up - down) / (2.0 * eps as f64);
            let an = grads[li].w[[i, j]] as f64;
            assert!(
                (fd - an).abs() < 2e-3 * (1.0 + fd.abs()),
                "critic l{li} w[{i},{j}]: fd {fd} vs {an}"
            );
        }
        let mut a2 = a.clone();
        a2[[2, 1]] += eps;
        let up = loss(&critic, &a2);
        a2[[2, 1]] -= 2.0 * eps;
        let down = loss(&critic, &a2);
        let fd = (up - down) / (2.0 * eps as f64);
        assert!((fd - da[[2, 1]] as f64).abs() < 2e-3 * (1.0 + fd.abs()));
        let da2 = critic.action_gradient(&cache, q.view());
        assert!((&da2 - &da).iter().all(|d| d.abs() < 1e-6));

        let mut actor = Actor::new(4, 2, [7, 5], &mut rng);
        actor.l3 = Dense::uniform(5, 2, 0.5, &mut rng);
        let aloss =
            |ac: &Actor| -> f64 { ac.forward(x.view()).iter().map(|&v| v as f64 * 0.7).sum() };
        let cache = actor.forward_cached(x.view());
        let da = Array2::from_elem((6, 2), 0.7f32);
        let grads = actor.backward(&cache, da.view());
        for (li, (i, j)) in [(0, (0, 1)), (1, (6, 4)), (2, (2, 1))] {
            let mut a2 = actor.clone();
            a2.layers_mut()[li].w[[i, j]] += eps;
            let up = aloss(&a2);
            a2.layers_mut()[li].w[[i, j]] -= 2.0 * eps;
            let down = aloss(&a2);
            let fd = (up - down) / (2.0 * eps as f64);
            let an = grads[li].w[[i, j]] as f64;
            assert!(
                (fd - an).abs() < 2e-3 * (1.0 + fd.abs()),
                "actor l{li}: fd {fd} vs {an}"
            );
        }
    }

    /// Adam's first step moves every parameter by lr against the gradient's sign.
    #[test]
    fn adam_first_step_is_lr_times_sign() {
        let mut l = Dense {
            w: Array2::zeros((2, 2)),
            b: Array1::zeros(2),
        };
        let mut opt = Adam::new(&l, 0.01);
        let g = DenseGrad {
            w: ndarray::arr2(&[[1.0, -2.0], [0.5, 0.0]]),
            b: ndarray::arr1(&[3.0, -0.1]),
        };
        opt.step(&mut l, &g);
        let expect_w = ndarray::arr2(&[[-0.01, 0.01], [-0.01, 0.0]]);
        assert!(
            (&l.w - &expect_w).iter().all(|d| d.abs() < 1e-6),
            "{:?}",
            l.w
        );
        assert!((l.b[0] + 0.01).abs() < 1e-6 && (l.b[1] - 0.01).abs() < 1e-6);
    }

    /// The slice loops (AVX2 where the CPU has it) give the per-element
    /// formulas' bits: nothing fused or reordered.
    #[test]
    fn elementwise_loops_match_the_per_element_formulas_bit_for_bit() {
        let n = 1003;
        let val = |i: usize, k: u32| {
            f32::from_bits(0x3000_0000 + (i as u32).wrapping_mul(2_654_435_761 ^ k) % 0x1800_0000)
                * if i % 3 == 0 { -1.0 } else { 1.0 }
        };
        let g: Vec<f32> = (0..n).map(|i| val(i, 1)).collect();
        let (mut p, mut m, mut v): (Vec<f32>, Vec<f32>, Vec<f32>) = (
            (0..n).map(|i| val(i, 2)).collect(),
            (0..n).map(|i| val(i, 3)).collect(),
            (0..n).map(|i| val(i, 4).abs()).collect(),
        );
        let (mut p2, mut m2, mut v2) = (p.clone(), m.clone(), v.clone());
        let k = AdamStep {
            lr: 1e-3,
            c1: 0.19,
            c2: 0.002,
        };
        elementwise::adam(&mut p, &mut m, &mut v, &g, k);
        for i in 0..n {
            adam_element(
                &mut p2[i],
                &mut m2[i],
                &mut v2[i],
                std::hint::black_box(g[i]),
                k,
            );
        }
        let bits = |x: &[f32]| x.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            (bits(&p), bits(&m), bits(&v)),
            (bits(&p2), bits(&m2), bits(&v2))
        );
        let mut t2 = p2.clone();
        elementwise::soft(&mut p2, &g, 1e-3);
        for i in 0..n {
            soft_element(&mut t2[i], std::hint::black_box(g[i]), 1e-3);
        }
        assert_eq!(bits(&p2), bits(&t2));
    }

    #[test]
    fn soft_update_is_convex_combination() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let src = Dense::fan_in(3, 2, &mut rng);
        let mut tgt = Dense::fan_in(3, 2, &mut rng);
        let before = tgt.clone();
        tgt.soft_update(&src, 0.001);
        for ((t, b), s) in tgt.w.iter().zip(&before.w).zip(&src.w) {
            assert!((t - (0.001 * s + 0.999 * b)).abs() < 1e-7);
        }
        tgt.soft_update(&src, 1.0);
        assert_eq!(tgt, src);
    }

    #[test]
    fn mm_matches_ndarray_dot_for_every_layout() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let a = Array2::from_shape_fn((7, 5), |_| rng.random_range(-1.0..1.0f32));
        let b = Array2::from_shape_fn((5, 3), |_| rng.random_range(-1.0..1.0f32));
        let c = Array2::from_shape_fn((7, 3), |_| rng.random_range(-1.0..1.0f32));
        for (x, y) in [
            (mm(a.view(), b.view()), a.dot(&b)),
            (mm(a.t(), c.view()), a.t().dot(&c)),
            (mm(c.view(), b.t()), c.dot(&b.t())),
        ] {
            assert!((&x - &y).iter().all(|d| d.abs() < 1e-5));
        }
    }

    #[test]
    fn softplus_matches_closed_form() {
        // ln(1+e^0) = ln 2; ln(1+e^1) = 1.3132616875
        assert!((softplus(0.0) - std::f32::consts::LN_2).abs() < 1e-7);
        assert!((softplus(1.0) - 1.313_261_7).abs() < 1e-6);
        assert!((softplus(30.0) - 30.0).abs() < 1e-6);
        assert!((softplus(-30.0) - 9.357_623e-14).abs() < 1e-7);
        let z = ndarray::arr2(&[[-3.0f32, 0.5, 12.0]]);
        let (h, d) = softplus_with_grad(&z);
        for j in 0..3 {
            assert!((h[[0, j]] - softplus(z[[0, j]])).abs() < 1e-6);
            assert!((d[[0, j]] - sigmoid(z[[0, j]])).abs() < 1e-6);
        }
        assert!((sigmoid(0.0) - 0.5).abs() < 1e-7);
    }
}
