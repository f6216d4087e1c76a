//! Where a run's energy went: the fuel and battery energy in, the losses by component and the
//! work at the wheels, as a bar chart (kWh).

use super::plot::PALETTE;
use super::plot::bars::{Bar, bars};
use crate::sim::Totals;

const J_PER_KWH: f64 = 3.6e6;

/// The bar chart of `totals`, titled `title`.
pub fn energy_flow(totals: &Totals, title: &str) -> String {
    let l = &totals.losses;
    let (source, loss, work) = (PALETTE[0], PALETTE[1], PALETTE[2]);
    let items: Vec<Bar> = [
        ("fuel energy (LHV)", totals.fuel_energy_j, source),
        (
            "battery energy out (net)",
            totals.battery_energy_out_j,
            source,
        ),
        ("engine losses", l.engine_j, loss),
        ("torque converter", l.converter_j, loss),
        ("driveline (gearbox, axle)", l.driveline_j, loss),
        ("EM and inverter", l.motor_j, loss),
        ("battery (internal resistance)", l.battery_j, loss),
        ("friction brakes", l.brakes_j, loss),
        ("auxiliaries", l.auxiliary_j, loss),
        ("auxiliary supply", l.supply_j, loss),
        ("traction work at the wheels", totals.wheel_traction_j, work),
    ]
    .into_iter()
    .map(|(label, j, colour)| Bar {
        label: label.into(),
        value: j / J_PER_KWH,
        colour,
    })
    .collect();
    bars(title, "energy over the cycle (kWh)", &items, (3, "kWh"))
}
