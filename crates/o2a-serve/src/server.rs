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
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::{Duration, Instant};

use axum::Router;
use axum::body::{Body, Bytes};
use axum::extract::{Path as UrlPath, Request, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use image::RgbImage;
use o2a_learners::reward::{PerceptualReward, l2};
use sha2::{Digest, Sha256};
use subtle::ConstantTimeEq;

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

/// A failed call: status, code, message.
struct ApiError(StatusCode, &'static str, String);

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = ErrorBody {
            schema: SCHEMA,
            error: self.1.into(),
            message: self.2,
        };
        (self.0, axum::Json(body)).into_response()
    }
}

type ApiResult<T> = Result<axum::Json<T>, ApiError>;

fn not_found(what: String) -> ApiError {
    ApiError(StatusCode::NOT_FOUND, "not_found", what)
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
        let app = router(shared.clone());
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

fn router(shared: Arc<Shared>) -> Router {
    let v1 = Router::new()
        .route("/v1/ready", get(ready))
        .route("/v1/runs", post(new_run))
        .route("/v1/runs/{run}", get(run_summary).delete(delete_run))
        .route("/v1/runs/{run}/trials", post(new_trial))
        .route("/v1/runs/{run}/trials/{trial}/frames", post(frames))
        .route("/v1/runs/{run}/trials/{trial}/completed", post(completed))
        .route("/metrics", get(metrics))
        .layer(middleware::from_fn_with_state(shared.clone(), auth));
    Router::new()
        .route("/health", get(health))
        .merge(v1)
        .fallback(|| async { not_found("no such endpoint; see the README's API table".into()) })
        .layer(middleware::from_fn_with_state(shared.clone(), count))
        .with_state(shared)
}

async fn count(State(s): State<Arc<Shared>>, req: Request, next: Next) -> Response {
    let resp = next.run(req).await;
    *s.metrics
        .by_status
        .lock()
        .expect("metrics lock")
        .entry(resp.status().as_u16())
        .or_default() += 1;
    resp
}

async fn auth(State(s): State<Arc<Shared>>, req: Request, next: Next) -> Response {
    let given = req
        .headers()
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.strip_prefix("Bearer "))
        .unwrap_or("");
    let digest: [u8; 32] = Sha256::digest(given.as_bytes()).into();
    if bool::from(digest.ct_eq(&s.token_digest)) {
        next.run(req).await
    } else {
        let mut r = ApiError(
            StatusCode::UNAUTHORIZED,
            "unauthorized",
            "send `Authorization: Bearer <token>` with the token the server printed at start or read from --token-file".into(),
        )
        .into_response();
        r.headers_mut()
            .insert(header::WWW_AUTHENTICATE, "Bearer".parse().expect("header"));
        r
    }
}

async fn health(State(s): State<Arc<Shared>>) -> axum::Json<Health> {
    axum::Json(Health {
        schema: SCHEMA,
        status: "ok".into(),
        ready: matches!(&*s.ready.lock().expect("ready lock"), Ok(Some(_))),
    })
}

async fn ready(State(s): State<Arc<Shared>>) -> ApiResult<Ready> {
    match &*s.ready.lock().expect("ready lock") {
        Ok(Some(r)) => Ok(axum::Json(r.clone())),
        Ok(None) => Err(ApiError(
            StatusCode::SERVICE_UNAVAILABLE,
            "not_ready",
            "the extractor is still loading; ask again".into(),
        )),
        Err(e) => Err(ApiError(
            StatusCode::INTERNAL_SERVER_ERROR,
            "extractor_failed",
            format!("the extractor failed to load: {e}"),
        )),
    }
}

