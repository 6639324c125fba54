//! The `leaderboard:` section (`kind: leaderboard`): one protocol that scores
//! any extractor's action vector as a reward (issue 17, after the thesis's
//! call in §2.6 for standard metrics and protocols). Its grid is tasks ×
//! shifts × demonstrations; in each cell scripted trials of graded extent
//! are scored against the demonstration and compared with their physics
//! completion (Table 4.1), as Figs 4.18–4.19 do for one cell.

use crate::*;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::task::{Shift, Task};

/// `leaderboard:` as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLeaderboard {
    /// `full` (default) or `quick`: the `quick:` grid replaces the fields it
    /// sets, and the run's name gains `_quick`.
    pub profile: Option<LeaderboardProfile>,
    pub tasks: Option<Vec<String>>,
    pub shifts: Option<Vec<String>>,
    /// `simulator` (the scripted demonstrator in the demonstration domain),
    /// `thesis` (every real demonstration of the task in
    /// `thesis-demos/<task>/`), or a frame folder of one demonstration.
    pub demos: Option<Vec<String>>,
    pub extents: Option<Vec<f64>>,
    /// Trials per extent, each with its own noise seed.
    pub trials_per_extent: Option<usize>,
    /// `thesis_demos` (the 9 real demonstrations, reach vs push) and/or
    /// `synth_lmd` (the generated stand-in for LMD).
    pub clustering: Option<Vec<ClusterSet>>,
    /// The grid of `profile: quick`: any of the fields above, and
    /// `extractors`, the names of the extractors it keeps.
    pub quick: Option<RawLeaderboardGrid>,
    /// Std of the torque noise of the scripted trials (`o2a-envs`'s
    /// `DemoStyle::torque_noise`, in units of the control range / 1.7).
    pub torque_noise: Option<f64>,
    /// Frame side the trials are rendered at (square).
    pub render_size: Option<usize>,
    /// `thesis` (default: the thesis's own scene) or `wide`.
    pub scene: Option<String>,
    /// Steps per trial; absent = the task's (Table 4.4's episode length).
    pub steps: Option<usize>,
    /// Bootstrap resamples for every confidence interval.
    pub bootstrap: Option<usize>,
    pub extractors: Option<Vec<RawLeaderboardEntry>>,
}

/// The fields a profile may change (as in [`RawLeaderboard`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLeaderboardGrid {
    pub tasks: Option<Vec<String>>,
    pub shifts: Option<Vec<String>>,
    pub demos: Option<Vec<String>>,
    pub extents: Option<Vec<f64>>,
    pub trials_per_extent: Option<usize>,
    pub clustering: Option<Vec<ClusterSet>>,
    /// Names of the extractors this profile keeps (default: all).
    pub extractors: Option<Vec<String>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LeaderboardProfile {
    #[default]
    Full,
    Quick,
}

/// A labelled set the clustering columns are computed on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClusterSet {
    ThesisDemos,
    SynthLmd,
}

impl ClusterSet {
    pub fn name(self) -> &'static str {
        match self {
            ClusterSet::ThesisDemos => "thesis_demos",
            ClusterSet::SynthLmd => "synth_lmd",
        }
    }
}

