//! One ECMS WLTC class 3b run on each shipped vehicle, with the spec's default torque grid, and
//! the tuned charge-sustaining run (the tuner's passes without a trace, as `power` and `simulate`
//! make it) from the middle of the SoC window.

mod common;

use hevsize::cycle::Cycle;
use hevsize::demand::Demand;
use hevsize::ems::ecms::{Ecms, EcmsManager};
use hevsize::sim::{Options, simulate};
use hevsize::vehicle::Vehicle;
use hevsize::wltp::sustain::charge_sustaining_run;

fn main() {
    divan::main();
}

fn setup(file: &str) -> (Vehicle, Cycle, Demand) {
    let path = common::repo_root().join("vehicles").join(file);
    let vehicle = hevsize::spec::load(&path).expect("shipped vehicle loads");
    let cycle = Cycle::wltc_class3b();
    let demand = Demand::new(&vehicle, &cycle, vehicle.drive.battery.mass_kg());
    (vehicle, cycle, demand)
}

fn run(file: &str, bencher: divan::Bencher) {
    let (vehicle, cycle, demand) = setup(file);
    let policy = vehicle.drive.ecms.policy;
    let soc = vehicle.drive.soc_initial;
    bencher.bench(|| {
        let ecms = EcmsManager::new(Ecms::of(&vehicle), policy, soc);
        simulate(
            &vehicle,
            &demand,
            cycle.phases.len(),
            ecms,
            soc,
            Options::default(),
        )
        .expect("runs")
    });
}

#[divan::bench]
fn ecms_wltc_p2_mhev(bencher: divan::Bencher) {
    run("p2_mhev.toml", bencher);
}

#[divan::bench]
fn ecms_wltc_p2_phev(bencher: divan::Bencher) {
    run("p2_phev.toml", bencher);
}

fn tuned(file: &str, bencher: divan::Bencher) {
    let (vehicle, cycle, demand) = setup(file);
    let b = &vehicle.drive.battery;
    let soc = 0.5 * (b.soc_min + b.soc_max);
    bencher
        .bench(|| charge_sustaining_run(&vehicle, &cycle, &demand, soc, false).expect("balances"));
}

#[divan::bench]
fn tuned_cs_wltc_p2_mhev(bencher: divan::Bencher) {
    tuned("p2_mhev.toml", bencher);
}

#[divan::bench]
fn tuned_cs_wltc_p2_phev(bencher: divan::Bencher) {
    tuned("p2_phev.toml", bencher);
}
