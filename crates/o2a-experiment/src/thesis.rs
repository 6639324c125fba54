//! The thesis's own numbers, to print beside ours.

use crate::task::{Shift, Task};

/// Table 3.6 (ARI on LMD, NN:UCF101) and Table 3.7 (concatenations).
pub fn ari_reference(layer: &str, random_weights: bool) -> Option<(&'static str, f64)> {
    if random_weights {
        // Baseline-R is pool5 with random weights (§3.4.2).
        return (layer == "pool5").then_some(("Table 3.6 Baseline-R", 0.07));
    }
    let v = match layer {
        "pool5" => ("Table 3.6", 0.26),
        "fc6" => ("Table 3.6", 0.34),
        "fc7" => ("Table 3.6", 0.19),
        "fc8" => ("Table 3.6", 0.14),
        "pool5+fc6" => ("Table 3.7", 0.26),
        "pool5+fc7" => ("Table 3.7", 0.26),
        "pool5+fc8" => ("Table 3.7", 0.26),
        "fc6+fc7" => ("Table 3.7", 0.29),
        "fc6+fc8" => ("Table 3.7", 0.27),
        "fc7+fc8" => ("Table 3.7", 0.20),
        _ => return None,
    };
    Some(v)
}

/// Table 3.8's class similarity matrices, classes (reach, push, reach-push).
pub fn cosine_reference(layer: &str, random_weights: bool) -> Option<[[f64; 3]; 3]> {
    match (layer, random_weights) {
        ("pool5", true) => Some([
            [0.9873, 0.9870, 0.9870],
            [0.9870, 0.9874, 0.9868],
            [0.9870, 0.9868, 0.9889],
        ]),
        ("pool5", false) => Some([
            [0.7391, 0.7371, 0.6897],
            [0.7371, 0.7547, 0.6852],
            [0.6897, 0.6852, 0.7578],
        ]),
        ("fc6", false) => Some([
            [0.4994, 0.5001, 0.4052],
            [0.5001, 0.5352, 0.4022],
            [0.4052, 0.4022, 0.4978],
        ]),
        _ => None,
    }
}

/// Position of a class in Table 3.8's order.
pub fn lmd_class_index(class: &str) -> Option<usize> {
    match class {
        "reach" => Some(0),
        "push" => Some(1),
        "reach_push" | "reach-push" | "reachpush" => Some(2),
        _ => None,
    }
}

/// Table 4.5: Pearson correlation (mean ± std over the top-2 runs) between
/// the oracle's rewards and O2A's / the baselines', per task and shift
/// (I, V, Obj, Obj+V, BG, M). O2A rows are NN:UCF101 pool5 and fc6; the
/// Kinetics-400 I3D's taps stand where they stood (mixed_5c, the last
/// convolutional block, for pool5; the logits for fc6), so their rows are
/// set beside those numbers.
pub fn pearson_reference(task: Task, shift: Shift, method: &str) -> Option<(f64, f64)> {
    let method = match method {
        "o2a_mixed_5c" => "o2a_pool5",
        "o2a_logits" => "o2a_fc6",
        m => m,
    };
    // Table 4.5's columns: the domain shifts, without the layout ones.
    let shifts = Shift::ALL.iter().filter(|s| !s.is_layout());
    const REACH: [[(f64, f64); 6]; 4] = [
        [
            (0.8567, 0.0079),
            (0.7807, 0.0531),
            (0.8209, 0.0157),
            (0.6448, 0.2146),
            (0.7736, 0.0007),
            (0.9605, 0.0048),
        ],
        [
            (0.8318, 0.0600),
            (0.7911, 0.0588),
            (0.8199, 0.0718),
            (0.8620, 0.0713),
            (0.8108, 0.1126),
            (0.8761, 0.0032),
        ],
        [
            (0.5872, 0.1744),
            (0.4069, 0.2361),
            (0.6112, 0.2612),
            (0.6099, 0.0901),
            (0.5289, 0.0189),
            (0.0487, 0.0448),
        ],
        [
            (0.7387, 0.0681),
            (-0.8106, 0.0086),
            (0.7115, 0.1272),
            (-0.8189, 0.0501),
            (-0.5738, 0.0337),
            (0.1256, 0.0629),
        ],
    ];
    const PUSH: [[(f64, f64); 6]; 4] = [
        [
            (0.9345, 0.0034),
            (0.9413, 0.0362),
            (0.6943, 0.1419),
            (0.8650, 0.0847),
            (0.8552, 0.0677),
            (0.6594, 0.1834),
        ],
        [
            (0.8037, 0.1125),
            (0.8826, 0.0239),
            (0.6898, 0.1927),
            (0.8179, 0.0702),
            (0.9147, 0.0099),
            (0.8489, 0.0987),
        ],
        [
            (0.9372, 0.0270),
            (0.8908, 0.0615),
            (0.5817, 0.3124),
            (0.7488, 0.0631),
            (0.8978, 0.0704),
            (0.5797, 0.1141),
        ],
        [
            (0.0173, 0.4550),
            (-0.1346, 0.3410),
            (0.5900, 0.1625),
            (-0.4352, 0.1292),
            (-0.5386, 0.1243),
            (0.3700, 0.5195),
        ],
    ];
    let col = shifts.clone().position(|s| *s == shift)?;
    let row = ["o2a_pool5", "o2a_fc6", "baseline_1", "baseline_2"]
        .iter()
        .position(|m| *m == method)?;
    match task {
        Task::Reach => Some(REACH[row][col]),
        Task::Push => Some(PUSH[row][col]),
        Task::ReachPush => None,
    }
}

/// Table 6.3: ARI on LMD after PCA keeping at least 70% of the variance.
pub fn pca_ari_reference(layer: &str, random_weights: bool) -> Option<f64> {
    match (layer, random_weights) {
        ("pool5", true) => Some(0.01),
        ("pool5", false) => Some(0.35),
        ("fc6", false) => Some(0.33),
        ("fc7", false) => Some(0.29),
        ("fc8", false) => Some(0.18),
        _ => None,
    }
}

/// Table 3.9: test accuracy on UCF101 and LMD ARI of pool5 and fc6 along
/// pre-training (48 to 96 hours).
pub const TABLE_3_9: [(&str, f64, f64, f64); 5] = [
    ("48 h", 0.6072, 0.26, 0.34),
    ("60 h", 0.7023, 0.33, 0.23),
    ("72 h", 0.7705, 0.33, 0.33),
    ("84 h", 0.7952, 0.34, 0.36),
    ("96 h", 0.8062, 0.34, 0.35),
];
