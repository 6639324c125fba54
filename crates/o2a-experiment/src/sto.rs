//! The `sto:` section (`kind: sto`): the real-robot experiment of thesis
//! §4.4 in simulation. One task of Table 4.1 (push, hammer, sweep, strike)
//! under one domain shift, one demonstration, and per reward method `runs`
//! Stochastic Trajectory Optimisation runs (§4.4.1) of a joint-space control
//! sequence on the UR5-like arm, with the cost C = r² of Eq 4.10.

use crate::*;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::task::{RobotTask, Shift};

/// `sto:` as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSto {
    /// push, hammer, sweep or strike.
    pub task: Option<String>,
    /// I, V, Obj, ObjV, BG, M for push and hammer; I, V, M for sweep and strike.
    pub shift: Option<String>,
    /// `thesis` (default: the real demonstration chosen for the task and
    /// shift in `thesis-real-robot-demos/`, see experiments/README.md),
    /// `simulator` (the scripted demonstrator in the demonstration domain),
    /// or a frame folder or video of one demonstration.
    pub demo: Option<String>,
    /// STO runs per method (§4.4.3: "Each experiment is run twice").
    pub runs: Option<usize>,
    /// Iterations after the initial execution.
    pub iterations: Option<usize>,
    /// Noisy candidates per iteration (§4.4.1: 8).
    pub candidates: Option<usize>,
    /// Std of the zero-mean Gaussian noise added to every waypoint's joint
    /// angles (rad); "set as a hyperparameter for each task" (§4.4.1).
    pub noise_std: Option<f64>,
    /// Stop once this many iterations in a row found no lower cost.
    pub patience: Option<usize>,
    /// Joint-space waypoints of the control sequence (T in §4.4.1).
    pub waypoints: Option<usize>,
    /// Control steps per execution (each rendered as one frame).
    pub steps: Option<usize>,
    /// Frame side the executions are rendered at (square).
    pub render_size: Option<usize>,
    /// Where the initial candidate aims, relative to the scripted solution
    /// (metres on the table, x then y): the thesis's "near solution path".
    pub init_offset: Option<[f64; 2]>,
    /// Units (method × run) run at once.
    pub threads: Option<usize>,
    /// Reward methods, named as in `sim.methods`.
    pub methods: Option<Vec<String>>,
    /// Baseline-1's frame network (as `sim.frame_cnn`).
    pub frame_cnn: Option<RawFrameCnn>,
}

/// Where an STO experiment's demonstration comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum RobotDemo {
    /// The real demonstration of the task and shift in
    /// `thesis-real-robot-demos/` on the data search path.
    Thesis,
    /// The scripted demonstrator in the demonstration domain.
    Simulator,
    /// A frame folder or video file.
    Path(PathBuf),
}

/// The resolved `sto:` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StoSpec {
    pub task: RobotTask,
    pub shift: Shift,
    pub demo: RobotDemo,
    pub runs: usize,
    pub iterations: usize,
    pub candidates: usize,
    pub noise_std: f64,
    pub patience: usize,
    pub waypoints: usize,
    pub steps: usize,
    pub render_size: usize,
    pub init_offset: [f64; 2],
    pub threads: usize,
    pub methods: Vec<SimMethod>,
    pub frame_cnn: FrameCnnSpec,
}

/// The per-task noise of §4.4.1 (rad on every waypoint joint angle): the
/// thesis gives no values, so these were set here, from a first look at how
/// far one noisy step moves the tool (about 2-5 cm at the arm's reach);
/// strike and hammer tolerate coarser steps than the contact-rich push and
/// sweep.
pub fn default_noise_std(task: RobotTask) -> f64 {
    match task {
        RobotTask::Push | RobotTask::Sweep => 0.04,
        RobotTask::Hammer | RobotTask::Strike => 0.06,
    }
}

pub(super) fn resolve_sto(
    r: &Resolver<'_>,
    x: RawSto,
    extractor_arch: Option<Arch>,
) -> Result<StoSpec, ConfigError> {
    let task_name = x.task.ok_or_else(|| {
        r.missing(
            "sto.task",
            "set `sto.task` to push, hammer, sweep or strike",
        )
    })?;
    let task = RobotTask::named(&task_name).ok_or_else(|| {
        let names: Vec<String> = RobotTask::ALL
            .iter()
            .map(|t| t.name().to_string())
            .collect();
        r.invalid(
            "sto.task",
            format!(
                "unknown task '{task_name}'{}",
                suggestion(&task_name, &names)
            ),
        )
    })?;
    let shift_name = x.shift.unwrap_or_else(|| "I".into());
    let allowed: Vec<String> = task.shifts().iter().map(|s| s.name().to_string()).collect();
    let shift = Shift::named(&shift_name)
        .filter(|s| task.shifts().contains(s))
        .ok_or_else(|| {
            r.invalid(
                "sto.shift",
                format!(
                    "'{shift_name}' is not a shift of the {task} task; §4.4 runs {}{}",
                    allowed.join(", "),
                    suggestion(&shift_name, &allowed)
                ),
            )
        })?;
    let demo = match x.demo.as_deref() {
        None | Some("thesis") => RobotDemo::Thesis,
        Some("simulator") => RobotDemo::Simulator,
        Some(p) => RobotDemo::Path(r.path("sto.demo", p)),
    };
    let method_strs = x.methods.unwrap_or_else(|| {
        ["o2a_mixed_5c", "baseline_r"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    });
    let methods = resolve_methods(r, "sto.methods", &method_strs, extractor_arch)?;
    let noise_std = x.noise_std.unwrap_or(default_noise_std(task));
    if !(noise_std.is_finite() && noise_std > 0.0 && noise_std <= 1.0) {
        return Err(r.invalid(
            "sto.noise_std",
            format!("{noise_std} must be a number in (0, 1] (radians)"),
        ));
    }
    let init_offset = x
        .init_offset
        .unwrap_or(o2a_envs::robot::default_init_offset(task));
    if init_offset
        .iter()
        .any(|v| !(v.is_finite() && v.abs() <= 0.3))
    {
        return Err(r.invalid(
            "sto.init_offset",
            format!("{init_offset:?}: give metres within ±0.3, e.g. [0.0, 0.06]"),
        ));
    }
    let steps = r.range("sto.steps", x.steps.unwrap_or(32), 4, 10_000)?;
    Ok(StoSpec {
        task,
        shift,
        demo,
        runs: r.range("sto.runs", x.runs.unwrap_or(2), 1, 10_000)?,
        iterations: r.range("sto.iterations", x.iterations.unwrap_or(10), 0, 100_000)?,
        candidates: r.range("sto.candidates", x.candidates.unwrap_or(8), 1, 1_000)?,
        noise_std,
        patience: r.range("sto.patience", x.patience.unwrap_or(4), 1, 100_000)?,
        waypoints: r.range("sto.waypoints", x.waypoints.unwrap_or(6), 2, steps)?,
        steps,
        render_size: r.range("sto.render_size", x.render_size.unwrap_or(112), 16, 512)?,
        init_offset,
        threads: r.range("sto.threads", x.threads.unwrap_or(1), 1, 256)?,
        methods,
        frame_cnn: resolve_frame_cnn(r, x.frame_cnn.unwrap_or_default(), "sto.frame_cnn")?,
    })
}
