//! The power method's report files: its CSV tables and its figures (paper Figures 13-19), one
//! function per file, and its text summary.

mod tables;

use tables::{braking_points_csv, distribution_csv, recovery_map_csv, validation_csv};

use super::maps::{bsfc_map, em_map, em_points, engine_points};
use super::plot::{Chart, PALETTE, contour, stack};
use super::render::render_all;
use super::trace::{TRACE_FILES, trace_csv};
use crate::cycle::Cycle;
use crate::powertrain::RPM_TO_RAD_S;
use crate::sizing::power::validation::ValidationOutcome;
use crate::sizing::power::{
    BrakingPoint, Distribution, POWER_BIN_KW, PowerReport, RecoveryMap, SPEED_BIN_RPM,
    recoverable_power_w,
};

/// A report's files, by name, in the order they are written; every figure's title names what
/// it `shows` (the vehicle on the cycle).
pub fn files(report: &PowerReport, cycle: &Cycle, shows: &str) -> Vec<(&'static str, Vec<u8>)> {
    let (p0_w, w0) = (report.max_power_w, report.base_speed_rad_s);
    let (points, map, records) = (&report.points, &report.map, &report.validated.run.records);
    let distribution = &report.distribution;
    let validation = &report.validation;
    render_all(vec![
        (
            "braking_points.csv",
            Box::new(move || braking_points_csv(points, p0_w, w0)),
        ),
        (
            "braking_distribution.csv",
            Box::new(move || distribution_csv(distribution)),
        ),
        ("recovery_map.csv", Box::new(move || recovery_map_csv(map))),
        (
            "validation.csv",
            Box::new(move || validation_csv(validation)),
        ),
        (
            TRACE_FILES[1],
            Box::new(move || trace_csv(cycle, [records.as_slice()])),
        ),
        (
            "fig13_braking_distribution.svg",
            Box::new(move || fig13(distribution, points, shows).into_bytes()),
        ),
        (
            "fig14_braking_points.svg",
            Box::new(move || fig14(points, p0_w, w0, shows).into_bytes()),
        ),
        (
            "fig16_recovery_map.svg",
            Box::new(move || fig16(map, p0_w, w0, shows).into_bytes()),
        ),
        (
            "fig18_validation.svg",
            Box::new(move || fig18(validation, shows).into_bytes()),
        ),
        (
            "fig19_soc.svg",
            Box::new(move || {
                let soc: Vec<(f64, f64)> =
                    records.iter().map(|r| (r.time_s, 100.0 * r.soc)).collect();
                fig19(&soc, shows).into_bytes()
            }),
        ),
        (
            "em_efficiency_map.svg",
            Box::new(move || em_map_of(report, shows).into_bytes()),
        ),
        (
            "engine_bsfc_map.svg",
            Box::new(move || bsfc_of(report, shows).into_bytes()),
        ),
    ])
}

/// The text summary, line by line.
pub fn text(report: &PowerReport, vehicle: &str, cycle: &str, note: Option<&str>) -> Vec<String> {
    let (em, b, p, c) = (&report.em, &report.battery, &report.pack, &report.chosen);
    let mut lines = vec![format!("hevsize power: {vehicle} on {cycle}")];
    if let Some(note) = note {
        lines.push(format!("  note: {note}"));
    }
    lines.push(format!(
        "  braking energy {:.3} kWh at the EM shaft over {} steps",
        report.braking.energy_kwh, report.braking.points
    ));
    lines.push(format!(
        "  EM ({}): {:.1} kW at {:.0} rpm, {:.1} N m, recovers {:.1} % (eq. 13)",
        report.input.em_chosen_by,
        em.max_power_kw,
        em.base_speed_rpm,
        em.peak_torque_nm,
        100.0 * em.recovered_share_eq13
    ));
    lines.push(format!(
        "  battery: I_traction {:.1} A, I_braking {:.1} A -> {:.1} Ah; pack {}s{}p, {:.1} V, {:.2} kWh, {:.1} kg",
        b.traction_current_a,
        b.braking_current_a,
        b.capacity_ah,
        p.cells_in_series,
        p.cells_in_parallel,
        p.nominal_voltage_v,
        p.energy_kwh,
        p.mass_kg
    ));
    lines.push(format!(
        "  CS ECMS: {:.2} l/100 km vs {:.2} ICE-only, saving {:.1} %, s = {}, SoC swing {:.1} %",
        c.fuel_l_100km,
        report.ice_only.fuel_l_100km,
        100.0 * c.fuel_saving,
        c.s.map_or("none".to_string(), |s| format!("{s:.4}")),
        100.0 * c.soc_peak_to_peak
    ));
    for r in &report.validation {
        lines.push(format!(
            "    {:>5.1} kW: {:.2} l/100 km, saving {:>5.1} %, recovered {:>5.1} % (eq. 13 {:>5.1} %)",
            r.max_power_kw,
            r.fuel_l_100km,
            100.0 * r.fuel_saving,
            100.0 * r.recovered_share_simulated,
            100.0 * r.recovered_share_eq13
        ));
    }
    for f in &report.validation_failures {
        lines.push(format!(
            "    {:>5.1} kW: not validated: {}",
            f.max_power_kw, f.reason
        ));
    }
    lines
}

