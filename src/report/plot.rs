//! Small SVG charts (no fonts or system libraries needed): line and scatter series, heat maps,
//! contour lines and marker lines, on linear axes with ticks. Output is deterministic text.

use std::fmt::Write;

const WIDTH: f64 = 720.0;
const HEIGHT: f64 = 460.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 55.0;

/// A line segment between two points in data units.
pub type Segment = ((f64, f64), (f64, f64));

/// Colours for series, in order.
pub const PALETTE: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];

/// A chart being built.
pub struct Chart {
    title: String,
    x_label: String,
    y_label: String,
    x: (f64, f64),
    y: (f64, f64),
    body: String,
    legend: Vec<(String, String)>,
}

fn nice_step(span: f64) -> f64 {
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let n = raw / mag;
    mag * if n < 1.5 {
        1.0
    } else if n < 3.5 {
        2.0
    } else if n < 7.5 {
        5.0
    } else {
        10.0
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Chart {
    pub fn new(title: &str, x_label: &str, y_label: &str, x: (f64, f64), y: (f64, f64)) -> Self {
        let widen = |(a, b): (f64, f64)| if b > a { (a, b) } else { (a - 1.0, a + 1.0) };
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x: widen(x),
            y: widen(y),
            body: String::new(),
            legend: Vec::new(),
        }
    }

    fn px(&self, x: f64) -> f64 {
        LEFT + (x - self.x.0) / (self.x.1 - self.x.0) * (WIDTH - LEFT - RIGHT)
    }

    fn py(&self, y: f64) -> f64 {
        HEIGHT - BOTTOM - (y - self.y.0) / (self.y.1 - self.y.0) * (HEIGHT - TOP - BOTTOM)
    }

    /// A polyline through the points.
    pub fn line(&mut self, points: &[(f64, f64)], colour: &str, label: &str) -> &mut Self {
        let d: Vec<String> = points
            .iter()
            .map(|&(x, y)| format!("{:.2},{:.2}", self.px(x), self.py(y)))
            .collect();
        let _ = writeln!(
            self.body,
            r#"<polyline fill="none" stroke="{colour}" stroke-width="1.5" points="{}"/>"#,
            d.join(" ")
        );
        self.legend.push((label.into(), colour.into()));
        self
    }

    /// Small circles at the points.
    pub fn scatter(&mut self, points: &[(f64, f64)], colour: &str, label: &str) -> &mut Self {
        for &(x, y) in points {
            let _ = writeln!(
                self.body,
                r#"<circle cx="{:.2}" cy="{:.2}" r="2" fill="{colour}" fill-opacity="0.6"/>"#,
                self.px(x),
                self.py(y)
            );
        }
        self.legend.push((label.into(), colour.into()));
        self
    }

    /// Filled rectangles `(x0, x1, y0, y1, value in [0, 1])`, shaded from pale to dark blue.
    pub fn heat(&mut self, cells: &[(f64, f64, f64, f64, f64)]) -> &mut Self {
        for &(x0, x1, y0, y1, v) in cells {
            let v = v.clamp(0.0, 1.0);
            let (r, g, b) = (255.0 - 225.0 * v, 255.0 - 160.0 * v, 255.0 - 75.0 * v);
            let _ = writeln!(
                self.body,
                r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="rgb({:.0},{:.0},{:.0})"/>"#,
                self.px(x0),
                self.py(y1),
                self.px(x1) - self.px(x0),
                self.py(y0) - self.py(y1),
                r,
                g,
                b
            );
        }
        self
    }

    /// Line segments, e.g. contour pieces.
    pub fn segments(&mut self, segments: &[Segment], colour: &str, label: &str) -> &mut Self {
        for &((x0, y0), (x1, y1)) in segments {
            let _ = writeln!(
                self.body,
                r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{colour}" stroke-width="1.2"/>"#,
                self.px(x0),
                self.py(y0),
                self.px(x1),
                self.py(y1)
            );
        }
        if !label.is_empty() {
            self.legend.push((label.into(), colour.into()));
        }
        self
    }

    /// A dashed vertical marker line with a label.
    pub fn vline(&mut self, x: f64, colour: &str, label: &str) -> &mut Self {
        let px = self.px(x);
        let _ = writeln!(
            self.body,
            r#"<line x1="{px:.2}" y1="{:.2}" x2="{px:.2}" y2="{:.2}" stroke="{colour}" stroke-dasharray="5,4"/><text x="{:.2}" y="{:.2}" font-size="11" fill="{colour}">{}</text>"#,
            self.py(self.y.0),
            self.py(self.y.1),
            px + 3.0,
            self.py(self.y.1) + 12.0,
            esc(label)
        );
        self
    }

    /// The finished SVG document.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif">"#
        );
        let _ = writeln!(
            s,
            r#"<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>"#
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="22" font-size="15" text-anchor="middle">{}</text>"#,
            WIDTH / 2.0,
            esc(&self.title)
        );
        s.push_str(&self.body);
        let (x0, x1, y0, y1) = (
            self.px(self.x.0),
            self.px(self.x.1),
            self.py(self.y.0),
            self.py(self.y.1),
        );
        let _ = writeln!(
            s,
            r#"<rect x="{x0:.2}" y="{y1:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="black"/>"#,
            x1 - x0,
            y0 - y1
        );
        for (axis, (lo, hi)) in [(0, self.x), (1, self.y)] {
            let step = nice_step(hi - lo);
            let mut v = (lo / step).ceil() * step;
            while v <= hi + 1e-9 * step.abs() {
                let label = if step >= 1.0 {
                    format!("{v:.0}")
                } else {
                    format!("{v:.*}", (-step.log10().floor()) as usize)
                };
                if axis == 0 {
                    let p = self.px(v);
                    let _ = writeln!(
                        s,
                        r#"<line x1="{p:.2}" y1="{y0:.2}" x2="{p:.2}" y2="{:.2}" stroke="black"/><text x="{p:.2}" y="{:.2}" font-size="11" text-anchor="middle">{label}</text>"#,
                        y0 + 5.0,
                        y0 + 18.0
                    );
                } else {
                    let p = self.py(v);
                    let _ = writeln!(
                        s,
                        r#"<line x1="{:.2}" y1="{p:.2}" x2="{x0:.2}" y2="{p:.2}" stroke="black"/><text x="{:.2}" y="{:.2}" font-size="11" text-anchor="end">{label}</text>"#,
                        x0 - 5.0,
                        x0 - 8.0,
                        p + 4.0
                    );
                }
                v += step;
            }
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"#,
            (x0 + x1) / 2.0,
            HEIGHT - 12.0,
            esc(&self.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text x="16" y="{:.1}" font-size="12" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"#,
            (y0 + y1) / 2.0,
            (y0 + y1) / 2.0,
            esc(&self.y_label)
        );
        for (k, (label, colour)) in self.legend.iter().enumerate() {
            let y = y1 + 16.0 + 15.0 * k as f64;
            let _ = writeln!(
                s,
                r#"<rect x="{:.2}" y="{:.2}" width="10" height="10" fill="{colour}"/><text x="{:.2}" y="{:.2}" font-size="11">{}</text>"#,
                x1 - 170.0,
                y - 9.0,
                x1 - 155.0,
                y,
                esc(label)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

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

    #[test]
    fn chart_renders_deterministic_svg() {
        let mut c = Chart::new("t", "x", "y", (0.0, 10.0), (0.0, 1.0));
        c.line(&[(0.0, 0.0), (10.0, 1.0)], PALETTE[0], "a");
        let a = c.render();
        assert!(a.starts_with("<svg") && a.ends_with("</svg>\n"));
        assert!(a.contains("polyline") && !a.contains("NaN"));
        assert_eq!(a, c.render());
    }
}
