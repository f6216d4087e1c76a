//! The marker file every report holds: how a report is known, and the list of the files it holds.
//!
//! The marker is TOML: the header ([`MARKER_HEADER`]), `marker_format`, what wrote the report,
//! then one `[[file]]` table per file (`path`, `size_bytes`, `digest_xxh64`), each appended
//! before the file itself is written, and `[complete]` once every file is written. A staging
//! directory's marker thus always names every file its run may have put there, and a report's
//! marker names every file hevsize wrote into it, with what they hold.

use super::*;
use crate::digest::{digest_hex, digest_hex_of_reader};

/// The version of the marker's layout: 2 lists the files; 1 (before) did not.
const MARKER_FORMAT: i64 = 2;
/// How each file's entry and the trailer of a complete report start.
const FILE_ENTRY: &str = "\n[[file]]\n";
const COMPLETE: &str = "\n[complete]\n";
/// A marker is a few lines a file: anything larger is not one hevsize wrote.
const MARKER_MAX_BYTES: u64 = 1 << 20;

/// One file a report holds, as its marker lists it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Listed {
    pub path: String,
    pub size_bytes: u64,
    pub digest: String,
}

/// What a marker says.
#[derive(Debug)]
pub(super) struct Marker {
    pub files: Vec<Listed>,
    /// Every file of the report is written (`[complete]`): the listed digests are the files'.
    pub complete: bool,
}

/// The marker being written, locked while its run lives.
#[derive(Debug)]
pub(super) struct MarkerWriter {
    file: File,
    listed: usize,
}

/// Writes the marker into a new staging directory and returns it locked.
pub(super) fn write_marker(staging: &Path, provenance: &str) -> io::Result<MarkerWriter> {
    let mut file = File::create_new(staging.join(MARKER))?;
    file.lock()?;
    // Each part in one write, so that a kill leaves the marker whole up to a part at most.
    file.write_all(
        format!("{MARKER_HEADER}marker_format = {MARKER_FORMAT}\n{provenance}").as_bytes(),
    )?;
    Ok(MarkerWriter { file, listed: 0 })
}

impl MarkerWriter {
    /// Lists a file before it is written, so that the marker names it even if the run is killed
    /// while writing it.
    pub fn list(&mut self, name: &str, contents: &[u8]) -> io::Result<()> {
        let path = toml::Value::String(name.to_string());
        let entry = format!(
            "{FILE_ENTRY}path = {path}\nsize_bytes = {}\ndigest_xxh64 = \"{}\"\n",
            contents.len(),
            digest_hex(contents)
        );
        self.file.write_all(entry.as_bytes())?;
        self.listed += 1;
        Ok(())
    }

    /// Marks the report complete: every listed file is written as listed.
    pub fn complete(&mut self) -> io::Result<()> {
        let trailer = format!("{COMPLETE}files = {}\n", self.listed);
        self.file.write_all(trailer.as_bytes())
    }
}

/// Why a directory's marker does not make it a report that may be replaced.
#[derive(Debug, PartialEq, Eq)]
pub(super) enum MarkerFault {
    /// No marker file (or not a regular file).
    Missing,
    /// A marker file that hevsize did not write in this form (its reason).
    Unreadable(String),
}

/// Reads the marker of `dir`: a regular file that starts with [`MARKER_MAGIC`] and lists its
/// files. A marker without a list (an older hevsize's, or a forged header) is refused: only a
/// list can tell hevsize's files from a user's.
pub(super) fn read_marker(dir: &Path) -> Result<Marker, MarkerFault> {
    let bytes = marker_bytes(dir)?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|_| MarkerFault::Unreadable("it is not UTF-8".into()))?;
    parse_marker(text)
}

/// As [`read_marker`], for a staging directory, whose run may have been killed while it
/// appended to its marker: a cut-off last part is left out (the file it would have listed is
/// written only after it), and the marker is taken as that of an unfinished report.
pub(super) fn read_staged_marker(dir: &Path) -> Result<Marker, MarkerFault> {
    let bytes = marker_bytes(dir)?;
    let text = String::from_utf8_lossy(&bytes);
    let fault = match parse_marker(&text) {
        Err(MarkerFault::Unreadable(why)) => why,
        whole => return whole,
    };
    let cut = [FILE_ENTRY, COMPLETE]
        .iter()
        .filter_map(|part| text.rfind(part))
        .max();
    match cut.map(|cut| parse_marker(&text[..cut])) {
        Some(Ok(before)) => Ok(Marker {
            complete: false,
            ..before
        }),
        _ => Err(MarkerFault::Unreadable(fault)),
    }
}

/// The bytes of `dir`'s marker: a regular file of at most [`MARKER_MAX_BYTES`].
fn marker_bytes(dir: &Path) -> Result<Vec<u8>, MarkerFault> {
    let path = dir.join(MARKER);
    let meta = fs::symlink_metadata(&path).map_err(|_| MarkerFault::Missing)?;
    if !meta.is_file() {
        return Err(MarkerFault::Missing);
    }
    let mut bytes = Vec::new();
    open_regular(&path)
        .and_then(|f| f.take(MARKER_MAX_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| MarkerFault::Unreadable(format!("cannot read it: {e}")))?;
    if bytes.len() as u64 > MARKER_MAX_BYTES {
        return Err(MarkerFault::Unreadable(
            "it is larger than any marker hevsize writes".into(),
        ));
    }
    Ok(bytes)
}

/// A marker's text, checked: hevsize's header, format and list.
fn parse_marker(text: &str) -> Result<Marker, MarkerFault> {
    let unreadable = |why: &str| MarkerFault::Unreadable(why.to_string());
    if !text.as_bytes().starts_with(MARKER_MAGIC) {
        return Err(unreadable("it does not start as hevsize's markers do"));
    }
    let table: toml::Table = text
        .parse()
        .map_err(|_| unreadable("it is not the TOML hevsize writes"))?;
    if table.get("marker_format").and_then(toml::Value::as_integer) != Some(MARKER_FORMAT) {
        return Err(unreadable(
            "it lists no files (a report of an earlier hevsize, before reports listed their \
             files, or a marker hevsize did not write)",
        ));
    }
    let files = match table.get("file") {
        None => Vec::new(),
        Some(toml::Value::Array(entries)) => entries
            .iter()
            .map(listed)
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| unreadable("its list of files is not the one hevsize writes"))?,
        Some(_) => {
            return Err(unreadable(
                "its list of files is not the one hevsize writes",
            ));
        }
    };
    Ok(Marker {
        files,
        complete: table.contains_key("complete"),
    })
}

