//! Where `make setup` installs converted third-party weights (outside git):
//! `vendor/weights/` of the checkout. Searched as `$O2A_WEIGHTS` (a folder),
//! then `vendor/weights/` in the current directory and each of its ancestors,
//! so the binary, the tests (run from a crate folder) and CI find it.

use std::path::PathBuf;

/// The installed weights file `name`: the first that exists on the search
/// path, else where `make setup` would put it under the current directory
/// (so an error can name it).
pub fn installed_weights(name: &str) -> PathBuf {
    let mut candidates = Vec::new();
    if let Some(dir) = std::env::var_os("O2A_WEIGHTS") {
        candidates.push(PathBuf::from(dir).join(name));
    }
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    for a in cwd.ancestors() {
        candidates.push(a.join("vendor").join("weights").join(name));
    }
    candidates
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .unwrap_or_else(|| cwd.join("vendor").join("weights").join(name))
}
