//! The capacity method's report files: its CSV tables and its figures (paper Figures 9-12),
//! one function per file; its text summary in `text.rs`.

mod text;

pub use text::text;

use serde::Serialize;

use super::csv::csv_of;
use super::maps::{em_map, em_points};
use super::plot::{Chart, PALETTE, stack};
use super::render::{Render, render_all};
use super::trace::{TRACE_FILES, trace_csv};
use crate::cycle::Cycle;
use crate::powertrain::RPM_TO_RAD_S;
use crate::powertrain::motor::Motor;
use crate::sizing::capacity::{CapacityReport, CapacityRow, CurveResult, LocusPoint};
use crate::wltp::cd_cs::CdCsTest;

/// A report's files, by name, in the order they are written; every figure's title names what
/// it `shows` (the vehicle on the cycle).
pub fn files(report: &CapacityReport, cycle: &Cycle, shows: &str) -> Vec<(&'static str, Vec<u8>)> {
    let test = &report.test;
    let mut files: Vec<Render> = vec![
        ("sweep.csv", Box::new(|| csv_of(&report.sweep))),
        (
            TRACE_FILES[2],
            Box::new(|| trace_csv(cycle, test.cycles.iter().map(|r| r.records.as_slice()))),
        ),
        ("phases.csv", Box::new(|| csv_of(&test.phases))),
        (
            "ice_torque_locus.csv",
            Box::new(|| locus_csv(&report.locus)),
        ),
        (
            "ev_performance.csv",
            Box::new(|| csv_of(&report.traction_curve)),
        ),
        (
            "fig10_em_working_points.svg",
            Box::new(|| fig10(&report.locus, test, &report.motor, shows).into_bytes()),
        ),
        (
            "fig11_soc_speed.svg",
            Box::new(|| fig11(test, cycle, report.battery.capacity_kwh, shows).into_bytes()),
        ),
        (
            "fig12_capacity_sweep.svg",
            Box::new(|| fig12(report, shows).into_bytes()),
        ),
    ];
    if report.by_utility_factor.len() > 1 {
        let (rows, curves) = (&report.sweep, &report.by_utility_factor);
        let target = report.input.target_co2_g_km;
        files.push((
            "sweep_by_utility_factor.csv",
            Box::new(move || sweep_by_curve_csv(rows, curves)),
        ));
        files.push((
            "fig_co2_by_utility_factor.svg",
            Box::new(move || fig_by_curve(rows, curves, target, shows).into_bytes()),
        ));
    }
    render_all(files)
}

