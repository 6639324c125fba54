//! `kind: leaderboard` — one protocol that scores any extractor's action
//! vector as a reward, so networks can be compared before hours of DDPG
//! (the thesis's §2.6 asks for standard metrics and protocols).
//!
//! *Reward landscape* (Figs 4.18–4.19 generalised): for each task × shift,
//! the scripted demonstrator attempts `extents` of the task in the learning
//! domain (`sim::domains`), `trials_per_extent` times with its own noise
//! seed; each trial has its physics completion (Table 4.1). Each
//! demonstration of the cell (the simulator's, recorded in the
//! demonstration domain, and the real thesis demonstrations of the task)
//! scores every trial with r = −‖x_D − x_R‖₂ (Eq 4.1); Pearson, Spearman and
//! pairwise ranking accuracy of r against completion, with percentile
//! bootstrap intervals, are the cell's scores. An extractor's score is its
//! mean Spearman over the cells, with a bootstrap interval that redraws the
//! trials of every cell (the same draws for every extractor).
//!
//! *Clustering*: K-means ARI (Table 3.5's settings, `analysis:`) and the mean cosine
//! similarity within and between classes (Eq 3.4) on the real thesis
//! demonstrations (reach vs push) and on SynthLMD.
//!
//! Trials are recorded once and cached by content hash ([`ClipCache`]).
//! Each task × shift and each clustering set is a checkpointed unit, so a
//! killed run resumes where it stopped; wall-clock costs go to `costs.csv`,
//! apart from the metrics, which are the same bits on every run.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use candle_core::{Device, Tensor};
use ndarray::Array2;
use o2a_analysis::class_cosine_similarity;
use o2a_analysis::stats::{mean_std, pearson, ranking_accuracy, spearman};
use o2a_core::results::{Inputs, Opened, RunDir};
use o2a_data::Clip;
use o2a_envs::demo::DemoStyle;
use o2a_envs::{Shift, Task};
use o2a_experiment::Experiment;
use o2a_experiment::{
    ClusterSet, EntryNet, LeaderboardDemo, LeaderboardEntry, LeaderboardSpec, Tap, WeightsSpec,
};
use o2a_learners::reward::ClipEncoder;
use o2a_model::frames::HogConfig;
use o2a_model::onnx::OnnxNet;
use o2a_model::{ActionNet, Preprocess, clip_to_tensor};
use serde::{Deserialize, Serialize};

use crate::clip_cache::{ClipCache, Recording};
use crate::{Progress, RunError, RunOutcome};

mod tables;
use tables::{costs_csv, landscape_csv, metric_rows, table};

/// Confidence level of every interval.
const LEVEL: f64 = 0.95;
/// The three scores of a cell, by metric name.
const STATS: [(&str, fn(&[f64], &[f64]) -> Option<f64>); 3] = [
    ("spearman", spearman),
    ("pearson", pearson),
    ("ranking_accuracy", ranking_accuracy),
];

/// An entry's network, loaded.
enum Loaded {
    /// A 3D CNN: one forward pass gives the taps of every layer.
    Action {
        net: ActionNet,
        pre: Preprocess,
        layers: Vec<Vec<Tap>>,
    },
    One(Box<dyn ClipEncoder>),
}

impl Loaded {
    fn load(entry: &LeaderboardEntry, device: &Device) -> Result<Loaded, RunError> {
        Ok(match &entry.net {
            EntryNet::ActionNet(x) => {
                let (net, pre) = o2a_model::extractor::build(x, None, device)?;
                Loaded::Action {
                    net,
                    pre,
                    layers: x.layers.clone(),
                }
            }
            EntryNet::FrameCnn(f) => Loaded::One(Box::new(crate::sim::frame_cnn(f, device)?)),
            EntryNet::Hog => Loaded::One(Box::new(HogConfig::default())),
            EntryNet::Onnx(o) => Loaded::One(Box::new(OnnxNet::load(o)?)),
        })
    }

    /// One vector per row of the entry.
    fn encode(&self, clip: &Clip, device: &Device) -> Result<Vec<Vec<f32>>, RunError> {
        match self {
            Loaded::Action { net, pre, layers } => {
                let x = clip_to_tensor(clip, pre, device)?.unsqueeze(0)?;
                let mut taps: Vec<Tap> = layers.iter().flatten().copied().collect();
                taps.sort();
                taps.dedup();
                let outs = net.forward_taps(&x, &taps)?;
                layers
                    .iter()
                    .map(|l| {
                        let parts: Vec<Tensor> =
                            l.iter().filter_map(|t| outs.get(t).cloned()).collect();
                        Ok(Tensor::cat(&parts, 1)?.flatten_all()?.to_vec1::<f32>()?)
                    })
                    .collect()
            }
            Loaded::One(e) => Ok(vec![e.encode(&clip.frames)?]),
        }
    }
}

