//! Equivalent consumption minimisation, paper eq. 8-10, for one step.
//!
//! At each step the controller tries a grid of EM torques across the EM envelope, with the
//! engine giving the rest (`T_ICE = T_req - T_EM` in P2, eq. 10; the layout says how the two
//! torques meet the demand), plus an engine-off candidate with the engine decoupled when the EM
//! alone can meet the demand; when braking, the engine is off and the EM recovers what it and
//! the battery can take, the friction brakes the rest. Each candidate must
//! respect eq. 10 (engine full load, EM envelope, SoC window) and the battery's current and power
//! limits (computed with the plant's eq. 7, so the plant never meets a current the controller did
//! not allow). The candidate of least equivalent fuel flow wins:
//!
//! eq. 8: `m_f,eqv = m_f + s m_elec`,
//! eq. 9: `m_elec = T_EM omega_EM / eta_EM^sign(T_EM) / (Q_lhv eta_ICE,max)`,
//!
//! with battery efficiencies taken as one in the controller (paper section 4.2).
//!
//! Engine starts (`powertrain::engine_start`), beyond the paper: a candidate that starts the
//! engine pays the start's fuel over the step (`start_fuel_g / dt` on its fuel flow), and an
//! engine inside its minimum on time stays on: no electric drive; braking and standing with it
//! running at zero torque (coupled where the converter couples it, else idling), the EM's
//! choice unchanged. Where a held engine cannot run (its shaft below idle), it stops.

mod traction;

use super::candidates::Candidates;
use super::engine_state::EngineState;
use super::{Decision, EnergyManager, Shortfall, Split};
use crate::control::settings::EcmsSettings;
use crate::control::{equivalence::SPolicy, level::Level};
use crate::powertrain::step::{StepDemand, StepKind};
use crate::powertrain::transmission::Converter;
use crate::powertrain::{battery::Battery, engine::Engine, layout::Layout, motor::Motor};

/// The candidate of least cost seen so far (the first of equal costs).
#[derive(Debug, Default)]
struct Cheapest(Option<(f64, Split)>);

impl Cheapest {
    /// Whether a candidate of this cost would be taken (to skip checking ones that would not).
    fn would_take(&self, cost: f64) -> bool {
        self.0.is_none_or(|(c, _)| cost < c)
    }

    fn offer(&mut self, cost: f64, split: Split) {
        if self.would_take(cost) {
            self.0 = Some((cost, split));
        }
    }

    fn split(self) -> Option<Split> {
        self.0.map(|(_, split)| split)
    }
}

/// The ECMS for one vehicle.
#[derive(Debug, Clone, Copy)]
pub struct Ecms<'a> {
    pub engine: &'a Engine,
    pub motor: &'a Motor,
    pub battery: &'a Battery,
    pub settings: &'a EcmsSettings,
    pub auxiliary_power_w: f64,
    /// Where the EM sits.
    pub layout: Layout,
}

/// Paper eq. 9: the fuel flow (g/s) equivalent to an EM electrical power.
#[inline]
pub fn equivalent_fuel_rate_g_s(
    em_electric_power_w: f64,
    lower_heating_value_j_kg: f64,
    ice_max_efficiency: f64,
) -> f64 {
    em_electric_power_w / fuel_equivalent_energy_j_g(lower_heating_value_j_kg, ice_max_efficiency)
}

/// Eq. 9's denominator, `Q_lhv eta_ICE,max`: the electrical energy a gram of fuel stands for,
/// J/g (constant over a run, so a loop over candidates divides by it without recomputing it).
#[inline]
pub fn fuel_equivalent_energy_j_g(lower_heating_value_j_kg: f64, ice_max_efficiency: f64) -> f64 {
    lower_heating_value_j_kg * 1e-3 * ice_max_efficiency
}

/// Paper eq. 8: the equivalent fuel flow of a candidate.
#[inline]
pub fn equivalent_consumption_g_s(fuel_rate_g_s: f64, s: f64, electric_equivalent_g_s: f64) -> f64 {
    fuel_rate_g_s + s * electric_equivalent_g_s
}

impl<'a> Ecms<'a> {
    /// The ECMS of a hybrid vehicle: its engine, EM, battery and settings, and the auxiliaries'
    /// draw on the battery.
    pub fn of(vehicle: &'a crate::vehicle::Vehicle) -> Self {
        let drive = &vehicle.drive;
        Ecms {
            engine: &vehicle.engine,
            motor: &drive.motor,
            battery: &drive.battery,
            settings: &drive.ecms,
            auxiliary_power_w: vehicle.auxiliary.battery_power_w(),
            layout: vehicle.layout,
        }
    }
}

