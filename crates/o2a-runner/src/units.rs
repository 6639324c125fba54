//! Units of work (a method's run): on a few threads, with one progress tick
//! per step they report, each resumable from its checkpoint. Each unit's
//! result depends only on the unit, never on which thread ran it or when.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

use std::path::Path;

use o2a_learners::optimiser::Optimiser;

use crate::{Progress, RunError};

/// The (method, run) units of an experiment, method by method.
pub fn method_runs<M: Clone>(methods: &[M], runs: usize) -> Vec<(M, usize)> {
    methods
        .iter()
        .flat_map(|m| (0..runs).map(move |r| (m.clone(), r)))
        .collect()
}

/// Runs `opt` to its end from the checkpoint at `ckpt` (or from a fresh
/// state), writing the whole state there atomically after every step and
/// ticking once per step (steps done before a resume included).
pub fn checkpointed<O: Optimiser>(
    opt: &mut O,
    ckpt: &Path,
    tick: &dyn Fn(),
) -> Result<O::State, RunError> {
    let mut state: O::State = match std::fs::read(ckpt) {
        Ok(bytes) => bincode::deserialize(&bytes).map_err(|e| RunError::Input {
            path: ckpt.to_path_buf(),
            message: format!("corrupt checkpoint ({e}); delete it to restart the unit"),
        })?,
        Err(_) => opt.init()?,
    };
    for _ in 0..opt.done(&state) {
        tick();
    }
    while !opt.finished(&state) {
        opt.advance(&mut state)?;
        let bytes = bincode::serialize(&state).map_err(|e| RunError::Input {
            path: ckpt.to_path_buf(),
            message: e.to_string(),
        })?;
        o2a_core::atomic::write_atomic(ckpt, &bytes).map_err(RunError::io(ckpt))?;
        tick();
    }
    Ok(state)
}

/// Runs `f` on every unit on `threads` threads and returns the results in
/// unit order. `f` gets a tick to call per step of progress. After a unit
/// fails, no new unit starts; the first failure (in unit order) is returned.
pub fn map_units<U: Sync, R: Send>(
    units: &[U],
    threads: usize,
    progress: &dyn Progress,
    f: impl Fn(&U, &dyn Fn()) -> Result<R, RunError> + Sync,
) -> Result<Vec<R>, RunError> {
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<()>();
    let mut results: Vec<Option<Result<R, RunError>>> = (0..units.len()).map(|_| None).collect();
    let workers = threads.clamp(1, units.len().max(1));
    // Each worker's oneDNN primitives (a reward's network) get its share of
    // the cores, not all of them: `workers` teams of every core's size would
    // fight over the cores. The bits do not depend on it (o2a-model's tests).
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let omp = (cores / workers).max(1);
    std::thread::scope(|scope| {
        let mut handles = vec![];
        for _ in 0..workers {
            let tx = tx.clone();
            let (next, f) = (&next, &f);
            handles.push(scope.spawn(move || {
                o2a_model::dnnl::set_omp_threads(omp);
                let mut out = vec![];
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= units.len() {
                        break;
                    }
                    let tick = || {
                        let _ = tx.send(());
                    };
                    let res = f(&units[i], &tick);
                    let failed = res.is_err();
                    out.push((i, res));
                    if failed {
                        // stop taking work; others finish their unit
                        next.store(units.len(), Ordering::SeqCst);
                    }
                }
                out
            }));
        }
        drop(tx);
        for () in rx {
            progress.inc();
        }
        for h in handles {
            for (i, r) in h.join().expect("worker panicked") {
                results[i] = Some(r);
            }
        }
    });
    let mut done = Vec::with_capacity(units.len());
    for r in results.into_iter().flatten() {
        done.push(r?);
    }
    if done.len() != units.len() {
        return Err(RunError::Input {
            path: std::path::PathBuf::from("units"),
            message: "some units did not run".into(),
        });
    }
    Ok(done)
}
