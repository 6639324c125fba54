//! Rewards, one trait for every learner.
//!
//! - O2A (Eq 4.1): r = −‖x_D − x_R‖₂ between the demonstration's and the
//!   trial's action vectors (C3D taps such as pool5, fc6 or pool5+fc6).
//! - Baseline-R: the same with the C3D's seeded random weights.
//! - Baseline-1 / Baseline-2 (§4.3.3): the same distance between frame-wise
//!   features averaged over the clip (VGG16 conv features; HOG).
//! - The oracle: the task completion of Table 4.1, from the physics.
//!
//! Sparse (the thesis): one reward at the end of the episode from the whole
//! episode's clip. Dense (§5.2, an option): at every step from the last N_f
//! frames.

use candle_core::Device;
use image::RgbImage;
use o2a_data::Clip;
use o2a_model::frames::{FrameNet, HogConfig};
use o2a_model::{ActionNet, Preprocess, Tap, clip_to_tensor};

use crate::LearnError;

/// Turns a clip's frames into a fixed-length vector.
pub trait ClipEncoder {
    /// N_f, the frames the encoder samples from a clip.
    fn frames(&self) -> usize;
    fn encode(&self, frames: &[RgbImage]) -> Result<Vec<f32>, LearnError>;
}

/// Action vectors of a 3D CNN, C3D or I3D (O2A, Baseline-R).
pub struct ActionNetEncoder {
    pub model: ActionNet,
    pub taps: Vec<Tap>,
    pub preprocess: Preprocess,
    pub device: Device,
}

impl ClipEncoder for ActionNetEncoder {
    fn frames(&self) -> usize {
        self.preprocess.frames
    }

    fn encode(&self, frames: &[RgbImage]) -> Result<Vec<f32>, LearnError> {
        let clip = Clip {
            frames: frames.to_vec(),
            source: "trial".into(),
        };
        let x = clip_to_tensor(&clip, &self.preprocess, &self.device)?.unsqueeze(0)?;
        Ok(self
            .model
            .action_vector(&x, &self.taps)?
            .squeeze(0)?
            .to_vec1()?)
    }
}

impl ClipEncoder for FrameNet {
    fn frames(&self) -> usize {
        FrameNet::frames(self)
    }

    fn encode(&self, frames: &[RgbImage]) -> Result<Vec<f32>, LearnError> {
        Ok(self.clip_vector(frames)?)
    }
}

impl ClipEncoder for HogConfig {
    fn frames(&self) -> usize {
        self.frames
    }

    fn encode(&self, frames: &[RgbImage]) -> Result<Vec<f32>, LearnError> {
        Ok(self.clip_vector(frames)?)
    }
}

impl ClipEncoder for o2a_model::onnx::OnnxNet {
    fn frames(&self) -> usize {
        o2a_model::onnx::OnnxNet::frames(self)
    }

    fn encode(&self, frames: &[RgbImage]) -> Result<Vec<f32>, LearnError> {
        Ok(self.clip_vector(frames)?)
    }
}

/// What a reward sees of an episode (or, dense, of its last steps).
pub struct Trial<'a> {
    /// The rendered frames (empty for rewards that need none).
    pub frames: &'a [RgbImage],
    /// Task completion so far (Table 4.1).
    pub completion: f64,
}

/// A reward for a trial; higher is better.
pub trait Reward {
    fn name(&self) -> &str;
    /// Whether the trial's frames must be rendered.
    fn needs_frames(&self) -> bool;
    /// N_f the reward samples (frames the runner must render for a sparse reward).
    fn frames(&self) -> usize;
    /// The reward as defined (Eq 4.1 for perceptual rewards; completion for the oracle).
    fn score(&self, trial: &Trial) -> Result<f64, LearnError>;
    /// Factor the learner multiplies the reward by (a positive constant per
    /// demonstration: 1/‖x_D‖ for perceptual rewards, so that rewards of
    /// different extractors have comparable scales; it changes neither the
    /// ordering of trials nor correlations).
    fn learning_scale(&self) -> f64 {
        1.0
    }
}

/// r = −‖x_D − x_R‖₂ (Eq 4.1) under some encoder.
pub struct PerceptualReward {
    pub name: String,
    pub encoder: Box<dyn ClipEncoder>,
    pub demo: Vec<f32>,
    demo_norm: f64,
}

