//! `suspension completions SHELL`: a shell completion script, generated from the clap
//! definition of the command line (so it lists exactly the subcommands and flags that
//! exist).

use clap::CommandFactory;
use clap_complete::Shell;

use crate::cli::{Cli, CompletionsArgs};
use crate::error::CliError;

/// The shells a script can be written for, by the name the command line takes.
const SHELLS: [(&str, Shell); 5] = [
    ("bash", Shell::Bash),
    ("zsh", Shell::Zsh),
    ("fish", Shell::Fish),
    ("elvish", Shell::Elvish),
    ("powershell", Shell::PowerShell),
];

/// Run `suspension completions` and return the script to print.
pub fn run(args: &CompletionsArgs) -> Result<String, CliError> {
    let Some((_, shell)) = SHELLS.iter().find(|(name, _)| *name == args.shell) else {
        let names: Vec<&str> = SHELLS.iter().map(|(name, _)| *name).collect();
        return Err(CliError::input(format!(
            "completions: '{}' is not a shell a completion script can be written for",
            args.shell
        ))
        .with_hint(format!("give one of {}", names.join(", "))));
    };
    let mut command = Cli::command();
    let mut script = Vec::new();
    clap_complete::generate(*shell, &mut command, "suspension", &mut script);
    String::from_utf8(script)
        .map_err(|e| CliError::internal(format!("the completion script is not UTF-8: {e}")))
}
