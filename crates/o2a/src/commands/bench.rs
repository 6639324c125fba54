//! `o2a bench`: benchmarks writing results/bench/*.csv.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};

use o2a_experiment::Tap;

use crate::cli::{BenchCommand, ProfileArg, WorldArgs};
use crate::commands::model::profile_config;

pub fn run(cmd: BenchCommand) -> Result<ExitCode> {
    match cmd {
        BenchCommand::C3d {
            profile,
            repeats,
            out,
            export,
        } => bench_c3d(profile, repeats, &out, &export),
        BenchCommand::I3d {
            repeats,
            out,
            export,
            weights,
        } => bench_i3d(weights, repeats, &out, &export),
        BenchCommand::Onnx {
            export,
            repeats,
            out,
        } => bench_onnx(&export, repeats, &out),
        BenchCommand::Env { world, steps, out } => bench_env(&world, steps, &out),
        BenchCommand::Ddpg { repeats, out } => bench_ddpg(repeats, &out),
        BenchCommand::Train {
            repeats,
            batch,
            out,
        } => bench_train(repeats, batch, &out),
        BenchCommand::Serve(a) => crate::commands::serve::bench(a),
        BenchCommand::Peak {
            repeats,
            threads,
            out,
        } => bench_peak(repeats, threads, &out),
    }
}

/// The f32 FMA peak and each whole-clip case's floor under it: the cases of
/// `bench c3d` (paper profile) and `bench i3d`, with their inputs' shapes,
/// so scripts/bench_table.py sets each floor beside the timings.
fn bench_peak(repeats: usize, threads: Option<usize>, out: &Path) -> Result<ExitCode> {
    let threads = threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let peak = o2a_model::bench::peak::f32_fma_peak(threads, repeats);
    let gflops = peak.flop_per_s / 1e9;
    println!(
        "f32 FMA peak: {gflops:.1} GFLOP/s ({}, {threads} threads, best of {repeats})",
        peak.isa
    );
    let c3d = profile_config(ProfileArg::Paper, 101);
    let i3d = o2a_model::I3dConfig::default();
    let c3d_shape = format!("1x3x{}x{}x{}", c3d.frames, c3d.size, c3d.size);
    let i3d_shape = format!("1x3x{}x{}x{}", i3d.frames, i3d.size, i3d.size);
    let cases = [
        ("c3d", "clip_pool5", &c3d_shape, c3d.flops(Tap::Pool5)),
        ("c3d", "clip_fc6", &c3d_shape, c3d.flops(Tap::Fc6)),
        ("i3d", "clip_mixed_5c", &i3d_shape, i3d.flops(Tap::Mixed5c)),
        ("i3d", "clip_logits", &i3d_shape, i3d.flops(Tap::Logits)),
    ];
    let mut csv =
        String::from("network,case,shape,gflop,isa,threads,peak_gflop_per_s,floor_secs,repeats\n");
    for (net, case, shape, flops) in cases {
        let flops = flops.context("a tap of the other network")? as f64;
        let floor = flops / peak.flop_per_s;
        csv.push_str(&format!(
            "{net},{case},{shape},{:.3},{},{threads},{gflops:.2},{floor:.6},{repeats}\n",
            flops / 1e9,
            peak.isa
        ));
        println!(
            "{net:<4} {case:<14} {:>7.2} GFLOP  floor {floor:.4} s",
            flops / 1e9
        );
    }
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    o2a_core::atomic::write_atomic(out, csv.as_bytes())?;
    println!("wrote {}", out.display());
    Ok(ExitCode::SUCCESS)
}

