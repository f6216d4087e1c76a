//! The candidate splits of one step and their feasibility, paper eq. 10, for any energy manager
//! that searches a grid (the ECMS today; dynamic-programming and rule-based managers tomorrow).
//!
//! In traction the engine gives the rest of the demand, `T_ICE = T_req - T_EM`, within its full
//! load, and the EM stays inside its envelope; the battery must supply (or take) the EM's
//! electrical power plus the auxiliaries within its current limits and its SoC window, computed
//! with the plant's eq. 7 so the plant never meets a current a manager did not allow.

use super::Split;
use crate::demand::StepDemand;
use crate::powertrain::{battery::Battery, engine::Engine, motor::Motor};

/// What bounds the candidates of a step: the powertrain's components and the grid.
#[derive(Debug, Clone, Copy)]
pub struct Candidates<'a> {
    pub engine: &'a Engine,
    pub motor: &'a Motor,
    pub battery: &'a Battery,
    /// What the auxiliaries draw from the traction battery, W.
    pub auxiliary_power_w: f64,
    /// EM torque candidates per step, across the EM's torque envelope.
    pub torque_grid_points: usize,
    /// Pure electric driving (K0 open in traction) only up to this vehicle speed.
    pub electric_drive_max_speed_m_s: f64,
}

impl Candidates<'_> {
    /// Eq. 10's battery side: whether the battery can supply (or take) the EM's electrical power
    /// plus the auxiliaries for this step without leaving its current limits or its SoC window.
    /// With `window` false only the current limits count.
    #[inline]
    pub fn battery_allows(
        &self,
        ocv_v: f64,
        soc: f64,
        dt_s: f64,
        em_power_w: f64,
        window: bool,
    ) -> bool {
        let b = self.battery;
        match b.current_at_ocv_a(ocv_v, em_power_w + self.auxiliary_power_w) {
            Ok(i) => {
                let next = b.soc_after(soc, i, dt_s);
                let leaves_window = (i > 0.0 && next < b.soc_min) || (i < 0.0 && next > b.soc_max);
                b.current_allowed(i) && !(window && leaves_window)
            }
            Err(_) => false,
        }
    }

    /// The engine's full load at a shaft speed, or zero where it cannot run (below idle, above
    /// its top speed).
    pub fn engine_full_load_nm(&self, w: f64) -> f64 {
        let engine = self.engine;
        if w >= engine.idle_speed_rad_s && w <= engine.max_speed_rad_s() {
            engine.max_torque_nm(w)
        } else {
            0.0
        }
    }

    /// The most shaft torque engine and EM can give at a speed.
    pub fn traction_limit_nm(&self, w: f64) -> f64 {
        self.engine_full_load_nm(w) + self.motor.max_torque_nm(w)
    }

    /// Braking with K0 open: the EM torques from the strongest the EM allows towards the
    /// braking demand `t_req` (negative) to none, evenly on the grid.
    pub fn regen_em_torques_nm(&self, step: &StepDemand) -> impl Iterator<Item = f64> + use<> {
        let t_lo = step
            .shaft_torque_nm
            .max(-self.motor.max_torque_nm(step.shaft_speed_rad_s));
        let n = self.torque_grid_points;
        (0..n).map(move |k| t_lo * (1.0 - k as f64 / (n - 1) as f64))
    }

    /// Traction with the engine off and K0 open: the EM alone, where its envelope and the
    /// pure-electric speed limit allow (the battery not yet checked).
    pub fn electric(&self, step: &StepDemand) -> Option<Split> {
        let t_req = step.shaft_torque_nm;
        (t_req <= self.motor.max_torque_nm(step.shaft_speed_rad_s)
            && step.speed_m_s <= self.electric_drive_max_speed_m_s)
            .then_some(Split {
                em_torque_nm: t_req,
                ..Split::OFF
            })
    }

    /// Traction with the engine on and K0 closed, `T_ICE = T_req - T_EM` within the engine's
    /// full load and the EM's envelope (the battery not yet checked), in this order: the engine
    /// alone; then, with `grid`, the EM torques evenly across its envelope and the EM giving
    /// what the engine's full load leaves. None where the engine cannot run at this speed.
    pub fn engine_on(&self, step: &StepDemand, grid: bool) -> impl Iterator<Item = Split> + use<> {
        let (t_req, w) = (step.shaft_torque_nm, step.shaft_speed_rad_s);
        let em_max = self.motor.max_torque_nm(w);
        let ice_max = self.engine_full_load_nm(w);
        let n = if ice_max > 0.0 && grid {
            self.torque_grid_points
        } else {
            0
        };
        let grid_torques = (0..n).map(move |k| -em_max + 2.0 * em_max * k as f64 / (n - 1) as f64);
        let rest = (n > 0).then_some(t_req - ice_max);
        let alone = (ice_max > 0.0).then_some(0.0);
        alone
            .into_iter()
            .chain(grid_torques)
            .chain(rest)
            .filter_map(move |t_em: f64| {
                let t_ice = t_req - t_em;
                ((0.0..=ice_max).contains(&t_ice) && t_em.abs() <= em_max).then_some(Split {
                    engine_on: true,
                    engine_torque_nm: t_ice,
                    em_torque_nm: t_em,
                })
            })
    }
}
