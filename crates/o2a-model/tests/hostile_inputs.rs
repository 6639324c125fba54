//! Property tests: arbitrary or corrupted bytes given to the weights readers
//! (the numpy-only pickle reader, safetensors, both PyTorch formats) never
//! panic and never abort on an allocation; they return an error, and the
//! file readers' errors name the file. Cases per property: see `CASES`.

use std::path::Path;

use candle_core::Device;
use proptest::prelude::*;

const CASES: u32 = 256;

fn fixture(name: &str) -> Vec<u8> {
    std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/fixtures")
            .join(name),
    )
    .unwrap()
}

fn unhex(s: &str) -> Vec<u8> {
    let s: String = s.split_whitespace().collect();
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap())
        .collect()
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

proptest! {
    #![proptest_config(ProptestConfig {
        cases: CASES,
        // fixed: the same cases on every run and machine (tests must not
        // pass or fail by chance); failures print the input, none persisted
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261215),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn pickle_reader_survives_arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let _ = o2a_model::numpy_pickle::read_array_tree(&bytes);
    }

    #[test]
    fn pickle_reader_survives_corrupted_pickles(
        edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..6),
        keep in 0.0f64..1.0,
    ) {
        let good = unhex(&String::from_utf8(fixture("numpy_nested_p4.hex")).unwrap());
        let _ = o2a_model::numpy_pickle::read_array_tree(&mutate(good, &edits, keep));
    }

    #[test]
    fn weights_readers_survive_corrupted_files(
        which in 0usize..3,
        edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 0..6),
        keep in 0.0f64..1.0,
    ) {
        let (name, ext) = [
            ("c3d_tiny_legacy.pickle", "pickle"),
            ("c3d_tiny_zip.pth", "pth"),
            ("c3d_tiny_dataparallel.pth", "pth"),
        ][which];
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(format!("w.{ext}"));
        std::fs::write(&p, mutate(fixture(name), &edits, keep)).unwrap();
        if let Err(e) = o2a_model::weights::read_tensors(&p, &Device::Cpu) {
            prop_assert!(e.to_string().contains("w."), "{e}");
        }
    }

    #[test]
    fn safetensors_reader_survives_arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..256)) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("w.safetensors");
        std::fs::write(&p, &bytes).unwrap();
        if let Err(e) = o2a_model::weights::read_tensors(&p, &Device::Cpu) {
            prop_assert!(e.to_string().contains("w.safetensors"), "{e}");
        }
    }
}
