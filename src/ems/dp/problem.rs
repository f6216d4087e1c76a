//! One DP problem (a demand, a start and a target SoC) solved on a band grown until the
//! trajectory stays clear of its edges, each grid in a tube grown until the trajectory stays
//! clear of its edges.

use super::grid::Grid;
use super::pass::solve_on;
use super::tube::Tube;
use super::{Dp, DpError, Solution, TUBE_MARGIN};

/// One DP problem, solved on several grids: the demand's tables, a start and a target SoC.
pub(super) struct Problem<'a> {
    pub(super) dp: &'a Dp<'a>,
    pub(super) start_soc: f64,
    pub(super) target: f64,
}

impl Problem<'_> {
    /// The DP on `points` over the band `span` widened by `half_width` either side (with the
    /// start and target SoCs, clamped to the window), the widening doubled until the
    /// trajectory stays two grid spacings clear of every band edge that is not the window's
    /// (a doubling clamps the band to the window at last, so this ends). With a `guide`
    /// (a trajectory and a half-width), each grid is solved in the tube of that half-width
    /// about it, the half-width doubled until the trajectory stays [`TUBE_MARGIN`] of it clear
    /// of every tube edge that is not the band's (at last the tube is the band).
    pub(super) fn widening(
        &self,
        span: (f64, f64),
        mut half_width: f64,
        points: usize,
        guide: Option<(&[f64], f64)>,
    ) -> Result<Solution, DpError> {
        let battery = &self.dp.vehicle.drive.battery;
        let steps = self.dp.demand.steps.len();
        let mut widenings = 0;
        let mut tube_widenings = 0;
        let mut tube_half = guide.map_or(0.0, |(_, half)| half);
        loop {
            let lo =
                (span.0.min(self.start_soc).min(self.target) - half_width).max(battery.soc_min);
            let hi =
                (span.1.max(self.start_soc).max(self.target) + half_width).min(battery.soc_max);
            let grid = Grid::through(lo, hi, self.target, points);
            let mut solution = loop {
                let tube = match guide {
                    // one window a step (the end SoC's is the terminal penalty's, exact)
                    Some((trajectory, _)) => Tube::around(&grid, &trajectory[..steps], tube_half),
                    None => Tube::whole(&grid, steps),
                };
                // A tube binds where the trajectory comes near its edge, or where no policy is
                // found in it (its edge cells next to a SoC from which nothing is allowed).
                match solve_on(self, grid, &tube) {
                    Err(e) if tube.is_whole(&grid) => return Err(e),
                    Ok(solution)
                        if tube.is_whole(&grid)
                            || tube.clears(
                                &grid,
                                &solution.trajectory,
                                TUBE_MARGIN * tube_half,
                            ) =>
                    {
                        break solution;
                    }
                    _ => {}
                }
                tube_half *= 2.0;
                tube_widenings += 1;
            };
            // An edge counts only where the band can still grow: where it is not yet clamped
            // to the window (the grid's own ends, moved in to a node, may stop short of it).
            let (least, greatest) = solution.soc_range;
            let margin = 2.0 * grid.spacing;
            let at_edge = (lo > battery.soc_min && least < grid.soc_min + margin)
                || (hi < battery.soc_max && greatest > grid.soc_max - margin);
            if !at_edge {
                solution.widenings = widenings;
                solution.tube_widenings = tube_widenings;
                solution.tube_half_width = match guide {
                    Some(_) => tube_half.min(grid.soc_max - grid.soc_min),
                    None => grid.soc_max - grid.soc_min,
                };
                return Ok(solution);
            }
            half_width *= 2.0;
            widenings += 1;
        }
    }
}
