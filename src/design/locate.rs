//! Maps byte spans and dotted field paths of a TOML source to line/column.

use toml::de::{DeArray, DeTable, DeValue};
use toml::Spanned;

/// A parsed TOML document kept for error positions.
pub struct Locator<'a> {
    source: &'a str,
    root: Option<Spanned<DeTable<'a>>>,
}

/// One step of a field path: a table key or an array index.
#[derive(Debug, Clone, Copy)]
pub enum Step<'p> {
    /// A key of a table.
    Key(&'p str),
    /// An index into an array.
    Index(usize),
}

impl<'a> Locator<'a> {
    /// Parse `source` for positions (a syntax error leaves an empty locator).
    pub fn new(source: &'a str) -> Self {
        Locator {
            source,
            root: DeTable::parse(source).ok(),
        }
    }

    /// 1-based (line, column) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.source.len());
        let before = &self.source[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        (line, column)
    }

    /// Position of the value at `path`, or of its deepest existing parent.
    pub fn position(&self, path: &[Step<'_>]) -> (usize, usize) {
        let Some(root) = &self.root else {
            return (1, 1);
        };
        let mut span = root.span();
        let mut table: Option<&DeTable<'_>> = Some(root.get_ref());
        let mut array: Option<&DeArray<'_>> = None;
        for step in path {
            let next = match (step, table, array) {
                (Step::Key(k), Some(t), _) => t
                    .iter()
                    .find(|(key, _)| key.get_ref().as_ref() == *k)
                    .map(|(_, v)| v),
                (Step::Index(i), _, Some(a)) => a.get(*i),
                _ => None,
            };
            let Some(value) = next else { break };
            span = value.span();
            table = None;
            array = None;
            match value.get_ref() {
                DeValue::Table(t) => table = Some(t),
                DeValue::Array(a) => array = Some(a),
                _ => {}
            }
        }
        self.line_col(span.start)
    }

    /// Dotted path of the deepest key whose value (or key) contains `offset`.
    pub fn path_at(&self, offset: usize) -> Option<String> {
        fn contains(span: std::ops::Range<usize>, offset: usize) -> bool {
            span.start <= offset && offset < span.end.max(span.start + 1)
        }
        fn search(table: &DeTable<'_>, prefix: &str, offset: usize) -> Option<String> {
            for (key, value) in table.iter() {
                let name = if prefix.is_empty() {
                    key.get_ref().to_string()
                } else {
                    format!("{prefix}.{}", key.get_ref())
                };
                match value.get_ref() {
                    DeValue::Table(inner) => {
                        if let Some(found) = search(inner, &name, offset) {
                            return Some(found);
                        }
                    }
                    DeValue::Array(items) => {
                        for (i, item) in items.iter().enumerate() {
                            let element = format!("{name}[{i}]");
                            if let DeValue::Table(inner) = item.get_ref() {
                                if let Some(found) = search(inner, &element, offset) {
                                    return Some(found);
                                }
                            }
                            if contains(item.span(), offset) {
                                return Some(element);
                            }
                        }
                    }
                    _ => {}
                }
                if contains(key.span(), offset) || contains(value.span(), offset) {
                    return Some(name);
                }
            }
            None
        }
        search(self.root.as_ref()?.get_ref(), "", offset)
    }
}

/// Render a path for messages: `a.b[2]`.
pub fn render(path: &[Step<'_>]) -> String {
    let mut out = String::new();
    for step in path {
        match step {
            Step::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Step::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}
