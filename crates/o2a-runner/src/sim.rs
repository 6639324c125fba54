//! `kind: sim` — the simulation experiment of thesis §4.3.2 for one task and
//! one domain shift: one demonstration recorded in the demonstration domain,
//! then, for every reward method, `runs` DDPG runs of `episodes` episodes in
//! the learning domain. Each run keeps the policy of its highest reward; the
//! top-k runs (by that reward) give the task completion (Fig 4.7: the kept
//! policy run once without noise) and the Pearson correlation between the
//! per-episode reward and the oracle reward (Table 4.5).
//!
//! Units of work are (method, run); each checkpoints its whole state after
//! every episode (`checkpoints/<method>/run<r>.bin`) and writes its result
//! when done (`checkpoints/<method>/run<r>.json`), so a killed experiment
//! resumes without losing finished episodes. Units run on `sim.threads`
//! threads; each unit's randomness depends only on (seed, method, run).
//! Known defect: under another thread count or load, metrics have been seen
//! to differ in their last bits (below 1e-9); the cause is not found yet.

use std::path::{Path, PathBuf};

use candle_core::Device;
use o2a_analysis::stats::{mean_std, pearson};
use o2a_envs::demo::DemoStyle;
use o2a_envs::record::record_demo;
use o2a_envs::{Env, Scene, Shift, Task, WorldSpec};
use o2a_experiment::Experiment;
use o2a_experiment::{
    DemoSource, ExtractorSpec, FrameArch, FrameCnnSpec, RewardMode, SimMethod, SimSpec, StateMode,
    WeightsSpec,
};
use o2a_learners::optimiser::Episodes;
use o2a_learners::protocol::{
    EpisodeRecord, Learner, RunSettings, RunState, StateKind, stream_seed,
};
use o2a_learners::reward::{ActionNetEncoder, ClipEncoder, OracleReward, PerceptualReward, Reward};
use o2a_model::ActionNet;
use o2a_model::efficientnet::EfficientNetLite0;
use o2a_model::frames::{FrameCnn, FrameNet, HogConfig, VggConfig};
use serde::{Deserialize, Serialize};

use crate::{Progress, RunError, RunOutcome};

/// The demonstration and learning domains of a shift (Table 4.3): the
/// learning domain carries the shift (another viewpoint, object colour,
/// clutter, target layout) and the demonstration is recorded in world I;
/// for M the demonstrator has the other morphology (the thesis's human hand;
/// here the 4-joint arm) and the learner is the thesis's 3-joint arm.
pub fn domains(
    scene: Scene,
    task: Task,
    shift: Shift,
    degree: Option<f64>,
) -> (WorldSpec, WorldSpec) {
    let base = WorldSpec::in_scene(task, scene);
    let shifted = match degree {
        Some(d) => base.clone().with_shift_degree(shift, d),
        None => base.clone().with_shift(shift),
    };
    if shift == Shift::M {
        (shifted, base)
    } else {
        (base, shifted)
    }
}

/// The demonstration and learning worlds of a `sim:` section. With the
/// thesis's real demonstration the learner's world keeps only the part of
/// the shift the recording does not already carry ([`thesis_demo`]).
pub fn worlds(s: &SimSpec) -> (WorldSpec, WorldSpec) {
    let shift = match s.demo {
        DemoSource::Thesis => thesis_demo(s.task, s.shift).map_or(s.shift, |(_, l)| l),
        _ => s.shift,
    };
    domains(s.scene, s.task, shift, s.degree)
}

