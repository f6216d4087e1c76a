//! The CD+CS test's charge-sustaining pair (paper 5.1.2): the transition and confirmation
//! cycles of one tuning pass, and what tells one pass's run from another's, so that the tuned
//! pass is taken as the test's pair instead of being driven again.

use crate::sim::{Run, Totals};

/// The transition and confirmation cycles of one tuning pass, with their largest EM currents.
pub(super) struct Pair {
    pub transition: Run,
    pub confirmation: Run,
    pub peaks_a: [f64; 2],
}

/// What tells one run from another without its trace: its totals, per phase and whole, its SoC
/// at both ends and its range of `s`.
pub(super) type RunKey = (Vec<Totals>, Totals, f64, f64, Option<(f64, f64)>);

pub(super) fn run_key(run: &Run) -> RunKey {
    let Run {
        phases,
        totals,
        soc_start,
        soc_end,
        s_range,
        ..
    } = run;
    (phases.clone(), *totals, *soc_start, *soc_end, *s_range)
}

#[cfg(test)]
mod tests {
    use crate::cycle::Cycle;
    use crate::demand::Demand;
    use crate::wltp::cd_cs::run_cd_cs_test;
    use crate::wltp::utility_factor::UtilityFactor;

    #[test]
    fn the_tuned_pass_is_the_pair_with_or_without_traces() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/p2_phev.toml");
        let mut v = crate::spec::load(&path).unwrap();
        // under the hysteresis policy alone (no adaptive gains) S_mid takes several passes
        v.drive.ecms.adaptive_gains = None;
        let cycle = Cycle::wltc_class3b();
        let demand = Demand::new(&v, &cycle, v.drive.battery.mass_kg());
        let uf = UtilityFactor::eu_2017();
        let traced = run_cd_cs_test(&v, &cycle, &demand, &uf, true).unwrap();
        let quick = run_cd_cs_test(&v, &cycle, &demand, &uf, false).unwrap();
        assert_eq!(traced.results, quick.results);
        assert!(traced.results.s_tuner_evaluations > 1, "S_mid is tuned");
        let steps = demand.steps.len();
        for (a, b) in traced.cycles.iter().zip(&quick.cycles) {
            assert_eq!(a.records.len(), steps);
            assert!(b.records.is_empty(), "no trace kept where none is asked");
            assert_eq!(
                (a.totals, a.soc_start, a.soc_end),
                (b.totals, b.soc_start, b.soc_end)
            );
        }
        // the confirmation cycle is the tuned pass's own: it starts where its transition ended
        // (a transition of another pass ends elsewhere), and balances within GTR 15's 0.5 %
        let n = traced.results.transition_cycle;
        let (transition, confirmation) = (&traced.cycles[n - 1], &traced.cycles[n]);
        assert_eq!(confirmation.soc_start, transition.soc_end);
        let fuel_wh = confirmation.totals.fuel_energy_j / 3600.0;
        assert!(confirmation.totals.ress_energy_change_wh.abs() <= 0.005 * fuel_wh);
        // the peak taken step by step is the traces' largest EM current (eq. 7)
        let (motor, battery) = (&v.drive.motor, &v.drive.battery);
        let peak_a = traced
            .cycles
            .iter()
            .flat_map(|run| &run.records)
            .map(|r| {
                let p = motor.electric_power_w(r.em_speed_rad_s, r.em_torque_nm);
                battery.current_at_nominal_voltage_a(p)
            })
            .fold(0.0, f64::max);
        assert!(peak_a > 100.0, "{peak_a}");
        assert_eq!(quick.results.peak_em_current_a, peak_a);
    }
}
