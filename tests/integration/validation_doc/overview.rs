//! The opening argument and Table 2: the vehicle and its ICE-only WLTC.

use std::fmt::Write as _;

use super::cells::{HEAD, band, f, n, num_of, row, sweep_row};
use super::{Runs, TABLE_4};

pub(super) fn argument(r: &Runs, out: &mut String) {
    let (c, c19) = (&r.capacity, &r.capacity_19);
    let wheel_kwh = n(&r.ice, "cycle.wheel_traction_kwh");
    // Eq. 9's eta_ICE,max = 0.4 at every step, the best gear (0.985 x 0.98), 300 W / 0.6.
    let bound = (wheel_kwh * 3.6e6 / (0.985 * 0.98) + 300.0 / 0.6 * 1800.0)
        / (0.4 * 43e6)
        / 0.832
        / n(&r.ice, "cycle.distance_km")
        * 100.0;
    let ranges: Vec<f64> = TABLE_4
        .iter()
        .map(|p| 100.0 * (n(sweep_row(c, p[0]), "r_cda_km") / p[5] - 1.0))
        .collect();
    let span = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        format!("{lo:+.1} to {hi:+.1} %")
    };
    let ranges_19: Vec<f64> = TABLE_4
        .iter()
        .map(|p| 100.0 * (n(sweep_row(c19, p[0]), "r_cda_km") / p[5] - 1.0))
        .collect();
    // Battery energy per km the range implies: the 95-25 % window over R_CDA at 25 kWh.
    let wh_km = |r_cda: f64| 0.70 * 25e3 / r_cda;
    writeln!(
        out,
        "## The argument\n\n\
         The paper's vehicle (3000 kg, c_d 0.316, a 2.3 l 101 kW / 350 N m diesel, an 8-speed \
         automatic, 0.35 m wheels) is a large van. Three of the paper's results depend only on \
         the road load and the driveline, and at a van's 4.6 m2 all three agree with it, where the \
         1.9 m2 body (c_d A 0.60 m2, fitted to Table 2's fuel) misses them:\n\n\
         - the EM the ICE-only WLTC locus asks for: {} kW (paper 92 kW; 1.9 m2: {} kW);\n\
         - the pure-electric top speed with that EM: {} km/h (paper about 150; 1.9 m2: {} km/h);\n\
         - the charge-depleting range of Table 4: R_CDA {} of every row (1.9 m2: {}); at 25 kWh the \
         range implies {} Wh/km from the battery (the 95-25 % window over R_CDA; paper {} Wh/km, \
         1.9 m2 {} Wh/km).\n\n\
         Table 2's 7.5-7.8 l/100 km (and Table 4's FC_CS of 6.5-6.9) cannot hold at that road \
         load. The van's WLTC class 3b asks {} kWh at the wheels (GTR 15's E_cycle, checked by hand \
         in the tests); with eq. 9's eta_ICE,max = 0.4 at every step, the best gear's driveline \
         (0.985 x 0.98) and the 300 W auxiliaries, the cycle still needs {} l/100 km. The tool \
         gives {} l/100 km. Table 2's figure is the manufacturer's declared one, and the paper \
         does not give its test basis. An engineer calibrating a model follows the mechanics, \
         not a declared fuel figure: the shipped vehicles do, and no number in them is tuned to a \
         paper fuel figure.\n",
        f(n(c, "em_requirement.max_power_kw"), 1),
        f(n(c19, "em_requirement.max_power_kw"), 1),
        f(n(c, "ev_performance.top_speed_kmh"), 0),
        f(n(c19, "ev_performance.top_speed_kmh"), 0),
        span(&ranges),
        span(&ranges_19),
        f(wh_km(n(sweep_row(c, 25.0), "r_cda_km")), 0),
        f(wh_km(46.31), 0),
        f(wh_km(n(sweep_row(c19, 25.0), "r_cda_km")), 0),
        f(wheel_kwh, 3),
        f(bound, 2),
        f(n(&r.ice, "cycle.fuel_l_100km"), 2),
    )
    .unwrap();
}

pub(super) fn table_2(r: &Runs, out: &mut String) {
    let v = hevsize::spec::load(&crate::shipped_vehicle("p2_phev")).unwrap();
    let (power_w, peak) = v.engine.rated_points();
    let rpm = hevsize::powertrain::RPM_TO_RAD_S;
    let i = &r.ice;
    out.push_str("## Table 2: the vehicle and its ICE-only WLTC\n\n");
    out.push_str(HEAD);
    let given = "used as given";
    for (q, paper, ours, reason) in [
        ("mass, kg", "3000", f(v.body.mass_kg, 0), given),
        (
            "drag coefficient",
            "0.316",
            "0.316".to_string(),
            "used as given: a closed panel van's (Sprinter NCV3 0.32, Crafter 0.33)",
        ),
        (
            "frontal area, m2",
            "not given",
            "4.6".to_string(),
            "a 3.0-3.5 t panel van's (vehicle file)",
        ),
        (
            "c_d A, m2",
            "not given",
            f(v.body.road_load.drag_area_m2(1.2), 3),
            "the 1.9 m2 body had 0.600",
        ),
        (
            "rolling resistance",
            "0.013",
            f(v.body.road_load.f0_n / (v.body.mass_kg * 9.81), 3),
            given,
        ),
        (
            "wheel radius, m",
            "0.35",
            f(v.body.wheel_radius_m, 2),
            given,
        ),
        (
            "gear ratios",
            "4.55, 2.96, 2.07, 1.69, 1.27, 1, 0.85, 0.65",
            format!("{:?}", v.transmission.gear_ratios),
            given,
        ),
        (
            "final drive",
            "3.62",
            f(v.transmission.final_drive_ratio, 2),
            given,
        ),
        (
            "engine power, kW",
            "101",
            f(power_w / 1e3, 1),
            "the OM611 map scaled by 350/308, capped at 101 kW",
        ),
        (
            "engine peak torque, N m at rpm",
            "350 at 2000",
            format!("{} at {}", f(peak.1, 1), f(peak.0 / rpm, 0)),
            "as above",
        ),
    ] {
        out.push_str(&row(&[q, paper, &ours, "", reason]));
    }
    let fuel = n(i, "cycle.fuel_l_100km");
    let co2 = n(i, "cycle.co2_g_km");
    let declared = "Table 2 is the manufacturer's declared figure (test basis not given); at the van's road load it cannot hold (see the argument)";
    out.push_str(&row(&[
        "ICE-only fuel, l/100 km",
        "7.5-7.8",
        &f(fuel, 2),
        &band(fuel, 7.5, 7.8),
        declared,
    ]));
    out.push_str(&row(&[
        "ICE-only CO2, g/km",
        "198-206",
        &f(co2, 1),
        &band(co2, 198.0, 206.0),
        "2640 g/l times the fuel, as the paper's own pair implies",
    ]));
    for p in i["phases"].as_array().unwrap() {
        let p = p.as_table().unwrap();
        out.push_str(&row(&[
            &format!("{} phase, l/100 km", p["name"].as_str().unwrap()),
            "not given",
            &f(num_of(&p["fuel_l_100km"]), 2),
            "",
            "",
        ]));
    }
    out.push('\n');
}
