//! `kind: sto` — the real-robot experiment of thesis §4.4 in simulation, for
//! one task of Table 4.1 and one domain shift: one demonstration (by default
//! the real one of `thesis-real-robot-demos/`), then, for every reward
//! method, `runs` STO runs (§4.4.1, "Each experiment is run twice") of the
//! UR5-like arm's joint waypoints in the learning world, each from the same
//! near-solution initial sequence. The optimal sequence's task completion
//! (Fig 4.24) is measured from the physics and never seen by STO.
//!
//! Units of work are (method, run); each checkpoints its [`StoState`] after
//! every iteration (`checkpoints/<method>/run<r>.bin`) and writes its result
//! when done, so a killed run resumes bit-identically.

use std::path::{Path, PathBuf};

use candle_core::Device;
use image::RgbImage;
use o2a_analysis::stats::mean_std;
use o2a_envs::robot::{self, Performer, RobotEnv, ur5};
use o2a_envs::task::{RobotTask, Shift};
use o2a_experiment::Experiment;
use o2a_experiment::{RobotDemo, SimMethod, StoSpec};
use o2a_learners::optimiser::StoRun;
use o2a_learners::protocol::stream_seed;
use o2a_learners::reward::{Reward, Trial};
use o2a_learners::sto::{IterationRecord, Outcome, Sequence, Sto, StoState, cost_of};
use serde::{Deserialize, Serialize};

use crate::{Progress, RunError, RunOutcome};

/// The real demonstration §4.4 learns each task and shift from, relative to
/// `thesis-real-robot-demos/` (reasons in experiments/README.md): the
/// gripper-tool push recorded at 0° (`push/v1`) for every push shift but M,
/// which is the human hand (`push/v1_human`); the first layout of hammer,
/// sweep and strike. `None` for hammer, sweep and strike under M: the
/// recordings hold no second morphology for them, so their M demonstration
/// is the simulator's hand-held tool without the arm.
pub fn thesis_demo(task: RobotTask, shift: Shift) -> Option<&'static str> {
    Some(match (task, shift) {
        (RobotTask::Push, Shift::M) => "push/v1_human",
        (RobotTask::Push, _) => "push/v1",
        (_, Shift::M) => return None,
        (RobotTask::Hammer, _) => "hammer/hammer_v1",
        (RobotTask::Sweep, _) => "sweep/sweep_v1",
        (RobotTask::Strike, _) => "strike/v1",
    })
}

/// The demonstration's folder, where it is read from a path.
pub fn demo_path(s: &StoSpec) -> Result<Option<PathBuf>, RunError> {
    Ok(match &s.demo {
        RobotDemo::Thesis => match thesis_demo(s.task, s.shift) {
            Some(rel) => Some(o2a_data::find_data("thesis-real-robot-demos")?.join(rel)),
            None => None,
        },
        RobotDemo::Path(p) => Some(p.clone()),
        RobotDemo::Simulator => None,
    })
}

/// Waypoints of the scripted demonstrator's sequence (finer than STO's).
const DEMO_WAYPOINTS: usize = 16;

/// The demonstration clip, and its completion when the simulator recorded it.
pub fn demonstration(s: &StoSpec) -> Result<(o2a_data::Clip, Option<f64>), RunError> {
    if let Some(p) = demo_path(s)? {
        return Ok((o2a_data::read_frame_folder(&p)?, None));
    }
    let (demo_world, _) = robot::domains(s.task, s.shift);
    let mut env = RobotEnv::new(demo_world)?;
    let exec = match env.spec.performer {
        Performer::Arm => {
            let (w, _) = robot::scripted_waypoints(s.task, [0.0; 2], DEMO_WAYPOINTS);
            env.execute(&w, s.steps, Some(s.render_size))?
        }
        Performer::Hand => {
            let pts = robot::keypoints(s.task, [0.0; 2]);
            let mut path = vec![pts[0]];
            path.extend(robot::resample(&pts, DEMO_WAYPOINTS));
            env.execute_tool_path(&path, s.steps, Some(s.render_size))?
        }
    };
    Ok((
        o2a_data::Clip {
            frames: exec.frames,
            source: format!("simulator: scripted {} demonstration", s.task).into(),
        },
        Some(exec.completion),
    ))
}

