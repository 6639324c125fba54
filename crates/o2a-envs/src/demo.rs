//! Scripted demonstrators: inverse kinematics on the planar chain plus a
//! joint-space PD controller, with noisy and partial variants that give a
//! graded range of completion (Figs 4.18-4.19, dataset generation).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::EnvError;
use crate::env::{Env, Observation};
use crate::kinematics::{HEADING_WEIGHT, ik_weighted};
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
    /// When the task's scripted plan ([`Plan::scripted`]) falls short of
    /// [`GOOD_ENOUGH`] on a clean rehearsal, search for a better plan
    /// ([`plan_for`]). Dataset generators turn this off so that the
    /// versioned stand-in sets stay as generated.
    pub plan_search: bool,
}

impl Default for DemoStyle {
    fn default() -> Self {
        DemoStyle {
            extent: 1.0,
            torque_noise: 0.0,
            seed: 0,
            gains: (KP, KD),
            plan_search: true,
        }
    }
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

/// A demonstrator's plan: the timing and shape of the Cartesian reference
/// and how the push is steered. [`Plan::scripted`] is the hand-written plan
/// of each task; [`plan_for`] searches around it where it falls short.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// Episode fraction at which the hand is behind the object (push phases).
    pub behind_frac: f64,
    /// Episode fraction after which the push is steered (lateral correction).
    pub push_from: f64,
    /// Episode fraction at which the fast push ends, `near_back` short of the goal.
    pub near_frac: f64,
    /// How far short of the goal (m, along the push line) the fast push ends.
    pub near_back: f64,
    /// Episode fraction at which the slow push ends on the goal.
    pub end_frac: f64,
    /// How far past the goal (m) the push ends (> 0 lets the disc coast on).
    pub overshoot: f64,
    /// Distance (m) behind the object of a pre-grasp waypoint on the push
    /// line, reached half-way to `behind_frac`; 0 = none.
    pub approach_back: f64,
    /// Gain of the sideways correction that keeps the object centred.
    pub lateral_gain: f64,
    /// Episode fraction from which the hand's heading is held along the push
    /// line; `None` = never.
    pub heading_from: Option<f64>,
    /// Weight of heading (rad) against position (m) in the IK.
    pub heading_weight: f64,
    /// Sideways shift (m, to the left of the object-goal line) of the point
    /// the push aims at, for a disc that coasts off the line once released.
    pub aim: f64,
}

impl Plan {
    /// The hand-written plan of `task` for `arm`.
    pub fn scripted(task: Task, arm: &ArmSpec) -> Plan {
        let redundant = arm.n_joints() > 3;
        let base = Plan {
            behind_frac: 0.0,
            push_from: 1.0,
            near_frac: 0.75,
            near_back: 0.8,
            end_frac: 0.75,
            overshoot: 0.0,
            approach_back: 0.0,
            lateral_gain: 0.8,
            heading_from: None,
            heading_weight: HEADING_WEIGHT,
            aim: 0.0,
        };
        match task {
            Task::Reach => base,
            // A redundant arm also holds the hand's heading along the push
            // line; a 3-joint arm has no freedom to spare for it.
            Task::Push => Plan {
                behind_frac: 0.08,
                push_from: 0.1,
                near_frac: 0.6,
                end_frac: 0.95,
                heading_from: redundant.then_some(0.0),
                ..base
            },
            // Reach-push arrives at the disc from wherever the reach left the
            // hand; while pushing, turn the hand to face the goal (all three
            // joints of the thesis's arm then go to position and heading).
            Task::ReachPush => Plan {
                behind_frac: REACH_PHASE,
                push_from: REACH_PHASE + 0.05,
                near_frac: 0.75,
                end_frac: 0.97,
                heading_from: Some(if redundant { 0.0 } else { REACH_PHASE * 0.7 }),
                ..base
            },
        }
    }

    /// Cartesian waypoints of the manipulator centre, with the episode
    /// fraction at which each is reached.
    fn waypoints(
        &self,
        task: Task,
        start: [f64; 2],
        goal: [f64; 2],
        object0: [f64; 2],
        hold: f64,
    ) -> Vec<([f64; 2], f64)> {
        if task == Task::Reach {
            return vec![(start, 0.0), (goal, self.end_frac)];
        }
        // Get behind the object on the object-goal line, then push along it,
        // stopping with the object on the goal. The disc glides on (slide
        // damping 0.5, no gravity): push fast to short of the goal, then
        // slowly onto it so it arrives nearly at rest. (Reach-push: the disc
        // lies on the way from the start to the goal, WorldSpec::new.)
        let goal = self.aim_point(goal, object0);
        let u = direction(object0, goal);
        let h = -hold;
        let along = |p: [f64; 2], s: f64| [p[0] + s * u[0], p[1] + s * u[1]];
        let behind = along(object0, h);
        let near = along(goal, h - self.near_back);
        let push_end = along(goal, h + self.overshoot);
        let mut wps = vec![(start, 0.0)];
        if self.approach_back > 0.0 {
            wps.push((
                along(object0, h - self.approach_back),
                self.behind_frac * 0.5,
            ));
        }
        wps.extend([
            (behind, self.behind_frac),
            (near, self.near_frac),
            (push_end, self.end_frac),
        ]);
        wps
    }

