//! `hevsize capacity`: capacity-based sizing of a plug-in hybrid (paper section 5.1).

use serde::Serialize;

use hevsize::demand::Demand;
use hevsize::powertrain::RPM_TO_RAD_S;
use hevsize::report::plot::{Chart, PALETTE};
use hevsize::report::trace::trace_csv;
use hevsize::sim::{Manager, Options, Start, simulate};
use hevsize::sizing::capacity::{
    CapacityError, CapacityRow, EmRequirement, Estimate, Iteration, LinearFit, LocusPoint,
    MAX_CAPACITY_KWH, MIN_CAPACITY_KWH, TargetError, TargetSizing, Tests, battery_for_capacity,
    em_requirement, estimate, ice_torque_locus, linear_fit, size_for_target, sweep,
};
use hevsize::sizing::ev_performance::{
    EvPerformance, TractionPoint, ev_performance, traction_curve,
};
use hevsize::sizing::pack::{PackDesign, design_pack};
use hevsize::wltp::cd_cs::{CdCsTest, OvcResults, PhaseResult};
use hevsize::wltp::utility_factor::UtilityFactor;

use super::flags::{MAX_CO2_G_KM, between, list_between, positive_up_to};
use super::{Failure, Header, Progress, finish, load, open_out_dir, out_dir, to_toml};
use crate::cli::CapacityArgs;

#[derive(Debug, Serialize)]
struct Summary {
    command: &'static str,
    hevsize_version: &'static str,
    input: Input,
    ice_only: IceOnly,
    em_requirement: EmRequirementOut,
    em: Em,
    ev_performance: EvPerformance,
    /// The curve that sized the pack (the first of --utility-factor).
    utility_factor: UtilityFactor,
    estimate: Estimate,
    iterations: Vec<Iteration>,
    battery: BatteryOut,
    pack: PackDesign,
    wltp: OvcResults,
    /// R_CDA against capacity over the sweep (paper: linear).
    #[serde(skip_serializing_if = "Option::is_none")]
    range_fit_km_per_kwh: Option<LinearFit>,
    sweep: Vec<CapacityRow>,
    /// Eq. 1-5 under each curve of --utility-factor, on the same simulations.
    by_utility_factor: Vec<CurveResult>,
}

/// The target sizing and the sweep's weighted CO2 under one curve.
#[derive(Debug, Serialize)]
struct CurveResult {
    utility_factor: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    norm_distance_km: Option<f64>,
    /// The sized capacity, absent when the target cannot be met under this curve.
    #[serde(skip_serializing_if = "Option::is_none")]
    capacity_kwh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    co2_weighted_g_km: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    r_cda_km: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    utility_factor_r_cda: Option<f64>,
    /// Why the target was not met under this curve.
    #[serde(skip_serializing_if = "Option::is_none")]
    not_sized: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    estimate: Option<Estimate>,
    iterations: Vec<Iteration>,
    sweep_co2_weighted_g_km: Vec<f64>,
    sweep_utility_factor_r_cda: Vec<f64>,
}
#[derive(Debug, Serialize)]
struct Input {
    #[serde(flatten)]
    header: Header,
    target_co2_g_km: f64,
    utility_factors: Vec<String>,
    tentative_kwh: f64,
    max_kwh: f64,
    sweep_kwh: Vec<f64>,
}

#[derive(Debug, Serialize)]
struct IceOnly {
    fuel_l_100km: f64,
    co2_g_km: f64,
}

#[derive(Debug, Serialize)]
struct EmRequirementOut {
    peak_torque_nm: f64,
    speed_at_peak_torque_rpm: f64,
    max_power_kw: f64,
    speed_at_max_power_rpm: f64,
}

#[derive(Debug, Serialize)]
struct Em {
    peak_torque_nm: f64,
    base_speed_rpm: f64,
    peak_power_kw: f64,
    continuous_torque_nm: f64,
    max_speed_rpm: f64,
    max_efficiency: f64,
}

