//! World descriptions and their MJCF.
//!
//! A [`WorldSpec`] says everything that differs between worlds: task, arm
//! morphology, object, goal, clutter, colours and camera. Domain shifts
//! (Table 4.3) are functions from one spec to another ([`WorldSpec::with_shift`]),
//! not copies of a model file, and every shift has parameters with ranges so
//! a sweep can vary its degree.
//!
//! Facts from thesis appendix 6.6 and the original experiment code: timestep
//! 0.01, Euler, gravity 0, 20 solver iterations; joint damping 1, armature
//! 0.04; palm at (1, 2.1, 0); links 1.0, 1.1, 1.2 long, capsules of radius
//! 0.03, black; distal bodies turned by -0.785 and -1.57 rad; a two-finger
//! gripper of four short capsules; motors with ctrlrange -3..3; a red cylinder
//! (radius 0.1) on x/y slide joints (damping 0.5) starting at (0, 3, 0); a blue
//! goal box 0.2 x 0.2 x 0.01 (half-sizes) at (0, -1, -0.145) without contact; a
//! white floor at z = -0.15; light from above; frame skip 5.
//!
//! Two scenes ([`Scene`]). **Thesis** ([`WorldSpec::thesis`]) follows the
//! thesis author's own files in `thesis-sim` (read as a specification, not
//! copied): `3link_gripper_push_2d_real_exp1*.xml` for the bodies and
//! `pusher3dofreal.py` for the start pose and the camera. The first link is
//! turned by 0.785 rad (a line appendix 6.6's listing lost), the joint ranges
//! are enforced (`limited="true"` in the files' defaults) and the start pose is
//! `reset_model`'s (1.7, 3.0, 1.5); with these the manipulator centre reaches
//! the goal (0, -1) exactly (grid over the ranges). **Wide** ([`WorldSpec::new`])
//! is this project's first scene, built before those files were at hand: the
//! first link unturned, so that the goal lay 0.94 outside the ranges, hence
//! unlimited joints, midpoint start, gear 10 and a camera at distance 6.5.
//! Every simulation result committed before issue 18's rerun was computed in it.
//!
//! **Kept deviation, measured**: the files' disc (`size="0.1 0.0001"`, density
//! 1e-5) sits at z 0, 0.075 above the links' plane, where no link can touch it
//! (their capsules reach z -0.045): in those files a push is impossible, and
//! they park it out of sight at (0, 3), so they are the reach world. The
//! thesis scene's push puts the disc in the links' plane, 0.02 high
//! ([`DISC_HALF_HEIGHT`]), starting in the gripper's V as the real push
//! demonstrations do. Motors keep the files' gear 1: the scripted
//! demonstrators complete reach and push within §4.3.2's 60 and 160 steps
//! (0.996 and 0.995, `examples/demo_scan.rs`).

mod mjcf;
mod shift;

use serde::{Deserialize, Serialize};

pub use crate::task::{Scene, Shift, Task};

pub type Rgb = [f64; 3];

/// Free camera (MuJoCo `mjvCamera`): looks at `lookat` from `distance`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CameraSpec {
    pub lookat: [f64; 3],
    pub distance: f64,
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
}

impl CameraSpec {
    /// `pusher3dofreal.py`'s `viewer_setup`: distance 3, elevation -90,
    /// azimuth -90, looking at the model's centre (`stat.center` of
    /// `3link_gripper_push_2d_real_exp1.xml`, 1.5189/1.0519/-0.075 by MuJoCo
    /// 3.17, `scripts/thesis_scene_fixtures.py`) moved by (-1.5, -1.7).
    pub fn thesis() -> Self {
        CameraSpec {
            lookat: [
                1.518_933_032_596_819_6 - 1.5,
                1.051_902_873_571_834 - 1.7,
                -0.075,
            ],
            distance: 3.0,
            azimuth_deg: -90.0,
            elevation_deg: -90.0,
        }
    }

