//! Road load of the vehicle body: paper eq. 11, with rotating inertia and road grade.

/// Standard gravity, m/s^2.
pub const GRAVITY_M_S2: f64 = 9.81;

/// The vehicle body and its tyres.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Vehicle mass without the traction battery, M_veh in eq. 11.
    pub mass_kg: f64,
    pub drag_coefficient: f64,
    pub frontal_area_m2: f64,
    /// Rolling resistance coefficient k_r.
    pub rolling_resistance: f64,
    pub wheel_radius_m: f64,
    /// Wheels and driveline inertia referred to the wheel axle; it adds J / r^2 to the inertial mass.
    pub rotating_inertia_kg_m2: f64,
    pub air_density_kg_m3: f64,
}

impl Body {
    /// Aerodynamic drag F_aer = 1/2 rho c_d A v^2 (independent of the battery mass).
    pub fn aerodynamic_drag_n(&self, speed_m_s: f64) -> f64 {
        0.5 * self.air_density_kg_m3
            * self.drag_coefficient
            * self.frontal_area_m2
            * speed_m_s
            * speed_m_s
    }

    /// The mass the acceleration acts on: vehicle, battery and the rotating parts' equivalent.
    pub fn inertial_mass_kg(&self, battery_mass_kg: f64) -> f64 {
        self.mass_kg
            + battery_mass_kg
            + self.rotating_inertia_kg_m2 / (self.wheel_radius_m * self.wheel_radius_m)
    }

    /// Paper eq. 11, the force the wheels must deliver:
    /// F_veh = (M_veh + M_batt) a + (M_veh + M_batt) k_r g + F_aer,
    /// with the rotating inertia added to the inertial term and a road grade (rad) for the
    /// performance tests (`grade_rad = 0` is eq. 11 as printed). At standstill there is no rolling
    /// resistance.
    pub fn tractive_force_n(
        &self,
        battery_mass_kg: f64,
        speed_m_s: f64,
        acceleration_m_s2: f64,
        grade_rad: f64,
    ) -> f64 {
        let mass_kg = self.mass_kg + battery_mass_kg;
        let rolling_n = if speed_m_s > 0.0 {
            mass_kg * self.rolling_resistance * GRAVITY_M_S2 * grade_rad.cos()
        } else {
            0.0
        };
        self.inertial_mass_kg(battery_mass_kg) * acceleration_m_s2
            + rolling_n
            + mass_kg * GRAVITY_M_S2 * grade_rad.sin()
            + self.aerodynamic_drag_n(speed_m_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn body() -> Body {
        Body {
            mass_kg: 3000.0,
            drag_coefficient: 0.316,
            frontal_area_m2: 4.0,
            rolling_resistance: 0.013,
            wheel_radius_m: 0.35,
            rotating_inertia_kg_m2: 11.0,
            air_density_kg_m3: 1.2,
        }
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
        let expect =
            3000.0 * 9.81 * (0.013 * theta.cos() + theta.sin()) + b.aerodynamic_drag_n(10.0);
        assert_relative_eq!(f, expect, epsilon = 1e-9);
    }
}
