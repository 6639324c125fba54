//! C3D as a whole: the thesis's parameter counts, tap shapes, that taps agree
//! with each other, weights round-trips and bad weights files.

use std::collections::HashMap;

use candle_core::{DType, Device, Tensor};
use o2a_model::c3d::{C3d, C3dConfig, Tap};
use o2a_model::{init, weights};

mod common;

#[test]
fn parameter_counts_equal_the_thesis() {
    // Table 3.3 (NN:UCF101, NC=101) and Table 4.7 (NN:MIME, NC=20).
    assert_eq!(C3dConfig::paper(101).num_params(), 78_409_573);
    assert_eq!(C3dConfig::paper(20).num_params(), 78_077_716);
    assert_eq!(C3dConfig::paper(101).pool5_len(), 8192);
}

#[test]
fn built_network_holds_exactly_the_counted_parameters() {
    let cfg = C3dConfig::paper(101);
    let (varmap, vb) = init::random_var_map(&cfg, 0, &Device::Cpu).unwrap();
    let _net = C3d::new(cfg.clone(), vb).unwrap();
    let total: usize = varmap.all_vars().iter().map(|v| v.elem_count()).sum();
    assert_eq!(total, 78_409_573);
}

#[test]
fn summary_follows_table_3_2() {
    let rows = C3dConfig::paper(101).summary();
    let find = |n: &str| rows.iter().find(|r| r.0 == n).unwrap().1.clone();
    assert_eq!(find("conv1"), "(64, 16, 112, 112)");
    assert_eq!(find("pool1"), "(64, 16, 56, 56)");
    assert_eq!(find("pool2"), "(128, 8, 28, 28)");
    assert_eq!(find("pool4"), "(512, 2, 7, 7)");
    assert_eq!(find("zeropad5"), "(512, 2, 8, 8)");
    assert_eq!(find("pool5"), "(512, 1, 4, 4)");
    assert_eq!(find("flatten"), "(8192)");
    assert_eq!(find("fc8"), "(101)");
    assert_eq!(rows.iter().map(|r| r.2).sum::<usize>(), 78_409_573);
}

fn small() -> C3dConfig {
    // The CPU profile's structure on a smaller input, for fast tests.
    C3dConfig {
        num_classes: 5,
        channels: [4, 4, 8, 8, 8, 8, 8, 8],
        fc: 16,
        frames: 16,
        size: 32,
    }
}

#[test]
fn taps_have_their_widths_and_agree_with_each_other() {
    let cfg = small();
    let vb = init::random_var_builder(&cfg, 3, &Device::Cpu).unwrap();
    let net = C3d::new(cfg.clone(), vb).unwrap();
    let x = Tensor::rand(0f32, 1.0, (2, 3, 16, 32, 32), &Device::Cpu).unwrap();
    let all = net.forward_taps(&x, &Tap::C3D).unwrap();
    // pool5: 8 channels x 1 x ((32/16 + 1)/2 = 1) x 1
    assert_eq!(cfg.pool5_len(), 8);
    for t in Tap::C3D {
        assert_eq!(all[&t].dims(), &[2, cfg.tap_len(t).unwrap()], "{t:?}");
    }
    // Asking for pool5 only computes just that and gives the same numbers.
    let p5 = net.forward_taps(&x, &[Tap::Pool5]).unwrap();
    assert_eq!(p5.len(), 1);
    let diff = (&p5[&Tap::Pool5] - &all[&Tap::Pool5])
        .unwrap()
        .abs()
        .unwrap()
        .max_all()
        .unwrap();
    assert_eq!(diff.to_scalar::<f32>().unwrap(), 0.0);
    // Concatenation in the order given.
    let cat = net.action_vector(&x, &[Tap::Fc6, Tap::Pool5]).unwrap();
    assert_eq!(cat.dims(), &[2, 16 + 8]);
    let head = cat.narrow(1, 0, 16).unwrap();
    let d = (&head - &all[&Tap::Fc6])
        .unwrap()
        .abs()
        .unwrap()
        .max_all()
        .unwrap();
    assert_eq!(d.to_scalar::<f32>().unwrap(), 0.0);
    // Logits without dropout equal fc8.
    let logits = net.logits(&x, None).unwrap();
    let d = (&logits - &all[&Tap::Fc8])
        .unwrap()
        .abs()
        .unwrap()
        .max_all()
        .unwrap();
    assert!(d.to_scalar::<f32>().unwrap() < 1e-6);
}

