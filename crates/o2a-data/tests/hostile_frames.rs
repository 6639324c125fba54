//! Property tests: corrupted frames in a frame folder, and corrupted video
//! files, never panic and never allocate what a lying header asks for; the
//! error names the file. Cases: `FRAME_CASES` and `VIDEO_CASES`.

use std::path::{Path, PathBuf};
use std::process::Command;

use image::{Rgb, RgbImage};
use proptest::prelude::*;

const FRAME_CASES: u32 = 256;
const VIDEO_CASES: u32 = 48;

fn png_bytes(seed: u8) -> Vec<u8> {
    let img = RgbImage::from_fn(24, 16, |x, y| {
        Rgb([(x * 10) as u8 ^ seed, (y * 15) as u8, seed.wrapping_mul(3)])
    });
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

/// `bytes` with `edits` (position, value) applied and cut to `keep` of its length.
fn mutate(mut bytes: Vec<u8>, edits: &[(usize, u8)], keep: f64) -> Vec<u8> {
    let n = bytes.len();
    for (i, v) in edits {
        bytes[i % n] = *v;
    }
    bytes.truncate(((n as f64) * keep).ceil() as usize);
    bytes
}

/// A PNG whose header claims `w`x`h` pixels, with a tiny body.
fn lying_png(w: u32, h: u32) -> Vec<u8> {
    let mut b = png_bytes(0);
    // IHDR data starts at byte 16: width, height (big-endian), then the CRC at 29..33
    b[16..20].copy_from_slice(&w.to_be_bytes());
    b[20..24].copy_from_slice(&h.to_be_bytes());
    let crc = crc32(&b[12..29]);
    b[29..33].copy_from_slice(&crc.to_be_bytes());
    b
}

/// CRC-32 (ISO-HDLC), as PNG chunks use, so a lying header still passes the
/// decoder's checksum and reaches its size check.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in bytes {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

#[test]
fn crc32_matches_the_check_value() {
    // the standard check value of CRC-32/ISO-HDLC
    assert_eq!(crc32(b"123456789"), 0xcbf4_3926);
}

#[test]
fn a_png_claiming_billions_of_pixels_is_refused_not_allocated() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("000.png"), png_bytes(1)).unwrap();
    std::fs::write(dir.path().join("001.png"), lying_png(100_000, 100_000)).unwrap();
    let e = o2a_data::read_frame_folder(dir.path())
        .unwrap_err()
        .to_string();
    assert!(e.contains("001.png"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: FRAME_CASES,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261215),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn frame_folder_survives_corrupted_frames(
        edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 0..8),
        keep in 0.0f64..1.0,
        which in 0usize..3,
        w in 0u32..=u32::MAX,
        h in 0u32..=u32::MAX,
        lie in any::<bool>(),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let names = ["000.png", "001.png", "002.png"];
        for (i, n) in names.iter().enumerate() {
            let bytes = if i != which {
                png_bytes(i as u8)
            } else if lie {
                lying_png(w, h)
            } else {
                mutate(png_bytes(i as u8), &edits, keep)
            };
            std::fs::write(dir.path().join(n), bytes).unwrap();
        }
        match o2a_data::read_frame_folder(dir.path()) {
            Ok(c) => prop_assert_eq!(c.len(), 3),
            Err(e) => prop_assert!(format!("{e}").contains(names[which]), "{e}"),
        }
    }
}

fn have_ffmpeg() -> bool {
    Command::new("ffmpeg").arg("-version").output().is_ok()
}

/// A 12-frame 32x24 MJPEG .avi from ffmpeg's test source.
fn small_video(dir: &Path) -> PathBuf {
    let v = dir.join("base.avi");
    let st = Command::new("ffmpeg")
        .args([
            "-v",
            "error",
            "-f",
            "lavfi",
            "-i",
            "testsrc=size=32x24:rate=12:duration=1",
            "-c:v",
            "mjpeg",
        ])
        .arg(&v)
        .status()
        .unwrap();
    assert!(st.success());
    v
}

#[test]
fn video_reader_survives_corrupted_files() {
    if !have_ffmpeg() {
        assert!(
            std::env::var_os("O2A_REQUIRE_DATA").is_none(),
            "ffmpeg is required (make setup installs it)"
        );
        eprintln!("SKIPPED: ffmpeg not installed");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read(small_video(dir.path())).unwrap();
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
            std::fs::write(&p, mutate(good.clone(), &edits, keep)).unwrap();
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
