//! Student-t intervals over a few seeds against scipy 1.17.1
//! (`scripts/make_t_interval_fixtures.py`): `stats.t.interval` of the mean
//! from the sample std, and the fewest values at which the same mean and
//! std would give an interval that excludes the null.

use o2a_analysis::{t_interval, values_to_separate};

#[test]
fn matches_scipy() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/t_interval.json"
    ))
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 10);
    for (i, c) in cases.iter().enumerate() {
        let x: Vec<f64> = c["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let f = |k: &str| c[k].as_f64().unwrap();
        let level = f("level");
        let (lo, hi) = t_interval(&x, level).unwrap();
        // statrs's quantile agrees with scipy's to ~1e-10 (4.302652729749
        // vs ...911 at 2 degrees of freedom): 1e-8 of the interval's width.
        let tol = 1e-8 * (f("hi") - f("lo"));
        assert!(
            (lo - f("lo")).abs() < tol && (hi - f("hi")).abs() < tol,
            "case {i}: [{lo}, {hi}] vs scipy [{}, {}]",
            f("lo"),
            f("hi")
        );
        for (null, key) in [(0.0, "to_separate_0"), (0.5, "to_separate_0.5")] {
            let want = c[key].as_u64().map(|n| n as usize);
            let got = values_to_separate(&x, null, level, 1000);
            assert_eq!(got, want, "case {i}, null {null}");
        }
    }
}

#[test]
fn undefined_cases() {
    assert_eq!(t_interval(&[1.0], 0.95), None);
    assert_eq!(t_interval(&[1.0, f64::NAN, 2.0], 0.95), None);
    assert_eq!(t_interval(&[1.0, 2.0], 1.0), None);
    // Two equal values: no spread, the interval is the point.
    assert_eq!(t_interval(&[0.3, 0.3], 0.95), Some((0.3, 0.3)));
    // A mean at the null is never separated; one value has no spread.
    assert_eq!(values_to_separate(&[-0.5, 1.5], 0.5, 0.95, 1000), None);
    assert_eq!(values_to_separate(&[0.4], 0.0, 0.95, 1000), None);
    // No spread separates at once; a huge one (mean 0.001, sd 14.1) not
    // within the cap.
    assert_eq!(values_to_separate(&[0.1, 0.1], 0.0, 0.95, 1000), Some(2));
    assert_eq!(values_to_separate(&[-9.999, 10.001], 0.0, 0.95, 50), None);
}
