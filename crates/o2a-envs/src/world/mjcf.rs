//! A [`WorldSpec`]'s MJCF model.

use std::fmt::Write as _;

use super::{
    ClutterKind, DISC_HALF_HEIGHT, Gripper, MAX_RENDER_SIDE, PADDLE_STEM, Rgb, Scene, Shape,
    WorldSpec,
};

impl WorldSpec {
    /// The MJCF model of this world.
    pub fn to_mjcf(&self) -> String {
        let mut x = String::new();
        let c = |v: Rgb| format!("{:.3} {:.3} {:.3} 1", v[0], v[1], v[2]);
        let _ = writeln!(x, "<mujoco model=\"o2a_{}\">", self.task.name());
        x.push_str("  <compiler inertiafromgeom=\"true\" angle=\"radian\" autolimits=\"true\"/>\n");
        x.push_str("  <option timestep=\"0.01\" gravity=\"0 0 0\" iterations=\"20\" integrator=\"Euler\"/>\n");
        // Shadows and multisampling off: 40x faster on llvmpipe. The thesis
        // scene keeps MuJoCo's default headlight, as its files do.
        match self.scene {
            Scene::Wide => x.push_str("  <visual>\n    <global offwidth=\"512\" offheight=\"512\"/>\n    <quality shadowsize=\"0\" offsamples=\"0\"/>\n    <headlight ambient=\"0.4 0.4 0.4\" diffuse=\"0.5 0.5 0.5\" specular=\"0 0 0\"/>\n  </visual>\n"),
            Scene::Thesis => {
                let _ = writeln!(
                    x,
                    "  <visual>\n    <global offwidth=\"{MAX_RENDER_SIDE}\" offheight=\"{MAX_RENDER_SIDE}\"/>\n    <quality shadowsize=\"0\" offsamples=\"0\"/>\n  </visual>"
                );
            }
        }
        x.push_str("  <default>\n    <joint armature=\"0.04\" damping=\"1\"/>\n    <geom friction=\".8 .1 .1\" density=\"300\" margin=\"0.002\" condim=\"1\" contype=\"1\" conaffinity=\"1\"/>\n  </default>\n");
        x.push_str("  <worldbody>\n");
        x.push_str(
            "    <light diffuse=\".9 .9 .9\" pos=\"0 0 5\" dir=\"0 0 -1\" castshadow=\"false\"/>\n",
        );
        // The thesis's floor is 4 x 4 (half-sizes) about (0, 0.5).
        let floor = match self.scene {
            Scene::Wide => 8,
            Scene::Thesis => 4,
        };
        let _ = writeln!(
            x,
            "    <geom name=\"floor\" type=\"plane\" pos=\"0 0.5 -0.15\" size=\"{floor} {floor} 0.1\" rgba=\"{}\" contype=\"0\" conaffinity=\"0\"/>",
            c(self.floor_colour)
        );
        // The arm.
        let a = &self.arm;
        let mut indent = String::from("    ");
        if let Some(p) = a.palm {
            let _ = writeln!(
                x,
                "{indent}<body name=\"palm\" pos=\"{} {} 0\">\n{indent}  <geom name=\"palm_geom\" type=\"capsule\" fromto=\"0 0 -0.1 0 0 0.1\" size=\"{}\" rgba=\"{}\"/>",
                a.base[0],
                a.base[1],
                p.radius,
                c(p.colour)
            );
            indent.push_str("  ");
        }
        for i in 0..a.links.len() {
            let (pos, name) = if i == 0 {
                match a.palm {
                    Some(p) => (format!("0 0 {}", p.link_z), "link0".to_string()),
                    None => (format!("{} {} 0", a.base[0], a.base[1]), "palm".to_string()),
                }
            } else {
                (format!("{} 0 0", a.links[i - 1]), format!("link{i}"))
            };
            let _ = writeln!(
                x,
                "{indent}<body name=\"{name}\" pos=\"{pos}\" axisangle=\"0 0 1 {}\">",
                a.offsets[i]
            );
            let range = match &a.ranges {
                Some(r) => format!(" range=\"{} {}\"", r[i][0], r[i][1]),
                None => String::new(),
            };
            let _ = writeln!(
                x,
                "{indent}  <joint name=\"j{i}\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 0 1\"{range}/>"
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
            Gripper::TwoFinger {
                base,
                finger,
                spread,
            } => {
                for (k, s) in [(0, 1.0), (1, -1.0)] {
                    let y = s * spread;
                    let _ = writeln!(
                        x,
                        "{indent}  <geom name=\"finger{k}_base\" type=\"capsule\" fromto=\"0 0 0 {base} {y} 0\" size=\"{r}\" rgba=\"{}\"/>",
                        c(a.colour)
                    );
                    let _ = writeln!(
                        x,
                        "{indent}  <geom name=\"finger{k}_tip\" type=\"capsule\" fromto=\"{base} {y} 0 {} {y} 0\" size=\"{r}\" rgba=\"{}\"/>",
                        base + finger,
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
        for _ in 0..a.links.len() + usize::from(a.palm.is_some()) {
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
            "    <body name=\"object\" pos=\"{} {} {}\">",
            start[0],
            start[1],
            self.object_z()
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
