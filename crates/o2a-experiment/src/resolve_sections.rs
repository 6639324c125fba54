//! Resolution of the `sim:` and `extractor:` sections, and the resolved
//! experiment's own methods.

use crate::*;
use std::collections::BTreeMap;

pub(super) fn resolve_sim(
    r: &Resolver<'_>,
    x: RawSim,
    d: RawDdpg,
    extractor_arch: Option<Arch>,
) -> Result<SimSpec, ConfigError> {
    use crate::task::{Shift, Task};
    let task_name = x
        .task
        .ok_or_else(|| r.missing("sim.task", "set `sim.task` to reach, push or reach_push"))?;
    let task = Task::named(&task_name).ok_or_else(|| {
        let names: Vec<String> = Task::ALL.iter().map(|t| t.name().to_string()).collect();
        r.invalid(
            "sim.task",
            format!(
                "unknown task '{task_name}'{}",
                suggestion(&task_name, &names)
            ),
        )
    })?;
    let shift_name = x.shift.unwrap_or_else(|| "I".into());
    let shift = Shift::named(&shift_name).ok_or_else(|| {
        let names: Vec<String> = Shift::ALL.iter().map(|s| s.name().to_string()).collect();
        r.invalid(
            "sim.shift",
            format!(
                "unknown shift '{shift_name}'{}",
                suggestion(&shift_name, &names)
            ),
        )
    })?;
    let degree = match x.degree {
        Some(v) if !(v.is_finite() && (0.0..=1.0).contains(&v)) => {
            return Err(r.invalid("sim.degree", format!("{v} must be in [0, 1]")));
        }
        v => v,
    };
    let demo = match x.demo.as_deref() {
        None | Some("simulator") => DemoSource::Simulator,
        Some("thesis") => DemoSource::Thesis,
        Some(p) => DemoSource::Path(r.path("sim.demo", p)),
    };
    let scene = match x.scene.as_deref() {
        None => crate::task::Scene::default(),
        Some(name) => crate::task::Scene::named(name).ok_or_else(|| {
            r.invalid(
                "sim.scene",
                format!("unknown scene '{name}'; use thesis (the thesis's own) or wide"),
            )
        })?,
    };
    let method_strs = x.methods.unwrap_or_else(|| {
        let o2a = match extractor_arch {
            Some(Arch::I3d) => ["o2a_mixed_5c", "o2a_logits"],
            _ => ["o2a_pool5", "o2a_fc6"],
        };
        o2a.iter()
            .chain(&["baseline_1", "baseline_2", "oracle"])
            .map(|s| s.to_string())
            .collect()
    });
    let methods = resolve_methods(r, "sim.methods", &method_strs, extractor_arch)?;
    let reward = x.reward.unwrap_or(RewardMode::Sparse);
    let frame_cnn = resolve_frame_cnn(r, x.frame_cnn.unwrap_or_default(), "sim.frame_cnn")?;
    let episodes = r.range("sim.episodes", x.episodes.unwrap_or(20), 1, 100_000)?;
    let runs = r.range("sim.runs", x.runs.unwrap_or(10), 1, 10_000)?;
    // Table 4.4 over the file's values, checked by the learner's own rule;
    // the noise decays over the run's episodes unless the file says otherwise.
    let ddpg = DdpgConfig::from_raw(&d, episodes);
    ddpg.validate().map_err(|e| match e {
        o2a_learners::LearnError::Hyper { field, message } => {
            r.invalid(&format!("ddpg.{field}"), message)
        }
        other => r.invalid("ddpg", other.to_string()),
    })?;
    Ok(SimSpec {
        task,
        shift,
        degree,
        demo,
        scene,
        runs,
        episodes,
        steps: x
            .steps
            .map(|s| r.range("sim.steps", s, 2, 100_000))
            .transpose()?,
        top_k: r.range("sim.top_k", x.top_k.unwrap_or(2), 1, runs)?,
        reward,
        dense_frames: r.range("sim.dense_frames", x.dense_frames.unwrap_or(16), 1, 256)?,
        state: x.state.unwrap_or(StateMode::Proprio),
        render_size: r.range("sim.render_size", x.render_size.unwrap_or(112), 16, 512)?,
        threads: r.range("sim.threads", x.threads.unwrap_or(2), 1, 256)?,
        methods,
        frame_cnn,
        ddpg,
        extents: {
            let e = x.extents.unwrap_or_else(|| vec![0.2, 0.4, 0.6, 0.8, 1.0]);
            if e.is_empty()
                || e.iter()
                    .any(|v| !(v.is_finite() && (0.0..=1.0).contains(v)))
            {
                return Err(r.invalid(
                    "sim.extents",
                    format!("{e:?}: list fractions in [0, 1], e.g. [0.2, 0.4, 0.6, 0.8, 1.0]"),
                ));
            }
            e
        },
    })
}

