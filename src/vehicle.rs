//! A checked vehicle: the components in SI units, as `spec` builds them.

use crate::ems::adaptive::PiGains;
use crate::ems::equivalence::SPolicy;
use crate::powertrain::{
    battery::Battery, engine::Engine, motor::Motor, road::Body, transmission::Transmission,
};

/// The electrical consumers other than the traction drive.
#[derive(Debug, Clone, PartialEq)]
pub struct Auxiliary {
    /// Electrical power of the on-board consumers.
    pub power_w: f64,
    /// The ICE-only vehicle's alternator: mechanical to electrical efficiency.
    pub alternator_efficiency: f64,
    /// The hybrid's DC/DC converter from the traction battery to the on-board net.
    pub dc_dc_efficiency: f64,
}

impl Auxiliary {
    /// What the auxiliaries take from the hybrid's traction battery, through the DC/DC converter.
    pub fn battery_power_w(&self) -> f64 {
        self.power_w / self.dc_dc_efficiency
    }
}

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
    /// The adaptive policy's gains, which every charge-sustaining run uses when given
    /// ([`crate::wltp::tuner::sustaining_policy`]).
    pub adaptive_gains: Option<PiGains>,
}

/// The hybrid's electric drive: machine, battery and their controller.
#[derive(Debug, Clone, PartialEq)]
pub struct ElectricDrive {
    pub motor: Motor,
    pub battery: Battery,
    pub ecms: EcmsSettings,
    /// SoC at the start of a run unless told otherwise.
    pub soc_initial: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    pub name: String,
    pub body: Body,
    pub transmission: Transmission,
    pub engine: Engine,
    pub auxiliary: Auxiliary,
    pub drive: ElectricDrive,
}

impl Vehicle {
    /// The same vehicle with another battery.
    pub fn with_battery(&self, battery: Battery) -> Self {
        let mut v = self.clone();
        v.drive.battery = battery;
        v
    }

    /// The same vehicle with another electric machine.
    pub fn with_motor(&self, motor: Motor) -> Self {
        let mut v = self.clone();
        v.drive.motor = motor;
        v
    }
}
