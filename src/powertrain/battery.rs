//! Traction battery: an open-circuit voltage source (paper eq. 6) behind a resistance that
//! differs in charge and discharge, built from identical cells in series and parallel.
//!
//! A cell may carry its OCV and resistances tabulated over the SoC ([`CellTables`]): a table
//! given replaces eq. 6's curve or a constant resistance wherever eq. 7 is evaluated, one
//! `Option` check on the path without tables.
//!
//! The pack's parallel count may be fractional: the sizing pipelines sweep capacities
//! continuously (as the paper's Table 4 does) and round to whole strings only in the pack design.

use std::sync::Arc;

use super::cell_tables::CellTables;

/// One cell's data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    pub capacity_ah: f64,
    pub nominal_voltage_v: f64,
    /// V_0 of eq. 6: the open-circuit voltage when full.
    pub full_voltage_v: f64,
    /// beta of eq. 6.
    pub ocv_beta: f64,
    pub discharge_resistance_ohm: f64,
    pub charge_resistance_ohm: f64,
}

/// Why a power cannot be drawn or stored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PowerLimit {
    /// More than V^2 / 4R: eq. 7 has no real solution.
    BeyondMaximumPower { max_power_w: f64 },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Battery {
    pub cell: Cell,
    pub cells_in_series: u32,
    pub cells_in_parallel: f64,
    pub soc_min: f64,
    pub soc_max: f64,
    /// C-rate limits: the largest current is the rate times the capacity in Ah.
    pub max_discharge_c_rate: f64,
    pub max_charge_c_rate: f64,
    pub specific_energy_wh_kg: f64,
    /// The cell's OCV and resistances over its SoC, in place of eq. 6 and the constants.
    pub tables: Option<Arc<CellTables>>,
}

impl Battery {
    pub fn capacity_ah(&self) -> f64 {
        self.cell.capacity_ah * self.cells_in_parallel
    }

    pub fn capacity_c(&self) -> f64 {
        self.capacity_ah() * 3600.0
    }

    pub fn nominal_voltage_v(&self) -> f64 {
        self.cell.nominal_voltage_v * f64::from(self.cells_in_series)
    }

    /// Nominal energy: nominal voltage times capacity.
    pub fn nominal_energy_wh(&self) -> f64 {
        self.nominal_voltage_v() * self.capacity_ah()
    }

    /// Pack mass at the pack specific energy.
    pub fn mass_kg(&self) -> f64 {
        self.nominal_energy_wh() / self.specific_energy_wh_kg
    }

    /// Paper eq. 6: V = V_0 SoC / (1 - beta (1 - SoC)), for the pack; the tabulated OCV
    /// instead where the cell has one.
    #[inline]
    pub fn open_circuit_voltage_v(&self, soc: f64) -> f64 {
        let series = f64::from(self.cells_in_series);
        if let Some(v) = self.tables.as_ref().and_then(|t| t.ocv_v(soc, series)) {
            return v;
        }
        let v0 = self.cell.full_voltage_v * series;
        v0 * soc / (1.0 - self.cell.ocv_beta * (1.0 - soc))
    }

    /// Pack resistance for discharge (`true`) or charge where the pack's open-circuit voltage
    /// is `ocv_v` (the SoC it stands for): the cell's tabulated resistance at that SoC, else
    /// its constant ([`Battery::resistance_ohm`]).
    #[inline]
    pub fn resistance_at_ocv_ohm(&self, ocv_v: f64, discharging: bool) -> f64 {
        if let Some(t) = &self.tables {
            let series = f64::from(self.cells_in_series);
            let eq6 = (self.cell.full_voltage_v, self.cell.ocv_beta);
            if let Some(r) = t.resistance_at_ocv_ohm(ocv_v, series, eq6, discharging) {
                return r * series / self.cells_in_parallel;
            }
        }
        self.resistance_ohm(discharging)
    }

    /// Pack resistance for discharge (`true`) or charge from the cell's constant resistances.
    pub fn resistance_ohm(&self, discharging: bool) -> f64 {
        let r = if discharging {
            self.cell.discharge_resistance_ohm
        } else {
            self.cell.charge_resistance_ohm
        };
        r * f64::from(self.cells_in_series) / self.cells_in_parallel
    }

    pub fn max_discharge_current_a(&self) -> f64 {
        self.max_discharge_c_rate * self.capacity_ah()
    }

    pub fn max_charge_current_a(&self) -> f64 {
        self.max_charge_c_rate * self.capacity_ah()
    }

