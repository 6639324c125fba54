//! Video files (.avi, .mp4, ...) decoded by a spawned `ffmpeg` (Debian's
//! `ffmpeg` package) into RGB frames.
//!
//! Why a spawned `ffmpeg` rather than a binding (ffmpeg-next, video-rs):
//! the bindings need the libav* development headers and bindgen/clang at
//! build time and follow FFmpeg's API versions closely; the command line is
//! stable across FFmpeg 4–7, needs nothing to build, and decoding time is
//! FFmpeg's either way. `ffprobe` gives the frame size; `ffmpeg` writes raw
//! `rgb24` frames to a pipe.
//!
//! A video that fails part-way keeps the frames decoded before the damage,
//! with a warning giving their number; one that yields no frame is an error
//! naming the file and quoting FFmpeg.

use std::path::Path;
use std::process::Command;

use image::RgbImage;

use crate::{Clip, DataError};

fn tool_missing(path: &Path, tool: &str) -> DataError {
    DataError::Video {
        path: path.to_path_buf(),
        message: format!(
            "`{tool}` was not found on PATH; install FFmpeg (Debian: `apt install ffmpeg`, or `make setup`), or extract the frames with `ffmpeg -i {} DIR/%04d.png` and pass DIR",
            path.display()
        ),
    }
}

/// Width and height of the first video stream.
pub fn probe_size(path: &Path) -> Result<(u32, u32), DataError> {
    let out = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-select_streams",
            "v:0",
            "-show_entries",
            "stream=width,height",
            "-of",
            "csv=p=0",
        ])
        .arg(path)
        .output()
        .map_err(|_| tool_missing(path, "ffprobe"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let mut it = text.trim().split(',').map(|s| s.trim().parse::<u32>());
    match (it.next(), it.next()) {
        (Some(Ok(w)), Some(Ok(h))) if w > 0 && h > 0 => Ok((w, h)),
        _ => Err(DataError::Video {
            path: path.to_path_buf(),
            message: format!(
                "not a readable video (ffprobe found no video stream): {}",
                String::from_utf8_lossy(&out.stderr).trim()
            ),
        }),
    }
}

/// Decodes every frame of a video file.
pub fn read_video(path: &Path) -> Result<Clip, DataError> {
    if !path.is_file() {
        return Err(DataError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such video file"),
        });
    }
    let (w, h) = probe_size(path)?;
    let out = Command::new("ffmpeg")
        .args(["-nostdin", "-v", "error", "-i"])
        .arg(path)
        .args(["-f", "rawvideo", "-pix_fmt", "rgb24", "-"])
        .output()
        .map_err(|_| tool_missing(path, "ffmpeg"))?;
    let frame_len = (w * h * 3) as usize;
    let n = out.stdout.len() / frame_len;
    let stderr = String::from_utf8_lossy(&out.stderr).trim().to_string();
    if n == 0 {
        return Err(DataError::Video {
            path: path.to_path_buf(),
            message: format!("no frame could be decoded: {stderr}"),
        });
    }
    if !out.status.success() || !stderr.is_empty() {
        tracing::warn!(
            path = %path.display(),
            frames = n,
            "video is damaged; using the {n} frames decoded before the error: {stderr}"
        );
    }
    let frames = out
        .stdout
        .chunks_exact(frame_len)
        .map(|c| RgbImage::from_raw(w, h, c.to_vec()).expect("frame length matches"))
        .collect();
    Ok(Clip {
        frames,
        source: path.to_path_buf(),
    })
}

/// Writes a clip as a video file through `ffmpeg` (MPEG-4 Part 2, FFmpeg's
/// built-in encoder, in whatever container the extension names: .mp4, .avi,
/// .mkv), at `fps` frames per second. Written to a temporary sibling and
/// renamed, so a failed encode leaves nothing behind.
pub fn write_video(clip: &Clip, path: &Path, fps: u32) -> Result<(), DataError> {
    use std::io::Write;
    let Some(first) = clip.frames.first() else {
        return Err(DataError::NoFrames {
            path: path.to_path_buf(),
        });
    };
    let (w, h) = first.dimensions();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_else(|| "mp4".into());
    let tmp = path.with_file_name(format!(
        ".{}.tmp-{}.{ext}",
        path.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        std::process::id()
    ));
    let mut child = Command::new("ffmpeg")
        .args([
            "-nostdin",
            "-v",
            "error",
            "-y",
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-s",
            &format!("{w}x{h}"),
            "-r",
            &fps.to_string(),
            "-i",
            "-",
        ])
        .args(["-c:v", "mpeg4", "-q:v", "2", "-pix_fmt", "yuv420p"])
        .arg(&tmp)
        .stdin(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|_| tool_missing(path, "ffmpeg"))?;
    let mut refused = false;
    {
        let mut stdin = child.stdin.take().expect("piped stdin");
        for f in &clip.frames {
            if f.dimensions() != (w, h) {
                let _ = child.kill();
                return Err(DataError::FrameSize {
                    path: path.to_path_buf(),
                    got_w: f.width(),
                    got_h: f.height(),
                    want_w: w,
                    want_h: h,
                });
            }
            if stdin.write_all(f.as_raw()).is_err() {
                // ffmpeg closed its input: it refused the output (an unknown
                // extension, an unwritable folder). Its stderr says why.
                refused = true;
                break;
            }
        }
    }
    let out = child.wait_with_output().map_err(DataError::io(path))?;
    if refused || !out.status.success() {
        let _ = std::fs::remove_file(&tmp);
        let why = String::from_utf8_lossy(&out.stderr);
        let hint = if why.contains("Unable to choose an output format")
            || why.contains("Unable to find a suitable output format")
        {
            format!(" (ffmpeg knows no container for `.{ext}`; use .mp4, .avi or .mkv)")
        } else {
            String::new()
        };
        return Err(DataError::Video {
            path: path.to_path_buf(),
            message: format!("ffmpeg could not encode: {}{hint}", why.trim()),
        });
    }
    std::fs::rename(&tmp, path).map_err(DataError::io(path))
}
