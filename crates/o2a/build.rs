//! Names the commit the binary is compiled from (`O2A_BUILD_COMMIT`, read by
//! `main` into `o2a_core::program`), so `run.json` can tell a result of the
//! checkout's code from one of a binary built elsewhere.

use std::path::Path;

include!("../o2a-core/src/git.rs");

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let commit = checkout_commit(&root, &BUILD_SOURCES).unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=O2A_BUILD_COMMIT={commit}");
    // Again when a compiled source changes (a directory is scanned whole)
    // or HEAD moves: its file, the branch it names, the packed refs.
    for source in ["crates", "Cargo.toml", "Cargo.lock"] {
        println!("cargo:rerun-if-changed={}", root.join(source).display());
    }
    let mut refs = vec!["HEAD".to_string(), "packed-refs".to_string()];
    refs.extend(git_in(&root, &["symbolic-ref", "-q", "HEAD"]));
    for r in refs {
        let Some(path) = git_in(
            &root,
            &["rev-parse", "--path-format=absolute", "--git-path", &r],
        ) else {
            continue;
        };
        if Path::new(&path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    }
}
