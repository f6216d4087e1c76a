//! The charge-depleting + charge-sustaining test of an OVC hybrid (GTR 15 Annex 8; paper
//! section 2 and 5.1.2), and its results by the regulation's formulas.
//!
//! Consecutive cycles from the fully charged battery with the SoC-hysteresis ECMS until the SoC
//! reaches the S_mid band, then one charge-sustaining confirmation cycle (see
//! [`run_cd_cs_test`]). The confirmation cycle's break-off and balance criteria are reported
//! with the results.
//!
//! The confirmation cycle must be a charge-sustaining run: GTR 15 Annex 8 ends the
//! charge-depleting test at the cycle in which the break-off criterion is first met, and takes
//! FC_CS from the charge-sustaining operation that follows, balanced by its own criterion; the
//! paper (5.1.2) depletes to the 25 % minimum and then sustains there. The hysteresis policy of
//! Figure 8 does not guarantee that: with S_mid just above the sustaining factor the SoC climbs
//! past soc_max_2 and S_low returns, with it just below the SoC sinks; on some packs no S_mid
//! balances, and where one does, the cycle mixes depletion and sustaining, so FC_CS would jump
//! between neighbouring capacities. With `[ecms.adaptive]` gains, the transition and
//! confirmation cycles therefore run S_low until the SoC falls below soc_max_1 and from then on,
//! for good, the adaptive ECMS around soc_max_1 starting from S_mid
//! ([`crate::control::adaptive`]): the vehicle's charge-sustaining operation, held at the paper's
//! 25 % level. S_mid is tuned on the confirmation cycle's balance; the SoC feedback
//! makes that balance a smooth function of S_mid, so FC_CS is the fuel of a charge-sustaining
//! run of that pack from that SoC (tests/integration/cd_cs_ground.rs checks it against a
//! standalone one within 1.5 %). Without the gains the spec's policy runs throughout.

use serde::Serialize;

use super::charge_sustaining::{CsCheck, balance_fraction};
use super::depleting::{Depleting, DepletionEnd};
use super::ovc::{charge_depleting_range_km, equivalent_all_electric_range_km, weighted_value};
use super::sustain::sustain;
use super::tuned_pair::{Pair, run_key};
use super::utility_factor::UtilityFactor;
use crate::cycle::Cycle;
use crate::demand::Demand;
use crate::ems::ecms::{Ecms, EcmsManager};
use crate::sim::{Options, Run, StepRecord, TraceMiss, simulate_observed};
use crate::vehicle::Vehicle;

/// The most cycles a test may take before it is called infeasible.
pub const MAX_CYCLES: usize = 40;

/// One phase of the test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseResult {
    /// 1-based cycle number.
    pub cycle: usize,
    pub phase: String,
    pub distance_km: f64,
    pub fuel_l_100km: f64,
    pub co2_g_km: f64,
    /// Delta E_REESS, Wh (negative when the battery gave energy).
    pub electric_energy_wh: f64,
    /// UF_j of eq. 2 for the phases up to the transition cycle; 0 after it.
    pub utility_factor: f64,
}

/// The test's results (REFERENCE.md, paper eq. 1-3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OvcResults {
    pub transition_cycle: usize,
    pub cycles_driven: usize,
    /// The sustaining factor the transition and confirmation cycles ran at (the ECMS's S_mid);
    /// `None` for a manager without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub s_mid: Option<f64>,
    pub s_tuner_evaluations: usize,
    pub co2_cs_g_km: f64,
    pub fc_cs_l_100km: f64,
    pub co2_weighted_g_km: f64,
    pub fc_weighted_l_100km: f64,
    /// Actual charge-depleting range, eq. 3.
    pub r_cda_km: f64,
    /// Charge-depleting cycle range: cycles 1..n.
    pub r_cdc_km: f64,
    pub eaer_km: f64,
    /// phi(R_CDA).
    pub utility_factor_r_cda: f64,
    /// Sum of UF_j up to the transition cycle.
    pub utility_factor_sum: f64,
    /// Largest EM current at the pack's nominal voltage by eq. 7.
    pub peak_em_current_a: f64,
    pub electric_energy_cd_wh: f64,
    pub confirmation: CsCheck,
}

/// The whole test.
#[derive(Debug, Clone, PartialEq)]
pub struct CdCsTest {
    /// Cycles 1..=n+1 with their traces.
    pub cycles: Vec<Run>,
    /// The phases of every cycle, with their UF_j under the test's curve.
    pub phases: Vec<PhaseResult>,
    /// The results under the test's curve.
    pub results: OvcResults,
}

