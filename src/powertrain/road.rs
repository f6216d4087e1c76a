//! Road load of the vehicle body: paper eq. 11, with rotating inertia and road grade.

/// Standard gravity, m/s^2.
pub const GRAVITY_M_S2: f64 = 9.81;

/// km/h per m/s.
const KMH_PER_M_S: f64 = 3.6;

/// Road-load coefficients in the coast-down form of EU type-approval documents (WLTP, GTR 15):
/// F = f0 + f1 v + f2 v^2 with v in km/h, measured at `test_mass_kg`. Eq. 11's rolling term is
/// proportional to the vehicle's mass, so f0 is scaled by the mass driven over the test mass; f1
/// and f2 (the speed-dependent losses and the air drag) do not depend on the mass.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadLoad {
    pub f0_n: f64,
    pub f1_n_per_kmh: f64,
    pub f2_n_per_kmh2: f64,
    pub test_mass_kg: f64,
}

impl RoadLoad {
    /// Eq. 11's terms of a body given by c_d, A and k_r, as coefficients at the mass `mass_kg`:
    /// f0 = M k_r g, f1 = 0, f2 = 1/2 rho c_d A / 3.6^2 (F_aer = 1/2 rho c_d A v^2, v in m/s).
    pub fn from_drag_and_rolling(
        mass_kg: f64,
        drag_coefficient: f64,
        frontal_area_m2: f64,
        rolling_resistance: f64,
        air_density_kg_m3: f64,
    ) -> Self {
        Self {
            f0_n: mass_kg * rolling_resistance * GRAVITY_M_S2,
            f1_n_per_kmh: 0.0,
            f2_n_per_kmh2: 0.5 * air_density_kg_m3 * drag_coefficient * frontal_area_m2
                / (KMH_PER_M_S * KMH_PER_M_S),
            test_mass_kg: mass_kg,
        }
    }

    /// The rolling term on the level at a mass: f0 M / M_test (eq. 11's M k_r g).
    pub fn rolling_n(&self, mass_kg: f64) -> f64 {
        self.f0_n * mass_kg / self.test_mass_kg
    }

    /// The speed terms f1 v + f2 v^2, independent of the mass (eq. 11's F_aer).
    pub fn speed_terms_n(&self, speed_m_s: f64) -> f64 {
        let kmh = speed_m_s * KMH_PER_M_S;
        (self.f1_n_per_kmh + self.f2_n_per_kmh2 * kmh) * kmh
    }

    /// The product c_d A of a body whose air drag is f2 in air of `air_density_kg_m3`.
    pub fn drag_area_m2(&self, air_density_kg_m3: f64) -> f64 {
        2.0 * self.f2_n_per_kmh2 * KMH_PER_M_S * KMH_PER_M_S / air_density_kg_m3
    }
}

/// The vehicle body and its tyres.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Vehicle mass without the traction battery, M_veh in eq. 11.
    pub mass_kg: f64,
    /// Rolling resistance and air drag.
    pub road_load: RoadLoad,
    pub wheel_radius_m: f64,
    /// Wheels and driveline inertia referred to the wheel axle; it adds J / r^2 to the inertial mass.
    pub rotating_inertia_kg_m2: f64,
}

impl Body {
    /// The mass the acceleration acts on: vehicle, battery and the rotating parts' equivalent.
    pub fn inertial_mass_kg(&self, battery_mass_kg: f64) -> f64 {
        self.mass_kg
            + battery_mass_kg
            + self.rotating_inertia_kg_m2 / (self.wheel_radius_m * self.wheel_radius_m)
    }

