//! Merging the shards of a sweep: every shard of one plan exactly once, every point exactly
//! once, then the same report as the unsharded run.

use std::path::{Path, PathBuf};

use super::collect::{Collector, Finished};
use super::shard::{MANIFEST, Manifest, POINTS, PlanInfo};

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
}

/// A shard's report as read.
#[derive(Debug, Clone)]
pub struct Part {
    pub dir: PathBuf,
    pub manifest: Manifest,
    /// The rows of its `points.csv`, in order.
    pub rows: Vec<Vec<String>>,
}

/// Reads the shard report in `dir`.
pub fn read_part(dir: &Path) -> Result<Part, MergeError> {
    let not = |message: String| MergeError::NotAShard {
        dir: dir.to_path_buf(),
        message,
    };
    let text = std::fs::read_to_string(dir.join(MANIFEST))
        .map_err(|e| not(format!("cannot read its {MANIFEST}: {e}")))?;
    let manifest: Manifest =
        toml::from_str(&text).map_err(|e| not(format!("{MANIFEST}: {}", e.message())))?;
    let points = |message: String| MergeError::Points {
        dir: dir.to_path_buf(),
        message,
    };
    let mut reader = csv::Reader::from_path(dir.join(POINTS))
        .map_err(|e| points(format!("cannot read its {POINTS}: {e}")))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| points(format!("{POINTS}: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    if header != manifest.plan.columns {
        return Err(points(format!(
            "the columns of {POINTS} are not those its manifest names"
        )));
    }
    let rows = reader
        .records()
        .map(|r| {
            r.map(|r| r.iter().map(str::to_string).collect::<Vec<_>>())
                .map_err(|e| points(format!("{POINTS}: {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let ids: Vec<&String> = rows.iter().map(|r| &r[0]).collect();
    if ids.len() != manifest.point_ids.len()
        || ids.iter().zip(&manifest.point_ids).any(|(a, b)| *a != b)
    {
        return Err(points(format!(
            "its {POINTS} holds {} points, not the {} its manifest lists",
            ids.len(),
            manifest.point_ids.len()
        )));
    }
    Ok(Part {
        dir: dir.to_path_buf(),
        manifest,
        rows,
    })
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
