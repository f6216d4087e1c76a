//! The one charge-sustaining procedure: a manager's tuning number (the ECMS's sustaining
//! equivalence factor) searched by [`tune_s`] until a run balances; a manager without one (a
//! rule-based strategy, a replay of the DP's policy) runs through it unchanged, once.

use super::charge_sustaining::{TuneError, Tuned, balance_fraction, tune_s};
use crate::control::adaptive::Adaptive;
use crate::control::equivalence::SPolicy;
use crate::control::settings::EcmsSettings;
use crate::cycle::Cycle;
use crate::demand::Demand;
use crate::ems::EnergyManager;
use crate::ems::ecms::{Ecms, EcmsManager};
use crate::sim::{Options, Run, TraceMiss, simulate};
use crate::vehicle::Vehicle;

/// An energy manager as the charge-sustaining procedure takes it.
pub trait Sustaining: EnergyManager + Clone {
    /// The range its tuning number is searched in; `None` for a manager that runs as it is.
    fn tuning_range(&self) -> Option<(f64, f64)>;
    /// A copy for a run with the tuning number at `x`, in the state this one is in.
    fn tuned(&self, x: f64) -> Self;
}

impl Sustaining for EcmsManager<'_> {
    fn tuning_range(&self) -> Option<(f64, f64)> {
        let settings = self.ecms.settings;
        Some((settings.s_search_min, settings.s_search_max))
    }

    fn tuned(&self, s: f64) -> Self {
        self.next_cycle(self.policy.with_sustaining_s(s))
    }
}

/// A manager tuned for charge sustaining, and its run.
#[derive(Debug, Clone)]
pub struct Sustained<M> {
    /// The manager as it started the run.
    pub manager: M,
    /// Its tuning number (`None` for a manager without one).
    pub tuned: Option<f64>,
    pub run: Run,
    pub evaluations: usize,
}

/// Tunes `start` for charge sustaining within a balance allowance of `limit` of the fuel energy
/// ([`super::charge_sustaining::balance_fraction`]), each run by `run` (one cycle, or the test's
/// cycles whose last must balance); a manager without a tuning number is run once as it is.
pub fn sustain<M: Sustaining>(
    start: &M,
    limit: f64,
    mut run: impl FnMut(M) -> Result<Run, TraceMiss>,
) -> Result<Sustained<M>, TuneError> {
    let Some((min, max)) = start.tuning_range() else {
        return Ok(Sustained {
            manager: start.clone(),
            tuned: None,
            run: run(start.clone())?,
            evaluations: 1,
        });
    };
    let Tuned {
        s,
        run,
        evaluations,
    } = tune_s(|x| run(start.tuned(x)), min, max, limit)?;
    Ok(Sustained {
        manager: start.tuned(s),
        tuned: Some(s),
        run,
        evaluations,
    })
}

/// The policy of a charge-sustaining run from `soc` at sustaining factor `s`: the adaptive
/// policy around that SoC when the vehicle gives adaptive gains, else the constant `s` (which
/// may find no balance where the ECMS's choices jump, as on a steady cycle).
pub fn sustaining_policy(settings: &EcmsSettings, soc: f64, s: f64) -> SPolicy {
    match settings.adaptive_gains {
        Some(gains) => SPolicy::Adaptive(Adaptive {
            s0: s,
            gains,
            soc_ref: soc,
            deplete_s: None,
        }),
        None => SPolicy::Constant(s),
    }
}

/// The charge-sustaining run of `vehicle` over `demand` (one `cycle`) from `soc`: the ECMS under
/// the [`sustaining_policy`], its factor tuned by the charge-sustaining procedure within the
/// vehicle's search range ([`charge_sustaining_run_with`]).
pub fn charge_sustaining_run(
    vehicle: &Vehicle,
    cycle: &Cycle,
    demand: &Demand,
    soc: f64,
    keep_trace: bool,
) -> Result<Tuned, TuneError> {
    let settings = &vehicle.drive.ecms;
    let policy = sustaining_policy(settings, soc, settings.policy.sustaining_s());
    let start = EcmsManager::new(Ecms::of(vehicle), policy, soc);
    let sustained = charge_sustaining_run_with(vehicle, cycle, demand, soc, start, keep_trace)?;
    Ok(Tuned {
        s: sustained.manager.policy.sustaining_s(),
        run: sustained.run,
        evaluations: sustained.evaluations,
    })
}

/// The charge-sustaining run of `vehicle` over `demand` (one `cycle`) from `soc` driven by
/// `start`, tuned by [`sustain`]; the run kept with its trace when `keep_trace` (the tuning's
/// passes keep theirs then, and the tuner's best pass is the run: the tuned manager's).
pub fn charge_sustaining_run_with<M: Sustaining>(
    vehicle: &Vehicle,
    cycle: &Cycle,
    demand: &Demand,
    soc: f64,
    start: M,
    keep_trace: bool,
) -> Result<Sustained<M>, TuneError> {
    let options = Options {
        allow_misses: false,
        keep_trace,
    };
    let run = |manager: M| {
        simulate(vehicle, demand, cycle.phases.len(), manager, soc, options).map(|(run, _)| run)
    };
    sustain(&start, balance_fraction(cycle), run)
}
