//! One DDPG run of the simulation protocol (§4.3.2): episodes of a fixed
//! number of steps in the learning domain, a reward per episode (sparse) or
//! per step (dense), the policy of the run's highest reward kept, and the
//! path of the manipulator tip (reach) or the object (push) recorded for the
//! trajectory maps (Figs 4.10–4.17).
//!
//! A run's whole state (agent, optimisers, replay buffer, finished episodes,
//! best policy) is a [`RunState`] the caller checkpoints after every episode;
//! every episode draws its noise and mini-batches from its own stream
//! (seed, episode), so a resumed run continues exactly as an uninterrupted one.

use image::RgbImage;
use o2a_envs::{Env, Task};
use o2a_model::frames::FrameNet;
use o2a_model::preprocess::sample_indices;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::LearnError;
use crate::ddpg::{Ddpg, DdpgConfig, OuNoise, ReplayBuffer, Transition};
use crate::nn::Actor;
use crate::reward::{Reward, Trial};

/// What the policy observes.
pub enum StateKind<'a> {
    /// Joint angles and velocities, the object's position, and the episode's
    /// elapsed fraction t/T (the sparse reward arrives at t = T).
    Proprio,
    /// The current frame's features from a frame network (the thesis used
    /// VGG16's 4608-d conv features; EfficientNet-Lite0 gives 1280), plus t/T.
    Image(&'a FrameNet),
}

/// One episode's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    pub episode: usize,
    /// The perceptual (or oracle) reward as defined: Eq 4.1 for the sparse
    /// reward; the sum over steps for the dense one.
    pub reward: f64,
    /// Task completion at the end of the episode (Table 4.1).
    pub completion: f64,
    pub noise_scale: f64,
    /// The tip's (reach) or the object's (push) (x, y) after every step,
    /// starting with the initial position.
    pub path: Vec<[f32; 2]>,
}

/// Everything a run needs to continue.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunState {
    pub agent: Ddpg,
    pub buffer: ReplayBuffer,
    pub episodes: Vec<EpisodeRecord>,
    /// (reward, episode, actor) of the highest reward so far.
    pub best: Option<(f64, usize, Actor)>,
}

/// The settings of one run.
pub struct RunSettings<'a> {
    pub ddpg: DdpgConfig,
    pub steps: usize,
    /// Dense rewards from the last N frames at every step; `None` = sparse.
    pub dense: Option<usize>,
    pub render_size: usize,
    pub state: StateKind<'a>,
    pub seed: u64,
}

/// Mixes a seed with indices into an independent stream seed.
pub fn stream_seed(seed: u64, a: u64, b: u64) -> u64 {
    let mut h = seed ^ 0x243F_6A88_85A3_08D3;
    for v in [a, b] {
        h ^= v
            .wrapping_add(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(h << 6)
            .wrapping_add(h >> 2);
        h = h.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    }
    h
}

/// One learner: its environment, reward and settings.
pub struct Learner<'a> {
    pub env: Env,
    pub reward: &'a dyn Reward,
    pub settings: RunSettings<'a>,
}

/// What one rollout produced.
struct Rollout {
    reward: f64,
    completion: f64,
    path: Vec<[f32; 2]>,
}

impl<'a> Learner<'a> {
    fn n_state(&mut self) -> Result<usize, LearnError> {
        let obs = self.env.reset(0);
        Ok(self.state(&obs, 0)?.len())
    }

    fn state(&mut self, obs: &o2a_envs::Observation, t: usize) -> Result<Vec<f32>, LearnError> {
        let frac = t as f32 / self.settings.steps as f32;
        let mut s: Vec<f32> = match self.settings.state {
            StateKind::Proprio => obs.to_vec().into_iter().map(|v| v as f32).collect(),
            StateKind::Image(cnn) => {
                let f = self.env.render(
                    &self.env.spec.camera.clone(),
                    cnn.input_size(),
                    cnn.input_size(),
                )?;
                cnn.frame_features(&[&f])?.remove(0)
            }
        };
        s.push(frac);
        Ok(s)
    }

    /// A fresh run state (agent weights from the run's seed).
    pub fn new_state(&mut self) -> Result<RunState, LearnError> {
        let n_state = self.n_state()?;
        let n_action = self.env.n_actions();
        Ok(RunState {
            agent: Ddpg::new(
                self.settings.ddpg.clone(),
                n_state,
                n_action,
                stream_seed(self.settings.seed, 0, 0),
            )?,
            buffer: ReplayBuffer::new(self.settings.ddpg.buffer_size),
            episodes: vec![],
            best: None,
        })
    }

    fn tracked(&self, o: &o2a_envs::Observation) -> [f32; 2] {
        let p = if self.env.spec.task == Task::Reach {
            o.tip
        } else {
            o.object
        };
        [p[0] as f32, p[1] as f32]
    }

