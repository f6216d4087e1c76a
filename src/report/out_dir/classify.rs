//! What is at the out dir: the real target behind links, and whether it may be written.

use super::*;

/// The out dir's real path: a symbolic link followed, else the parent created and made
/// absolute; refused if it is the working directory or holds it.
pub(super) fn real_target(target: &Path) -> Result<PathBuf, String> {
    let real = match fs::symlink_metadata(target) {
        Ok(m) if m.file_type().is_symlink() => fs::canonicalize(target).map_err(|e| {
            let to = fs::read_link(target).map_or_else(|_| "?".into(), |p| p.display().to_string());
            format!(
                "it is a symbolic link to {to}, which cannot be followed ({e}); give a new \
                 directory, an empty one, an earlier hevsize report or a link to one"
            )
        })?,
        Ok(_) => fs::canonicalize(target).map_err(|e| format!("cannot resolve its path: {e}"))?,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            let name = target
                .file_name()
                .ok_or_else(|| "the path does not name a directory".to_string())?;
            let parent = match target.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            fs::create_dir_all(parent)
                .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
            fs::canonicalize(parent)
                .map_err(|e| format!("cannot resolve {}: {e}", parent.display()))?
                .join(name)
        }
        Err(e) => return Err(format!("cannot inspect it: {e}")),
    };
    if real.parent().is_none() {
        return Err("it is the root directory".into());
    }
    if let Ok(cwd) = std::env::current_dir().and_then(fs::canonicalize)
        && cwd.starts_with(&real)
    {
        return Err(
            "it is the working directory or holds it, which a report never replaces; give a \
             new directory, an empty one or an earlier hevsize report"
                .into(),
        );
    }
    Ok(real)
}

/// The parent directory and the file name of a real path (see [`real_target`]).
pub(super) fn parent_and_name(real: &Path) -> (PathBuf, String) {
    let parent = real.parent().unwrap_or(Path::new("/")).to_path_buf();
    let name = real
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    (parent, name)
}

/// What is at the out dir's place, or why a report may not go there.
pub(super) fn classify(dir: &Path) -> Result<Existing, String> {
    let meta = match fs::symlink_metadata(dir) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Existing::Absent),
        Err(e) => return Err(format!("cannot inspect it: {e}")),
    };
    if !meta.is_dir() {
        return Err("it exists and is not a directory".into());
    }
    // One listing sees one directory whole, and a report holds the marker from its staging on,
    // so a listing without the marker is not a report, whatever concurrent runs do meanwhile.
    let entries = match fs::read_dir(dir) {
        Ok(entries) => entries,
        // moved away by a concurrent run since
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Existing::Absent),
        Err(e) => return Err(format!("cannot list it: {e}")),
    };
    let (mut empty, mut listed_marker) = (true, false);
    for entry in entries {
        let entry = entry.map_err(|e| format!("cannot list it: {e}"))?;
        empty = false;
        if entry.file_name() == MARKER {
            listed_marker = true;
            break;
        }
    }
    if empty {
        return Ok(Existing::Empty);
    }
    if listed_marker && has_marker(dir) {
        return Ok(Existing::Report);
    }
    if listed_marker && fs::symlink_metadata(dir.join(MARKER)).is_err() {
        // The report was moved away by a concurrent run between the listing and the look at its
        // marker: what is at the place now is looked at again by whoever acts on it, since
        // every move onto an absent out dir refuses to replace anything.
        return Ok(Existing::Absent);
    }
    Err(format!(
        "it holds files but no {MARKER} marker, so it is not a report hevsize wrote, and hevsize \
         replaces only its own reports; give a new directory, an empty one or an earlier hevsize \
         report"
    ))
}
