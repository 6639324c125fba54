//! Executing a control sequence in a robot world, rendering it, and Table
//! 4.1's completion measures from the physics.
//!
//! A control sequence is `T` joint-space waypoints; an execution of `steps`
//! control steps moves the servo targets linearly from the home pose
//! through the waypoints, each reached after `steps / T` steps, and renders
//! one frame per control step. The hand-held tool (shift M's demonstrator)
//! follows working-point positions the same way.

use std::rc::Rc;

use image::RgbImage;
use mujoco_rs::prelude::*;

use super::mjcf::{SWEEP_PIECES, TRAY};
use super::{Performer, RobotSpec, RobotTask, home_pose, tool_length};
use crate::EnvError;
use crate::env::{RendererSlot, render_with};

/// Physics steps of 2 ms per control step (one rendered frame: 50 ms).
pub const PHYSICS_PER_STEP: usize = 25;

/// What an execution produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Execution {
    /// One frame per control step (empty when not rendered).
    pub frames: Vec<RgbImage>,
    /// Table 4.1's completion of the task.
    pub completion: f64,
    /// Strike's second measure: whether the top cube fell below the height
    /// of the middle one (other tasks: false).
    pub fell: bool,
    /// The working point's path on the table (x, y) per control step.
    pub path: Vec<[f64; 2]>,
}

/// A robot world being simulated.
pub struct RobotEnv {
    pub spec: RobotSpec,
    model: Rc<MjModel>,
    data: MjData<Rc<MjModel>>,
    renderer: RendererSlot,
    tip: usize,
    /// Bodies whose positions the measures read (disc; block; pieces; cubes).
    bodies: Vec<usize>,
    /// The tool's colliding geom and the geoms whose distance to it the
    /// hammer and strike measures take (the block; the cubes).
    tool_geom: usize,
    targets: Vec<usize>,
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// The blue target's centre of the push task.
pub const PUSH_TARGET: [f64; 3] = [0.0, -0.12, 0.0];

/// Running state of Table 4.1's measures over one execution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measure {
    pub task: RobotTask,
    pub initial: f64,
    pub min: f64,
}

impl Measure {
    /// Completion given the distance or count at the end and the running minimum.
    pub fn value(&self, last: f64) -> f64 {
        let ratio = |v: f64| {
            if self.initial > 0.0 {
                1.0 - v / self.initial
            } else {
                1.0
            }
        };
        match self.task {
            // 1 - final / initial distance between object and target.
            RobotTask::Push => ratio(last),
            // 1 - minimum / initial distance (hammer and object; blocks and manipulator).
            RobotTask::Hammer | RobotTask::Strike => ratio(self.min),
            // pieces in the tray / total (`last` is the count in the tray).
            RobotTask::Sweep => last / SWEEP_PIECES.len() as f64,
        }
    }
}

impl RobotEnv {
    pub fn new(spec: RobotSpec) -> Result<Self, EnvError> {
        let xml = spec.to_mjcf();
        let model =
            Rc::new(MjModel::from_xml_string(&xml).map_err(|e| EnvError::Model(format!("{e}")))?);
        let data = MjData::new(model.clone());
        let find_body = |n: &str| {
            model
                .body(n)
                .map(|b| b.id)
                .ok_or_else(|| EnvError::Model(format!("no body '{n}'")))
        };
        let tip = model
            .site("tip")
            .ok_or_else(|| EnvError::Model("no site 'tip'".into()))?
            .id;
        let bodies = match spec.task {
            RobotTask::Push | RobotTask::Hammer => vec![find_body("object")?],
            RobotTask::Sweep => (0..SWEEP_PIECES.len())
                .map(|i| find_body(&format!("piece{i}")))
                .collect::<Result<_, _>>()?,
            RobotTask::Strike => (0..3)
                .map(|i| find_body(&format!("cube{i}")))
                .collect::<Result<_, _>>()?,
        };
        let find_geom = |n: &str| {
            model
                .geom(n)
                .map(|g| g.id)
                .ok_or_else(|| EnvError::Model(format!("no geom '{n}'")))
        };
        let tool_geom = find_geom("tool")?;
        let targets = match spec.task {
            RobotTask::Hammer => vec![find_geom("object")?],
            RobotTask::Strike => (0..3)
                .map(|i| find_geom(&format!("cube{i}")))
                .collect::<Result<_, _>>()?,
            RobotTask::Push | RobotTask::Sweep => vec![],
        };
        Ok(RobotEnv {
            spec,
            model,
            data,
            renderer: None,
            tip,
            bodies,
            tool_geom,
            targets,
        })
    }

    pub fn model(&self) -> &MjModel {
        &self.model
    }

    /// The arm's joint angles (empty for the hand-held tool).
    pub fn joints(&self) -> Vec<f64> {
        match self.spec.performer {
            Performer::Arm => self.data.qpos()[..6].to_vec(),
            Performer::Hand => vec![],
        }
    }

    /// Sets the arm's joint angles directly (velocities zeroed) and updates
    /// the kinematics, for tests and hand-set poses.
    pub fn set_joints(&mut self, q: &[f64; 6]) {
        if self.spec.performer == Performer::Arm {
            self.data.qpos_mut()[..6].copy_from_slice(q);
            self.data.qvel_mut().fill(0.0);
            self.data.forward();
        }
    }

    /// The working point's position (world).
    pub fn tip(&self) -> [f64; 3] {
        self.data.site_xpos()[self.tip]
    }

    fn body(&self, i: usize) -> [f64; 3] {
        self.data.xpos()[self.bodies[i]]
    }