/// The real demonstration of `../shared/data/thesis-demos` a simulated task
/// learns from under `shift`, and the shift its learner's world keeps
/// (`experiments/README.md` gives the reasons):
/// - I, Obj, BG, L-L, L-R: the hand-held gripper tool at 0°, the recording
///   the thesis scene frames (gripper below, blue target above); the learner's
///   world carries the shift, as Table 4.3 puts it in the learning domain;
/// - V: a recording the demos' README marks as another viewpoint (push: the
///   camera turned by 45°; reach: the tool seen from the side), against the
///   learner's unshifted view; Obj+V: the same with the learner's object
///   recoloured (push: the 90° recording);
/// - M: the bare human hand (§4.3.2: "demonstrations with a human hand (reaching
///   and pushing tasks)") against the learner's 3-joint arm.
///
/// Reach-push has no recording (§4.3.7 used its own clips): `None`.
pub fn thesis_demo(task: Task, shift: Shift) -> Option<(&'static str, Shift)> {
    let (zero, side, other, hand) = match task {
        Task::Reach => (
            "reach/gripper_0deg",
            "reach/gripper_side_0deg",
            "reach/gripper_side_0deg",
            "reach/human_0deg",
        ),
        Task::Push => (
            "push/gripper_0deg",
            "push/gripper_45deg",
            "push/gripper_90deg",
            "push/human_0deg",
        ),
        Task::ReachPush => return None,
    };
    Some(match shift {
        Shift::V => (side, Shift::I),
        Shift::ObjV => (other, Shift::Obj),
        Shift::M => (hand, Shift::I),
        s => (zero, s),
    })
}

/// The folder of the thesis's real demonstration for `s`.
pub fn thesis_demo_path(s: &SimSpec, source: &Path) -> Result<(PathBuf, &'static str), RunError> {
    let (rel, _) = thesis_demo(s.task, s.shift).ok_or_else(|| RunError::Input {
        path: source.to_path_buf(),
        message: format!(
            "sim.demo: thesis has no real demonstration of {}; set sim.demo to simulator or to a recording",
            s.task
        ),
    })?;
    Ok((o2a_data::find_data("thesis-demos")?.join(rel), rel))
}

/// A finished unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitResult {
    pub method: String,
    pub run: usize,
    pub episodes: Vec<EpisodeRecord>,
    pub best_reward: f64,
    pub best_episode: usize,
    /// The kept policy run once without exploration noise.
    pub eval_reward: f64,
    pub eval_completion: f64,
    pub eval_path: Vec<[f32; 2]>,
}

/// Baseline-1's frame network (and the image state's) as `spec` configures it.
pub(crate) fn frame_cnn(spec: &FrameCnnSpec, device: &Device) -> Result<FrameNet, RunError> {
    Ok(match (spec.arch, &spec.weights) {
        (FrameArch::EfficientnetLite0, WeightsSpec::File { path }) => {
            FrameNet::EfficientNet(EfficientNetLite0::load(path, device)?)
        }
        (FrameArch::EfficientnetLite0, WeightsSpec::Random { .. }) => {
            return Err(RunError::Input {
                path: PathBuf::from("sim.frame_cnn"),
                message: "EfficientNet-Lite0 takes its ImageNet weights, not random ones".into(),
            });
        }
        (FrameArch::Vgg, w) => {
            let cfg = VggConfig {
                width_div: spec.width_div,
                size: spec.size,
                frames: 16,
            };
            FrameNet::Vgg(match w {
                WeightsSpec::Random { seed } => FrameCnn::random(cfg, *seed, device)?,
                WeightsSpec::File { path } => FrameCnn::load(cfg, path, device)?,
            })
        }
    })
}

/// The network a method's taps belong to: the experiment's extractor, or,
/// for I3D taps beside a C3D extractor, the installed Kinetics-400 I3D; for
/// Baseline-R its architecture with seeded random weights (the extractor's
/// own seed when it is random, else 0). `source` names the file that
/// configured it, for errors.
fn action_net(
    extractor: Option<&ExtractorSpec>,
    source: &Path,
    taps: &[o2a_experiment::Tap],
    random: bool,
    device: &Device,
) -> Result<(ActionNet, o2a_model::Preprocess), RunError> {
    let arch = taps.first().map(|t| t.arch());
    let x = match extractor {
        Some(x) if Some(x.arch) == arch => x.clone(),
        other if arch == Some(o2a_experiment::Arch::I3d) => ExtractorSpec::kinetics_i3d(other),
        _ => {
            return Err(RunError::Input {
                path: source.to_path_buf(),
                message: "the experiment has no extractor section for these taps".into(),
            });
        }
    };
    let seed = match (&x.weights, random) {
        (WeightsSpec::File { .. }, true) => Some(0),
        _ => None,
    };
    Ok(o2a_model::extractor::build(&x, seed, device)?)
}

