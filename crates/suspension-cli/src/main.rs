//! `suspension`: command-line front end of the suspension toolkit.
//!
//! Thin by design: the module tree and the dispatch are the crate's library target
//! (`lib.rs`, [`suspension_cli::run`]); this file parses the arguments, prints the output
//! or the error, and maps it to the exit code: 0 success, 2 bad input or an unwritable
//! output, 1 internal failure, 3 a fit that did not converge, 130 interrupted.

use std::io::Write;
use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches};

use suspension_cli::{remove_temporaries, run, set_invoked_command, Cli, EXIT_INPUT};

/// Exit status after an interrupt (Ctrl-C, SIGTERM, SIGHUP): 128 + SIGINT, as shells do.
const EXIT_INTERRUPTED: i32 = 130;

fn main() -> ExitCode {
    // An interrupt removes the temporary output files first, so that every output is whole
    // or untouched. If the handler cannot be installed the default (ending at once) remains.
    let _ = ctrlc::set_handler(|| {
        let _held = remove_temporaries();
        std::process::exit(EXIT_INTERRUPTED);
    });
    let matches = Cli::command().get_matches();
    if let Some(name) = matches.subcommand_name() {
        set_invoked_command(name);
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
                    ExitCode::from(EXIT_INPUT as u8)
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
