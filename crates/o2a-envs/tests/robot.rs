//! The real-robot worlds (§4.4 in simulation): the UR5's kinematics against
//! its published pose and MuJoCo's, the scripted motions' IK, Table 4.1's
//! measures on hand-set outcomes, and the scripted executions' physics.

use o2a_envs::robot::env::{Measure, interpolate};
use o2a_envs::robot::{self, Performer, RobotEnv, RobotSpec, RobotTask, Shift, ur5};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn ur5_forward_kinematics_at_zero_is_the_published_pose() {
    // Worked by hand from the DH table: x = a2 + a3, y = -(d4 + d6),
    // z = d1 - d5, the flange's z axis along -y.
    let (p, z) = ur5::forward(&[0.0; 6], 0.0);
    let want = [-0.81725, -0.19145, 0.089159 - 0.09465];
    for k in 0..3 {
        assert!(close(p[k], want[k], 1e-12), "{p:?} vs {want:?}");
    }
    assert!(close(z[0], 0.0, 1e-12) && close(z[1], -1.0, 1e-12) && close(z[2], 0.0, 1e-12));
    // A tool 0.1 m long lies along that axis.
    let (pt, _) = ur5::forward(&[0.0; 6], 0.1);
    assert!(close(pt[1], -0.29145, 1e-12));
}

#[test]
fn mujoco_kinematics_of_the_generated_arm_equal_the_dh_chain() {
    for task in RobotTask::ALL {
        let mut env = RobotEnv::new(RobotSpec::new(task)).unwrap();
        for q in [
            [0.0; 6],
            [0.3, -1.1, 1.4, -1.9, -1.57, 0.2],
            [-2.0, -0.4, 2.2, 0.7, 1.1, -3.0],
        ] {
            env.set_joints(&q);
            let (p, _) = ur5::forward(&q, robot::tool_length(task));
            let tip = env.tip();
            for k in 0..3 {
                assert!(
                    close(tip[k], p[k] + robot::BASE[k], 1e-9),
                    "{task}: q {q:?}: MuJoCo {tip:?}, DH {p:?}"
                );
            }
        }
    }
}

#[test]
fn inverse_kinematics_reach_every_scripted_point_tool_down() {
    for task in RobotTask::ALL {
        for offset in [[0.0, 0.0], [0.0, 0.08], [-0.06, 0.0]] {
            let (w, err) = robot::scripted_waypoints(task, offset, 12);
            assert_eq!(w.len(), 12);
            assert!(err < 1e-4, "{task} {offset:?}: IK error {err}");
            for q in &w {
                let (_, z) = ur5::forward(q, 0.0);
                assert!(z[2] < -0.999, "{task}: tool not pointing down: {z:?}");
            }
        }
    }
}

#[test]
fn interpolation_reaches_each_waypoint_on_its_step() {
    // start 0, waypoints 1 and 3 over 4 steps: 0.5, 1, 2, 3.
    let t = interpolate(&[0.0], &[[1.0], [3.0]], 4);
    let got: Vec<f64> = t.iter().map(|v| v[0]).collect();
    assert_eq!(got, vec![0.5, 1.0, 2.0, 3.0]);
    // three waypoints over 6 steps: each reached on steps 1, 3, 5 (0-based).
    let t = interpolate(&[0.0], &[[2.0], [4.0], [6.0]], 6);
    let got: Vec<f64> = t.iter().map(|v| v[0]).collect();
    assert_eq!(got, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
}

#[test]
fn table_4_1_measures_on_hand_worked_outcomes() {
    let m = |task, initial, min| Measure { task, initial, min };
    // push: 1 - final / initial (0.2 -> 0.05)
    assert!(close(
        m(RobotTask::Push, 0.2, 0.01).value(0.05),
        0.75,
        1e-12
    ));
    // hammer, strike: 1 - min / initial, whatever the final distance
    assert!(close(
        m(RobotTask::Hammer, 0.2, 0.05).value(0.19),
        0.75,
        1e-12
    ));
    assert!(close(
        m(RobotTask::Strike, 0.25, 0.0).value(0.3),
        1.0,
        1e-12
    ));
    // sweep: pieces in the tray / 5
    assert!(close(m(RobotTask::Sweep, 0.0, 0.0).value(3.0), 0.6, 1e-12));
}

fn scripted(task: RobotTask, offset: [f64; 2], spec: RobotSpec) -> o2a_envs::robot::Execution {
    let mut env = RobotEnv::new(spec).unwrap();
    let (w, _) = robot::scripted_waypoints(task, offset, 16);
    env.execute(&w, 32, None).unwrap()
}

#[test]
fn the_scripted_motions_complete_their_tasks_and_the_offset_ones_less() {
    for task in RobotTask::ALL {
        let good = scripted(task, [0.0; 2], RobotSpec::new(task));
        let off = o2a_envs::robot::default_init_offset(task);
        let worse = scripted(task, off, RobotSpec::new(task));
        assert!(
            good.completion > 0.8,
            "{task}: scripted completion {}",
            good.completion
        );
        assert!(
            worse.completion < good.completion - 0.1,
            "{task}: offset {} vs scripted {}",
            worse.completion,
            good.completion
        );
        if task == RobotTask::Strike {
            assert!(
                good.fell && !worse.fell,
                "strike: fell {} / {}",
                good.fell,
                worse.fell
            );
        }
        // deterministic: the same sequence gives the same outcome, bit for bit
        assert_eq!(scripted(task, [0.0; 2], RobotSpec::new(task)), good);
    }
}

#[test]
fn the_hand_held_tool_demonstrates_every_task() {
    for task in RobotTask::ALL {
        let (demo, learn) = robot::domains(task, Shift::M);
        assert_eq!(demo.performer, Performer::Hand);
        assert_eq!(learn.performer, Performer::Arm);
        let mut env = RobotEnv::new(demo).unwrap();
        let pts = robot::keypoints(task, [0.0; 2]);
        let mut path = vec![pts[0]];
        path.extend(robot::resample(&pts, 16));
        let e = env.execute_tool_path(&path, 32, Some(48)).unwrap();
        assert_eq!(e.frames.len(), 32);
        assert!(
            e.completion > 0.8,
            "{task}: hand completion {}",
            e.completion
        );
        // joint waypoints are refused without an arm
        assert!(env.execute(&[[0.0; 6]], 4, None).is_err());
    }
}

#[test]
fn shifts_change_what_the_camera_sees() {
    let task = RobotTask::Push;
    let (w, _) = robot::scripted_waypoints(task, [0.0; 2], 4);
    let frame = |shift| {
        let mut env = RobotEnv::new(RobotSpec::new(task).with_shift(shift)).unwrap();
        env.execute(&w, 4, Some(64)).unwrap().frames.remove(3)
    };
    let mean_diff = |a: &image::RgbImage, b: &image::RgbImage| {
        a.as_raw()
            .iter()
            .zip(b.as_raw())
            .map(|(x, y)| (*x as f64 - *y as f64).abs())
            .sum::<f64>()
            / a.as_raw().len() as f64
    };
    let i = frame(Shift::I);
    assert_eq!(i.dimensions(), (64, 64));
    for s in [Shift::V, Shift::Obj, Shift::BG] {
        let d = mean_diff(&i, &frame(s));
        assert!(d > 0.5, "{s}: mean change {d:.3} grey levels");
    }
    assert_eq!(mean_diff(&i, &frame(Shift::I)), 0.0);
}