/// Braking energy per (speed, power) cell of the distribution's grid, Wh.
fn energy_wh(d: &Distribution, points: &[BrakingPoint]) -> Vec<Vec<f64>> {
    let mut e = vec![vec![0.0; d.power_edges_w.len() - 1]; d.speed_edges_rad_s.len() - 1];
    let (dw, dp) = (d.speed_edges_rad_s[1], d.power_edges_w[1]);
    for p in points {
        let i = ((p.speed_rad_s / dw) as usize).min(e.len() - 1);
        let j = ((p.power_w / dp) as usize).min(e[i].len() - 1);
        e[i][j] += p.power_w * p.duration_s / 3600.0;
    }
    e
}

fn fig13(d: &Distribution, points: &[BrakingPoint], shows: &str) -> String {
    let energy = energy_wh(d, points);
    let max = energy.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
    let mut cells = Vec::new();
    for (i, row) in energy.iter().enumerate() {
        for (j, &e) in row.iter().enumerate().filter(|(_, e)| **e > 0.0) {
            cells.push((
                i as f64 * SPEED_BIN_RPM,
                (i + 1) as f64 * SPEED_BIN_RPM,
                j as f64 * POWER_BIN_KW,
                (j + 1) as f64 * POWER_BIN_KW,
                e,
            ));
        }
    }
    let x_min = cells.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
    let x_min = if x_min.is_finite() {
        (x_min - SPEED_BIN_RPM).max(0.0)
    } else {
        0.0
    };
    let x_max = cells.iter().map(|c| c.1).fold(SPEED_BIN_RPM, f64::max) + SPEED_BIN_RPM;
    let y_max = cells.iter().map(|c| c.3).fold(POWER_BIN_KW, f64::max);
    let mut chart = Chart::new(
        &format!(
            "Braking energy over EM speed and braking power, {SPEED_BIN_RPM:.0} rpm x {POWER_BIN_KW:.0} kW cells (Fig. 13)\n{shows}"
        ),
        "EM speed (rpm)",
        "braking power (kW)",
        (x_min, x_max),
        (0.0, y_max),
    );
    chart.heat(&cells, (0.0, max), "braking energy per cell (Wh)");
    chart.render()
}

fn characteristic(p0_w: f64, w0: f64, x_max_rpm: f64) -> Vec<(f64, f64)> {
    (0..=100)
        .map(|k| x_max_rpm * k as f64 / 100.0)
        .map(|r| (r, recoverable_power_w(p0_w, w0, r * RPM_TO_RAD_S) / 1e3))
        .collect()
}