/// A batch on the candle backend gives each clip's pool5 the bits it gets
/// alone: the fused convolutions run clip by clip, their im2col blocks and
/// gemm shapes set by one clip's shape.
#[test]
fn a_batch_gives_each_clips_pool5_the_bits_it_gets_alone() {
    let cfg = small();
    let vb = init::random_var_builder(&cfg, 4, &Device::Cpu).unwrap();
    let net = C3d::new(cfg, vb).unwrap().with_onednn(None).unwrap();
    let x = Tensor::rand(0f32, 1.0, (5, 3, 16, 32, 32), &Device::Cpu).unwrap();
    let batch = net.forward_taps(&x, &[Tap::Pool5]).unwrap();
    for i in 0..5 {
        let one = net
            .forward_taps(&x.narrow(0, i, 1).unwrap(), &[Tap::Pool5])
            .unwrap();
        let a = batch[&Tap::Pool5].get(i).unwrap().to_vec1::<f32>().unwrap();
        let b = one[&Tap::Pool5].get(0).unwrap().to_vec1::<f32>().unwrap();
        assert_eq!(a, b, "clip {i}");
    }
}

#[test]
fn same_seed_same_weights_other_seed_other_weights() {
    let cfg = small();
    let a = init::random_params(&cfg, 1);
    let b = init::random_params(&cfg, 1);
    let c = init::random_params(&cfg, 2);
    assert_eq!(a["conv1.weight"], b["conv1.weight"]);
    assert_ne!(a["conv1.weight"], c["conv1.weight"]);
    // Glorot bound sqrt(6/(fan_in+fan_out)): conv1 (4 out, 3 in, 27 taps) = sqrt(6/189).
    let bound = (6.0f32 / 189.0).sqrt();
    assert!(a["conv1.weight"].iter().all(|v| v.abs() <= bound));
    assert!(a["conv1.weight"].iter().any(|v| v.abs() > 0.9 * bound));
    assert!(a["conv1.bias"].iter().all(|v| *v == 0.0));
}

fn to_tensors(cfg: &C3dConfig, seed: u64) -> HashMap<String, Tensor> {
    let shapes = cfg.param_shapes();
    init::random_params(cfg, seed)
        .into_iter()
        .map(|(k, v)| {
            let t = Tensor::from_vec(v, shapes[&k].as_slice(), &Device::Cpu).unwrap();
            (k, t)
        })
        .collect()
}

#[test]
fn safetensors_round_trip_gives_the_same_network() {
    let cfg = small();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.safetensors");
    weights::save_safetensors(&path, &to_tensors(&cfg, 5)).unwrap();
    let loaded = C3d::new(
        cfg.clone(),
        weights::load_var_builder(&path, &cfg, &Device::Cpu).unwrap(),
    )
    .unwrap();
    let direct = C3d::new(
        cfg.clone(),
        init::random_var_builder(&cfg, 5, &Device::Cpu).unwrap(),
    )
    .unwrap();
    let x = Tensor::rand(0f32, 1.0, (1, 3, 16, 32, 32), &Device::Cpu).unwrap();
    let a = loaded.action_vector(&x, &[Tap::Fc7]).unwrap();
    let b = direct.action_vector(&x, &[Tap::Fc7]).unwrap();
    let d = (a - b)
        .unwrap()
        .abs()
        .unwrap()
        .max_all()
        .unwrap()
        .to_scalar::<f32>()
        .unwrap();
    assert_eq!(d, 0.0);
}

