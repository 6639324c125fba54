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
        return Err(werr(path, "file not found"));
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
            candle_core::safetensors::load_buffer(&bytes, device).map_err(|e| {
                werr(
                    path,
                    format!("not a valid safetensors file ({e}); re-download or re-save it"),
                )
            })
        }
        "pth" | "pt" | "pickle" | "pkl" => {
            let v = candle_core::pickle::read_all(path)
                .map_err(|e| werr(path, format!("not a readable PyTorch checkpoint ({e})")))?;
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
    let tmp = path.with_extension("safetensors.tmp");
    candle_core::safetensors::save(tensors, &tmp).map_err(|e| werr(path, e.to_string()))?;
    std::fs::rename(&tmp, path).map_err(|e| werr(path, e.to_string()))
}
