//! The candidate splits of one step and their feasibility, paper eq. 10, for any energy manager
//! that searches a grid: the ECMS's choice per step, the DP's tables of every step (`ems::dp`),
//! and a rule-based manager's allowed splits.
//!
//! In traction the engine gives the rest of the demand (`T_ICE = T_req - T_EM` in P2; the
//! layout relates the two torques to the demand), within its full load, and the EM stays inside
//! its envelope at its own speed; the battery must supply (or take) the EM's
//! electrical power plus the auxiliaries within its current limits and its SoC window, computed
//! with the plant's eq. 7 so the plant never meets a current a manager did not allow.

use std::ops::Range;

use super::Split;
use super::engine_state::turns;
use crate::powertrain::layout::{EmDemand, EngineWhileRecovering, Layout};
use crate::powertrain::step::{StepDemand, StepKind};
use crate::powertrain::transmission::Converter;
use crate::powertrain::{battery::Battery, engine::Engine, motor::Motor};

/// What bounds the candidates of a step: the powertrain's components and the grid.
#[derive(Debug, Clone, Copy)]
pub struct Candidates<'a> {
    pub engine: &'a Engine,
    pub motor: &'a Motor,
    pub battery: &'a Battery,
    /// Where the EM sits.
    pub layout: Layout,
    /// What the auxiliaries draw from the traction battery, W.
    pub auxiliary_power_w: f64,
    /// EM torque candidates per step, across the EM's torque envelope.
    pub torque_grid_points: usize,
    /// Pure electric driving (K0 open in traction) only up to this vehicle speed.
    pub electric_drive_max_speed_m_s: f64,
}

