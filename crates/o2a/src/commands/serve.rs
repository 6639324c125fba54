//! `o2a serve`, `o2a execute` and `o2a bench serve`: the reward service of
//! §4.4.2 (the work is in o2a-serve).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use o2a_experiment::{ExtractorSpec, SimMethod, load_experiment};
use o2a_model::bench::median;
use o2a_serve::server::{generate_token, read_token};
use o2a_serve::{Client, Limits, RemoteRewards, ServeConfig, ServedMethod, Server};

use crate::cli_serve::{ExecuteArgs, OptimiserArg, ServeArgs, ServeBenchArgs};
use crate::progress::bar;

/// The served method from the command line: `--config` + `--method`, or
/// `--extractor` [+ `--tap`, `--precision`].
fn served_method(a: &ServeArgs) -> Result<ServedMethod> {
    if let Some(file) = &a.config {
        let exp = load_experiment(file, &a.set)?;
        let name = a
            .method
            .as_deref()
            .context("--config needs --method (o2a_<taps>, baseline_r, baseline_1, baseline_2)")?;
        let method = SimMethod::parse(name).with_context(|| {
            format!(
                "--method {name}: not a method; use one of {}",
                SimMethod::NAMES.join(", ")
            )
        })?;
        let frame_cnn = exp
            .sto()
            .map(|s| s.frame_cnn.clone())
            .or_else(|| exp.sim().map(|s| s.frame_cnn.clone()));
        return Ok(ServedMethod {
            method,
            extractor: exp.extractor.clone(),
            frame_cnn,
            source: file.clone(),
            demo: a.demo.clone(),
        });
    }
    let arch: o2a_experiment::Arch = a.extractor.into();
    if arch == o2a_experiment::Arch::C3d {
        bail!(
            "--extractor c3d: C3D has no installed weights; give --config FILE --method o2a_pool5 with the experiment whose extractor section names them"
        );
    }
    let mut x = ExtractorSpec::kinetics_i3d(None);
    if let Some(p) = a.precision {
        x.precision = p.into();
    }
    let tap = a
        .tap
        .map(Into::into)
        .unwrap_or_else(|| o2a_experiment::default_tap(arch));
    if tap.arch() != arch {
        bail!("--tap {tap:?} is not a tap of {arch:?}");
    }
    Ok(ServedMethod {
        method: SimMethod::O2a(vec![tap]),
        extractor: Some(x),
        frame_cnn: None,
        source: PathBuf::from("command line"),
        demo: a.demo.clone(),
    })
}

pub fn serve(a: ServeArgs) -> Result<ExitCode> {
    let served = served_method(&a)?;
    let (token, generated) = match &a.token_file {
        Some(p) => (read_token(p)?, false),
        None => (generate_token(), true),
    };
    let limits = Limits {
        frames_per_trial: a.max_frames,
        frame_bytes: a.max_frame_mib << 20,
        video_bytes: a.max_video_mib << 20,
        ..Limits::default()
    };
    let server = Server::start(
        ServeConfig {
            listen: a.listen,
            allow_remote: a.allow_remote,
            token: token.clone(),
            state_dir: a.state.clone(),
            limits,
        },
        Box::new(move || o2a_serve::load(&served)),
        true,
    )?;
    println!("listening on {}", server.url());
    if generated {
        println!("token: {token}");
        println!(
            "(shown once; clients send `Authorization: Bearer <token>`; pass --token-file to choose it)"
        );
    }
    std::io::stdout().flush()?;
    let ready = server.wait_ready(Duration::from_secs(3600))?;
    println!(
        "ready: {} ({}); demonstration {} ({} frames, sha256 {})",
        ready.method,
        ready.extractor,
        ready.demonstration.source,
        ready.demonstration.frames,
        ready.demonstration.sha256
    );
    std::io::stdout().flush()?;
    server.wait()?;
    Ok(ExitCode::SUCCESS)
}

fn token(file: &Option<PathBuf>) -> Result<String> {
    match file {
        Some(p) => Ok(read_token(p)?),
        None => std::env::var("O2A_TOKEN")
            .context("give --token-file FILE or set O2A_TOKEN to the token the server printed"),
    }
}

