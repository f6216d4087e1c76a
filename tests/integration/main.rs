//! Integration tests of the hevsize binary and library, one module per area.

mod bad_input;
mod capacity;
mod power;
mod properties;
mod scale;
mod simulate;
