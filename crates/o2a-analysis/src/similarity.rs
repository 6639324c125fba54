//! Class similarity scores (thesis §3.4.3, Eq 3.4, Table 3.8): the mean
//! cosine similarity between pairs of action vectors from the same class
//! (diagonal; pairs of distinct vectors) and from different classes.

use ndarray::{Array2, ArrayView2, Axis};

/// `m[a][b]` = mean cosine similarity between vectors of class `a` and of
/// class `b`; within a class, a vector is not paired with itself.
/// Classes are `0..n_classes`; a class with fewer than two members has NaN on
/// its diagonal. Zero vectors have no direction: their pairs are skipped.
pub fn class_cosine_similarity(
    x: ArrayView2<'_, f64>,
    labels: &[usize],
    n_classes: usize,
) -> Array2<f64> {
    let norms: Vec<f64> = x.axis_iter(Axis(0)).map(|r| r.dot(&r).sqrt()).collect();
    let mut sum = Array2::<f64>::zeros((n_classes, n_classes));
    let mut cnt = Array2::<f64>::zeros((n_classes, n_classes));
    for i in 0..x.nrows() {
        for j in (i + 1)..x.nrows() {
            if norms[i] == 0.0 || norms[j] == 0.0 {
                continue;
            }
            let c = x.row(i).dot(&x.row(j)) / (norms[i] * norms[j]);
            let (a, b) = (labels[i], labels[j]);
            sum[[a, b]] += c;
            cnt[[a, b]] += 1.0;
            if a != b {
                sum[[b, a]] += c;
                cnt[[b, a]] += 1.0;
            }
        }
    }
    ndarray::Zip::from(&mut sum).and(&cnt).for_each(|s, &c| {
        *s = if c > 0.0 { *s / c } else { f64::NAN };
    });
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    #[test]
    fn hand_worked_matrix() {
        // class 0: (1,0), (1,1); class 1: (0,1)
        // intra 0: cos((1,0),(1,1)) = 1/sqrt2
        // inter:   cos((1,0),(0,1)) = 0, cos((1,1),(0,1)) = 1/sqrt2 -> mean 1/(2 sqrt2)
        let x = array![[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let m = class_cosine_similarity(x.view(), &[0, 0, 1], 2);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((m[[0, 0]] - s).abs() < 1e-12);
        assert!((m[[0, 1]] - s / 2.0).abs() < 1e-12);
        assert_eq!(m[[0, 1]], m[[1, 0]]);
        assert!(
            m[[1, 1]].is_nan(),
            "a singleton class has no intra-class pair"
        );
    }

    #[test]
    fn scale_invariant_and_opposite_vectors() {
        let x = array![[2.0, 0.0], [-5.0, 0.0], [0.0, 3.0], [0.0, 0.5]];
        let m = class_cosine_similarity(x.view(), &[0, 0, 1, 1], 2);
        assert!((m[[0, 0]] + 1.0).abs() < 1e-12);
        assert!((m[[1, 1]] - 1.0).abs() < 1e-12);
        assert!(m[[0, 1]].abs() < 1e-12);
    }
}
