//! Located validation errors for the resolution of a layered file: the
//! owner of a section checks its values and reports through a [`Resolver`],
//! which names the file, line and column that wrote the key.

use super::*;
use std::fmt;
use std::path::{Path, PathBuf};

use crate::locate::{LineCol, locate};

/// Builds located validation errors: the key is looked up in the child file
/// first, then its base; a key that came from `--set` says so.
pub struct Resolver<'a> {
    pub files: &'a [SourceFile],
    pub main: &'a Path,
    pub sets: &'a [String],
}

impl Resolver<'_> {
    /// The first file (the main one, then its base) that writes `field`,
    /// and where.
    pub fn written_in(&self, field: &str) -> Option<(&Path, LineCol)> {
        let segs: Vec<&str> = field.split('.').collect();
        self.files
            .iter()
            .find_map(|f| locate(&f.text, &segs).map(|lc| (f.path.as_path(), lc)))
    }

    /// Whether a `--set` gives `field`.
    pub fn from_set(&self, field: &str) -> bool {
        self.sets
            .iter()
            .any(|s| s.split_once('=').is_some_and(|(k, _)| k == field))
    }

    pub fn at(&self, field: &str) -> Location {
        // A `--set` overrides the files, so its value is the one at fault.
        if self.from_set(field) {
            return Location {
                file: PathBuf::from(format!("--set {field}")),
                line_col: None,
            };
        }
        if let Some((file, lc)) = self.written_in(field) {
            return Location {
                file: file.to_path_buf(),
                line_col: Some(lc),
            };
        }
        Location {
            file: if self.from_set(field) {
                PathBuf::from(format!("--set {field}"))
            } else {
                self.main.to_path_buf()
            },
            line_col: None,
        }
    }

    /// A path written at `field`, resolved against the folder of the file
    /// that writes it (an `extends:` base's paths stay relative to the
    /// base); a `--set` value or an unlocated field resolves against the
    /// main file's folder. Absolute paths stay as they are.
    pub fn path(&self, field: &str, p: &str) -> PathBuf {
        let p = PathBuf::from(p);
        if p.is_absolute() {
            return p;
        }
        let file = match self.written_in(field) {
            Some((file, _)) if !self.from_set(field) => file,
            _ => self.main,
        };
        file.parent().unwrap_or(Path::new(".")).join(p)
    }

    pub fn invalid(&self, field: &str, message: impl Into<String>) -> ConfigError {
        ConfigError::Invalid {
            field: field.to_string(),
            at: self.at(field),
            message: message.into(),
        }
    }

    pub fn missing(&self, field: &str, fix: impl Into<String>) -> ConfigError {
        ConfigError::Missing {
            field: field.to_string(),
            file: self.main.to_path_buf(),
            fix: fix.into(),
        }
    }

    pub fn range<T: PartialOrd + fmt::Display + Copy>(
        &self,
        field: &str,
        v: T,
        lo: T,
        hi: T,
    ) -> Result<T, ConfigError> {
        if v < lo || v > hi {
            return Err(self.invalid(field, format!("{v} is out of range; expected {lo} to {hi}")));
        }
        Ok(v)
    }
}
