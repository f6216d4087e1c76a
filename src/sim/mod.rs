//! The backward simulation loop: a cycle's demand, step by step, through an energy manager into
//! the plant (engine map, EM losses, battery eq. 6-7, driveline, brakes), with a per-step trace
//! and energy totals per phase and per cycle.
//!
//! Energy balance, per step and so over any run:
//! `fuel energy + battery (open-circuit) energy = wheel energy + losses`, the losses being the
//! engine's, the EM's and inverter's, the battery's resistive, the torque converter's slip, the
//! gearbox and final drive's, the friction brakes', the auxiliaries' consumption and their
//! supply's (the alternator in the conventional vehicle, the DC/DC converter in the hybrid).

//!
//! The loop is here; the plant's step in `plant`, the totals in `totals`. The hybrid's
//! energy manager is a seam: [`simulate`] takes any [`EnergyManager`], which owns its state and
//! is handed back at the end; [`simulate_conventional`] runs the vehicle without one.

use crate::demand::Demand;
use crate::ems::engine_state::EngineState;
use crate::ems::{Decision, EnergyManager, Mode, Split};
use crate::powertrain::step::StepDemand;
use crate::vehicle::Vehicle;

mod plant;
mod totals;

pub use totals::{Losses, Totals};

/// The plant a run drives.
enum Plant<'m> {
    /// The conventional vehicle: no EM, the engine always runs (idling at standstill), the
    /// auxiliaries on the alternator.
    Conventional,
    /// The P2 hybrid under an energy manager.
    Hybrid(&'m mut dyn EnergyManager),
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Options {
    /// Count the steps the powertrain cannot meet (delivering what it can) instead of stopping.
    pub allow_misses: bool,
    /// Keep the per-step trace (the totals are always kept).
    pub keep_trace: bool,
}

/// A step the powertrain could not meet.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "trace miss at t = {time_s} s ({speed_kmh:.1} km/h, gear {gear}, shaft {shaft_speed_rpm:.0} rpm): the cycle asks {demand_nm:.1} N m at the shaft, and the powertrain gives {available_nm:.1} N m at most ({what})"
)]
pub struct TraceMiss {
    pub time_s: f64,
    pub speed_kmh: f64,
    pub gear: usize,
    pub shaft_speed_rpm: f64,
    pub demand_nm: f64,
    pub available_nm: f64,
    pub what: String,
}

/// One step of the trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    pub time_s: f64,
    pub speed_m_s: f64,
    pub phase: usize,
    pub gear: usize,
    pub mode: Mode,
    pub engine_speed_rad_s: f64,
    pub engine_torque_nm: f64,
    pub em_speed_rad_s: f64,
    pub em_torque_nm: f64,
    /// Friction brake torque at the wheels (negative).
    pub brake_torque_nm: f64,
    pub fuel_rate_g_s: f64,
    pub battery_current_a: f64,
    pub battery_voltage_v: f64,
    /// SoC at the end of the step.
    pub soc: f64,
    pub s: f64,
}

/// The outcome of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub records: Vec<StepRecord>,
    /// Totals per phase of the cycle, in the cycle's phase order.
    pub phases: Vec<Totals>,
    pub totals: Totals,
    /// The SoC at the start and at the end (the conventional vehicle, which has no battery,
    /// carries the start's through).
    pub soc_start: f64,
    pub soc_end: f64,
    /// The least and the greatest equivalence factor the steps ran at (the ECMS's; `None` for
    /// a manager without one, the conventional vehicle and an empty cycle), kept whether or not
    /// the trace is.
    pub s_range: Option<(f64, f64)>,
}

/// Runs `demand` (one cycle) through the hybrid from `soc` under `manager`, and hands the
/// manager back with its state at the end (the ECMS its hysteresis level and SoC-error
/// integral), so that a run can go on where another ended.
pub fn simulate<M: EnergyManager>(
    vehicle: &Vehicle,
    demand: &Demand,
    phases: usize,
    manager: M,
    soc: f64,
    options: Options,
) -> Result<(Run, M), TraceMiss> {
    simulate_observed(vehicle, demand, phases, manager, soc, options, |_| {})
}

/// As [`simulate`], handing each step's record to `observe` as it is made, whether or not the
/// trace is kept: what a caller takes from every step (a peak) without keeping the trace.
pub fn simulate_observed<M: EnergyManager>(
    vehicle: &Vehicle,
    demand: &Demand,
    phases: usize,
    mut manager: M,
    soc: f64,
    options: Options,
    observe: impl FnMut(&StepRecord),
) -> Result<(Run, M), TraceMiss> {
    let plant = Plant::Hybrid(&mut manager);
    let run = step_through(vehicle, demand, phases, plant, soc, options, observe)?;
    Ok((run, manager))
}