    /// Paper eq. 7: the current for a terminal power `P` (positive when discharging),
    /// I = (V - sqrt(V^2 - 4 R P)) / (2 R), with the charge or discharge resistance. A power
    /// beyond V^2 / 4R is a limit, never a NaN.
    #[inline]
    pub fn current_a(&self, soc: f64, power_w: f64) -> Result<f64, PowerLimit> {
        self.current_at_ocv_a(self.open_circuit_voltage_v(soc), power_w)
    }

    /// Eq. 7 at a known open-circuit voltage `v` (to evaluate many powers at one SoC).
    #[inline]
    pub fn current_at_ocv_a(&self, v: f64, power_w: f64) -> Result<f64, PowerLimit> {
        let four_r_ohm = 4.0 * self.resistance_at_ocv_ohm(v, power_w > 0.0);
        eq7_current_a(v, v * v, four_r_ohm, power_w).ok_or_else(|| PowerLimit::BeyondMaximumPower {
            max_power_w: self.max_power_w(v),
        })
    }

    /// The most power the pack can give at an open-circuit voltage `v`: V^2 / 4R with the
    /// discharge resistance, where eq. 7's root vanishes.
    pub fn max_power_w(&self, v: f64) -> f64 {
        v * v / (4.0 * self.resistance_at_ocv_ohm(v, true))
    }

    /// Eq. 7 at the nominal voltage with the discharge resistance, saturating at the V^2 / 4R
    /// limit: the peak-current figure of the CD+CS test (charging powers give negative currents
    /// on the same resistance).
    pub fn current_at_nominal_voltage_a(&self, power_w: f64) -> f64 {
        let v_nom = self.nominal_voltage_v();
        let r = self.resistance_at_ocv_ohm(v_nom, true);
        (v_nom - (v_nom * v_nom - 4.0 * r * power_w).max(0.0).sqrt()) / (2.0 * r)
    }

    /// Terminal voltage at a current.
    pub fn terminal_voltage_v(&self, soc: f64, current_a: f64) -> f64 {
        let v = self.open_circuit_voltage_v(soc);
        v - self.resistance_at_ocv_ohm(v, current_a > 0.0) * current_a
    }

    /// Whether a current is inside the C-rate limits.
    #[inline]
    pub fn current_allowed(&self, current_a: f64) -> bool {
        current_a <= self.max_discharge_current_a() && -current_a <= self.max_charge_current_a()
    }

    /// SoC after a current for a time (coulomb counting).
    #[inline]
    pub fn soc_after(&self, soc: f64, current_a: f64, duration_s: f64) -> f64 {
        soc - current_a * duration_s / self.capacity_c()
    }

    /// The pack at one open-circuit voltage, for the many powers a manager tries at it: eq. 7's
    /// terms that depend on the voltage (its square, the resistances), the current limits and
    /// the charge, computed once; the same arithmetic as [`Battery::current_at_ocv_a`],
    /// [`Battery::current_allowed`] and [`Battery::soc_after`], bit for bit.
    pub fn at_ocv(&self, ocv_v: f64) -> AtOcv {
        AtOcv {
            ocv_v,
            ocv_squared: ocv_v * ocv_v,
            four_r_discharge_ohm: 4.0 * self.resistance_at_ocv_ohm(ocv_v, true),
            four_r_charge_ohm: 4.0 * self.resistance_at_ocv_ohm(ocv_v, false),
            max_discharge_a: self.max_discharge_current_a(),
            max_charge_a: self.max_charge_current_a(),
            capacity_c: self.capacity_c(),
        }
    }

    /// The same battery with another parallel count (capacity).
    pub fn with_parallel(&self, cells_in_parallel: f64) -> Self {
        Self {
            cells_in_parallel,
            ..self.clone()
        }
    }

    /// Cells in series for a pack voltage: the fewest whose nominal voltage reaches it.
    pub fn series_for_voltage(cell: &Cell, pack_voltage_v: f64) -> u32 {
        (pack_voltage_v / cell.nominal_voltage_v - 1e-9)
            .ceil()
            .max(1.0) as u32
    }
}

/// Paper eq. 7's root for a terminal power at the open-circuit voltage `ocv_v` (its square
/// given) and four times the resistance: `(V - sqrt(V^2 - 4 R P)) / 2R`, written
/// `2 P / (V + sqrt(D))`, the form that stays exact for small powers; `None` beyond the
/// V^2 / 4R limit (a negative discriminant).
#[inline]
fn eq7_current_a(ocv_v: f64, ocv_squared: f64, four_r_ohm: f64, power_w: f64) -> Option<f64> {
    let disc = ocv_squared - four_r_ohm * power_w;
    if disc < 0.0 {
        None
    } else {
        Some(2.0 * power_w / (ocv_v + disc.sqrt()))
    }
}

