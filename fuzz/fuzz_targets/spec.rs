//! Spec loading with validation: any text either builds a vehicle or gives a spec error, never a
//! panic. A spec that validates is then driven over the first 120 s of the WLTC, conventional
//! and hybrid (misses allowed), which must not panic either: validation is what stands between
//! a hand-edited file and the simulation.

#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use hevsize::cycle::Cycle;
use hevsize::demand::Demand;
use hevsize::sim::{Manager, Options, Start, simulate};
use libfuzzer_sys::fuzz_target;

fn short_cycle() -> &'static Cycle {
    static C: OnceLock<Cycle> = OnceLock::new();
    C.get_or_init(|| {
        let wltc = Cycle::wltc_class3b();
        let mut csv = String::from("time_s,speed_m_s\n");
        for t in 0..=120 {
            csv.push_str(&format!("{t},{}\n", wltc.speed_m_s[t]));
        }
        Cycle::parse_csv("wltc_first_120_s", &csv).expect("a valid cycle")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(vehicle) = hevsize::spec::parse(Path::new("fuzz.toml"), text) else {
        return;
    };
    let cycle = short_cycle();
    let phases = cycle.phases.len();
    let options = Options {
        allow_misses: true,
        keep_trace: false,
    };
    let soc = vehicle.drive.soc_initial;
    let policy = vehicle.drive.ecms.policy;
    let start = Start {
        soc,
        level: policy.initial_level(soc),
    };
    let ice = Demand::new(&vehicle, cycle, 0.0);
    let _ = simulate(&vehicle, &ice, phases, Manager::IceOnly, start, options);
    let hybrid = Demand::new(&vehicle, cycle, vehicle.drive.battery.mass_kg());
    let _ = simulate(
        &vehicle,
        &hybrid,
        phases,
        Manager::Ecms(policy),
        start,
        options,
    );
});