    /// Runs one episode. With `learn`, explores with OU noise and updates the
    /// agent after every step (Algorithm 1); without, acts deterministically
    /// with `actor` (Eq 4.8).
    fn rollout(
        &mut self,
        st: &mut RunState,
        actor: Option<&Actor>,
        episode: usize,
        learn: bool,
    ) -> Result<Rollout, LearnError> {
        let steps = self.settings.steps;
        let nf = self.reward.frames();
        let needs_frames = self.reward.needs_frames();
        let dense = self.settings.dense;
        // Sparse: only the frames the reward will sample are rendered.
        let wanted: Vec<bool> = match (needs_frames, dense) {
            (false, _) => vec![false; steps + 1],
            (true, Some(_)) => vec![true; steps + 1],
            (true, None) => {
                let mut w = vec![false; steps + 1];
                for i in sample_indices(steps + 1, nf) {
                    w[i] = true;
                }
                w
            }
        };
        let camera = self.env.spec.camera;
        let size = self.settings.render_size;
        let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(self.settings.seed, 1, episode as u64));
        let mut ou = OuNoise::new(
            self.env.n_actions(),
            self.settings.ddpg.ou_theta,
            self.settings.ddpg.ou_sigma,
            crate::ddpg::OU_DT,
        );
        let noise_scale = if learn {
            self.settings.ddpg.noise_scale(episode)
        } else {
            0.0
        };
        let scale = self.reward.learning_scale();

        let mut obs = self
            .env
            .reset(stream_seed(self.settings.seed, 2, episode as u64));
        let mut frames: Vec<RgbImage> = Vec::new();
        if wanted[0] {
            frames.push(self.env.render(&camera, size, size)?);
        }
        let mut path = vec![self.tracked(&obs)];
        let mut s = self.state(&obs, 0)?;
        let mut total = 0.0;
        let mut completion = 0.0;
        for t in 0..steps {
            let mut a = match actor {
                Some(ac) => ac
                    .forward(
                        ndarray::Array2::from_shape_vec((1, s.len()), s.clone())
                            .expect("shape")
                            .view(),
                    )
                    .row(0)
                    .to_vec(),
                None => st.agent.act(&s)?,
            };
            if noise_scale > 0.0 {
                for (ai, n) in a.iter_mut().zip(ou.sample(&mut rng)) {
                    *ai += (noise_scale * n) as f32;
                }
            }
            a.iter_mut().for_each(|v| *v = v.clamp(-1.0, 1.0));
            // tanh actions in [-1, 1] scale to the motors' ctrlrange -3..3.
            let ctrl: Vec<f64> = a.iter().map(|v| 3.0 * *v as f64).collect();
            let (o2, info) = self.env.step(&ctrl)?;
            obs = o2;
            completion = info.completion;
            path.push(self.tracked(&obs));
            if wanted[t + 1] {
                frames.push(self.env.render(&camera, size, size)?);
            }
            let last = t + 1 == steps;
            let r = match dense {
                Some(n) => {
                    let from = frames.len().saturating_sub(n);
                    let r = self.reward.score(&Trial {
                        frames: &frames[from..],
                        completion,
                    })?;
                    total += r;
                    r
                }
                None if last => {
                    total = self.reward.score(&Trial {
                        frames: &frames,
                        completion,
                    })?;
                    total
                }
                None => 0.0,
            };
            let s2 = self.state(&obs, t + 1)?;
            if learn {
                st.buffer.push(Transition {
                    s: std::mem::take(&mut s),
                    a,
                    r: (r * scale) as f32,
                    s2: s2.clone(),
                    done: last,
                });
                for _ in 0..self.settings.ddpg.updates_per_step {
                    st.agent.update(&st.buffer, &mut rng);
                }
            }
            s = s2;
        }
        if !total.is_finite() {
            return Err(LearnError::NonFinite {
                what: "episode reward",
                index: episode,
            });
        }
        Ok(Rollout {
            reward: total,
            completion,
            path,
        })
    }

    /// Runs the next episode of `st`, learning, and records it.
    pub fn episode<'s>(&mut self, st: &'s mut RunState) -> Result<&'s EpisodeRecord, LearnError> {
        let episode = st.episodes.len();
        let out = self.rollout(st, None, episode, true)?;
        if st.best.as_ref().is_none_or(|(r, _, _)| out.reward > *r) {
            st.best = Some((out.reward, episode, st.agent.actor.clone()));
        }
        st.episodes.push(EpisodeRecord {
            episode,
            reward: out.reward,
            completion: out.completion,
            noise_scale: self.settings.ddpg.noise_scale(episode),
            path: out.path,
        });
        Ok(st.episodes.last().expect("pushed"))
    }

    /// Runs `actor` deterministically for one episode: (reward, completion, path).
    pub fn evaluate(
        &mut self,
        st: &mut RunState,
        actor: &Actor,
    ) -> Result<(f64, f64, Vec<[f32; 2]>), LearnError> {
        let out = self.rollout(st, Some(actor), usize::MAX / 2, false)?;
        Ok((out.reward, out.completion, out.path))
    }
}