/// Reads a whole body of at most `limit` bytes: 413 above it, 400 when the
/// client stops sending before the end. An oversized body is read to its
/// end and dropped (up to `Limits::video_bytes`, the largest body any
/// endpoint takes) before the 413, so the client, still sending, reads the
/// answer instead of a reset connection; one declared larger than that is
/// refused at once.
async fn read_body(
    s: &Shared,
    headers: &HeaderMap,
    body: Body,
    limit: usize,
) -> Result<Bytes, ApiError> {
    use http_body_util::BodyExt;
    let too_large = || {
        ApiError(
            StatusCode::PAYLOAD_TOO_LARGE,
            "too_large",
            format!("the body exceeds this endpoint's limit of {limit} bytes"),
        )
    };
    let drain_cap = s.limits.video_bytes.max(limit);
    let declared = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<usize>().ok());
    if declared.is_some_and(|n| n > drain_cap) {
        return Err(too_large());
    }
    let mut over = declared.is_some_and(|n| n > limit);
    let (mut buf, mut total) = (Vec::new(), 0usize);
    let mut body = body;
    while let Some(frame) = body.frame().await {
        let frame = frame.map_err(|e| {
            ApiError(
                StatusCode::BAD_REQUEST,
                "incomplete_upload",
                format!("the body ended before its end ({e}); nothing was stored, send it again"),
            )
        })?;
        if let Ok(data) = frame.into_data() {
            total += data.len();
            if total > drain_cap {
                return Err(too_large());
            }
            over |= total > limit;
            if over {
                buf = Vec::new();
            } else {
                buf.extend_from_slice(&data);
            }
        }
    }
    if over {
        Err(too_large())
    } else {
        Ok(buf.into())
    }
}

fn parse_json<T: serde::de::DeserializeOwned>(bytes: &[u8], what: &str) -> Result<T, ApiError> {
    let text = if bytes.iter().all(u8::is_ascii_whitespace) {
        b"{}".as_slice()
    } else {
        bytes
    };
    serde_json::from_slice(text).map_err(|e| {
        ApiError(
            StatusCode::BAD_REQUEST,
            "bad_json",
            format!("{what}: not a valid body ({e}); send JSON such as {{\"schema\": {SCHEMA}}}"),
        )
    })
}

fn check_schema(schema: u32) -> Result<(), ApiError> {
    if schema == SCHEMA {
        Ok(())
    } else {
        Err(ApiError(
            StatusCode::BAD_REQUEST,
            "bad_schema",
            format!("schema {schema} is not served here; this server speaks schema {SCHEMA}"),
        ))
    }
}

fn parse_id(text: &str, what: &str) -> Result<u64, ApiError> {
    text.parse()
        .map_err(|_| not_found(format!("{what} '{text}' is not a number")))
}

async fn new_run(
    State(s): State<Arc<Shared>>,
    headers: HeaderMap,
    body: Body,
) -> ApiResult<RunCreated> {
    let bytes = read_body(&s, &headers, body, s.limits.json_bytes).await?;
    let req: NewRun = parse_json(&bytes, "POST /v1/runs")?;
    check_schema(req.schema)?;
    let run = s.next_run.fetch_add(1, Ordering::Relaxed);
    s.runs.lock().expect("runs lock").insert(
        run,
        RunEntry {
            label: req.label.clone(),
            next_trial: 0,
            trials: BTreeMap::new(),
        },
    );
    s.metrics.runs.fetch_add(1, Ordering::Relaxed);
    tracing::info!(run, label = ?req.label, "run created");
    Ok(axum::Json(RunCreated {
        schema: SCHEMA,
        run,
    }))
}

fn unknown_run(run: u64) -> ApiError {
    not_found(format!(
        "run {run} is unknown (the server may have restarted); create a run with POST /v1/runs"
    ))
}

async fn run_summary(
    State(s): State<Arc<Shared>>,
    UrlPath(run): UrlPath<String>,
) -> ApiResult<RunSummary> {
    let run = parse_id(&run, "run")?;
    let runs = s.runs.lock().expect("runs lock");
    let e = runs.get(&run).ok_or_else(|| unknown_run(run))?;
    Ok(axum::Json(RunSummary {
        schema: SCHEMA,
        run,
        label: e.label.clone(),
        trials: e
            .trials
            .iter()
            .map(|(t, st)| TrialSummary {
                trial: *t,
                frames: match st {
                    TrialState::Open { frames, .. } => frames.len(),
                    TrialState::Scoring { frames } | TrialState::Failed { frames, .. } => *frames,
                    TrialState::Done(r) => r.frames,
                },
                reward: match st {
                    TrialState::Done(r) => Some(r.reward),
                    _ => None,
                },
            })
            .collect(),
    }))
}

