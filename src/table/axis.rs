//! An interpolation axis: strictly increasing, finite nodes, and where `x` lies on them.
//!
//! Locating `x` is a binary search on an uneven axis. On an evenly spaced one (every node within
//! a quarter spacing of the straight line between the ends, as the fuel maps' torque and speed
//! axes are) the interval is guessed from the spacing and then corrected against the nodes, so
//! the result is the binary search's, to the bit, in constant time.

use super::TableError;

/// The nodes of one dimension of a lookup table.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    nodes: Vec<f64>,
    /// The first node and the inverse of the mean spacing, when the axis is evenly spaced.
    even: Option<(f64, f64)>,
}

impl Axis {
    /// The axis on `nodes`: at least 2, finite and strictly increasing.
    pub fn new(nodes: Vec<f64>) -> Result<Self, TableError> {
        if nodes.len() < 2 {
            return Err(TableError::TooShort(nodes.len()));
        }
        if let Some(index) = nodes.iter().position(|x| !x.is_finite()) {
            return Err(TableError::NotFinite { index });
        }
        if let Some(index) = (1..nodes.len()).find(|&i| nodes[i] <= nodes[i - 1]) {
            return Err(TableError::NotIncreasing {
                index,
                value: nodes[index],
            });
        }
        Ok(Self::checked(nodes))
    }

    /// The axis on nodes known to be valid.
    fn checked(nodes: Vec<f64>) -> Self {
        let last = nodes.len() - 1;
        let spacing = (nodes[last] - nodes[0]) / last as f64;
        let even = nodes
            .iter()
            .enumerate()
            .all(|(k, &x)| (x - (nodes[0] + k as f64 * spacing)).abs() <= 0.25 * spacing)
            .then_some((nodes[0], 1.0 / spacing));
        Self { nodes, even }
    }

    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// The same axis with every node multiplied by `factor` (> 0).
    pub fn scaled(&self, factor: f64) -> Self {
        Self::checked(self.nodes.iter().map(|v| v * factor).collect())
    }

    /// Position of `x`: the lower node index and the weight of the upper node, in [0, 1];
    /// clamped to the ends, and the first node for NaN.
    #[inline(always)]
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let axis = &self.nodes;
        let last = axis.len() - 1;
        if x <= axis[0] || x.is_nan() {
            return (0, 0.0);
        }
        if x >= axis[last] {
            return (last - 1, 1.0);
        }
        // The interval [axis[i], axis[i + 1]) that holds x (axis[0] < x < axis[last]).
        let i = match self.even {
            Some((first, per_spacing)) => {
                // The guess is in (0, last] (axis[0] < x < axis[last]): through u32, the
                // cheaper conversion, the same index for any axis shorter than 2^32 nodes.
                let mut i = (((x - first) * per_spacing) as u32 as usize).min(last - 1);
                while axis[i] > x {
                    i -= 1;
                }
                while axis[i + 1] <= x {
                    i += 1;
                }
                i
            }
            // partition_point: the first node strictly above x.
            None => axis.partition_point(|&a| a <= x) - 1,
        };
        (i, (x - axis[i]) / (axis[i + 1] - axis[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The binary search the even-axis guess must agree with.
    fn by_search(axis: &[f64], x: f64) -> (usize, f64) {
        let last = axis.len() - 1;
        if x <= axis[0] || x.is_nan() {
            return (0, 0.0);
        }
        if x >= axis[last] {
            return (last - 1, 1.0);
        }
        let i = axis.partition_point(|&a| a <= x) - 1;
        (i, (x - axis[i]) / (axis[i + 1] - axis[i]))
    }

    #[test]
    fn even_and_uneven_axes_locate_as_the_binary_search() {
        // the fuel map's torque axis, its speed axis (nearly even) and an uneven one
        let torque = Axis::new((1..=30).map(|k| 10.0 * k as f64).collect()).unwrap();
        let speed = Axis::new(vec![1250.0, 1500.2, 1750.4, 2000.6, 2250.8, 2501.0]).unwrap();
        let uneven = Axis::new(vec![0.0, 1.0, 3.0, 10.0, 11.0]).unwrap();
        assert!(torque.even.is_some() && speed.even.is_some());
        assert!(uneven.even.is_none());
        for axis in [&torque, &speed, &uneven, &torque.scaled(1.37)] {
            let (lo, hi) = (axis.nodes()[0], *axis.nodes().last().unwrap());
            let span = hi - lo;
            let mut xs: Vec<f64> = (0..=2000)
                .map(|k| lo - 0.1 * span + 1.2 * span * k as f64 / 2000.0)
                .collect();
            // every node and its neighbouring floats, where a guess is most easily off by one
            for &n in axis.nodes() {
                xs.extend([n, n.next_down(), n.next_up()]);
            }
            xs.push(f64::NAN);
            for x in xs {
                let (i, w) = axis.locate(x);
                let (j, v) = by_search(axis.nodes(), x);
                assert_eq!((i, w.to_bits()), (j, v.to_bits()), "x = {x}");
            }
        }
    }

    #[test]
    fn located_by_hand() {
        let a = Axis::new(vec![0.0, 1.0, 3.0]).unwrap();
        assert_eq!(a.locate(2.0), (1, 0.5));
        assert_eq!(a.locate(-1.0), (0, 0.0));
        assert_eq!(a.locate(5.0), (1, 1.0));
    }
}
