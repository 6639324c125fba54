//! UCF101's layout and splits, for users who have the dataset
//! (`data_manifests/ucf101.yaml`): `UCF-101/<Class>/v_<Class>_gGG_cCC.avi`
//! and `ucfTrainTestlist/{classInd.txt, trainlistNN.txt, testlistNN.txt}`.
//!
//! - `classInd.txt`: `1 ApplyEyeMakeup` (1-based ids, in class order);
//! - `trainlistNN.txt`: `ApplyEyeMakeup/v_ApplyEyeMakeup_g08_c01.avi 1`;
//! - `testlistNN.txt`: `ApplyEyeMakeup/v_ApplyEyeMakeup_g01_c01.avi` (no id).
//!
//! The thesis instead drew a random 9,990/3,330 train/test split (Table 3.3);
//! [`Ucf101Split::ThesisRandom`] draws one from a seed (75% of the clips for
//! training, which is 9,990 of 13,320).

use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::DataError;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ucf101Split {
    /// The official split 1, 2 or 3.
    Official(u8),
    /// A seeded random split of every clip, 75% train (the thesis's 9,990/3,330).
    ThesisRandom { seed: u64 },
}

/// One clip of a split.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitItem {
    pub class: String,
    /// File name inside `UCF-101/<class>/`.
    pub clip: String,
    pub train: bool,
}

fn bad(path: &Path, line: usize, message: impl Into<String>) -> DataError {
    DataError::Manifest {
        path: path.to_path_buf(),
        message: format!("line {line}: {}", message.into()),
    }
}

fn read(path: &Path) -> Result<String, DataError> {
    std::fs::read_to_string(path).map_err(DataError::io(path))
}

/// The class names of `classInd.txt`, in id order.
pub fn read_class_ind(path: &Path) -> Result<Vec<String>, DataError> {
    let mut classes = Vec::new();
    for (i, line) in read(path)?.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let (id, name) = line
            .split_once(' ')
            .ok_or_else(|| bad(path, i + 1, "expected '<id> <ClassName>'"))?;
        let id: usize = id
            .parse()
            .map_err(|_| bad(path, i + 1, format!("'{id}' is not a class id")))?;
        if id != classes.len() + 1 {
            return Err(bad(
                path,
                i + 1,
                format!(
                    "class id {id} out of order (expected {})",
                    classes.len() + 1
                ),
            ));
        }
        classes.push(name.trim().to_string());
    }
    Ok(classes)
}

fn parse_list(
    path: &Path,
    classes: &[String],
    with_id: bool,
    train: bool,
) -> Result<Vec<SplitItem>, DataError> {
    let mut out = Vec::new();
    for (i, line) in read(path)?.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let mut parts = line.split_whitespace();
        let file = parts.next().unwrap_or_default();
        let (class, clip) = file
            .split_once('/')
            .ok_or_else(|| bad(path, i + 1, format!("'{file}' is not <Class>/<file>.avi")))?;
        let Some(ci) = classes.iter().position(|c| c == class) else {
            return Err(bad(
                path,
                i + 1,
                format!("class '{class}' is not in classInd.txt"),
            ));
        };
        if with_id {
            let id: usize = parts
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| bad(path, i + 1, "missing class id after the file name"))?;
            if id != ci + 1 {
                return Err(bad(
                    path,
                    i + 1,
                    format!("id {id} but '{class}' is class {} in classInd.txt", ci + 1),
                ));
            }
        }
        out.push(SplitItem {
            class: class.to_string(),
            clip: clip.to_string(),
            train,
        });
    }
    Ok(out)
}