/// Runs `demand` (one cycle) through the conventional vehicle: no EM, the engine always runs
/// (idling at standstill), the auxiliaries on the alternator; `soc` is carried through.
pub fn simulate_conventional(
    vehicle: &Vehicle,
    demand: &Demand,
    phases: usize,
    soc: f64,
    options: Options,
) -> Result<Run, TraceMiss> {
    step_through(
        vehicle,
        demand,
        phases,
        Plant::Conventional,
        soc,
        options,
        |_| {},
    )
}

/// Runs `demand` (one cycle) through `plant`, starting at `soc`: the loop.
fn step_through(
    vehicle: &Vehicle,
    demand: &Demand,
    phases: usize,
    mut plant: Plant<'_>,
    soc: f64,
    options: Options,
    mut observe: impl FnMut(&StepRecord),
) -> Result<Run, TraceMiss> {
    let soc_start = soc;
    let mut phase_totals = vec![Totals::default(); phases.max(1)];
    let mut records = Vec::with_capacity(if options.keep_trace {
        demand.steps.len()
    } else {
        0
    });
    let mut soc = soc;
    let mut s_range: Option<(f64, f64)> = None;
    let engine = &vehicle.engine;
    let mut engine_state = EngineState::default();
    for (index, step) in demand.steps.iter().enumerate() {
        let (mut outcome, split, s) = match &mut plant {
            Plant::Conventional => {
                let outcome = plant::ice_only_step(vehicle, step, options)?;
                (
                    outcome,
                    Split {
                        engine_on: true,
                        ..Split::OFF
                    },
                    None,
                )
            }
            Plant::Hybrid(manager) => {
                manager.engine_before(engine_state);
                managed_step(vehicle, &mut **manager, index, step, soc, options)?
            }
        };
        let (after, start) = engine_state.after(&split, step.begin_s());
        engine_state = after;
        if start {
            let start_fuel_g = engine.starts.start_fuel_g;
            outcome.totals.add_start(start_fuel_g, &engine.fuel);
            if start_fuel_g > 0.0 {
                outcome.record.fuel_rate_g_s += start_fuel_g / step.duration_s;
            }
        }
        if let Some(s) = s {
            s_range = Some(s_range.map_or((s, s), |(lo, hi)| (lo.min(s), hi.max(s))));
        }
        phase_totals[step.phase.min(phases.max(1) - 1)] += outcome.totals;
        soc = outcome.soc_end;
        let record = StepRecord {
            s: s.unwrap_or(f64::NAN),
            soc,
            ..outcome.record
        };
        observe(&record);
        if options.keep_trace {
            records.push(record);
        }
    }
    let totals = Totals::sum(&phase_totals);
    Ok(Run {
        records,
        phases: phase_totals,
        totals,
        soc_start,
        soc_end: soc,
        s_range,
    })
}

/// The hybrid's step under `manager`, the split it ran and the `s` the manager reported. A miss is counted as in the
/// conventional vehicle: the step delivers what it can, and where it can deliver nothing the
/// driveline is opened.
fn managed_step(
    vehicle: &Vehicle,
    manager: &mut dyn EnergyManager,
    index: usize,
    step: &StepDemand,
    soc: f64,
    options: Options,
) -> Result<(plant::StepOutcome, Split, Option<f64>), TraceMiss> {
    let (split, plant_step, missed, s) = match manager.decide(index, step, soc) {
        Ok(d) => (d.split, *step, false, d.s),
        Err(short) if options.allow_misses => match best_effort(manager, index, step, soc) {
            Some(d) => (d.split, *step, true, d.s),
            None => (Split::OFF, plant::decoupled(step), true, short.s),
        },
        Err(short) => {
            // Within the torque limits, the battery is what no split satisfies.
            let what = if step.shaft_torque_nm <= short.available_nm {
                "engine full load plus EM envelope; but no split of the demand between them \
                 keeps within the battery's current, power and SoC limits"
            } else {
                "engine full load plus EM envelope within the battery's limits"
            };
            return Err(plant::miss(step, short.available_nm, what));
        }
    };
    let mut outcome = plant::hybrid_step(vehicle, &plant_step, soc, split)?;
    outcome.totals.trace_misses = usize::from(missed);
    Ok((outcome, split, s))
}

/// With misses allowed: the decision for the largest fraction of the demand the manager can
/// meet (bisection).
fn best_effort(
    manager: &mut dyn EnergyManager,
    index: usize,
    step: &StepDemand,
    soc: f64,
) -> Option<Decision> {
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut found = None;
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        match manager.decide(index, &step.with_torque_scaled(mid), soc) {
            Ok(decision) => {
                found = Some(decision);
                lo = mid;
            }
            Err(_) => hi = mid,
        }
    }
    found
}