/// The reward methods listed at `field` (`sim.methods`, `sto.methods`):
/// names checked, I3D taps without an I3D extractor scored by the installed
/// Kinetics-400 I3D, taps checked against the extractor, no duplicates.
pub(super) fn resolve_methods(
    r: &Resolver<'_>,
    field: &str,
    method_strs: &[String],
    extractor_arch: Option<Arch>,
) -> Result<Vec<SimMethod>, ConfigError> {
    let names: Vec<String> = SimMethod::NAMES.iter().map(|s| s.to_string()).collect();
    if method_strs.is_empty() {
        return Err(r.invalid(
            field,
            "list at least one method such as o2a_pool5 or oracle",
        ));
    }
    let mut methods = Vec::new();
    for (i, m) in method_strs.iter().enumerate() {
        let method = SimMethod::parse(m).ok_or_else(|| {
            r.invalid(
                &format!("{field}.{i}"),
                format!("unknown method '{m}'{}", suggestion(m, &names)),
            )
        })?;
        let method = match (method, extractor_arch) {
            // I3D taps need no section: the installed Kinetics-400 I3D scores them.
            (SimMethod::O2a(t) | SimMethod::BaselineR(t), _)
                if t.iter().all(|t| t.arch() == Arch::I3d) && extractor_arch != Some(Arch::I3d) =>
            {
                if m.starts_with("baseline_r") {
                    SimMethod::BaselineR(t)
                } else {
                    SimMethod::O2a(t)
                }
            }
            (SimMethod::O2a(_) | SimMethod::BaselineR(_), None) => {
                return Err(r.missing(
                    "extractor",
                    format!("method '{m}' needs an `extractor:` section (arch, profile, weights)"),
                ));
            }
            // `baseline_r` is the architecture's first action-vector tap with random weights.
            (SimMethod::BaselineR(_), Some(arch)) if m == "baseline_r" => {
                SimMethod::BaselineR(vec![default_tap(arch)])
            }
            (SimMethod::O2a(t) | SimMethod::BaselineR(t), Some(arch))
                if t.iter().any(|t| !Tap::of(arch).contains(t)) =>
            {
                let names: Vec<&str> = Tap::of(arch).iter().map(|t| t.name()).collect();
                return Err(r.invalid(
                    &format!("{field}.{i}"),
                    format!(
                        "'{m}' uses a tap the extractor ({}) does not have; its taps are {}",
                        arch.name(),
                        names.join(", ")
                    ),
                ));
            }
            (method, _) => method,
        };
        if methods.contains(&method) {
            return Err(r.invalid(&format!("{field}.{i}"), format!("'{m}' is listed twice")));
        }
        methods.push(method);
    }
    Ok(methods)
}

