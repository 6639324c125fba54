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

/// Checks an `.npy` header's shape and dtype against the file's size before
/// anything is allocated from it (a header claiming 1e8 x 1e8 would
/// otherwise abort the process on the allocation).
fn check_header(path: &Path) -> Result<(), RunError> {
    use std::io::Read as _;
    let size = std::fs::metadata(path)
        .map_err(|e| input_err(path, e.to_string()))?
        .len();
    let mut head = Vec::new();
    std::fs::File::open(path)
        .map_err(|e| input_err(path, e.to_string()))?
        .take(65_536 + 12)
        .read_to_end(&mut head)
        .map_err(|e| input_err(path, e.to_string()))?;
    let bad = |m: &str| {
        input_err(
            path,
            format!("{m}; save the matrix with np.save(path, X.astype(np.float32))"),
        )
    };
    if head.len() < 10 || &head[..6] != b"\x93NUMPY" {
        return Err(bad("not an .npy file (no \\x93NUMPY magic)"));
    }
    let (len, start) = match head[6] {
        1 => (u16::from_le_bytes([head[8], head[9]]) as usize, 10),
        2 | 3 if head.len() >= 12 => (
            u32::from_le_bytes([head[8], head[9], head[10], head[11]]) as usize,
            12,
        ),
        v => return Err(bad(&format!(".npy format version {v} is not supported"))),
    };
    let text = head
        .get(start..start + len)
        .map(|h| String::from_utf8_lossy(h).into_owned())
        .ok_or_else(|| bad("truncated .npy header"))?;
    let field = |key: &str| -> Option<String> {
        let at = text.find(&format!("'{key}':"))? + key.len() + 3;
        Some(text[at..].trim_start().to_string())
    };
    let descr = field("descr").ok_or_else(|| bad("the header has no 'descr'"))?;
    let item: u64 = match descr.get(..5) {
        Some("'<f4'") => 4,
        Some("'<f8'") => 8,
        _ => {
            return Err(bad(&format!(
                "dtype {} is not little-endian float32/float64",
                descr.split(',').next().unwrap_or("")
            )));
        }
    };
    let shape = field("shape").ok_or_else(|| bad("the header has no 'shape'"))?;
    let inner = shape
        .strip_prefix('(')
        .and_then(|s| s.split(')').next())
        .ok_or_else(|| bad("unreadable 'shape' in the header"))?;
    let dims: Vec<u64> = inner
        .split(',')
        .map(str::trim)
        .filter(|d| !d.is_empty())
        .map(|d| d.parse::<u64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad("unreadable 'shape' in the header"))?;
    if dims.len() != 2 {
        return Err(bad(&format!(
            "the array is {}-D (shape ({inner})); a matrix of one row per video is 2-D",
            dims.len()
        )));
    }
    let need = dims
        .iter()
        .try_fold(item, |a, &d| a.checked_mul(d))
        .ok_or_else(|| bad(&format!("shape ({inner}) overflows")))?;
    let have = size.saturating_sub((start + len) as u64);
    if need != have {
        return Err(bad(&format!(
            "the header says shape ({inner}) of {descr_short}, {need} bytes of data, but the file holds {have}: it is truncated or its header is wrong",
            descr_short = &descr[..5]
        )));
    }
    Ok(())
}

/// Reads a 2-D `.npy` of f32 or f64 as f64 rows, refusing NaN/inf.
pub fn read_matrix(path: &Path) -> Result<Array2<f64>, RunError> {
    check_header(path)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn npy(header: &str, data: &[u8]) -> Vec<u8> {
        let mut h = header.to_string();
        while (10 + h.len() + 1) % 64 != 0 {
            h.push(' ');
        }
        h.push('\n');
        let mut out = b"\x93NUMPY\x01\x00".to_vec();
        out.extend_from_slice(&(h.len() as u16).to_le_bytes());
        out.extend_from_slice(h.as_bytes());
        out.extend_from_slice(data);
        out
    }

    #[test]
    fn a_lying_header_is_refused_before_allocating() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("v.npy");
        // 1e8 x 1e8 float64 claimed, 16 bytes present (was: abort on allocation).
        std::fs::write(
            &p,
            npy(
                "{'descr': '<f8', 'fortran_order': False, 'shape': (100000000, 100000000), }",
                &[0; 16],
            ),
        )
        .unwrap();
        let e = read_matrix(&p).unwrap_err().to_string();
        assert!(e.contains("v.npy"), "{e}");
        assert!(
            e.contains("80000000000000000 bytes of data, but the file holds 16"),
            "{e}"
        );
        // 1-D and truncated files say so.
        std::fs::write(
            &p,
            npy(
                "{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }",
                &[0; 12],
            ),
        )
        .unwrap();
        assert!(read_matrix(&p).unwrap_err().to_string().contains("1-D"));
        std::fs::write(
            &p,
            npy(
                "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), }",
                &[0; 12],
            ),
        )
        .unwrap();
        assert!(
            read_matrix(&p)
                .unwrap_err()
                .to_string()
                .contains("truncated")
        );
        // A good one reads.
        let good: Vec<u8> = [1f32, 2.0, 3.0, 4.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        std::fs::write(
            &p,
            npy(
                "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), }",
                &good,
            ),
        )
        .unwrap();
        assert_eq!(read_matrix(&p).unwrap()[[1, 0]], 3.0);
    }
}
