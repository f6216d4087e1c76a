//! Energy managers: per-step controllers that split the shaft torque demand between the engine,
//! the electric machine and the friction brakes. They know nothing of the simulation loop.

pub mod adaptive;
pub mod dp;
pub mod ecms;
pub mod equivalence;

/// How a step's demand was met.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Vehicle at rest: the hybrid's engine is off, the ICE-only engine idles.
    Standstill,
    /// K0 open, the EM alone drives.
    Electric,
    /// Engine alone drives (EM, if any, at zero torque).
    Engine,
    /// Engine and EM both drive.
    Assist,
    /// Engine drives and charges the battery through the EM.
    Charge,
    /// Braking, the EM recovers energy (K0 open), the friction brakes take the rest.
    Regen,
    /// Braking on the dragged engine with fuel cut, the friction brakes take the rest.
    Overrun,
    /// Braking on the friction brakes alone.
    FrictionBrake,
    /// Engine and EM decoupled from the wheels (standstill, converter open): the engine idles
    /// and the EM charges, because the battery is at its SoC floor.
    IdleCharge,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Standstill => "standstill",
            Mode::Electric => "electric",
            Mode::Engine => "engine",
            Mode::Assist => "assist",
            Mode::Charge => "charge",
            Mode::Regen => "regen",
            Mode::Overrun => "overrun",
            Mode::FrictionBrake => "friction_brake",
            Mode::IdleCharge => "idle_charge",
        }
    }
}

/// A controller's decision for one step, at the shaft between K0 and the torque converter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Split {
    pub engine_on: bool,
    pub engine_torque_nm: f64,
    pub em_torque_nm: f64,
}

impl Split {
    /// Engine off, EM at zero torque.
    pub const OFF: Split = Split {
        engine_on: false,
        engine_torque_nm: 0.0,
        em_torque_nm: 0.0,
    };
}
