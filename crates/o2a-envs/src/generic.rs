//! The generic action set, a stand-in for UCF101 (pre-training data): 20
//! classes of object motion that are not reach, push or reach-push, each clip
//! a kinematic animation of mocap bodies rendered by MuJoCo, with broad
//! variation of camera, colours, background, shapes, actor size, speed and
//! position in the frame (not always centred: the thesis blames its layout
//! failure on UCF101's centred actions).
//!
//! Motions are analytic trajectories rather than simulated physics: a
//! stand-in needs distinct, controllable motion dynamics, and kinematics
//! render without stepping (about 3 ms a frame).

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;
use std::rc::Rc;

use mujoco_rs::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::EnvError;
use crate::env::{RendererSlot, render_with};
use crate::world::{CameraSpec, Rgb};

/// The action classes (none is reach, push or reach-push).
pub const CLASSES: [&str; 20] = [
    "bounce",
    "roll",
    "spin",
    "swing",
    "slide_stop",
    "collide",
    "topple",
    "orbit",
    "throw",
    "stack",
    "zigzag",
    "oscillate",
    "drop",
    "rise",
    "figure_eight",
    "spiral",
    "shake",
    "wave",
    "tumble",
    "chase",
];

/// Frames per clip: the N_f = 16 the extractor samples (Fig 3.5), stored
/// directly, so a clip is exactly one network input.
pub const FRAMES: usize = 16;

const SHAPES: [&str; 4] = ["box", "sphere", "cylinder", "ellipsoid"];

/// The pose of actor `k` at time `t` in [0, 1]: position and yaw/pitch (rad).
fn pose(class: &str, k: usize, t: f64, p: &Params) -> ([f64; 3], f64, f64) {
    let s = p.speed;
    let tt = (t * s).min(1.0 + (s - 1.0).max(0.0)); // faster classes cover more cycles
    let a = p.amplitude;
    let [cx, cy] = p.centre;
    let z0 = p.size;
    let dir = p.heading;
    let (ux, uy) = (dir.cos(), dir.sin());
    let line = |d: f64| [cx + d * ux, cy + d * uy];
    match class {
        "bounce" => {
            let h = a * (tt * 3.0 * PI).sin().abs();
            let [x, y] = line(a * (tt - 0.5));
            ([x, y, z0 + h], 0.0, 0.0)
        }
        "roll" => {
            let [x, y] = line(2.0 * a * (tt - 0.5));
            ([x, y, z0], dir, tt * 4.0 * PI)
        }
        "spin" => ([cx, cy, z0], tt * 4.0 * PI, 0.0),
        "swing" => {
            let ang = 0.9 * (tt * 2.0 * PI).sin();
            let [x, y] = line(a * ang.sin());
            ([x, y, z0 + a * (1.0 - ang.cos()) + 0.1], 0.0, 0.0)
        }
        "slide_stop" => {
            let d = 2.0 * a * (1.0 - (-4.0 * tt).exp()) - a;
            let [x, y] = line(d);
            ([x, y, z0], dir, 0.0)
        }
        "collide" => {
            // two actors meet in the middle and rebound
            let m = if tt < 0.5 {
                1.0 - 2.0 * tt
            } else {
                (2.0 * tt - 1.0) * 0.6
            };
            let d = if k == 0 {
                -a * m - p.size
            } else {
                a * m + p.size
            };
            let [x, y] = line(d);
            ([x, y, z0], 0.0, 0.0)
        }
        "topple" => {
            let ang = (tt * 1.4).min(1.0) * PI / 2.0;
            let [x, y] = line(p.size * ang.sin());
            ([x, y, z0 * 2.0 * ang.cos().max(0.5)], dir, ang)
        }
        "orbit" => {
            let th = tt * 2.0 * PI + p.phase;
            ([cx + a * th.cos(), cy + a * th.sin(), z0], th, 0.0)
        }
        "throw" => {
            let [x, y] = line(2.0 * a * (tt - 0.5));
            ([x, y, z0 + 4.0 * a * tt * (1.0 - tt)], 0.0, tt * 2.0 * PI)
        }
        "stack" => {
            if k == 0 {
                ([cx, cy, z0], 0.0, 0.0)
            } else {
                let u = (tt * 1.3).min(1.0);
                let [x, y] = line(a * (1.0 - u));
                let lift = if u < 1.0 {
                    (u * PI).sin() * a * 0.5
                } else {
                    0.0
                };
                ([x, y, z0 + 2.0 * p.size * u + lift], 0.0, 0.0)
            }
        }
        "zigzag" => {
            let seg = (tt * 4.0).fract();
            let side = if ((tt * 4.0) as usize).is_multiple_of(2) {
                seg
            } else {
                1.0 - seg
            };
            let along = 2.0 * a * (tt - 0.5);
            (
                [
                    cx + along * ux - (side - 0.5) * a * uy,
                    cy + along * uy + (side - 0.5) * a * ux,
                    z0,
                ],
                0.0,
                0.0,
            )
        }
        "oscillate" => {
            let [x, y] = line(a * (tt * 4.0 * PI).sin());
            ([x, y, z0], 0.0, 0.0)
        }
        "drop" => (
            [cx, cy, z0 + 2.0 * a * (1.0 - (tt * 1.4).min(1.0).powi(2))],
            0.0,
            0.0,
        ),
        "rise" => ([cx, cy, z0 + 2.0 * a * tt], 0.0, 0.0),
        "figure_eight" => {
            let th = tt * 2.0 * PI;
            (
                [cx + a * th.sin(), cy + a * th.sin() * th.cos(), z0],
                0.0,
                0.0,
            )
        }
        "spiral" => {
            let th = tt * 4.0 * PI;
            let r = a * tt;
            ([cx + r * th.cos(), cy + r * th.sin(), z0], 0.0, 0.0)
        }
        "shake" => {
            let j = 0.08 * a;
            (
                [cx + j * (tt * 37.0).sin(), cy + j * (tt * 29.0).cos(), z0],
                0.3 * (tt * 41.0).sin(),
                0.0,
            )
        }
        "wave" => {
            let [x, y] = line(2.0 * a * (tt - 0.5));
            (
                [x, y, z0 + 0.5 * a * (1.0 + (tt * 6.0 * PI).sin())],
                0.0,
                0.0,
            )
        }
        "tumble" => ([cx, cy, z0 + 0.3 * a], 0.0, tt * 3.0 * PI),
        "chase" => {
            let th = tt * 2.0 * PI + if k == 0 { 0.0 } else { -0.8 };
            ([cx + a * th.cos(), cy + a * 0.6 * th.sin(), z0], th, 0.0)
        }
        _ => ([cx, cy, z0], 0.0, 0.0),
    }
}

