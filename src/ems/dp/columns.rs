//! The backward pass's inner loop where starts do not matter: a step's candidates held as
//! columns (terminal power, fuel), swept twice per node. First the grid position of the SoC
//! each candidate leads to, NaN where the battery does not allow it (eq. 6-7, the C-rate
//! limits, the SoC window: `Candidate::next_soc`'s arithmetic operation for operation, so the
//! same bits), a loop without branches that the compiler runs two candidates at a time, its
//! square roots and divisions paired; then the cost-to-go there and the least cost, the first
//! of equal costs as in `Stage::best`.

use super::candidates::StepCandidates;
use super::cost_to_go::Window;
use super::grid::Grid;
use crate::powertrain::battery::AtOcv;

/// Candidates swept per chunk (the positions live on the stack).
const CHUNK: usize = 64;

/// One step's candidates as columns: the primary ones first, the fallbacks after them.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Columns {
    power_w: Vec<f64>,
    fuel_g: Vec<f64>,
    primary: usize,
}

/// A node of the backward pass: its SoC and the pack there, and the step's duration and SoC
/// bounds.
#[derive(Debug, Clone, Copy)]
pub(super) struct Node<'a> {
    pub(super) soc: f64,
    pub(super) pack: &'a AtOcv,
    pub(super) duration_s: f64,
    pub(super) bounds: (f64, f64),
}

impl Columns {
    pub(super) fn of(table: &StepCandidates) -> Self {
        Columns {
            power_w: table.candidates.iter().map(|c| c.battery_power_w).collect(),
            fuel_g: table.candidates.iter().map(|c| c.fuel_g).collect(),
            primary: table.primary,
        }
    }

    /// The least fuel plus cost-to-go `next` from `node`, with the candidate's index: the
    /// primary candidates, or the fallbacks where none of those is allowed.
    #[inline]
    pub(super) fn cheapest(&self, node: Node, next: &Window) -> Option<(f64, usize)> {
        let n = self.power_w.len();
        self.tier(0..self.primary, node, next)
            .or_else(|| self.tier(self.primary..n, node, next))
    }

    /// [`Columns::cheapest`] among the candidates of `range`.
    #[inline(always)]
    fn tier(
        &self,
        range: std::ops::Range<usize>,
        node: Node,
        next: &Window,
    ) -> Option<(f64, usize)> {
        // The least cost so far and its candidate: a cost is taken only below it, so an
        // infinite or NaN cost never is, and of equal costs the first stays.
        let (mut best_cost, mut best) = (f64::INFINITY, None);
        let mut x = [0.0; CHUNK];
        let mut start = range.start;
        while start < range.end {
            let end = (start + CHUNK).min(range.end);
            let x = &mut x[..end - start];
            positions(&self.power_w[start..end], node, next.grid(), x);
            let fuel_g = &self.fuel_g[start..end];
            if next.all_finite {
                // A position not allowed is NaN, and so is its cost.
                for (k, (&x, &fuel_g)) in x.iter().zip(fuel_g).enumerate() {
                    let cost = fuel_g + next.at_position_finite(x);
                    if cost < best_cost {
                        (best_cost, best) = (cost, Some(start + k));
                    }
                }
            } else {
                for (k, (&x, &fuel_g)) in x.iter().zip(fuel_g).enumerate() {
                    if x.is_nan() {
                        continue;
                    }
                    let cost = fuel_g + next.at_position(x);
                    if cost < best_cost {
                        (best_cost, best) = (cost, Some(start + k));
                    }
                }
            }
            start = end;
        }
        best.map(|k| (best_cost, k))
    }
}

/// The grid position of the SoC each terminal power of `power_w` leads to from `node`, NaN
/// where the battery does not allow it, into `x`.
#[inline(always)]
fn positions(power_w: &[f64], node: Node, grid: &Grid, x: &mut [f64]) {
    let Node {
        soc,
        pack,
        duration_s,
        bounds: (lo, hi),
    } = node;
    for (x, &p) in x.iter_mut().zip(power_w) {
        let (next, allowed) = pack.soc_after_power(soc, p, duration_s);
        let inside = allowed & (next >= lo) & (next <= hi);
        let position = grid.position(next);
        *x = if inside { position } else { f64::NAN };
    }
}
