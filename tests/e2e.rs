//! End-to-end tests of the `o2a` binary: experiment files validate, a tiny
//! experiment runs to a finished run directory, an interrupted run resumes to
//! the same metrics, and bad input gives the documented messages.

mod common;

use common::{o2a, run_ok};
use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

#[test]
fn every_experiment_file_validates() {
    let dir = workspace().join("experiments");
    let mut files = o2a_runner::experiment_files(&dir).unwrap();
    assert!(!files.is_empty());
    files.extend(o2a_runner::experiment_files(&dir.join("nightly")).unwrap());
    let mut cmd = o2a();
    cmd.arg("validate").args(&files).current_dir(workspace());
    let text = run_ok(&mut cmd);
    assert_eq!(text.matches("ok ").count(), files.len(), "{text}");
    let listed = run_ok(o2a().arg("list").current_dir(workspace()));
    assert!(listed.contains("Table 3.6"), "{listed}");
}

/// Two synthetic classes of 3 short clips each: a bright square moving
/// left-to-right vs top-to-bottom, at different positions.
fn make_dataset(root: &Path) {
    for (class, horizontal) in [("across", true), ("down", false)] {
        for v in 0..3 {
            let dir = root.join(class).join(format!("v{v}"));
            std::fs::create_dir_all(&dir).unwrap();
            for f in 0..20u32 {
                let mut img = image::RgbImage::from_pixel(32, 32, image::Rgb([250, 250, 250]));
                let (x0, y0) = if horizontal {
                    (f, 4 + 6 * v)
                } else {
                    (4 + 6 * v, f)
                };
                for y in y0..(y0 + 8).min(32) {
                    for x in x0..(x0 + 8).min(32) {
                        img.put_pixel(x, y, image::Rgb([200, 20, 20]));
                    }
                }
                img.save(dir.join(format!("{f:03}.png"))).unwrap();
            }
        }
    }
}

fn tiny_experiment(dir: &Path) -> PathBuf {
    let data = dir.join("data");
    make_dataset(&data);
    let file = dir.join("tiny.yaml");
    std::fs::write(
        &file,
        format!(
            "name: tiny\nkind: analysis\nseed: 1\ndata:\n  source: frame_folders\n  path: {}\n\
             extractor:\n  profile: cpu\n  weights: random\n  size: 32\n  num_classes: 4\n  layers: [pool5, fc6, pool5+fc6]\n\
             analysis:\n  metrics: [ari, cosine]\n  clustering_seeds: 3\n",
            data.display()
        ),
    )
    .unwrap();
    file
}

