//! `hevsize validate`: check a spec and print what was understood.

use hevsize::cycle::Cycle;
use hevsize::report::validate::text;

use super::Failure;
use crate::cli::ValidateArgs;

pub fn run(args: &ValidateArgs) -> Result<(), Failure> {
    let v = hevsize::spec::load(&args.vehicle)?;
    let cycle = args.cycle.as_deref().map(Cycle::load).transpose()?;
    let file = args.vehicle.display().to_string();
    for line in text(&file, &v, cycle.as_ref()) {
        outln!("{line}");
    }
    Ok(())
}
