//! `o2a data`: dataset manifests, verification, fetching, generation.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};

use crate::cli::DataCommand;
use crate::progress::bar;

pub fn run(cmd: DataCommand) -> Result<ExitCode> {
    use o2a_data::manifest;
    match cmd {
        DataCommand::List => {
            let dir = manifest::manifests_dir().context("no data_manifests/ here or above")?;
            println!(
                "{:<14} {:<9} {:<10} {:<40} used by",
                "dataset", "kind", "files", "copy found"
            );
            for (_, m) in manifest::load_all(&dir)? {
                let copy = o2a_data::find_data(&m.name)
                    .map(|p| p.display().to_string())
                    .unwrap_or_else(|_| "-".into());
                let kind = if m.stand_in { "stand-in" } else { "real" };
                println!(
                    "{:<14} {:<9} {:<10} {:<40} {}",
                    m.name,
                    kind,
                    m.files.len(),
                    copy,
                    m.used_by.join("; ")
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        DataCommand::Verify { name, record } => {
            let (path, m) = manifest::find(&name)?;
            let root = o2a_data::find_data(&m.name).with_context(|| {
                format!("no copy of '{name}' found; {}", m.fetch.instructions.trim())
            })?;
            if record {
                println!("files:");
                for f in manifest::record_files(&root)? {
                    println!(
                        "  - {{path: {}, size: {}, sha256: {}}}",
                        f.path,
                        f.size.unwrap_or(0),
                        f.sha256.unwrap_or_default()
                    );
                }
                return Ok(ExitCode::SUCCESS);
            }
            let r = m.verify_or_err(&root, &path)?;
            println!(
                "{name}: {} files verified at {}{}",
                r.checked,
                root.display(),
                if r.unpinned.is_empty() {
                    String::new()
                } else {
                    format!(
                        " ({} without a recorded checksum: pin them with --record)",
                        r.unpinned.len()
                    )
                }
            );
            Ok(ExitCode::SUCCESS)
        }
        DataCommand::Generate { name, out, seed } => {
            let dest = out.unwrap_or_else(|| PathBuf::from("data").join(&name));
            let start = std::time::Instant::now();
            if name == "generic-actions" {
                let metas = o2a_runner::datasets::generate_generic_into(
                    &dest,
                    seed,
                    o2a_runner::datasets::GENERIC_PER_CLASS,
                    &bar(),
                )?;
                println!(
                    "{name}: {} clips of {} frames in {} ({:.1} s); split and variation in meta.tsv",
                    metas.len(),
                    o2a_envs::generic::FRAMES,
                    dest.display(),
                    start.elapsed().as_secs_f64()
                );
                return Ok(ExitCode::SUCCESS);
            }
            if name == "narrow-manipulation" {
                let metas = o2a_runner::datasets::generate_narrow_into(
                    &dest,
                    seed,
                    o2a_runner::datasets::NARROW_PER_CLASS,
                    &bar(),
                )?;
                println!(
                    "{name}: {} clips in {} ({:.1} s); split and viewpoint in meta.tsv",
                    metas.len(),
                    dest.display(),
                    start.elapsed().as_secs_f64()
                );
                return Ok(ExitCode::SUCCESS);
            }
            if name != "synth-lmd" {
                bail!(
                    "unknown generated dataset '{name}'; available: synth-lmd, generic-actions, narrow-manipulation"
                );
            }
            let metas = o2a_runner::datasets::generate_synth_lmd_into(&dest, seed, &bar())?;
            let frames: usize = metas.iter().map(|m| m.frames).sum();
            println!(
                "{name}: {} videos, {frames} frames in {} ({:.1} s); variations in meta.tsv",
                metas.len(),
                dest.display(),
                start.elapsed().as_secs_f64()
            );
            Ok(ExitCode::SUCCESS)
        }
        DataCommand::Fetch { name } => {
            let (path, m) = manifest::find(&name)?;
            if let Ok(root) = o2a_data::find_data(&m.name)
                && m.verify(&root).ok()
                && !m.files.is_empty()
            {
                println!("{name}: a verified copy is already at {}", root.display());
                return Ok(ExitCode::SUCCESS);
            }
            let dest = PathBuf::from("data").join(&m.name);
            let reachable = m.fetch.url.as_deref().is_some_and(|url| {
                std::process::Command::new("curl")
                    .args(["-sSfI", "--max-time", "20", url])
                    .output()
                    .is_ok_and(|o| o.status.success())
            });
            if !reachable || m.fetch.kind == "manual" {
                eprintln!(
                    "{name}: cannot download from here ({}).\nWhat to download: {}\nWhere to put it: {}\n{}\nThen run `o2a data verify {name}` (manifest: {}).",
                    if m.fetch.kind == "manual" {
                        "manual download"
                    } else {
                        "no network route to the host"
                    },
                    if m.urls.is_empty() {
                        "(not public)".to_string()
                    } else {
                        m.urls.join(", ")
                    },
                    dest.display(),
                    m.fetch.instructions.trim(),
                    path.display()
                );
                return Ok(ExitCode::from(1));
            }
            std::fs::create_dir_all(&dest)?;
            let url = m.fetch.url.clone().unwrap_or_default();
            let status = if m.fetch.kind == "git" {
                let src = dest.with_extension("src");
                std::process::Command::new("git")
                    .args(["clone", "--filter=blob:none", &url])
                    .arg(&src)
                    .status()?
            } else {
                let file = url.rsplit('/').next().unwrap_or("download");
                std::process::Command::new("curl")
                    .args(["-fL", "-o"])
                    .arg(dest.join(file))
                    .arg(&url)
                    .status()?
            };
            if !status.success() {
                bail!("download of {url} failed; {}", m.fetch.instructions.trim());
            }
            println!(
                "downloaded into {}; {}",
                dest.display(),
                m.fetch.instructions.trim()
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}