/// Where an STO run's rewards come from: the extractors of this process
/// ([`LocalRewards`], `o2a run`), or the reward server of §4.4.2 that holds
/// the extractor and the demonstration (`o2a-serve`'s client, `o2a
/// execute`). Everything else of a run (the arm, STO, its checkpoints and
/// results) is the same code either way.
pub trait RewardSource: Sync {
    /// The demonstration, where this process holds it, and its completion
    /// when the simulator recorded it.
    fn demonstration(&self) -> Option<(&o2a_data::Clip, Option<f64>)>;
    /// The sentence of table.md that names the demonstration.
    fn describe(&self, s: &StoSpec) -> String;
    /// The demonstration's and the weights' checksums, which a resumed run
    /// must find unchanged.
    fn inputs(&self) -> Result<(Checksums, Checksums), RunError>;
    /// The reward one learning run (`run`) of `method` scores its trials with.
    fn reward(&self, method: &SimMethod, run: usize) -> Result<Box<dyn Reward + '_>, RunError>;
}

/// Checksums by name (a path, or a server's address).
pub type Checksums = std::collections::BTreeMap<String, String>;

/// Rewards computed here: the experiment's extractors against its
/// demonstration.
pub struct LocalRewards<'a> {
    exp: &'a Experiment,
    demo: o2a_data::Clip,
    completion: Option<f64>,
}

impl<'a> LocalRewards<'a> {
    pub fn new(exp: &'a Experiment) -> Result<Self, RunError> {
        let s = sto_spec(exp)?;
        let (demo, completion) = demonstration(s)?;
        Ok(LocalRewards {
            exp,
            demo,
            completion,
        })
    }
}

impl RewardSource for LocalRewards<'_> {
    fn demonstration(&self) -> Option<(&o2a_data::Clip, Option<f64>)> {
        Some((&self.demo, self.completion))
    }

    fn describe(&self, s: &StoSpec) -> String {
        match (&s.demo, self.completion) {
            (RobotDemo::Simulator | RobotDemo::Thesis, Some(c)) => format!(
                "Demonstration: the simulator's scripted demonstrator in the demonstration domain{}, completion {c:.3}.\n",
                if s.demo == RobotDemo::Thesis {
                    " (the real recordings hold no other morphology for this task)"
                } else {
                    ""
                }
            ),
            (RobotDemo::Thesis, None) => format!(
                "Demonstration: thesis-real-robot-demos/{} (real video frames).\n",
                thesis_demo(s.task, s.shift).unwrap_or("?")
            ),
            (RobotDemo::Path(p), _) => format!("Demonstration: {} (video frames).\n", p.display()),
            _ => String::new(),
        }
    }

    fn inputs(&self) -> Result<(Checksums, Checksums), RunError> {
        let s = sto_spec(self.exp)?;
        let mut demo = Checksums::new();
        if let Some(p) = demo_path(s)? {
            demo.insert(
                o2a_core::results::portable_paths(&p.display().to_string()),
                o2a_data::dataset::video_sha256(&p)?,
            );
        }
        let weights =
            crate::sim::method_weights(self.exp.extractor.as_ref(), &s.methods, &s.frame_cnn);
        let weights = crate::weights_checksums(&weights.iter().collect::<Vec<_>>())?;
        Ok((demo, weights))
    }

    fn reward(&self, method: &SimMethod, _run: usize) -> Result<Box<dyn Reward + '_>, RunError> {
        let s = sto_spec(self.exp)?;
        crate::sim::method_reward(
            self.exp,
            &s.frame_cnn,
            method,
            &self.demo.frames,
            &Device::Cpu,
        )
    }
}

