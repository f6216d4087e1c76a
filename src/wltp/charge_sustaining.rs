//! Charge-sustaining criteria (GTR 15 Annex 8, REFERENCE.md) and the search for the `s` that
//! sustains charge.
//!
//! - Break-off criterion: the relative electric energy change |Delta E_REESS| / E_cycle < 4 %.
//! - Balance: no correction is needed when |Delta E_REESS| is at most 0.5 % of the fuel energy
//!   (4-phase WLTC; 1 % for the 3-phase Low + Medium + High cycle, 1.5 % for Low + Medium). The
//!   allowance follows the cycle driven ([`balance_fraction`]), not its count of phases.
//!
//! The search ([`tune_s`]) looks for the `s` at which the battery stops depleting: the battery
//! energy change rises with `s` (a dearer electricity charges more): smoothly under the adaptive
//! policy, by steps where the ECMS changes its choices under a constant one.

use super::balance_search::{Found, Probe, find_balance};
use crate::cycle::{Cycle, Standard};
use crate::demand::Demand;
use crate::sim::{Run, Totals, TraceMiss};

/// The break-off criterion's limit on |Delta E_REESS| / E_cycle.
pub const BREAK_OFF_FRACTION: f64 = 0.04;

/// The balance allowance as a fraction of the fuel energy for the cycle driven: 1.5 % for the
/// WLTC class 1 (Low + Medium + Low: a Low + Medium cycle), 0.5 % for the 4-phase WLTC classes 2
/// and 3. The 1 % of the 3-phase Low + Medium + High cycle belongs to no built-in. A cycle on
/// which the WLTP does not define the criterion (NEDC, US cycles, a file) gets the strictest,
/// 0.5 %, whatever its phases.
pub fn balance_fraction(cycle: &Cycle) -> f64 {
    match cycle.standard {
        Some(Standard::WltcClass1) => 0.015,
        _ => 0.005,
    }
}

/// How a run stands against the charge-sustaining criteria.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CsCheck {
    pub ress_energy_change_wh: f64,
    pub fuel_energy_wh: f64,
    pub cycle_energy_wh: f64,
    /// |Delta E_REESS| / E_fuel; absent when no fuel was burnt.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub change_to_fuel: Option<f64>,
    /// |Delta E_REESS| / E_cycle; absent for a cycle that asks no traction.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub change_to_cycle: Option<f64>,
    pub balance_limit: f64,
    pub balanced: bool,
    pub break_off: bool,
}

impl CsCheck {
    /// The check of a run's totals against a balance allowance of `limit` of the fuel energy.
    pub fn new(totals: &Totals, cycle_energy_j: f64, limit: f64) -> Self {
        let change = totals.ress_energy_change_wh;
        let fuel_wh = totals.fuel_energy_j / 3600.0;
        let cycle_wh = cycle_energy_j / 3600.0;
        let change_to_fuel = (fuel_wh > 0.0).then(|| change.abs() / fuel_wh);
        let change_to_cycle = (cycle_wh > 0.0).then(|| change.abs() / cycle_wh);
        CsCheck {
            ress_energy_change_wh: change,
            fuel_energy_wh: fuel_wh,
            cycle_energy_wh: cycle_wh,
            change_to_fuel,
            change_to_cycle,
            balance_limit: limit,
            // Without fuel, only a battery that ends where it started is balanced.
            balanced: change_to_fuel.map_or(change == 0.0, |r| r <= limit),
            break_off: change_to_cycle.map_or(change == 0.0, |r| r < BREAK_OFF_FRACTION),
        }
    }

    pub fn of_run(run: &Run, demand: &Demand, cycle: &Cycle) -> Self {
        Self::new(
            &run.totals,
            demand.cycle_energy_j(),
            balance_fraction(cycle),
        )
    }
}

/// A sustaining `s` and its run.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuned {
    pub s: f64,
    pub run: Run,
    pub evaluations: usize,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneError {
    #[error(
        "no s in [{s_min}, {s_max}] sustains charge: the battery energy changes by {change_at_min_wh:.1} Wh at s = {s_min} and by {change_at_max_wh:.1} Wh at s = {s_max} (a sustaining s needs a change of opposite signs at the ends)"
    )]
    NotBracketed {
        s_min: f64,
        s_max: f64,
        change_at_min_wh: f64,
        change_at_max_wh: f64,
    },
    #[error(
        "the best s found ({s:.5}) leaves a battery energy change of {change_wh:.1} Wh, {share:.2} % of the fuel energy, above the {limit:.1} % the balance criterion allows: the ECMS jumps there"
    )]
    NotBalanced {
        s: f64,
        change_wh: f64,
        share: f64,
        limit: f64,
    },
    #[error(transparent)]
    Miss(#[from] TraceMiss),
}