/// The clips of `split` under `root` (holding `UCF-101/` and `ucfTrainTestlist/`),
/// and the class names in id order.
pub fn read_split(
    root: &Path,
    split: Ucf101Split,
) -> Result<(Vec<SplitItem>, Vec<String>), DataError> {
    let lists = root.join("ucfTrainTestlist");
    let classes = read_class_ind(&lists.join("classInd.txt"))?;
    let items = match split {
        Ucf101Split::Official(n) => {
            if !(1..=3).contains(&n) {
                return Err(DataError::Manifest {
                    path: lists.clone(),
                    message: format!("official split {n} does not exist (1, 2 or 3)"),
                });
            }
            let mut v = parse_list(
                &lists.join(format!("trainlist0{n}.txt")),
                &classes,
                true,
                true,
            )?;
            v.extend(parse_list(
                &lists.join(format!("testlist0{n}.txt")),
                &classes,
                false,
                false,
            )?);
            v
        }
        Ucf101Split::ThesisRandom { seed } => {
            let videos = root.join("UCF-101");
            let mut all = Vec::new();
            for c in &classes {
                let mut files: Vec<PathBuf> = crate::read_dir_paths(&videos.join(c))?
                    .into_iter()
                    .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("avi")))
                    .collect();
                files.sort();
                all.extend(files.into_iter().map(|p| {
                    SplitItem {
                        class: c.clone(),
                        clip: p
                            .file_name()
                            .map(|n| n.to_string_lossy().into_owned())
                            .unwrap_or_default(),
                        train: false,
                    }
                }));
            }
            let mut order: Vec<usize> = (0..all.len()).collect();
            order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
            let n_train = (all.len() * 3).div_ceil(4);
            for &i in &order[..n_train] {
                all[i].train = true;
            }
            all
        }
    };
    Ok((items, classes))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fake(root: &Path) {
        let lists = root.join("ucfTrainTestlist");
        std::fs::create_dir_all(&lists).unwrap();
        std::fs::write(lists.join("classInd.txt"), "1 ApplyEyeMakeup\n2 Archery\n").unwrap();
        std::fs::write(
            lists.join("trainlist01.txt"),
            "ApplyEyeMakeup/v_ApplyEyeMakeup_g08_c01.avi 1\nArchery/v_Archery_g09_c02.avi 2\n",
        )
        .unwrap();
        std::fs::write(
            lists.join("testlist01.txt"),
            "Archery/v_Archery_g01_c01.avi\n",
        )
        .unwrap();
        for (c, n) in [("ApplyEyeMakeup", 5), ("Archery", 3)] {
            let d = root.join("UCF-101").join(c);
            std::fs::create_dir_all(&d).unwrap();
            for i in 0..n {
                std::fs::write(d.join(format!("v_{c}_g0{i}_c01.avi")), b"x").unwrap();
            }
        }
    }

    #[test]
    fn official_split_follows_the_list_conventions() {
        let dir = tempfile::tempdir().unwrap();
        fake(dir.path());
        let (items, classes) = read_split(dir.path(), Ucf101Split::Official(1)).unwrap();
        assert_eq!(classes, vec!["ApplyEyeMakeup", "Archery"]);
        assert_eq!(items.len(), 3);
        assert_eq!(items.iter().filter(|i| i.train).count(), 2);
        assert_eq!(
            items[2],
            SplitItem {
                class: "Archery".into(),
                clip: "v_Archery_g01_c01.avi".into(),
                train: false
            }
        );
        // a wrong id is refused with the line
        std::fs::write(
            dir.path().join("ucfTrainTestlist/trainlist01.txt"),
            "Archery/v_Archery_g09_c02.avi 1\n",
        )
        .unwrap();
        let e = read_split(dir.path(), Ucf101Split::Official(1))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1") && e.contains("class 2"), "{e}");
        assert!(read_split(dir.path(), Ucf101Split::Official(4)).is_err());
    }

    #[test]
    fn thesis_random_split_is_seeded_and_three_quarters_train() {
        let dir = tempfile::tempdir().unwrap();
        fake(dir.path());
        let (a, _) = read_split(dir.path(), Ucf101Split::ThesisRandom { seed: 3 }).unwrap();
        let (b, _) = read_split(dir.path(), Ucf101Split::ThesisRandom { seed: 3 }).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.len(), 8);
        assert_eq!(a.iter().filter(|i| i.train).count(), 6, "ceil(8 * 3/4)");
        // 13,320 clips give the thesis's 9,990 / 3,330
        assert_eq!((13_320usize * 3).div_ceil(4), 9_990);
    }
}
