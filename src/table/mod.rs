//! One- and two-dimensional lookup tables on rectilinear, strictly increasing axes.
//!
//! Interpolation is linear (bilinear in 2-D) and clamped: a query outside an axis takes the value
//! at the nearest end of that axis, so a result always lies within the table's values. Axes and
//! value shapes are checked once, when a table is built.

mod axis;

use axis::Axis;
use nalgebra::DMatrix;

/// Why a table could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    #[error("axis needs at least 2 points, found {0}")]
    TooShort(usize),
    #[error(
        "axis must be strictly increasing, but point {index} ({}) is not above the one before it",
        crate::quote::format_number(*value)
    )]
    NotIncreasing { index: usize, value: f64 },
    #[error("value {index} is not a finite number")]
    NotFinite { index: usize },
    #[error("expected {expected} values, found {found}")]
    Shape { expected: usize, found: usize },
}

fn check_values(values: &[f64]) -> Result<(), TableError> {
    match values.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(TableError::NotFinite { index }),
        None => Ok(()),
    }
}

/// `a + w (b - a)` for `w` in [0, 1]: exactly `a` and `b` at the ends and never outside them.
/// The bounds are ordered by one comparison: `a` and `b` are finite (the tables check their
/// values), so this is `clamp(a.min(b), a.max(b))` to the bit (where `a == b` the sum is `a`
/// and no bound applies), without the NaN handling of `min`, `max` and `clamp`.
#[inline(always)]
fn lerp(a: f64, b: f64, w: f64) -> f64 {
    if w == 0.0 {
        a
    } else if w == 1.0 {
        b
    } else {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let x = a + w * (b - a);
        if x < lo {
            lo
        } else if x > hi {
            hi
        } else {
            x
        }
    }
}

/// y(x) by linear interpolation, clamped at both ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    x: Axis,
    y: Vec<f64>,
}

impl Table1 {
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, TableError> {
        let x = Axis::new(x)?;
        if y.len() != x.nodes().len() {
            return Err(TableError::Shape {
                expected: x.nodes().len(),
                found: y.len(),
            });
        }
        check_values(&y)?;
        Ok(Self { x, y })
    }

    pub fn x(&self) -> &[f64] {
        self.x.nodes()
    }

    pub fn y(&self) -> &[f64] {
        &self.y
    }

    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let (i, w) = self.x.locate(x);
        lerp(self.y[i], self.y[i + 1], w)
    }

    /// The same curve with every value multiplied by `factor`.
    pub fn scaled_values(&self, factor: f64) -> Self {
        Self {
            x: self.x.clone(),
            y: self.y.iter().map(|v| v * factor).collect(),
        }
    }

    /// The same curve with every axis point multiplied by `factor` (> 0).
    pub fn scaled_axis(&self, factor: f64) -> Self {
        Self {
            x: self.x.scaled(factor),
            y: self.y.clone(),
        }
    }
}

/// A [`Table2`] at one `x`: bilinear interpolation in `y` between the two rows around it.
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    y: &'a Axis,
    /// The values from z(x_i, y_0) on, column by column.
    columns: &'a [f64],
    stride: usize,
    wx: f64,
}

impl Row<'_> {
    /// z at this row's `x` and at `y`: along `y` on both rows, then between them.
    #[inline(always)]
    pub fn eval(&self, y: f64) -> f64 {
        let (j, wy) = self.y.locate(y);
        let at = j * self.stride;
        let (z00, z10) = (self.columns[at], self.columns[at + 1]);
        let (z01, z11) = (
            self.columns[at + self.stride],
            self.columns[at + self.stride + 1],
        );
        lerp(lerp(z00, z01, wy), lerp(z10, z11, wy), self.wx)
    }
}

/// z(x, y) by bilinear interpolation on a rectilinear grid, clamped on both axes.
/// Rows follow `x`, columns follow `y`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table2 {
    x: Axis,
    y: Axis,
    z: DMatrix<f64>,
}

impl Table2 {
    /// `rows[i][j]` is the value at `(x[i], y[j])`.
    pub fn new(x: Vec<f64>, y: Vec<f64>, rows: &[Vec<f64>]) -> Result<Self, TableError> {
        let (x, y) = (Axis::new(x)?, Axis::new(y)?);
        let (nx, ny) = (x.nodes().len(), y.nodes().len());
        if rows.len() != nx {
            return Err(TableError::Shape {
                expected: nx,
                found: rows.len(),
            });
        }
        for row in rows {
            if row.len() != ny {
                return Err(TableError::Shape {
                    expected: ny,
                    found: row.len(),
                });
            }
            check_values(row)?;
        }
        let z = DMatrix::from_fn(nx, ny, |i, j| rows[i][j]);
        Ok(Self { x, y, z })
    }

    pub fn x(&self) -> &[f64] {
        self.x.nodes()
    }

    pub fn y(&self) -> &[f64] {
        self.y.nodes()
    }

    pub fn values(&self) -> &DMatrix<f64> {
        &self.z
    }

