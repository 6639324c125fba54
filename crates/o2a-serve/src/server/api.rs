//! The HTTP side: the routes, the token check, one handler per message of
//! [`crate::protocol`], the reward log and `/metrics`.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::Ordering;

use axum::Router;
use axum::body::Body;
use axum::extract::{Path as UrlPath, Request, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use image::RgbImage;
use sha2::{Digest, Sha256};
use subtle::ConstantTimeEq;
use utoipa::OpenApi;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::upload::{
    Upload, bad_frame, check_schema, decode_image, decode_video, media_type, parse_json, read_body,
};
use super::{Job, RunEntry, Shared, TrialState};
use crate::protocol::*;

/// A failed call: status, code, message.
pub(super) struct ApiError(
    pub(super) StatusCode,
    pub(super) &'static str,
    pub(super) String,
);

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

pub(super) type ApiResult<T> = Result<axum::Json<T>, ApiError>;

pub(super) fn not_found(what: String) -> ApiError {
    ApiError(StatusCode::NOT_FOUND, "not_found", what)
}

/// The routes, and the OpenAPI description utoipa generates from these
/// same routes and their handlers (served at `/v1/openapi.json`).
pub(super) fn router(shared: Arc<Shared>) -> Router {
    let (v1, api) = OpenApiRouter::with_openapi(ApiDoc::openapi())
        .routes(routes!(ready))
        .routes(routes!(new_run))
        .routes(routes!(run_summary, delete_run))
        .routes(routes!(new_trial))
        .routes(routes!(frames))
        .routes(routes!(completed))
        .routes(routes!(metrics))
        .split_for_parts();
    let (open, api_open) = OpenApiRouter::new()
        .routes(routes!(health))
        .split_for_parts();
    let mut api = api;
    api.merge(api_open);
    // after the routes are in: it documents their 401s
    utoipa::Modify::modify(&BearerScheme, &mut api);
    let api = Arc::new(api);
    let v1 = v1
        .route(
            "/v1/openapi.json",
            get(move || {
                let api = api.clone();
                async move { axum::Json((*api).clone()) }
            }),
        )
        .layer(middleware::from_fn_with_state(shared.clone(), auth));
    open.merge(v1)
        .fallback(|| async { not_found("no such endpoint; see the README's API table".into()) })
        .layer(middleware::from_fn_with_state(shared.clone(), count))
        .with_state(shared)
}

/// The document-level part of the OpenAPI description: title, version, the
/// bearer scheme. Paths and schemas come from the handlers.
#[derive(utoipa::OpenApi)]
#[openapi(info(
    title = "o2a reward service",
    description = "Thesis §4.4.2's server: Ready, Image, Action_completed and Reward over HTTP; JSON bodies of schema 1."
))]
struct ApiDoc;

struct BearerScheme;

impl utoipa::Modify for BearerScheme {
    fn modify(&self, api: &mut utoipa::openapi::OpenApi) {
        use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
        use utoipa::openapi::{RefOr, ResponseBuilder, content::ContentBuilder};
        api.components
            .get_or_insert_with(Default::default)
            .add_security_scheme(
                "bearer",
                SecurityScheme::Http(HttpBuilder::new().scheme(HttpAuthScheme::Bearer).build()),
            );
        // every call that needs the token may answer 401
        let unauthorized = ResponseBuilder::new()
            .description("no token, or not the server's")
            .content(
                "application/json",
                ContentBuilder::new()
                    .schema(Some(RefOr::Ref(utoipa::openapi::Ref::from_schema_name(
                        "ErrorBody",
                    ))))
                    .build(),
            )
            .build();
        for item in api.paths.paths.values_mut() {
            for op in [&mut item.get, &mut item.post, &mut item.delete]
                .into_iter()
                .flatten()
            {
                if op.security.as_ref().is_some_and(|s| !s.is_empty()) {
                    op.responses
                        .responses
                        .insert("401".into(), RefOr::T(unauthorized.clone()));
                }
            }
        }
    }
}

pub(super) async fn count(State(s): State<Arc<Shared>>, req: Request, next: Next) -> Response {
    let resp = next.run(req).await;
    *s.metrics
        .by_status
        .lock()
        .expect("metrics lock")
        .entry(resp.status().as_u16())
        .or_default() += 1;
    resp
}

pub(super) async fn auth(State(s): State<Arc<Shared>>, req: Request, next: Next) -> Response {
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

#[utoipa::path(get, path = "/health", tag = "service",
    responses((status = 200, description = "Alive; `ready` once the extractor is loaded", body = Health)))]
pub(super) async fn health(State(s): State<Arc<Shared>>) -> axum::Json<Health> {
    axum::Json(Health {
        schema: SCHEMA,
        status: "ok".into(),
        ready: matches!(&*s.ready.lock().expect("ready lock"), Ok(Some(_))),
    })
}

#[utoipa::path(get, path = "/v1/ready", tag = "messages", security(("bearer" = [])),
    responses((status = 200, description = "Ready: the extractor is loaded", body = Ready),
        (status = 503, description = "still loading", body = ErrorBody),
        (status = 500, description = "the extractor failed to load", body = ErrorBody)))]