impl PerceptualReward {
    /// Encodes the demonstration once.
    pub fn new(
        name: impl Into<String>,
        encoder: Box<dyn ClipEncoder>,
        demo_frames: &[RgbImage],
    ) -> Result<Self, LearnError> {
        let demo = encoder.encode(demo_frames)?;
        if let Some(i) = demo.iter().position(|v| !v.is_finite()) {
            return Err(LearnError::NonFinite {
                what: "demonstration vector",
                index: i,
            });
        }
        let demo_norm = l2(&demo, None);
        Ok(PerceptualReward {
            name: name.into(),
            encoder,
            demo,
            demo_norm,
        })
    }
}

impl PerceptualReward {
    /// The reward of a trial's frames, −‖x_D − x_R‖₂ (Eq 4.1), and the
    /// trial's action vector x_R.
    pub fn score_frames(&self, frames: &[RgbImage]) -> Result<(f64, Vec<f32>), LearnError> {
        if frames.is_empty() {
            return Err(LearnError::Input {
                path: self.name.clone().into(),
                message: "a perceptual reward needs the trial's frames".into(),
            });
        }
        let x = self.encoder.encode(frames)?;
        if x.len() != self.demo.len() {
            return Err(LearnError::Shape {
                what: "trial action vector",
                want: self.demo.len(),
                got: x.len(),
            });
        }
        Ok((-l2(&self.demo, Some(&x)), x))
    }
}

/// ‖a − b‖₂ (or ‖a‖₂).
pub fn l2(a: &[f32], b: Option<&[f32]>) -> f64 {
    match b {
        Some(b) => a
            .iter()
            .zip(b)
            .map(|(x, y)| ((x - y) as f64).powi(2))
            .sum::<f64>()
            .sqrt(),
        None => a.iter().map(|x| (*x as f64).powi(2)).sum::<f64>().sqrt(),
    }
}

impl Reward for PerceptualReward {
    fn name(&self) -> &str {
        &self.name
    }
    fn needs_frames(&self) -> bool {
        true
    }
    fn frames(&self) -> usize {
        self.encoder.frames()
    }
    fn score(&self, trial: &Trial) -> Result<f64, LearnError> {
        Ok(self.score_frames(trial.frames)?.0)
    }
    fn learning_scale(&self) -> f64 {
        if self.demo_norm > 0.0 {
            1.0 / self.demo_norm
        } else {
            1.0
        }
    }
}

/// The oracle: the task completion measure of Table 4.1 as the reward.
pub struct OracleReward;

impl Reward for OracleReward {
    fn name(&self) -> &str {
        "oracle"
    }
    fn needs_frames(&self) -> bool {
        false
    }
    fn frames(&self) -> usize {
        0
    }
    fn score(&self, trial: &Trial) -> Result<f64, LearnError> {
        Ok(trial.completion)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Mean;
    impl ClipEncoder for Mean {
        fn frames(&self) -> usize {
            2
        }
        fn encode(&self, frames: &[RgbImage]) -> Result<Vec<f32>, LearnError> {
            Ok(vec![
                frames
                    .iter()
                    .map(|f| f.get_pixel(0, 0)[0] as f32)
                    .sum::<f32>()
                    / frames.len() as f32,
                1.0,
            ])
        }
    }

    fn px(v: u8) -> RgbImage {
        RgbImage::from_pixel(2, 2, image::Rgb([v, 0, 0]))
    }

    #[test]
    fn perceptual_reward_is_negative_distance() {
        let r = PerceptualReward::new("m", Box::new(Mean), &[px(10), px(20)]).unwrap();
        // demo vector (15, 1); trial (3, 1): r = -12
        let s = r
            .score(&Trial {
                frames: &[px(2), px(4)],
                completion: 0.0,
            })
            .unwrap();
        assert!((s + 12.0).abs() < 1e-9);
        assert_eq!(
            r.score(&Trial {
                frames: &[px(10), px(20)],
                completion: 0.0
            })
            .unwrap(),
            0.0
        );
        assert!((r.learning_scale() - 1.0 / (226f64).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn oracle_is_completion() {
        let s = OracleReward
            .score(&Trial {
                frames: &[],
                completion: 0.37,
            })
            .unwrap();
        assert_eq!(s, 0.37);
    }
}