fn actors(class: &str) -> usize {
    match class {
        "collide" | "stack" | "chase" => 2,
        _ => 1,
    }
}

/// One clip's randomised parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    pub camera: CameraSpec,
    pub centre: [f64; 2],
    pub heading: f64,
    pub amplitude: f64,
    pub size: f64,
    pub speed: f64,
    pub phase: f64,
    pub shapes: Vec<&'static str>,
    pub colours: Vec<Rgb>,
    pub floor: Rgb,
    pub clutter: usize,
}

fn colour(rng: &mut ChaCha8Rng) -> Rgb {
    [
        rng.random_range(0.0..1.0),
        rng.random_range(0.0..1.0),
        rng.random_range(0.0..1.0),
    ]
}

pub fn sample_params(class: &str, rng: &mut ChaCha8Rng) -> Params {
    let n = actors(class);
    Params {
        camera: CameraSpec {
            lookat: [
                rng.random_range(-0.3..0.3),
                rng.random_range(-0.3..0.3),
                0.3,
            ],
            // Close enough that an actor spans about 25-50% of the frame, as
            // UCF101's people do: at the CPU profile's 56x56 input a smaller
            // actor is a few pixels. Version 1 (distance 3.5-7, sizes
            // 0.12-0.3) and version 2 (3-5, 0.25-0.5) did not pre-train: the
            // loss stayed at ln(20) for two epochs at lr 0.001 and 0.005.
            distance: rng.random_range(2.5..4.0),
            azimuth_deg: rng.random_range(0.0..360.0),
            elevation_deg: rng.random_range(-75.0..-15.0),
        },
        // Often off-centre (the frame shows about +-1.0-1.6 around the look-at).
        centre: [rng.random_range(-0.6..0.6), rng.random_range(-0.6..0.6)],
        heading: rng.random_range(0.0..2.0 * PI),
        amplitude: rng.random_range(0.4..0.8),
        size: rng.random_range(0.4..0.7),
        speed: rng.random_range(0.6..1.6),
        phase: rng.random_range(0.0..2.0 * PI),
        shapes: (0..n)
            .map(|_| SHAPES[rng.random_range(0..SHAPES.len())])
            .collect(),
        colours: (0..n).map(|_| colour(rng)).collect(),
        floor: [
            rng.random_range(0.3..1.0),
            rng.random_range(0.3..1.0),
            rng.random_range(0.3..1.0),
        ],
        clutter: rng.random_range(0..4),
    }
}