/// One extractor of the leaderboard: a name and exactly one network.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLeaderboardEntry {
    pub name: Option<String>,
    /// A C3D (`extractor:` fields; every entry of `layers` is its own row).
    pub c3d: Option<RawExtractor>,
    /// An I3D (`extractor:` fields; default the installed Kinetics-400 weights).
    pub i3d: Option<RawExtractor>,
    /// A frame CNN averaged over the clip (Baseline-1's `sim.frame_cnn` fields).
    pub frame_cnn: Option<RawFrameCnn>,
    /// HOG averaged over the clip (Baseline-2); write `hog: {}`.
    pub hog: Option<RawHog>,
    /// Any ONNX model.
    pub onnx: Option<RawOnnx>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawHog {}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOnnx {
    pub path: Option<String>,
    pub input: Option<RawOnnxInput>,
    /// The output (tensor name) whose values are the vector; default the
    /// model's first output.
    pub output: Option<String>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOnnxInput {
    /// Frames sampled uniformly over the clip (the model's time axis, or the
    /// frames a frame model's outputs are averaged over).
    pub frames: Option<usize>,
    /// Frame side after the bilinear resize.
    pub size: Option<usize>,
    pub layout: Option<OnnxLayout>,
    /// Pixel 0 maps to `range[0]` and 255 to `range[1]` (default [0, 1]).
    pub range: Option<[f32; 2]>,
    /// Per-channel mean and std subtracted and divided after the range map.
    pub mean: Option<[f32; 3]>,
    pub std: Option<[f32; 3]>,
}

/// The network of a leaderboard entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EntryNet {
    /// C3D or I3D; one row per entry of `layers`.
    ActionNet(ExtractorSpec),
    FrameCnn(FrameCnnSpec),
    Hog,
    Onnx(OnnxSpec),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LeaderboardEntry {
    pub name: String,
    pub net: EntryNet,
}

impl LeaderboardEntry {
    /// The leaderboard's rows of this entry: `name` for one vector,
    /// `name/tap` for each layer of a multi-layer action network.
    pub fn rows(&self) -> Vec<(String, Option<Vec<Tap>>)> {
        match &self.net {
            EntryNet::ActionNet(x) if x.layers.len() > 1 => x
                .layers
                .iter()
                .map(|l| (format!("{}/{}", self.name, layer_name(l)), Some(l.clone())))
                .collect(),
            EntryNet::ActionNet(x) => vec![(self.name.clone(), Some(x.layers[0].clone()))],
            _ => vec![(self.name.clone(), None)],
        }
    }
}

/// A demonstration column of the grid.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LeaderboardDemo {
    Simulator,
    /// Every real demonstration of the task in `thesis-demos/<task>/`.
    Thesis,
    Path(PathBuf),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LeaderboardSpec {
    pub profile: LeaderboardProfile,
    pub tasks: Vec<Task>,
    pub shifts: Vec<Shift>,
    pub demos: Vec<LeaderboardDemo>,
    pub extents: Vec<f64>,
    pub trials_per_extent: usize,
    pub torque_noise: f64,
    pub render_size: usize,
    /// Absent in boards resolved before scenes existed: wide, their scene
    /// (written only when not wide, as `sim.scene`).
    #[serde(
        default = "crate::task::Scene::wide",
        skip_serializing_if = "crate::task::Scene::is_wide"
    )]
    pub scene: crate::task::Scene,
    pub steps: Option<usize>,
    pub bootstrap: usize,
    pub clustering: Vec<ClusterSet>,
    pub extractors: Vec<LeaderboardEntry>,
}

/// ImageNet's per-channel statistics are a common `mean`/`std`; the default
/// is none (0 and 1).
const NO_MEAN: [f32; 3] = [0.0; 3];
const UNIT_STD: [f32; 3] = [1.0; 3];

