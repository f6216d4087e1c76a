//! Merging the shards of a sweep: every shard of one plan exactly once, every point exactly
//! once, then the same report as the unsharded run, into an out dir apart from the shards.

use std::path::{Component, Path, PathBuf};

use super::collect::{Collector, Finished};
mod part;

use super::shard::PlanInfo;
pub use part::{Part, read_part};

/// Why shards cannot be merged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    #[error("{}: not a sweep shard: {message}", dir.display())]
    NotAShard { dir: PathBuf, message: String },
    /// `plan` and `first_plan` name the plans: `` `name` digest fnv1a64:... ``.
    #[error(
        "{} is a shard of another plan: {plan}, not {first_plan} as {}",
        dir.display(), first.display()
    )]
    Foreign {
        dir: PathBuf,
        plan: String,
        first: PathBuf,
        first_plan: String,
    },
    #[error(
        "{} was written by hevsize {version}, {} by hevsize {first_version}: rerun the shards with one version",
        dir.display(), first.display()
    )]
    Version {
        dir: PathBuf,
        version: String,
        first: PathBuf,
        first_version: String,
    },
    #[error(
        "{} is shard {shard} of {shards}, {} one of {first_shards}: merge the shards of one run",
        dir.display(), first.display()
    )]
    ShardCount {
        dir: PathBuf,
        shard: usize,
        shards: usize,
        first: PathBuf,
        first_shards: usize,
    },
    #[error("shard {shard} of {shards} is given twice: {} and {}", first.display(), second.display())]
    Duplicate {
        shard: usize,
        shards: usize,
        first: PathBuf,
        second: PathBuf,
    },
    #[error(
        "shard {missing} of {shards} is missing (have {have}): find or rerun part-{missing}-of-{shards}"
    )]
    Missing {
        missing: usize,
        shards: usize,
        have: String,
    },
    #[error("{}: {message}", dir.display())]
    Points { dir: PathBuf, message: String },
    /// A manifest that no shard writes: `field` is its key (empty when the TOML is malformed).
    #[error(
        "{}{}: {}{message}",
        file.display(),
        line.map(|l| format!(":{l}")).unwrap_or_default(),
        if field.is_empty() { String::new() } else { format!("`{field}`: ") }
    )]
    Manifest {
        file: PathBuf,
        line: Option<usize>,
        field: String,
        message: String,
    },
    /// A data file of a shard that is not the one it wrote (edited, missing, added).
    #[error("{}: {message}", file.display())]
    Data { file: PathBuf, message: String },
    /// A cell of a shard's `points.csv` that no shard writes (`column` is 1-based).
    #[error("{}:{line}: column {column} (`{name}`): {message}", file.display())]
    Cell {
        file: PathBuf,
        line: u64,
        column: usize,
        name: String,
        message: String,
    },
    /// An out dir that would replace a shard being merged.
    #[error(
        "the out dir {} {how} the shard {}: writing the merged report there would replace or delete a shard being merged; choose an out dir outside the shards",
        out.display(), part.display()
    )]
    OutDir {
        out: PathBuf,
        part: PathBuf,
        how: &'static str,
    },
}

impl MergeError {
    /// The file, line and field the error is about, where it names them (for `--json`).
    pub fn location(&self) -> (Option<String>, Option<usize>, Option<String>) {
        let shown = |p: &Path| Some(p.display().to_string());
        match self {
            MergeError::Manifest {
                file, line, field, ..
            } => (
                shown(file),
                *line,
                (!field.is_empty()).then(|| field.clone()),
            ),
            MergeError::Data { file, .. } => (shown(file), None, None),
            MergeError::Cell {
                file, line, name, ..
            } => (shown(file), usize::try_from(*line).ok(), Some(name.clone())),
            MergeError::OutDir { out, .. } => (shown(out), None, None),
            _ => (None, None, None),
        }
    }
}

/// `path` made absolute with its symbolic links resolved, also where its last components do
/// not exist yet (they are joined as written, `..` taking one off) or are a dangling link
/// (followed, up to 40 deep).
fn resolved(path: &Path, depth: usize) -> PathBuf {
    let parts: Vec<Component> = path.components().collect();
    for k in (0..=parts.len()).rev() {
        let head: PathBuf = parts[..k].iter().collect();
        let base = if k == 0 {
            std::env::current_dir()
        } else {
            head.canonicalize()
        };
        let mut p = match base {
            Ok(p) => p,
            Err(_) => match std::fs::read_link(&head) {
                Ok(to) if depth < 40 => {
                    let mut target = head.parent().unwrap_or(Path::new("")).join(to);
                    target.extend(&parts[k..]);
                    return resolved(&target, depth + 1);
                }
                _ => continue,
            },
        };
        for c in &parts[k..] {
            match c {
                Component::ParentDir => {
                    p.pop();
                }
                Component::CurDir => {}
                c => p.push(c),
            }
        }
        return p;
    }
    path.to_path_buf()
}

