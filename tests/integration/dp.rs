//! `--ems dp`, the global optimum of a charge-sustaining run: it finds the
//! brute-force optimum of a tiny cycle, never burns more than a balanced constant-s ECMS run
//! ending as low, converges on its SoC grid, and sustains charge on the built-in cycles.

use assert_cmd::Command;
use hevsize::control::equivalence::SPolicy;
use hevsize::cycle::Cycle;
use hevsize::demand::Demand;
use hevsize::ems::dp::candidates::step_candidates;
use hevsize::ems::dp::{DEFAULT_BAND_WH, DpSettings, Solution, solve};
use hevsize::ems::replay::ReplayManager;
use hevsize::sim::{Options, Run, simulate};
use hevsize::vehicle::Vehicle;
use hevsize::wltp::charge_sustaining::{CsCheck, balance_fraction, tune_s};

fn load(stem: &str) -> Vehicle {
    hevsize::spec::load(&crate::shipped_vehicle(stem)).expect("shipped vehicle loads")
}

/// The charge-sustaining start SoC used for each vehicle: the mild hybrid's spec value (the
/// middle of its window), the plug-in's sustaining level (soc_max_1 of its hysteresis policy).
fn start_soc(stem: &str) -> f64 {
    match stem {
        "p2_mhev" => 0.55,
        _ => 0.25,
    }
}

/// The DP from `soc` on `soc_points` points, ending at or above `end_soc_min`.
pub fn dp(v: &Vehicle, demand: &Demand, soc: f64, end_soc_min: f64, soc_points: usize) -> Solution {
    solve(
        v,
        demand,
        soc,
        DpSettings {
            soc_points,
            band_wh: DEFAULT_BAND_WH,
            end_soc_min,
        },
    )
    .expect("the DP finds a policy")
}

/// The DP's policy run through the plant from `soc`.
pub fn replay(v: &Vehicle, demand: &Demand, cycle: &Cycle, soc: f64, s: &Solution) -> Run {
    simulate(
        v,
        demand,
        cycle.phases.len(),
        ReplayManager { splits: &s.splits },
        soc,
        Options::default(),
    )
    .map(|(run, _)| run)
    .expect("the replay runs")
}

/// The least fuel over every sequence of allowed candidates (the primary ones, the fallbacks
/// only where no primary one is allowed: the DP's and the ECMS's rule) that ends at or above
/// `target`, by exhaustive search with the exact SoC.
fn brute_force(v: &Vehicle, demand: &Demand, soc: f64, target: f64) -> Option<f64> {
    let b = &v.drive.battery;
    let tables: Vec<_> = demand.steps.iter().map(|s| step_candidates(v, s)).collect();
    fn walk(
        v: &Vehicle,
        demand: &Demand,
        tables: &[hevsize::ems::dp::candidates::StepCandidates],
        k: usize,
        soc: f64,
        target: f64,
    ) -> Option<f64> {
        if k == tables.len() {
            return (soc >= target).then_some(0.0);
        }
        let b = &v.drive.battery;
        let ocv = b.open_circuit_voltage_v(soc);
        let dt = demand.steps[k].duration_s;
        let allowed = |cands: &[hevsize::ems::dp::candidates::Candidate]| -> Vec<(f64, f64)> {
            cands
                .iter()
                .filter_map(|c| {
                    c.next_soc(&b.at_ocv(ocv), soc, dt, (b.soc_min, b.soc_max))
                        .map(|n| (c.fuel_g, n))
                })
                .collect()
        };
        let mut moves = allowed(tables[k].primary());
        if moves.is_empty() {
            moves = allowed(tables[k].fallbacks());
        }
        moves
            .into_iter()
            .filter_map(|(fuel, next)| {
                walk(v, demand, tables, k + 1, next, target).map(|f| f + fuel)
            })
            .reduce(f64::min)
    }
    let _ = b;
    walk(v, demand, &tables, 0, soc, target)
}

