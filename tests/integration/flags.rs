//! Flag ranges and the bounds on a command's work (issue 8, items 5, 9 and 11): every number is
//! checked before any work starts, negative numbers reach the range check, huge values print
//! in scientific notation, a grid or list too large is refused with its count, and a failed
//! sweep point names its capacity.

use std::path::Path;

use assert_cmd::Command;

use super::shipped_vehicle;

/// What a refused run printed, after checking that it exited with `code` and wrote nothing.
fn refused(command: &str, stem: &str, extra: &[&str], code: i32) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let output = Command::cargo_bin("hevsize")
        .unwrap()
        .arg(command)
        .arg("--vehicle")
        .arg(shipped_vehicle(stem))
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .args(extra)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(code), "{extra:?}:\n{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!Path::new(&out).exists(), "a refused run wrote {out:?}");
    stderr
}

fn says(stderr: &str, phrase: &str) {
    assert!(
        stderr.contains(phrase),
        "stderr does not say `{phrase}`:\n{stderr}"
    );
}

#[test]
fn a_largest_capacity_below_the_smallest_is_refused_not_a_panic() {
    // Today's main: exit 101, `clamp` with min > max in the target sizing.
    let e = refused("capacity", "p2_phev", &["--max-kwh", "0.4"], 2);
    says(&e, "--max-kwh 0.4: must be in [0.5, 500] kWh");
}

#[test]
fn a_tentative_capacity_above_the_largest_is_refused() {
    let e = refused(
        "capacity",
        "p2_phev",
        &["--max-kwh", "20", "--tentative-kwh", "30"],
        2,
    );
    says(
        &e,
        "--tentative-kwh 30: must be in [0.5, 20] kWh (up to --max-kwh)",
    );
}

#[test]
fn negative_numbers_reach_the_range_check() {
    // Today's main: "unexpected argument '-5'" from the argument parser.
    let e = refused("capacity", "p2_phev", &["--sweep", "-5"], 2);
    says(&e, "--sweep -5: must be in [0.5, 500] kWh");
    let e = refused("power", "p2_mhev", &["--power-max-kw", "-60"], 2);
    says(&e, "--power-max-kw -60: must be in (0, 1000] kW");
    let e = refused("simulate", "p2_mhev", &["--soc-init", "-0.5"], 2);
    says(&e, "--soc-init -0.5 is outside");
}

#[test]
fn huge_values_print_in_scientific_notation() {
    let e = refused("capacity", "p2_phev", &["--target-co2", "1e308"], 2);
    says(&e, "--target-co2 1e308: must be in (0, 1000] g/km");
    assert!(!e.contains("00000000000"), "{e}");
    let e = refused(
        "power",
        "p2_mhev",
        &["--em-power-kw", "1e300", "--em-base-speed-rpm", "1500"],
        2,
    );
    says(&e, "--em-power-kw 1e300: must be in (0, 1000] kW");
}

#[test]
fn non_finite_values_are_refused() {
    let e = refused("capacity", "p2_phev", &["--sweep", "10,inf"], 2);
    says(&e, "--sweep inf: must be in [0.5, 500] kWh");
    let e = refused("simulate", "p2_mhev", &["--s", "NaN"], 2);
    says(&e, "--s NaN: must be in [0, 100]");
}

#[test]
fn a_recovery_map_past_its_cap_is_refused_with_its_count() {
    // Today's main: past 10 minutes and 7 GB.
    let e = refused("power", "p2_mhev", &["--power-step-kw", "1e-6"], 2);
    // 6e7 power steps times 56 speeds
    says(&e, "has 3.36e9 cells, at most 250000 are allowed");
    let e = refused("power", "p2_mhev", &["--speed-step-rpm", "0.001"], 2);
    // 60 powers times 5 500 001 speeds
    says(&e, "has 3.3000006e8 cells, at most 250000 are allowed");
}

#[test]
fn a_grid_step_above_its_range_is_refused() {
    let e = refused("power", "p2_mhev", &["--power-step-kw", "80"], 2);
    says(
        &e,
        "--power-step-kw 80: must be in (0, 60] kW (up to --power-max-kw)",
    );
    let e = refused("power", "p2_mhev", &["--speed-min-rpm", "7000"], 2);
    says(
        &e,
        "--speed-min-rpm 7000: must be in (0, 6000] rpm (up to --speed-max-rpm)",
    );
}

#[test]
fn a_list_past_its_cap_is_refused_with_its_count() {
    let many = vec!["10"; 101].join(",");
    let e = refused("capacity", "p2_phev", &["--sweep", &many], 2);
    says(&e, "--sweep: 101 values, at most 100");
    let e = refused("power", "p2_mhev", &["--validate-kw", &many], 2);
    says(&e, "--validate-kw: 101 values, at most 100");
}

#[test]
fn a_failed_sweep_point_names_its_capacity() {
    // Today's main says only "trace miss at t = ... s". A 500 kWh pack weighs several tonnes:
    // the engine and EM cannot carry it through the WLTC's extra-high phase.
    let e = refused("capacity", "p2_phev", &["--sweep", "10,500"], 3);
    says(
        &e,
        "the CD+CS test with a 500 kWh battery: trace miss at t = ",
    );
}
