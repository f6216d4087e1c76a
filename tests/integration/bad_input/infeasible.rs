//! Infeasible runs (exit 3): a trace no powertrain meets, gears that cannot follow the cycle,
//! targets no machine or capacity reaches; each leaves an earlier report as it was.

use std::fs;
use std::path::Path;

use super::{
    EXIT_INFEASIBLE, EXIT_INVALID, Failed, assert_says, entries, hevsize, mutate, mutate_text,
    run_failing, run_failing_into, workdir,
};

/// 0 to 150 km/h in 5 s: 8.3 m/s2, beyond any road vehicle.
const DRAG_RACE: &str = "time_s,speed_kmh\n0,0\n1,30\n2,60\n3,90\n4,120\n5,150\n6,150\n";

/// The time in `trace miss at t = <time> s`.
fn miss_time(stderr: &str) -> f64 {
    let needle = "trace miss at t = ";
    let at = stderr
        .find(needle)
        .unwrap_or_else(|| panic!("no `{needle}` on stderr:\n{stderr}"));
    let rest = &stderr[at + needle.len()..];
    let end = rest.find(' ').unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|_| panic!("no time after `{needle}`:\n{stderr}"))
}

#[test]
fn acceleration_no_powertrain_can_meet() {
    let dir = tempfile::tempdir().unwrap();
    let cycle = dir.path().join("drag_race.csv");
    fs::write(&cycle, DRAG_RACE).unwrap();
    for ems in ["ice-only", "ecms"] {
        let failed = run_failing(
            dir.path(),
            &[
                "simulate",
                "--vehicle",
                crate::shipped_vehicle("p2_mhev").to_str().unwrap(),
                "--cycle",
                cycle.to_str().unwrap(),
                "--ems",
                ems,
            ],
        );
        assert_eq!(failed.code, EXIT_INFEASIBLE, "{ems}: {}", failed.stderr);
        // The very first second already asks 8.3 m/s2: the miss is in the first step (0..1 s).
        let t = miss_time(&failed.stderr);
        assert!((0.0..=1.0).contains(&t), "{ems}: miss at {t} s");
    }
}

#[test]
fn a_failed_run_leaves_the_earlier_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let cycle = dir.path().join("drag_race.csv");
    fs::write(&cycle, DRAG_RACE).unwrap();
    let vehicle = crate::shipped_vehicle("p2_mhev");
    hevsize()
        .args(["simulate", "--ems", "ice-only", "--vehicle"])
        .arg(&vehicle)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let summary = fs::read(out.join("summary.toml")).unwrap();
    let trace = fs::read(out.join("trace.csv")).unwrap();
    let output = hevsize()
        .args(["simulate", "--ems", "ice-only", "--vehicle"])
        .arg(&vehicle)
        .arg("--cycle")
        .arg(&cycle)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(EXIT_INFEASIBLE));
    assert_eq!(fs::read(out.join("summary.toml")).unwrap(), summary);
    assert_eq!(fs::read(out.join("trace.csv")).unwrap(), trace);
    assert_eq!(entries(dir.path()), ["drag_race.csv", "out"]);
}

/// Runs `hevsize <args> --out <dir>/out` over an earlier report (a sentinel file in the out
/// dir) and checks that the run failed and left that report and the directory as they were.
fn run_failing_over_report(dir: &Path, args: &[&str]) -> Failed {
    let out = dir.join("out");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("summary.toml"), "earlier = true\n").unwrap();
    let failed = run_failing_into(dir, &out, args);
    assert_eq!(
        entries(&out),
        ["summary.toml"],
        "the earlier report changed"
    );
    assert_eq!(
        fs::read_to_string(out.join("summary.toml")).unwrap(),
        "earlier = true\n"
    );
    failed
}

#[test]
fn gears_that_cannot_follow_the_cycle() {
    // Two tiny ratios on a direct axle: 0.3 at 50 km/h turns the gearbox input at 114 rpm,
    // so the converter slips at its lock-up speed and the engine would need 15 times the
    // wheel torque. The spec is valid; the cycle is infeasible.
    let text = mutate_text(
        &mutate_text(
            &mutate(
                "gear_ratios = [4.55, 2.96, 2.07, 1.69, 1.27, 1.0, 0.85, 0.65]",
                "gear_ratios = [0.3, 0.2]",
            ),
            "gear_efficiencies = [0.97, 0.97, 0.97, 0.975, 0.975, 0.985, 0.975, 0.975]",
            "gear_efficiencies = [0.97, 0.97]",
        ),
        "final_drive_ratio = 3.62",
        "final_drive_ratio = 1.0",
    );
    let dir = workdir();
    let spec = dir.path().join("tiny_gears.toml");
    fs::write(&spec, &text).unwrap();
    let spec_arg = spec.to_str().unwrap();
    hevsize()
        .args(["validate", "--vehicle", spec_arg])
        .assert()
        .success();
    for ems in ["ice-only", "ecms"] {
        let failed = run_failing_over_report(
            dir.path(),
            &["simulate", "--vehicle", spec_arg, "--ems", ems],
        );
        assert_eq!(failed.code, EXIT_INFEASIBLE, "{ems}: {}", failed.stderr);
        assert_says(&failed.stderr, "trace miss at t =");
        fs::remove_dir_all(dir.path().join("out")).unwrap();
    }
}

fn power_failing(extra: &[&str]) -> Failed {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = crate::shipped_vehicle("p2_mhev");
    let mut args = vec!["power", "--vehicle", vehicle.to_str().unwrap()];
    args.extend_from_slice(extra);
    run_failing(dir.path(), &args)
}

#[test]
fn recovery_target_above_100_percent() {
    let failed = power_failing(&["--target-recovery", "1.5"]);
    assert_eq!(failed.code, EXIT_INVALID, "{}", failed.stderr);
    assert_says(
        &failed.stderr,
        "--target-recovery 1.5: must be in [0.01, 1] (a share of the braking energy",
    );
}

#[test]
fn recovery_target_no_em_on_the_grid_reaches() {
    let failed = power_failing(&["--target-recovery", "0.999", "--power-max-kw", "3"]);
    assert_eq!(failed.code, EXIT_INFEASIBLE, "{}", failed.stderr);
    assert_says(
        &failed.stderr,
        "no EM on the grid (up to 3 kW) recovers 99.9 % of the braking energy",
    );
}

#[test]
fn recovery_target_unreachable_leaves_the_earlier_report() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = crate::shipped_vehicle("p2_mhev");
    let failed = run_failing_over_report(
        dir.path(),
        &[
            "power",
            "--vehicle",
            vehicle.to_str().unwrap(),
            "--target-recovery",
            "0.999",
            "--power-max-kw",
            "3",
        ],
    );
    assert_eq!(failed.code, EXIT_INFEASIBLE, "{}", failed.stderr);
}

#[test]
fn co2_target_no_capacity_reaches() {
    let dir = tempfile::tempdir().unwrap();
    let vehicle = crate::shipped_vehicle("p2_phev");
    let failed = run_failing_over_report(
        dir.path(),
        &[
            "capacity",
            "--vehicle",
            vehicle.to_str().unwrap(),
            "--target-co2",
            "1",
            "--max-kwh",
            "10",
        ],
    );
    assert_eq!(failed.code, EXIT_INFEASIBLE, "{}", failed.stderr);
    assert_says(
        &failed.stderr,
        "a weighted CO2 of 1 g/km is out of reach: no pack up to 10 kWh meets it; the best of \
         those tried,",
    );
}
