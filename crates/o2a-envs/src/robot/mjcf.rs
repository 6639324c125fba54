//! MJCF of a [`RobotSpec`]: table, task objects, and the arm (links nested
//! by the UR5's DH transforms) or the hand-held tool.
//!
//! Collision classes: the table collides with objects (contype 1); objects
//! with everything (3); the tool only with objects (2); the arm's links with
//! nothing (0), so only the tool touches the scene, as in the real set-up
//! where the arm moves above the table.

use std::fmt::Write as _;

use super::{BASE, Performer, RobotSpec, RobotTask, tool_length, ur5};

fn rgb(c: [f64; 3]) -> String {
    format!("{:.3} {:.3} {:.3} 1", c[0], c[1], c[2])
}

/// The tool's geoms in the tool frame (z along the tool, away from the flange).
fn tool_geoms(task: RobotTask, indent: &str) -> String {
    let l = tool_length(task);
    let c = "contype=\"2\" conaffinity=\"2\" condim=\"3\" friction=\"0.6 0.005 0.0001\"";
    let mut x = String::new();
    match task {
        RobotTask::Push => {
            // the gripper tool: a rod ending in two jaws, whose closed
            // front (a plate across the push) does the pushing
            let _ = writeln!(
                x,
                "{indent}<geom type=\"capsule\" fromto=\"0 0 0.01 0 0 {:.3}\" size=\"0.01\" rgba=\"0.2 0.2 0.22 1\" contype=\"0\" conaffinity=\"0\"/>",
                l - 0.015
            );
            let _ = writeln!(
                x,
                "{indent}<geom name=\"tool\" type=\"box\" pos=\"0 0 {l:.3}\" size=\"0.03 0.008 0.015\" rgba=\"0.2 0.2 0.22 1\" {c}/>"
            );
            for sx in [-1.0, 1.0] {
                let _ = writeln!(
                    x,
                    "{indent}<geom type=\"box\" pos=\"{:.3} 0.015 {l:.3}\" size=\"0.005 0.012 0.012\" rgba=\"0.2 0.2 0.22 1\" contype=\"0\" conaffinity=\"0\"/>",
                    sx * 0.026
                );
            }
        }
        RobotTask::Hammer => {
            let _ = writeln!(
                x,
                "{indent}<geom type=\"capsule\" fromto=\"0 0 0.01 0 0 {:.3}\" size=\"0.01\" rgba=\"0.7 0.5 0.3 1\" contype=\"0\" conaffinity=\"0\"/>",
                l - 0.018
            );
            // the head across the handle's end, its centre the working point
            let _ = writeln!(
                x,
                "{indent}<geom name=\"tool\" type=\"box\" pos=\"0 0 {l:.3}\" size=\"0.045 0.018 0.018\" rgba=\"0.25 0.25 0.28 1\" {c}/>"
            );
        }
        RobotTask::Sweep => {
            let _ = writeln!(
                x,
                "{indent}<geom type=\"capsule\" fromto=\"0 0 0.01 0 0 {:.3}\" size=\"0.01\" rgba=\"0.15 0.6 0.2 1\" contype=\"0\" conaffinity=\"0\"/>",
                l - 0.04
            );
            let _ = writeln!(
                x,
                "{indent}<geom name=\"tool\" type=\"box\" pos=\"0 0 {:.3}\" size=\"0.012 0.07 0.02\" rgba=\"0.15 0.6 0.2 1\" {c}/>",
                l - 0.02
            );
        }
        RobotTask::Strike => {
            let _ = writeln!(
                x,
                "{indent}<geom name=\"tool\" type=\"capsule\" fromto=\"0 0 0.01 0 0 {:.3}\" size=\"0.01\" rgba=\"0.55 0.35 0.2 1\" {c}/>",
                l - 0.01
            );
        }
    }
    let _ = writeln!(
        x,
        "{indent}<site name=\"tip\" pos=\"0 0 {l:.4}\" size=\"0.004\" rgba=\"0 0 0 0\"/>"
    );
    x
}