#[derive(Debug, Serialize)]
struct BatteryOut {
    capacity_kwh: f64,
    mass_kg: f64,
    nominal_voltage_v: f64,
    capacity_ah: f64,
    cells_in_series: u32,
    equivalent_cells_in_parallel: f64,
}

/// Every flag in its range before any work starts.
fn check_args(a: &CapacityArgs) -> Result<(), Failure> {
    positive_up_to("target-co2", a.target_co2, MAX_CO2_G_KM, "g/km")?;
    between(
        "max-kwh",
        a.max_kwh,
        MIN_CAPACITY_KWH,
        MAX_CAPACITY_KWH,
        "kWh",
    )?;
    if let Some(e) = a.tentative_kwh {
        between(
            "tentative-kwh",
            e,
            MIN_CAPACITY_KWH,
            a.max_kwh,
            "kWh (up to --max-kwh)",
        )?;
    }
    list_between("sweep", &a.sweep, MIN_CAPACITY_KWH, MAX_CAPACITY_KWH, "kWh")?;
    if let Some((i, name)) = a
        .utility_factor
        .iter()
        .enumerate()
        .find(|(i, n)| a.utility_factor[..*i].contains(n))
    {
        return Err(Failure::Usage(format!(
            "--utility-factor: `{name}` is given twice (item {}): give each curve once",
            i + 1
        )));
    }
    Ok(())
}

/// What a target sizing failure says, as exit 3 for the curve that sizes the pack.
fn target_failure(e: TargetError) -> Failure {
    match e {
        TargetError::Capacity(c) => capacity_failure(c),
        other => Failure::Infeasible(other.to_string()),
    }
}

/// A capacity whose CD+CS test failed: named, so that a sweep's failure says which point.
fn capacity_failure(e: CapacityError) -> Failure {
    Failure::Infeasible(e.to_string())
}

