//! `kind: analysis` experiments: action vectors from labelled videos (or a
//! given `.npy`), then K-means ARI (Tables 3.6, 3.7) and class cosine
//! similarity (Table 3.8).

use std::path::{Path, PathBuf};

use candle_core::{Device, Tensor};
use ndarray::{Array2, Axis};

use o2a_analysis::anova::{anova_f, top_features};
use o2a_analysis::{KMeans, Keep, Pca, adjusted_rand_index, class_cosine_similarity, mean_std};
use o2a_core::results::{Inputs, MetricRow, Opened, RunDir};
use o2a_experiment::{DataSource, Experiment, Metric, Tap, WeightsSpec, layer_name};
use o2a_model::c3d::C3dConfig;
use o2a_model::{ActionNet, Preprocess, clip_to_tensor};

use crate::{Progress, RunError, RunOutcome, npy};
use o2a_experiment::thesis;

/// Vectors ready for analysis: one matrix per layer (or concatenation).
pub struct Vectors {
    pub layers: Vec<(String, Array2<f64>)>,
    pub labels: Vec<usize>,
    pub classes: Vec<String>,
    /// Item ids in row order (`class/video`).
    pub ids: Vec<String>,
    /// Whether the extractor had random weights (Baseline-R).
    pub random_weights: bool,
    /// Human-readable description of the data, for the table.
    pub data_note: String,
}

pub fn c3d_config(exp: &Experiment) -> Option<C3dConfig> {
    exp.extractor.as_ref().map(o2a_model::extractor::c3d_config)
}

/// The preprocessing of an experiment's extractor (Fig 3.5): `extractor.mean`
/// and `extractor.scale`, else the normalisation its weights file records.
pub fn preprocess(exp: &Experiment, cfg: &C3dConfig) -> Result<Preprocess, RunError> {
    let x = exp.extractor.as_ref();
    let file = x.and_then(|x| match &x.weights {
        WeightsSpec::File { path } => Some(path.as_path()),
        WeightsSpec::Random { .. } => None,
    });
    Ok(o2a_model::weights::preprocess_for(
        file,
        cfg,
        x.and_then(|x| x.mean),
        x.and_then(|x| x.scale),
    )?)
}

/// Builds the extractor an experiment names, with its preprocessing and
/// whether its weights are random (Baseline-R).
pub fn build_extractor(
    exp: &Experiment,
    device: &Device,
) -> Result<(ActionNet, Preprocess, bool), RunError> {
    let Some(x) = exp.extractor.as_ref() else {
        return Err(RunError::Input {
            path: exp.source_file.clone(),
            message: "the experiment has no extractor section".into(),
        });
    };
    let (net, pre) = o2a_model::extractor::build(x, None, device)?;
    Ok((net, pre, matches!(x.weights, WeightsSpec::Random { .. })))
}

/// The checkpoint unit of one video's vector under one set of weights.
fn unit_name(weights: &WeightsSpec, id: &str) -> String {
    let tag = match weights {
        WeightsSpec::Random { seed } => format!("random{seed}"),
        WeightsSpec::File { path } => path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
    };
    format!("vec__{tag}__{}.f32", id.replace(['/', '\\'], "__"))
}

