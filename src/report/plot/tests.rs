//! Tests of the chart: legend, ticks, heat map and colour bar.

use super::text::{tick_label, ticks};
use super::*;

#[test]
fn chart_renders_deterministic_svg() {
    let mut c = Chart::new("t", "x", "y", (0.0, 10.0), (0.0, 1.0));
    c.line(&[(0.0, 0.0), (10.0, 1.0)], PALETTE[0], "a");
    let a = c.render();
    assert!(a.starts_with("<svg") && a.ends_with("</svg>\n"));
    assert!(a.contains("polyline") && !a.contains("NaN"));
    assert_eq!(a, c.render());
}

#[test]
fn an_empty_label_makes_no_legend_entry() {
    let mut c = Chart::new("t", "x", "y", (0.0, 10.0), (0.0, 1.0));
    c.line(&[(0.0, 0.0), (10.0, 1.0)], PALETTE[0], "");
    assert!(!c.render().contains("class=\"legend\""));
}

#[test]
fn ticks_fall_on_round_steps_inside_the_range() {
    // span 10: step 2 (10 / 6 = 1.67 rounds to 2)
    assert_eq!(ticks(0.0, 10.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
    // span 0.35: step 0.05, and -0.05 is on the range's edge
    let labels: Vec<String> = ticks(-0.05, 0.3)
        .into_iter()
        .map(|v| tick_label(v, 0.05))
        .collect();
    assert_eq!(
        labels,
        [
            "-0.05", "0.00", "0.05", "0.10", "0.15", "0.20", "0.25", "0.30"
        ]
    );
}

#[test]
fn a_heat_map_brings_its_colour_bar() {
    let mut c = Chart::new("t", "x", "y", (0.0, 1.0), (0.0, 1.0));
    c.heat(&[(0.0, 1.0, 0.0, 1.0, 5.0)], (0.0, 10.0), "v (kWh)");
    let s = c.render();
    assert!(s.contains("class=\"colour-bar\"") && s.contains(">v (kWh)</text>"));
    // the cell is the scale's middle colour, and clipped to the plot area
    assert!(s.contains(&colour::shade(0.5)) && s.contains("clip-path=\"url(#plot0)\""));
}