/// A trial of a task × shift group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct TrialInfo {
    extent: f64,
    noise_seed: u64,
    completion: f64,
}

/// A demonstration's rewards for every trial, per leaderboard row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct DemoRewards {
    name: String,
    /// The demonstration's own completion (the simulator's).
    completion: Option<f64>,
    rewards: Vec<Vec<f64>>,
}

/// One finished task × shift unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Group {
    task: Task,
    shift: Shift,
    trials: Vec<TrialInfo>,
    demos: Vec<DemoRewards>,
    /// Seconds spent encoding, per entry, and the clips encoded.
    seconds: Vec<f64>,
    clips: usize,
}

/// One finished clustering unit: per row (ARI mean, ARI std, intra, inter).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Clustering {
    set: ClusterSet,
    videos: usize,
    scores: Vec<[f64; 4]>,
}

/// `(entry index, row name, taps)` of every leaderboard row, in order.
fn rows(l: &LeaderboardSpec) -> Vec<(usize, String)> {
    l.extractors
        .iter()
        .enumerate()
        .flat_map(|(i, e)| e.rows().into_iter().map(move |(n, _)| (i, n)))
        .collect()
}

fn results_root(dir: &Path) -> PathBuf {
    dir.parent()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| dir.to_path_buf())
}

/// The noise seed of trial `k` at extent index `e`.
fn trial_seed(seed: u64, e: usize, k: usize) -> u64 {
    seed.wrapping_mul(1_000_003)
        .wrapping_add(1000 + 100 * e as u64 + k as u64)
}

/// A stable seed per cell name (the bootstrap's).
fn name_seed(seed: u64, name: &str) -> u64 {
    let h = o2a_core::results::sha256_hex(name.as_bytes());
    seed ^ u64::from_str_radix(&h[..16], 16).unwrap_or(0)
}

/// The real demonstrations of each task: `thesis-demos/<task>/<demo>`.
fn thesis_demos(l: &LeaderboardSpec) -> Result<BTreeMap<Task, Vec<(String, PathBuf)>>, RunError> {
    let mut out = BTreeMap::new();
    let wanted = l.demos.contains(&LeaderboardDemo::Thesis)
        || l.clustering.contains(&ClusterSet::ThesisDemos);
    if !wanted {
        return Ok(out);
    }
    let root = o2a_data::find_data("thesis-demos")?;
    crate::datasets::verify_thesis_demos(&root)?;
    for v in o2a_data::list_labelled(&root, &[])? {
        if let Some(task) = Task::named(&v.class) {
            let name = v.id.rsplit('/').next().unwrap_or(&v.id).to_string();
            out.entry(task)
                .or_insert_with(Vec::new)
                .push((name, v.path));
        }
    }
    Ok(out)
}

/// sha256 of every weights or model file the entries read.
fn entry_checksums(l: &LeaderboardSpec) -> Result<BTreeMap<String, String>, RunError> {
    let mut specs: Vec<WeightsSpec> = Vec::new();
    for e in &l.extractors {
        match &e.net {
            EntryNet::ActionNet(x) => specs.push(x.weights.clone()),
            EntryNet::FrameCnn(f) => specs.push(f.weights.clone()),
            EntryNet::Hog => {}
            EntryNet::Onnx(o) => specs.push(WeightsSpec::File {
                path: o.path.clone(),
            }),
        }
    }
    crate::weights_checksums(&specs.iter().collect::<Vec<_>>())
}

fn check_finite(v: &[f32], what: &str, entry: &str) -> Result<(), RunError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(RunError::Input {
            path: PathBuf::from(what),
            message: format!("extractor '{entry}' produced a non-finite value at feature {i}"),
        }),
    }
}

fn distance(a: &[f32], b: &[f32]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = f64::from(*x) - f64::from(*y);
            d * d
        })
        .sum::<f64>()
        .sqrt()
}