pub fn run(args: &CapacityArgs) -> Result<(), Failure> {
    check_args(args)?;
    let curves = args
        .utility_factor
        .iter()
        .map(|c| UtilityFactor::resolve(c))
        .collect::<Result<Vec<_>, _>>()?;
    let loaded = load(&args.common)?;
    let (vehicle, cycle) = (&loaded.vehicle, &loaded.cycle);
    let progress = Progress::new(&args.common);

    // 1. The ICE-only run and the EM from its torque locus.
    progress.say("capacity: ICE-only run and torque locus");
    let ice_demand = Demand::new(vehicle, cycle, 0.0);
    let soc = vehicle.drive.soc_initial;
    let start = Start::new(soc, vehicle.drive.ecms.policy.initial_level(soc));
    let ice = simulate(
        vehicle,
        &ice_demand,
        cycle.phases.len(),
        Manager::IceOnly,
        start,
        Options::default(),
    )?;
    let fuel = &vehicle.engine.fuel;
    let km = ice.totals.distance_m / 1000.0;
    let locus = ice_torque_locus(&ice_demand);
    let need = em_requirement(&locus)
        .ok_or_else(|| Failure::Infeasible(format!("the cycle {} asks no traction", cycle.name)))?;
    let motor = vehicle
        .drive
        .motor
        .scaled(need.peak_torque_nm, need.base_speed_rad_s);
    let sized = vehicle.with_motor(motor.clone());

    // 2. Electric performance with the tentative battery.
    progress.say("capacity: electric performance");
    let tentative_kwh = args
        .tentative_kwh
        .unwrap_or(vehicle.drive.battery.nominal_energy_wh() / 1e3);
    let with_tentative =
        sized.with_battery(battery_for_capacity(&sized.drive.battery, tentative_kwh));
    let performance = ev_performance(&with_tentative);
    let curve_top = performance.top_speed_kmh;
    let curve = traction_curve(&with_tentative, (curve_top + 20.0).min(300.0), 1.0);

    // 3-5. The target sizing under each curve (on one set of tests) and the sweep, side by side
    // (each deterministic on its own).
    progress.say("capacity: sizing for the CO2 target and the sweep");
    let (targets, rows) = rayon::join(
        || {
            let mut tests = Tests::new(&sized, cycle);
            curves
                .iter()
                .map(|uf| {
                    let (e, target, max) = (tentative_kwh, args.target_co2, args.max_kwh);
                    let sized = size_for_target(&mut tests, uf, e, target, max);
                    // A curve that cannot be sized still shows its estimate, where eq. 4 has one.
                    let first = match &sized {
                        Ok(t) => Some(t.estimate),
                        Err(_) => estimate(&mut tests, uf, e, target, max).ok().map(|r| r.0),
                    };
                    (first, sized)
                })
                .collect::<Vec<_>>()
        },
        || sweep(&sized, cycle, &args.sweep, &curves),
    );
    let rows = rows.map_err(capacity_failure)?;
    let mut targets = targets.into_iter();
    let (first_estimate, target) = targets.next().expect("one target per curve");
    let target = target.map_err(target_failure)?;
    // Another curve's failure, even a capacity whose test fails, is reported with that curve.
    let others: Vec<_> = targets.collect();
    let by_utility_factor: Vec<CurveResult> = std::iter::once((first_estimate, Ok(&target)))
        .chain(others.iter().map(|(e, t)| (*e, t.as_ref())))
        .zip(&curves)
        .zip(&rows)
        .map(|(((e, t), uf), rows)| curve_result(uf, e, t, rows))
        .collect();
    let mut rows = rows.into_iter();
    let rows = rows.next().expect("one sweep per curve");

    // 6. The pack for the sized capacity.
    let battery = battery_for_capacity(&sized.drive.battery, target.row.capacity_kwh);
    let cell = &battery.cell;
    let pack = design_pack(
        cell,
        battery.nominal_voltage_v(),
        battery.capacity_ah(),
        battery.specific_energy_wh_kg,
    );

    let summary = Summary {
        command: "capacity",
        hevsize_version: env!("CARGO_PKG_VERSION"),
        input: Input {
            header: loaded.header(
                &args.common,
                Some("the WLTP charge-depleting + charge-sustaining test"),
            ),
            target_co2_g_km: args.target_co2,
            utility_factors: curves.iter().map(|c| c.name.clone()).collect(),
            tentative_kwh,
            max_kwh: args.max_kwh,
            sweep_kwh: args.sweep.clone(),
        },
        ice_only: IceOnly {
            fuel_l_100km: 100.0 * fuel.litres(ice.totals.fuel_g) / km,
            co2_g_km: fuel.co2_g(ice.totals.fuel_g) / km,
        },
        em_requirement: requirement_out(&need),
        em: Em {
            peak_torque_nm: motor.peak_torque_nm,
            base_speed_rpm: motor.base_speed_rad_s / RPM_TO_RAD_S,
            peak_power_kw: motor.peak_power_w() / 1e3,
            continuous_torque_nm: motor.continuous_torque_nm,
            max_speed_rpm: motor.max_speed_rad_s / RPM_TO_RAD_S,
            max_efficiency: motor.max_efficiency(),
        },
        ev_performance: performance,
        utility_factor: curves[0].clone(),
        estimate: target.estimate,
        iterations: target.iterations.clone(),
        battery: BatteryOut {
            capacity_kwh: target.row.capacity_kwh,
            mass_kg: battery.mass_kg(),
            nominal_voltage_v: battery.nominal_voltage_v(),
            capacity_ah: battery.capacity_ah(),
            cells_in_series: battery.cells_in_series,
            equivalent_cells_in_parallel: battery.cells_in_parallel,
        },
        pack,
        wltp: target.test.results.clone(),
        range_fit_km_per_kwh: linear_fit(
            &rows
                .iter()
                .map(|r| (r.capacity_kwh, r.r_cda_km))
                .collect::<Vec<_>>(),
        ),
        sweep: rows,
        by_utility_factor,
    };

    let dir = out_dir(&args.common, "capacity");
    let mut out = open_out_dir(&dir, "capacity")?;
    out.write("summary.toml", to_toml(&summary).as_bytes())?;
    out.write("sweep.csv", &sweep_csv(&summary.sweep))?;
    out.write(
        "cd_cs_trace.csv",
        &trace_csv(
            cycle,
            target.test.cycles.iter().map(|r| r.records.as_slice()),
        ),
    )?;
    out.write("phases.csv", &phases_csv(&target.test.phases))?;
    out.write("ice_torque_locus.csv", &locus_csv(&locus))?;
    out.write("ev_performance.csv", &curve_csv(&curve))?;
    out.write(
        "fig10_em_working_points.svg",
        fig10(&locus, &target.test, &motor).as_bytes(),
    )?;
    out.write("fig11_soc_speed.svg", fig11(&target.test, cycle).as_bytes())?;
    out.write("fig12_capacity_sweep.svg", fig12(&summary.sweep).as_bytes())?;
    if curves.len() > 1 {
        out.write(
            "sweep_by_utility_factor.csv",
            &sweep_by_curve_csv(&summary.sweep, &summary.by_utility_factor),
        )?;
        out.write(
            "fig_co2_by_utility_factor.svg",
            fig_by_curve(&summary.sweep, &summary.by_utility_factor, args.target_co2).as_bytes(),
        )?;
    }
    let Some(files) = finish(out, &args.common, &summary)? else {
        return Ok(());
    };
    let (em, w, p, e) = (
        &summary.em,
        &summary.wltp,
        &summary.pack,
        &summary.ev_performance,
    );
    outln!("hevsize capacity: {} on {}", vehicle.name, cycle.name);
    if let Some(note) = &summary.input.header.note {
        outln!("  note: {note}");
    }
    outln!(
        "  EM from the ICE-only locus: {:.1} N m at {:.0} rpm, {:.1} kW (largest power request {:.1} kW at {:.0} rpm)",
        em.peak_torque_nm,
        em.base_speed_rpm,
        em.peak_power_kw,
        summary.em_requirement.max_power_kw,
        summary.em_requirement.speed_at_max_power_rpm
    );
    outln!(
        "  electric: 0-50 {} s, 0-120 {} s, top {:.0} km/h, {:.0} km/h on 6 %, {:.0} % at 30 km/h, {:.0} % at 60 km/h",
        seconds(e.time_0_50_kmh_s),
        seconds(e.time_0_120_kmh_s),
        e.top_speed_kmh,
        e.speed_on_6_percent_kmh,
        e.gradeability_30_kmh_percent,
        e.gradeability_60_kmh_percent
    );
    outln!(
        "  target {:.1} g/km under {}: estimate {:.2} kWh from {:.1} kWh, verified {:.2} kWh in {} runs -> {:.1} g/km",
        args.target_co2,
        curves[0].name,
        summary.estimate.capacity_target_kwh,
        tentative_kwh,
        summary.battery.capacity_kwh,
        summary.iterations.len(),
        w.co2_weighted_g_km
    );
    outln!(
        "  pack {}s{}p, {:.1} V, {:.0} Ah, {:.2} kWh, {:.0} kg; R_CDA {:.2} km, UF {:.3}, CS {:.2} l/100 km, peak EM current {:.0} A",
        p.cells_in_series,
        p.cells_in_parallel,
        p.nominal_voltage_v,
        p.capacity_ah,
        p.energy_kwh,
        p.mass_kg,
        w.r_cda_km,
        w.utility_factor_r_cda,
        w.fc_cs_l_100km,
        w.peak_em_current_a
    );
    outln!(
        "  {:>6} {:>6} {:>8} {:>8} {:>7} {:>8} {:>6}",
        "kWh",
        "kg",
        "FC_CS",
        "FC_w",
        "CO2_w",
        "R_CDA",
        "UF"
    );
    for r in &summary.sweep {
        outln!(
            "  {:>6.1} {:>6.0} {:>8.2} {:>8.2} {:>7.1} {:>8.2} {:>6.3}",
            r.capacity_kwh,
            r.battery_mass_kg,
            r.fc_cs_l_100km,
            r.fc_weighted_l_100km,
            r.co2_weighted_g_km,
            r.r_cda_km,
            r.utility_factor_r_cda
        );
    }
    if curves.len() > 1 {
        outln!("  by utility factor (same simulations; R_CDA does not depend on the curve):");
        for c in &summary.by_utility_factor {
            match (c.capacity_kwh, c.co2_weighted_g_km, c.utility_factor_r_cda) {
                (Some(kwh), Some(co2), Some(phi)) => outln!(
                    "    {:<14} {:>7.2} kWh for {:.1} g/km, UF(R_CDA) {:.3}; sweep CO2_w {}",
                    c.utility_factor,
                    kwh,
                    co2,
                    phi,
                    list(&c.sweep_co2_weighted_g_km)
                ),
                _ => outln!(
                    "    {:<14} not sized{}: {}; sweep CO2_w {}",
                    c.utility_factor,
                    c.estimate
                        .map(|e| format!(" (eq. 4-5 estimate {:.1} kWh)", e.capacity_target_kwh))
                        .unwrap_or_default(),
                    c.not_sized.as_deref().unwrap_or(""),
                    list(&c.sweep_co2_weighted_g_km)
                ),
            }
        }
    }
    outln!("  wrote {} files in {}", files.len(), dir.display());
    Ok(())
}

