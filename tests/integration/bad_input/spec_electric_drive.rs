//! Bad `[motor]`, `[battery]` and `[ecms]` values: torques and speeds, the pack, the SoC window
//! and the hysteresis bands, the policy, a battery too weak for its machine.

use super::{At, SpecCase, spec_case};

#[test]
fn soc_max_below_soc_min() {
    spec_case(SpecCase::new(
        "soc_max = 0.80",
        "soc_max = 0.20",
        "battery.soc_max",
        "0.2 is out of range",
    ));
}

#[test]
fn soc_initial_outside_the_window() {
    spec_case(SpecCase::new(
        "soc_initial = 0.55",
        "soc_initial = 0.90",
        "battery.soc_initial",
        "inside the SoC window [0.3, 0.8]",
    ));
}

#[test]
fn hysteresis_soc_min_2_below_soc_min_1() {
    spec_case(
        SpecCase::new(
            "soc_min_2 = 0.22",
            "soc_min_2 = 0.19",
            "ecms.hysteresis.soc_min_2",
            "above soc_min_1 (0.2)",
        )
        .phev(),
    );
}

#[test]
fn hysteresis_soc_max_1_below_soc_min_2() {
    spec_case(
        SpecCase::new(
            "soc_max_1 = 0.25",
            "soc_max_1 = 0.21",
            "ecms.hysteresis.soc_max_1",
            "at least soc_min_2 (0.22)",
        )
        .phev(),
    );
}

#[test]
fn hysteresis_soc_max_2_below_soc_max_1() {
    spec_case(
        SpecCase::new(
            "soc_max_2 = 0.27",
            "soc_max_2 = 0.24",
            "ecms.hysteresis.soc_max_2",
            "above soc_max_1 (0.25)",
        )
        .phev(),
    );
}

#[test]
fn hysteresis_s_mid_below_s_low() {
    spec_case(
        SpecCase::new(
            "s_mid = 2.5",
            "s_mid = 0.2",
            "ecms.hysteresis.s_mid",
            ">= s_low (0.3)",
        )
        .phev(),
    );
}

#[test]
fn unknown_s_policy() {
    spec_case(SpecCase::new(
        "s_policy = \"adaptive\"",
        "s_policy = \"greedy\"",
        "ecms.s_policy",
        "unknown policy `greedy`",
    ));
}

#[test]
fn s_policy_that_is_not_a_name() {
    spec_case(SpecCase::new(
        "s_policy = \"adaptive\"",
        "s_policy = 3",
        "ecms.s_policy",
        "a policy is named by a string: valid are `constant`, `soc_hysteresis` and `adaptive`",
    ));
}

#[test]
fn negative_adaptive_kp() {
    spec_case(SpecCase::new(
        "kp = 5.0",
        "kp = -1.0",
        "ecms.adaptive.kp",
        "-1 is out of range",
    ));
}

#[test]
fn adaptive_ki_above_its_range() {
    spec_case(SpecCase::new(
        "ki_per_s = 0.0005",
        "ki_per_s = 20.0",
        "ecms.adaptive.ki_per_s",
        "20 is out of range",
    ));
}

#[test]
fn adaptive_reference_outside_the_window() {
    spec_case(
        SpecCase::new(
            "ki_per_s = 0.0005",
            "ki_per_s = 0.0005\nsoc_ref = 0.9",
            "ecms.adaptive.soc_ref",
            "inside the SoC window (0.3, 0.8)",
        )
        .at(At::InReplacement("soc_ref = 0.9")),
    );
}

#[test]
fn one_torque_grid_point() {
    spec_case(SpecCase::new(
        "torque_grid_points = 41",
        "torque_grid_points = 1",
        "ecms.torque_grid_points",
        "1 is out of range: must be a whole number in [3, 2001]",
    ));
}

#[test]
fn continuous_torque_above_peak() {
    spec_case(SpecCase::new(
        "continuous_torque_nm = 55.0",
        "continuous_torque_nm = 200.0",
        "motor.continuous_torque_nm",
        "at most the peak torque (147 N m)",
    ));
}

#[test]
fn battery_too_weak_for_its_motor() {
    // 13 cells of 500 mOhm in series over 10 in parallel: 650 mOhm at 48 V gives under 1 kW.
    spec_case(SpecCase::new(
        "discharge_resistance_mohm = 7.692",
        "discharge_resistance_mohm = 500.0",
        "battery.cell.discharge_resistance_mohm",
        "V^2/4R",
    ));
}

#[test]
fn pack_given_both_ways() {
    spec_case(
        SpecCase::new(
            "cells_in_series = 13",
            "cells_in_series = 13\npack_voltage_v = 48.0",
            "battery",
            "give either `cells_in_series` and `cells_in_parallel`",
        )
        .at(At::Text("[battery]")),
    );
}

#[test]
fn zero_cell_capacity() {
    spec_case(SpecCase::new(
        "capacity_ah = 5.0",
        "capacity_ah = 0.0",
        "battery.cell.capacity_ah",
        "0 is out of range: must be in [0.1, 2000]",
    ));
}

#[test]
fn zero_pack_capacity() {
    spec_case(
        SpecCase::new(
            "pack_capacity_kwh = 25.0",
            "pack_capacity_kwh = 0.0",
            "battery.pack_capacity_kwh",
            "0 is out of range: must be in [0.05, 2000]",
        )
        .phev(),
    );
}

#[test]
fn motor_max_speed_below_base_speed() {
    spec_case(SpecCase::new(
        "max_speed_rpm = 6000.0",
        "max_speed_rpm = 1000.0",
        "motor.max_speed_rpm",
        "above the base speed (1500 rpm)",
    ));
}

#[test]
fn discharge_limit_below_the_auxiliary_draw() {
    // 0.1 C of 50 Ah is 5 A, about 200 W: not even the auxiliaries can be carried.
    spec_case(SpecCase::new(
        "max_discharge_c_rate = 15.0",
        "max_discharge_c_rate = 0.1",
        "battery.max_discharge_c_rate",
        "the auxiliaries and the idling EM draw",
    ));
}