fn load_err(path: &std::path::Path, cfg: &C3dConfig) -> String {
    match weights::load_var_builder(path, cfg, &Device::Cpu) {
        Ok(_) => panic!("{} loaded but should not have", path.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn mismatched_truncated_and_nan_weights_are_clear_errors() {
    let cfg = small();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.safetensors");
    let mut t = to_tensors(&cfg, 5);
    t.remove("fc8.bias");
    t.insert(
        "fc9.weight".into(),
        Tensor::zeros((2, 2), DType::F32, &Device::Cpu).unwrap(),
    );
    t.insert(
        "conv2.weight".into(),
        Tensor::zeros((4, 4, 3, 3, 1), DType::F32, &Device::Cpu).unwrap(),
    );
    weights::save_safetensors(&path, &t).unwrap();
    let msg = load_err(&path, &cfg);
    assert!(msg.contains("missing fc8.bias [5]"), "{msg}");
    assert!(msg.contains("unexpected fc9.weight [2, 2]"), "{msg}");
    assert!(
        msg.contains("conv2.weight: expected [4, 4, 3, 3, 3], found [4, 4, 3, 3, 1]"),
        "{msg}"
    );

    weights::save_safetensors(&path, &to_tensors(&cfg, 5)).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let msg = load_err(&path, &cfg);
    assert!(
        msg.contains("w.safetensors") && msg.contains("not a valid safetensors file"),
        "{msg}"
    );

    let mut t = to_tensors(&cfg, 5);
    t.insert(
        "fc6.bias".into(),
        Tensor::new(&[f32::NAN; 16], &Device::Cpu).unwrap(),
    );
    weights::save_safetensors(&path, &t).unwrap();
    let msg = load_err(&path, &cfg);
    assert!(msg.contains("fc6.bias contains NaN"), "{msg}");

    let msg = load_err(&dir.path().join("none.pth"), &cfg);
    assert!(msg.contains("none.pth: file not found"), "{msg}");
}

#[test]
fn real_demo_through_the_paper_network() {
    // One real thesis demonstration through Table 3.2 with random weights
    // (Baseline-R): pool5 is 8192-d, finite, and non-negative (after ReLU).
    let Some(root) = o2a_data::search::thesis_demos_for_tests() else {
        return;
    };
    let clip = o2a_data::read_frame_folder(&root.join("reach/human_0deg")).unwrap();
    let x = o2a_model::clip_to_tensor(&clip, &Default::default(), &Device::Cpu).unwrap();
    let cfg = C3dConfig::paper(101);
    let net = C3d::new(
        cfg.clone(),
        init::random_var_builder(&cfg, 0, &Device::Cpu).unwrap(),
    )
    .unwrap();
    let v = net
        .action_vector(&x.unsqueeze(0).unwrap(), &[Tap::Pool5])
        .unwrap();
    assert_eq!(v.dims(), &[1, 8192]);
    let v = v.flatten_all().unwrap().to_vec1::<f32>().unwrap();
    assert!(v.iter().all(|x| x.is_finite() && *x >= 0.0));
    assert!(v.iter().any(|x| *x > 0.0));
}

/// The tiny C3D of `scripts/make_pth_fixtures.py` (channels 1,2,...,2; fc 4; NC 3).
fn tiny() -> C3dConfig {
    C3dConfig {
        num_classes: 3,
        channels: [1, 2, 2, 2, 2, 2, 2, 2],
        fc: 4,
        frames: 16,
        size: 32,
    }
}

fn fixture(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

#[test]
fn pytorch_checkpoints_load_in_both_formats() {
    // Fixtures written without torch by scripts/make_pth_fixtures.py, which
    // emits torch.save's pickles (zip format, torch >= 1.6; legacy format,
    // torch < 1.6, as c3d-pytorch's c3d.pickle): tensor k in name order holds
    // (k + 1) * 0.01 * arange(n) - 1.
    let cfg = tiny();
    let shapes = cfg.param_shapes(); // BTreeMap: name order
    for file in [
        "c3d_tiny_zip.pth",
        "c3d_tiny_legacy.pickle",
        "c3d_tiny_dataparallel.pth",
    ] {
        let path = fixture(file);
        let t = weights::read_tensors(&path, &Device::Cpu).unwrap();
        assert_eq!(t.len(), 22, "{file}");
        for (k, (name, shape)) in shapes.iter().enumerate() {
            let v = &t[name];
            assert_eq!(v.dims(), shape.as_slice(), "{file} {name}");
            let got = v.flatten_all().unwrap().to_vec1::<f32>().unwrap();
            for (i, g) in got.iter().enumerate() {
                let want = ((k + 1) as f64 * 0.01 * i as f64 - 1.0) as f32;
                assert!((g - want).abs() < 1e-6, "{file} {name}[{i}]: {g} vs {want}");
            }
        }
        // and they pass the architecture check of the c3d-pytorch naming
        let net = C3d::new(
            cfg.clone(),
            weights::load_var_builder(&path, &cfg, &Device::Cpu).unwrap(),
        )
        .unwrap();
        let x = Tensor::ones((1, 3, 16, 32, 32), DType::F32, &Device::Cpu).unwrap();
        assert_eq!(net.action_vector(&x, &[Tap::Fc8]).unwrap().dims(), &[1, 3]);
    }
}

#[test]
fn truncated_or_foreign_pytorch_files_are_clear_errors() {
    let cfg = tiny();
    let dir = tempfile::tempdir().unwrap();
    let legacy = std::fs::read(fixture("c3d_tiny_legacy.pickle")).unwrap();
    let p = dir.path().join("cut.pickle");
    // cut inside the raw storages
    std::fs::write(&p, &legacy[..legacy.len() - 100]).unwrap();
    let msg = load_err(&p, &cfg);
    assert!(
        msg.contains("cut.pickle") && msg.contains("truncated"),
        "{msg}"
    );
    // cut inside the state dict's pickle
    std::fs::write(&p, &legacy[..200]).unwrap();
    let msg = load_err(&p, &cfg);
    assert!(msg.contains("truncated or corrupt"), "{msg}");
    // not a checkpoint at all
    let p = dir.path().join("junk.pth");
    std::fs::write(&p, b"hello, this is not a checkpoint").unwrap();
    let msg = load_err(&p, &cfg);
    assert!(msg.contains("no magic number"), "{msg}");
    let p = dir.path().join("tiny.pth");
    std::fs::write(&p, b"PK").unwrap();
    assert!(load_err(&p, &cfg).contains("too short"));
    // a zip checkpoint cut in half
    let zip = std::fs::read(fixture("c3d_tiny_zip.pth")).unwrap();
    let p = dir.path().join("half.pth");
    std::fs::write(&p, &zip[..zip.len() / 2]).unwrap();
    let msg = load_err(&p, &cfg);
    assert!(
        msg.contains("half.pth") && msg.contains("not a readable PyTorch checkpoint"),
        "{msg}"
    );
}

#[test]
fn weights_carry_their_input_normalisation() {
    let cfg = small();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.safetensors");
    let meta = weights::normalisation_to_metadata(Some([133.3, 135.5, 134.25]), 68.8);
    weights::save_safetensors_with(&path, &to_tensors(&cfg, 5), meta).unwrap();
    // the file still loads as weights
    weights::load_var_builder(&path, &cfg, &Device::Cpu).unwrap();
    let m = weights::read_metadata(&path).unwrap();
    assert_eq!(
        m[weights::META_NORMALISATION],
        "mean=133.3,135.5,134.25;scale=68.8"
    );
    // nothing given: the file's normalisation
    let p = weights::preprocess_for(Some(&path), &cfg, None, None).unwrap();
    assert_eq!(p.mean, Some([133.3, 135.5, 134.25]));
    assert_eq!(p.scale, 68.8);
    assert_eq!((p.frames, p.size), (16, 32));
    // explicit values win
    let p = weights::preprocess_for(Some(&path), &cfg, Some([0.0; 3]), Some(255.0)).unwrap();
    assert_eq!((p.mean, p.scale), (Some([0.0; 3]), 255.0));
    // a file without metadata, or no file: the thesis's default
    let plain = dir.path().join("plain.safetensors");
    weights::save_safetensors(&plain, &to_tensors(&cfg, 5)).unwrap();
    let p = weights::preprocess_for(Some(&plain), &cfg, None, None).unwrap();
    assert_eq!((p.mean, p.scale), (None, 255.0));
    let p = weights::preprocess_for(None, &cfg, None, None).unwrap();
    assert_eq!((p.mean, p.scale), (None, 255.0));
    // bad metadata is an error naming the key
    let mut bad = std::collections::HashMap::new();
    bad.insert(
        weights::META_NORMALISATION.to_string(),
        "mean=1,2;scale=3".to_string(),
    );
    weights::save_safetensors_with(&path, &to_tensors(&cfg, 5), bad).unwrap();
    let e = weights::preprocess_for(Some(&path), &cfg, None, None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("o2a.input_normalisation") && e.contains("needs 3 numbers"),
        "{e}"
    );
}

#[test]
fn installed_weights_are_checked_against_their_sidecar() {
    let cfg = small();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.safetensors");
    weights::save_safetensors(&path, &to_tensors(&cfg, 5)).unwrap();
    let sha = o2a_core::results::sha256_hex(&std::fs::read(&path).unwrap());
    std::fs::write(
        dir.path().join("w.yaml"),
        format!("sha256: {sha}\nbytes: 1\n"),
    )
    .unwrap();
    weights::load_var_builder(&path, &cfg, &Device::Cpu).unwrap();
    // other weights under the same name: refused, naming the sidecar
    weights::save_safetensors(&path, &to_tensors(&cfg, 6)).unwrap();
    let msg = load_err(&path, &cfg);
    assert!(
        msg.contains("does not match") && msg.contains("w.yaml") && msg.contains("make pretrain"),
        "{msg}"
    );
}

/// The oneDNN backend against candle on the paper profile (Table 3.2) with
/// seeded random weights and a real demonstration clip: f32 to 1e-4, bf16
/// (AMX where the CPU has it) to 1e-2 relative, on pool5 and fc6.
#[test]
fn onednn_matches_candle_on_pool5_and_fc6() {
    if !common::onednn_required() {
        return;
    }
    use o2a_model::dnnl::Precision;
    let cfg = C3dConfig::paper(101);
    let vb = o2a_model::init::random_var_builder(&cfg, 7, &Device::Cpu).unwrap();
    let candle = C3d::new(cfg.clone(), vb)
        .unwrap()
        .with_onednn(None)
        .unwrap();
    let v: Vec<f32> = (0..3 * 16 * 112 * 112)
        .map(|i| ((i * 7919 % 251) as f32) / 251.0)
        .collect();
    let x = Tensor::from_vec(v, (1, 3, 16, 112, 112), &Device::Cpu).unwrap();
    let want = candle.forward_taps(&x, &[Tap::Pool5, Tap::Fc6]).unwrap();
    let mut precisions = vec![(Precision::F32, 1e-4f32)];
    if o2a_model::dnnl::bf16_supported() {
        precisions.push((Precision::Bf16, 1e-2));
    } else {
        // the refusal on such a CPU: src/dnnl/tests.rs checks it
        eprintln!("NOTE: this CPU has no oneDNN bf16 kernels; bf16 not compared here");
        assert!(candle.clone().with_onednn(Some(Precision::Bf16)).is_err());
    }
    for (p, tol) in precisions {
        let net = candle.clone().with_onednn(Some(p)).unwrap();
        let got = net.forward_taps(&x, &[Tap::Pool5, Tap::Fc6]).unwrap();
        for tap in [Tap::Pool5, Tap::Fc6] {
            let a = got[&tap].flatten_all().unwrap().to_vec1::<f32>().unwrap();
            let b = want[&tap].flatten_all().unwrap().to_vec1::<f32>().unwrap();
            let scale = b.iter().fold(0f32, |m, v| m.max(v.abs()));
            let err = a
                .iter()
                .zip(&b)
                .fold(0f32, |m, (x, y)| m.max((x - y).abs()))
                / scale;
            eprintln!("{p:?} {tap:?}: relative error {err:.2e}");
            // Seen once (bf16 pool5, 0.277, machine busy compiling) and not
            // reproduced in 16 reruns under load: say what went wrong.
            let off = a
                .iter()
                .zip(&b)
                .filter(|(x, y)| (*x - *y).abs() > tol * scale)
                .count();
            let zeros = (
                a.iter().filter(|x| **x == 0.0).count(),
                b.iter().filter(|x| **x == 0.0).count(),
            );
            assert!(
                err <= tol,
                "{p:?} {tap:?}: {err:.2e} > {tol:e}; {off} of {} values off, zeros got/want {zeros:?}",
                a.len()
            );
        }
    }
}

/// The known answer is scripts/conv_flops.py's, counted another way (numpy
/// window sums of each axis's inside-the-frame indicator): the eight 3x3x3
/// convolutions of Table 3.2 at their inputs, taps on the padding left out;
/// fc6 adds 2 x 8192 x 4096, fc7 2 x 4096 x 4096, fc8 2 x 4096 x 101.
#[test]
fn flops_of_the_paper_profile_are_table_3_2s() {
    let cfg = C3dConfig::paper(101);
    let pool5 = 65_919_374_336u64;
    let fc6 = pool5 + 2 * 8192 * 4096;
    let fc7 = fc6 + 2 * 4096 * 4096;
    assert_eq!(cfg.flops(Tap::Pool5), Some(pool5));
    assert_eq!(cfg.flops(Tap::Fc6), Some(fc6));
    assert_eq!(cfg.flops(Tap::Fc7), Some(fc7));
    assert_eq!(cfg.flops(Tap::Fc8), Some(fc7 + 2 * 4096 * 101));
    assert_eq!(cfg.flops(Tap::Mixed5c), None);
}

/// A batch on oneDNN gives each clip the pool5 bits it gets alone (the
/// paper profile's shapes, where oneDNN picks its kernels by shape).
#[test]
fn a_batch_on_onednn_gives_each_clip_the_bits_it_gets_alone() {
    if !common::onednn_required() {
        return;
    }
    use o2a_model::dnnl::Precision;
    let cfg = C3dConfig::paper(101);
    let vb = o2a_model::init::random_var_builder(&cfg, 7, &Device::Cpu).unwrap();
    let mut precisions = vec![Precision::F32];
    if o2a_model::dnnl::bf16_supported() {
        precisions.push(Precision::Bf16);
    }
    let candle = C3d::new(cfg, vb).unwrap();
    let x = Tensor::rand(0f32, 1.0, (3, 3, 16, 112, 112), &Device::Cpu).unwrap();
    for p in precisions {
        let net = candle.clone().with_onednn(Some(p)).unwrap();
        let batch = net.forward_taps(&x, &[Tap::Pool5, Tap::Fc6]).unwrap();
        for i in 0..3 {
            let one = net
                .forward_taps(&x.narrow(0, i, 1).unwrap(), &[Tap::Pool5, Tap::Fc6])
                .unwrap();
            let a = batch[&Tap::Pool5].get(i).unwrap().to_vec1::<f32>().unwrap();
            let b = one[&Tap::Pool5].get(0).unwrap().to_vec1::<f32>().unwrap();
            assert_eq!(a, b, "{p:?} pool5 clip {i}");
            // fc6 is candle's matmul on the whole batch, whose kernels
            // depend on the batch's size: the same to rounding, not bits.
            let a = batch[&Tap::Fc6].get(i).unwrap().to_vec1::<f32>().unwrap();
            let b = one[&Tap::Fc6].get(0).unwrap().to_vec1::<f32>().unwrap();
            let want: Vec<f64> = b.iter().map(|v| *v as f64).collect();
            let e = common::rel_err(&a, &want);
            assert!(e <= 1e-5, "{p:?} fc6 clip {i}: relative error {e:e}");
        }
    }
}