pub fn execute(a: ExecuteArgs) -> Result<ExitCode> {
    let OptimiserArg::Sto = a.optimiser;
    let file = match (&a.config, &a.task) {
        (Some(c), _) => c.clone(),
        (None, Some(t)) => PathBuf::from(format!("experiments/real_{t}_{}.yaml", a.shift)),
        (None, None) => bail!("give --task (and --shift) or --config"),
    };
    if !file.is_file() {
        bail!(
            "{}: no such experiment file; run from the repository root, or pass --config FILE",
            file.display()
        );
    }
    let client = Client::new(&a.server, &token(&a.token_file)?);
    let ready = client
        .wait_ready(Duration::from_secs(a.wait))
        .with_context(|| format!("asking {} for Ready", a.server))?;
    let exp = load_experiment(&file, &a.set)?;
    let Some(sto) = exp.sto() else {
        bail!(
            "{}: `o2a execute` runs `kind: sto` experiments (§4.4); this one is `kind: {}`",
            file.display(),
            exp.kind().name()
        );
    };
    // The methods the server can score (its one method) and the oracle.
    let methods = &sto.methods;
    let (kept, skipped): (Vec<&SimMethod>, Vec<&SimMethod>) = methods
        .iter()
        .partition(|m| m.name() == ready.method || **m == SimMethod::Oracle);
    if !kept.iter().any(|m| m.name() == ready.method) {
        bail!(
            "the server serves {}, which {} does not list in sto.methods ({}); pass --set 'sto.methods=[{}]'",
            ready.method,
            file.display(),
            methods
                .iter()
                .map(|m| m.name())
                .collect::<Vec<_>>()
                .join(", "),
            ready.method
        );
    }
    for m in &skipped {
        println!(
            "skipping {}: the server serves {} (run it locally with `o2a run`)",
            m.name(),
            ready.method
        );
    }
    let mut set = a.set.clone();
    set.push(format!(
        "sto.methods=[{}]",
        kept.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ")
    ));
    let exp = load_experiment(&file, &set)?;
    let opts = o2a_runner::RunOptions {
        results_root: a.out.clone(),
    };
    let dir = o2a_runner::run_dir(&exp, &opts);
    if a.force && dir.exists() {
        // run_dir is <out>/<experiment name>/seed<N>: inside --out
        std::fs::remove_dir_all(&dir).with_context(|| format!("removing {}", dir.display()))?;
    }
    let rewards = RemoteRewards {
        client,
        ready,
        experiment: exp.name.clone(),
    };
    let outcome = o2a_runner::run_remote_sto(&exp, &opts, &bar(), &rewards)
        .with_context(|| format!("executing {} against {}", file.display(), a.server))?;
    crate::commands::experiment::print_outcome(&outcome);
    Ok(ExitCode::SUCCESS)
}

/// Seeded noise frames: a demonstration or trial clip for the benchmark.
fn noise_clip(seed: u64, n: usize, size: u32) -> Vec<image::RgbImage> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| image::RgbImage::from_fn(size, size, |_, _| image::Rgb(rng.random())))
        .collect()
}