impl Candidates<'_> {
    /// Eq. 10's battery side: whether the battery can supply (or take) the EM's electrical power
    /// plus the auxiliaries for this step without leaving its current limits or its SoC window.
    /// With `window` false only the current limits count.
    #[inline]
    pub fn battery_allows(
        &self,
        ocv_v: f64,
        soc: f64,
        dt_s: f64,
        em_power_w: f64,
        window: bool,
    ) -> bool {
        let b = self.battery;
        match b.current_at_ocv_a(ocv_v, em_power_w + self.auxiliary_power_w) {
            Ok(i) => {
                let next = b.soc_after(soc, i, dt_s);
                let leaves_window = (i > 0.0 && next < b.soc_min) || (i < 0.0 && next > b.soc_max);
                b.current_allowed(i) && !(window && leaves_window)
            }
            Err(_) => false,
        }
    }

    /// A held engine's part of a split chosen for the EM: running at zero torque where the
    /// split would stop it, decoupled from a recovering EM, where it can run (coupled at the
    /// shaft's speed when that is at least idle, or idling with the converter open).
    pub fn kept_on(&self, step: &StepDemand, split: Split) -> Split {
        let stops = !turns(&split);
        let decoupled_while_recovering =
            self.layout.engine_while_recovering() == EngineWhileRecovering::Decoupled;
        let can_run = step.converter == Converter::Open
            || step.shaft_speed_rad_s >= self.engine.idle_speed_rad_s;
        if stops && step.kind != StepKind::Traction && decoupled_while_recovering && can_run {
            Split {
                engine_on: true,
                engine_torque_nm: 0.0,
                ..split
            }
        } else {
            split
        }
    }

    /// The engine's full load at a shaft speed, or zero where it cannot run (below idle, above
    /// its top speed).
    pub fn engine_full_load_nm(&self, w: f64) -> f64 {
        let engine = self.engine;
        if w >= engine.idle_speed_rad_s && w <= engine.max_speed_rad_s() {
            engine.max_torque_nm(w)
        } else {
            0.0
        }
    }

    /// The EM's speed in a step driven with the engine's side at the step's shaft speed.
    #[inline]
    pub fn em_speed_rad_s(&self, step: &StepDemand) -> f64 {
        self.layout.em_speed_rad_s(step, step.shaft_speed_rad_s)
    }

    /// The step's demand at the EM's place (`None` where the EM cannot reach the wheels).
    #[inline]
    pub fn demand_at_em(&self, step: &StepDemand) -> Option<EmDemand> {
        self.layout.demand_at_em(step, self.engine)
    }

    /// The most shaft torque engine and EM can give in a step.
    pub fn traction_limit_nm(&self, step: &StepDemand) -> f64 {
        let em_max = self.motor.max_torque_nm(self.em_speed_rad_s(step));
        let ice_max = self.engine_full_load_nm(step.shaft_speed_rad_s);
        self.layout.shaft_equivalent_nm(step, ice_max, em_max)
    }

    /// Braking with the engine off: the EM torques from the strongest the EM allows towards the
    /// braking demand at its place (negative) to none, evenly on the grid, with the engine
    /// decoupled, or dragged at its motoring torque with the fuel cut where the layout couples
    /// it to the EM. A braking lighter than the dragged engine's motoring torque leaves the
    /// EM nothing: the engine then runs coupled, its fuel not cut, at the torque the braking
    /// asks of it (as the conventional vehicle's does).
    pub fn regen(&self, step: &StepDemand) -> impl Iterator<Item = Split> + use<> {
        let at_em = self.demand_at_em(step);
        let t_lo = at_em.map_or(0.0, |d| {
            d.torque_nm
                .max(-self.motor.max_torque_nm(self.em_speed_rad_s(step)))
        });
        let n = if at_em.is_some() {
            self.torque_grid_points
        } else {
            0
        };
        let dragged = match self.layout.engine_while_recovering() {
            EngineWhileRecovering::Decoupled => None,
            EngineWhileRecovering::Dragged => {
                Some(self.engine.motoring_torque_nm(step.shaft_speed_rad_s))
            }
        };
        let light = dragged
            .filter(|&motoring_nm| step.shaft_torque_nm > motoring_nm)
            .map(|_| Split {
                engine_on: true,
                engine_torque_nm: step.shaft_torque_nm,
                em_torque_nm: 0.0,
            });
        let n = if light.is_some() { 0 } else { n };
        let grid = (0..n).map(move |k| Split {
            engine_on: false,
            engine_torque_nm: dragged.unwrap_or(0.0),
            em_torque_nm: t_lo * (1.0 - k as f64 / (n - 1) as f64),
        });
        light.into_iter().chain(grid)
    }

    /// Traction with the engine off and decoupled: the EM alone, where the layout, its envelope
    /// and the pure-electric speed limit allow (the battery not yet checked).
    pub fn electric(&self, step: &StepDemand) -> Option<Split> {
        if !self.layout.drives_electrically() {
            return None;
        }
        let t_req = self.demand_at_em(step)?.torque_nm;
        (t_req <= self.motor.max_torque_nm(self.em_speed_rad_s(step))
            && step.speed_m_s <= self.electric_drive_max_speed_m_s)
            .then_some(Split {
                em_torque_nm: t_req,
                ..Split::OFF
            })
    }

    /// Traction with the engine on and coupled, the engine giving what the EM leaves of the
    /// demand (eq. 10) within its full load and the EM within its envelope (the battery not yet
    /// checked), in this order: the engine alone; then, with `grid`, the EM torques evenly
    /// across its envelope and the EM giving what the engine's full load leaves. None where the
    /// engine cannot run at this speed.
    pub fn engine_on(&self, step: &StepDemand, grid: bool) -> impl Iterator<Item = Split> + use<> {
        let on = self.engine_on_grid(step, grid);
        let grid_torques = (0..on.grid_points).map(move |k| on.grid_torque_nm(k));
        let rest = (on.grid_points > 0).then_some(on.rest_nm);
        let alone = (on.ice_max_nm > 0.0).then_some(0.0);
        alone
            .into_iter()
            .chain(grid_torques)
            .chain(rest)
            .filter_map(move |t_em: f64| on.split(t_em))
    }

    /// The bounds of [`Candidates::engine_on`] resolved once a step, for a manager that walks
    /// the candidates in a plain loop ([`EngineOnGrid::for_each_em_torque`]).
    #[inline]
    pub fn engine_on_grid(&self, step: &StepDemand, grid: bool) -> EngineOnGrid {
        let layout = self.layout;
        let em_max_nm = self.motor.max_torque_nm(self.em_speed_rad_s(step));
        let ice_max_nm = self.engine_full_load_nm(step.shaft_speed_rad_s);
        let grid_points = if ice_max_nm > 0.0 && grid {
            self.torque_grid_points
        } else {
            0
        };
        EngineOnGrid {
            layout,
            step: *step,
            em_max_nm,
            ice_max_nm,
            grid_points,
            rest_nm: if grid_points > 0 {
                layout.em_torque_nm(step, ice_max_nm)
            } else {
                0.0
            },
            // The layout's relation resolved once a step, not once a candidate: in P1 and P2
            // the engine gives `T_req - T_EM` (eq. 10) and nothing else bounds the EM.
            direct: layout.shares_the_shaft(),
        }
    }
}

