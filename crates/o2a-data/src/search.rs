//! The data search path: `$O2A_DATA`, then `data/`, then `../shared/data`,
//! each tried relative to the current directory and its ancestors, so the
//! binary, the tests (run from a crate folder) and CI all find
//! `../shared/data/thesis-demos` beside the checkout.

use std::path::{Path, PathBuf};

use crate::DataError;

/// Candidate roots in search order.
pub fn search_roots() -> Vec<PathBuf> {
    let mut roots = Vec::new();
    if let Some(v) = std::env::var_os("O2A_DATA") {
        roots.extend(std::env::split_paths(&v));
    }
    if let Ok(cwd) = std::env::current_dir() {
        for a in cwd.ancestors() {
            roots.push(a.join("data"));
            if let Some(p) = a.parent() {
                roots.push(p.join("shared").join("data"));
            }
        }
    }
    roots
}

/// Finds the folder `name` (e.g. `thesis-demos`) on the search path.
pub fn find_data(name: &str) -> Result<PathBuf, DataError> {
    find_in(name, &search_roots())
}

pub fn find_in(name: &str, roots: &[PathBuf]) -> Result<PathBuf, DataError> {
    roots
        .iter()
        .map(|r| r.join(name))
        .find(|p| p.is_dir())
        .ok_or_else(|| DataError::NotFound {
            name: name.to_string(),
            searched: roots
                .iter()
                .take(6)
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// For tests that read the real thesis demonstrations: the folder, or `None`
/// with a loud note on stderr when this checkout has no `../shared/data`
/// beside it (set `O2A_REQUIRE_DATA=1` to make that a failure instead).
pub fn thesis_demos_for_tests() -> Option<PathBuf> {
    data_for_tests("thesis-demos")
}

/// As [`thesis_demos_for_tests`], for any folder on the data search path
/// (e.g. `thesis-real-robot-demos`).
pub fn data_for_tests(name: &str) -> Option<PathBuf> {
    match find_data(name) {
        Ok(p) => Some(p),
        Err(e) if std::env::var_os("O2A_REQUIRE_DATA").is_some() => panic!("{e}"),
        Err(e) => {
            eprintln!("SKIPPED (real data absent): {e}");
            None
        }
    }
}

/// `true` when `p` names a video file by its extension.
pub fn is_video_file(p: &Path) -> bool {
    matches!(
        p.extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref(),
        Some("avi" | "mp4" | "mkv" | "mov" | "webm")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_root_holding_the_name_wins() {
        let a = tempfile::tempdir().unwrap();
        let b = tempfile::tempdir().unwrap();
        std::fs::create_dir(b.path().join("set")).unwrap();
        let roots = vec![a.path().to_path_buf(), b.path().to_path_buf()];
        assert_eq!(find_in("set", &roots).unwrap(), b.path().join("set"));
        std::fs::create_dir(a.path().join("set")).unwrap();
        assert_eq!(find_in("set", &roots).unwrap(), a.path().join("set"));
        let err = find_in("nope", &roots).unwrap_err().to_string();
        assert!(
            err.contains("dataset 'nope' not found") && err.contains("O2A_DATA"),
            "{err}"
        );
    }

    #[test]
    fn thesis_demos_are_found_from_a_crate_folder() {
        // cargo runs tests from crates/o2a-data; ../shared/data is beside the checkout.
        let Some(p) = thesis_demos_for_tests() else {
            return;
        };
        assert!(p.join("push").is_dir() && p.join("reach").is_dir());
    }
}
