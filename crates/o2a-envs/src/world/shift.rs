//! Domain shifts (Table 4.3) as functions from one [`WorldSpec`] to another.

use super::{
    ArmSpec, CameraSpec, ClutterKind, ClutterSpec, Rgb, Scene, Shift, WorldSpec, lerp1, ranges,
};

impl WorldSpec {
    /// This world under `shift`, at the shift's default degree.
    pub fn with_shift(mut self, shift: Shift) -> Self {
        if self.scene == Scene::Thesis {
            return self.with_thesis_shift(shift);
        }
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
                self.arm = ArmSpec::wide_four_joint();
                self.place_for_task();
            }
            Shift::LL => self.goal[0] -= 1.0,
            Shift::LR => self.goal[0] += 1.0,
        }
        self
    }

    /// The thesis scene's shifts, from the variants of its files where one
    /// exists: Obj as `..._Obj1.xml` (green instead of the task's red or blue),
    /// BG as `..._BG.xml` (a green box and a black ellipsoid, floor still
    /// white), M as `..._m4dof.xml` with its own camera, V and Obj+V at the
    /// elevations -48 and -38 of `viewer_setup`, and L-L / L-R with the goal at
    /// (1, -0.8) / (-1, -0.8), the two target positions `..._reward_eval_*.xml`
    /// note, left and right of the image. Within the joint ranges the
    /// manipulator centre reaches (1, -0.8) but comes only within 0.13 of
    /// (-1, -0.8).
    fn with_thesis_shift(mut self, shift: Shift) -> Self {
        const GREEN: Rgb = [0.0, 1.0, 0.0];
        match shift {
            Shift::I => {}
            Shift::V => self.camera.elevation_deg = -48.0,
            Shift::Obj => self.shift_object_colour(GREEN),
            Shift::ObjV => {
                self.shift_object_colour(GREEN);
                self.camera.elevation_deg = -38.0;
            }
            Shift::BG => {
                self.clutter = vec![
                    ClutterSpec {
                        kind: ClutterKind::Box([0.1, 0.1, 0.1]),
                        pos: [1.2, -0.9],
                        colour: GREEN,
                    },
                    ClutterSpec {
                        kind: ClutterKind::Ellipsoid([0.1, 0.1, 0.1]),
                        pos: [1.9, -0.6],
                        colour: [0.0, 0.0, 0.0],
                    },
                ];
            }
            Shift::M => {
                self.arm = ArmSpec::thesis_four_joint();
                self.camera.lookat = CameraSpec::thesis_four_joint().lookat;
                self.place_for_task();
            }
            // The camera looks down with -y up, so +x is the image's left.
            Shift::LL => self.goal = [1.0, -0.8],
            Shift::LR => self.goal = [-1.0, -0.8],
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
                    w.arm = match w.scene {
                        Scene::Thesis => ArmSpec::thesis_four_joint(),
                        Scene::Wide => ArmSpec::wide_four_joint(),
                    };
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
}