impl Ecms<'_> {
    /// The eq. 10 candidates of this vehicle's steps.
    pub fn candidates(&self) -> Candidates<'_> {
        Candidates {
            engine: self.engine,
            motor: self.motor,
            battery: self.battery,
            layout: self.layout,
            auxiliary_power_w: self.auxiliary_power_w,
            torque_grid_points: self.settings.torque_grid_points,
            electric_drive_max_speed_m_s: self.settings.electric_drive_max_speed_m_s,
        }
    }

    /// The torque split of least equivalent consumption for a step starting at `soc`, the
    /// engine as the last step left it.
    pub fn decide(
        &self,
        step: &StepDemand,
        soc: f64,
        s: f64,
        engine: EngineState,
    ) -> Result<Split, Shortfall> {
        let starts = &self.engine.starts;
        let held = engine.held(starts, step.begin_s());
        let at = At {
            soc,
            s,
            ocv_v: self.battery.open_circuit_voltage_v(soc),
            start_g_s: if engine.turning || starts.start_fuel_g == 0.0 {
                0.0
            } else {
                starts.start_fuel_g / step.duration_s
            },
        };
        let split = self.choose(step, at, held)?;
        Ok(if held {
            self.candidates().kept_on(step, split)
        } else {
            split
        })
    }

    /// The split for the step (`held`: the engine may not stop in traction).
    fn choose(&self, step: &StepDemand, at: At, held: bool) -> Result<Split, Shortfall> {
        let At { soc, s, ocv_v, .. } = at;
        let off = Split::OFF;
        let candidates = self.candidates();
        let Some(at_em) = candidates
            .demand_at_em(step)
            .filter(|_| step.kind != StepKind::Standstill)
        else {
            return Ok(self.decoupled(step, at, held));
        };
        if step.kind == StepKind::Braking && step.shaft_torque_nm == 0.0 && at_em.torque_nm == 0.0 {
            return Ok(off);
        }
        let dt = step.duration_s;
        let lhv = self.engine.fuel.lower_heating_value_j_kg;
        let eta_max = self.settings.ice_max_efficiency;
        let w_em = candidates.em_speed_rad_s(step);

        if step.kind == StepKind::Braking {
            // Regeneration with the engine off: from the strongest the EM allows to none.
            let mut best = Cheapest::default();
            let motor = self.motor.at_speed(w_em);
            for split in candidates.regen(step) {
                let p_em = motor.electric_power_w(split.em_torque_nm);
                let mut cost = s * equivalent_fuel_rate_g_s(p_em, lhv, eta_max);
                if split.engine_on {
                    cost += self
                        .engine
                        .fuel_rate_g_s(step.shaft_speed_rad_s, split.engine_torque_nm);
                }
                if best.would_take(cost)
                    && (split.em_torque_nm == 0.0
                        || candidates.battery_allows(ocv_v, soc, dt, p_em, true))
                {
                    best.offer(cost, split);
                }
            }
            let regen = best.split().unwrap_or(off);
            let p_em = self.motor.electric_power_w(w_em, regen.em_torque_nm);
            if candidates.battery_allows(ocv_v, soc, dt, p_em, true) {
                return Ok(regen);
            }
            // At the SoC floor, braking too light to pay the auxiliaries and the spinning EM:
            // the engine runs coupled, where the converter couples it, and the EM charges, as
            // in traction.
            return Ok((step.converter != Converter::Open)
                .then(|| self.best_traction(step, at, true, false))
                .flatten()
                .unwrap_or(regen));
        }

        // Traction: inside the SoC window if any candidate allows it; else, as a last resort,
        // the engine alone with the EM at zero torque, since the auxiliaries and the spinning
        // machine's idle losses draw on the battery whatever the controller decides. A held
        // engine drives; where it cannot, it stops.
        let traction =
            |window: bool, electric: bool| self.best_traction(step, at, window, electric);
        let first = traction(true, !held).or_else(|| traction(false, !held));
        first
            .or_else(|| held.then(|| traction(true, true)).flatten())
            .ok_or_else(|| Shortfall {
                available_nm: candidates.traction_limit_nm(step),
                s: Some(s),
            })
    }

    /// A step with the EM decoupled from the wheels (standstill; in P0-P2 the converter open
    /// below lock-up): everything off while the battery can pay the auxiliaries (and the idling
    /// EM) within its SoC window; at the floor, where the layout lets the EM turn with the
    /// idling engine, the engine idles and the EM charges (idle charging), with the split of
    /// least equivalent consumption, eq. 8-10.
    /// A held engine idles, the EM charging where that costs least.
    fn decoupled(&self, step: &StepDemand, at: At, held: bool) -> Split {
        let At { soc, ocv_v, .. } = at;
        let candidates = self.candidates();
        let em_idle_power_w =
            if step.kind == StepKind::Standstill || self.layout.turns_with_engine() {
                0.0
            } else {
                self.motor
                    .electric_power_w(candidates.em_speed_rad_s(step), 0.0)
            };
        if !held && candidates.battery_allows(ocv_v, soc, step.duration_s, em_idle_power_w, true) {
            return Split::OFF;
        }
        let idle = Split {
            engine_on: held,
            ..Split::OFF
        };
        self.layout
            .idling(step, self.engine.idle_speed_rad_s)
            .and_then(|idling| self.best_traction(&idling, at, true, false))
            .unwrap_or(idle)
    }

    /// The traction candidate of least equivalent consumption, if any is allowed; `electric`
    /// offers the EM alone with the engine decoupled. Outside the SoC window (`window` false)
    /// only the engine alone is offered.
    fn best_traction(
        &self,
        step: &StepDemand,
        at: At,
        window: bool,
        electric: bool,
    ) -> Option<Split> {
        traction::Traction::of(self, step, at, window).cheapest(electric)
    }
}

