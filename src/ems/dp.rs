//! Dynamic programming over the SoC: the least fuel a charge-sustaining run of a cycle can
//! burn, the reference that rates every causal strategy (the ECMS of eq. 8-10).
//!
//! The plant, the gears and the converter states are the ECMS's (they are in the
//! [`Demand`]); the DP chooses only the torque split of each step, among the ECMS's own
//! candidates ([`candidates`]: the EM torque grid of `ecms.torque_grid_points` across the
//! envelope with the engine giving the rest, the EM alone with K0 open, regeneration from the
//! strongest to none, idle charging at the SoC floor), under the same limits (engine full
//! load, EM envelope, battery eq. 7 and its V^2 / 4R, C-rates, SoC window of eq. 10).
//!
//! - State: the SoC on a uniform grid of `soc_points` over a band of the battery's window
//!   about the start SoC, `band_wh` of energy either side (clamped to `[soc_min, soc_max]`).
//!   The cost-to-go between grid points is interpolated linearly. Why a band: a charge-
//!   sustaining run swings its SoC by a few hundred Wh, so on a plug-in's 20 kWh window a grid
//!   over the whole window would need thousands of points before a step's SoC change (a few Wh)
//!   is resolved, while the band gives the same resolution with a tenth of them. The band is
//!   no assumption: where the optimal trajectory comes within two grid spacings of an edge of
//!   the band that is not the window's, the band is doubled and the DP solved again, so the
//!   policy returned is one the band does not constrain. Two passes: a quarter of the points
//!   on that band finds the SoC range the trajectory spans; all the points then go on that
//!   range with a margin (a quarter of the swing and four coarse spacings either side), again
//!   widened wherever the trajectory reaches an edge.
//! - Tubes: each pass but the first covers, at each step, only the grid points within four
//!   spacings of the trajectory of a pass on a quarter of its points ([`tube`]): a rough pass
//!   (a sixteenth of the points) guides the coarse one on the same band, and on the fine band
//!   the coarse trajectory guides a medium pass (a quarter of the points), which guides the
//!   fine one: the grid refined only where the optimum goes. A tube is doubled where the
//!   trajectory comes within a quarter of its half-width of a tube edge that is not the
//!   band's, or where it finds no policy. That check sees only the trajectory: beyond a
//!   window the cost-to-go is extrapolated from its end cell, and where a node's best
//!   candidate lands there, the error can reach the trajectory's choices while the trajectory
//!   keeps clear of the edges. So the tubes are an approximation of the band's DP, like the
//!   grid itself: on the WLTC the fine policy is the whole band's to the bit for the shipped
//!   MHEV and PHEV in P2 and P3 (a unit test holds it there), and its fuel differs by
//!   -0.0007 % to +0.025 % in P0 and P4 (6 of 16 vehicle and layout runs); a review's stress
//!   test (other start SoCs, US06, UDDS, 51 to 401 points, engine starts) found 23 of 180
//!   solves changed, by up to 0.022 %: below the grid's own error (201 points are within
//!   0.08 % of 801). Measured on the MHEV's WLTC: 8.7 million candidate evaluations for both
//!   solves of `simulate --ems dp`, against 61 million on the whole bands. Another target from
//!   the same start ([`Dp::solve_near`], the ECMS's end SoC) needs no coarse pass: the fine
//!   grid goes on the first solve's band, in a tube of sixteen fine spacings about its
//!   trajectory, both widened by the same rules.
//! - Stage cost: the fuel of the step. The battery current of eq. 7 depends on the SoC through
//!   the open-circuit voltage of eq. 6: it is computed exactly at every grid point (the fuel
//!   and terminal power of each candidate are tabled once per step, the square root of eq. 7
//!   per grid point), so the SoC each candidate leads to is exact; only the cost-to-go there is
//!   interpolated.
//! - Terminal condition: the run must end at or above a target SoC (the start SoC for a
//!   charge-sustaining run). It is imposed by a one-sided linear terminal penalty,
//!   `lambda max(0, target - SoC_N)`, with `lambda` far above the fuel a unit of SoC can be
//!   worth (the pack's energy as fuel at 5 % efficiency): an exact penalty, so the optimum meets
//!   the target wherever it can. Why this method: the cost-to-go stays finite over the whole
//!   grid, so no interpolation ever mixes a finite value with an infinite one (the artefact
//!   Sundström's boundary-line method exists to cure, here without its extra pass); and the
//!   penalty is evaluated exactly, not interpolated, on the last step. Only SoCs from which no
//!   candidate is allowed at all (at the window's edges) have an infinite cost-to-go; the
//!   band's own edges are no limit (the cost-to-go is extrapolated beyond them), so they never
//!   breed infinite values either.
//! - Forward pass: from the start SoC, each step takes the candidate of least fuel plus
//!   interpolated cost-to-go at the SoC it actually reaches (ties: the first candidate), so the
//!   policy follows the plant's SoC rather than the grid's. The splits found are what
//!   a `ReplayManager` runs through the plant; the replay meets the same SoCs,
//!   and its fuel is the fuel reported. [`Solution::predicted_fuel_g`] is the backward pass's
//!   own estimate, which differs by the interpolation.
//!
//! Deterministic: each grid point's cost-to-go is computed on its own (in parallel over the
//! grid with rayon), so the result is the same whatever the thread count. The candidate
//! tables are built once per demand ([`Dp`]) for every solve on it.

