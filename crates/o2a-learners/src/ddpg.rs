//! DDPG (Lillicrap et al.; thesis appendix 6.7, Algorithm 1) with the
//! settings of Table 4.4: actor lr 1e-4, critic lr 1e-3, Adam, γ 0.99,
//! τ 0.001, mini-batch 64, replay buffer 10,000; Ornstein-Uhlenbeck
//! exploration noise decayed per episode; actor and critic of Figs 4.4–4.5
//! (two hidden layers of 400 and 300 softplus units, tanh actions).

use ndarray::{Array1, Array2, Axis};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::LearnError;
use crate::nn::{Actor, Adam, Critic};

/// DDPG hyper-parameters (Table 4.4 defaults). Build with
/// [`DdpgConfig::builder`], which validates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DdpgConfig {
    pub actor_lr: f64,
    pub critic_lr: f64,
    pub gamma: f64,
    pub tau: f64,
    pub batch_size: usize,
    pub buffer_size: usize,
    pub hidden: [usize; 2],
    /// OU mean reversion θ and volatility σ (time step [`OU_DT`]).
    pub ou_theta: f64,
    pub ou_sigma: f64,
    /// The noise is scaled by `max(noise_final, 1 - episode / noise_decay_episodes)`:
    /// the per-episode linear decay of the original experiment code's ε.
    pub noise_decay_episodes: f64,
    pub noise_final: f64,
    /// Gradient updates per environment step (Algorithm 1: one).
    pub updates_per_step: usize,
}

impl Default for DdpgConfig {
    fn default() -> Self {
        DdpgConfig {
            actor_lr: 1e-4,
            critic_lr: 1e-3,
            gamma: 0.99,
            tau: 0.001,
            batch_size: 64,
            buffer_size: 10_000,
            hidden: [400, 300],
            ou_theta: 0.15,
            ou_sigma: 0.2,
            noise_decay_episodes: 20.0,
            noise_final: 0.1,
            updates_per_step: 1,
        }
    }
}

/// The OU process's time step: one environment step, as in the original
/// experiment code (not a setting of Table 4.4 or of experiment files).
pub const OU_DT: f64 = 1.0;

/// `ddpg:` as an experiment file writes it (Table 4.4 and the exploration
/// noise), every field optional; [`DdpgConfig::from_raw`] fills it in.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDdpg {
    pub actor_lr: Option<f64>,
    pub critic_lr: Option<f64>,
    pub gamma: Option<f64>,
    pub tau: Option<f64>,
    pub batch_size: Option<usize>,
    pub buffer_size: Option<usize>,
    pub hidden: Option<[usize; 2]>,
    pub ou_theta: Option<f64>,
    pub ou_sigma: Option<f64>,
    pub noise_decay_episodes: Option<f64>,
    pub noise_final: Option<f64>,
    pub updates_per_step: Option<usize>,
}

/// Builder for [`DdpgConfig`]; `build` validates.
#[derive(Debug, Clone, Default)]
pub struct DdpgBuilder {
    c: DdpgConfig,
}

macro_rules! setter {
    ($name:ident, $t:ty) => {
        pub fn $name(mut self, v: $t) -> Self {
            self.c.$name = v;
            self
        }
    };
}

impl DdpgBuilder {
    setter!(actor_lr, f64);
    setter!(critic_lr, f64);
    setter!(gamma, f64);
    setter!(tau, f64);
    setter!(batch_size, usize);
    setter!(buffer_size, usize);
    setter!(hidden, [usize; 2]);
    setter!(ou_theta, f64);
    setter!(ou_sigma, f64);
    setter!(noise_decay_episodes, f64);
    setter!(noise_final, f64);
    setter!(updates_per_step, usize);

    pub fn build(self) -> Result<DdpgConfig, LearnError> {
        self.c.validate()?;
        Ok(self.c)
    }
}

impl DdpgConfig {
    pub fn builder() -> DdpgBuilder {
        DdpgBuilder::default()
    }