/// Where a step starts: the SoC, its open-circuit voltage, the equivalence factor, and what a
/// start would cost over the step, g/s (zero while the engine turns).
#[derive(Debug, Clone, Copy)]
struct At {
    soc: f64,
    s: f64,
    ocv_v: f64,
    start_g_s: f64,
}

/// The ECMS as an energy manager: the controller of one vehicle with its `s` policy and the
/// policy's hysteresis level (paper Figure 8), which moves once per step.
#[derive(Debug, Clone, Copy)]
pub struct EcmsManager<'a> {
    pub ecms: Ecms<'a>,
    pub policy: SPolicy,
    /// The hysteresis level the last step ran in (the start's before the first step).
    pub level: Level,
    /// The adaptive policy's integral of the SoC error after the last step, s (zero for the
    /// other policies).
    pub soc_error_integral_s: f64,
    /// The step the level and `s` were last moved for, and that `s`.
    current: Option<(usize, f64)>,
    /// The engine as the last step left it.
    engine: EngineState,
}

impl<'a> EcmsManager<'a> {
    /// The controller `ecms` under `policy` for a run from `soc`: in the policy's level for that
    /// SoC, no SoC error integrated yet.
    pub fn new(ecms: Ecms<'a>, policy: SPolicy, soc: f64) -> Self {
        EcmsManager {
            ecms,
            policy,
            level: policy.initial_level(soc),
            soc_error_integral_s: 0.0,
            current: None,
            engine: EngineState::default(),
        }
    }

    /// The controller for the next cycle of a test, under `policy` (the same or another): its
    /// level and SoC-error integral where the last cycle left them, its steps counted anew.
    pub fn next_cycle(self, policy: SPolicy) -> Self {
        EcmsManager {
            policy,
            current: None,
            engine: EngineState::default(),
            ..self
        }
    }
}

impl EnergyManager for EcmsManager<'_> {
    /// The policy moves its level (and the adaptive policy its SoC-error integral) with the SoC
    /// at the first call for a step; further calls for the same step (the best-effort search)
    /// run at the same `s`.
    fn decide(&mut self, index: usize, step: &StepDemand, soc: f64) -> Result<Decision, Shortfall> {
        let s = match self.current {
            Some((at, s)) if at == index => s,
            _ => {
                let (level, s) = self.policy.step(self.level, soc, self.soc_error_integral_s);
                self.level = level;
                self.soc_error_integral_s = self.policy.integral_after(
                    level,
                    soc,
                    step.duration_s,
                    self.soc_error_integral_s,
                );
                self.current = Some((index, s));
                s
            }
        };
        let split = self.ecms.decide(step, soc, s, self.engine)?;
        Ok(Decision { split, s: Some(s) })
    }

    fn engine_before(&mut self, state: EngineState) {
        self.engine = state;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn eq9_and_eq8_by_hand() {
        // 10 kW electrical at Q_lhv 43 MJ/kg and eta 0.4: 10000 / (43000 * 0.4) = 0.5814 g/s
        let m = equivalent_fuel_rate_g_s(10_000.0, 43e6, 0.4);
        assert_relative_eq!(m, 0.581_395_3, epsilon = 1e-6);
        assert_relative_eq!(
            equivalent_consumption_g_s(1.0, 2.5, m),
            1.0 + 2.5 * m,
            epsilon = 1e-12
        );
    }
}
