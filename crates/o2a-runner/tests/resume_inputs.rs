//! A resumed run refuses data or weights that changed since it started
//! (issue: a rerun after editing `reach/human_0deg` reused the old vectors and
//! recorded the new checksums).

use std::path::Path;

use o2a_experiment::load_experiment;
use o2a_runner::{NoProgress, RunOptions};

fn write_clip(dir: &Path, shade: u8) {
    std::fs::create_dir_all(dir).unwrap();
    for f in 0..16u32 {
        let img = image::RgbImage::from_fn(32, 32, |x, y| {
            image::Rgb([shade, (x * 7 + f * 3) as u8, (y * 5) as u8])
        });
        img.save(dir.join(format!("{f:03}.png"))).unwrap();
    }
}

/// Marks a finished run as interrupted after its extraction (what a kill
/// between the vectors and the tables leaves).
fn interrupt(run: &Path) {
    let p = run.join("run.json");
    let text = std::fs::read_to_string(&p).unwrap();
    let text = text.replace("\"status\": \"complete\"", "\"status\": \"running\"");
    assert!(text.contains("\"running\""));
    std::fs::write(p, text).unwrap();
}

/// Two classes of two generated 16-frame clips each.
fn dataset() -> (tempfile::TempDir, std::path::PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data");
    for (class, shade) in [("reach", 20u8), ("push", 220u8)] {
        for v in 0..2 {
            write_clip(&data.join(class).join(format!("v{v}")), shade + v * 10);
        }
    }
    (tmp, data)
}

/// A CPU-profile analysis of `data`, results under `dir/results`.
fn experiment(dir: &Path, data: &Path) -> (o2a_experiment::Experiment, RunOptions) {
    let f = dir.join("a.yaml");
    std::fs::write(
        &f,
        format!(
            "name: a\nkind: analysis\nseed: 0\ndata:\n  source: frame_folders\n  path: {}\n  classes: [reach, push]\n\
             extractor:\n  profile: cpu\n  weights: random\n  size: 32\nanalysis:\n  metrics: [ari]\n  clustering_seeds: 2\n",
            data.display()
        ),
    )
    .unwrap();
    let opts = RunOptions {
        results_root: dir.join("results"),
    };
    (load_experiment(&f, &[]).unwrap(), opts)
}

#[test]
fn a_resume_refuses_changed_frames() {
    let (tmp, data) = dataset();
    let (exp, opts) = experiment(tmp.path(), &data);
    let done = o2a_runner::run(&exp, &opts, &NoProgress).unwrap();
    let before = std::fs::read_to_string(done.dir.join("run.json")).unwrap();

    // Unchanged data: the interrupted run resumes and finishes.
    interrupt(&done.dir);
    let again = o2a_runner::run(&exp, &opts, &NoProgress).unwrap();
    assert!(again.resumed);

    // Changed frames: refused, naming the video, and the record is untouched.
    interrupt(&done.dir);
    write_clip(&data.join("reach/v0"), 99);
    let e = format!(
        "{:#}",
        o2a_runner::run(&exp, &opts, &NoProgress).unwrap_err()
    );
    assert!(e.contains("data changed"), "{e}");
    assert!(e.contains("reach/v0: sha256"), "{e}");
    assert!(e.contains("--force"), "{e}");
    let after = std::fs::read_to_string(done.dir.join("run.json")).unwrap();
    let sums = |t: &str| -> serde_json::Value {
        serde_json::from_str::<serde_json::Value>(t).unwrap()["dataset_checksums"].clone()
    };
    assert_eq!(sums(&before), sums(&after));
}

/// A run that stops on an error records it (run.json said "running"
/// forever); the next run clears a killed writer's temporary files before
/// it checks its inputs.
#[test]
fn a_failed_run_says_so_and_a_rerun_clears_its_temporaries() {
    let (tmp, data) = dataset();
    // a frame that is not a PNG: extraction fails on push/v1
    std::fs::write(data.join("push/v1/005.png"), b"not a png").unwrap();
    let (exp, opts) = experiment(tmp.path(), &data);
    let e = format!(
        "{:#}",
        o2a_runner::run(&exp, &opts, &NoProgress).unwrap_err()
    );
    let dir = tmp.path().join("results/a/seed0");
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(meta["status"], "failed", "{meta}");
    assert!(
        meta["error"].as_str().unwrap().contains("005.png"),
        "{meta} / {e}"
    );
    // the frame is fixed, and a killed writer's temporary is left behind
    write_clip(&data.join("push/v1"), 230);
    let stale = dir.join("checkpoints/.vec.f32.tmp-999999");
    std::fs::write(&stale, b"half").unwrap();
    let r = o2a_runner::run(&exp, &opts, &NoProgress);
    // the dataset checksums were recorded before the failure, so the fixed
    // frame is a changed input: refused, naming it
    let msg = format!("{:#}", r.unwrap_err());
    assert!(msg.contains("push/v1"), "{msg}");
    assert!(!stale.exists(), "the stale temporary was not removed");
}
