//! The reward server on a loopback port, in this process: its rewards equal
//! the in-process reward bit for bit, concurrent clients never get each
//! other's, and every bad input tried gets its error, changes nothing, and
//! leaves the server serving.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::Path;
use std::time::Duration;

use image::RgbImage;
use o2a_experiment::SimMethod;
use o2a_serve::protocol::RunSummary;
use o2a_serve::{Client, Limits, ServeConfig, ServeError, ServedMethod, Server};
use rand::{Rng, SeedableRng};

const TOKEN: &str = "test-token-0123456789abcdef";

fn clip(seed: u64, n: usize, side: u32) -> Vec<RgbImage> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| RgbImage::from_fn(side, side, |_, _| image::Rgb(rng.random())))
        .collect()
}

/// HOG (Baseline-2) against a seeded demonstration in `dir/demo`.
fn served(dir: &Path) -> ServedMethod {
    let demo = dir.join("demo");
    std::fs::create_dir_all(&demo).unwrap();
    for (i, f) in clip(1, 12, 48).iter().enumerate() {
        f.save(demo.join(format!("{i:03}.png"))).unwrap();
    }
    ServedMethod {
        method: SimMethod::Baseline2,
        extractor: None,
        frame_cnn: None,
        source: "test".into(),
        demo,
    }
}

fn start(dir: &Path, limits: Limits) -> (Server, o2a_serve::Loaded) {
    let m = served(dir);
    let local = o2a_serve::load(&m).unwrap();
    let server = Server::start(
        ServeConfig {
            listen: "127.0.0.1:0".parse().unwrap(),
            allow_remote: false,
            token: TOKEN.into(),
            state_dir: dir.join("state"),
            limits,
        },
        Box::new(move || o2a_serve::load(&m)),
        false,
    )
    .unwrap();
    server.wait_ready(Duration::from_secs(60)).unwrap();
    (server, local)
}

fn png(f: &RgbImage) -> Vec<u8> {
    let mut b = Vec::new();
    f.write_to(&mut std::io::Cursor::new(&mut b), image::ImageFormat::Png)
        .unwrap();
    b
}

/// One raw HTTP/1.1 exchange; the status and the body.
fn raw(addr: SocketAddr, head: &str, body: &[u8]) -> (u16, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    s.write_all(head.as_bytes()).unwrap();
    s.write_all(body).unwrap();
    let mut out = String::new();
    let _ = s.read_to_string(&mut out);
    let status = out
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    (status, out)
}

fn status_code(r: Result<impl std::fmt::Debug, ServeError>) -> (u16, String) {
    match r {
        Err(ServeError::Remote { status, code, .. }) => (status, code),
        other => panic!("expected an HTTP error, got {other:?}"),
    }
}

fn summary(c: &Client, run: u64) -> RunSummary {
    let url = format!("{}/v1/runs/{run}", c.base());
    let mut r = ureq::get(&url)
        .header("Authorization", &format!("Bearer {TOKEN}"))
        .call()
        .unwrap();
    serde_json::from_str(&r.body_mut().read_to_string().unwrap()).unwrap()
}

