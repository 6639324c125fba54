//! ARCHITECTURE.md's "may depend on" column is the workspace's real
//! dependency graph: each crate's o2a dependencies, as `cargo metadata`
//! reports them, are exactly the ones the table lists.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

fn workspace() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// crate -> its o2a dependencies, from `cargo metadata --no-deps`.
fn cargo_graph() -> BTreeMap<String, BTreeSet<String>> {
    let out = std::process::Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--no-deps",
            "--format-version",
            "1",
            "--offline",
        ])
        .current_dir(workspace())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .unwrap()
                .iter()
                // normal dependencies only: dev-dependencies are not layering
                .filter(|d| d["kind"].is_null())
                .filter_map(|d| d["name"].as_str())
                .filter(|n| *n == "o2a" || n.starts_with("o2a-"))
                .map(String::from)
                .collect();
            (p["name"].as_str().unwrap().to_string(), deps)
        })
        .collect()
}

/// crate -> the o2a crates its row allows, from ARCHITECTURE.md's table.
fn documented_graph(text: &str) -> BTreeMap<String, BTreeSet<String>> {
    let mut rows = BTreeMap::new();
    for line in text.lines().filter(|l| l.starts_with("| `o2a")) {
        let cells: Vec<&str> = line.trim_matches('|').split(" | ").collect();
        assert_eq!(cells.len(), 3, "ARCHITECTURE.md row with 3 cells: {line}");
        let name = cells[0].trim().trim_matches('`').to_string();
        let may = cells[2].trim();
        let deps: BTreeSet<String> = if may == "—" || may == "all of the above" {
            BTreeSet::new()
        } else {
            may.split(',')
                .map(|d| d.trim().trim_matches('`').to_string())
                .collect()
        };
        rows.insert(name, (may == "all of the above", deps));
    }
    // "all of the above": every crate listed before it
    let names: Vec<String> = text
        .lines()
        .filter(|l| l.starts_with("| `o2a"))
        .map(|l| {
            l.trim_matches('|')
                .split(" | ")
                .next()
                .unwrap()
                .trim()
                .trim_matches('`')
                .to_string()
        })
        .collect();
    rows.into_iter()
        .map(|(name, (all, deps))| {
            if all {
                let i = names.iter().position(|n| *n == name).unwrap();
                (name, names[..i].iter().cloned().collect())
            } else {
                (name, deps)
            }
        })
        .collect()
}

#[test]
fn architecture_table_matches_cargo_metadata() {
    let text = std::fs::read_to_string(workspace().join("ARCHITECTURE.md")).unwrap();
    let documented = documented_graph(&text);
    let real = cargo_graph();
    assert_eq!(
        documented.keys().collect::<Vec<_>>(),
        real.keys().collect::<Vec<_>>(),
        "ARCHITECTURE.md lists other crates than the workspace has"
    );
    for (name, deps) in &real {
        assert_eq!(
            &documented[name], deps,
            "{name}: ARCHITECTURE.md says it may depend on {:?}, Cargo.toml says {:?}",
            documented[name], deps
        );
    }
}

#[test]
fn the_table_parser_reads_all_of_the_above_and_none() {
    let t = "| `o2a-a` | x | — |\n| `o2a-b` | y | `o2a-a` |\n| `o2a` | z | all of the above |\n";
    let g = documented_graph(t);
    assert!(g["o2a-a"].is_empty());
    assert_eq!(g["o2a-b"], BTreeSet::from(["o2a-a".to_string()]));
    assert_eq!(g["o2a"].len(), 2);
}