    /// Paper eq. 11, the force the wheels must deliver:
    /// F_veh = (M_veh + M_batt) a + (M_veh + M_batt) k_r g + F_aer,
    /// with the rolling and drag terms as road-load coefficients ([`RoadLoad`]), the rotating
    /// inertia added to the inertial term and a road grade (rad) for the performance tests
    /// (`grade_rad = 0` is eq. 11 as printed). At standstill there is no rolling resistance.
    pub fn tractive_force_n(
        &self,
        battery_mass_kg: f64,
        speed_m_s: f64,
        acceleration_m_s2: f64,
        grade_rad: f64,
    ) -> f64 {
        let mass_kg = self.mass_kg + battery_mass_kg;
        let rolling_n = if speed_m_s > 0.0 {
            self.road_load.rolling_n(mass_kg) * grade_rad.cos()
        } else {
            0.0
        };
        self.inertial_mass_kg(battery_mass_kg) * acceleration_m_s2
            + rolling_n
            + mass_kg * GRAVITY_M_S2 * grade_rad.sin()
            + self.road_load.speed_terms_n(speed_m_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn body() -> Body {
        Body {
            mass_kg: 3000.0,
            road_load: RoadLoad::from_drag_and_rolling(3000.0, 0.316, 4.0, 0.013, 1.2),
            wheel_radius_m: 0.35,
            rotating_inertia_kg_m2: 11.0,
        }
    }

    #[test]
    fn coefficients_of_a_drag_and_rolling_body_by_hand() {
        // f0 = 3000 * 0.013 * 9.81 = 382.59 N; f2 = 0.5 * 1.2 * 0.316 * 4 / 12.96 = 0.0585185 N/(km/h)^2
        let r = &body().road_load;
        assert_relative_eq!(r.f0_n, 382.59, epsilon = 1e-9);
        assert_eq!(r.f1_n_per_kmh, 0.0);
        assert_relative_eq!(r.f2_n_per_kmh2, 0.0585185185, epsilon = 1e-9);
        assert_eq!(r.test_mass_kg, 3000.0);
        assert_relative_eq!(r.drag_area_m2(1.2), 0.316 * 4.0, epsilon = 1e-12);
    }

    #[test]
    fn constant_speed_by_hand() {
        // 100 km/h, flat, no acceleration, 221 kg battery:
        // rolling 3221 * 0.013 * 9.81 = 410.774 N; drag 0.5 * 1.2 * 0.316 * 4 * 27.7778^2 = 585.185 N
        let v = 100.0 / 3.6;
        let f = body().tractive_force_n(221.0, v, 0.0, 0.0);
        assert_relative_eq!(f, 410.77443 + 585.18519, epsilon = 1e-3);
    }

    #[test]
    fn f0_scales_with_the_mass_and_f1_f2_do_not() {
        // A coast-down body measured at 2500 kg: f0 150 N, f1 1.2 N/(km/h), f2 0.05 N/(km/h)^2.
        let b = Body {
            road_load: RoadLoad {
                f0_n: 150.0,
                f1_n_per_kmh: 1.2,
                f2_n_per_kmh2: 0.05,
                test_mass_kg: 2500.0,
            },
            ..body()
        };
        // At 72 km/h with 2000 + 1000 kg: 150 * 3000 / 2500 + 1.2 * 72 + 0.05 * 72^2 = 180 + 86.4 + 259.2
        let f = b.tractive_force_n(0.0, 20.0, 0.0, 0.0);
        assert_relative_eq!(f, 180.0 + 86.4 + 259.2, epsilon = 1e-9);
        let heavier = b.tractive_force_n(500.0, 20.0, 0.0, 0.0);
        assert_relative_eq!(heavier - f, 150.0 * 500.0 / 2500.0, epsilon = 1e-9);
        // At standstill only the inertial term is left.
        assert_eq!(b.tractive_force_n(0.0, 0.0, 0.0, 0.0), 0.0);
    }

    #[test]
    fn acceleration_includes_battery_and_rotating_mass() {
        // at 1 m/s^2 from 0: only inertia, (3000 + 100 + 11 / 0.1225) * 1
        let f = body().tractive_force_n(100.0, 0.0, 1.0, 0.0);
        assert_relative_eq!(f, 3100.0 + 11.0 / 0.1225, epsilon = 1e-9);
    }

    #[test]
    fn grade_adds_weight_component() {
        let b = body();
        let theta = (0.06f64).atan();
        let f = b.tractive_force_n(0.0, 10.0, 0.0, theta);
        let drag = 0.5 * 1.2 * 0.316 * 4.0 * 100.0;
        let expect = 3000.0 * 9.81 * (0.013 * theta.cos() + theta.sin()) + drag;
        assert_relative_eq!(f, expect, epsilon = 1e-9);
    }
}