fn sweep_by_curve_csv(rows: &[CapacityRow], curves: &[CurveResult]) -> Vec<u8> {
    #[derive(Serialize)]
    struct CurveSweepLine<'a> {
        utility_factor: &'a str,
        capacity_kwh: f64,
        r_cda_km: f64,
        utility_factor_r_cda: f64,
        co2_weighted_g_km: f64,
    }
    let out: Vec<CurveSweepLine> = curves
        .iter()
        .flat_map(|c| {
            rows.iter().enumerate().map(move |(j, r)| CurveSweepLine {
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
fn fig_by_curve(
    rows: &[CapacityRow],
    curves: &[CurveResult],
    target_g_km: f64,
    shows: &str,
) -> String {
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
        &format!("Weighted CO2 against capacity under each utility factor\n{shows}"),
        "battery capacity (kWh)",
        "weighted CO2 (g/km)",
        (0.0, x_max),
        (0.0, y_max),
    );
    chart.hline(target_g_km, "black", &format!("target {target_g_km} g/km"));
    for (k, c) in curves.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let line: Vec<(f64, f64)> = rows
            .iter()
            .zip(&c.sweep_co2_weighted_g_km)
            .map(|(r, &co2)| (r.capacity_kwh, co2))
            .collect();
        chart.line_marked(&line, colour, &c.utility_factor);
        if let (Some(kwh), Some(co2)) = (c.capacity_kwh, c.co2_weighted_g_km) {
            chart.marker(
                (kwh, co2),
                colour,
                &format!("{}: sized {kwh:.2} kWh", c.utility_factor),
            );
        }
    }
    chart.render()
}

fn locus_csv(locus: &[LocusPoint]) -> Vec<u8> {
    #[derive(Serialize)]
    struct LocusLine {
        time_s: f64,
        engine_speed_rpm: f64,
        torque_request_nm: f64,
    }
    let rows: Vec<LocusLine> = locus
        .iter()
        .map(|p| LocusLine {
            time_s: p.time_s,
            engine_speed_rpm: p.speed_rad_s / RPM_TO_RAD_S,
            torque_request_nm: p.torque_nm,
        })
        .collect();
    csv_of(&rows)
}

fn fig10(locus: &[LocusPoint], test: &CdCsTest, motor: &Motor, shows: &str) -> String {
    let ice: Vec<(f64, f64)> = locus
        .iter()
        .map(|p| (p.speed_rad_s / RPM_TO_RAD_S, p.torque_nm))
        .collect();
    let em = em_points(test.cycles.iter().flat_map(|r| r.records.iter()));
    let mut chart = em_map(
        motor,
        &format!("EM working points in the CD+CS test on its efficiency map (Fig. 9-10)\n{shows}"),
    );
    // the locus over the EM's points, which would hide it
    chart
        .scatter(&em, PALETTE[1], "EM working points, CD+CS test")
        .dots_on_top(&ice, "#000000", "ICE-only torque request (Fig. 9)");
    chart.render()
}

fn fig11(test: &CdCsTest, cycle: &Cycle, capacity_kwh: f64, shows: &str) -> String {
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
    let span = |points: &[(f64, f64)]| {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.1), hi.max(p.1))
            });
        ((lo - 2.0).floor().max(0.0), (hi + 2.0).ceil())
    };
    // Two panels on one time axis: SoC and speed each on its own scale and colour, the cycle
    // marks in both, named in the legend.
    let mut top = Chart::new(
        &format!("SoC over the CD+CS test, {capacity_kwh:.2} kWh battery (Fig. 11)\n{shows}"),
        "time (s)",
        "SoC (%)",
        (0.0, t_end),
        span(&soc),
    )
    .with_plot_height(200.0);
    top.line(&soc, PALETTE[0], "SoC (%)");
    let mut bottom = Chart::new(
        "Vehicle speed over the CD+CS test",
        "time (s)",
        "speed (km/h)",
        (0.0, t_end),
        (0.0, span(&speed).1),
    )
    .with_plot_height(170.0);
    bottom.line(&speed, PALETTE[4], "speed (km/h)");
    for chart in [&mut top, &mut bottom] {
        chart
            .vline(
                (n - 1.0) * duration,
                PALETTE[1],
                "transition cycle n starts",
            )
            .vline(n * duration, PALETTE[3], "confirmation cycle n+1 starts");
        if let Some(t) = r_cda_time {
            chart.vline(
                t,
                "black",
                &format!("R_CDA = {:.1} km", test.results.r_cda_km),
            );
        }
    }
    stack(&[top, bottom])
}

/// A panel of Fig. 12: one quantity against capacity, with the chosen capacity marked.
fn sweep_panel(
    title: &str,
    y_label: &str,
    points: &[(f64, f64)],
    x_max: f64,
    chosen_kwh: f64,
) -> Chart {
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.1), hi.max(p.1))
        });
    let margin = 0.08 * (hi - lo).max(1e-3 * hi.abs().max(1.0));
    let mut chart = Chart::new(
        title,
        "battery capacity (kWh)",
        y_label,
        (0.0, x_max),
        (lo - margin, hi + margin),
    )
    .with_plot_height(170.0);
    chart.vline(chosen_kwh, "black", &format!("chosen {chosen_kwh:.2} kWh"));
    chart
}

fn fig12(report: &CapacityReport, shows: &str) -> String {
    let rows = &report.sweep;
    let chosen = report.battery.capacity_kwh;
    let target = report.input.target_co2_g_km;
    let x_max = rows
        .iter()
        .map(|r| r.capacity_kwh)
        .chain([chosen])
        .fold(1.0, f64::max)
        * 1.05;
    let of = |f: fn(&CapacityRow) -> f64| {
        rows.iter()
            .map(|r| (r.capacity_kwh, f(r)))
            .collect::<Vec<_>>()
    };
    let range = of(|r| r.r_cda_km);
    let mut co2 = of(|r| r.co2_weighted_g_km);
    let uf = of(|r| r.utility_factor_r_cda);
    let mut a = sweep_panel(
        &format!("Charge-depleting range R_CDA against capacity (Fig. 12)\n{shows}"),
        "R_CDA (km)",
        &range,
        x_max,
        chosen,
    );
    a.line_marked(&range, PALETTE[0], "");
    // the target on the CO2 panel's scale
    co2.push((0.0, target));
    let mut b = sweep_panel(
        "Weighted CO2 against capacity",
        "weighted CO2 (g/km)",
        &co2,
        x_max,
        chosen,
    );
    co2.pop();
    b.line_marked(&co2, PALETTE[1], "weighted CO2, sweep")
        .hline(target, PALETTE[2], &format!("target {target} g/km"));
    let mut c = sweep_panel(
        "Cumulative utility factor at R_CDA against capacity",
        "UF(R_CDA) (-)",
        &uf,
        x_max,
        chosen,
    );
    c.line_marked(&uf, PALETTE[3], "");
    stack(&[a, b, c])
}
