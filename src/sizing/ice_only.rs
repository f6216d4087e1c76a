//! The conventional vehicle's run: where both sizing methods start (paper Figures 1 and 3), the
//! capacity method for its torque locus, the power method for its braking demand.

use crate::cycle::Cycle;
use crate::demand::Demand;
use crate::sim::{Options, Run, TraceMiss, simulate_conventional};
use crate::vehicle::Vehicle;

/// The ICE-only run of `vehicle` over `cycle` (no battery mass), with its demand.
pub fn ice_only_run(vehicle: &Vehicle, cycle: &Cycle) -> Result<(Demand, Run), TraceMiss> {
    let demand = Demand::new(vehicle, cycle, 0.0);
    let run = simulate_conventional(
        vehicle,
        &demand,
        cycle.phases.len(),
        vehicle.drive.soc_initial,
        Options::default(),
    )?;
    Ok((demand, run))
}
