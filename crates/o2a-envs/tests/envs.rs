//! The simulated worlds: physics against MuJoCo's Python bindings, the
//! completion measures, the shifts, the demonstrators and rendering.

use o2a_envs::demo::{DemoStyle, GOOD_ENOUGH, Plan, plan_for, run_demo};
use o2a_envs::world::{ClutterKind, Shape};
use o2a_envs::{Env, Shift, Task, WorldSpec};

mod common;
use common::controls;

/// qpos after 50, 100, 150 and 200 environment steps (5 physics steps each)
/// of MuJoCo 3.17.0's Python bindings on the MJCF `o2a env xml` prints:
///
/// ```python
/// # o2a env xml --task push > push.xml;  o2a env xml --task reach --shift M > reach_m.xml
/// import mujoco, numpy as np, sys
/// m = mujoco.MjModel.from_xml_string(open(sys.argv[1]).read()); d = mujoco.MjData(m)
/// mujoco.mj_resetDataKeyframe(m, d, 0); mujoco.mj_forward(m, d)
/// for t in range(200):
///     d.ctrl[:] = [3.0 * np.sin(0.07 * t + 1.3 * i) for i in range(m.nu)]
///     for _ in range(5): mujoco.mj_step(m, d)
///     if (t + 1) % 50 == 0: print(repr([float(v) for v in d.qpos]))
/// ```
fn check_against_python(spec: WorldSpec, want: &[&[f64]]) {
    let mut env = Env::new(spec).unwrap();
    env.reset(0);
    let n = env.n_actions();
    let mut got = vec![];
    for t in 0..200 {
        let obs = env.step(&controls(t, n)).unwrap().0;
        if (t + 1) % 50 == 0 {
            let mut q = obs.q.clone();
            let start = if env.spec.task.has_object() {
                env.spec.object.start
            } else {
                [20.0, 20.0]
            };
            q.push(obs.object[0] - start[0]);
            q.push(obs.object[1] - start[1]);
            got.push(q);
        }
    }
    for (g, w) in got.iter().zip(want) {
        for (a, b) in g.iter().zip(w.iter()) {
            assert!((a - b).abs() < 1e-6, "{g:?}\n vs python {w:?}");
        }
    }
}

#[test]
fn push_physics_matches_mujoco_python() {
    // The arm hits the disc along the way, so contacts are exercised too.
    check_against_python(
        WorldSpec::new(Task::Push),
        &[
            &[
                4.136519243817353,
                6.210240312556627,
                1.794581697439608,
                -2.003722964945179,
                -2.7249969360724453,
            ],
            &[
                0.4274108889382183,
                9.677737834612502,
                3.456272893045611,
                -0.8124603516094603,
                -7.389924295612486,
            ],
            &[
                9.314090725246754,
                12.620610832427097,
                -1.1732494294059406,
                -0.7519428325743943,
                -7.626908002746257,
            ],
            &[
                1.3907654659325104,
                19.376375732145352,
                -1.1604412756844478,
                -0.7488684725893158,
                -7.638947049256167,
            ],
        ],
    );
}

#[test]
fn four_joint_reach_physics_matches_mujoco_python() {
    check_against_python(
        WorldSpec::new(Task::Reach).with_shift(Shift::M),
        &[
            &[
                9.934809390224173,
                -0.37858474337723136,
                -0.14682881860379046,
                3.552053074278901,
                0.0,
                0.0,
            ],
            &[
                9.422366477791497,
                3.625311228605481,
                -0.29657033827675694,
                -2.1021040258635146,
                0.0,
                0.0,
            ],
            &[
                16.446336986535556,
                -0.67746170559563,
                1.8651791371405837,
                3.1385711263263993,
                0.0,
                0.0,
            ],
            &[
                14.49837807277819,
                3.6240694644213587,
                -1.5349801294580678,
                -1.1851712947399877,
                0.0,
                0.0,
            ],
        ],
    );
}

#[test]
fn forward_kinematics_matches_the_simulator() {
    for shift in [Shift::I, Shift::M] {
        let mut env = Env::new(WorldSpec::new(Task::Reach).with_shift(shift)).unwrap();
        let n = env.spec.arm.n_joints();
        for k in 0..5 {
            let q: Vec<f64> = (0..n).map(|i| 0.7 * (i + k) as f64 - 1.0).collect();
            env.set_state(&q, None);
            let fk = env.spec.arm.tip(&q);
            let mj = env.observe().tip;
            assert!(
                (fk[0] - mj[0]).abs() < 1e-9 && (fk[1] - mj[1]).abs() < 1e-9,
                "{fk:?} vs {mj:?}"
            );
        }
    }
}