/// The encoder a method scores clips with (`None` for the oracle), from the
/// extractor and frame-CNN sections of the file `source` (Baseline-1 needs
/// the latter).
pub fn method_encoder(
    extractor: Option<&ExtractorSpec>,
    frame_cnn_spec: Option<&FrameCnnSpec>,
    source: &Path,
    m: &SimMethod,
    device: &Device,
) -> Result<Option<Box<dyn ClipEncoder>>, RunError> {
    Ok(match m {
        SimMethod::O2a(taps) | SimMethod::BaselineR(taps) => {
            let random = matches!(m, SimMethod::BaselineR(_));
            let (model, preprocess) = action_net(extractor, source, taps, random, device)?;
            Some(Box::new(ActionNetEncoder {
                model,
                taps: taps.clone(),
                preprocess,
                device: device.clone(),
            }))
        }
        SimMethod::Baseline1 => {
            let spec = frame_cnn_spec.ok_or_else(|| RunError::Input {
                path: source.to_path_buf(),
                message: "baseline_1 needs a frame_cnn section".into(),
            })?;
            Some(Box::new(frame_cnn(spec, device)?))
        }
        SimMethod::Baseline2 => Some(Box::new(HogConfig::default())),
        SimMethod::Oracle => None,
    })
}

/// The reward `m` scores trials with against the demonstration `demo`:
/// Eq 4.1 under its encoder, or the oracle.
pub(crate) fn method_reward(
    exp: &Experiment,
    frame_cnn_spec: &FrameCnnSpec,
    m: &SimMethod,
    demo: &[image::RgbImage],
    device: &Device,
) -> Result<Box<dyn Reward>, RunError> {
    let enc = method_encoder(
        exp.extractor.as_ref(),
        Some(frame_cnn_spec),
        &exp.source_file,
        m,
        device,
    )?;
    Ok(match enc {
        Some(enc) => Box::new(PerceptualReward::new(m.name(), enc, demo)?),
        None => Box::new(OracleReward),
    })
}

/// The weights a run's methods read: the frame CNN's, the extractor's, and
/// the installed Kinetics-400 I3D's where I3D methods stand beside another
/// extractor (what a resume must see unchanged).
pub fn method_weights(
    extractor: Option<&ExtractorSpec>,
    methods: &[SimMethod],
    frame_cnn: &FrameCnnSpec,
) -> Vec<WeightsSpec> {
    let mut weights = vec![frame_cnn.weights.clone()];
    if let Some(x) = extractor {
        weights.push(x.weights.clone());
    }
    if methods.iter().any(|m| {
        matches!(m, SimMethod::O2a(t) | SimMethod::BaselineR(t)
            if t.iter().all(|t| t.arch() == o2a_experiment::Arch::I3d))
    }) && extractor.map(|x| x.arch) != Some(o2a_experiment::Arch::I3d)
    {
        weights.push(ExtractorSpec::kinetics_i3d(extractor).weights);
    }
    weights
}

/// The demonstration clip: recorded by the scripted demonstrator in the
/// demonstration domain, or read from `sim.demo`.
pub fn demonstration(
    exp: &Experiment,
    s: &SimSpec,
) -> Result<(o2a_data::Clip, Option<f64>), RunError> {
    let task = s.task;
    match &s.demo {
        DemoSource::Simulator => {
            let (demo_world, _) = worlds(s);
            let mut env = Env::new(demo_world)?;
            let cam = env.spec.camera;
            let steps = s.steps.unwrap_or(task.episode_len_steps());
            let (clip, completion) =
                record_demo(&mut env, DemoStyle::default(), steps, &cam, s.render_size)?;
            Ok((clip, Some(completion)))
        }
        DemoSource::Thesis => {
            let (p, _) = thesis_demo_path(s, &exp.source_file)?;
            Ok((o2a_data::read_frame_folder(&p)?, None))
        }
        DemoSource::Path(p) => Ok((o2a_data::read_frame_folder(p)?, None)),
    }
}

fn unit_paths(dir: &Path, method: &str, run: usize) -> (PathBuf, PathBuf) {
    let base = dir.join("checkpoints").join(method);
    (
        base.join(format!("run{run}.bin")),
        base.join(format!("run{run}.json")),
    )
}

