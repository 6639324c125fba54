//! Small statistics: Pearson correlation (thesis Eq 4.9) and mean ± std.

/// Pearson's r between `x` and `y`; `None` when they differ in length, have
/// fewer than two points, or either is constant (r is undefined; scipy returns
/// NaN with a warning).
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 {
        return None;
    }
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 {
        return None;
    }
    Some((sxy / (sxx.sqrt() * syy.sqrt())).clamp(-1.0, 1.0))
}

/// Mean and population standard deviation (numpy's default `ddof=0`).
pub fn mean_std(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n;
    (m, var.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    // scipy 1.17.1:
    //   from scipy.stats import pearsonr
    //   pearsonr([1,2,3,4,5],[2,1,4,3,5]).statistic   # 0.8
    //   pearsonr([-0.9,-0.5,-0.7,-0.2,-0.1,-0.4],[0.05,0.4,0.3,0.7,0.95,0.5]).statistic
    #[test]
    fn matches_scipy() {
        assert!(
            (pearson(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.0, 1.0, 4.0, 3.0, 5.0]).unwrap() - 0.8).abs()
                < 1e-12
        );
        let r = pearson(
            &[-0.9, -0.5, -0.7, -0.2, -0.1, -0.4],
            &[0.05, 0.4, 0.3, 0.7, 0.95, 0.5],
        )
        .unwrap();
        assert!((r - SCIPY_R).abs() < 1e-12, "{r}");
    }

    const SCIPY_R: f64 = 0.979748231830119;

    #[test]
    fn undefined_cases() {
        assert_eq!(pearson(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]), None);
        assert_eq!(pearson(&[1.0], &[1.0]), None);
        assert_eq!(pearson(&[1.0, 2.0], &[1.0]), None);
    }

    #[test]
    fn mean_std_hand_worked() {
        let (m, s) = mean_std(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m, 2.5);
        assert!((s - 1.25f64.sqrt()).abs() < 1e-15);
    }
}
