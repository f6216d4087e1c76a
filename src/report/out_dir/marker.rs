//! The marker file every report holds: how a report is known.

use super::*;

/// Whether `dir` holds the marker: a regular file that starts with [`MARKER_MAGIC`].
pub(super) fn has_marker(dir: &Path) -> bool {
    let path = dir.join(MARKER);
    if !fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
        return false;
    }
    let mut head = [0u8; MARKER_MAGIC.len()];
    File::open(&path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok()
        && head == MARKER_MAGIC
}

/// Writes the marker into a new staging directory and returns it locked.
pub(super) fn write_marker(staging: &Path, provenance: &str) -> io::Result<File> {
    let mut file = File::create_new(staging.join(MARKER))?;
    file.lock()?;
    file.write_all(MARKER_HEADER.as_bytes())?;
    file.write_all(provenance.as_bytes())?;
    Ok(file)
}