#[test]
fn completion_measures_on_hand_set_states() {
    // Reach: 1 - final/initial distance from the manipulator centre to the goal.
    let mut env = Env::new(WorldSpec::new(Task::Reach)).unwrap();
    let tip0 = env.reset(0).tip;
    let goal = env.spec.goal;
    let arm = env.spec.arm.clone();
    let at_goal = o2a_envs::kinematics::ik(&arm.chain(), goal, &arm.init_q);
    env.set_state(&at_goal, None);
    assert!(
        (env.completion() - 1.0).abs() < 1e-5,
        "{}",
        env.completion()
    );
    let mid = [(tip0[0] + goal[0]) / 2.0, (tip0[1] + goal[1]) / 2.0];
    env.set_state(
        &o2a_envs::kinematics::ik(&arm.chain(), mid, &arm.init_q),
        None,
    );
    assert!(
        (env.completion() - 0.5).abs() < 1e-5,
        "{}",
        env.completion()
    );
    env.set_state(&arm.init_q, None);
    assert!(env.completion().abs() < 1e-9);

    // Push: 1 - final/initial distance from the disc to the goal; the arm is irrelevant.
    let mut env = Env::new(WorldSpec::new(Task::Push)).unwrap();
    env.reset(0);
    let q = env.spec.arm.init_q.clone();
    let (o0, g) = (env.spec.object.start, env.spec.goal);
    env.set_state(&q, Some(g));
    assert!((env.completion() - 1.0).abs() < 1e-9);
    env.set_state(
        &q,
        Some([(o0[0] + 3.0 * g[0]) / 4.0, (o0[1] + 3.0 * g[1]) / 4.0]),
    );
    assert!((env.completion() - 0.75).abs() < 1e-9);
    // Pushed away from the goal: negative, as the measure says.
    env.set_state(&q, Some([o0[0], o0[1] + (o0[1] - g[1])]));
    assert!((env.completion() + 1.0).abs() < 1e-9);
}

fn count(img: &image::RgbImage, pred: impl Fn([u8; 3]) -> bool) -> usize {
    img.pixels().filter(|p| pred(p.0)).count()
}
fn reddish(p: [u8; 3]) -> bool {
    p[0] > 150 && p[1] < 80 && p[2] < 80
}
fn yellowish(p: [u8; 3]) -> bool {
    p[0] > 150 && p[1] > 120 && p[2] < 80
}
fn greenish(p: [u8; 3]) -> bool {
    p[1] > 120 && p[0] < 100 && p[2] < 100
}
fn bluish(p: [u8; 3]) -> bool {
    p[2] > 150 && p[0] < 100 && p[1] < 120
}

#[test]
fn each_shift_changes_what_it_should_and_nothing_else() {
    for task in [Task::Reach, Task::Push] {
        let base = WorldSpec::new(task);
        let mut base_env = Env::new(base.clone()).unwrap();
        let img0 = base_env.render_default().unwrap();
        for shift in Shift::ALL {
            let s = base.clone().with_shift(shift);
            let mut changed = vec![];
            if s.camera != base.camera {
                changed.push("camera");
            }
            if s.arm != base.arm {
                changed.push("arm");
            }
            if s.object != base.object {
                changed.push("object");
            }
            if s.goal != base.goal {
                changed.push("goal");
            }
            if s.goal_colour != base.goal_colour {
                changed.push("goal_colour");
            }
            if s.clutter != base.clutter || s.floor_colour != base.floor_colour {
                changed.push("background");
            }
            let want: &[&str] = match (shift, task) {
                (Shift::I, _) => &[],
                (Shift::V, _) => &["camera"],
                (Shift::Obj, Task::Reach) => &["goal_colour"],
                (Shift::Obj, _) => &["object"],
                (Shift::ObjV, Task::Reach) => &["camera", "goal_colour"],
                (Shift::ObjV, _) => &["camera", "object"],
                (Shift::BG, _) => &["background"],
                (Shift::M, _) => &["arm"],
                (Shift::LL | Shift::LR, _) => &["goal"],
            };
            assert_eq!(changed, want, "{task:?} {shift:?}");
            let mut env = Env::new(s.clone()).unwrap();
            let img = env.render_default().unwrap();
            let differs = img.as_raw() != img0.as_raw();
            assert_eq!(differs, shift != Shift::I, "{task:?} {shift:?}: pixels");
            match shift {
                Shift::Obj if task == Task::Push => {
                    assert!(
                        count(&img0, reddish) > 3 && count(&img, reddish) == 0,
                        "{task:?} Obj: red disc gone"
                    );
                    assert!(
                        count(&img, yellowish) > 3,
                        "{task:?} Obj: yellow disc present"
                    );
                }
                Shift::Obj => {
                    assert!(
                        count(&img0, bluish) > 10 && count(&img, bluish) == 0,
                        "reach Obj: blue target recoloured"
                    );
                    assert!(count(&img, yellowish) > 10);
                }
                Shift::BG => {
                    assert_eq!(count(&img0, greenish), 0);
                    assert!(count(&img, greenish) > 5, "BG: green clutter box visible");
                    assert!(
                        s.clutter
                            .iter()
                            .any(|c| matches!(c.kind, ClutterKind::Ellipsoid(_)))
                    );
                }
                Shift::M => assert_ne!(s.arm.n_joints(), base.arm.n_joints()),
                Shift::LL => assert!(s.goal[0] < base.goal[0]),
                Shift::LR => assert!(s.goal[0] > base.goal[0]),
                _ => {}
            }
        }
        assert_eq!(base.object.shape, Shape::Cylinder);
    }
}

