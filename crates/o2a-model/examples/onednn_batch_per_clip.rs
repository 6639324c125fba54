//! Seconds per clip of a batch of 8 clips against 8 single-clip forwards on
//! oneDNN f32, measured in alternation so that the machine's drift (other
//! tenants, clock changes) falls on both alike: the figure behind running a
//! batch clip by clip (`dnnl::clip_by_clip`).
//!
//! ```sh
//! cargo run --release --locked -p o2a-model --example onednn_batch_per_clip -- c3d
//! cargo run --release --locked -p o2a-model --example onednn_batch_per_clip -- i3d
//! ```
//!
//! Prints each round's seconds per clip both ways and minor page faults
//! (`/proc/self/stat`), then the medians and their ratio, and the process's
//! peak resident memory (`VmHWM` in `/proc/self/status`). Random weights and
//! input: the time does not depend on the values.

use candle_core::{Device, Tensor};
use common::minflt;

mod common;

const BATCH: usize = 8;
const ROUNDS: usize = 6;

/// The process's peak resident set so far, in MiB (`VmHWM`).
fn peak_mib() -> Result<f64, Box<dyn std::error::Error>> {
    let s = std::fs::read_to_string("/proc/self/status")?;
    let line = s
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .ok_or("no VmHWM in /proc/self/status")?;
    let kib: f64 = line
        .split_whitespace()
        .nth(1)
        .ok_or("short VmHWM line")?
        .parse()?;
    Ok(kib / 1024.0)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dev = Device::Cpu;
    let arch = std::env::args().nth(1).unwrap_or_else(|| "c3d".into());
    let (net, x, tap) = common::onednn_net(&arch, &dev)?;
    let batch = Tensor::cat(&[&x; BATCH], 0)?;
    net.forward_taps(&x, &[tap])?;
    net.forward_taps(&batch, &[tap])?;
    let (mut singles, mut batches) = (vec![], vec![]);
    for round in 0..ROUNDS {
        let (f0, t) = (minflt()?, std::time::Instant::now());
        for _ in 0..BATCH {
            net.forward_taps(&x, &[tap])?;
        }
        let single = t.elapsed().as_secs_f64() / BATCH as f64;
        let (f1, t) = (minflt()?, std::time::Instant::now());
        net.forward_taps(&batch, &[tap])?;
        let batched = t.elapsed().as_secs_f64() / BATCH as f64;
        let f2 = minflt()?;
        println!(
            "round {round}: single {single:.3} s/clip ({} faults), batch of {BATCH} {batched:.3} s/clip ({} faults)",
            f1 - f0,
            f2 - f1
        );
        singles.push(single);
        batches.push(batched);
    }
    let (s, b) = (median(singles), median(batches));
    println!(
        "median: single {s:.3} s/clip, batch {b:.3} s/clip, batch/single {:.3}",
        b / s
    );
    println!("peak resident memory: {:.0} MiB", peak_mib()?);
    Ok(())
}
