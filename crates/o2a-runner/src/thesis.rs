//! The thesis's own numbers, to print beside ours.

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