fn sto_spec(exp: &Experiment) -> Result<&StoSpec, RunError> {
    exp.sto().ok_or_else(|| RunError::Input {
        path: exp.source_file.clone(),
        message: "kind: sto needs an sto section".into(),
    })
}

/// A finished unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitResult {
    pub method: String,
    pub run: usize,
    pub initial: Outcome,
    /// The optimal sequence's outcome.
    pub optimal: Outcome,
    /// Strike: whether the optimal sequence knocked the stack down.
    pub fell: bool,
    pub executions: usize,
    pub iterations: Vec<IterationRecord>,
}

fn sto_params(s: &StoSpec) -> Sto {
    Sto {
        candidates: s.candidates,
        noise_std: s.noise_std,
        iterations: s.iterations,
        patience: s.patience,
        bound: ur5::JOINT_LIMIT,
    }
}

fn to_sequence(w: &[[f64; 6]]) -> Sequence {
    w.iter().map(|r| r.to_vec()).collect()
}

fn to_waypoints(seq: &Sequence) -> Vec<[f64; 6]> {
    seq.iter()
        .map(|r| std::array::from_fn(|j| r.get(j).copied().unwrap_or(0.0)))
        .collect()
}

/// The initial candidate (the scripted motion aimed `init_offset` off) for
/// the learning world.
pub fn initial_sequence(s: &StoSpec) -> Sequence {
    to_sequence(&robot::scripted_waypoints(s.task, s.init_offset, s.waypoints).0)
}

/// Runs one (method, run) unit to completion, resuming from its checkpoint;
/// returns the result and the optimal execution's frames.
fn run_unit(
    exp: &Experiment,
    dir: &Path,
    method: &SimMethod,
    run: usize,
    rewards: &dyn RewardSource,
    tick: &dyn Fn(),
) -> Result<(UnitResult, Vec<RgbImage>), RunError> {
    let s = sto_spec(exp)?;
    let name = method.name();
    let base = dir.join("checkpoints").join(&name);
    let (ckpt, done) = (
        base.join(format!("run{run}.bin")),
        base.join(format!("run{run}.json")),
    );
    let reward = rewards.reward(method, run)?;
    let (_, learn_world) = robot::domains(s.task, s.shift);
    let mut env = RobotEnv::new(learn_world)?;
    let render = Some(s.render_size);
    let prior: Option<UnitResult> = match std::fs::read_to_string(&done) {
        Ok(text) => Some(serde_json::from_str(&text).map_err(|e| RunError::Input {
            path: done.clone(),
            message: format!("corrupt unit result ({e}); delete it to rerun the unit"),
        })?),
        Err(_) => None,
    };
    let params = sto_params(s);
    let result = match prior {
        Some(r) => {
            for _ in 0..=s.iterations {
                tick();
            }
            r
        }
        None => {
            let needs_frames = reward.needs_frames();
            let mut execute = |seq: &Sequence| -> Result<Outcome, o2a_learners::LearnError> {
                let e = env.execute(
                    &to_waypoints(seq),
                    s.steps,
                    if needs_frames { render } else { None },
                )?;
                let cost = cost_of(
                    reward.as_ref(),
                    &Trial {
                        frames: &e.frames,
                        completion: e.completion,
                    },
                )?;
                Ok(Outcome {
                    cost,
                    completion: e.completion,
                })
            };
            let method_index = SimMethod::seed_index(&name);
            let mut opt = StoRun {
                sto: params,
                initial: initial_sequence(s),
                seed: stream_seed(exp.seed, method_index, run as u64),
                execute: &mut execute,
            };
            let state: StoState = crate::units::checkpointed(&mut opt, &ckpt, tick)?;
            // the initial execution's tick, and those of iterations an early stop skipped
            for _ in state.iterations.len()..=s.iterations {
                tick();
            }
            let last = env.execute(&to_waypoints(&state.candidate), s.steps, None)?;
            let r = UnitResult {
                method: name.clone(),
                run,
                initial: state.initial,
                optimal: state.current,
                fell: last.fell,
                executions: state.executions,
                iterations: state.iterations,
            };
            let text = serde_json::to_string(&r).expect("serialise");
            o2a_core::atomic::write_atomic(&done, text.as_bytes()).map_err(RunError::io(&done))?;
            let _ = std::fs::remove_file(&ckpt);
            // the sequence itself, for replay on an arm
            let seq_path = base.join(format!("run{run}_sequence.json"));
            let seq = serde_json::to_string(&state.candidate).expect("serialise");
            o2a_core::atomic::write_atomic(&seq_path, seq.as_bytes())
                .map_err(RunError::io(&seq_path))?;
            r
        }
    };
    // The optimal sequence once more, rendered, for Fig 4.23's snapshots.
    let seq_path = base.join(format!("run{run}_sequence.json"));
    let seq: Sequence =
        serde_json::from_str(&std::fs::read_to_string(&seq_path).map_err(RunError::io(&seq_path))?)
            .map_err(|e| RunError::Input {
                path: seq_path.clone(),
                message: format!("corrupt sequence ({e}); delete the unit's files to rerun it"),
            })?;
    let frames = env.execute(&to_waypoints(&seq), s.steps, render)?.frames;
    Ok((result, frames))
}

