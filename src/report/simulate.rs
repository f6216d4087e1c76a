//! The simulation's report: its trace, the DP's SoC figure and its text summary.

use super::energy_flow::energy_flow;
use super::maps::{bsfc_map, em_map, em_points, engine_points};
use super::plot::{Chart, PALETTE};
use super::render::{Render, render_all};
use super::summary::{PhaseSummary, SpanSummary};
use super::trace::{TRACE_FILES, trace_csv};
use crate::cycle::Cycle;
use crate::powertrain::motor::Motor;
use crate::sim::StepRecord;
use crate::sizing::simulate::Simulation;
use crate::vehicle::Vehicle;
use crate::wltp::charge_sustaining::CsCheck;

/// A report's files besides the summary, by name, in the order they are written: the trace,
/// the engine's BSFC map and the EM's efficiency map with the run's working points, and where
/// the run's energy went; with the DP, the SoC of its replay beside the tuned ECMS.
pub fn files(sim: &Simulation, cycle: &Cycle, vehicle: &Vehicle) -> Vec<(&'static str, Vec<u8>)> {
    let records = &sim.run.records;
    let how = format!("{} on {}, {}", vehicle.name, cycle.name, sim.input.ems);
    let how = how.as_str();
    let mut files: Vec<Render> = vec![
        (
            TRACE_FILES[0],
            Box::new(|| trace_csv(cycle, [records.as_slice()])),
        ),
        (
            "engine_bsfc_map.svg",
            Box::new(|| {
                let title = format!("Engine working points on its BSFC map\n{how}");
                bsfc_map(&vehicle.engine, &engine_points(records), &title).into_bytes()
            }),
        ),
        (
            "em_efficiency_map.svg",
            Box::new(|| em_figure(records, &vehicle.drive.motor, how).into_bytes()),
        ),
        (
            "energy_flow.svg",
            Box::new(|| {
                energy_flow(
                    &sim.run.totals,
                    &format!("Energy flow: in and out over the run\n{how}"),
                )
                .into_bytes()
            }),
        ),
    ];
    if sim.dp.is_some() {
        let ecms = sim.ecms_reference.as_ref().map(|r| r.records.as_slice());
        files.push((
            "soc.svg",
            Box::new(move || soc_figure(records, ecms, how).into_bytes()),
        ));
    }
    render_all(files)
}

/// The EM's working points on its efficiency map (the map alone where the EM gives no torque).
fn em_figure(records: &[StepRecord], motor: &Motor, how: &str) -> String {
    let em_at = em_points(records);
    if em_at.is_empty() {
        return em_map(
            motor,
            &format!("EM efficiency map (the EM gives no torque)\n{how}"),
        )
        .render();
    }
    let mut em = em_map(
        motor,
        &format!("EM working points on its efficiency map\n{how}"),
    );
    em.scatter(&em_at, PALETTE[1], "EM working points");
    em.render()
}

/// The SoC over the cycle: the DP's replay and the tuned ECMS.
fn soc_figure(dp: &[StepRecord], ecms: Option<&[StepRecord]>, how: &str) -> String {
    let series = |r: &[StepRecord]| -> Vec<(f64, f64)> {
        r.iter().map(|p| (p.time_s, 100.0 * p.soc)).collect()
    };
    let lines: Vec<Vec<(f64, f64)>> = std::iter::once(dp).chain(ecms).map(series).collect();
    let (lo, hi) = lines
        .iter()
        .flatten()
        .fold((100.0f64, 0.0f64), |(lo, hi), &(_, s)| {
            (lo.min(s), hi.max(s))
        });
    let t_max = dp.last().map_or(1.0, |p| p.time_s);
    let mut chart = Chart::new(
        &format!("Battery SoC: the DP optimum and the tuned charge-sustaining ECMS\n{how}"),
        "time (s)",
        "SoC (%)",
        (0.0, t_max),
        ((lo - 1.0).floor(), (hi + 1.0).ceil()),
    );
    for (k, (line, label)) in lines.iter().zip(["DP", "ECMS, tuned"]).enumerate() {
        chart.line(line, PALETTE[k], label);
    }
    chart.render()
}

