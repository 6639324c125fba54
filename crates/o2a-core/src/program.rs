//! Which build of the program computed a result. A run's `git_commit` names
//! the checkout it ran in; the program may have been compiled elsewhere (a
//! binary copied into a clean worktree of the same commit, as reruns do, or
//! one left over from an edited tree). So the binary names the commit its
//! sources came from ([`set_build`], from its build script) and `run.json`
//! records it beside the checkout's.

use std::sync::OnceLock;

static BUILD: OnceLock<String> = OnceLock::new();

/// Names the commit this program was compiled from (`+dirty` when the
/// sources it compiled, [`crate::git::BUILD_SOURCES`], differed from it).
/// The `o2a` binary calls it once at start; a later call is ignored.
pub fn set_build(commit: &str) {
    let _ = BUILD.set(commit.to_string());
}

/// The commit set by [`set_build`]; `None` in a program that set none
/// (tests, another program linking the crates).
pub fn build() -> Option<&'static str> {
    BUILD.get().map(String::as_str)
}