fn fig14(points: &[BrakingPoint], p0_w: f64, w0: f64, shows: &str) -> String {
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
        .fold(1.0, f64::max)
        * 1.03;
    let y_max = points.iter().map(|p| p.power_w / 1e3).fold(1.0, f64::max) * 1.05;
    Chart::new(
        &format!("Braking points and the EM characteristic (Fig. 14)\n{shows}"),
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

fn fig16(map: &RecoveryMap, p0_w: f64, w0: f64, shows: &str) -> String {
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
                100.0 * s,
            ));
        }
    }
    // share[i][j] is over (power i, speed j): transpose for contour(x = speed, y = power).
    let z: Vec<Vec<f64>> = (0..x.len())
        .map(|j| map.share.iter().map(|row| row[j]).collect())
        .collect();
    let mut chart = Chart::new(
        &format!("Recovered share of braking energy, eq. 13 (Fig. 16)\n{shows}"),
        "EM base speed (rpm)",
        "EM maximum power (kW)",
        (x[0], *x.last().unwrap_or(&x[0])),
        (y[0], *y.last().unwrap_or(&y[0])),
    );
    chart.heat(
        &cells,
        (0.0, 100.0),
        "recovered share of braking energy (%)",
    );
    // contour colours that stand out on the blue scale (the chosen EM is the red marker)
    let colours = ["#000000", "#8c564b", "#ff7f0e", "#e377c2", "#ffd700"];
    for (level, colour) in [0.5, 0.7, 0.8, 0.9, 0.95].into_iter().zip(colours) {
        chart.segments(
            &contour(&x, &y, &z, level),
            colour,
            &format!("{:.0} % contour", 100.0 * level),
        );
    }
    chart.marker(
        (w0 / RPM_TO_RAD_S, p0_w / 1e3),
        PALETTE[1],
        &format!(
            "chosen EM: {:.1} kW at {:.0} rpm",
            p0_w / 1e3,
            w0 / RPM_TO_RAD_S
        ),
    );
    chart.render()
}

/// The range of the points' y values with a margin of a tenth of the span each side.
fn fitted(points: &[&[(f64, f64)]]) -> (f64, f64) {
    let (lo, hi) = points
        .iter()
        .flat_map(|p| p.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.1), hi.max(p.1))
        });
    let margin = 0.1 * (hi - lo).max(1.0);
    (lo - margin, hi + margin)
}

fn fig18(outcomes: &[ValidationOutcome], shows: &str) -> String {
    let of = |f: fn(&ValidationOutcome) -> f64| {
        outcomes
            .iter()
            .map(|r| (r.max_power_kw, 100.0 * f(r)))
            .collect::<Vec<_>>()
    };
    let rec = of(|r| r.recovered_share_eq13);
    let sim = of(|r| r.recovered_share_simulated);
    let save = of(|r| r.fuel_saving);
    let x_max = outcomes.iter().map(|r| r.max_power_kw).fold(1.0, f64::max) * 1.05;
    let mut a = Chart::new(
        &format!("Recovered braking energy against EM power (Fig. 18)\n{shows}"),
        "EM maximum power (kW)",
        "recovered share (%)",
        (0.0, x_max),
        fitted(&[&rec, &sim]),
    )
    .with_plot_height(200.0);
    a.line_marked(&rec, PALETTE[0], "recovered, eq. 13").rings(
        &sim,
        PALETTE[1],
        "recovered, simulation (CS ECMS run)",
    );
    let mut b = Chart::new(
        "Fuel saving against the ICE-only vehicle",
        "EM maximum power (kW)",
        "fuel saving (%)",
        (0.0, x_max),
        fitted(&[&save]),
    )
    .with_plot_height(200.0);
    b.line_marked(&save, PALETTE[1], "fuel saving, CS ECMS");
    stack(&[a, b])
}

/// The chosen design's EM efficiency map with its validated run's EM working points.
fn em_map_of(report: &PowerReport, shows: &str) -> String {
    let v = &report.validated;
    let mut chart = em_map(
        &v.design.vehicle.drive.motor,
        &format!(
            "Chosen EM ({:.1} kW): working points of the CS run on its efficiency map\n{shows}",
            report.max_power_w / 1e3
        ),
    );
    chart.scatter(&em_points(&v.run.records), PALETTE[1], "EM working points");
    chart.render()
}

/// The engine's BSFC map with the chosen design's CS run's engine working points.
fn bsfc_of(report: &PowerReport, shows: &str) -> String {
    let v = &report.validated;
    bsfc_map(
        &v.design.vehicle.engine,
        &engine_points(&v.run.records),
        &format!("Engine working points of the chosen design's CS run on its BSFC map\n{shows}"),
    )
}

fn fig19(soc: &[(f64, f64)], shows: &str) -> String {
    let (lo, hi) = soc.iter().fold((100.0f64, 0.0f64), |(lo, hi), &(_, s)| {
        (lo.min(s), hi.max(s))
    });
    let t_max = soc.last().map_or(1.0, |p| p.0);
    Chart::new(
        &format!("Battery SoC of the chosen design, charge sustaining (Fig. 19)\n{shows}"),
        "time (s)",
        "SoC (%)",
        (0.0, t_max),
        ((lo - 2.0).floor(), (hi + 2.0).ceil()),
    )
    .line(soc, PALETTE[0], "SoC")
    .render()
}
