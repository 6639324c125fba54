//! What clients send: bodies read within their limits, JSON parsed with
//! errors that say what to send, frames decoded (PNG/JPEG by `image`, video
//! by `o2a_data::read_video`'s FFmpeg).

use std::sync::atomic::Ordering;

use axum::body::{Body, Bytes};
use axum::http::{HeaderMap, StatusCode, header};
use image::RgbImage;

use super::api::ApiError;
use super::{Limits, Shared};
use crate::protocol::*;

/// Reads a whole body of at most `limit` bytes: 413 above it, 400 when the
/// client stops sending before the end. An oversized body is read to its
/// end and dropped (up to `Limits::video_bytes`, the largest body any
/// endpoint takes) before the 413, so the client, still sending, reads the
/// answer instead of a reset connection; one declared larger than that is
/// refused at once.
pub(super) async fn read_body(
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

pub(super) fn parse_json<T: serde::de::DeserializeOwned>(
    bytes: &[u8],
    what: &str,
) -> Result<T, ApiError> {
    let text = if bytes.iter().all(u8::is_ascii_whitespace) {
        b"{}".as_slice()
    } else {
        bytes
    };
    let bad = |e: String| {
        ApiError(
            StatusCode::BAD_REQUEST,
            "bad_json",
            format!(
                "{what}: not a valid body ({e}); send a JSON object such as {{\"schema\": {SCHEMA}}}"
            ),
        )
    };
    // an object only: serde would also read a struct from an array
    let mut value: serde_json::Value =
        serde_json::from_slice(text).map_err(|e| bad(e.to_string()))?;
    if value.is_null() {
        // `null`, as an empty body: every field its default
        value = serde_json::json!({});
    }
    if !value.is_object() {
        return Err(bad("the body is not a JSON object".into()));
    }
    serde_json::from_value(value).map_err(|e| bad(e.to_string()))
}

pub(super) fn check_schema(schema: u32) -> Result<(), ApiError> {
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

pub(super) enum Upload {
    Image,
    Video(&'static str),
}

pub(super) fn media_type(headers: &HeaderMap) -> Result<Upload, ApiError> {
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

pub(super) fn bad_frame(message: String) -> ApiError {
    ApiError(StatusCode::UNPROCESSABLE_ENTITY, "bad_frame", message)
}

/// Decodes one PNG or JPEG within the side limit.
pub(super) fn decode_image(bytes: &[u8], limits: &Limits) -> Result<RgbImage, ApiError> {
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
pub(super) fn decode_video(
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
