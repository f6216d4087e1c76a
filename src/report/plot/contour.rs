//! Contour lines of a gridded function by marching squares.

use super::Segment;

/// Contour segments of `z[i][j]` on axes `x[i]`, `y[j]` at `level`, by marching squares with
/// linear interpolation along the cell edges.
pub fn contour(x: &[f64], y: &[f64], z: &[Vec<f64>], level: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    for i in 0..x.len().saturating_sub(1) {
        for j in 0..y.len().saturating_sub(1) {
            let corners = [
                (x[i], y[j], z[i][j]),
                (x[i + 1], y[j], z[i + 1][j]),
                (x[i + 1], y[j + 1], z[i + 1][j + 1]),
                (x[i], y[j + 1], z[i][j + 1]),
            ];
            let mut crossings = Vec::new();
            for k in 0..4 {
                let (ax, ay, az) = corners[k];
                let (bx, by, bz) = corners[(k + 1) % 4];
                if (az < level) != (bz < level) {
                    let t = (level - az) / (bz - az);
                    crossings.push((ax + t * (bx - ax), ay + t * (by - ay)));
                }
            }
            for pair in crossings.chunks_exact(2) {
                out.push((pair[0], pair[1]));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contour_of_a_plane_is_a_straight_line() {
        // z = x on a 3 x 3 grid: the 0.5 contour is x = 0.5 in both cells it crosses
        let x = [0.0, 1.0, 2.0];
        let y = [0.0, 1.0, 2.0];
        let z: Vec<Vec<f64>> = x.iter().map(|&xi| y.iter().map(|_| xi).collect()).collect();
        let segs = contour(&x, &y, &z, 0.5);
        assert_eq!(segs.len(), 2);
        for ((x0, _), (x1, _)) in segs {
            assert_eq!((x0, x1), (0.5, 0.5));
        }
    }
}
