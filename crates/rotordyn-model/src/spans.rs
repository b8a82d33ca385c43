//! Source positions of model-file fields.
//!
//! The TOML text is parsed once more into `toml::de::DeTable` (which keeps the
//! byte span of every key and value); the tree is flattened into a list of
//! field paths (`bearings[1].k`, `shaft.sections[0].length`) with their spans.
//! Validation errors look a path up to get `line:column`; deserialisation
//! errors, which carry only a span, are mapped back to the nearest path.

use std::ops::Range;
use toml::de::{DeTable, DeValue};

/// One field path with the byte span of its key and of its value.
#[derive(Clone, Debug)]
struct Entry {
    path: String,
    key: Range<usize>,
    value: Range<usize>,
    /// The value, when it is a string.
    string: Option<String>,
}

/// Field paths of one source text with their byte spans.
#[derive(Clone, Debug, Default)]
pub struct SpanIndex {
    entries: Vec<Entry>,
    line_starts: Vec<usize>,
    text_len: usize,
}

impl SpanIndex {
    /// Builds the index; an unparsable text gives an index without paths
    /// (line:column of offsets still works).
    pub fn new(text: &str) -> Self {
        let mut line_starts = vec![0];
        for (i, b) in text.bytes().enumerate() {
            if b == b'\n' {
                line_starts.push(i + 1);
            }
        }
        let mut idx = SpanIndex {
            entries: Vec::new(),
            line_starts,
            text_len: text.len(),
        };
        if let Ok(doc) = DeTable::parse(text) {
            idx.walk_table(doc.get_ref(), "");
        }
        idx
    }

    fn walk_table(&mut self, table: &DeTable<'_>, prefix: &str) {
        for (k, v) in table.iter() {
            let path = if prefix.is_empty() {
                k.get_ref().to_string()
            } else {
                format!("{prefix}.{}", k.get_ref())
            };
            self.entries.push(Entry {
                path: path.clone(),
                key: k.span(),
                value: v.span(),
                string: string_of(v.get_ref()),
            });
            self.walk_value(v.get_ref(), &path);
        }
    }

    fn walk_value(&mut self, v: &DeValue<'_>, path: &str) {
        match v {
            DeValue::Table(t) => self.walk_table(t, path),
            DeValue::Array(a) => {
                for (i, item) in a.iter().enumerate() {
                    let p = format!("{path}[{i}]");
                    let span = item.span();
                    self.entries.push(Entry {
                        path: p.clone(),
                        key: span.clone(),
                        value: span,
                        string: string_of(item.get_ref()),
                    });
                    self.walk_value(item.get_ref(), &p);
                }
            }
            _ => {}
        }
    }