/// One `[[file]]` entry, if it is a plain file name with a size and a digest.
fn listed(entry: &toml::Value) -> Option<Listed> {
    let path = entry.get("path")?.as_str()?;
    let plain = !path.is_empty() && path != "." && path != ".." && !path.contains(['/', '\0']);
    let size_bytes = u64::try_from(entry.get("size_bytes")?.as_integer()?).ok()?;
    let digest = entry.get("digest_xxh64")?.as_str()?;
    (plain && path != MARKER).then(|| Listed {
        path: path.to_string(),
        size_bytes,
        digest: digest.to_string(),
    })
}

/// Whether the file at `path` is still the listed one: a regular file (not a link) of the
/// listed size and digest, on the device `dev` of its directory.
pub(super) fn unchanged(path: &Path, file: &Listed, dev: u64) -> bool {
    let Ok(meta) = fs::symlink_metadata(path) else {
        return false;
    };
    // read through a small buffer, never the whole file in memory
    meta.is_file()
        && device(&meta) == dev
        && meta.len() == file.size_bytes
        && open_regular(path)
            .and_then(|f| digest_hex_of_reader(f.take(file.size_bytes + 1)))
            .is_ok_and(|(read, digest)| read == file.size_bytes && digest == file.digest)
}

/// Whether the file at `path` is a regular file (not a link) of the listed size, on the device
/// `dev` of its directory: [`unchanged`] without reading it.
pub(super) fn listed_size(path: &Path, file: &Listed, dev: u64) -> bool {
    fs::symlink_metadata(path)
        .is_ok_and(|meta| meta.is_file() && device(&meta) == dev && meta.len() == file.size_bytes)
}

/// Opens a regular file for reading, never a FIFO or device (which could block or never end)
/// and never through a symbolic link, even if one is put in its place after a look at it.
pub(super) fn open_regular(path: &Path) -> io::Result<File> {
    let file = crate::input::open_for_reading(path, false)?;
    if !file.metadata()?.is_file() {
        return Err(io::Error::other("not a regular file"));
    }
    Ok(file)
}

/// The device a file is on (0 where the platform does not say).
pub(super) fn device(meta: &fs::Metadata) -> u64 {
    crate::input::identity(meta).0
}

/// Takes the lock of `dir`'s marker: `None` when another run holds it (that run is alive and
/// working on `dir`), or the marker is gone or not a regular file (a FIFO is never opened, a
/// symbolic link never followed).
pub(super) fn lock_marker(dir: &Path) -> Option<File> {
    let file = open_regular(&dir.join(MARKER)).ok()?;
    file.try_lock().ok()?;
    still_the_marker(dir, file)
}

/// How long a run waits for the lock of the report it replaces: another run holds it for the
/// moment it takes to put its report there or to move the earlier one aside and remove it.
#[cfg(not(test))]
pub(super) const LOCK_PATIENCE: std::time::Duration = std::time::Duration::from_secs(30);
/// The unit tests' patience, so that a test of a lock never released takes a moment.
#[cfg(test)]
pub(super) const LOCK_PATIENCE: std::time::Duration = std::time::Duration::from_millis(200);

/// The lock of a report's marker, as [`wait_for_marker`] found it.
#[derive(Debug)]
pub(super) enum MarkerLock {
    Held(File),
    /// The marker is gone, or the directory was replaced meanwhile (its marker is another file).
    Moved,
    /// Still locked after [`LOCK_PATIENCE`]: not a run putting its report in place.
    TimedOut,
}

/// Takes the lock of `dir`'s marker, waiting at most [`LOCK_PATIENCE`] while another holds it
/// (a run that is putting its report there, or moving the report aside: neither waits on
/// anything itself).
pub(super) fn wait_for_marker(dir: &Path) -> MarkerLock {
    let Ok(file) = open_regular(&dir.join(MARKER)) else {
        return MarkerLock::Moved;
    };
    let start = std::time::Instant::now();
    loop {
        match file.try_lock() {
            Ok(()) => break,
            Err(std::fs::TryLockError::WouldBlock) if start.elapsed() < LOCK_PATIENCE => {
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
            Err(std::fs::TryLockError::WouldBlock) => return MarkerLock::TimedOut,
            Err(std::fs::TryLockError::Error(_)) => return MarkerLock::Moved,
        }
    }
    still_the_marker(dir, file).map_or(MarkerLock::Moved, MarkerLock::Held)
}

/// The locked `file` if it is still `dir`'s marker: a run that removed the marker (or moved its
/// directory away) before this one got the lock leaves it a file that is no longer there.
fn still_the_marker(dir: &Path, file: File) -> Option<File> {
    let now = fs::symlink_metadata(dir.join(MARKER)).ok()?;
    let locked = file.metadata().ok()?;
    (crate::input::identity(&now) == crate::input::identity(&locked)).then_some(file)
}