/// `o2a bench serve`: reward latency per clip in this process (the peer)
/// and through the server on loopback, then `clients` concurrent clients;
/// every remote reward is checked equal to the in-process one.
pub fn bench(a: ServeBenchArgs) -> Result<ExitCode> {
    let mut csv =
        String::from("impl,method,case,clients,trials,frames,size,median_secs,per_sec,threads\n");
    for ex in a.extractor.split(',') {
        csv.push_str(&bench_one(&a, ex.trim())?);
    }
    if let Some(dir) = a.out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    o2a_core::atomic::write_atomic(&a.out, csv.as_bytes())?;
    print!("{csv}");
    println!(
        "every remote reward equals the in-process one bit for bit; wrote {}",
        a.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// One served method's rows.
fn bench_one(a: &ServeBenchArgs, extractor: &str) -> Result<String> {
    let tmp = tempfile::tempdir()?;
    let demo_dir = tmp.path().join("demo");
    std::fs::create_dir_all(&demo_dir)?;
    for (i, f) in noise_clip(0, a.frames, a.size).iter().enumerate() {
        f.save(demo_dir.join(format!("{i:04}.png")))?;
    }
    let method = match extractor {
        "i3d" => SimMethod::O2a(vec![o2a_experiment::Tap::Mixed5c]),
        "hog" => SimMethod::Baseline2,
        other => bail!("--extractor {other}: use i3d or hog"),
    };
    let served = ServedMethod {
        method,
        extractor: None,
        frame_cnn: None,
        source: PathBuf::from("bench"),
        demo: demo_dir,
    };
    let local = o2a_serve::load(&served)?;
    let token = generate_token();
    let server = Server::start(
        ServeConfig {
            listen: "127.0.0.1:0".parse()?,
            allow_remote: false,
            token: token.clone(),
            state_dir: tmp.path().join("state"),
            limits: Limits::default(),
        },
        Box::new(move || o2a_serve::load(&served)),
        false,
    )?;
    let ready = server.wait_ready(Duration::from_secs(600))?;
    let client = Client::new(&server.url(), &token);
    let clips: Vec<Vec<image::RgbImage>> = (0..a.trials.max(a.per_client))
        .map(|i| noise_clip(100 + i as u64, a.frames, a.size))
        .collect();
    let expected: Vec<f64> = clips
        .iter()
        .map(|c| local.reward.score_frames(c).map(|r| r.0))
        .collect::<Result<_, _>>()?;
    let check = |i: usize, got: f64| -> Result<()> {
        if got.to_bits() != expected[i].to_bits() {
            bail!(
                "trial {i}: the server's reward {got} is not the in-process {}",
                expected[i]
            );
        }
        Ok(())
    };
    let mut local_t = vec![];
    let mut remote_t = vec![];
    let mut extract_t = vec![];
    let run = client.new_run(Some("bench"))?;
    for i in 0..a.trials {
        let t = Instant::now();
        local.reward.score_frames(&clips[i])?;
        local_t.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let m = client.reward_of(run, &clips[i])?;
        remote_t.push(t.elapsed().as_secs_f64());
        extract_t.push(m.seconds);
        check(i, m.reward)?;
    }
    // concurrent clients, each its own run
    let t = Instant::now();
    std::thread::scope(|scope| -> Result<()> {
        let handles: Vec<_> = (0..a.clients)
            .map(|c| {
                let (client, check) = (&client, &check);
                let clips = &clips;
                scope.spawn(move || -> Result<()> {
                    let run = client.new_run(Some(&format!("bench client {c}")))?;
                    for i in 0..a.per_client {
                        check(i, client.reward_of(run, &clips[i])?.reward)?;
                    }
                    Ok(())
                })
            })
            .collect();
        for h in handles {
            h.join().expect("client thread")?;
        }
        Ok(())
    })?;
    let wall = t.elapsed().as_secs_f64();
    server.shutdown()?;
    let n = a.clients * a.per_client;
    let requests = n * (a.frames + 2);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let ex = &ready.method;
    let (f, s) = (a.frames, a.size);
    // one row: implementation, case, clients, trials, seconds per unit
    let row = |imp: &str, case: &str, clients: usize, trials: usize, secs: f64| {
        format!(
            "{imp},{ex},{case},{clients},{trials},{f},{s},{secs:.6},{:.3},{threads}\n",
            1.0 / secs
        )
    };
    let csv = [
        row("in-process", "reward_latency", 1, a.trials, median(local_t)),
        row("o2a-serve", "reward_latency", 1, a.trials, median(remote_t)),
        row(
            "o2a-serve",
            "server_extract",
            1,
            a.trials,
            median(extract_t),
        ),
        row(
            "o2a-serve",
            "throughput_rewards",
            a.clients,
            n,
            wall / n as f64,
        ),
        row(
            "o2a-serve",
            "throughput_requests",
            a.clients,
            n,
            wall / requests as f64,
        ),
    ]
    .concat();
    Ok(csv)
}