/// tract-onnx on the exported C3D (the same weights and input as `bench
/// c3d` and onnxruntime), appended to the C3D CSV as `o2a-tract-onnx`.
fn bench_onnx(export: &Path, repeats: usize, out: &Path) -> Result<ExitCode> {
    use o2a_experiment::{OnnxInput, OnnxLayout, OnnxSpec};
    let model = export.join("c3d_pool5.onnx");
    let expect = o2a_runner::npy::read_matrix(&export.join("pool5.npy"))
        .with_context(|| "run `o2a bench c3d` first")?;
    // The input `bench c3d` used (and exported), rebuilt the same way.
    let cfg = match expect.ncols() {
        8192 => profile_config(ProfileArg::Paper, 101),
        _ => profile_config(ProfileArg::Cpu, 101),
    };
    let (frames, size) = (cfg.frames, cfg.size);
    let data = bench_input(&cfg, &candle_core::Device::Cpu)?
        .flatten_all()?
        .to_vec1::<f32>()?;
    let spec = OnnxSpec {
        path: model.clone(),
        input: OnnxInput {
            frames,
            size,
            layout: OnnxLayout::Ncthw,
            range: [0.0, 1.0],
            mean: [0.0; 3],
            std: [1.0; 3],
        },
        output: None,
    };
    let net = o2a_model::onnx::OnnxNet::load(&spec).with_context(|| {
        format!(
            "{}: run scripts/bench_onnx.py first, it saves the graph",
            model.display()
        )
    })?;
    let got = net.forward(data.clone())?;
    let scale = expect.iter().fold(0f64, |m, v| m.max(v.abs())).max(1.0);
    let err = got
        .iter()
        .zip(expect.iter())
        .fold(0f64, |m, (a, b)| m.max((f64::from(*a) - b).abs()))
        / scale;
    let repeats = repeats.max(1);
    let median = o2a_model::bench::time(repeats, || net.forward(data.clone()).map(|_| ()))?;
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let profile = if size == 112 { "paper" } else { "cpu" };
    let row = format!(
        "o2a-tract-onnx-0.23.10,{profile},clip_pool5,1x3x{frames}x{size}x{size},{median:.6},{repeats},{threads}\n"
    );
    let mut csv = std::fs::read_to_string(out)
        .with_context(|| format!("{}: run `o2a bench c3d` first", out.display()))?;
    csv.push_str(&row);
    o2a_core::atomic::write_atomic(out, csv.as_bytes())?;
    println!(
        "tract-onnx clip_pool5 {median:.4} s (median of {repeats}), max |tract - o2a| / max |pool5| = {err:.1e}"
    );
    if err > 1e-3 {
        bail!("tract's pool5 differs from o2a's by {err:.1e} (relative)");
    }
    Ok(ExitCode::SUCCESS)
}

