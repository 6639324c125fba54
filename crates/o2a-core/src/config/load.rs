//! Loading: reading and parsing each file with located errors, `extends:`,
//! merging and `--set`, for any layered YAML file (experiment files, and
//! through [`parse_located`] sweep files). What a file means is its owner's:
//! `o2a-experiment` resolves the merged raw experiment.

use super::*;
use std::path::{Path, PathBuf};

use crate::locate::{LineCol, locate};

/// One parsed file: its text (to locate keys) and its YAML value.
pub struct SourceFile {
    pub path: PathBuf,
    pub text: String,
    pub value: yaml_serde::Value,
}

/// Reads `path`, checks its syntax, then parses it on its own as a `T`, so
/// unknown keys and wrong types are located in this file.
fn read_source<T: serde::de::DeserializeOwned + Default>(
    path: &Path,
) -> Result<SourceFile, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(ConfigError::io(path))?;
    // Syntax first, so a broken document is not reported as a type error.
    let value = yaml_serde::from_str::<yaml_serde::Value>(&text).map_err(|e| syntax(path, &e))?;
    parse_located::<T>(path, &text)?;
    Ok(SourceFile {
        path: path.to_path_buf(),
        text,
        value,
    })
}

/// The base file a parsed file names in `extends:` (its type was checked
/// by the file's own parse).
fn extends_of(value: &yaml_serde::Value) -> Option<String> {
    value
        .get("extends")
        .and_then(|v| v.as_str())
        .map(str::to_owned)
}

/// A YAML syntax error, located.
fn syntax(path: &Path, e: &yaml_serde::Error) -> ConfigError {
    ConfigError::Syntax {
        at: Location {
            file: path.to_path_buf(),
            line_col: e.location().map(|l| LineCol {
                line: l.line(),
                column: l.column(),
            }),
        },
        message: strip_location(&e.to_string()),
    }
}

/// `text` (the file at `path`) as a `T`, with the located errors of
/// experiment files (unknown keys with a suggestion, wrong types, each with
/// file:line:column and field path): for the project's other YAML files
/// (sweep files). An empty file is `T::default()`.
pub fn parse_located<T: serde::de::DeserializeOwned + Default>(
    path: &Path,
    text: &str,
) -> Result<T, ConfigError> {
    if text.trim().is_empty() {
        return Ok(T::default());
    }
    // Syntax first, so a broken document is not reported as a type error.
    if let Err(e) = yaml_serde::from_str::<yaml_serde::Value>(text) {
        return Err(syntax(path, &e));
    }
    let de = yaml_serde::Deserializer::from_str(text);
    serde_path_to_error::deserialize::<_, T>(de)
        .map_err(|e| classify(path, text, e.path().to_string(), e.inner()))
}

pub(super) fn classify(
    path: &Path,
    text: &str,
    field_path: String,
    e: &yaml_serde::Error,
) -> ConfigError {
    let message = strip_location(&e.to_string());
    let line_col = e.location().map(|l| LineCol {
        line: l.line(),
        column: l.column(),
    });
    let at = Location {
        file: path.to_path_buf(),
        line_col,
    };
    if let Some((field, expected)) = parse_unknown_field(&message) {
        // serde_path_to_error's path ends at the unknown key itself.
        let parent = match field_path.rsplit_once('.') {
            Some((p, last)) if last == field => p.to_string(),
            None if field_path == field || field_path == "." || field_path.is_empty() => {
                "(top level)".to_string()
            }
            _ => field_path.clone(),
        };
        let at = if at.line_col.is_some() {
            at
        } else {
            Location {
                file: path.to_path_buf(),
                line_col: locate(text, &field_path.split('.').collect::<Vec<_>>()),
            }
        };
        return ConfigError::UnknownField {
            hint: suggestion(&field, &expected),
            field,
            parent,
            at,
        };
    }
    if message.starts_with("invalid type")
        || message.starts_with("invalid value")
        || message.starts_with("unknown variant")
        || message.starts_with("invalid length")
    {
        return ConfigError::WrongType {
            field: field_path,
            at,
            message,
        };
    }
    ConfigError::Syntax { at, message }
}

/// `a.b: foo at line 3 column 4` -> `foo` (yaml_serde prefixes nested errors
/// with their path; we report the path separately).
pub(super) fn strip_location(msg: &str) -> String {
    let msg = match msg.rfind(" at line ") {
        Some(i) => &msg[..i],
        None => msg,
    };
    match msg.split_once(": ") {
        Some((prefix, rest))
            if !prefix.is_empty()
                && prefix
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_.[]".contains(c)) =>
        {
            rest.to_string()
        }
        _ => msg.to_string(),
    }
}

/// Parses serde's `unknown field `x`, expected one of `a`, `b`` message.
pub(super) fn parse_unknown_field(msg: &str) -> Option<(String, Vec<String>)> {
    let rest = msg.strip_prefix("unknown field `")?;
    let end = rest.find('`')?;
    let field = rest[..end].to_string();
    let expected = rest[end + 1..]
        .split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, s)| s.to_string())
        .collect();
    Some((field, expected))
}

