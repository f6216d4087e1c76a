//! The backward simulation loop: a cycle's demand, step by step, through an energy manager into
//! the plant (engine map, EM losses, battery eq. 6-7, driveline, brakes), with a per-step trace
//! and energy totals per phase and per cycle.
//!
//! Energy balance, per step and so over any run:
//! `fuel energy + battery (open-circuit) energy = wheel energy + losses`, the losses being the
//! engine's, the EM's and inverter's, the battery's resistive, the torque converter's slip, the
//! gearbox and final drive's, the friction brakes', the auxiliaries' consumption and their
//! supply's (the alternator in the conventional vehicle, the DC/DC converter in the hybrid).

use crate::demand::{Demand, StepDemand, StepKind};
use crate::ems::ecms::Ecms;
use crate::ems::equivalence::{Level, SPolicy};
use crate::ems::{Mode, Split};
use crate::powertrain::transmission::Converter;
use crate::vehicle::Vehicle;

/// Which controller runs the powertrain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Manager<'a> {
    /// The conventional vehicle: no EM, the engine always runs (idling at standstill), the
    /// auxiliaries on the alternator.
    IceOnly,
    /// The P2 hybrid under ECMS with an `s` policy.
    Ecms(SPolicy),
    /// The P2 hybrid on given splits, one per step (a policy found offline, e.g. by
    /// [`crate::ems::dp`]), through the same plant step as the ECMS's.
    Replay(&'a [Split]),
}

/// Where a run starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start {
    pub soc: f64,
    pub level: Level,
    /// The adaptive policy's integral of the SoC error, s (zero for the other policies).
    pub soc_error_integral_s: f64,
}

impl Start {
    /// A start at `soc` in `level`, with no SoC error integrated yet.
    pub fn new(soc: f64, level: Level) -> Self {
        Start {
            soc,
            level,
            soc_error_integral_s: 0.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Options {
    /// Count the steps the powertrain cannot meet (delivering what it can) instead of stopping.
    pub allow_misses: bool,
    /// Keep the per-step trace (the totals are always kept).
    pub keep_trace: bool,
}

/// A step the powertrain could not meet.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "trace miss at t = {time_s} s ({speed_kmh:.1} km/h, gear {gear}, shaft {shaft_speed_rpm:.0} rpm): the cycle asks {demand_nm:.1} N m at the shaft but the powertrain has {available_nm:.1} N m ({what})"
)]
pub struct TraceMiss {
    pub time_s: f64,
    pub speed_kmh: f64,
    pub gear: usize,
    pub shaft_speed_rpm: f64,
    pub demand_nm: f64,
    pub available_nm: f64,
    pub what: String,
}

/// Losses by component, J.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Losses {
    pub engine_j: f64,
    pub motor_j: f64,
    pub battery_j: f64,
    pub converter_j: f64,
    pub driveline_j: f64,
    pub brakes_j: f64,
    pub auxiliary_j: f64,
    /// The auxiliaries' supply: the alternator (conventional) or the DC/DC converter (hybrid).
    pub supply_j: f64,
}

impl Losses {
    pub fn total_j(&self) -> f64 {
        self.engine_j
            + self.motor_j
            + self.battery_j
            + self.converter_j
            + self.driveline_j
            + self.brakes_j
            + self.auxiliary_j
            + self.supply_j
    }

    fn add(&mut self, o: &Losses) {
        self.engine_j += o.engine_j;
        self.motor_j += o.motor_j;
        self.battery_j += o.battery_j;
        self.converter_j += o.converter_j;
        self.driveline_j += o.driveline_j;
        self.brakes_j += o.brakes_j;
        self.auxiliary_j += o.auxiliary_j;
        self.supply_j += o.supply_j;
    }
}

/// Energy and consumption totals over a phase, a cycle or a run.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Totals {
    pub duration_s: f64,
    pub distance_m: f64,
    pub fuel_g: f64,
    pub fuel_energy_j: f64,
    /// Energy the battery gave from its open-circuit source (negative when it was charged).
    pub battery_energy_out_j: f64,
    /// Battery energy change at nominal voltage, U_nom * integral of I (GTR 15 Annex 8's
    /// Delta E_REESS), Wh; positive when charged.
    pub ress_energy_change_wh: f64,
    /// Positive work at the wheels (the WLTP cycle energy of this span).
    pub wheel_traction_j: f64,
    /// Braking work at the wheels, as a positive number.
    pub wheel_braking_j: f64,
    pub em_motoring_mech_j: f64,
    pub em_generating_mech_j: f64,
    /// The part of `em_generating_mech_j` recovered while braking.
    pub em_regen_mech_j: f64,
    pub em_electric_in_j: f64,
    pub em_electric_out_j: f64,
    pub losses: Losses,
    pub trace_misses: usize,
}

