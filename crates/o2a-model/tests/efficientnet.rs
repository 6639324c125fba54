//! EfficientNet-Lite0 against an onnxruntime graph built independently from
//! the same tensors (`scripts/make_efficientnet_fixtures.py` wrote
//! `fixtures/efficientnet_golden.json`), and an ImageNet sanity check on
//! three CC0 photographs from scikit-image 0.24.0 that `make setup` installs.

mod common;

use candle_core::{Device, Tensor};
use o2a_model::dnnl::Precision;
use o2a_model::efficientnet::{self, EfficientNetLite0};

fn pattern(kind: &str) -> Tensor {
    let mut v = vec![0f32; 3 * 224 * 224];
    for c in 0..3 {
        for h in 0..224 {
            for w in 0..224 {
                let (cf, hf, wf) = (c as f64, h as f64, w as f64);
                let x = match kind {
                    "waves" => {
                        (0.071 * hf + 0.053 * wf + 2.1 * cf).sin() * (0.029 * (hf - wf)).cos() * 2.0
                    }
                    _ => (((3 * h + 5 * w + 11 * c) % 256) as f64 - 127.0) / 128.0,
                };
                v[(c * 224 + h) * 224 + w] = x as f32;
            }
        }
    }
    Tensor::from_vec(v, (1, 3, 224, 224), &Device::Cpu).unwrap()
}

#[test]
fn matches_the_onnxruntime_reference() {
    let golden: serde_json::Value =
        serde_json::from_str(include_str!("fixtures/efficientnet_golden.json")).unwrap();
    let loaded = EfficientNetLite0::load(
        &common::installed(efficientnet::INSTALLED_FILE),
        &Device::Cpu,
    )
    .unwrap();
    // candle and oneDNN f32 to 1e-4. (bf16 is not offered for this network:
    // measured 1.1e-1 relative on the features, its folded BatchNorm scales
    // and depthwise sums lose too much in 8-bit mantissas.)
    let mut backends = vec![(None, 1e-4)];
    if common::onednn_required() {
        backends.push((Some(Precision::F32), 1e-4));
    }
    for (backend, tol) in backends {
        let net = loaded.clone().with_onednn(backend).unwrap();
        for case in golden["cases"].as_array().unwrap() {
            let kind = case["pattern"].as_str().unwrap();
            let f = net.features(&pattern(kind)).unwrap();
            let l = net.logits(&f).unwrap();
            for (key, got) in [("features", f), ("logits", l)] {
                let want: Vec<f64> = common::f64s(&case[key]);
                let e =
                    common::rel_err(&got.flatten_all().unwrap().to_vec1::<f32>().unwrap(), &want);
                eprintln!("{kind} {key} {backend:?}: max relative error {e:.2e}");
                assert!(e <= tol, "{kind} {key} {backend:?}: {e:.3e} > {tol:e}");
            }
        }
    }
}

/// The top ImageNet class of each photograph is one a person would name:
/// a cat (281 tabby, 282 tiger cat, 283 Persian, 284 Siamese, 285 Egyptian
/// cat), a coffee (967 espresso, 968 cup, 504 coffee mug), a rocket launch
/// (657 missile, 744 projectile, 812 space shuttle).
#[test]
fn photographs_get_plausible_imagenet_classes() {
    let net = EfficientNetLite0::load(
        &common::installed(efficientnet::INSTALLED_FILE),
        &Device::Cpu,
    )
    .unwrap();
    let dir = common::installed(efficientnet::INSTALLED_FILE)
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("images");
    for (file, plausible) in [
        ("chelsea.png", vec![281, 282, 283, 284, 285]),
        ("coffee.png", vec![967, 968, 504]),
        ("rocket.jpg", vec![657, 744, 812]),
    ] {
        let p = dir.join(file);
        let img = image::open(&p)
            .unwrap_or_else(|e| panic!("{}: {e} (run `make setup`)", p.display()))
            .to_rgb8();
        let x = net.photo_tensor(&img).unwrap();
        let logits = net.logits(&net.features(&x).unwrap()).unwrap();
        let v = logits.flatten_all().unwrap().to_vec1::<f32>().unwrap();
        let mut order: Vec<usize> = (0..v.len()).collect();
        order.sort_by(|a, b| v[*b].total_cmp(&v[*a]));
        eprintln!("{file}: top-5 {:?}", &order[..5]);
        assert!(
            plausible.contains(&order[0]),
            "{file}: top-5 {:?}",
            &order[..5]
        );
    }
}

#[test]
fn a_mismatched_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut t = candle_core::safetensors::load(
        common::installed(efficientnet::INSTALLED_FILE),
        &Device::Cpu,
    )
    .unwrap();
    t.remove("_blocks.3._bn1.running_var");
    let bad = dir.path().join("bad.safetensors");
    o2a_model::weights::save_safetensors(&bad, &t).unwrap();
    let e = EfficientNetLite0::load(&bad, &Device::Cpu)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("missing _blocks.3._bn1.running_var [144]"),
        "{e}"
    );
}
