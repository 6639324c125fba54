//! Scripted demonstrators: inverse kinematics on the planar chain plus a
//! joint-space PD controller, with noisy and partial variants that give a
//! graded range of completion (Figs 4.18-4.19, dataset generation).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::EnvError;
use crate::env::{Env, Observation};
use crate::world::{ArmSpec, Task};

/// How well the demonstrator does its task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DemoStyle {
    /// Fraction of the task attempted (1 = all; 0.5 stops half-way).
    pub extent: f64,
    /// Std of Gaussian-ish torque noise added to each command.
    pub torque_noise: f64,
    pub seed: u64,
    /// PD gains (kp, kd) per unit of control.
    pub gains: (f64, f64),
}

impl Default for DemoStyle {
    fn default() -> Self {
        DemoStyle {
            extent: 1.0,
            torque_noise: 0.0,
            seed: 0,
            gains: (KP, KD),
        }
    }
}

/// Damped least-squares IK for the manipulator centre, from `q0`.
pub fn ik(arm: &ArmSpec, target: [f64; 2], q0: &[f64]) -> Vec<f64> {
    ik_pose(arm, target, None, q0)
}

fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> [f64; 3] {
    // Gaussian elimination with partial pivoting on a damped (so regular) system.
    for c in 0..3 {
        let p = (c..3)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..3 {
            let f = a[r][c] / a[c][c];
            for k in c..3 {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 3];
    for c in (0..3).rev() {
        let s: f64 = (c + 1..3).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    x
}

/// Damped least-squares IK for the manipulator centre and, when `heading` is
/// given, the direction the hand points (rad, weighted 0.5 against metres).
pub fn ik_pose(arm: &ArmSpec, target: [f64; 2], heading: Option<f64>, q0: &[f64]) -> Vec<f64> {
    let n = arm.n_joints();
    let mut q = q0.to_vec();
    let w = 0.5;
    for _ in 0..300 {
        let p = arm.tip(&q);
        let end: f64 = arm.offsets.iter().zip(&q).map(|(o, a)| o + a).sum();
        let mut e = [target[0] - p[0], target[1] - p[1], 0.0];
        if let Some(h) = heading {
            let d = h - end;
            e[2] = w * d.sin().atan2(d.cos());
        }
        if (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt() < 1e-6 {
            break;
        }
        // Jacobian of the planar chain: position column i = z x (p - joint_i),
        // heading row = 1 per joint.
        let mut jac = vec![[0.0; 3]; n];
        let mut a = 0.0;
        let mut j = arm.base;
        for (i, col) in jac.iter_mut().enumerate() {
            a += arm.offsets[i] + q[i];
            *col = [
                -(p[1] - j[1]),
                p[0] - j[0],
                if heading.is_some() { w } else { 0.0 },
            ];
            j[0] += arm.links[i] * a.cos();
            j[1] += arm.links[i] * a.sin();
        }
        // dq = J^T (J J^T + l^2 I)^-1 e
        let lam2 = 0.01;
        let mut m = [[0.0; 3]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            row[r] = lam2;
            for c in 0..3 {
                row[c] += jac.iter().map(|col| col[r] * col[c]).sum::<f64>();
            }
        }
        let y = solve3(m, e);
        for (qi, c) in q.iter_mut().zip(&jac) {
            *qi += (c[0] * y[0] + c[1] * y[1] + c[2] * y[2]).clamp(-0.3, 0.3);
        }
    }
    q
}

fn lerp(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
}

/// Gains of the computed-torque tracking loop (rad/s^2 per rad, per rad/s):
/// a critically damped loop with natural frequency 4 rad/s (chosen from a
/// scan of 16..64 for the push shifts, where the disc coasts on contact).
pub const KP: f64 = 16.0;
pub const KD: f64 = 8.0;

/// Min-jerk time scaling on [0, 1].
fn min_jerk(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)
}

/// Cartesian waypoints of the manipulator centre for a task, with the
/// fraction of the episode at which each is reached.
fn waypoints(
    task: Task,
    start: [f64; 2],
    goal: [f64; 2],
    object0: [f64; 2],
    hold: f64,
) -> Vec<([f64; 2], f64)> {
    match task {
        Task::Reach => vec![(start, 0.0), (goal, 0.75)],
        Task::Push | Task::ReachPush => {
            // Get behind the object on the object-goal line (the world's start
            // configuration already is), then push along it, stopping with the
            // object on the goal.
            let d = [goal[0] - object0[0], goal[1] - object0[1]];
            let n = (d[0] * d[0] + d[1] * d[1]).sqrt().max(1e-9);
            let u = [d[0] / n, d[1] / n];
            let h = -hold;
            let behind = [object0[0] + h * u[0], object0[1] + h * u[1]];
            // The disc glides on (slide damping 0.5, no gravity): push fast to
            // short of the goal, then slowly onto it so it arrives nearly at rest.
            let near = [goal[0] + (h - 0.8) * u[0], goal[1] + (h - 0.8) * u[1]];
            let push_end = [goal[0] + h * u[0], goal[1] + h * u[1]];
            if task == Task::Push {
                vec![(start, 0.0), (behind, 0.08), (near, 0.6), (push_end, 0.95)]
            } else {
                // Reach-push: the disc lies on the way from the start to the
                // goal (WorldSpec::new), so reach it, then push on.
                vec![
                    (start, 0.0),
                    (behind, REACH_PHASE),
                    (near, 0.75),
                    (push_end, 0.97),
                ]
            }
        }
    }
}

/// Reach-push: fraction of the episode spent reaching the disc.
const REACH_PHASE: f64 = 0.35;

/// The reference point at episode fraction `f`, cut at `extent` (a partial demonstration).
fn reference(wps: &[([f64; 2], f64)], f: f64, extent: f64) -> [f64; 2] {
    let f = f.min(extent);
    for w in wps.windows(2) {
        let ((a, fa), (b, fb)) = (w[0], w[1]);
        if f <= fb {
            return lerp(a, b, min_jerk((f - fa) / (fb - fa)));
        }
    }
    wps[wps.len() - 1].0
}

/// Runs one scripted episode from `env.reset(seed)`, calling `on_step` after
/// reset and after every step (e.g. to render a frame). The controller tracks
/// a min-jerk Cartesian reference through the task's waypoints, turned into
/// joint references by IK and followed by joint-space PD with velocity
/// feed-forward. Returns the final completion.
pub fn run_demo(
    env: &mut Env,
    style: DemoStyle,
    len_steps: usize,
    mut on_step: impl FnMut(&mut Env) -> Result<(), EnvError>,
) -> Result<f64, EnvError> {
    let mut obs: Observation = env.reset(style.seed);
    let mut rng = ChaCha8Rng::seed_from_u64(style.seed ^ 0xD3);
    let hold = env.spec.arm.hold_offset(env.spec.object.size);
    let wps = waypoints(env.spec.task, obs.tip, env.spec.goal, obs.object, hold);
    let push_heading = (env.spec.goal[1] - obs.object[1]).atan2(env.spec.goal[0] - obs.object[0]);
    let arm = env.spec.arm.clone();
    let dt = env.spec.frame_skip as f64 * 0.01;
    let (kp, kd) = style.gains;
    let mut q_ref = obs.q.clone();
    let mut qd_prev = vec![0.0; q_ref.len()];
    on_step(env)?;
    for t in 0..len_steps {
        let f = (t + 1) as f64 / len_steps as f64;
        let mut target = reference(&wps, f, style.extent);
        let pushing = match env.spec.task {
            Task::Reach => false,
            Task::Push => f > 0.1,
            Task::ReachPush => f > REACH_PHASE + 0.05,
        };
        if pushing {
            // Steer sideways to keep the disc centred in the V while pushing.
            let g = env.spec.goal;
            let d = [g[0] - obs.object[0], g[1] - obs.object[1]];
            let n = (d[0] * d[0] + d[1] * d[1]).sqrt().max(1e-9);
            let perp = [-d[1] / n, d[0] / n];
            let lateral =
                (obs.object[0] - obs.tip[0]) * perp[0] + (obs.object[1] - obs.tip[1]) * perp[1];
            if lateral.abs() < 0.3 {
                target = [
                    target[0] + 0.8 * lateral * perp[0],
                    target[1] + 0.8 * lateral * perp[1],
                ];
            }
        }
        // A redundant arm also holds the hand's heading along the push line;
        // a 3-joint arm has no freedom to spare for it.
        let heading = match env.spec.task {
            Task::Push => (arm.n_joints() > 3).then_some(push_heading),
            // Reach-push arrives at the disc from wherever the reach left the
            // hand; while pushing, turn the hand to face the goal (all three
            // joints of the thesis's arm then go to position and heading).
            Task::ReachPush => {
                (arm.n_joints() > 3 || f > REACH_PHASE * 0.7).then_some(push_heading)
            }
            Task::Reach => None,
        };
        let next = ik_pose(&arm, target, heading, &q_ref);
        let qd_ref: Vec<f64> = next.iter().zip(&q_ref).map(|(a, b)| (a - b) / dt).collect();
        let qdd_ref: Vec<f64> = qd_ref
            .iter()
            .zip(&qd_prev)
            .map(|(a, b)| (a - b) / dt)
            .collect();
        q_ref = next;
        qd_prev = qd_ref.clone();
        // Computed torque: desired acceleration from PD on the reference.
        let qacc: Vec<f64> = (0..q_ref.len())
            .map(|i| qdd_ref[i] + kp * (q_ref[i] - obs.q[i]) + kd * (qd_ref[i] - obs.qdot[i]))
            .collect();
        let mut u = env.controls_for_acceleration(&qacc);
        if style.torque_noise > 0.0 {
            for v in &mut u {
                *v = (*v + style.torque_noise * (rng.random::<f64>() * 2.0 - 1.0) * 1.7)
                    .clamp(-3.0, 3.0);
            }
        }
        obs = env.step(&u)?.0;
        on_step(env)?;
    }
    Ok(env.completion())
}
