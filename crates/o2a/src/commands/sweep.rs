//! `o2a sweep`: run, watch and collect a sweep's cells
//! (`o2a_runner::sweep`), on this machine's processes or on Slurm.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command as Process, ExitCode, Stdio};

use anyhow::{Context, Result, bail};
use o2a_runner::sweep::slurm::{self, SlurmOptions};
use o2a_runner::sweep::{self as sw, Cell, CellState, Sweep};

use crate::cli::{ExperimentArgs, RunArgs, SlurmArgs, SweepArgs, SweepBackend, SweepCommand};

pub fn run(cmd: SweepCommand) -> Result<ExitCode> {
    match cmd {
        SweepCommand::Run {
            sweep,
            backend,
            jobs,
            slurm,
        } => {
            let s = sw::load(&sweep.file)?;
            let todo = todo(&s, &sweep.root, false)?;
            match backend {
                SweepBackend::Local => local(&s, &sweep, &todo, jobs),
                SweepBackend::Slurm => submit(&s, &sweep.root, &todo, &slurm),
            }
        }
        SweepCommand::Status { sweep } => status(&sweep),
        SweepCommand::Collect { sweep, metric } => {
            let s = sw::load(&sweep.file)?;
            let states = sw::states(&s, &sweep.root, &queued(&s, &sweep.root));
            let n = sw::collect(&s, &sweep.root, &states)?;
            let dir = s.dir(&sweep.root);
            println!(
                "collected {n} of {} cells into {} and {}",
                s.cells.len(),
                dir.join("metrics.csv").display(),
                dir.join("summary.md").display()
            );
            let figure = figure(&s, &dir, &metric)?;
            match figure {
                Some(f) => println!("{metric} per cell and variant: {}", f.display()),
                None => println!("no cell has a metric {metric}: no figure"),
            }
            Ok(ExitCode::SUCCESS)
        }
        SweepCommand::Resubmit {
            sweep,
            failed,
            slurm,
        } => {
            if !failed {
                bail!("say what to resubmit: --failed (cells that started and did not finish)");
            }
            let s = sw::load(&sweep.file)?;
            let todo = todo(&s, &sweep.root, true)?;
            submit(&s, &sweep.root, &todo, &slurm)
        }
        SweepCommand::Cell { file, index, root } => {
            let s = sw::load(&file)?;
            let cell = s.cells.get(index).with_context(|| {
                format!(
                    "{}: no cell {index} (it has {})",
                    file.display(),
                    s.cells.len()
                )
            })?;
            println!("o2a sweep {}: cell {index} ({})", s.name, cell.label(&s));
            crate::commands::experiment::run(RunArgs {
                exp: ExperimentArgs {
                    file: s.base.clone(),
                    set: cell.sets.clone(),
                    out: s.cell_root(&root, cell),
                },
                seed: None,
                dry_run: false,
                force: false,
            })
        }
    }
}

/// The cells to run: not done and not queued (with `failed_only`, only
/// those that started and did not finish).
fn todo<'a>(s: &'a Sweep, root: &Path, failed_only: bool) -> Result<Vec<&'a Cell>> {
    let states = sw::states(s, root, &queued(s, root));
    Ok(s.cells
        .iter()
        .zip(states)
        .filter(|(_, (_, st))| match st {
            CellState::Failed => true,
            CellState::NotStarted => !failed_only,
            _ => false,
        })
        .map(|(c, _)| c)
        .collect())
}

/// Slurm's view of this sweep's jobs; empty where there is no Slurm (the
/// local backend) or no job was submitted.
fn queued(s: &Sweep, root: &Path) -> BTreeMap<usize, String> {
    slurm::queued(&s.dir(root)).unwrap_or_else(|e| {
        tracing::debug!("no queue information: {e}");
        BTreeMap::new()
    })
}

