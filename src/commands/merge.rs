//! `hevsize merge`: the shards of a sweep joined into the unsharded run's report.

use std::path::{Path, PathBuf};

use hevsize::sweep::merge::{MergeError, check_out_dir, merge, read_part};
use hevsize::sweep::shard::MANIFEST;

use super::Failure;
use super::sweep::{default_dir, write_report};
use crate::cli::MergeArgs;

/// The shard reports a directory argument stands for: itself when it holds a manifest, else
/// the `part-*` directories in it, in name order.
fn part_dirs(dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    if dir.join(MANIFEST).exists() {
        return Ok(vec![dir.to_path_buf()]);
    }
    let not = |message: String| MergeError::NotAShard {
        dir: dir.to_path_buf(),
        message,
    };
    let entries = std::fs::read_dir(dir).map_err(|e| not(format!("cannot list it: {e}")))?;
    let mut parts: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().starts_with("part-"))
        .map(|e| e.path())
        .filter(|p| p.join(MANIFEST).exists())
        .collect();
    if parts.is_empty() {
        return Err(not(format!(
            "no {MANIFEST} in it, and no part-K-of-N directory with one"
        ))
        .into());
    }
    parts.sort();
    Ok(parts)
}

pub fn run(args: &MergeArgs) -> Result<(), Failure> {
    let mut dirs = Vec::new();
    for dir in &args.dirs {
        dirs.extend(part_dirs(dir)?);
    }
    let parts = dirs
        .iter()
        .map(|d| read_part(d, hevsize::report::MARKER))
        .collect::<Result<Vec<_>, _>>()?;
    let finished = merge(parts)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| default_dir(&finished.summary.plan.name, "sweep"));
    check_out_dir(&dir, &dirs)?;
    write_report(&dir, "merge", finished, args.json)
}
