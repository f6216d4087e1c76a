//! `hevsize power`: power-based sizing of a mild hybrid (paper section 5.2).

use rayon::prelude::*;
use serde::Serialize;

use hevsize::demand::Demand;
use hevsize::powertrain::RPM_TO_RAD_S;
use hevsize::report::plot::{Chart, PALETTE, contour};
use hevsize::report::trace::trace_csv;
use hevsize::sim::{Manager, Options, Start, simulate};
use hevsize::sizing::pack::PackDesign;
use hevsize::sizing::power::validation::{Row, ValidationError, validate};
use hevsize::sizing::power::{
    BatteryNeed, BrakingPoint, Distribution, RecoveryMap, braking_distribution, braking_energy_j,
    braking_points, recoverable_power_w, recovery_map,
};
use hevsize::wltp::charge_sustaining::TuneError;

use hevsize::spec::show;

use super::flags::{
    MAX_EM_POWER_KW, MAX_EM_SPEED_RPM, MAX_RECOVERY_MAP_CELLS, grid, grid_len, list_between,
    positive_up_to, refuse,
};
use super::{Failure, Header, Progress, finish, load, open_out_dir, out_dir, to_toml};
use crate::cli::PowerArgs;

#[derive(Debug, Serialize)]
struct Summary {
    command: &'static str,
    hevsize_version: &'static str,
    input: Input,
    ice_only: IceOnly,
    braking: Braking,
    em: Em,
    battery: BatteryNeed,
    pack: PackDesign,
    chosen: Row,
    validation: Vec<Row>,
    /// Sweep points that could not be validated, with the reason.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    validation_failures: Vec<SweepFailure>,
}

#[derive(Debug, Serialize)]
struct SweepFailure {
    max_power_kw: f64,
    reason: String,
}

#[derive(Debug, Serialize)]
struct Input {
    #[serde(flatten)]
    header: Header,
    target_recovery: f64,
    em_chosen_by: &'static str,
    power_grid_kw: [f64; 3],
    speed_grid_rpm: [f64; 3],
}

#[derive(Debug, Serialize)]
struct IceOnly {
    fuel_l_100km: f64,
    co2_g_km: f64,
}

#[derive(Debug, Serialize)]
struct Braking {
    energy_kwh: f64,
    points: usize,
    max_power_kw: f64,
}

#[derive(Debug, Serialize)]
struct Em {
    max_power_kw: f64,
    base_speed_rpm: f64,
    peak_torque_nm: f64,
    continuous_torque_nm: f64,
    max_speed_rpm: f64,
    recovered_share_eq13: f64,
    efficiency_at_rated_point: f64,
    max_efficiency: f64,
}

/// Every flag in its range and the recovery map within [`MAX_RECOVERY_MAP_CELLS`], before any
/// work starts.
fn check_args(a: &PowerArgs) -> Result<(), Failure> {
    if !(a.target_recovery > 0.0 && a.target_recovery <= 1.0) {
        return Err(refuse(
            "target-recovery",
            a.target_recovery,
            "a share in (0, 1] (a recovery above 100 % does not exist)",
        ));
    }
    if let Some(p) = a.em_power_kw {
        positive_up_to("em-power-kw", p, MAX_EM_POWER_KW, "kW")?;
    }
    if let Some(w) = a.em_base_speed_rpm {
        positive_up_to("em-base-speed-rpm", w, MAX_EM_SPEED_RPM, "rpm")?;
    }
    if let Some(e) = a.em_efficiency.filter(|e| !(*e > 0.0 && *e <= 1.0)) {
        return Err(refuse("em-efficiency", e, "in (0, 1]"));
    }
    positive_up_to("power-max-kw", a.power_max_kw, MAX_EM_POWER_KW, "kW")?;
    positive_up_to(
        "power-step-kw",
        a.power_step_kw,
        a.power_max_kw,
        "kW (up to --power-max-kw)",
    )?;
    positive_up_to("speed-max-rpm", a.speed_max_rpm, MAX_EM_SPEED_RPM, "rpm")?;
    positive_up_to(
        "speed-min-rpm",
        a.speed_min_rpm,
        a.speed_max_rpm,
        "rpm (up to --speed-max-rpm)",
    )?;
    positive_up_to("speed-step-rpm", a.speed_step_rpm, MAX_EM_SPEED_RPM, "rpm")?;
    let cells = grid_len(a.power_step_kw, a.power_max_kw, a.power_step_kw)
        * grid_len(a.speed_min_rpm, a.speed_max_rpm, a.speed_step_rpm);
    if cells > MAX_RECOVERY_MAP_CELLS {
        return Err(Failure::Usage(format!(
            "the recovery map of --power-step-kw {} to --power-max-kw {} by --speed-step-rpm {} from --speed-min-rpm {} to --speed-max-rpm {} has {} cells, at most {} are allowed: take coarser steps",
            show(a.power_step_kw),
            show(a.power_max_kw),
            show(a.speed_step_rpm),
            show(a.speed_min_rpm),
            show(a.speed_max_rpm),
            show(cells),
            show(MAX_RECOVERY_MAP_CELLS)
        )));
    }
    list_between(
        "validate-kw",
        &a.validate_kw,
        f64::MIN_POSITIVE,
        MAX_EM_POWER_KW,
        "kW",
    )
}