/// Records (or reads) the group's trials and demonstrations and scores them
/// under every entry.
#[allow(clippy::too_many_arguments)]
fn run_group(
    exp: &Experiment,
    l: &LeaderboardSpec,
    task: Task,
    shift: Shift,
    real: &BTreeMap<Task, Vec<(String, PathBuf)>>,
    loaded: &[Loaded],
    cache: &ClipCache,
    device: &Device,
) -> Result<Group, RunError> {
    let (demo_world, learn_world) = crate::sim::domains(l.scene, task, shift, None);
    let steps = l.steps.unwrap_or(task.episode_len_steps());
    let mut trials = Vec::new();
    let mut clips = Vec::new();
    for (e, &extent) in l.extents.iter().enumerate() {
        for k in 0..l.trials_per_extent {
            let noise_seed = trial_seed(exp.seed, e, k);
            let style = DemoStyle {
                extent,
                torque_noise: l.torque_noise,
                seed: noise_seed,
                ..Default::default()
            };
            let (clip, completion, _) = cache.get(&Recording {
                world: &learn_world,
                style,
                steps,
                size: l.render_size,
            })?;
            trials.push(TrialInfo {
                extent,
                noise_seed,
                completion,
            });
            clips.push(clip);
        }
    }
    let mut demos: Vec<(String, Clip, Option<f64>)> = Vec::new();
    for d in &l.demos {
        match d {
            LeaderboardDemo::Simulator => {
                let (clip, c, _) = cache.get(&Recording {
                    world: &demo_world,
                    style: DemoStyle::default(),
                    steps,
                    size: l.render_size,
                })?;
                demos.push(("simulator".into(), clip, Some(c)));
            }
            LeaderboardDemo::Thesis => {
                for (name, path) in real.get(&task).into_iter().flatten() {
                    demos.push((name.clone(), o2a_data::read_frame_folder(path)?, None));
                }
            }
            LeaderboardDemo::Path(p) => {
                let name = p
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| p.display().to_string());
                demos.push((name, o2a_data::read_frame_folder(p)?, None));
            }
        }
    }
    let mut out: Vec<DemoRewards> = demos
        .iter()
        .map(|(name, _, c)| DemoRewards {
            name: name.clone(),
            completion: *c,
            rewards: Vec::new(),
        })
        .collect();
    let mut seconds = Vec::new();
    for (entry, net) in l.extractors.iter().zip(loaded) {
        let t0 = Instant::now();
        let mut tv = Vec::with_capacity(clips.len());
        for c in &clips {
            let v = net.encode(c, device)?;
            for r in &v {
                check_finite(r, "trial clip", &entry.name)?;
            }
            tv.push(v);
        }
        for (d, (name, clip, _)) in demos.iter().enumerate() {
            let dv = net.encode(clip, device)?;
            for (row, x_d) in dv.iter().enumerate() {
                check_finite(x_d, name, &entry.name)?;
                out[d]
                    .rewards
                    .push(tv.iter().map(|t| -distance(x_d, &t[row])).collect());
            }
        }
        seconds.push(t0.elapsed().as_secs_f64());
    }
    Ok(Group {
        task,
        shift,
        trials,
        demos: out,
        seconds,
        clips: clips.len() + demos.len(),
    })
}

/// The labelled videos of a clustering set and its class names.
fn cluster_videos(
    set: ClusterSet,
    progress: &dyn Progress,
) -> Result<Vec<o2a_data::dataset::LabelledVideo>, RunError> {
    let root = match set {
        ClusterSet::ThesisDemos => o2a_data::find_data("thesis-demos")?,
        ClusterSet::SynthLmd => crate::datasets::ensure_synth_lmd(progress)?,
    };
    let classes: Vec<String> = match set {
        ClusterSet::ThesisDemos => vec!["reach".into(), "push".into()],
        ClusterSet::SynthLmd => vec![],
    };
    Ok(o2a_data::list_labelled(&root, &classes)?)
}

fn run_clustering(
    exp: &Experiment,
    l: &LeaderboardSpec,
    set: ClusterSet,
    videos: &[o2a_data::dataset::LabelledVideo],
    loaded: &[Loaded],
    device: &Device,
) -> Result<Clustering, RunError> {
    let labels: Vec<usize> = videos.iter().map(|v| v.label).collect();
    let k = {
        let mut l = labels.clone();
        l.sort();
        l.dedup();
        l.len()
    };
    let clips = videos
        .iter()
        .map(|v| o2a_data::read_frame_folder(&v.path))
        .collect::<Result<Vec<_>, _>>()?;
    let mut scores = Vec::new();
    for (entry, net) in l.extractors.iter().zip(loaded) {
        let mut per_row: Vec<Vec<Vec<f32>>> = Vec::new();
        for (v, c) in videos.iter().zip(&clips) {
            let vs = net.encode(c, device)?;
            for (row, x) in vs.into_iter().enumerate() {
                check_finite(&x, &v.id, &entry.name)?;
                if per_row.len() <= row {
                    per_row.push(Vec::new());
                }
                per_row[row].push(x);
            }
        }
        for m in per_row {
            let dim = m[0].len();
            let a = Array2::from_shape_fn((m.len(), dim), |(i, j)| f64::from(m[i][j]));
            let aris: Vec<f64> =
                crate::analysis::ari_over_seeds(&exp.analysis, exp.seed, a.view(), &labels, k)?
                    .into_iter()
                    .map(|(_, ari, _)| ari)
                    .collect();
            let (ari, ari_std) = mean_std(&aris);
            let sim = class_cosine_similarity(a.view(), &labels, k);
            let (mut intra, mut inter) = (Vec::new(), Vec::new());
            for i in 0..k {
                for j in 0..k {
                    let v = sim[[i, j]];
                    if v.is_finite() {
                        if i == j { intra.push(v) } else { inter.push(v) }
                    }
                }
            }
            scores.push([ari, ari_std, mean_std(&intra).0, mean_std(&inter).0]);
        }
    }
    Ok(Clustering {
        set,
        videos: videos.len(),
        scores,
    })
}

