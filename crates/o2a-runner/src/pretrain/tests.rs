//! Unit tests of `pretrain.rs`.

use super::*;

#[test]
fn labels_come_from_the_named_column_as_unordered_sets() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("meta.tsv"),
        "class\tclip\tsplit\tshapes\n\
         bounce\tb0\ttrain\tbox\n\
         spin\ts0\ttest\tsphere+box\n\
         bounce\tb1\ttrain\tbox+sphere\n\
         spin\ts1\ttrain\tsphere\n",
    )
    .unwrap();
    let (rows, labels) = read_split(tmp.path(), "shapes").unwrap();
    assert_eq!(labels, ["box", "box+sphere", "sphere"]);
    let got: Vec<(&str, &str, &str)> = rows
        .iter()
        .map(|r| (r.class.as_str(), r.clip.as_str(), r.label.as_str()))
        .collect();
    assert_eq!(
        got,
        [
            ("bounce", "b0", "box"),
            ("spin", "s0", "box+sphere"),
            ("bounce", "b1", "box+sphere"),
            ("spin", "s1", "sphere"),
        ]
    );
    let (_, classes) = read_split(tmp.path(), "class").unwrap();
    assert_eq!(classes, ["bounce", "spin"]);
    let err = read_split(tmp.path(), "colour").err().unwrap().to_string();
    assert!(
        err.contains("colour") && err.contains("pretrain.label"),
        "{err}"
    );
}
