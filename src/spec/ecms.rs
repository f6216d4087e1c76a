//! `[ecms]` and `[ecms.hysteresis]`: the controller's grid and the equivalence-factor policy.

use super::bounds::{
    ADAPTIVE_KI_PER_S, ADAPTIVE_KP, ELECTRIC_DRIVE_MAX_SPEED_KMH, EQUIVALENCE_FACTOR,
    ICE_MAX_EFFICIENCY, S_SEARCH, TORQUE_GRID_POINTS,
};
use super::error::SpecError;
use super::locate::Ctx;
use super::schema::{EcmsSpec, SPolicySpec};
use crate::control::adaptive::{Adaptive, PiGains};
use crate::control::equivalence::{Hysteresis, SPolicy};
use crate::control::settings::EcmsSettings;
use crate::powertrain::battery::Battery;

/// The ECMS settings; the hysteresis bands and the adaptive reference must lie inside
/// `battery`'s SoC window; the adaptive policy sustains `soc_initial` unless told otherwise.
pub(super) fn build(
    c: &Ctx,
    e: &EcmsSpec,
    battery: &Battery,
    soc_initial: f64,
) -> Result<EcmsSettings, SpecError> {
    let n = c.whole(
        "ecms.torque_grid_points",
        e.torque_grid_points,
        TORQUE_GRID_POINTS,
    )?;
    let lo = c.range("ecms.s_search_min", e.s_search_min, S_SEARCH)?;
    let hi = c.range("ecms.s_search_max", e.s_search_max, S_SEARCH)?;
    c.check(
        hi > lo,
        "ecms.s_search_max",
        hi,
        &format!("above s_search_min ({lo})"),
    )?;
    let (lo_soc, hi_soc) = (battery.soc_min, battery.soc_max);
    let adaptive = match &e.adaptive {
        Some(a) => {
            let gains = PiGains {
                kp: c.range("ecms.adaptive.kp", a.kp, ADAPTIVE_KP)?,
                ki_per_s: c.range("ecms.adaptive.ki_per_s", a.ki_per_s, ADAPTIVE_KI_PER_S)?,
            };
            if let Some(soc) = a.soc_ref {
                c.check(
                    soc > lo_soc && soc < hi_soc,
                    "ecms.adaptive.soc_ref",
                    soc,
                    &format!("inside the SoC window ({lo_soc}, {hi_soc})"),
                )?;
            }
            Some((gains, a.soc_ref.unwrap_or(soc_initial)))
        }
        None => None,
    };
    let policy = match e.s_policy {
        SPolicySpec::Adaptive => {
            let s =
                e.s.ok_or_else(|| c.err("ecms.s", "the adaptive policy needs `s` (its s0)"))?;
            let (gains, soc_ref) = adaptive.ok_or_else(|| {
                c.err(
                    "ecms.adaptive",
                    "the adaptive policy needs an [ecms.adaptive] table",
                )
            })?;
            SPolicy::Adaptive(Adaptive {
                s0: c.range("ecms.s", s, EQUIVALENCE_FACTOR)?,
                gains,
                soc_ref,
                deplete_s: None,
            })
        }
        SPolicySpec::Constant => {
            let s =
                e.s.ok_or_else(|| c.err("ecms.s", "the constant policy needs `s`"))?;
            SPolicy::Constant(c.range("ecms.s", s, EQUIVALENCE_FACTOR)?)
        }
        SPolicySpec::SocHysteresis => {
            let h = e.hysteresis.as_ref().ok_or_else(|| {
                c.err(
                    "ecms.hysteresis",
                    "the soc_hysteresis policy needs an [ecms.hysteresis] table",
                )
            })?;
            let f = |name: &str| format!("ecms.hysteresis.{name}");
            for (name, s) in [("s_low", h.s_low), ("s_mid", h.s_mid), ("s_high", h.s_high)] {
                c.range(&f(name), s, EQUIVALENCE_FACTOR)?;
            }
            c.check(
                h.s_mid >= h.s_low,
                &f("s_mid"),
                h.s_mid,
                &format!(">= s_low ({})", h.s_low),
            )?;
            c.check(
                h.s_high >= h.s_mid,
                &f("s_high"),
                h.s_high,
                &format!(">= s_mid ({})", h.s_mid),
            )?;
            c.check(
                h.soc_min_1 > lo_soc && h.soc_min_1 < hi_soc,
                &f("soc_min_1"),
                h.soc_min_1,
                &format!("inside the SoC window ({lo_soc}, {hi_soc})"),
            )?;
            // Each bound inside the window first, so that a bad one is named, not its neighbour.
            for (name, soc) in [
                ("soc_min_2", h.soc_min_2),
                ("soc_max_1", h.soc_max_1),
                ("soc_max_2", h.soc_max_2),
            ] {
                c.check(
                    soc > lo_soc && soc < hi_soc,
                    &f(name),
                    soc,
                    &format!("inside the SoC window ({lo_soc}, {hi_soc})"),
                )?;
            }
            c.check(
                h.soc_min_2 > h.soc_min_1,
                &f("soc_min_2"),
                h.soc_min_2,
                &format!("above soc_min_1 ({})", h.soc_min_1),
            )?;
            c.check(
                h.soc_max_1 >= h.soc_min_2,
                &f("soc_max_1"),
                h.soc_max_1,
                &format!("at least soc_min_2 ({})", h.soc_min_2),
            )?;
            c.check(
                h.soc_max_2 > h.soc_max_1,
                &f("soc_max_2"),
                h.soc_max_2,
                &format!(
                    "above soc_max_1 ({}) and below soc_max ({hi_soc})",
                    h.soc_max_1
                ),
            )?;
            SPolicy::Hysteresis(Hysteresis {
                s_low: h.s_low,
                s_mid: h.s_mid,
                s_high: h.s_high,
                soc_min_1: h.soc_min_1,
                soc_min_2: h.soc_min_2,
                soc_max_1: h.soc_max_1,
                soc_max_2: h.soc_max_2,
            })
        }
    };
    Ok(EcmsSettings {
        torque_grid_points: n as usize,
        ice_max_efficiency: c.range(
            "ecms.ice_max_efficiency",
            e.ice_max_efficiency,
            ICE_MAX_EFFICIENCY,
        )?,
        policy,
        s_search_min: lo,
        s_search_max: hi,
        electric_drive_max_speed_m_s: match e.electric_drive_max_speed_kmh {
            Some(v) => {
                c.range(
                    "ecms.electric_drive_max_speed_kmh",
                    v,
                    ELECTRIC_DRIVE_MAX_SPEED_KMH,
                )? / 3.6
            }
            None => f64::INFINITY,
        },
        adaptive_gains: adaptive.map(|(gains, _)| gains),
    })
}