/// The search aims at this share of the balance allowance, so that a tuned run's fuel does not
/// wander with where in the allowance the first balanced run happened to land; a run inside the
/// allowance but not the aim is taken when the search finds no better.
const AIM: f64 = 0.1;

/// Finds the `s` in `[s_min, s_max]` that sustains charge for `run_at(s)` within a balance
/// allowance of `limit` of the fuel energy ([`balance_fraction`]).
///
/// A root finder ([`super::balance_search::find_balance`]: secant, then Illinois regula falsi once the
/// sign change is bracketed) on the battery energy change, from the geometric middle of the
/// range, stopping at the first run inside a tenth of the allowance ([`AIM`]). Under the adaptive policy the change is
/// a smooth function of `s0`; under a constant `s` it rises by steps where the ECMS changes its
/// choices, and where a step jumps across the allowance the closest run is reported.
pub fn tune_s(
    mut run_at: impl FnMut(f64) -> Result<Run, TraceMiss>,
    s_min: f64,
    s_max: f64,
    limit: f64,
) -> Result<Tuned, TuneError> {
    let eval = |s: f64| -> Result<Probe<Run>, TraceMiss> {
        let run = run_at(s)?;
        let change_wh = run.totals.ress_energy_change_wh;
        Ok(Probe {
            s,
            change_wh,
            balanced: change_wh.abs() <= AIM * limit * run.totals.fuel_energy_j / 3600.0,
            run,
        })
    };
    let (found, evaluations) = find_balance(eval, s_min, s_max, (s_min * s_max).sqrt())?;
    let within = |p: &Probe<Run>| p.change_wh.abs() <= limit * p.run.totals.fuel_energy_j / 3600.0;
    let tuned = |p: Probe<Run>| Tuned {
        s: p.s,
        run: p.run,
        evaluations,
    };
    match found {
        Found::Balanced(p) => Ok(tuned(p)),
        Found::NotBalanced(p) if within(&p) => Ok(tuned(p)),
        Found::NotBracketed { at_min, .. } if within(&at_min) => Ok(tuned(at_min)),
        Found::NotBracketed { at_max, .. } if within(&at_max) => Ok(tuned(at_max)),
        Found::NotBalanced(p) => Err(TuneError::NotBalanced {
            s: p.s,
            change_wh: p.change_wh,
            share: 100.0 * p.change_wh.abs() / (p.run.totals.fuel_energy_j / 3600.0),
            limit: 100.0 * limit,
        }),
        Found::NotBracketed { at_min, at_max } => Err(TuneError::NotBracketed {
            s_min,
            s_max,
            change_at_min_wh: at_min.change_wh,
            change_at_max_wh: at_max.change_wh,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_balance_allowance_follows_the_cycle_not_its_phase_count() {
        // GTR 15 (REFERENCE.md): 1.5 % for Low + Medium, 0.5 % for the 4-phase WLTC. Class 1
        // has three phases (Low, Medium, Low) but is a Low + Medium cycle; the NEDC has two.
        let by_name = |name: &str| balance_fraction(&Cycle::load(name).unwrap());
        assert_eq!(by_name("wltc_class1"), 0.015);
        assert_eq!(Cycle::load("wltc_class1").unwrap().phases.len(), 3);
        for name in ["wltc_class2", "wltc_class3a", "wltc_class3b"] {
            assert_eq!(by_name(name), 0.005, "{name}");
        }
        for name in ["nedc", "udds", "ftp75", "hwfet"] {
            assert_eq!(by_name(name), 0.005, "{name}");
        }
        let two_phases =
            Cycle::parse_csv("f", "time_s,speed_kmh,phase\n0,0,a\n1,5,a\n2,0,b\n").unwrap();
        assert_eq!(two_phases.phases.len(), 2);
        assert_eq!(balance_fraction(&two_phases), 0.005);
    }
}