pub(super) fn resolve_leaderboard(
    r: &Resolver<'_>,
    x: RawLeaderboard,
) -> Result<LeaderboardSpec, ConfigError> {
    let profile = x.profile.unwrap_or_default();
    let mut g = RawLeaderboardGrid {
        tasks: x.tasks,
        shifts: x.shifts,
        demos: x.demos,
        extents: x.extents,
        trials_per_extent: x.trials_per_extent,
        clustering: x.clustering,
        extractors: None,
    };
    if profile == LeaderboardProfile::Quick {
        let q = x.quick.ok_or_else(|| {
            r.missing(
                "leaderboard.quick",
                "profile quick takes its grid from a `quick:` section (tasks, shifts, demos, extents, trials_per_extent, clustering, extractors)",
            )
        })?;
        g = RawLeaderboardGrid {
            tasks: q.tasks.or(g.tasks),
            shifts: q.shifts.or(g.shifts),
            demos: q.demos.or(g.demos),
            extents: q.extents.or(g.extents),
            trials_per_extent: q.trials_per_extent.or(g.trials_per_extent),
            clustering: q.clustering.or(g.clustering),
            extractors: q.extractors.or(g.extractors),
        };
    }
    let tasks = named_list(
        r,
        "leaderboard.tasks",
        g.tasks,
        Task::ALL.to_vec(),
        Task::named,
        |t| t.name(),
    )?;
    let shifts = named_list(
        r,
        "leaderboard.shifts",
        g.shifts,
        Shift::ALL.to_vec(),
        Shift::named,
        |s| s.name(),
    )?;
    let demos = g
        .demos
        .unwrap_or_else(|| vec!["simulator".into(), "thesis".into()])
        .iter()
        .map(|d| match d.as_str() {
            "simulator" => LeaderboardDemo::Simulator,
            "thesis" => LeaderboardDemo::Thesis,
            p => LeaderboardDemo::Path(r.path("leaderboard.demos", p)),
        })
        .collect::<Vec<_>>();
    if demos.is_empty() {
        return Err(r.invalid(
            "leaderboard.demos",
            "list at least one of simulator, thesis or a frame folder",
        ));
    }
    let extents = g
        .extents
        .unwrap_or_else(|| (1..=10).map(|i| i as f64 / 10.0).collect());
    if extents.len() < 2
        || extents
            .iter()
            .any(|v| !(v.is_finite() && (0.0..=1.0).contains(v)))
    {
        return Err(r.invalid(
            "leaderboard.extents",
            format!("{extents:?}: list at least two fractions in [0, 1]"),
        ));
    }
    let torque_noise = x.torque_noise.unwrap_or(0.1);
    if !(torque_noise.is_finite() && (0.0..=1.0).contains(&torque_noise)) {
        return Err(r.invalid(
            "leaderboard.torque_noise",
            format!("{torque_noise} must be in [0, 1]"),
        ));
    }
    let mut clustering = g
        .clustering
        .unwrap_or_else(|| vec![ClusterSet::ThesisDemos, ClusterSet::SynthLmd]);
    clustering.sort();
    clustering.dedup();
    let raw_entries = x.extractors.unwrap_or_default();
    if raw_entries.is_empty() {
        return Err(r.missing(
            "leaderboard.extractors",
            "list the extractors, e.g. `- {name: i3d, i3d: {layers: [mixed_5c]}}`",
        ));
    }
    let mut extractors = Vec::new();
    for (i, e) in raw_entries.into_iter().enumerate() {
        let entry = resolve_entry(r, e, &format!("leaderboard.extractors.{i}"))?;
        if extractors
            .iter()
            .any(|o: &LeaderboardEntry| o.name == entry.name)
        {
            return Err(r.invalid(
                &format!("leaderboard.extractors.{i}.name"),
                format!("'{}' names two extractors", entry.name),
            ));
        }
        extractors.push(entry);
    }
    if let Some(keep) = g.extractors {
        for (i, k) in keep.iter().enumerate() {
            if !extractors.iter().any(|e| &e.name == k) {
                let names: Vec<String> = extractors.iter().map(|e| e.name.clone()).collect();
                return Err(r.invalid(
                    &format!("leaderboard.quick.extractors.{i}"),
                    format!("no extractor is named '{k}'{}", suggestion(k, &names)),
                ));
            }
        }
        extractors.retain(|e| keep.contains(&e.name));
    }
    let scene = match x.scene.as_deref() {
        None => crate::task::Scene::default(),
        Some(name) => crate::task::Scene::named(name).ok_or_else(|| {
            r.invalid(
                "leaderboard.scene",
                format!("unknown scene '{name}'; use thesis (the thesis's own) or wide"),
            )
        })?,
    };
    Ok(LeaderboardSpec {
        profile,
        scene,
        tasks,
        shifts,
        demos,
        extents,
        trials_per_extent: r.range(
            "leaderboard.trials_per_extent",
            g.trials_per_extent.unwrap_or(3),
            1,
            100,
        )?,
        torque_noise,
        render_size: r.range(
            "leaderboard.render_size",
            x.render_size.unwrap_or(112),
            16,
            1024,
        )?,
        steps: x
            .steps
            .map(|s| r.range("leaderboard.steps", s, 2, 10_000))
            .transpose()?,
        bootstrap: r.range(
            "leaderboard.bootstrap",
            x.bootstrap.unwrap_or(1000),
            10,
            1_000_000,
        )?,
        clustering,
        extractors,
    })
}

/// A list of names parsed by `parse`, default `all`, without repeats.
fn named_list<T: PartialEq + Copy>(
    r: &Resolver<'_>,
    field: &str,
    given: Option<Vec<String>>,
    all: Vec<T>,
    parse: impl Fn(&str) -> Option<T>,
    name: impl Fn(&T) -> &'static str,
) -> Result<Vec<T>, ConfigError> {
    let Some(given) = given else { return Ok(all) };
    if given.is_empty() {
        return Err(r.invalid(field, "list at least one"));
    }
    let names: Vec<String> = all.iter().map(|t| name(t).to_string()).collect();
    let mut out = Vec::new();
    for (i, s) in given.iter().enumerate() {
        let v = parse(s).ok_or_else(|| {
            r.invalid(
                &format!("{field}.{i}"),
                format!("unknown name '{s}'{}", suggestion(s, &names)),
            )
        })?;
        if out.contains(&v) {
            return Err(r.invalid(&format!("{field}.{i}"), format!("'{s}' is listed twice")));
        }
        out.push(v);
    }
    Ok(out)
}

