//! Resolution of a merged raw experiment into [`Experiment`]: defaults,
//! ranges and cross-field rules, each error located in the file that wrote
//! the key (through o2a-core's [`Resolver`]).

use std::path::Path;

use crate::*;

pub(super) fn resolve(
    raw: RawExperiment,
    main: &Path,
    files: &[SourceFile],
    sets: &[String],
) -> Result<Experiment, ConfigError> {
    let r = Resolver { files, main, sets };
    let stem = main
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = raw.name.unwrap_or(stem);
    // One path component inside the results root: no separators, and no
    // leading '.', which also rules out "." and "..".
    if name.is_empty()
        || name.starts_with('.')
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
    {
        return Err(r.invalid(
            "name",
            format!("'{name}' must be non-empty, not start with '.', and use only letters, digits, '_', '-', '.' (it names the results folder)"),
        ));
    }
    let kind = raw
        .kind
        .ok_or_else(|| r.missing("kind", "add `kind: analysis`"))?;
    let seed = raw.seed.unwrap_or(0);

    let data = match (kind, raw.data) {
        (
            ExperimentKind::Sim
            | ExperimentKind::Graded
            | ExperimentKind::Leaderboard
            | ExperimentKind::Sto,
            None,
        ) => RawData {
            source: Some(DataSource::Simulator),
            ..Default::default()
        },
        (_, Some(d)) => d,
        (_, None) => return Err(r.missing("data", "add a `data:` section with `source:`")),
    };
    let source = data.source.ok_or_else(|| {
        r.missing(
            "data.source",
            "set `data.source` to thesis_demos, frame_folders or npy",
        )
    })?;
    let simulated = matches!(
        kind,
        ExperimentKind::Sim
            | ExperimentKind::Graded
            | ExperimentKind::Leaderboard
            | ExperimentKind::Sto
    );
    if simulated != (source == DataSource::Simulator) {
        return Err(r.invalid(
            "data.source",
            if simulated {
                "a `kind: sim` experiment takes its data from the simulator: remove `data:` or set `source: simulator` (the demonstration is `sim.demo`)"
            } else {
                "`source: simulator` is only for `kind: sim` experiments"
            },
        ));
    }
    let classes = data.classes.unwrap_or_default();
    let data_spec = match source {
        DataSource::Ucf101 => {
            let split = data.split.clone().unwrap_or_else(|| "thesis_random".into());
            let ok = ["official1", "official2", "official3", "thesis_random"];
            if !ok.contains(&split.as_str()) {
                let names: Vec<String> = ok.iter().map(|s| s.to_string()).collect();
                return Err(r.invalid(
                    "data.split",
                    format!("unknown split '{split}'{}", suggestion(&split, &names)),
                ));
            }
            DataSpec {
                source,
                path: data.path.as_deref().map(|p| r.path("data.path", p)),
                classes,
                vectors: None,
                labels: None,
                split: Some(split),
            }
        }
        DataSource::Simulator => DataSpec {
            source,
            path: None,
            classes,
            vectors: None,
            labels: None,
            split: None,
        },
        DataSource::ThesisDemos
        | DataSource::FrameFolders
        | DataSource::SynthLmd
        | DataSource::GenericActions
        | DataSource::NarrowManipulation => {
            if source == DataSource::FrameFolders && data.path.is_none() {
                return Err(r.missing(
                    "data.path",
                    "give the root folder laid out as <root>/<class>/<video>",
                ));
            }
            if classes.len() == 1 {
                return Err(r.invalid("data.classes", "clustering needs at least two classes"));
            }
            DataSpec {
                source,
                path: data.path.as_deref().map(|p| r.path("data.path", p)),
                classes,
                vectors: None,
                labels: None,
                split: None,
            }
        }
        DataSource::Npy => {
            let vectors = data.vectors.ok_or_else(|| {
                r.missing(
                    "data.vectors",
                    "give the .npy file of vectors (one row per video)",
                )
            })?;
            let labels = data.labels.ok_or_else(|| {
                r.missing("data.labels", "give the labels file (one label per line)")
            })?;
            DataSpec {
                source,
                path: None,
                classes,
                vectors: Some(r.path("data.vectors", &vectors)),
                labels: Some(r.path("data.labels", &labels)),
                split: None,
            }
        }
    };

    let extractor = match (source, raw.extractor) {
        (DataSource::Npy, Some(_)) => {
            return Err(r.invalid(
                "extractor",
                "data.source npy reads ready vectors; remove the extractor section or use a video source",
            ));
        }
        (DataSource::Npy, None) => None,
        (DataSource::Simulator, x) => x
            .map(|x| resolve_extractor(&r, x, "extractor"))
            .transpose()?,
        (_, None) => {
            return Err(r.missing(
                "extractor",
                "add an `extractor:` section (arch, weights, layers)",
            ));
        }
        (_, Some(x)) => Some(resolve_extractor(&r, x, "extractor")?),
    };

    let pretrain = match (kind, raw.pretrain) {
        (ExperimentKind::Pretrain, p) => {
            if !matches!(
                source,
                DataSource::GenericActions
                    | DataSource::NarrowManipulation
                    | DataSource::FrameFolders
                    | DataSource::Ucf101
            ) {
                return Err(r.invalid(
                    "data.source",
                    "pre-training reads a labelled training set: generic_actions, narrow_manipulation, ucf101 (or frame_folders with a meta.tsv split)",
                ));
            }
            if let Some(x) = &extractor
                && !matches!(x.weights, WeightsSpec::Random { .. })
            {
                return Err(r.invalid(
                    "extractor.weights",
                    "pre-training starts from `weights: random` (set weights_seed)",
                ));
            }
            let p = p.unwrap_or_default();
            let dropout = p.dropout.unwrap_or(0.5);
            if !(0.0..1.0).contains(&dropout) {
                return Err(r.invalid("pretrain.dropout", format!("{dropout} must be in [0, 1)")));
            }
            let lr = p.lr.unwrap_or(0.001);
            if !(lr.is_finite() && lr > 0.0 && lr <= 10.0) {
                return Err(r.invalid(
                    "pretrain.lr",
                    format!("{lr} must be a positive number up to 10"),
                ));
            }
            let init = p.init.clone().unwrap_or_else(|| "glorot".into());
            if init != "glorot" && init != "he" {
                return Err(r.invalid(
                    "pretrain.init",
                    format!("'{init}': use glorot (Keras's default, the thesis's) or he"),
                ));
            }
            let network = match (p.network.as_deref(), p.frame_cnn.clone()) {
                (None | Some("c3d"), None) => PretrainNetwork::C3d,
                (None | Some("c3d"), Some(_)) => {
                    return Err(r.invalid(
                        "pretrain.frame_cnn",
                        "only for `network: frame_cnn`; remove it or set the network",
                    ));
                }
                (Some("frame_cnn"), f) => {
                    let f = f.unwrap_or_default();
                    PretrainNetwork::FrameCnn(PretrainFrames {
                        width_div: r.range(
                            "pretrain.frame_cnn.width_div",
                            f.width_div.unwrap_or(8),
                            1,
                            64,
                        )?,
                        size: r.range("pretrain.frame_cnn.size", f.size.unwrap_or(112), 32, 512)?,
                        frames: r.range(
                            "pretrain.frame_cnn.frames",
                            f.frames.unwrap_or(4),
                            1,
                            64,
                        )?,
                    })
                }
                (Some(other), _) => {
                    return Err(r.invalid(
                        "pretrain.network",
                        format!("'{other}': use c3d or frame_cnn"),
                    ));
                }
            };
            let backend = p.backend.unwrap_or_default();
            if backend == TrainBackend::Onednn && network != PretrainNetwork::C3d {
                return Err(r.invalid(
                    "pretrain.backend",
                    "onednn trains C3D's convolutions only; set `candle` for network: frame_cnn",
                ));
            }
            let label = p.label.clone().unwrap_or_else(class_label);
            if label.is_empty() || label.contains(char::is_whitespace) {
                return Err(r.invalid(
                    "pretrain.label",
                    format!("'{label}': name a meta.tsv column, e.g. class or shapes"),
                ));
            }
            if label != "class" && source == DataSource::Ucf101 {
                return Err(r.invalid(
                    "pretrain.label",
                    "UCF101 has class labels only: remove it or set `class`",
                ));
            }
            Some(PretrainSpec {
                init,
                epochs: r.range("pretrain.epochs", p.epochs.unwrap_or(10), 1, 10_000)?,
                batch_size: r.range("pretrain.batch_size", p.batch_size.unwrap_or(16), 1, 1024)?,
                lr,
                dropout,
                network,
                label,
                backend,
            })
        }
        (_, Some(_)) => {
            return Err(r.invalid(
                "pretrain",
                "only `kind: pretrain` experiments take a pretrain section",
            ));
        }
        (_, None) => None,
    };

    let sim = match (kind, raw.sim) {
        (ExperimentKind::Sim | ExperimentKind::Graded, sim) => Some(resolve_sim(
            &r,
            sim.unwrap_or_default(),
            raw.ddpg.unwrap_or_default(),
            extractor.as_ref().map(|x| x.arch),
        )?),
        (_, Some(_)) => {
            return Err(r.invalid(
                "sim",
                "only `kind: sim` and `kind: graded` experiments take a sim section",
            ));
        }
        (_, None) => {
            if raw.ddpg.is_some() {
                return Err(r.invalid("ddpg", "only `kind: sim` experiments take a ddpg section"));
            }
            None
        }
    };

    let leaderboard = match (kind, raw.leaderboard) {
        (ExperimentKind::Leaderboard, l) => Some(resolve_leaderboard(&r, l.unwrap_or_default())?),
        (_, Some(_)) => {
            return Err(r.invalid(
                "leaderboard",
                "only `kind: leaderboard` experiments take a leaderboard section",
            ));
        }
        (_, None) => None,
    };
    let sto = match (kind, raw.sto) {
        (ExperimentKind::Sto, Some(x)) => {
            Some(resolve_sto(&r, x, extractor.as_ref().map(|x| x.arch))?)
        }
        (ExperimentKind::Sto, None) => {
            return Err(r.missing(
                "sto",
                "add a `sto:` section with at least `task:` (push, hammer, sweep or strike)",
            ));
        }
        (_, Some(_)) => {
            return Err(r.invalid("sto", "only `kind: sto` experiments take an sto section"));
        }
        (_, None) => None,
    };
    // The quick profile is its own run (results/<name>_quick/).
    let name = match &leaderboard {
        Some(l) if l.profile == LeaderboardProfile::Quick && !name.ends_with("_quick") => {
            format!("{name}_quick")
        }
        _ => name,
    };

    let a = raw.analysis.unwrap_or_default();
    let defaults = AnalysisSpec::default();
    let metrics = a.metrics.unwrap_or_else(|| defaults.metrics.clone());
    let wants_checkpoints = metrics.contains(&Metric::CheckpointAri);
    if metrics.is_empty() {
        return Err(r.invalid(
            "analysis.metrics",
            "list at least one of: ari, cosine, pca_ari, anova_ari, checkpoint_ari",
        ));
    }
    let km = a.kmeans.unwrap_or_default();
    let kmeans = KMeansSpec {
        k: km
            .k
            .map(|k| r.range("analysis.kmeans.k", k, 2, 1000))
            .transpose()?,
        n_init: r.range(
            "analysis.kmeans.n_init",
            km.n_init.unwrap_or(defaults.kmeans.n_init),
            1,
            1000,
        )?,
        max_iter: r.range(
            "analysis.kmeans.max_iter",
            km.max_iter.unwrap_or(defaults.kmeans.max_iter),
            1,
            100_000,
        )?,
        tol: {
            let t = km.tol.unwrap_or(defaults.kmeans.tol);
            if !t.is_finite() {
                return Err(r.invalid(
                    "analysis.kmeans.tol",
                    "must be a finite number such as 1e-4",
                ));
            }
            r.range("analysis.kmeans.tol", t, 0.0, 1.0)?
        },
    };
    let clustering_seeds = r.range(
        "analysis.clustering_seeds",
        a.clustering_seeds.unwrap_or(defaults.clustering_seeds),
        1,
        1000,
    )?;

    let spec =
        Spec::assemble(kind, pretrain, sim, leaderboard, sto).map_err(|m| r.invalid("kind", m))?;
    Ok(Experiment {
        name,
        description: raw.description.unwrap_or_default(),
        produces: raw.produces.unwrap_or_default(),
        spec,
        seed,
        data: data_spec,
        extractor,
        analysis: AnalysisSpec {
            metrics,
            kmeans,
            clustering_seeds,
            pca_variance: match a.pca_variance {
                None => defaults.pca_variance,
                Some(v) if v.is_finite() && v > 0.0 && v <= 1.0 => v,
                Some(v) => {
                    return Err(
                        r.invalid("analysis.pca_variance", format!("{v} must be in (0, 1]"))
                    );
                }
            },
            anova_fractions: {
                let f = a
                    .anova_fractions
                    .clone()
                    .unwrap_or_else(|| defaults.anova_fractions.clone());
                if f.is_empty() || f.iter().any(|v| !(v.is_finite() && *v > 0.0 && *v <= 1.0)) {
                    return Err(r.invalid(
                        "analysis.anova_fractions",
                        format!("{f:?}: list fractions in (0, 1]"),
                    ));
                }
                f
            },
            supplementary: a
                .supplementary
                .as_deref()
                .map(|p| r.path("analysis.supplementary", p)),
            checkpoints: match (a.checkpoints.as_deref(), wants_checkpoints) {
                (Some(c), true) => Some(r.path("analysis.checkpoints", c)),
                (None, true) => {
                    return Err(r.missing(
                        "analysis.checkpoints",
                        "checkpoint_ari needs a pre-training run's checkpoints folder, e.g. ../results/pretrain_cpu_generic/seed0/checkpoints",
                    ));
                }
                (Some(_), false) => {
                    return Err(r.invalid(
                        "analysis.checkpoints",
                        "only used by the checkpoint_ari metric; add it to analysis.metrics or remove this",
                    ));
                }
                (None, false) => None,
            },
        },
        source_file: main.to_path_buf(),
    })
}