#[test]
fn scripted_demonstrators_complete_their_tasks() {
    for task in [Task::Reach, Task::Push] {
        for shift in Shift::ALL {
            let mut env = Env::new(WorldSpec::new(task).with_shift(shift)).unwrap();
            let c = run_demo(
                &mut env,
                DemoStyle::default(),
                task.episode_len_steps(),
                |_| Ok(()),
            )
            .unwrap();
            let arm = &env.spec.arm;
            let reach = arm.links.iter().sum::<f64>() + arm.tip_offset();
            let g = env.spec.goal;
            let goal_dist = ((g[0] - arm.base[0]).powi(2) + (g[1] - arm.base[1]).powi(2)).sqrt();
            if task == Task::Reach && goal_dist > reach {
                // L-L moves the reach goal beyond the arm: it cannot be done fully.
                assert!(c < 0.95 && c > 0.8, "{task:?} {shift:?}: {c}");
            } else {
                assert!(c >= 0.9, "{task:?} {shift:?}: completion {c}");
            }
        }
    }
}

#[test]
fn reach_push_demonstrator_reaches_then_pushes() {
    // Under I and the appearance shifts the scripted plan (the hand turns to
    // face the goal while pushing) already reaches 0.9 and is kept as is;
    // under M (4-joint arm, paddle), L-L and L-R it does not (0.80, 0.45 and
    // 0.83, measured), and the plan search must lift it to 0.9.
    for shift in Shift::ALL {
        let mut env = Env::new(WorldSpec::new(Task::ReachPush).with_shift(shift)).unwrap();
        let len = Task::ReachPush.episode_len_steps();
        let scripted = Plan::scripted(Task::ReachPush, &env.spec.arm);
        let (plan, rehearsed) = plan_for(&env, &DemoStyle::default(), len).unwrap();
        let c = run_demo(&mut env, DemoStyle::default(), len, |_| Ok(())).unwrap();
        assert!(c >= GOOD_ENOUGH, "{shift:?}: {c}");
        // The demonstration is the rehearsal, replayed: same world, same plan.
        assert_eq!(c, rehearsed, "{shift:?}");
        let plain = DemoStyle {
            plan_search: false,
            ..Default::default()
        };
        let c0 = run_demo(&mut env, plain, len, |_| Ok(())).unwrap();
        if matches!(shift, Shift::M | Shift::LL | Shift::LR) {
            assert!(
                c0 < GOOD_ENOUGH,
                "{shift:?}: the scripted plan now suffices ({c0})"
            );
            assert_ne!(plan, scripted);
        } else {
            assert_eq!(plan, scripted, "{shift:?}: a good scripted plan is kept");
            assert_eq!(c, c0);
        }
    }
}

#[test]
fn plan_search_is_deterministic_and_partial_plans_are_graded() {
    let env = Env::new(WorldSpec::new(Task::ReachPush).with_shift(Shift::LL)).unwrap();
    let len = Task::ReachPush.episode_len_steps();
    assert_eq!(
        plan_for(&env, &DemoStyle::default(), len).unwrap(),
        plan_for(&env, &DemoStyle::default(), len).unwrap()
    );
    // Partial demonstrations of a searched plan still give graded completion.
    let mut env = env;
    let mut last = -1.0;
    for extent in [0.2, 0.5, 1.0] {
        let style = DemoStyle {
            extent,
            ..Default::default()
        };
        let c = run_demo(&mut env, style, len, |_| Ok(())).unwrap();
        assert!(c > last + 0.05, "extent {extent} gave {c} after {last}");
        last = c;
    }
}

