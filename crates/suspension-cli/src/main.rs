//! `suspension`: command-line front end of the suspension toolkit.
//!
//! Thin by design: argument parsing here, configuration in [`config`], the commands in
//! their own modules, formatting in [`output`]. Exit codes: 0 success, 2 bad input, 1
//! internal failure.

mod analysis_io;
mod cli;
mod compare_cmd;
mod config;
mod config_cmd;
mod design_cmd;
mod error;
mod fit_cmd;
mod force_loop_cmd;
mod freq_cmd;
mod measured;
mod output;
mod plots;
mod report;
mod riccati_cmd;
mod road_cmd;
mod simulate_cmd;
mod size_valve_cmd;
mod step_cmd;
mod sweep_cmd;
mod synthesize_cmd;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::error::CliError;

fn run(cli: &Cli) -> Result<String, CliError> {
    match &cli.command {
        Command::Design(args) => design_cmd::run(args),
        Command::Freq(args) => freq_cmd::run(args),
        Command::Step(args) => step_cmd::run(args),
        Command::Compare(args) => compare_cmd::run(args),
        Command::Road(args) => road_cmd::run(args),
        Command::Simulate(args) => simulate_cmd::run(args),
        Command::Sweep(args) => sweep_cmd::run(args),
        Command::ForceLoop(args) => force_loop_cmd::run(args),
        Command::SizeValve(args) => size_valve_cmd::run(args),
        Command::Fit(args) => fit_cmd::run(args),
        Command::Report(args) => report::run(args),
        Command::Synthesize(args) => synthesize_cmd::run(args),
        Command::Riccati(args) => riccati_cmd::run(args),
        Command::Config(args) => config_cmd::run(args),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(text) => {
            let mut stdout = std::io::stdout().lock();
            match stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush())
            {
                Ok(()) => ExitCode::SUCCESS,
                // A closed pipe (`suspension design | head`) is not a failure.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    let _ = writeln!(std::io::stderr(), "error: cannot write the output: {e}");
                    ExitCode::from(error::EXIT_INTERNAL as u8)
                }
            }
        }
        Err(e) => {
            if let Some(output) = &e.output {
                let mut stdout = std::io::stdout().lock();
                let _ = stdout
                    .write_all(output.as_bytes())
                    .and_then(|()| stdout.flush());
            }
            let _ = writeln!(std::io::stderr(), "{e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
