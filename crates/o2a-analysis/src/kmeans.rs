//! K-means with the semantics of scikit-learn's `KMeans` (thesis Table 3.5:
//! k-means++ initialisation, 10 runs, at most 300 iterations, relative
//! tolerance 1e-4).
//!
//! Written here rather than taken from linfa-clustering 0.8 because linfa
//! differs from scikit-learn (the implementation the thesis used) in ways that
//! move ARI: its k-means++ is not scikit-learn's *greedy* variant (measured on
//! separable blobs: ARI .87 where scikit-learn reaches 1.0), its tolerance is
//! absolute rather than scaled by the data's variance, and its `inertia()` is a
//! mean. What is reproduced:
//! - greedy k-means++ (`2 + ln k` candidate centres per step, the one that most
//!   lowers the potential wins);
//! - Lloyd iterations; converged when labels stop changing, or when the summed
//!   squared centre shift is at most `tol * mean(var(X, axis=0))`;
//! - an empty cluster is re-seeded with the point farthest from its centre;
//! - the best of `n_init` runs by inertia (sum of squared distances).
//!
//! Lloyd's algorithm is used in place of Elkan's: both converge to the same
//! fixed point from the same initial centres (Elkan only skips distance
//! computations), so the clustering is the same; the reports say so.

use ndarray::{Array1, Array2, ArrayView2, Axis};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KMeansError {
    #[error("n_clusters cannot be 0")]
    ZeroClusters,
    #[error("n_init cannot be 0")]
    ZeroRuns,
    #[error("max_iter cannot be 0")]
    ZeroIterations,
    #[error("tolerance must be finite and non-negative, got {0}")]
    InvalidTolerance(f64),
    #[error("{n_clusters} clusters requested but only {n_samples} samples given")]
    TooFewSamples { n_clusters: usize, n_samples: usize },
    #[error("the data contain NaN or infinite values (row {row}); check the extractor's output")]
    NonFinite { row: usize },
}

/// Unchecked K-means parameters (builder; linfa style).
#[derive(Debug, Clone, PartialEq)]
pub struct KMeansParams {
    n_clusters: usize,
    n_init: usize,
    max_iter: usize,
    tol: f64,
    seed: u64,
}

/// Checked parameters: only these can `fit`.
#[derive(Debug, Clone, PartialEq)]
pub struct KMeansValidParams(KMeansParams);

impl KMeansParams {
    /// Table 3.5 defaults for `n_clusters` clusters.
    pub fn new(n_clusters: usize) -> Self {
        KMeansParams {
            n_clusters,
            n_init: 10,
            max_iter: 300,
            tol: 1e-4,
            seed: 0,
        }
    }
    pub fn n_init(mut self, n: usize) -> Self {
        self.n_init = n;
        self
    }
    pub fn max_iter(mut self, n: usize) -> Self {
        self.max_iter = n;
        self
    }
    pub fn tolerance(mut self, tol: f64) -> Self {
        self.tol = tol;
        self
    }
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    pub fn validate(self) -> Result<KMeansValidParams, KMeansError> {
        if self.n_clusters == 0 {
            return Err(KMeansError::ZeroClusters);
        }
        if self.n_init == 0 {
            return Err(KMeansError::ZeroRuns);
        }
        if self.max_iter == 0 {
            return Err(KMeansError::ZeroIterations);
        }
        if !self.tol.is_finite() || self.tol < 0.0 {
            return Err(KMeansError::InvalidTolerance(self.tol));
        }
        Ok(KMeansValidParams(self))
    }
    /// Validates, then fits.
    pub fn fit(self, x: ArrayView2<'_, f64>) -> Result<KMeans, KMeansError> {
        self.validate()?.fit(x)
    }
}

/// A fitted clustering.
#[derive(Debug, Clone)]
pub struct KMeans {
    pub centroids: Array2<f64>,
    pub labels: Vec<usize>,
    /// Sum of squared distances of samples to their centre (scikit-learn's `inertia_`).
    pub inertia: f64,
    /// Lloyd iterations of the winning run.
    pub n_iter: usize,
}