fn resolve_entry(
    r: &Resolver<'_>,
    e: RawLeaderboardEntry,
    at: &str,
) -> Result<LeaderboardEntry, ConfigError> {
    let set = [
        e.c3d.is_some(),
        e.i3d.is_some(),
        e.frame_cnn.is_some(),
        e.hog.is_some(),
        e.onnx.is_some(),
    ];
    if set.iter().filter(|s| **s).count() != 1 {
        return Err(r.invalid(
            at,
            "give exactly one network: c3d, i3d, frame_cnn, hog or onnx",
        ));
    }
    let (default_name, net) = if let Some(mut x) = e.c3d {
        if x.arch.is_some_and(|a| a != Arch::C3d) {
            return Err(r.invalid(&format!("{at}.c3d.arch"), "remove it: the key c3d says it"));
        }
        x.arch = Some(Arch::C3d);
        (
            "c3d",
            EntryNet::ActionNet(resolve_extractor(r, x, &format!("{at}.c3d"))?),
        )
    } else if let Some(mut x) = e.i3d {
        if x.arch.is_some_and(|a| a != Arch::I3d) {
            return Err(r.invalid(&format!("{at}.i3d.arch"), "remove it: the key i3d says it"));
        }
        x.arch = Some(Arch::I3d);
        (
            "i3d",
            EntryNet::ActionNet(resolve_extractor(r, x, &format!("{at}.i3d"))?),
        )
    } else if let Some(f) = e.frame_cnn {
        (
            "frame_cnn",
            EntryNet::FrameCnn(resolve_frame_cnn(r, f, &format!("{at}.frame_cnn"))?),
        )
    } else if e.hog.is_some() {
        ("hog", EntryNet::Hog)
    } else {
        let o = e.onnx.unwrap_or_default();
        let at = format!("{at}.onnx");
        let path = o.path.ok_or_else(|| {
            r.missing(
                &format!("{at}.path"),
                "give the .onnx file (relative to this file)",
            )
        })?;
        let i = o.input.ok_or_else(|| {
            r.missing(
                &format!("{at}.input"),
                "describe the input: {frames: 16, size: 112, layout: ncthw, range: [0, 1]}",
            )
        })?;
        let layout = i.layout.ok_or_else(|| {
            r.missing(
                &format!("{at}.input.layout"),
                "ncthw or nthwc for a clip model, nchw or nhwc for a frame model",
            )
        })?;
        let range = i.range.unwrap_or([0.0, 1.0]);
        if range.iter().any(|v| !v.is_finite()) || range[0] == range[1] {
            return Err(r.invalid(
                &format!("{at}.input.range"),
                format!("{range:?}: two different finite numbers, e.g. [0, 1] or [-1, 1]"),
            ));
        }
        let std = i.std.unwrap_or(UNIT_STD);
        if std.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(r.invalid(&format!("{at}.input.std"), "positive finite numbers"));
        }
        let mean = i.mean.unwrap_or(NO_MEAN);
        if mean.iter().any(|v| !v.is_finite()) {
            return Err(r.invalid(&format!("{at}.input.mean"), "finite numbers"));
        }
        (
            "onnx",
            EntryNet::Onnx(OnnxSpec {
                path: r.path(&format!("{at}.path"), &path),
                input: OnnxInput {
                    frames: r.range(
                        &format!("{at}.input.frames"),
                        i.frames.unwrap_or(16),
                        1,
                        512,
                    )?,
                    size: r.range(&format!("{at}.input.size"), i.size.unwrap_or(112), 8, 1024)?,
                    layout,
                    range,
                    mean,
                    std,
                },
                output: o.output,
            }),
        )
    };
    let name = e.name.unwrap_or_else(|| default_name.to_string());
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
    {
        return Err(r.invalid(
            &format!("{at}.name"),
            format!("'{name}': use letters, digits, '_', '-', '.' (it names result rows)"),
        ));
    }
    Ok(LeaderboardEntry { name, net })
}