fn scene_mjcf(p: &Params, rng: &mut ChaCha8Rng) -> String {
    let c = |v: Rgb| format!("{:.3} {:.3} {:.3} 1", v[0], v[1], v[2]);
    let mut x = String::from(
        "<mujoco model=\"generic\">\n  <visual>\n    <global offwidth=\"512\" offheight=\"512\"/>\n    <quality shadowsize=\"0\" offsamples=\"0\"/>\n  </visual>\n  <worldbody>\n",
    );
    x.push_str(
        "    <light diffuse=\".8 .8 .8\" pos=\"0 0 6\" dir=\"0 0 -1\" castshadow=\"false\"/>\n",
    );
    let _ = writeln!(
        x,
        "    <geom type=\"plane\" size=\"10 10 0.1\" rgba=\"{}\" contype=\"0\" conaffinity=\"0\"/>",
        c(p.floor)
    );
    for _ in 0..p.clutter {
        let _ = writeln!(
            x,
            "    <geom type=\"box\" pos=\"{:.2} {:.2} 0.1\" size=\"{:.2} {:.2} 0.1\" rgba=\"{}\" contype=\"0\" conaffinity=\"0\"/>",
            rng.random_range(-2.5..2.5),
            rng.random_range(-2.5..2.5),
            rng.random_range(0.05..0.3),
            rng.random_range(0.05..0.3),
            c(colour(rng))
        );
    }
    for (k, (shape, col)) in p.shapes.iter().zip(&p.colours).enumerate() {
        let s = p.size;
        let size = match *shape {
            "box" => format!("{s} {:.3} {s}", s * 0.7),
            "sphere" => format!("{s}"),
            "cylinder" => format!("{s} {s}"),
            _ => format!("{s} {:.3} {:.3}", s * 0.6, s * 0.8),
        };
        let _ = writeln!(
            x,
            "    <body name=\"actor{k}\" mocap=\"true\" pos=\"0 0 {s}\">\n      <geom type=\"{shape}\" size=\"{size}\" rgba=\"{}\" contype=\"0\" conaffinity=\"0\"/>\n    </body>",
            c(*col)
        );
    }
    x.push_str("  </worldbody>\n</mujoco>\n");
    x
}

/// Renders one clip of `class` with parameters drawn from `rng`.
pub fn render_clip(
    class: &str,
    rng: &mut ChaCha8Rng,
    size: usize,
    slot: &mut RendererSlot,
) -> Result<(Vec<image::RgbImage>, Params), EnvError> {
    let p = sample_params(class, rng);
    let xml = scene_mjcf(&p, rng);
    let model =
        Rc::new(MjModel::from_xml_string(&xml).map_err(|e| EnvError::Model(format!("{e}")))?);
    let mut data = MjData::new(model.clone());
    let mut frames = Vec::with_capacity(FRAMES);
    for f in 0..FRAMES {
        let t = f as f64 / (FRAMES - 1) as f64;
        for k in 0..p.shapes.len() {
            let (pos, yaw, pitch) = pose(class, k, t, &p);
            // quaternion of yaw about z then pitch about the body's y axis
            let (cy, sy) = ((yaw / 2.0).cos(), (yaw / 2.0).sin());
            let (cp, sp) = ((pitch / 2.0).cos(), (pitch / 2.0).sin());
            let q = [cy * cp, -sy * sp, cy * sp, sy * cp];
            data.mocap_pos_mut()[k] = pos;
            data.mocap_quat_mut()[k] = q;
        }
        data.forward();
        frames.push(render_with(slot, &model, &mut data, &p.camera, size, size)?);
    }
    Ok((frames, p))
}

/// One generated clip's record.
#[derive(Debug, Clone, PartialEq)]
pub struct ClipMeta {
    pub class: &'static str,
    pub clip: String,
    pub split: &'static str,
}