/// Numbers to one decimal, space-separated.
fn list(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:.1}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A curve's target sizing (or why it failed) and its sweep.
fn curve_result(
    uf: &UtilityFactor,
    estimate: Option<Estimate>,
    target: Result<&TargetSizing, &TargetError>,
    rows: &[CapacityRow],
) -> CurveResult {
    let sized = target.ok();
    CurveResult {
        utility_factor: uf.name.clone(),
        norm_distance_km: uf.norm_distance_km(),
        capacity_kwh: sized.map(|t| t.row.capacity_kwh),
        co2_weighted_g_km: sized.map(|t| t.row.co2_weighted_g_km),
        r_cda_km: sized.map(|t| t.row.r_cda_km),
        utility_factor_r_cda: sized.map(|t| t.row.utility_factor_r_cda),
        not_sized: target.err().map(|e| e.to_string()),
        estimate,
        iterations: sized.map(|t| t.iterations.clone()).unwrap_or_default(),
        sweep_co2_weighted_g_km: rows.iter().map(|r| r.co2_weighted_g_km).collect(),
        sweep_utility_factor_r_cda: rows.iter().map(|r| r.utility_factor_r_cda).collect(),
    }
}

fn sweep_by_curve_csv(rows: &[CapacityRow], curves: &[CurveResult]) -> Vec<u8> {
    #[derive(Serialize)]
    struct Row<'a> {
        utility_factor: &'a str,
        capacity_kwh: f64,
        r_cda_km: f64,
        utility_factor_r_cda: f64,
        co2_weighted_g_km: f64,
    }
    let out: Vec<Row> = curves
        .iter()
        .flat_map(|c| {
            rows.iter().enumerate().map(move |(j, r)| Row {
                utility_factor: &c.utility_factor,
                capacity_kwh: r.capacity_kwh,
                r_cda_km: r.r_cda_km,
                utility_factor_r_cda: c.sweep_utility_factor_r_cda[j],
                co2_weighted_g_km: c.sweep_co2_weighted_g_km[j],
            })
        })
        .collect();
    csv_of(&out)
}

