//! Numeric overrides by dotted path: `operating.speed_rpm`, `faults.rub[0].k_r`,
//! `pedestals[0].support.kf2`, `bearings[1].speeds_rpm[2]`.
//!
//! The model is parsed, written back as its canonical TOML tree (so fields
//! left at their defaults can be overridden too), the listed numbers are
//! replaced, and the result is deserialised and validated as a whole (error
//! positions refer to the original text). Aliases, used only when the literal
//! path does not exist:
//! - `speed` → `operating.speed_rpm`;
//! - `rub.<field>` → `faults.rub[i].<field>` when exactly one rub has it;
//! - `looseness.<field>` → `pedestals[i].support.<field>` of the one
//!   looseness support;
//! - `<head>.<field>` → the one numeric path that has a segment `<head>` and
//!   ends in `.<field>`; a bare `<field>` → the one path ending in it.

use crate::error::ModelError;
use crate::schema::Model;
use crate::spans::SpanIndex;
use crate::validate::{validate, Checker};
use toml::{Table, Value};

/// One segment of a field path.
#[derive(Clone, Debug, PartialEq)]
enum Seg {
    Key(String),
    Index(usize),
}

fn split_path(path: &str) -> Option<Vec<Seg>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() {
            return None;
        }
        out.push(Seg::Key(key.to_string()));
        while let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']')?;
            out.push(Seg::Index(r[..end].parse().ok()?));
            rest = &r[end + 1..];
        }
        if !rest.is_empty() {
            return None;
        }
    }
    Some(out)
}

fn collect(v: &Value, path: String, out: &mut Vec<String>) {
    match v {
        Value::Integer(_) | Value::Float(_) => out.push(path),
        Value::Table(t) => {
            for (k, v) in t {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                collect(v, p, out);
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                collect(v, format!("{path}[{i}]"), out);
            }
        }
        _ => {}
    }
}

/// Every numeric field path of a model's canonical TOML tree.
pub fn numeric_paths(model: &Model) -> Result<Vec<String>, ModelError> {
    let table = Table::try_from(model).map_err(|e| ModelError::Serialize(e.to_string()))?;
    let mut out = Vec::new();
    collect(&Value::Table(table), String::new(), &mut out);
    Ok(out)
}

