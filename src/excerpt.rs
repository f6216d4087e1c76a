//! The source a spec error shows: the one line of its span, escaped and cut to 120 characters
//! (`hevsize::quote::line_excerpt`), at its own line number; never the lines around it, since a
//! plan may name any file.

use hevsize::quote::LineExcerpt;
use miette::{MietteError, MietteSpanContents, SourceCode, SourceSpan, SpanContents};

/// One line of a named file, for miette to render.
#[derive(Debug)]
pub struct OneLine {
    name: String,
    excerpt: LineExcerpt,
    /// The 0-based column of the span in the file, which the header names.
    column: usize,
    /// The excerpt and a space, where a caret at the end of the line points.
    text: String,
}

impl OneLine {
    pub fn new(name: String, excerpt: LineExcerpt, column: usize) -> Self {
        let text = format!("{} ", excerpt.text);
        Self {
            name,
            excerpt,
            column,
            text,
        }
    }
}

impl SourceCode for OneLine {
    fn read_span<'a>(
        &'a self,
        _span: &SourceSpan,
        _context_lines_before: usize,
        _context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let text = self.text.as_bytes();
        Ok(Box::new(MietteSpanContents::new_named(
            self.name.clone(),
            text,
            (0, text.len()).into(),
            self.excerpt.line - 1,
            self.column,
            1,
        )))
    }
}