impl KMeans {
    pub fn params(n_clusters: usize) -> KMeansParams {
        KMeansParams::new(n_clusters)
    }
}

fn sq_dist(a: ndarray::ArrayView1<'_, f64>, b: ndarray::ArrayView1<'_, f64>) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

impl KMeansValidParams {
    pub fn fit(&self, x: ArrayView2<'_, f64>) -> Result<KMeans, KMeansError> {
        let p = &self.0;
        let (n, _) = x.dim();
        if n < p.n_clusters {
            return Err(KMeansError::TooFewSamples {
                n_clusters: p.n_clusters,
                n_samples: n,
            });
        }
        if let Some(row) = x
            .axis_iter(Axis(0))
            .position(|r| r.iter().any(|v| !v.is_finite()))
        {
            return Err(KMeansError::NonFinite { row });
        }
        // Centre the data as scikit-learn does (better conditioned distances).
        let mean = x
            .mean_axis(Axis(0))
            .unwrap_or_else(|| Array1::zeros(x.ncols()));
        let xc = &x - &mean;
        let tol = xc.var_axis(Axis(0), 0.0).mean().unwrap_or(0.0) * p.tol;
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
        let mut best: Option<KMeans> = None;
        for run in 0..p.n_init {
            let init = kmeans_plusplus(xc.view(), p.n_clusters, &mut rng);
            let mut fit = lloyd(xc.view(), init, p.max_iter, tol);
            tracing::trace!(
                run,
                inertia = fit.inertia,
                n_iter = fit.n_iter,
                "k-means run"
            );
            if best.as_ref().is_none_or(|b| fit.inertia < b.inertia) {
                fit.centroids += &mean;
                best = Some(fit);
            }
        }
        // n_init >= 1 is guaranteed by validate().
        best.ok_or(KMeansError::ZeroRuns)
    }
}

/// scikit-learn's greedy k-means++ (`sklearn.cluster._kmeans._kmeans_plusplus`).
fn kmeans_plusplus(x: ArrayView2<'_, f64>, k: usize, rng: &mut impl Rng) -> Array2<f64> {
    let (n, d) = x.dim();
    let n_local_trials = 2 + (k as f64).ln().floor() as usize;
    let mut centers = Array2::zeros((k, d));
    let first = rng.random_range(0..n);
    centers.row_mut(0).assign(&x.row(first));
    let mut closest: Vec<f64> = (0..n).map(|i| sq_dist(x.row(i), x.row(first))).collect();
    let mut pot: f64 = closest.iter().sum();
    for c in 1..k {
        let mut cumsum = Vec::with_capacity(n);
        let mut acc = 0.0;
        for v in &closest {
            acc += v;
            cumsum.push(acc);
        }
        let mut best: Option<(f64, usize, Vec<f64>)> = None;
        for _ in 0..n_local_trials {
            let r = rng.random::<f64>() * pot;
            // searchsorted (left), clipped to n-1.
            let cand = cumsum.partition_point(|&v| v < r).min(n - 1);
            let dists: Vec<f64> = (0..n)
                .map(|i| sq_dist(x.row(i), x.row(cand)).min(closest[i]))
                .collect();
            let cpot: f64 = dists.iter().sum();
            if best.as_ref().is_none_or(|(bp, _, _)| cpot < *bp) {
                best = Some((cpot, cand, dists));
            }
        }
        if let Some((bp, cand, dists)) = best {
            centers.row_mut(c).assign(&x.row(cand));
            pot = bp;
            closest = dists;
        }
    }
    centers
}

