//! Electric machine with its inverter: torque envelope and a loss model.
//!
//! Envelope (motoring and generating alike): the peak torque up to the base speed, then the peak
//! power `P_0 = T_peak omega_0`, and nothing beyond the maximum speed.
//!
//! Losses, machine and inverter together, as fractions of the rated power `P_0`, in the
//! normalised torque `tau = |T| / T_peak` and speed `sigma = omega / omega_0`:
//! `P_loss = P_0 (c_cu tau^2 + c_fe sigma + c_w sigma^2 + c_0 [T != 0])`:
//! copper (current squared), iron hysteresis (frequency), eddy currents and windage
//! (frequency squared), and a constant inverter and control loss while the inverter switches.
//! At zero torque the inverter idles, so only the iron and windage losses of a spinning rotor
//! remain. The electrical power is `P_el = T omega + P_loss`, which is the `T omega /
//! eta^sign(T)` of paper eq. 7 and 9 with the efficiency `eta` this model defines.
//!
//! Scaling rule: a machine of another peak torque and base speed keeps the loss fractions, the
//! ratio of continuous to peak torque and the ratio of maximum to base speed, so its efficiency
//! map is the same map on axes stretched by the torque and speed ratios.

use super::loss_map::LossMap;

/// A machine at one speed (see [`Motor::at_speed`]).
#[derive(Debug, Clone, Copy)]
pub struct AtSpeed<'a> {
    motor: &'a Motor,
    speed_rad_s: f64,
    peak_power_w: f64,
    /// The loss fractions' speed terms, `c_fe sigma` and `c_w sigma^2`.
    iron: f64,
    windage: f64,
}

impl AtSpeed<'_> {
    /// Machine and inverter losses at `torque_nm`, W (see the module docs).
    #[inline(always)]
    pub fn loss_w(&self, torque_nm: f64) -> f64 {
        if let Some(map) = &self.motor.loss_map {
            return map.loss_w(self.speed_rad_s, torque_nm);
        }
        self.fractions_loss_w(torque_nm)
    }

    /// The loss fractions' losses at `torque_nm`, W (the machine without a loss map).
    #[inline(always)]
    fn fractions_loss_w(&self, torque_nm: f64) -> f64 {
        let m = self.motor;
        let tau = torque_nm.abs() / m.peak_torque_nm;
        let l = &m.losses;
        let switching = if torque_nm != 0.0 { l.constant } else { 0.0 };
        self.peak_power_w * (l.copper * tau * tau + self.iron + self.windage + switching)
    }

    /// Electrical power drawn at the inverter's DC side at `torque_nm`, W (see
    /// [`Motor::electric_power_w`]).
    #[inline(always)]
    pub fn electric_power_w(&self, torque_nm: f64) -> f64 {
        torque_nm * self.speed_rad_s + self.loss_w(torque_nm)
    }
}

impl AtSpeed<'_> {
    /// [`AtSpeed::electric_power_w`] of every torque into `out` (as long), bit for bit, in a
    /// loop the compiler vectorises where the machine has no loss map.
    #[inline]
    pub fn electric_powers_w(&self, torques_nm: &[f64], out: &mut [f64]) {
        let pairs = out.iter_mut().zip(torques_nm);
        if self.motor.loss_map.is_some() {
            for (p, &t) in pairs {
                *p = self.electric_power_w(t);
            }
        } else {
            for (p, &t) in pairs {
                *p = t * self.speed_rad_s + self.fractions_loss_w(t);
            }
        }
    }
}

/// Loss fractions of the rated power (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LossModel {
    pub constant: f64,
    pub copper: f64,
    pub iron: f64,
    pub windage: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    pub peak_torque_nm: f64,
    pub continuous_torque_nm: f64,
    pub base_speed_rad_s: f64,
    pub max_speed_rad_s: f64,
    pub losses: LossModel,
    /// A supplier's loss map, in place of the loss fractions when given.
    pub loss_map: Option<LossMap>,
}

