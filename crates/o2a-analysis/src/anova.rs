//! ANOVA F-value feature selection (appendix 6.3, Fig 6.2), as
//! scikit-learn's `f_classif` + `SelectPercentile`.

use ndarray::ArrayView2;

/// One-way ANOVA F per feature (column) of `x` over the classes `labels`:
/// `F = (SSB / (k − 1)) / (SSW / (n − k))`. A constant feature gives NaN,
/// as in scikit-learn.
pub fn anova_f(x: ArrayView2<f64>, labels: &[usize]) -> Vec<f64> {
    let (n, d) = x.dim();
    let k = labels.iter().copied().max().map_or(0, |m| m + 1);
    let mut counts = vec![0usize; k];
    for &l in labels {
        counts[l] += 1;
    }
    let groups = counts.iter().filter(|&&c| c > 0).count();
    (0..d)
        .map(|j| {
            let col = x.column(j);
            let mean = col.sum() / n as f64;
            let mut sums = vec![0.0; k];
            for (v, &l) in col.iter().zip(labels) {
                sums[l] += v;
            }
            let means: Vec<f64> = sums
                .iter()
                .zip(&counts)
                .map(|(s, &c)| if c > 0 { s / c as f64 } else { 0.0 })
                .collect();
            let ssb: f64 = means
                .iter()
                .zip(&counts)
                .map(|(m, &c)| c as f64 * (m - mean).powi(2))
                .sum();
            let ssw: f64 = col
                .iter()
                .zip(labels)
                .map(|(v, &l)| (v - means[l]).powi(2))
                .sum();
            let msb = ssb / (groups as f64 - 1.0);
            let msw = ssw / (n as f64 - groups as f64);
            msb / msw
        })
        .collect()
}

/// Indices of the top `fraction` of features by F (NaN ranks last; ties by
/// index), at least one; sorted ascending.
pub fn top_features(f: &[f64], fraction: f64) -> Vec<usize> {
    let keep = ((f.len() as f64 * fraction).round() as usize).clamp(1, f.len().max(1));
    let mut order: Vec<usize> = (0..f.len()).collect();
    let key = |i: usize| {
        if f[i].is_nan() {
            f64::NEG_INFINITY
        } else {
            f[i]
        }
    };
    order.sort_by(|&a, &b| key(b).total_cmp(&key(a)).then(a.cmp(&b)));
    let mut top: Vec<usize> = order.into_iter().take(keep).collect();
    top.sort_unstable();
    top
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ```python
    /// from sklearn.feature_selection import f_classif
    /// X = np.array([[1,2,.5,3],[1.5,1,.5,2],[3,2.5,.5,1],[3.5,.5,.5,0],[2,2,.5,4],[4,1.5,.5,1.5]])
    /// f_classif(X, [0,0,1,1,0,1])[0]   # [24., 0.0625, nan, 8.89473684]
    /// ```
    #[test]
    fn matches_scikit_learn_f_classif() {
        let x = ndarray::arr2(&[
            [1.0, 2.0, 0.5, 3.0],
            [1.5, 1.0, 0.5, 2.0],
            [3.0, 2.5, 0.5, 1.0],
            [3.5, 0.5, 0.5, 0.0],
            [2.0, 2.0, 0.5, 4.0],
            [4.0, 1.5, 0.5, 1.5],
        ]);
        let f = anova_f(x.view(), &[0, 0, 1, 1, 0, 1]);
        assert!((f[0] - 24.0).abs() < 1e-9);
        assert!((f[1] - 0.0625).abs() < 1e-9);
        assert!(f[2].is_nan());
        assert!((f[3] - 8.894_736_84).abs() < 1e-7);
        assert_eq!(top_features(&f, 0.5), vec![0, 3]);
        assert_eq!(top_features(&f, 0.2), vec![0]);
        assert_eq!(top_features(&f, 1.0), vec![0, 1, 2, 3]);
    }
}
