//! Charge-sustaining criteria (GTR 15 Annex 8, REFERENCE.md) and the search for the `s` that
//! sustains charge.
//!
//! - Break-off criterion: the relative electric energy change |Delta E_REESS| / E_cycle < 4 %.
//! - Balance: no correction is needed when |Delta E_REESS| is at most 0.5 % of the fuel energy
//!   (4-phase WLTC; 1 % for 3 phases, 1.5 % for 2 phases).
//!
//! The search brackets `s` in the spec's range (the ends, else a geometric scan inside it) and
//! closes the bracket by the Illinois variant of
//! regula falsi on the battery energy change, which rises with `s` (a dearer electricity charges
//! more). It stops when the change is within a tenth of the balance allowance, or the bracket has
//! collapsed; the best run found must meet the balance criterion.

use crate::demand::Demand;
use crate::sim::{Run, Totals, TraceMiss};

/// The break-off criterion's limit on |Delta E_REESS| / E_cycle.
pub const BREAK_OFF_FRACTION: f64 = 0.04;

/// The balance allowance as a fraction of the fuel energy, for a cycle of `phases` phases.
pub fn balance_fraction(phases: usize) -> f64 {
    match phases {
        0..=2 => 0.015,
        3 => 0.01,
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
    /// |Delta E_REESS| / E_cycle.
    pub change_to_cycle: f64,
    pub balance_limit: f64,
    pub balanced: bool,
    pub break_off: bool,
}

impl CsCheck {
    pub fn new(totals: &Totals, cycle_energy_j: f64, phases: usize) -> Self {
        let change = totals.ress_energy_change_wh;
        let fuel_wh = totals.fuel_energy_j / 3600.0;
        let cycle_wh = cycle_energy_j / 3600.0;
        let change_to_fuel = (fuel_wh > 0.0).then(|| change.abs() / fuel_wh);
        let change_to_cycle = change.abs() / cycle_wh.max(f64::MIN_POSITIVE);
        let limit = balance_fraction(phases);
        CsCheck {
            ress_energy_change_wh: change,
            fuel_energy_wh: fuel_wh,
            cycle_energy_wh: cycle_wh,
            change_to_fuel,
            change_to_cycle,
            balance_limit: limit,
            // Without fuel, only a battery that ends where it started is balanced.
            balanced: change_to_fuel.map_or(change == 0.0, |r| r <= limit),
            break_off: change_to_cycle < BREAK_OFF_FRACTION,
        }
    }

    pub fn of_run(run: &Run, demand: &Demand, phases: usize) -> Self {
        Self::new(&run.totals, demand.cycle_energy_j(), phases)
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

/// Bisection steps towards the smallest balanced `s` when no sign change brackets one.
const BOUNDARY_STEPS: usize = 12;

/// Interior points tried when the ends of the range do not bracket a sustaining `s`.
const SCAN_POINTS: usize = 15;

/// Finds `s` in `[s_min, s_max]` for which `run_at(s)` is balanced; `phases` sets the allowance.
pub fn tune_s(
    mut run_at: impl FnMut(f64) -> Result<Run, TraceMiss>,
    s_min: f64,
    s_max: f64,
    phases: usize,
) -> Result<Tuned, TuneError> {
    let limit = balance_fraction(phases);
    let residual = |run: &Run| run.totals.ress_energy_change_wh;
    let allowance = |run: &Run| limit * run.totals.fuel_energy_j / 3600.0;
    let mut evaluations = 0;
    let mut eval = |s: f64| -> Result<(f64, Run), TraceMiss> {
        evaluations += 1;
        let run = run_at(s)?;
        Ok((residual(&run), run))
    };
    let (mut a, (mut fa, run_a)) = (s_min, eval(s_min)?);
    let (mut b, (mut fb, run_b)) = (s_max, eval(s_max)?);
    let (change_at_min_wh, change_at_max_wh) = (fa, fb);
    let mut best = if fa.abs() <= fb.abs() {
        (a, run_a)
    } else {
        (b, run_b)
    };
    if fa.signum() == fb.signum() && fa.abs() > allowance(&best.1) {
        // No sign change at the ends (a policy whose bands the SoC leaves at high s, for one):
        // look for one inside, on a geometric scan of the range.
        let mut bracket = None;
        let mut first_balanced = None;
        let (mut prev_s, mut prev_f) = (a, fa);
        for k in 1..=SCAN_POINTS {
            let s = s_min * (s_max / s_min).powf(k as f64 / (SCAN_POINTS + 1) as f64);
            let (fs, run) = eval(s)?;
            if fs.signum() != prev_f.signum() {
                bracket = Some(((prev_s, prev_f), (s, fs)));
                break;
            }
            if fs.abs() <= allowance(&run) {
                first_balanced = Some((prev_s, s, run));
                break;
            }
            if fs.abs() < residual(&best.1).abs() {
                best = (s, run);
            }
            (prev_s, prev_f) = (s, fs);
        }
        match (bracket, first_balanced) {
            (Some(((lo, flo), (hi, fhi))), _) => {
                (a, fa, b, fb) = (lo, flo, hi, fhi);
            }
            (None, Some((mut lo, mut hi, mut run))) => {
                // Balanced without a sign change: the smallest balanced s, where S_mid itself
                // starts to sustain, by bisection on the criterion.
                for _ in 0..BOUNDARY_STEPS {
                    let mid = 0.5 * (lo + hi);
                    let (fm, run_mid) = eval(mid)?;
                    if fm.abs() <= allowance(&run_mid) {
                        (hi, run) = (mid, run_mid);
                    } else {
                        lo = mid;
                    }
                }
                return Ok(Tuned {
                    s: hi,
                    run,
                    evaluations,
                });
            }
            (None, None) if residual(&best.1).abs() <= allowance(&best.1) => {}
            (None, None) => {
                return Err(TuneError::NotBracketed {
                    s_min,
                    s_max,
                    change_at_min_wh,
                    change_at_max_wh,
                });
            }
        }
    }
    let mut side = 0;
    for _ in 0..60 {
        if residual(&best.1).abs() <= 0.1 * allowance(&best.1) || (b - a) < 1e-9 * (1.0 + b.abs()) {
            break;
        }
        let s = ((a * fb - b * fa) / (fb - fa)).clamp(a.min(b), a.max(b));
        let s = if s == a || s == b { 0.5 * (a + b) } else { s };
        let (fs, run) = eval(s)?;
        if fs.abs() < residual(&best.1).abs() {
            best = (s, run);
        }
        if fs.signum() == fb.signum() {
            b = s;
            fb = fs;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = s;
            fa = fs;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    let (s, run) = best;
    let change = residual(&run);
    if change.abs() > allowance(&run) {
        let share = 100.0 * change.abs() / (run.totals.fuel_energy_j / 3600.0);
        return Err(TuneError::NotBalanced {
            s,
            change_wh: change,
            share,
            limit: 100.0 * limit,
        });
    }
    Ok(Tuned {
        s,
        run,
        evaluations,
    })
}
