//! WLTP procedures and formulas (GTR 15 Annex 8): charge-sustaining criteria and the search for a
//! sustaining equivalence factor, utility factors, and the OVC-HEV result formulas.

pub mod balance_search;
pub mod cd_cs;
pub mod charge_sustaining;
pub mod depleting;
pub mod ovc;
pub mod sustain;
mod tuned_pair;
pub mod utility_factor;
