//! Internal combustion engine: full-load and motoring torque curves and a fuel-flow map.
//!
//! Fuel: bilinear interpolation of the map (g/s by speed and torque). Below the map's lowest
//! torque the flow falls linearly to zero at the motoring torque (a Willans line through the
//! map's first column), so at or below the motoring torque the fuel is cut (overrun). Below the
//! map's lowest speed the flow at the same torque scales with speed (constant fuel per
//! revolution), which gives the idle flow at the idle speed.

use super::engine_start::EngineStarts;
use crate::table::{Row, Table1, Table2};

/// Fuel properties.
#[derive(Debug, Clone, PartialEq)]
pub struct Fuel {
    pub density_kg_l: f64,
    pub lower_heating_value_j_kg: f64,
    pub co2_g_l: f64,
}

impl Fuel {
    pub fn litres(&self, fuel_g: f64) -> f64 {
        fuel_g / (1000.0 * self.density_kg_l)
    }

    pub fn co2_g(&self, fuel_g: f64) -> f64 {
        self.litres(fuel_g) * self.co2_g_l
    }

    /// Fuel consumption over a distance, l/100 km (0 over no distance: a standstill phase).
    pub fn l_per_100km(&self, fuel_g: f64, distance_km: f64) -> f64 {
        100.0 * per_km(self.litres(fuel_g), distance_km)
    }

    /// CO2 emission over a distance, g/km (0 over no distance).
    pub fn co2_g_per_km(&self, fuel_g: f64, distance_km: f64) -> f64 {
        per_km(self.co2_g(fuel_g), distance_km)
    }

    pub fn energy_j(&self, fuel_g: f64) -> f64 {
        fuel_g * 1e-3 * self.lower_heating_value_j_kg
    }
}

/// A quantity per km of `distance_km`, 0 over no distance.
pub fn per_km(value: f64, distance_km: f64) -> f64 {
    if distance_km > 0.0 {
        value / distance_km
    } else {
        0.0
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    pub idle_speed_rad_s: f64,
    /// Full-load torque by speed (rad/s).
    pub full_load_nm: Table1,
    /// Motoring (drag) torque by speed, negative.
    pub motoring_nm: Table1,
    /// Fuel flow (g/s) by speed (rad/s) and torque (N m).
    pub fuel_map_g_s: Table2,
    pub fuel: Fuel,
    /// What a start costs and how long a started engine runs.
    pub starts: EngineStarts,
}

impl Engine {
    pub fn max_speed_rad_s(&self) -> f64 {
        *self.full_load_nm.x().last().expect("a curve has points")
    }

    pub fn max_torque_nm(&self, speed_rad_s: f64) -> f64 {
        if speed_rad_s > self.max_speed_rad_s() {
            0.0
        } else {
            self.full_load_nm.eval(speed_rad_s)
        }
    }

    /// The highest full-load power, W, and the speed of the highest full-load torque, rad/s,
    /// with that torque: `(max power, (speed, peak torque))`, on the curve's nodes.
    pub fn rated_points(&self) -> (f64, (f64, f64)) {
        let nodes = || self.full_load_nm.x().iter().zip(self.full_load_nm.y());
        let max_power_w = nodes().map(|(w, t)| w * t).fold(0.0, f64::max);
        let peak = nodes().fold(
            (0.0, 0.0),
            |acc, (&w, &t)| if t > acc.1 { (w, t) } else { acc },
        );
        (max_power_w, peak)
    }

    pub fn motoring_torque_nm(&self, speed_rad_s: f64) -> f64 {
        self.motoring_nm.eval(speed_rad_s)
    }

    /// Fuel flow at a working point, g/s (see the module docs for the points off the map).
    pub fn fuel_rate_g_s(&self, speed_rad_s: f64, torque_nm: f64) -> f64 {
        self.fuel_row(speed_rad_s).fuel_rate_g_s(torque_nm)
    }

    /// The fuel map at one speed, for the many torques a manager tries at it: the map's speed
    /// weights found once.
    #[inline]
    pub fn fuel_row(&self, speed_rad_s: f64) -> FuelRow<'_> {
        let map = &self.fuel_map_g_s;
        let (i, wx) = map.row_at(speed_rad_s);
        FuelRow {
            engine: self,
            row: map.row(i, wx),
            speed_rad_s,
            lowest_torque_nm: map.y()[0],
            lowest_speed_rad_s: map.x()[0],
        }
    }
}