/// The action vectors of `exp`'s data; `set` says which of the run's
/// datasets it is, so that each is checked against its own record.
fn extract(
    exp: &Experiment,
    set: Inputs,
    run: &mut RunDir,
    progress: &dyn Progress,
) -> Result<Vectors, RunError> {
    let root = match (&exp.data.path, exp.data.source) {
        (Some(p), _) => p.clone(),
        (None, DataSource::SynthLmd) => crate::datasets::ensure_synth_lmd(progress)?,
        (None, DataSource::GenericActions) => crate::datasets::ensure_generic_actions(progress)?,
        (None, DataSource::NarrowManipulation) => crate::datasets::ensure_narrow(progress)?,
        (None, _) => o2a_data::find_data("thesis-demos")?,
    };
    // Verify a manifested dataset before reading it.
    if exp.data.source == DataSource::ThesisDemos {
        crate::datasets::verify_thesis_demos(&root)?;
    }
    let videos = o2a_data::list_labelled(&root, &exp.data.classes)?;
    let classes: Vec<String> = {
        let mut c: Vec<(usize, String)> =
            videos.iter().map(|v| (v.label, v.class.clone())).collect();
        c.dedup();
        c.into_iter().map(|(_, n)| n).collect()
    };
    let mut checksums = std::collections::BTreeMap::new();
    for v in &videos {
        checksums.insert(v.id.clone(), o2a_data::dataset::video_sha256(&v.path)?);
    }
    // A resumed run must see the data and weights it started with: its saved
    // vectors came from them.
    run.check_and_record(set, checksums)?;
    let spec = exp.extractor.as_ref().ok_or_else(|| RunError::Input {
        path: exp.source_file.clone(),
        message: "missing extractor".into(),
    })?;
    run.check_and_record(Inputs::Weights, crate::weights_checksums(&[&spec.weights])?)?;
    run.write_meta()?;
    let device = Device::Cpu;
    let (net, pre, random_weights) = build_extractor(exp, &device)?;
    let mut taps: Vec<Tap> = spec.layers.iter().flatten().copied().collect();
    taps.sort();
    taps.dedup();
    let widths: Vec<usize> = taps
        .iter()
        .map(|t| {
            net.tap_len(*t).ok_or_else(|| RunError::Input {
                path: exp.source_file.clone(),
                message: format!("extractor.layers: {:?} has no tap {}", net.arch(), t.name()),
            })
        })
        .collect::<Result<_, _>>()?;
    let total: usize = widths.iter().sum();

    progress.start("extracting action vectors", videos.len() as u64);
    let mut rows: Vec<Vec<f32>> = Vec::with_capacity(videos.len());
    for v in &videos {
        let unit = unit_name(&spec.weights, &v.id);
        let row = match run.load_checkpoint(&unit)? {
            Some(bytes) if bytes.len() == total * 4 => bytes
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect(),
            Some(_) => {
                return Err(RunError::Results(
                    o2a_core::results::ResultsError::Corrupt {
                        path: run.checkpoint_path(&unit),
                        message: format!("expected {total} floats"),
                    },
                ));
            }
            None => {
                let clip = o2a_data::read_frame_folder(&v.path)?;
                let x = clip_to_tensor(&clip, &pre, &device)?.unsqueeze(0)?;
                let outs = net.forward_taps(&x, &taps)?;
                let parts: Vec<Tensor> = taps.iter().filter_map(|t| outs.get(t).cloned()).collect();
                let row = Tensor::cat(&parts, 1)?.flatten_all()?.to_vec1::<f32>()?;
                if let Some(i) = row.iter().position(|x| !x.is_finite()) {
                    return Err(RunError::Input {
                        path: v.path.clone(),
                        message: format!(
                            "the extractor produced a non-finite value at feature {i}"
                        ),
                    });
                }
                let bytes: Vec<u8> = row.iter().flat_map(|f| f.to_le_bytes()).collect();
                run.save_checkpoint(&unit, &bytes)?;
                tracing::debug!(video = %v.id, frames = clip.len(), "extracted");
                row
            }
        };
        rows.push(row);
        progress.inc();
    }
    progress.finish();

    let offset = |tap: Tap| -> (usize, usize) {
        let i = taps.iter().position(|t| *t == tap).unwrap_or(0);
        (widths[..i].iter().sum(), widths[i])
    };
    let mut layers = Vec::new();
    for spec_layer in &spec.layers {
        let width: usize = spec_layer.iter().map(|t| offset(*t).1).sum();
        let mut m = Array2::<f64>::zeros((rows.len(), width));
        for (r, row) in rows.iter().enumerate() {
            let mut c = 0;
            for t in spec_layer {
                let (o, w) = offset(*t);
                for (k, v) in row[o..o + w].iter().enumerate() {
                    m[[r, c + k]] = f64::from(*v);
                }
                c += w;
            }
        }
        layers.push((layer_name(spec_layer), m));
    }
    let what = match exp.data.source {
        DataSource::ThesisDemos => {
            "real: the thesis demonstrations, leopauly/Observation-Learning-Simulations"
        }
        DataSource::SynthLmd => {
            "STAND-IN: SynthLMD, generated by the o2a simulator in place of LMD"
        }
        _ => "user-supplied frame folders",
    };
    let data_note = format!(
        "{} videos from {} ({what}), classes {}",
        videos.len(),
        o2a_core::results::portable_data_path(&root),
        classes.join(", ")
    );
    Ok(Vectors {
        layers,
        labels: videos.iter().map(|v| v.label).collect(),
        classes,
        ids: videos.iter().map(|v| v.id.clone()).collect(),
        random_weights,
        data_note,
    })
}

