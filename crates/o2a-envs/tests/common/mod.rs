//! Helpers shared by the worlds' tests.

/// The controls of the MuJoCo-Python reference trajectories:
/// u_i(t) = 3 sin(0.07 t + 1.3 i).
pub fn controls(t: usize, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 3.0 * (0.07 * t as f64 + 1.3 * i as f64).sin())
        .collect()
}