/// A pack at one open-circuit voltage (see [`Battery::at_ocv`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtOcv {
    pub ocv_v: f64,
    ocv_squared: f64,
    four_r_discharge_ohm: f64,
    four_r_charge_ohm: f64,
    max_discharge_a: f64,
    max_charge_a: f64,
    capacity_c: f64,
}

impl AtOcv {
    /// Paper eq. 7: the current for a terminal power, or `None` beyond the V^2 / 4R limit.
    #[inline]
    pub fn current_a(&self, power_w: f64) -> Option<f64> {
        let four_r_ohm = if power_w > 0.0 {
            self.four_r_discharge_ohm
        } else {
            self.four_r_charge_ohm
        };
        eq7_current_a(self.ocv_v, self.ocv_squared, four_r_ohm, power_w)
    }

    /// Whether a current is inside the C-rate limits.
    #[inline]
    pub fn current_allowed(&self, current_a: f64) -> bool {
        current_a <= self.max_discharge_a && -current_a <= self.max_charge_a
    }

    /// SoC after a current for a time (coulomb counting).
    #[inline]
    pub fn soc_after(&self, soc: f64, current_a: f64, duration_s: f64) -> f64 {
        soc - current_a * duration_s / self.capacity_c
    }

    /// The SoC after a terminal power for a time from `soc`, and whether the battery allows
    /// it (eq. 7 has a root and the current is inside the C-rate limits): [`AtOcv::current_a`],
    /// [`AtOcv::current_allowed`] and [`AtOcv::soc_after`] operation for operation, so the
    /// same bits where allowed, but without a branch, for loops the compiler runs several
    /// powers at a time (the SoC is NaN beyond the V^2 / 4R limit).
    #[inline(always)]
    pub fn soc_after_power(&self, soc: f64, power_w: f64, duration_s: f64) -> (f64, bool) {
        let four_r_ohm = if power_w > 0.0 {
            self.four_r_discharge_ohm
        } else {
            self.four_r_charge_ohm
        };
        let disc = self.ocv_squared - four_r_ohm * power_w;
        let current_a = 2.0 * power_w / (self.ocv_v + disc.sqrt());
        // `&`, not `&&`: no branch (the same truth as `current_allowed`).
        let allowed =
            (disc >= 0.0) & (current_a <= self.max_discharge_a) & (-current_a <= self.max_charge_a);
        (self.soc_after(soc, current_a, duration_s), allowed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn mhev() -> Battery {
        Battery {
            cell: Cell {
                capacity_ah: 5.0,
                nominal_voltage_v: 3.7,
                full_voltage_v: 4.1,
                ocv_beta: 0.9,
                discharge_resistance_ohm: 0.01 * 10.0 / 13.0,
                charge_resistance_ohm: 0.012 * 10.0 / 13.0,
            },
            cells_in_series: 13,
            cells_in_parallel: 10.0,
            soc_min: 0.3,
            soc_max: 0.8,
            max_discharge_c_rate: 15.0,
            max_charge_c_rate: 10.0,
            specific_energy_wh_kg: 113.0,
            tables: None,
        }
    }

    #[test]
    fn ocv_eq6_at_known_points() {
        let b = mhev();
        let v0 = 4.1 * 13.0;
        assert_relative_eq!(b.open_circuit_voltage_v(1.0), v0);
        // SoC 0.5, beta 0.9: 0.5 / (1 - 0.45) = 0.909091
        assert_relative_eq!(
            b.open_circuit_voltage_v(0.5),
            v0 * 0.5 / 0.55,
            epsilon = 1e-12
        );
        assert_relative_eq!(
            b.open_circuit_voltage_v(0.2),
            v0 * 0.2 / 0.28,
            epsilon = 1e-12
        );
    }

    #[test]
    fn current_eq7_by_hand() {
        let b = mhev();
        let v = b.open_circuit_voltage_v(0.5);
        let r = 0.01;
        let p = 20_000.0;
        let expect = (v - (v * v - 4.0 * r * p).sqrt()) / (2.0 * r);
        assert_relative_eq!(b.current_a(0.5, p).unwrap(), expect, epsilon = 1e-9);
        // charging uses the charge resistance, 12 mOhm
        let rc = 0.012;
        let expect = (v - (v * v + 4.0 * rc * p).sqrt()) / (2.0 * rc);
        assert_relative_eq!(b.current_a(0.5, -p).unwrap(), expect, epsilon = 1e-9);
        // and reproduces the power: V I - R I^2 = P
        let i = b.current_a(0.5, p).unwrap();
        assert_relative_eq!(v * i - r * i * i, p, epsilon = 1e-6);
        assert_eq!(b.current_a(0.5, 0.0).unwrap(), 0.0);
    }

    #[test]
    fn beyond_v2_over_4r_is_a_limit() {
        let b = mhev();
        let v = b.open_circuit_voltage_v(0.5);
        let p_max = v * v / (4.0 * 0.01);
        assert!(b.current_a(0.5, 0.999 * p_max).is_ok());
        match b.current_a(0.5, 1.001 * p_max) {
            Err(PowerLimit::BeyondMaximumPower { max_power_w }) => {
                assert_relative_eq!(max_power_w, p_max, epsilon = 1e-6)
            }
            other => panic!("expected a limit, got {other:?}"),
        }
    }

    #[test]
    fn pack_from_cells_table7() {
        let b = mhev();
        assert_eq!(Battery::series_for_voltage(&b.cell, 48.0), 13);
        assert_eq!(Battery::series_for_voltage(&b.cell, 350.0), 95);
        assert_relative_eq!(b.nominal_voltage_v(), 48.1, epsilon = 1e-9);
        assert_relative_eq!(b.nominal_energy_wh(), 2405.0, epsilon = 1e-9);
        assert_relative_eq!(b.mass_kg(), 21.28, epsilon = 0.01);
        assert_relative_eq!(b.resistance_ohm(true), 0.01, epsilon = 1e-12);
        assert_relative_eq!(b.max_discharge_current_a(), 750.0);
        // 1 A for 3600 s from a 50 Ah pack: 2 % of SoC
        assert_relative_eq!(b.soc_after(0.5, 1.0, 3600.0), 0.48, epsilon = 1e-12);
    }

    /// Eq. 6 with beta 0 is the line V_0 SoC: a two-node OCV table from (0, 0) to (1, V_0)
    /// and constant resistance tables are the same pack to the bit.
    #[test]
    fn tables_equal_to_the_constants_give_the_same_bits() {
        let constant = Battery {
            cell: Cell {
                ocv_beta: 0.0,
                ..mhev().cell
            },
            ..mhev()
        };
        let c = constant.cell;
        let tabulated = Battery {
            tables: Some(Arc::new(CellTables {
                soc: vec![0.0, 1.0],
                ocv_v: Some(vec![0.0, c.full_voltage_v]),
                discharge_resistance_ohm: Some(vec![c.discharge_resistance_ohm; 2]),
                charge_resistance_ohm: Some(vec![c.charge_resistance_ohm; 2]),
            })),
            ..constant.clone()
        };
        // from SoC 0.01: at 0 the line's OCV is 0 V and eq. 7 has no current to give
        for k in 1..=100 {
            let soc = 0.01 * f64::from(k);
            let (a, b) = (&constant, &tabulated);
            assert_eq!(
                a.open_circuit_voltage_v(soc).to_bits(),
                b.open_circuit_voltage_v(soc).to_bits(),
                "OCV at {soc}"
            );
            for p in [-20e3, -1e3, 0.0, 500.0, 15e3] {
                // the limits too, as the same numbers
                assert_eq!(a.current_a(soc, p), b.current_a(soc, p), "{soc} {p}");
                if let Ok(i) = a.current_a(soc, p) {
                    assert_eq!(a.terminal_voltage_v(soc, i), b.terminal_voltage_v(soc, i));
                }
            }
        }
        assert_eq!(
            constant.current_at_nominal_voltage_a(9e3),
            tabulated.current_at_nominal_voltage_a(9e3)
        );
    }

    #[test]
    fn a_resistance_table_sets_eq7s_resistance_at_the_soc() {
        // the MHEV pack with a discharge resistance doubling from SoC 0.5 to 0.3: at 0.4 it is
        // 1.5 times the constant, so at the OCV of 0.4 the pack's resistance is 0.015 ohm
        let b = Battery {
            tables: Some(Arc::new(CellTables {
                soc: vec![0.0, 0.3, 0.5, 1.0],
                ocv_v: None,
                discharge_resistance_ohm: Some(
                    [2.0, 2.0, 1.0, 1.0]
                        .map(|f| f * mhev().cell.discharge_resistance_ohm)
                        .to_vec(),
                ),
                charge_resistance_ohm: None,
            })),
            ..mhev()
        };
        let v = b.open_circuit_voltage_v(0.4);
        assert_relative_eq!(b.resistance_at_ocv_ohm(v, true), 0.015, epsilon = 1e-12);
        assert_relative_eq!(b.resistance_at_ocv_ohm(v, false), 0.012, epsilon = 1e-12);
        // eq. 7 with it: I = 2P / (V + sqrt(V^2 - 4 R P))
        let p = 5e3;
        let i = 2.0 * p / (v + (v * v - 4.0 * 0.015 * p).sqrt());
        assert_relative_eq!(b.current_a(0.4, p).unwrap(), i, epsilon = 1e-9);
    }
}
