//! The server of §4.4.2: it holds the pre-trained extractor and the
//! demonstration, takes a trial's frames and answers *Action_completed*
//! with the *Reward*. axum on tokio serves HTTP; the extractor runs on one
//! thread of its own (it is not `Send` on every backend, and it already
//! uses every core), fed through a channel, so the async workers only
//! parse, decode and queue.
//!
//! Security: every call but `/health` needs `Authorization: Bearer
//! <token>`, compared in constant time (sha256 of both sides, then
//! `subtle`); bodies and frame counts are bounded ([`Limits`]); a bad frame
//! or an upload cut short is refused before anything changes; the server
//! writes only inside its state folder (one JSON-lines log per run, and
//! uploaded videos while they are decoded); it binds beyond loopback only
//! when told to.

use std::collections::{BTreeMap, HashMap};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, AtomicUsize};
use std::sync::{Arc, Mutex, mpsc};
use std::time::{Duration, Instant};

use image::RgbImage;
use o2a_learners::reward::{PerceptualReward, l2};
use sha2::{Digest, Sha256};

mod api;
mod upload;

use crate::ServeError;
use crate::protocol::*;

/// Bounds on what clients may send.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Bytes of one image upload.
    pub frame_bytes: usize,
    /// Bytes of one video upload.
    pub video_bytes: usize,
    /// Bytes of a JSON body.
    pub json_bytes: usize,
    /// Frames one trial may hold.
    pub frames_per_trial: usize,
    /// Largest width or height of a frame.
    pub side: u32,
    /// Decoded frame bytes the server buffers over all open trials.
    pub buffered_bytes: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            frame_bytes: 16 << 20,
            video_bytes: 256 << 20,
            json_bytes: 64 << 10,
            frames_per_trial: 1024,
            side: 4096,
            buffered_bytes: 2 << 30,
        }
    }
}

/// How to serve.
#[derive(Debug, Clone)]
pub struct ServeConfig {
    pub listen: SocketAddr,
    /// Bind to an address other than loopback (off unless asked for).
    pub allow_remote: bool,
    pub token: String,
    /// The only folder the server writes in.
    pub state_dir: PathBuf,
    pub limits: Limits,
}

/// A loaded reward: the method's encoder against the demonstration, and
/// what *Ready* says of it.
pub struct Loaded {
    pub reward: PerceptualReward,
    pub ready: Ready,
}

/// Builds the reward on the extractor's thread.
pub type Loader = Box<dyn FnOnce() -> Result<Loaded, ServeError> + Send>;

