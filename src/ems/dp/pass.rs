//! The DP on one grid and tube: the backward pass (the cost-to-go of every covered node) and
//! the forward pass from the start SoC at the SoCs the plant meets.

use rayon::prelude::*;

use super::columns::Node;
use super::cost_to_go::{CostToGo, Terminal, Window};
use super::engine_states::EngineStates;
use super::grid::Grid;
use super::stage::Stage;
use super::tube::Tube;
use super::{Dp, DpError, PENALTY_EFFICIENCY, Problem, Solution};
use crate::powertrain::battery::AtOcv;

/// The fewest nodes of a step that a thread takes on (a step's tube of a few dozen nodes takes
/// microseconds, less than handing half of it to another thread costs).
const MIN_NODES_PER_TASK: usize = 256;

/// Step `k`'s cost-to-go `j` on its window of the grid.
fn window<'a>(grid: &'a Grid, tube: &Tube, k: usize, j: &'a [f64]) -> Window<'a> {
    Window::new(grid, j, tube.window(k).0, tube.width(k))
}

/// The DP on one grid, each step's nodes those of `tube`.
pub(super) fn solve_on(problem: &Problem, grid: Grid, tube: &Tube) -> Result<Solution, DpError> {
    let Problem {
        dp,
        start_soc,
        target,
    } = *problem;
    let Dp {
        vehicle,
        demand,
        ref tables,
        ref running,
        ref held,
        ref columns,
        ref states,
    } = *dp;
    let battery = &vehicle.drive.battery;
    let packs: Vec<AtOcv> = (0..grid.points)
        .map(|i| battery.at_ocv(battery.open_circuit_voltage_v(grid.soc(i))))
        .collect();
    let stages: Vec<Stage> = demand
        .steps
        .iter()
        .zip(tables)
        .enumerate()
        .map(|(k, (step, candidates))| Stage {
            candidates,
            running: running.get(k),
            held: held.get(k),
            columns: columns.get(k),
            duration_s: step.duration_s,
            bounds: (battery.soc_min, battery.soc_max),
        })
        .collect();
    let lambda_g = battery.nominal_energy_wh() * 3600.0
        / (vehicle.engine.fuel.lower_heating_value_j_kg * 1e-3 * PENALTY_EFFICIENCY);
    let terminal = Terminal { lambda_g, target };

    // Backward: cost_to_go[k] over the engine states and step k's window of the grid for
    // step k onward (one window's values per engine state); the last step's successor is the
    // terminal penalty, evaluated exactly.
    let n = stages.len();
    let mut cost_to_go: Vec<Vec<f64>> = (0..n)
        .map(|k| vec![0.0; states.count() * tube.width(k)])
        .collect();
    // The steps run inside the thread pool: each step's nodes are shared out from a worker,
    // which wait for each other by stealing, not by a sleep and a wake-up of the calling
    // thread per step.
    rayon::scope(|_| {
        for k in (0..n).rev() {
            let (now, later) = cost_to_go.split_at_mut(k + 1);
            let (first, width) = (tube.window(k).0, tube.width(k));
            let next = later.first().map(|j| window(&grid, tube, k + 1, j));
            let stage = &stages[k];
            now[k]
                .par_iter_mut()
                .with_min_len(MIN_NODES_PER_TASK)
                .enumerate()
                .for_each(|(node, j)| {
                    let (state, i) = (node / width, first + node % width);
                    let table = stage.table(states, k, state);
                    let at = (grid.soc(i), &packs[i]);
                    let found = match (&next, stage.columns) {
                        (Some(next), Some(columns)) => {
                            let node = Node {
                                soc: at.0,
                                pack: at.1,
                                duration_s: stage.duration_s,
                                bounds: stage.bounds,
                            };
                            columns.cheapest(node, next)
                        }
                        (Some(next), None) => stage.best(table, states, state, at, next),
                        (None, _) => stage.best(table, states, state, at, &terminal),
                    };
                    *j = found.map_or(f64::INFINITY, |(cost, _)| cost);
                });
        }
    });

    // Forward from the start SoC with the engine at rest, at the SoCs the plant meets.
    let mut soc = start_soc;
    let mut state = EngineStates::REST;
    let mut trajectory = Vec::with_capacity(n + 1);
    let mut fuel_g = 0.0;
    let mut splits = Vec::with_capacity(n);
    for (k, (stage, step)) in stages.iter().zip(&demand.steps).enumerate() {
        trajectory.push(soc);
        let pack = battery.at_ocv(battery.open_circuit_voltage_v(soc));
        let table = stage.table(states, k, state);
        let found = match cost_to_go.get(k + 1) {
            Some(j) => stage.best(
                table,
                states,
                state,
                (soc, &pack),
                &window(&grid, tube, k + 1, j),
            ),
            None => stage.best(table, states, state, (soc, &pack), &terminal),
        };
        let (_, pick) = found.ok_or(DpError::NoCandidate {
            time_s: step.time_s,
            soc,
        })?;
        let c = &table.candidates[pick];
        soc = c
            .next_soc(&pack, soc, stage.duration_s, stage.bounds)
            .expect("the candidate picked is allowed");
        fuel_g += c.fuel_g + states.start_fuel_g(state, c);
        state = states.next(state, c);
        splits.push(c.split);
    }
    trajectory.push(soc);
    let predicted_fuel_g = match cost_to_go.first() {
        Some(j) => window(&grid, tube, 0, j).cost_g(EngineStates::REST, start_soc),
        None => 0.0,
    };
    let soc_range = trajectory
        .iter()
        .fold((start_soc, start_soc), |(lo, hi), &s| {
            (lo.min(s), hi.max(s))
        });
    Ok(Solution {
        splits,
        fuel_g,
        end_soc: soc,
        predicted_fuel_g,
        band: grid.bounds(),
        soc_spacing: grid.spacing,
        soc_range,
        trajectory,
        widenings: 0,
        tube_half_width: 0.0,
        tube_widenings: 0,
    })
}
