//! The ECMS's traction candidates of one step priced by eq. 8-9 in plain loops over the torque
//! grid, with what is constant over the step (eq. 10's bounds, the EM's speed terms, the fuel
//! map's speed weights) and over the run (eq. 9's denominator) found once. The grid comes in
//! slices: each slice's EM electrical powers and eq. 9 flows in loops without branches (which
//! the compiler vectorises), then its candidates one by one in order, each fuel map lookup
//! and battery check (eq. 7) only for a candidate that can still win.

use super::{At, Cheapest, Ecms, equivalent_consumption_g_s, fuel_equivalent_energy_j_g};
use crate::ems::Split;
use crate::ems::candidates::{Candidates, EngineOnGrid, GRID_CHUNK};
use crate::powertrain::engine::FuelRow;
use crate::powertrain::motor::AtSpeed;
use crate::powertrain::step::StepDemand;

/// One step's traction candidates and what prices them.
pub(super) struct Traction<'a> {
    candidates: Candidates<'a>,
    step: &'a StepDemand,
    at: At,
    /// Whether the SoC window counts (else only the current limits).
    window: bool,
    on: EngineOnGrid,
    motor: AtSpeed<'a>,
    fuel_row: FuelRow<'a>,
    /// Eq. 9's `Q_lhv eta_ICE,max`, J/g.
    eq9_j_g: f64,
}

impl<'a> Traction<'a> {
    /// The candidates of `step` for the controller `ecms` at `at`.
    pub(super) fn of(ecms: &'a Ecms<'_>, step: &'a StepDemand, at: At, window: bool) -> Self {
        let candidates = ecms.candidates();
        Traction {
            candidates,
            step,
            at,
            window,
            on: candidates.engine_on_grid(step, window),
            motor: ecms.motor.at_speed(candidates.em_speed_rad_s(step)),
            fuel_row: ecms.engine.fuel_row(step.shaft_speed_rad_s),
            eq9_j_g: fuel_equivalent_energy_j_g(
                ecms.engine.fuel.lower_heating_value_j_kg,
                ecms.settings.ice_max_efficiency,
            ),
        }
    }

    /// The candidate of least equivalent consumption the battery allows, the first of equal
    /// costs: the EM alone (with `electric`, inside the SoC window), then the engine on.
    pub(super) fn cheapest(&self, electric: bool) -> Option<Split> {
        let At { s, start_g_s, .. } = self.at;
        let mut best = Cheapest::default();
        if electric
            && self.window
            && let Some(split) = self.candidates.electric(self.step)
        {
            let p_em = self.motor.electric_power_w(split.em_torque_nm);
            if self.battery_allows(p_em) {
                // Eq. 8 without fuel: s times eq. 9.
                best.offer(s * (p_em / self.eq9_j_g), split);
            }
        }
        let on = &self.on;
        let (mut p_em_w, mut electric_g_s) = ([0.0; GRID_CHUNK], [0.0; GRID_CHUNK]);
        on.for_each_em_torques(|torques| {
            let n = torques.len();
            let p_em_w = &mut p_em_w[..n];
            self.motor.electric_powers_w(torques, p_em_w);
            let electric_g_s = &mut electric_g_s[..n];
            for (e, &p) in electric_g_s.iter_mut().zip(p_em_w.iter()) {
                // Eq. 9.
                *e = p / self.eq9_j_g;
            }
            for ((&t_em, &p_em), &electric_g_s) in torques.iter().zip(&*p_em_w).zip(&*electric_g_s)
            {
                // A fuel flow is never negative (the spec checks the map's values), so a
                // candidate whose electric part alone costs what the best does cannot win: its
                // fuel map lookup is skipped, and the choice is the same.
                if !best.would_take(s * electric_g_s) {
                    continue;
                }
                let Some(split) = on.split(t_em) else {
                    continue;
                };
                let fuel = self.fuel_row.fuel_rate_g_s(split.engine_torque_nm) + start_g_s;
                let cost = equivalent_consumption_g_s(fuel, s, electric_g_s);
                // The battery check (eq. 7, a square root) only for a candidate that would win.
                if best.would_take(cost) && self.battery_allows(p_em) {
                    best.offer(cost, split);
                }
            }
        });
        best.split()
    }

    /// Eq. 10's battery side for an EM electrical power.
    #[inline]
    fn battery_allows(&self, em_power_w: f64) -> bool {
        let At { soc, ocv_v, .. } = self.at;
        self.candidates
            .battery_allows(ocv_v, soc, self.step.duration_s, em_power_w, self.window)
    }
}
