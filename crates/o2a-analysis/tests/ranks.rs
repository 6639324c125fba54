//! Rank statistics against scipy 1.17.1 (`scripts/make_rank_fixtures.py`):
//! average ranks, Spearman's rho with and without ties, and the pairwise
//! ranking accuracy, which is (Kendall's tau + 1) / 2 on tie-free data.

use o2a_analysis::{ranking_accuracy, ranks, spearman};

#[test]
fn matches_scipy() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/ranks.json"
    ))
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let f = |c: &serde_json::Value, k: &str| -> Vec<f64> {
        c[k].as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 4);
    for (i, c) in cases.iter().enumerate() {
        let (x, y) = (f(c, "x"), f(c, "y"));
        assert_eq!(ranks(&x), f(c, "ranks_x"), "case {i}");
        let rho = spearman(&x, &y).unwrap();
        let want = c["spearman"].as_f64().unwrap();
        assert!(
            (rho - want).abs() < 1e-12,
            "case {i}: {rho} vs scipy {want}"
        );
        if let Some(tau) = c["kendall_tau"].as_f64() {
            let acc = ranking_accuracy(&y, &x).unwrap();
            assert!(
                (acc - (tau + 1.0) / 2.0).abs() < 1e-12,
                "case {i}: {acc} vs (tau + 1) / 2 = {}",
                (tau + 1.0) / 2.0
            );
        }
    }
}