impl Totals {
    fn add(&mut self, o: &Totals) {
        self.duration_s += o.duration_s;
        self.distance_m += o.distance_m;
        self.fuel_g += o.fuel_g;
        self.fuel_energy_j += o.fuel_energy_j;
        self.battery_energy_out_j += o.battery_energy_out_j;
        self.ress_energy_change_wh += o.ress_energy_change_wh;
        self.wheel_traction_j += o.wheel_traction_j;
        self.wheel_braking_j += o.wheel_braking_j;
        self.em_motoring_mech_j += o.em_motoring_mech_j;
        self.em_generating_mech_j += o.em_generating_mech_j;
        self.em_regen_mech_j += o.em_regen_mech_j;
        self.em_electric_in_j += o.em_electric_in_j;
        self.em_electric_out_j += o.em_electric_out_j;
        self.losses.add(&o.losses);
        self.trace_misses += o.trace_misses;
    }

    /// The sum of several totals.
    pub fn sum<'a>(items: impl IntoIterator<Item = &'a Totals>) -> Totals {
        let mut t = Totals::default();
        for o in items {
            t.add(o);
        }
        t
    }

    /// Net wheel energy (traction minus braking), J.
    pub fn wheel_net_j(&self) -> f64 {
        self.wheel_traction_j - self.wheel_braking_j
    }

    /// `(fuel + battery) - (wheel + losses)`, relative to the larger side: zero when the balance
    /// closes.
    pub fn energy_balance_error(&self) -> f64 {
        let supplied = self.fuel_energy_j + self.battery_energy_out_j;
        let used = self.wheel_net_j() + self.losses.total_j();
        (supplied - used) / supplied.abs().max(used.abs()).max(1.0)
    }
}

/// One step of the trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    pub time_s: f64,
    pub speed_m_s: f64,
    pub phase: usize,
    pub gear: usize,
    pub mode: Mode,
    pub engine_speed_rad_s: f64,
    pub engine_torque_nm: f64,
    pub em_speed_rad_s: f64,
    pub em_torque_nm: f64,
    /// Friction brake torque at the wheels (negative).
    pub brake_torque_nm: f64,
    pub fuel_rate_g_s: f64,
    pub battery_current_a: f64,
    pub battery_voltage_v: f64,
    /// SoC at the end of the step.
    pub soc: f64,
    pub s: f64,
}

/// The outcome of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub records: Vec<StepRecord>,
    /// Totals per phase of the cycle, in the cycle's phase order.
    pub phases: Vec<Totals>,
    pub totals: Totals,
    pub start: Start,
    pub end: Start,
    /// The least and the greatest equivalence factor the steps ran at (ECMS; `None` for the
    /// conventional vehicle and an empty cycle), kept whether or not the trace is.
    pub s_range: Option<(f64, f64)>,
}