/// A frame CNN section (`sim.frame_cnn`, a leaderboard entry's `frame_cnn`)
/// at the field path `at`.
pub(super) fn resolve_frame_cnn(
    r: &Resolver<'_>,
    fc: RawFrameCnn,
    at: &str,
) -> Result<FrameCnnSpec, ConfigError> {
    let fc_arch = fc.arch.unwrap_or_default();
    if fc_arch == FrameArch::EfficientnetLite0 && (fc.width_div.is_some() || fc.size.is_some()) {
        return Err(r.invalid(
            at,
            "width_div and size apply to arch: vgg; EfficientNet-Lite0 runs at its own widths on 224x224 frames",
        ));
    }
    let fc_weights = match (fc.weights.as_deref(), fc_arch) {
        (None, FrameArch::EfficientnetLite0) => WeightsSpec::File {
            path: o2a_core::installed_weights(EFFICIENTNET_INSTALLED_FILE),
        },
        (Some("random"), FrameArch::EfficientnetLite0) => {
            return Err(r.invalid(
                &format!("{at}.weights"),
                "random weights are for arch: vgg; leave weights out for the installed ImageNet EfficientNet-Lite0",
            ));
        }
        (None | Some("random"), FrameArch::Vgg) => WeightsSpec::Random {
            seed: fc.weights_seed.unwrap_or(0),
        },
        (Some(p), _) => WeightsSpec::File {
            path: r.path(&format!("{at}.weights"), p),
        },
    };
    Ok(FrameCnnSpec {
        arch: fc_arch,
        weights: fc_weights,
        width_div: r.range(&format!("{at}.width_div"), fc.width_div.unwrap_or(8), 1, 64)?,
        size: r.range(&format!("{at}.size"), fc.size.unwrap_or(112), 32, 512)?,
    })
}

pub(super) fn resolve_extractor(
    r: &Resolver<'_>,
    x: RawExtractor,
    at: &str,
) -> Result<ExtractorSpec, ConfigError> {
    let arch = x.arch.unwrap_or(Arch::C3d);
    let weights = match x.weights.as_deref() {
        None if arch == Arch::I3d => WeightsSpec::File {
            path: o2a_core::installed_weights(I3D_INSTALLED_FILE),
        },
        None => {
            return Err(r.missing(
                &format!("{at}.weights"),
                "set `weights: random` (Baseline-R) or a weights file",
            ));
        }
        Some("random") => WeightsSpec::Random {
            seed: x.weights_seed.unwrap_or(0),
        },
        Some(p) => {
            if x.weights_seed.is_some() {
                return Err(r.invalid(
                    &format!("{at}.weights_seed"),
                    "only applies to `weights: random`; remove it",
                ));
            }
            WeightsSpec::File {
                path: r.path(&format!("{at}.weights"), p),
            }
        }
    };
    let layer_strs = x
        .layers
        .unwrap_or_else(|| vec![default_tap(arch).name().into()]);
    if layer_strs.is_empty() {
        return Err(r.invalid(
            &format!("{at}.layers"),
            format!("list at least one tap such as {}", default_tap(arch).name()),
        ));
    }
    let mut layers = Vec::new();
    for (i, s) in layer_strs.iter().enumerate() {
        let mut taps = Vec::new();
        for part in s.split('+') {
            let part = part.trim();
            let tap = Tap::parse(part).ok_or_else(|| {
                let names: Vec<String> = Tap::ALL.iter().map(|t| t.name().to_string()).collect();
                r.invalid(
                    &format!("{at}.layers.{i}"),
                    format!("unknown tap '{part}'{}", suggestion(part, &names)),
                )
            })?;
            if !Tap::of(arch).contains(&tap) {
                let names: Vec<&str> = Tap::of(arch).iter().map(|t| t.name()).collect();
                return Err(r.invalid(
                    &format!("{at}.layers.{i}"),
                    format!(
                        "'{part}' is not a tap of {}; use {}",
                        arch.name(),
                        names.join(", ")
                    ),
                ));
            }
            if taps.contains(&tap) {
                return Err(r.invalid(
                    &format!("{at}.layers.{i}"),
                    format!("'{part}' repeated in '{s}'"),
                ));
            }
            taps.push(tap);
        }
        layers.push(taps);
    }
    Ok(ExtractorSpec {
        arch,
        profile: x.profile.unwrap_or(Profile::Paper),
        weights,
        num_classes: r.range(
            &format!("{at}.num_classes"),
            x.num_classes.unwrap_or(match arch {
                Arch::C3d => 101,
                Arch::I3d => 400,
            }),
            1,
            100_000,
        )?,
        // C3D halves time four times (16, as o2a-model's C3dConfig::validate
        // checks); I3D needs 9 (o2a-model's i3d::MIN_FRAMES). Checked here so
        // `o2a validate` catches it, not the run.
        frames: r.range(
            &format!("{at}.frames"),
            x.frames.unwrap_or(16),
            match arch {
                Arch::C3d => 16,
                Arch::I3d => 9,
            },
            64,
        )?,
        size: x
            .size
            .map(|s| r.range(&format!("{at}.size"), s, 32, 256))
            .transpose()?,
        layers,
        mean: match x.mean {
            Some(m) if m.iter().any(|v| !v.is_finite()) => {
                return Err(r.invalid(&format!("{at}.mean"), "values must be finite numbers"));
            }
            m => m,
        },
        scale: match x.scale {
            Some(v) if !(v.is_finite() && v > 0.0) => {
                return Err(r.invalid(
                    &format!("{at}.scale"),
                    format!("{v} must be a positive number (255 gives pixels in [0, 1])"),
                ));
            }
            v => v,
        },
        backend: x.backend.unwrap_or_default(),
        precision: match (x.precision.unwrap_or_default(), x.backend) {
            (Precision::Bf16, Some(Backend::Candle)) => {
                return Err(r.invalid(
                    &format!("{at}.precision"),
                    "bf16 runs on oneDNN only; use backend: auto or onednn, or precision: f32",
                ));
            }
            (p, _) => p,
        },
    })
}

