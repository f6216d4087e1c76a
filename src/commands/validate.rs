//! `hevsize validate`: check a spec and print what was understood.

use hevsize::cycle::Cycle;
use hevsize::powertrain::RPM_TO_RAD_S;

use super::Failure;
use crate::cli::ValidateArgs;

pub fn run(args: &ValidateArgs) -> Result<(), Failure> {
    let v = hevsize::spec::load(&args.vehicle)?;
    let cycle = args.cycle.as_deref().map(Cycle::load).transpose()?;
    let (b, m, e) = (&v.drive.battery, &v.drive.motor, &v.engine);
    let (max_power_w, peak_engine) = e.rated_points();
    let max_power_kw = max_power_w / 1e3;
    outln!("{}: valid ({})", args.vehicle.display(), v.name);
    let r = &v.body.road_load;
    outln!(
        "  body       {:.0} kg, wheel {} m, road load f0 {:.2} N, f1 {:.4} N/(km/h), f2 {:.5} N/(km/h)^2 at {:.0} kg",
        v.body.mass_kg,
        v.body.wheel_radius_m,
        r.f0_n,
        r.f1_n_per_kmh,
        r.f2_n_per_kmh2,
        r.test_mass_kg
    );
    // The coefficients exactly (shortest round-trip decimals), to paste into a spec.
    outln!(
        "  [body.road_load] f0_n = {}, f1_n_per_kmh = {}, f2_n_per_kmh2 = {}, test_mass_kg = {}",
        r.f0_n,
        r.f1_n_per_kmh,
        r.f2_n_per_kmh2,
        r.test_mass_kg
    );
    outln!(
        "  gearbox    {} gears {:?}, final drive {}",
        v.transmission.gears(),
        v.transmission.gear_ratios,
        v.transmission.final_drive_ratio
    );
    outln!(
        "  engine     {:.0} N m at {:.0} rpm, {:.1} kW, idle {:.0} rpm",
        peak_engine.1,
        peak_engine.0 / RPM_TO_RAD_S,
        max_power_kw,
        e.idle_speed_rad_s / RPM_TO_RAD_S
    );
    outln!(
        "  EM         {:.1} N m to {:.0} rpm ({:.1} kW), {:.0} rpm max, best efficiency {:.1} %",
        m.peak_torque_nm,
        m.base_speed_rad_s / RPM_TO_RAD_S,
        m.peak_power_w() / 1e3,
        m.max_speed_rad_s / RPM_TO_RAD_S,
        100.0 * m.max_efficiency()
    );
    outln!(
        "  battery    {}s{:.2}p, {:.1} V, {:.1} Ah, {:.2} kWh, {:.1} mOhm, {:.1} kg, SoC {}-{}",
        b.cells_in_series,
        b.cells_in_parallel,
        b.nominal_voltage_v(),
        b.capacity_ah(),
        b.nominal_energy_wh() / 1e3,
        b.resistance_ohm(true) * 1e3,
        b.mass_kg(),
        b.soc_min,
        b.soc_max
    );
    outln!(
        "  ECMS       {} torque points, policy {:?}",
        v.drive.ecms.torque_grid_points,
        v.drive.ecms.policy
    );
    if let Some(c) = cycle {
        let km = c.distance_m() / 1000.0;
        let phases: Vec<&str> = c.phases.iter().map(|p| p.name.as_str()).collect();
        outln!(
            "  cycle      {}: {:.0} s, {:.4} km, max {:.1} km/h, mean {:.1} km/h, phases {}",
            c.name,
            c.duration_s(),
            km,
            c.max_speed_m_s() * 3.6,
            km / (c.duration_s() / 3600.0),
            phases.join(", ")
        );
    }
    Ok(())
}