pub fn run(args: &PowerArgs) -> Result<(), Failure> {
    check_args(args)?;
    let loaded = load(&args.common)?;
    let (vehicle, cycle) = (&loaded.vehicle, &loaded.cycle);
    let phases = cycle.phases.len();
    let progress = Progress::new(&args.common);

    // 1. The ICE-only run and its braking demand at the EM's place.
    progress.say("power: ICE-only run");
    let ice_demand = Demand::new(vehicle, cycle, 0.0);
    let start = Start::new(
        vehicle.drive.soc_initial,
        vehicle
            .drive
            .ecms
            .policy
            .initial_level(vehicle.drive.soc_initial),
    );
    let ice = simulate(
        vehicle,
        &ice_demand,
        phases,
        Manager::IceOnly,
        start,
        Options::default(),
    )?;
    let fuel = &vehicle.engine.fuel;
    let km = ice.totals.distance_m / 1000.0;
    let ice_fuel_l_100km = 100.0 * fuel.litres(ice.totals.fuel_g) / km;
    let points = braking_points(&ice_demand);
    let braking_j = braking_energy_j(&points);
    if braking_j <= 0.0 {
        return Err(Failure::Infeasible(format!(
            "the cycle {} has no braking: there is no energy to recover",
            cycle.name
        )));
    }

    // 2-3. Recovery map and the choice of EM.
    progress.say("power: recovery map");
    let powers_w: Vec<f64> = grid(args.power_step_kw, args.power_max_kw, args.power_step_kw)
        .iter()
        .map(|p| p * 1e3)
        .collect();
    let speeds: Vec<f64> = grid(args.speed_min_rpm, args.speed_max_rpm, args.speed_step_rpm)
        .iter()
        .map(|r| r * RPM_TO_RAD_S)
        .collect();
    let map = recovery_map(&points, &powers_w, &speeds);
    let (p0_w, w0, chosen_by) = match (args.em_power_kw, args.em_base_speed_rpm) {
        (Some(p), Some(w)) => (p * 1e3, w * RPM_TO_RAD_S, "override"),
        _ => {
            let (p, w, _) = map.choose(args.target_recovery).ok_or_else(|| {
                let best = map.share.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
                Failure::Infeasible(format!(
                    "no EM on the grid (up to {} kW) recovers {:.1} % of the braking energy; the best reaches {:.1} %: raise --power-max-kw or lower --target-recovery",
                    args.power_max_kw,
                    100.0 * args.target_recovery,
                    100.0 * best
                ))
            })?;
            (p, w, "target")
        }
    };

    // 4-6. The design and the validation sweep.
    progress.say("power: validation sweep");
    let mut sweep_w: Vec<f64> = args
        .validate_kw
        .iter()
        .map(|p| p * 1e3)
        .chain([p0_w])
        .collect();
    sweep_w.sort_by(f64::total_cmp);
    sweep_w.dedup();
    let results: Vec<_> = sweep_w
        .par_iter()
        .map(|&p| {
            validate(
                vehicle,
                cycle,
                p,
                w0,
                args.em_efficiency,
                ice_fuel_l_100km,
                &points,
            )
        })
        .collect();
    // The chosen EM must validate; another sweep point that cannot is reported, not fatal.
    let mut validated = Vec::with_capacity(results.len());
    let mut failures = Vec::new();
    let mut chosen = None;
    for (&p, r) in sweep_w.iter().zip(results) {
        match r {
            Ok(v) => {
                if p == p0_w {
                    chosen = Some(validated.len());
                }
                validated.push(v);
            }
            Err(e) if p == p0_w => {
                return Err(match e {
                    ValidationError::Tune {
                        source: TuneError::Miss(m),
                        ..
                    } => Failure::Miss(m),
                    other => {
                        Failure::Infeasible(format!("the chosen EM does not validate: {other}"))
                    }
                });
            }
            Err(e) => failures.push(SweepFailure {
                max_power_kw: p / 1e3,
                reason: e.to_string(),
            }),
        }
    }
    let chosen = &validated[chosen.expect("the chosen power is in the sweep")];
    let motor = &chosen.design.vehicle.drive.motor;
    let summary = Summary {
        command: "power",
        hevsize_version: env!("CARGO_PKG_VERSION"),
        input: Input {
            header: loaded.header(
                &args.common,
                Some("the WLTP charge-sustaining balance criterion of the validation runs"),
            ),
            target_recovery: args.target_recovery,
            em_chosen_by: chosen_by,
            power_grid_kw: [args.power_step_kw, args.power_max_kw, args.power_step_kw],
            speed_grid_rpm: [args.speed_min_rpm, args.speed_max_rpm, args.speed_step_rpm],
        },
        ice_only: IceOnly {
            fuel_l_100km: ice_fuel_l_100km,
            co2_g_km: fuel.co2_g(ice.totals.fuel_g) / km,
        },
        braking: Braking {
            energy_kwh: braking_j / 3.6e6,
            points: points.len(),
            max_power_kw: points.iter().map(|p| p.power_w).fold(0.0, f64::max) / 1e3,
        },
        em: Em {
            max_power_kw: p0_w / 1e3,
            base_speed_rpm: w0 / RPM_TO_RAD_S,
            peak_torque_nm: motor.peak_torque_nm,
            continuous_torque_nm: motor.continuous_torque_nm,
            max_speed_rpm: motor.max_speed_rad_s / RPM_TO_RAD_S,
            recovered_share_eq13: chosen.row.recovered_share_eq13,
            efficiency_at_rated_point: motor.efficiency(w0, motor.peak_torque_nm),
            max_efficiency: motor.max_efficiency(),
        },
        battery: chosen.design.need,
        pack: chosen.design.pack,
        chosen: chosen.row.clone(),
        validation: validated.iter().map(|v| v.row.clone()).collect(),
        validation_failures: failures,
    };

    for warning in summary.validation.iter().filter_map(|r| r.warning.as_ref()) {
        errln!("warning: {warning}");
    }
    let distribution =
        braking_distribution(&points, SPEED_BIN_RPM * RPM_TO_RAD_S, POWER_BIN_KW * 1e3);
    let dir = out_dir(&args.common, "power");
    let mut out = open_out_dir(&dir, "power")?;
    out.write("summary.toml", to_toml(&summary).as_bytes())?;
    out.write("braking_points.csv", &braking_points_csv(&points, p0_w, w0))?;
    out.write("braking_distribution.csv", &distribution_csv(&distribution))?;
    out.write("recovery_map.csv", &recovery_map_csv(&map))?;
    out.write("validation.csv", &rows_csv(&summary.validation))?;
    out.write(
        "cs_trace.csv",
        &trace_csv(cycle, [chosen.run.records.as_slice()]),
    )?;
    out.write(
        "fig13_braking_distribution.svg",
        fig13(&distribution).as_bytes(),
    )?;
    out.write(
        "fig14_braking_points.svg",
        fig14(&points, p0_w, w0).as_bytes(),
    )?;
    out.write("fig16_recovery_map.svg", fig16(&map, p0_w, w0).as_bytes())?;
    out.write(
        "fig18_validation.svg",
        fig18(&summary.validation).as_bytes(),
    )?;
    let soc: Vec<(f64, f64)> = chosen
        .run
        .records
        .iter()
        .map(|r| (r.time_s, 100.0 * r.soc))
        .collect();
    out.write("fig19_soc.svg", fig19(&soc).as_bytes())?;
    let Some(files) = finish(out, &args.common, &summary)? else {
        return Ok(());
    };
    let (em, b, p, c) = (
        &summary.em,
        &summary.battery,
        &summary.pack,
        &summary.chosen,
    );
    outln!("hevsize power: {} on {}", vehicle.name, cycle.name);
    if let Some(note) = &summary.input.header.note {
        outln!("  note: {note}");
    }
    outln!(
        "  braking energy {:.3} kWh at the EM shaft over {} steps",
        summary.braking.energy_kwh,
        summary.braking.points
    );
    outln!(
        "  EM ({}): {:.1} kW at {:.0} rpm, {:.1} N m, recovers {:.1} % (eq. 13)",
        chosen_by,
        em.max_power_kw,
        em.base_speed_rpm,
        em.peak_torque_nm,
        100.0 * em.recovered_share_eq13
    );
    outln!(
        "  battery: I_traction {:.1} A, I_braking {:.1} A -> {:.1} Ah; pack {}s{}p, {:.1} V, {:.2} kWh, {:.1} kg",
        b.traction_current_a,
        b.braking_current_a,
        b.capacity_ah,
        p.cells_in_series,
        p.cells_in_parallel,
        p.nominal_voltage_v,
        p.energy_kwh,
        p.mass_kg
    );
    outln!(
        "  CS ECMS: {:.2} l/100 km vs {:.2} ICE-only, saving {:.1} %, s = {:.4}, SoC swing {:.1} %",
        c.fuel_l_100km,
        ice_fuel_l_100km,
        100.0 * c.fuel_saving,
        c.s,
        100.0 * c.soc_peak_to_peak
    );
    for r in &summary.validation {
        outln!(
            "    {:>5.1} kW: {:.2} l/100 km, saving {:>5.1} %, recovered {:>5.1} % (eq. 13 {:>5.1} %)",
            r.max_power_kw,
            r.fuel_l_100km,
            100.0 * r.fuel_saving,
            100.0 * r.recovered_share_simulated,
            100.0 * r.recovered_share_eq13
        );
    }
    for f in &summary.validation_failures {
        outln!(
            "    {:>5.1} kW: not validated: {}",
            f.max_power_kw,
            f.reason
        );
    }
    outln!("  wrote {} files in {}", files.len(), dir.display());
    Ok(())
}

