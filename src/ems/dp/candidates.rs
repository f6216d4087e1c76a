//! The torque-split candidates of one step for the DP, with what each costs: the ECMS's own
//! candidates (`ems::ecms`, eq. 10), enumerated once per step and independent of the
//! SoC. What depends on the SoC (the battery current of eq. 6-7, its limits and the SoC window)
//! is checked per SoC by [`Candidate::next_soc`].
//!
//! As in the ECMS, each step's candidates come in two tiers: the primary ones, and the fallbacks
//! the ECMS turns to only where no primary candidate is allowed at a SoC (idle charging with the
//! vehicle decoupled, the engine charging while braking, both at the SoC floor).

use crate::demand::{StepDemand, StepKind};
use crate::ems::Split;
use crate::powertrain::battery::Battery;
use crate::powertrain::transmission::Converter;
use crate::vehicle::Vehicle;

/// One split with its fuel and its battery terminal power for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    pub split: Split,
    /// Fuel burnt over the step, g.
    pub fuel_g: f64,
    /// Terminal power the battery gives (EM electrical power plus the auxiliaries), W.
    pub battery_power_w: f64,
}

impl Candidate {
    /// The SoC at the end of a step of `duration_s` from `soc` (open-circuit voltage `ocv_v`,
    /// eq. 6), if the battery allows it: eq. 7 has a solution (at most V^2 / 4R), the current
    /// is inside the C-rate limits and the SoC stays in `bounds`, a part of the SoC window
    /// (eq. 10). The same arithmetic as the plant's, so a replay meets the same SoC to the bit.
    #[inline]
    pub fn next_soc(
        &self,
        battery: &Battery,
        ocv_v: f64,
        soc: f64,
        duration_s: f64,
        bounds: (f64, f64),
    ) -> Option<f64> {
        let current_a = battery.current_at_ocv_a(ocv_v, self.battery_power_w).ok()?;
        if !battery.current_allowed(current_a) {
            return None;
        }
        let next = battery.soc_after(soc, current_a, duration_s);
        (bounds.0..=bounds.1).contains(&next).then_some(next)
    }
}

/// One step's candidates: `primary` first, the fallbacks after them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepCandidates {
    pub candidates: Vec<Candidate>,
    pub primary: usize,
}

impl StepCandidates {
    pub fn primary(&self) -> &[Candidate] {
        &self.candidates[..self.primary]
    }

    pub fn fallbacks(&self) -> &[Candidate] {
        &self.candidates[self.primary..]
    }
}

/// Builds candidates for one step, with the plant's speeds and powers.
struct Builder<'a> {
    vehicle: &'a Vehicle,
    step: &'a StepDemand,
    out: Vec<Candidate>,
}

impl Builder<'_> {
    /// Adds a split; `shaft_speed_rad_s` is the speed engine and EM turn at, as in the plant:
    /// the idle speed for a running engine decoupled from the wheels, zero at standstill with
    /// the engine off, else the shaft's.
    fn push(&mut self, split: Split, shaft_speed_rad_s: f64) {
        let v = self.vehicle;
        let dt = self.step.duration_s;
        let em_power_w = if shaft_speed_rad_s > 0.0 {
            v.drive
                .motor
                .electric_power_w(shaft_speed_rad_s, split.em_torque_nm)
        } else {
            0.0
        };
        let fuel_g = if split.engine_on {
            v.engine
                .fuel_rate_g_s(shaft_speed_rad_s, split.engine_torque_nm)
                * dt
        } else {
            0.0
        };
        self.out.push(Candidate {
            split,
            fuel_g,
            battery_power_w: em_power_w + v.auxiliary.battery_power_w(),
        });
    }

    /// The engine's full load at a speed, zero where it cannot run (as the ECMS's).
    fn engine_full_load_nm(&self, w: f64) -> f64 {
        let engine = &self.vehicle.engine;
        if w >= engine.idle_speed_rad_s && w <= engine.max_speed_rad_s() {
            engine.max_torque_nm(w)
        } else {
            0.0
        }
    }

    /// Engine on, K0 closed at speed `w`: `T_ICE = T_req - T_EM` within the engine's full load
    /// and the EM envelope (eq. 10), for EM torques at zero, on the ECMS's grid across the
    /// envelope, and at the engine's full load.
    fn engine_on(&mut self, t_req: f64, w: f64) {
        let ice_max = self.engine_full_load_nm(w);
        if ice_max <= 0.0 {
            return;
        }
        let em_max = self.vehicle.drive.motor.max_torque_nm(w);
        let n = self.vehicle.drive.ecms.torque_grid_points;
        let grid = (0..n).map(|k| -em_max + 2.0 * em_max * k as f64 / (n - 1) as f64);
        for t_em in std::iter::once(0.0)
            .chain(grid)
            .chain(std::iter::once(t_req - ice_max))
        {
            let t_ice = t_req - t_em;
            if (0.0..=ice_max).contains(&t_ice) && t_em.abs() <= em_max {
                self.push(
                    Split {
                        engine_on: true,
                        engine_torque_nm: t_ice,
                        em_torque_nm: t_em,
                    },
                    w,
                );
            }
        }
    }
}

/// The candidates of one step (see the module docs).
pub fn step_candidates(vehicle: &Vehicle, step: &StepDemand) -> StepCandidates {
    let mut b = Builder {
        vehicle,
        step,
        out: Vec::new(),
    };
    let off = Split::OFF;
    let t_req = step.shaft_torque_nm;
    let w = step.shaft_speed_rad_s;
    let primary;
    if step.kind == StepKind::Standstill || step.converter == Converter::Open {
        // Everything off (the EM spinning idle if the shaft turns); at the floor, idle charging.
        let w_off = if step.kind == StepKind::Standstill {
            0.0
        } else {
            w
        };
        b.push(off, w_off);
        primary = b.out.len();
        b.engine_on(0.0, vehicle.engine.idle_speed_rad_s);
    } else if step.kind == StepKind::Braking {
        if t_req == 0.0 {
            b.push(off, w);
            primary = b.out.len();
        } else {
            // Regeneration with K0 open, from the strongest the EM allows to none; at the floor,
            // the engine runs with K0 closed and the EM charges.
            let n = vehicle.drive.ecms.torque_grid_points;
            let t_lo = t_req.max(-vehicle.drive.motor.max_torque_nm(w));
            for k in 0..n {
                let t_em = t_lo * (1.0 - k as f64 / (n - 1) as f64);
                b.push(
                    Split {
                        em_torque_nm: t_em,
                        ..off
                    },
                    w,
                );
            }
            primary = b.out.len();
            b.engine_on(t_req, w);
        }
    } else {
        // Traction: the EM alone with K0 open (up to the pure-electric speed limit), and the
        // engine with the EM's grid.
        if t_req <= vehicle.drive.motor.max_torque_nm(w)
            && step.speed_m_s <= vehicle.drive.ecms.electric_drive_max_speed_m_s
        {
            b.push(
                Split {
                    em_torque_nm: t_req,
                    ..off
                },
                w,
            );
        }
        b.engine_on(t_req, w);
        primary = b.out.len();
    }
    StepCandidates {
        candidates: b.out,
        primary,
    }
}