/// A random bearer token: 32 bytes from the thread RNG (ChaCha seeded by
/// the OS), in hex.
pub fn generate_token() -> String {
    use rand::Rng;
    let bytes: [u8; 32] = rand::rng().random();
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The shortest token accepted.
pub const MIN_TOKEN_LEN: usize = 16;

/// Reads a token file (its first line, trimmed).
pub fn read_token(path: &Path) -> Result<String, ServeError> {
    let text = std::fs::read_to_string(path).map_err(|e| ServeError::Token {
        path: path.to_path_buf(),
        message: format!("cannot read it ({e})"),
    })?;
    let token = text.lines().next().unwrap_or("").trim().to_string();
    if token.len() < MIN_TOKEN_LEN || !token.chars().all(|c| c.is_ascii_graphic()) {
        return Err(ServeError::Token {
            path: path.to_path_buf(),
            message: format!(
                "its first line must be a token of at least {MIN_TOKEN_LEN} printable characters without spaces (write one with `openssl rand -hex 32`)"
            ),
        });
    }
    Ok(token)
}

struct Job {
    frames: Vec<RgbImage>,
    reply: tokio::sync::oneshot::Sender<Result<(f64, f64, f64), String>>,
}

enum TrialState {
    Open {
        frames: Vec<RgbImage>,
        bytes: usize,
    },
    Scoring {
        frames: usize,
    },
    Done(RewardMessage),
    /// The extractor failed on it; the message says why.
    Failed {
        frames: usize,
        message: String,
    },
}

struct RunEntry {
    label: Option<String>,
    next_trial: u64,
    trials: BTreeMap<u64, TrialState>,
}

#[derive(Default)]
struct Metrics {
    by_status: Mutex<BTreeMap<u16, u64>>,
    rewards: AtomicU64,
    reward_micros: AtomicU64,
    frames: AtomicU64,
    upload_bytes: AtomicU64,
    runs: AtomicU64,
}

struct Shared {
    token_digest: [u8; 32],
    limits: Limits,
    state_dir: PathBuf,
    ready: Mutex<Result<Option<Ready>, String>>,
    jobs: Mutex<Option<mpsc::Sender<Job>>>,
    runs: Mutex<HashMap<u64, RunEntry>>,
    next_run: AtomicU64,
    buffered: AtomicUsize,
    uploads: AtomicU64,
    metrics: Metrics,
}

/// A running server.
pub struct Server {
    addr: SocketAddr,
    shared: Arc<Shared>,
    shutdown: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<Result<(), ServeError>>>,
}

impl Server {
    /// Binds `config.listen` (port 0 picks one), starts loading the reward
    /// with `loader` on its own thread and serves at once: `/v1/ready`
    /// answers 503 until the extractor is loaded. `ctrl_c`: stop on SIGINT.
    pub fn start(config: ServeConfig, loader: Loader, ctrl_c: bool) -> Result<Server, ServeError> {
        if !config.listen.ip().is_loopback() && !config.allow_remote {
            return Err(ServeError::NotLoopback {
                addr: config.listen,
            });
        }
        if config.token.len() < MIN_TOKEN_LEN {
            return Err(ServeError::Config(format!(
                "the token must have at least {MIN_TOKEN_LEN} characters"
            )));
        }
        let state_io = |e: std::io::Error| ServeError::Io {
            path: config.state_dir.clone(),
            source: e,
        };
        std::fs::create_dir_all(config.state_dir.join("runs")).map_err(state_io)?;
        // videos of an earlier process that stopped mid-decode
        let uploads = config.state_dir.join("uploads");
        let _ = std::fs::remove_dir_all(&uploads);
        std::fs::create_dir_all(&uploads).map_err(state_io)?;
        let listener = std::net::TcpListener::bind(config.listen).map_err(|e| ServeError::Io {
            path: PathBuf::from(config.listen.to_string()),
            source: e,
        })?;
        listener.set_nonblocking(true).map_err(state_io)?;
        let addr = listener.local_addr().map_err(state_io)?;

        let shared = Arc::new(Shared {
            token_digest: Sha256::digest(config.token.as_bytes()).into(),
            limits: config.limits,
            state_dir: config.state_dir.clone(),
            ready: Mutex::new(Ok(None)),
            jobs: Mutex::new(None),
            runs: Mutex::new(HashMap::new()),
            next_run: AtomicU64::new(1),
            buffered: AtomicUsize::new(0),
            uploads: AtomicU64::new(0),
            metrics: Metrics::default(),
        });
        spawn_extractor(shared.clone(), loader);

        let (tx, rx) = tokio::sync::oneshot::channel::<()>();
        let app = api::router(shared.clone());
        let thread = std::thread::Builder::new()
            .name("o2a-serve".into())
            .spawn(move || -> Result<(), ServeError> {
                let rt = tokio::runtime::Builder::new_multi_thread()
                    .worker_threads(2)
                    .enable_all()
                    .build()
                    .map_err(|e| ServeError::Config(format!("tokio runtime: {e}")))?;
                rt.block_on(async move {
                    let listener = tokio::net::TcpListener::from_std(listener)
                        .map_err(|e| ServeError::Config(format!("listener: {e}")))?;
                    let stop = async move {
                        if ctrl_c {
                            tokio::select! {
                                _ = rx => {}
                                _ = tokio::signal::ctrl_c() => {
                                    tracing::info!("interrupted; stopping");
                                }
                            }
                        } else {
                            let _ = rx.await;
                        }
                    };
                    axum::serve(listener, app)
                        .with_graceful_shutdown(stop)
                        .await
                        .map_err(|e| ServeError::Config(format!("serving: {e}")))
                })
            })
            .map_err(|e| ServeError::Config(format!("cannot start the server thread: {e}")))?;
        Ok(Server {
            addr,
            shared,
            shutdown: Some(tx),
            thread: Some(thread),
        })
    }

    /// The address it listens on.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// `http://<addr>`.
    pub fn url(&self) -> String {
        format!("http://{}", self.addr)
    }

    /// Waits until the extractor is loaded (*Ready*), or its loading failed.
    pub fn wait_ready(&self, timeout: Duration) -> Result<Ready, ServeError> {
        let start = Instant::now();
        loop {
            match &*self.shared.ready.lock().expect("ready lock") {
                Ok(Some(r)) => return Ok(r.clone()),
                Err(e) => return Err(ServeError::Extractor(e.clone())),
                Ok(None) => {}
            }
            if start.elapsed() > timeout {
                return Err(ServeError::Config(format!(
                    "the extractor did not load within {} s",
                    timeout.as_secs()
                )));
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Blocks until the server stops (SIGINT when started with `ctrl_c`).
    pub fn wait(mut self) -> Result<(), ServeError> {
        self.join()
    }

    /// Stops serving (open connections finish first) and waits.
    pub fn shutdown(mut self) -> Result<(), ServeError> {
        if let Some(tx) = self.shutdown.take() {
            let _ = tx.send(());
        }
        self.join()
    }

    fn join(&mut self) -> Result<(), ServeError> {
        let r = match self.thread.take() {
            Some(t) => t
                .join()
                .unwrap_or_else(|_| Err(ServeError::Config("the server thread panicked".into()))),
            None => Ok(()),
        };
        // ends the extractor thread
        self.shared.jobs.lock().expect("jobs lock").take();
        r
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        if let Some(tx) = self.shutdown.take() {
            let _ = tx.send(());
        }
        let _ = self.join();
    }
}

/// The extractor's thread: loads, says *Ready*, then scores jobs in order.
fn spawn_extractor(shared: Arc<Shared>, loader: Loader) {
    let (tx, rx) = mpsc::channel::<Job>();
    *shared.jobs.lock().expect("jobs lock") = Some(tx);
    let spawned = std::thread::Builder::new()
        .name("o2a-extractor".into())
        .spawn(move || {
            let loaded = match loader() {
                Ok(l) => l,
                Err(e) => {
                    tracing::error!(error = %e, "the extractor failed to load");
                    *shared.ready.lock().expect("ready lock") = Err(e.to_string());
                    return;
                }
            };
            tracing::info!(method = %loaded.ready.method, "extractor loaded (Ready)");
            *shared.ready.lock().expect("ready lock") = Ok(Some(loaded.ready.clone()));
            drop(shared);
            while let Ok(job) = rx.recv() {
                let t = Instant::now();
                // a panic inside the network fails this trial, not the server
                let scored = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    loaded.reward.score_frames(&job.frames)
                }));
                let out = match scored {
                    Ok(r) => r
                        .map(|(r, x)| (r, l2(&x, None), t.elapsed().as_secs_f64()))
                        .map_err(|e| e.to_string()),
                    Err(_) => Err("the extractor panicked on these frames".to_string()),
                };
                let _ = job.reply.send(out);
            }
        });
    if let Err(e) = spawned {
        tracing::error!(error = %e, "cannot start the extractor thread");
    }
}
