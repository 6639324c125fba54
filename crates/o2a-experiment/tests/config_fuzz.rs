//! Property test: the experiment loader never panics on arbitrary text or
//! on corrupted experiment files; every error names the file.

use proptest::prelude::*;

const GOOD: &str = "name: t\nkind: analysis\nseed: 3\ndata:\n  source: thesis_demos\n  classes: [reach, push]\nextractor:\n  weights: random\n  layers: [pool5, pool5+fc6]\nanalysis:\n  metrics: [ari, cosine]\n  kmeans:\n    n_init: 10\n";

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 2048,
        // fixed: the same cases on every run and machine (tests must not
        // pass or fail by chance); failures print the input, none persisted
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261215),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn loader_survives_arbitrary_text(text in "\\PC{0,300}") {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.yaml");
        std::fs::write(&p, &text).unwrap();
        if let Err(e) = o2a_experiment::load_experiment(&p, &[]) {
            prop_assert!(e.to_string().contains("x.yaml"), "{e}");
        }
    }

    #[test]
    fn loader_survives_corrupted_files(
        edits in proptest::collection::vec((any::<usize>(), "[ -~\\n\\t]"), 1..6),
    ) {
        let mut chars: Vec<char> = GOOD.chars().collect();
        let n = chars.len();
        for (i, c) in &edits {
            chars[i % n] = c.chars().next().unwrap_or(' ');
        }
        let text: String = chars.into_iter().collect();
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.yaml");
        std::fs::write(&p, &text).unwrap();
        if let Err(e) = o2a_experiment::load_experiment(&p, &[]) {
            prop_assert!(e.to_string().contains("x.yaml"), "{e}");
        }
    }
}