/// Runs one (method, run) unit to completion, resuming from its checkpoint.
fn run_unit(
    exp: &Experiment,
    s: &SimSpec,
    dir: &Path,
    method: &SimMethod,
    run: usize,
    demo: &o2a_data::Clip,
    tick: &dyn Fn(),
) -> Result<UnitResult, RunError> {
    let name = method.name();
    let (ckpt, done) = unit_paths(dir, &name, run);
    if let Ok(text) = std::fs::read_to_string(&done) {
        let r: UnitResult = serde_json::from_str(&text).map_err(|e| RunError::Input {
            path: done.clone(),
            message: format!("corrupt unit result ({e}); delete it to rerun the unit"),
        })?;
        for _ in 0..s.episodes {
            tick();
        }
        return Ok(r);
    }
    let device = Device::Cpu;
    let task = s.task;
    let (_, learn_world) = worlds(s);
    let reward = method_reward(exp, &s.frame_cnn, method, &demo.frames, &device)?;
    let cnn = match s.state {
        StateMode::Image => Some(frame_cnn(&s.frame_cnn, &device)?),
        StateMode::Proprio => None,
    };
    let method_index = SimMethod::seed_index(&name);
    let settings = RunSettings {
        // Resolved and checked by the learner's own rule (DdpgConfig::validate).
        ddpg: s.ddpg.clone(),
        steps: s.steps.unwrap_or(task.episode_len_steps()),
        dense: match s.reward {
            RewardMode::Sparse => None,
            RewardMode::Dense => Some(s.dense_frames),
        },
        render_size: s.render_size,
        state: match &cnn {
            Some(c) => StateKind::Image(c),
            None => StateKind::Proprio,
        },
        seed: stream_seed(exp.seed, method_index, run as u64),
    };
    let mut learner = Learner {
        env: Env::new(learn_world)?,
        reward: reward.as_ref(),
        settings,
    };
    let mut state: RunState = crate::units::checkpointed(
        &mut Episodes {
            learner: &mut learner,
            episodes: s.episodes,
        },
        &ckpt,
        tick,
    )?;
    let (best_reward, best_episode, actor) = state.best.clone().expect("at least one episode");
    let (eval_reward, eval_completion, eval_path) = learner.evaluate(&mut state, &actor)?;
    let result = UnitResult {
        method: name,
        run,
        episodes: state.episodes,
        best_reward,
        best_episode,
        eval_reward,
        eval_completion,
        eval_path,
    };
    let text = serde_json::to_string(&result).expect("serialise");
    o2a_core::atomic::write_atomic(&done, text.as_bytes()).map_err(RunError::io(&done))?;
    let _ = std::fs::remove_file(&ckpt);
    Ok(result)
}

/// Summary of one method over its runs.
///
/// Task completion (Fig 4.7) is that of the control policy each run returns
/// for its highest reward (§4.3.2): the actions of its best episode, which
/// replay exactly in the deterministic simulator, so the completion of that
/// episode. `policy_completion` is the other reading: the actor network kept
/// at that episode, run once without exploration noise.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodSummary {
    pub method: String,
    /// Indices of the top-k runs by best reward.
    pub top: Vec<usize>,
    pub completion: (f64, f64),
    pub pearson: (f64, f64),
    pub policy_completion: (f64, f64),
}

/// Top-k runs, their completion and reward/oracle correlation.
pub fn summarise(units: &[UnitResult], top_k: usize) -> MethodSummary {
    let mut order: Vec<usize> = (0..units.len()).collect();
    order.sort_by(|&a, &b| {
        units[b]
            .best_reward
            .total_cmp(&units[a].best_reward)
            .then(a.cmp(&b))
    });
    let top: Vec<usize> = order.into_iter().take(top_k).collect();
    let policy: Vec<f64> = top.iter().map(|&i| units[i].eval_completion).collect();
    let best_comps: Vec<f64> = top
        .iter()
        .map(|&i| units[i].episodes[units[i].best_episode].completion)
        .collect();
    let rhos: Vec<f64> = top
        .iter()
        .map(|&i| {
            let r: Vec<f64> = units[i].episodes.iter().map(|e| e.reward).collect();
            let c: Vec<f64> = units[i].episodes.iter().map(|e| e.completion).collect();
            pearson(&r, &c).unwrap_or(f64::NAN)
        })
        .collect();
    MethodSummary {
        method: units.first().map(|u| u.method.clone()).unwrap_or_default(),
        top: top.iter().map(|&i| units[i].run).collect(),
        completion: mean_std(&best_comps),
        pearson: mean_std(&rhos),
        policy_completion: mean_std(&policy),
    }
}