/// A directory's device and inode: the same through a bind mount as at its own path.
type Identity = (u64, u64);

/// The identity of `path`, if it exists, and of each of its existing ancestors.
fn identities(path: &Path) -> (Option<Identity>, Vec<Identity>) {
    let id = |p: &Path| {
        std::fs::metadata(p)
            .ok()
            .map(|m| crate::input::identity(&m))
    };
    let full = resolved(path, 0);
    (id(&full), full.ancestors().filter_map(id).collect())
}

/// Refuses an out dir that is, lies inside or holds one of the shards' directories `parts`,
/// compared as canonical paths (through symbolic links) and by device and inode (through bind
/// mounts): writing there would replace a shard being merged, or (replacing the directory that
/// holds it) delete it.
pub fn check_out_dir(out: &Path, parts: &[PathBuf]) -> Result<(), MergeError> {
    let target = resolved(out, 0);
    let (target_id, target_line) = identities(out);
    for part in parts {
        let input = resolved(part, 0);
        let (input_id, input_line) = identities(part);
        let how = if target == input || (target_id.is_some() && target_id == input_id) {
            "is"
        } else if target.starts_with(&input) || input_id.is_some_and(|i| target_line.contains(&i)) {
            "lies inside"
        } else if input.starts_with(&target) || target_id.is_some_and(|t| input_line.contains(&t)) {
            "holds"
        } else {
            continue;
        };
        return Err(MergeError::OutDir {
            out: out.to_path_buf(),
            part: part.clone(),
            how,
        });
    }
    Ok(())
}

/// Checks that the parts are every shard of one plan once, and collects their rows in id order.
pub fn merge(parts: Vec<Part>) -> Result<Finished, MergeError> {
    let Some(first) = parts.first() else {
        return Err(MergeError::Missing {
            missing: 0,
            shards: 0,
            have: "none".into(),
        });
    };
    let (info, shards) = (first.manifest.plan.clone(), first.manifest.shards);
    let mut by_shard: Vec<Option<&Part>> = vec![None; shards];
    for p in &parts {
        let m = &p.manifest;
        if m.plan.digest != info.digest || m.plan.name != info.name {
            let name = |i: &PlanInfo| format!("plan `{}` digest {}", i.name, i.digest);
            return Err(MergeError::Foreign {
                dir: p.dir.clone(),
                plan: name(&m.plan),
                first: first.dir.clone(),
                first_plan: name(&info),
            });
        }
        if m.plan.hevsize_version != info.hevsize_version {
            return Err(MergeError::Version {
                dir: p.dir.clone(),
                version: m.plan.hevsize_version.clone(),
                first: first.dir.clone(),
                first_version: info.hevsize_version.clone(),
            });
        }
        if m.shards != shards || m.shard >= shards || m.plan != info {
            return Err(MergeError::ShardCount {
                dir: p.dir.clone(),
                shard: m.shard,
                shards: m.shards,
                first: first.dir.clone(),
                first_shards: shards,
            });
        }
        if let Some(other) = by_shard[m.shard] {
            return Err(MergeError::Duplicate {
                shard: m.shard,
                shards,
                first: other.dir.clone(),
                second: p.dir.clone(),
            });
        }
        by_shard[m.shard] = Some(p);
    }
    if let Some(missing) = by_shard.iter().position(Option::is_none) {
        let have: Vec<String> = by_shard
            .iter()
            .enumerate()
            .filter(|(_, p)| p.is_some())
            .map(|(k, _)| k.to_string())
            .collect();
        return Err(MergeError::Missing {
            missing,
            shards,
            have: format!("shards {}", have.join(", ")),
        });
    }
    // Interleave: position i of the sorted list is row i / N of shard i mod N.
    let total: usize = parts.iter().map(|p| p.rows.len()).sum();
    if total != info.points {
        return Err(MergeError::Points {
            dir: first.dir.clone(),
            message: format!("the shards hold {total} points, the plan {}", info.points),
        });
    }
    let mut collector = Collector::new(info).map_err(|message| MergeError::Points {
        dir: first.dir.clone(),
        message,
    })?;
    for i in 0..total {
        let part = by_shard[i % shards].expect("every shard is present");
        let row = part
            .rows
            .get(i / shards)
            .ok_or_else(|| MergeError::Points {
                dir: part.dir.clone(),
                message: format!(
                    "holds {} points, fewer than its shard's share",
                    part.rows.len()
                ),
            })?;
        collector.push(row).map_err(|message| MergeError::Points {
            dir: part.dir.clone(),
            message,
        })?;
    }
    collector.finish().map_err(|message| MergeError::Points {
        dir: first.dir.clone(),
        message,
    })
}
