//! The tube and the near solve against the DP on the whole band, on the shipped vehicles'
//! WLTC class 3b runs.

use super::*;
use crate::cycle::Cycle;
use crate::powertrain::layout::LayoutKind;

fn vehicle(stem: &str) -> Vehicle {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("vehicles/{stem}.toml"));
    crate::spec::load(&path).expect("shipped vehicle loads")
}

fn settings(end_soc_min: f64) -> DpSettings {
    DpSettings {
        soc_points: 401,
        band_wh: DEFAULT_BAND_WH,
        end_soc_min,
    }
}

#[test]
fn on_the_shipped_p2_and_p3_runs_the_tubes_change_no_decision_of_the_whole_band() {
    // the mild hybrid from its spec SoC, the plug-in from its sustaining level; the mild
    // hybrid's EM in P3 too, where the rough pass finds no policy (its cells are too wide)
    let p3 = vehicle("p2_mhev").with_layout(LayoutKind::P3).unwrap();
    let runs = [
        ("p2_mhev", vehicle("p2_mhev"), 0.55),
        ("p2_phev", vehicle("p2_phev"), 0.25),
        ("p2_mhev in P3", p3, 0.55),
    ];
    for (stem, v, soc) in runs {
        let demand = Demand::new(&v, &Cycle::wltc_class3b(), v.drive.battery.mass_kg());
        let dp = Dp::new(&v, &demand);
        let tubed = dp.solve_with(soc, settings(soc), true).unwrap();
        let banded = dp.solve_with(soc, settings(soc), false).unwrap();
        // the same grid, and on it the same policy to the bit
        assert_eq!(
            (tubed.band, tubed.soc_spacing),
            (banded.band, banded.soc_spacing)
        );
        assert_eq!(tubed.splits, banded.splits, "{stem}");
        assert_eq!(tubed.trajectory, banded.trajectory, "{stem}");
        assert_eq!(tubed.fuel_g.to_bits(), banded.fuel_g.to_bits(), "{stem}");
        // and the tube was a tube: at most half the band's width either side
        let band_width = banded.band.1 - banded.band.0;
        assert!(
            tubed.tube_half_width < 0.5 * band_width,
            "{stem}: {tubed:?}"
        );
        assert_eq!(banded.tube_half_width, band_width);
    }
}

#[test]
fn where_the_tubes_move_the_policy_its_fuel_stays_within_the_grids_resolution() {
    // the plug-in with its EM in P4 from its spec SoC (simulate's start): the tubes move the
    // policy (see the module docs), its fuel within 0.05 % of the whole band's (measured
    // +0.025 %, 1811.126 against 1810.676 g)
    let v = vehicle("p2_phev").with_layout(LayoutKind::P4).unwrap();
    let soc = v.drive.soc_initial;
    let demand = Demand::new(&v, &Cycle::wltc_class3b(), v.drive.battery.mass_kg());
    let dp = Dp::new(&v, &demand);
    let tubed = dp.solve_with(soc, settings(soc), true).unwrap();
    let banded = dp.solve_with(soc, settings(soc), false).unwrap();
    let difference = tubed.fuel_g / banded.fuel_g - 1.0;
    assert!(
        difference.abs() < 5e-4,
        "{} against {}",
        tubed.fuel_g,
        banded.fuel_g
    );
    assert!(
        difference > 0.0,
        "the tube moved nothing here: {difference}"
    );
    // both end where the top of the window lets them (0.94998 from 0.95)
    assert!((tubed.end_soc - banded.end_soc).abs() < 1e-5, "{tubed:?}");
}

#[test]
fn a_near_solve_finds_the_optimum_of_the_other_target() {
    // the mild hybrid to the end SoC its tuned ECMS reaches (0.548718), near the run to 0.55
    let v = vehicle("p2_mhev");
    let demand = Demand::new(&v, &Cycle::wltc_class3b(), v.drive.battery.mass_kg());
    let dp = Dp::new(&v, &demand);
    let first = dp.solve(0.55, settings(0.55)).unwrap();
    let near = dp.solve_near(0.55, settings(0.5487), &first).unwrap();
    let full = dp.solve(0.55, settings(0.5487)).unwrap();
    // on its own grid (the first run's band, not the full solve's): the same optimum to 1e-4,
    // below the first run's (it may end lower), ending at the target
    assert!(
        (near.fuel_g / full.fuel_g - 1.0).abs() < 1e-4,
        "{} {}",
        near.fuel_g,
        full.fuel_g
    );
    assert!(near.fuel_g < first.fuel_g);
    assert!(
        near.end_soc >= 0.5487 - 1e-6 && near.end_soc < 0.55,
        "{}",
        near.end_soc
    );
    // on the first run's band, one spacing wider either side
    assert!((near.soc_spacing / first.soc_spacing - 1.0).abs() < 0.01);
    assert!(near.band.0 < first.band.0 && near.band.1 > first.band.1);
}