/// Runs a simulation experiment into `dir`.
pub fn run(
    exp: &Experiment,
    s: &SimSpec,
    dir: &Path,
    progress: &dyn Progress,
) -> Result<RunOutcome, RunError> {
    let (mut rd, opened) = crate::open_run(exp, dir)?;
    let (demo, demo_completion) = demonstration(exp, s)?;
    // A resumed run must see the demonstration and weights it started with.
    let recorded = match &s.demo {
        DemoSource::Path(p) => Some((p.clone(), p.display().to_string())),
        DemoSource::Thesis => {
            let (p, rel) = thesis_demo_path(s, &exp.source_file)?;
            Some((p, format!("thesis-demos/{rel}")))
        }
        DemoSource::Simulator => None,
    };
    if let Some((p, name)) = recorded {
        let demo_sha = o2a_data::dataset::video_sha256(&p)?;
        rd.check_and_record(
            o2a_core::results::Inputs::Dataset,
            [(name, demo_sha)].into(),
        )?;
    }
    rd.check_and_record(
        o2a_core::results::Inputs::Weights,
        crate::weights_checksums(
            &method_weights(exp.extractor.as_ref(), &s.methods, &s.frame_cnn)
                .iter()
                .collect::<Vec<_>>(),
        )?,
    )?;
    let units = crate::units::method_runs(&s.methods, s.runs);
    progress.start("episodes", (units.len() * s.episodes) as u64);
    let done = crate::units::map_units(&units, s.threads, progress, |(m, r), tick| {
        run_unit(exp, s, dir, m, *r, &demo, tick)
    })?;
    progress.finish();

    // Aggregate.
    let mut rows = Vec::new();
    let row = |variant: &str, seed: u64, metric: &str, value: f64| {
        crate::metric_row(exp, variant, seed, metric, value)
    };
    if let Some(c) = demo_completion {
        rows.push(row("demonstration", exp.seed, "completion", c));
    }
    let mut summaries = vec![];
    let mut episodes_csv = String::from("method,run,episode,reward,completion,noise_scale\n");
    let mut traj_csv = String::from("method,run,episode,reward,step,x,y\n");
    for m in &s.methods {
        let name = m.name();
        let mut mu: Vec<UnitResult> = done.iter().filter(|u| u.method == name).cloned().collect();
        mu.sort_by_key(|u| u.run);
        let sum = summarise(&mu, s.top_k);
        for u in &mu {
            rows.push(row(&name, u.run as u64, "best_reward", u.best_reward));
            rows.push(row(
                &name,
                u.run as u64,
                "eval_completion",
                u.eval_completion,
            ));
            for e in &u.episodes {
                episodes_csv.push_str(&format!(
                    "{name},{},{},{:.6},{:.6},{:.4}\n",
                    u.run, e.episode, e.reward, e.completion, e.noise_scale
                ));
            }
        }
        for &r in &sum.top {
            let u = &mu[r];
            let rr: Vec<f64> = u.episodes.iter().map(|e| e.reward).collect();
            let cc: Vec<f64> = u.episodes.iter().map(|e| e.completion).collect();
            rows.push(row(
                &name,
                r as u64,
                "top_completion",
                u.episodes[u.best_episode].completion,
            ));
            rows.push(row(
                &name,
                r as u64,
                "top_policy_completion",
                u.eval_completion,
            ));
            rows.push(row(
                &name,
                r as u64,
                "top_pearson",
                pearson(&rr, &cc).unwrap_or(f64::NAN),
            ));
            for e in &u.episodes {
                for (t, p) in e.path.iter().enumerate() {
                    traj_csv.push_str(&format!(
                        "{name},{r},{},{:.5},{t},{:.3},{:.3}\n",
                        e.episode, e.reward, p[0], p[1]
                    ));
                }
            }
        }
        rows.push(row(&name, exp.seed, "completion_mean", sum.completion.0));
        rows.push(row(&name, exp.seed, "completion_std", sum.completion.1));
        rows.push(row(
            &name,
            exp.seed,
            "policy_completion_mean",
            sum.policy_completion.0,
        ));
        rows.push(row(
            &name,
            exp.seed,
            "policy_completion_std",
            sum.policy_completion.1,
        ));
        rows.push(row(&name, exp.seed, "pearson_mean", sum.pearson.0));
        rows.push(row(&name, exp.seed, "pearson_std", sum.pearson.1));
        summaries.push(sum);
    }
    rd.write_file("episodes.csv", episodes_csv.as_bytes())?;
    // The learning world's goal, for the trajectory maps.
    let task = s.task;
    let (_, learn_world) = worlds(s);
    rd.write_file(
        "world.json",
        format!(
            "{{\"task\": \"{}\", \"goal\": [{}, {}]}}\n",
            task.name(),
            learn_world.goal[0],
            learn_world.goal[1]
        )
        .as_bytes(),
    )?;
    rd.write_file("trajectories.csv", traj_csv.as_bytes())?;
    let table_md = table(exp, s, &summaries, demo_completion);
    rd.write_file("table.md", table_md.as_bytes())?;
    rd.finish(&rows)?;
    Ok(RunOutcome {
        dir: dir.to_path_buf(),
        resumed: opened == o2a_core::results::Opened::Resumed,
        table_md,
    })
}