#[test]
fn dp_finds_the_brute_force_optimum_of_a_tiny_cycle() {
    // Eight steps: a launch, cruising, braking. Three EM torques per step (so at most five
    // candidates a step, at most 5^8 sequences); the DP's band narrowed to 20 Wh about the
    // start so its grid resolves the few Wh a step moves.
    let mut v = load("p2_mhev");
    v.drive.ecms.torque_grid_points = 3;
    let cycle = Cycle::parse_csv(
        "tiny",
        "time_s,speed_kmh\n0,0\n1,10\n2,22\n3,34\n4,45\n5,50\n6,50\n7,50\n8,35\n",
    )
    .unwrap();
    let demand = Demand::new(&v, &cycle, v.drive.battery.mass_kg());
    let soc = 0.55;
    let counts: Vec<usize> = demand
        .steps
        .iter()
        .map(|s| step_candidates(&v, s).candidates.len())
        .collect();
    assert!(counts.iter().product::<usize>() >= 100, "{counts:?}");
    let best = brute_force(&v, &demand, soc, soc)
        .unwrap_or_else(|| panic!("no sequence sustains charge: {counts:?}"));
    let solution = solve(
        &v,
        &demand,
        soc,
        DpSettings {
            soc_points: 201,
            band_wh: 20.0,
            end_soc_min: soc,
        },
    )
    .unwrap();
    assert!(
        (solution.fuel_g - best).abs() <= 1e-9 * best,
        "DP {} g, brute force {best} g",
        solution.fuel_g
    );
    assert!(solution.end_soc >= soc);
    // And the replay through the plant burns what the DP's forward pass counted.
    let run = replay(&v, &demand, &cycle, soc, &solution);
    assert!((run.totals.fuel_g - best).abs() <= 1e-9 * best);

    assert_eq!(run.soc_end, solution.end_soc);
    // Charge sustaining costs fuel here: without the end condition the optimum burns less.
    let free = brute_force(&v, &demand, soc, v.drive.battery.soc_min).unwrap();
    assert!(free < best - 1e-3, "free {free} g, sustaining {best} g");
}

/// How far the DP's fuel on 801 SoC points may still fall as the grid refines: the change
/// from 401 to 801 points is below it (dp_converges_on_its_soc_grid).
const GRID_TOLERANCE: f64 = 0.001;

#[test]
fn dp_is_never_above_a_balanced_constant_s_ecms_run() {
    for stem in ["p2_mhev", "p2_phev"] {
        let v = load(stem);
        let cycle = Cycle::wltc_class3b();
        let demand = Demand::new(&v, &cycle, v.drive.battery.mass_kg());
        let soc = start_soc(stem);
        let ecms = |s: f64| {
            crate::ecms_run(
                &v,
                &demand,
                cycle.phases.len(),
                SPolicy::Constant(s),
                soc,
                Options::default(),
            )
        };
        let (lo, hi) = (v.drive.ecms.s_search_min, v.drive.ecms.s_search_max);
        let tuned = tune_s(ecms, lo, hi, balance_fraction(&cycle)).unwrap().s;
        let scan = (0..41).map(|k| lo * (hi / lo).powf(k as f64 / 40.0));
        let near = (-4..=4).map(|k| tuned * (1.0 + 0.002 * k as f64));
        let mut balanced = 0;
        for s in scan.chain(near) {
            let run = ecms(s).unwrap();
            if !CsCheck::of_run(&run, &demand, &cycle).balanced {
                continue;
            }
            balanced += 1;
            // The DP's fuel is an upper bound of the optimum that falls as its grid refines; on
            // 801 points it is within the convergence bound of dp_converges_on_its_soc_grid.
            let solution = dp(&v, &demand, soc, run.soc_end.min(soc), 801);
            assert!(
                solution.fuel_g <= run.totals.fuel_g * (1.0 + GRID_TOLERANCE),
                "{stem}, s = {s}: DP {} g above the ECMS's {} g (ending at {})",
                solution.fuel_g,
                run.totals.fuel_g,
                run.soc_end
            );
        }
        assert!(balanced >= 3, "{stem}: only {balanced} balanced runs");
    }
}

#[test]
fn dp_converges_on_its_soc_grid() {
    // Fuel between the two finest grids of 51, 101, 201, 401, 801 points: within 0.1 %
    // (measured 0.013 % and 0.04 %: see notes/dp.md), and falling as the grid refines (the
    // interpolation's pessimism shrinks).
    for stem in ["p2_mhev", "p2_phev"] {
        let v = load(stem);
        let cycle = Cycle::wltc_class3b();
        let demand = Demand::new(&v, &cycle, v.drive.battery.mass_kg());
        let soc = start_soc(stem);
        let coarse = dp(&v, &demand, soc, soc, 101).fuel_g;
        let fine = dp(&v, &demand, soc, soc, 401).fuel_g;
        let finest = dp(&v, &demand, soc, soc, 801).fuel_g;
        let change = (fine - finest).abs() / finest;
        assert!(
            change < GRID_TOLERANCE,
            "{stem}: {fine} g -> {finest} g ({change:.4})"
        );
        assert!(
            finest <= coarse,
            "{stem}: {coarse} g on 101 points, {finest} g on 801"
        );
    }
}