pub mod candidates;
mod columns;
mod cost_to_go;
mod engine_states;
mod grid;
mod pass;
mod problem;
mod stage;
mod tube;

#[cfg(test)]
mod tests;

use self::candidates::{
    StepCandidates, held_step_candidates, running_step_candidates, step_candidates,
};
use self::columns::Columns;
use self::engine_states::EngineStates;
use self::problem::Problem;
use super::Split;
use crate::demand::Demand;
use crate::powertrain::step::StepDemand;
use crate::vehicle::Vehicle;
use rayon::prelude::*;

/// The efficiency at which the terminal penalty prices a unit of SoC: far below any the
/// powertrain reaches, so the penalty is exact (see the module docs).
const PENALTY_EFFICIENCY: f64 = 0.05;

/// The default half-width of the first pass's SoC band, Wh: twice the swing of the shipped
/// vehicles' optimal WLTC runs (PHEV 440 Wh below its start, MHEV 260 Wh, measured), and doubled
/// where a run needs more.
pub const DEFAULT_BAND_WH: f64 = 1000.0;

/// The fine pass's tube half-width, in the coarse pass's spacings.
const TUBE_COARSE_SPACINGS: f64 = 4.0;

/// The tube half-width of a solve near another solution, in that solution's spacings: the
/// start is the same, so the optimum moves little with the target.
const TUBE_NEAR_SPACINGS: f64 = 16.0;

/// How far inside its tube the fine optimum must stay, as a share of the tube's half-width.
const TUBE_MARGIN: f64 = 0.25;

/// The fewest SoC grid points (the window's ends and one between).
pub const MIN_SOC_POINTS: usize = 3;

/// What the backward pass keeps per node (a step at a SoC grid point): its cost-to-go.
pub const BYTES_PER_NODE: usize = std::mem::size_of::<f64>();

/// The largest cost-to-go table the DP may build, bytes: 256 MiB, 33.5 million nodes (the
/// WLTC's 1800 steps on 4001 points are 7.2 million). A run takes about 1.5 times the table in
/// memory and 0.7 to 2.3 us per node over both passes (measured on two cores, idle and busy:
/// 160 000 steps on 401 points, 64 million nodes, ran 149 s at 0.76 GB), so the limit also
/// bounds a run to about a minute.
pub const MAX_TABLE_BYTES: usize = 256 << 20;

/// The bytes of the cost-to-go table of `steps` steps on `soc_points` points (the fine pass;
/// the coarse pass's quarter of the points comes first and is freed before it).
pub fn table_bytes(steps: usize, soc_points: usize) -> f64 {
    steps as f64 * soc_points as f64 * BYTES_PER_NODE as f64
}

/// How the DP is set up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DpSettings {
    /// SoC grid points over the band, ends included.
    pub soc_points: usize,
    /// The band's half-width as battery energy at nominal voltage, Wh (see the module docs).
    pub band_wh: f64,
    /// The least SoC the run may end at (the start SoC for charge sustaining).
    pub end_soc_min: f64,
}

