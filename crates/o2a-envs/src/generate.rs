//! Generated stand-in datasets, rendered with this crate's simulator.
//!
//! **SynthLMD** stands in for the thesis's LMD (Table 3.4, Fig 3.8): reach,
//! push and reach-push, 17 videos per class, each a scripted demonstration
//! under one kind of variation (normal, viewpoint, object properties, scene
//! background, manipulator morphology), 80 to 410 frames long. Seeded and
//! reproducible; every video's variation is written to `meta.tsv`.

use std::fmt::Write as _;
use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::demo::DemoStyle;
use crate::record::{record_demo, write_png_frames};
use crate::world::{ArmSpec, ClutterKind, ClutterSpec, Gripper, Shape, Task, WorldSpec};
use crate::{Env, EnvError};

/// The kinds of variation of LMD's Fig 3.8.
pub const VARIATIONS: [&str; 5] = ["normal", "viewpoint", "object", "background", "morphology"];

/// Videos per class (Table 3.4).
pub const VIDEOS_PER_CLASS: usize = 17;

/// Frame-count range (Table 3.4: 80 to 410).
pub const FRAMES: (usize, usize) = (80, 410);

/// One generated video.
#[derive(Debug, Clone, PartialEq)]
pub struct VideoMeta {
    pub class: String,
    pub video: String,
    pub variation: &'static str,
    pub frames: usize,
    pub completion: f64,
}

fn random_colour(rng: &mut ChaCha8Rng) -> [f64; 3] {
    [
        rng.random_range(0.0..1.0),
        rng.random_range(0.0..1.0),
        rng.random_range(0.0..1.0),
    ]
}

/// The world of video `i` of `task` under its variation.
pub fn synth_lmd_world(task: Task, i: usize, rng: &mut ChaCha8Rng) -> (WorldSpec, &'static str) {
    let variation = VARIATIONS[i % VARIATIONS.len()];
    let mut w = WorldSpec::new(task);
    // Small natural jitter of the layout and framing in every video.
    w.camera.lookat[0] += rng.random_range(-0.2..0.2);
    w.camera.lookat[1] += rng.random_range(-0.2..0.2);
    match variation {
        "viewpoint" => {
            w.camera.elevation_deg = rng.random_range(-80.0..-35.0);
            w.camera.azimuth_deg = -90.0 + rng.random_range(-60.0..60.0);
            w.camera.distance = rng.random_range(5.5..8.0);
        }
        "object" => {
            let c = random_colour(rng);
            if task.has_object() {
                w.object.colour = c;
                w.object.shape =
                    [Shape::Cylinder, Shape::Box, Shape::Sphere][rng.random_range(0..3)];
            } else {
                w.goal_colour = c;
            }
        }
        "background" => {
            w.floor_colour = [
                rng.random_range(0.6..1.0),
                rng.random_range(0.6..1.0),
                rng.random_range(0.6..1.0),
            ];
            for _ in 0..rng.random_range(1..4) {
                let kind = if rng.random_bool(0.5) {
                    ClutterKind::Box([
                        rng.random_range(0.08..0.2),
                        rng.random_range(0.08..0.2),
                        0.1,
                    ])
                } else {
                    ClutterKind::Ellipsoid([
                        rng.random_range(0.06..0.15),
                        rng.random_range(0.06..0.15),
                        0.2,
                    ])
                };
                w.clutter.push(ClutterSpec {
                    kind,
                    pos: [rng.random_range(-2.0..2.0), rng.random_range(-1.5..0.5)],
                    colour: random_colour(rng),
                });
            }
        }
        "morphology" => {
            w.arm = if rng.random_bool(0.5) {
                ArmSpec::wide_four_joint()
            } else {
                let mut a = ArmSpec::wide();
                a.radius = rng.random_range(0.03..0.07);
                a.colour = [rng.random_range(0.0..0.5); 3];
                a.gripper = Gripper::Paddle {
                    width: rng.random_range(0.2..0.4),
                };
                a
            };
            w.place_for_task();
        }
        _ => {}
    }
    (w, variation)
}

/// Generates SynthLMD into `out/<class>/<video>/NNN.png` plus `out/meta.tsv`.
/// `progress(done, total)` is called after each video.
pub fn generate_synth_lmd(
    out: &Path,
    seed: u64,
    size: usize,
    progress: impl FnMut(usize, usize),
) -> Result<Vec<VideoMeta>, EnvError> {
    generate_synth_lmd_subset(out, seed, size, VIDEOS_PER_CLASS, progress)
}

/// The first `per_class` videos of each class of SynthLMD (the same videos
/// the full set has), for tests and quick looks.
pub fn generate_synth_lmd_subset(
    out: &Path,
    seed: u64,
    size: usize,
    per_class: usize,
    progress: impl FnMut(usize, usize),
) -> Result<Vec<VideoMeta>, EnvError> {
    let classes = [
        (Task::Reach, Task::Reach.name()),
        (Task::Push, Task::Push.name()),
        (Task::ReachPush, Task::ReachPush.name()),
    ];
    generate_classes(out, seed, size, per_class, &classes, progress)
}