/// An engine at one speed (see [`Engine::fuel_row`]).
#[derive(Debug, Clone, Copy)]
pub struct FuelRow<'a> {
    engine: &'a Engine,
    row: Row<'a>,
    speed_rad_s: f64,
    lowest_torque_nm: f64,
    lowest_speed_rad_s: f64,
}

impl FuelRow<'_> {
    /// Fuel flow at this speed and `torque_nm`, g/s (see the module docs for the points off the
    /// map). Never negative (the map's values are checked to be, and every path below scales
    /// them by non-negative factors): the ECMS skips the lookup of a candidate whose electric
    /// part alone cannot win, which relies on it.
    #[inline(always)]
    pub fn fuel_rate_g_s(&self, torque_nm: f64) -> f64 {
        let (w, lowest_torque_nm) = (self.speed_rad_s, self.lowest_torque_nm);
        let flow = if torque_nm >= lowest_torque_nm {
            self.row.eval(torque_nm)
        } else {
            let motoring_nm = self.engine.motoring_torque_nm(w);
            if torque_nm <= motoring_nm {
                return 0.0;
            }
            self.row.eval(lowest_torque_nm) * (torque_nm - motoring_nm)
                / (lowest_torque_nm - motoring_nm)
        };
        if w < self.lowest_speed_rad_s {
            flow * w / self.lowest_speed_rad_s
        } else {
            flow
        }
    }
}

/// A small engine with round numbers for unit tests: a 2 x 2 map on 100-400 rad/s and
/// 10-300 N m, full load 200-300 N m.
#[cfg(test)]
pub(crate) fn test_engine() -> Engine {
    Engine {
        idle_speed_rad_s: 80.0,
        full_load_nm: Table1::new(vec![100.0, 400.0], vec![200.0, 300.0]).unwrap(),
        motoring_nm: Table1::new(vec![100.0, 400.0], vec![-20.0, -50.0]).unwrap(),
        fuel_map_g_s: Table2::new(
            vec![100.0, 400.0],
            vec![10.0, 300.0],
            &[vec![0.3, 2.0], vec![1.0, 8.0]],
        )
        .unwrap(),
        fuel: Fuel {
            density_kg_l: 0.832,
            lower_heating_value_j_kg: 43e6,
            co2_g_l: 2640.0,
        },
        starts: EngineStarts::default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn engine() -> Engine {
        test_engine()
    }

    #[test]
    fn map_nodes_and_between() {
        let e = engine();
        assert_relative_eq!(e.fuel_rate_g_s(100.0, 10.0), 0.3);
        assert_relative_eq!(e.fuel_rate_g_s(400.0, 300.0), 8.0);
        assert_relative_eq!(e.fuel_rate_g_s(250.0, 155.0), (0.3 + 2.0 + 1.0 + 8.0) / 4.0);
    }

    #[test]
    fn willans_line_below_the_map_and_fuel_cut() {
        let e = engine();
        // at 100 rad/s: motoring -20, first column 10 N m with 0.3 g/s; at 0 N m: 0.3 * 20 / 30
        assert_relative_eq!(e.fuel_rate_g_s(100.0, 0.0), 0.2);
        assert_eq!(e.fuel_rate_g_s(100.0, -20.0), 0.0);
        assert_eq!(e.fuel_rate_g_s(100.0, -40.0), 0.0);
    }

    #[test]
    fn below_the_map_speed_the_flow_scales_with_speed() {
        let e = engine();
        assert_relative_eq!(e.fuel_rate_g_s(80.0, 10.0), 0.3 * 0.8);
    }

    #[test]
    fn full_load_and_fuel_units() {
        let e = engine();
        assert_relative_eq!(e.max_torque_nm(250.0), 250.0);
        assert_eq!(e.max_torque_nm(401.0), 0.0);
        assert_relative_eq!(e.fuel.litres(832.0), 1.0);
        assert_relative_eq!(e.fuel.co2_g(832.0), 2640.0);
        assert_relative_eq!(e.fuel.energy_j(1000.0), 43e6);
    }
}
