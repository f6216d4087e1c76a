//! The level an equivalence-factor policy is in: the state that its `s` depends on besides the
//! SoC (paper Figure 8).

/// The three levels of the hysteresis policy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    Low,
    Mid,
    High,
}