/// The supplementary two-class set of appendix 6.3 (LMD_Sup: "move" and
/// "displace", 10 videos each), generated like SynthLMD: move is a reach
/// (the manipulator moves, the object stays), displace a push. Use a seed
/// other than SynthLMD's so that no video is shared.
pub fn generate_synth_sup(
    out: &Path,
    seed: u64,
    size: usize,
    per_class: usize,
    progress: impl FnMut(usize, usize),
) -> Result<Vec<VideoMeta>, EnvError> {
    generate_classes(
        out,
        seed,
        size,
        per_class,
        &[(Task::Reach, "move"), (Task::Push, "displace")],
        progress,
    )
}

/// `per_class` videos of each (task, class name), SynthLMD's variations in turn.
fn generate_classes(
    out: &Path,
    seed: u64,
    size: usize,
    per_class: usize,
    classes: &[(Task, &str)],
    mut progress: impl FnMut(usize, usize),
) -> Result<Vec<VideoMeta>, EnvError> {
    let total = classes.len() * per_class;
    let mut metas = Vec::with_capacity(total);
    for (ti, (task, class)) in classes.iter().enumerate() {
        for i in 0..per_class {
            let mut rng = ChaCha8Rng::seed_from_u64(
                seed.wrapping_mul(1_000_003)
                    .wrapping_add((ti * 100 + i) as u64),
            );
            let (world, variation) = synth_lmd_world(*task, i, &mut rng);
            let frames = rng.random_range(FRAMES.0..=FRAMES.1);
            let camera = world.camera;
            let mut env = Env::new(world)?;
            let style = DemoStyle {
                seed: rng.random(),
                // The scripted plans, as this set's manifest version was
                // generated with (a plan search would change its clips).
                plan_search: false,
                ..Default::default()
            };
            // A clip of `frames` frames is the start plus frames-1 steps.
            let (clip, completion) = record_demo(&mut env, style, frames - 1, &camera, size)?;
            let video = format!("{:02}_{variation}", i);
            write_png_frames(&clip, &out.join(class).join(&video))?;
            metas.push(VideoMeta {
                class: class.to_string(),
                video,
                variation,
                frames: clip.len(),
                completion,
            });
            progress(metas.len(), total);
        }
    }
    let mut tsv = String::from("class\tvideo\tvariation\tframes\tcompletion\n");
    for m in &metas {
        let _ = writeln!(
            tsv,
            "{}\t{}\t{}\t{}\t{:.4}",
            m.class, m.video, m.variation, m.frames, m.completion
        );
    }
    let p = out.join("meta.tsv");
    std::fs::write(&p, tsv).map_err(EnvError::io(&p))?;
    Ok(metas)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worlds_are_seeded_and_cover_the_variations() {
        let mut counts = std::collections::BTreeMap::new();
        for i in 0..VIDEOS_PER_CLASS {
            let a = synth_lmd_world(Task::Push, i, &mut ChaCha8Rng::seed_from_u64(i as u64));
            let b = synth_lmd_world(Task::Push, i, &mut ChaCha8Rng::seed_from_u64(i as u64));
            assert_eq!(a, b);
            *counts.entry(a.1).or_insert(0) += 1;
        }
        // 17 videos over 5 kinds: 4, 4, 3, 3, 3 (Fig 3.8's kinds, in turn).
        assert_eq!(counts["normal"], 4);
        assert_eq!(counts["viewpoint"], 4);
        assert_eq!(
            counts["object"] + counts["background"] + counts["morphology"],
            9
        );
    }

    #[test]
    fn generation_is_deterministic_with_labelled_variations() {
        let d1 = tempfile::tempdir().unwrap();
        let d2 = tempfile::tempdir().unwrap();
        let m1 = generate_synth_lmd_subset(d1.path(), 7, 32, 2, |_, _| {}).unwrap();
        let m2 = generate_synth_lmd_subset(d2.path(), 7, 32, 2, |_, _| {}).unwrap();
        assert_eq!(m1, m2);
        assert_eq!(m1.len(), 6);
        for m in &m1 {
            assert!((FRAMES.0..=FRAMES.1).contains(&m.frames), "{m:?}");
            let dir = d1.path().join(&m.class).join(&m.video);
            let clip = o2a_data::read_frame_folder(&dir).unwrap();
            assert_eq!(clip.len(), m.frames);
            assert_eq!(clip.size(), (32, 32));
            let other =
                o2a_data::read_frame_folder(&d2.path().join(&m.class).join(&m.video)).unwrap();
            assert_eq!(
                clip.frames.last().unwrap().as_raw(),
                other.frames.last().unwrap().as_raw()
            );
        }
        let tsv = std::fs::read_to_string(d1.path().join("meta.tsv")).unwrap();
        assert!(tsv.starts_with("class\tvideo\tvariation\tframes\tcompletion\n"));
        assert!(
            tsv.contains("reach_push\t01_viewpoint\tviewpoint\t"),
            "{tsv}"
        );
        let listed = o2a_data::list_labelled(d1.path(), &[]).unwrap();
        assert_eq!(listed.len(), 6);
    }
}
