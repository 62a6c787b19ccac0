//! `suspension`: command-line front end of the suspension toolkit.
//!
//! Thin by design: argument parsing here, configuration in [`config`], the commands in
//! their own modules, formatting in [`output`]. Exit codes: 0 success, 2 bad input
//! or an unwritable output, 1 internal failure, 130 interrupted.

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

use clap::{CommandFactory, FromArgMatches};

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

/// Exit status after an interrupt (Ctrl-C, SIGTERM, SIGHUP): 128 + SIGINT, as shells do.
const EXIT_INTERRUPTED: i32 = 130;

fn main() -> ExitCode {
    // An interrupt removes the temporary output files first, so that every output is whole
    // or untouched. If the handler cannot be installed the default (ending at once) remains.
    let _ = ctrlc::set_handler(|| {
        let _held = files::remove_temporaries();
        std::process::exit(EXIT_INTERRUPTED);
    });
    let matches = Cli::command().get_matches();
    if let Some(name) = matches.subcommand_name() {
        error::set_invoked_command(name);
    }
    let cli = match Cli::from_arg_matches(&matches) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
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
                // A full disk or a closed device is the environment's, as for --csv FILE.
                Err(e) => {
                    let _ = writeln!(
                        std::io::stderr(),
                        "error: cannot write to standard output: {e}\nhint: redirect the \
                         output to a file or pipe that can take it"
                    );
                    ExitCode::from(error::EXIT_INPUT as u8)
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