/// Weighted CO2 against capacity, one line per curve, with each curve's sized capacity.
fn fig_by_curve(rows: &[CapacityRow], curves: &[CurveResult], target_g_km: f64) -> String {
    let sized = curves.iter().filter_map(|c| c.capacity_kwh);
    let x_max = rows
        .iter()
        .map(|r| r.capacity_kwh)
        .chain(sized)
        .fold(1.0, f64::max)
        * 1.05;
    let y_max = curves
        .iter()
        .flat_map(|c| c.sweep_co2_weighted_g_km.iter().copied())
        .chain([target_g_km])
        .fold(1.0, f64::max)
        * 1.05;
    let mut chart = Chart::new(
        "Weighted CO2 against capacity under each utility factor",
        "battery capacity (kWh)",
        "weighted CO2 (g/km)",
        (0.0, x_max),
        (0.0, y_max),
    );
    chart.line(
        &[(0.0, target_g_km), (x_max, target_g_km)],
        "black",
        &format!("target {target_g_km} g/km"),
    );
    for (k, c) in curves.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let line: Vec<(f64, f64)> = rows
            .iter()
            .zip(&c.sweep_co2_weighted_g_km)
            .map(|(r, &co2)| (r.capacity_kwh, co2))
            .collect();
        chart.line(&line, colour, &c.utility_factor);
        if let (Some(kwh), Some(co2)) = (c.capacity_kwh, c.co2_weighted_g_km) {
            chart.scatter(
                &[(kwh, co2)],
                colour,
                &format!("{}: sized", c.utility_factor),
            );
        }
    }
    chart.render()
}

