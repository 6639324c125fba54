//! One module per group of subcommands; each takes its parsed arguments
//! from `cli.rs` and returns the exit status.

pub mod baseline;
pub mod bench;
pub mod data;
pub mod env;
pub mod experiment;
pub mod model;
pub mod serve;
pub mod sweep;
pub mod vectors;
