//! `suspension`: command-line front end of the suspension toolkit.
//!
//! Thin by design: the module tree and the dispatch are the crate's library target
//! (`lib.rs`, [`suspension_cli::run`]); this file parses the arguments, prints the output
//! or the error, and maps it to the exit code: 0 success, 2 bad input, 1 internal
//! failure, 3 a fit that did not converge.

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

use suspension_cli::{run, Cli, EXIT_INTERNAL};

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
                    ExitCode::from(EXIT_INTERNAL as u8)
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
