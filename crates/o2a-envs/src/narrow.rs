//! The narrow manipulation set, a stand-in for MIME (§4.3.5, Table 4.6):
//! manipulation classes performed by one arm (the thesis's 3-joint arm),
//! seen from 4 fixed viewpoints, with little other variation (fixed colours,
//! no clutter, the same start; only the demonstrator's torque noise and its
//! seed vary). The thesis explains NN:MIME's weaker generalisation by this
//! narrowness; pre-training on this set against the generic set reproduces
//! that comparison.

use std::fmt::Write as _;
use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::demo::DemoStyle;
use crate::record::{record_demo, write_png_frames};
use crate::world::{CameraSpec, Task, WorldSpec};
use crate::{Env, EnvError};

/// The classes: a task and where its target is (x offset from the thesis's).
pub const CLASSES: [(&str, Task, f64); 8] = [
    ("reach_centre", Task::Reach, 0.0),
    ("reach_left", Task::Reach, -0.8),
    ("reach_right", Task::Reach, 0.8),
    ("push_centre", Task::Push, 0.0),
    ("push_left", Task::Push, -0.8),
    ("push_right", Task::Push, 0.8),
    ("reach_push_centre", Task::ReachPush, 0.0),
    ("reach_push_right", Task::ReachPush, 0.8),
];

/// The 4 fixed viewpoints (azimuth, elevation in degrees), as MIME's 4 cameras.
pub const VIEWPOINTS: [(f64, f64); 4] = [
    (-90.0, -90.0),
    (-90.0, -60.0),
    (-60.0, -45.0),
    (-120.0, -45.0),
];

/// One generated clip.
#[derive(Debug, Clone, PartialEq)]
pub struct NarrowMeta {
    pub class: String,
    pub clip: String,
    pub split: &'static str,
    pub viewpoint: usize,
    pub frames: usize,
    pub completion: f64,
}

/// The world of a class seen from a viewpoint.
pub fn narrow_world(task: Task, goal_dx: f64, viewpoint: usize) -> WorldSpec {
    let mut w = WorldSpec::new(task);
    w.goal[0] += goal_dx;
    w.place_for_task();
    let (az, el) = VIEWPOINTS[viewpoint % VIEWPOINTS.len()];
    w.camera = CameraSpec {
        azimuth_deg: az,
        elevation_deg: el,
        ..w.camera
    };
    w
}

/// Generates `per_class` clips of every class (viewpoints in turn; every
/// fourth clip of a viewpoint goes to the test split) into
/// `out/<class>/<class>_<NNNN>/NNN.png`, with `out/meta.tsv`.
pub fn generate_narrow(
    out: &Path,
    seed: u64,
    per_class: usize,
    size: usize,
    mut progress: impl FnMut(usize, usize),
) -> Result<Vec<NarrowMeta>, EnvError> {
    let total = CLASSES.len() * per_class;
    let mut metas = Vec::with_capacity(total);
    for (ci, (class, task, dx)) in CLASSES.iter().enumerate() {
        for i in 0..per_class {
            let mut rng = ChaCha8Rng::seed_from_u64(
                seed.wrapping_mul(1_000_003)
                    .wrapping_add((ci * 10_000 + i) as u64),
            );
            let viewpoint = i % VIEWPOINTS.len();
            let world = narrow_world(*task, *dx, viewpoint);
            let camera = world.camera;
            let mut env = Env::new(world)?;
            let style = DemoStyle {
                torque_noise: rng.random_range(0.0..0.05),
                seed: rng.random(),
                // The scripted plans, as this set's manifest version was
                // generated with (a plan search would change its clips).
                plan_search: false,
                ..Default::default()
            };
            let (clip, completion) =
                record_demo(&mut env, style, task.episode_len_steps(), &camera, size)?;
            let name = format!("{class}_{i:04}");
            write_png_frames(&clip, &out.join(class).join(&name))?;
            metas.push(NarrowMeta {
                class: class.to_string(),
                clip: name,
                split: if (i / VIEWPOINTS.len()) % 4 == 3 {
                    "test"
                } else {
                    "train"
                },
                viewpoint,
                frames: clip.len(),
                completion,
            });
            progress(metas.len(), total);
        }
    }
    let mut tsv = String::from(
        "class\tclip\tsplit\tviewpoint\tazimuth_deg\televation_deg\tframes\tcompletion\n",
    );
    for m in &metas {
        let (az, el) = VIEWPOINTS[m.viewpoint];
        let _ = writeln!(
            tsv,
            "{}\t{}\t{}\t{}\t{az}\t{el}\t{}\t{:.4}",
            m.class, m.clip, m.split, m.viewpoint, m.frames, m.completion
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
    fn classes_differ_only_in_task_and_target_and_viewpoints_are_fixed() {
        let a = narrow_world(Task::Reach, -0.8, 1);
        let b = narrow_world(Task::Reach, 0.8, 1);
        assert_eq!(a.camera, b.camera);
        assert_eq!(a.object, b.object);
        assert!((b.goal[0] - a.goal[0] - 1.6).abs() < 1e-12);
        let views: std::collections::BTreeSet<String> = (0..8)
            .map(|v| format!("{:?}", narrow_world(Task::Push, 0.0, v).camera))
            .collect();
        assert_eq!(views.len(), 4, "exactly 4 viewpoints");
    }

    #[test]
    fn generates_the_promised_counts_and_split() {
        let dir = tempfile::tempdir().unwrap();
        let metas = generate_narrow(dir.path(), 0, 1, 32, |_, _| {}).unwrap();
        assert_eq!(metas.len(), CLASSES.len());
        let tsv = std::fs::read_to_string(dir.path().join("meta.tsv")).unwrap();
        assert_eq!(tsv.lines().count(), 1 + CLASSES.len());
        assert!(metas.iter().all(|m| m.split == "train" && m.viewpoint == 0));
        // the scripted demonstrations do their tasks
        for m in metas
            .iter()
            .filter(|m| m.class.starts_with("reach_") && !m.class.starts_with("reach_push"))
        {
            assert!(m.completion > 0.8, "{m:?}");
        }
    }
}
