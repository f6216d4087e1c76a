//! WLTP procedures built from whole simulations (GTR 15 Annex 8): charge-sustaining criteria and
//! the search for a sustaining equivalence factor.

pub mod charge_sustaining;
