//! Property test: arbitrary or corrupted `.npy` files never panic or abort
//! (a lying header once allocated 8e16 bytes); errors name the file.

use proptest::prelude::*;

fn good() -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("g.npy");
    let m = ndarray::Array2::<f32>::from_shape_fn((3, 4), |(i, j)| (i * 4 + j) as f32);
    o2a_runner::npy::write_matrix(&p, &m).unwrap();
    std::fs::read(&p).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        // fixed: the same cases on every run and machine (tests must not
        // pass or fail by chance); failures print the input, none persisted
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261215),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn npy_reader_survives_corruption(
        edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 0..8),
        keep in 0.0f64..1.2,
        digits in "[0-9]{1,20}",
    ) {
        let mut bytes = good();
        let n = bytes.len();
        for (i, v) in &edits {
            bytes[i % n] = *v;
        }
        // sometimes a lying shape written as text into the header
        if let Some(at) = bytes.windows(3).position(|w| w == b"(3,") {
            if keep > 1.0 {
                let mut s = bytes[..at + 1].to_vec();
                s.extend_from_slice(digits.as_bytes());
                s.extend_from_slice(&bytes[at + 2..]);
                bytes = s;
            }
        }
        bytes.truncate(((n as f64) * keep.min(1.0)).ceil() as usize);
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("v.npy");
        std::fs::write(&p, &bytes).unwrap();
        if let Err(e) = o2a_runner::npy::read_matrix(&p) {
            prop_assert!(format!("{e}").contains("v.npy"), "{e}");
        }
    }
}
