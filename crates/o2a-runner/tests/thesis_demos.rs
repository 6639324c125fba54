//! The real demonstration each simulated task and shift learns from
//! (`o2a_runner::sim::thesis_demo`, `experiments/README.md`): every choice is a
//! recording in `../shared/data/thesis-demos`, and the learner's world keeps
//! only the part of the shift the recording does not carry.

use std::io::Write as _;

use o2a_envs::{Shift, Task};
use o2a_experiment::{DemoSource, load_experiment};
use o2a_runner::sim::{thesis_demo, worlds};

#[test]
fn every_choice_is_a_recording_of_the_task() {
    let Some(root) = o2a_data::search::thesis_demos_for_tests() else {
        return;
    };
    for task in [Task::Reach, Task::Push] {
        for shift in Shift::ALL {
            let (rel, learner) = thesis_demo(task, shift).unwrap();
            assert!(rel.starts_with(task.name()), "{task} {shift}: {rel}");
            let clip = o2a_data::read_frame_folder(&root.join(rel)).unwrap();
            assert!(
                clip.frames.len() >= 70,
                "{rel}: {} frames",
                clip.frames.len()
            );
            assert_eq!(clip.frames[0].dimensions(), (112, 112), "{rel}");
            // The viewpoint and the morphology come with the recording;
            // the other shifts stay in the learner's world (Table 4.3).
            let want = match shift {
                Shift::V | Shift::M => Shift::I,
                Shift::ObjV => Shift::Obj,
                s => s,
            };
            assert_eq!(learner, want, "{task} {shift}");
        }
    }
    assert_eq!(
        thesis_demo(Task::Push, Shift::M).unwrap().0,
        "push/human_0deg"
    );
    assert_eq!(thesis_demo(Task::ReachPush, Shift::I), None);
}

fn sim_spec(body: &str) -> o2a_experiment::SimSpec {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.yaml");
    let mut f = std::fs::File::create(&p).unwrap();
    write!(
        f,
        "kind: sim\nsim:\n  task: reach\n  methods: [oracle]\n{body}"
    )
    .unwrap();
    load_experiment(&p, &[]).unwrap().sim().unwrap().clone()
}

#[test]
fn the_learner_keeps_the_shift_the_recording_does_not_carry() {
    // The scripted demonstrator: the learner's camera is V's (-48).
    let s = sim_spec("  shift: V\n");
    assert_eq!(s.demo, DemoSource::Simulator);
    let (demo, learner) = worlds(&s);
    assert_eq!(
        (demo.camera.elevation_deg, learner.camera.elevation_deg),
        (-90.0, -48.0)
    );
    // The real V recording carries the viewpoint: the learner looks down.
    let s = sim_spec("  shift: V\n  demo: thesis\n");
    assert_eq!(s.demo, DemoSource::Thesis);
    assert_eq!(worlds(&s).1.camera.elevation_deg, -90.0);
    // Obj+V: the object colour stays with the learner.
    let s = sim_spec("  shift: ObjV\n  demo: thesis\n");
    let (_, learner) = worlds(&s);
    assert_eq!(learner.camera.elevation_deg, -90.0);
    assert_eq!(learner.goal_colour, [0.0, 1.0, 0.0]);
    // M: the human hand demonstrates, the 3-joint arm learns.
    let s = sim_spec("  shift: M\n  demo: thesis\n");
    assert_eq!(worlds(&s).1.arm.n_joints(), 3);
    // L-L: the layout is the learner's.
    let s = sim_spec("  shift: LL\n  demo: thesis\n");
    assert_eq!(worlds(&s).1.goal, [1.0, -0.8]);
}

#[test]
fn a_bad_scene_names_the_field_and_the_choices() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.yaml");
    std::fs::write(&p, "kind: sim\nsim:\n  task: reach\n  scene: thesys\n").unwrap();
    let e = load_experiment(&p, &[]).unwrap_err().to_string();
    assert!(
        e.contains("s.yaml")
            && e.contains("sim.scene")
            && e.contains("thesis")
            && e.contains("wide"),
        "{e}"
    );
}

/// The companions of a canonical run (`_simdemo`: another demonstration;
/// `_narrow`, `_generic`: another network) differ from it only where their
/// file says, so the report may set them side by side.
#[test]
fn variants_differ_from_their_canonical_run_only_where_they_say() {
    use o2a_experiment::{SimMethod, Tap, WeightsSpec};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments");
    let load = |name: &str| load_experiment(&dir.join(format!("{name}.yaml")), &[]).unwrap();
    let mut n = 0;
    for task in [Task::Reach, Task::Push] {
        for shift in Shift::ALL {
            let base = format!("sim_{task}_{shift}");
            let canonical = load(&base);
            let cs = canonical.sim().unwrap().clone();
            assert_eq!(cs.demo, DemoSource::Thesis, "{base}");
            assert_eq!(cs.scene, o2a_envs::task::Scene::Thesis, "{base}");
            let simdemo = load(&format!("{base}_simdemo")).sim().unwrap().clone();
            assert_eq!(simdemo.demo, DemoSource::Simulator, "{base}_simdemo");
            assert_eq!(
                o2a_experiment::SimSpec {
                    demo: DemoSource::Thesis,
                    ..simdemo
                },
                cs,
                "{base}_simdemo"
            );
            n += 1;
            if shift.is_layout() {
                continue;
            }
            for (suffix, weights) in [
                ("narrow", "c3d_cpu_narrow8.safetensors"),
                ("generic", "c3d_cpu_generic20.safetensors"),
            ] {
                let name = format!("{base}_{suffix}");
                let v = load(&name);
                let x = v.extractor.clone().unwrap();
                assert!(
                    matches!(&x.weights, WeightsSpec::File { path } if path.ends_with(weights)),
                    "{name}: {:?}",
                    x.weights
                );
                let vs = v.sim().unwrap().clone();
                assert_eq!(
                    vs.methods,
                    vec![
                        SimMethod::O2a(vec![Tap::Pool5]),
                        SimMethod::O2a(vec![Tap::Fc6])
                    ],
                    "{name}"
                );
                assert_eq!(
                    o2a_experiment::SimSpec {
                        methods: cs.methods.clone(),
                        ..vs
                    },
                    cs,
                    "{name}"
                );
                assert_eq!(v.seed, canonical.seed, "{name}");
                n += 1;
            }
        }
    }
    assert_eq!(n, 2 * 8 + 2 * 6 * 2);
}
