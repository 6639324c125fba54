//! `kind: pretrain`: action-recognition pre-training of the extractor (thesis
//! §3.3.4, Table 3.3): cross-entropy on fc8, Adagrad, dropout after fc6 and
//! fc7, a seeded shuffle each epoch, and after every epoch a checkpoint with
//! its test accuracy (the Fig 3.6 curve, kept for Table 3.9). A killed run
//! resumes from its last checkpoint and gives the same result.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use candle_core::{DType, Device, Tensor};
use candle_nn::{Optimizer, VarMap};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use o2a_core::results::{MetricRow, Opened};
use o2a_experiment::{
    DataSource, Experiment, PretrainNetwork, PretrainSpec, TrainBackend, WeightsSpec,
};
use o2a_model::c3d::C3d;
use o2a_model::frames::{FrameCnn, VggConfig};
use o2a_model::optim::{Adagrad, ParamsAdagrad};
use o2a_model::{Preprocess, clip_to_tensor};

use crate::analysis::c3d_config;
use crate::{Progress, RunError, RunOutcome};

/// A labelled clip set held in memory as u8 pixels `[3, N_f, s, s]`.
struct ClipSet {
    pixels: Vec<Vec<u8>>,
    labels: Vec<u32>,
}

fn input_err(path: &Path, message: impl Into<String>) -> RunError {
    RunError::Input {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// One training clip: its folder `<class>/<clip>`, split and label.
struct Row {
    class: String,
    clip: String,
    split: String,
    label: String,
}

/// A label value: `+`-joined parts (the generic set's `shapes`) as an
/// unordered set, so `sphere+box` and `box+sphere` are one label.
fn label_value(v: &str) -> String {
    let mut parts: Vec<&str> = v.split('+').collect();
    parts.sort_unstable();
    parts.join("+")
}

/// The rows of a generated set's `meta.tsv`, labelled by column `label`,
/// and the labels in order of first appearance.
fn read_split(root: &Path, label: &str) -> Result<(Vec<Row>, Vec<String>), RunError> {
    let p = root.join("meta.tsv");
    let meta = o2a_data::dataset::read_meta(root)?;
    if meta.is_empty() {
        return Err(input_err(
            &p,
            "missing or empty; a training set needs meta.tsv with class, clip, split",
        ));
    }
    let mut rows = Vec::new();
    let mut classes: Vec<String> = Vec::new();
    for (i, r) in meta.into_iter().enumerate() {
        let split = r.fields.get("split").cloned().unwrap_or_default();
        if split != "train" && split != "test" {
            return Err(input_err(
                &p,
                format!("line {}: expected class, clip, split (train|test)", i + 2),
            ));
        }
        let value = if label == "class" {
            r.class.clone()
        } else {
            match r.fields.get(label) {
                Some(v) if !v.is_empty() => label_value(v),
                _ => {
                    return Err(input_err(
                        &p,
                        format!(
                            "line {}: no value in column '{label}' (pretrain.label); \
                             use class or a column of this file",
                            i + 2
                        ),
                    ));
                }
            }
        };
        if !classes.contains(&value) {
            classes.push(value.clone());
        }
        rows.push(Row {
            class: r.class,
            clip: r.video,
            split,
            label: value,
        });
    }
    Ok((rows, classes))
}

fn load_set(
    root: &Path,
    rows: &[&Row],
    classes: &[String],
    pre: &Preprocess,
    progress: &dyn Progress,
    what: &str,
) -> Result<ClipSet, RunError> {
    progress.start(what, rows.len() as u64);
    let mut set = ClipSet {
        pixels: Vec::with_capacity(rows.len()),
        labels: Vec::with_capacity(rows.len()),
    };
    for row in rows {
        let c = o2a_data::read_frame_folder(&root.join(&row.class).join(&row.clip))?;
        let t = clip_to_tensor(&c, pre, &Device::Cpu)?;
        let v = t.flatten_all()?.to_vec1::<f32>()?;
        set.pixels.push(
            v.iter()
                .map(|x| (x * 255.0).round().clamp(0.0, 255.0) as u8)
                .collect(),
        );
        set.labels
            .push(classes.iter().position(|c| *c == row.label).unwrap_or(0) as u32);
        progress.inc();
    }
    progress.finish();
    Ok(set)
}

/// The labels of a batch.
fn labels(set: &ClipSet, idx: &[usize], dev: &Device) -> candle_core::Result<Tensor> {
    Tensor::from_vec(
        idx.iter().map(|&i| set.labels[i]).collect::<Vec<u32>>(),
        idx.len(),
        dev,
    )
}

/// A batch `(x, y)`, pixels normalised as `norm` says: `(p - mean[c]) / scale`.
fn batch(
    set: &ClipSet,
    idx: &[usize],
    norm: &Preprocess,
    dev: &Device,
) -> candle_core::Result<(Tensor, Tensor)> {
    let (t, s) = (norm.frames, norm.size);
    let plane = t * s * s;
    let mean = norm.mean.unwrap_or([0.0; 3]);
    let mut px: Vec<f32> = Vec::with_capacity(idx.len() * 3 * plane);
    for &i in idx {
        for (c, chan) in set.pixels[i].chunks_exact(plane).enumerate() {
            px.extend(chan.iter().map(|&p| (p as f32 - mean[c]) / norm.scale));
        }
    }
    let x = Tensor::from_vec(px, (idx.len(), 3, t, s, s), dev)?;
    Ok((x, labels(set, idx, dev)?))
}

/// Inverted-dropout masks for fc6 and fc7 from our seeded RNG.
fn dropout_mask(
    rng: &mut ChaCha8Rng,
    b: usize,
    n: usize,
    p: f64,
    dev: &Device,
) -> candle_core::Result<Tensor> {
    let keep = 1.0 - p;
    let v: Vec<f32> = (0..b * n)
        .map(|_| {
            if rng.random::<f64>() < keep {
                (1.0 / keep) as f32
            } else {
                0.0
            }
        })
        .collect();
    Tensor::from_vec(v, (b, n), dev)
}

/// The network being trained.
enum Net {
    C3d(C3d),
    /// Baseline-1's frame CNN (§4.3.3) with a linear classifier on the mean
    /// of the features of `frames` frames per clip.
    Frames {
        cnn: FrameCnn,
        head: candle_nn::Linear,
        frames: usize,
    },
}

impl Net {
    /// Width of the layers dropout applies to (fc6 and fc7; the averaged
    /// frame features).
    fn dropout_width(&self) -> usize {
        match self {
            Net::C3d(n) => n.config.fc,
            Net::Frames { cnn, .. } => cnn.config.feature_len(),
        }
    }

    fn batch(
        &self,
        set: &ClipSet,
        idx: &[usize],
        norm: &Preprocess,
        dev: &Device,
    ) -> candle_core::Result<(Tensor, Tensor)> {
        match self {
            Net::C3d(_) => batch(set, idx, norm, dev),
            Net::Frames { .. } => batch_frames(set, idx, norm, dev),
        }
    }

    fn logits(&self, x: &Tensor, masks: Option<(&Tensor, &Tensor)>) -> candle_core::Result<Tensor> {
        match self {
            Net::C3d(n) => n.logits(x, masks),
            Net::Frames { cnn, head, frames } => {
                let f = cnn.forward_train(x)?;
                let (bt, w) = f.dims2()?;
                let mut m = f.reshape((bt / frames, *frames, w))?.mean(1)?;
                // One dropout layer: the loop draws two masks for C3D's fc6
                // and fc7; the second is unused here.
                if let Some((m6, _)) = masks {
                    m = (m * m6)?;
                }
                candle_core::Module::forward(head, &m)
            }
        }
    }
}

/// Frames `[b * t, 3, s, s]`, ImageNet-normalised as Baseline-1 extracts them.
fn batch_frames(
    set: &ClipSet,
    idx: &[usize],
    norm: &Preprocess,
    dev: &Device,
) -> candle_core::Result<(Tensor, Tensor)> {
    use o2a_model::frames::{IMAGENET_MEAN, IMAGENET_STD};
    let (t, s) = (norm.frames, norm.size);
    let plane = s * s;
    let mut px: Vec<f32> = Vec::with_capacity(idx.len() * t * 3 * plane);
    for &i in idx {
        let clip = &set.pixels[i]; // [3][t][s][s]
        for f in 0..t {
            for c in 0..3 {
                let src = &clip[(c * t + f) * plane..][..plane];
                px.extend(
                    src.iter()
                        .map(|&p| (p as f32 / 255.0 - IMAGENET_MEAN[c]) / IMAGENET_STD[c]),
                );
            }
        }
    }
    let x = Tensor::from_vec(px, (idx.len() * t, 3, s, s), dev)?;
    Ok((x, labels(set, idx, dev)?))
}

fn accuracy(
    net: &Net,
    set: &ClipSet,
    bs: usize,
    norm: &Preprocess,
    dev: &Device,
) -> candle_core::Result<f64> {
    let idx: Vec<usize> = (0..set.labels.len()).collect();
    let mut correct = 0usize;
    for chunk in idx.chunks(bs) {
        let (x, y) = net.batch(set, chunk, norm, dev)?;
        let pred = net.logits(&x, None)?.argmax(1)?;
        correct += pred
            .eq(&y)?
            .to_dtype(DType::U32)?
            .sum_all()?
            .to_scalar::<u32>()? as usize;
    }
    Ok(correct as f64 / set.labels.len().max(1) as f64)
}

/// Saves the network's weights with the input normalisation they expect.
fn save_weights(
    varmap: &VarMap,
    path: &Path,
    meta: &HashMap<String, String>,
) -> Result<(), RunError> {
    let tensors: HashMap<String, Tensor> = varmap
        .data()
        .lock()
        .map_err(|_| input_err(path, "var map poisoned"))?
        .iter()
        .map(|(k, v)| (k.clone(), v.as_tensor().clone()))
        .collect();
    o2a_model::weights::save_safetensors_with(path, &tensors, meta.clone())?;
    Ok(())
}

fn ckpt_name(epoch: usize, what: &str) -> String {
    format!("epoch_{epoch:03}_{what}.safetensors")
}

/// Runs a pre-training experiment into `dir`.
pub fn run(
    exp: &Experiment,
    spec: &PretrainSpec,
    dir: &Path,
    progress: &dyn Progress,
) -> Result<RunOutcome, RunError> {
    let x = exp
        .extractor
        .clone()
        .ok_or_else(|| input_err(&exp.source_file, "missing extractor section"))?;
    let cfg =
        c3d_config(exp).ok_or_else(|| input_err(&exp.source_file, "missing extractor section"))?;
    let init_seed = match x.weights {
        WeightsSpec::Random { seed } => seed,
        WeightsSpec::File { .. } => {
            return Err(input_err(
                &exp.source_file,
                "pre-training starts from random weights",
            ));
        }
    };
    let (mut rd, opened) = crate::open_run(exp, dir)?;
    let root: PathBuf = match (&exp.data.path, exp.data.source) {
        (Some(p), _) => p.clone(),
        (None, DataSource::GenericActions) => crate::datasets::ensure_generic_actions(progress)?,
        (None, DataSource::Ucf101) => o2a_data::find_data("ucf101")?,
        (None, DataSource::NarrowManipulation) => crate::datasets::ensure_narrow(progress)?,
        (None, other) => {
            return Err(input_err(
                &exp.source_file,
                format!("pre-training cannot read {other:?}"),
            ));
        }
    };
    // UCF101's videos are under UCF-101/<Class>/, its split in ucfTrainTestlist/.
    let (root, (rows, classes)) = if exp.data.source == DataSource::Ucf101 {
        let split = match exp.data.split.as_deref() {
            Some("official1") => o2a_data::ucf101::Ucf101Split::Official(1),
            Some("official2") => o2a_data::ucf101::Ucf101Split::Official(2),
            Some("official3") => o2a_data::ucf101::Ucf101Split::Official(3),
            _ => o2a_data::ucf101::Ucf101Split::ThesisRandom { seed: exp.seed },
        };
        let (items, classes) = o2a_data::ucf101::read_split(&root, split)?;
        let rows = items
            .into_iter()
            .map(|i| Row {
                label: i.class.clone(),
                class: i.class,
                clip: i.clip,
                split: if i.train { "train" } else { "test" }.to_string(),
            })
            .collect();
        (root.join("UCF-101"), (rows, classes))
    } else {
        let split = read_split(&root, &spec.label)?;
        (root, split)
    };
    if classes.len() != cfg.num_classes {
        return Err(input_err(
            &exp.source_file,
            format!(
                "extractor.num_classes is {} but the data have {} classes",
                cfg.num_classes,
                classes.len()
            ),
        ));
    }
    // The split definition is part of the data's identity.
    let split_files: Vec<PathBuf> = if exp.data.source == DataSource::Ucf101 {
        let lists = root.parent().unwrap_or(&root).join("ucfTrainTestlist");
        ["classInd.txt", "trainlist01.txt", "testlist01.txt"]
            .iter()
            .map(|f| lists.join(f))
            .collect()
    } else {
        vec![root.join("meta.tsv")]
    };
    for f in split_files.iter().filter(|f| f.is_file()) {
        let bytes = std::fs::read(f).map_err(|e| input_err(f, e.to_string()))?;
        let name = f
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        rd.meta
            .dataset_checksums
            .insert(name, o2a_core::results::sha256_hex(&bytes));
    }
    rd.write_meta()?;
    // Clips are held as 0..255 pixels; `norm` (extractor.mean/scale) applies per batch.
    // The frame CNN sees `frame_cnn.frames` frames per clip at its own size,
    // ImageNet-normalised as Baseline-1 extracts them; its weights carry no
    // o2a normalisation.
    let (frames, size) = match &spec.network {
        PretrainNetwork::FrameCnn(fc) => (fc.frames, fc.size),
        PretrainNetwork::C3d => (cfg.frames, cfg.size),
    };
    let pre = Preprocess {
        frames,
        size,
        ..Default::default()
    };
    let (norm, norm_meta) = match spec.network {
        PretrainNetwork::FrameCnn(_) => (pre.clone(), HashMap::new()),
        PretrainNetwork::C3d => {
            let n = crate::analysis::preprocess(exp, &cfg)?;
            let m = o2a_model::weights::normalisation_to_metadata(n.mean, n.scale);
            (n, m)
        }
    };
    let train_rows: Vec<_> = rows.iter().filter(|r| r.split == "train").collect();
    let test_rows: Vec<_> = rows.iter().filter(|r| r.split == "test").collect();
    let train = load_set(
        &root,
        &train_rows,
        &classes,
        &pre,
        progress,
        "loading training clips",
    )?;
    let test = load_set(
        &root,
        &test_rows,
        &classes,
        &pre,
        progress,
        "loading test clips",
    )?;

    let dev = Device::Cpu;
    let scheme = if spec.init == "he" {
        o2a_model::init::Init::He
    } else {
        o2a_model::init::Init::Glorot
    };
    let (mut varmap, net) = match &spec.network {
        PretrainNetwork::FrameCnn(fc) => {
            let vcfg = VggConfig {
                width_div: fc.width_div,
                size: fc.size,
                frames: 16,
            };
            let mut shapes = vcfg.param_shapes();
            shapes.insert(
                "classifier.weight".into(),
                vec![cfg.num_classes, vcfg.feature_len()],
            );
            shapes.insert("classifier.bias".into(), vec![cfg.num_classes]);
            let (varmap, vb) =
                o2a_model::init::random_var_map_for(&shapes, init_seed, scheme, &dev)?;
            let head = candle_nn::linear(vcfg.feature_len(), cfg.num_classes, vb.pp("classifier"))?;
            let cnn = FrameCnn::new(vcfg, vb, &dev)?;
            (
                varmap,
                Net::Frames {
                    cnn,
                    head,
                    frames: fc.frames,
                },
            )
        }
        PretrainNetwork::C3d => {
            let (varmap, vb): (VarMap, _) =
                o2a_model::init::random_var_map_with(&cfg, init_seed, scheme, &dev)?;
            let net = C3d::new(cfg.clone(), vb)?;
            let net = match spec.backend {
                TrainBackend::Candle => net,
                TrainBackend::Onednn => net.train_on_onednn()?,
            };
            (varmap, Net::C3d(net))
        }
    };
    // Sorted names give the optimiser's accumulators a stable order.
    let mut names: Vec<String> = varmap
        .data()
        .lock()
        .map(|d| d.keys().cloned().collect())
        .unwrap_or_default();
    names.sort();
    let vars: Vec<candle_core::Var> = {
        let d = varmap
            .data()
            .lock()
            .map_err(|_| input_err(dir, "var map poisoned"))?;
        names.iter().filter_map(|n| d.get(n).cloned()).collect()
    };
    let mut opt = Adagrad::new(
        vars,
        ParamsAdagrad {
            lr: spec.lr,
            ..Default::default()
        },
    )?;

    // Resume: the last epoch whose weights and optimiser state both exist.
    let row = |metric: &str, step: u64, value: f64| MetricRow {
        experiment: exp.name.clone(),
        variant: match spec.network {
            PretrainNetwork::C3d => format!("c3d-{:?}", x.profile).to_lowercase(),
            PretrainNetwork::FrameCnn(_) => "frame_cnn".to_string(),
        },
        seed: exp.seed,
        step,
        metric: metric.to_string(),
        value,
    };
    // Epoch 0: the initial weights and their test accuracy (the first row of
    // Table 3.9). They are a function of the config and seed alone, so a run
    // that lacks them (made before they were kept) gets them on resume.
    let m0 = rd.checkpoint_path("epoch_000_metrics.csv");
    if !m0.is_file() {
        let acc0 = accuracy(&net, &test, spec.batch_size, &norm, &dev)?;
        tracing::info!(test_acc = acc0, "initial weights");
        save_weights(
            &varmap,
            &rd.checkpoint_path(&ckpt_name(0, "weights")),
            &norm_meta,
        )?;
        o2a_core::results::write_metrics_csv(&m0, &[row("eval/test_accuracy", 0, acc0)])?;
    }
    let mut metrics: Vec<MetricRow> = o2a_core::results::read_metrics_csv(&m0)?;
    let mut start_epoch = 1;
    if opened == Opened::Resumed {
        for e in (1..=spec.epochs).rev() {
            let w = rd.checkpoint_path(&ckpt_name(e, "weights"));
            let a = rd.checkpoint_path(&ckpt_name(e, "adagrad"));
            let m = rd.checkpoint_path(&format!("epoch_{e:03}_metrics.csv"));
            if w.is_file() && a.is_file() && m.is_file() {
                varmap.load(&w)?;
                let acc = candle_core::safetensors::load(&a, &dev)?;
                let accs: Vec<Tensor> = names.iter().filter_map(|n| acc.get(n).cloned()).collect();
                opt.set_accumulators(&accs)?;
                for k in 1..=e {
                    let mp = rd.checkpoint_path(&format!("epoch_{k:03}_metrics.csv"));
                    metrics.extend(o2a_core::results::read_metrics_csv(&mp)?);
                }
                start_epoch = e + 1;
                tracing::info!(epoch = e, "resuming pre-training");
                break;
            }
        }
    }

    for epoch in start_epoch..=spec.epochs {
        let mut rng =
            ChaCha8Rng::seed_from_u64(exp.seed.wrapping_mul(1_000_003).wrapping_add(epoch as u64));
        let mut order: Vec<usize> = (0..train.labels.len()).collect();
        order.shuffle(&mut rng);
        progress.start(
            &format!("pre-training epoch {epoch}/{}", spec.epochs),
            order.len().div_ceil(spec.batch_size) as u64,
        );
        let (mut loss_sum, mut n_batches) = (0.0, 0usize);
        for chunk in order.chunks(spec.batch_size) {
            let (xb, yb) = net.batch(&train, chunk, &norm, &dev)?;
            let w = net.dropout_width();
            let m6 = dropout_mask(&mut rng, chunk.len(), w, spec.dropout, &dev)?;
            let m7 = dropout_mask(&mut rng, chunk.len(), w, spec.dropout, &dev)?;
            let logits = net.logits(&xb, Some((&m6, &m7)))?;
            let loss = candle_nn::loss::cross_entropy(&logits, &yb)?;
            let l = loss.to_scalar::<f32>()? as f64;
            if !l.is_finite() {
                return Err(input_err(
                    dir,
                    format!("training loss became {l} at epoch {epoch}; lower pretrain.lr"),
                ));
            }
            opt.backward_step(&loss)?;
            loss_sum += l;
            n_batches += 1;
            progress.inc();
        }
        progress.finish();
        let test_acc = accuracy(&net, &test, spec.batch_size, &norm, &dev)?;
        let train_loss = loss_sum / n_batches.max(1) as f64;
        tracing::info!(epoch, train_loss, test_acc, "epoch done");
        let rows = vec![
            row("train/loss", epoch as u64, train_loss),
            row("eval/test_accuracy", epoch as u64, test_acc),
        ];
        // Checkpoint: weights, optimiser state, then the metrics that mark it complete.
        save_weights(
            &varmap,
            &rd.checkpoint_path(&ckpt_name(epoch, "weights")),
            &norm_meta,
        )?;
        let accs: HashMap<String, Tensor> = names
            .iter()
            .cloned()
            .zip(opt.accumulators().into_iter().cloned())
            .collect();
        candle_core::safetensors::save(&accs, rd.checkpoint_path(&ckpt_name(epoch, "adagrad")))?;
        o2a_core::results::write_metrics_csv(
            &rd.checkpoint_path(&format!("epoch_{epoch:03}_metrics.csv")),
            &rows,
        )?;
        metrics.extend(rows);
    }
    let weights = dir.join("weights.safetensors");
    save_weights(&varmap, &weights, &norm_meta)?;
    let bytes = std::fs::read(&weights).map_err(|e| input_err(&weights, e.to_string()))?;
    let sha = o2a_core::results::sha256_hex(&bytes);

    let mut md = String::new();
    let _ = writeln!(md, "# {}\n\n{}\n", exp.name, exp.description.trim());
    let _ = writeln!(
        md,
        "Data: {} training and {} test clips of {} classes from {} ({}).\n",
        train.labels.len(),
        test.labels.len(),
        classes.len(),
        o2a_core::results::portable_data_path(&root),
        match exp.data.source {
            DataSource::GenericActions => "STAND-IN for UCF101: the generated generic action set",
            DataSource::NarrowManipulation => {
                "STAND-IN for MIME: the generated narrow manipulation set"
            }
            DataSource::Ucf101 => "real: UCF101",
            _ => "user-supplied frame folders",
        }
    );
    let network = match (&net, &spec.network) {
        (Net::Frames { cnn, .. }, PretrainNetwork::FrameCnn(fc)) => format!(
            "Baseline-1's frame CNN (VGG16 conv layers, widths /{}, {}x{} frames, {} frames per clip averaged, linear classifier; {}-d features)",
            fc.width_div,
            fc.size,
            fc.size,
            fc.frames,
            cnn.config.feature_len()
        ),
        _ => format!(
            "C3D {:?} profile, {} parameters",
            x.profile,
            cfg.num_params()
        ),
    };
    let _ = writeln!(
        md,
        "{network}; Adagrad lr {}, batch {}, dropout {}, init {}; seed {}. Thesis (Table 3.3, UCF101, paper profile C3D): best test accuracy 60.72% after 119 epochs.\n",
        spec.lr, spec.batch_size, spec.dropout, spec.init, exp.seed
    );
    let _ = writeln!(
        md,
        "| Epoch | Train loss | Test accuracy |\n|---:|---:|---:|"
    );
    for e in 0..=spec.epochs as u64 {
        let get = |m: &str| {
            metrics
                .iter()
                .find(|r| r.step == e && r.metric == m)
                .map(|r| r.value)
                .unwrap_or(f64::NAN)
        };
        let loss = get("train/loss");
        let loss = if loss.is_nan() {
            "— (initial weights)".to_string()
        } else {
            format!("{loss:.4}")
        };
        let _ = writeln!(
            md,
            "| {e} | {loss} | {:.2}% |",
            100.0 * get("eval/test_accuracy")
        );
    }
    let _ = writeln!(md, "\nWeights: `weights.safetensors`, sha256 {sha}.");
    rd.write_file("table.md", md.as_bytes())?;
    rd.finish(&metrics)?;
    Ok(RunOutcome {
        dir: dir.to_path_buf(),
        resumed: opened == Opened::Resumed,
        table_md: md,
    })
}

#[cfg(test)]
mod tests;
