//! Small statistics: Pearson correlation (thesis Eq 4.9), mean ± std, rank
//! statistics, bootstrap intervals and Student-t intervals over a few seeds.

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

/// 1-based ranks with ties given their average rank (scipy's
/// `rankdata(method="average")`); NaN sorts last.
pub fn ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
            j += 1;
        }
        // positions i..=j (0-based) share the mean of ranks i+1..=j+1
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            r[k] = avg;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation: Pearson's on average ranks (scipy's
/// `spearmanr`); `None` where either side is constant or lengths differ.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() {
        return None;
    }
    pearson(&ranks(x), &ranks(y))
}

/// Pairwise ranking accuracy of a reward against a reference (e.g. task
/// completion): over the pairs whose reference values differ, the fraction
/// the reward orders the same way, a tie in the reward counting one half.
/// Without ties it is (Kendall's tau + 1) / 2. `None` with no such pair.
pub fn ranking_accuracy(reward: &[f64], reference: &[f64]) -> Option<f64> {
    if reward.len() != reference.len() {
        return None;
    }
    let (mut agree, mut pairs) = (0.0, 0usize);
    for i in 0..reward.len() {
        for j in i + 1..reward.len() {
            let d = reference[i] - reference[j];
            if d == 0.0 || !d.is_finite() {
                continue;
            }
            pairs += 1;
            let e = reward[i] - reward[j];
            if e == 0.0 {
                agree += 0.5;
            } else if (e > 0.0) == (d > 0.0) {
                agree += 1.0;
            }
        }
    }
    (pairs > 0).then(|| agree / pairs as f64)
}

/// Percentile bootstrap confidence interval of a paired statistic: `resamples`
/// resamplings of the pairs with replacement (ChaCha8 from `seed`, so the same
/// seed gives the same interval), the statistic of each, and the
/// `(1 - level) / 2` and `(1 + level) / 2` quantiles (linear interpolation, as
/// numpy's default). Resamples where the statistic is undefined are dropped;
/// `None` when fewer than half remain.
pub fn bootstrap_ci(
    x: &[f64],
    y: &[f64],
    statistic: impl Fn(&[f64], &[f64]) -> Option<f64>,
    resamples: usize,
    level: f64,
    seed: u64,
) -> Option<(f64, f64)> {
    use rand::{Rng, SeedableRng};
    if x.len() != y.len() || x.is_empty() || resamples == 0 || !(0.0..1.0).contains(&level) {
        return None;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = x.len();
    let (mut bx, mut by) = (vec![0.0; n], vec![0.0; n]);
    let mut stats: Vec<f64> = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        for k in 0..n {
            let i = rng.random_range(0..n);
            bx[k] = x[i];
            by[k] = y[i];
        }
        if let Some(v) = statistic(&bx, &by).filter(|v| v.is_finite()) {
            stats.push(v);
        }
    }
    percentile_interval(stats, resamples, level)
}

/// Percentile bootstrap interval of the mean of a paired statistic over
/// several cells (the leaderboard's score: mean Spearman over the grid's
/// cells). Each resample redraws the pairs within every cell with
/// replacement, takes the statistic per cell and averages over the cells;
/// the draws depend only on `seed` and the cells' sizes, so two rewards
/// scored on the same cells see the same resamples (a paired comparison).
/// Resamples where a cell's statistic is undefined are dropped, `None` when
/// fewer than half remain. With one cell this is [`bootstrap_ci`].
pub fn bootstrap_mean_ci(
    cells: &[(&[f64], &[f64])],
    statistic: impl Fn(&[f64], &[f64]) -> Option<f64>,
    resamples: usize,
    level: f64,
    seed: u64,
) -> Option<(f64, f64)> {
    use rand::{Rng, SeedableRng};
    if cells.is_empty()
        || cells
            .iter()
            .any(|(x, y)| x.len() != y.len() || x.is_empty())
        || resamples == 0
        || !(0.0..1.0).contains(&level)
    {
        return None;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (mut bx, mut by) = (Vec::new(), Vec::new());
    let mut stats: Vec<f64> = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        let mut sum = 0.0;
        let mut defined = true;
        for (x, y) in cells {
            let n = x.len();
            bx.resize(n, 0.0);
            by.resize(n, 0.0);
            for k in 0..n {
                let i = rng.random_range(0..n);
                bx[k] = x[i];
                by[k] = y[i];
            }
            match statistic(&bx, &by).filter(|v| v.is_finite()) {
                Some(v) => sum += v,
                None => defined = false,
            }
        }
        if defined {
            stats.push(sum / cells.len() as f64);
        }
    }
    percentile_interval(stats, resamples, level)
}

