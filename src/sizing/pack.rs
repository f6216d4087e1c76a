//! Pack design from cells: cells in series for the voltage, strings in parallel for the
//! capacity (paper 5.1.2 and 5.2.2, Tables 5 and 7).

use serde::Serialize;

use crate::powertrain::battery::{Battery, Cell};

/// A pack of whole cells.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PackDesign {
    pub cells_in_series: u32,
    pub cells_in_parallel: u32,
    pub nominal_voltage_v: f64,
    pub capacity_ah: f64,
    pub energy_kwh: f64,
    pub mass_kg: f64,
    pub discharge_resistance_mohm: f64,
}

/// The smallest pack of `cell`s with at least `voltage_v` and `capacity_ah`.
pub fn design_pack(
    cell: &Cell,
    voltage_v: f64,
    capacity_ah: f64,
    specific_energy_wh_kg: f64,
) -> PackDesign {
    let series = Battery::series_for_voltage(cell, voltage_v);
    let parallel = (capacity_ah / cell.capacity_ah - 1e-9).ceil().max(1.0) as u32;
    let nominal_voltage_v = f64::from(series) * cell.nominal_voltage_v;
    let capacity_ah = f64::from(parallel) * cell.capacity_ah;
    let energy_wh = nominal_voltage_v * capacity_ah;
    PackDesign {
        cells_in_series: series,
        cells_in_parallel: parallel,
        nominal_voltage_v,
        capacity_ah,
        energy_kwh: energy_wh / 1e3,
        mass_kg: energy_wh / specific_energy_wh_kg,
        discharge_resistance_mohm: 1e3 * cell.discharge_resistance_ohm * f64::from(series)
            / f64::from(parallel),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn cell() -> Cell {
        Cell {
            capacity_ah: 5.0,
            nominal_voltage_v: 3.7,
            full_voltage_v: 4.1,
            ocv_beta: 0.9,
            discharge_resistance_ohm: 0.007692,
            charge_resistance_ohm: 0.007692,
        }
    }

    #[test]
    fn reference_packs() {
        // REFERENCE.md: 48 V, 49 Ah -> 13s10p (48.1 V, 50 Ah, 2.4 kWh), 21 kg at 113 Wh/kg
        let p = design_pack(&cell(), 48.0, 49.2, 113.0);
        assert_eq!((p.cells_in_series, p.cells_in_parallel), (13, 10));
        assert_relative_eq!(p.nominal_voltage_v, 48.1, epsilon = 1e-9);
        assert_relative_eq!(p.energy_kwh, 2.405, epsilon = 1e-9);
        assert_eq!(p.mass_kg.round(), 21.0);
        // 350 V, 25 kWh -> 95s15p (351.5 V, 75 Ah, 26.4 kWh)
        let p = design_pack(&cell(), 350.0, 25_000.0 / 351.5, 113.0);
        assert_eq!((p.cells_in_series, p.cells_in_parallel), (95, 15));
        assert_relative_eq!(p.energy_kwh, 26.3625, epsilon = 1e-9);
    }
}