    /// 1-based (line, column) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text_len);
        let line = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        };
        let start = self.line_starts.get(line).copied().unwrap_or(0);
        (line + 1, offset - start + 1)
    }

    /// Position (line, column) of the value at a field path, or of the
    /// closest enclosing table that exists in the text.
    pub fn locate(&self, path: &str) -> Option<(usize, usize)> {
        self.locate_span(path).map(|s| self.line_col(s.start))
    }

    /// Byte span of the value at a field path, or of the closest enclosing
    /// table that exists in the text (the span [`Self::locate`] starts at).
    pub fn locate_span(&self, path: &str) -> Option<Range<usize>> {
        let mut p = path.to_string();
        loop {
            if let Some(e) = self.entries.iter().find(|e| e.path == p) {
                return Some(e.value.clone());
            }
            // strip the last segment: `.name` or `[i]`
            let cut = match (p.rfind('.'), p.rfind('[')) {
                (Some(a), Some(b)) => a.max(b),
                (Some(a), None) => a,
                (None, Some(b)) => b,
                (None, None) => return None,
            };
            p.truncate(cut);
        }
    }

    /// The field path an error offset belongs to: the key starting exactly
    /// there (an unknown key), else the smallest value span containing it
    /// (a table with a missing key), else the entry with the latest start
    /// before it.
    pub fn path_at(&self, offset: usize) -> Option<String> {
        if let Some(e) = self.entries.iter().find(|e| e.key.start == offset) {
            return Some(e.path.clone());
        }
        let containing = self
            .entries
            .iter()
            .filter(|e| e.value.start <= offset && offset < e.value.end.max(e.value.start + 1))
            .min_by_key(|e| (e.value.end - e.value.start, usize::MAX - e.path.len()));
        if let Some(e) = containing {
            return Some(e.path.clone());
        }
        self.entries
            .iter()
            .filter(|e| e.key.start <= offset)
            .max_by_key(|e| (e.key.start, e.path.len()))
            .map(|e| e.path.clone())
    }

    /// A key named `name` inside the table at `prefix` (directly or in a
    /// nested table): its path and the byte span of the key.
    pub fn find_key_under(&self, prefix: &str, name: &str) -> Option<(String, Range<usize>)> {
        self.entries
            .iter()
            .filter(|e| under(prefix, &e.path) && e.path.rsplit('.').next() == Some(name))
            .min_by_key(|e| e.path.len())
            .map(|e| (e.path.clone(), e.key.clone()))
    }

    /// A key inside the table at `prefix` (directly or nested) whose value
    /// is the string `value`: its path and the byte span of the value. Keys
    /// named in `prefer` (e.g. the tag of a tagged table) come first, then
    /// the shallowest.
    pub fn find_string_under(
        &self,
        prefix: &str,
        value: &str,
        prefer: &[&str],
    ) -> Option<(String, Range<usize>)> {
        self.entries
            .iter()
            .filter(|e| under(prefix, &e.path) && e.string.as_deref() == Some(value))
            .min_by_key(|e| {
                let last = e.path.rsplit('.').next().unwrap_or("");
                (!prefer.contains(&last), e.path.len())
            })
            .map(|e| (e.path.clone(), e.value.clone()))
    }

    /// Every field path in the text (for suggestions).
    pub fn paths(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|e| e.path.as_str())
    }
}

/// `path` lies inside the table at `prefix` (every path does for `""`).
fn under(prefix: &str, path: &str) -> bool {
    prefix.is_empty()
        || path
            .strip_prefix(prefix)
            .is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
}

fn string_of(v: &DeValue<'_>) -> Option<String> {
    match v {
        DeValue::String(s) => Some(s.to_string()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_and_positions() {
        let text = "a = 1\n[[b]]\nk = 2\n[[b]]\nk = -5\n[c.d]\ne = [1, 2]\n";
        let idx = SpanIndex::new(text);
        assert_eq!(idx.locate("a"), Some((1, 5)));
        assert_eq!(idx.locate("b[1].k"), Some((5, 5)));
        assert_eq!(idx.locate("c.d.e[1]"), Some((7, 9)));
        // missing leaf falls back to its table
        assert!(idx.locate("b[1]").is_some());
        assert_eq!(idx.locate("b[1].zz"), idx.locate("b[1]"));
        assert_eq!(
            idx.path_at(text.find("-5").unwrap()).as_deref(),
            Some("b[1].k")
        );
        let at = text.find("-5").unwrap();
        assert_eq!(idx.locate_span("b[1].k"), Some(at..at + 2));
    }

    #[test]
    fn keys_and_string_values_under_a_table() {
        let text = "[p]\nname = \"x\"\n[p.s]\nlaw = \"a\"\nform = \"a\"\n[q]\nform = \"a\"\n";
        let idx = SpanIndex::new(text);
        let (path, span) = idx.find_string_under("p", "a", &["law"]).unwrap();
        assert_eq!((path.as_str(), &text[span]), ("p.s.law", "\"a\""));
        let (path, _) = idx.find_string_under("p", "a", &["form"]).unwrap();
        assert_eq!(path, "p.s.form");
        assert_eq!(idx.find_string_under("p.s.law", "a", &[]), None);
        assert_eq!(idx.find_string_under("p", "zz", &[]), None);
        let (path, span) = idx.find_key_under("q", "form").unwrap();
        assert_eq!((path.as_str(), &text[span]), ("q.form", "form"));
        // `p` is not a prefix of a sibling `pq`
        assert!(!under("p", "pq.x") && under("p", "p.x") && under("p", "p[0]"));
    }
}
