//! The summary on stdout. A closed pipe (`hevsize ... | head -1`) ends the output quietly; any
//! other write error (`hevsize ... > /dev/full`) is kept, and the run then fails with exit 2.

use std::io::{self, Write as _};
use std::sync::{Mutex, PoisonError};

/// The first write error other than a closed pipe.
static FAILED: Mutex<Option<io::Error>> = Mutex::new(None);

/// Writes one line of a text summary (the body of `outln!`), every control character escaped,
/// line breaks too: the summary quotes names from the inputs (the vehicle's, a cycle's phases, a
/// path), and a name with a line break in it must not print a line of its own.
pub fn line(args: std::fmt::Arguments) {
    write_line(&hevsize::quote::escaped(&args.to_string()));
}

/// Writes a JSON document (the body of `outjson!`) as it is: JSON escapes the control
/// characters of its strings itself, and its own line breaks are its layout.
pub fn json(document: &str) {
    write_line(document);
}

fn write_line(text: &str) {
    let mut out = io::stdout().lock();
    if let Err(e) = out
        .write_all(text.as_bytes())
        .and_then(|()| out.write_all(b"\n"))
    {
        keep(e);
    }
}

fn keep(e: io::Error) {
    if e.kind() != io::ErrorKind::BrokenPipe {
        FAILED
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .get_or_insert(e);
    }
}

/// Flushes stdout and returns the first write error other than a closed pipe.
pub fn finish() -> Result<(), io::Error> {
    if let Err(e) = io::stdout().lock().flush() {
        keep(e);
    }
    match FAILED.lock().unwrap_or_else(PoisonError::into_inner).take() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
