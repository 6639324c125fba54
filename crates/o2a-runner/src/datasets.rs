//! Generated stand-in datasets on demand: found on the data search path, or
//! generated once into `data/<name>/` (built in a temporary folder and
//! renamed, so an interrupted generation never looks complete); the real
//! thesis demonstrations, checked against their manifest.

use std::path::{Path, PathBuf};

use crate::{Progress, RunError};

/// Seed of the canonical SynthLMD (the one experiments and reports use).
pub const SYNTH_LMD_SEED: u64 = 0;

/// The stand-in dataset `name` as the data search path finds it, generated
/// first into `data/<name>` (relative to the current directory) when the
/// path has none.
fn ensure(
    name: &str,
    generate: impl FnOnce(&Path) -> Result<(), RunError>,
) -> Result<PathBuf, RunError> {
    ensure_in(
        name,
        Path::new("data"),
        &o2a_data::search::search_roots(),
        generate,
    )
}

/// [`ensure`] with the folder it generates into and the search roots given.
/// The path returned is the one the roots find either way, so the run that
/// generated a set names it as every later run does (its tables once said
/// `data/synth-lmd` where later runs said `synth-lmd`).
fn ensure_in(
    name: &str,
    into: &Path,
    roots: &[PathBuf],
    generate: impl FnOnce(&Path) -> Result<(), RunError>,
) -> Result<PathBuf, RunError> {
    if let Ok(p) = o2a_data::search::find_in(name, roots) {
        return Ok(p);
    }
    let dest = into.join(name);
    generate(&dest)?;
    Ok(o2a_data::search::find_in(name, roots).unwrap_or(dest))
}

/// SynthLMD's folder, generating it into `data/synth-lmd` if it is absent.
pub fn ensure_synth_lmd(progress: &dyn Progress) -> Result<PathBuf, RunError> {
    ensure("synth-lmd", |dest| {
        generate_synth_lmd_into(dest, SYNTH_LMD_SEED, progress).map(drop)
    })
}

/// Runs `fill` on a temporary sibling of `dest`, then renames it to `dest`,
/// so an interrupted generation never looks complete.
fn generate_atomically<T>(
    dest: &Path,
    fill: impl FnOnce(&Path) -> Result<T, RunError>,
) -> Result<T, RunError> {
    if dest.exists() {
        return Err(RunError::Input {
            path: dest.to_path_buf(),
            message: "already exists; delete it to regenerate".into(),
        });
    }
    let parent = dest.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(RunError::io(parent))?;
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let out = fill(&tmp)?;
    std::fs::rename(&tmp, dest).map_err(RunError::io(dest))?;
    Ok(out)
}

/// Generates SynthLMD into `dest` atomically (temporary sibling, then rename).
pub fn generate_synth_lmd_into(
    dest: &Path,
    seed: u64,
    progress: &dyn Progress,
) -> Result<Vec<o2a_envs::generate::VideoMeta>, RunError> {
    let metas = generate_atomically(dest, |tmp| {
        progress.start("generating SynthLMD (stand-in for LMD)", 51);
        let m = o2a_envs::generate::generate_synth_lmd(tmp, seed, 112, |_, _| progress.inc())?;
        progress.finish();
        Ok(m)
    })?;
    tracing::info!(dest = %dest.display(), videos = metas.len(), "generated SynthLMD");
    Ok(metas)
}

/// Seed of the supplementary set (not SynthLMD's, so no video is shared).
pub const SYNTH_SUP_SEED: u64 = 1;

/// The supplementary two-class set of appendix 6.3 (move vs displace, 10
/// each), generating it into `data/synth-lmd-sup` if absent.
pub fn ensure_synth_sup(progress: &dyn Progress) -> Result<PathBuf, RunError> {
    ensure("synth-lmd-sup", |dest| {
        generate_atomically(dest, |tmp| {
            progress.start(
                "generating the supplementary set (stand-in for LMD_Sup)",
                20,
            );
            let m =
                o2a_envs::generate::generate_synth_sup(tmp, SYNTH_SUP_SEED, 112, 10, |_, _| {
                    progress.inc()
                })?;
            progress.finish();
            Ok(m)
        })
        .map(drop)
    })
}