/// `n` frames evenly spaced through `frames`, side by side.
pub fn strip(frames: &[RgbImage], n: usize) -> Option<RgbImage> {
    let first = frames.first()?;
    let (w, h) = first.dimensions();
    let n = n.min(frames.len()).max(1);
    let mut out = RgbImage::new(w * n as u32, h);
    for i in 0..n {
        let idx = if n == 1 {
            0
        } else {
            i * (frames.len() - 1) / (n - 1)
        };
        let f = image::imageops::resize(&frames[idx], w, h, image::imageops::FilterType::Triangle);
        image::imageops::replace(&mut out, &f, (i as u32 * w) as i64, 0);
    }
    Some(out)
}

fn write_png(rd: &o2a_core::results::RunDir, name: &str, img: &RgbImage) -> Result<(), RunError> {
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .map_err(|e| RunError::Input {
        path: PathBuf::from(name),
        message: e.to_string(),
    })?;
    rd.write_file(name, &bytes)?;
    Ok(())
}

/// Runs an STO experiment into `dir`, its rewards computed here.
pub fn run(exp: &Experiment, dir: &Path, progress: &dyn Progress) -> Result<RunOutcome, RunError> {
    sto_spec(exp)?;
    let (rd, opened) = crate::open_run(exp, dir)?;
    run_with(exp, dir, progress, &LocalRewards::new(exp)?, (rd, opened))
}