#[test]
fn eight_concurrent_clients_get_their_own_rewards_equal_to_the_in_process_ones() {
    let tmp = tempfile::tempdir().unwrap();
    let (server, local) = start(tmp.path(), Limits::default());
    let client = Client::new(&server.url(), TOKEN);
    let ready = client.ready().unwrap();
    assert_eq!(ready.method, "baseline_2");
    assert_eq!(ready.demonstration.frames, 12);
    assert_eq!(
        ready.demonstration.sha256,
        o2a_data::dataset::video_sha256(&tmp.path().join("demo")).unwrap()
    );
    // the demonstration against itself: r = -||x_D - x_D|| = 0
    let run = client.new_run(Some("self")).unwrap();
    let demo = o2a_data::read_frame_folder(&tmp.path().join("demo")).unwrap();
    let own = client.reward_of(run, &demo.frames).unwrap();
    assert_eq!(own.reward, 0.0);
    assert_eq!(own.frames, 12);
    assert!((own.norm - ready.demonstration.norm).abs() < 1e-12);

    const CLIENTS: u64 = 8;
    const TRIALS: u64 = 20;
    // every trial its own frames, and its own count
    let trial = |c: u64, t: u64| clip(1000 * c + t, 3 + ((c + t) % 5) as usize, 48);
    let wants: Vec<Vec<f64>> = (0..CLIENTS)
        .map(|c| {
            (0..TRIALS)
                .map(|t| local.reward.score_frames(&trial(c, t)).unwrap().0)
                .collect()
        })
        .collect();
    let runs: Vec<(u64, Vec<f64>)> = std::thread::scope(|scope| {
        let hs: Vec<_> = (0..CLIENTS)
            .map(|c| {
                let (client, wants, trial) = (&client, &wants, &trial);
                scope.spawn(move || {
                    let run = client.new_run(Some(&format!("client {c}"))).unwrap();
                    let mut got = vec![];
                    for t in 0..TRIALS {
                        let frames = trial(c, t);
                        let m = client.reward_of(run, &frames).unwrap();
                        let want = wants[c as usize][t as usize];
                        assert_eq!(m.reward.to_bits(), want.to_bits(), "client {c} trial {t}");
                        assert_eq!((m.run, m.trial), (run, t));
                        assert_eq!(m.frames, frames.len());
                        got.push(m.reward);
                    }
                    (run, got)
                })
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    // the server's record of each run holds that client's rewards, in order
    for (run, got) in &runs {
        let s = summary(&client, *run);
        let rec: Vec<f64> = s.trials.iter().map(|t| t.reward.unwrap()).collect();
        assert_eq!(&rec, got, "run {run}");
        let log =
            std::fs::read_to_string(tmp.path().join(format!("state/runs/run{run}.jsonl"))).unwrap();
        assert_eq!(log.lines().count(), TRIALS as usize, "run {run}'s log");
    }
    let metrics = raw(
        server.addr(),
        &format!("GET /metrics HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer {TOKEN}\r\nConnection: close\r\n\r\n"),
        b"",
    )
    .1;
    assert!(
        metrics.contains(&format!("o2a_rewards_total {}\n", CLIENTS * TRIALS + 1)),
        "{metrics}"
    );
    assert!(metrics.contains("o2a_open_trials 0\n"), "{metrics}");
    assert!(
        metrics.contains("o2a_buffered_frame_bytes 0\n"),
        "{metrics}"
    );
    // the server wrote only inside its state folder
    let mut top: Vec<String> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    top.sort();
    assert_eq!(top, ["demo", "state"]);
    server.shutdown().unwrap();
}

#[test]
fn bad_inputs_get_their_error_change_nothing_and_the_server_keeps_serving() {
    let tmp = tempfile::tempdir().unwrap();
    let limits = Limits {
        frame_bytes: 64 << 10,
        frames_per_trial: 4,
        ..Limits::default()
    };
    let (server, local) = start(tmp.path(), limits);
    let addr = server.addr();
    let c = Client::new(&server.url(), TOKEN);
    let run = c.new_run(None).unwrap();
    let trial = c.new_trial(run).unwrap();
    let good = clip(7, 3, 48);

    // tokens: none, wrong, a prefix of the right one; /health needs none
    let (st, body) = raw(
        addr,
        "GET /v1/ready HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
        b"",
    );
    assert_eq!(st, 401, "{body}");
    assert!(body.contains("\"unauthorized\""), "{body}");
    for t in ["wrong-token-0123456789abcdef", &TOKEN[..20]] {
        assert_eq!(
            status_code(Client::new(&server.url(), t).ready()),
            (401, "unauthorized".into())
        );
    }
    assert!(c.health().unwrap().ready);
    let (st, _) = raw(
        addr,
        "GET /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
        b"",
    );
    assert_eq!(st, 200);

    // malformed JSON, another schema, an unknown field
    let json = |body: &str| {
        raw(
            addr,
            &format!(
                "POST /v1/runs HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer {TOKEN}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
                body.len()
            ),
            body.as_bytes(),
        )
    };
    for (body, code) in [
        ("{\"schema\": 1,", "bad_json"),
        ("{\"schema\": 2}", "bad_schema"),
        ("{\"schema\": 1, \"lable\": \"x\"}", "bad_json"),
        ("[1, 2]", "bad_json"),
        ("[]", "bad_json"),
        ("\"schema\"", "bad_json"),
    ] {
        let (st, text) = json(body);
        assert_eq!(st, 400, "{body}: {text}");
        assert!(text.contains(&format!("\"{code}\"")), "{body}: {text}");
    }

    // no body, `null` and `{}` all mean the defaults
    for body in ["", "null", "{}"] {
        let (st, text) = json(body);
        assert_eq!(st, 200, "{body:?}: {text}");
    }

    // frames that are not images, or not these
    // a GIF's signature and a 1x1 screen: an image, but not PNG or JPEG
    let gif = b"GIF89a\x01\x00\x01\x00\x00\x00\x00;".to_vec();
    let cases: Vec<(&str, Vec<u8>, u16, &str)> = vec![
        (
            "text/plain",
            b"hello".to_vec(),
            415,
            "unsupported_media_type",
        ),
        ("image/png", b"not a png at all".to_vec(), 422, "bad_frame"),
        ("image/png", gif, 422, "bad_frame"),
        ("image/png", png(&good[0])[..200].to_vec(), 422, "bad_frame"),
        ("image/png", png(&clip(9, 1, 32)[0]), 0, ""),
        ("image/jpeg", vec![0xff; 200_000], 413, "too_large"),
        ("video/mp4", b"not a video".to_vec(), 422, "bad_frame"),
    ];
    for (i, (ct, bytes, want, code)) in cases.into_iter().enumerate() {
        if want == 0 {
            // a good frame of another size, after a first frame of 48x48
            c.send(run, trial, "image/png", &png(&good[0])).unwrap();
            assert_eq!(
                status_code(c.send(run, trial, ct, &bytes)),
                (422, "bad_frame".into())
            );
            continue;
        }
        assert_eq!(
            status_code(c.send(run, trial, ct, &bytes)),
            (want, code.into()),
            "case {i}"
        );
    }
    // nothing of that was stored: the trial holds the one good frame
    assert_eq!(summary(&c, run).trials[0].frames, 1);

    // an upload cut short: Content-Length promises more than is sent
    let head = format!(
        "POST /v1/runs/{run}/trials/{trial}/frames HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer {TOKEN}\r\nContent-Type: image/png\r\nContent-Length: 5000\r\n\r\n"
    );
    let bytes = png(&good[1]);
    {
        let mut s = TcpStream::connect(addr).unwrap();
        s.write_all(head.as_bytes()).unwrap();
        s.write_all(&bytes[..100.min(bytes.len())]).unwrap();
        s.shutdown(std::net::Shutdown::Write).unwrap();
        let mut out = String::new();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let _ = s.read_to_string(&mut out);
        assert!(
            out.contains(" 400 ") && out.contains("incomplete_upload"),
            "{out}"
        );
    }
    // a client that vanishes mid-upload
    {
        let mut s = TcpStream::connect(addr).unwrap();
        s.write_all(head.as_bytes()).unwrap();
        s.write_all(&bytes[..50]).unwrap();
        drop(s);
    }
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(summary(&c, run).trials[0].frames, 1);

    // too many frames (limit 4): the fifth is refused
    for f in &good {
        c.send(run, trial, "image/png", &png(f)).unwrap();
    }
    assert_eq!(
        status_code(c.send(run, trial, "image/png", &png(&good[0]))),
        (413, "too_many_frames".into())
    );
    // unknown run, trial, id; a trial without frames; the wrong path
    assert_eq!(status_code(c.new_trial(99)), (404, "not_found".into()));
    assert_eq!(status_code(c.complete(run, 99)), (404, "not_found".into()));
    let (st, _) = raw(
        addr,
        &format!(
            "POST /v1/runs/abc/trials HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer {TOKEN}\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"
        ),
        b"",
    );
    assert_eq!(st, 404);
    let empty = c.new_trial(run).unwrap();
    assert_eq!(
        status_code(c.complete(run, empty)),
        (422, "no_frames".into())
    );

    // the trial scores as its four frames; completed twice, the same Reward;
    // frames after it are refused
    let mut four = vec![good[0].clone()];
    four.extend(good.iter().cloned());
    let want = local.reward.score_frames(&four).unwrap().0;
    let m = c.complete(run, trial).unwrap();
    assert_eq!(m.reward.to_bits(), want.to_bits());
    assert_eq!(m.frames, 4);
    assert_eq!(c.complete(run, trial).unwrap(), m);
    assert_eq!(
        status_code(c.send(run, trial, "image/png", &png(&good[0]))),
        (409, "conflict".into())
    );
    // and a new trial still gets its right reward
    let again = c.reward_of(run, &good).unwrap();
    assert_eq!(
        again.reward.to_bits(),
        local.reward.score_frames(&good).unwrap().0.to_bits()
    );
    // a deleted run is gone
    c.delete_run(run).unwrap();
    assert_eq!(status_code(c.new_trial(run)), (404, "not_found".into()));
    server.shutdown().unwrap();
}

#[test]
fn a_video_upload_is_every_frame_of_the_video() {
    let tmp = tempfile::tempdir().unwrap();
    let (server, local) = start(tmp.path(), Limits::default());
    let c = Client::new(&server.url(), TOKEN);
    let video = tmp.path().join("trial.avi");
    let frames = clip(11, 6, 48);
    o2a_data::video::write_video(
        &o2a_data::Clip {
            frames,
            source: "test".into(),
        },
        &video,
        10,
    )
    .unwrap();
    let decoded = o2a_data::read_video(&video).unwrap();
    let run = c.new_run(None).unwrap();
    let trial = c.new_trial(run).unwrap();
    let a = c
        .send(
            run,
            trial,
            "video/x-msvideo",
            &std::fs::read(&video).unwrap(),
        )
        .unwrap();
    assert_eq!(
        (a.added, a.frames),
        (decoded.frames.len(), decoded.frames.len())
    );
    let m = c.complete(run, trial).unwrap();
    assert_eq!(
        m.reward.to_bits(),
        local
            .reward
            .score_frames(&decoded.frames)
            .unwrap()
            .0
            .to_bits()
    );
    // the staged upload is gone
    assert_eq!(
        std::fs::read_dir(tmp.path().join("state/uploads"))
            .unwrap()
            .count(),
        0
    );
    server.shutdown().unwrap();
}

#[test]
fn ready_waits_for_the_extractor_and_a_failed_load_says_why() {
    let tmp = tempfile::tempdir().unwrap();
    let m = served(tmp.path());
    let cfg = |sub: &str| ServeConfig {
        listen: "127.0.0.1:0".parse().unwrap(),
        allow_remote: false,
        token: TOKEN.into(),
        state_dir: tmp.path().join(sub),
        limits: Limits::default(),
    };
    let (tx, rx) = std::sync::mpsc::channel::<()>();
    let slow = Server::start(
        cfg("a"),
        Box::new(move || {
            rx.recv().unwrap();
            o2a_serve::load(&m)
        }),
        false,
    )
    .unwrap();
    let c = Client::new(&slow.url(), TOKEN);
    assert!(!c.health().unwrap().ready);
    assert_eq!(status_code(c.ready()), (503, "not_ready".into()));
    tx.send(()).unwrap();
    assert_eq!(
        c.wait_ready(Duration::from_secs(30)).unwrap().method,
        "baseline_2"
    );
    slow.shutdown().unwrap();

    let broken = Server::start(
        cfg("b"),
        Box::new(|| Err(ServeError::Config("no weights here".into()))),
        false,
    )
    .unwrap();
    let e = broken
        .wait_ready(Duration::from_secs(10))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no weights here"), "{e}");
    let c = Client::new(&broken.url(), TOKEN);
    assert_eq!(status_code(c.ready()), (500, "extractor_failed".into()));
    broken.shutdown().unwrap();
}

#[test]
fn it_binds_beyond_loopback_only_when_told_and_checks_its_token() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = |listen: &str, allow: bool, token: &str| ServeConfig {
        listen: listen.parse().unwrap(),
        allow_remote: allow,
        token: token.into(),
        state_dir: tmp.path().join("state"),
        limits: Limits::default(),
    };
    let loader = || -> o2a_serve::Loader { Box::new(|| Err(ServeError::Config("unused".into()))) };
    let e = Server::start(cfg("0.0.0.0:0", false, TOKEN), loader(), false)
        .err()
        .unwrap();
    assert!(e.to_string().contains("--allow-remote"), "{e}");
    let s = Server::start(cfg("0.0.0.0:0", true, TOKEN), loader(), false).unwrap();
    s.shutdown().unwrap();
    let e = Server::start(cfg("127.0.0.1:0", false, "short"), loader(), false)
        .err()
        .unwrap();
    assert!(e.to_string().contains("at least 16"), "{e}");
    // token files: a good one, an empty one, one with a space
    let p = tmp.path().join("tok");
    std::fs::write(&p, format!("{TOKEN}\n")).unwrap();
    assert_eq!(o2a_serve::server::read_token(&p).unwrap(), TOKEN);
    for bad in ["", "has a space in it 0123456789"] {
        std::fs::write(&p, bad).unwrap();
        let e = o2a_serve::server::read_token(&p).unwrap_err().to_string();
        assert!(e.contains(&p.display().to_string()), "{e}");
    }
    let t = o2a_serve::server::generate_token();
    assert_eq!(t.len(), 64);
    assert_ne!(t, o2a_serve::server::generate_token());
}

/// A test encoder: the mean of the first pixel's red over the frames, after
/// a pause; it fails on frames 17 pixels wide and panics on 13.
struct Picky;

impl o2a_learners::reward::ClipEncoder for Picky {
    fn frames(&self) -> usize {
        16
    }
    fn encode(&self, frames: &[RgbImage]) -> Result<Vec<f32>, o2a_learners::LearnError> {
        std::thread::sleep(Duration::from_millis(300));
        match frames[0].width() {
            13 => panic!("picky encoder"),
            17 => Err(o2a_learners::LearnError::Input {
                path: "picky".into(),
                message: "17 pixels wide".into(),
            }),
            _ => Ok(vec![
                frames
                    .iter()
                    .map(|f| f.get_pixel(0, 0)[0] as f32)
                    .sum::<f32>()
                    / frames.len() as f32,
            ]),
        }
    }
}

#[test]
fn a_failing_a_panicking_or_a_slow_extractor_never_wedges_a_trial() {
    let tmp = tempfile::tempdir().unwrap();
    let demo = vec![RgbImage::from_pixel(8, 8, image::Rgb([10, 0, 0]))];
    let server = Server::start(
        ServeConfig {
            listen: "127.0.0.1:0".parse().unwrap(),
            allow_remote: false,
            token: TOKEN.into(),
            state_dir: tmp.path().join("state"),
            limits: Limits::default(),
        },
        Box::new(move || {
            let reward =
                o2a_learners::reward::PerceptualReward::new("picky", Box::new(Picky), &demo)
                    .unwrap();
            let ready = o2a_serve::protocol::Ready {
                schema: 1,
                method: "picky".into(),
                extractor: "test".into(),
                frames: 16,
                dim: 1,
                demonstration: o2a_serve::protocol::Demonstration {
                    source: "test".into(),
                    sha256: "0".repeat(64),
                    frames: 1,
                    norm: 10.0,
                },
                weights: Default::default(),
            };
            Ok(o2a_serve::Loaded { reward, ready })
        }),
        false,
    )
    .unwrap();
    server.wait_ready(Duration::from_secs(10)).unwrap();
    let c = Client::new(&server.url(), TOKEN);
    let run = c.new_run(None).unwrap();
    let px = |w: u32, v: u8| RgbImage::from_pixel(w, 8, image::Rgb([v, 0, 0]));
    // an error, then a panic: each trial says why, again on a retry
    for w in [17, 13] {
        let t = c.new_trial(run).unwrap();
        c.send(run, t, "image/png", &png(&px(w, 1))).unwrap();
        assert_eq!(
            status_code(c.complete(run, t)),
            (422, "extractor_failed".into()),
            "{w}"
        );
        assert_eq!(
            status_code(c.complete(run, t)),
            (422, "extractor_failed".into()),
            "{w}"
        );
    }
    // a client that hangs up while its trial is scored: the retry gets the Reward
    let t = c.new_trial(run).unwrap();
    c.send(run, t, "image/png", &png(&px(8, 4))).unwrap();
    {
        let mut s = TcpStream::connect(server.addr()).unwrap();
        write!(
            s,
            "POST /v1/runs/{run}/trials/{t}/completed HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer {TOKEN}\r\nContent-Length: 0\r\n\r\n"
        )
        .unwrap();
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(600));
    let m = c.complete(run, t).unwrap();
    // hand-worked: x_D = (10), x_R = (4): r = -6
    assert_eq!(m.reward, -6.0);
    assert_eq!(m.norm, 4.0);
    // and the server still scores new trials
    assert_eq!(c.reward_of(run, &[px(8, 10)]).unwrap().reward, 0.0);
    server.shutdown().unwrap();
}

#[test]
fn the_openapi_description_lists_every_route_the_server_answers() {
    let tmp = tempfile::tempdir().unwrap();
    let (server, _) = start(tmp.path(), Limits::default());
    let (st, _) = raw(
        server.addr(),
        "GET /v1/openapi.json HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
        b"",
    );
    assert_eq!(st, 401);
    let url = format!("{}/v1/openapi.json", server.url());
    let mut r = ureq::get(&url)
        .header("Authorization", &format!("Bearer {TOKEN}"))
        .call()
        .unwrap();
    let doc: serde_json::Value =
        serde_json::from_str(&r.body_mut().read_to_string().unwrap()).unwrap();
    let mut paths: Vec<String> = doc["paths"]
        .as_object()
        .unwrap()
        .iter()
        .flat_map(|(p, ops)| {
            ops.as_object()
                .unwrap()
                .keys()
                .map(move |m| format!("{m} {p}"))
        })
        .collect();
    paths.sort();
    assert_eq!(
        paths,
        [
            "delete /v1/runs/{run}",
            "get /health",
            "get /metrics",
            "get /v1/ready",
            "get /v1/runs/{run}",
            "post /v1/runs",
            "post /v1/runs/{run}/trials",
            "post /v1/runs/{run}/trials/{trial}/completed",
            "post /v1/runs/{run}/trials/{trial}/frames",
        ]
    );
    for schema in [
        "Ready",
        "RewardMessage",
        "ErrorBody",
        "NewRun",
        "FramesAccepted",
    ] {
        assert!(doc["components"]["schemas"][schema].is_object(), "{schema}");
    }
    assert_eq!(
        doc["components"]["securitySchemes"]["bearer"]["scheme"],
        "bearer"
    );
    let frames =
        &doc["paths"]["/v1/runs/{run}/trials/{trial}/frames"]["post"]["requestBody"]["content"];
    assert!(
        frames["image/png"].is_object() && frames["video/mp4"].is_object(),
        "{frames}"
    );
    // every documented route answers (with the token): none falls through to 404
    let c = Client::new(&server.url(), TOKEN);
    let run = c.new_run(None).unwrap();
    let trial = c.new_trial(run).unwrap();
    for p in &paths {
        let (method, path) = p.split_once(' ').unwrap();
        let path = path
            .replace("{run}", &run.to_string())
            .replace("{trial}", &trial.to_string());
        if method == "delete" {
            continue;
        }
        let (st, body) = raw(
            server.addr(),
            &format!(
                "{} {path} HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer {TOKEN}\r\nContent-Type: application/json\r\nContent-Length: 2\r\nConnection: close\r\n\r\n",
                method.to_uppercase()
            ),
            b"{}",
        );
        assert!(!body.contains("no such endpoint"), "{p}: {st} {body}");
    }
    server.shutdown().unwrap();
}
