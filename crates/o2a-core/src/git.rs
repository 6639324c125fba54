// Standard library only, and no inner attributes or doc (the module's doc is
// at `pub mod git` in lib.rs): the `o2a` binary's build script includes this
// file (`include!`).

/// What a build compiles: the workspace's crates and its manifest and lock.
/// A change elsewhere (scripts, READMEs, results) does not change the program.
pub const BUILD_SOURCES: [&str; 3] = [":(top)crates", ":(top)Cargo.toml", ":(top)Cargo.lock"];

/// The commit checked out at `dir`, with `+dirty` when a tracked file among
/// `pathspec` (git pathspecs; none: every tracked file) differs from it.
/// `None` outside a git checkout or without `git`.
pub fn checkout_commit(dir: &std::path::Path, pathspec: &[&str]) -> Option<String> {
    let commit = git_in(dir, &["rev-parse", "HEAD"])?;
    let mut status = vec!["status", "--porcelain", "--untracked-files=no", "--"];
    status.extend_from_slice(pathspec);
    let dirty = git_in(dir, &status).is_some_and(|s| !s.is_empty());
    Some(if dirty {
        format!("{commit}+dirty")
    } else {
        commit
    })
}

/// `git -C dir args`' trimmed output, when it succeeds.
pub fn git_in(dir: &std::path::Path, args: &[&str]) -> Option<String> {
    std::process::Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
}
