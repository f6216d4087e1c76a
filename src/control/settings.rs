//! The ECMS's settings (paper eq. 8-10), as `spec` builds them from `[ecms]`.

use super::adaptive::PiGains;
use super::equivalence::SPolicy;

/// ECMS settings (paper eq. 8-10).
#[derive(Debug, Clone, PartialEq)]
pub struct EcmsSettings {
    /// EM torque candidates per step, across the EM's torque envelope.
    pub torque_grid_points: usize,
    /// eta_ICE,max of eq. 9.
    pub ice_max_efficiency: f64,
    pub policy: SPolicy,
    /// The range the charge-sustaining tuner searches for `s`.
    pub s_search_min: f64,
    pub s_search_max: f64,
    /// Pure electric driving (K0 open in traction) only up to this vehicle speed: unlimited for
    /// a plug-in, creeping speed for a mild hybrid (paper Table 1: no pure electric mode).
    pub electric_drive_max_speed_m_s: f64,
    /// The adaptive policy's gains, which every charge-sustaining run uses when given (the
    /// tuner's `sustaining_policy`).
    pub adaptive_gains: Option<PiGains>,
}