#[test]
fn dp_sustains_charge_on_the_wltc_and_other_cycles() {
    for stem in ["p2_mhev", "p2_phev"] {
        let v = load(stem);
        let soc = start_soc(stem);
        for name in ["wltc_class3b", "udds", "hwfet"] {
            let cycle = Cycle::load(name).unwrap();
            let demand = Demand::new(&v, &cycle, v.drive.battery.mass_kg());
            let solution = dp(&v, &demand, soc, soc, 401);
            let run = replay(&v, &demand, &cycle, soc, &solution);
            let check = CsCheck::of_run(&run, &demand, &cycle);
            assert!(check.balanced, "{stem} on {name}: {check:?}");
            assert!(
                run.soc_end >= soc,
                "{stem} on {name}: ends at {}",
                run.soc_end
            );
            assert_eq!(run.soc_end, solution.end_soc, "{stem} on {name}");
            // The same fuel, summed by phase in the replay.
            let fuel_diff = (run.totals.fuel_g - solution.fuel_g).abs();
            assert!(fuel_diff < 1e-12 * solution.fuel_g, "{stem} on {name}");
            // The DP's own estimate is within 1 % of what the replay burns.
            let diff = solution.predicted_fuel_g / solution.fuel_g - 1.0;
            assert!(diff.abs() < 0.01, "{stem} on {name}: {diff}");
        }
    }
}

#[test]
fn dp_from_the_top_of_the_window_ends_and_balances() {
    // The plug-in's spec starts at soc_max (0.95): the band is clamped to the window at its top
    // from the start, and a target just below the top (where the tuned ECMS ends, 0.949967 on
    // the WLTC) puts the grid's last node below soc_max. Widened there, the band would double for
    // ever; it is not widened where the window clamps it.
    let v = load("p2_phev");
    let cycle = Cycle::wltc_class3b();
    let demand = Demand::new(&v, &cycle, v.drive.battery.mass_kg());
    let top = v.drive.battery.soc_max;
    assert_eq!(top, 0.95);
    for target in [top, 0.949967] {
        let solution = dp(&v, &demand, top, target, 101);
        assert!(solution.widenings <= 4, "{target}: {}", solution.widenings);
        // the band reaches the top, up to the grid's last node
        assert!(top - solution.band.1 <= solution.soc_spacing, "{target}");
        let run = replay(&v, &demand, &cycle, top, &solution);
        // Ending at the top exactly would take a last step landing on soc_max to the bit: the
        // run ends a hair below (within the balance criterion), and at or above a lower target.
        assert!(CsCheck::of_run(&run, &demand, &cycle).balanced, "{target}");
        if target < top {
            assert!(run.soc_end >= target, "{target}: ends at {}", run.soc_end);
        }
    }
}

#[test]
fn simulate_ems_dp_writes_the_report_with_the_ecms_gap() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    Command::cargo_bin("hevsize")
        .unwrap()
        .args(["simulate", "--ems", "dp", "--soc-init", "0.25", "--vehicle"])
        .arg(crate::shipped_vehicle("p2_phev"))
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let summary: toml::Table = std::fs::read_to_string(out.join("summary.toml"))
        .unwrap()
        .parse()
        .unwrap();
    assert!(crate::non_finite_floats(&summary).is_empty());
    assert_eq!(summary["input"]["ems"].as_str(), Some("dp"));
    assert_eq!(
        summary["charge_sustaining"]["balanced"].as_bool(),
        Some(true)
    );
    let d = &summary["dp"];
    let gap = d["ecms_gap"].as_float().unwrap();
    let ecms_fuel = d["ecms"]["fuel_g"].as_float().unwrap();
    let dp_fuel = d["fuel_at_ecms_end_soc_g"].as_float().unwrap();
    // each as written, to its last digit
    let written = crate::rounding("ecms_gap", gap)
        + (1.0 + gap) * (crate::rounding("fuel_g", ecms_fuel) + crate::rounding("fuel_g", dp_fuel))
            / dp_fuel;
    assert!((gap - (ecms_fuel / dp_fuel - 1.0)).abs() <= written);
    // The reported fuel is the replay's: the cycle totals hold it.
    let fuel_g = d["fuel_g"].as_float().unwrap();
    assert!(fuel_g > 1000.0 && fuel_g < 2500.0, "{fuel_g}");
    assert!(out.join("soc.svg").is_file());
    assert!(out.join("trace.csv").is_file());
    // Flags that do not apply are refused.
    Command::cargo_bin("hevsize")
        .unwrap()
        .args(["simulate", "--ems", "dp", "--tune-cs", "--vehicle"])
        .arg(crate::shipped_vehicle("p2_phev"))
        .arg("--out")
        .arg(dir.path().join("other"))
        .assert()
        .code(2);
}

