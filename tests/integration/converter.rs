//! `[transmission.torque_converter]` curves: a unit torque ratio with a stiff capacity factor
//! gives today's slipping coupling on both shipped vehicles; the shipped example
//! (vehicles/p2_phev_converter.toml) is p2_phev.toml with ADVISOR's converter, solved backward
//! as by hand, multiplying torque at launch and losing less than the coupling.

use std::fs;
use std::path::Path;

use hevsize::cycle::Cycle;
use hevsize::demand::Demand;
use hevsize::powertrain::RPM_TO_RAD_S;
use hevsize::powertrain::step::StepKind;
use hevsize::powertrain::transmission::Converter;

const LOCKUP: &str = "lockup_speed_rpm = 1300.0 ";

/// Every number of two TOML values equal to `rel` (relative), strings and the rest equal.
fn assert_close(a: &toml::Value, b: &toml::Value, rel: f64, at: &str) {
    match (a, b) {
        (toml::Value::Table(x), toml::Value::Table(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{at}"
            );
            for (k, v) in x {
                if k != "spec_fingerprint" && k != "vehicle_file" {
                    assert_close(v, &y[k], rel, &format!("{at}.{k}"));
                }
            }
        }
        (toml::Value::Array(x), toml::Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                assert_close(v, w, rel, &format!("{at}[{i}]"));
            }
        }
        (toml::Value::Float(x), toml::Value::Float(y)) => {
            // the energy balance's residual is rounding noise of order 1e-16 of the energy
            let tol = if at.ends_with("energy_balance_error") {
                1e-14
            } else {
                rel * x.abs().max(y.abs())
            };
            assert!((x - y).abs() <= tol, "{at}: {x} vs {y}");
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

#[test]
fn a_unit_torque_ratio_and_a_stiff_capacity_factor_give_todays_coupling() {
    // TR 1 and K 50 rpm / sqrt(N m): the curves' pump speed, at most 50 sqrt(T) rpm, is under
    // the 1300 rpm floor for any torque below 676 N m (the shafts' demands stay under 400), so
    // the pump runs at the floor, the lock-up speed, with the torque passed 1:1, as the
    // coupling does. The shaft's speed and torque are the coupling's to the bit (x / 1.0 = x);
    // only the loss is summed as T_p w_p - T_t w_t instead of T (w_p - w_t), which rounds
    // differently in the last bits: the summaries agree to 1e-9, the traces to the byte.
    let curves =
        "speed_ratio = [0.0, 1.0]\ntorque_ratio = [1.0, 1.0]\ncapacity_factor = [50.0, 50.0]\n";
    for (stem, args) in [
        ("p2_mhev", &["simulate", "--tune-cs"][..]),
        ("p2_phev", &["capacity"][..]),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = crate::spec_pair(dir.path(), stem, curves, "[engine]\n");
        let (ra, rb) = (
            crate::run_quietly(dir.path(), &a, args, "a"),
            crate::run_quietly(dir.path(), &b, args, "b"),
        );
        let read = |d: &Path, n: &str| fs::read_to_string(d.join(n)).unwrap();
        let summary =
            |d: &Path| toml::Value::Table(read(d, "summary.toml").parse::<toml::Table>().unwrap());
        let (sa, sb) = (summary(&ra), summary(&rb));
        assert_close(&sa, &sb, 1e-9, stem);
        let mut traces = 0;
        for e in fs::read_dir(&ra).unwrap() {
            let n = e.unwrap().file_name().into_string().unwrap();
            if n.ends_with(".csv") {
                assert!(read(&ra, &n) == read(&rb, &n), "{stem}: {n} differs");
                traces += 1;
            }
        }
        assert!(traces >= 1, "{stem}: no CSV compared");
    }
}

#[test]
fn the_shipped_example_is_p2_phev_with_advisors_converter() {
    let base = fs::read_to_string(crate::shipped_vehicle("p2_phev")).unwrap();
    let example = fs::read_to_string(crate::shipped_vehicle("p2_phev_converter")).unwrap();
    // the same spec but for the header, the name and the curves with their comment
    let start = example.find("# P2 plug-in hybrid of the paper").unwrap();
    let curves = example.find(LOCKUP).unwrap();
    let curves = curves + example[curves..].find('\n').unwrap();
    let engine = example.find("\n\n[engine]\n").unwrap();
    let stripped = format!("{}{}", &example[start..curves], &example[engine..]).replace(
        "name = \"P2 PHEV 350 V, converter curves (example)\"",
        "name = \"P2 PHEV 350 V (paper Tables 2, 3, 5)\"",
    );
    assert_eq!(stripped, base);
}

#[test]
fn the_examples_curves_solved_backward_by_hand() {
    let v = hevsize::spec::load(&crate::shipped_vehicle("p2_phev_converter")).unwrap();
    let tr = &v.transmission;
    let curves = tr
        .converter_curves
        .as_deref()
        .expect("the example has curves");
    // 400 rpm and 150 N m at the turbine: 400 / sqrt(150) = 32.660 rpm / sqrt(N m) of
    // turbine-side capacity SR K / sqrt(TR); the nodes give 0.25 x 150.9 / sqrt(1.72) = 28.765
    // at SR 0.25 and 0.3 x 152.5 / sqrt(1.66) = 35.509 at 0.30, so SR lies between, at
    // 0.25 + 0.05 t with K = 150.9 + 1.6 t and TR = 1.72 - 0.06 t; t = 0.58426 solves it:
    // SR 0.279213, TR 1.684944, the pump at 400 / 0.279213 = 1432.60 rpm (above the 1300 rpm
    // floor) giving 150 / 1.684944 = 89.024 N m, and K sqrt(T_p) = 151.835 x 9.4352 =
    // 1432.60 rpm closes the loop.
    let p = curves.pump_point(400.0 * RPM_TO_RAD_S, 150.0, tr.pump_floor_rad_s());
    assert!((p.speed_ratio - 0.279213).abs() < 1e-6, "{p:?}");
    assert!((p.torque_ratio - 1.684944).abs() < 1e-6, "{p:?}");
    assert!(
        (p.pump_speed_rad_s / RPM_TO_RAD_S - 1432.598).abs() < 1e-3,
        "{p:?}"
    );
    assert!((p.pump_torque_nm - 89.0237).abs() < 1e-4, "{p:?}");
    assert_eq!(tr.pump_floor_rad_s(), 1300.0 * RPM_TO_RAD_S);
}

#[test]
fn torque_multiplied_at_launch_and_less_lost_than_the_coupling() {
    let cycle = Cycle::wltc_class3b();
    let load = |stem: &str| hevsize::spec::load(&crate::shipped_vehicle(stem)).unwrap();
    let (base, curves) = (load("p2_phev"), load("p2_phev_converter"));
    let mass = base.drive.battery.mass_kg();
    let (a, b) = (
        Demand::new(&base, &cycle, mass),
        Demand::new(&curves, &cycle, mass),
    );
    let (mut converting, mut multiplied) = (0, 0);
    for (x, y) in a.steps.iter().zip(&b.steps) {
        // the same gears and turbines; only what the pump does below lock-up differs
        assert_eq!(
            (x.gear, x.turbine_speed_rad_s),
            (y.gear, y.turbine_speed_rad_s)
        );
        assert_eq!(x.turbine_torque_nm, y.turbine_torque_nm);
        match (x.converter, y.converter) {
            (Converter::Slipping, Converter::Converting { torque_ratio }) => {
                converting += 1;
                let sr = y.turbine_speed_rad_s / y.shaft_speed_rad_s;
                // the pump never slower than the coupling's (the floor is its lock-up speed)
                assert!(y.shaft_speed_rad_s >= x.shaft_speed_rad_s, "{y:?}");
                assert!((y.shaft_torque_nm * torque_ratio - y.turbine_torque_nm).abs() < 1e-9);
                if sr < 0.5 && y.turbine_torque_nm > 0.0 {
                    // ADVISOR's TR is 1.43 at SR 0.5, 2.0 at stall
                    assert!(torque_ratio > 1.43, "{y:?}");
                    // less pump torque than the coupling's 1:1 at the same turbine point
                    assert!(y.shaft_torque_nm < x.shaft_torque_nm, "{y:?}");
                    multiplied += 1;
                }
            }
            (s, t) => assert_eq!(s, t),
        }
        assert!(y.kind != StepKind::Standstill || y.converter == Converter::Open);
    }
    // the WLTC's launches, first gear under 10 km/h (1300 rpm at the turbine): 36 steps
    // below lock-up in traction when measured, 24 of them under SR 0.5
    assert!(converting >= 30, "{converting}");
    assert!(multiplied >= 20, "{multiplied}");

    // the charge-sustaining run: the converter loses half of the coupling's energy (0.0396
    // against 0.0202 kWh when measured) and the engine burns less
    let dir = tempfile::tempdir().unwrap();
    let run = |stem: &str| {
        crate::run_summary(
            &["simulate", "--tune-cs"],
            &crate::shipped_vehicle(stem),
            &dir.path().join(stem),
        )
    };
    let (sa, sb) = (run("p2_phev"), run("p2_phev_converter"));
    let loss = |s: &toml::Table| {
        s["cycle"]["losses_kwh"]["torque_converter"]
            .as_float()
            .unwrap()
    };
    let fuel = |s: &toml::Table| s["cycle"]["fuel_g"].as_float().unwrap();
    assert!(loss(&sb) < 0.6 * loss(&sa), "{} {}", loss(&sb), loss(&sa));
    assert!(fuel(&sb) < fuel(&sa), "{} {}", fuel(&sb), fuel(&sa));
    assert!(fuel(&sb) > 0.99 * fuel(&sa), "{} {}", fuel(&sb), fuel(&sa));
}

#[test]
fn the_em_launches_quicker_through_the_converters_torque_multiplication() {
    use hevsize::sizing::ev_performance::{ev_performance, max_tractive_force};
    let load = |stem: &str| hevsize::spec::load(&crate::shipped_vehicle(stem)).unwrap();
    let (base, curves) = (load("p2_phev"), load("p2_phev_converter"));
    // From rest the coupling passes the EM's 350 N m 1:1 (at the 1300 rpm lock-up speed):
    // 350 x 4.55 x 3.62 x 0.97 x 0.98 / 0.35 m = 15 657 N in first gear. At stall the converter
    // doubles the pump's torque (TR(0) = 2.0) and absorbs (n_p / 144.4)^2 N m at n_p rpm: more
    // than the EM's 350 N m above 2701 rpm, where the EM is past its 2500 rpm base speed and
    // gives 91.63 kW / n_p; the two meet at n_p^3 = 91 630 W x 30 / pi x 144.4^2, n_p =
    // 2632.6 rpm, 332.37 N m, so 2 x 332.37 x 4.55 x 3.62 x 0.97 x 0.98 / 0.35 = 29 738 N
    // (the battery's limit does not bind there).
    let (_, _, _, f_base) = max_tractive_force(&base, 0.0);
    let (gear, w, t, f_curves) = max_tractive_force(&curves, 0.0);
    assert_eq!(gear, 1);
    assert!((f_base - 15_657.3).abs() < 0.5, "{f_base}");
    assert!((w / RPM_TO_RAD_S - 2632.6).abs() < 0.1, "{w}");
    assert!((t - 332.37).abs() < 0.01, "{t}");
    assert!((f_curves - 29_737.7).abs() < 0.5, "{f_curves}");
    let (a, b) = (ev_performance(&base), ev_performance(&curves));
    let (ta, tb) = (a.time_0_50_kmh_s.unwrap(), b.time_0_50_kmh_s.unwrap());
    // 4.57 s and 4.30 s when measured: the converter helps only below 10 km/h in first gear
    assert!(tb < ta && tb > 0.85 * ta, "{tb} {ta}");
    assert_eq!(a.top_speed_kmh, b.top_speed_kmh);
}
