//! Timing helpers for `o2a bench ddpg`: one DDPG update, and the per-episode
//! costs of each reward's encoder.

use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::LearnError;
use crate::ddpg::{Ddpg, DdpgConfig, ReplayBuffer, Transition};

/// Mean milliseconds of one DDPG update (Algorithm 1) at `config`'s sizes.
pub fn ddpg_update_ms(
    config: &DdpgConfig,
    n_state: usize,
    n_action: usize,
    repeats: usize,
) -> Result<f64, LearnError> {
    let mut agent = Ddpg::new(config.clone(), n_state, n_action, 0)?;
    let mut buf = ReplayBuffer::new(config.buffer_size);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    for i in 0..config.batch_size.max(256).min(config.buffer_size) {
        let f = i as f32 * 0.01;
        buf.push(Transition {
            s: (0..n_state).map(|j| (f + j as f32).sin()).collect(),
            a: (0..n_action).map(|j| (f * j as f32).cos()).collect(),
            r: -f,
            s2: (0..n_state).map(|j| (f + 0.1 + j as f32).sin()).collect(),
            done: false,
        });
    }
    agent.update(&buf, &mut rng);
    let start = Instant::now();
    for _ in 0..repeats {
        agent.update(&buf, &mut rng);
    }
    Ok(start.elapsed().as_secs_f64() * 1e3 / repeats as f64)
}

/// Mean milliseconds of `f` over `repeats` calls (after one warm-up call).
pub fn time_ms(
    repeats: usize,
    mut f: impl FnMut() -> Result<(), LearnError>,
) -> Result<f64, LearnError> {
    f()?;
    let start = Instant::now();
    for _ in 0..repeats {
        f()?;
    }
    Ok(start.elapsed().as_secs_f64() * 1e3 / repeats as f64)
}