fn load_npy(exp: &Experiment, run: &mut RunDir) -> Result<Vectors, RunError> {
    let (vp, lp) = match (&exp.data.vectors, &exp.data.labels) {
        (Some(v), Some(l)) => (v.clone(), l.clone()),
        _ => {
            return Err(RunError::Input {
                path: exp.source_file.clone(),
                message: "data.vectors and data.labels are required for source npy".into(),
            });
        }
    };
    let m = npy::read_matrix(&vp)?;
    let (labels, classes) = npy::read_labels(&lp, &exp.data.classes)?;
    let mut distinct = labels.clone();
    distinct.sort();
    distinct.dedup();
    if distinct.len() < 2 {
        return Err(RunError::Input {
            path: lp.clone(),
            message: format!(
                "the labels name {} class(es); clustering by task needs at least 2 (K-means with K=1 gives an ARI of 1 by construction)",
                distinct.len()
            ),
        });
    }
    if labels.len() != m.nrows() {
        return Err(RunError::Input {
            path: lp.clone(),
            message: format!(
                "{} labels for {} rows of {}",
                labels.len(),
                m.nrows(),
                vp.display()
            ),
        });
    }
    for p in [&vp, &lp] {
        let bytes = std::fs::read(p).map_err(RunError::io(p))?;
        run.meta.dataset_checksums.insert(
            p.display().to_string(),
            o2a_core::results::sha256_hex(&bytes),
        );
    }
    run.write_meta()?;
    let name = vp
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or("vectors".into());
    Ok(Vectors {
        layers: vec![(name, m.clone())],
        ids: (0..labels.len()).map(|i| format!("row{i}")).collect(),
        labels,
        classes,
        random_weights: false,
        data_note: format!("{} vectors from {}", m.nrows(), vp.display()),
    })
}