/// The `(1 - level) / 2` and `(1 + level) / 2` quantiles of the resampled
/// statistics (linear interpolation, numpy's default); `None` when fewer
/// than half of the `resamples` gave one.
fn percentile_interval(mut stats: Vec<f64>, resamples: usize, level: f64) -> Option<(f64, f64)> {
    if stats.len() * 2 < resamples {
        return None;
    }
    stats.sort_by(f64::total_cmp);
    let q = |p: f64| {
        let h = p * (stats.len() - 1) as f64;
        let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
        stats[lo] + (h - lo as f64) * (stats[hi] - stats[lo])
    };
    Some((q((1.0 - level) / 2.0), q((1.0 + level) / 2.0)))
}

/// Student's t quantile: the `p` quantile of the t distribution with `df`
/// degrees of freedom (scipy's `stats.t.ppf(p, df)`), from statrs.
fn t_quantile(p: f64, df: f64) -> Option<f64> {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    let q = StudentsT::new(0.0, 1.0, df).ok()?.inverse_cdf(p);
    q.is_finite().then_some(q)
}

/// The `level` Student-t confidence interval of the mean of `v`, from its
/// sample standard deviation (`ddof=1`): scipy's
/// `stats.t.interval(level, len(v) - 1, loc=mean, scale=stats.sem(v))`.
/// With a few seeds of one experiment this is the honest interval of their
/// mean (three seeds: the half-width is 4.30 standard errors at 95%).
/// `None` with fewer than two values, a non-finite one, or `level` outside
/// (0, 1).
pub fn t_interval(v: &[f64], level: f64) -> Option<(f64, f64)> {
    let (m, sd) = mean_sample_std(v, level)?;
    let n = v.len() as f64;
    let half = t_quantile((1.0 + level) / 2.0, n - 1.0)? * sd / n.sqrt();
    Some((m - half, m + half))
}

/// Mean and sample standard deviation (`ddof=1`) of `v`, for the t
/// statistics: `None` with fewer than two values, a non-finite one, or
/// `level` outside (0, 1).
fn mean_sample_std(v: &[f64], level: f64) -> Option<(f64, f64)> {
    if v.len() < 2 || v.iter().any(|x| !x.is_finite()) || !(level > 0.0 && level < 1.0) {
        return None;
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    Some((
        m,
        (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)).sqrt(),
    ))
}

