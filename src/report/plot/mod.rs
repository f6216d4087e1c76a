//! Small SVG charts (no fonts or system libraries needed): line and scatter series, heat maps
//! with their colour bar, contour lines, markers and marker lines on linear axes with ticks,
//! panels stacked in one figure ([`stack`]) and horizontal bar charts ([`bars`]). Output is
//! deterministic text.
//!
//! A chart's data are drawn in plot-area pixels and clipped to the plot area; the legend sits
//! in rows between the title and the plot so that it never covers data, and a colour bar, when
//! a heat map carries a value, to the right of the plot.

pub mod bars;
mod cloud;
pub mod colour;
mod contour;
mod marks;
mod text;

use std::fmt::Write;

pub use contour::contour;

use crate::precision::Fixed;

/// A pixel coordinate as the figures write it, to a hundredth of a pixel (`{:.2}`'s text).
fn px2(v: f64) -> Fixed {
    Fixed(v, 2)
}
use text::{drawable, esc, nice_step, text_w, tick_label, ticks, title_extra_h, title_text};

const PLOT_W: f64 = 620.0;
const LEFT: f64 = 75.0;
const RIGHT: f64 = 25.0;
/// Room for the colour bar, its ticks (up to five characters) and its label.
const BAR_ROOM: f64 = 100.0;
const TITLE_H: f64 = 34.0;
const LEGEND_ROW_H: f64 = 16.0;
const BOTTOM: f64 = 48.0;
/// Plot-area height of a chart on its own.
pub const PLOT_H: f64 = 340.0;

/// A line segment between two points in data units.
pub type Segment = ((f64, f64), (f64, f64));

/// Colours for series, in order.
pub const PALETTE: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];

/// How a legend entry shows its series.
#[derive(Clone, Copy)]
enum Swatch {
    Line,
    /// A marker line.
    Dashed,
    Dot,
    Ring,
    Marker,
}

/// A chart being built.
pub struct Chart {
    title: String,
    x_label: String,
    y_label: String,
    x: (f64, f64),
    y: (f64, f64),
    plot_h: f64,
    /// Clipped to the plot area.
    body: String,
    /// Drawn over the plot area unclipped: marker-line labels and markers.
    overlay: String,
    legend: Vec<(String, String, Swatch)>,
    colour_bar: Option<(String, colour::Scale)>,
}