/// Runs an STO experiment into `dir` with rewards from `rewards` (a
/// reward server's, say), from the run folder `open` (`crate::open_run`).
pub fn run_with(
    exp: &Experiment,
    dir: &Path,
    progress: &dyn Progress,
    rewards: &dyn RewardSource,
    open: (o2a_core::results::RunDir, o2a_core::results::Opened),
) -> Result<RunOutcome, RunError> {
    let s = sto_spec(exp)?;
    let (mut rd, opened) = open;
    // A resumed run must see the demonstration and weights it started with.
    let (demo_sums, weight_sums) = rewards.inputs()?;
    if !demo_sums.is_empty() {
        rd.check_and_record(o2a_core::results::Inputs::Dataset, demo_sums)?;
    }
    rd.check_and_record(o2a_core::results::Inputs::Weights, weight_sums)?;
    let units = crate::units::method_runs(&s.methods, s.runs);
    progress.start("STO iterations", (units.len() * (s.iterations + 1)) as u64);
    let results = crate::units::map_units(&units, s.threads, progress, |(m, r), tick| {
        run_unit(exp, dir, m, *r, rewards, tick)
    })?;
    progress.finish();

    let mut rows = Vec::new();
    let row = |variant: &str, seed: u64, metric: &str, value: f64| {
        crate::metric_row(exp, variant, seed, metric, value)
    };
    let demo = rewards.demonstration();
    if let Some(c) = demo.and_then(|(_, c)| c) {
        rows.push(row("demonstration", exp.seed, "completion", c));
    }
    if let Some(img) = demo.and_then(|(d, _)| strip(&d.frames, 4)) {
        write_png(&rd, "snapshots/demonstration.png", &img)?;
    }
    let mut csv = String::from("method,run,iteration,candidate,cost,completion,accepted\n");
    let mut summaries = Vec::new();
    for m in &s.methods {
        let name = m.name();
        let mine: Vec<&(UnitResult, Vec<RgbImage>)> =
            results.iter().filter(|(u, _)| u.method == name).collect();
        for (u, frames) in &mine {
            let run = u.run as u64;
            rows.push(row(&name, run, "completion", u.optimal.completion));
            rows.push(row(&name, run, "initial_completion", u.initial.completion));
            rows.push(row(&name, run, "cost", u.optimal.cost));
            rows.push(row(&name, run, "initial_cost", u.initial.cost));
            rows.push(row(&name, run, "executions", u.executions as f64));
            if s.task == RobotTask::Strike {
                rows.push(row(&name, run, "fell", f64::from(u8::from(u.fell))));
            }
            csv.push_str(&format!(
                "{name},{},0,initial,{:.9},{:.6},true\n",
                u.run, u.initial.cost, u.initial.completion
            ));
            for it in &u.iterations {
                for (j, o) in it.candidates.iter().enumerate() {
                    csv.push_str(&format!(
                        "{name},{},{},{j},{:.9},{:.6},{}\n",
                        u.run,
                        it.iteration + 1,
                        o.cost,
                        o.completion,
                        it.accepted
                    ));
                }
            }
            if let Some(img) = strip(frames, 4) {
                write_png(&rd, &format!("snapshots/{name}_run{}.png", u.run), &img)?;
            }
        }
        let comp: Vec<f64> = mine.iter().map(|(u, _)| u.optimal.completion).collect();
        let init: Vec<f64> = mine.iter().map(|(u, _)| u.initial.completion).collect();
        let (cm, cs) = mean_std(&comp);
        let (im, _) = mean_std(&init);
        rows.push(row(&name, exp.seed, "completion_mean", cm));
        rows.push(row(&name, exp.seed, "completion_std", cs));
        rows.push(row(&name, exp.seed, "initial_completion_mean", im));
        summaries.push((name, cm, cs, im));
    }
    rd.write_file("iterations.csv", csv.as_bytes())?;
    let table_md = table(exp, s, &summaries, &rewards.describe(s));
    rd.write_file("table.md", table_md.as_bytes())?;
    rd.finish(&rows)?;
    Ok(RunOutcome {
        dir: dir.to_path_buf(),
        resumed: opened == o2a_core::results::Opened::Resumed,
        table_md,
    })
}

fn table(
    exp: &Experiment,
    s: &StoSpec,
    sums: &[(String, f64, f64, f64)],
    demo_line: &str,
) -> String {
    let mut t = format!(
        "# {} — {} under shift {} (§4.4, STO)\n\n{} runs per method; {} iterations of {} candidates at most (noise std {} rad, patience {}), {} waypoints over {} control steps; seed {}.\n",
        exp.name,
        s.task,
        s.shift,
        s.runs,
        s.iterations,
        s.candidates,
        s.noise_std,
        s.patience,
        s.waypoints,
        s.steps,
        exp.seed
    );
    t.push_str(demo_line);
    t.push_str("\n| method | completion of the optimal sequence (Fig 4.24) | initial sequence's completion |\n|---|---|---|\n");
    for (name, cm, cs, im) in sums {
        t.push_str(&format!("| {name} | {cm:.3} ± {cs:.3} | {im:.3} |\n"));
    }
    t
}
