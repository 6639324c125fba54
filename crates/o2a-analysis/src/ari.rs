//! The adjusted Rand index (thesis Eq 3.2–3.3).
//!
//! Computed from the pair confusion matrix exactly as scikit-learn's
//! `adjusted_rand_score` does (including its convention that two identical
//! trivial clusterings score 1.0), so numbers are comparable to the thesis's.

use std::collections::BTreeMap;

/// ARI between two labelings of the same items. Labels are arbitrary ids.
///
/// # Panics
/// If the two slices differ in length (a programming error).
pub fn adjusted_rand_index(truth: &[usize], pred: &[usize]) -> f64 {
    assert_eq!(truth.len(), pred.len(), "labelings must have equal length");
    let n = truth.len() as f64;
    let mut cont: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    let mut rows: BTreeMap<usize, f64> = BTreeMap::new();
    let mut cols: BTreeMap<usize, f64> = BTreeMap::new();
    for (&t, &p) in truth.iter().zip(pred) {
        *cont.entry((t, p)).or_default() += 1.0;
        *rows.entry(t).or_default() += 1.0;
        *cols.entry(p).or_default() += 1.0;
    }
    // Pair confusion matrix (sklearn.metrics.cluster.pair_confusion_matrix),
    // counting ordered pairs.
    let sum_sq: f64 = cont.values().map(|v| v * v).sum();
    let row_sq: f64 = rows.values().map(|v| v * v).sum();
    let col_sq: f64 = cols.values().map(|v| v * v).sum();
    let tp = sum_sq - n;
    let fp = col_sq - sum_sq; // same predicted cluster, different truth
    let fn_ = row_sq - sum_sq; // same truth, different predicted cluster
    let tn = n * n - fp - fn_ - sum_sq;
    if fn_ == 0.0 && fp == 0.0 {
        return 1.0;
    }
    2.0 * (tp * tn - fn_ * fp) / ((tp + fn_) * (fn_ + tn) + (tp + fp) * (fp + tn))
}

#[cfg(test)]
mod tests {
    use super::*;

    // Expected values from scikit-learn 1.9.1:
    //   from sklearn.metrics import adjusted_rand_score as ari
    //   ari([0,0,1,1],[0,0,1,1])            # 1.0
    //   ari([0,0,1,1],[1,1,0,0])            # 1.0
    //   ari([0,0,0,1,1,1],[0,0,1,1,2,2])    # 0.24242424242424243
    //   ari([0,0,1,1],[0,1,0,1])            # -0.5
    //   ari([0,1,2,0,1,2,0,1,2,0],[0,0,1,1,2,2,0,0,1,1])  # 0.05904059040590406
    //   ari([0,0,0,0],[0,1,2,3])            # 0.0
    //   ari([1,1,1],[2,2,2])                # 1.0
    #[test]
    fn matches_scikit_learn() {
        let cases: &[(&[usize], &[usize], f64)] = &[
            (&[0, 0, 1, 1], &[0, 0, 1, 1], 1.0),
            (&[0, 0, 1, 1], &[1, 1, 0, 0], 1.0),
            (
                &[0, 0, 0, 1, 1, 1],
                &[0, 0, 1, 1, 2, 2],
                0.24242424242424243,
            ),
            (&[0, 0, 1, 1], &[0, 1, 0, 1], -0.5),
            (
                &[0, 1, 2, 0, 1, 2, 0, 1, 2, 0],
                &[0, 0, 1, 1, 2, 2, 0, 0, 1, 1],
                0.05904059040590406,
            ),
            (&[0, 0, 0, 0], &[0, 1, 2, 3], 0.0),
            (&[1, 1, 1], &[2, 2, 2], 1.0),
        ];
        for (t, p, want) in cases {
            let got = adjusted_rand_index(t, p);
            assert!((got - want).abs() < 1e-12, "{t:?} {p:?}: {got} != {want}");
        }
    }
}