async fn delete_run(
    State(s): State<Arc<Shared>>,
    UrlPath(run): UrlPath<String>,
) -> Result<StatusCode, ApiError> {
    let run = parse_id(&run, "run")?;
    let e = s
        .runs
        .lock()
        .expect("runs lock")
        .remove(&run)
        .ok_or_else(|| unknown_run(run))?;
    for st in e.trials.values() {
        if let TrialState::Open { bytes, .. } = st {
            s.buffered.fetch_sub(*bytes, Ordering::Relaxed);
        }
    }
    Ok(StatusCode::NO_CONTENT)
}

async fn new_trial(
    State(s): State<Arc<Shared>>,
    UrlPath(run): UrlPath<String>,
    headers: HeaderMap,
    body: Body,
) -> ApiResult<TrialCreated> {
    let run = parse_id(&run, "run")?;
    let bytes = read_body(&s, &headers, body, s.limits.json_bytes).await?;
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct NewTrial {
        #[serde(default = "crate::protocol::schema")]
        schema: u32,
    }
    let req: NewTrial = parse_json(&bytes, "POST /v1/runs/{run}/trials")?;
    check_schema(req.schema)?;
    let mut runs = s.runs.lock().expect("runs lock");
    let e = runs.get_mut(&run).ok_or_else(|| unknown_run(run))?;
    let trial = e.next_trial;
    e.next_trial += 1;
    e.trials.insert(
        trial,
        TrialState::Open {
            frames: vec![],
            bytes: 0,
        },
    );
    Ok(axum::Json(TrialCreated {
        schema: SCHEMA,
        run,
        trial,
    }))
}

enum Upload {
    Image,
    Video(&'static str),
}

fn media_type(headers: &HeaderMap) -> Result<Upload, ApiError> {
    let ct = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    Ok(match ct.as_str() {
        "image/png" | "image/jpeg" => Upload::Image,
        "video/mp4" => Upload::Video("mp4"),
        "video/x-msvideo" | "video/avi" => Upload::Video("avi"),
        "video/x-matroska" => Upload::Video("mkv"),
        "video/webm" => Upload::Video("webm"),
        "video/quicktime" => Upload::Video("mov"),
        other => {
            return Err(ApiError(
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                "unsupported_media_type",
                format!(
                    "Content-Type '{other}' is not a frame: send image/png or image/jpeg (one frame), or video/mp4, video/x-msvideo, video/x-matroska, video/webm, video/quicktime (all its frames)"
                ),
            ));
        }
    })
}

fn bad_frame(message: String) -> ApiError {
    ApiError(StatusCode::UNPROCESSABLE_ENTITY, "bad_frame", message)
}

/// Decodes one PNG or JPEG within the side limit.
fn decode_image(bytes: &[u8], limits: &Limits) -> Result<RgbImage, ApiError> {
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| bad_frame(format!("unreadable image: {e}")))?;
    match reader.format() {
        Some(image::ImageFormat::Png | image::ImageFormat::Jpeg) => {}
        _ => {
            return Err(bad_frame(
                "the body is neither a PNG nor a JPEG image; nothing was stored".into(),
            ));
        }
    }
    let mut l = image::Limits::default();
    l.max_image_width = Some(limits.side);
    l.max_image_height = Some(limits.side);
    reader.limits(l);
    let img = reader.decode().map_err(|e| {
        bad_frame(format!(
            "the image does not decode ({e}); nothing was stored"
        ))
    })?;
    Ok(img.to_rgb8())
}