    /// An experiment file's `ddpg:` section over Table 4.4's defaults; the
    /// noise decays over the run's `episodes` unless the file says
    /// otherwise. Not yet checked: [`DdpgConfig::validate`] is the one rule.
    pub fn from_raw(raw: &RawDdpg, episodes: usize) -> DdpgConfig {
        let d = DdpgConfig::default();
        DdpgConfig {
            actor_lr: raw.actor_lr.unwrap_or(d.actor_lr),
            critic_lr: raw.critic_lr.unwrap_or(d.critic_lr),
            gamma: raw.gamma.unwrap_or(d.gamma),
            tau: raw.tau.unwrap_or(d.tau),
            batch_size: raw.batch_size.unwrap_or(d.batch_size),
            buffer_size: raw.buffer_size.unwrap_or(d.buffer_size),
            hidden: raw.hidden.unwrap_or(d.hidden),
            ou_theta: raw.ou_theta.unwrap_or(d.ou_theta),
            ou_sigma: raw.ou_sigma.unwrap_or(d.ou_sigma),
            noise_decay_episodes: raw.noise_decay_episodes.unwrap_or(episodes as f64),
            noise_final: raw.noise_final.unwrap_or(d.noise_final),
            updates_per_step: raw.updates_per_step.unwrap_or(d.updates_per_step),
        }
    }

    /// Checks every hyper-parameter; the error names the field and its range.
    /// The one rule: an experiment file's `ddpg:` section is checked by it
    /// too (o2a-experiment locates its error in the file).
    pub fn validate(&self) -> Result<(), LearnError> {
        let bad = |field: &'static str, msg: String| {
            Err(LearnError::Hyper {
                field,
                message: msg,
            })
        };
        let pos = |field: &'static str, v: f64, hi: f64| {
            if !(v.is_finite() && v > 0.0 && v <= hi) {
                return bad(field, format!("{v} must be in (0, {hi}]"));
            }
            Ok(())
        };
        let unit = |field: &'static str, v: f64| {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return bad(field, format!("{v} must be in [0, 1]"));
            }
            Ok(())
        };
        pos("actor_lr", self.actor_lr, 1.0)?;
        pos("critic_lr", self.critic_lr, 1.0)?;
        unit("gamma", self.gamma)?;
        pos("tau", self.tau, 1.0)?;
        unit("ou_theta", self.ou_theta)?;
        pos("ou_sigma", self.ou_sigma, 10.0)?;
        pos("noise_decay_episodes", self.noise_decay_episodes, 1e9)?;
        unit("noise_final", self.noise_final)?;
        if !(1..=10_000_000).contains(&self.buffer_size) {
            return bad(
                "buffer_size",
                format!("{} must be in 1..=10000000", self.buffer_size),
            );
        }
        if self.batch_size == 0 || self.batch_size > self.buffer_size {
            return bad(
                "batch_size",
                format!(
                    "{} must be at least 1 and at most buffer_size ({})",
                    self.batch_size, self.buffer_size
                ),
            );
        }
        if self.hidden.iter().any(|&h| h == 0 || h > 100_000) {
            return bad(
                "hidden",
                format!("{:?}: each layer needs 1 to 100000 units", self.hidden),
            );
        }
        if !(1..=100).contains(&self.updates_per_step) {
            return bad(
                "updates_per_step",
                format!("{} must be in 1..=100", self.updates_per_step),
            );
        }
        Ok(())
    }

    /// The exploration-noise scale for an episode (0-based).
    pub fn noise_scale(&self, episode: usize) -> f64 {
        (1.0 - episode as f64 / self.noise_decay_episodes).max(self.noise_final)
    }
}

/// A transition `(s, a, r, s', done)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Transition {
    pub s: Vec<f32>,
    pub a: Vec<f32>,
    pub r: f32,
    pub s2: Vec<f32>,
    /// The episode ended at `s2` (no bootstrapping past it).
    pub done: bool,
}

