//! Analyses of action vectors (thesis Chapter 3 and §4.3): K-means clustering
//! scored by the adjusted Rand index (Tables 3.5–3.7), mean intra-/inter-class
//! cosine similarity (Table 3.8), and the Pearson correlation of a perceptual
//! reward with the oracle (Eq 4.9).
//!
//! Inputs are `ndarray` matrices, one row per video.

pub mod anova;
pub mod ari;
pub mod kmeans;
pub mod pca;
pub mod similarity;
pub mod stats;

pub use ari::adjusted_rand_index;
pub use kmeans::{KMeans, KMeansError, KMeansParams, KMeansValidParams};
pub use pca::{Keep, Pca};
pub use similarity::class_cosine_similarity;
pub use stats::{
    bootstrap_ci, mean_std, pearson, ranking_accuracy, ranks, spearman, t_interval,
    values_to_separate,
};
