//! Shared foundation of o2a: the machinery of layered YAML files (located
//! errors, `extends:`, `--set`; what the files mean is `o2a-experiment`'s),
//! run directories with atomic writes and resume (with the machine, checkout
//! and build that computed each run), and the long-format metrics table
//! every experiment writes.

pub mod atomic;
pub mod config;
/// Which commit a checkout holds. The `o2a` binary's build script includes
/// this file to name the commit it was compiled from, so a run's checkout and
/// the program's build are named by one rule.
pub mod git;
pub mod installed;
pub mod locate;
pub mod machine;
pub mod program;
pub mod results;

pub use installed::installed_weights;