impl Motor {
    /// P_0 = T_peak omega_0.
    pub fn peak_power_w(&self) -> f64 {
        self.peak_torque_nm * self.base_speed_rad_s
    }

    /// The largest torque magnitude at a speed, motoring or generating.
    #[inline]
    pub fn max_torque_nm(&self, speed_rad_s: f64) -> f64 {
        if speed_rad_s > self.max_speed_rad_s {
            0.0
        } else if speed_rad_s <= self.base_speed_rad_s {
            self.peak_torque_nm
        } else {
            self.peak_power_w() / speed_rad_s
        }
    }

    /// Machine and inverter losses at a working point, W: from the loss map when the machine
    /// has one, else from the loss fractions.
    #[inline]
    pub fn loss_w(&self, speed_rad_s: f64, torque_nm: f64) -> f64 {
        self.at_speed(speed_rad_s).loss_w(torque_nm)
    }

    /// Electrical power drawn at the inverter's DC side (negative when generating):
    /// `T omega / eta^sign(T)` (paper eq. 7, 9).
    #[inline]
    pub fn electric_power_w(&self, speed_rad_s: f64, torque_nm: f64) -> f64 {
        self.at_speed(speed_rad_s).electric_power_w(torque_nm)
    }

    /// The machine at one speed, for the many torques a manager tries at it: the speed's terms
    /// of the loss model computed once.
    #[inline]
    pub fn at_speed(&self, speed_rad_s: f64) -> AtSpeed<'_> {
        let sigma = speed_rad_s.abs() / self.base_speed_rad_s;
        let l = &self.losses;
        AtSpeed {
            motor: self,
            speed_rad_s,
            peak_power_w: self.peak_power_w(),
            iron: l.iron * sigma,
            windage: l.windage * sigma * sigma,
        }
    }

    /// Efficiency of a working point: mechanical over electrical power when motoring, electrical
    /// over mechanical when generating (zero where the losses exceed the generated power).
    pub fn efficiency(&self, speed_rad_s: f64, torque_nm: f64) -> f64 {
        let mech_w = torque_nm * speed_rad_s;
        let el_w = self.electric_power_w(speed_rad_s, torque_nm);
        if mech_w > 0.0 {
            mech_w / el_w
        } else if mech_w < 0.0 {
            (el_w / mech_w).max(0.0)
        } else {
            0.0
        }
    }

    /// The highest motoring efficiency inside the envelope, found on a fine grid.
    pub fn max_efficiency(&self) -> f64 {
        let n = 200;
        let mut best: f64 = 0.0;
        for i in 1..=n {
            let w = self.max_speed_rad_s * i as f64 / n as f64;
            let t_max = self.max_torque_nm(w);
            for j in 1..=n {
                best = best.max(self.efficiency(w, t_max * j as f64 / n as f64));
            }
        }
        best
    }

    /// This machine's design scaled to a new peak torque and base speed (see the module docs).
    pub fn scaled(&self, peak_torque_nm: f64, base_speed_rad_s: f64) -> Self {
        let torque_ratio = peak_torque_nm / self.peak_torque_nm;
        let speed_ratio = base_speed_rad_s / self.base_speed_rad_s;
        Self {
            peak_torque_nm,
            continuous_torque_nm: self.continuous_torque_nm * torque_ratio,
            base_speed_rad_s,
            max_speed_rad_s: self.max_speed_rad_s * speed_ratio,
            losses: self.losses,
            loss_map: self
                .loss_map
                .as_ref()
                .map(|m| m.scaled(speed_ratio, torque_ratio)),
        }
    }
}

