//! Locating fields in the spec's source: a dotted path (`transmission.gear_ratios[3]`) to the
//! byte span of its value, a byte offset back to the dotted path of the key that holds it, and
//! the range checks that turn a value outside its range into an error at its field.

use std::ops::Range;
use std::path::Path;

use super::bounds::{Bounds, out_of_range};
use super::error::SpecError;
use crate::quote::format_number;

/// The file being checked, to turn field paths into spans.
pub(super) struct Ctx<'a> {
    pub(super) file: &'a Path,
    pub(super) text: &'a str,
    pub(super) doc: Option<toml::Spanned<toml::de::DeTable<'a>>>,
}

impl<'a> Ctx<'a> {
    pub(super) fn new(file: &'a Path, text: &'a str) -> Self {
        Self {
            file,
            text,
            doc: toml::de::DeTable::parse(text).ok(),
        }
    }

    /// The dotted path of the deepest key whose key or value holds byte `offset` (empty when
    /// none does): names the field of a type, unknown-field or missing-field error.
    pub(super) fn path_at(&self, offset: usize) -> String {
        fn walk(table: &toml::de::DeTable, offset: usize) -> Option<Vec<String>> {
            let holds = |r: Range<usize>| r.start <= offset && offset < r.end.max(r.start + 1);
            for (key, value) in table.iter() {
                let name = key.get_ref().to_string();
                // A table's span covers only its header: look inside it too.
                if let Some(inner) = value.get_ref().as_table()
                    && let Some(mut rest) = walk(inner, offset)
                {
                    rest.insert(0, name);
                    return Some(rest);
                }
                if holds(key.span()) || holds(value.span()) {
                    return Some(vec![name]);
                }
            }
            None
        }
        let path = self
            .doc
            .as_ref()
            .and_then(|doc| walk(doc.get_ref(), offset))
            .unwrap_or_default();
        path.join(".")
    }

    /// The value at a dotted path such as `transmission.gear_ratios[3]` or
    /// `engine.fuel_map.fuel_g_s[2][5]`.
    pub(super) fn value(&self, path: &str) -> Option<&toml::Spanned<toml::de::DeValue<'a>>> {
        let mut table = self.doc.as_ref()?.get_ref();
        let mut parts = path.split('.').peekable();
        while let Some(part) = parts.next() {
            let (key, indices) = part.split_at(part.find('[').unwrap_or(part.len()));
            let mut value = table.get(key)?;
            // `[i]` or, in a nested array, `[i][j]`.
            for index in indices.split('[').skip(1) {
                let i = index.trim_end_matches(']').parse::<usize>().ok()?;
                value = value.get_ref().as_array()?.get(i)?;
            }
            match parts.peek() {
                Some(_) => table = value.get_ref().as_table()?,
                None => return Some(value),
            }
        }
        None
    }

    /// The span of the value at a dotted path.
    fn span(&self, path: &str) -> Option<Range<usize>> {
        self.value(path).map(toml::Spanned::span)
    }

    pub(super) fn err(&self, field: &str, message: impl Into<String>) -> SpecError {
        // Point at the field, or at the nearest table that holds it.
        let mut span = self.span(field);
        let mut prefix = field;
        while span.is_none() {
            match prefix.rfind('.') {
                Some(i) => {
                    prefix = &prefix[..i];
                    span = self.span(prefix);
                }
                None => break,
            }
        }
        SpecError {
            file: self.file.to_path_buf(),
            text: self.text.to_string(),
            span,
            field: field.to_string(),
            message: message.into(),
        }
    }

    pub(super) fn check(
        &self,
        ok: bool,
        field: &str,
        value: f64,
        valid: &str,
    ) -> Result<(), SpecError> {
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(self.err(
                field,
                format!("{} is out of range: must be {valid}", format_number(value)),
            ))
        }
    }

    /// `v` if it lies in its physical range.
    pub(super) fn range(&self, field: &str, v: f64, bounds: Bounds) -> Result<f64, SpecError> {
        match out_of_range(v, bounds) {
            Some(message) => Err(self.err(field, message)),
            None => Ok(v),
        }
    }

    /// An optional parameter: `v` in its physical range where given, else `default`.
    pub(super) fn range_or(
        &self,
        field: &str,
        v: Option<f64>,
        default: f64,
        bounds: Bounds,
    ) -> Result<f64, SpecError> {
        v.map_or(Ok(default), |v| self.range(field, v, bounds))
    }

    /// `v` if it is a whole number in its physical range.
    pub(super) fn whole(&self, field: &str, v: f64, bounds: Bounds) -> Result<f64, SpecError> {
        self.check(
            bounds.contains(v) && v.fract() == 0.0,
            field,
            v,
            &format!("a whole number {bounds}"),
        )?;
        Ok(v)
    }
}
/// The dotted path of a key or a table header given twice, from the span of the second (where
/// the parser's "duplicate key" points); `None` where the span holds neither.
pub(crate) fn duplicate_path(text: &str, span: &Range<usize>) -> Option<String> {
    let start = span.start.min(text.len());
    if !text.is_char_boundary(start) {
        return None;
    }
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line = text[line_start..line_end].trim_start();
    if let Some(header) = header_path(line) {
        return Some(header);
    }
    let key = text.get(span.clone())?;
    let mut key = dotted(key)?;
    // A key inside an inline table (`range = { from = 1, from = 2 }`) is under that table's key.
    let before = &text[line_start..start];
    if let Some(brace) = before.rfind('{')
        && !before[brace..].contains('}')
        && let Some(outer) = before[..brace].trim_end().strip_suffix('=')
    {
        let outer = outer.rsplit([',', '{']).next().unwrap_or(outer);
        key = format!("{}.{key}", dotted(outer)?);
    }
    let (doc, _) = toml::de::DeTable::parse_recoverable(text);
    let table = table_before(text, doc.get_ref(), line_start).unwrap_or_default();
    Some(if table.is_empty() {
        key
    } else {
        format!("{table}.{key}")
    })
}