    /// The same for the 4-joint world (`..._m4dof.xml`, centre 1.2515/0.9467,
    /// moved by (-1.15, -1.7) as `viewer_setup` says for it).
    pub fn thesis_four_joint() -> Self {
        CameraSpec {
            lookat: [
                1.251_487_223_880_859_6 - 1.15,
                0.946_732_244_044_199_9 - 1.7,
                -0.075,
            ],
            ..Self::thesis()
        }
    }
}

impl Default for CameraSpec {
    /// Top view (azimuth -90, elevation -90). The original's distance 3 was
    /// relative to mujoco-py's default field of view on a wider window; at 112x112
    /// with MuJoCo's 45 degree fovy the whole workspace (goal, palm, object
    /// start) needs 6.5, centred on it.
    fn default() -> Self {
        CameraSpec {
            lookat: [0.2, 1.1, -0.15],
            distance: 6.5,
            azimuth_deg: -90.0,
            elevation_deg: -90.0,
        }
    }
}

/// Gripper at the end of the last link.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Gripper {
    /// Two fingers of two capsules each: from the hand's origin splayed to
    /// (`base`, ±`spread`), then `finger` long straight on.
    TwoFinger {
        /// Absent in worlds written before the thesis scene: the wide scene's 0.1.
        #[serde(default = "wide_finger_base")]
        base: f64,
        finger: f64,
        spread: f64,
    },
    /// A flat paddle across the end of the last link (a different morphology
    /// for shift M): a capsule of `width` on a short stem.
    Paddle { width: f64 },
}

/// The largest side a frame is rendered at (the thesis's window is 640 wide).
pub const MAX_RENDER_SIDE: usize = 640;

/// The wide scene's finger base (the thesis's is 0.15).
pub const WIDE_FINGER_BASE: f64 = 0.1;

fn wide_finger_base() -> f64 {
    WIDE_FINGER_BASE
}

fn wide_scene() -> Scene {
    Scene::Wide
}

/// Where the disc rests in the wide scene's two-finger V, behind the manipulator centre: with spread 0.15, capsule radius 0.03 and disc
/// radius 0.1 the disc touches both V bases with its centre 0.156 along the
/// hand, 0.044 short of the centre point at 0.2.
pub const HOLD_OFFSET: f64 = 0.044;

/// Half-height of the disc (not given by appendix 6.6): a thin disc like the
/// real demonstrations', 0.38 kg at density 300, so with slide damping 0.5 a
/// pushed disc coasts for about 0.75 s.
pub const DISC_HALF_HEIGHT: f64 = 0.02;

/// Stem length of the paddle end effector.
pub const PADDLE_STEM: f64 = 0.1;

/// Motor gear. Appendix 6.6's motors have no gear (1), but with density-300
/// links, gear 1 and ctrlrange -3..3 the arm cannot cross the workspace in an
/// episode: a bang-bang estimate for the 1.3 rad shoulder move of a reach is 79
/// steps of 0.05 s against the episode's 60, and a PD demonstrator measured at
/// best 0.62 completion. Gear 10 makes the episode lengths of §4.3.2 feasible.
pub const DEFAULT_GEAR: f64 = 10.0;

/// The thesis's fixed palm: a capsule standing at the base, the links below
/// its top (`3link_gripper_push_2d_real_exp1.xml`: radius 0.12 from z -0.1 to
/// 0.1, the first link's body at z -0.075).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Palm {
    pub radius: f64,
    pub colour: Rgb,
    /// Height of the plane the links (and the thesis scene's disc) move in.
    pub link_z: f64,
}

impl Palm {
    pub fn thesis() -> Self {
        Palm {
            radius: 0.12,
            // The file writes "0.14117647 0.17647059 0.0. 0. 0. 1."; MuJoCo
            // reads the first three numbers.
            colour: [0.141_176_47, 0.176_470_59, 0.0],
            link_z: -0.075,
        }
    }
}

