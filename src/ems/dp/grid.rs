//! The DP's SoC grid: uniform over a band, with one node on the target SoC, and the linear
//! interpolation of a cost-to-go on it.

/// The SoC grid.
#[derive(Debug, Clone, Copy)]
pub(super) struct Grid {
    pub(super) soc_min: f64,
    pub(super) soc_max: f64,
    pub(super) spacing: f64,
    pub(super) points: usize,
    node: f64,
    node_index: usize,
}

impl Grid {
    /// A grid inside `[lo, hi]` with `node` on one of its points (the terminal penalty's kink
    /// on a node, where linear interpolation represents it exactly): the spacing of `points`
    /// over the band, the band's ends moved in to the nearest nodes.
    pub(super) fn through(lo: f64, hi: f64, node: f64, points: usize) -> Self {
        let spacing = (hi - lo) / (points - 1) as f64;
        let below = ((node - lo) / spacing).floor();
        let above = ((hi - node) / spacing).floor();
        Self {
            soc_min: node - below * spacing,
            soc_max: node + above * spacing,
            spacing,
            points: (below + above) as usize + 1,
            node,
            node_index: below as usize,
        }
    }

    pub(super) fn bounds(&self) -> (f64, f64) {
        (self.soc_min, self.soc_max)
    }

    pub(super) fn soc(&self, i: usize) -> f64 {
        if i == self.node_index {
            // The node itself, not a rounded sum.
            self.node
        } else {
            self.soc_min + self.spacing * i as f64
        }
    }

    /// Where a SoC sits on the grid, in spacings from its first point.
    #[inline]
    pub(super) fn position(&self, soc: f64) -> f64 {
        (soc - self.soc_min) / self.spacing
    }

    /// The cost-to-go `j` (one value per grid point from point `first` on: a window of the
    /// grid, at least two points) at a SoC in the battery's window, linearly interpolated, and
    /// extrapolated from the end cell beyond the window (a window's edge is no limit of the
    /// plant: the trajectory is kept clear of it, see `dp::solve`); infinite next to a point
    /// from which nothing is allowed.
    #[inline]
    pub(super) fn interpolate(&self, j: &[f64], first: usize, soc: f64) -> f64 {
        self.interpolate_at(j, first, self.position(soc))
    }

    /// [`Grid::interpolate`] at a grid position `x` (`position(soc)`).
    #[inline(always)]
    pub(super) fn interpolate_at(&self, j: &[f64], first: usize, x: f64) -> f64 {
        let k = cell(x, first, first + j.len() - 2);
        let t = x - k as f64;
        let cell = &j[k - first..k - first + 2];
        let (a, b) = (cell[0], cell[1]);
        if a.is_finite() && b.is_finite() {
            a + t * (b - a)
        } else if t <= 0.0 {
            a
        } else if t >= 1.0 {
            b
        } else {
            f64::INFINITY
        }
    }
}

impl Grid {
    /// [`Grid::interpolate_at`] where every value of `j` is finite: the same value, without
    /// the checks for infinite neighbours; NaN at a NaN position (its cell the first, its
    /// weight NaN).
    #[inline(always)]
    pub(super) fn interpolate_finite_at(&self, j: &[f64], first: usize, x: f64) -> f64 {
        let k = cell(x, first, first + j.len() - 2);
        let t = x - k as f64;
        let cell = &j[k - first..k - first + 2];
        let (a, b) = (cell[0], cell[1]);
        a + t * (b - a)
    }
}

/// The cell of position `x` among cells `first..=last`: `x.floor()` clamped to them, without
/// the libm call the baseline x86-64 target makes for `floor`. A float-to-integer cast
/// truncates towards zero and saturates (NaN to zero), which for `x >= 0` is the floor and
/// below it never above the floor, so the clamp gives the same index. To `i32`, not `usize`:
/// one instruction and a check, where the unsigned cast takes a dozen.
#[inline(always)]
fn cell(x: f64, first: usize, last: usize) -> usize {
    (x as i32).max(first as i32).min(last as i32) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_by_hand_inside_beyond_and_next_to_infinity() {
        // 0.25 to 0.75 in steps of 0.125 (exact in binary), the node 0.5 on the grid
        let g = Grid::through(0.25, 0.75, 0.5, 5);
        assert_eq!((g.points, g.node_index), (5, 2));
        let j = [10.0, 8.0, 7.0, 7.5, f64::INFINITY];
        assert!((g.interpolate(&j, 0, 0.3125) - 9.0).abs() < 1e-12);
        assert!((g.interpolate(&j, 0, 0.5625) - 7.25).abs() < 1e-12);
        // below the band: extrapolated from the first cell (the cast clamps to it)
        assert!((g.interpolate(&j, 0, 0.125) - 12.0).abs() < 1e-12);
        // next to the point from which nothing is allowed: infinite inside its cell
        assert_eq!(g.interpolate(&j, 0, 0.6875), f64::INFINITY);
        // a window of points 1 to 3: inside it as the whole grid, beyond it extrapolated
        // from its end cells (8 - 1 at one spacing below point 1; 7.5 + 0.5 at one above 3)
        let window = &j[1..4];
        assert!((g.interpolate(window, 1, 0.5625) - 7.25).abs() < 1e-12);
        assert!((g.interpolate(window, 1, 0.25) - 9.0).abs() < 1e-12);
        assert!((g.interpolate(window, 1, 0.75) - 8.0).abs() < 1e-12);
        // the cell index is the floor's, clamped, for every position (NaN among them)
        for x in [
            -1e300,
            -3.7,
            -0.0,
            0.0,
            0.999_999,
            1.0,
            2.5,
            3.0,
            3.999,
            4.0,
            1e300,
            f64::NAN,
        ] {
            for (first, last) in [(0, g.points - 2), (1, 2)] {
                let by_floor = x.floor().max(first as f64).min(last as f64) as usize;
                assert_eq!(cell(x, first, last), by_floor, "{x} in {first}..={last}");
            }
        }
    }
}
