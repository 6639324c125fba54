//! A clip: the frames of one video, RGB, in time order.

use std::path::{Path, PathBuf};

use image::RgbImage;

use crate::DataError;
use crate::search::is_video_file;

#[derive(Debug, Clone)]
pub struct Clip {
    pub frames: Vec<RgbImage>,
    /// Where the clip came from (a folder or a file).
    pub source: PathBuf,
}

impl Clip {
    pub fn len(&self) -> usize {
        self.frames.len()
    }
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }
    /// (width, height) of the frames.
    pub fn size(&self) -> (u32, u32) {
        self.frames
            .first()
            .map(|f| f.dimensions())
            .unwrap_or((0, 0))
    }
}

fn is_frame(p: &Path) -> bool {
    matches!(
        p.extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref(),
        Some("png" | "jpg" | "jpeg")
    )
}

/// The frame files of a folder in time order: numerically by the digits of
/// the file stem (`00.png` and `000.png`, `2.png` before `10.png`), then by name.
pub fn frame_files(dir: &Path) -> Result<Vec<PathBuf>, DataError> {
    let mut files: Vec<PathBuf> = crate::read_dir_paths(dir)?
        .into_iter()
        .filter(|p| p.is_file() && is_frame(p))
        .collect();
    files.sort_by_key(|p| {
        let stem = p
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let digits: String = stem.chars().filter(|c| c.is_ascii_digit()).collect();
        (digits.parse::<u64>().unwrap_or(u64::MAX), stem)
    });
    Ok(files)
}

/// Reads a folder of frames (PNG/JPEG) into a clip (a video file is decoded
/// by [`crate::video::read_video`]). All frames must have the size of the
/// first one.
pub fn read_frame_folder(dir: &Path) -> Result<Clip, DataError> {
    if dir.is_file() && is_video_file(dir) {
        return crate::video::read_video(dir);
    }
    let files = frame_files(dir)?;
    if files.is_empty() {
        return Err(DataError::NoFrames {
            path: dir.to_path_buf(),
        });
    }
    let mut frames: Vec<RgbImage> = Vec::with_capacity(files.len());
    for f in &files {
        let img = image::open(f)
            .map_err(|e| DataError::BadImage {
                path: f.clone(),
                message: e.to_string(),
            })?
            .to_rgb8();
        if let Some(first) = frames.first()
            && first.dimensions() != img.dimensions()
        {
            return Err(DataError::FrameSize {
                path: f.clone(),
                got_w: img.width(),
                got_h: img.height(),
                want_w: first.width(),
                want_h: first.height(),
            });
        }
        frames.push(img);
    }
    tracing::debug!(dir = %dir.display(), frames = frames.len(), "read frame folder");
    Ok(Clip {
        frames,
        source: dir.to_path_buf(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(v: u8) -> RgbImage {
        RgbImage::from_pixel(4, 3, image::Rgb([v, v, v]))
    }

    #[test]
    fn frames_sort_numerically_whatever_the_padding() {
        let d = tempfile::tempdir().unwrap();
        for (name, v) in [("10.png", 10), ("2.png", 2), ("000.png", 0), ("01.png", 1)] {
            solid(v).save(d.path().join(name)).unwrap();
        }
        std::fs::write(d.path().join("notes.txt"), "ignored").unwrap();
        let clip = read_frame_folder(d.path()).unwrap();
        let firsts: Vec<u8> = clip.frames.iter().map(|f| f.get_pixel(0, 0)[0]).collect();
        assert_eq!(firsts, vec![0, 1, 2, 10]);
        assert_eq!(clip.size(), (4, 3));
    }

    #[test]
    fn corrupt_frame_names_the_file() {
        let d = tempfile::tempdir().unwrap();
        solid(1).save(d.path().join("000.png")).unwrap();
        let mut bytes = std::fs::read(d.path().join("000.png")).unwrap();
        bytes.truncate(bytes.len() / 2);
        std::fs::write(d.path().join("001.png"), bytes).unwrap();
        let err = read_frame_folder(d.path()).unwrap_err().to_string();
        assert!(
            err.contains("001.png") && err.contains("cannot decode image"),
            "{err}"
        );
    }

    #[test]
    fn empty_folder_and_mismatched_sizes_are_errors() {
        let d = tempfile::tempdir().unwrap();
        assert!(matches!(
            read_frame_folder(d.path()),
            Err(DataError::NoFrames { .. })
        ));
        solid(1).save(d.path().join("0.png")).unwrap();
        RgbImage::new(5, 3).save(d.path().join("1.png")).unwrap();
        let err = read_frame_folder(d.path()).unwrap_err().to_string();
        assert!(err.contains("1.png: frame is 5x3"), "{err}");
    }

    #[test]
    fn real_thesis_demo_reads_with_its_documented_length() {
        let Some(root) = crate::search::thesis_demos_for_tests() else {
            return;
        };
        let clip = read_frame_folder(&root.join("push/human_0deg")).unwrap();
        assert_eq!(clip.len(), 142); // thesis-demos/README.md
        assert_eq!(clip.size(), (112, 112));
    }
}
