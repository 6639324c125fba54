//! The ONNX extractor against onnxruntime: two small models built by
//! `scripts/make_onnx_fixtures.py` with the `onnx` package (a clip network
//! in PyTorch's NCTHW layout read at a non-final output, a frame network in
//! TensorFlow's NHWC layout averaged over frames), run by onnxruntime 1.32 on
//! formula frames; tract must give the same vectors.

use std::path::PathBuf;

use image::RgbImage;
use o2a_model::onnx::OnnxNet;
use o2a_model::spec::{OnnxInput, OnnxLayout, OnnxSpec};

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

/// The script's `frame(t, h, w)`.
fn formula_frames(t: usize, h: usize, w: usize) -> Vec<RgbImage> {
    (0..t)
        .map(|ti| {
            RgbImage::from_fn(w as u32, h as u32, |x, y| {
                let (x, y) = (x as usize, y as usize);
                let px =
                    |c: usize| ((ti * 37 + y * 11 + x * 7 + c * 53 + (y * x) % 13) % 256) as u8;
                image::Rgb([px(0), px(1), px(2)])
            })
        })
        .collect()
}

fn golden(model: &str, output: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(fixtures().join("onnx_golden.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v[model][output]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn assert_close(ours: &[f32], want: &[f64]) {
    assert_eq!(ours.len(), want.len());
    for (i, (a, b)) in ours.iter().zip(want).enumerate() {
        assert!(
            (*a as f64 - b).abs() <= 1e-5 * (1.0 + b.abs()),
            "element {i}: tract {a}, onnxruntime {b}"
        );
    }
}

fn spec(
    file: &str,
    layout: OnnxLayout,
    frames: usize,
    size: usize,
    output: Option<&str>,
) -> OnnxSpec {
    OnnxSpec {
        path: fixtures().join(file),
        input: OnnxInput {
            frames,
            size,
            layout,
            range: [0.0, 1.0],
            mean: [0.0; 3],
            std: [1.0; 3],
        },
        output: output.map(str::to_string),
    }
}

#[test]
fn clip_model_ncthw_matches_onnxruntime_at_a_named_output() {
    let mut s = spec("video_ncthw.onnx", OnnxLayout::Ncthw, 8, 32, Some("pooled"));
    s.input.mean = [0.485, 0.456, 0.406];
    s.input.std = [0.229, 0.224, 0.225];
    let net = OnnxNet::load(&s).unwrap();
    assert_eq!(net.len(), 4);
    let v = net.clip_vector(&formula_frames(8, 32, 32)).unwrap();
    assert_close(&v, &golden("video_ncthw", "pooled"));
    // The same model read at its declared first output.
    s.output = None;
    let net = OnnxNet::load(&s).unwrap();
    let v = net.clip_vector(&formula_frames(8, 32, 32)).unwrap();
    assert_close(&v, &golden("video_ncthw", "logits"));
}

#[test]
fn frame_model_nhwc_averages_frames_like_onnxruntime() {
    let mut s = spec("frame_nhwc.onnx", OnnxLayout::Nhwc, 4, 24, None);
    s.input.range = [-1.0, 1.0];
    let net = OnnxNet::load(&s).unwrap();
    let v = net.clip_vector(&formula_frames(4, 24, 24)).unwrap();
    assert_close(&v, &golden("frame_nhwc", "features"));
}

#[test]
fn wrong_layout_or_output_is_a_clear_error() {
    // NCTHW fed to a frame model: the shapes cannot agree.
    let s = spec("frame_nhwc.onnx", OnnxLayout::Ncthw, 4, 24, None);
    let e = OnnxNet::load(&s)
        .err()
        .expect("layout mismatch must fail")
        .to_string();
    assert!(
        e.contains("frame_nhwc.onnx") && e.contains("onnx.input"),
        "{e}"
    );
    let s = spec(
        "video_ncthw.onnx",
        OnnxLayout::Ncthw,
        8,
        32,
        Some("no_such_tensor"),
    );
    let e = OnnxNet::load(&s)
        .err()
        .expect("unknown output must fail")
        .to_string();
    assert!(e.contains("onnx.output"), "{e}");
    let s = spec("missing.onnx", OnnxLayout::Ncthw, 8, 32, None);
    let e = OnnxNet::load(&s)
        .err()
        .expect("missing file must fail")
        .to_string();
    assert!(e.contains("missing.onnx") && e.contains("onnx.path"), "{e}");
}