fn assign(x: ArrayView2<'_, f64>, centers: &Array2<f64>) -> (Vec<usize>, Vec<f64>) {
    let mut labels = Vec::with_capacity(x.nrows());
    let mut dists = Vec::with_capacity(x.nrows());
    for row in x.axis_iter(Axis(0)) {
        let (mut bl, mut bd) = (0, f64::INFINITY);
        for (j, c) in centers.axis_iter(Axis(0)).enumerate() {
            let d = sq_dist(row, c);
            if d < bd {
                bd = d;
                bl = j;
            }
        }
        labels.push(bl);
        dists.push(bd);
    }
    (labels, dists)
}

fn lloyd(x: ArrayView2<'_, f64>, mut centers: Array2<f64>, max_iter: usize, tol: f64) -> KMeans {
    let k = centers.nrows();
    let (mut labels, mut dists) = assign(x, &centers);
    let mut n_iter = 0;
    for it in 0..max_iter {
        n_iter = it + 1;
        // Update step, with scikit-learn's relocation of empty clusters.
        let mut new = Array2::<f64>::zeros(centers.dim());
        let mut counts = vec![0usize; k];
        for (i, &l) in labels.iter().enumerate() {
            new.row_mut(l).scaled_add(1.0, &x.row(i));
            counts[l] += 1;
        }
        let mut taken = vec![false; x.nrows()];
        for j in 0..k {
            if counts[j] == 0 {
                let far = (0..x.nrows())
                    .filter(|&i| !taken[i])
                    .max_by(|&a, &b| dists[a].total_cmp(&dists[b]))
                    .unwrap_or(0);
                taken[far] = true;
                new.row_mut(j).assign(&x.row(far));
            } else {
                new.row_mut(j).mapv_inplace(|v| v / counts[j] as f64);
            }
        }
        let shift: f64 = (0..k).map(|j| sq_dist(new.row(j), centers.row(j))).sum();
        centers = new;
        let (new_labels, new_dists) = assign(x, &centers);
        let same = new_labels == labels;
        labels = new_labels;
        dists = new_dists;
        if same {
            break;
        }
        if shift <= tol {
            break;
        }
    }
    let inertia = dists.iter().sum();
    KMeans {
        centroids: centers,
        labels,
        inertia,
        n_iter,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::adjusted_rand_index;
    use ndarray::Array2;

    /// Three well-separated 5-D blobs, 20 points each, deterministic.
    fn blobs() -> (Array2<f64>, Vec<usize>) {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let centres = [
            [0.0, 0.0, 0.0, 0.0, 0.0],
            [10.0, 10.0, 0.0, 0.0, 0.0],
            [0.0, 10.0, 10.0, 5.0, -5.0],
        ];
        let mut x = Array2::zeros((60, 5));
        let mut y = vec![];
        for i in 0..60 {
            let c = i % 3;
            for d in 0..5 {
                x[[i, d]] = centres[c][d] + rng.random_range(-1.0..1.0);
            }
            y.push(c);
        }
        (x, y)
    }

    #[test]
    fn separable_blobs_give_ari_one_for_every_seed() {
        let (x, y) = blobs();
        for seed in 0..20 {
            let fit = KMeans::params(3)
                .n_init(1)
                .seed(seed)
                .fit(x.view())
                .unwrap();
            assert_eq!(adjusted_rand_index(&y, &fit.labels), 1.0, "seed {seed}");
        }
    }

    /// Data given by a formula so scikit-learn can see the same points:
    ///
    /// ```python
    /// import numpy as np; from sklearn.cluster import KMeans
    /// i = np.arange(40)
    /// X = np.stack([np.sin(1.3*i)*2 + (i%4)*1.5, np.cos(0.7*i)*2 + (i%3), np.sin(0.31*i*i)], 1)
    /// km = KMeans(4, init="k-means++", n_init=10, max_iter=300, tol=1e-4, random_state=0).fit(X)
    /// print(repr(km.inertia_))
    /// ```
    fn formula_points() -> Array2<f64> {
        Array2::from_shape_fn((40, 3), |(i, d)| {
            let i = i as f64;
            match d {
                0 => (1.3 * i).sin() * 2.0 + (i % 4.0) * 1.5,
                1 => (0.7 * i).cos() * 2.0 + (i % 3.0),
                _ => (0.31 * i * i).sin(),
            }
        })
    }

    /// Lloyd from given centres is deterministic: same labels and inertia as
    /// scikit-learn (whose Elkan run gives the same, see the module doc).
    ///
    /// ```python
    /// km = KMeans(4, init=X[[0,1,2,3]], n_init=1, max_iter=300, tol=1e-4, algorithm="lloyd").fit(X)
    /// print(repr(km.inertia_), list(km.labels_))   # same with algorithm="elkan"
    /// ```
    #[test]
    fn lloyd_from_fixed_centres_matches_scikit_learn() {
        let x = formula_points();
        let init = x.select(Axis(0), &[0, 1, 2, 3]);
        let mean = x.mean_axis(Axis(0)).unwrap();
        let xc = &x - &mean;
        let tol = xc.var_axis(Axis(0), 0.0).mean().unwrap() * 1e-4;
        let fit = lloyd(xc.view(), &init - &mean, 300, tol);
        let want_labels = [
            0, 1, 2, 3, 0, 1, 3, 2, 0, 0, 1, 2, 0, 0, 1, 3, 1, 1, 1, 1, 1, 3, 3, 1, 0, 1, 2, 1, 0,
            1, 3, 3, 0, 0, 1, 2, 0, 0, 1, 3,
        ];
        assert_eq!(fit.labels, want_labels);
        assert!(
            (fit.inertia - 106.49989055708274).abs() < 1e-9,
            "{}",
            fit.inertia
        );
    }

    /// With 100 runs scikit-learn reaches the same optimum from every
    /// `random_state` in 0..5: 90.35839727568208
    /// (`KMeans(4, n_init=100, random_state=rs).fit(X).inertia_`).
    #[test]
    fn many_runs_reach_scikit_learns_optimum() {
        for seed in 0..3 {
            let fit = KMeans::params(4)
                .n_init(100)
                .seed(seed)
                .fit(formula_points().view())
                .unwrap();
            assert!(
                (fit.inertia - 90.35839727568208).abs() < 1e-9,
                "seed {seed}: {}",
                fit.inertia
            );
            let x = formula_points();
            // The inertia is the sum (not the mean) of squared distances.
            let direct: f64 = (0..40)
                .map(|i| sq_dist(x.row(i), fit.centroids.row(fit.labels[i])))
                .sum();
            assert!((direct - fit.inertia).abs() < 1e-9);
        }
    }

    #[test]
    fn bad_parameters_and_data_are_refused() {
        let x = formula_points();
        assert_eq!(
            KMeans::params(0).fit(x.view()).unwrap_err(),
            KMeansError::ZeroClusters
        );
        assert_eq!(
            KMeans::params(2).n_init(0).fit(x.view()).unwrap_err(),
            KMeansError::ZeroRuns
        );
        assert!(matches!(
            KMeans::params(2).tolerance(f64::NAN).fit(x.view()),
            Err(KMeansError::InvalidTolerance(_))
        ));
        assert!(matches!(
            KMeans::params(41).fit(x.view()),
            Err(KMeansError::TooFewSamples { .. })
        ));
        let mut bad = x.clone();
        bad[[5, 1]] = f64::NAN;
        assert_eq!(
            KMeans::params(2).fit(bad.view()).unwrap_err(),
            KMeansError::NonFinite { row: 5 }
        );
    }

    #[test]
    fn same_seed_same_clustering() {
        let x = formula_points();
        let a = KMeans::params(4).seed(3).fit(x.view()).unwrap();
        let b = KMeans::params(4).seed(3).fit(x.view()).unwrap();
        assert_eq!(a.labels, b.labels);
        assert_eq!(a.inertia, b.inertia);
    }
}