pub(super) async fn ready(State(s): State<Arc<Shared>>) -> ApiResult<Ready> {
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

pub(super) fn parse_id(text: &str, what: &str) -> Result<u64, ApiError> {
    text.parse()
        .map_err(|_| not_found(format!("{what} '{text}' is not a number")))
}

#[utoipa::path(post, path = "/v1/runs", tag = "runs", security(("bearer" = [])),
    request_body(content = Option<NewRun>, description = "optional: an empty body is `{\"schema\": 1}`"),
    responses((status = 200, body = RunCreated), (status = 400, body = ErrorBody)))]
pub(super) async fn new_run(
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

pub(super) fn unknown_run(run: u64) -> ApiError {
    not_found(format!(
        "run {run} is unknown (the server may have restarted); create a run with POST /v1/runs"
    ))
}

#[utoipa::path(get, path = "/v1/runs/{run}", tag = "runs", security(("bearer" = [])),
    params(("run" = u64, Path, description = "the run's id")),
    responses((status = 200, body = RunSummary), (status = 404, body = ErrorBody)))]
pub(super) async fn run_summary(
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

#[utoipa::path(delete, path = "/v1/runs/{run}", tag = "runs", security(("bearer" = [])),
    params(("run" = u64, Path, description = "the run's id")),
    responses((status = 204, description = "deleted"), (status = 404, body = ErrorBody)))]
pub(super) async fn delete_run(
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

#[utoipa::path(post, path = "/v1/runs/{run}/trials", tag = "runs", security(("bearer" = [])),
    params(("run" = u64, Path, description = "the run's id")),
    responses((status = 200, body = TrialCreated), (status = 400, body = ErrorBody), (status = 404, body = ErrorBody)))]
pub(super) async fn new_trial(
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

#[utoipa::path(post, path = "/v1/runs/{run}/trials/{trial}/frames", tag = "messages", security(("bearer" = [])),
    params(("run" = u64, Path, description = "the run's id"), ("trial" = u64, Path, description = "the trial's id")),
    request_body(description = "Image: one frame, or a video file with all its frames",
        content((FrameBytes = "image/png"), (FrameBytes = "image/jpeg"), (FrameBytes = "video/mp4"),
            (FrameBytes = "video/x-msvideo"), (FrameBytes = "video/x-matroska"), (FrameBytes = "video/webm"),
            (FrameBytes = "video/quicktime"))),
    responses((status = 200, body = FramesAccepted),
        (status = 400, description = "the upload ended early", body = ErrorBody),
        (status = 404, body = ErrorBody), (status = 409, body = ErrorBody),
        (status = 413, description = "too large, or too many frames", body = ErrorBody),
        (status = 415, body = ErrorBody), (status = 422, description = "not a decodable frame", body = ErrorBody),
        (status = 503, description = "too many frames buffered", body = ErrorBody)))]
pub(super) async fn frames(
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

pub(super) fn unknown_trial(run: u64, trial: u64) -> ApiError {
    not_found(format!(
        "run {run} has no trial {trial}; create one with POST /v1/runs/{run}/trials"
    ))
}

pub(super) fn trial_closed(run: u64, trial: u64) -> ApiError {
    ApiError(
        StatusCode::CONFLICT,
        "conflict",
        format!("trial {trial} of run {run} is completed; frames go to a new trial"),
    )
}

/// Trial `trial` of run `run`, or the 404 that says which is unknown.
pub(super) fn trial_mut(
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

pub(super) fn open_trial_frames(s: &Shared, run: u64, trial: u64) -> Result<(), ApiError> {
    match trial_mut(&mut s.runs.lock().expect("runs lock"), run, trial)? {
        TrialState::Open { .. } => Ok(()),
        _ => Err(trial_closed(run, trial)),
    }
}

#[utoipa::path(post, path = "/v1/runs/{run}/trials/{trial}/completed", tag = "messages", security(("bearer" = [])),
    params(("run" = u64, Path, description = "the run's id"), ("trial" = u64, Path, description = "the trial's id")),
    responses((status = 200, description = "Reward, the answer to Action_completed", body = RewardMessage),
        (status = 404, body = ErrorBody), (status = 409, body = ErrorBody),
        (status = 422, description = "no frames, or the extractor failed", body = ErrorBody)))]
pub(super) async fn completed(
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
pub(super) async fn score(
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

pub(super) fn extractor_failed(run: u64, trial: u64, e: &str) -> ApiError {
    ApiError(
        StatusCode::UNPROCESSABLE_ENTITY,
        "extractor_failed",
        format!("the extractor could not score trial {trial} of run {run}: {e}"),
    )
}

/// Appends one JSON line per reward to `runs/run<N>.jsonl` in the state
/// folder (one `write` of a whole line, so a line is never half there
/// unless the disk fills; readers skip a torn last line).
pub(super) fn log_reward(state: &Path, msg: &RewardMessage) {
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

#[utoipa::path(get, path = "/metrics", tag = "service", security(("bearer" = [])),
    responses((status = 200, description = "Prometheus text format", content_type = "text/plain")))]
/// Prometheus' text format, written by hand: seven series do not need a
/// metrics registry crate.
pub(super) async fn metrics(State(s): State<Arc<Shared>>) -> Response {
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
