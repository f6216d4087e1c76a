use super::*;
use approx::assert_relative_eq;

#[test]
fn linear_fit_by_hand() {
    // y = 2x + 1 exactly, then with one point off: (0,1) (1,3) (2,5) (3,8)
    let f = linear_fit(&[(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)]).unwrap();
    assert_relative_eq!(f.slope, 2.0, epsilon = 1e-12);
    assert_relative_eq!(f.intercept, 1.0, epsilon = 1e-12);
    assert_relative_eq!(f.r_squared, 1.0, epsilon = 1e-12);
    let g = linear_fit(&[(0.0, 1.0), (1.0, 3.0), (2.0, 5.0), (3.0, 8.0)]).unwrap();
    // slope 2.3, intercept 0.8; residuals 0.2 -0.1 -0.4 0.3: SS_res 0.3, SS_tot 26.75
    assert_relative_eq!(g.slope, 2.3, epsilon = 1e-12);
    assert_relative_eq!(g.intercept, 0.8, epsilon = 1e-12);
    assert_relative_eq!(g.r_squared, 1.0 - 0.3 / 26.75, epsilon = 1e-12);
    assert!(linear_fit(&[(1.0, 1.0), (1.0, 2.0)]).is_none());
}

#[test]
fn em_requirement_covers_the_largest_power() {
    let locus = [
        LocusPoint {
            time_s: 1.0,
            speed_rad_s: 200.0,
            torque_nm: 300.0,
        },
        LocusPoint {
            time_s: 2.0,
            speed_rad_s: 300.0,
            torque_nm: 250.0,
        },
    ];
    let r = em_requirement(&locus).unwrap();
    assert_eq!(
        (r.peak_torque_nm, r.speed_at_peak_torque_rad_s),
        (300.0, 200.0)
    );
    // 75 kW at 300 rad/s: the base speed rises to 75000 / 300 = 250 rad/s
    assert_relative_eq!(r.base_speed_rad_s, 250.0, epsilon = 1e-12);
}