fn csv_bytes(header: &[&str], rows: impl IntoIterator<Item = Vec<String>>) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).expect("in-memory CSV");
    for r in rows {
        w.write_record(r).expect("in-memory CSV");
    }
    w.into_inner().expect("in-memory CSV")
}

fn braking_points_csv(points: &[BrakingPoint], p0_w: f64, w0: f64) -> Vec<u8> {
    csv_bytes(
        &[
            "time_s",
            "em_speed_rpm",
            "torque_nm",
            "power_kw",
            "inside_characteristic",
        ],
        points.iter().map(|p| {
            vec![
                format!("{:.3}", p.time_s),
                format!("{:.2}", p.speed_rad_s / RPM_TO_RAD_S),
                format!("{:.3}", p.torque_nm),
                format!("{:.4}", p.power_w / 1e3),
                (p.power_w <= recoverable_power_w(p0_w, w0, p.speed_rad_s)).to_string(),
            ]
        }),
    )
}

const SPEED_BIN_RPM: f64 = 100.0;
const POWER_BIN_KW: f64 = 1.0;

fn distribution_csv(d: &Distribution) -> Vec<u8> {
    let max = d.max_time_s();
    let mut rows = Vec::new();
    for (i, row) in d.time_s.iter().enumerate() {
        for (j, &t) in row.iter().enumerate() {
            rows.push(vec![
                format!("{:.0}", i as f64 * SPEED_BIN_RPM),
                format!("{:.0}", (i + 1) as f64 * SPEED_BIN_RPM),
                format!("{:.0}", j as f64 * POWER_BIN_KW),
                format!("{:.0}", (j + 1) as f64 * POWER_BIN_KW),
                format!("{t:.3}"),
                format!("{:.5}", t / max),
            ]);
        }
    }
    csv_bytes(
        &[
            "speed_rpm_low",
            "speed_rpm_high",
            "power_kw_low",
            "power_kw_high",
            "time_s",
            "density",
        ],
        rows,
    )
}