impl Experiment {
    /// The resolved configuration as YAML, saved next to the results.
    pub fn to_yaml(&self) -> String {
        yaml_serde::to_string(self).unwrap_or_else(|e| format!("# cannot serialise: {e}\n"))
    }

    /// Reads back what [`Experiment::to_yaml`] wrote (a run's `config.yaml`),
    /// as the typed experiment; `path` names the file in the error.
    pub fn from_resolved_yaml(
        path: &std::path::Path,
        text: &str,
    ) -> Result<Experiment, ConfigError> {
        yaml_serde::from_str(text).map_err(|e| ConfigError::Resolved {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Human-readable plan, for `--dry-run`.
    pub fn plan(&self) -> BTreeMap<&'static str, String> {
        let mut plan = BTreeMap::new();
        plan.insert("kind", self.kind().name().to_string());
        plan.insert("seed", self.seed.to_string());
        if let Some(x) = &self.extractor {
            plan.insert(
                "vectors",
                x.layers
                    .iter()
                    .map(|l| layer_name(l))
                    .collect::<Vec<_>>()
                    .join(", "),
            );
        }
        if let Some(l) = self.leaderboard() {
            let names = |v: Vec<&str>| v.join(", ");
            plan.insert(
                "leaderboard grid",
                format!(
                    "tasks {}; shifts {}; demos {:?}; {} extents x {} trials",
                    names(l.tasks.iter().map(|t| t.name()).collect()),
                    names(l.shifts.iter().map(|s| s.name()).collect()),
                    l.demos,
                    l.extents.len(),
                    l.trials_per_extent
                ),
            );
            plan.insert(
                "leaderboard rows",
                names(
                    l.extractors
                        .iter()
                        .flat_map(|e| e.rows())
                        .map(|(n, _)| n)
                        .collect::<Vec<_>>()
                        .iter()
                        .map(String::as_str)
                        .collect(),
                ),
            );
        }
        plan.insert(
            "clustering",
            format!(
                "k-means n_init={} max_iter={} tol={} over {} clustering seeds",
                self.analysis.kmeans.n_init,
                self.analysis.kmeans.max_iter,
                self.analysis.kmeans.tol,
                self.analysis.clustering_seeds
            ),
        );
        plan
    }
}
