//! Adaptive ECMS: the equivalence factor of eq. 8 corrected from the SoC error by a
//! proportional-integral law (A-ECMS, Onori and Serrao):
//!
//! `s(t) = s0 + K_p (SoC_ref - SoC(t)) + K_i integral_0^t (SoC_ref - SoC) dt`.
//!
//! A constant `s` sustains charge only where the ECMS's choices balance at that one `s`: on a
//! steady cycle the balance jumps from depleting to charging between two neighbouring `s`, and no
//! `s` balances. The feedback closes that gap: a battery that drains raises `s` (electricity
//! dearer, the engine charges), one that fills lowers it, so the SoC stays near `SoC_ref`, and
//! the battery energy change of a run is a continuous function of `s0` that a root finder can
//! null (the tuner, `wltp::tuner`).
//!
//! Optionally the policy first depletes at a fixed `s_low` until the SoC falls below `SoC_ref`
//! (a plug-in's charge-depleting operation, paper Figure 8) and then sustains from there on
//! without going back: the charge-sustaining operation of GTR 15 Annex 8, which the WLTP
//! confirmation cycle must show.

use super::level::Level;

/// The gains of the proportional-integral correction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiGains {
    /// K_p, per unit SoC.
    pub kp: f64,
    /// K_i, per unit SoC and second.
    pub ki_per_s: f64,
}

/// The adaptive policy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adaptive {
    /// s0, the factor at zero SoC error.
    pub s0: f64,
    pub gains: PiGains,
    /// SoC_ref, the SoC to sustain.
    pub soc_ref: f64,
    /// `s_low` to deplete at (Level::Low) while the SoC is at or above `soc_ref`; `None` to
    /// sustain from the start.
    pub deplete_s: Option<f64>,
}

impl Adaptive {
    /// The level to start a run with at a SoC: depleting above the reference if the policy
    /// depletes, sustaining otherwise.
    pub fn initial_level(&self, soc: f64) -> Level {
        match self.deplete_s {
            Some(_) if soc >= self.soc_ref => Level::Low,
            _ => Level::Mid,
        }
    }

    /// The level after seeing `soc`: depletion ends for good below the reference.
    pub fn next_level(&self, level: Level, soc: f64) -> Level {
        match level {
            Level::Low if soc >= self.soc_ref && self.deplete_s.is_some() => Level::Low,
            _ => Level::Mid,
        }
    }

    /// The A-ECMS law: `s` for a step at `soc` with the error integral so far, never negative
    /// (a negative `s` would pay the engine to drain the battery).
    pub fn s(&self, level: Level, soc: f64, soc_error_integral_s: f64) -> f64 {
        match (level, self.deplete_s) {
            (Level::Low, Some(s_low)) => s_low,
            _ => (self.s0
                + self.gains.kp * (self.soc_ref - soc)
                + self.gains.ki_per_s * soc_error_integral_s)
                .max(0.0),
        }
    }

    /// The error integral after a step of `dt_s` that started at `soc` in `level`: it runs only
    /// while sustaining.
    pub fn integral_after(&self, level: Level, soc: f64, dt_s: f64, integral_s: f64) -> f64 {
        match level {
            Level::Mid => integral_s + (self.soc_ref - soc) * dt_s,
            _ => integral_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn policy(deplete_s: Option<f64>) -> Adaptive {
        Adaptive {
            s0: 2.0,
            gains: PiGains {
                kp: 10.0,
                ki_per_s: 0.01,
            },
            soc_ref: 0.25,
            deplete_s,
        }
    }

    #[test]
    fn the_factor_rises_as_the_battery_drains() {
        // s = 2 + 10 (0.25 - 0.20) + 0.01 * 3 = 2.53, by hand.
        let p = policy(None);
        assert!((p.s(Level::Mid, 0.20, 3.0) - 2.53).abs() < 1e-12);
        // Above the reference: 2 + 10 (0.25 - 0.30) = 1.5.
        assert!((p.s(Level::Mid, 0.30, 0.0) - 1.5).abs() < 1e-12);
        // Never negative.
        assert_eq!(p.s(Level::Mid, 0.60, 0.0), 0.0);
        // The integral: (0.25 - 0.2) * 2 s added to 1.
        assert!((p.integral_after(Level::Mid, 0.2, 2.0, 1.0) - 1.1).abs() < 1e-12);
    }

    #[test]
    fn depletion_ends_for_good_below_the_reference() {
        let p = policy(Some(0.3));
        let mut level = p.initial_level(0.9);
        assert_eq!(level, Level::Low);
        assert_eq!(p.s(level, 0.9, 0.0), 0.3);
        assert_eq!(p.integral_after(level, 0.9, 1.0, 0.0), 0.0);
        for soc in [0.5, 0.26, 0.249, 0.30, 0.9] {
            level = p.next_level(level, soc);
        }
        assert_eq!(level, Level::Mid);
        assert_eq!(policy(None).initial_level(0.9), Level::Mid);
    }
}
