//! Weights I/O: safetensors (save/load) and PyTorch checkpoints in the
//! c3d-pytorch naming (`.pth`/`.pickle`, read by candle's pickle reader), both
//! checked against the architecture before use: a missing, extra or
//! mis-shaped tensor is listed, and a truncated file is an error, not a panic.

use std::collections::HashMap;
use std::path::Path;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;

use crate::c3d::C3dConfig;
use crate::{ModelError, Result};

fn werr(path: &Path, message: impl Into<String>) -> ModelError {
    ModelError::Weights {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Reads every tensor of a weights file, by extension: `.safetensors`, or
/// `.pth`/`.pt`/`.pickle`/`.pkl` (PyTorch).
pub fn read_tensors(path: &Path, device: &Device) -> Result<HashMap<String, Tensor>> {
    if !path.is_file() {
        let hint = if path.file_name().and_then(|n| n.to_str()) == Some(crate::i3d::INSTALLED_FILE)
        {
            ": the Kinetics-400 I3D is installed by `make setup` (scripts/setup)"
        } else {
            ""
        };
        return Err(werr(path, format!("file not found{hint}")));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "safetensors" => {
            // Read into memory (not mmap) so a file truncated under us cannot fault.
            let bytes = std::fs::read(path).map_err(|e| werr(path, e.to_string()))?;
            check_sidecar(path, &bytes)?;
            candle_core::safetensors::load_buffer(&bytes, device).map_err(|e| {
                werr(
                    path,
                    format!("not a valid safetensors file ({e}); re-download or re-save it"),
                )
            })
        }
        "pth" | "pt" | "pickle" | "pkl" => {
            let mut head = [0u8; 4];
            {
                use std::io::Read as _;
                let mut f = std::fs::File::open(path).map_err(|e| werr(path, e.to_string()))?;
                let n = f.read(&mut head).map_err(|e| werr(path, e.to_string()))?;
                if n < 4 {
                    return Err(werr(path, "truncated: too short for a PyTorch checkpoint"));
                }
            }
            let v = if head == *b"PK\x03\x04" {
                // torch >= 1.6: a zip archive, read by candle.
                candle_core::pickle::read_all(path)
                    .map_err(|e| werr(path, format!("not a readable PyTorch checkpoint ({e})")))?
            } else {
                // torch < 1.6 (c3d-pytorch's `c3d.pickle`): consecutive pickles.
                let bytes = std::fs::read(path).map_err(|e| werr(path, e.to_string()))?;
                crate::legacy_pth::read(&bytes).map_err(|m| werr(path, m))?
            };
            v.into_iter()
                .map(|(k, t)| {
                    // Checkpoints saved from nn.DataParallel prefix names with "module.".
                    let k = k.strip_prefix("module.").map(str::to_string).unwrap_or(k);
                    Ok((k, t.to_device(device)?.to_dtype(DType::F32)?))
                })
                .collect()
        }
        _ => Err(werr(
            path,
            format!("unknown weights format '.{ext}'; use .safetensors or .pth/.pickle"),
        )),
    }
}

/// Installed weights (`o2a pretrain --install W`) have a sidecar `W.yaml`
/// with their sha256; a file that no longer matches it is refused.
fn check_sidecar(path: &Path, bytes: &[u8]) -> Result<()> {
    let side = path.with_extension("yaml");
    let Ok(text) = std::fs::read_to_string(&side) else {
        return Ok(());
    };
    let Some(want) = text
        .lines()
        .find_map(|l| l.strip_prefix("sha256:"))
        .map(|v| v.trim().to_string())
    else {
        return Ok(());
    };
    let got = o2a_core::results::sha256_hex(bytes);
    if got != want {
        return Err(werr(
            path,
            format!(
                "sha256 {got} does not match {} ({want}); restore the file (git checkout) or regenerate it with `make pretrain`",
                side.display()
            ),
        ));
    }
    Ok(())
}

/// Checks names and shapes against `config`; lists every difference.
pub fn check_tensors(
    path: &Path,
    config: &C3dConfig,
    tensors: &HashMap<String, Tensor>,
) -> Result<()> {
    check_shapes(
        path,
        &config.param_shapes(),
        tensors,
        &format!(
            "C3D with NC={} (fc {}, channels {:?})",
            config.num_classes, config.fc, config.channels
        ),
    )
}

/// Checks `tensors` against the named shapes `want`; the error lists every
/// missing, mis-shaped and unexpected tensor.
pub fn check_shapes(
    path: &Path,
    want: &std::collections::BTreeMap<String, Vec<usize>>,
    tensors: &HashMap<String, Tensor>,
    what: &str,
) -> Result<()> {
    let mut problems = Vec::new();
    for (name, shape) in want {
        match tensors.get(name) {
            None => problems.push(format!("missing {name} {shape:?}")),
            Some(t) if t.dims() != shape.as_slice() => {
                problems.push(format!("{name}: expected {shape:?}, found {:?}", t.dims()))
            }
            Some(_) => {}
        }
    }
    let mut extra: Vec<_> = tensors
        .keys()
        .filter(|k| !want.contains_key(*k))
        .cloned()
        .collect();
    extra.sort();
    for name in extra {
        problems.push(format!("unexpected {name} {:?}", tensors[&name].dims()));
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(werr(
            path,
            format!("does not match {what}:\n  {}", problems.join("\n  ")),
        ))
    }
}

/// Loads and checks a weights file, returning a builder for [`crate::C3d::new`].
pub fn load_var_builder(
    path: &Path,
    config: &C3dConfig,
    device: &Device,
) -> Result<VarBuilder<'static>> {
    let tensors = read_tensors(path, device)?;
    check_tensors(path, config, &tensors)?;
    check_finite(path, &tensors)?;
    Ok(VarBuilder::from_tensors(tensors, DType::F32, device))
}

/// Fails on a tensor holding NaN or infinite values.
pub fn check_finite(path: &Path, tensors: &HashMap<String, Tensor>) -> Result<()> {
    for (name, t) in tensors {
        let bad = t
            .flatten_all()?
            .to_vec1::<f32>()?
            .iter()
            .any(|v| !v.is_finite());
        if bad {
            return Err(werr(
                path,
                format!("tensor {name} contains NaN or infinite values"),
            ));
        }
    }
    Ok(())
}

/// Saves tensors as safetensors, atomically.
pub fn save_safetensors(path: &Path, tensors: &HashMap<String, Tensor>) -> Result<()> {
    save_safetensors_with(path, tensors, HashMap::new())
}

/// Saves tensors as safetensors with string metadata (the header's
/// `__metadata__`, e.g. the input normalisation), atomically.
pub fn save_safetensors_with(
    path: &Path,
    tensors: &HashMap<String, Tensor>,
    metadata: HashMap<String, String>,
) -> Result<()> {
    let tmp = path.with_extension("safetensors.tmp");
    let meta = (!metadata.is_empty()).then_some(metadata);
    let mut sorted: Vec<(&String, &Tensor)> = tensors.iter().collect();
    sorted.sort_by(|a, b| a.0.cmp(b.0));
    safetensors::serialize_to_file(sorted, meta, &tmp).map_err(|e| werr(path, e.to_string()))?;
    std::fs::rename(&tmp, path).map_err(|e| werr(path, e.to_string()))
}

/// Metadata key of the input normalisation a network was trained with:
/// `mean=R,G,B;scale=S` (`mean=` absent when there was none). One key,
/// because the safetensors writer orders metadata by a randomly seeded hash
/// map: two keys would make the same weights different files.
pub const META_NORMALISATION: &str = "o2a.input_normalisation";

/// The `__metadata__` of a safetensors file (empty for other formats or
/// when the file has none).
pub fn read_metadata(path: &Path) -> Result<HashMap<String, String>> {
    let is_st = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("safetensors"));
    if !is_st {
        return Ok(HashMap::new());
    }
    let bytes = std::fs::read(path).map_err(|e| werr(path, e.to_string()))?;
    let (_, meta) = safetensors::SafeTensors::read_metadata(&bytes)
        .map_err(|e| werr(path, format!("not a valid safetensors file ({e})")))?;
    Ok(meta.metadata().clone().unwrap_or_default())
}

