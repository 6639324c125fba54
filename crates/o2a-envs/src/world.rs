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
//! **Deviation, measured**: with the joint ranges 1.5-3.0, 1.5-3.5 and 0.5-2.0
//! rad enforced, neither the goal (0, -1) nor the object (0, 3) is reachable
//! by this chain (closest tip distances 0.94 and 0.90 over a 31x41x31 grid of
//! the ranges). The reach XML of appendix 6.6 does not set `limited`, which in
//! the MuJoCo 1.x the thesis used meant the ranges were not enforced; we
//! follow that: joints are unlimited, and the ranges' midpoints are the start
//! configuration.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

pub use o2a_core::task::{Shift, Task};

pub type Rgb = [f64; 3];

/// Free camera (MuJoCo `mjvCamera`): looks at `lookat` from `distance`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CameraSpec {
    pub lookat: [f64; 3],
    pub distance: f64,
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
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
    /// Two fingers of two capsules each (base 0.15 long, splayed, then `finger` long).
    TwoFinger { finger: f64, spread: f64 },
    /// A flat paddle across the end of the last link (a different morphology
    /// for shift M): a capsule of `width` on a short stem.
    Paddle { width: f64 },
}

/// Where the disc rests in the two-finger V, behind the manipulator centre: with spread 0.15, capsule radius 0.03 and disc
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
}

impl ArmSpec {
    /// The thesis's 3-joint arm (appendix 6.6).
    pub fn thesis() -> Self {
        ArmSpec {
            base: [1.0, 2.1],
            links: vec![1.0, 1.1, 1.2],
            offsets: vec![0.0, -0.785, -1.57],
            // Midpoints of the ranges 1.5-3.0, 1.5-3.5, 0.5-2.0 (module doc).
            init_q: vec![2.25, 2.5, 1.25],
            radius: 0.03,
            colour: [0.0, 0.0, 0.0],
            gripper: Gripper::TwoFinger {
                finger: 0.2,
                spread: 0.15,
            },
            gear: DEFAULT_GEAR,
        }
    }

    /// Shift M's default: a 4-joint arm with other lengths, thicker links and
    /// a rod end effector.
    pub fn four_joint() -> Self {
        ArmSpec {
            base: [1.0, 2.1],
            links: vec![0.9, 0.8, 0.8, 0.8],
            offsets: vec![0.0, -0.6, -0.6, -0.6],
            init_q: vec![2.4, 1.8, 0.9, 0.6],
            radius: 0.045,
            colour: [0.25, 0.25, 0.25],
            gripper: Gripper::Paddle { width: 0.3 },
            gear: DEFAULT_GEAR,
        }
    }

    pub fn n_joints(&self) -> usize {
        self.links.len()
    }