fn recovery_map_csv(map: &RecoveryMap) -> Vec<u8> {
    let mut rows = Vec::new();
    for (p, row) in map.max_power_w.iter().zip(&map.share) {
        for (w, s) in map.base_speed_rad_s.iter().zip(row) {
            rows.push(vec![
                format!("{:.3}", p / 1e3),
                format!("{:.1}", w / RPM_TO_RAD_S),
                format!("{s:.6}"),
            ]);
        }
    }
    csv_bytes(&["max_power_kw", "base_speed_rpm", "recovered_share"], rows)
}

fn rows_csv(rows: &[Row]) -> Vec<u8> {
    csv_bytes(
        &[
            "max_power_kw",
            "base_speed_rpm",
            "peak_torque_nm",
            "battery_capacity_ah",
            "pack",
            "s",
            "fuel_l_100km",
            "fuel_saving",
            "recovered_share_simulated",
            "recovered_share_eq13",
            "soc_peak_to_peak",
            "cs_energy_change_wh",
            "cs_balanced",
        ],
        rows.iter().map(|r| {
            vec![
                format!("{:.3}", r.max_power_kw),
                format!("{:.1}", r.base_speed_rpm),
                format!("{:.3}", r.peak_torque_nm),
                format!("{:.3}", r.battery_capacity_ah),
                format!("{}s{}p", r.pack_cells_in_series, r.pack_cells_in_parallel),
                format!("{:.5}", r.s),
                format!("{:.4}", r.fuel_l_100km),
                format!("{:.5}", r.fuel_saving),
                format!("{:.5}", r.recovered_share_simulated),
                format!("{:.5}", r.recovered_share_eq13),
                format!("{:.5}", r.soc_peak_to_peak),
                format!("{:.2}", r.charge_sustaining.ress_energy_change_wh),
                r.charge_sustaining.balanced.to_string(),
            ]
        }),
    )
}