/// The nearest valid key for a typo, or the list of valid keys.
pub fn suggestion(field: &str, expected: &[String]) -> String {
    let best = expected
        .iter()
        .map(|k| (strsim::damerau_levenshtein(field, k), k))
        .min_by_key(|(d, _)| *d);
    match best {
        Some((d, k)) if d <= (field.len().max(3) / 3).max(2) => format!(", did you mean '{k}'?"),
        _ if expected.is_empty() => String::new(),
        _ => format!(
            "; valid keys are {}",
            expected
                .iter()
                .map(|k| format!("'{k}'"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Loads a layered file: `path` and the base its `extends:` names (one
/// level), merged, then the `--set` overrides applied, deserialised as a
/// `T` with located errors. Returns the raw value and the files it came
/// from (the main file first), for the owner to resolve with a [`Resolver`].
///
/// `sets` are `key.path=value` overrides (the CLI's `--set`), applied after
/// `extends:` merging; values are parsed as YAML scalars (`10`, `1e-4`, `[a, b]`).
pub fn load_layered<T: serde::de::DeserializeOwned + Default>(
    path: &Path,
    sets: &[String],
) -> Result<(T, Vec<SourceFile>), ConfigError> {
    let child = read_source::<T>(path)?;
    let mut files = vec![];
    let mut merged = child.value.clone();
    if let Some(base_rel) = extends_of(&child.value) {
        let base_path = path.parent().unwrap_or(Path::new(".")).join(base_rel);
        let base = read_source::<T>(&base_path)?;
        if extends_of(&base.value).is_some() {
            return Err(ConfigError::NestedExtends {
                file: path.to_path_buf(),
                base: base_path,
            });
        }
        merged = deep_merge(base.value.clone(), merged);
        files.push(base);
    }
    files.insert(0, child);
    for arg in sets {
        apply_set(&mut merged, arg)?;
    }
    if let yaml_serde::Value::Mapping(m) = &mut merged {
        m.remove("extends");
    }
    let raw: T = serde_path_to_error::deserialize(merged).map_err(|e| {
        let field = e.path().to_string();
        // `a.b[0]` as the dotted path the locator and `--set` use (`a.b.0`).
        let dotted = field.replace('[', ".").replace(']', "");
        let by_set = sets.iter().any(|s| {
            s.split_once('=')
                .is_some_and(|(k, _)| dotted == k || dotted.starts_with(&format!("{k}.")))
        });
        if by_set {
            ConfigError::Set {
                arg: sets.join(" "),
                message: format!("field '{field}': {}", e.inner()),
            }
        } else {
            // The files wrote it (merged with their base): say which, and where.
            Resolver {
                files: &files,
                main: path,
                sets,
            }
            .invalid(&dotted, e.inner().to_string())
        }
    })?;
    Ok((raw, files))
}

fn deep_merge(base: yaml_serde::Value, over: yaml_serde::Value) -> yaml_serde::Value {
    use yaml_serde::Value;
    match (base, over) {
        (Value::Mapping(mut b), Value::Mapping(o)) => {
            for (k, v) in o {
                let merged = match b.remove(&k) {
                    Some(bv) => deep_merge(bv, v),
                    None => v,
                };
                b.insert(k, merged);
            }
            Value::Mapping(b)
        }
        (_, o) => o,
    }
}

fn apply_set(root: &mut yaml_serde::Value, arg: &str) -> Result<(), ConfigError> {
    use yaml_serde::Value;
    let err = |message: String| ConfigError::Set {
        arg: arg.to_string(),
        message,
    };
    let (key, val) = arg.split_once('=').ok_or_else(|| {
        err("expected key.path=value, e.g. --set analysis.kmeans.n_init=5".into())
    })?;
    let keys: Vec<&str> = key.split('.').collect();
    if keys.iter().any(|k| k.is_empty()) {
        return Err(err(format!("empty segment in key path '{key}'")));
    }
    if val.trim().is_empty() {
        return Err(err(format!(
            "empty value for '{key}'; give one (e.g. {key}=3), or {key}=null to drop the key"
        )));
    }
    let value: Value =
        yaml_serde::from_str(val).map_err(|e| err(format!("value is not YAML: {e}")))?;
    if matches!(root, Value::Null) {
        *root = Value::Mapping(Default::default());
    }
    let mut cur = root;
    for (i, k) in keys.iter().enumerate() {
        let Value::Mapping(map) = cur else {
            return Err(err(format!(
                "'{}' is not a mapping, cannot set '{k}' inside it",
                keys[..i].join(".")
            )));
        };
        let kv = Value::String((*k).to_string());
        if i + 1 == keys.len() {
            map.insert(kv, value);
            return Ok(());
        }
        cur = map
            .entry(kv)
            .or_insert_with(|| Value::Mapping(Default::default()));
    }
    Ok(())
}