/// A time to one decimal, or "never" for a speed not reached.
fn seconds(t: Option<f64>) -> String {
    t.map_or_else(|| "never".to_string(), |t| format!("{t:.1}"))
}

fn requirement_out(n: &EmRequirement) -> EmRequirementOut {
    EmRequirementOut {
        peak_torque_nm: n.peak_torque_nm,
        speed_at_peak_torque_rpm: n.speed_at_peak_torque_rad_s / RPM_TO_RAD_S,
        max_power_kw: n.max_power_w / 1e3,
        speed_at_max_power_rpm: n.speed_at_max_power_rad_s / RPM_TO_RAD_S,
    }
}

fn csv_of<T: Serialize>(rows: &[T]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).expect("in-memory CSV");
    }
    w.into_inner().expect("in-memory CSV")
}

fn sweep_csv(rows: &[CapacityRow]) -> Vec<u8> {
    csv_of(rows)
}

fn phases_csv(rows: &[PhaseResult]) -> Vec<u8> {
    csv_of(rows)
}

fn locus_csv(locus: &[LocusPoint]) -> Vec<u8> {
    #[derive(Serialize)]
    struct Row {
        time_s: f64,
        engine_speed_rpm: f64,
        torque_request_nm: f64,
    }
    let rows: Vec<Row> = locus
        .iter()
        .map(|p| Row {
            time_s: p.time_s,
            engine_speed_rpm: p.speed_rad_s / RPM_TO_RAD_S,
            torque_request_nm: p.torque_nm,
        })
        .collect();
    csv_of(&rows)
}

fn curve_csv(curve: &[TractionPoint]) -> Vec<u8> {
    csv_of(curve)
}

fn envelope(motor: &hevsize::powertrain::motor::Motor) -> Vec<(f64, f64)> {
    (0..=140)
        .map(|k| motor.max_speed_rad_s * k as f64 / 140.0)
        .map(|w| (w / RPM_TO_RAD_S, motor.max_torque_nm(w)))
        .collect()
}