/// The optimal policy for one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// One split per step of the demand, for a `ReplayManager`.
    pub splits: Vec<Split>,
    /// The fuel the forward pass's splits burn, g (what the replay burns).
    pub fuel_g: f64,
    /// The SoC the forward pass ends at (what the replay ends at): at or above the target
    /// wherever a policy reaches it, which the caller checks against its criterion.
    pub end_soc: f64,
    /// The backward pass's cost-to-go at the start SoC, g: the DP's own estimate of the fuel,
    /// which differs from `fuel_g` by the interpolation of the cost-to-go on the grid.
    pub predicted_fuel_g: f64,
    /// The SoC band the grid spanned, and its spacing.
    pub band: (f64, f64),
    pub soc_spacing: f64,
    /// The least and the greatest SoC of the trajectory.
    pub soc_range: (f64, f64),
    /// The SoC at the beginning of each step, and at the end.
    pub trajectory: Vec<f64>,
    /// How many times a band was doubled, over both passes.
    pub widenings: usize,
    /// The half-width of the fine pass's tube about the medium pass's trajectory, SoC (the
    /// band's whole width where the tube grew to it), and how many times it was doubled.
    pub tube_half_width: f64,
    pub tube_widenings: usize,
}

/// Why there is no policy.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DpError {
    #[error("the DP needs at least {MIN_SOC_POINTS} SoC grid points, got {0}")]
    Grid(usize),
    #[error("the DP's SoC band must be a positive energy, got {0} Wh")]
    Band(f64),
    #[error("the end SoC {0} is outside the battery's SoC window")]
    Target(f64),
    #[error(
        "the DP's cost-to-go table with the engine's {states} states (its start cost and minimum on time) needs {bytes:.0} bytes, above the DP's limit of {MAX_TABLE_BYTES} bytes: fewer SoC points, a shorter cycle or a shorter minimum on time"
    )]
    Table { states: usize, bytes: f64 },
    #[error(
        "no torque split is allowed at t = {time_s} s from SoC {soc:.4}: the powertrain cannot follow the cycle within the battery's limits and SoC window"
    )]
    NoCandidate { time_s: f64, soc: f64 },
}

/// The least-fuel policy of `demand` from `start_soc` (see the module docs).
pub fn solve(
    vehicle: &Vehicle,
    demand: &Demand,
    start_soc: f64,
    settings: DpSettings,
) -> Result<Solution, DpError> {
    Dp::new(vehicle, demand).solve(start_soc, settings)
}

/// The DP of one vehicle on one demand: the candidate tables of every step, built once for
/// every solve (another start or target SoC, another grid).
pub struct Dp<'a> {
    vehicle: &'a Vehicle,
    demand: &'a Demand,
    tables: Vec<StepCandidates>,
    /// The running and the held engine's tables, one per step (none where starts do not
    /// matter, and none held where nothing holds the engine).
    running: Vec<StepCandidates>,
    held: Vec<StepCandidates>,
    /// Where starts do not matter, each step's candidates as columns (none where they do).
    columns: Vec<Columns>,
    states: EngineStates,
}

impl<'a> Dp<'a> {
    /// The tables of `demand`'s steps (in parallel over the steps).
    pub fn new(vehicle: &'a Vehicle, demand: &'a Demand) -> Self {
        let begins: Vec<f64> = demand.steps.iter().map(StepDemand::begin_s).collect();
        let states = EngineStates::of(&vehicle.engine.starts, &begins);
        let tables: Vec<StepCandidates> = demand
            .steps
            .par_iter()
            .map(|step| step_candidates(vehicle, step))
            .collect();
        // Where starts matter, each step's tables for a held and for a running engine, built
        // on its free one.
        let (mut held, mut running) = (Vec::new(), Vec::new());
        if states.matter() {
            (held, running) = demand
                .steps
                .par_iter()
                .zip(&tables)
                .map(|(step, free)| {
                    let kept = held_step_candidates(vehicle, step, free);
                    let running = running_step_candidates(step, free, &kept);
                    (kept, running)
                })
                .unzip();
            if !states.holds() {
                held.clear();
            }
        }
        let columns = if states.matter() {
            Vec::new()
        } else {
            tables.iter().map(Columns::of).collect()
        };
        Dp {
            vehicle,
            demand,
            tables,
            running,
            held,
            columns,
            states,
        }
    }

    /// The least-fuel policy from `start_soc` (see the module docs).
    pub fn solve(&self, start_soc: f64, settings: DpSettings) -> Result<Solution, DpError> {
        self.solve_with(start_soc, settings, true)
    }

