//! `o2a run`, `pretrain`, `validate` and `list`: experiment files.

use std::process::ExitCode;

use anyhow::{Context, Result, bail};

use o2a_experiment::{ExperimentKind, load_experiment};
use o2a_runner::RunOptions;

use crate::cli::{ExperimentArgs, LeaderboardArgs, ListArgs, PretrainArgs, RunArgs, ValidateArgs};
use crate::progress::bar;

/// `o2a leaderboard`: `o2a run` on a `kind: leaderboard` file, `--quick`
/// selecting its `quick:` grid.
pub fn leaderboard(args: LeaderboardArgs) -> Result<ExitCode> {
    let mut set = args.set;
    if args.quick {
        set.push("leaderboard.profile=quick".into());
    }
    let exp = load_experiment(&args.file, &set)?;
    if exp.kind() != ExperimentKind::Leaderboard {
        bail!(
            "{}: `kind: {}` is not a leaderboard; run it with `o2a run`",
            args.file.display(),
            exp.kind().name()
        );
    }
    run(RunArgs {
        exp: ExperimentArgs {
            file: args.file,
            set,
            out: args.out,
        },
        seed: None,
        dry_run: false,
        force: args.force,
    })
}

pub fn run(args: RunArgs) -> Result<ExitCode> {
    let RunArgs {
        exp: ExperimentArgs { file, set, out },
        seed,
        dry_run,
        force,
    } = args;
    let mut set = set;
    if let Some(s) = seed {
        set.push(format!("seed={s}"));
    }
    let exp = load_experiment(&file, &set)?;
    let bf16 = exp
        .extractor
        .as_ref()
        .is_some_and(|e| e.precision == o2a_model::dnnl::Precision::Bf16);
    if !bf16 {
        o2a_model::dnnl::cap_isa_at_avx2()?;
    }
    let opts = RunOptions { results_root: out };
    if dry_run {
        println!(
            "# resolved configuration of {}\n{}",
            file.display(),
            exp.to_yaml()
        );
        println!("# plan");
        println!(
            "run directory: {}",
            o2a_runner::run_dir(&exp, &opts).display()
        );
        for (k, v) in exp.plan() {
            println!("{k}: {v}");
        }
        if let Some(clips) = planned_clips(&exp) {
            println!("clips to extract: {clips}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let dir = o2a_runner::run_dir(&exp, &opts);
    if o2a_runner::is_complete(&dir) {
        if !force {
            o2a_core::results::check_finished_config(&dir, &exp.to_yaml())?;
            let table = std::fs::read_to_string(dir.join("table.md")).unwrap_or_default();
            println!("{table}");
            println!(
                "already complete: {} (pass --force to run it again, or --out to write elsewhere)",
                dir.display()
            );
            return Ok(ExitCode::SUCCESS);
        }
        // Never delete outside the results root.
        let inside = dir.starts_with(&opts.results_root)
            && dir
                .components()
                .all(|c| !matches!(c, std::path::Component::ParentDir));
        if !inside {
            bail!(
                "refusing to delete {}: it is not inside the results root {}",
                dir.display(),
                opts.results_root.display()
            );
        }
        std::fs::remove_dir_all(&dir).with_context(|| format!("removing {}", dir.display()))?;
    }
    let outcome = o2a_runner::run(&exp, &opts, &bar())
        .with_context(|| format!("running {}", file.display()))?;
    print_outcome(&outcome);
    Ok(ExitCode::SUCCESS)
}

/// A finished run's table, and where it is.
pub fn print_outcome(outcome: &o2a_runner::RunOutcome) {
    println!("{}", outcome.table_md);
    println!(
        "{} {}",
        if outcome.resumed {
            "resumed and finished:"
        } else {
            "finished:"
        },
        outcome.dir.display()
    );
}

pub fn pretrain(args: PretrainArgs) -> Result<ExitCode> {
    let PretrainArgs {
        exp: ExperimentArgs { file, set, out },
        install,
    } = args;
    let exp = load_experiment(&file, &set)?;
    if exp.kind() != ExperimentKind::Pretrain {
        bail!(
            "{} is not a `kind: pretrain` experiment; use `o2a run`",
            file.display()
        );
    }
    let opts = RunOptions { results_root: out };
    let dir = o2a_runner::run_dir(&exp, &opts);
    let outcome = if o2a_runner::is_complete(&dir) {
        println!("already complete: {}", dir.display());
        None
    } else {
        Some(
            o2a_runner::run(&exp, &opts, &bar())
                .with_context(|| format!("pre-training {}", file.display()))?,
        )
    };
    if let Some(o) = &outcome {
        println!("{}", o.table_md);
    }
    if let Some(dest) = install {
        let src = dir.join("weights.safetensors");
        let bytes = std::fs::read(&src).with_context(|| format!("reading {}", src.display()))?;
        if let Some(parent) = dest.parent() {
            std::fs::create_dir_all(parent)?;
        }
        o2a_core::atomic::write_atomic(&dest, &bytes)?;
        let metrics = o2a_core::results::read_metrics_csv(&dir.join("metrics.csv"))?;
        let last_acc = metrics
            .iter()
            .filter(|r| r.metric == "eval/test_accuracy")
            .max_by_key(|r| r.step)
            .map(|r| r.value)
            .unwrap_or(f64::NAN);
        let run_meta = std::fs::read_to_string(dir.join("run.json")).unwrap_or_default();
        let sidecar = format!(
            "# Trained by `o2a pretrain {} --install {}`; regenerate with `make pretrain`.\nsha256: {}\nbytes: {}\nfinal_test_accuracy: {last_acc:.4}\nrun: |\n{}\nconfig: |\n{}",
            file.display(),
            dest.display(),
            o2a_core::results::sha256_hex(&bytes),
            bytes.len(),
            run_meta
                .lines()
                .map(|l| format!("  {l}"))
                .collect::<Vec<_>>()
                .join("\n"),
            exp.to_yaml()
                .lines()
                .map(|l| format!("  {l}"))
                .collect::<Vec<_>>()
                .join("\n")
        );
        o2a_core::atomic::write_atomic(&dest.with_extension("yaml"), sidecar.as_bytes())?;
        println!(
            "installed {} (sha256 {})",
            dest.display(),
            o2a_core::results::sha256_hex(&bytes)
        );
    }
    Ok(ExitCode::SUCCESS)
}

pub fn validate(ValidateArgs { files }: ValidateArgs) -> Result<ExitCode> {
    let mut bad = 0;
    for f in &files {
        match load_experiment(f, &[]) {
            Ok(e) => println!("ok      {} ({})", f.display(), e.name),
            Err(e) => {
                bad += 1;
                println!("invalid {e}");
            }
        }
    }
    if bad > 0 {
        eprintln!("{bad} of {} experiment files are invalid", files.len());
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

pub fn list(ListArgs { dir }: ListArgs) -> Result<ExitCode> {
    let files =
        o2a_runner::experiment_files(&dir).with_context(|| format!("reading {}", dir.display()))?;
    println!("{:<40} {:<28} description", "experiment", "produces");
    for f in files {
        match load_experiment(&f, &[]) {
            Ok(e) => {
                let first_line = e.description.lines().next().unwrap_or("").to_string();
                println!(
                    "{:<40} {:<28} {}",
                    f.display(),
                    e.produces.join(", "),
                    first_line
                );
            }
            Err(err) => println!("{:<40} {:<28} INVALID: {err}", f.display(), "-"),
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn planned_clips(exp: &o2a_experiment::Experiment) -> Option<String> {
    if exp.kind() != ExperimentKind::Analysis || exp.extractor.is_none() {
        return None;
    }
    let root = match (&exp.data.path, exp.data.source) {
        (Some(p), _) => p.clone(),
        (None, o2a_experiment::DataSource::SynthLmd) => match o2a_data::find_data("synth-lmd") {
            Ok(p) => p,
            Err(_) => {
                return Some(
                    "51 videos of SynthLMD, generated into data/synth-lmd on first use".into(),
                );
            }
        },
        (None, _) => o2a_data::find_data("thesis-demos").ok()?,
    };
    let v = o2a_data::list_labelled(&root, &exp.data.classes).ok()?;
    Some(format!("{} videos under {}", v.len(), root.display()))
}
