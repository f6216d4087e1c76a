//! Bad spec files as a whole: TOML syntax, types, unknown and missing fields, a newer schema.

use super::{At, SpecCase, spec_case};

#[test]
fn malformed_toml() {
    spec_case(
        SpecCase::new(
            "wheel_radius_m = 0.35",
            "wheel_radius_m 0.35",
            "wheel_radius_m",
            "expected `=`",
        )
        .at(At::InReplacement("0.35")),
    );
}

#[test]
fn string_for_a_number() {
    // A type error is reported by the TOML reader: the key shows in the quoted source line.
    spec_case(SpecCase::new(
        "mass_kg = 3000.0",
        "mass_kg = \"3000\"",
        "mass_kg",
        "invalid type: string",
    ));
}

#[test]
fn unknown_field() {
    spec_case(SpecCase::new(
        "rolling_resistance = 0.013",
        "rolling_resistnce = 0.013",
        "rolling_resistnce",
        "unknown field `rolling_resistnce`",
    ));
}

#[test]
fn missing_field() {
    spec_case(
        SpecCase::new(
            "soc_max = 0.80                   # assumed, as soc_min\n",
            "",
            "soc_max",
            "missing field `soc_max`",
        )
        .at(At::Text("[battery]")),
    );
}

#[test]
fn newer_schema_version() {
    spec_case(SpecCase::new(
        "schema_version = 1",
        "schema_version = 99",
        "schema_version",
        "schema version 99 is not one this hevsize reads",
    ));
}

#[test]
fn a_number_or_a_string_for_a_yes_or_no_field() {
    // `battery.grid_chargeable` is a TOML boolean: the message says which two values are valid.
    for to in ["grid_chargeable = 1", "grid_chargeable = \"yes\""] {
        spec_case(SpecCase::new(
            "grid_chargeable = false",
            to,
            "battery.grid_chargeable",
            "expected a boolean: valid are `true` and `false`, unquoted",
        ));
    }
}