/// A ring buffer of transitions; sampling is uniform with replacement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayBuffer {
    capacity: usize,
    items: Vec<Transition>,
    next: usize,
}

impl ReplayBuffer {
    pub fn new(capacity: usize) -> Self {
        ReplayBuffer {
            capacity,
            items: Vec::with_capacity(capacity.min(1 << 16)),
            next: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    pub fn push(&mut self, t: Transition) {
        if self.items.len() < self.capacity {
            self.items.push(t);
        } else {
            self.items[self.next] = t;
        }
        self.next = (self.next + 1) % self.capacity;
    }

    pub fn get(&self, i: usize) -> &Transition {
        &self.items[i]
    }

    /// Indices of a uniform sample with replacement.
    pub fn sample_indices(&self, n: usize, rng: &mut impl Rng) -> Vec<usize> {
        (0..n)
            .map(|_| rng.random_range(0..self.items.len()))
            .collect()
    }
}

/// The Ornstein-Uhlenbeck process `dx = θ(μ − x)dt + σ √dt N(0, 1)`, μ = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OuNoise {
    pub theta: f64,
    pub sigma: f64,
    pub dt: f64,
    pub x: Vec<f64>,
}

impl OuNoise {
    pub fn new(n: usize, theta: f64, sigma: f64, dt: f64) -> Self {
        OuNoise {
            theta,
            sigma,
            dt,
            x: vec![0.0; n],
        }
    }

    pub fn reset(&mut self) {
        self.x.iter_mut().for_each(|v| *v = 0.0);
    }

    pub fn sample(&mut self, rng: &mut impl Rng) -> &[f64] {
        for v in &mut self.x {
            let n: f64 = StandardNormal.sample(rng);
            *v += self.theta * (0.0 - *v) * self.dt + self.sigma * self.dt.sqrt() * n;
        }
        &self.x
    }

    /// The stationary standard deviation, `σ / sqrt(θ (2 − θ dt))` for the
    /// discretised process (→ σ/sqrt(2θ) as dt → 0).
    pub fn stationary_std(&self) -> f64 {
        let a = 1.0 - self.theta * self.dt;
        (self.sigma * self.sigma * self.dt / (1.0 - a * a)).sqrt()
    }
}

/// The agent: actor, critic, their targets and optimisers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ddpg {
    pub config: DdpgConfig,
    pub n_state: usize,
    pub n_action: usize,
    pub actor: Actor,
    pub critic: Critic,
    pub actor_target: Actor,
    pub critic_target: Critic,
    actor_opt: Vec<Adam>,
    critic_opt: Vec<Adam>,
}

/// Losses of one update, for logging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateStats {
    pub critic_loss: f32,
    pub mean_q: f32,
}

impl Ddpg {
    /// A fresh agent; weights drawn from `seed`.
    pub fn new(
        config: DdpgConfig,
        n_state: usize,
        n_action: usize,
        seed: u64,
    ) -> Result<Self, LearnError> {
        config.validate()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let actor = Actor::new(n_state, n_action, config.hidden, &mut rng);
        let critic = Critic::new(n_state, n_action, config.hidden, &mut rng);
        let actor_opt = actor
            .layers()
            .iter()
            .map(|l| Adam::new(l, config.actor_lr as f32))
            .collect();
        let critic_opt = critic
            .layers()
            .iter()
            .map(|l| Adam::new(l, config.critic_lr as f32))
            .collect();
        Ok(Ddpg {
            n_state,
            n_action,
            actor_target: actor.clone(),
            critic_target: critic.clone(),
            actor,
            critic,
            actor_opt,
            critic_opt,
            config,
        })
    }

