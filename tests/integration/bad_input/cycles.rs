//! Bad cycle files: empty, header only, time not increasing, a bad speed or column, an unknown
//! built-in name, a path that is a directory or missing, a cycle beyond the length limits.

use std::fs;
use std::path::Path;

use hevsize::cycle::{MAX_DURATION_S, MAX_PHASES, MAX_SAMPLES};

use super::{EXIT_INVALID, assert_says, line_of, run_failing};

/// Runs the MHEV over a bad cycle file: exit 2, and `cycle.csv:LINE:` on stderr when `line` is
/// given.
fn cycle_case(csv: &str, line: Option<usize>, says: &str) {
    let dir = tempfile::tempdir().unwrap();
    let cycle = dir.path().join("cycle.csv");
    fs::write(&cycle, csv).unwrap();
    let failed = run_failing(
        dir.path(),
        &[
            "simulate",
            "--vehicle",
            crate::shipped_vehicle("p2_mhev").to_str().unwrap(),
            "--cycle",
            cycle.to_str().unwrap(),
        ],
    );
    assert_eq!(failed.code, EXIT_INVALID, "{csv:?}\n{}", failed.stderr);
    assert!(
        failed.stderr.contains("cycle.csv"),
        "the file is not named:\n{}",
        failed.stderr
    );
    if let Some(line) = line {
        assert!(
            failed.stderr.contains(&format!("cycle.csv:{line}:")),
            "{csv:?}: stderr does not hold `cycle.csv:{line}:`\n{}",
            failed.stderr
        );
    }
    assert_says(&failed.stderr, says);
}

#[test]
fn cycle_empty_file() {
    cycle_case("", None, "empty");
}

#[test]
fn cycle_time_not_increasing() {
    let csv = "# a comment line counts\ntime_s,speed_kmh\n0,0\n1,5\n2,7\n2,8\n3,0\n";
    cycle_case(csv, Some(line_of(csv, "2,8")), "does not increase");
}

#[test]
fn cycle_negative_speed() {
    let csv = "time_s,speed_kmh\n0,0\n1,3\n2,-5\n3,0\n";
    cycle_case(csv, Some(line_of(csv, "2,-5")), "negative speed");
}

#[test]
fn cycle_nan_speed() {
    let csv = "time_s,speed_kmh\n0,0\n1,3\n2,NaN\n3,0\n";
    cycle_case(csv, Some(line_of(csv, "2,NaN")), "not a finite number");
}

#[test]
fn cycle_unknown_column() {
    let csv = "time_s,speed_kmh,rpm\n0,0,800\n1,3,900\n";
    cycle_case(
        csv,
        Some(line_of(csv, "time_s,speed_kmh,rpm")),
        "unknown column `rpm`",
    );
}

#[test]
fn cycle_unknown_built_in_name() {
    let dir = tempfile::tempdir().unwrap();
    let failed = run_failing(
        dir.path(),
        &[
            "simulate",
            "--vehicle",
            crate::shipped_vehicle("p2_mhev").to_str().unwrap(),
            "--cycle",
            "wltc_class9",
        ],
    );
    assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
    assert!(failed.stderr.contains("wltc_class9"), "{}", failed.stderr);
    assert_says(&failed.stderr, "no built-in cycle of that name");
}

#[test]
fn cycle_header_only() {
    cycle_case(
        "time_s,speed_kmh\n",
        None,
        "a cycle needs at least 2 samples, found 0",
    );
}

/// Runs the MHEV over `--cycle <cycle>` and expects exit 2 naming `name` and saying `says`.
fn cycle_path_case(dir: &Path, cycle: &Path, name: &str, says: &str) {
    let failed = run_failing(
        dir,
        &[
            "simulate",
            "--vehicle",
            crate::shipped_vehicle("p2_mhev").to_str().unwrap(),
            "--cycle",
            cycle.to_str().unwrap(),
        ],
    );
    assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
    assert!(
        failed.stderr.contains(name),
        "{name} not named:\n{}",
        failed.stderr
    );
    assert_says(&failed.stderr, says);
}

#[test]
fn cycle_file_that_is_a_directory() {
    let dir = tempfile::tempdir().unwrap();
    let cycle = dir.path().join("cycle_dir");
    fs::create_dir(&cycle).unwrap();
    cycle_path_case(
        dir.path(),
        &cycle,
        "cycle_dir",
        "cannot read the cycle file",
    );
    // and with a CSV extension, so that it is not taken for a built-in name
    let cycle = dir.path().join("cycle_dir.csv");
    fs::create_dir(&cycle).unwrap();
    cycle_path_case(
        dir.path(),
        &cycle,
        "cycle_dir.csv",
        "cannot read the cycle file",
    );
}

#[test]
fn cycle_file_missing() {
    let dir = tempfile::tempdir().unwrap();
    let cycle = dir.path().join("no_such_cycle.csv");
    cycle_path_case(
        dir.path(),
        &cycle,
        "no_such_cycle.csv",
        "cannot read the cycle file",
    );
}

/// A cycle CSV at 10 km/h of `samples` samples `step_s` apart, the phase named after each sample
/// where `phases` is true.
fn steady_cycle(samples: usize, step_s: f64, phases: bool) -> String {
    let mut csv = String::from(if phases {
        "time_s,speed_kmh,phase\n"
    } else {
        "time_s,speed_kmh\n"
    });
    for i in 0..samples {
        let t = i as f64 * step_s;
        csv.push_str(&if phases {
            format!("{t},10,p{i}\n")
        } else {
            format!("{t},10\n")
        });
    }
    csv
}

#[test]
fn cycle_with_more_phases_than_the_limit() {
    // Sample 0 starts no phase (an interval belongs to its later sample): samples 1..=1001 are
    // 1001 phases, refused at the line of sample 1001 (the header is line 1).
    let csv = steady_cycle(MAX_PHASES + 2, 1.0, true);
    cycle_case(
        &csv,
        Some(MAX_PHASES + 3),
        &format!(
            "is phase {}: a cycle may have at most {MAX_PHASES} phases",
            MAX_PHASES + 1
        ),
    );
}

#[test]
fn cycle_longer_than_the_limit() {
    // samples a minute apart: the first beyond seven days is refused at its line
    let step_s = 60.0;
    let last_ok = (MAX_DURATION_S / step_s) as usize;
    let csv = steady_cycle(last_ok + 2, step_s, false);
    cycle_case(
        &csv,
        Some(last_ok + 3),
        "a cycle may last at most 604800 s (7 days of driving",
    );
}

#[test]
fn cycle_with_more_samples_than_the_limit() {
    // at 10 Hz, a little more than a day: within the duration limit, beyond the samples' one
    let csv = steady_cycle(MAX_SAMPLES + 1, 0.1, false);
    cycle_case(
        &csv,
        Some(MAX_SAMPLES + 2),
        &format!("more than {MAX_SAMPLES} samples: a cycle may have at most {MAX_SAMPLES}"),
    );
}