#[test]
fn every_ecms_decision_is_a_dp_candidate() {
    // The DP chooses among the ECMS's own candidates: on the WLTC, at the tuned s and at two
    // others, every split the ECMS ran is in the DP's table for that step, to the bit.
    for stem in ["p2_mhev", "p2_phev"] {
        let v = load(stem);
        let cycle = Cycle::wltc_class3b();
        let demand = Demand::new(&v, &cycle, v.drive.battery.mass_kg());
        let soc = start_soc(stem);
        for s in [0.6, 1.0, 3.0] {
            let run = crate::ecms_run(
                &v,
                &demand,
                cycle.phases.len(),
                SPolicy::Constant(s),
                soc,
                Options {
                    keep_trace: true,
                    ..Options::default()
                },
            )
            .unwrap();
            for (step, r) in demand.steps.iter().zip(&run.records) {
                let table = step_candidates(&v, step);
                let engine_on = r.engine_speed_rad_s > 0.0;
                let found = table.candidates.iter().any(|c| {
                    c.split.engine_on == engine_on
                        && c.split.engine_torque_nm == r.engine_torque_nm
                        && c.split.em_torque_nm == r.em_torque_nm
                });
                assert!(
                    found,
                    "{stem}, s = {s}, t = {} s: the ECMS ran {:?} (engine {} N m, EM {} N m), not a DP candidate",
                    r.time_s, r.mode, r.engine_torque_nm, r.em_torque_nm
                );
            }
        }
    }
}

#[test]
fn dp_whole_band_is_the_dp_before_its_tubes_and_the_tubes_stay_within_0_05_percent() {
    // The plug-in with its EM in P4 from its spec SoC on the WLTC, where the tubes move the
    // policy: on its whole bands the DP burns what it burnt before it had tubes (1810.676 g and,
    // to the ECMS's end SoC, 1811.434 g: e23f4d4's report), and the tubes' policy stays within
    // 0.05 % of that (measured +0.025 %).
    let whole = tempfile::tempdir().unwrap();
    let args = ["simulate", "--ems", "dp", "--layout", "p4", "--quiet"];
    let spec = crate::shipped_vehicle("p2_phev");
    let exact = crate::run_summary(
        &[&args[..], &["--dp-whole-band"]].concat(),
        &spec,
        whole.path(),
    );
    let exact = exact["dp"].as_table().unwrap().clone();
    assert_eq!(exact["whole_band"].as_bool(), Some(true));
    assert_eq!(exact["fuel_g"].as_float(), Some(1810.676));
    assert_eq!(exact["fuel_at_ecms_end_soc_g"].as_float(), Some(1811.434));
    let tubes = tempfile::tempdir().unwrap();
    let tubed = crate::run_summary(&args, &spec, tubes.path());
    let tubed = tubed["dp"].as_table().unwrap();
    assert_eq!(tubed["whole_band"].as_bool(), Some(false));
    let (t, e) = (
        tubed["fuel_g"].as_float().unwrap(),
        exact["fuel_g"].as_float().unwrap(),
    );
    assert!(t != e && (t / e - 1.0).abs() < 5e-4, "{t} against {e}");
}

#[test]
fn dp_whole_band_applies_to_the_dp_only() {
    let dir = tempfile::tempdir().unwrap();
    Command::cargo_bin("hevsize")
        .unwrap()
        .args(["simulate", "--dp-whole-band", "--vehicle"])
        .arg(crate::shipped_vehicle("p2_mhev"))
        .arg("--out")
        .arg(dir.path())
        .assert()
        .code(2)
        .stderr(predicates::str::contains(
            "--dp-whole-band applies to --ems dp only",
        ));
}
