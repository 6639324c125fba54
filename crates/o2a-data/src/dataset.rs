//! Labelled datasets laid out as `<root>/<class>/<video>/` (frame folders) or
//! `<root>/<class>/<video file>`.

use std::path::{Path, PathBuf};

use crate::DataError;
use crate::clip::frame_files;

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LabelledVideo {
    pub class: String,
    pub label: usize,
    /// `<class>/<video>`, a stable id for tables and checksums.
    pub id: String,
    pub path: PathBuf,
    /// The video's row of `<root>/meta.tsv` where the dataset has one (the
    /// generated sets: variation, split, viewpoint, completion, ...), by column.
    pub meta: std::collections::BTreeMap<String, String>,
}

/// One row of a generated set's `meta.tsv`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MetaRow {
    pub class: String,
    /// The video (or clip) folder name.
    pub video: String,
    /// The other columns, named by the header (variation, split, viewpoint, ...).
    pub fields: std::collections::BTreeMap<String, String>,
}

/// The rows of `<root>/meta.tsv` in file order (empty if there is none);
/// the first two columns are the class and the video.
pub fn read_meta(root: &Path) -> Result<Vec<MetaRow>, DataError> {
    let p = root.join("meta.tsv");
    let Ok(text) = std::fs::read_to_string(&p) else {
        return Ok(vec![]);
    };
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split('\t').collect();
    let mut out = Vec::new();
    for (i, line) in lines.enumerate() {
        let f: Vec<&str> = line.split('\t').collect();
        if f.len() != header.len() || f.len() < 2 {
            return Err(DataError::Manifest {
                path: p.clone(),
                message: format!(
                    "line {}: {} columns, the header has {}",
                    i + 2,
                    f.len(),
                    header.len()
                ),
            });
        }
        out.push(MetaRow {
            class: f[0].to_string(),
            video: f[1].to_string(),
            fields: header
                .iter()
                .zip(&f)
                .skip(2)
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect(),
        });
    }
    Ok(out)
}

fn sorted_entries(dir: &Path) -> Result<Vec<PathBuf>, DataError> {
    let mut v: Vec<PathBuf> = crate::read_dir_paths(dir)?
        .into_iter()
        .filter(|p| {
            !p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        })
        .collect();
    v.sort();
    Ok(v)
}

/// Lists the videos of `classes` (label = position in the list); with no
/// classes given, every sub-folder of `root` in name order.
pub fn list_labelled(root: &Path, classes: &[String]) -> Result<Vec<LabelledVideo>, DataError> {
    let present: Vec<String> = sorted_entries(root)?
        .into_iter()
        .filter(|p| p.is_dir())
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    let classes: Vec<String> = if classes.is_empty() {
        present.clone()
    } else {
        classes.to_vec()
    };
    let meta: std::collections::HashMap<String, MetaRow> = read_meta(root)?
        .into_iter()
        .map(|r| (format!("{}/{}", r.class, r.video), r))
        .collect();
    let mut out = Vec::new();
    for (label, class) in classes.iter().enumerate() {
        let dir = root.join(class);
        if !dir.is_dir() {
            return Err(DataError::MissingClass {
                root: root.to_path_buf(),
                class: class.clone(),
                present: present.join(", "),
            });
        }
        let before = out.len();
        for v in sorted_entries(&dir)? {
            if v.is_dir() || crate::search::is_video_file(&v) {
                let name = v
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let id = format!("{class}/{name}");
                out.push(LabelledVideo {
                    class: class.clone(),
                    label,
                    meta: meta.get(&id).map(|r| r.fields.clone()).unwrap_or_default(),
                    id,
                    path: v,
                });
            }
        }
        // An empty class would silently change K and the ARI.
        if out.len() == before {
            return Err(DataError::EmptyClass { dir });
        }
    }
    Ok(out)
}

/// sha256 of a video's bytes: of the file, or of its frame files in time order.
pub fn video_sha256(path: &Path) -> Result<String, DataError> {
    use sha2::Digest;
    let mut h = sha2::Sha256::new();
    let files = if path.is_dir() {
        frame_files(path)?
    } else {
        vec![path.to_path_buf()]
    };
    for f in files {
        h.update(std::fs::read(&f).map_err(DataError::io(&f))?);
    }
    Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

#[cfg(test)]
mod tests {

    /// An empty class folder is an error naming it (it used to be dropped,
    /// leaving K-means with one class and an ARI of 1).
    #[test]
    fn an_empty_class_folder_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path().join("reach").join("v0");
        std::fs::create_dir_all(&d).unwrap();
        image::RgbImage::new(2, 2).save(d.join("000.png")).unwrap();
        std::fs::create_dir_all(dir.path().join("push")).unwrap();
        let e = super::list_labelled(dir.path(), &["reach".into(), "push".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("push: the class folder holds no videos"), "{e}");
    }

    #[test]
    fn meta_tsv_rows_reach_the_videos() {
        let dir = tempfile::tempdir().unwrap();
        for v in ["00_normal", "01_viewpoint"] {
            let d = dir.path().join("push").join(v);
            std::fs::create_dir_all(&d).unwrap();
            image::RgbImage::new(2, 2).save(d.join("000.png")).unwrap();
        }
        std::fs::write(
            dir.path().join("meta.tsv"),
            "class\tvideo\tvariation\tframes\tcompletion\n\
             push\t00_normal\tnormal\t1\t0.9\n\
             push\t01_viewpoint\tviewpoint\t1\t0.8\n",
        )
        .unwrap();
        let v = list_labelled(dir.path(), &[]).unwrap();
        assert_eq!(v[1].meta["variation"], "viewpoint");
        assert_eq!(v[0].meta["completion"], "0.9");
        std::fs::write(
            dir.path().join("meta.tsv"),
            "class\tvideo\tvariation\npush\t00_normal\n",
        )
        .unwrap();
        let e = list_labelled(dir.path(), &[]).unwrap_err().to_string();
        assert!(e.contains("meta.tsv") && e.contains("line 2"), "{e}");
    }

    use super::*;

    #[test]
    fn thesis_demos_list_as_reach_and_push() {
        let Some(root) = crate::search::thesis_demos_for_tests() else {
            return;
        };
        let v = list_labelled(&root, &["reach".into(), "push".into()]).unwrap();
        // thesis-demos/README.md: 4 reach videos, 5 push videos.
        assert_eq!(v.iter().filter(|x| x.label == 0).count(), 4);
        assert_eq!(v.iter().filter(|x| x.label == 1).count(), 5);
        assert_eq!(v[0].id, "reach/gripper_0deg");
        let err = list_labelled(&root, &["reach_push".into()])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("'reach_push' is missing") && err.contains("push, reach"),
            "{err}"
        );
    }

    #[test]
    fn checksum_changes_with_content() {
        let d = tempfile::tempdir().unwrap();
        image::RgbImage::new(2, 2)
            .save(d.path().join("0.png"))
            .unwrap();
        let a = video_sha256(d.path()).unwrap();
        image::RgbImage::from_pixel(2, 2, image::Rgb([1, 2, 3]))
            .save(d.path().join("0.png"))
            .unwrap();
        assert_ne!(a, video_sha256(d.path()).unwrap());
        assert_eq!(a.len(), 64);
    }
}