/// The most EM torques [`EngineOnGrid::for_each_em_torques`] gives at a time.
pub const GRID_CHUNK: usize = 32;

/// The engine-on candidates of one step (see [`Candidates::engine_on`]).
#[derive(Debug, Clone, Copy)]
pub struct EngineOnGrid {
    layout: Layout,
    step: StepDemand,
    em_max_nm: f64,
    /// The engine's full load at the step's shaft speed (zero where it cannot run).
    pub ice_max_nm: f64,
    /// EM torques on the grid (none without the grid or where the engine cannot run).
    pub grid_points: usize,
    /// The EM torque that leaves the engine its full load (with the grid; else zero, unused).
    pub rest_nm: f64,
    direct: bool,
}

impl EngineOnGrid {
    /// The `k`-th EM torque of the grid, from the envelope's generating end to its motoring end.
    #[inline]
    pub fn grid_torque_nm(&self, k: usize) -> f64 {
        let em_max = self.em_max_nm;
        -em_max + 2.0 * em_max * k as f64 / (self.grid_points - 1) as f64
    }

    /// The grid's indices outside of which no EM torque is feasible: in P1 and P2 exactly the
    /// feasible ones, found by bisection, since along the grid the EM's torque never falls and
    /// the engine's (`T_req - T_EM`) never rises, so each bound of eq. 10 holds on a prefix or
    /// a suffix of it; in the other layouts the whole grid.
    pub fn grid_indices(&self) -> Range<usize> {
        let n = self.grid_points;
        if !self.direct || n < 2 {
            return 0..n;
        }
        let t_req = self.step.shaft_torque_nm;
        // The grid's first torque is exactly -em_max, so `|T_EM| <= em_max` is `T_EM <= em_max`.
        let within = |k: usize, above_full_load: bool| {
            let t_em = self.grid_torque_nm(k);
            let t_ice = t_req - t_em;
            if above_full_load {
                t_ice > self.ice_max_nm
            } else {
                t_ice >= 0.0 && t_em <= self.em_max_nm
            }
        };
        let lo = first_false(n, |k| within(k, true));
        let hi = first_false(n, |k| within(k, false));
        lo..hi.max(lo)
    }

    /// Calls `f` with the EM torques of every candidate that can be feasible, in
    /// [`Candidates::engine_on`]'s order ([`EngineOnGrid::split`] tells which are), at most
    /// [`GRID_CHUNK`] at a time: a manager prices each slice in loops the compiler vectorises.
    #[inline]
    pub fn for_each_em_torques(&self, mut f: impl FnMut(&[f64])) {
        if self.ice_max_nm > 0.0 {
            f(&[0.0]);
        }
        let mut torques = [0.0; GRID_CHUNK];
        let grid = self.grid_indices();
        let mut k = grid.start;
        while k < grid.end {
            let chunk = &mut torques[..(grid.end - k).min(GRID_CHUNK)];
            for (t, j) in chunk.iter_mut().zip(k..) {
                *t = self.grid_torque_nm(j);
            }
            f(chunk);
            k += chunk.len();
        }
        if self.grid_points > 0 {
            f(&[self.rest_nm]);
        }
    }

    /// Eq. 10 for the EM at `t_em`: the split with the engine giving the rest, if the engine's
    /// torque is within its full load and the EM's within its envelope.
    #[inline]
    pub fn split(&self, t_em: f64) -> Option<Split> {
        let step = &self.step;
        let t_ice = if self.direct {
            step.shaft_torque_nm - t_em
        } else {
            staged_engine_torque_nm(&self.layout, step, t_em)
        };
        (t_ice >= 0.0
            && t_ice <= self.ice_max_nm
            && t_em.abs() <= self.em_max_nm
            && (self.direct || staged_em_torque_allowed(&self.layout, step, t_em)))
        .then_some(Split {
            engine_on: true,
            engine_torque_nm: t_ice,
            em_torque_nm: t_em,
        })
    }
}

