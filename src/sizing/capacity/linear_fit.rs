//! The least-squares line of the range against capacity (the paper finds it linear).

use serde::Serialize;

/// A straight line fitted by least squares, with its coefficient of determination.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearFit {
    pub slope: f64,
    pub intercept: f64,
    pub r_squared: f64,
}

/// Least-squares line through `(x, y)` (the normal equations of `[x 1] [a b]' = y`); `None`
/// for fewer than two distinct x.
pub fn linear_fit(points: &[(f64, f64)]) -> Option<LinearFit> {
    let n = points.len();
    let a = nalgebra::DMatrix::from_fn(n, 2, |i, j| if j == 0 { points[i].0 } else { 1.0 });
    let y = nalgebra::DVector::from_iterator(n, points.iter().map(|p| p.1));
    let ata = a.transpose() * &a;
    let coef = ata.lu().solve(&(a.transpose() * &y))?;
    let mean = y.mean();
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = (&a * &coef - &y).iter().map(|r| r * r).sum();
    (ss_tot > 0.0).then(|| LinearFit {
        slope: coef[0],
        intercept: coef[1],
        r_squared: 1.0 - ss_res / ss_tot,
    })
}