/// A planar serial arm: revolute joints about z.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmSpec {
    pub base: [f64; 2],
    /// Link lengths.
    pub links: Vec<f64>,
    /// Fixed rotation of each link's body relative to its parent (rad); the first is the base's.
    pub offsets: Vec<f64>,
    /// Joint angles at reset (rad).
    pub init_q: Vec<f64>,
    pub radius: f64,
    pub colour: Rgb,
    pub gripper: Gripper,
    /// Motor gear (torque = gear x control, control in -3..3).
    pub gear: f64,
    /// Joint ranges (rad), enforced; `None` = unlimited joints.
    #[serde(default)]
    pub ranges: Option<Vec<[f64; 2]>>,
    /// A fixed palm at the base; `None` = the first link's body is the base.
    #[serde(default)]
    pub palm: Option<Palm>,
}

impl ArmSpec {
    /// The thesis's 3-joint arm as `3link_gripper_push_2d_real_exp1.xml`
    /// builds it and `pusher3dofreal.py`'s `reset_model` starts it.
    pub fn thesis() -> Self {
        ArmSpec {
            base: [1.0, 2.1],
            links: vec![1.0, 1.1, 1.2],
            offsets: vec![0.785, -0.785, -1.57],
            init_q: vec![1.7, 3.0, 1.5],
            radius: 0.03,
            colour: [0.0, 0.0, 0.0],
            gripper: Gripper::TwoFinger {
                base: 0.15,
                finger: 0.15,
                spread: 0.15,
            },
            // The files' motors have no gear.
            gear: 1.0,
            ranges: Some(vec![[1.5, 3.0], [1.5, 3.5], [0.5, 2.0]]),
            palm: Some(Palm::thesis()),
        }
    }

    /// Shift M's 4-joint arm of `..._m4dof.xml`: links 0.95, 0.75, 0.75, 0.9,
    /// the fourth joint unturned with range 0.5-2.0. `reset_model` sets only
    /// the first three angles, so the fourth starts at 0, outside its range,
    /// where MuJoCo's limit pushes it; we start it at the range's edge, 0.5.
    pub fn thesis_four_joint() -> Self {
        let mut a = Self::thesis();
        a.links = vec![0.95, 0.75, 0.75, 0.9];
        a.offsets = vec![0.785, -0.785, -1.57, 0.0];
        a.init_q = vec![1.7, 3.0, 1.5, 0.5];
        a.ranges = Some(vec![[1.5, 3.0], [1.5, 3.5], [0.5, 2.0], [0.5, 2.0]]);
        a
    }

    /// The wide scene's 3-joint arm.
    pub fn wide() -> Self {
        ArmSpec {
            base: [1.0, 2.1],
            links: vec![1.0, 1.1, 1.2],
            offsets: vec![0.0, -0.785, -1.57],
            // Midpoints of the ranges 1.5-3.0, 1.5-3.5, 0.5-2.0 (module doc).
            init_q: vec![2.25, 2.5, 1.25],
            radius: 0.03,
            colour: [0.0, 0.0, 0.0],
            gripper: Gripper::TwoFinger {
                base: WIDE_FINGER_BASE,
                finger: 0.2,
                spread: 0.15,
            },
            gear: DEFAULT_GEAR,
            ranges: None,
            palm: None,
        }
    }

    /// The wide scene's shift M: a 4-joint arm with other lengths, thicker
    /// links and a rod end effector.
    pub fn wide_four_joint() -> Self {
        ArmSpec {
            base: [1.0, 2.1],
            links: vec![0.9, 0.8, 0.8, 0.8],
            offsets: vec![0.0, -0.6, -0.6, -0.6],
            init_q: vec![2.4, 1.8, 0.9, 0.6],
            radius: 0.045,
            colour: [0.25, 0.25, 0.25],
            gripper: Gripper::Paddle { width: 0.3 },
            gear: DEFAULT_GEAR,
            ranges: None,
            palm: None,
        }
    }

    pub fn n_joints(&self) -> usize {
        self.links.len()
    }

    /// Distance from the last joint's frame origin (end of the last link) to the
    /// manipulator's centre point (between the fingers / at the rod's middle).
    pub fn tip_offset(&self) -> f64 {
        match self.gripper {
            Gripper::TwoFinger { base, finger, .. } => base + finger / 2.0,
            Gripper::Paddle { .. } => PADDLE_STEM,
        }
    }

