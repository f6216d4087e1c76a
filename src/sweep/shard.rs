//! Shards of a sweep: shard `K` of `N` runs the points at positions `i` with `i mod N = K` in
//! the point list sorted by id, so a shard holds the same points on every machine and rerun.
//! Each shard's report `part-K-of-N/` holds its `points.csv` and a manifest, which lists the
//! size and digest of every data file the shard wrote.

use serde::{Deserialize, Serialize};

use super::plan::MAX_POINTS;

/// The manifest of a shard's report.
pub const MANIFEST: &str = "manifest.toml";
/// The points of a report, one row each, sorted by id.
pub const POINTS: &str = "points.csv";
/// The most shards of a sweep.
pub const MAX_SHARDS: usize = 100_000;
/// The most points of one shard: its files must stay within the input limits that `merge`
/// reads them with (a 10 000-point capacity shard writes a 1.9 MB `points.csv` and a 0.28 MB
/// manifest, so 100 000 points take some 20 MB of the 256 MiB, and 3 MB of the 16 MiB);
/// a larger sweep takes more shards.
pub const MAX_SHARD_POINTS: usize = 100_000;

/// Shard `index` of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub fn new(index: usize, count: usize) -> Result<Self, String> {
        if count == 0 || count > MAX_SHARDS {
            return Err(format!("{count} shards: give 1 to {MAX_SHARDS} shards"));
        }
        if index >= count {
            return Err(format!(
                "shard {index} of {count}: shards are numbered 0 to {}",
                count - 1
            ));
        }
        Ok(Self { index, count })
    }

    /// `K/N`, as `--shard` takes it.
    pub fn parse(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}` is not a shard: give K/N, e.g. 0/3 (shards 0 to N-1)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k = k.trim().parse().map_err(|_| bad())?;
        let n = n.trim().parse().map_err(|_| bad())?;
        Self::new(k, n)
    }

    /// The shard's index from a batch engine's environment: `SLURM_ARRAY_TASK_ID` (a Slurm job
    /// array) or `JOB_COMPLETION_INDEX` (a Kubernetes Indexed Job), with `count` shards.
    pub fn from_environment(
        count: usize,
        slurm_array_task_id: Option<&str>,
        job_completion_index: Option<&str>,
    ) -> Result<Self, String> {
        if count == 0 || count > MAX_SHARDS {
            return Err(format!("--shards {count}: give 1 to {MAX_SHARDS} shards"));
        }
        let parse = |name: &str, v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| format!("{name}={v} is not a shard index (a whole number from 0)"))
        };
        let index = match (slurm_array_task_id, job_completion_index) {
            (Some(a), Some(b)) => {
                let (a, b) = (
                    parse("SLURM_ARRAY_TASK_ID", a)?,
                    parse("JOB_COMPLETION_INDEX", b)?,
                );
                if a != b {
                    return Err(format!(
                        "SLURM_ARRAY_TASK_ID={a} and JOB_COMPLETION_INDEX={b} disagree: unset one or give --shard K/N"
                    ));
                }
                a
            }
            (Some(a), None) => parse("SLURM_ARRAY_TASK_ID", a)?,
            (None, Some(b)) => parse("JOB_COMPLETION_INDEX", b)?,
            (None, None) => {
                return Err(format!(
                    "--shards {count} takes the shard index from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX, and neither is set: give --shard K/{count}"
                ));
            }
        };
        Self::new(index, count).map_err(|e| {
            format!(
                "{e} (the index comes from the environment: a Slurm array must be --array=0-{})",
                count - 1
            )
        })
    }

    /// How many of a plan's `points` this shard holds.
    pub fn share(self, points: usize) -> usize {
        points / self.count + usize::from(points % self.count > self.index)
    }

    /// Whether the point at `position` of the sorted point list is this shard's.
    pub fn holds(self, position: usize) -> bool {
        position % self.count == self.index
    }

    /// `part-K-of-N`.
    pub fn dir_name(self) -> String {
        format!("part-{}-of-{}", self.index, self.count)
    }
}

/// What identifies a plan's report: the same in every shard and in the merged summary.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlanInfo {
    pub name: String,
    /// FNV-1a 64 of the plan's text and its points' ids (which hash the specs and cycles).
    pub digest: String,
    pub hevsize_version: String,
    pub evaluation: String,
    /// Points of the whole plan.
    pub points: usize,
    /// The columns of `points.csv`.
    pub columns: Vec<String>,
    pub objectives: Vec<ObjectiveInfo>,
}

#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ObjectiveInfo {
    pub column: String,
    pub goal: String,
}

/// A file a shard wrote, as its manifest records it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileDigest {
    /// Its name in the shard's directory.
    pub path: String,
    pub size_bytes: u64,
    /// [`crate::digest::digest_hex`] of its bytes.
    pub digest_xxh64: String,
}

impl FileDigest {
    pub fn of(path: &str, bytes: &[u8]) -> Self {
        Self {
            path: path.to_string(),
            size_bytes: bytes.len() as u64,
            digest_xxh64: crate::digest::digest_hex(bytes),
        }
    }
}

/// A shard's manifest.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    pub shard: usize,
    pub shards: usize,
    pub plan: PlanInfo,
    /// The ids of the shard's points, in order.
    pub point_ids: Vec<String>,
    /// Every data file the shard wrote (all but the manifest and the report's marker).
    pub files: Vec<FileDigest>,
}

impl Manifest {
    /// Checks every number of a manifest as read against what a shard can hold, before anything
    /// is sized by it: the field and what is wrong, with the valid range.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        if !(1..=MAX_SHARDS).contains(&self.shards) {
            return Err((
                "shards",
                format!("{} shards: a sweep has 1 to {MAX_SHARDS}", self.shards),
            ));
        }
        if self.shard >= self.shards {
            return Err((
                "shard",
                format!(
                    "shard {} of {}: shards are numbered 0 to {}",
                    self.shard,
                    self.shards,
                    self.shards - 1
                ),
            ));
        }
        let points = self.plan.points;
        if !(1..=MAX_POINTS).contains(&points) {
            return Err((
                "plan.points",
                format!("{points} points: a plan has 1 to {MAX_POINTS}"),
            ));
        }
        let share = Shard::new(self.shard, self.shards)
            .map_err(|m| ("shards", m))?
            .share(points);
        if share > MAX_SHARD_POINTS {
            return Err((
                "point_ids",
                format!("{share} points: a shard holds at most {MAX_SHARD_POINTS}"),
            ));
        }
        if self.point_ids.len() != share {
            return Err((
                "point_ids",
                format!(
                    "lists {} points: shard {} of {} of a {points}-point plan holds {share}",
                    self.point_ids.len(),
                    self.shard,
                    self.shards
                ),
            ));
        }
        let objectives = self.plan.objectives.len();
        if !(2..=self.plan.columns.len()).contains(&objectives) {
            return Err((
                "plan.objectives",
                format!(
                    "{objectives} objectives: a plan has 2 to its number of columns ({})",
                    self.plan.columns.len()
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_k_of_n_and_refuses_out_of_range() {
        assert_eq!(Shard::parse("2/7"), Ok(Shard { index: 2, count: 7 }));
        assert!(Shard::parse("7/7").unwrap_err().contains("numbered 0 to 6"));
        assert!(Shard::parse("0/0").is_err());
        assert!(Shard::parse("1-3").unwrap_err().contains("K/N"));
    }

    #[test]
    fn index_from_slurm_or_kubernetes() {
        assert_eq!(
            Shard::from_environment(3, Some("2"), None),
            Ok(Shard { index: 2, count: 3 })
        );
        assert_eq!(
            Shard::from_environment(3, None, Some("0")),
            Ok(Shard { index: 0, count: 3 })
        );
        assert_eq!(
            Shard::from_environment(3, Some("1"), Some("1")),
            Ok(Shard { index: 1, count: 3 })
        );
        assert!(
            Shard::from_environment(3, Some("1"), Some("2"))
                .unwrap_err()
                .contains("disagree")
        );
        assert!(
            Shard::from_environment(3, Some("3"), None)
                .unwrap_err()
                .contains("--array=0-2")
        );
        assert!(
            Shard::from_environment(3, None, None)
                .unwrap_err()
                .contains("neither is set")
        );
        assert!(Shard::from_environment(3, Some("x"), None).is_err());
        // a count of 0 is refused before the index is looked at (it underflowed the message's
        // `count - 1`)
        for env in [Some("0"), None] {
            assert_eq!(
                Shard::from_environment(0, env, None),
                Err(format!("--shards 0: give 1 to {MAX_SHARDS} shards"))
            );
        }
    }

    #[test]
    fn a_share_counts_the_positions_a_shard_holds() {
        for (points, count) in [(24, 7), (5, 8), (1, 1), (100, 10)] {
            for index in 0..count {
                let s = Shard::new(index, count).unwrap();
                assert_eq!(s.share(points), (0..points).filter(|&i| s.holds(i)).count());
            }
        }
    }

    #[test]
    fn shards_partition_the_positions() {
        let shards: Vec<Shard> = (0..7).map(|k| Shard::new(k, 7).unwrap()).collect();
        for i in 0..100 {
            assert_eq!(shards.iter().filter(|s| s.holds(i)).count(), 1);
            assert!(shards[i % 7].holds(i));
        }
    }
}
