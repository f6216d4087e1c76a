//! Removing a directory hevsize wrote: the files its marker lists, then the marker, then the
//! directory if nothing else is left. Nothing is removed by recursion, so nothing that the
//! marker does not name is ever removed: not a user's file, not a directory (a mount point
//! among them), not what a symbolic link points to.

use super::*;

/// How far a listed file is trusted before it is removed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Listing {
    /// A finished report's: a file is removed only while it is as written (size and digest).
    Written,
    /// A staging directory's, this run's or an interrupted run's: a listed file is removed
    /// whatever it holds, since a write cut short leaves part of it.
    Staged,
}

/// Removes the directory `dir` as hevsize wrote it (see the module doc). A directory already
/// gone is no error; one that still holds what hevsize did not write is kept, and the error
/// names what it holds.
pub(super) fn remove_listed(dir: &Path, listing: Listing) -> io::Result<()> {
    let meta = match fs::symlink_metadata(dir) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        other => other?,
    };
    if !meta.is_dir() {
        return Err(io::Error::other("it is not a directory"));
    }
    let marker = match listing {
        Listing::Written => read_marker(dir),
        Listing::Staged => read_staged_marker(dir),
    };
    match marker {
        Ok(marker) => {
            let dev = device(&meta);
            for file in &marker.files {
                let path = dir.join(&file.path);
                let ours = match listing {
                    Listing::Written => unchanged(&path, file, dev),
                    Listing::Staged => {
                        fs::symlink_metadata(&path).is_ok_and(|m| m.is_file() && device(&m) == dev)
                    }
                };
                if ours {
                    ignore_gone(fs::remove_file(&path))?;
                }
            }
            ignore_gone(fs::remove_file(dir.join(MARKER)))?;
        }
        // No marker: an empty directory that a report replaced, or a run that was killed
        // before it wrote its marker.
        Err(MarkerFault::Missing) => {}
        // A marker not yet written (a kill between creating and writing it), in a staging
        // directory that holds nothing else, since files are written only after it.
        Err(MarkerFault::Unreadable(_)) if listing == Listing::Staged && only_the_marker(dir) => {
            ignore_gone(fs::remove_file(dir.join(MARKER)))?;
        }
        Err(MarkerFault::Unreadable(why)) => {
            return Err(io::Error::other(format!("its {MARKER} marker: {why}")));
        }
    }
    match fs::remove_dir(dir) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(e) if e.kind() == io::ErrorKind::DirectoryNotEmpty => {
            let left: Vec<String> = fs::read_dir(dir)?
                .flatten()
                .map(|e| e.file_name().to_string_lossy().escape_debug().to_string())
                .collect();
            Err(io::Error::other(format!(
                "it holds what hevsize did not write ({}), which is left there",
                left.join(", ")
            )))
        }
        Err(e) => Err(e),
    }
}

fn only_the_marker(dir: &Path) -> bool {
    fs::read_dir(dir).is_ok_and(|entries| {
        let names: Vec<_> = entries.flatten().map(|e| e.file_name()).collect();
        names == [MARKER]
    })
}

/// A removal of what is gone already (a concurrent run removed it) is no error.
fn ignore_gone(result: io::Result<()>) -> io::Result<()> {
    match result {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        other => other,
    }
}