    /// Back to the start: arm at its home pose (tool above the task area),
    /// objects where they begin.
    fn reset(&mut self, start_tip: [f64; 3]) {
        self.data.reset();
        match self.spec.performer {
            Performer::Arm => {
                let q = home_pose(self.spec.task);
                self.data.qpos_mut()[..6].copy_from_slice(&q);
                self.data.ctrl_mut()[..6].copy_from_slice(&q);
            }
            Performer::Hand => self.set_hand(start_tip),
        }
        self.data.forward();
    }

    fn set_hand(&mut self, tip: [f64; 3]) {
        let l = tool_length(self.spec.task);
        self.data.mocap_pos_mut()[0] = [tip[0], tip[1], tip[2] + l];
    }

    /// The distance or count a measure tracks, in the current state: the
    /// disc's centre to the target's (push); the surface distance between
    /// the tool and the block or the nearest cube, 0 in contact (hammer,
    /// strike; MuJoCo's `mj_geomDistance`); pieces inside the tray (sweep).
    fn tracked(&mut self) -> f64 {
        match self.spec.task {
            RobotTask::Push => dist2(self.body(0), PUSH_TARGET),
            RobotTask::Hammer | RobotTask::Strike => {
                let (tool, targets) = (self.tool_geom, self.targets.clone());
                targets
                    .into_iter()
                    .map(|g| self.data.geom_distance(tool, g, 10.0, None).max(0.0))
                    .fold(f64::INFINITY, f64::min)
            }
            RobotTask::Sweep => (0..SWEEP_PIECES.len())
                .filter(|&i| {
                    let p = self.body(i);
                    (p[0] - TRAY[0]).abs() <= TRAY[1] && p[1].abs() <= TRAY[2]
                })
                .count() as f64,
        }
    }

    /// Executes joint waypoints (the arm) for `steps` control steps,
    /// rendering each at `render` (square side) when given.
    pub fn execute(
        &mut self,
        waypoints: &[[f64; 6]],
        steps: usize,
        render: Option<usize>,
    ) -> Result<Execution, EnvError> {
        if self.spec.performer != Performer::Arm {
            return Err(EnvError::Spec(
                "joint waypoints need the arm; the hand-held tool follows tool positions (execute_tool_path)".into(),
            ));
        }
        if let Some((i, w)) = waypoints
            .iter()
            .enumerate()
            .find(|(_, w)| w.iter().any(|v| !v.is_finite()))
        {
            return Err(EnvError::Spec(format!("waypoint {i} is not finite: {w:?}")));
        }
        let home = home_pose(self.spec.task);
        let targets = interpolate(&home, waypoints, steps);
        self.reset([0.0; 3]);
        let lim = super::ur5::JOINT_LIMIT;
        self.run(steps, render, |env, t| {
            let q = targets[t];
            for (c, v) in env.data.ctrl_mut()[..6].iter_mut().zip(q) {
                *c = v.clamp(-lim, lim);
            }
        })
    }

    /// Moves the hand-held tool's working point through `points` (world)
    /// for `steps` control steps, from the first point.
    pub fn execute_tool_path(
        &mut self,
        points: &[[f64; 3]],
        steps: usize,
        render: Option<usize>,
    ) -> Result<Execution, EnvError> {
        if self.spec.performer != Performer::Hand || points.is_empty() {
            return Err(EnvError::Spec(
                "tool paths are for the hand-held tool, with at least one point".into(),
            ));
        }
        let start = points[0];
        let targets = interpolate(&start, &points[1..], steps);
        self.reset(start);
        self.run(steps, render, |env, t| env.set_hand(targets[t]))
    }

    /// The common loop: per control step set targets, step the physics,
    /// update the measures, render.
    fn run(
        &mut self,
        steps: usize,
        render: Option<usize>,
        mut set: impl FnMut(&mut Self, usize),
    ) -> Result<Execution, EnvError> {
        let task = self.spec.task;
        let initial = self.tracked();
        let mut m = Measure {
            task,
            initial,
            min: initial,
        };
        let mut frames = Vec::new();
        let mut path = Vec::with_capacity(steps);
        for t in 0..steps {
            set(self, t);
            for _ in 0..PHYSICS_PER_STEP {
                self.data.step();
            }
            self.data.forward();
            m.min = m.min.min(self.tracked());
            let tip = self.tip();
            path.push([tip[0], tip[1]]);
            if let Some(size) = render {
                let cam = self.spec.camera;
                frames.push(render_with(
                    &mut self.renderer,
                    &self.model,
                    &mut self.data,
                    &cam,
                    size,
                    size,
                )?);
            }
        }
        let last = self.tracked();
        let fell = task == RobotTask::Strike && self.body(2)[2] < 0.06;
        Ok(Execution {
            frames,
            completion: m.value(last),
            fell,
            path,
        })
    }
}

/// Per control step, the target moving linearly from `start` through the
/// waypoints, waypoint k reached at step ⌈(k+1)·steps/T⌉ − 1.
pub fn interpolate<const N: usize>(
    start: &[f64; N],
    waypoints: &[[f64; N]],
    steps: usize,
) -> Vec<[f64; N]> {
    let n = waypoints.len().max(1);
    (0..steps)
        .map(|t| {
            if waypoints.is_empty() {
                return *start;
            }
            // progress in waypoint units after step t
            let s = (t + 1) as f64 * n as f64 / steps as f64;
            let k = (s.ceil() as usize).clamp(1, n) - 1;
            let from = if k == 0 { start } else { &waypoints[k - 1] };
            let f = (s - k as f64).clamp(0.0, 1.0);
            std::array::from_fn(|j| from[j] + f * (waypoints[k][j] - from[j]))
        })
        .collect()
}
