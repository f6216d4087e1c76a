//! The same runs on the 1.9 m2 body the project shipped before the panel van.

use super::Runs;
use super::cells::{f, n, num_of, row, sweep_row};

pub(super) fn render(r: &Runs, out: &mut String) {
    let (c, c19, p, p19) = (&r.capacity, &r.capacity_19, &r.power, &r.power_19);
    out.push_str(
        "## What the 1.9 m2 body gives instead\n\n\
         The body shipped before this change: c_d A 0.60 m2, chosen to hit Table 2's fuel.\n\n\
         | quantity | paper | 4.6 m2 (shipped) | 1.9 m2 |\n|---|---|---|---|\n",
    );
    let s25 = |t: &toml::Table, k: &str| num_of(&sweep_row(t, 25.0)[k]);
    let rows: Vec<(&str, &str, String, String)> = vec![
        (
            "ICE-only fuel, l/100 km",
            "7.5-7.8",
            f(n(c, "ice_only.fuel_l_100km"), 2),
            f(n(c19, "ice_only.fuel_l_100km"), 2),
        ),
        (
            "largest power request of the locus, kW",
            "92",
            f(n(c, "em_requirement.max_power_kw"), 1),
            f(n(c19, "em_requirement.max_power_kw"), 1),
        ),
        (
            "EM, N m at rpm",
            "350 at 2500",
            format!(
                "{} at {}",
                f(n(c, "em.peak_torque_nm"), 1),
                f(n(c, "em.base_speed_rpm"), 0)
            ),
            format!(
                "{} at {}",
                f(n(c19, "em.peak_torque_nm"), 1),
                f(n(c19, "em.base_speed_rpm"), 0)
            ),
        ),
        (
            "top speed, km/h",
            "150",
            f(n(c, "ev_performance.top_speed_kmh"), 1),
            f(n(c19, "ev_performance.top_speed_kmh"), 1),
        ),
        (
            "R_CDA at 25 kWh, km",
            "46.31",
            f(s25(c, "r_cda_km"), 2),
            f(s25(c19, "r_cda_km"), 2),
        ),
        (
            "phi at 25 kWh",
            "0.73",
            f(s25(c, "utility_factor_r_cda"), 3),
            f(s25(c19, "utility_factor_r_cda"), 3),
        ),
        (
            "FC_CS at 25 kWh, l/100 km",
            "6.74",
            f(s25(c, "fc_cs_l_100km"), 2),
            f(s25(c19, "fc_cs_l_100km"), 2),
        ),
        (
            "capacity for 48 g/km, kWh",
            "25",
            f(n(c, "battery.capacity_kwh"), 2),
            f(n(c19, "battery.capacity_kwh"), 2),
        ),
        (
            "MHEV EM for 90 %, kW at rpm",
            "24 at 1500",
            format!(
                "{} at {}",
                f(n(p, "em.max_power_kw"), 0),
                f(n(p, "em.base_speed_rpm"), 0)
            ),
            format!(
                "{} at {}",
                f(n(p19, "em.max_power_kw"), 0),
                f(n(p19, "em.base_speed_rpm"), 0)
            ),
        ),
        (
            "MHEV fuel saving, %",
            "about 17",
            f(100.0 * n(p, "chosen.fuel_saving"), 1),
            f(100.0 * n(p19, "chosen.fuel_saving"), 1),
        ),
        (
            "MHEV SoC peak to peak, %",
            "about 8",
            f(100.0 * n(p, "chosen.soc_peak_to_peak"), 1),
            f(100.0 * n(p19, "chosen.soc_peak_to_peak"), 1),
        ),
    ];
    for (q, paper, van, saloon) in rows {
        out.push_str(&row(&[q, paper, &van, &saloon]));
    }
}
