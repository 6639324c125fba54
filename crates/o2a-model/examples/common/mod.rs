//! What the oneDNN examples share: the network and clip they time, and the
//! process's page-fault counter.

use candle_core::{Device, Tensor};
use o2a_model::dnnl::Precision;
use o2a_model::{ActionNet, C3d, C3dConfig, I3d, I3dConfig, Tap, init};

/// The process's minor faults so far (field 10 of `/proc/self/stat`).
pub fn minflt() -> Result<u64, Box<dyn std::error::Error>> {
    let s = std::fs::read_to_string("/proc/self/stat")?;
    let after_name = s.rsplit(')').next().ok_or("no ')' in /proc/self/stat")?;
    let f: Vec<&str> = after_name.split_whitespace().collect();
    Ok(f.get(7).ok_or("short /proc/self/stat")?.parse()?)
}

/// `i3d`: I3D to mixed_5c on a 16x224x224 clip; else C3D's paper profile to
/// pool5 on a 16x112x112 clip. Random weights and input, oneDNN f32.
pub fn onednn_net(
    arch: &str,
    dev: &Device,
) -> Result<(ActionNet, Tensor, Tap), Box<dyn std::error::Error>> {
    Ok(if arch == "i3d" {
        let n = I3d::random(I3dConfig::default(), 0, dev)?.with_onednn(Some(Precision::F32))?;
        (
            ActionNet::I3d(n),
            Tensor::rand(0f32, 1.0, (1, 3, 16, 224, 224), dev)?,
            Tap::Mixed5c,
        )
    } else {
        let cfg = C3dConfig::paper(101);
        let (_varmap, vb) = init::random_var_map_with(&cfg, 0, init::Init::He, dev)?;
        let n = C3d::new(cfg, vb)?.with_onednn(Some(Precision::F32))?;
        (
            ActionNet::C3d(n),
            Tensor::rand(0f32, 1.0, (1, 3, 16, 112, 112), dev)?,
            Tap::Pool5,
        )
    })
}