/// Runs `demand` (one cycle) through the powertrain.
pub fn simulate(
    vehicle: &Vehicle,
    demand: &Demand,
    phases: usize,
    manager: Manager<'_>,
    start: Start,
    options: Options,
) -> Result<Run, TraceMiss> {
    let mut phase_totals = vec![Totals::default(); phases.max(1)];
    let mut records = Vec::with_capacity(if options.keep_trace {
        demand.steps.len()
    } else {
        0
    });
    let mut soc = start.soc;
    let mut level = start.level;
    let mut integral_s = start.soc_error_integral_s;
    let mut s_range: Option<(f64, f64)> = None;
    let drive = &vehicle.drive;
    let ecms = Ecms {
        engine: &vehicle.engine,
        motor: &drive.motor,
        battery: &drive.battery,
        settings: &drive.ecms,
        auxiliary_power_w: vehicle.auxiliary.battery_power_w(),
    };
    for (index, step) in demand.steps.iter().enumerate() {
        let (outcome, s) = match manager {
            Manager::IceOnly => (ice_only_step(vehicle, step, options)?, f64::NAN),
            Manager::Replay(splits) => {
                let split = *splits
                    .get(index)
                    .ok_or_else(|| miss(step, 0.0, "no split given for this step"))?;
                (hybrid_step(vehicle, step, soc, split)?, f64::NAN)
            }
            Manager::Ecms(policy) => {
                let (next, s) = policy.step(level, soc, integral_s);
                level = next;
                integral_s = policy.integral_after(level, soc, step.duration_s, integral_s);
                s_range = Some(s_range.map_or((s, s), |(lo, hi)| (lo.min(s), hi.max(s))));
                // A miss is counted as in the conventional vehicle: the step delivers what it
                // can, and where it can deliver nothing the driveline is opened.
                let (split, plant_step, missed) = match ecms.decide(step, soc, s) {
                    Ok(split) => (split, *step, false),
                    Err(_) if options.allow_misses => match best_effort(&ecms, step, soc, s) {
                        Some(split) => (split, *step, true),
                        None => (Split::OFF, decoupled(step), true),
                    },
                    Err(short) => {
                        return Err(miss(
                            step,
                            short.available_nm,
                            "engine full load plus EM envelope within the battery's limits",
                        ));
                    }
                };
                let mut outcome = hybrid_step(vehicle, &plant_step, soc, split)?;
                outcome.totals.trace_misses = usize::from(missed);
                (outcome, s)
            }
        };
        let totals = &mut phase_totals[step.phase.min(phases.max(1) - 1)];
        totals.add(&outcome.totals);
        soc = outcome.soc_end;
        if options.keep_trace {
            records.push(StepRecord {
                s,
                soc,
                ..outcome.record
            });
        }
    }
    let totals = Totals::sum(&phase_totals);
    Ok(Run {
        records,
        phases: phase_totals,
        totals,
        start,
        end: Start {
            soc,
            level,
            soc_error_integral_s: integral_s,
        },
        s_range,
    })
}

/// What one plant step produced.
struct StepOutcome {
    record: StepRecord,
    totals: Totals,
    soc_end: f64,
}

fn miss(step: &StepDemand, available_nm: f64, what: &str) -> TraceMiss {
    TraceMiss {
        time_s: step.time_s,
        speed_kmh: step.speed_m_s * 3.6,
        gear: step.gear,
        shaft_speed_rpm: step.shaft_speed_rad_s / crate::powertrain::RPM_TO_RAD_S,
        demand_nm: step.shaft_torque_nm,
        available_nm,
        what: what.to_string(),
    }
}

/// A step with the converter open and the shaft at rest: nothing reaches the wheels.
fn decoupled(step: &StepDemand) -> StepDemand {
    StepDemand {
        converter: Converter::Open,
        shaft_speed_rad_s: 0.0,
        shaft_torque_nm: 0.0,
        ..*step
    }
}

/// With misses allowed: the largest fraction of the demand the ECMS can meet (bisection).
fn best_effort(ecms: &Ecms, step: &StepDemand, soc: f64, s: f64) -> Option<Split> {
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut found = None;
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        let scaled = StepDemand {
            shaft_torque_nm: step.shaft_torque_nm * mid,
            ..*step
        };
        match ecms.decide(&scaled, soc, s) {
            Ok(split) => {
                found = Some(split);
                lo = mid;
            }
            Err(_) => hi = mid,
        }
    }
    found
}

/// Record and totals common to both plants.
fn base_outcome(step: &StepDemand, soc: f64) -> StepOutcome {
    StepOutcome {
        record: StepRecord {
            time_s: step.time_s,
            speed_m_s: step.speed_m_s,
            phase: step.phase,
            gear: step.gear,
            mode: Mode::Standstill,
            engine_speed_rad_s: 0.0,
            engine_torque_nm: 0.0,
            em_speed_rad_s: 0.0,
            em_torque_nm: 0.0,
            brake_torque_nm: 0.0,
            fuel_rate_g_s: 0.0,
            battery_current_a: 0.0,
            battery_voltage_v: 0.0,
            soc,
            s: f64::NAN,
        },
        totals: Totals {
            duration_s: step.duration_s,
            distance_m: step.distance_m,
            ..Totals::default()
        },
        soc_end: soc,
    }
}

