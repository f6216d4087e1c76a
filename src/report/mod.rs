//! Reports: summaries (TOML and JSON), CSV tables and the out-dir that holds them.
//!
//! A run's files are written into a temporary directory beside the out dir and moved into place
//! only when all of them are written, so a failed run leaves any earlier report as it was.

pub mod plot;
pub mod summary;
pub mod trace;

use std::fs;
use std::path::{Path, PathBuf};

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write the report in {}: {message}", dir.display())]
pub struct ReportError {
    pub dir: PathBuf,
    pub message: String,
}

/// An out dir being written: files go to a staging directory until [`OutDir::commit`].
#[derive(Debug)]
pub struct OutDir {
    target: PathBuf,
    staging: PathBuf,
    files: Vec<String>,
}

impl OutDir {
    pub fn create(target: &Path) -> Result<Self, ReportError> {
        let err = |message: String| ReportError {
            dir: target.to_path_buf(),
            message,
        };
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent)
            .map_err(|e| err(format!("cannot create {}: {e}", parent.display())))?;
        if target.exists() && !target.is_dir() {
            return Err(err("it exists and is not a directory".into()));
        }
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging)
                .map_err(|e| err(format!("cannot clear {}: {e}", staging.display())))?;
        }
        fs::create_dir(&staging)
            .map_err(|e| err(format!("cannot create {}: {e}", staging.display())))?;
        Ok(Self {
            target: target.to_path_buf(),
            staging,
            files: Vec::new(),
        })
    }

    /// Writes one file of the report.
    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), ReportError> {
        fs::write(self.staging.join(name), contents).map_err(|e| ReportError {
            dir: self.target.clone(),
            message: format!("{name}: {e}"),
        })?;
        self.files.push(name.to_string());
        Ok(())
    }

    /// Moves the finished report into place, replacing an earlier one whole.
    pub fn commit(self) -> Result<Vec<PathBuf>, ReportError> {
        let err = |message: String| ReportError {
            dir: self.target.clone(),
            message,
        };
        let old = self.staging.with_extension("old");
        if self.target.exists() {
            fs::rename(&self.target, &old)
                .map_err(|e| err(format!("cannot move the earlier report aside: {e}")))?;
        }
        if let Err(e) = fs::rename(&self.staging, &self.target) {
            if old.exists() {
                let _ = fs::rename(&old, &self.target);
            }
            return Err(err(format!("cannot move the report into place: {e}")));
        }
        if old.exists() {
            fs::remove_dir_all(&old)
                .map_err(|e| err(format!("cannot remove the earlier report: {e}")))?;
        }
        let files = self.files.iter().map(|f| self.target.join(f)).collect();
        Ok(files)
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        // An uncommitted report is discarded; after a commit the staging dir no longer exists.
        if self.staging.exists() {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// FNV-1a, 64 bit: a stable fingerprint of an input file for the summaries.
pub fn fingerprint(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_known_values() {
        // published FNV-1a 64 test vectors
        assert_eq!(fingerprint(b""), "fnv1a64:cbf29ce484222325");
        assert_eq!(fingerprint(b"a"), "fnv1a64:af63dc4c8601ec8c");
    }

    #[test]
    fn a_failed_report_leaves_the_earlier_one() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        let mut first = OutDir::create(&target).unwrap();
        first.write("a.txt", b"first").unwrap();
        first.commit().unwrap();
        {
            let mut second = OutDir::create(&target).unwrap();
            second.write("a.txt", b"second").unwrap();
            // dropped without commit: the run failed
        }
        assert_eq!(fs::read(target.join("a.txt")).unwrap(), b"first");
        let leftovers: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(leftovers, vec![std::ffi::OsString::from("out")]);
        let mut third = OutDir::create(&target).unwrap();
        third.write("b.txt", b"third").unwrap();
        third.commit().unwrap();
        assert!(!target.join("a.txt").exists());
        assert_eq!(fs::read(target.join("b.txt")).unwrap(), b"third");
    }
}
