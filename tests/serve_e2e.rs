//! The reward service end to end, as a lab would run it (§4.4.2): `o2a
//! serve` on a loopback port holding a pre-trained extractor (the
//! CPU-profile C3D of weights/, pool5) and a demonstration; `o2a execute`
//! runs a whole STO experiment against it, and its results and checkpoints
//! equal those of `o2a run` on the same file bit for bit; the Python client
//! of examples/ gets the same rewards; bad setups are refused with their fix.

mod common;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

use common::{o2a, run_ok};

const TOKEN: &str = "e2e-token-0123456789abcdef0123";

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tiny(demo: &Path) -> String {
    format!(
        r#"
kind: sto
name: real_push_I_served
seed: 3
extractor:
  arch: c3d
  profile: cpu
  num_classes: 20
  weights: {}
sto:
  task: push
  shift: I
  demo: {}
  runs: 2
  iterations: 2
  candidates: 3
  patience: 5
  waypoints: 4
  steps: 16
  render_size: 48
  threads: 2
  methods: [o2a_pool5, oracle]
"#,
        repo()
            .join("weights/c3d_cpu_generic20.safetensors")
            .display(),
        demo.display()
    )
}

/// A server process and its URL (from its first line).
struct Served {
    child: Child,
    url: String,
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serve(args: &[&str], state: &Path) -> Served {
    let mut child = o2a()
        .arg("serve")
        .args(args)
        .args(["--listen", "127.0.0.1:0", "--state"])
        .arg(state)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let first = lines.next().unwrap().unwrap();
    let url = first
        .strip_prefix("listening on ")
        .unwrap_or_else(|| panic!("first line: {first}"))
        .to_string();
    // keep reading its output so it never blocks on a full pipe
    std::thread::spawn(move || for _ in lines.by_ref() {});
    Served { child, url }
}

#[test]
fn sto_through_the_reward_server_equals_the_local_run_and_the_python_client_agrees() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    // the demonstration: the scripted push, recorded at 48x48
    let demo = root.join("demo");
    run_ok(
        o2a()
            .args([
                "env", "robot", "--task", "push", "--shift", "I", "--size", "48", "--steps", "16",
                "--out",
            ])
            .arg(&demo),
    );
    let cfg = root.join("tiny.yaml");
    std::fs::write(&cfg, tiny(&demo)).unwrap();
    let tok = root.join("token");
    std::fs::write(&tok, format!("{TOKEN}\n")).unwrap();