    /// Distance from the last joint's frame origin (end of the last link) to the
    /// manipulator's centre point (between the fingers / at the rod's middle).
    pub fn tip_offset(&self) -> f64 {
        match self.gripper {
            Gripper::TwoFinger { finger, .. } => 0.1 + finger / 2.0,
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
            Gripper::TwoFinger { .. } => -HOLD_OFFSET,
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
            task,
            arm: ArmSpec::thesis(),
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
        };
        w.place_for_task();
        w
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
        if self.task == Task::Push {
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

    /// This world under `shift`, at the shift's default degree.
    pub fn with_shift(mut self, shift: Shift) -> Self {
        match shift {
            Shift::I => {}
            // §4.3.2: the viewpoint shift used elevations -48 and -38.
            Shift::V => self.camera.elevation_deg = -48.0,
            Shift::Obj => self.shift_object_colour([0.95, 0.8, 0.05]),
            Shift::ObjV => {
                self.shift_object_colour([0.95, 0.8, 0.05]);
                self.camera.elevation_deg = -38.0;
            }
            Shift::BG => {
                // The background objects of appendix 6.6 (bobject0, bobject1).
                self.clutter = vec![
                    ClutterSpec {
                        kind: ClutterKind::Box([0.15, 0.15, 0.1]),
                        pos: [1.2, -0.9],
                        colour: [0.1, 0.7, 0.2],
                    },
                    ClutterSpec {
                        kind: ClutterKind::Ellipsoid([0.1, 0.1, 0.3]),
                        pos: [1.9, -0.6],
                        colour: [0.0, 0.0, 0.0],
                    },
                ];
                self.floor_colour = [0.93, 0.87, 0.75];
            }
            Shift::M => {
                self.arm = ArmSpec::four_joint();
                self.place_for_task();
            }
            Shift::LL => self.goal[0] -= 1.0,
            Shift::LR => self.goal[0] += 1.0,
        }
        self
    }

    /// This world under `shift` at `degree` in [0, 1] (0 = the demonstration
    /// domain, 1 = the far end of the shift's range in `ranges`), for sweeps
    /// such as camera azimuth over 0-360 degrees (§5.2):
    /// - V: elevation from -90 towards -10 and azimuth from -90 by up to 360;
    /// - Obj / ObjV: the object's colour blends from red to yellow (ObjV also tilts the camera);
    /// - BG: up to 6 clutter bodies and a floor blending from white to sand;
    /// - M: link radius across its range (degree >= 0.5 also swaps in the 4-joint arm);
    /// - LL / LR: the goal moves sideways by up to 1.5.
    pub fn with_shift_degree(self, shift: Shift, degree: f64) -> Self {
        let d = degree.clamp(0.0, 1.0);
        let mut w = self;
        match shift {
            Shift::I => {}
            Shift::V => {
                w.camera.elevation_deg = lerp1(ranges::ELEVATION_DEG, d);
                w.camera.azimuth_deg = -90.0 + lerp1(ranges::AZIMUTH_DEG, d);
            }
            Shift::Obj | Shift::ObjV => {
                let from = if w.task.has_object() {
                    w.object.colour
                } else {
                    w.goal_colour
                };
                let to = [0.95, 0.8, 0.05];
                let c = [0, 1, 2].map(|i| from[i] + (to[i] - from[i]) * d);
                w.shift_object_colour(c);
                if shift == Shift::ObjV {
                    w.camera.elevation_deg = lerp1(ranges::ELEVATION_DEG, d);
                }
            }
            Shift::BG => {
                let n = (ranges::CLUTTER.1 as f64 * d).round() as usize;
                let full = w.clone().with_shift(Shift::BG);
                w.clutter = (0..n)
                    .map(|k| {
                        let base = full.clutter[k % full.clutter.len()];
                        ClutterSpec {
                            pos: [
                                base.pos[0] - 0.7 * (k / 2) as f64,
                                base.pos[1] + 0.35 * (k / 2) as f64,
                            ],
                            ..base
                        }
                    })
                    .collect();
                w.floor_colour = [0, 1, 2]
                    .map(|i| w.floor_colour[i] + (full.floor_colour[i] - w.floor_colour[i]) * d);
            }
            Shift::M => {
                if d >= 0.5 {
                    w.arm = ArmSpec::four_joint();
                }
                w.arm.radius = lerp1(ranges::LINK_RADIUS, d);
                w.place_for_task();
            }
            Shift::LL => w.goal[0] -= lerp1(ranges::LAYOUT_DX, d),
            Shift::LR => w.goal[0] += lerp1(ranges::LAYOUT_DX, d),
        }
        w
    }

    /// Obj: the task's object changes colour (the disc for push, the target
    /// zone for reach, Table 4.3).
    fn shift_object_colour(&mut self, c: Rgb) {
        if self.task.has_object() {
            self.object.colour = c;
        } else {
            self.goal_colour = c;
        }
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
        if self.frame_skip == 0 {
            return Err(crate::EnvError::Spec(
                "frame_skip must be at least 1".into(),
            ));
        }
        Ok(())
    }

    /// The MJCF model of this world.
    pub fn to_mjcf(&self) -> String {
        let mut x = String::new();
        let c = |v: Rgb| format!("{:.3} {:.3} {:.3} 1", v[0], v[1], v[2]);
        let _ = writeln!(x, "<mujoco model=\"o2a_{}\">", self.task.name());
        x.push_str("  <compiler inertiafromgeom=\"true\" angle=\"radian\" autolimits=\"true\"/>\n");
        x.push_str("  <option timestep=\"0.01\" gravity=\"0 0 0\" iterations=\"20\" integrator=\"Euler\"/>\n");
        // Shadows and multisampling off: 40x faster on llvmpipe.
        x.push_str("  <visual>\n    <global offwidth=\"512\" offheight=\"512\"/>\n    <quality shadowsize=\"0\" offsamples=\"0\"/>\n    <headlight ambient=\"0.4 0.4 0.4\" diffuse=\"0.5 0.5 0.5\" specular=\"0 0 0\"/>\n  </visual>\n");
        x.push_str("  <default>\n    <joint armature=\"0.04\" damping=\"1\"/>\n    <geom friction=\".8 .1 .1\" density=\"300\" margin=\"0.002\" condim=\"1\" contype=\"1\" conaffinity=\"1\"/>\n  </default>\n");
        x.push_str("  <worldbody>\n");
        x.push_str(
            "    <light diffuse=\".9 .9 .9\" pos=\"0 0 5\" dir=\"0 0 -1\" castshadow=\"false\"/>\n",
        );
        let _ = writeln!(
            x,
            "    <geom name=\"floor\" type=\"plane\" pos=\"0 0.5 -0.15\" size=\"8 8 0.1\" rgba=\"{}\" contype=\"0\" conaffinity=\"0\"/>",
            c(self.floor_colour)
        );
        // The arm.
        let a = &self.arm;
        let mut indent = String::from("    ");
        for i in 0..a.links.len() {
            let (pos, name) = if i == 0 {
                (format!("{} {} 0", a.base[0], a.base[1]), "palm".to_string())
            } else {
                (format!("{} 0 0", a.links[i - 1]), format!("link{i}"))
            };
            let _ = writeln!(
                x,
                "{indent}<body name=\"{name}\" pos=\"{pos}\" axisangle=\"0 0 1 {}\">",
                a.offsets[i]
            );
            let _ = writeln!(
                x,
                "{indent}  <joint name=\"j{i}\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 0 1\"/>"
            );
            let _ = writeln!(
                x,
                "{indent}  <geom name=\"link{i}_geom\" type=\"capsule\" fromto=\"0 0 0 {} 0 0\" size=\"{}\" rgba=\"{}\"/>",
                a.links[i],
                a.radius,
                c(a.colour)
            );
            indent.push_str("  ");
        }
        let last = a.links[a.links.len() - 1];
        let _ = writeln!(x, "{indent}<body name=\"hand\" pos=\"{last} 0 0\">");
        let r = a.radius;
        match a.gripper {
            Gripper::TwoFinger { finger, spread } => {
                for (k, s) in [(0, 1.0), (1, -1.0)] {
                    let y = s * spread;
                    let _ = writeln!(
                        x,
                        "{indent}  <geom name=\"finger{k}_base\" type=\"capsule\" fromto=\"0 0 0 0.1 {y} 0\" size=\"{r}\" rgba=\"{}\"/>",
                        c(a.colour)
                    );
                    let _ = writeln!(
                        x,
                        "{indent}  <geom name=\"finger{k}_tip\" type=\"capsule\" fromto=\"0.1 {y} 0 {} {y} 0\" size=\"{r}\" rgba=\"{}\"/>",
                        0.1 + finger,
                        c(a.colour)
                    );
                }
            }
            Gripper::Paddle { width } => {
                let _ = writeln!(
                    x,
                    "{indent}  <geom name=\"stem\" type=\"capsule\" fromto=\"0 0 0 {PADDLE_STEM} 0 0\" size=\"{r}\" rgba=\"{}\"/>",
                    c(a.colour)
                );
                let _ = writeln!(
                    x,
                    "{indent}  <geom name=\"paddle\" type=\"capsule\" fromto=\"{PADDLE_STEM} {} 0 {PADDLE_STEM} {} 0\" size=\"{r}\" rgba=\"{}\"/>",
                    -width / 2.0,
                    width / 2.0,
                    c(a.colour)
                );
            }
        }
        let _ = writeln!(
            x,
            "{indent}  <site name=\"tip\" pos=\"{} 0 0\" size=\"0.01\" rgba=\"0 0 0 0\"/>",
            a.tip_offset()
        );
        let _ = writeln!(x, "{indent}</body>");
        for _ in 0..a.links.len() {
            indent.truncate(indent.len() - 2);
            let _ = writeln!(x, "{indent}</body>");
        }
        // The object: always present so every task's model has the same
        // state layout; for reach it is parked far outside the view.
        let o = &self.object;
        let start = if self.task.has_object() {
            o.start
        } else {
            [20.0, 20.0]
        };
        let _ = writeln!(
            x,
            "    <body name=\"object\" pos=\"{} {} 0\">",
            start[0], start[1]
        );
        let geom = match o.shape {
            Shape::Cylinder => format!("type=\"cylinder\" size=\"{} {DISC_HALF_HEIGHT}\"", o.size),
            Shape::Box => format!(
                "type=\"box\" size=\"{s} {s} {DISC_HALF_HEIGHT}\"",
                s = o.size
            ),
            Shape::Sphere => format!("type=\"sphere\" size=\"{}\"", o.size),
        };
        let _ = writeln!(
            x,
            "      <geom name=\"object_geom\" {geom} rgba=\"{}\"/>",
            c(o.colour)
        );
        x.push_str("      <joint name=\"obj_slidex\" type=\"slide\" pos=\"0 0 0\" axis=\"1 0 0\" damping=\"0.5\"/>\n");
        x.push_str("      <joint name=\"obj_slidey\" type=\"slide\" pos=\"0 0 0\" axis=\"0 1 0\" damping=\"0.5\"/>\n");
        x.push_str("    </body>\n");
        let _ = writeln!(
            x,
            "    <body name=\"goal\" pos=\"{} {} -0.145\">\n      <geom name=\"goal_geom\" type=\"box\" size=\"0.2 0.2 0.01\" rgba=\"{}\" contype=\"0\" conaffinity=\"0\"/>\n    </body>",
            self.goal[0],
            self.goal[1],
            c(self.goal_colour)
        );
        for (i, cl) in self.clutter.iter().enumerate() {
            let g = match cl.kind {
                ClutterKind::Box(s) => format!("type=\"box\" size=\"{} {} {}\"", s[0], s[1], s[2]),
                ClutterKind::Ellipsoid(s) => {
                    format!("type=\"ellipsoid\" size=\"{} {} {}\"", s[0], s[1], s[2])
                }
            };
            // Background clutter is seen, not touched.
            let _ = writeln!(
                x,
                "    <body name=\"clutter{i}\" pos=\"{} {} 0\">\n      <geom {g} rgba=\"{}\" contype=\"0\" conaffinity=\"0\"/>\n    </body>",
                cl.pos[0],
                cl.pos[1],
                c(cl.colour)
            );
        }
        x.push_str("  </worldbody>\n");
        // The start configuration as a keyframe, so other tools (MuJoCo's
        // Python bindings in the tests) reset to the same state.
        let mut qpos: Vec<String> = a.init_q.iter().map(|v| format!("{v:.17}")).collect();
        qpos.extend(["0".to_string(), "0".to_string()]);
        let _ = writeln!(
            x,
            "  <keyframe>\n    <key name=\"home\" qpos=\"{}\"/>\n  </keyframe>",
            qpos.join(" ")
        );
        x.push_str("  <actuator>\n");
        for i in 0..a.links.len() {
            let _ = writeln!(
                x,
                "    <motor joint=\"j{i}\" ctrlrange=\"-3 3\" ctrllimited=\"true\" gear=\"{}\"/>",
                a.gear
            );
        }
        x.push_str("  </actuator>\n</mujoco>\n");
        x
    }
}
