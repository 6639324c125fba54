//! Principal component analysis with scikit-learn's semantics (thesis
//! Figs 3.9–3.12, appendix 6.5 / Table 6.3).
//!
//! Written here, not through linfa-reduction 0.8: linfa's
//! `explained_variance_ratio()` is normalised over the kept components only,
//! and its truncated SVD without BLAS is wrong for many components. Action
//! vectors have far more features than videos (8192 vs ~50), so the
//! decomposition is the eigen-decomposition of the n x n Gram matrix of the
//! centred data (nalgebra's symmetric eigensolver), which gives the same
//! components as an SVD of the data:
//! `Xc Xcᵀ = U S² Uᵀ`, scores `Z = U S`, components `V = Xcᵀ U S⁻¹`.
//! Variances are `S² / (n − 1)` and ratios are over the total variance, as
//! scikit-learn; each component's sign makes its largest-magnitude loading
//! positive (scikit-learn's `svd_flip` on the components).

use nalgebra::DMatrix;
use ndarray::{Array1, Array2, ArrayView2, Axis};

/// A fitted PCA.
#[derive(Debug, Clone, PartialEq)]
pub struct Pca {
    pub mean: Array1<f64>,
    /// `[k, d]`, one unit vector per row.
    pub components: Array2<f64>,
    pub explained_variance: Array1<f64>,
    /// Over the total variance of the data (scikit-learn's definition).
    pub explained_variance_ratio: Array1<f64>,
}

/// How many components to keep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Keep {
    Components(usize),
    /// The fewest components whose ratios sum to at least this (scikit-learn's `0 < n_components < 1`).
    Variance(f64),
}

impl Pca {
    /// Fits on the rows of `x` (`[n, d]`, n ≥ 2).
    pub fn fit(x: ArrayView2<f64>, keep: Keep) -> Pca {
        let (n, d) = x.dim();
        let mean = x.mean_axis(Axis(0)).unwrap_or_else(|| Array1::zeros(d));
        let xc = &x - &mean;
        let g = xc.dot(&xc.t());
        let gm = DMatrix::from_fn(n, n, |i, j| g[[i, j]]);
        let eig = gm.symmetric_eigen();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let denom = (n.max(2) - 1) as f64;
        let vars: Vec<f64> = order
            .iter()
            .map(|&i| eig.eigenvalues[i].max(0.0) / denom)
            .collect();
        let total: f64 = vars.iter().sum();
        let ratios: Vec<f64> = vars
            .iter()
            .map(|v| if total > 0.0 { v / total } else { 0.0 })
            .collect();
        let max_k = n.min(d);
        let k = match keep {
            Keep::Components(k) => k.min(max_k),
            Keep::Variance(f) => {
                let mut acc = 0.0;
                let mut k = 0;
                for r in &ratios {
                    k += 1;
                    acc += r;
                    if acc >= f - 1e-12 {
                        break;
                    }
                }
                k.min(max_k)
            }
        };
        let mut components = Array2::zeros((k, d));
        for (row, &i) in order.iter().take(k).enumerate() {
            let s = (eig.eigenvalues[i].max(0.0)).sqrt();
            if s <= 0.0 {
                continue;
            }
            let u = Array1::from_iter((0..n).map(|r| eig.eigenvectors[(r, i)]));
            let mut v = xc.t().dot(&u) / s;
            let big = v
                .iter()
                .cloned()
                .fold(0.0f64, |m, x| if x.abs() > m.abs() { x } else { m });
            if big < 0.0 {
                v.mapv_inplace(|x| -x);
            }
            components.row_mut(row).assign(&v);
        }
        Pca {
            mean,
            components,
            explained_variance: Array1::from(vars[..k].to_vec()),
            explained_variance_ratio: Array1::from(ratios[..k].to_vec()),
        }
    }

    /// Scores of `x`: `(x − mean) Vᵀ`, `[n, k]`.
    pub fn transform(&self, x: ArrayView2<f64>) -> Array2<f64> {
        (&x - &self.mean).dot(&self.components.t())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Expected values from scikit-learn 1.x:
    /// ```python
    /// import numpy as np; from sklearn.decomposition import PCA
    /// X = np.array([[2.0,0.5,1.0,-1.0],[1.5,-0.5,0.0,2.0],[-1.0,1.0,3.0,0.5],
    ///               [0.0,0.0,-2.0,1.0],[3.0,2.0,1.0,0.0],[-2.0,-1.5,0.5,-0.5]])
    /// p = PCA(n_components=3).fit(X)
    /// p.explained_variance_ratio_, p.explained_variance_, p.transform(X)
    /// PCA(0.7).fit(X).n_components_   # 2
    /// ```
    #[test]
    fn matches_scikit_learn() {
        let x = ndarray::arr2(&[
            [2.0, 0.5, 1.0, -1.0],
            [1.5, -0.5, 0.0, 2.0],
            [-1.0, 1.0, 3.0, 0.5],
            [0.0, 0.0, -2.0, 1.0],
            [3.0, 2.0, 1.0, 0.0],
            [-2.0, -1.5, 0.5, -0.5],
        ]);
        let p = Pca::fit(x.view(), Keep::Components(3));
        let ratio = [0.49378398, 0.34660086, 0.10996484];
        let var = [4.40702198, 3.09341265, 0.98143618];
        for i in 0..3 {
            assert!((p.explained_variance_ratio[i] - ratio[i]).abs() < 1e-7);
            assert!((p.explained_variance[i] - var[i]).abs() < 1e-7);
        }
        let z = p.transform(x.view());
        let want = ndarray::arr2(&[
            [1.43525723, 0.47732068, -1.24847559],
            [0.34427519, -1.41477924, 1.24706599],
            [-0.76718003, 2.67205851, 1.02120405],
            [-0.93143421, -2.4197888, -0.00852952],
            [2.99246132, 0.28090362, -0.15990339],
            [-3.0733795, 0.40428522, -0.85136154],
        ]);
        for ((i, j), w) in want.indexed_iter() {
            assert!(
                (z[[i, j]] - w).abs() < 1e-6,
                "z[{i},{j}] {} vs {w}",
                z[[i, j]]
            );
        }
        assert_eq!(
            Pca::fit(x.view(), Keep::Variance(0.7)).components.nrows(),
            2
        );
    }

    #[test]
    fn wide_data_keeps_at_most_n_minus_1_components() {
        // 4 points in 10 dimensions: rank 3 after centring
        let x = Array2::from_shape_fn((4, 10), |(i, j)| {
            ((i * 7 + j * 3) % 5) as f64 + (i * j) as f64 * 0.1
        });
        let p = Pca::fit(x.view(), Keep::Variance(1.0));
        assert!(p.components.nrows() <= 3);
        let s: f64 = p.explained_variance_ratio.sum();
        assert!((s - 1.0).abs() < 1e-9, "{s}");
    }
}
