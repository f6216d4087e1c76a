//! Cycle loading: any text either parses into a cycle or gives a cycle error, never a panic.
//! A cycle that parses has its per-step quantities and phases computed, which must not panic.

#![no_main]

use hevsize::cycle::Cycle;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(cycle) = Cycle::parse_csv("fuzz.csv", text) else {
        return;
    };
    let phases = cycle.step_phases();
    assert_eq!(phases.len(), cycle.steps());
    for i in 0..cycle.steps() {
        let _ = (
            cycle.step_duration_s(i),
            cycle.step_mean_speed_m_s(i),
            cycle.step_acceleration_m_s2(i),
        );
    }
    let _ = (cycle.distance_m(), cycle.duration_s());
});