    /// The point the push aims at: the goal, shifted sideways by `aim`.
    fn aim_point(&self, goal: [f64; 2], object0: [f64; 2]) -> [f64; 2] {
        if self.aim == 0.0 {
            return goal;
        }
        let u = direction(object0, goal);
        [goal[0] - self.aim * u[1], goal[1] + self.aim * u[0]]
    }
}

/// The unit vector from `a` towards `b` (zero where they coincide).
fn direction(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = [b[0] - a[0], b[1] - a[1]];
    let n = (d[0] * d[0] + d[1] * d[1]).sqrt().max(1e-9);
    [d[0] / n, d[1] / n]
}

/// Reach-push: fraction of the episode spent reaching the disc.
const REACH_PHASE: f64 = 0.35;

/// Completion at or above which a scripted plan is kept (the bar for
/// a demonstrator that "does the task well").
pub const GOOD_ENOUGH: f64 = 0.9;

/// Candidate plans tried by [`plan_for`] (seeded; each is one physics-only
/// rehearsal of the episode, a few milliseconds).
const SEARCH_CANDIDATES: usize = 96;
/// Local refinement steps after the random candidates.
const REFINE_STEPS: usize = 64;

/// The plan for the world of `env`, an episode of `len_steps` and the reset
/// seed and gains of `style`: the scripted plan if a clean rehearsal of it
/// (no noise, whole extent) reaches [`GOOD_ENOUGH`], else the
/// best of a seeded random search around it (the scripted plan included),
/// each candidate rehearsed on a copy of the world from the same reset. Needs
/// no randomness beyond a fixed seed, so a world gets the same plan every time.
///
/// Why a search: where a shift moves the goal off the start-disc line (L-L,
/// L-R) or changes the arm (M: 4 joints, a paddle that releases the disc),
/// no single hand-set timing suits every world; rehearsing candidates in the
/// simulator is a planner that needs no per-shift special cases.
pub fn plan_for(env: &Env, style: &DemoStyle, len_steps: usize) -> Result<(Plan, f64), EnvError> {
    let scripted = Plan::scripted(env.spec.task, &env.spec.arm);
    let mut world = Env::new(env.spec.clone())?;
    world.reset_noise = env.reset_noise;
    let clean = DemoStyle {
        extent: 1.0,
        torque_noise: 0.0,
        plan_search: false,
        ..*style
    };
    let mut rehearse = |plan: &Plan| run_plan(&mut world, clean, plan, len_steps, |_| Ok(()));
    let first = rehearse(&scripted)?;
    if first >= GOOD_ENOUGH || env.spec.task == Task::Reach {
        return Ok((scripted, first));
    }
    let mut best = (scripted, first);
    let mut rng = ChaCha8Rng::seed_from_u64(0x91A4);
    for i in 0..SEARCH_CANDIDATES + REFINE_STEPS {
        let cand = if i < SEARCH_CANDIDATES {
            perturb(&scripted, &mut rng)
        } else {
            // Local steps around the best so far, shrinking.
            let s = 1.0 - (i - SEARCH_CANDIDATES) as f64 / REFINE_STEPS as f64;
            refine(&best.0, s.max(0.2), &mut rng)
        };
        let c = rehearse(&cand)?;
        if c > best.1 {
            best = (cand, c);
        }
    }
    tracing::debug!(
        task = env.spec.task.name(),
        scripted = first,
        searched = best.1,
        "demonstrator plan searched"
    );
    Ok(best)
}

/// A random plan around `p`, kept in order (behind < near < end <= 1).
fn perturb(p: &Plan, rng: &mut ChaCha8Rng) -> Plan {
    let mut u = |lo: f64, hi: f64| rng.random_range(lo..hi);
    let behind_frac = (p.behind_frac + u(-0.1, 0.1)).clamp(0.05, 0.5);
    let end_frac = (p.end_frac + u(-0.15, 0.03)).clamp(behind_frac + 0.2, 1.0);
    let near_frac = u(behind_frac + 0.05, end_frac - 0.05);
    let heading_from = p
        .heading_from
        .map(|h| (h + u(-0.15, 0.15)).clamp(0.0, behind_frac));
    Plan {
        behind_frac,
        push_from: behind_frac + u(0.0, 0.1),
        near_frac,
        near_back: u(0.2, 1.2),
        end_frac,
        overshoot: u(-0.1, 0.4),
        approach_back: if u(0.0, 1.0) < 0.5 { 0.0 } else { u(0.1, 0.5) },
        lateral_gain: u(0.0, 1.2),
        heading_from: if u(0.0, 1.0) < 0.8 {
            heading_from
        } else {
            None
        },
        heading_weight: u(0.1, 1.0),
        aim: u(-0.3, 0.3),
    }
}

