//! Bad `[body]` and `[body.road_load]` values: the mass, the wheel, and the two road-load
//! forms (exactly one, each complete, each value in its range).

use super::{At, SpecCase, spec_case};

#[test]
fn negative_mass() {
    spec_case(SpecCase::new(
        "mass_kg = 3000.0",
        "mass_kg = -3000.0",
        "body.mass_kg",
        "must be in [50, 100000]",
    ));
}

#[test]
fn zero_wheel_radius() {
    spec_case(SpecCase::new(
        "wheel_radius_m = 0.35",
        "wheel_radius_m = 0.0",
        "body.wheel_radius_m",
        "must be in [0.1, 2]",
    ));
}

#[test]
fn negative_frontal_area() {
    spec_case(SpecCase::new(
        "frontal_area_m2 = 4.6",
        "frontal_area_m2 = -4.6",
        "body.frontal_area_m2",
        "-4.6 is out of range: must be in [0.3, 20]",
    ));
}

/// Both road-load forms' names, as every road-load form error gives them.
const ROAD_LOAD_FORMS: &str = "give exactly one road-load form: either `drag_coefficient`, `frontal_area_m2` and `rolling_resistance` (with `air_density_kg_m3`), or a `[body.road_load]` table with `f0_n`, `f1_n_per_kmh`, `f2_n_per_kmh2` and `test_mass_kg`";

/// The shipped body's coefficients (as `validate` prints them, rounded) before `[transmission]`.
const ROAD_LOAD_TABLE: &str = "\n[body.road_load]\nf0_n = 382.59\nf1_n_per_kmh = 0.0\nf2_n_per_kmh2 = 0.0673\ntest_mass_kg = 3000.0\n\n[transmission]\n";

/// The rest of the shipped body's c_d, A and k_r form, after `drag_coefficient` is removed.
const REST_OF_DRAG_AND_ROLLING: [(&str, &str); 2] = [
    ("frontal_area_m2 = 4.6", ""),
    ("rolling_resistance = 0.013", ""),
];

#[test]
fn both_road_load_forms() {
    for says in [
        "both forms are given (`body.drag_coefficient` and `[body.road_load]`)",
        ROAD_LOAD_FORMS,
    ] {
        spec_case(
            SpecCase::new(
                "\n[transmission]\n",
                ROAD_LOAD_TABLE,
                "body.road_load",
                says,
            )
            .at(At::Text("[body.road_load]")),
        );
    }
}

#[test]
fn neither_road_load_form() {
    for says in ["no road load", ROAD_LOAD_FORMS] {
        spec_case(
            SpecCase::new("drag_coefficient = 0.316", "", "body", says)
                .at(At::Text("[body]"))
                .also(REST_OF_DRAG_AND_ROLLING.to_vec()),
        );
    }
}

#[test]
fn part_of_the_drag_and_rolling_form() {
    spec_case(
        SpecCase::new(
            "frontal_area_m2 = 4.6",
            "",
            "body.frontal_area_m2",
            ROAD_LOAD_FORMS,
        )
        .at(At::Text("[body]")),
    );
}

#[test]
fn drag_and_rolling_form_without_air_density() {
    spec_case(
        SpecCase::new(
            "air_density_kg_m3 = 1.2",
            "",
            "body.air_density_kg_m3",
            "missing: the drag_coefficient form needs the air density",
        )
        .at(At::Text("[body]")),
    );
}

#[test]
fn air_density_with_road_load_coefficients() {
    let mut more = REST_OF_DRAG_AND_ROLLING.to_vec();
    more.push(("\n[transmission]\n", ROAD_LOAD_TABLE));
    spec_case(
        SpecCase::new(
            "drag_coefficient = 0.316",
            "",
            "body.air_density_kg_m3",
            "1.2 is not used with `[body.road_load]`",
        )
        .at(At::Text("air_density_kg_m3 = 1.2"))
        .also(more),
    );
}

#[test]
fn road_load_coefficients_out_of_range() {
    for (from, to, field, says) in [
        (
            "f2_n_per_kmh2 = 0.0673",
            "f2_n_per_kmh2 = 0.0",
            "body.road_load.f2_n_per_kmh2",
            "0 is out of range: must be in (0, 1]",
        ),
        (
            "f0_n = 382.59",
            "f0_n = -382.59",
            "body.road_load.f0_n",
            "-382.59 is out of range: must be in (0, 100000]",
        ),
        (
            "test_mass_kg = 3000.0",
            "test_mass_kg = 0.0",
            "body.road_load.test_mass_kg",
            "0 is out of range: must be in [50, 100000]",
        ),
        // f0 - f1^2 / 4 f2 < 0: the road load would be negative around 300 km/h.
        (
            "f1_n_per_kmh = 0.0",
            "f1_n_per_kmh = -40.0",
            "body.road_load.f1_n_per_kmh",
            "above -2 sqrt(f0 f2) = -10.1486, so that the road load stays positive",
        ),
    ] {
        let mut more = REST_OF_DRAG_AND_ROLLING.to_vec();
        more.extend([
            ("air_density_kg_m3 = 1.2", ""),
            ("\n[transmission]\n", ROAD_LOAD_TABLE),
            (from, to),
        ]);
        spec_case(
            SpecCase::new("drag_coefficient = 0.316", "", field, says)
                .at(At::Text(to))
                .also(more),
        );
    }
}

#[test]
fn negative_rolling_resistance() {
    spec_case(SpecCase::new(
        "rolling_resistance = 0.013",
        "rolling_resistance = -0.013",
        "body.rolling_resistance",
        "-0.013 is out of range: must be in [0, 0.1]",
    ));
}