/// A unit's saved result, or `None` when it has not finished.
fn load_unit<T: for<'de> Deserialize<'de>>(rd: &RunDir, unit: &str) -> Result<Option<T>, RunError> {
    match rd.load_checkpoint(unit)? {
        None => Ok(None),
        Some(bytes) => serde_json::from_slice(&bytes)
            .map(Some)
            .map_err(|e| RunError::Input {
                path: rd.checkpoint_path(unit),
                message: format!("corrupt unit result ({e}); delete it to rerun the unit"),
            }),
    }
}

fn save_unit<T: Serialize>(rd: &RunDir, unit: &str, v: &T) -> Result<(), RunError> {
    let bytes = serde_json::to_vec(v).map_err(|e| RunError::Input {
        path: rd.checkpoint_path(unit),
        message: e.to_string(),
    })?;
    Ok(rd.save_checkpoint(unit, &bytes)?)
}

pub fn run(
    exp: &Experiment,
    l: &LeaderboardSpec,
    dir: &Path,
    progress: &dyn Progress,
) -> Result<RunOutcome, RunError> {
    let (mut rd, opened) = crate::open_run(exp, dir)?;
    // A resumed run must see the weights and data it started with.
    rd.check_and_record(Inputs::Weights, entry_checksums(l)?)?;
    let real = thesis_demos(l)?;
    let mut cluster_sets = Vec::new();
    let mut data_sums = BTreeMap::new();
    for (task, demos) in &real {
        for (name, path) in demos {
            data_sums.insert(
                format!("thesis-demos/{}/{name}", task.name()),
                o2a_data::dataset::video_sha256(path)?,
            );
        }
    }
    for &set in &l.clustering {
        let videos = cluster_videos(set, progress)?;
        for v in &videos {
            data_sums.insert(
                format!("{}/{}", set.name(), v.id),
                o2a_data::dataset::video_sha256(&v.path)?,
            );
        }
        cluster_sets.push((set, videos));
    }
    rd.check_and_record(Inputs::Dataset, data_sums)?;
    rd.write_meta()?;

    let device = Device::Cpu;
    let loaded = l
        .extractors
        .iter()
        .map(|e| Loaded::load(e, &device))
        .collect::<Result<Vec<_>, _>>()?;
    let cache = ClipCache::for_results(&results_root(dir));
    tracing::info!(cache = %cache.dir().display(), "clip cache");

    let n_groups = l.tasks.len() * l.shifts.len();
    progress.start(
        "leaderboard: task x shift",
        (n_groups + cluster_sets.len()) as u64,
    );
    let mut groups = Vec::new();
    for &task in &l.tasks {
        for &shift in &l.shifts {
            let unit = format!("group__{}__{}.json", task.name(), shift.name());
            let g = match load_unit::<Group>(&rd, &unit)? {
                Some(g) => g,
                None => {
                    let g = run_group(exp, l, task, shift, &real, &loaded, &cache, &device)?;
                    save_unit(&rd, &unit, &g)?;
                    g
                }
            };
            groups.push(g);
            progress.inc();
        }
    }
    let mut clusterings = Vec::new();
    for (set, videos) in &cluster_sets {
        let unit = format!("cluster__{}.json", set.name());
        let c = match load_unit::<Clustering>(&rd, &unit)? {
            Some(c) => c,
            None => {
                let c = run_clustering(exp, l, *set, videos, &loaded, &device)?;
                save_unit(&rd, &unit, &c)?;
                c
            }
        };
        clusterings.push(c);
        progress.inc();
    }
    progress.finish();

    let metrics = metric_rows(exp, l, &groups, &clusterings);
    rd.write_file("landscape.csv", landscape_csv(l, &groups).as_bytes())?;
    rd.write_file("costs.csv", costs_csv(l, &groups).as_bytes())?;
    let table_md = table(exp, l, &metrics);
    rd.write_file("table.md", table_md.as_bytes())?;
    rd.finish(&metrics)?;
    Ok(RunOutcome {
        dir: dir.to_path_buf(),
        resumed: opened == Opened::Resumed,
        table_md,
    })
}