fn fig13(d: &Distribution) -> String {
    let max = d.max_time_s();
    let mut cells = Vec::new();
    for (i, row) in d.time_s.iter().enumerate() {
        for (j, &t) in row.iter().enumerate().filter(|(_, t)| **t > 0.0) {
            cells.push((
                i as f64 * SPEED_BIN_RPM,
                (i + 1) as f64 * SPEED_BIN_RPM,
                j as f64 * POWER_BIN_KW,
                (j + 1) as f64 * POWER_BIN_KW,
                t / max,
            ));
        }
    }
    let x_max = d.speed_edges_rad_s.last().copied().unwrap_or(1.0) / RPM_TO_RAD_S;
    let y_max = d.power_edges_w.last().copied().unwrap_or(1.0) / 1e3;
    Chart::new(
        "Braking power distribution over EM speed (Fig. 13; darker = more time)",
        "EM speed (rpm)",
        "braking power (kW)",
        (0.0, x_max),
        (0.0, y_max),
    )
    .heat(&cells)
    .render()
}

fn characteristic(p0_w: f64, w0: f64, x_max_rpm: f64) -> Vec<(f64, f64)> {
    (0..=100)
        .map(|k| x_max_rpm * k as f64 / 100.0)
        .map(|r| (r, recoverable_power_w(p0_w, w0, r * RPM_TO_RAD_S) / 1e3))
        .collect()
}

