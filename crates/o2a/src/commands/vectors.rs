//! `o2a analyze` and `o2a extract`: a researcher's own videos and vectors.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};

use o2a_experiment::{Arch, Tap};

use crate::cli::{AnalyzeArgs, ExtractArgs};
use crate::progress::bar;
use o2a_runner::{Progress, RunOptions};

pub fn analyze(args: AnalyzeArgs) -> Result<ExitCode> {
    let AnalyzeArgs {
        vectors,
        labels,
        k,
        seeds,
        out,
    } = args;
    if seeds == 0 {
        bail!("--seeds 0: the ARI is averaged over clustering seeds; give at least 1");
    }
    if k == Some(0) || k == Some(1) {
        bail!(
            "--k {}: clustering by task needs at least 2 clusters",
            k.unwrap_or(0)
        );
    }
    analyze_vectors(&vectors, &labels, k, seeds, out)
}

fn analyze_vectors(
    vectors: &Path,
    labels: &Path,
    k: Option<usize>,
    seeds: u32,
    out: PathBuf,
) -> Result<ExitCode> {
    use o2a_experiment::*;
    let name = format!(
        "analyze_{}",
        vectors
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    );
    let exp = Experiment {
        name,
        description: format!("`o2a analyze` on {}", vectors.display()),
        produces: vec![],
        spec: Spec::Analysis,
        seed: 0,
        data: DataSpec {
            source: DataSource::Npy,
            path: None,
            classes: vec![],
            vectors: Some(vectors.to_path_buf()),
            labels: Some(labels.to_path_buf()),
            split: None,
        },
        extractor: None,
        analysis: AnalysisSpec {
            metrics: vec![Metric::Ari, Metric::Cosine, Metric::PcaAri],
            kmeans: KMeansSpec {
                k,
                ..KMeansSpec::default()
            },
            clustering_seeds: seeds,
            ..AnalysisSpec::default()
        },
        source_file: vectors.to_path_buf(),
    };
    let opts = RunOptions { results_root: out };
    let dir = o2a_runner::run_dir(&exp, &opts);
    // An analysis of given vectors is cheap: recompute rather than refuse.
    if dir.join("run.json").exists() {
        std::fs::remove_dir_all(&dir).with_context(|| format!("clearing {}", dir.display()))?;
    }
    let outcome = o2a_runner::analysis::run(&exp, &dir, &o2a_runner::NoProgress)?;
    println!("{}", outcome.table_md);
    println!("written: {}", outcome.dir.display());
    Ok(ExitCode::SUCCESS)
}

pub fn extract(args: ExtractArgs) -> Result<ExitCode> {
    use candle_core::{Device, Tensor};
    use o2a_experiment::{ExtractorSpec, WeightsSpec};
    let ExtractArgs {
        arch,
        weights,
        weights_seed,
        profile,
        classes,
        frames,
        backend,
        precision,
        videos,
        layer,
        out,
        mean,
        scale,
    } = args;
    let mean: Option<[f32; 3]> = mean
        .as_deref()
        .map(|m| {
            o2a_model::weights::parse_rgb(m)
                .with_context(|| format!("--mean '{m}': expected three numbers r,g,b"))
        })
        .transpose()?;
    if let Some(s) = scale
        && !(s.is_finite() && s > 0.0)
    {
        anyhow::bail!("--scale {s}: must be a positive number (255 gives pixels in [0, 1])");
    }
    let arch_name = match arch {
        crate::cli::ArchArg::C3d => "c3d",
        crate::cli::ArchArg::I3d => "i3d",
    };
    let arch = Arch::from(arch);
    let weights = match (weights.as_deref(), arch) {
        (Some("random"), _) => WeightsSpec::Random { seed: weights_seed },
        (Some(p), _) => WeightsSpec::File { path: p.into() },
        (None, Arch::I3d) => WeightsSpec::File {
            path: o2a_core::installed_weights(o2a_model::i3d::INSTALLED_FILE),
        },
        (None, Arch::C3d) => bail!("--weights is required for c3d (a weights file, or random)"),
    };
    let default_tap = Tap::of(arch)[if arch == Arch::I3d { 1 } else { 0 }];
    let taps: Vec<Tap> = if layer.is_empty() {
        vec![default_tap]
    } else {
        layer.into_iter().map(Tap::from).collect()
    };
    if let Some(t) = taps.iter().find(|t| !Tap::of(arch).contains(t)) {
        let names: Vec<&str> = Tap::of(arch).iter().map(|t| t.name()).collect();
        bail!(
            "--layer {} is not a tap of {arch_name}; use {}",
            t.name(),
            names.join(", ")
        );
    }
    let spec = ExtractorSpec {
        arch,
        profile: profile.into(),
        weights,
        num_classes: classes.unwrap_or(match arch {
            Arch::C3d => 101,
            Arch::I3d => o2a_model::i3d::KINETICS_CLASSES,
        }),
        frames,
        size: None,
        layers: vec![taps.clone()],
        mean,
        scale,
        backend: backend.into(),
        precision: precision.into(),
    };
    let device = Device::Cpu;
    let (net, pre) = o2a_model::extractor::build(&spec, None, &device)?;
    let b = bar();
    b.start("extracting", videos.len() as u64);
    let mut rows = Vec::new();
    for v in &videos {
        let clip = o2a_data::read_frame_folder(v)?;
        let x = o2a_model::clip_to_tensor(&clip, &pre, &device)?.unsqueeze(0)?;
        let row: Tensor = net.action_vector(&x, &taps)?;
        rows.push(row.flatten_all()?.to_vec1::<f32>()?);
        b.inc();
    }
    b.finish();
    let width = rows.first().map(|r| r.len()).unwrap_or(0);
    let flat: Vec<f32> = rows.into_iter().flatten().collect();
    let m = ndarray::Array2::from_shape_vec((videos.len(), width), flat)?;
    o2a_runner::npy::write_matrix(&out, &m)?;
    println!("wrote {} x {} to {}", videos.len(), width, out.display());
    Ok(ExitCode::SUCCESS)
}
