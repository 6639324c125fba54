//! The real-robot chapter's worlds (§4.4, Fig 4.20) in simulation: a
//! UR5-like 6-DoF arm (`ur5.rs`: its published DH parameters) on a white
//! table seen from above, as in the real demonstrations, with a tool per
//! task of Table 4.1: push (a gripper tool pushes the red disc into the blue
//! target), hammer (a hammer strikes a red block), sweep (a brush sweeps
//! small pieces into a black tray) and strike (a stick knocks down a stack
//! of cubes).
//!
//! The arm is driven by joint position servos (the UR5 takes joint targets);
//! a control sequence is a list of joint-space waypoints (`env.rs`). The
//! domain shifts are [`RobotSpec::with_shift`]: V moves the camera, Obj
//! changes the manipulated object, BG the table and clutter, and M gives the
//! demonstrator another morphology, the tool held without the arm (as the
//! real demonstrations show a person holding it).
//!
//! Differences from the thesis's UR5 set-up, by construction: the links are
//! capsules along the DH offsets (no shoulder or elbow offsets beyond the DH
//! table), the servos are ideal (MuJoCo position actuators on
//! gravity-compensated links), the pieces of the sweep are small boxes, and
//! the tray is a flat black region counted by position (no walls).

pub mod env;
mod mjcf;
pub mod ur5;

use serde::{Deserialize, Serialize};

pub use crate::task::{RobotTask, Shift};
use crate::world::{CameraSpec, Rgb};

pub use env::{Execution, RobotEnv};

/// Where the arm's base stands on the table (world frame, m); the tasks sit
/// around the origin, 0.4-0.7 m in front of it.
pub const BASE: [f64; 3] = [-0.5, 0.0, 0.0];

/// Who performs the motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Performer {
    /// The UR5-like arm holding the task's tool.
    Arm,
    /// The tool alone, moved along the scripted path with a forearm above
    /// it (the demonstrator of shift M, like the person of the real demos).
    Hand,
}

/// Everything that differs between the worlds of one task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotSpec {
    pub task: RobotTask,
    pub performer: Performer,
    pub camera: CameraSpec,
    pub table_rgb: Rgb,
    /// Colour of the manipulated object (disc, block, pieces, bottom cube).
    pub object_rgb: Rgb,
    /// Shift Obj: the disc becomes a square block, the hammer's block a
    /// taller, narrower one.
    pub object_changed: bool,
    /// Shift BG: background objects on the table's edge.
    pub clutter: bool,
}

/// Tool length from the flange to its working point (m): the gripper tool's
/// end, the hammer head's centre, the brush's bristles, the stick's end.
pub fn tool_length(task: RobotTask) -> f64 {
    match task {
        RobotTask::Push | RobotTask::Sweep | RobotTask::Hammer => 0.12,
        RobotTask::Strike => 0.20,
    }
}

/// The view of the task area from above, as in the real demonstrations,
/// tilted 25° from the vertical towards -y so that the wrist, which is
/// straight above a downward tool, does not hide the tool's working point;
/// the arm enters from the left of the image as the demonstrators' tools do.
pub fn top_camera() -> CameraSpec {
    CameraSpec {
        lookat: [0.02, 0.0, 0.0],
        distance: 0.6,
        azimuth_deg: 90.0,
        elevation_deg: -65.0,
    }
}

impl RobotSpec {
    /// The demonstration's world (shift I): white table, red objects, top view.
    pub fn new(task: RobotTask) -> Self {
        RobotSpec {
            task,
            performer: Performer::Arm,
            camera: top_camera(),
            table_rgb: [0.95, 0.95, 0.95],
            object_rgb: match task {
                RobotTask::Sweep => [0.25, 0.22, 0.2],
                _ => [0.85, 0.1, 0.1],
            },
            object_changed: false,
            clutter: false,
        }
    }

    /// This world under `shift` (the learner's side of Table 4.3's shifts;
    /// for M see [`domains`]).
    pub fn with_shift(mut self, shift: Shift) -> Self {
        // V: from the front right, lower and further away.
        let side_view = |c: &mut CameraSpec| {
            c.elevation_deg = -40.0;
            c.azimuth_deg = 150.0;
            c.distance = 0.8;
        };
        match shift {
            Shift::V => side_view(&mut self.camera),
            Shift::Obj => self.change_object(),
            Shift::ObjV => {
                self.change_object();
                side_view(&mut self.camera);
            }
            Shift::BG => {
                self.table_rgb = [0.62, 0.47, 0.32];
                self.clutter = true;
            }
            Shift::M => self.performer = Performer::Hand,
            Shift::I | Shift::LL | Shift::LR => {}
        }
        self
    }

    fn change_object(&mut self) {
        self.object_rgb = [0.1, 0.65, 0.2];
        self.object_changed = true;
    }

    /// The MJCF of this world.
    pub fn to_mjcf(&self) -> String {
        mjcf::world(self)
    }
}

/// The demonstration and learning worlds of a task under a shift: the
/// learner is always the arm; the demonstration is recorded in world I,
/// except under M, where the tool is moved without the arm.
pub fn domains(task: RobotTask, shift: Shift) -> (RobotSpec, RobotSpec) {
    let base = RobotSpec::new(task);
    if shift == Shift::M {
        (base.clone().with_shift(Shift::M), base)
    } else {
        (base.clone(), base.with_shift(shift))
    }
}

