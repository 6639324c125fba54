//! Recorded clips cached by content hash, shared by every extractor and
//! every run that asks for the same recording (the leaderboard records each
//! trial once).
//!
//! The key is the sha256 of everything the pixels depend on: a format
//! version, this crate's version, the world's generated MJCF, the camera,
//! the demonstrator's style (extent, noise, seed, gains), the steps and the
//! frame size. A change to any of them is a new key, so a stale clip is never
//! read; a change to rendering code that leaves all of them equal must bump
//! [`FORMAT`]. Each file holds a header (frame count, size, completion, the
//! payload's sha256) and the raw RGB frames; a file whose payload does not
//! match its header is recorded again, with a warning. Files are written
//! atomically, so a killed run leaves none half-written.

use std::path::{Path, PathBuf};

use image::RgbImage;
use o2a_data::Clip;
use o2a_envs::demo::DemoStyle;
use o2a_envs::record::record_demo;
use o2a_envs::{Env, WorldSpec};
use serde::{Deserialize, Serialize};

use crate::RunError;

/// Bump when the bytes of a recording change for a reason the key does not see.
const FORMAT: &str = "o2a-clip-cache-v1";
const MAGIC: &[u8] = b"O2ACLIP1\n";

#[derive(Serialize, Deserialize)]
struct Header {
    frames: usize,
    width: u32,
    height: u32,
    completion: f64,
    payload_sha256: String,
}

/// A folder of cached recordings.
pub struct ClipCache {
    dir: PathBuf,
}

/// One recording: a world, its camera, a demonstrator style, a length and a size.
pub struct Recording<'a> {
    pub world: &'a WorldSpec,
    pub style: DemoStyle,
    pub steps: usize,
    pub size: usize,
}

impl Recording<'_> {
    /// The content hash naming the recording's file.
    pub fn key(&self) -> String {
        let text = format!(
            "{FORMAT}\n{}\n{}\ncamera {:?}\nstyle {:?}\nsteps {}\nsize {}\n",
            env!("CARGO_PKG_VERSION"),
            self.world.to_mjcf(),
            self.world.camera,
            self.style,
            self.steps,
            self.size
        );
        o2a_core::results::sha256_hex(text.as_bytes())
    }
}

impl ClipCache {
    /// The cache under `results_root/.cache/clips`, or `$O2A_CLIP_CACHE`.
    pub fn for_results(results_root: &Path) -> ClipCache {
        let dir = std::env::var_os("O2A_CLIP_CACHE")
            .map(PathBuf::from)
            .unwrap_or_else(|| results_root.join(".cache").join("clips"));
        ClipCache { dir }
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The recording's clip and completion, from the cache or recorded now
    /// (and then cached). The flag says whether it was recorded.
    pub fn get(&self, r: &Recording) -> Result<(Clip, f64, bool), RunError> {
        let key = r.key();
        let path = self.dir.join(format!("{key}.clip"));
        if path.is_file() {
            match read(&path) {
                Ok((frames, completion)) => {
                    let clip = Clip {
                        frames,
                        source: path.clone(),
                    };
                    return Ok((clip, completion, false));
                }
                Err(m) => {
                    tracing::warn!(file = %path.display(), problem = %m, "cached clip is damaged; recording it again")
                }
            }
        }
        let mut env = Env::new(r.world.clone())?;
        let cam = env.spec.camera;
        let (clip, completion) = record_demo(&mut env, r.style, r.steps, &cam, r.size)?;
        std::fs::create_dir_all(&self.dir).map_err(|e| RunError::Input {
            path: self.dir.clone(),
            message: format!(
                "cannot create the clip cache ({e}); set O2A_CLIP_CACHE to a writable folder"
            ),
        })?;
        write(&path, &clip.frames, completion).map_err(|e| RunError::Input {
            path: path.clone(),
            message: format!("cannot write the cached clip ({e})"),
        })?;
        Ok((clip, completion, true))
    }
}

fn write(path: &Path, frames: &[RgbImage], completion: f64) -> std::io::Result<()> {
    let (width, height) = frames.first().map_or((0, 0), |f| f.dimensions());
    let mut payload = Vec::with_capacity(frames.len() * (width * height * 3) as usize);
    for f in frames {
        payload.extend_from_slice(f.as_raw());
    }
    let header = Header {
        frames: frames.len(),
        width,
        height,
        completion,
        payload_sha256: o2a_core::results::sha256_hex(&payload),
    };
    let mut bytes = MAGIC.to_vec();
    bytes.extend_from_slice(serde_json::to_string(&header)?.as_bytes());
    bytes.push(b'\n');
    bytes.extend_from_slice(&payload);
    o2a_core::atomic::write_atomic(path, &bytes)
}

fn read(path: &Path) -> Result<(Vec<RgbImage>, f64), String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let rest = bytes.strip_prefix(MAGIC).ok_or("not a clip-cache file")?;
    let nl = rest.iter().position(|b| *b == b'\n').ok_or("no header")?;
    let h: Header = serde_json::from_slice(&rest[..nl]).map_err(|e| e.to_string())?;
    let payload = &rest[nl + 1..];
    let frame = (h.width * h.height * 3) as usize;
    if payload.len() != h.frames * frame {
        return Err(format!(
            "{} payload bytes, the header says {} frames of {frame}",
            payload.len(),
            h.frames
        ));
    }
    if o2a_core::results::sha256_hex(payload) != h.payload_sha256 {
        return Err("payload checksum mismatch".into());
    }
    let frames = payload
        .chunks_exact(frame.max(1))
        .map(|c| RgbImage::from_raw(h.width, h.height, c.to_vec()).ok_or("bad frame"))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((frames, h.completion))
}

#[cfg(test)]
mod tests {
    use super::*;
    use o2a_envs::Task;

    #[test]
    fn a_clip_is_recorded_once_then_read_back_identical_and_a_damaged_one_rerecorded() {
        let tmp = tempfile::tempdir().unwrap();
        let cache = ClipCache {
            dir: tmp.path().join("clips"),
        };
        let world = WorldSpec::new(Task::Reach);
        let r = Recording {
            world: &world,
            style: DemoStyle {
                extent: 0.5,
                ..Default::default()
            },
            steps: 6,
            size: 24,
        };
        let (a, ca, recorded) = cache.get(&r).unwrap();
        assert!(recorded);
        assert_eq!(a.frames.len(), 6 + 1, "the first frame and one per step");
        let (b, cb, recorded) = cache.get(&r).unwrap();
        assert!(!recorded, "the second get reads the cache");
        assert_eq!(ca.to_bits(), cb.to_bits());
        assert!(a.frames.iter().zip(&b.frames).all(|(x, y)| x == y));
        // Another style is another key.
        let other = Recording {
            style: DemoStyle {
                extent: 0.6,
                ..r.style
            },
            ..r
        };
        assert_ne!(other.key(), r.key());
        // Flip a pixel byte: detected, recorded again, same pixels as before.
        let file = cache.dir().join(format!("{}.clip", r.key()));
        let mut bytes = std::fs::read(&file).unwrap();
        let last = bytes.len() - 1;
        bytes[last] ^= 0xff;
        std::fs::write(&file, &bytes).unwrap();
        let (c, _, recorded) = cache.get(&r).unwrap();
        assert!(recorded, "a damaged file is recorded again");
        assert!(a.frames.iter().zip(&c.frames).all(|(x, y)| x == y));
    }
}