    /// μ(s), deterministic (Eq 4.8).
    pub fn act(&self, s: &[f32]) -> Result<Vec<f32>, LearnError> {
        if s.len() != self.n_state {
            return Err(LearnError::Shape {
                what: "state",
                want: self.n_state,
                got: s.len(),
            });
        }
        if let Some(i) = s.iter().position(|v| !v.is_finite()) {
            return Err(LearnError::NonFinite {
                what: "state",
                index: i,
            });
        }
        let x = Array2::from_shape_vec((1, self.n_state), s.to_vec()).expect("shape");
        Ok(self.actor.forward(x.view()).row(0).to_vec())
    }

    fn batch(
        buf: &ReplayBuffer,
        idx: &[usize],
        f: impl Fn(&Transition) -> &[f32],
        n: usize,
    ) -> Array2<f32> {
        let mut m = Array2::zeros((idx.len(), n));
        for (row, &i) in idx.iter().enumerate() {
            m.row_mut(row)
                .assign(&ndarray::ArrayView1::from(f(buf.get(i))));
        }
        m
    }

    /// One update of Algorithm 1 on a mini-batch sampled from `buf`.
    pub fn update(&mut self, buf: &ReplayBuffer, rng: &mut impl Rng) -> Option<UpdateStats> {
        let n = self.config.batch_size;
        if buf.len() < n {
            return None;
        }
        let idx = buf.sample_indices(n, rng);
        let s = Self::batch(buf, &idx, |t| &t.s, self.n_state);
        let a = Self::batch(buf, &idx, |t| &t.a, self.n_action);
        let s2 = Self::batch(buf, &idx, |t| &t.s2, self.n_state);
        let r = Array1::from_iter(idx.iter().map(|&i| buf.get(i).r));
        let not_done = Array1::from_iter(
            idx.iter()
                .map(|&i| if buf.get(i).done { 0.0f32 } else { 1.0 }),
        );

        // y = r + γ Q'(s', μ'(s'))
        let a2 = self.actor_target.forward(s2.view());
        let q2 = self
            .critic_target
            .forward(s2.view(), a2.view())
            .index_axis_move(Axis(1), 0);
        let y = &r + &(q2 * &not_done * self.config.gamma as f32);

        // critic: L = mean (y - Q(s, a))^2
        let (q, cache) = self.critic.forward_cached(s.view(), a.view());
        let q = q.index_axis_move(Axis(1), 0);
        let diff = &q - &y;
        let critic_loss = diff.mapv(|d| d * d).mean().unwrap_or(0.0);
        let dq = (diff * (2.0 / n as f32)).insert_axis(Axis(1));
        let (grads, _) = self.critic.backward(&cache, dq.view());
        for ((layer, opt), g) in self
            .critic
            .layers_mut()
            .into_iter()
            .zip(&mut self.critic_opt)
            .zip(&grads)
        {
            opt.step(layer, g);
        }

        // actor: ascend mean Q(s, μ(s)) -> minimise -mean Q
        let ac = self.actor.forward_cached(s.view());
        let (_, cc) = self.critic.forward_cached(s.view(), ac.action().view());
        let dq = Array2::from_elem((n, 1), -1.0 / n as f32);
        let da = self.critic.action_gradient(&cc, dq.view());
        let grads = self.actor.backward(&ac, da.view());
        for ((layer, opt), g) in self
            .actor
            .layers_mut()
            .into_iter()
            .zip(&mut self.actor_opt)
            .zip(&grads)
        {
            opt.step(layer, g);
        }

        self.soft_update_targets();
        Some(UpdateStats {
            critic_loss,
            mean_q: q.mean().unwrap_or(0.0),
        })
    }