/// Runs an analysis experiment into `dir`.
pub fn run(exp: &Experiment, dir: &Path, progress: &dyn Progress) -> Result<RunOutcome, RunError> {
    let (mut rd, opened) = crate::open_run(exp, dir)?;
    let vectors = match exp.data.source {
        DataSource::Npy => load_npy(exp, &mut rd)?,
        DataSource::ThesisDemos
        | DataSource::FrameFolders
        | DataSource::SynthLmd
        | DataSource::GenericActions
        | DataSource::NarrowManipulation => extract(exp, Inputs::Dataset, &mut rd, progress)?,
        DataSource::Simulator | DataSource::Ucf101 => {
            return Err(RunError::Input {
                path: exp.source_file.clone(),
                message: "an analysis experiment reads labelled videos (thesis_demos, frame_folders, synth_lmd) or vectors (npy); simulator and ucf101 are for sim and pretrain experiments".into(),
            });
        }
    };
    let mut rows = analyse(exp, &vectors)?;
    // Fig 6.2: feature selection fitted on the supplementary set.
    if exp.analysis.metrics.contains(&Metric::AnovaAri) {
        if exp.data.source == DataSource::Npy {
            return Err(RunError::Input {
                path: exp.source_file.clone(),
                message: "anova_ari extracts the supplementary set's vectors: it needs a video source and an extractor".into(),
            });
        }
        let sup_root = match &exp.analysis.supplementary {
            Some(p) => p.clone(),
            None => crate::datasets::ensure_synth_sup(progress)?,
        };
        let mut sup_exp = exp.clone();
        sup_exp.data.source = DataSource::FrameFolders;
        sup_exp.data.path = Some(sup_root);
        sup_exp.data.classes = vec![];
        let sup = extract(&sup_exp, Inputs::Supplementary, &mut rd, progress)?;
        rows.extend(anova_rows(exp, &vectors, &sup)?);
    }
    // Table 3.9 / Fig 3.13: the same analysis along pre-training.
    if exp.analysis.metrics.contains(&Metric::CheckpointAri) {
        rows.extend(checkpoint_rows(exp, &mut rd, progress)?);
    }
    // Vectors and labels next to the results, for `o2a analyze` and plots.
    if exp.data.source != DataSource::Npy {
        for (name, m) in &vectors.layers {
            npy::write_matrix(
                &dir.join(format!("vectors_{name}.npy")),
                &m.mapv(|v| v as f32),
            )?;
        }
        let labels: String = vectors
            .ids
            .iter()
            .zip(&vectors.labels)
            .map(|(id, l)| format!("{}\t{id}\n", vectors.classes[*l]))
            .collect();
        rd.write_file("labels.tsv", labels.as_bytes())?;
    }
    // PCA projections for the figures (Figs 3.9-3.12), 3 components.
    for (name, m) in &vectors.layers {
        let pca = Pca::fit(m.view(), Keep::Components(3));
        let z = pca.transform(m.view());
        let mut csv = format!(
            "id,class,pc1,pc2,pc3\n# explained variance ratio: {}\n",
            pca.explained_variance_ratio
                .iter()
                .map(|r| format!("{r:.6}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        for (i, id) in vectors.ids.iter().enumerate() {
            let c = |j: usize| if j < z.ncols() { z[[i, j]] } else { 0.0 };
            csv.push_str(&format!(
                "{id},{},{:.6},{:.6},{:.6}\n",
                vectors.classes[vectors.labels[i]],
                c(0),
                c(1),
                c(2)
            ));
        }
        rd.write_file(
            &format!("pca_{}.csv", name.replace('+', "_")),
            csv.as_bytes(),
        )?;
    }
    let table_md = table(exp, &vectors, &rows);
    rd.write_file("table.md", table_md.as_bytes())?;
    rd.finish(&rows)?;
    Ok(RunOutcome {
        dir: dir.to_path_buf(),
        resumed: opened == Opened::Resumed,
        table_md,
    })
}

/// The metrics of every layer, long format.
pub fn analyse(exp: &Experiment, v: &Vectors) -> Result<Vec<MetricRow>, RunError> {
    let a = &exp.analysis;
    let k = a.kmeans.k.unwrap_or(v.classes.len());
    let mut rows = Vec::new();
    let row = |variant: &str, seed: u64, metric: String, value: f64| {
        MetricRow::summary(&exp.name, variant, seed, &metric, value)
    };
    for (name, m) in &v.layers {
        let variant = variant_name(name, v.random_weights);
        rows.push(row(
            &variant,
            exp.seed,
            "data/n_vectors".into(),
            m.nrows() as f64,
        ));
        rows.push(row(&variant, exp.seed, "data/dim".into(), m.ncols() as f64));
        if a.metrics.contains(&Metric::Ari) {
            for (s, ari, inertia) in
                ari_over_seeds(&exp.analysis, exp.seed, m.view(), &v.labels, k)?
            {
                rows.push(row(&variant, s, "eval/ari".into(), ari));
                rows.push(row(&variant, s, "eval/kmeans_inertia".into(), inertia));
            }
        }
        if a.metrics.contains(&Metric::PcaAri) {
            let pca = Pca::fit(m.view(), Keep::Variance(a.pca_variance));
            let z = pca.transform(m.view());
            rows.push(row(
                &variant,
                exp.seed,
                "data/pca_components".into(),
                z.ncols() as f64,
            ));
            for (s, ari, _) in ari_over_seeds(&exp.analysis, exp.seed, z.view(), &v.labels, k)? {
                rows.push(row(&variant, s, "eval/pca_ari".into(), ari));
            }
        }
        if a.metrics.contains(&Metric::Cosine) {
            let sim = class_cosine_similarity(m.view(), &v.labels, v.classes.len());
            for (i, ca) in v.classes.iter().enumerate() {
                for (j, cb) in v.classes.iter().enumerate() {
                    rows.push(row(
                        &variant,
                        exp.seed,
                        format!("eval/cosine/{ca}/{cb}"),
                        sim[[i, j]],
                    ));
                }
            }
        }
    }
    Ok(rows)
}

/// The epochs of a pre-training run's checkpoints folder that have both
/// weights and metrics, with their test accuracy.
pub fn pretrain_checkpoints(dir: &Path) -> Result<Vec<(u64, PathBuf, f64)>, RunError> {
    let entries = std::fs::read_dir(dir).map_err(|e| RunError::Input {
        path: dir.to_path_buf(),
        message: format!("{e}; run the pre-training first (`make pretrain`)"),
    })?;
    let mut out = Vec::new();
    for e in entries.filter_map(|e| e.ok()) {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(epoch) = name
            .strip_prefix("epoch_")
            .and_then(|n| n.strip_suffix("_weights.safetensors"))
            .and_then(|n| n.parse::<u64>().ok())
        else {
            continue;
        };
        let m = dir.join(format!("epoch_{epoch:03}_metrics.csv"));
        if !m.is_file() {
            continue; // an epoch killed while checkpointing
        }
        let acc = o2a_core::results::read_metrics_csv(&m)?
            .into_iter()
            .find(|r| r.metric == "eval/test_accuracy")
            .map(|r| r.value)
            .ok_or_else(|| RunError::Input {
                path: m.clone(),
                message: "no eval/test_accuracy row".into(),
            })?;
        out.push((epoch, e.path(), acc));
    }
    out.sort_by_key(|c| c.0);
    if out.is_empty() {
        return Err(RunError::Input {
            path: dir.to_path_buf(),
            message: "no epoch_NNN_weights.safetensors with its metrics; run the pre-training first (`make pretrain`)".into(),
        });
    }
    Ok(out)
}

/// ARI of every layer with the weights of each pre-training checkpoint
/// (Table 3.9): rows `eval/ari` per layer and clustering seed, and
/// `eval/test_accuracy`, all with `step` = the epoch.
fn checkpoint_rows(
    exp: &Experiment,
    rd: &mut RunDir,
    progress: &dyn Progress,
) -> Result<Vec<MetricRow>, RunError> {
    let dir = exp
        .analysis
        .checkpoints
        .as_ref()
        .ok_or_else(|| RunError::Input {
            path: exp.source_file.clone(),
            message: "checkpoint_ari needs analysis.checkpoints".into(),
        })?;
    let mut rows = Vec::new();
    for (epoch, weights, acc) in pretrain_checkpoints(dir)? {
        let mut e = exp.clone();
        if let Some(x) = e.extractor.as_mut() {
            x.weights = WeightsSpec::File { path: weights };
        }
        let v = extract(&e, Inputs::Dataset, rd, progress)?;
        let k = exp.analysis.kmeans.k.unwrap_or(v.classes.len());
        let row = |variant: &str, seed: u64, metric: &str, value: f64| MetricRow {
            experiment: exp.name.clone(),
            variant: variant.to_string(),
            seed,
            step: epoch,
            metric: metric.to_string(),
            value,
        };
        rows.push(row("checkpoint", exp.seed, "eval/test_accuracy", acc));
        for (name, m) in &v.layers {
            for (s, ari, _) in ari_over_seeds(&exp.analysis, exp.seed, m.view(), &v.labels, k)? {
                rows.push(row(&format!("checkpoint/{name}"), s, "eval/ari", ari));
            }
        }
        tracing::info!(epoch, test_accuracy = acc, "checkpoint analysed");
    }
    Ok(rows)
}

/// K-means (Table 3.5) on `m` for each clustering seed: (seed index, ARI
/// against `labels`, inertia).
/// K-means ARI (Table 3.5's settings in `a`) over `a.clustering_seeds`
/// centroid seeds derived from `seed`: (seed index, ARI, inertia) each.
pub(crate) fn ari_over_seeds(
    a: &o2a_experiment::AnalysisSpec,
    seed: u64,
    m: ndarray::ArrayView2<f64>,
    labels: &[usize],
    k: usize,
) -> Result<Vec<(u64, f64, f64)>, RunError> {
    (0..u64::from(a.clustering_seeds))
        .map(|s| {
            let seed = seed.wrapping_mul(1_000_003).wrapping_add(s);
            let fit = KMeans::params(k)
                .n_init(a.kmeans.n_init)
                .max_iter(a.kmeans.max_iter)
                .tolerance(a.kmeans.tol)
                .seed(seed)
                .fit(m)?;
            Ok((s, adjusted_rand_index(labels, &fit.labels), fit.inertia))
        })
        .collect()
}

/// ARI on `v` with the top fractions of features by ANOVA F on `sup`
/// (appendix 6.3, Fig 6.2).
pub fn anova_rows(
    exp: &Experiment,
    v: &Vectors,
    sup: &Vectors,
) -> Result<Vec<MetricRow>, RunError> {
    let a = &exp.analysis;
    let k = a.kmeans.k.unwrap_or(v.classes.len());
    let mut rows = Vec::new();
    for ((name, m), (_, s)) in v.layers.iter().zip(&sup.layers) {
        let variant = variant_name(name, v.random_weights);
        let f = anova_f(s.view(), &sup.labels);
        for &frac in &a.anova_fractions {
            let cols = top_features(&f, frac);
            let sub = m.select(Axis(1), &cols);
            let pct = format!("{:.0}", 100.0 * frac);
            let features = format!("data/anova_features/{pct}");
            rows.push(crate::metric_row(
                exp,
                &variant,
                exp.seed,
                &features,
                cols.len() as f64,
            ));
            for (sd, ari, _) in ari_over_seeds(&exp.analysis, exp.seed, sub.view(), &v.labels, k)? {
                rows.push(crate::metric_row(
                    exp,
                    &variant,
                    sd,
                    &format!("eval/anova_ari/{pct}"),
                    ari,
                ));
            }
        }
    }
    Ok(rows)
}

/// `Baseline-R` for pool5 with random weights (thesis §3.4.2), else the layer.
pub fn variant_name(layer: &str, random_weights: bool) -> String {
    if random_weights {
        if layer == "pool5" {
            "Baseline-R".into()
        } else {
            format!("{layer} (random weights)")
        }
    } else {
        layer.to_string()
    }
}

mod table;
pub use table::table;
