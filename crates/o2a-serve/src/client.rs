//! The execution side of §4.4.2: a blocking HTTP client of the reward
//! server ([`Client`]), a [`Reward`] whose score is the server's answer
//! ([`RemoteReward`]), and the reward source an STO run takes from it
//! ([`RemoteRewards`]), so `o2a execute` runs the very STO loop of `o2a
//! run` with only the reward computed elsewhere. ureq (blocking) fits the
//! STO loop, which waits for each reward anyway.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use image::RgbImage;
use o2a_experiment::{SimMethod, StoSpec};
use o2a_learners::LearnError;
use o2a_learners::reward::{OracleReward, Reward, Trial};
use o2a_runner::RunError;
use o2a_runner::sto::{Checksums, RewardSource};
use serde::de::DeserializeOwned;

use crate::ServeError;
use crate::protocol::*;

/// A client of one server.
pub struct Client {
    base: String,
    token: String,
    agent: ureq::Agent,
}

impl Client {
    /// `base`: `http://host:port`.
    pub fn new(base: &str, token: &str) -> Client {
        let agent: ureq::Agent = ureq::Agent::config_builder()
            .http_status_as_error(false)
            .timeout_global(Some(Duration::from_secs(600)))
            .build()
            .into();
        Client {
            base: base.trim_end_matches('/').to_string(),
            token: token.to_string(),
            agent,
        }
    }

    pub fn base(&self) -> &str {
        &self.base
    }

    fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }

    fn answer<T: DeserializeOwned>(
        &self,
        url: &str,
        r: Result<ureq::http::Response<ureq::Body>, ureq::Error>,
    ) -> Result<T, ServeError> {
        let mut resp = r.map_err(|e| ServeError::Http {
            url: url.to_string(),
            message: e.to_string(),
        })?;
        let status = resp.status().as_u16();
        let text = resp
            .body_mut()
            .with_config()
            .limit(16 << 20)
            .read_to_string()
            .map_err(|e| ServeError::Http {
                url: url.to_string(),
                message: format!("reading the answer: {e}"),
            })?;
        if !(200..300).contains(&status) {
            let (code, message) = match serde_json::from_str::<ErrorBody>(&text) {
                Ok(b) => (b.error, b.message),
                Err(_) => ("http".into(), text),
            };
            return Err(ServeError::Remote {
                url: url.to_string(),
                status,
                code,
                message,
            });
        }
        serde_json::from_str(&text).map_err(|e| ServeError::Http {
            url: url.to_string(),
            message: format!("the answer is not what schema {SCHEMA} says ({e}): {text}"),
        })
    }

    fn get<T: DeserializeOwned>(&self, path: &str) -> Result<T, ServeError> {
        let url = self.url(path);
        let r = self
            .agent
            .get(&url)
            .header("Authorization", &format!("Bearer {}", self.token))
            .call();
        self.answer(&url, r)
    }

    fn post<T: DeserializeOwned>(
        &self,
        path: &str,
        content_type: &str,
        body: &[u8],
    ) -> Result<T, ServeError> {
        let url = self.url(path);
        let r = self
            .agent
            .post(&url)
            .header("Authorization", &format!("Bearer {}", self.token))
            .header("Content-Type", content_type)
            .send(body);
        self.answer(&url, r)
    }

    pub fn health(&self) -> Result<Health, ServeError> {
        self.get("/health")
    }

    /// *Ready*.
    pub fn ready(&self) -> Result<Ready, ServeError> {
        self.get("/v1/ready")
    }

    /// Asks for *Ready* until the extractor is loaded (503 meanwhile).
    pub fn wait_ready(&self, timeout: Duration) -> Result<Ready, ServeError> {
        let start = Instant::now();
        loop {
            match self.ready() {
                Err(ServeError::Remote { status: 503, .. }) if start.elapsed() < timeout => {
                    std::thread::sleep(Duration::from_millis(200));
                }
                other => return other,
            }
        }
    }

    pub fn new_run(&self, label: Option<&str>) -> Result<u64, ServeError> {
        let body = serde_json::to_vec(&NewRun {
            schema: SCHEMA,
            label: label.map(str::to_string),
        })
        .expect("serialise");
        let r: RunCreated = self.post("/v1/runs", "application/json", &body)?;
        Ok(r.run)
    }

    pub fn new_trial(&self, run: u64) -> Result<u64, ServeError> {
        let r: TrialCreated = self.post(
            &format!("/v1/runs/{run}/trials"),
            "application/json",
            format!("{{\"schema\":{SCHEMA}}}").as_bytes(),
        )?;
        Ok(r.trial)
    }

    /// *Image*: one encoded frame (`image/png`, `image/jpeg`) or a video
    /// file (`video/mp4`, ...).
    pub fn send(
        &self,
        run: u64,
        trial: u64,
        content_type: &str,
        bytes: &[u8],
    ) -> Result<FramesAccepted, ServeError> {
        self.post(
            &format!("/v1/runs/{run}/trials/{trial}/frames"),
            content_type,
            bytes,
        )
    }

    /// *Action_completed*, answered with the *Reward*.
    pub fn complete(&self, run: u64, trial: u64) -> Result<RewardMessage, ServeError> {
        self.post(
            &format!("/v1/runs/{run}/trials/{trial}/completed"),
            "application/json",
            b"{}",
        )
    }

    /// One whole trial: a new trial, its frames as PNG (lossless, so the
    /// server sees exactly these pixels), *Action_completed*.
    pub fn reward_of(&self, run: u64, frames: &[RgbImage]) -> Result<RewardMessage, ServeError> {
        let trial = self.new_trial(run)?;
        for f in frames {
            let mut png = Vec::new();
            f.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
                .map_err(|e| ServeError::Config(format!("encoding a frame as PNG: {e}")))?;
            self.send(run, trial, "image/png", &png)?;
        }
        self.complete(run, trial)
    }

    pub fn delete_run(&self, run: u64) -> Result<(), ServeError> {
        let url = self.url(&format!("/v1/runs/{run}"));
        let r = self
            .agent
            .delete(&url)
            .header("Authorization", &format!("Bearer {}", self.token))
            .call()
            .map_err(|e| ServeError::Http {
                url: url.clone(),
                message: e.to_string(),
            })?;
        if r.status().as_u16() == 204 {
            Ok(())
        } else {
            self.answer::<serde_json::Value>(&url, Ok(r)).map(|_| ())
        }
    }
}

