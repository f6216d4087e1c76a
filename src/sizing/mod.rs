//! The sizing pipelines and the pack design they share.

pub mod capacity;
pub mod checks;
pub mod ev_performance;
pub mod pack;
pub mod power;