/// Three comma-separated numbers `r,g,b` (a per-channel mean).
pub fn parse_rgb(s: &str) -> Option<[f32; 3]> {
    let v: Vec<f32> = s
        .split(',')
        .map(|x| x.trim().parse::<f32>().ok().filter(|v| v.is_finite()))
        .collect::<Option<_>>()?;
    v.try_into().ok()
}

/// The input normalisation `(mean, scale)` recorded in weights metadata.
pub fn normalisation_metadata(
    path: &Path,
    meta: &HashMap<String, String>,
) -> Result<(Option<[f32; 3]>, Option<f32>)> {
    // Files from the first version of this code carried two keys.
    let legacy = match (meta.get("o2a.mean"), meta.get("o2a.scale")) {
        (Some(m), Some(s)) => Some(format!("mean={m};scale={s}")),
        (None, Some(s)) => Some(format!("scale={s}")),
        _ => None,
    };
    let Some(text) = meta.get(META_NORMALISATION).or(legacy.as_ref()) else {
        return Ok((None, None));
    };
    let bad = |what: &str| {
        werr(
            path,
            format!("metadata {META_NORMALISATION} '{text}': {what}; expected mean=R,G,B;scale=S"),
        )
    };
    let (mut mean, mut scale) = (None, None);
    for part in text.split(';').map(str::trim).filter(|p| !p.is_empty()) {
        match part.split_once('=') {
            Some(("mean", v)) => {
                mean = Some(parse_rgb(v).ok_or_else(|| bad("the mean needs 3 numbers"))?);
            }
            Some(("scale", v)) => {
                scale = Some(
                    v.trim()
                        .parse::<f32>()
                        .ok()
                        .filter(|v| v.is_finite() && *v > 0.0)
                        .ok_or_else(|| bad("the scale is not a positive number"))?,
                );
            }
            _ => return Err(bad(&format!("unknown part '{part}'"))),
        }
    }
    Ok((mean, scale))
}