/// Decodes a video through `o2a_data::read_video` (FFmpeg) from a file in
/// the state folder, deleted afterwards.
fn decode_video(
    bytes: &[u8],
    ext: &str,
    s: &Shared,
    run: u64,
    trial: u64,
) -> Result<Vec<RgbImage>, ApiError> {
    let n = s.uploads.fetch_add(1, Ordering::Relaxed);
    let path = s
        .state_dir
        .join("uploads")
        .join(format!("run{run}_trial{trial}_{n}.{ext}"));
    let internal = |m: String| ApiError(StatusCode::INTERNAL_SERVER_ERROR, "internal", m);
    std::fs::write(&path, bytes).map_err(|e| internal(format!("cannot stage the video: {e}")))?;
    let clip = o2a_data::read_video(&path);
    let _ = std::fs::remove_file(&path);
    let clip = clip.map_err(|e| bad_frame(format!("the video does not decode: {e}")))?;
    let (w, h) = clip
        .frames
        .first()
        .map(|f| f.dimensions())
        .unwrap_or((0, 0));
    if w > s.limits.side || h > s.limits.side {
        return Err(bad_frame(format!(
            "the video's frames are {w}x{h}, above the limit of {} pixels a side",
            s.limits.side
        )));
    }
    Ok(clip.frames)
}

async fn frames(
    State(s): State<Arc<Shared>>,
    UrlPath((run, trial)): UrlPath<(String, String)>,
    headers: HeaderMap,
    body: Body,
) -> ApiResult<FramesAccepted> {
    let (run, trial) = (parse_id(&run, "run")?, parse_id(&trial, "trial")?);
    // The body is read (and, when refused, dropped) before any answer, so
    // a client still sending reads the answer rather than a reset.
    let kind = media_type(&headers);
    let limit = match kind {
        Ok(Upload::Image) => s.limits.frame_bytes,
        Ok(Upload::Video(_)) => s.limits.video_bytes,
        Err(_) => s.limits.json_bytes,
    };
    let bytes = read_body(&s, &headers, body, limit).await?;
    let kind = kind?;
    open_trial_frames(&s, run, trial)?;
    s.metrics
        .upload_bytes
        .fetch_add(bytes.len() as u64, Ordering::Relaxed);
    let s2 = s.clone();
    let decoded = tokio::task::spawn_blocking(move || match kind {
        Upload::Image => decode_image(&bytes, &s2.limits).map(|f| vec![f]),
        Upload::Video(ext) => decode_video(&bytes, ext, &s2, run, trial),
    })
    .await
    .map_err(|e| ApiError(StatusCode::INTERNAL_SERVER_ERROR, "internal", e.to_string()))??;
    let added_bytes: usize = decoded.iter().map(|f| f.as_raw().len()).sum();
    let mut runs = s.runs.lock().expect("runs lock");
    let st = trial_mut(&mut runs, run, trial)?;
    let TrialState::Open { frames, bytes } = st else {
        return Err(trial_closed(run, trial));
    };
    if let (Some(first), Some(new)) = (frames.first(), decoded.first())
        && first.dimensions() != new.dimensions()
    {
        return Err(bad_frame(format!(
            "this frame is {}x{} but the trial's frames are {}x{}; every frame of a trial has one size",
            new.width(),
            new.height(),
            first.width(),
            first.height()
        )));
    }
    if frames.len() + decoded.len() > s.limits.frames_per_trial {
        return Err(ApiError(
            StatusCode::PAYLOAD_TOO_LARGE,
            "too_many_frames",
            format!(
                "a trial holds at most {} frames; it has {} and this upload adds {}",
                s.limits.frames_per_trial,
                frames.len(),
                decoded.len()
            ),
        ));
    }
    let buffered = s.buffered.load(Ordering::Relaxed);
    if buffered + added_bytes > s.limits.buffered_bytes {
        return Err(ApiError(
            StatusCode::SERVICE_UNAVAILABLE,
            "busy",
            "the server buffers too many frames of open trials; complete or delete trials, then send again".into(),
        ));
    }
    s.buffered.fetch_add(added_bytes, Ordering::Relaxed);
    *bytes += added_bytes;
    let added = decoded.len();
    frames.extend(decoded);
    s.metrics.frames.fetch_add(added as u64, Ordering::Relaxed);
    Ok(axum::Json(FramesAccepted {
        schema: SCHEMA,
        run,
        trial,
        added,
        frames: frames.len(),
    }))
}