impl CdCsTest {
    /// The results and phases under another utility-factor curve: the runs are the same, and the
    /// curve enters only eq. 1 and 2 (and phi(R_CDA)).
    pub fn under(&self, uf: &UtilityFactor) -> (OvcResults, Vec<PhaseResult>) {
        let n = self.results.transition_cycle;
        let cd: Vec<&PhaseResult> = self.phases.iter().filter(|p| p.cycle <= n).collect();
        let column = |f: fn(&PhaseResult) -> f64| cd.iter().map(|p| f(p)).collect::<Vec<_>>();
        let r = &self.results;
        let w = weigh(
            uf,
            &column(|p| p.distance_km),
            &column(|p| p.co2_g_km),
            &column(|p| p.fuel_l_100km),
            (r.co2_cs_g_km, r.fc_cs_l_100km),
            r.r_cda_km,
        );
        let mut phases = self.phases.clone();
        for (p, u) in phases
            .iter_mut()
            .zip(w.phase_factors.iter().chain(std::iter::repeat(&0.0)))
        {
            p.utility_factor = *u;
        }
        let results = OvcResults {
            co2_weighted_g_km: w.co2_g_km,
            fc_weighted_l_100km: w.fc_l_100km,
            utility_factor_r_cda: w.at_r_cda,
            utility_factor_sum: w.phase_factors.iter().sum(),
            ..r.clone()
        };
        (results, phases)
    }
}

/// Eq. 2 and eq. 1 under one curve.
struct Weighted {
    /// UF_j of the charge-depleting phases (cycles 1..n).
    phase_factors: Vec<f64>,
    co2_g_km: f64,
    fc_l_100km: f64,
    /// phi(R_CDA).
    at_r_cda: f64,
}