fn fig14(points: &[BrakingPoint], p0_w: f64, w0: f64) -> String {
    let (inside, outside): (Vec<_>, Vec<_>) = points
        .iter()
        .partition(|p| p.power_w <= recoverable_power_w(p0_w, w0, p.speed_rad_s));
    let xy = |ps: &[&BrakingPoint]| {
        ps.iter()
            .map(|p| (p.speed_rad_s / RPM_TO_RAD_S, p.power_w / 1e3))
            .collect::<Vec<_>>()
    };
    let x_max = points
        .iter()
        .map(|p| p.speed_rad_s / RPM_TO_RAD_S)
        .fold(1.0, f64::max);
    let y_max = points.iter().map(|p| p.power_w / 1e3).fold(1.0, f64::max);
    Chart::new(
        "Braking points and the EM characteristic (Fig. 14)",
        "EM speed (rpm)",
        "braking power (kW)",
        (0.0, x_max),
        (0.0, y_max),
    )
    .scatter(&xy(&inside), PALETTE[0], "inside: recovered whole")
    .scatter(&xy(&outside), PALETTE[1], "outside: recovered in part")
    .line(
        &characteristic(p0_w, w0, x_max),
        PALETTE[2],
        "EM characteristic, eq. 13",
    )
    .render()
}

fn fig16(map: &RecoveryMap, p0_w: f64, w0: f64) -> String {
    let x: Vec<f64> = map
        .base_speed_rad_s
        .iter()
        .map(|w| w / RPM_TO_RAD_S)
        .collect();
    let y: Vec<f64> = map.max_power_w.iter().map(|p| p / 1e3).collect();
    let mut cells = Vec::new();
    for (i, row) in map.share.iter().enumerate() {
        for (j, &s) in row.iter().enumerate() {
            let (dx, dy) = (
                x.get(1).map_or(1.0, |x1| x1 - x[0]),
                y.get(1).map_or(1.0, |y1| y1 - y[0]),
            );
            cells.push((
                x[j] - dx / 2.0,
                x[j] + dx / 2.0,
                y[i] - dy / 2.0,
                y[i] + dy / 2.0,
                s,
            ));
        }
    }
    // share[i][j] is over (power i, speed j): transpose for contour(x = speed, y = power).
    let z: Vec<Vec<f64>> = (0..x.len())
        .map(|j| map.share.iter().map(|row| row[j]).collect())
        .collect();
    let mut chart = Chart::new(
        "Recovered share of braking energy, eq. 13 (Fig. 16)",
        "EM base speed (rpm)",
        "EM maximum power (kW)",
        (x[0], *x.last().unwrap_or(&x[0])),
        (y[0], *y.last().unwrap_or(&y[0])),
    );
    chart.heat(&cells);
    for (k, level) in [0.5, 0.7, 0.8, 0.9, 0.95].into_iter().enumerate() {
        chart.segments(
            &contour(&x, &y, &z, level),
            PALETTE[(k + 1) % PALETTE.len()],
            &format!("{:.0} %", 100.0 * level),
        );
    }
    chart.scatter(&[(w0 / RPM_TO_RAD_S, p0_w / 1e3)], "black", "chosen EM");
    chart.render()
}

fn fig18(rows: &[Row]) -> String {
    let rec: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.max_power_kw, 100.0 * r.recovered_share_eq13))
        .collect();
    let sim: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.max_power_kw, 100.0 * r.recovered_share_simulated))
        .collect();
    let save: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.max_power_kw, 100.0 * r.fuel_saving))
        .collect();
    let x_max = rows.iter().map(|r| r.max_power_kw).fold(1.0, f64::max);
    Chart::new(
        "Recovered energy and fuel saving against EM power (Fig. 18)",
        "EM maximum power (kW)",
        "%",
        (0.0, x_max),
        (0.0, 100.0),
    )
    .line(&rec, PALETTE[0], "recovered, eq. 13")
    .line(&sim, PALETTE[3], "recovered, simulation")
    .line(&save, PALETTE[1], "fuel saving")
    .render()
}

fn fig19(soc: &[(f64, f64)]) -> String {
    let (lo, hi) = soc.iter().fold((100.0f64, 0.0f64), |(lo, hi), &(_, s)| {
        (lo.min(s), hi.max(s))
    });
    let t_max = soc.last().map_or(1.0, |p| p.0);
    Chart::new(
        "Battery SoC over the WLTC, charge sustaining (Fig. 19)",
        "time (s)",
        "SoC (%)",
        (0.0, t_max),
        ((lo - 2.0).floor(), (hi + 2.0).ceil()),
    )
    .line(soc, PALETTE[0], "SoC")
    .render()
}