/// Driveline bookkeeping for a shaft torque delivered to the converter: converter and
/// driveline losses, wheel work and friction brakes. Returns the brake torque at the wheels.
fn driveline(
    vehicle: &Vehicle,
    step: &StepDemand,
    shaft_torque_nm: f64,
    totals: &mut Totals,
) -> f64 {
    let dt = step.duration_s;
    let tr = &vehicle.transmission;
    let (turbine_torque_nm, slip_loss_j) = match step.converter {
        Converter::Open => (0.0, 0.0),
        Converter::Locked => (shaft_torque_nm, 0.0),
        Converter::Slipping => (
            shaft_torque_nm,
            shaft_torque_nm * (step.shaft_speed_rad_s - step.turbine_speed_rad_s) * dt,
        ),
    };
    let transmitted_wheel_nm = if step.gear == 0 {
        0.0
    } else {
        tr.wheel_torque_nm(step.gear, turbine_torque_nm)
    };
    let driveline_loss_j = (turbine_torque_nm * step.turbine_speed_rad_s
        - transmitted_wheel_nm * step.wheel_speed_rad_s)
        * dt;
    let brake_torque_nm = if step.kind == StepKind::Braking {
        (step.wheel_torque_nm - transmitted_wheel_nm).min(0.0)
    } else {
        0.0
    };
    let wheel_nm = transmitted_wheel_nm + brake_torque_nm;
    let wheel_j = wheel_nm * step.wheel_speed_rad_s * dt;
    if wheel_j >= 0.0 {
        totals.wheel_traction_j += wheel_j;
    } else {
        totals.wheel_braking_j -= wheel_j;
    }
    totals.losses.converter_j += slip_loss_j;
    totals.losses.driveline_j += driveline_loss_j;
    totals.losses.brakes_j += -brake_torque_nm * step.wheel_speed_rad_s * dt;
    brake_torque_nm
}

/// The conventional vehicle's step.
fn ice_only_step(
    vehicle: &Vehicle,
    step: &StepDemand,
    options: Options,
) -> Result<StepOutcome, TraceMiss> {
    let engine = &vehicle.engine;
    let aux = &vehicle.auxiliary;
    let dt = step.duration_s;
    let mut out = base_outcome(step, f64::NAN);
    // Engine speed: the shaft's, or idle when the converter is open or the vehicle stands.
    let w = if step.kind == StepKind::Standstill || step.converter == Converter::Open {
        engine.idle_speed_rad_s
    } else {
        step.shaft_speed_rad_s.max(engine.idle_speed_rad_s)
    };
    let aux_torque_nm = aux.power_w / (aux.alternator_efficiency * w);
    let wanted_nm = step.shaft_torque_nm + aux_torque_nm;
    let max_nm = engine.max_torque_nm(w);
    let motoring_nm = engine.motoring_torque_nm(w);
    let mut engine_nm = wanted_nm.max(motoring_nm);
    if engine_nm > max_nm {
        if !options.allow_misses {
            return Err(miss(step, max_nm - aux_torque_nm, "engine full load"));
        }
        engine_nm = max_nm;
        out.totals.trace_misses = 1;
    }
    let shaft_nm = engine_nm - aux_torque_nm;
    let fuel_g_s = engine.fuel_rate_g_s(w, engine_nm);
    let fuel_g = fuel_g_s * dt;
    let t = &mut out.totals;
    t.fuel_g = fuel_g;
    t.fuel_energy_j = engine.fuel.energy_j(fuel_g);
    t.losses.engine_j = t.fuel_energy_j - engine_nm * w * dt;
    t.losses.supply_j = (aux_torque_nm * w - aux.power_w) * dt;
    t.losses.auxiliary_j = aux.power_w * dt;
    // At standstill and with the converter open the shaft demand is zero: the engine's whole
    // output goes to the alternator.
    out.record.brake_torque_nm = driveline(vehicle, step, shaft_nm, t);
    out.record.mode = match step.kind {
        StepKind::Standstill => Mode::Standstill,
        StepKind::Braking if step.converter == Converter::Open => Mode::FrictionBrake,
        StepKind::Braking if engine_nm <= motoring_nm => Mode::Overrun,
        _ => Mode::Engine,
    };
    out.record.engine_speed_rad_s = w;
    out.record.engine_torque_nm = engine_nm;
    out.record.fuel_rate_g_s = fuel_g_s;
    Ok(out)
}