    run_ok(
        o2a()
            .arg("run")
            .arg(&cfg)
            .arg("--out")
            .arg(root.join("local")),
    );
    let server = serve(
        &[
            "--config",
            cfg.to_str().unwrap(),
            "--method",
            "o2a_pool5",
            "--demo",
            demo.to_str().unwrap(),
            "--token-file",
            tok.to_str().unwrap(),
        ],
        &root.join("state"),
    );
    let out = run_ok(
        o2a()
            .args(["execute", "--server", &server.url, "--token-file"])
            .arg(&tok)
            .arg("--config")
            .arg(&cfg)
            .arg("--out")
            .arg(root.join("remote")),
    );
    assert!(out.contains("finished:"), "{out}");
    let (a, b) = (
        root.join("local/real_push_I_served/seed3"),
        root.join("remote/real_push_I_served/seed3"),
    );
    let mut same = vec!["metrics.csv".to_string(), "iterations.csv".to_string()];
    for m in ["o2a_pool5", "oracle"] {
        for r in 0..2 {
            same.push(format!("checkpoints/{m}/run{r}.json"));
            same.push(format!("checkpoints/{m}/run{r}_sequence.json"));
        }
    }
    for f in &same {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs between o2a run and o2a execute"
        );
    }
    // the remote run names its server's demonstration and records its checksum
    let table = std::fs::read_to_string(b.join("table.md")).unwrap();
    assert!(table.contains("held by the reward server"), "{table}");
    let meta = std::fs::read_to_string(b.join("run.json")).unwrap();
    assert!(meta.contains("reward server"), "{meta}");
    // the server logged every O2A trial: 2 runs x (1 + 2 iterations x 3 candidates)
    let logged: usize = std::fs::read_dir(root.join("state/runs"))
        .unwrap()
        .map(|e| {
            std::fs::read_to_string(e.unwrap().path())
                .unwrap()
                .lines()
                .count()
        })
        .sum();
    assert_eq!(logged, 2 * 7);

    // the Python client (standard library only): the demonstration against
    // itself scores exactly 0, another clip what the Rust client gets
    let py = |frames: &Path| -> serde_json::Value {
        let text = run_ok(
            Command::new("python3")
                .arg(repo().join("examples/reward_client.py"))
                .args(["--server", &server.url, "--token-file"])
                .arg(&tok)
                .arg(frames),
        );
        serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("{e}: {text}"))
    };
    let own = py(&demo);
    assert_eq!(own["reward"].as_f64().unwrap(), 0.0, "{own}");
    let other = root.join("other");
    run_ok(
        o2a()
            .args([
                "env",
                "robot",
                "--task",
                "push",
                "--shift",
                "I",
                "--offset=0,0.06",
                "--size",
                "48",
                "--steps",
                "16",
                "--out",
            ])
            .arg(&other),
    );
    let p = py(&other)["reward"].as_f64().unwrap();
    let client = o2a_serve::Client::new(&server.url, TOKEN);
    let run = client.new_run(Some("rust")).unwrap();
    let frames = o2a_data::read_frame_folder(&other).unwrap().frames;
    let r = client.reward_of(run, &frames).unwrap().reward;
    assert_eq!(p.to_bits(), r.to_bits());
    assert!(r < 0.0);

    // an interrupted remote run resumes to the same bytes
    std::fs::remove_file(b.join("checkpoints/o2a_pool5/run1.json")).unwrap();
    common::mark_unfinished(&b);
    let execute = |url: &str| {
        o2a()
            .args(["execute", "--server", url, "--token-file"])
            .arg(&tok)
            .arg("--config")
            .arg(&cfg)
            .arg("--out")
            .arg(root.join("remote"))
            .output()
            .unwrap()
    };
    let o = execute(&server.url);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(a.join("metrics.csv")).unwrap(),
        std::fs::read(b.join("metrics.csv")).unwrap(),
        "the resumed remote run differs"
    );
    // ... but not against a server holding another demonstration
    std::fs::remove_file(b.join("checkpoints/o2a_pool5/run1.json")).unwrap();
    common::mark_unfinished(&b);
    let elsewhere = serve(
        &[
            "--config",
            cfg.to_str().unwrap(),
            "--method",
            "o2a_pool5",
            "--demo",
            other.to_str().unwrap(),
            "--token-file",
            tok.to_str().unwrap(),
        ],
        &root.join("state2"),
    );
    let o = execute(&elsewhere.url);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("data changed"), "{err}");

    // a wrong token: the client says so and stops
    let bad = root.join("bad_token");
    std::fs::write(&bad, "not-the-token-0123456789\n").unwrap();
    let o = o2a()
        .args(["execute", "--server", &server.url, "--token-file"])
        .arg(&bad)
        .arg("--config")
        .arg(&cfg)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("401 unauthorized"), "{err}");
}

#[test]
fn serve_refuses_bad_setups_with_their_fix() {
    let tmp = tempfile::tempdir().unwrap();
    let fail = |args: &[&str]| -> String {
        let o = o2a().arg("serve").args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let demo = tmp.path().join("demo");
    std::fs::create_dir_all(&demo).unwrap();
    let e = fail(&["--demo", demo.to_str().unwrap(), "--listen", "0.0.0.0:0"]);
    assert!(e.contains("--allow-remote"), "{e}");
    let short = tmp.path().join("short");
    std::fs::write(&short, "abc\n").unwrap();
    let e = fail(&[
        "--demo",
        demo.to_str().unwrap(),
        "--token-file",
        short.to_str().unwrap(),
    ]);
    assert!(
        e.contains(short.to_str().unwrap()) && e.contains("openssl rand"),
        "{e}"
    );
    let e = fail(&["--demo", demo.to_str().unwrap(), "--extractor", "c3d"]);
    assert!(e.contains("--config"), "{e}");
}