/// The first index in `0..n` where `holds` is false, for a `holds` true on a prefix (`n` if
/// it holds everywhere).
fn first_false(n: usize, holds: impl Fn(usize) -> bool) -> usize {
    let (mut lo, mut hi) = (0, n);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if holds(mid) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The engine torque for `t_em` in a layout with a stage between the EM and the engine's
/// shaft (P0, P3, P4), out of line: the per-candidate loop of P1 and P2, the paper's, stays
/// small enough to be inlined whole.
#[inline(never)]
fn staged_engine_torque_nm(layout: &Layout, step: &StepDemand, t_em: f64) -> f64 {
    layout.engine_torque_nm(step, t_em)
}

/// [`Layout::allows_em_torque`], out of line as [`staged_engine_torque_nm`].
#[inline(never)]
fn staged_em_torque_allowed(layout: &Layout, step: &StepDemand, t_em: f64) -> bool {
    layout.allows_em_torque(step, t_em)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::{Cycle, Standard};
    use crate::demand::Demand;
    use crate::powertrain::layout::LayoutKind;
    use crate::vehicle::Vehicle;

    fn shipped(file: &str) -> Vehicle {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("vehicles")
            .join(file);
        crate::spec::load(&path).unwrap()
    }

    fn grid_of(v: &Vehicle) -> Candidates<'_> {
        Candidates {
            engine: &v.engine,
            motor: &v.drive.motor,
            battery: &v.drive.battery,
            layout: v.layout,
            auxiliary_power_w: v.auxiliary.battery_power_w(),
            torque_grid_points: v.drive.ecms.torque_grid_points,
            electric_drive_max_speed_m_s: v.drive.ecms.electric_drive_max_speed_m_s,
        }
    }

    /// The traction steps of the WLTC and US06 on a vehicle, each at several shares of its
    /// torque (generating, none, part, full and beyond the engine's reach).
    fn traction_steps(v: &Vehicle) -> Vec<StepDemand> {
        let mut out = Vec::new();
        for cycle in [
            Cycle::wltc_class3b(),
            Standard::by_name("us06").unwrap().cycle(),
        ] {
            let demand = Demand::new(v, &cycle, v.drive.battery.mass_kg());
            for step in demand.steps.iter().filter(|s| s.kind == StepKind::Traction) {
                for fraction in [-0.5, 0.0, 0.3, 1.0, 2.5] {
                    out.push(step.with_torque_scaled(fraction));
                }
            }
        }
        out
    }

    #[test]
    fn grid_indices_are_exactly_the_feasible_grid_in_p1_and_p2() {
        for file in ["p2_phev.toml", "p2_mhev.toml"] {
            for kind in [LayoutKind::P1, LayoutKind::P2] {
                let v = shipped(file).with_layout(kind).unwrap();
                let grid = grid_of(&v);
                let (mut feasible_total, mut partial_steps) = (0, 0);
                for step in traction_steps(&v) {
                    let on = grid.engine_on_grid(&step, true);
                    let feasible: Vec<usize> = (0..on.grid_points)
                        .filter(|&k| on.split(on.grid_torque_nm(k)).is_some())
                        .collect();
                    assert_eq!(on.grid_indices().collect::<Vec<_>>(), feasible);
                    feasible_total += feasible.len();
                    partial_steps += usize::from(!feasible.is_empty() && feasible.len() < 41);
                }
                // the sweep reaches both bounds of eq. 10 and steps with none feasible
                assert!(
                    feasible_total > 10_000 && partial_steps > 1_000,
                    "{file} {kind:?}"
                );
            }
        }
    }

    #[test]
    fn the_em_torques_in_slices_are_engine_on_s_candidates_in_every_layout() {
        let kinds = [
            LayoutKind::P0,
            LayoutKind::P1,
            LayoutKind::P2,
            LayoutKind::P3,
            LayoutKind::P4,
        ];
        for kind in kinds {
            let v = shipped("p2_phev.toml").with_layout(kind).unwrap();
            let grid = grid_of(&v);
            for step in traction_steps(&v).iter().step_by(7) {
                for with_grid in [true, false] {
                    let on = grid.engine_on_grid(step, with_grid);
                    let bits = |s: Split| {
                        let Split {
                            engine_on,
                            engine_torque_nm: ice,
                            em_torque_nm: em,
                        } = s;
                        (engine_on, ice.to_bits(), em.to_bits())
                    };
                    let mut sliced = Vec::new();
                    on.for_each_em_torques(|torques| {
                        assert!(!torques.is_empty() && torques.len() <= GRID_CHUNK);
                        sliced.extend(torques.iter().filter_map(|&t| on.split(t)).map(bits));
                    });
                    let listed: Vec<_> = grid.engine_on(step, with_grid).map(bits).collect();
                    assert_eq!(sliced, listed, "{kind:?}");
                }
            }
        }
    }
}
