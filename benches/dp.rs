//! The DP optimum of a charge-sustaining WLTC class 3b run on each shipped vehicle, on the
//! default 401-point SoC grid (the mild hybrid from its spec SoC, the plug-in from its
//! sustaining level 0.25).

mod common;

use hevsize::cycle::Cycle;
use hevsize::demand::Demand;
use hevsize::ems::dp::{DEFAULT_BAND_WH, DpSettings, solve};

fn main() {
    divan::main();
}

fn run(file: &str, soc: f64, bencher: divan::Bencher) {
    let path = common::repo_root().join("vehicles").join(file);
    let vehicle = hevsize::spec::load(&path).expect("shipped vehicle loads");
    let cycle = Cycle::wltc_class3b();
    let demand = Demand::new(&vehicle, &cycle, vehicle.drive.battery.mass_kg());
    let settings = DpSettings {
        soc_points: 401,
        band_wh: DEFAULT_BAND_WH,
        end_soc_min: soc,
    };
    bencher.bench(|| solve(&vehicle, &demand, soc, settings).expect("solves"));
}

#[divan::bench(sample_count = 10)]
fn dp_wltc_p2_mhev(bencher: divan::Bencher) {
    run("p2_mhev.toml", 0.55, bencher);
}

#[divan::bench(sample_count = 10)]
fn dp_wltc_p2_phev(bencher: divan::Bencher) {
    run("p2_phev.toml", 0.25, bencher);
}
