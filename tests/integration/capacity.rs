//! `hevsize capacity` against the paper's section 5.1 (Tables 4 and 5, the indices of 5.1.1).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use assert_cmd::Command;

fn vehicle() -> PathBuf {
    crate::shipped_vehicle("p2_phev")
}

fn run_capacity(out: &Path, extra: &[&str], threads: &str) -> toml::Table {
    crate::run_report("capacity", "p2_phev", out, extra, threads)
}

/// The shipped run, once for all tests here.
fn shipped() -> &'static (tempfile::TempDir, toml::Table) {
    static RUN: OnceLock<(tempfile::TempDir, toml::Table)> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let summary = run_capacity(dir.path(), &[], "2");
        (dir, summary)
    })
}

fn num(v: &toml::Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .unwrap_or_else(|| panic!("not a number: {v:?}"))
}

fn get<'a>(t: &'a toml::Table, path: &str) -> &'a toml::Value {
    let mut parts = path.split('.');
    let mut v = &t[parts.next().unwrap()];
    for p in parts {
        v = &v[p];
    }
    v
}

#[test]
fn em_from_the_ice_only_locus() {
    // Paper 5.1.1: 350 N m at 2500 rpm; the band 330-370 N m at 2000-3000 rpm.
    let s = &shipped().1;
    let t = num(get(s, "em.peak_torque_nm"));
    let w = num(get(s, "em.base_speed_rpm"));
    assert!((330.0..=370.0).contains(&t), "peak torque {t}");
    assert!((2000.0..=3000.0).contains(&w), "base speed {w}");
    // The locus file holds the point the EM was sized on.
    let locus = std::fs::read_to_string(shipped().0.path().join("ice_torque_locus.csv")).unwrap();
    let max = locus
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!((max - t).abs() < 1e-9);
}

#[test]
fn electric_performance_near_the_paper() {
    // Paper 5.1.1: 5.4 s, 32.4 s, 103 km/h on 6 %, 32 % at 30 km/h, 12 % at 60 km/h (within 20 %).
    let s = &shipped().1;
    for (key, paper) in [
        ("time_0_50_kmh_s", 5.4),
        ("time_0_120_kmh_s", 32.4),
        ("speed_on_6_percent_kmh", 103.0),
        ("gradeability_30_kmh_percent", 32.0),
        ("gradeability_60_kmh_percent", 12.0),
    ] {
        let v = num(get(s, &format!("ev_performance.{key}")));
        assert!(
            (v - paper).abs() <= 0.2 * paper,
            "{key}: {v} vs the paper's {paper}"
        );
    }
}

#[test]
fn sweep_rows_follow_table_4_trends() {
    let s = &shipped().1;
    let rows = s["sweep"].as_array().unwrap();
    assert_eq!(rows.len(), 8);
    // Table 4 battery masses at 113 Wh/kg: 44 89 133 177 221 266 310 354 kg.
    for (r, kg) in rows
        .iter()
        .zip([44.0, 89.0, 133.0, 177.0, 221.0, 266.0, 310.0, 354.0])
    {
        assert!((num(&r["battery_mass_kg"]) - kg).abs() <= 0.6, "{r:?}");
    }
    // Range grows and CO2 falls with capacity; the range is linear (R^2 >= 0.99).
    let range: Vec<f64> = rows.iter().map(|r| num(&r["r_cda_km"])).collect();
    let co2: Vec<f64> = rows.iter().map(|r| num(&r["co2_weighted_g_km"])).collect();
    assert!(range.windows(2).all(|w| w[1] > w[0]), "{range:?}");
    assert!(co2.windows(2).all(|w| w[1] < w[0]), "{co2:?}");
    assert!(num(get(s, "range_fit_km_per_kwh.r_squared")) >= 0.99);
    // The cumulative UF is phi(R_CDA) of REFERENCE.md's curve.
    let eu_2017 = hevsize::wltp::utility_factor::UtilityFactor::eu_2017();
    for r in rows {
        let phi = eu_2017.value(num(&r["r_cda_km"]));
        assert!((num(&r["utility_factor_r_cda"]) - phi).abs() < 1e-12);
    }
}

#[test]
fn target_sizing_is_verified_and_the_cs_cycle_is_balanced() {
    let s = &shipped().1;
    assert!((num(get(s, "wltp.co2_weighted_g_km")) - 48.0).abs() <= 1.0);
    let iterations = s["iterations"].as_array().unwrap();
    assert!(!iterations.is_empty());
    let last = iterations.last().unwrap();
    assert!((num(&last["co2_weighted_g_km"]) - 48.0).abs() <= 1.0);
    assert_eq!(get(s, "wltp.confirmation.break_off").as_bool(), Some(true));
    assert_eq!(get(s, "wltp.confirmation.balanced").as_bool(), Some(true));
    let s_mid = num(get(s, "wltp.s_mid"));
    assert!((0.5..=8.0).contains(&s_mid));
    // Paper 5.1.1: a peak EM current of 270 A at 350 V; the band 230-310 A.
    let i = num(get(s, "wltp.peak_em_current_a"));
    assert!((230.0..=310.0).contains(&i), "peak current {i}");
    // The pack holds the sized capacity: 95 cells in series for 350 V, whole strings.
    assert_eq!(num(get(s, "pack.cells_in_series")), 95.0);
    assert!(num(get(s, "pack.energy_kwh")) >= num(get(s, "battery.capacity_kwh")));
    for f in [
        "sweep.csv",
        "cd_cs_trace.csv",
        "phases.csv",
        "ice_torque_locus.csv",
        "ev_performance.csv",
        "fig10_em_working_points.svg",
        "fig11_soc_speed.svg",
        "fig12_capacity_sweep.svg",
    ] {
        let text = std::fs::read_to_string(shipped().0.path().join(f)).unwrap();
        assert!(!text.contains("NaN") && !text.contains("inf"), "{f}");
    }
}

#[test]
fn same_bytes_with_one_and_two_threads() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    run_capacity(a.path(), &["--sweep", "10,30"], "1");
    run_capacity(b.path(), &["--sweep", "10,30"], "2");
    crate::assert_same_reports(a.path(), b.path(), 9);
}

#[test]
fn unreachable_and_bad_targets() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    // `hevsize capacity <flags>` must exit with `code`; returns its stderr.
    let fails = |flags: &[&str], code: i32| {
        let run = Command::cargo_bin("hevsize")
            .unwrap()
            .arg("capacity")
            .args(flags)
            .arg("--vehicle")
            .arg(vehicle())
            .arg("--out")
            .arg(&out)
            .assert()
            .code(code);
        String::from_utf8_lossy(&run.get_output().stderr).to_string()
    };
    let err = fails(
        &["--target-co2", "2", "--max-kwh", "30", "--sweep", "10"],
        3,
    );
    assert!(
        err.contains("out of reach") && err.contains("30 kWh"),
        "{err}"
    );
    fails(&["--target-co2", "-5"], 2);
    // A target above what the hybrid reaches on fuel alone needs no battery: eq. 4 gives phi <= 0.
    let err = fails(&["--target-co2", "250", "--sweep", "10"], 3);
    assert!(err.contains("needs no plug-in battery"), "{err}");
    assert!(!out.exists());
}
