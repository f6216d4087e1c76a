//! The error a spec gives, located in its source: the file, the byte span of the offending
//! value (which `main` hands to miette to show the line), the dotted path of the field, and the
//! 1-based line and column the message starts with. Numbers in messages are shown as written,
//! unless they are huge or tiny.

use std::ops::Range;
use std::path::PathBuf;

/// A spec that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{}: {}{}", file.display(), location(text, span), if field.is_empty() { String::new() } else { format!("`{field}`: ") }, message)]
pub struct SpecError {
    pub file: PathBuf,
    /// The file's text, for rendering the offending line.
    pub text: String,
    /// Byte range of the offending value, where there is one.
    pub span: Option<Range<usize>>,
    /// Dotted path of the field (`battery.cell.capacity_ah`), empty for a file-level error.
    pub field: String,
    pub message: String,
}

impl SpecError {
    /// 1-based line and column of the span's start.
    pub fn line_column(&self) -> Option<(usize, usize)> {
        self.span.as_ref().map(|s| line_column(&self.text, s.start))
    }
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, column)
}

fn location(text: &str, span: &Option<Range<usize>>) -> String {
    match span {
        Some(s) => {
            let (l, c) = line_column(text, s.start);
            format!(":{l}:{c}")
        }
        None => String::new(),
    }
}

/// A number as messages show it: as written for everyday magnitudes, in scientific notation
/// when it is huge or tiny (`1e308`, not 309 digits).
pub fn show(v: f64) -> String {
    let magnitude = v.abs();
    if magnitude.is_finite() && magnitude != 0.0 && !(1e-4..1e6).contains(&magnitude) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A parser message with every number of more than 20 characters in scientific notation (serde
/// writes `1e308` out in full).
pub(super) fn shorten_numbers(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(start) = rest.find(|ch: char| ch.is_ascii_digit()) {
        let end = rest[start..]
            .find(|ch: char| !(ch.is_ascii_digit() || ch == '.'))
            .map_or(rest.len(), |e| start + e);
        let number = &rest[start..end];
        out.push_str(&rest[..start]);
        match number.parse::<f64>() {
            Ok(v) if number.len() > 20 => out.push_str(&show(v)),
            _ => out.push_str(number),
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
    fn numbers_show_as_written_unless_huge_or_tiny() {
        assert_eq!(show(1500.2), "1500.2");
        assert_eq!(show(-0.013), "-0.013");
        assert_eq!(show(0.0), "0");
        assert_eq!(show(999_999.0), "999999");
        assert_eq!(show(1e6), "1e6");
        assert_eq!(show(1e308), "1e308");
        assert_eq!(show(-1e308), "-1e308");
        assert_eq!(show(1e-308), "1e-308");
        assert_eq!(show(9_223_372_036_854_775_807.0), "9.223372036854776e18");
        assert_eq!(show(f64::NAN), "NaN");
        assert_eq!(show(f64::INFINITY), "inf");
    }

    #[test]
    fn parser_messages_lose_their_309_digits() {
        let digits = format!("1{}.0", "0".repeat(308));
        let message = format!("invalid type: floating point `{digits}`, expected u32");
        assert_eq!(
            shorten_numbers(&message),
            "invalid type: floating point `1e308`, expected u32"
        );
        // 20 characters or fewer stay as written, and so do the words around them.
        let short = "integer `18446744073709551616` as i128, expected f64 at 12.5";
        assert_eq!(shorten_numbers(short), short);
    }
}