/// The scripted motion of a task: working-point positions (world, m) the
/// tool passes through, with `offset` (x, y) added to every point after the
/// approach (the initial STO candidate's "near solution path", §4.4.1; zero
/// for the demonstrator).
pub fn keypoints(task: RobotTask, offset: [f64; 2]) -> Vec<[f64; 3]> {
    let pts: Vec<[f64; 3]> = match task {
        // Behind the disc (start y 0.08, radius 0.03), down, through to the
        // target at y -0.12 (the disc ends ahead of the tool's 8 mm plate), lift.
        RobotTask::Push => vec![
            [0.0, 0.20, 0.12],
            [0.0, 0.16, 0.016],
            [0.0, -0.08, 0.016],
            [0.0, -0.08, 0.12],
        ],
        // From the left, down to the head's height, through the block's
        // left face (x 0.025), back.
        RobotTask::Hammer => vec![
            [-0.18, 0.0, 0.12],
            [-0.16, 0.0, 0.025],
            [0.0, 0.0, 0.025],
            [-0.10, 0.0, 0.025],
        ],
        // Left of the pieces, bristles down, across the table into the tray
        // (x 0.10..0.20), lift.
        RobotTask::Sweep => vec![
            [-0.14, 0.0, 0.10],
            [-0.11, 0.0, 0.004],
            [0.13, 0.0, 0.004],
            [0.13, 0.0, 0.10],
        ],
        // Left of the stack, down to the middle cube's height, through the
        // stack, lift.
        RobotTask::Strike => vec![
            [-0.16, 0.0, 0.16],
            [-0.14, 0.0, 0.06],
            [0.16, 0.0, 0.06],
            [0.16, 0.0, 0.16],
        ],
    };
    pts.into_iter()
        .enumerate()
        .map(|(i, p)| {
            if i == 0 {
                p
            } else {
                [p[0] + offset[0], p[1] + offset[1], p[2]]
            }
        })
        .collect()
}

/// `n` points evenly spaced in time along the polyline `pts`, each segment
/// taking time in proportion to its length; the last is the last keypoint.
pub fn resample(pts: &[[f64; 3]], n: usize) -> Vec<[f64; 3]> {
    let seg: Vec<f64> = pts
        .windows(2)
        .map(|w| {
            (0..3)
                .map(|k| (w[1][k] - w[0][k]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    let total: f64 = seg.iter().sum();
    (1..=n)
        .map(|i| {
            let mut s = total * i as f64 / n as f64;
            for (j, &l) in seg.iter().enumerate() {
                if s <= l || j == seg.len() - 1 {
                    let f = if l > 0.0 { (s / l).min(1.0) } else { 1.0 };
                    return [0, 1, 2].map(|k| pts[j][k] + f * (pts[j + 1][k] - pts[j][k]));
                }
                s -= l;
            }
            pts[pts.len() - 1]
        })
        .collect()
}

/// The arm's rest pose before every execution: the gripper above the task
/// area, tool down (found by [`ur5::inverse`] from a hand-picked seed).
pub fn home_pose(task: RobotTask) -> [f64; 6] {
    // -1.5708 as it was picked, not FRAC_PI_2: the committed STO runs start
    // from the pose this seed converges to.
    #[allow(clippy::approx_constant)]
    let seed = [0.0, -1.0, 1.6, -2.17, -1.5708, 0.0];
    let home = [-0.05, 0.0, 0.25];
    ur5::inverse(to_base(home), seed, tool_length(task)).0
}

/// A world point in the arm's base frame.
pub fn to_base(p: [f64; 3]) -> [f64; 3] {
    [p[0] - BASE[0], p[1] - BASE[1], p[2] - BASE[2]]
}

/// Where STO's initial candidate aims, off the scripted solution (x, y in
/// metres; `sto.init_offset`'s default): 6 cm short of the stroke's end for
/// push, hammer and sweep, 8 cm to the side for strike (a stroke that stops
/// short still knocks the stack).
pub fn default_init_offset(task: RobotTask) -> [f64; 2] {
    match task {
        RobotTask::Push => [0.0, 0.06],
        RobotTask::Hammer | RobotTask::Sweep => [-0.06, 0.0],
        RobotTask::Strike => [0.0, 0.08],
    }
}

/// The scripted control sequence of a task: `n` joint waypoints along its
/// keypoints shifted by `offset`, each solved by IK from the previous one.
/// Returns the waypoints and the largest IK position error (m).
pub fn scripted_waypoints(task: RobotTask, offset: [f64; 2], n: usize) -> (Vec<[f64; 6]>, f64) {
    let tool = tool_length(task);
    let mut q = home_pose(task);
    let mut worst: f64 = 0.0;
    let mut out = Vec::with_capacity(n);
    for p in resample(&keypoints(task, offset), n) {
        let (sol, err) = ur5::inverse(to_base(p), q, tool);
        worst = worst.max(err);
        q = sol;
        out.push(sol);
    }
    (out, worst)
}