fn weigh(
    uf: &UtilityFactor,
    cd_phase_km: &[f64],
    cd_phase_co2_g_km: &[f64],
    cd_phase_fc_l_100km: &[f64],
    (co2_cs_g_km, fc_cs_l_100km): (f64, f64),
    r_cda_km: f64,
) -> Weighted {
    let phase_factors = uf.phase_factors(cd_phase_km);
    Weighted {
        co2_g_km: weighted_value(&phase_factors, cd_phase_co2_g_km, co2_cs_g_km),
        fc_l_100km: weighted_value(&phase_factors, cd_phase_fc_l_100km, fc_cs_l_100km),
        at_r_cda: uf.value(r_cda_km),
        phase_factors,
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CdCsError {
    #[error(transparent)]
    Miss(#[from] TraceMiss),
    #[error(
        "the charge-depleting test did not reach the S_mid band in {MAX_CYCLES} cycles: the SoC stays above soc_max_1 (for the ECMS; for another manager, depletion did not end)"
    )]
    NeverSustains,
    #[error("no S_mid sustains charge in the confirmation cycle: {0}")]
    Tune(String),
}

/// Runs the test on `vehicle` over consecutive `cycle`s with the demand for its mass, driven by
/// the vehicle's ECMS under its spec's policy from the spec's initial SoC, and weighs it under
/// the curve `uf` ([`run_cd_cs_test_with`]).
///
/// Charge-depleting cycles at S_low are driven until the SoC reaches the S_mid band
/// (soc_max_1, the paper's 25 %); the cycle in which it does is the transition cycle n, and one
/// charge-sustaining confirmation cycle n+1 follows (paper 5.1.2). S_mid, which acts in both,
/// is tuned so that the confirmation cycle ends at its starting battery energy (the balance
/// criterion).
pub fn run_cd_cs_test(
    vehicle: &Vehicle,
    cycle: &Cycle,
    demand: &Demand,
    uf: &UtilityFactor,
    keep_trace: bool,
) -> Result<CdCsTest, CdCsError> {
    let drive = &vehicle.drive;
    let start = EcmsManager::new(Ecms::of(vehicle), drive.ecms.policy, drive.soc_initial);
    run_cd_cs_test_with(vehicle, cycle, demand, uf, start, keep_trace)
}

/// The test driven by any manager the test takes, `start`, from the spec's initial SoC.
///
/// Cycles are driven until the manager says depletion has ended ([`Depleting::depletion_end`]);
/// the transition cycle n and the confirmation cycle n+1 are then driven from where the
/// charge-depleting cycles 1..n-1 left the battery, by the manager for sustaining
/// ([`Depleting::into_sustaining`]), tuned by the charge-sustaining procedure
/// ([`super::sustain::sustain`]) on the confirmation cycle's balance; a manager without a tuning
/// number drives them once, as it is.
///
/// With `keep_trace` the cycles 1..=n+1 keep their per-step traces (for a report); without, only
/// their totals, and the tuner's passes never keep one; either way memory does not grow with
/// the number of passes.
pub fn run_cd_cs_test_with<M: Depleting>(
    vehicle: &Vehicle,
    cycle: &Cycle,
    demand: &Demand,
    uf: &UtilityFactor,
    start: M,
    keep_trace: bool,
) -> Result<CdCsTest, CdCsError> {
    let phases = cycle.phases.len();
    let cycle_energy_j = demand.cycle_energy_j();
    let options = Options {
        allow_misses: false,
        keep_trace,
    };
    // A run and its largest EM current (eq. 7), taken from each step's record as it is made, so
    // that no trace is kept where the report does not write one.
    let drive = |manager: M, soc: f64| -> Result<(Run, M, f64), TraceMiss> {
        let mut peak_a = 0.0;
        let observe = |rec: &StepRecord| peak_a = f64::max(peak_a, em_current_a(vehicle, rec));
        let (run, after) =
            simulate_observed(vehicle, demand, phases, manager, soc, options, observe)?;
        Ok((run, after, peak_a))
    };
    // Each kept cycle's largest EM current.
    let mut peaks_a = Vec::new();
    // Where each cycle starts: the SoC, and the manager with its state.
    let mut starts = vec![(vehicle.drive.soc_initial, start)];
    let mut cycles = Vec::new();
    loop {
        if cycles.len() >= MAX_CYCLES {
            return Err(CdCsError::NeverSustains);
        }
        let (soc, manager) = starts.last().cloned().expect("a cycle's start");
        let (run, after, peak_a) = drive(manager.next_test_cycle(), soc)?;
        match after.depletion_end(&run, cycle_energy_j) {
            None => {
                starts.push((run.soc_end, after));
                peaks_a.push(peak_a);
                cycles.push(run);
            }
            Some(DepletionEnd::ThisCycle) => break,
            Some(DepletionEnd::PreviousCycle) => {
                // The cycle before sustained no more than it: it is the transition, driven again
                // below (the first cycle stays the transition when it sustains already).
                if cycles.pop().is_some() {
                    starts.pop();
                    peaks_a.pop();
                }
                break;
            }
        }
    }
    // The transition cycle starts where the depleting ones ended, under the sustaining manager.
    let (transition_soc, depleted) = starts.pop().expect("a cycle's start");
    let sustaining = depleted.into_sustaining();
    // Transition and confirmation cycles, both driven by the same manager, with their peaks.
    let pair = |manager: M| -> Result<Pair, TraceMiss> {
        let (transition, after, transition_peak_a) = drive(manager, transition_soc)?;
        let soc = transition.soc_end;
        let (confirmation, _, confirmation_peak_a) = drive(after.next_test_cycle(), soc)?;
        Ok(Pair {
            transition,
            confirmation,
            peaks_a: [transition_peak_a, confirmation_peak_a],
        })
    };
    // Tuned on the confirmation cycle's balance (the one charge-sustaining procedure). Without
    // traces, each pass's transition cycle (its totals) and peaks are kept aside, so that the
    // tuned pass, the tuned manager's pair, is not driven again; with traces the pair is driven
    // again, so that memory does not grow with the passes.
    let mut passes = Vec::new();
    let tuned = sustain(&sustaining, balance_fraction(cycle), |m| {
        pair(m).map(|p| {
            let kept = (!keep_trace).then_some((p.transition, p.peaks_a));
            passes.push((run_key(&p.confirmation), kept));
            p.confirmation
        })
    })
    .map_err(|e| match e {
        super::charge_sustaining::TuneError::Miss(m) => CdCsError::Miss(m),
        other => CdCsError::Tune(other.to_string()),
    })?;
    let (s_mid, evaluations) = (tuned.tuned, tuned.evaluations);
    let key = run_key(&tuned.run);
    let mut same = passes.into_iter().filter(|(k, ..)| *k == key);
    let tuned_pair = match (same.next(), same.next()) {
        (Some((_, Some((transition, peaks_a)))), None) => Pair {
            transition,
            confirmation: tuned.run,
            peaks_a,
        },
        // with traces, or two passes alike in every total (they cannot be told apart): the
        // tuned manager drives again
        _ => pair(tuned.manager)?,
    };
    cycles.push(tuned_pair.transition);
    cycles.push(tuned_pair.confirmation);
    peaks_a.extend(tuned_pair.peaks_a);
    let peak_em_current_a = peaks_a.iter().copied().fold(0.0, f64::max);
    let (results, phase_results) = evaluate(
        vehicle,
        cycle,
        demand,
        &cycles,
        (s_mid, evaluations, peak_em_current_a),
        uf,
    );
    Ok(CdCsTest {
        cycles,
        phases: phase_results,
        results,
    })
}

/// The EM current of one step at the pack's nominal voltage, by eq. 7.
fn em_current_a(vehicle: &Vehicle, rec: &StepRecord) -> f64 {
    let p = vehicle
        .drive
        .motor
        .electric_power_w(rec.em_speed_rad_s, rec.em_torque_nm);
    vehicle.drive.battery.current_at_nominal_voltage_a(p)
}

/// The regulation's results from the cycles 1..=n+1 of a test, tuned to `(S_mid, tuner
/// evaluations)`, with the test's peak EM current.
fn evaluate(
    vehicle: &Vehicle,
    cycle: &Cycle,
    demand: &Demand,
    cycles: &[Run],
    (s_mid, evaluations, peak_em_current_a): (Option<f64>, usize, f64),
    uf: &UtilityFactor,
) -> (OvcResults, Vec<PhaseResult>) {
    let fuel = &vehicle.engine.fuel;
    let km = |m: f64| m / 1000.0;
    let co2 = |t: &crate::sim::Totals| {
        if t.distance_m > 0.0 {
            fuel.co2_g_per_km(t.fuel_g, km(t.distance_m))
        } else {
            0.0
        }
    };
    let fc = |t: &crate::sim::Totals| {
        if t.distance_m > 0.0 {
            fuel.l_per_100km(t.fuel_g, km(t.distance_m))
        } else {
            0.0
        }
    };
    let confirmation = cycles.last().expect("a test has cycles");
    let n = cycles.len() - 1;
    let cd = &cycles[..n];
    let co2_cs = co2(&confirmation.totals);
    let fc_cs = fc(&confirmation.totals);
    // eq. 2 over the phases of cycles 1..n
    let cd_phase_km: Vec<f64> = cd
        .iter()
        .flat_map(|r| r.phases.iter().map(|t| km(t.distance_m)))
        .collect();
    let cd_phase_co2: Vec<f64> = cd.iter().flat_map(|r| r.phases.iter().map(co2)).collect();
    let cd_phase_fc: Vec<f64> = cd.iter().flat_map(|r| r.phases.iter().map(fc)).collect();
    // eq. 3
    let d_before: Vec<f64> = cd[..n - 1]
        .iter()
        .map(|r| km(r.totals.distance_m))
        .collect();
    let transition = &cd[n - 1];
    // With no full charge-depleting cycle before the transition (n = 1) the average of eq. 3 is
    // over no cycle: it is taken as zero, the all-electric ideal.
    let co2_avg_before = if n > 1 {
        cd[..n - 1].iter().map(|r| co2(&r.totals)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    // Eq. 3's fraction of the transition cycle needs M_CS above the CD average; where the CD
    // cycles burnt as much as the CS cycle, no part of the transition cycle is electric.
    let r_cda = if co2_cs > co2_avg_before {
        charge_depleting_range_km(
            &d_before,
            co2_cs,
            co2(&transition.totals),
            co2_avg_before,
            km(transition.totals.distance_m),
        )
    } else {
        d_before.iter().sum()
    };
    let cd_totals = crate::sim::Totals::sum(cd.iter().map(|r| &r.totals));
    let r_cdc = km(cd_totals.distance_m);
    let w = weigh(
        uf,
        &cd_phase_km,
        &cd_phase_co2,
        &cd_phase_fc,
        (co2_cs, fc_cs),
        r_cda,
    );
    let ufs = &w.phase_factors;
    let mut phases = Vec::new();
    let mut k = 0;
    for (c, run) in cycles.iter().enumerate() {
        for (p, t) in cycle.phases.iter().zip(&run.phases) {
            phases.push(PhaseResult {
                cycle: c + 1,
                phase: p.name.clone(),
                distance_km: km(t.distance_m),
                fuel_l_100km: fc(t),
                co2_g_km: co2(t),
                electric_energy_wh: t.ress_energy_change_wh,
                utility_factor: if c < n { ufs[k] } else { 0.0 },
            });
            k += 1;
        }
    }
    let results = OvcResults {
        transition_cycle: n,
        cycles_driven: cycles.len(),
        s_mid,
        s_tuner_evaluations: evaluations,
        co2_cs_g_km: co2_cs,
        fc_cs_l_100km: fc_cs,
        co2_weighted_g_km: w.co2_g_km,
        fc_weighted_l_100km: w.fc_l_100km,
        r_cda_km: r_cda,
        r_cdc_km: r_cdc,
        eaer_km: equivalent_all_electric_range_km(co2_cs, co2(&cd_totals), r_cdc),
        utility_factor_r_cda: w.at_r_cda,
        utility_factor_sum: ufs.iter().sum(),
        peak_em_current_a,
        electric_energy_cd_wh: cd_totals.ress_energy_change_wh,
        confirmation: CsCheck::new(
            &confirmation.totals,
            demand.cycle_energy_j(),
            balance_fraction(cycle),
        ),
    };
    (results, phases)
}