fn submit(s: &Sweep, root: &Path, todo: &[&Cell], args: &SlurmArgs) -> Result<ExitCode> {
    if todo.is_empty() {
        println!(
            "nothing to submit: every cell of {} is done or queued",
            s.name
        );
        return Ok(ExitCode::SUCCESS);
    }
    let opts = SlurmOptions {
        partition: args.partition.clone(),
        time: args.time.clone(),
        cpus_per_task: args.cpus_per_task,
        mem: args.mem.clone(),
        throttle: args.throttle,
    };
    let exe = std::env::current_exe().context("finding this o2a binary")?;
    let id = slurm::submit(s, todo, &exe, root, &opts)?;
    println!(
        "submitted job {id}: {} cells of sweep {} (logs in {}); watch with `o2a sweep status {} --root {}`",
        todo.len(),
        s.name,
        s.dir(root).join("logs").display(),
        s.file.display(),
        root.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// N worker processes, each one `o2a sweep cell`, with a progress bar over
/// the cells; each cell's output in its log.
fn local(s: &Sweep, args: &SweepArgs, todo: &[&Cell], jobs: usize) -> Result<ExitCode> {
    let jobs = jobs.max(1);
    let exe = std::env::current_exe().context("finding this o2a binary")?;
    let logs = s.dir(&args.root).join("logs");
    std::fs::create_dir_all(&logs).with_context(|| format!("creating {}", logs.display()))?;
    let bar = indicatif::ProgressBar::new(todo.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} cells {msg} [{elapsed}]")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut pending: Vec<&Cell> = todo.iter().rev().copied().collect();
    let mut running: Vec<(usize, std::process::Child)> = Vec::new();
    let mut failed = Vec::new();
    while !pending.is_empty() || !running.is_empty() {
        while running.len() < jobs {
            let Some(cell) = pending.pop() else { break };
            let log_path = s.log(&args.root, cell);
            let log = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(&log_path)
                .with_context(|| format!("opening {}", log_path.display()))?;
            let child = Process::new(&exe)
                .arg("sweep")
                .arg("cell")
                .arg(&s.file)
                .arg(cell.index.to_string())
                .arg("--root")
                .arg(&args.root)
                .stdin(Stdio::null())
                .stdout(log.try_clone()?)
                .stderr(log)
                .spawn()
                .with_context(|| format!("starting {}", exe.display()))?;
            running.push((cell.index, child));
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
        let mut still = Vec::new();
        for (i, mut child) in running {
            match child.try_wait()? {
                Some(status) => {
                    if !status.success() {
                        failed.push(i);
                    }
                    bar.inc(1);
                }
                None => still.push((i, child)),
            }
        }
        running = still;
        bar.set_message(format!(
            "({} running, {} failed)",
            running.len(),
            failed.len()
        ));
    }
    bar.finish();
    let root = &args.root;
    if failed.is_empty() {
        println!(
            "{} cells done under {}; combine them with `o2a sweep collect {} --root {}`",
            todo.len(),
            s.dir(root).display(),
            s.file.display(),
            root.display()
        );
        Ok(ExitCode::SUCCESS)
    } else {
        for i in &failed {
            eprintln!(
                "cell {i} failed: see {}",
                s.log(root, &s.cells[*i]).display()
            );
        }
        Ok(ExitCode::from(1))
    }
}

fn status(args: &SweepArgs) -> Result<ExitCode> {
    let s = sw::load(&args.file)?;
    let states = sw::states(&s, &args.root, &queued(&s, &args.root));
    let mut counts: BTreeMap<CellState, usize> = BTreeMap::new();
    for (i, st) in &states {
        *counts.entry(*st).or_default() += 1;
        println!("cell {i:>4}  {:<12} {}", st.name(), s.cells[*i].label(&s));
    }
    let summary: Vec<String> = counts
        .iter()
        .map(|(st, n)| format!("{n} {}", st.name()))
        .collect();
    println!("sweep {}: {}", s.name, summary.join(", "));
    Ok(ExitCode::SUCCESS)
}

/// `<dir>/<metric>.png/.svg`: bars of `metric` per cell (groups) and
/// variant (series), from the collected metrics.csv, with the matching
/// `_std` metric as error bars where there is one (Fig 4.7's layout).
fn figure(s: &Sweep, dir: &Path, metric: &str) -> Result<Option<std::path::PathBuf>> {
    let path = dir.join("metrics.csv");
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let std_name = metric.strip_suffix("_mean").map(|m| format!("{m}_std"));
    // cell, axes..., experiment, variant, seed, step, metric, value
    let skip = 1 + s.axes.len() + 1;
    let mut mean: BTreeMap<(usize, String), f64> = BTreeMap::new();
    let mut std: BTreeMap<(usize, String), f64> = BTreeMap::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() < skip + 5 {
            continue;
        }
        let (Ok(cell), Ok(v)) = (f[0].parse::<usize>(), f[skip + 4].parse::<f64>()) else {
            continue;
        };
        let key = (cell, f[skip].to_string());
        if f[skip + 3] == metric {
            mean.insert(key, v);
        } else if Some(f[skip + 3]) == std_name.as_deref() {
            std.insert(key, v);
        }
    }
    if mean.is_empty() {
        return Ok(None);
    }
    let series: Vec<String> = mean
        .keys()
        .map(|(_, v)| v.clone())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let cells: Vec<usize> = mean
        .keys()
        .map(|(c, _)| *c)
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let groups: Vec<String> = cells.iter().map(|&c| s.cells[c].values.join(" ")).collect();
    let values: Vec<Vec<Option<(f64, f64)>>> = series
        .iter()
        .map(|v| {
            cells
                .iter()
                .map(|&c| {
                    let k = (c, v.clone());
                    mean.get(&k)
                        .map(|m| (*m, std.get(&k).copied().unwrap_or(0.0)))
                })
                .collect()
        })
        .collect();
    let title = format!("sweep {}: {metric}", s.name);
    let stem = dir.join(metric);
    o2a_report::plots::bars(
        &stem,
        &o2a_report::plots::Bars {
            title: &title,
            y_label: metric,
            groups: &groups,
            series: &series,
            values: &values,
        },
    )?;
    Ok(Some(stem.with_extension("png")))
}
