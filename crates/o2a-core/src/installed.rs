//! Where `make setup` installs converted third-party weights (outside git):
//! `vendor/weights/` of the checkout. Searched as `$O2A_WEIGHTS` (a folder),
//! then `vendor/weights/` in the current directory and each of its ancestors,
//! so the binary, the tests (run from a crate folder) and CI find it.
//! Found there, the path is relative to the current directory
//! (`vendor/weights/<name>` from a checkout's root), so a resolved config
//! that names it reads the same in every checkout.

use std::path::{Path, PathBuf};

/// The installed weights file `name`: the first that exists on the search
/// path, else where `make setup` would put it under the current directory
/// (so an error can name it).
pub fn installed_weights(name: &str) -> PathBuf {
    let here = Path::new("vendor").join("weights").join(name);
    if let Some(dir) = std::env::var_os("O2A_WEIGHTS") {
        let p = PathBuf::from(dir).join(name);
        if p.is_file() {
            return p;
        }
    }
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let mut up = PathBuf::new();
    for a in cwd.ancestors() {
        if a.join(&here).is_file() {
            return up.join(&here);
        }
        up.push("..");
    }
    here
}

#[cfg(test)]
mod tests {
    use super::*;

    /// From a crate folder (where tests run) the checkout's weights are two
    /// folders up, named without the machine's path to the checkout.
    #[test]
    fn found_weights_are_named_relative_to_the_current_directory() {
        let name = "o2a_test_missing.safetensors";
        assert_eq!(
            installed_weights(name),
            Path::new("vendor/weights").join(name)
        );
        let dir = std::env::current_dir().unwrap();
        let (up, found) = dir
            .ancestors()
            .enumerate()
            .find_map(|(i, a)| {
                let v = a.join("vendor/weights");
                let f = std::fs::read_dir(&v)
                    .ok()?
                    .filter_map(|e| e.ok())
                    .find(|e| e.path().extension().is_some_and(|x| x == "safetensors"))?;
                Some((i, f.file_name().to_string_lossy().into_owned()))
            })
            .expect("make setup installs vendor/weights/");
        let p = installed_weights(&found);
        assert!(p.is_relative() && p.is_file(), "{}", p.display());
        assert_eq!(p.components().filter(|c| c.as_os_str() == "..").count(), up);
    }
}
