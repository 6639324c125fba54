//! Shared foundation of o2a: the machinery of layered YAML files (located
//! errors, `extends:`, `--set`; what the files mean is `o2a-experiment`'s),
//! run directories with atomic writes and resume, and the long-format
//! metrics table every experiment writes.

pub mod atomic;
pub mod config;
pub mod installed;
pub mod locate;
pub mod machine;
pub mod results;

pub use installed::installed_weights;