/// The dotted path of a `[table]` or `[[array]]` header line.
fn header_path(line: &str) -> Option<String> {
    let inner = line.strip_prefix('[')?;
    let inner = inner.strip_prefix('[').unwrap_or(inner);
    dotted(&inner[..inner.find(']')?])
}

/// A key as written (`a . "b"`) as a dotted path (`a.b`).
fn dotted(key: &str) -> Option<String> {
    let parts: Vec<&str> = key
        .split('.')
        .map(|p| p.trim().trim_matches(|c| c == '"' || c == '\''))
        .collect();
    (!parts.iter().any(|p| p.is_empty())).then(|| parts.join("."))
}

/// The dotted path of the last table header before byte `offset` (`axes[1]` for the second of
/// an array of tables); `None` before the first. A header is a line that starts with `[` and
/// names a table of `doc` (a row of a multi-line array names none).
fn table_before(text: &str, doc: &toml::de::DeTable, offset: usize) -> Option<String> {
    let mut last = None;
    // How many `[[name]]` headers of each name came before.
    let mut arrays: Vec<(String, usize)> = Vec::new();
    for line in text[..offset.min(text.len())].lines() {
        let line = line.trim_start();
        let Some(path) = header_path(line) else {
            continue;
        };
        if line.starts_with("[[") && names(doc, &path, true) {
            let index = match arrays.iter_mut().find(|(name, _)| *name == path) {
                Some((_, count)) => {
                    *count += 1;
                    *count - 1
                }
                None => {
                    arrays.push((path.clone(), 1));
                    0
                }
            };
            last = Some(format!("{path}[{index}]"));
        } else if !line.starts_with("[[") && names(doc, &path, false) {
            last = Some(path);
        }
    }
    last
}

/// Whether `doc` holds a table (or an array, the last of whose tables is looked into) at a
/// dotted path.
fn names(doc: &toml::de::DeTable, path: &str, array: bool) -> bool {
    let mut table = doc;
    let parts: Vec<&str> = path.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        let Some(value) = table.get(*part).map(|v| v.get_ref()) else {
            return false;
        };
        if array && i + 1 == parts.len() {
            return value.as_array().is_some();
        }
        let inner = match value {
            toml::de::DeValue::Array(items) => items.last().and_then(|t| t.get_ref().as_table()),
            other => other.as_table(),
        };
        match inner {
            Some(inner) => table = inner,
            None => return false,
        }
    }
    true
}

/// `field` or, for one of its points, `field[i]`.
pub(super) fn indexed(field: &str, point: Option<usize>) -> String {
    match point {
        Some(i) => format!("{field}[{i}]"),
        None => field.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(text: &str, needle: &str, nth: usize) -> Option<String> {
        let start = text.match_indices(needle).nth(nth).unwrap().0;
        duplicate_path(text, &(start..start + needle.len()))
    }

    #[test]
    fn a_duplicate_is_named_by_its_dotted_path() {
        let text = "name = \"x\"\n[battery]\nsoc_min = 0.3\nsoc_min = 0.4\n[battery.cell]\na = 1\n[battery.cell]\n";
        assert_eq!(at(text, "soc_min", 1).as_deref(), Some("battery.soc_min"));
        assert_eq!(at(text, "cell", 1).as_deref(), Some("battery.cell"));
        let text = "name = 1\nname = 2\n";
        assert_eq!(at(text, "name", 1).as_deref(), Some("name"));
        let text = "[[axes]]\nfield = \"a\"\n[[axes]]\nfield = \"b\"\nfield = \"c\"\n";
        assert_eq!(at(text, "field", 2).as_deref(), Some("axes[1].field"));
        let text = "[[axes]]\nrange = { from = 1.0, from = 2.0 }\n";
        assert_eq!(at(text, "from", 1).as_deref(), Some("axes[0].range.from"));
        let text = "[ecms . \"hysteresis\"]\ns_low = 1\n\"s_low\" = 2\n";
        assert_eq!(
            at(text, "\"s_low\"", 0).as_deref(),
            Some("ecms.hysteresis.s_low")
        );
    }
}
