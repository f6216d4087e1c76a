//! The hevsize binary: parses the command line, runs a command, maps failures to exit codes.

/// `println!` that ignores a closed stdout (`hevsize ... | head`) instead of panicking.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// `eprintln!` that ignores a closed stderr.
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

mod cli;
mod commands;

use std::process::ExitCode;

use clap::Parser;
use commands::Failure;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    let result = match &cli.command {
        cli::Command::Simulate(a) => commands::simulate::run(a),
        cli::Command::Validate(a) => commands::validate::run(a),
        cli::Command::Power(a) => commands::power::run(a),
        cli::Command::Capacity(a) => commands::capacity::run(a),
        cli::Command::Cycles(a) => commands::cycles::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            report(&failure);
            ExitCode::from(failure.exit_code())
        }
    }
}

/// Prints a failure on stderr; spec errors with their source line and a caret.
fn report(failure: &Failure) {
    if let Failure::Spec(e) = failure
        && let Some(span) = &e.span
    {
        let diagnostic = miette::MietteDiagnostic::new(e.to_string())
            .with_code(if e.field.is_empty() {
                "hevsize::spec".to_string()
            } else {
                format!("hevsize::spec::{}", e.field)
            })
            .with_label(miette::LabeledSpan::at(span.clone(), "here"));
        let report = miette::Report::new(diagnostic).with_source_code(miette::NamedSource::new(
            e.file.display().to_string(),
            e.text.clone(),
        ));
        errln!("{report:?}");
        return;
    }
    errln!("error: {failure}");
}