fn pm(v: (f64, f64)) -> String {
    if v.0.is_nan() {
        return "n/a".into();
    }
    format!("{:.3} ± {:.3}", v.0, v.1)
}

fn table(
    exp: &Experiment,
    s: &SimSpec,
    sums: &[MethodSummary],
    demo_completion: Option<f64>,
) -> String {
    let mut t = format!(
        "# {} — {} under shift {}\n\n{} runs x {} episodes per method, top-{} runs kept (§4.3.2); seed {}.\n",
        exp.name, s.task, s.shift, s.runs, s.episodes, s.top_k, exp.seed
    );
    t.push_str(&match (&s.demo, demo_completion) {
        (DemoSource::Simulator, Some(c)) => format!(
            "Demonstration: the simulator's scripted demonstrator in the demonstration domain (a stand-in for the thesis's real demonstration), completion {c:.3}.\n"
        ),
        (DemoSource::Path(p), _) => format!("Demonstration: {} (real video frames).\n", p.display()),
        (DemoSource::Thesis, _) => match thesis_demo(s.task, s.shift) {
            Some((rel, learner)) => format!(
                "Demonstration: the thesis's real recording `thesis-demos/{rel}` (§4.3.2); the learner's world is under shift {learner} of the {} scene.\n",
                s.scene
            ),
            None => String::new(),
        },
        _ => String::new(),
    });
    let foreign_i3d = s.methods.iter().any(|m| match m {
        SimMethod::O2a(t) | SimMethod::BaselineR(t) => {
            t.iter().all(|t| t.arch() == o2a_experiment::Arch::I3d)
                && exp.extractor.as_ref().map(|x| x.arch) != Some(o2a_experiment::Arch::I3d)
        }
        _ => false,
    });
    if let Some(x) = &exp.extractor {
        let role = if foreign_i3d {
            "C3D taps (Baseline-R and any O2A pool5/fc6)"
        } else {
            "O2A extractor"
        };
        t.push_str(&format!("{role}: {}.\n", x.describe()));
    }
    if foreign_i3d {
        t.push_str(&format!(
            "I3D methods (mixed_4f, mixed_5c, logits): {}.\n",
            o2a_experiment::ExtractorSpec::kinetics_i3d(exp.extractor.as_ref()).describe()
        ));
    }
    t.push_str("\n| method | task completion (Fig 4.7: best episode of each top run) | kept actor without noise | Pearson r(reward, oracle) | thesis Pearson (Table 4.5, NN:UCF101) |\n|---|---|---|---|---|\n");
    for m in sums {
        let thesis = o2a_experiment::thesis::pearson_reference(s.task, s.shift, &m.method)
            .map(|(a, b)| format!("{a:.4} ± {b:.4}"))
            .unwrap_or_else(|| "—".into());
        t.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            m.method,
            pm(m.completion),
            pm(m.policy_completion),
            pm(m.pearson),
            thesis
        ));
    }
    t
}