/// Clips per class of the narrow manipulation set (8 classes x 4 viewpoints).
pub const NARROW_PER_CLASS: usize = 24;

/// Generates the narrow manipulation set (MIME stand-in) into `dest` atomically.
pub fn generate_narrow_into(
    dest: &Path,
    seed: u64,
    per_class: usize,
    progress: &dyn Progress,
) -> Result<Vec<o2a_envs::narrow::NarrowMeta>, RunError> {
    generate_atomically(dest, |tmp| {
        let total = o2a_envs::narrow::CLASSES.len() * per_class;
        progress.start(
            "generating the narrow manipulation set (stand-in for MIME)",
            total as u64,
        );
        let m =
            o2a_envs::narrow::generate_narrow(tmp, seed, per_class, 112, |_, _| progress.inc())?;
        progress.finish();
        Ok(m)
    })
}

/// The narrow manipulation set's folder, generating it into `data/narrow-manipulation` if absent.
pub fn ensure_narrow(progress: &dyn Progress) -> Result<PathBuf, RunError> {
    ensure("narrow-manipulation", |dest| {
        generate_narrow_into(dest, 0, NARROW_PER_CLASS, progress).map(drop)
    })
}

/// Clips per class of the canonical generic action set (issue: at least 100).
pub const GENERIC_PER_CLASS: usize = 100;

/// Generates the generic action set (UCF101 stand-in) into `dest` atomically.
pub fn generate_generic_into(
    dest: &Path,
    seed: u64,
    per_class: usize,
    progress: &dyn Progress,
) -> Result<Vec<o2a_envs::generic::ClipMeta>, RunError> {
    generate_atomically(dest, |tmp| {
        let total = o2a_envs::generic::CLASSES.len() * per_class;
        progress.start(
            "generating the generic action set (stand-in for UCF101)",
            total as u64,
        );
        let m =
            o2a_envs::generic::generate_generic(tmp, seed, per_class, 112, |_, _| progress.inc())?;
        progress.finish();
        Ok(m)
    })
}

/// The generic action set's folder, generating it into `data/generic-actions` if absent.
pub fn ensure_generic_actions(progress: &dyn Progress) -> Result<PathBuf, RunError> {
    ensure("generic-actions", |dest| {
        generate_generic_into(dest, 0, GENERIC_PER_CLASS, progress).map(drop)
    })
}

/// Checks a copy of the real thesis demonstrations at `root` against the
/// `thesis-demos` data manifest (sizes and sha256) before it is read.
pub fn verify_thesis_demos(root: &Path) -> Result<(), RunError> {
    if let Ok((mpath, manifest)) = o2a_data::manifest::find("thesis-demos") {
        let r = manifest.verify_or_err(root, &mpath)?;
        tracing::info!(
            files = r.checked,
            "thesis-demos verified against its manifest"
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_generated_set_is_named_as_the_search_path_finds_it_later() {
        let tmp = tempfile::tempdir().unwrap();
        let data = tmp.path().join("data");
        let roots = vec![tmp.path().join("elsewhere"), data.clone()];
        let mut generated = 0;
        let first = ensure_in("set", &data, &roots, |dest| {
            generated += 1;
            std::fs::create_dir_all(dest).unwrap();
            Ok(())
        })
        .unwrap();
        let second = ensure_in("set", &data, &roots, |_| panic!("generated twice")).unwrap();
        assert_eq!(generated, 1);
        assert_eq!(first, second);
        assert_eq!(first, data.join("set"));
        // A failed generation is the generator's error, and nothing is found.
        let e = ensure_in("other", &data, &roots, |dest| {
            Err(RunError::Input {
                path: dest.to_path_buf(),
                message: "no".into(),
            })
        });
        assert!(e.is_err());
    }
}
