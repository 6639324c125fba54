//! What the DDPG protocol (§4.3.2) and STO (§4.4.1) share: a run is a
//! serialisable state advanced one step at a time (an episode, an
//! iteration) until it is finished, so one checkpoint loop
//! (`o2a-runner`'s `checkpointed`) resumes either after a kill. Nothing
//! else is forced on them: DDPG keeps its policy and replay buffer, STO its
//! control sequence.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::LearnError;
use crate::protocol::{Learner, RunState};
use crate::sto::{Outcome, Sequence, Sto, StoState};

pub trait Optimiser {
    type State: Serialize + DeserializeOwned;
    /// A fresh run's state (for STO, after executing the initial candidate).
    fn init(&mut self) -> Result<Self::State, LearnError>;
    /// One step: an episode, an iteration.
    fn advance(&mut self, state: &mut Self::State) -> Result<(), LearnError>;
    /// Steps done so far.
    fn done(&self, state: &Self::State) -> usize;
    fn finished(&self, state: &Self::State) -> bool;
}

/// DDPG for a fixed number of episodes.
pub struct Episodes<'a, 'b> {
    pub learner: &'b mut Learner<'a>,
    pub episodes: usize,
}

impl Optimiser for Episodes<'_, '_> {
    type State = RunState;
    fn init(&mut self) -> Result<RunState, LearnError> {
        self.learner.new_state()
    }
    fn advance(&mut self, state: &mut RunState) -> Result<(), LearnError> {
        self.learner.episode(state).map(|_| ())
    }
    fn done(&self, state: &RunState) -> usize {
        state.episodes.len()
    }
    fn finished(&self, state: &RunState) -> bool {
        state.episodes.len() >= self.episodes
    }
}

/// STO from an initial candidate, executing sequences with `execute`.
pub struct StoRun<F> {
    pub sto: Sto,
    pub initial: Sequence,
    pub seed: u64,
    pub execute: F,
}

impl<F: FnMut(&Sequence) -> Result<Outcome, LearnError>> Optimiser for StoRun<F> {
    type State = StoState;
    fn init(&mut self) -> Result<StoState, LearnError> {
        self.sto
            .start(self.initial.clone(), self.seed, &mut self.execute)
    }
    fn advance(&mut self, state: &mut StoState) -> Result<(), LearnError> {
        self.sto.iterate(state, &mut self.execute)
    }
    fn done(&self, state: &StoState) -> usize {
        state.iterations.len()
    }
    fn finished(&self, state: &StoState) -> bool {
        self.sto.finished(state)
    }
}