fn get_mut<'a>(table: &'a mut Table, segs: &[Seg]) -> Option<&'a mut Value> {
    let (first, rest) = segs.split_first()?;
    let Seg::Key(k) = first else { return None };
    let mut cur = table.get_mut(k)?;
    for s in rest {
        cur = match (s, cur) {
            (Seg::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (Seg::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

fn strip_indices(p: &str) -> Vec<String> {
    split_path(p)
        .unwrap_or_default()
        .into_iter()
        .filter_map(|s| match s {
            Seg::Key(k) => Some(k),
            Seg::Index(_) => None,
        })
        .collect()
}

pub(crate) fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

fn suggestions(path: &str, paths: &[String]) -> Vec<String> {
    let last = path.rsplit('.').next().unwrap_or(path);
    let mut scored: Vec<(usize, &String)> = paths
        .iter()
        .map(|p| {
            let plast = p.rsplit('.').next().unwrap_or(p);
            (levenshtein(path, p).min(levenshtein(last, plast) + 2), p)
        })
        .collect();
    scored.sort();
    scored.into_iter().take(5).map(|(_, p)| p.clone()).collect()
}

/// Resolves a requested path (literal or alias) to an existing numeric path.
fn resolve(
    path: &str,
    paths: &[String],
    table: &Table,
    source: &str,
) -> Result<String, ModelError> {
    let err = |message: String, sugg: Vec<String>| ModelError::Override {
        source_name: source.to_string(),
        path: path.to_string(),
        message,
        suggestions: sugg,
    };
    if paths.iter().any(|p| p == path) {
        return Ok(path.to_string());
    }
    if path == "speed" || path == "speed_rpm" {
        return Ok("operating.speed_rpm".to_string());
    }
    let candidates: Vec<String> = match path.split_once('.') {
        Some(("looseness", field)) => {
            let pedestals = table.get("pedestals").and_then(Value::as_array);
            paths
                .iter()
                .filter(|p| {
                    p.ends_with(&format!(".support.{field}"))
                        && split_path(p)
                            .and_then(|s| match s.get(1) {
                                Some(Seg::Index(i)) => Some(*i),
                                _ => None,
                            })
                            .and_then(|i| pedestals?.get(i)?.get("support")?.get("law")?.as_str())
                            == Some("looseness")
                })
                .cloned()
                .collect()
        }
        Some((head, field)) => paths
            .iter()
            .filter(|p| {
                let keys = strip_indices(p);
                p.ends_with(&format!(".{field}")) && keys.iter().rev().skip(1).any(|k| k == head)
            })
            .cloned()
            .collect(),
        None => paths
            .iter()
            .filter(|p| p.ends_with(&format!(".{path}")))
            .cloned()
            .collect(),
    };
    match candidates.len() {
        1 => Ok(candidates[0].clone()),
        0 => {
            let exists_non_numeric = split_path(path)
                .map(|s| {
                    let mut t = table.clone();
                    get_mut(&mut t, &s).is_some()
                })
                .unwrap_or(false);
            let msg = if exists_non_numeric {
                "is not a numeric field".to_string()
            } else {
                "no such numeric field in this model".to_string()
            };
            Err(err(msg, suggestions(path, paths)))
        }
        _ => Err(err(
            format!("ambiguous alias: matches {}", candidates.join(", ")),
            Vec::new(),
        )),
    }
}

/// Parses `text`, sets each `(path, value)` and validates the result.
///
/// A path that does not exist, is not numeric, is ambiguous, or would put a
/// non-integral value into an integer field gives [`ModelError::Override`]
/// listing nearby valid paths.
pub fn apply_overrides<S: AsRef<str>>(
    text: &str,
    source_name: &str,
    overrides: &[(S, f64)],
) -> Result<Model, ModelError> {
    let spans = SpanIndex::new(text);
    let model: Model =
        toml::from_str(text).map_err(|e| crate::parse_error(&e, source_name, &spans))?;
    let mut table = Table::try_from(&model).map_err(|e| ModelError::Serialize(e.to_string()))?;
    let paths = numeric_paths(&model)?;
    for (path, value) in overrides {
        let path = path.as_ref().trim();
        let resolved = resolve(path, &paths, &table, source_name)?;
        let err = |message: String| ModelError::Override {
            source_name: source_name.to_string(),
            path: path.to_string(),
            message,
            suggestions: Vec::new(),
        };
        let segs = split_path(&resolved).ok_or_else(|| err("malformed path".to_string()))?;
        let slot = get_mut(&mut table, &segs).ok_or_else(|| err("no such field".to_string()))?;
        match slot {
            Value::Integer(_) => {
                if value.fract() != 0.0 || !value.is_finite() || value.abs() > 9.0e15 {
                    return Err(err(format!(
                        "{resolved} is an integer field; {value} is not an integer"
                    )));
                }
                *slot = Value::Integer(*value as i64);
            }
            Value::Float(_) => *slot = Value::Float(*value),
            _ => return Err(err(format!("{resolved} is not a numeric field"))),
        }
    }
    let model: Model = Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| ModelError::Parse {
            location: Box::new(crate::Location::unknown(source_name)),
            path: String::new(),
            message: e.message().lines().next().unwrap_or("").to_string(),
        })?;
    validate(&model, &Checker::new(source_name, &spans))?;
    Ok(model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_paths() {
        assert_eq!(
            split_path("a.b[2].c"),
            Some(vec![
                Seg::Key("a".into()),
                Seg::Key("b".into()),
                Seg::Index(2),
                Seg::Key("c".into())
            ])
        );
        assert_eq!(split_path("a..b"), None);
        assert_eq!(split_path("a[x]"), None);
    }

    #[test]
    fn levenshtein_basic() {
        assert_eq!(levenshtein("kitten", "sitting"), 3);
        assert_eq!(levenshtein("", "ab"), 2);
    }
}
