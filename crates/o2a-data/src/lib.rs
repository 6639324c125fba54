//! Video input: where data live (the search path `O2A_DATA`, `data/`,
//! `../shared/data`), clips read from folders of numbered frames, and labelled
//! datasets laid out as `<root>/<class>/<video>/`.

pub mod clip;
pub mod dataset;
pub mod manifest;
pub mod search;
pub mod ucf101;
pub mod video;

pub use clip::{Clip, read_frame_folder};
pub use dataset::{LabelledVideo, list_labelled};
pub use search::find_data;
pub use video::{read_video, write_video};

#[derive(Debug, thiserror::Error)]
pub enum DataError {
    #[error("{path}: {source}")]
    Io {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: no frames (expected image files such as 000.png, 001.png, ...)")]
    NoFrames { path: std::path::PathBuf },
    #[error("{path}: cannot decode image: {message}")]
    BadImage {
        path: std::path::PathBuf,
        message: String,
    },
    #[error(
        "{path}: frame is {got_w}x{got_h} but the first frame of the clip is {want_w}x{want_h}"
    )]
    FrameSize {
        path: std::path::PathBuf,
        got_w: u32,
        got_h: u32,
        want_w: u32,
        want_h: u32,
    },
    #[error("video {path}: {message}")]
    Video {
        path: std::path::PathBuf,
        message: String,
    },
    #[error(
        "dataset '{name}' not found; looked in: {searched}. Set O2A_DATA to the folder that holds it"
    )]
    NotFound { name: String, searched: String },
    #[error("manifest {path}: {message}")]
    Manifest {
        path: std::path::PathBuf,
        message: String,
    },
    #[error("{root}: class folder '{class}' is missing (classes present: {present})")]
    MissingClass {
        root: std::path::PathBuf,
        class: String,
        present: String,
    },
    #[error(
        "{dir}: the class folder holds no videos (frame folders or video files); add its videos or drop the class from data.classes"
    )]
    EmptyClass { dir: std::path::PathBuf },
}

impl DataError {
    /// Wraps an I/O error with the path it concerns (`.map_err(DataError::io(p))`).
    pub fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |source| Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// The entries of `dir` (unsorted), with errors naming the folder.
pub(crate) fn read_dir_paths(dir: &std::path::Path) -> Result<Vec<std::path::PathBuf>, DataError> {
    let io = |source| DataError::Io {
        path: dir.to_path_buf(),
        source,
    };
    std::fs::read_dir(dir)
        .map_err(io)?
        .map(|e| e.map(|e| e.path()).map_err(io))
        .collect()
}
