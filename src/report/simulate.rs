//! The simulation's report: its trace and its text summary.

use super::energy_flow::energy_flow;
use super::maps::{bsfc_map, em_map, em_points, engine_points};
use super::plot::PALETTE;
use super::summary::{PhaseSummary, SpanSummary};
use super::trace::trace_csv;
use crate::cycle::Cycle;
use crate::sizing::simulate::Simulation;
use crate::vehicle::Vehicle;

/// A report's files besides the summary, by name, in the order they are written: the trace,
/// the engine's BSFC map and the EM's efficiency map with the run's working points, and where
/// the run's energy went.
pub fn files(sim: &Simulation, cycle: &Cycle, vehicle: &Vehicle) -> Vec<(&'static str, Vec<u8>)> {
    let records = &sim.run.records;
    let how = format!("{}, {}", cycle.name, sim.input.ems);
    let em_at = em_points(records);
    let mut em = if em_at.is_empty() {
        em_map(
            &vehicle.drive.motor,
            &format!("EM efficiency map ({how}: the EM gives no torque)"),
        )
    } else {
        em_map(
            &vehicle.drive.motor,
            &format!("EM working points on its efficiency map ({how})"),
        )
    };
    if !em_at.is_empty() {
        em.scatter(&em_at, PALETTE[1], "EM working points");
    }
    let bsfc = bsfc_map(
        &vehicle.engine,
        &engine_points(records),
        &format!("Engine working points on its BSFC map ({how})"),
    );
    let flow = energy_flow(&sim.run.totals, &format!("Energy flow ({how})"));
    vec![
        ("trace.csv", trace_csv(cycle, [records.as_slice()])),
        ("engine_bsfc_map.svg", bsfc.into_bytes()),
        ("em_efficiency_map.svg", em.render().into_bytes()),
        ("energy_flow.svg", flow.into_bytes()),
    ]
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
    if let (Some(s0), Some(s1), Some(s)) = (r.soc_initial, r.soc_final, r.s) {
        lines.push(format!(
            "  SoC {:.4} -> {:.4}, Delta E_REESS {:+.1} Wh, s = {:.4}",
            s0, s1, c.electric_energy_change_wh, s
        ));
    }
    if let Some(cs) = &sim.charge_sustaining {
        lines.push(format!(
            "  charge sustaining: {:.3} % of fuel energy (limit {:.1} %){}",
            100.0 * cs.change_to_fuel.unwrap_or(0.0),
            100.0 * cs.balance_limit,
            if cs.balanced {
                ", balanced"
            } else {
                ", not balanced"
            }
        ));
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
        "  energy balance error {:.2e}",
        c.energy_balance_error
    ));
    lines
}
