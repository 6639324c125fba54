//! `.npy` input/output of vector matrices, and labels files.

use std::path::Path;

use ndarray::Array2;
use ndarray_npy::{ReadNpyExt, WriteNpyExt};

use crate::RunError;

fn input_err(path: &Path, message: impl Into<String>) -> RunError {
    RunError::Input {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Reads a 2-D `.npy` of f32 or f64 as f64 rows, refusing NaN/inf.
pub fn read_matrix(path: &Path) -> Result<Array2<f64>, RunError> {
    let open = || std::fs::File::open(path).map_err(|e| input_err(path, e.to_string()));
    let m = match Array2::<f64>::read_npy(open()?) {
        Ok(m) => m,
        Err(e64) => match Array2::<f32>::read_npy(open()?) {
            Ok(m) => m.mapv(f64::from),
            Err(_) => {
                return Err(input_err(
                    path,
                    format!(
                        "not a 2-D float32/float64 .npy matrix ({e64}); save with np.save(path, X.astype(np.float32))"
                    ),
                ));
            }
        },
    };
    if let Some((i, _)) = m.indexed_iter().find(|(_, v)| !v.is_finite()) {
        return Err(input_err(
            path,
            format!("row {} column {} is NaN or infinite", i.0, i.1),
        ));
    }
    Ok(m)
}

/// Writes f32 rows atomically.
pub fn write_matrix(path: &Path, m: &Array2<f32>) -> Result<(), RunError> {
    let mut bytes = Vec::new();
    m.write_npy(&mut bytes)
        .map_err(|e| input_err(path, e.to_string()))?;
    o2a_core::atomic::write_atomic(path, &bytes).map_err(|e| input_err(path, e.to_string()))
}

/// Reads one label per line (blank lines skipped); returns ids in order of
/// `classes` when given, else in order of first appearance, and the class names.
pub fn read_labels(path: &Path, classes: &[String]) -> Result<(Vec<usize>, Vec<String>), RunError> {
    let text = std::fs::read_to_string(path).map_err(|e| input_err(path, e.to_string()))?;
    let mut names: Vec<String> = classes.to_vec();
    let mut ids = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() {
            continue;
        }
        let id = match names.iter().position(|n| n == l) {
            Some(i) => i,
            None if classes.is_empty() => {
                names.push(l.to_string());
                names.len() - 1
            }
            None => {
                return Err(input_err(
                    path,
                    format!(
                        "line {}: label '{l}' is not one of data.classes ({})",
                        ln + 1,
                        classes.join(", ")
                    ),
                ));
            }
        };
        ids.push(id);
    }
    Ok((ids, names))
}

/// Writes an f32 array of any shape (C order) atomically.
pub fn write_array(path: &Path, shape: &[usize], data: &[f32]) -> Result<(), RunError> {
    let a = ndarray::ArrayD::from_shape_vec(shape.to_vec(), data.to_vec())
        .map_err(|e| input_err(path, e.to_string()))?;
    let mut bytes = Vec::new();
    a.write_npy(&mut bytes)
        .map_err(|e| input_err(path, e.to_string()))?;
    o2a_core::atomic::write_atomic(path, &bytes).map_err(|e| input_err(path, e.to_string()))
}