/// The paper's Table 3 EM with the shipped PHEV's loss fractions, for unit tests.
#[cfg(test)]
pub(crate) fn table3() -> Motor {
    Motor {
        peak_torque_nm: 350.0,
        continuous_torque_nm: 175.0,
        base_speed_rad_s: 2500.0 * super::RPM_TO_RAD_S,
        max_speed_rad_s: 7000.0 * super::RPM_TO_RAD_S,
        loss_map: None,
        losses: LossModel {
            constant: 0.0098,
            copper: 0.1229,
            iron: 0.0197,
            windage: 0.0049,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::powertrain::RPM_TO_RAD_S;
    use approx::assert_relative_eq;

    #[test]
    fn envelope_peak_torque_then_constant_power() {
        let m = table3();
        // REFERENCE.md: 350 N m at 2500 rpm is 91.6 kW
        assert_relative_eq!(m.peak_power_w(), 91_629.8, epsilon = 0.1);
        assert_eq!(m.max_torque_nm(1000.0 * RPM_TO_RAD_S), 350.0);
        assert_relative_eq!(
            m.max_torque_nm(5000.0 * RPM_TO_RAD_S),
            175.0,
            epsilon = 1e-9
        );
        assert_eq!(m.max_torque_nm(7100.0 * RPM_TO_RAD_S), 0.0);
    }

    #[test]
    fn losses_by_hand_at_the_rated_point() {
        let m = table3();
        let w = m.base_speed_rad_s;
        let p0 = m.peak_power_w();
        let loss = p0 * (0.1229 + 0.0197 + 0.0049 + 0.0098);
        assert_relative_eq!(m.loss_w(w, 350.0), loss, epsilon = 1e-6);
        assert_relative_eq!(m.electric_power_w(w, 350.0), p0 + loss, epsilon = 1e-6);
        assert_relative_eq!(m.electric_power_w(w, -350.0), -p0 + loss, epsilon = 1e-6);
        assert_relative_eq!(m.efficiency(w, 350.0), p0 / (p0 + loss), epsilon = 1e-12);
        assert_relative_eq!(m.efficiency(w, -350.0), (p0 - loss) / p0, epsilon = 1e-12);
        // zero torque: the inverter idles, iron and windage remain
        assert_relative_eq!(m.loss_w(w, 0.0), p0 * (0.0197 + 0.0049), epsilon = 1e-6);
    }

    #[test]
    fn powers_in_a_slice_are_the_per_torque_powers_to_the_bit() {
        for m in [table3(), table3().scaled(152.8, 1500.0 * RPM_TO_RAD_S)] {
            for i in 0..=60 {
                let w = m.max_speed_rad_s * f64::from(i) / 60.0;
                let at = m.at_speed(w);
                let t_max = m.max_torque_nm(w);
                // the grid across the envelope, zero torque (no switching loss) and beyond
                let torques: Vec<f64> = (0..=43)
                    .map(|k| -1.1 * t_max + 2.2 * t_max * f64::from(k) / 43.0)
                    .chain([0.0, -0.0, 1e-300])
                    .collect();
                let mut powers = vec![f64::NAN; torques.len()];
                at.electric_powers_w(&torques, &mut powers);
                for (&t, p) in torques.iter().zip(powers) {
                    assert_eq!(p.to_bits(), m.electric_power_w(w, t).to_bits(), "{w} {t}");
                }
            }
        }
    }

    #[test]
    fn scaling_keeps_the_map_on_stretched_axes() {
        let m = table3();
        let s = m.scaled(152.8, 1500.0 * RPM_TO_RAD_S);
        let (kt, kw) = (152.8 / 350.0, 1500.0 / 2500.0);
        assert_relative_eq!(s.max_speed_rad_s, m.max_speed_rad_s * kw, epsilon = 1e-9);
        assert_relative_eq!(s.continuous_torque_nm, 175.0 * kt, epsilon = 1e-9);
        let (w, t) = (3000.0 * RPM_TO_RAD_S, 120.0);
        assert_relative_eq!(
            s.efficiency(w * kw, t * kt),
            m.efficiency(w, t),
            epsilon = 1e-12
        );
    }
}
