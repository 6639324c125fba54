//! DDPG learns a tiny known problem: a 1-D point mass pushed to a target with
//! a dense oracle reward.
//!
//! Dynamics: x' = x + 0.1 a (a in [-1, 1]), start x = 0, target x* = 1,
//! reward −|x − x*| each step, 40 steps per episode, state (x, 0, t/40). A
//! policy that does nothing keeps |x − x*| = 1; the threshold: the
//! deterministic policy's final distance averages below 0.15 over episodes
//! 90–99 (4,000 updates in all; Table 4.4's learning rates, 64-48 units).
//! DDPG's actor first saturates at a = +1 (overshooting to x = 4) before the
//! critic learns to brake; about 80 episodes are needed here.
//!
//! A contextual bandit checks the actor's gradient direction separately:
//! reward −(a − x/2)², one-step episodes; μ(x) must approach x/2.

use o2a_learners::ddpg::{Ddpg, DdpgConfig, OuNoise, ReplayBuffer, Transition};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn step(x: f32, v: f32, a: f32) -> (f32, f32) {
    (x + 0.1 * a.clamp(-1.0, 1.0), v)
}

fn episode(
    agent: &Ddpg,
    buf: Option<&mut ReplayBuffer>,
    noise: Option<(&mut OuNoise, &mut ChaCha8Rng, f64)>,
) -> f32 {
    let (mut x, mut v) = (0.0f32, 0.0f32);
    let mut trans = vec![];
    let mut noise = noise;
    for t in 0..40 {
        let s = vec![x, v, t as f32 / 40.0];
        let mut a = agent.act(&s).unwrap()[0];
        if let Some((ou, rng, scale)) = noise.as_mut() {
            a = (a + (*scale * ou.sample(*rng)[0]) as f32).clamp(-1.0, 1.0);
        }
        let (x2, v2) = step(x, v, a);
        trans.push(Transition {
            s,
            a: vec![a],
            r: -(x2 - 1.0).abs(),
            s2: vec![x2, v2, (t + 1) as f32 / 40.0],
            done: t == 39,
        });
        x = x2;
        v = v2;
    }
    if let Some(b) = buf {
        for t in trans {
            b.push(t);
        }
    }
    (x - 1.0).abs()
}

#[test]
fn ddpg_learns_a_point_mass_to_its_target() {
    let cfg = DdpgConfig::builder()
        .hidden([64, 48])
        .tau(0.01)
        .batch_size(32)
        .gamma(0.9)
        .noise_decay_episodes(60.0)
        .build()
        .unwrap();
    let mut agent = Ddpg::new(cfg.clone(), 3, 1, 11).unwrap();
    let before = episode(&agent, None, None);
    let mut buf = ReplayBuffer::new(cfg.buffer_size);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut ou = OuNoise::new(1, cfg.ou_theta, cfg.ou_sigma, o2a_learners::ddpg::OU_DT);
    let mut last = vec![];
    for ep in 0..100 {
        ou.reset();
        episode(
            &agent,
            Some(&mut buf),
            Some((&mut ou, &mut rng, cfg.noise_scale(ep))),
        );
        for _ in 0..40 {
            agent.update(&buf, &mut rng);
        }
        if ep >= 90 {
            last.push(episode(&agent, None, None));
        }
    }
    assert!(
        before > 0.9,
        "untrained policy should stay near the start, got {before}"
    );
    let mean = last.iter().sum::<f32>() / last.len() as f32;
    assert!(
        mean < 0.15,
        "trained policy's final distance over episodes 90-99: {last:?} (threshold: mean < 0.15)"
    );
}

#[test]
fn ddpg_solves_a_contextual_bandit() {
    use rand::Rng;
    let cfg = DdpgConfig::builder()
        .hidden([64, 48])
        .batch_size(32)
        .build()
        .unwrap();
    let mut agent = Ddpg::new(cfg.clone(), 1, 1, 11).unwrap();
    let mut buf = ReplayBuffer::new(cfg.buffer_size);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..4000 {
        let x: f32 = rng.random_range(-1.0..1.0);
        let a: f32 = rng.random_range(-1.0..1.0);
        buf.push(Transition {
            s: vec![x],
            a: vec![a],
            r: -(a - 0.5 * x).powi(2),
            s2: vec![x],
            done: true,
        });
        agent.update(&buf, &mut rng);
    }
    for x in [-1.0f32, -0.4, 0.3, 1.0] {
        let a = agent.act(&[x]).unwrap()[0];
        assert!(
            (a - 0.5 * x).abs() < 0.06,
            "mu({x}) = {a}, optimum {}",
            0.5 * x
        );
    }
}