/// A plan near `p` (a local step of the search), scaled by `s` in (0, 1].
fn refine(p: &Plan, s: f64, rng: &mut ChaCha8Rng) -> Plan {
    let mut u = |w: f64| s * rng.random_range(-w..w);
    let behind_frac = (p.behind_frac + u(0.05)).clamp(0.05, 0.5);
    let end_frac = (p.end_frac + u(0.05)).clamp(behind_frac + 0.2, 1.0);
    let near_frac = (p.near_frac + u(0.05)).clamp(behind_frac + 0.05, end_frac - 0.05);
    Plan {
        behind_frac,
        push_from: (p.push_from + u(0.03)).max(behind_frac),
        near_frac,
        near_back: (p.near_back + u(0.2)).clamp(0.1, 1.5),
        end_frac,
        overshoot: (p.overshoot + u(0.1)).clamp(-0.2, 0.6),
        approach_back: if p.approach_back > 0.0 {
            (p.approach_back + u(0.1)).clamp(0.02, 0.6)
        } else {
            0.0
        },
        lateral_gain: (p.lateral_gain + u(0.2)).clamp(0.0, 1.5),
        heading_from: p
            .heading_from
            .map(|h| (h + u(0.05)).clamp(0.0, behind_frac)),
        heading_weight: (p.heading_weight + u(0.15)).clamp(0.05, 1.2),
        aim: (p.aim + u(0.08)).clamp(-0.4, 0.4),
    }
}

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

/// Runs one scripted episode from `env.reset(style.seed)`, calling `on_step`
/// after reset and after every step (e.g. to render a frame). The plan is
/// [`plan_for`]'s (or the scripted one when `style.plan_search` is off).
/// Returns the final completion.
pub fn run_demo(
    env: &mut Env,
    style: DemoStyle,
    len_steps: usize,
    on_step: impl FnMut(&mut Env) -> Result<(), EnvError>,
) -> Result<f64, EnvError> {
    let plan = if style.plan_search {
        plan_for(env, &style, len_steps)?.0
    } else {
        Plan::scripted(env.spec.task, &env.spec.arm)
    };
    run_plan(env, style, &plan, len_steps, on_step)
}

/// Runs `plan` for one episode from `env.reset(style.seed)`. The controller
/// tracks a min-jerk Cartesian reference through the plan's waypoints, turned
/// into joint references by IK and followed by computed-torque PD with
/// velocity and acceleration feed-forward. Returns the final completion.
pub fn run_plan(
    env: &mut Env,
    style: DemoStyle,
    plan: &Plan,
    len_steps: usize,
    mut on_step: impl FnMut(&mut Env) -> Result<(), EnvError>,
) -> Result<f64, EnvError> {
    let mut obs: Observation = env.reset(style.seed);
    let mut rng = ChaCha8Rng::seed_from_u64(style.seed ^ 0xD3);
    let hold = env.spec.arm.hold_offset(env.spec.object.size);
    let task = env.spec.task;
    let wps = plan.waypoints(task, obs.tip, env.spec.goal, obs.object, hold);
    let aim = plan.aim_point(env.spec.goal, obs.object);
    let push_heading = (aim[1] - obs.object[1]).atan2(aim[0] - obs.object[0]);
    let arm = env.spec.arm.clone();
    let dt = env.spec.frame_skip as f64 * 0.01;
    let (kp, kd) = style.gains;
    let mut q_ref = obs.q.clone();
    let mut qd_prev = vec![0.0; q_ref.len()];
    on_step(env)?;
    for t in 0..len_steps {
        let f = (t + 1) as f64 / len_steps as f64;
        let mut target = reference(&wps, f, style.extent);
        if task != Task::Reach && f > plan.push_from {
            // Steer sideways to keep the disc centred in the V while pushing.
            let u = direction(obs.object, aim);
            let perp = [-u[1], u[0]];
            let lateral =
                (obs.object[0] - obs.tip[0]) * perp[0] + (obs.object[1] - obs.tip[1]) * perp[1];
            if lateral.abs() < 0.3 {
                let k = plan.lateral_gain;
                target = [
                    target[0] + k * lateral * perp[0],
                    target[1] + k * lateral * perp[1],
                ];
            }
        }
        let heading = match plan.heading_from {
            Some(from) if task != Task::Reach && f > from => Some(push_heading),
            _ => None,
        };
        let next = ik_weighted(&arm.chain(), target, heading, plan.heading_weight, &q_ref);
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
