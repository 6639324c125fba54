//! `o2a`: one-shot observational learning with action vectors.
//!
//! The binary only parses arguments, prints, and draws progress bars; the
//! library crates do the work (ripgrep style: `cli.rs` parses, `dispatch`
//! hands each subcommand to its module in `commands/`). Errors print with
//! their chain and exit with status 2.

use std::process::ExitCode;

use anyhow::Result;
use clap::Parser;

mod cli;
mod cli_serve;
mod commands;
mod progress;

use cli::{Cli, Command};
use commands::{baseline, bench, data, env, experiment, model, serve, sweep, vectors};

/// Keeps freed tensor memory in the process. candle allocates and frees
/// large tensors every step, and glibc's default returns each to the kernel
/// (mmap/munmap above its threshold, heap trimming), so pre-training spent 18
/// of its 44 CPU minutes in the kernel. Here glibc serves every block from
/// its heap (no mmap) and trims only above 1 GiB. Measured on the narrow set
/// (2 epochs, `o2a run experiments/pretrain_cpu_narrow.yaml --set
/// pretrain.epochs=2`): 45.9 s wall and 26.6 s system time by default,
/// 37.3 s and 2.4 s with these settings; a 32 MiB mmap threshold gave 40.3 s
/// and 11.3 s, mimalloc 42.1 s and 10.4 s. Results are unchanged.
fn tune_allocator() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only changes glibc's allocation thresholds; it is called
    // first thing in main, before any other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_MAX, 0);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
        libc::mallopt(libc::M_ARENA_MAX, 2);
    }
}

fn main() -> ExitCode {
    tune_allocator();
    o2a_core::program::set_build(env!("O2A_BUILD_COMMIT"));
    let cli = Cli::parse();
    init_tracing(cli.verbose);
    match dispatch(cli.command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", error_chain(&e));
            ExitCode::from(2)
        }
    }
}

fn dispatch(cmd: Command) -> Result<ExitCode> {
    // Every command computes on the kernels that give the same bytes on any
    // x86-64 CPU with AVX2 (`o2a_model::dnnl::cap_isa_at_avx2`), but those
    // that need the CPU's own: `bench`, which measures its fastest; `model
    // backends`, which says whether it has bf16 kernels (they need AVX-512:
    // capped, it would say no on every CPU, and make would skip Table 3.6's
    // bf16 rows); `extract --precision bf16`; and `run`, which caps them
    // itself unless its experiment asks for bf16.
    let own_kernels = match &cmd {
        Command::Bench(_) | Command::Run(_) => true,
        Command::Model(c) => matches!(c, cli::ModelCommand::Backends { .. }),
        Command::Extract(a) => matches!(a.precision, cli::PrecisionArg::Bf16),
        _ => false,
    };
    if !own_kernels {
        o2a_model::dnnl::cap_isa_at_avx2()?;
    }
    match cmd {
        Command::Run(a) => experiment::run(a),
        Command::Leaderboard(a) => experiment::leaderboard(a),
        Command::Pretrain(a) => experiment::pretrain(a),
        Command::Validate(a) => experiment::validate(a),
        Command::List(a) => experiment::list(a),
        Command::Analyze(a) => vectors::analyze(a),
        Command::Extract(a) => vectors::extract(a),
        Command::Weights(c) => model::weights(c),
        Command::Model(c) => model::summary(c),
        Command::Bench(c) => bench::run(c),
        Command::Data(c) => data::run(c),
        Command::Env(c) => env::run(c),
        Command::Report(a) => baseline::report(a),
        Command::Compare(a) => baseline::compare(a),
        Command::Nightly(a) => baseline::nightly(a),
        Command::Sweep(c) => sweep::run(c),
        Command::Serve(a) => serve::serve(a),
        Command::Execute(a) => serve::execute(a),
    }
}

/// The error and its causes joined by ": ", leaving out a cause whose text
/// the message already holds (library errors often write their source into
/// their own message, and `{:#}` would print it twice).
fn error_chain(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

fn init_tracing(verbose: u8) {
    let default = match verbose {
        0 => "warn",
        1 => "info",
        2 => "debug",
        _ => "trace",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(default));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .try_init();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_chain_prints_each_cause_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file");
        let inner = o2a_experiment::ConfigError::Io {
            path: "x.yaml".into(),
            source: io,
        };
        let e = anyhow::Error::new(inner).context("loading experiments");
        assert_eq!(
            error_chain(&e),
            "loading experiments: cannot read experiment file x.yaml: No such file"
        );
        // a cause the message does not hold is kept
        let e = anyhow::anyhow!("low level").context("high level");
        assert_eq!(error_chain(&e), "high level: low level");
    }
}