    /// For each link, the distance from `p` to its axis and where along the
    /// link (0 = its joint, 1 = its end) the nearest point lies.
    pub fn link_nearest(&self, q: &[f64], p: [f64; 2]) -> Vec<(f64, f64)> {
        let mut a = 0.0;
        let mut j = self.base;
        let mut out = Vec::with_capacity(self.links.len());
        for i in 0..self.links.len() {
            a += self.offsets[i] + q[i];
            let k = [
                j[0] + self.links[i] * a.cos(),
                j[1] + self.links[i] * a.sin(),
            ];
            let (dx, dy) = (k[0] - j[0], k[1] - j[1]);
            let t =
                (((p[0] - j[0]) * dx + (p[1] - j[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            let (cx, cy) = (j[0] + t * dx, j[1] + t * dy);
            out.push((((p[0] - cx).powi(2) + (p[1] - cy).powi(2)).sqrt(), t));
            j = k;
        }
        out
    }

    /// Whether, in configuration `q`, only the hand comes near a disc at `p`:
    /// every link but the last keeps `clear` from it, and the last either does
    /// too or is nearest to it at its end (the hand points at the disc). The
    /// hand itself is always near a held disc, whatever the link thickness.
    pub fn hand_alone_near(&self, q: &[f64], p: [f64; 2], clear: f64) -> bool {
        let near = self.link_nearest(q, p);
        let (last, rest) = near.split_last().expect("an arm has links");
        rest.iter().all(|&(d, _)| d > clear) && (last.0 > clear || last.1 >= 1.0)
    }

    /// Where a pushed disc of radius `r` rests ahead of the manipulator centre.
    pub fn hold_offset(&self, r: f64) -> f64 {
        match self.gripper {
            // The wide scene's results used the rounded figure.
            Gripper::TwoFinger { base, .. } if base == WIDE_FINGER_BASE => -HOLD_OFFSET,
            // The disc touches both splayed bases: its centre lies
            // (r + link radius) / sin(splay) along the hand.
            Gripper::TwoFinger { base, spread, .. } => {
                (r + self.radius) / spread.atan2(base).sin() - self.tip_offset()
            }
            Gripper::Paddle { .. } => r + self.radius + 0.02,
        }
    }

    /// Planar forward kinematics of the manipulator centre (matches the MJCF).
    pub fn tip(&self, q: &[f64]) -> [f64; 2] {
        self.chain().tip(q)
    }

    /// The arm as a kinematic chain.
    pub fn chain(&self) -> crate::kinematics::Chain<'_> {
        crate::kinematics::Chain {
            base: self.base,
            links: &self.links,
            offsets: &self.offsets,
            tip_offset: self.tip_offset(),
            ranges: self.ranges.as_deref(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    Cylinder,
    Box,
    Sphere,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectSpec {
    pub shape: Shape,
    /// Radius (cylinder, sphere) or half-side (box).
    pub size: f64,
    pub colour: Rgb,
    pub start: [f64; 2],
}

/// A background clutter body (shift BG).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClutterSpec {
    pub kind: ClutterKind,
    pub pos: [f64; 2],
    pub colour: Rgb,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ClutterKind {
    /// Box with the given half-sizes.
    Box([f64; 3]),
    /// Ellipsoid with the given radii.
    Ellipsoid([f64; 3]),
}

/// Everything that makes one world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldSpec {
    /// Absent in worlds written before the thesis scene: wide.
    #[serde(default = "wide_scene")]
    pub scene: Scene,
    pub task: Task,
    pub arm: ArmSpec,
    pub object: ObjectSpec,
    pub goal: [f64; 2],
    pub goal_colour: Rgb,
    pub floor_colour: Rgb,
    pub clutter: Vec<ClutterSpec>,
    pub camera: CameraSpec,
    /// Physics steps per environment step (appendix 6.6: 5).
    pub frame_skip: usize,
    /// The window (width, height) frames are rendered at before being
    /// resized to the size asked for; `None` = rendered at that size.
    #[serde(default)]
    pub viewport: Option<[usize; 2]>,
}

/// Parameter ranges of each shift, for sweeps (§5.2).
pub mod ranges {
    /// V: camera elevation (deg), azimuth (deg), distance.
    pub const ELEVATION_DEG: (f64, f64) = (-90.0, -10.0);
    pub const AZIMUTH_DEG: (f64, f64) = (0.0, 360.0);
    pub const DISTANCE: (f64, f64) = (4.0, 10.0);
    /// LL/LR: goal moved sideways by this much.
    pub const LAYOUT_DX: (f64, f64) = (0.0, 1.5);
    /// M: link radius.
    pub const LINK_RADIUS: (f64, f64) = (0.02, 0.1);
    /// BG: number of clutter bodies.
    pub const CLUTTER: (usize, usize) = (0, 6);
}

fn lerp1(r: (f64, f64), d: f64) -> f64 {
    r.0 + (r.1 - r.0) * d
}

impl WorldSpec {
    /// The demonstration domain (shift I) of a task. For push the arm starts
    /// with the gripper just behind the disc on the disc-goal line, as in the
    /// real demonstrations (`thesis-demos/push/*`); reach and reach-push start
    /// from the middle of the joint ranges.
    pub fn new(task: Task) -> Self {
        let mut w = WorldSpec {
            scene: Scene::Wide,
            task,
            arm: ArmSpec::wide(),
            object: ObjectSpec {
                shape: Shape::Cylinder,
                size: 0.1,
                colour: [0.85, 0.1, 0.1],
                start: [0.0, 3.0],
            },
            goal: [0.0, -1.0],
            goal_colour: [0.1, 0.2, 0.85],
            floor_colour: [1.0, 1.0, 1.0],
            clutter: vec![],
            camera: CameraSpec::default(),
            frame_skip: 5,
            viewport: None,
        };
        w.place_for_task();
        w
    }

    /// The demonstration domain of a task in the thesis's scene (module doc):
    /// a red disc (radius 0.1) and the blue goal box at (0, -1) on a white
    /// floor, seen from distance 3 in a 640x360 window (`pusher3dofreal.py`'s
    /// `viewersize`, (72*5, 128*5) as height, width). For reach the disc is
    /// parked out of sight, as the files park it at (0, 3); for push it
    /// starts in the gripper's V, as in the real demonstrations
    /// (`thesis-demos/push/gripper_0deg`).
    pub fn thesis(task: Task) -> Self {
        let mut w = WorldSpec {
            scene: Scene::Thesis,
            task,
            arm: ArmSpec::thesis(),
            object: ObjectSpec {
                shape: Shape::Cylinder,
                size: 0.1,
                colour: [1.0, 0.0, 0.0],
                start: [0.0, 3.0],
            },
            goal: [0.0, -1.0],
            goal_colour: [0.0, 0.0, 1.0],
            floor_colour: [1.0, 1.0, 1.0],
            clutter: vec![],
            camera: CameraSpec::thesis(),
            frame_skip: 5,
            viewport: Some([640, 360]),
        };
        w.place_for_task();
        w
    }

    /// The demonstration domain of `task` in `scene`.
    pub fn in_scene(task: Task, scene: Scene) -> Self {
        match scene {
            Scene::Thesis => Self::thesis(task),
            Scene::Wide => Self::new(task),
        }
    }

    /// Height of the disc's centre: in the plane of the links.
    pub fn object_z(&self) -> f64 {
        self.arm.palm.map_or(0.0, |p| p.link_z)
    }

    /// Lays out the task after the arm changed: for reach-push the disc lies
    /// 40% of the way from the manipulator's start to the goal (the arm
    /// reaches it, then pushes it on; §4.3.7, appendix 6.6 has no reach-push
    /// world); for push the arm starts holding the disc.
    pub fn place_for_task(&mut self) {
        if self.task == Task::ReachPush {
            let t = self.arm.tip(&self.arm.init_q);
            self.object.start = [
                t[0] + 0.4 * (self.goal[0] - t[0]),
                t[1] + 0.4 * (self.goal[1] - t[1]),
            ];
        }
        self.place_arm_behind_object();
    }

    /// For push, sets the start configuration to [`Self::hold_configuration`].
    pub fn place_arm_behind_object(&mut self) {
        // Reach-push starts away from the disc: reaching it is half the task.
        if self.task == Task::Push && self.scene == Scene::Thesis {
            // The thesis's start pose stays; the disc goes into the hand.
            let q = &self.arm.init_q;
            let t = self.arm.tip(q);
            let a: f64 = self.arm.offsets.iter().zip(q).map(|(o, v)| o + v).sum();
            let h = self.arm.hold_offset(self.object.size);
            self.object.start = [t[0] + h * a.cos(), t[1] + h * a.sin()];
        } else if self.task == Task::Push {
            self.arm.init_q = self.hold_configuration();
        }
    }

    /// Joint angles with the disc held in the hand at its start, facing the
    /// goal: among IK solutions from a few seeds, the first whose links keep
    /// clear of the disc (the hand alone touches it).
    pub fn hold_configuration(&self) -> Vec<f64> {
        let (o, g) = (self.object.start, self.goal);
        let d = [g[0] - o[0], g[1] - o[1]];
        let n = (d[0] * d[0] + d[1] * d[1]).sqrt().max(1e-9);
        let h = self.arm.hold_offset(self.object.size);
        let behind = [o[0] - h * d[0] / n, o[1] - h * d[1] / n];
        let clear = self.object.size + self.arm.radius + 0.05;
        let heading = (self.arm.n_joints() > 3).then(|| d[1].atan2(d[0]));
        let mut best =
            crate::kinematics::ik_pose(&self.arm.chain(), behind, heading, &self.arm.init_q);
        for k in 0..25 {
            let seed: Vec<f64> = (0..self.arm.n_joints())
                .map(|i| {
                    if k == 0 {
                        self.arm.init_q[i]
                    } else {
                        self.arm.init_q[i] + 0.5 * (((k * 7 + i * 3) % 11) as f64 - 5.0)
                    }
                })
                .collect();
            let q = crate::kinematics::ik_pose(&self.arm.chain(), behind, heading, &seed);
            let tip = self.arm.tip(&q);
            let reached =
                ((tip[0] - behind[0]).powi(2) + (tip[1] - behind[1]).powi(2)).sqrt() < 1e-3;
            if reached && self.arm.hand_alone_near(&q, o, clear) {
                best = q;
                break;
            }
        }
        best
    }

    pub fn check(&self) -> Result<(), crate::EnvError> {
        let a = &self.arm;
        let n = a.links.len();
        if n == 0 || a.offsets.len() != n || a.init_q.len() != n {
            return Err(crate::EnvError::Spec(format!(
                "arm has {n} links, {} offsets and {} initial angles; all three must match",
                a.offsets.len(),
                a.init_q.len()
            )));
        }
        if a.links
            .iter()
            .chain([&a.radius, &self.object.size])
            .any(|v| !(v.is_finite() && *v > 0.0))
        {
            return Err(crate::EnvError::Spec(
                "lengths and sizes must be positive".into(),
            ));
        }
        if let Some(r) = &a.ranges {
            if r.len() != n || r.iter().any(|[lo, hi]| !(lo < hi)) {
                return Err(crate::EnvError::Spec(format!(
                    "arm has {n} joints and {} ranges; give one [low, high] with low < high per joint",
                    r.len()
                )));
            }
        }
        if let Some([w, h]) = self.viewport {
            if w == 0 || h == 0 || w > MAX_RENDER_SIDE || h > MAX_RENDER_SIDE {
                return Err(crate::EnvError::Spec(format!(
                    "viewport {w}x{h}: sides must be 1..={MAX_RENDER_SIDE}"
                )));
            }
        }
        if self.frame_skip == 0 {
            return Err(crate::EnvError::Spec(
                "frame_skip must be at least 1".into(),
            ));
        }
        Ok(())
    }
}
