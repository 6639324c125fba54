//! Baseline-1's committed default frame CNN (weights/vgg_cpu_shapes.safetensors,
//! experiments/base/sim.yaml): it loads with its sidecar's sha256 check, in
//! the shapes sim.frame_cnn's defaults give, and is not the random network.

use candle_core::Device;
use image::RgbImage;
use o2a_model::frames::{FrameCnn, VggConfig};

#[test]
fn the_default_baseline1_weights_load_and_differ_from_random() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../weights/vgg_cpu_shapes.safetensors");
    let cfg = VggConfig {
        width_div: 8,
        size: 112,
        frames: 16,
    };
    let dev = Device::Cpu;
    let trained = FrameCnn::load(cfg.clone(), &path, &dev).unwrap();
    let random = FrameCnn::random(cfg.clone(), 0, &dev).unwrap();
    let frames: Vec<RgbImage> = (0..4)
        .map(|k| {
            RgbImage::from_fn(112, 112, |x, y| {
                image::Rgb([(x * 2) as u8, (y * 2) as u8, (40 * k) as u8])
            })
        })
        .collect();
    let a = trained.clip_vector(&frames).unwrap();
    let b = random.clip_vector(&frames).unwrap();
    assert_eq!(a.len(), cfg.feature_len());
    assert_eq!(a.len(), 576);
    assert!(a.iter().all(|v| v.is_finite()));
    assert!(a.iter().any(|v| *v > 0.0));
    assert!(a.iter().zip(&b).any(|(x, y)| (x - y).abs() > 1e-3));
    // A file that no longer matches its sidecar's sha256 is refused.
    let tmp = tempfile::tempdir().unwrap();
    let copy = tmp.path().join("vgg_cpu_shapes.safetensors");
    let mut bytes = std::fs::read(&path).unwrap();
    let n = bytes.len();
    bytes[n - 1] ^= 1;
    std::fs::write(&copy, &bytes).unwrap();
    std::fs::copy(path.with_extension("yaml"), copy.with_extension("yaml")).unwrap();
    let err = FrameCnn::load(cfg, &copy, &dev).err().unwrap().to_string();
    assert!(err.contains("sha256"), "{err}");
}