#[test]
fn tiny_experiment_runs_resumes_and_reproduces() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tiny_experiment(tmp.path());
    let out = tmp.path().join("results");

    let dry = run_ok(
        o2a()
            .args(["run", "--dry-run", "--out"])
            .arg(&out)
            .arg(&file),
    );
    assert!(dry.contains("clips to extract: 6 videos"), "{dry}");
    assert!(!out.exists(), "--dry-run wrote results");

    let text = run_ok(o2a().args(["run", "--out"]).arg(&out).arg(&file));
    assert!(text.contains("| pool5+fc6 (random weights) |"), "{text}");
    let run_dir = out.join("tiny/seed1");
    for f in [
        "config.yaml",
        "run.json",
        "metrics.csv",
        "table.md",
        "labels.tsv",
        "vectors_pool5.npy",
    ] {
        assert!(run_dir.join(f).is_file(), "missing {f}");
    }
    let meta = std::fs::read_to_string(run_dir.join("run.json")).unwrap();
    assert!(
        meta.contains("\"status\": \"complete\"") && meta.contains("across/v0"),
        "{meta}"
    );
    // The binary names the commit of the sources it was compiled from: this
    // checkout's, as cargo just built it.
    let recorded: serde_json::Value = serde_json::from_str(&meta).unwrap();
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let build = o2a_core::git::checkout_commit(here, &o2a_core::git::BUILD_SOURCES).unwrap();
    assert_eq!(recorded["builds"], serde_json::json!([build]), "{meta}");
    let metrics = std::fs::read_to_string(run_dir.join("metrics.csv")).unwrap();
    assert!(metrics.starts_with("experiment,variant,seed,step,metric,value\n"));
    assert_eq!(metrics.matches(",eval/ari,").count(), 3 * 3, "{metrics}");

    // A finished run is not overwritten.
    let again = run_ok(o2a().args(["run", "--out"]).arg(&out).arg(&file));
    assert!(again.contains("already complete"), "{again}");
    // ... nor shown for another configuration (it exited 0 with the old table).
    let changed = o2a()
        .args(["run", "--set", "analysis.clustering_seeds=2", "--out"])
        .arg(&out)
        .arg(&file)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&changed.stderr);
    assert!(!changed.status.success(), "{err}");
    assert!(
        err.contains("finished run of a different configuration")
            && err.contains("+   clustering_seeds: 2"),
        "{err}"
    );

    // Simulate a kill after two videos: status back to running, later
    // checkpoints and the final files gone. The rerun resumes and gives the
    // same metrics (same config and seed, same numbers).
    std::fs::write(
        run_dir.join("run.json"),
        meta.replace("\"status\": \"complete\"", "\"status\": \"running\""),
    )
    .unwrap();
    std::fs::remove_file(run_dir.join("metrics.csv")).unwrap();
    let ckpts = run_dir.join("checkpoints");
    let mut units: Vec<_> = std::fs::read_dir(&ckpts)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    units.sort();
    assert_eq!(units.len(), 6);
    for u in &units[2..] {
        std::fs::remove_file(u).unwrap();
    }
    let resumed = run_ok(o2a().args(["run", "--out"]).arg(&out).arg(&file));
    assert!(resumed.contains("resumed and finished"), "{resumed}");
    assert_eq!(
        std::fs::read_to_string(run_dir.join("metrics.csv")).unwrap(),
        metrics
    );

    // A fresh run elsewhere with the same seed gives the same metrics too.
    let out2 = tmp.path().join("results2");
    run_ok(o2a().args(["run", "--out"]).arg(&out2).arg(&file));
    assert_eq!(
        std::fs::read_to_string(out2.join("tiny/seed1/metrics.csv")).unwrap(),
        metrics
    );

    // The vectors it wrote feed `o2a analyze` (a researcher's own vectors).
    let labels = tmp.path().join("labels.txt");
    let tsv = std::fs::read_to_string(run_dir.join("labels.tsv")).unwrap();
    std::fs::write(
        &labels,
        tsv.lines()
            .map(|l| l.split('\t').next().unwrap().to_string() + "\n")
            .collect::<String>(),
    )
    .unwrap();
    let analyze = || {
        let mut c = o2a();
        c.arg("analyze")
            .arg("--vectors")
            .arg(run_dir.join("vectors_pool5.npy"))
            .arg("--labels")
            .arg(&labels);
        c
    };
    let analyzed = run_ok(
        analyze()
            .args(["--seeds", "3", "--out"])
            .arg(tmp.path().join("an")),
    );
    assert!(analyzed.contains("| vectors_pool5 | 64 |"), "{analyzed}");

    // Without --out an ad-hoc analysis goes to results/adhoc/, which the
    // project's reports never read: `o2a report` afterwards does not list it.
    let project = tmp.path().join("project");
    std::fs::create_dir_all(&project).unwrap();
    run_ok(analyze().current_dir(&project));
    assert!(
        project
            .join("results/adhoc/analyze_vectors_pool5/seed0/table.md")
            .is_file()
    );
    run_ok(o2a().arg("report").current_dir(&project));
    let readme = std::fs::read_to_string(project.join("reports/README.md")).unwrap();
    assert!(!readme.contains("analyze_vectors_pool5"), "{readme}");
}

