//! Stochastic Trajectory Optimisation (thesis §4.4.1, after refs [218],
//! [219]): the optimiser of the real-robot experiment. It searches a control
//! sequence A = (a_1 … a_T) rather than a policy:
//!
//! 1. execute the initial candidate (a near solution path) for its cost;
//! 2. each iteration, draw `candidates` sequences (8 in the thesis) by adding
//!    zero-mean Gaussian noise of a per-task standard deviation to every
//!    entry of the current candidate, execute all of them, and keep the one
//!    of least cost as the new candidate if it is cheaper;
//! 3. stop after `iterations` iterations, or once `patience` iterations in a
//!    row found nothing cheaper.
//!
//! The cost of a trial is C = r² (Eq 4.10) for O2A's reward r = −‖x_D − x_R‖
//! (Eq 4.1); [`cost_of`] gives it for any [`Reward`]. The noise of candidate
//! j at iteration i is drawn from its own ChaCha stream keyed by (seed, i, j),
//! so a run depends only on its seed and the costs it observes, and its
//! [`StoState`] (serialisable) resumes bit-identically after a kill.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::LearnError;
use crate::protocol::stream_seed;
use crate::reward::{Reward, Trial};

/// STO's parameters (§4.4.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sto {
    /// Noisy candidates per iteration (8 in the thesis).
    pub candidates: usize,
    /// Std of the additive noise on every entry of the sequence.
    pub noise_std: f64,
    /// Iterations after the initial execution.
    pub iterations: usize,
    /// Stop after this many iterations in a row without a cheaper candidate.
    pub patience: usize,
    /// Every entry is clamped to [-bound, bound] after the noise.
    pub bound: f64,
}

impl Sto {
    /// The one check of these parameters.
    pub fn check(&self) -> Result<(), LearnError> {
        let bad = |field: &'static str, message: String| Err(LearnError::Hyper { field, message });
        if self.candidates == 0 {
            return bad("candidates", "at least 1 candidate per iteration".into());
        }
        if !(self.noise_std.is_finite() && self.noise_std > 0.0) {
            return bad("noise_std", format!("{} must be positive", self.noise_std));
        }
        if self.patience == 0 {
            return bad("patience", "at least 1 iteration".into());
        }
        if !(self.bound.is_finite() && self.bound > 0.0) {
            return bad("bound", format!("{} must be positive", self.bound));
        }
        Ok(())
    }
}

/// A control sequence: T rows of D controls.
pub type Sequence = Vec<Vec<f64>>;

/// What executing one sequence gave.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    pub cost: f64,
    /// Task completion (Table 4.1), recorded for the report, never used by STO.
    pub completion: f64,
}

/// One iteration, as recorded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IterationRecord {
    pub iteration: usize,
    /// Every candidate's outcome, in draw order.
    pub candidates: Vec<Outcome>,
    /// Whether the cheapest candidate replaced the current one.
    pub accepted: bool,
    /// The current candidate after the iteration.
    pub current: Outcome,
}

/// A run's whole state; checkpoint it after every iteration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StoState {
    pub seed: u64,
    pub candidate: Sequence,
    pub current: Outcome,
    /// The initial candidate's outcome.
    pub initial: Outcome,
    pub iterations: Vec<IterationRecord>,
    pub since_improvement: usize,
    /// Executions so far (the initial one included).
    pub executions: usize,
}

impl Sto {
    /// Executes the initial candidate.
    pub fn start(
        &self,
        initial: Sequence,
        seed: u64,
        execute: &mut dyn FnMut(&Sequence) -> Result<Outcome, LearnError>,
    ) -> Result<StoState, LearnError> {
        self.check()?;
        let first = execute(&initial)?;
        Ok(StoState {
            seed,
            candidate: initial,
            current: first,
            initial: first,
            iterations: vec![],
            since_improvement: 0,
            executions: 1,
        })
    }

    /// Whether the run has stopped.
    pub fn finished(&self, s: &StoState) -> bool {
        s.iterations.len() >= self.iterations || s.since_improvement >= self.patience
    }

    /// Candidate `j` of iteration `i`: the current candidate plus noise.
    pub fn perturb(&self, s: &StoState, i: usize, j: usize) -> Sequence {
        let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(s.seed, i as u64, j as u64));
        let normal = Normal::new(0.0, self.noise_std).expect("checked std");
        s.candidate
            .iter()
            .map(|row| {
                row.iter()
                    .map(|v| (v + normal.sample(&mut rng)).clamp(-self.bound, self.bound))
                    .collect()
            })
            .collect()
    }

    /// One iteration: draw, execute, keep the cheapest if it improves.
    /// Ties go to the earliest candidate; a candidate must be strictly
    /// cheaper than the current one to replace it.
    pub fn iterate(
        &self,
        s: &mut StoState,
        execute: &mut dyn FnMut(&Sequence) -> Result<Outcome, LearnError>,
    ) -> Result<(), LearnError> {
        let i = s.iterations.len();
        let mut outcomes = Vec::with_capacity(self.candidates);
        let mut best: Option<(usize, Sequence, Outcome)> = None;
        for j in 0..self.candidates {
            let cand = self.perturb(s, i, j);
            let o = execute(&cand)?;
            s.executions += 1;
            outcomes.push(o);
            if best.as_ref().is_none_or(|(_, _, b)| o.cost < b.cost) {
                best = Some((j, cand, o));
            }
        }
        let accepted = match best {
            Some((_, cand, o)) if o.cost < s.current.cost => {
                s.candidate = cand;
                s.current = o;
                true
            }
            _ => false,
        };
        s.since_improvement = if accepted { 0 } else { s.since_improvement + 1 };
        s.iterations.push(IterationRecord {
            iteration: i,
            candidates: outcomes,
            accepted,
            current: s.current,
        });
        Ok(())
    }
}

/// The cost of a trial under `reward`: C = r² (Eq 4.10) for perceptual
/// rewards (r = −‖x_D − x_R‖ ≤ 0, so a lower cost is a closer match), and
/// for the oracle, whose reward is the completion c ≤ 1, C = (1 − c)².
pub fn cost_of(reward: &dyn Reward, trial: &Trial) -> Result<f64, LearnError> {
    let r = reward.score(trial)?;
    Ok(if reward.needs_frames() {
        r * r
    } else {
        (1.0 - r).powi(2)
    })
}
