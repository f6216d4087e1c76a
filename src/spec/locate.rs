//! Locating fields in the spec's source: a dotted path (`transmission.gear_ratios[3]`) to the
//! byte span of its value, a byte offset back to the dotted path of the key that holds it, and
//! the range checks that turn a value outside its range into an error at its field.

use std::ops::Range;
use std::path::Path;

use super::bounds::{Bounds, out_of_range};
use super::error::{SpecError, show};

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
                format!("{} is out of range: must be {valid}", show(value)),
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
/// `field` or, for one of its points, `field[i]`.
pub(super) fn indexed(field: &str, point: Option<usize>) -> String {
    match point {
        Some(i) => format!("{field}[{i}]"),
        None => field.to_string(),
    }
}
