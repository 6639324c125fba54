//! Property tests: corrupted frames in a frame folder never panic and never
//! allocate what a lying header asks for; the error names the file. Cases:
//! `FRAME_CASES` (the video reader's are in `tests/video.rs`).

mod common;

use image::{Rgb, RgbImage};
use proptest::prelude::*;

const FRAME_CASES: u32 = 256;

fn png_bytes(seed: u8) -> Vec<u8> {
    let img = RgbImage::from_fn(24, 16, |x, y| {
        Rgb([(x * 10) as u8 ^ seed, (y * 15) as u8, seed.wrapping_mul(3)])
    });
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

/// A PNG whose header claims `w`x`h` pixels, with a tiny body.
fn lying_png(w: u32, h: u32) -> Vec<u8> {
    let mut b = png_bytes(0);
    // IHDR data starts at byte 16: width, height (big-endian), then the CRC at 29..33
    b[16..20].copy_from_slice(&w.to_be_bytes());
    b[20..24].copy_from_slice(&h.to_be_bytes());
    // the chunk CRC (crc32fast, what the png crate checks) stays valid, so
    // the decoder reaches its size check
    let crc = crc32fast::hash(&b[12..29]);
    b[29..33].copy_from_slice(&crc.to_be_bytes());
    b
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
                common::mutate(png_bytes(i as u8), &edits, keep)
            };
            std::fs::write(dir.path().join(n), bytes).unwrap();
        }
        match o2a_data::read_frame_folder(dir.path()) {
            Ok(c) => prop_assert_eq!(c.len(), 3),
            Err(e) => prop_assert!(format!("{e}").contains(names[which]), "{e}"),
        }
    }
}
