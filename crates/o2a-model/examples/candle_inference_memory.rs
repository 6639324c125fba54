//! Peak resident memory and time of one C3D paper-profile forward to pool5
//! on the candle fallback, in one of two modes (one per process, since the
//! peak is per process):
//!
//! - `fused`: plain weight tensors, so every convolution takes the fused
//!   inference op (blocked im2col into one reused buffer, bias and ReLU
//!   folded into the gemm);
//! - `autograd`: the same weights as candle `Var`s, so every convolution
//!   takes the training path (whole-layer im2col, matmul, broadcast_add,
//!   relu), as inference did before the fused op.
//!
//! ```sh
//! cargo run --release --locked -p o2a-model --example candle_inference_memory -- fused 8
//! cargo run --release --locked -p o2a-model --example candle_inference_memory -- autograd 8
//! ```
//!
//! Prints the batch, the median of 5 forwards and the process's peak
//! resident set (`VmHWM`). That the two paths agree is the unit tests'
//! business (`conv3d::tests`), not this example's. For the memory of the
//! code before the fused op, build this example at a commit before it (in
//! `fused` mode the old code ran inference through the whole-layer path).

use candle_core::{DType, Device, Tensor};
use o2a_model::{C3d, C3dConfig, Tap, init};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mode = args.next().unwrap_or_else(|| "fused".into());
    let batch: usize = args.next().unwrap_or_else(|| "1".into()).parse()?;
    let dev = Device::Cpu;
    let cfg = C3dConfig::paper(487);
    let (varmap, vb) = init::random_var_map_with(&cfg, 0, init::Init::He, &dev)?;
    let net = match mode.as_str() {
        "autograd" => C3d::new(cfg, vb)?,
        "fused" => {
            let plain = varmap
                .data()
                .lock()
                .map_err(|_| "var map poisoned")?
                .iter()
                .map(|(k, v)| (k.clone(), v.as_tensor().detach()))
                .collect();
            C3d::new(
                cfg,
                candle_nn::VarBuilder::from_tensors(plain, DType::F32, &dev),
            )?
        }
        other => return Err(format!("mode {other:?}: use fused or autograd").into()),
    }
    .with_onednn(None)?;
    let x = Tensor::rand(0f32, 1.0, (batch, 3, 16, 112, 112), &dev)?;
    let mut secs = Vec::new();
    for _ in 0..5 {
        let t = std::time::Instant::now();
        let y = net.forward_taps(&x, &[Tap::Pool5])?;
        let tracked = y[&Tap::Pool5].track_op();
        if tracked != (mode == "autograd") {
            return Err(format!("mode {mode} took the other path").into());
        }
        secs.push(t.elapsed().as_secs_f64());
    }
    secs.sort_by(f64::total_cmp);
    let peak = std::fs::read_to_string("/proc/self/status")?
        .lines()
        .find(|l| l.starts_with("VmHWM"))
        .map(|l| l.split_whitespace().nth(1).unwrap_or("?").to_string())
        .unwrap_or_default();
    println!(
        "{mode} batch {batch}: median {:.3} s per forward, peak resident {peak} kB",
        secs[2]
    );
    Ok(())
}
