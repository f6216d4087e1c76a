//! The command line of `hevsize simulate`. The doc comments here are the `--help` text.

use clap::{Args, ValueEnum};
use hevsize::ems::dp::{BYTES_PER_NODE, MAX_TABLE_BYTES, MIN_SOC_POINTS};
use hevsize::sizing::dp::{DEFAULT_SOC_POINTS, MAX_SOC_POINTS};

use crate::cli_common::CommonArgs;
use crate::cli_layout::LayoutArg;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EmsChoice {
    /// The conventional vehicle: engine only, no EM, no battery mass.
    IceOnly,
    /// The hybrid under ECMS (paper eq. 8-10) with the spec's s policy.
    Ecms,
    /// The least fuel of a charge-sustaining run (dynamic programming over the SoC, ending at
    /// the start SoC), replayed through the plant; the tuned charge-sustaining ECMS runs beside
    /// it for the gap.
    Dp,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    #[command(flatten)]
    pub layout: LayoutArg,
    /// Energy manager.
    #[arg(long, value_enum, default_value = "ecms")]
    pub ems: EmsChoice,
    /// A constant equivalence factor s instead of the spec's policy (ECMS only).
    #[arg(
        long,
        value_name = "VALUE",
        conflicts_with = "tune_cs",
        allow_hyphen_values = true
    )]
    pub s: Option<f64>,
    /// Tune s so the cycle ends at its starting SoC within the WLTP balance criterion (ECMS
    /// only): the adaptive policy's s0 around the starting SoC when the spec gives
    /// `[ecms.adaptive]`, else the constant s or S_mid. The default for a spec whose policy is
    /// not the hysteresis one, unless `--s` fixes s.
    #[arg(long)]
    pub tune_cs: bool,
    /// Starting SoC, in the battery's SoC window [default: the spec's soc_initial].
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    pub soc_init: Option<f64>,
    /// Count the steps the powertrain cannot meet instead of stopping at the first (exit 3).
    #[arg(long)]
    pub allow_misses: bool,
    // The help names the limits by the constants the check uses (`soc_points_help`).
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = soc_points_help())]
    pub soc_points: Option<usize>,
    /// The DP on its whole SoC bands, without the tubes about a coarser pass's trajectory:
    /// exact to its grid (the tubes stay within about 0.03 % of it), about five times the time
    /// (--ems dp only).
    #[arg(long)]
    pub dp_whole_band: bool,
}

/// The help of `--soc-points`, with the limits that `SimulateParams::check` applies.
fn soc_points_help() -> String {
    format!(
        "SoC grid points of the DP over its SoC band, {MIN_SOC_POINTS} to {MAX_SOC_POINTS} (--ems dp only), and the cycle's steps times the points times {BYTES_PER_NODE} bytes at most {} MiB [default: {DEFAULT_SOC_POINTS}]",
        MAX_TABLE_BYTES >> 20
    )
}
