//! A pass's tube: per step, the points of the SoC grid within a half-width of a guide
//! trajectory (a coarser pass's optimum), so that the grid's points are spent only where the
//! optimum can go. Where the optimum comes within a margin of a tube edge that is not the
//! grid's own, the tube is widened and the pass solved again (`dp::solve`, whose docs say
//! what this check does not see).

use super::grid::Grid;

/// Per step, the first and the last grid point the pass covers.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Tube {
    windows: Vec<(usize, usize)>,
}

impl Tube {
    /// The whole grid at every one of `steps` steps (the band alone).
    pub(super) fn whole(grid: &Grid, steps: usize) -> Self {
        Tube {
            windows: vec![(0, grid.points - 1); steps],
        }
    }

    /// Per step `k`, the grid points within `half_width` of `guide[k]` (the SoC at the step's
    /// beginning), and at least the cell about it: two points.
    pub(super) fn around(grid: &Grid, guide: &[f64], half_width: f64) -> Self {
        let last = grid.points - 1;
        let windows = guide
            .iter()
            .map(|&soc| {
                let lo = grid.position(soc - half_width).ceil().max(0.0) as usize;
                let hi = (grid.position(soc + half_width).floor().max(0.0) as usize).min(last);
                let lo = lo.min(last - 1);
                (lo, hi.max(lo + 1))
            })
            .collect();
        Tube { windows }
    }

    /// Step `k`'s first and last grid point.
    #[inline]
    pub(super) fn window(&self, k: usize) -> (usize, usize) {
        self.windows[k]
    }

    /// How many grid points step `k` covers.
    #[inline]
    pub(super) fn width(&self, k: usize) -> usize {
        let (lo, hi) = self.windows[k];
        hi - lo + 1
    }

    /// Whether every step covers the whole grid.
    pub(super) fn is_whole(&self, grid: &Grid) -> bool {
        self.windows.iter().all(|&w| w == (0, grid.points - 1))
    }

    /// Whether `trajectory` (the SoC at each step's beginning) stays `margin` clear of every
    /// tube edge that is not the grid's own end.
    pub(super) fn clears(&self, grid: &Grid, trajectory: &[f64], margin: f64) -> bool {
        let last = grid.points - 1;
        self.windows
            .iter()
            .zip(trajectory)
            .all(|(&(lo, hi), &soc)| {
                (lo == 0 || soc >= grid.soc(lo) + margin)
                    && (hi == last || soc <= grid.soc(hi) - margin)
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_by_hand_clamped_to_the_grid() {
        // 0.25 to 0.75 in steps of 0.0625 (exact in binary): points 0 to 8
        let g = Grid::through(0.25, 0.75, 0.5, 9);
        let tube = Tube::around(&g, &[0.5, 0.3, 0.74, 0.2], 0.125);
        // 0.375..=0.625 is points 2..=6; 0.175..=0.425 clamps to 0..=2; 0.615..=0.865 is 6..=8;
        // 0.075..=0.325 is 0..=1
        assert_eq!(tube.windows, [(2, 6), (0, 2), (6, 8), (0, 1)]);
        assert_eq!((tube.width(0), tube.width(3)), (5, 2));
        assert!(!tube.is_whole(&g) && Tube::whole(&g, 4).is_whole(&g));
        // clear by 0.0625 of the inner edges only: step 0 spans 0.375-0.625, so 0.45 clears,
        // 0.43 does not; at steps 1 and 3 the lower edge is the grid's, so 0.26 and 0.24 count
        // as clear of it (and of the upper edges, 0.375 and 0.3125)
        let clear = [0.45, 0.26, 0.70, 0.24];
        assert!(tube.clears(&g, &clear, 0.0625));
        assert!(!tube.clears(&g, &[0.43, 0.26, 0.70, 0.24], 0.0625));
        // step 3's upper edge is point 1 (0.3125): 0.26 is within 0.0625 of it; step 2's lower
        // edge is point 6 (0.625): 0.68 is within 0.0625 of it
        assert!(!tube.clears(&g, &[0.45, 0.26, 0.70, 0.26], 0.0625));
        assert!(!tube.clears(&g, &[0.45, 0.26, 0.68, 0.24], 0.0625));
    }
}
