//! What a step's successor costs in the backward pass: the next step's cost-to-go on its
//! window of the grid, or on the last step the terminal penalty.

use super::grid::Grid;

/// What a step's successor costs from an engine state and a SoC, g.
pub(super) trait CostToGo {
    fn cost_g(&self, state: usize, soc: f64) -> f64;
}

/// The next step's cost-to-go on its window of the grid: `width` points from point `first`
/// per engine state.
pub(super) struct Window<'a> {
    grid: &'a Grid,
    j: &'a [f64],
    first: usize,
    width: usize,
    /// Whether every value is finite (no SoC of the window from which nothing is allowed).
    pub(super) all_finite: bool,
}

impl<'a> Window<'a> {
    pub(super) fn new(grid: &'a Grid, j: &'a [f64], first: usize, width: usize) -> Self {
        Window {
            grid,
            j,
            first,
            width,
            all_finite: j.iter().all(|v| v.is_finite()),
        }
    }

    pub(super) fn grid(&self) -> &Grid {
        self.grid
    }

    /// The cost-to-go of the single engine state (where starts do not matter) at a grid
    /// position.
    #[inline(always)]
    pub(super) fn at_position(&self, x: f64) -> f64 {
        self.grid.interpolate_at(self.j, self.first, x)
    }

    /// [`Window::at_position`] where every value is finite (`all_finite`): the same value,
    /// without the checks for infinite neighbours; NaN at a NaN position.
    #[inline(always)]
    pub(super) fn at_position_finite(&self, x: f64) -> f64 {
        self.grid.interpolate_finite_at(self.j, self.first, x)
    }
}

impl CostToGo for Window<'_> {
    #[inline(always)]
    fn cost_g(&self, state: usize, soc: f64) -> f64 {
        let layer = &self.j[state * self.width..(state + 1) * self.width];
        self.grid.interpolate(layer, self.first, soc)
    }
}

/// The last step's successor: the terminal penalty, `lambda max(0, target - SoC)`, exact.
pub(super) struct Terminal {
    pub(super) lambda_g: f64,
    pub(super) target: f64,
}

impl CostToGo for Terminal {
    #[inline(always)]
    fn cost_g(&self, _: usize, soc: f64) -> f64 {
        self.lambda_g * (self.target - soc).max(0.0)
    }
}
