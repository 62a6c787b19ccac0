//! `suspension man`: the manual page in roff, generated from the clap definition of the
//! command line; with `--out DIR`, one page per command, each file written whole.

use std::path::Path;

use clap::CommandFactory;

use crate::cli::{Cli, ManArgs};
use crate::error::CliError;
use crate::files::write_file;

/// The roff text of one page, with its file name (`suspension.1`, `suspension-design.1`).
fn render(command: clap::Command) -> Result<(String, String), CliError> {
    let man = clap_mangen::Man::new(command);
    let mut page = Vec::new();
    man.render(&mut page)
        .map_err(|e| CliError::internal(format!("cannot render the man page: {e}")))?;
    let page = String::from_utf8(page)
        .map_err(|e| CliError::internal(format!("the man page is not UTF-8: {e}")))?;
    Ok((man.get_filename(), page))
}

/// Every page: `suspension.1` and `suspension-COMMAND.1` for each subcommand.
fn pages() -> Result<Vec<(String, String)>, CliError> {
    // Building names each subcommand after its parent (`suspension-design`), the name of
    // its page; clap's `help` subcommand gets none.
    let mut command = Cli::command().disable_help_subcommand(true);
    command.build();
    let (file, main) = render(command.clone())?;
    let mut pages = vec![(file, tagged_command_list(&main))];
    for sub in command.get_subcommands() {
        pages.push(render(sub.clone())?);
    }
    Ok(pages)
}

/// The main page with the overview's command list (the DESCRIPTION's lines indented by
/// two spaces, continued by deeper ones) as tagged paragraphs (`.TP`), so that `man`
/// fills each description under its command at any width instead of breaking the
/// columns of the `--help` text.
fn tagged_command_list(page: &str) -> String {
    let mut out = String::with_capacity(page.len() + 512);
    let mut in_description = false;
    // Inside the list: its items are set without blank lines between them (`.PD 0`).
    let mut in_list = false;
    for line in page.lines() {
        if line.starts_with(".SH") {
            in_description = line == ".SH DESCRIPTION";
        }
        let item = line
            .strip_prefix("  ")
            .filter(|rest| in_description && rest.starts_with(|c: char| !c.is_whitespace()));
        let continued = in_list && line.starts_with("   ");
        if in_list && item.is_none() && !continued {
            out.push_str(".PD\n");
            in_list = false;
        }
        if let Some(rest) = item {
            if !in_list {
                out.push_str(".PD 0\n");
                in_list = true;
            }
            let (name, text) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
            out.push_str(&format!(".TP 14\n\\fB{name}\\fR\n{}\n", text.trim()));
        } else if continued {
            out.push_str(line.trim_start());
            out.push('\n');
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// Run `suspension man` and return the text to print.
pub fn run(args: &ManArgs) -> Result<String, CliError> {
    let Some(directory) = &args.out else {
        return Ok(tagged_command_list(&render(Cli::command())?.1));
    };
    check_directory(directory)?;
    let pages = pages()?;
    for (file, page) in &pages {
        write_file(&directory.join(file), page, "man page")?;
    }
    Ok(format!(
        "Wrote {} man pages to {}: {}.\n",
        pages.len(),
        directory.display(),
        pages
            .iter()
            .map(|(file, _)| file.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// Refuse, before writing anything, a `--out` that is not an existing directory.
fn check_directory(directory: &Path) -> Result<(), CliError> {
    if directory.is_dir() {
        return Ok(());
    }
    let problem = if directory.exists() {
        "it is not a directory"
    } else {
        "it does not exist"
    };
    Err(CliError::input(format!(
        "man: cannot write the pages into '{}': {problem}",
        directory.display()
    ))
    .with_hint("give --out an existing, writable directory; nothing was written"))
}
