//! Utility factors (UN GTR 15 Annex 8 / Regulation (EU) 2017/1151; REFERENCE.md):
//! UF(d) = 1 - exp(-sum_{i=1..10} C_i (d / d_n)^i), d_n = 800 km, the EU fleet curve of the
//! paper's Figure 2; and the phase-specific factors of paper eq. 2.

/// EU coefficients C_1..C_10.
pub const EU_COEFFICIENTS: [f64; 10] = [
    26.25, -38.94, -631.05, 5964.83, -25095.0, 60380.2, -87517.0, 75513.8, -35749.0, 7154.94,
];

/// The EU normalisation distance d_n, km.
pub const EU_NORM_DISTANCE_KM: f64 = 800.0;

/// The cumulative utility factor phi(d) for a distance in km (EU curve), clamped to
/// [0, 800 km] where the regulation defines it.
pub fn utility_factor(distance_km: f64) -> f64 {
    let x = (distance_km / EU_NORM_DISTANCE_KM).clamp(0.0, 1.0);
    // Horner on sum C_i x^i = x (C_1 + x (C_2 + ...)).
    let poly = EU_COEFFICIENTS.iter().rev().fold(0.0, |acc, c| acc * x + c) * x;
    1.0 - (-poly).exp()
}

/// The distance at which the cumulative utility factor reaches `phi` (the inverse of
/// [`utility_factor`], by bisection on the monotonic curve); `None` outside [0, UF(800 km)].
pub fn distance_for_utility_factor_km(phi: f64) -> Option<f64> {
    if !(0.0..=utility_factor(EU_NORM_DISTANCE_KM)).contains(&phi) {
        return None;
    }
    let (mut lo, mut hi) = (0.0, EU_NORM_DISTANCE_KM);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if utility_factor(mid) < phi {
            lo = mid
        } else {
            hi = mid
        }
    }
    Some(0.5 * (lo + hi))
}

/// Paper eq. 2: phase-specific factors UF_j = phi(d_1 + ... + d_j) - sum_{l<j} UF_l for the
/// consecutive phase distances (km) driven from the start of the charge-depleting test.
pub fn phase_utility_factors(phase_distances_km: &[f64]) -> Vec<f64> {
    let mut cumulative_km = 0.0;
    let mut sum = 0.0;
    phase_distances_km
        .iter()
        .map(|d| {
            cumulative_km += d;
            let uf = utility_factor(cumulative_km) - sum;
            sum += uf;
            uf
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn reference_table_to_1e_4() {
        // REFERENCE.md check values
        let table = [
            (9.63, 0.26608),
            (18.74, 0.44404),
            (28.39, 0.57788),
            (37.87, 0.67144),
            (46.31, 0.73271),
            (55.62, 0.78336),
            (64.41, 0.81951),
            (73.11, 0.84726),
            (23.266, 0.5126),
        ];
        for (d, uf) in table {
            assert_relative_eq!(utility_factor(d), uf, epsilon = 1e-4);
        }
        assert_eq!(utility_factor(0.0), 0.0);
    }

    #[test]
    fn monotonic_and_inverse() {
        let mut last = -1.0;
        for k in 0..=800 {
            let u = utility_factor(k as f64);
            assert!(u >= last, "not monotonic at {k} km");
            last = u;
        }
        for d in [1.0, 9.63, 46.31, 120.0, 500.0] {
            let back = distance_for_utility_factor_km(utility_factor(d)).unwrap();
            assert_relative_eq!(back, d, epsilon = 1e-6);
        }
        assert!(distance_for_utility_factor_km(1.5).is_none());
    }

    #[test]
    fn phase_factors_sum_to_the_cumulative_factor() {
        // eq. 2 by hand for two WLTC phases: UF_1 = phi(3.0945), UF_2 = phi(7.8504) - UF_1
        let ufs = phase_utility_factors(&[3.0945, 4.7559]);
        assert_relative_eq!(ufs[0], utility_factor(3.0945), epsilon = 1e-15);
        assert_relative_eq!(ufs[0] + ufs[1], utility_factor(7.8504), epsilon = 1e-12);
        assert!(ufs.iter().all(|&u| u > 0.0));
    }
}