/// The arm: base column and six links nested by the DH transforms, the tool
/// on the flange. Each link body's frame is DH frame i-1 (its hinge about
/// z), its child sits at (a_i, 0, d_i) turned by Rx(alpha_i).
fn arm(task: RobotTask) -> String {
    let mut x = String::new();
    let _ = writeln!(
        x,
        "    <body name=\"base\" pos=\"{} {} {}\">\n      <geom type=\"cylinder\" size=\"0.06 0.03\" pos=\"0 0 0.03\" rgba=\"0.6 0.65 0.7 1\" contype=\"0\" conaffinity=\"0\"/>",
        BASE[0], BASE[1], BASE[2]
    );
    let mut indent = String::from("      ");
    let mut pos = [0.0; 3];
    let mut quat = [1.0, 0.0, 0.0, 0.0];
    for (i, p) in ur5::UR5_DH.iter().enumerate() {
        let _ = writeln!(
            x,
            "{indent}<body name=\"link{}\" pos=\"{:.6} {:.6} {:.6}\" quat=\"{:.9} {:.9} {:.9} {:.9}\" gravcomp=\"1\">",
            i + 1,
            pos[0],
            pos[1],
            pos[2],
            quat[0],
            quat[1],
            quat[2],
            quat[3]
        );
        indent.push_str("  ");
        let _ = writeln!(
            x,
            "{indent}<joint name=\"j{}\" type=\"hinge\" axis=\"0 0 1\" range=\"{:.4} {:.4}\" damping=\"30\" armature=\"0.1\"/>",
            i + 1,
            -ur5::JOINT_LIMIT,
            ur5::JOINT_LIMIT
        );
        let (a, d) = (p.a, p.d);
        let radius = if i < 3 { 0.04 } else { 0.032 };
        if a.abs() + d.abs() > 1e-9 {
            let _ = writeln!(
                x,
                "{indent}<geom type=\"capsule\" fromto=\"0 0 0 {a:.6} 0 {d:.6}\" size=\"{radius}\" mass=\"1\" rgba=\"0.62 0.66 0.72 1\" contype=\"0\" conaffinity=\"0\"/>"
            );
        } else {
            let _ = writeln!(
                x,
                "{indent}<geom type=\"sphere\" size=\"{radius}\" mass=\"1\" rgba=\"0.62 0.66 0.72 1\" contype=\"0\" conaffinity=\"0\"/>"
            );
        }
        pos = [a, 0.0, d];
        quat = ur5::quat_x(p.alpha);
    }
    let _ = writeln!(
        x,
        "{indent}<body name=\"tool_body\" pos=\"{:.6} {:.6} {:.6}\" quat=\"{:.9} {:.9} {:.9} {:.9}\" gravcomp=\"1\">",
        pos[0], pos[1], pos[2], quat[0], quat[1], quat[2], quat[3]
    );
    x.push_str(&tool_geoms(task, &format!("{indent}  ")));
    let _ = writeln!(x, "{indent}</body>");
    for _ in 0..6 {
        indent.truncate(indent.len() - 2);
        let _ = writeln!(x, "{indent}</body>");
    }
    x.push_str("    </body>\n");
    x
}

/// The tool alone on a mocap body, pointing down, with a skin-coloured
/// forearm above it: the demonstrator of shift M.
fn hand(task: RobotTask) -> String {
    let mut x = String::new();
    // Rx(pi): the tool's z axis points down.
    x.push_str("    <body name=\"tool_body\" mocap=\"true\" pos=\"0 0 0.4\" quat=\"0 1 0 0\">\n");
    x.push_str("      <geom type=\"capsule\" fromto=\"0 0 -0.25 0 0 -0.02\" size=\"0.03\" rgba=\"0.9 0.72 0.6 1\" contype=\"0\" conaffinity=\"0\"/>\n");
    x.push_str(&tool_geoms(task, "      "));
    x.push_str("    </body>\n");
    x
}

fn objects(s: &RobotSpec) -> String {
    let obj = rgb(s.object_rgb);
    let free = "contype=\"3\" conaffinity=\"3\" condim=\"3\" friction=\"0.5 0.005 0.0001\"";
    let mut x = String::new();
    match s.task {
        RobotTask::Push => {
            x.push_str("    <geom name=\"target\" type=\"cylinder\" pos=\"0 -0.12 0.0005\" size=\"0.05 0.0005\" rgba=\"0.1 0.2 0.85 1\" contype=\"0\" conaffinity=\"0\"/>\n");
            let shape = if s.object_changed {
                "type=\"box\" size=\"0.028 0.028 0.015\""
            } else {
                "type=\"cylinder\" size=\"0.03 0.015\""
            };
            let _ = writeln!(
                x,
                "    <body name=\"object\" pos=\"0 0.08 0.0151\">\n      <freejoint/>\n      <geom {shape} mass=\"0.1\" rgba=\"{obj}\" {free}/>\n    </body>"
            );
        }
        RobotTask::Hammer => {
            let (size, h) = if s.object_changed {
                ("0.02 0.02 0.035", 0.035)
            } else {
                ("0.025 0.025 0.025", 0.025)
            };
            let _ = writeln!(
                x,
                "    <body name=\"object\" pos=\"{} {} {h}\">\n      <geom name=\"object\" type=\"box\" size=\"{size}\" rgba=\"{obj}\" {free}/>\n    </body>",
                HAMMER_BLOCK[0], HAMMER_BLOCK[1]
            );
        }
        RobotTask::Sweep => {
            let _ = writeln!(
                x,
                "    <geom name=\"tray\" type=\"box\" pos=\"{} 0 0.0005\" size=\"{} {} 0.0005\" rgba=\"0.05 0.05 0.05 1\" contype=\"0\" conaffinity=\"0\"/>",
                TRAY[0], TRAY[1], TRAY[2]
            );
            for (i, p) in SWEEP_PIECES.iter().enumerate() {
                let _ = writeln!(
                    x,
                    "    <body name=\"piece{i}\" pos=\"{} {} 0.0121\" euler=\"0 0 {}\">\n      <freejoint/>\n      <geom type=\"box\" size=\"0.012 0.01 0.012\" mass=\"0.01\" rgba=\"{obj}\" {free}/>\n    </body>",
                    p[0],
                    p[1],
                    0.4 * i as f64
                );
            }
        }
        RobotTask::Strike => {
            let colours = [s.object_rgb, [0.95, 0.8, 0.1], [0.15, 0.3, 0.85]];
            for (i, c) in colours.iter().enumerate() {
                let _ = writeln!(
                    x,
                    "    <body name=\"cube{i}\" pos=\"{} {} {:.4}\">\n      <freejoint/>\n      <geom name=\"cube{i}\" type=\"box\" size=\"0.02 0.02 0.02\" mass=\"0.03\" rgba=\"{}\" {free}/>\n    </body>",
                    STACK[0],
                    STACK[1],
                    0.0201 + 0.0401 * i as f64,
                    rgb(*c)
                );
            }
        }
    }
    x
}

