//! `suspension`: command-line front end of the suspension toolkit.
//!
//! Thin by design: argument parsing here, configuration in [`config`], the commands in
//! their own modules, formatting in [`output`]. Exit codes: 0 success, 2 bad input, 1
//! internal failure.

mod cli;
mod commands;
mod config;
mod controllers;
mod error;
mod files;
mod flags;
mod measured;
mod model;
mod output;
mod plots;
mod responses;
mod runs;
mod stderr;
mod tables;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::error::CliError;

fn run(cli: &Cli) -> Result<String, CliError> {
    match &cli.command {
        Command::Design(args) => commands::design::run(args),
        Command::Freq(args) => commands::freq::run(args),
        Command::Step(args) => commands::step::run(args),
        Command::Compare(args) => commands::compare::run(args),
        Command::Road(args) => commands::road::run(args),
        Command::Simulate(args) => commands::simulate::run(args),
        Command::Sweep(args) => commands::sweep::run(args),
        Command::ForceLoop(args) => commands::force_loop::run(args),
        Command::SizeValve(args) => commands::size_valve::run(args),
        Command::Fit(args) => commands::fit::run(args),
        Command::Report(args) => commands::report::run(args),
        Command::Synthesize(args) => commands::synthesize::run(args),
        Command::Riccati(args) => commands::riccati::run(args),
        Command::Config(args) => commands::config::run(args),
        Command::Schema(args) => commands::schema::run(args),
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