#[test]
fn bad_experiment_files_fail_with_located_messages() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("sim_reach_V.yaml");
    std::fs::write(
        &file,
        "name: x\nkind: analysis\ndata:\n  source: thesis_demos\n  clases: [a, b]\n",
    )
    .unwrap();
    // an OS error is printed once, not once per layer that wraps it
    let out = o2a()
        .arg("run")
        .arg(tmp.path().join("absent.yaml"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
    let out = o2a().arg("run").arg(&file).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown field 'clases' at")
            && err.contains("sim_reach_V.yaml:5:3")
            && err.contains("did you mean 'classes'?"),
        "{err}"
    );
    let out = o2a().arg("validate").arg(&file).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn model_summary_prints_the_thesis_count() {
    let text = run_ok(o2a().args(["model", "summary", "--arch", "c3d", "--classes", "101"]));
    assert!(text.contains("78409573"), "{text}");
    let text = run_ok(o2a().args(["model", "summary", "--classes", "20"]));
    assert!(text.contains("78077716"), "{text}");
}

#[test]
fn anova_selection_reads_a_second_dataset_and_resumes() {
    // Fig 6.2 fits the ANOVA selection on a supplementary set: both sets'
    // checksums are recorded in one run, each checked against its own.
    let tmp = tempfile::tempdir().unwrap();
    let file = tiny_experiment(tmp.path());
    let sup = tmp.path().join("sup");
    make_dataset(&sup);
    let text = std::fs::read_to_string(&file).unwrap().replace(
        "  metrics: [ari, cosine]\n",
        &format!(
            "  metrics: [ari, anova_ari]\n  anova_fractions: [0.5, 1.0]\n  supplementary: {}\n",
            sup.display()
        ),
    );
    std::fs::write(&file, text).unwrap();
    let out = tmp.path().join("results");
    run_ok(o2a().args(["run", "--out"]).arg(&out).arg(&file));
    let run_dir = out.join("tiny/seed1");
    let meta = std::fs::read_to_string(run_dir.join("run.json")).unwrap();
    assert!(
        meta.contains("\"across/v0\"") && meta.contains("\"supplementary/across/v0\""),
        "{meta}"
    );
    let metrics = std::fs::read_to_string(run_dir.join("metrics.csv")).unwrap();
    assert!(metrics.contains("anova"), "{metrics}");
    // Interrupted and resumed: both records still match.
    common::mark_unfinished(&run_dir);
    run_ok(o2a().args(["run", "--out"]).arg(&out).arg(&file));
    assert_eq!(
        metrics,
        std::fs::read_to_string(run_dir.join("metrics.csv")).unwrap()
    );
}

/// `o2a model backends` and `o2a extract --precision bf16` see the CPU's own
/// oneDNN kernels, not the AVX2 cap every other command computes under: bf16
/// kernels need AVX-512, so under the cap the binary said "bf16: no" on
/// every CPU and `make table-3.6-bf16` skipped where it can run. The answer
/// must be the one this (uncapped) test process probes.
#[test]
fn backends_and_bf16_extraction_see_the_cpus_own_kernels() {
    let bf16 = o2a_model::dnnl::available() && o2a_model::dnnl::bf16_supported();
    let text = run_ok(&mut o2a().args(["model", "backends"]));
    let want = format!("onednn bf16: {}", if bf16 { "yes" } else { "no" });
    assert!(text.lines().any(|l| l == want), "want '{want}' in:\n{text}");
    let required = o2a()
        .args(["model", "backends", "--require", "bf16"])
        .output()
        .unwrap();
    assert_eq!(required.status.success(), bf16, "{required:?}");

    let tmp = tempfile::tempdir().unwrap();
    make_dataset(tmp.path());
    let out = tmp.path().join("v.npy");
    let extract = o2a()
        .args(
            "extract --arch c3d --weights random --profile cpu --classes 4 --backend onednn --precision bf16"
                .split(' '),
        )
        .arg("--video")
        .arg(tmp.path().join("across/v0"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&extract.stderr);
    if bf16 {
        assert!(extract.status.success(), "{stderr}");
        assert!(out.exists());
    } else if o2a_model::dnnl::available() {
        assert!(!extract.status.success());
        let why = o2a_model::dnnl::BF16_UNSUPPORTED;
        assert!(stderr.contains(why), "{stderr}");
    }
}
