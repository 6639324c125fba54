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
use o2a_model::dnnl::Precision;
use o2a_model::{ActionNet, C3d, C3dConfig, I3d, I3dConfig, Tap, init};

const BATCH: usize = 8;
const ROUNDS: usize = 6;

/// The process's minor faults so far (field 10 of `/proc/self/stat`).
fn minflt() -> Result<u64, Box<dyn std::error::Error>> {
    let s = std::fs::read_to_string("/proc/self/stat")?;
    let after_name = s.rsplit(')').next().ok_or("no ')' in /proc/self/stat")?;
    let f: Vec<&str> = after_name.split_whitespace().collect();
    Ok(f.get(7).ok_or("short /proc/self/stat")?.parse()?)
}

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
    let (net, x, tap) = if arch == "i3d" {
        let n = I3d::random(I3dConfig::default(), 0, &dev)?.with_onednn(Some(Precision::F32))?;
        (
            ActionNet::I3d(n),
            Tensor::rand(0f32, 1.0, (1, 3, 16, 224, 224), &dev)?,
            Tap::Mixed5c,
        )
    } else {
        let cfg = C3dConfig::paper(101);
        let (_varmap, vb) = init::random_var_map_with(&cfg, 0, init::Init::He, &dev)?;
        let n = C3d::new(cfg, vb)?.with_onednn(Some(Precision::F32))?;
        (
            ActionNet::C3d(n),
            Tensor::rand(0f32, 1.0, (1, 3, 16, 112, 112), &dev)?,
            Tap::Pool5,
        )
    };
    let batch = Tensor::cat(&vec![&x; BATCH], 0)?;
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