fn unknown_trial(run: u64, trial: u64) -> ApiError {
    not_found(format!(
        "run {run} has no trial {trial}; create one with POST /v1/runs/{run}/trials"
    ))
}

fn trial_closed(run: u64, trial: u64) -> ApiError {
    ApiError(
        StatusCode::CONFLICT,
        "conflict",
        format!("trial {trial} of run {run} is completed; frames go to a new trial"),
    )
}

/// Trial `trial` of run `run`, or the 404 that says which is unknown.
fn trial_mut(
    runs: &mut HashMap<u64, RunEntry>,
    run: u64,
    trial: u64,
) -> Result<&mut TrialState, ApiError> {
    runs.get_mut(&run)
        .ok_or_else(|| unknown_run(run))?
        .trials
        .get_mut(&trial)
        .ok_or_else(|| unknown_trial(run, trial))
}

fn open_trial_frames(s: &Shared, run: u64, trial: u64) -> Result<(), ApiError> {
    match trial_mut(&mut s.runs.lock().expect("runs lock"), run, trial)? {
        TrialState::Open { .. } => Ok(()),
        _ => Err(trial_closed(run, trial)),
    }
}

async fn completed(
    State(s): State<Arc<Shared>>,
    UrlPath((run, trial)): UrlPath<(String, String)>,
) -> ApiResult<RewardMessage> {
    let (run, trial) = (parse_id(&run, "run")?, parse_id(&trial, "trial")?);
    let frames = {
        let mut runs = s.runs.lock().expect("runs lock");
        let st = trial_mut(&mut runs, run, trial)?;
        match st {
            // Action_completed again: the same Reward (a retry is safe)
            TrialState::Done(r) => return Ok(axum::Json(r.clone())),
            TrialState::Failed { message, .. } => {
                return Err(extractor_failed(run, trial, message));
            }
            TrialState::Scoring { .. } => {
                return Err(ApiError(
                    StatusCode::CONFLICT,
                    "conflict",
                    format!("trial {trial} of run {run} is being scored; ask again"),
                ));
            }
            TrialState::Open { frames, .. } if frames.is_empty() => {
                return Err(ApiError(
                    StatusCode::UNPROCESSABLE_ENTITY,
                    "no_frames",
                    format!("trial {trial} of run {run} has no frames; send them first"),
                ));
            }
            TrialState::Open { frames, bytes } => {
                let f = std::mem::take(frames);
                s.buffered.fetch_sub(*bytes, Ordering::Relaxed);
                *st = TrialState::Scoring { frames: f.len() };
                f
            }
        }
    };
    // Scored in a task of its own: a client that disconnects while waiting
    // drops this handler, not the scoring, so its retry finds the Reward.
    let s2 = s.clone();
    let scoring = tokio::spawn(async move { score(&s2, run, trial, frames).await });
    match scoring.await {
        Ok(Ok(msg)) => Ok(axum::Json(msg)),
        Ok(Err(e)) => Err(extractor_failed(run, trial, &e)),
        Err(e) => Err(extractor_failed(run, trial, &e.to_string())),
    }
}

/// Sends a trial's frames to the extractor and records the outcome on the
/// trial: its Reward, or why it failed.
async fn score(
    s: &Shared,
    run: u64,
    trial: u64,
    frames: Vec<RgbImage>,
) -> Result<RewardMessage, String> {
    let n = frames.len();
    let (reply, rx) = tokio::sync::oneshot::channel();
    let sent = s
        .jobs
        .lock()
        .expect("jobs lock")
        .as_ref()
        .map(|tx| tx.send(Job { frames, reply }).is_ok())
        .unwrap_or(false);
    let outcome = if sent {
        rx.await.map_err(|_| "the extractor stopped".to_string())
    } else {
        Err("the extractor is not running".to_string())
    };
    let result = match outcome {
        Ok(Ok((reward, norm, seconds))) => Ok(RewardMessage {
            schema: SCHEMA,
            run,
            trial,
            reward,
            norm,
            frames: n,
            seconds,
        }),
        Ok(Err(e)) | Err(e) => Err(e),
    };
    let mut runs = s.runs.lock().expect("runs lock");
    let entry = runs.get_mut(&run).and_then(|e| e.trials.get_mut(&trial));
    match &result {
        Ok(msg) => {
            s.metrics.rewards.fetch_add(1, Ordering::Relaxed);
            s.metrics
                .reward_micros
                .fetch_add((msg.seconds * 1e6) as u64, Ordering::Relaxed);
            if let Some(st) = entry {
                *st = TrialState::Done(msg.clone());
            }
            drop(runs);
            log_reward(&s.state_dir, msg);
        }
        Err(e) => {
            // the frames are gone; the trial stays, closed, and says why
            if let Some(st) = entry {
                *st = TrialState::Failed {
                    frames: n,
                    message: e.clone(),
                };
            }
        }
    }
    result
}