    /// [`Dp::solve`] with every pass on its whole band: no tubes (see the module docs), exact
    /// to the grid, about five times the time.
    pub fn solve_whole_band(
        &self,
        start_soc: f64,
        settings: DpSettings,
    ) -> Result<Solution, DpError> {
        self.solve_with(start_soc, settings, false)
    }

    /// [`Dp::solve`], each pass in a tube about the trajectory of the pass before (`tube`) or
    /// on its whole band.
    fn solve_with(
        &self,
        start_soc: f64,
        settings: DpSettings,
        tube: bool,
    ) -> Result<Solution, DpError> {
        let problem = self.problem(start_soc, settings)?;
        let battery = &self.vehicle.drive.battery;
        // Pass 1: a coarse grid on the band about the start, to find where the trajectory
        // goes; in a tube about a rough pass's trajectory (a sixteenth of the points on the
        // same band).
        let band = settings.band_wh / battery.nominal_energy_wh();
        let coarse_on = |points: usize, guide| {
            problem.widening(
                (start_soc, start_soc),
                band,
                points.max(MIN_SOC_POINTS),
                guide,
            )
        };
        // The rough pass only guides: where it finds no policy (its cells too wide next to a
        // SoC from which nothing is allowed), the coarse pass covers its whole band.
        let rough = tube
            .then(|| coarse_on(settings.soc_points / 16, None).ok())
            .flatten();
        let coarse = coarse_on(
            settings.soc_points / 4,
            rough.as_ref().map(|r| {
                (
                    r.trajectory.as_slice(),
                    TUBE_COARSE_SPACINGS * r.soc_spacing,
                )
            }),
        )?;
        // Pass 2: the full grid on the band the trajectory spans, with a quarter of its swing
        // and four coarse spacings either side, in a tube about the trajectory of a medium
        // pass (a quarter of the points on the same band, in a tube about the coarse
        // trajectory).
        let (least, greatest) = coarse.soc_range;
        let margin = 0.25 * (greatest - least) + 4.0 * coarse.soc_spacing;
        let fine_on = |points: usize, guide: &Solution| {
            let guide = (
                guide.trajectory.as_slice(),
                TUBE_COARSE_SPACINGS * guide.soc_spacing,
            );
            problem.widening((least, greatest), margin, points, tube.then_some(guide))
        };
        let medium = fine_on((settings.soc_points / 4).max(MIN_SOC_POINTS), &coarse)?;
        let mut fine = fine_on(settings.soc_points, if tube { &medium } else { &coarse })?;
        fine.widenings += coarse.widenings;
        Ok(fine)
    }

    /// The least-fuel policy from `start_soc` to another target than `near`'s, found near
    /// `near` (a solution of the same demand from the same start): the full grid on `near`'s
    /// band (one spacing wider either side, a node on the new target), in a tube about
    /// `near`'s trajectory, each widened where the new optimum reaches its edge; no coarse
    /// pass. Another grid than [`Dp::solve`]'s for that target would have: the same optimum
    /// to the grid's resolution (within 1e-4 on the MHEV's WLTC), not to the bit.
    pub fn solve_near(
        &self,
        start_soc: f64,
        settings: DpSettings,
        near: &Solution,
    ) -> Result<Solution, DpError> {
        let problem = self.problem(start_soc, settings)?;
        let guide = (
            near.trajectory.as_slice(),
            TUBE_NEAR_SPACINGS * near.soc_spacing,
        );
        problem.widening(
            near.band,
            near.soc_spacing,
            settings.soc_points,
            Some(guide),
        )
    }

    /// The checked problem of a solve.
    fn problem(&self, start_soc: f64, settings: DpSettings) -> Result<Problem<'_>, DpError> {
        let battery = &self.vehicle.drive.battery;
        if settings.soc_points < MIN_SOC_POINTS {
            return Err(DpError::Grid(settings.soc_points));
        }
        if !(settings.band_wh > 0.0 && settings.band_wh.is_finite()) {
            return Err(DpError::Band(settings.band_wh));
        }
        let target = settings.end_soc_min;
        if !(battery.soc_min..=battery.soc_max).contains(&target) {
            return Err(DpError::Target(target));
        }
        let states = self.states.count();
        let bytes = states as f64 * table_bytes(self.demand.steps.len(), settings.soc_points);
        if bytes > MAX_TABLE_BYTES as f64 {
            return Err(DpError::Table { states, bytes });
        }
        Ok(Problem {
            dp: self,
            start_soc,
            target,
        })
    }
}
