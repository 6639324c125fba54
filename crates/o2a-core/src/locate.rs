//! Finds where a dotted field path (`analysis.kmeans.tol`) is written in a
//! plain block-style YAML file, so validation errors raised after
//! deserialisation can still name a line and column.
//!
//! Experiment files are plain YAML by convention (no tags, block style), so
//! an indentation walk suffices; flow-style mappings are not searched and
//! simply yield no location.

/// A 1-based line and column in a source file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LineCol {
    pub line: usize,
    pub column: usize,
}

/// Returns the position of the last key of `path` in `text`, if found.
/// Sequence indices in the path (`layers.2`) locate the `-` item.
pub fn locate(text: &str, path: &[&str]) -> Option<LineCol> {
    let lines: Vec<&str> = text.lines().collect();
    let mut start = 0usize;
    let mut end = lines.len();
    let mut min_indent: Option<usize> = None; // children must be indented deeper
    let mut found = None;
    for seg in path {
        let mut hit = None;
        let mut block_indent: Option<usize> = None;
        let mut item_no = 0usize;
        for (i, raw) in lines.iter().enumerate().take(end).skip(start) {
            let line = strip_comment(raw);
            let trimmed = line.trim_start();
            if trimmed.is_empty() || trimmed.starts_with("---") {
                continue;
            }
            let indent = line.len() - trimmed.len();
            if let Some(m) = min_indent
                && indent <= m
                && !(trimmed.starts_with("- ") && indent == m)
            {
                end = i;
                break;
            }
            let bi = *block_indent.get_or_insert(indent);
            if indent != bi {
                continue;
            }
            if let Ok(idx) = seg.parse::<usize>() {
                if trimmed.starts_with('-') {
                    if item_no == idx {
                        hit = Some((i, indent));
                        break;
                    }
                    item_no += 1;
                }
            } else {
                let body = trimmed.strip_prefix("- ").unwrap_or(trimmed);
                let key = body.split(':').next().unwrap_or("").trim();
                let key = key.trim_matches(|c| c == '"' || c == '\'');
                if body.contains(':') && key == *seg {
                    let col = indent + (trimmed.len() - body.len());
                    hit = Some((i, col));
                    break;
                }
            }
        }
        let (i, col) = hit?;
        found = Some(LineCol {
            line: i + 1,
            column: col + 1,
        });
        start = i + 1;
        min_indent = Some(col);
    }
    found
}

fn strip_comment(line: &str) -> &str {
    // A '#' starts a comment at line start or after whitespace (YAML 1.2).
    let bytes = line.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'#' && (i == 0 || bytes[i - 1].is_ascii_whitespace()) {
            return &line[..i];
        }
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "name: x\n# analysis: not this\nanalysis:\n  kmeans:\n    n_init: 10\n    tol: 1e-4\n  layers:\n    - pool5\n    - fc6\nseed: 3\n";

    #[test]
    fn nested_keys_and_items() {
        assert_eq!(locate(DOC, &["name"]), Some(LineCol { line: 1, column: 1 }));
        assert_eq!(
            locate(DOC, &["analysis", "kmeans", "tol"]),
            Some(LineCol { line: 6, column: 5 })
        );
        assert_eq!(
            locate(DOC, &["analysis", "layers", "1"]),
            Some(LineCol { line: 9, column: 5 })
        );
        assert_eq!(
            locate(DOC, &["seed"]),
            Some(LineCol {
                line: 10,
                column: 1
            })
        );
        assert_eq!(locate(DOC, &["analysis", "seed"]), None);
    }
}
