//! Dataset paths as reports name them, the same on every machine.

use std::path::Path;

/// A dataset folder as reports name it, the same on every machine: a path
/// through a `data` folder (the data search path: `O2A_DATA`, `data/`,
/// `../shared/data`) becomes the part after it (`thesis-demos`,
/// `synth-lmd/reach`); any other path is kept.
pub fn portable_data_path(p: &Path) -> String {
    let parts: Vec<String> = p
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    match parts.iter().rposition(|c| c == "data") {
        Some(i) if i + 1 < parts.len() && p.is_absolute() => parts[i + 1..].join("/"),
        _ => p.display().to_string(),
    }
}

/// `text` with every absolute path through a `data` folder written as
/// [`portable_data_path`] does (for tables written before runs did it).
pub fn portable_paths(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find('/') {
        let starts_token = i == 0 || rest[..i].ends_with([' ', '(', '`', '\n', '\t']);
        out.push_str(&rest[..i]);
        let end = rest[i..]
            .find([' ', ',', ';', ')', '`', '\'', '"', '\n', '\t'])
            .map_or(rest.len(), |e| i + e);
        let token = &rest[i..end];
        if starts_token {
            out.push_str(&portable_data_path(Path::new(token)));
        } else {
            out.push_str(token);
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_paths_lose_their_machine_prefix_and_other_text_stays() {
        assert_eq!(
            portable_data_path(Path::new("/work/shared/data/thesis-demos")),
            "thesis-demos"
        );
        assert_eq!(
            portable_data_path(Path::new("/home/u/o2a/data/synth-lmd/reach")),
            "synth-lmd/reach"
        );
        assert_eq!(portable_data_path(Path::new("data/x")), "data/x");
        assert_eq!(portable_data_path(Path::new("/opt/videos")), "/opt/videos");
        assert_eq!(
            portable_paths(
                "Data: 9 videos from /work/shared/data/thesis-demos (real), see a/b and (/x/data/synth-lmd)."
            ),
            "Data: 9 videos from thesis-demos (real), see a/b and (synth-lmd)."
        );
        assert_eq!(portable_paths("no paths, 1/2 here"), "no paths, 1/2 here");
    }
}
