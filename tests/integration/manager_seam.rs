//! The energy manager is a seam (issue 10, item 3): a manager outside the library plugs into the
//! loop. A replay of the ECMS's own splits, read back from its trace, must give the ECMS's run
//! to the bit: the loop, not the manager, owns the plant and the totals.

use hevsize::control::equivalence::SPolicy;
use hevsize::cycle::Cycle;
use hevsize::demand::{Demand, StepDemand};
use hevsize::ems::{Decision, EnergyManager, Shortfall, Split};
use hevsize::sim::{Options, simulate};

use super::shipped_vehicle;

/// Returns the stored split of each step.
struct Replay(Vec<Split>);

impl EnergyManager for Replay {
    fn decide(&mut self, index: usize, _: &StepDemand, _: f64) -> Result<Decision, Shortfall> {
        Ok(Decision {
            split: self.0[index],
            s: None,
        })
    }
}

#[test]
fn replaying_the_ecms_splits_gives_the_ecms_run() {
    let v = hevsize::spec::load(&shipped_vehicle("p2_mhev")).expect("the shipped spec loads");
    let cycle = Cycle::wltc_class3b();
    let demand = Demand::new(&v, &cycle, v.drive.battery.mass_kg());
    let soc = v.drive.soc_initial;
    let policy = SPolicy::Constant(2.5);
    let options = Options {
        allow_misses: false,
        keep_trace: true,
    };
    let phases = cycle.phases.len();
    let ecms = crate::ecms_run(&v, &demand, phases, policy, soc, options)
        .expect("the mild hybrid meets the WLTC");
    // The trace holds the split: the engine's speed is zero exactly when it is off.
    let splits = ecms
        .records
        .iter()
        .map(|r| Split {
            engine_on: r.engine_speed_rad_s > 0.0,
            engine_torque_nm: r.engine_torque_nm,
            em_torque_nm: r.em_torque_nm,
        })
        .collect();
    assert!(ecms.records.iter().any(|r| r.engine_speed_rad_s == 0.0));
    assert!(ecms.records.iter().any(|r| r.engine_speed_rad_s > 0.0));
    // The manager is lent to the run and kept.
    let mut replay = Replay(splits);
    let (replayed, _) = simulate(&v, &demand, phases, &mut replay, soc, options)
        .expect("the replayed splits are the ECMS's");
    assert_eq!(replay.0.len(), demand.steps.len());
    assert_eq!(replayed.totals, ecms.totals);
    assert_eq!(replayed.phases, ecms.phases);
    assert_eq!(replayed.soc_end.to_bits(), ecms.soc_end.to_bits());
    assert_eq!(ecms.s_range, Some((2.5, 2.5)));
    // A manager without an equivalence factor: the trace's s is NaN and there is no s range.
    assert_eq!(replayed.s_range, None);
    assert!(replayed.records.iter().all(|r| r.s.is_nan()));
    for (a, b) in replayed.records.iter().zip(&ecms.records) {
        assert_eq!(
            (a.mode, a.fuel_rate_g_s, a.soc),
            (b.mode, b.fuel_rate_g_s, b.soc)
        );
    }
}