fn bench_ddpg(repeats: usize, out: &Path) -> Result<ExitCode> {
    use o2a_learners::bench::{ddpg_update_ms, time_ms};
    use o2a_learners::reward::ClipEncoder;
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let mut csv = String::from("case,ms,repeats,threads\n");
    let add_n = |case: &str, ms: f64, n: usize, csv: &mut String| {
        println!("{case:<50} {ms:9.3} ms");
        csv.push_str(&format!("{case},{ms:.4},{n},{threads}\n"));
    };
    let add = |case: &str, ms: f64, csv: &mut String| add_n(case, ms, repeats, csv);
    let cfg = o2a_learners::ddpg::DdpgConfig::default();
    // At least 300 updates: the first tens run slower (the allocator and the
    // page cache settling), and 50 moved the ratio below by a fifth.
    let updates = repeats.max(300);
    add_n(
        "ddpg_update_400_300_batch64",
        ddpg_update_ms(&cfg, 9, 3, updates)?,
        updates,
        &mut csv,
    );
    // Its peer: the same update with softplus per element by the C library
    // (the same bits; o2a_learners::glibc_f32).
    add_n(
        "ddpg_update_400_300_batch64_per_element_softplus",
        o2a_learners::glibc_f32::per_element(|| ddpg_update_ms(&cfg, 9, 3, updates))?,
        updates,
        &mut csv,
    );
    let mut env = o2a_envs::Env::new(o2a_envs::WorldSpec::new(o2a_envs::Task::Reach))?;
    let cam = env.spec.camera;
    env.reset(0);
    let mut frames = vec![];
    let ms = time_ms(repeats, || {
        frames.clear();
        for _ in 0..16 {
            env.step(&[1.0, -1.0, 0.5])?;
            frames.push(env.render(&cam, 112, 112)?);
        }
        Ok(())
    })?;
    add("render_16_frames_112", ms, &mut csv);
    let device = candle_core::Device::Cpu;
    let c3d_cfg = o2a_model::C3dConfig::cpu(20);
    let vb = o2a_model::init::random_var_builder(&c3d_cfg, 0, &device)?;
    let enc = o2a_learners::reward::ActionNetEncoder {
        preprocess: o2a_model::Preprocess {
            frames: 16,
            size: c3d_cfg.size,
            ..Default::default()
        },
        model: o2a_model::ActionNet::C3d(o2a_model::C3d::new(c3d_cfg, vb)?),
        taps: vec![o2a_model::Tap::Pool5],
        device: device.clone(),
    };
    add(
        "encode_c3d_cpu_pool5",
        time_ms(repeats, || enc.encode(&frames).map(|_| ()))?,
        &mut csv,
    );
    let vgg = o2a_model::frames::FrameNet::Vgg(o2a_model::frames::FrameCnn::random(
        o2a_model::frames::VggConfig {
            width_div: 8,
            size: 112,
            frames: 16,
        },
        0,
        &device,
    )?);
    add(
        "encode_frame_cnn_vgg16_div8",
        time_ms(repeats, || vgg.encode(&frames).map(|_| ()))?,
        &mut csv,
    );
    let eff_path = o2a_core::installed_weights(o2a_model::efficientnet::INSTALLED_FILE);
    if eff_path.is_file() {
        let eff = o2a_model::frames::FrameNet::EfficientNet(
            o2a_model::efficientnet::EfficientNetLite0::load(&eff_path, &device)?,
        );
        add(
            "encode_efficientnet_lite0",
            time_ms(repeats.min(5), || eff.encode(&frames).map(|_| ()))?,
            &mut csv,
        );
    }
    // O2A's reward as the sim runs build it (the installed Kinetics-400 I3D,
    // backend auto): 16 frames of 112x112 resized to 224x224, to mixed_5c.
    let i3d_spec = o2a_model::spec::ExtractorSpec::kinetics_i3d(None);
    if matches!(&i3d_spec.weights, o2a_model::spec::WeightsSpec::File { path } if path.is_file()) {
        let (model, preprocess) = o2a_model::extractor::build(&i3d_spec, None, &device)?;
        let enc = o2a_learners::reward::ActionNetEncoder {
            model,
            taps: vec![o2a_model::Tap::Mixed5c],
            preprocess,
            device: device.clone(),
        };
        add(
            "encode_i3d_mixed_5c",
            time_ms(repeats.min(5), || enc.encode(&frames).map(|_| ()))?,
            &mut csv,
        );
    }
    let hog = o2a_model::frames::HogConfig::default();
    add(
        "encode_hog",
        time_ms(repeats, || hog.encode(&frames).map(|_| ()))?,
        &mut csv,
    );
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    o2a_core::atomic::write_atomic(out, csv.as_bytes())?;
    println!("wrote {}", out.display());
    Ok(ExitCode::SUCCESS)
}

fn bench_train(repeats: usize, batch: usize, out: &Path) -> Result<ExitCode> {
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    // The generic set's 20 classes, as `make pretrain` trains.
    let cfg = o2a_model::C3dConfig::cpu(20);
    let mut csv =
        String::from("impl,profile,case,shape,median_secs,repeats,threads,conv1_grad_vs_candle\n");
    for (label, r, err) in o2a_model::bench::time_training(&cfg, batch, repeats)? {
        println!(
            "{:<20} {:<22} {:>9.4} s  {label} (conv1 gradient {err:.1e} of candle's)",
            r.case, r.shape, r.median_secs
        );
        csv.push_str(&format!(
            "{label},cpu,{},{},{:.6},{},{threads},{err:.2e}\n",
            r.case, r.shape, r.median_secs, r.repeats
        ));
    }
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    o2a_core::atomic::write_atomic(out, csv.as_bytes())?;
    println!("wrote {}", out.display());
    Ok(ExitCode::SUCCESS)
}