/// The text summary, line by line: `span` and `phases` are the run's totals as the summary
/// gives them.
pub fn text(
    sim: &Simulation,
    span: &SpanSummary,
    phases: &[PhaseSummary],
    (vehicle, cycle, note): (&str, &str, Option<&str>),
) -> Vec<String> {
    let c = span;
    let mut lines = vec![format!(
        "hevsize simulate: {vehicle} on {cycle} ({})",
        sim.input.ems
    )];
    if let Some(note) = note {
        lines.push(format!("  note: {note}"));
    }
    lines.push(format!(
        "  distance {:.3} km, fuel {:.2} l/100 km, CO2 {:.1} g/km",
        c.distance_km, c.fuel_l_100km, c.co2_g_km
    ));
    let r = &sim.result;
    if let (Some(s0), Some(s1)) = (r.soc_initial, r.soc_final) {
        // The s the steps ran at, not only the policy's sustaining factor: a hysteresis run
        // that stays above its band runs at S_low throughout.
        let s_used = match (r.s, r.s_range, r.s_sustaining) {
            (Some(s), _, Some(sustaining)) if s != sustaining => format!(
                ", s = {s:.4} at every step ({} policy, sustaining s {sustaining:.4} not reached)",
                sim.input.s_policy
            ),
            (Some(s), _, _) => format!(", s = {s:.4} at every step"),
            (_, Some([lo, hi]), Some(s)) => format!(
                ", s from {lo:.4} to {hi:.4} over the run ({} policy, sustaining s {s:.4})",
                sim.input.s_policy
            ),
            _ => String::new(),
        };
        lines.push(format!(
            "  SoC {:.4} -> {:.4}, Delta E_REESS {:+.1} Wh{s_used}",
            s0, s1, c.electric_energy_change_wh
        ));
    }
    if let Some(d) = &sim.dp {
        lines.push(format!(
            "  DP on {} SoC points: replay {:.1} g, predicted {:.1} g ({:+.3} %)",
            d.soc_points,
            d.fuel_g,
            d.predicted_fuel_g,
            100.0 * d.prediction_difference
        ));
        match (&d.ecms, d.ecms_gap, &d.ecms_error) {
            (Some(e), Some(gap), _) => lines.push(format!(
                "  tuned ECMS ({}, s = {:.4}): {:.1} g, {:.2} l/100 km, SoC -> {:.4}: {:+.2} % above the DP",
                e.s_policy,
                e.s,
                e.fuel_g,
                e.fuel_l_100km,
                e.soc_final,
                100.0 * gap
            )),
            (_, _, Some(err)) => lines.push(format!("  no ECMS reference: {err}")),
            _ => {}
        }
    }
    if let Some(cs) = &sim.charge_sustaining {
        lines.push(balance_line(sim, cs));
    }
    for p in phases {
        lines.push(format!(
            "  {:<11} {:>7.3} km {:>6.2} l/100 km {:>6.1} g/km",
            p.name, p.totals.distance_km, p.totals.fuel_l_100km, p.totals.co2_g_km
        ));
    }
    if c.trace_misses > 0 {
        lines.push(format!("  trace misses: {}", c.trace_misses));
    }
    lines.push(format!(
        "  energy balance: (fuel + battery) - (wheels + losses) = {:.2e} of the energy supplied",
        c.energy_balance_error
    ));
    lines
}

/// What the run is against the WLTP charge-sustaining balance: balanced, not balanced, or a
/// charge-depleting run (one the manager was not asked to sustain that drew the battery down
/// by more than the allowance), which the balance does not apply to.
fn balance_line(sim: &Simulation, cs: &CsCheck) -> String {
    let depleting = !sim.tuned && !cs.balanced && cs.ress_energy_change_wh < 0.0;
    match (depleting, sim.result.soc_initial) {
        (true, Some(soc)) => format!(
            "  charge-depleting from SoC {soc:.4}: the battery gave {:.1} Wh, the fuel {:.1} Wh, so the charge-sustaining balance ({:.1} % of the fuel energy) does not apply; --tune-cs runs it charge sustaining",
            -cs.ress_energy_change_wh,
            cs.fuel_energy_wh,
            100.0 * cs.balance_limit
        ),
        _ => format!(
            "  charge sustaining: {:.3} % of fuel energy (limit {:.1} %){}",
            100.0 * cs.change_to_fuel.unwrap_or(0.0),
            100.0 * cs.balance_limit,
            match (cs.balanced, sim.tuned) {
                (true, _) => ", balanced",
                (false, true) => ", not balanced",
                (false, false) => ", not balanced (--tune-cs tunes s for it)",
            }
        ),
    }
}