/// How many values a [`t_interval`] at `level` would need to exclude `null`
/// if more of them kept the mean and sample standard deviation of `v`: the
/// fewest n ≥ 2 with t((1 + level) / 2, n − 1) · sd / √n < |mean − null|.
/// A planning figure (the next seeds will move both), `None` where
/// [`t_interval`] is, where the mean is the null, or where more than `cap`
/// would be needed.
pub fn values_to_separate(v: &[f64], null: f64, level: f64, cap: usize) -> Option<usize> {
    let (mean, sd) = mean_sample_std(v, level)?;
    let gap = (mean - null).abs();
    if gap == 0.0 {
        return None;
    }
    (2..=cap).find(|&n| {
        let n = n as f64;
        t_quantile((1.0 + level) / 2.0, n - 1.0).is_some_and(|t| t * sd / n.sqrt() < gap)
    })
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
    fn ranks_spearman_and_ranking_accuracy_hand_worked() {
        assert_eq!(ranks(&[10.0, 30.0, 20.0, 20.0]), vec![1.0, 4.0, 2.5, 2.5]);
        // a monotone transform keeps Spearman at 1; reversing gives -1
        let x = [1.0, 2.0, 3.0, 4.0];
        assert!((spearman(&x, &[1.0, 8.0, 27.0, 64.0]).unwrap() - 1.0).abs() < 1e-15);
        assert!((spearman(&x, &[4.0, 3.0, 2.0, 1.0]).unwrap() + 1.0).abs() < 1e-15);
        // reference 0, 0.5, 1 and rewards -3, -1, -2: pairs (0,1) agree,
        // (0,2) agree, (1,2) disagree -> 2/3
        let acc = ranking_accuracy(&[-3.0, -1.0, -2.0], &[0.0, 0.5, 1.0]).unwrap();
        assert!((acc - 2.0 / 3.0).abs() < 1e-15);
        // a tied reward counts one half; tied references are skipped
        assert_eq!(ranking_accuracy(&[1.0, 1.0], &[0.0, 1.0]), Some(0.5));
        assert_eq!(ranking_accuracy(&[1.0, 2.0], &[0.5, 0.5]), None);
    }

    #[test]
    fn bootstrap_is_seeded_and_brackets_the_mean() {
        let mean = |a: &[f64], _: &[f64]| Some(a.iter().sum::<f64>() / a.len() as f64);
        let x: Vec<f64> = (0..400).map(|i| ((i * 37 % 101) as f64) / 101.0).collect();
        let a = bootstrap_ci(&x, &x, mean, 2000, 0.95, 7).unwrap();
        assert_eq!(a, bootstrap_ci(&x, &x, mean, 2000, 0.95, 7).unwrap());
        assert_ne!(a, bootstrap_ci(&x, &x, mean, 2000, 0.95, 8).unwrap());
        // normal theory: mean ± 1.96 sd / sqrt(n), to within 15% of the width
        let (m, sd) = mean_std(&x);
        let half = 1.96 * sd / (x.len() as f64).sqrt();
        assert!(a.0 < m && m < a.1, "{a:?} {m}");
        assert!(
            ((a.1 - a.0) / (2.0 * half) - 1.0).abs() < 0.15,
            "{a:?} vs ±{half}"
        );
        // undefined statistics: a constant sample has no correlation
        assert_eq!(
            bootstrap_ci(&[1.0; 5], &[2.0; 5], pearson, 100, 0.95, 0),
            None
        );
    }

    #[test]
    fn mean_std_hand_worked() {
        let (m, s) = mean_std(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m, 2.5);
        assert!((s - 1.25f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn bootstrap_mean_ci_is_the_one_cell_interval_and_averages_cells() {
        let x = [0.1, 0.4, 0.35, 0.8, 0.7, 0.95, 0.2, 0.5];
        let y = [0.0, 0.3, 0.5, 0.7, 0.9, 1.0, 0.1, 0.4];
        // One cell: exactly the paired bootstrap of the same seed.
        assert_eq!(
            bootstrap_mean_ci(&[(&x, &y)], spearman, 500, 0.95, 7),
            bootstrap_ci(&x, &y, spearman, 500, 0.95, 7)
        );
        // A statistic constant within each cell (the mean of a constant x):
        // every resample averages to (2 + 4 + 9) / 3 = 5, so does the interval.
        let mean = |a: &[f64], _: &[f64]| Some(a.iter().sum::<f64>() / a.len() as f64);
        let (c1, c2, c3) = ([2.0; 5], [4.0; 3], [9.0; 7]);
        let (lo, hi) =
            bootstrap_mean_ci(&[(&c1, &c1), (&c2, &c2), (&c3, &c3)], mean, 200, 0.9, 1).unwrap();
        assert!(
            (lo - 5.0).abs() < 1e-12 && (hi - 5.0).abs() < 1e-12,
            "{lo} {hi}"
        );
        // A cell whose statistic is never defined leaves no interval.
        let flat = [0.5; 4];
        assert_eq!(
            bootstrap_mean_ci(&[(&x, &y), (&flat, &flat)], spearman, 100, 0.95, 3),
            None
        );
    }
}