    /// Eqs 4.5–4.6 with the configured τ.
    pub fn soft_update_targets(&mut self) {
        let tau = self.config.tau as f32;
        for (t, s) in self
            .actor_target
            .layers_mut()
            .into_iter()
            .zip(self.actor.layers())
        {
            t.soft_update(s, tau);
        }
        for (t, s) in self
            .critic_target
            .layers_mut()
            .into_iter()
            .zip(self.critic.layers())
        {
            t.soft_update(s, tau);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builder_validates() {
        assert!(DdpgConfig::builder().build().is_ok());
        let e = DdpgConfig::builder()
            .gamma(1.5)
            .build()
            .unwrap_err()
            .to_string();
        assert!(e.contains("gamma") && e.contains("[0, 1]"), "{e}");
        let e = DdpgConfig::builder()
            .batch_size(20_000)
            .build()
            .unwrap_err()
            .to_string();
        assert!(e.contains("batch_size") && e.contains("buffer_size"), "{e}");
        let e = DdpgConfig::builder()
            .actor_lr(f64::NAN)
            .build()
            .unwrap_err()
            .to_string();
        assert!(e.contains("actor_lr"), "{e}");
        // Table 4.4
        let c = DdpgConfig::default();
        assert_eq!(
            (c.actor_lr, c.critic_lr, c.gamma, c.tau),
            (1e-4, 1e-3, 0.99, 0.001)
        );
        assert_eq!((c.batch_size, c.buffer_size), (64, 10_000));
    }

    #[test]
    fn replay_buffer_is_a_ring_and_samples_uniformly() {
        let mut b = ReplayBuffer::new(5);
        for i in 0..8 {
            b.push(Transition {
                s: vec![i as f32],
                a: vec![],
                r: 0.0,
                s2: vec![],
                done: false,
            });
        }
        assert_eq!(b.len(), 5);
        let mut held: Vec<f32> = (0..5).map(|i| b.get(i).s[0]).collect();
        held.sort_by(f32::total_cmp);
        assert_eq!(
            held,
            vec![3.0, 4.0, 5.0, 6.0, 7.0],
            "oldest three overwritten"
        );
        // uniform: 50,000 draws over 5 slots, each within 3% of 10,000
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut counts = [0usize; 5];
        for i in b.sample_indices(50_000, &mut rng) {
            counts[i] += 1;
        }
        for c in counts {
            assert!((c as f64 - 10_000.0).abs() < 300.0, "{counts:?}");
        }
    }

    #[test]
    fn ou_noise_has_its_stationary_statistics() {
        let mut ou = OuNoise::new(1, 0.15, 0.2, 1.0);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let xs: Vec<f64> = (0..200_000)
            .map(|_| ou.sample(&mut rng)[0])
            .skip(1000)
            .collect();
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        // x_{t+1} = (1-θ) x_t + σ ε: variance σ²/(1-(1-θ)²) = 0.04/0.2775 → std 0.37965
        assert!((ou.stationary_std() - 0.379_65).abs() < 1e-4);
        assert!(mean.abs() < 0.02, "mean {mean}");
        assert!((var.sqrt() - 0.379_65).abs() < 0.01, "std {}", var.sqrt());
        // lag-1 autocorrelation 1 - θ = 0.85
        let c1 = xs
            .windows(2)
            .map(|w| (w[0] - mean) * (w[1] - mean))
            .sum::<f64>()
            / (n - 1.0)
            / var;
        assert!((c1 - 0.85).abs() < 0.01, "autocorrelation {c1}");
    }

    #[test]
    fn noise_decays_per_episode() {
        let c = DdpgConfig::default();
        assert_eq!(c.noise_scale(0), 1.0);
        assert!((c.noise_scale(10) - 0.5).abs() < 1e-12);
        assert_eq!(c.noise_scale(19), 0.1f64.max(1.0 - 19.0 / 20.0));
        assert_eq!(c.noise_scale(100), 0.1);
    }

    #[test]
    fn targets_follow_slowly() {
        let mut d = Ddpg::new(DdpgConfig::default(), 3, 2, 0).unwrap();
        d.actor.l1.w.fill(1.0);
        let before = d.actor_target.l1.w[[0, 0]];
        d.soft_update_targets();
        let after = d.actor_target.l1.w[[0, 0]];
        assert!((after - (0.001 * 1.0 + 0.999 * before)).abs() < 1e-7);
    }
}