/// Metadata recording an input normalisation, for [`save_safetensors_with`].
pub fn normalisation_to_metadata(mean: Option<[f32; 3]>, scale: f32) -> HashMap<String, String> {
    let mut v = String::new();
    if let Some([r, g, b]) = mean {
        v.push_str(&format!("mean={r},{g},{b};"));
    }
    v.push_str(&format!("scale={scale}"));
    HashMap::from([(META_NORMALISATION.to_string(), v)])
}

/// The preprocessing for a network: explicit `mean`/`scale` win; otherwise
/// those the weights file records; otherwise the thesis's default (no mean,
/// pixels in [0, 1]). An explicit value that differs from the file's is
/// logged as a warning: the network then sees inputs it was not trained on.
pub fn preprocess_for(
    weights: Option<&Path>,
    config: &C3dConfig,
    mean: Option<[f32; 3]>,
    scale: Option<f32>,
) -> Result<crate::Preprocess> {
    preprocess_with(
        weights,
        (config.frames, config.size),
        mean,
        scale,
        (None, 255.0),
    )
}

/// [`preprocess_for`] for any network's `(frames, size)`, with the
/// normalisation `fallback` used where neither the config nor the weights
/// file gives one (the thesis's: no mean, scale 255; I3D's: 127.5, 127.5).
pub fn preprocess_with(
    weights: Option<&Path>,
    (frames, size): (usize, usize),
    mean: Option<[f32; 3]>,
    scale: Option<f32>,
    fallback: (Option<[f32; 3]>, f32),
) -> Result<crate::Preprocess> {
    let (fm, fs) = match weights {
        Some(p) => normalisation_metadata(p, &read_metadata(p)?)?,
        None => (None, None),
    };
    if let (Some(p), Some(a), Some(b)) = (weights, mean, fm)
        && a != b
    {
        tracing::warn!(weights = %p.display(), config = ?a, file = ?b, "extractor.mean differs from the mean the weights were trained with");
    }
    if let (Some(p), Some(a), Some(b)) = (weights, scale, fs)
        && a != b
    {
        tracing::warn!(weights = %p.display(), config = a, file = b, "extractor.scale differs from the scale the weights were trained with");
    }
    let from_file = fm.is_some() || fs.is_some();
    let (mean, scale) = if mean.is_none() && scale.is_none() && !from_file {
        fallback
    } else {
        (mean.or(fm), scale.or(fs).unwrap_or(255.0))
    };
    Ok(crate::Preprocess {
        frames,
        size,
        mean,
        scale,
        ..Default::default()
    })
}
