//! Time and page faults of one oneDNN f32 forward, C3D paper profile to
//! pool5 or I3D to mixed_5c, after a warm-up forward: the figure behind the
//! activation buffers kept between forwards (`dnnl.rs`, module `buffers`).
//!
//! ```sh
//! cargo run --release --locked -p o2a-model --example onednn_clip_faults -- c3d
//! cargo run --release --locked -p o2a-model --example onednn_clip_faults -- i3d
//! ```
//!
//! Prints six forwards' seconds and minor page faults (from
//! `/proc/self/stat`). Random weights and input: the faults and the time do
//! not depend on the values.

use candle_core::Device;
use common::minflt;

mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dev = Device::Cpu;
    let arch = std::env::args().nth(1).unwrap_or_else(|| "c3d".into());
    let (net, x, tap) = common::onednn_net(&arch, &dev)?;
    net.forward_taps(&x, &[tap])?;
    for _ in 0..6 {
        let f0 = minflt()?;
        let t = std::time::Instant::now();
        net.forward_taps(&x, &[tap])?;
        println!(
            "{:.3} s, {} minor faults",
            t.elapsed().as_secs_f64(),
            minflt()? - f0
        );
    }
    Ok(())
}