/// The hybrid's step for the controller's split.
fn hybrid_step(
    vehicle: &Vehicle,
    step: &StepDemand,
    soc: f64,
    split: Split,
) -> Result<StepOutcome, TraceMiss> {
    let drive = &vehicle.drive;
    let (engine, motor, battery) = (&vehicle.engine, &drive.motor, &drive.battery);
    let dt = step.duration_s;
    // Decoupled from the wheels (standstill, converter open), a running engine idles.
    let decoupled = step.kind == StepKind::Standstill || step.converter == Converter::Open;
    let w = match (decoupled && split.engine_on, step.kind) {
        (true, _) => engine.idle_speed_rad_s,
        (false, StepKind::Standstill) => 0.0,
        (false, _) => step.shaft_speed_rad_s,
    };
    let mut out = base_outcome(step, soc);
    let em_power_w = if w > 0.0 {
        motor.electric_power_w(w, split.em_torque_nm)
    } else {
        0.0
    };
    let battery_power_w = em_power_w + vehicle.auxiliary.battery_power_w();
    let current_a = battery
        .current_a(soc, battery_power_w)
        .map_err(|_| miss(step, 0.0, "the battery cannot supply the auxiliaries"))?;
    let ocv_v = battery.open_circuit_voltage_v(soc);
    let soc_end = battery.soc_after(soc, current_a, dt);
    let fuel_g_s = if split.engine_on {
        engine.fuel_rate_g_s(w, split.engine_torque_nm)
    } else {
        0.0
    };
    let fuel_g = fuel_g_s * dt;
    let t = &mut out.totals;
    t.fuel_g = fuel_g;
    t.fuel_energy_j = engine.fuel.energy_j(fuel_g);
    t.battery_energy_out_j = ocv_v * current_a * dt;
    t.ress_energy_change_wh = -battery.nominal_voltage_v() * current_a * dt / 3600.0;
    let em_mech_j = split.em_torque_nm * w * dt;
    if em_mech_j >= 0.0 {
        t.em_motoring_mech_j = em_mech_j;
    } else {
        t.em_generating_mech_j = -em_mech_j;
        if step.kind == StepKind::Braking {
            t.em_regen_mech_j = -em_mech_j;
        }
    }
    if em_power_w >= 0.0 {
        t.em_electric_in_j = em_power_w * dt;
    } else {
        t.em_electric_out_j = -em_power_w * dt;
    }
    if split.engine_on {
        t.losses.engine_j = t.fuel_energy_j - split.engine_torque_nm * w * dt;
    }
    t.losses.motor_j = (em_power_w * dt) - em_mech_j;
    t.losses.battery_j = battery.resistance_ohm(current_a > 0.0) * current_a * current_a * dt;
    t.losses.auxiliary_j = vehicle.auxiliary.power_w * dt;
    t.losses.supply_j = (vehicle.auxiliary.battery_power_w() - vehicle.auxiliary.power_w) * dt;
    let shaft_nm = split.engine_torque_nm + split.em_torque_nm;
    out.record.brake_torque_nm = driveline(vehicle, step, shaft_nm, t);
    out.record.mode = match (step.kind, split.engine_on) {
        _ if decoupled && split.engine_on => Mode::IdleCharge,
        (StepKind::Standstill, _) => Mode::Standstill,
        (StepKind::Braking, _) if split.em_torque_nm < 0.0 => Mode::Regen,
        (StepKind::Braking, _) => Mode::FrictionBrake,
        (StepKind::Traction, false) => Mode::Electric,
        (StepKind::Traction, true) if split.em_torque_nm > 0.0 => Mode::Assist,
        (StepKind::Traction, true) if split.em_torque_nm < 0.0 => Mode::Charge,
        (StepKind::Traction, true) => Mode::Engine,
    };
    out.record.engine_speed_rad_s = if split.engine_on { w } else { 0.0 };
    out.record.engine_torque_nm = split.engine_torque_nm;
    out.record.em_speed_rad_s = w;
    out.record.em_torque_nm = split.em_torque_nm;
    out.record.fuel_rate_g_s = fuel_g_s;
    out.record.battery_current_a = current_a;
    out.record.battery_voltage_v = battery.terminal_voltage_v(soc, current_a);
    out.soc_end = soc_end;
    Ok(out)
}