impl Chart {
    pub fn new(title: &str, x_label: &str, y_label: &str, x: (f64, f64), y: (f64, f64)) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x: drawable(x),
            y: drawable(y),
            plot_h: PLOT_H,
            body: String::new(),
            overlay: String::new(),
            legend: Vec::new(),
            colour_bar: None,
        }
    }

    /// The same chart with a plot area `plot_h` pixels high (for panels of a [`stack`]);
    /// call before drawing.
    pub fn with_plot_height(mut self, plot_h: f64) -> Self {
        self.plot_h = plot_h;
        self
    }

    fn px(&self, x: f64) -> f64 {
        (x - self.x.0) / (self.x.1 - self.x.0) * PLOT_W
    }

    fn py(&self, y: f64) -> f64 {
        self.plot_h - (y - self.y.0) / (self.y.1 - self.y.0) * self.plot_h
    }

    fn legend_entry(&mut self, label: &str, colour: &str, swatch: Swatch) {
        if !label.is_empty() {
            self.legend.push((label.into(), colour.into(), swatch));
        }
    }

    /// The finite points in plot pixels, as an SVG `points` list.
    fn pixels(&self, points: &[(f64, f64)]) -> String {
        let mut d = String::with_capacity(16 * points.len());
        let finite = points.iter().filter(|p| p.0.is_finite() && p.1.is_finite());
        for (k, &(x, y)) in finite.enumerate() {
            let gap = if k == 0 { "" } else { " " };
            let _ = write!(d, "{gap}{},{}", px2(self.px(x)), px2(self.py(y)));
        }
        d
    }

    /// A polyline through the points (no legend entry when `label` is empty).
    pub fn line(&mut self, points: &[(f64, f64)], colour: &str, label: &str) -> &mut Self {
        let _ = writeln!(
            self.body,
            r#"<polyline fill="none" stroke="{colour}" stroke-width="1.8" points="{}"/>"#,
            self.pixels(points)
        );
        self.legend_entry(label, colour, Swatch::Line);
        self
    }

    /// A polyline with a marker on each point.
    pub fn line_marked(&mut self, points: &[(f64, f64)], colour: &str, label: &str) -> &mut Self {
        self.line(points, colour, label);
        for &(x, y) in points {
            let _ = writeln!(
                self.body,
                r#"<circle cx="{}" cy="{}" r="3.5" fill="{colour}" stroke="white" stroke-width="0.8"/>"#,
                px2(self.px(x)),
                px2(self.py(y))
            );
        }
        self
    }

    /// Open rings at the points, e.g. a second series lying on a first.
    pub fn rings(&mut self, points: &[(f64, f64)], colour: &str, label: &str) -> &mut Self {
        for &(x, y) in points {
            let _ = writeln!(
                self.body,
                r#"<circle cx="{}" cy="{}" r="6" fill="none" stroke="{colour}" stroke-width="1.8"/>"#,
                px2(self.px(x)),
                px2(self.py(y))
            );
        }
        self.legend_entry(label, colour, Swatch::Ring);
        self
    }

    /// A large diamond with a white outline at one point, e.g. a chosen design.
    pub fn marker(&mut self, (x, y): (f64, f64), colour: &str, label: &str) -> &mut Self {
        let (px, py) = (self.px(x), self.py(y));
        let _ = writeln!(
            self.overlay,
            r#"<path class="marker" d="M{:.2},{py:.2} L{px:.2},{:.2} L{:.2},{py:.2} L{px:.2},{:.2} Z" fill="{colour}" stroke="white" stroke-width="1.5"/>"#,
            px - 8.0,
            py - 8.0,
            px + 8.0,
            py + 8.0
        );
        self.legend_entry(label, colour, Swatch::Marker);
        self
    }

    /// Filled rectangles `(x0, x1, y0, y1, value)`, coloured by the value on the scale `range`,
    /// with a colour bar named `label` (quantity and unit).
    pub fn heat(
        &mut self,
        cells: &[(f64, f64, f64, f64, f64)],
        range: (f64, f64),
        label: &str,
    ) -> &mut Self {
        self.heat_within(cells, range, label, &[])
    }

    /// As [`Chart::heat`] on `scale` (a range, or a [`colour::Scale`] that says which end is
    /// dark and which is clamped), the cells clipped to the polygon `outline` (data units), e.g.
    /// a map to its envelope; an empty outline clips to the plot area only. One outlined heat
    /// map per figure (the clip path's id is fixed).
    pub fn heat_within(
        &mut self,
        cells: &[(f64, f64, f64, f64, f64)],
        scale: impl Into<colour::Scale>,
        label: &str,
        outline: &[(f64, f64)],
    ) -> &mut Self {
        let scale = scale.into();
        if !outline.is_empty() {
            let _ = writeln!(
                self.body,
                r#"<clipPath id="outline"><polygon points="{}"/></clipPath><g clip-path="url(#outline)">"#,
                self.pixels(outline)
            );
        }
        // about 90 bytes a cell
        self.body.reserve(96 * cells.len());
        for &(x0, x1, y0, y1, v) in cells.iter().filter(|c| c.4.is_finite()) {
            // a hair of overlap so that neighbouring cells leave no seam
            let _ = writeln!(
                self.body,
                r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{}"/>"#,
                px2(self.px(x0)),
                px2(self.py(y1)),
                px2(self.px(x1) - self.px(x0) + 0.4),
                px2(self.py(y0) - self.py(y1) + 0.4),
                scale.colour(v)
            );
        }
        if !outline.is_empty() {
            self.body.push_str("</g>\n");
        }
        self.colour_bar = Some((label.into(), scale));
        self
    }

    /// Line segments, e.g. contour pieces.
    pub fn segments(&mut self, segments: &[Segment], colour: &str, label: &str) -> &mut Self {
        for &((x0, y0), (x1, y1)) in segments {
            let _ = writeln!(
                self.body,
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{colour}" stroke-width="2"/>"#,
                px2(self.px(x0)),
                px2(self.py(y0)),
                px2(self.px(x1)),
                px2(self.py(y1))
            );
        }
        self.legend_entry(label, colour, Swatch::Line);
        self
    }

    /// A dashed vertical marker line, named in the legend (never over the data or another
    /// line's label).
    pub fn vline(&mut self, x: f64, colour: &str, label: &str) -> &mut Self {
        let px = self.px(x);
        let _ = writeln!(
            self.body,
            r#"<line x1="{px:.2}" y1="0" x2="{px:.2}" y2="{:.2}" stroke="{colour}" stroke-width="1.3" stroke-dasharray="5,4"/>"#,
            self.plot_h
        );
        self.legend_entry(label, colour, Swatch::Dashed);
        self
    }

    /// A dashed horizontal marker line with a legend entry.
    pub fn hline(&mut self, y: f64, colour: &str, label: &str) -> &mut Self {
        let py = self.py(y);
        let _ = writeln!(
            self.body,
            r#"<line x1="0" y1="{py:.2}" x2="{PLOT_W}" y2="{py:.2}" stroke="{colour}" stroke-width="1.3" stroke-dasharray="5,4"/>"#
        );
        self.legend_entry(label, colour, Swatch::Dashed);
        self
    }

    fn width(&self) -> f64 {
        LEFT + PLOT_W
            + if self.colour_bar.is_some() {
                BAR_ROOM
            } else {
                RIGHT
            }
    }

    /// Legend rows: `(x, row)` of each entry.
    fn legend_layout(&self) -> Vec<(f64, usize)> {
        let (mut x, mut row) = (LEFT, 0);
        self.legend
            .iter()
            .map(|(label, _, _)| {
                let w = 20.0 + text_w(label, 11.0) + 16.0;
                if x + w > LEFT + PLOT_W && x > LEFT {
                    (x, row) = (LEFT, row + 1);
                }
                let at = (x, row);
                x += w;
                at
            })
            .collect()
    }

    fn height(&self) -> f64 {
        let rows = self.legend_layout().last().map_or(0, |&(_, r)| r + 1);
        TITLE_H
            + title_extra_h(&self.title)
            + LEGEND_ROW_H * rows as f64
            + 6.0
            + self.plot_h
            + BOTTOM
    }

    /// The chart's elements with its top at `top`, with `id` naming its clip path.
    fn render_at(&self, top: f64, id: usize) -> String {
        let mut s = String::with_capacity(self.rendered_len());
        s.push_str(&title_text(LEFT + PLOT_W / 2.0, top + 20.0, &self.title));
        let top = top + title_extra_h(&self.title);
        let layout = self.legend_layout();
        let rows = layout.last().map_or(0, |&(_, r)| r + 1);
        for ((label, colour, swatch), &(x, row)) in self.legend.iter().zip(&layout) {
            let y = top + TITLE_H + LEGEND_ROW_H * row as f64 + 6.0;
            let _ = match swatch {
                Swatch::Line => write!(
                    s,
                    r#"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}" stroke-width="2.5"/>"#,
                    x + 16.0
                ),
                Swatch::Dashed => write!(
                    s,
                    r#"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}" stroke-width="1.8" stroke-dasharray="5,3"/>"#,
                    x + 16.0
                ),
                Swatch::Dot => write!(
                    s,
                    r#"<circle cx="{:.1}" cy="{y:.1}" r="4" fill="{colour}"/>"#,
                    x + 8.0
                ),
                Swatch::Ring => write!(
                    s,
                    r#"<circle cx="{:.1}" cy="{y:.1}" r="5" fill="none" stroke="{colour}" stroke-width="1.8"/>"#,
                    x + 8.0
                ),
                Swatch::Marker => write!(
                    s,
                    r#"<path d="M{:.1},{y:.1} l6,-6 l6,6 l-6,6 Z" fill="{colour}"/>"#,
                    x + 2.0
                ),
            };
            let _ = writeln!(
                s,
                r#"<text class="legend" x="{:.1}" y="{:.1}" font-size="11">{}</text>"#,
                x + 20.0,
                y + 4.0,
                esc(label)
            );
        }
        let y1 = top + TITLE_H + LEGEND_ROW_H * rows as f64 + 6.0;
        let y0 = y1 + self.plot_h;
        let _ = writeln!(
            s,
            r#"<clipPath id="plot{id}"><rect width="{PLOT_W}" height="{:.2}"/></clipPath>"#,
            self.plot_h
        );
        let _ = writeln!(
            s,
            r#"<g transform="translate({LEFT} {y1:.2})"><g clip-path="url(#plot{id})">"#
        );
        s.push_str(&self.body);
        s.push_str("</g>\n");
        s.push_str(&self.overlay);
        s.push_str("</g>\n");
        let (x0, x1) = (LEFT, LEFT + PLOT_W);
        let _ = writeln!(
            s,
            r#"<rect x="{x0:.2}" y="{y1:.2}" width="{PLOT_W}" height="{:.2}" fill="none" stroke="black"/>"#,
            self.plot_h
        );
        let step = nice_step(self.x.1 - self.x.0);
        for v in ticks(self.x.0, self.x.1) {
            let p = LEFT + self.px(v);
            let _ = writeln!(
                s,
                r#"<line x1="{p:.2}" y1="{y0:.2}" x2="{p:.2}" y2="{:.2}" stroke="black"/><text x="{p:.2}" y="{:.2}" font-size="11" text-anchor="middle">{}</text>"#,
                y0 + 5.0,
                y0 + 18.0,
                tick_label(v, step)
            );
        }
        let step = nice_step(self.y.1 - self.y.0);
        for v in ticks(self.y.0, self.y.1) {
            let p = y1 + self.py(v);
            let _ = writeln!(
                s,
                r#"<line x1="{:.2}" y1="{p:.2}" x2="{x0:.2}" y2="{p:.2}" stroke="black"/><text x="{:.2}" y="{:.2}" font-size="11" text-anchor="end">{}</text>"#,
                x0 - 5.0,
                x0 - 8.0,
                p + 4.0,
                tick_label(v, step)
            );
        }
        let _ = writeln!(
            s,
            r#"<text class="x-label" x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"#,
            (x0 + x1) / 2.0,
            y0 + 36.0,
            esc(&self.x_label)
        );
        let mid = (y0 + y1) / 2.0;
        let _ = writeln!(
            s,
            r#"<text class="y-label" x="18" y="{mid:.1}" font-size="12" text-anchor="middle" transform="rotate(-90 18 {mid:.1})">{}</text>"#,
            esc(&self.y_label)
        );
        if let Some((label, scale)) = &self.colour_bar {
            s.push_str(&colour::bar(x1 + 14.0, (y1, y0), scale, label));
        }
        s
    }

    /// About the length of [`Chart::render_at`]'s text: its elements and, at most, its frame,
    /// ticks, legend and colour bar, so that the text is allocated once.
    fn rendered_len(&self) -> usize {
        self.body.len() + self.overlay.len() + 8192 + 256 * self.legend.len()
    }

    /// The finished SVG document.
    pub fn render(&self) -> String {
        stack(std::slice::from_ref(self))
    }
}

fn svg_open(w: f64, h: f64) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"sans-serif\">\n<rect width=\"{w:.0}\" height=\"{h:.0}\" fill=\"white\"/>\n"
    )
}

/// Charts one above the other in one SVG document, e.g. panels sharing an x axis.
pub fn stack(charts: &[Chart]) -> String {
    let w = charts.iter().map(Chart::width).fold(0.0, f64::max);
    let h: f64 = charts.iter().map(Chart::height).sum();
    let mut s = svg_open(w, h);
    s.reserve(charts.iter().map(Chart::rendered_len).sum::<usize>() + 8);
    let mut top = 0.0;
    for (id, c) in charts.iter().enumerate() {
        s.push_str(&c.render_at(top, id));
        top += c.height();
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests;
