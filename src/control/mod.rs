//! The control laws the energy managers follow, apart from any simulation: the policies of the
//! equivalence factor `s` of paper eq. 8 (constant, SoC hysteresis of Figure 8, adaptive) and
//! the ECMS's settings. The vehicle carries the settings (`vehicle` uses this module), the
//! energy managers (`ems`) apply them.

pub mod adaptive;
pub mod equivalence;
pub mod level;
pub mod settings;