/// Where the sweep's pieces start (x, y), left of the tray (the real
/// demonstrations sweep from left to right).
pub const SWEEP_PIECES: [[f64; 2]; 5] = [
    [-0.04, -0.03],
    [-0.04, 0.03],
    [0.0, 0.0],
    [0.035, -0.025],
    [0.035, 0.025],
];

/// The tray's region on the table: x centre, x half-width, y half-depth
/// (centred on y = 0).
pub const TRAY: [f64; 3] = [0.15, 0.05, 0.08];

/// The hammer's target block (x, y): struck from the left, as in the demos.
pub const HAMMER_BLOCK: [f64; 2] = [0.05, 0.0];

/// The stack of cubes (x, y), knocked from the left.
pub const STACK: [f64; 2] = [0.06, 0.0];

pub(super) fn world(s: &RobotSpec) -> String {
    let mut x = String::new();
    let _ = writeln!(x, "<mujoco model=\"ur5_{}\">", s.task.name());
    x.push_str("  <compiler angle=\"radian\"/>\n");
    x.push_str(
        "  <option timestep=\"0.002\" gravity=\"0 0 -9.81\" integrator=\"implicitfast\"/>\n",
    );
    x.push_str("  <visual>\n    <global offwidth=\"512\" offheight=\"512\"/>\n    <quality shadowsize=\"0\" offsamples=\"0\"/>\n    <headlight ambient=\"0.45 0.45 0.45\" diffuse=\"0.5 0.5 0.5\" specular=\"0 0 0\"/>\n  </visual>\n");
    x.push_str("  <worldbody>\n");
    x.push_str(
        "    <light diffuse=\".6 .6 .6\" pos=\"0 0 2\" dir=\"0 0 -1\" castshadow=\"false\"/>\n",
    );
    let _ = writeln!(
        x,
        "    <geom name=\"table\" type=\"plane\" size=\"1.2 1.2 0.01\" rgba=\"{}\" contype=\"1\" conaffinity=\"1\" friction=\"0.4 0.005 0.0001\"/>",
        rgb(s.table_rgb)
    );
    if s.clutter {
        x.push_str("    <geom type=\"box\" pos=\"0.2 0.2 0.04\" size=\"0.04 0.04 0.04\" rgba=\"0.1 0.6 0.2 1\" contype=\"0\" conaffinity=\"0\"/>\n");
        x.push_str("    <geom type=\"ellipsoid\" pos=\"0.22 -0.22 0.05\" size=\"0.03 0.03 0.05\" rgba=\"0.05 0.05 0.05 1\" contype=\"0\" conaffinity=\"0\"/>\n");
        x.push_str("    <geom type=\"cylinder\" pos=\"-0.2 0.25 0.03\" size=\"0.035 0.03\" rgba=\"0.9 0.6 0.1 1\" contype=\"0\" conaffinity=\"0\"/>\n");
    }
    // The arm first: its joints are qpos[0..6].
    x.push_str(&match s.performer {
        Performer::Arm => arm(s.task),
        Performer::Hand => hand(s.task),
    });
    x.push_str(&objects(s));
    x.push_str("  </worldbody>\n");
    if s.performer == Performer::Arm {
        x.push_str("  <actuator>\n");
        for i in 1..=6 {
            let _ = writeln!(
                x,
                "    <position name=\"a{i}\" joint=\"j{i}\" kp=\"600\" ctrlrange=\"{:.4} {:.4}\" ctrllimited=\"true\"/>",
                -ur5::JOINT_LIMIT,
                ur5::JOINT_LIMIT
            );
        }
        x.push_str("  </actuator>\n");
    }
    x.push_str("</mujoco>\n");
    x
}