fn bench_env(world: &WorldArgs, steps: usize, out: &Path) -> Result<ExitCode> {
    let spec = world.spec()?;
    let mut env = o2a_envs::Env::new(spec)?;
    let n = env.n_actions();
    let act = |t: usize| -> Vec<f64> {
        (0..n)
            .map(|i| 3.0 * (0.07 * t as f64 + 1.3 * i as f64).sin())
            .collect()
    };
    let cam = env.spec.camera;
    env.reset(0);
    let start = std::time::Instant::now();
    for t in 0..steps {
        env.step(&act(t))?;
    }
    let step_us = start.elapsed().as_secs_f64() * 1e6 / steps as f64;
    env.reset(0);
    env.render(&cam, 112, 112)?; // create the GL context outside the timing
    let start = std::time::Instant::now();
    for t in 0..steps {
        env.step(&act(t))?;
        env.render(&cam, 112, 112)?;
    }
    let render_us = start.elapsed().as_secs_f64() * 1e6 / steps as f64;
    let mut csv = String::from("impl,task,shift,case,us_per_env_step,steps\n");
    for (case, us) in [("step", step_us), ("step+render112", render_us)] {
        csv.push_str(&format!(
            "o2a-mujoco-rs,{},{},{case},{us:.2},{steps}\n",
            world.task, world.shift
        ));
        println!("{case:<16} {us:9.2} us per environment step (5 physics steps)");
    }
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    o2a_core::atomic::write_atomic(out, csv.as_bytes())?;
    // What the peer must do to render the same frames: this camera, at the
    // world's viewport (the thesis scene renders 640x360), resized to 112.
    let (vw, vh) = env.spec.viewport.map_or((112, 112), |[w, h]| (w, h));
    let peer = out.with_extension("render.json");
    let json = serde_json::json!({
        "lookat": cam.lookat,
        "distance": cam.distance,
        "azimuth": cam.azimuth_deg,
        "elevation": cam.elevation_deg,
        "render_width": vw,
        "render_height": vh,
        "size": 112,
    });
    o2a_core::atomic::write_atomic(&peer, format!("{json}\n").as_bytes())?;
    println!(
        "wrote {} and {} (peer: o2a env xml --task {} --shift {} > w.xml; python3 scripts/bench_mujoco_py.py w.xml {} 2000 {} {} {})",
        out.display(),
        peer.display(),
        world.task,
        world.shift,
        out.display(),
        world.task,
        world.shift,
        peer.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn bench_c3d(profile: ProfileArg, repeats: usize, out: &Path, export: &Path) -> Result<ExitCode> {
    use candle_core::{Device, Tensor};
    let cfg = profile_config(profile, 101);
    let profile = profile.name();
    let dev = Device::Cpu;
    let shapes = cfg.param_shapes();
    let tensors: std::collections::HashMap<String, Tensor> =
        o2a_model::init::random_params(&cfg, 0)
            .into_iter()
            .map(|(k, v)| Tensor::from_vec(v, shapes[&k].as_slice(), &dev).map(|t| (k, t)))
            .collect::<candle_core::Result<_>>()?;
    std::fs::create_dir_all(export)?;
    o2a_model::weights::save_safetensors(&export.join("weights.safetensors"), &tensors)?;
    let vb = candle_nn::VarBuilder::from_tensors(tensors, candle_core::DType::F32, &dev);
    let net = o2a_model::C3d::new(cfg.clone(), vb)?.with_onednn(None)?;
    let x = bench_input(&cfg, &dev)?;
    let flat = x.flatten_all()?.to_vec1::<f32>()?;
    let dims = x.dims().to_vec();
    o2a_runner::npy::write_array(&export.join("input.npy"), &dims, &flat)?;
    let pool5 = net
        .action_vector(&x, &[Tap::Pool5])?
        .flatten_all()?
        .to_vec1::<f32>()?;
    o2a_runner::npy::write_array(&export.join("pool5.npy"), &[1, pool5.len()], &pool5)?;
    let rows = o2a_model::bench::time_c3d(&net, &x, repeats)?;
    let onednn = o2a_model::bench::time_onednn(
        &o2a_model::ActionNet::C3d(net),
        &x,
        Tap::Pool5,
        &[("clip_pool5", Tap::Pool5), ("clip_fc6", Tap::Fc6)],
        repeats,
    )?;
    finish_bench(profile, &rows, onednn, out, "bench_onnx.py", export)
}

/// The C3D benches' fixed input: a real demonstration if one is on the
/// search path, else noise.
fn bench_input(
    cfg: &o2a_model::C3dConfig,
    dev: &candle_core::Device,
) -> Result<candle_core::Tensor> {
    Ok(match o2a_data::find_data("thesis-demos") {
        Ok(root) => {
            let clip = o2a_data::read_frame_folder(&root.join("push/gripper_0deg"))?;
            let pre = o2a_model::Preprocess {
                frames: cfg.frames,
                size: cfg.size,
                ..Default::default()
            };
            o2a_model::clip_to_tensor(&clip, &pre, dev)?.unsqueeze(0)?
        }
        Err(_) => {
            candle_core::Tensor::rand(0f32, 1.0, (1, 3, cfg.frames, cfg.size, cfg.size), dev)?
        }
    })
}

/// Writes the candle and oneDNN timings of one network as a CSV (atomically)
/// and names the peer script that appends onnxruntime's.
fn finish_bench(
    profile: &str,
    candle: &[o2a_model::bench::Timing],
    onednn: Vec<(&str, o2a_model::bench::Timing, f32)>,
    out: &Path,
    peer: &str,
    export: &Path,
) -> Result<ExitCode> {
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let mut csv = String::from("impl,profile,case,shape,median_secs,repeats,threads\n");
    for r in candle {
        csv.push_str(&format!(
            "o2a-candle,{profile},{},{},{:.6},{},{threads}\n",
            r.case, r.shape, r.median_secs, r.repeats
        ));
        println!(
            "{:<16} {:<22} {:>9.4} s  candle",
            r.case, r.shape, r.median_secs
        );
    }
    for (label, r, err) in onednn {
        csv.push_str(&format!(
            "{label},{profile},{},{},{:.6},{},{threads}\n",
            r.case, r.shape, r.median_secs, r.repeats
        ));
        println!(
            "{:<16} {:<22} {:>9.4} s  {label} ({err:.1e} of candle)",
            r.case, r.shape, r.median_secs
        );
    }
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    o2a_core::atomic::write_atomic(out, csv.as_bytes())?;
    println!(
        "wrote {} (peer: python3 scripts/{peer} {} {})",
        out.display(),
        export.display(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn bench_i3d(
    weights: Option<PathBuf>,
    repeats: usize,
    out: &Path,
    export: &Path,
) -> Result<ExitCode> {
    use candle_core::Device;
    use o2a_model::i3d;
    let dev = Device::Cpu;
    let path = weights.unwrap_or_else(|| o2a_core::installed_weights(i3d::INSTALLED_FILE));
    let cfg = o2a_model::I3dConfig::default();
    let net = o2a_model::I3d::load(cfg.clone(), &path, &dev)?;
    let raw = o2a_model::weights::read_tensors(&path, &dev)?;
    std::fs::create_dir_all(export)?;
    o2a_model::weights::save_safetensors(
        &export.join("weights.safetensors"),
        &i3d::fold(&cfg, &raw)?,
    )?;
    // A fixed input: a real demonstration, preprocessed as analyses do.
    let root = o2a_data::find_data("thesis-demos")?;
    let clip = o2a_data::read_frame_folder(&root.join("push/gripper_0deg"))?;
    let pre = o2a_model::extractor::i3d_preprocess(Some(&path), &cfg, None, None)?;
    let x = o2a_model::clip_to_tensor(&clip, &pre, &dev)?.unsqueeze(0)?;
    let dims = x.dims().to_vec();
    o2a_runner::npy::write_array(
        &export.join("input.npy"),
        &dims,
        &x.flatten_all()?.to_vec1::<f32>()?,
    )?;
    let outs = net.forward_taps(&x, &[Tap::Mixed5c, Tap::Logits])?;
    for (tap, file) in [(Tap::Mixed5c, "mixed_5c.npy"), (Tap::Logits, "logits.npy")] {
        let v: Vec<f32> = outs[&tap].flatten_all()?.to_vec1()?;
        o2a_runner::npy::write_array(&export.join(file), &[1, v.len()], &v)?;
    }
    let candle = net.clone().with_onednn(None)?;
    let rows = o2a_model::bench::time_i3d(&candle, &x, repeats)?;
    let onednn = o2a_model::bench::time_onednn(
        &o2a_model::ActionNet::I3d(net),
        &x,
        Tap::Logits,
        &[
            ("clip_mixed_5c", Tap::Mixed5c),
            ("clip_logits", Tap::Logits),
        ],
        repeats,
    )?;
    finish_bench(
        "kinetics400",
        &rows,
        onednn,
        out,
        "bench_onnx_i3d.py",
        export,
    )
}