fn extractor_failed(run: u64, trial: u64, e: &str) -> ApiError {
    ApiError(
        StatusCode::UNPROCESSABLE_ENTITY,
        "extractor_failed",
        format!("the extractor could not score trial {trial} of run {run}: {e}"),
    )
}

/// Appends one JSON line per reward to `runs/run<N>.jsonl` in the state
/// folder (one `write` of a whole line, so a line is never half there
/// unless the disk fills; readers skip a torn last line).
fn log_reward(state: &Path, msg: &RewardMessage) {
    use std::io::Write;
    let path = state.join("runs").join(format!("run{}.jsonl", msg.run));
    let mut line = serde_json::to_string(msg).expect("serialise");
    line.push('\n');
    let r = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .and_then(|mut f| f.write_all(line.as_bytes()));
    if let Err(e) = r {
        tracing::warn!(path = %path.display(), error = %e, "cannot log the reward");
    }
}

/// Prometheus' text format, written by hand: seven series do not need a
/// metrics registry crate.
async fn metrics(State(s): State<Arc<Shared>>) -> Response {
    let m = &s.metrics;
    let mut t = String::new();
    t.push_str("# HELP o2a_http_responses_total HTTP responses by status code.\n# TYPE o2a_http_responses_total counter\n");
    for (code, n) in m.by_status.lock().expect("metrics lock").iter() {
        t.push_str(&format!(
            "o2a_http_responses_total{{code=\"{code}\"}} {n}\n"
        ));
    }
    let rewards = m.rewards.load(Ordering::Relaxed);
    let secs = m.reward_micros.load(Ordering::Relaxed) as f64 / 1e6;
    let open_trials: usize = s
        .runs
        .lock()
        .expect("runs lock")
        .values()
        .map(|e| {
            e.trials
                .values()
                .filter(|t| matches!(t, TrialState::Open { .. }))
                .count()
        })
        .sum();
    for (name, kind, help, value) in [
        (
            "o2a_rewards_total",
            "counter",
            "Rewards answered.",
            rewards as f64,
        ),
        (
            "o2a_reward_extract_seconds_sum",
            "counter",
            "Extractor seconds over all rewards.",
            secs,
        ),
        (
            "o2a_frames_total",
            "counter",
            "Frames accepted.",
            m.frames.load(Ordering::Relaxed) as f64,
        ),
        (
            "o2a_upload_bytes_total",
            "counter",
            "Bytes of frame and video uploads.",
            m.upload_bytes.load(Ordering::Relaxed) as f64,
        ),
        (
            "o2a_runs_total",
            "counter",
            "Runs created.",
            m.runs.load(Ordering::Relaxed) as f64,
        ),
        (
            "o2a_open_trials",
            "gauge",
            "Trials holding frames.",
            open_trials as f64,
        ),
        (
            "o2a_buffered_frame_bytes",
            "gauge",
            "Decoded frame bytes held for open trials.",
            s.buffered.load(Ordering::Relaxed) as f64,
        ),
    ] {
        t.push_str(&format!(
            "# HELP {name} {help}\n# TYPE {name} {kind}\n{name} {value}\n"
        ));
    }
    ([(header::CONTENT_TYPE, "text/plain; version=0.0.4")], t).into_response()
}