/// Generates `per_class` clips of every class into `out/<class>/<clip>/NN.png`,
/// with `meta.tsv` (class, clip, split, camera, speed, ...) and a seeded,
/// class-balanced 80/20 train/test split.
pub fn generate_generic(
    out: &Path,
    seed: u64,
    per_class: usize,
    size: usize,
    mut progress: impl FnMut(usize, usize),
) -> Result<Vec<ClipMeta>, EnvError> {
    let mut slot: RendererSlot = None;
    let mut metas = Vec::new();
    let mut tsv = String::from(
        "class\tclip\tsplit\tazimuth_deg\televation_deg\tdistance\tcentre_x\tcentre_y\tspeed\tsize\tshapes\n",
    );
    let total = CLASSES.len() * per_class;
    let n_test = per_class / 5;
    for (ci, class) in CLASSES.iter().enumerate() {
        for i in 0..per_class {
            let mut rng = ChaCha8Rng::seed_from_u64(
                seed.wrapping_mul(1_000_003)
                    .wrapping_add((ci * 100_000 + i) as u64),
            );
            let (frames, p) = render_clip(class, &mut rng, size, &mut slot)?;
            let clip = format!("{class}_{i:04}");
            let dir = out.join(class).join(&clip);
            let c = o2a_data::Clip {
                frames,
                source: dir.clone(),
            };
            crate::record::write_png_frames(&c, &dir)?;
            // Balanced split: the last fifth of each class is the test set.
            let split = if i >= per_class - n_test {
                "test"
            } else {
                "train"
            };
            let _ = writeln!(
                tsv,
                "{class}\t{clip}\t{split}\t{:.1}\t{:.1}\t{:.2}\t{:.2}\t{:.2}\t{:.2}\t{:.2}\t{}",
                p.camera.azimuth_deg,
                p.camera.elevation_deg,
                p.camera.distance,
                p.centre[0],
                p.centre[1],
                p.speed,
                p.size,
                p.shapes.join("+")
            );
            metas.push(ClipMeta { class, clip, split });
            progress(metas.len(), total);
        }
    }
    let path = out.join("meta.tsv");
    std::fs::write(&path, tsv).map_err(|source| EnvError::Io { path, source })?;
    Ok(metas)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twenty_classes_none_is_a_manipulation_task() {
        assert_eq!(CLASSES.len(), 20);
        for c in CLASSES {
            assert!(!["reach", "push", "reach_push"].contains(&c));
        }
        let mut uniq = CLASSES.to_vec();
        uniq.sort();
        uniq.dedup();
        assert_eq!(uniq.len(), 20);
    }

    #[test]
    fn classes_move_differently() {
        // Trajectories of the first actor at 16 times, from the same parameters.
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let p = sample_params("orbit", &mut rng);
        // the last actor is the moving one (stack's first is the base)
        let traj = |c: &str| -> Vec<[f64; 3]> {
            (0..16)
                .map(|f| pose(c, actors(c) - 1, f as f64 / 15.0, &p).0)
                .collect()
        };
        let mut seen: Vec<Vec<[f64; 3]>> = vec![];
        for c in CLASSES {
            let t = traj(c);
            if c != "spin" && c != "tumble" {
                // every class but the in-place rotations moves its actor
                let moved = t.iter().any(|q| {
                    (q[0] - t[0][0]).abs() + (q[1] - t[0][1]).abs() + (q[2] - t[0][2]).abs() > 1e-3
                });
                assert!(moved, "{c} does not move");
            }
            assert!(
                !seen.contains(&t) || c == "tumble" || c == "spin",
                "{c} repeats another class"
            );
            seen.push(t);
        }
    }

    #[test]
    fn generation_is_deterministic_balanced_and_split() {
        let d1 = tempfile::tempdir().unwrap();
        let d2 = tempfile::tempdir().unwrap();
        let a = generate_generic(d1.path(), 5, 5, 32, |_, _| {}).unwrap();
        let b = generate_generic(d2.path(), 5, 5, 32, |_, _| {}).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.len(), 100);
        for c in CLASSES {
            let n: Vec<_> = a.iter().filter(|m| m.class == c).collect();
            assert_eq!(n.len(), 5);
            assert_eq!(n.iter().filter(|m| m.split == "test").count(), 1);
        }
        let clip = o2a_data::read_frame_folder(&d1.path().join("throw/throw_0002")).unwrap();
        let same = o2a_data::read_frame_folder(&d2.path().join("throw/throw_0002")).unwrap();
        assert_eq!(clip.len(), FRAMES);
        assert_eq!(clip.frames[7].as_raw(), same.frames[7].as_raw());
        assert_ne!(
            clip.frames[0].as_raw(),
            clip.frames[15].as_raw(),
            "the actor moves"
        );
        assert_eq!(
            std::fs::read_to_string(d1.path().join("meta.tsv"))
                .unwrap()
                .lines()
                .count(),
            101
        );
    }
}
