//! Video files through ffmpeg: a clip made by ffmpeg's test source decodes
//! with its frame count and size, writes back, and damaged or foreign files
//! give errors naming the file; a property test (`VIDEO_CASES`) corrupts a
//! small video at random. FFmpeg is installed by `make setup`; without it
//! these tests say so, and fail only where O2A_REQUIRE_DATA asks for
//! everything.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use o2a_data::{read_video, write_video};
use proptest::prelude::*;

const VIDEO_CASES: u32 = 48;

/// Whether ffmpeg is on PATH (a missing one fails under O2A_REQUIRE_DATA).
fn ffmpeg_present() -> bool {
    if Command::new("ffmpeg").arg("-version").output().is_ok() {
        return true;
    }
    assert!(
        std::env::var_os("O2A_REQUIRE_DATA").is_none(),
        "ffmpeg is required (make setup installs it)"
    );
    eprintln!("SKIPPED: ffmpeg not installed");
    false
}

/// An MJPEG video of ffmpeg's test source at 12 frames per second.
fn testsrc(path: &Path, (w, h): (u32, u32), seconds: u32) -> PathBuf {
    let st = Command::new("ffmpeg")
        .args(["-v", "error", "-f", "lavfi", "-i"])
        .arg(format!("testsrc=size={w}x{h}:rate=12:duration={seconds}"))
        .args(["-c:v", "mjpeg", "-q:v", "3"])
        .arg(path)
        .status()
        .unwrap();
    assert!(st.success());
    path.to_path_buf()
}

/// A 24-frame 64x48 video made by ffmpeg's test source, decoded back.
/// FFmpeg is installed by `make setup`; without it the test says so and
/// fails only where O2A_REQUIRE_DATA asks for everything.
#[test]
fn decodes_a_video_made_in_the_test_and_reports_damage() {
    if !ffmpeg_present() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let v = testsrc(&dir.path().join("clip.avi"), (64, 48), 2);
    let clip = read_video(&v).unwrap();
    assert_eq!(clip.len(), 24);
    assert_eq!(clip.frames[0].dimensions(), (64, 48));
    // testsrc is not a flat image
    let px: Vec<u8> = clip.frames[5].as_raw().clone();
    assert!(px.iter().max() > px.iter().min());
    // truncate the file: fewer frames, never a panic or zeros
    let bytes = std::fs::read(&v).unwrap();
    let cut = dir.path().join("cut.avi");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    match read_video(&cut) {
        Ok(c) => assert!(c.len() > 0 && c.len() < 24, "{} frames", c.len()),
        Err(e) => assert!(e.to_string().contains("cut.avi"), "{e}"),
    }
    // a clip written as a video reads back with its frame count and size
    let mp4 = dir.path().join("back.mp4");
    write_video(&clip, &mp4, 12).unwrap();
    let back = read_video(&mp4).unwrap();
    assert_eq!(back.len(), 24);
    assert_eq!(back.frames[0].dimensions(), (64, 48));
    let diff: f64 = back.frames[5]
        .as_raw()
        .iter()
        .zip(clip.frames[5].as_raw())
        .map(|(a, b)| (*a as f64 - *b as f64).abs())
        .sum::<f64>()
        / (64.0 * 48.0 * 3.0);
    assert!(
        diff < 20.0,
        "mean absolute difference {diff} after a lossy round trip"
    );
    // a container ffmpeg does not know: its reason, not "Broken pipe",
    // and nothing left behind
    let odd = dir.path().join("clip.xyz");
    let e = write_video(&clip, &odd, 12).unwrap_err().to_string();
    assert!(
        e.contains("clip.xyz") && e.contains("use .mp4") && !e.contains("Broken pipe"),
        "{e}"
    );
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("xyz"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    // not a video at all
    let junk = dir.path().join("junk.mp4");
    std::fs::write(&junk, b"this is not a video").unwrap();
    let e = read_video(&junk).unwrap_err().to_string();
    assert!(
        e.contains("junk.mp4") && e.contains("not a readable video"),
        "{e}"
    );
}

#[test]
fn video_reader_survives_corrupted_files() {
    if !ffmpeg_present() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read(testsrc(&dir.path().join("base.avi"), (32, 24), 1)).unwrap();
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: VIDEO_CASES,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261215),
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    let strategy = (
        proptest::collection::vec((any::<usize>(), any::<u8>()), 0..16),
        0.0f64..1.0,
    );
    runner
        .run(&strategy, |(edits, keep)| {
            let p = dir.path().join("v.avi");
            std::fs::write(&p, common::mutate(good.clone(), &edits, keep)).unwrap();
            match o2a_data::read_video(&p) {
                // a damaged stream may still decode: never more frames than
                // the original, never a frame of another size
                Ok(c) => {
                    prop_assert!(c.len() <= 12, "{} frames", c.len());
                    for f in &c.frames {
                        prop_assert_eq!(f.dimensions(), (32, 24));
                    }
                }
                Err(e) => prop_assert!(format!("{e}").contains("v.avi"), "{e}"),
            }
            Ok(())
        })
        .unwrap();
}