/// The server's reward for one learning run, which is one run on the server.
pub struct RemoteReward<'a> {
    client: &'a Client,
    ready: &'a Ready,
    label: String,
    run: Mutex<u64>,
}

impl<'a> RemoteReward<'a> {
    pub fn new(client: &'a Client, ready: &'a Ready, label: String) -> Result<Self, ServeError> {
        let run = client.new_run(Some(&label))?;
        Ok(RemoteReward {
            client,
            ready,
            label,
            run: Mutex::new(run),
        })
    }
}

impl Drop for RemoteReward<'_> {
    fn drop(&mut self) {
        let run = *self.run.lock().expect("run lock");
        if let Err(e) = self.client.delete_run(run) {
            tracing::debug!(run, error = %e, "could not delete the server's run");
        }
    }
}

fn learn_error(client: &Client, e: ServeError) -> LearnError {
    LearnError::Input {
        path: client.base().into(),
        message: e.to_string(),
    }
}

impl Reward for RemoteReward<'_> {
    fn name(&self) -> &str {
        &self.ready.method
    }
    fn needs_frames(&self) -> bool {
        true
    }
    fn frames(&self) -> usize {
        self.ready.frames
    }
    fn score(&self, trial: &Trial) -> Result<f64, LearnError> {
        if trial.frames.is_empty() {
            return Err(LearnError::Input {
                path: self.client.base().into(),
                message: "a remote reward needs the trial's frames".into(),
            });
        }
        let mut run = self.run.lock().expect("run lock");
        match self.client.reward_of(*run, trial.frames) {
            Ok(m) => Ok(m.reward),
            // the server restarted and forgot the run: a new one, once
            Err(ServeError::Remote { status: 404, .. }) => {
                tracing::warn!(run = *run, "the server forgot the run; creating a new one");
                *run = self
                    .client
                    .new_run(Some(&self.label))
                    .map_err(|e| learn_error(self.client, e))?;
                self.client
                    .reward_of(*run, trial.frames)
                    .map(|m| m.reward)
                    .map_err(|e| learn_error(self.client, e))
            }
            Err(e) => Err(learn_error(self.client, e)),
        }
    }
    fn learning_scale(&self) -> f64 {
        let n = self.ready.demonstration.norm;
        if n > 0.0 { 1.0 / n } else { 1.0 }
    }
}

/// An STO run's rewards from a server: the served method's from it, the
/// oracle's from the physics here.
pub struct RemoteRewards {
    pub client: Client,
    pub ready: Ready,
    /// Labels the server's runs (`<experiment>/<method>/run<r>`).
    pub experiment: String,
}

impl RewardSource for RemoteRewards {
    fn demonstration(&self) -> Option<(&o2a_data::Clip, Option<f64>)> {
        None
    }

    fn describe(&self, _s: &StoSpec) -> String {
        let d = &self.ready.demonstration;
        format!(
            "Demonstration: held by the reward server {} ({}, {} frames, sha256 {}); rewards of {} from it over HTTP (§4.4.2).\n",
            self.client.base(),
            d.source,
            d.frames,
            &d.sha256[..d.sha256.len().min(12)],
            self.ready.method
        )
    }

    fn inputs(&self) -> Result<(Checksums, Checksums), RunError> {
        let d = &self.ready.demonstration;
        let demo = [(format!("reward server: {}", d.source), d.sha256.clone())].into();
        let weights = self
            .ready
            .weights
            .iter()
            .map(|(k, v)| (format!("reward server: {k}"), v.clone()))
            .chain([(
                "reward server: method".to_string(),
                self.ready.method.clone(),
            )])
            .collect();
        Ok((demo, weights))
    }

    fn reward(&self, method: &SimMethod, run: usize) -> Result<Box<dyn Reward + '_>, RunError> {
        let name = method.name();
        if *method == SimMethod::Oracle {
            return Ok(Box::new(OracleReward));
        }
        if name != self.ready.method {
            return Err(RunError::Input {
                path: self.client.base().into(),
                message: format!(
                    "the server serves {}, not {name}: run {name} locally with `o2a run`, or serve it",
                    self.ready.method
                ),
            });
        }
        let label = format!("{}/{name}/run{run}", self.experiment);
        let r =
            RemoteReward::new(&self.client, &self.ready, label).map_err(|e| RunError::Input {
                path: self.client.base().into(),
                message: e.to_string(),
            })?;
        Ok(Box::new(r))
    }
}
