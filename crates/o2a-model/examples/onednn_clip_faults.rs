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

use candle_core::{Device, Tensor};
use o2a_model::dnnl::Precision;
use o2a_model::{ActionNet, C3d, C3dConfig, I3d, I3dConfig, Tap, init};

/// The process's minor faults so far (field 10 of `/proc/self/stat`).
fn minflt() -> Result<u64, Box<dyn std::error::Error>> {
    let s = std::fs::read_to_string("/proc/self/stat")?;
    let after_name = s.rsplit(')').next().ok_or("no ')' in /proc/self/stat")?;
    let f: Vec<&str> = after_name.split_whitespace().collect();
    Ok(f.get(7).ok_or("short /proc/self/stat")?.parse()?)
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