    #[inline]
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        self.eval_row(self.row_at(x), y)
    }

    /// The interpolation weights along `x`, to evaluate many `y` at one `x` cheaply.
    #[inline]
    pub fn row_at(&self, x: f64) -> (usize, f64) {
        self.x.locate(x)
    }

    /// z at the `x` position given by [`Table2::row_at`] and at `y`.
    #[inline]
    pub fn eval_row(&self, (i, wx): (usize, f64), y: f64) -> f64 {
        self.row(i, wx).eval(y)
    }

    /// The table at the `x` position `(i, wx)` of [`Table2::row_at`], for many `y` at one `x`.
    #[inline]
    pub fn row(&self, i: usize, wx: f64) -> Row<'_> {
        let nx = self.z.nrows();
        Row {
            y: &self.y,
            // The values are stored by column: z(x_i, y_j) at `i + j nx`, z(x_i+1, y_j) next.
            columns: &self.z.as_slice()[i..],
            stride: nx,
            wx,
        }
    }

    /// The largest value of the table.
    pub fn max_value(&self) -> f64 {
        self.z.max()
    }

    /// The same map with the axes multiplied by `x_factor` and `y_factor` and the values by
    /// `z_factor` (all > 0).
    pub fn stretched(&self, x_factor: f64, y_factor: f64, z_factor: f64) -> Self {
        Self {
            x: self.x.scaled(x_factor),
            y: self.y.scaled(y_factor),
            z: &self.z * z_factor,
        }
    }

    /// The same map with the `y` axis multiplied by `y_factor` and the values by `z_factor`.
    pub fn scaled(&self, y_factor: f64, z_factor: f64) -> Self {
        Self {
            x: self.x.clone(),
            y: self.y.scaled(y_factor),
            z: &self.z * z_factor,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn one_d_exact_at_nodes_linear_between_clamped_outside() {
        let t = Table1::new(vec![0.0, 1.0, 3.0], vec![10.0, 20.0, 0.0]).unwrap();
        assert_eq!(t.eval(0.0), 10.0);
        assert_eq!(t.eval(1.0), 20.0);
        assert_eq!(t.eval(3.0), 0.0);
        assert_relative_eq!(t.eval(0.25), 12.5);
        assert_relative_eq!(t.eval(2.0), 10.0);
        assert_eq!(t.eval(-5.0), 10.0);
        assert_eq!(t.eval(9.0), 0.0);
    }

    #[test]
    fn two_d_bilinear_by_hand() {
        let t = Table2::new(
            vec![1000.0, 2000.0],
            vec![0.0, 100.0, 200.0],
            &[vec![1.0, 2.0, 4.0], vec![3.0, 5.0, 9.0]],
        )
        .unwrap();
        assert_eq!(t.eval(1000.0, 100.0), 2.0);
        assert_eq!(t.eval(2000.0, 200.0), 9.0);
        // midpoint of the cell (1000..2000) x (100..200): mean of 2, 4, 5, 9
        assert_relative_eq!(t.eval(1500.0, 150.0), 5.0);
        // a quarter along x, on the node y = 0: 1 + 0.25 * (3 - 1)
        assert_relative_eq!(t.eval(1250.0, 0.0), 1.5);
        assert_eq!(t.eval(500.0, -10.0), 1.0);
        assert_eq!(t.eval(9000.0, 900.0), 9.0);
    }

    #[test]
    fn lerp_is_clamp_of_min_and_max_to_the_bit() {
        let reference = |a: f64, b: f64, w: f64| {
            if w == 0.0 {
                a
            } else if w == 1.0 {
                b
            } else {
                (a + w * (b - a)).clamp(a.min(b), a.max(b))
            }
        };
        let ends = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.3,
            1e-300,
            2.5e6,
            -7.25,
            1.0 + f64::EPSILON,
        ];
        for &a in &ends {
            for &b in &ends {
                for k in 0..=64 {
                    let w = f64::from(k) / 64.0;
                    for w in [w, w.next_up().min(1.0), w.next_down().max(0.0)] {
                        assert_eq!(lerp(a, b, w).to_bits(), reference(a, b, w).to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn a_row_evaluates_as_the_table() {
        let x = vec![1000.0, 1500.0, 2000.0, 3000.0];
        let y = vec![0.0, 10.0, 20.0, 30.0, 40.0];
        let rows: Vec<Vec<f64>> = (0..4)
            .map(|i| {
                (0..5)
                    .map(|j| 0.37 * (i * i) as f64 + 1.3 * j as f64 + 0.1)
                    .collect()
            })
            .collect();
        let t = Table2::new(x, y, &rows).unwrap();
        for xi in (900..=3100).step_by(37) {
            let (i, wx) = t.row_at(f64::from(xi));
            let row = t.row(i, wx);
            for yj in -5..=45 {
                let y = f64::from(yj) * 0.97;
                let (j, wy) = t.y.locate(y);
                let z = &t.z;
                let by_matrix = lerp(
                    lerp(z[(i, j)], z[(i, j + 1)], wy),
                    lerp(z[(i + 1, j)], z[(i + 1, j + 1)], wy),
                    wx,
                );
                assert_eq!(row.eval(y).to_bits(), by_matrix.to_bits());
            }
        }
    }

    #[test]
    fn bad_axes_and_shapes_are_refused() {
        assert_eq!(
            Table1::new(vec![0.0], vec![1.0]),
            Err(TableError::TooShort(1))
        );
        assert_eq!(
            Table1::new(vec![0.0, 2.0, 2.0], vec![1.0, 2.0, 3.0]),
            Err(TableError::NotIncreasing {
                index: 2,
                value: 2.0
            })
        );
        assert_eq!(
            Table1::new(vec![0.0, 1.0], vec![1.0]),
            Err(TableError::Shape {
                expected: 2,
                found: 1
            })
        );
        assert_eq!(
            Table2::new(vec![0.0, 1.0], vec![0.0, 1.0], &[vec![1.0, 2.0], vec![1.0]]),
            Err(TableError::Shape {
                expected: 2,
                found: 1
            })
        );
        assert_eq!(
            Table1::new(vec![0.0, 1.0], vec![1.0, f64::NAN]),
            Err(TableError::NotFinite { index: 1 })
        );
    }
}
