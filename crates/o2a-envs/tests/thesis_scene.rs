//! The thesis scene against the thesis author's own MuJoCo files: physics,
//! camera and rendered frames from `scripts/thesis_scene_fixtures.py`, which
//! runs MuJoCo's Python bindings on `thesis-sim/assets/*.xml` (not on our
//! MJCF), so the fixtures are an independent statement of the scene.

use o2a_envs::demo::{DemoStyle, run_demo};
use o2a_envs::kinematics::ik;
use o2a_envs::world::{CameraSpec, Gripper};
use o2a_envs::{Env, Shift, Task, WorldSpec};

fn fixture(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn facts() -> serde_json::Value {
    let text = std::fs::read_to_string(fixture("thesis_scene.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn rows(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

mod common;
use common::controls;

fn check_trajectory(spec: WorldSpec, want: &[Vec<f64>]) {
    let mut env = Env::new(spec).unwrap();
    env.reset(0);
    let n = env.n_actions();
    let mut got = vec![];
    for t in 0..200 {
        let obs = env.step(&controls(t, n)).unwrap().0;
        if (t + 1) % 50 == 0 {
            got.push(obs.q);
        }
    }
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        for (a, b) in g.iter().zip(w) {
            assert!((a - b).abs() < 1e-6, "{g:?}\n vs the thesis's file {w:?}");
        }
    }
}

#[test]
fn arm_moves_as_in_the_thesis_files() {
    // Limits are hit on the way (the first joint reaches its 3.0), so the
    // enforced ranges are exercised, not only inertia and damping.
    let f = facts();
    check_trajectory(WorldSpec::thesis(Task::Reach), &rows(&f["qpos_3link"]));
    check_trajectory(
        WorldSpec::thesis(Task::Reach).with_shift(Shift::M),
        &rows(&f["qpos_m4dof"]),
    );
}

#[test]
fn camera_looks_where_viewer_setup_puts_it() {
    let f = facts();
    let c3: Vec<f64> = rows(&serde_json::json!([f["center_3link"]]))[0].clone();
    let c4: Vec<f64> = rows(&serde_json::json!([f["center_m4dof"]]))[0].clone();
    let cam = CameraSpec::thesis();
    assert!((cam.lookat[0] - (c3[0] - 1.5)).abs() < 1e-12);
    assert!((cam.lookat[1] - (c3[1] - 1.7)).abs() < 1e-12);
    assert!((cam.lookat[2] - c3[2]).abs() < 1e-12);
    let cam4 = WorldSpec::thesis(Task::Reach).with_shift(Shift::M).camera;
    assert!((cam4.lookat[0] - (c4[0] - 1.15)).abs() < 1e-12);
    assert!((cam4.lookat[1] - (c4[1] - 1.7)).abs() < 1e-12);
    assert_eq!(
        (cam.distance, cam.azimuth_deg, cam.elevation_deg),
        (3.0, -90.0, -90.0)
    );
    let v = WorldSpec::thesis(Task::Reach).with_shift(Shift::V).camera;
    assert_eq!(v.elevation_deg, -48.0);
}

/// Mean absolute difference per channel (grey levels) and the share of
/// the reference's dark (arm) and blue (goal) pixels we also draw there.
fn compare(ours: &image::RgbImage, theirs: &image::RgbImage) -> (f64, f64, f64) {
    assert_eq!(ours.dimensions(), theirs.dimensions());
    let mut diff = 0.0;
    let (mut dark, mut dark_hit, mut blue, mut blue_hit) = (0, 0, 0, 0);
    let is_dark = |p: [u8; 3]| p.iter().all(|&c| c < 90);
    let is_blue = |p: [u8; 3]| p[2] > 150 && p[0] < 140 && p[1] < 140;
    for (a, b) in ours.pixels().zip(theirs.pixels()) {
        for k in 0..3 {
            diff += (a.0[k] as f64 - b.0[k] as f64).abs();
        }
        if is_dark(b.0) {
            dark += 1;
            dark_hit += usize::from(is_dark(a.0));
        }
        if is_blue(b.0) {
            blue += 1;
            blue_hit += usize::from(is_blue(a.0));
        }
    }
    assert!(
        dark > 20 && blue > 50,
        "the reference shows the arm and the goal"
    );
    (
        diff / (3 * ours.pixels().len()) as f64,
        dark_hit as f64 / dark as f64,
        blue_hit as f64 / blue as f64,
    )
}

#[test]
fn frames_match_the_thesis_files_rendered_by_mujoco_python() {
    for (shift, png) in [
        (Shift::I, "thesis_reach_I.png"),
        (Shift::V, "thesis_reach_V.png"),
        (Shift::M, "thesis_reach_M.png"),
    ] {
        let mut env = Env::new(WorldSpec::thesis(Task::Reach).with_shift(shift)).unwrap();
        let ours = env.render_default().unwrap();
        let theirs = image::open(fixture(png)).unwrap().to_rgb8();
        let (mad, dark, blue) = compare(&ours, &theirs);
        eprintln!("{shift:?}: mean difference {mad:.2} grey levels, arm {dark:.3}, goal {blue:.3}");
        // Measured: 0.03-0.06 grey levels; the arm and goal pixels all agree.
        assert!(mad < 0.5, "{shift:?}: mean difference {mad} grey levels");
        assert!(
            dark > 0.9 && blue > 0.95,
            "{shift:?}: arm {dark}, goal {blue}"
        );
    }
    // The wide scene draws the arm elsewhere: the comparison can fail.
    let mut wide = Env::new(WorldSpec::new(Task::Reach)).unwrap();
    let theirs = image::open(fixture("thesis_reach_I.png"))
        .unwrap()
        .to_rgb8();
    let (_, dark, _) = compare(&wide.render_default().unwrap(), &theirs);
    assert!(dark < 0.5, "wide scene arm overlap {dark}");
}

#[test]
fn the_goal_is_reachable_within_the_enforced_ranges() {
    let w = WorldSpec::thesis(Task::Reach);
    let arm = &w.arm;
    let q = ik(&arm.chain(), w.goal, &arm.init_q);
    let t = arm.tip(&q);
    assert!(((t[0] - w.goal[0]).powi(2) + (t[1] - w.goal[1]).powi(2)).sqrt() < 1e-3);
    for (v, [lo, hi]) in q.iter().zip(arm.ranges.as_ref().unwrap()) {
        assert!(*lo <= *v && *v <= *hi, "{q:?}");
    }
    // Over a 61^3 grid of the ranges the centre comes within 0.01 of I's
    // goal, and only within 0.13 of L-R's (-1, -0.8).
    let closest = |g: [f64; 2]| {
        let r = arm.ranges.as_ref().unwrap();
        let at = |k: usize, i: usize| r[k][0] + (r[k][1] - r[k][0]) * i as f64 / 60.0;
        let mut best = f64::INFINITY;
        for i in 0..=60 {
            for j in 0..=60 {
                for k in 0..=60 {
                    let t = arm.tip(&[at(0, i), at(1, j), at(2, k)]);
                    best = best.min(((t[0] - g[0]).powi(2) + (t[1] - g[1]).powi(2)).sqrt());
                }
            }
        }
        best
    };
    assert!(closest(w.goal) < 0.01);
    let lr = WorldSpec::thesis(Task::Reach).with_shift(Shift::LR).goal;
    let d = closest(lr);
    assert!(d > 0.12 && d < 0.14, "{d}");
}

#[test]
fn push_starts_with_the_disc_in_the_gripper() {
    let w = WorldSpec::thesis(Task::Push);
    let Gripper::TwoFinger { base, spread, .. } = w.arm.gripper else {
        panic!("the thesis arm has two fingers");
    };
    // The disc touches both splayed finger bases, (0,0)-(base, ±spread) in
    // the hand's frame: its distance to each equals disc + link radius.
    let q = &w.arm.init_q;
    let a: f64 = w.arm.offsets.iter().zip(q).map(|(o, v)| o + v).sum();
    let tip = w.arm.tip(q);
    let back = w.arm.tip_offset();
    let hand = [tip[0] - back * a.cos(), tip[1] - back * a.sin()];
    let o = w.object.start;
    let (dx, dy) = (o[0] - hand[0], o[1] - hand[1]);
    let (along, across) = (dx * a.cos() + dy * a.sin(), -dx * a.sin() + dy * a.cos());
    assert!(across.abs() < 1e-9 && along > 0.0);
    for s in [1.0, -1.0] {
        let (ex, ey) = (base, s * spread);
        let t = ((along * ex + across * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
        let d = ((along - t * ex).powi(2) + (across - t * ey).powi(2)).sqrt();
        assert!((d - (w.object.size + w.arm.radius)).abs() < 1e-9, "{d}");
    }
    // Its colours are the files' pure red and blue on white.
    assert_eq!(w.object.colour, [1.0, 0.0, 0.0]);
    assert_eq!(w.goal_colour, [0.0, 0.0, 1.0]);
}

#[test]
fn scripted_demonstrators_complete_the_tasks_without_gear() {
    // Gear 1 (the files'), 60 and 160 steps (§4.3.2): measured 0.996 for
    // reach and 0.995 for push under I; L-R's goal is out of reach (0.80).
    for task in [Task::Reach, Task::Push] {
        for shift in [Shift::I, Shift::M, Shift::LR] {
            let mut env = Env::new(WorldSpec::thesis(task).with_shift(shift)).unwrap();
            assert_eq!(env.spec.arm.gear, 1.0);
            let c = run_demo(
                &mut env,
                DemoStyle::default(),
                task.episode_len_steps(),
                |_| Ok(()),
            )
            .unwrap();
            if task == Task::Reach && shift == Shift::LR {
                assert!(c > 0.7 && c < 0.9, "{task:?} {shift:?}: {c}");
            } else {
                assert!(c >= 0.95, "{task:?} {shift:?}: completion {c}");
            }
        }
    }
}
