//! The sizing pipelines and the pack design they share.

pub mod pack;
pub mod power;
