//! The OVC-HEV result formulas of the charge-depleting + charge-sustaining test
//! (GTR 15 Annex 8; paper eq. 1, 3, 4 and 5; REFERENCE.md).

/// Paper eq. 1: the utility-factor-weighted value (CO2 g/km or fuel l/100 km)
/// M_CD+CS = sum_j UF_j M_CD,j + (1 - sum_j UF_j) M_CS, over the phases up to and including the
/// transition cycle.
pub fn weighted_value(
    phase_utility_factors: &[f64],
    phase_values_cd: &[f64],
    value_cs: f64,
) -> f64 {
    let sum_uf: f64 = phase_utility_factors.iter().sum();
    let cd: f64 = phase_utility_factors
        .iter()
        .zip(phase_values_cd)
        .map(|(uf, m)| uf * m)
        .sum();
    cd + (1.0 - sum_uf) * value_cs
}

/// Paper eq. 3: the actual charge-depleting range
/// R_CDA = sum_{c=1}^{n-1} d_c + (M_CS - M_n) / (M_CS - M_CD,avg,n-1) d_n,
/// from the distances of cycles 1..n-1, the transition cycle's CO2 and distance, and the
/// average CO2 of cycles 1..n-1 (g/km).
pub fn charge_depleting_range_km(
    distances_before_km: &[f64],
    co2_cs_g_km: f64,
    co2_transition_g_km: f64,
    co2_cd_average_g_km: f64,
    transition_distance_km: f64,
) -> f64 {
    let before: f64 = distances_before_km.iter().sum();
    before
        + (co2_cs_g_km - co2_transition_g_km) / (co2_cs_g_km - co2_cd_average_g_km)
            * transition_distance_km
}

/// Equivalent all-electric range EAER = (M_CS - M_CD,avg) / M_CS * R_CDC (REFERENCE.md).
pub fn equivalent_all_electric_range_km(
    co2_cs_g_km: f64,
    co2_cd_average_g_km: f64,
    cycle_range_km: f64,
) -> f64 {
    (co2_cs_g_km - co2_cd_average_g_km) / co2_cs_g_km * cycle_range_km
}

/// Paper eq. 4: the cumulative utility factor a target CO2 needs,
/// 1 - phi_Tar = (1 - phi_Res) / M_Res * M_Tar.
pub fn target_utility_factor(phi_result: f64, co2_result_g_km: f64, co2_target_g_km: f64) -> f64 {
    1.0 - (1.0 - phi_result) / co2_result_g_km * co2_target_g_km
}

/// Paper eq. 5: the battery capacity for a target range, by the range's linearity in capacity,
/// E_Tar = R_CDA,Tar / R_CDA,Res * E_Tent.
pub fn target_capacity_kwh(
    range_target_km: f64,
    range_result_km: f64,
    capacity_tentative_kwh: f64,
) -> f64 {
    range_target_km / range_result_km * capacity_tentative_kwh
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn eq1_by_hand() {
        // two CD phases at 0 g/km with UF 0.2 and 0.1, CS 150 g/km: 0.7 * 150 = 105
        assert_relative_eq!(
            weighted_value(&[0.2, 0.1], &[0.0, 0.0], 150.0),
            105.0,
            epsilon = 1e-12
        );
        // a phase with 60 g/km adds 0.1 * 60
        assert_relative_eq!(
            weighted_value(&[0.2, 0.1], &[0.0, 60.0], 150.0),
            111.0,
            epsilon = 1e-12
        );
    }

    #[test]
    fn eq3_by_hand() {
        // two electric cycles of 23.266 km, a transition cycle at 80 g/km, CS 160 g/km:
        // 46.532 + (160 - 80) / (160 - 0) * 23.266 = 58.165
        let r = charge_depleting_range_km(&[23.266, 23.266], 160.0, 80.0, 0.0, 23.266);
        assert_relative_eq!(r, 58.165, epsilon = 1e-9);
    }

    #[test]
    fn eq4_and_eq5_by_hand() {
        // phi_Res 0.5 at 100 g/km, target 48: 1 - 0.5 / 100 * 48 = 0.76
        assert_relative_eq!(
            target_utility_factor(0.5, 100.0, 48.0),
            0.76,
            epsilon = 1e-12
        );
        assert_relative_eq!(
            target_capacity_kwh(46.31, 18.74, 10.0),
            24.7118,
            epsilon = 1e-4
        );
        assert_relative_eq!(
            equivalent_all_electric_range_km(160.0, 40.0, 60.0),
            45.0,
            epsilon = 1e-12
        );
    }
}