fn fig10(
    locus: &[LocusPoint],
    test: &CdCsTest,
    motor: &hevsize::powertrain::motor::Motor,
) -> String {
    let ice: Vec<(f64, f64)> = locus
        .iter()
        .map(|p| (p.speed_rad_s / RPM_TO_RAD_S, p.torque_nm))
        .collect();
    let em: Vec<(f64, f64)> = test
        .cycles
        .iter()
        .flat_map(|r| r.records.iter())
        .filter(|r| r.em_torque_nm != 0.0)
        .map(|r| (r.em_speed_rad_s / RPM_TO_RAD_S, r.em_torque_nm))
        .collect();
    let env = envelope(motor);
    let neg: Vec<(f64, f64)> = env.iter().map(|&(w, t)| (w, -t)).collect();
    let t = motor.peak_torque_nm * 1.1;
    Chart::new(
        "EM working points in the CD+CS test and the ICE-only torque locus (Fig. 9-10)",
        "speed (rpm)",
        "torque (N m)",
        (0.0, motor.max_speed_rad_s / RPM_TO_RAD_S),
        (-t, t),
    )
    .scatter(&ice, PALETTE[4], "ICE-only torque request")
    .scatter(&em, PALETTE[0], "EM working points")
    .line(&env, "black", "EM envelope")
    .line(&neg, "black", "")
    .render()
}

fn fig11(test: &CdCsTest, cycle: &hevsize::cycle::Cycle) -> String {
    let duration = cycle.duration_s();
    let mut soc = Vec::new();
    let mut speed = Vec::new();
    let mut distance_km = 0.0;
    let mut r_cda_time = None;
    for (c, run) in test.cycles.iter().enumerate() {
        for (i, r) in run.records.iter().enumerate() {
            let t = c as f64 * duration + r.time_s - cycle.time_s[0];
            soc.push((t, 100.0 * r.soc));
            speed.push((t, r.speed_m_s * 3.6));
            distance_km += r.speed_m_s * cycle.step_duration_s(i) / 1000.0;
            if r_cda_time.is_none() && distance_km >= test.results.r_cda_km {
                r_cda_time = Some(t);
            }
        }
    }
    let n = test.results.transition_cycle as f64;
    let t_end = test.cycles.len() as f64 * duration;
    let mut chart = Chart::new(
        "SoC and speed over the CD+CS test (Fig. 11)",
        "time (s)",
        "SoC (%) / speed (km/h)",
        (0.0, t_end),
        (0.0, 140.0),
    );
    chart
        .line(&speed, PALETTE[5], "speed (km/h)")
        .line(&soc, PALETTE[0], "SoC (%)");
    chart.vline((n - 1.0) * duration, PALETTE[1], "cycle n starts");
    chart.vline(n * duration, PALETTE[1], "confirmation n+1");
    if let Some(t) = r_cda_time {
        chart.vline(t, "black", "R_CDA");
    }
    chart.render()
}

fn fig12(rows: &[CapacityRow]) -> String {
    let x_max = rows.iter().map(|r| r.capacity_kwh).fold(1.0, f64::max);
    let range: Vec<(f64, f64)> = rows.iter().map(|r| (r.capacity_kwh, r.r_cda_km)).collect();
    let co2: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.capacity_kwh, r.co2_weighted_g_km))
        .collect();
    let uf: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.capacity_kwh, 100.0 * r.utility_factor_r_cda))
        .collect();
    let y_max = range
        .iter()
        .chain(&co2)
        .chain(&uf)
        .map(|p| p.1)
        .fold(100.0, f64::max)
        * 1.05;
    Chart::new(
        "Range, weighted CO2 and utility factor against capacity (Fig. 12)",
        "battery capacity (kWh)",
        "R_CDA (km) / CO2 (g/km) / UF (%)",
        (0.0, x_max),
        (0.0, y_max),
    )
    .line(&range, PALETTE[0], "R_CDA (km)")
    .line(&co2, PALETTE[1], "weighted CO2 (g/km)")
    .line(&uf, PALETTE[2], "cumulative UF (%)")
    .render()
}