#[test]
fn thick_links_still_hold_the_disc_in_the_hand() {
    // Shift M's sweep thickens the links (ranges::LINK_RADIUS). The hand is
    // always near the disc it holds, so the start configuration must not be
    // rejected for it: before this was fixed, a 3-joint arm with links of
    // radius >= 0.04 started on another IK branch and pushed 0.17.
    for d in [0.25, 0.4] {
        let spec = WorldSpec::new(Task::Push).with_shift_degree(Shift::M, d);
        assert!(spec.arm.radius >= 0.04 && spec.arm.n_joints() == 3);
        let thin = WorldSpec::new(Task::Push);
        assert_eq!(
            spec.arm.init_q, thin.arm.init_q,
            "same IK branch as the thin arm"
        );
        let mut env = Env::new(spec).unwrap();
        let c = run_demo(&mut env, DemoStyle::default(), 160, |_| Ok(())).unwrap();
        assert!(c >= GOOD_ENOUGH, "degree {d}: {c}");
    }
}

#[test]
fn partial_demonstrations_give_graded_completion() {
    for task in [Task::Reach, Task::Push] {
        let mut env = Env::new(WorldSpec::new(task)).unwrap();
        let mut last = -1.0;
        for extent in [0.1, 0.2, 0.3, 0.4, 1.0] {
            let style = DemoStyle {
                extent,
                ..Default::default()
            };
            let c = run_demo(&mut env, style, task.episode_len_steps(), |_| Ok(())).unwrap();
            assert!(
                c > last + 0.01,
                "{task:?}: extent {extent} gave {c} after {last}"
            );
            last = c;
        }
        // Noisy demonstrations are seeded: same seed, same outcome.
        let noisy = DemoStyle {
            torque_noise: 0.5,
            seed: 3,
            ..Default::default()
        };
        let a = run_demo(&mut env, noisy, task.episode_len_steps(), |_| Ok(())).unwrap();
        let b = run_demo(&mut env, noisy, task.episode_len_steps(), |_| Ok(())).unwrap();
        assert_eq!(a, b);
    }
}

#[test]
fn same_state_renders_the_same_pixels() {
    let mut a = Env::new(WorldSpec::new(Task::Push).with_shift(Shift::BG)).unwrap();
    let mut b = Env::new(WorldSpec::new(Task::Push).with_shift(Shift::BG)).unwrap();
    for env in [&mut a, &mut b] {
        env.reset(0);
        for t in 0..10 {
            env.step(&controls(t, 3)).unwrap();
        }
    }
    let ia = a.render_default().unwrap();
    assert_eq!(ia.dimensions(), (112, 112));
    assert_eq!(ia.as_raw(), a.render_default().unwrap().as_raw());
    assert_eq!(ia.as_raw(), b.render_default().unwrap().as_raw());
}

#[test]
fn bad_actions_are_refused() {
    let mut env = Env::new(WorldSpec::new(Task::Reach)).unwrap();
    let e = env.step(&[0.0, 0.0]).unwrap_err().to_string();
    assert!(e.contains("2 entries but the arm has 3 motors"), "{e}");
    let e = env.step(&[0.0, f64::NAN, 0.0]).unwrap_err().to_string();
    assert!(e.contains("entry 1 is NaN"), "{e}");
    assert!(env.render(&env.spec.camera.clone(), 0, 10).is_err());
}

#[test]
fn shift_degree_sweeps_from_the_demo_domain() {
    for task in [Task::Reach, Task::Push] {
        let base = WorldSpec::new(task);
        for shift in Shift::ALL {
            // degree 0 is the demonstration domain for the appearance shifts.
            if !matches!(shift, Shift::M) {
                assert_eq!(
                    base.clone().with_shift_degree(shift, 0.0),
                    base,
                    "{task:?} {shift:?} at 0"
                );
            }
        }
        // Azimuth over a full turn, elevation towards grazing.
        let a = base.clone().with_shift_degree(Shift::V, 0.5).camera;
        let b = base.clone().with_shift_degree(Shift::V, 1.0).camera;
        assert!((a.azimuth_deg - 90.0).abs() < 1e-9 && (b.azimuth_deg - 270.0).abs() < 1e-9);
        assert!(b.elevation_deg > a.elevation_deg && a.elevation_deg > -90.0);
        // Layout moves monotonically; clutter grows.
        let g: Vec<f64> = [0.0, 0.5, 1.0]
            .iter()
            .map(|&d| base.clone().with_shift_degree(Shift::LL, d).goal[0])
            .collect();
        assert!(g[0] > g[1] && g[1] > g[2]);
        assert_eq!(
            base.clone().with_shift_degree(Shift::BG, 1.0).clutter.len(),
            6
        );
        assert_eq!(
            base.clone().with_shift_degree(Shift::M, 1.0).arm.n_joints(),
            4
        );
        // Every degree still builds a simulatable world.
        for shift in Shift::ALL {
            Env::new(base.clone().with_shift_degree(shift, 0.7)).unwrap();
        }
    }
}
