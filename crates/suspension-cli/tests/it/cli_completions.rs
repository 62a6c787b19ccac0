//! The command line's front door: the top-level help's overview (every subcommand, the
//! exit statuses), `completions SHELL` and `man`. Each is checked against clap's own list
//! of subcommands, read from the `Commands:` section that clap writes into `--help`, so a
//! new subcommand that the overview, a script or the man page misses fails here.

use crate::support::{assert_input_error, ok, run, temp_path, COMMANDS};

/// The subcommands clap knows, in its order, from the `Commands:` section of `--help`
/// (without clap's own `help`): the lines indented by exactly two spaces.
fn clap_commands() -> Vec<String> {
    let help = ok(&["--help"]);
    let section = help
        .split_once("\nCommands:\n")
        .expect("a Commands: section")
        .1;
    let section = section.split("\n\n").next().expect("the section's lines");
    let names: Vec<String> = section
        .lines()
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_string)
        .collect();
    assert!(names.len() >= 15, "too few commands parsed: {names:?}");
    names
}

/// The text before `Usage:` of `--help`: the hand-written overview.
fn overview() -> String {
    let help = ok(&["--help"]);
    help.split_once("\nUsage:")
        .expect("a Usage: line")
        .0
        .to_string()
}

#[test]
fn the_overview_lists_every_subcommand_and_only_those() {
    let commands = clap_commands();
    let overview = overview();
    // The overview's list: lines indented by two spaces, the command's name first.
    let listed: Vec<String> = overview
        .lines()
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect();
    assert_eq!(
        listed, commands,
        "the overview's command list against clap's"
    );
    // The tests' own list of commands (used to check hints) is the same.
    assert_eq!(
        COMMANDS.to_vec(),
        commands,
        "support::COMMANDS against clap's"
    );
    // Every command the configuration paragraph names exists.
    let configuration = overview
        .split_once("Configuration (")
        .expect("a configuration paragraph")
        .1
        .split_once("Exit status")
        .expect("the exit status paragraph after it")
        .0;
    for word in configuration.split(|c: char| !(c.is_ascii_lowercase() || c == '-')) {
        if word.len() > 2 && commands.iter().any(|c| c == word) {
            // A named command takes the configuration flags.
            let help = ok(&[word, "--help"]);
            assert!(
                help.contains("--preset"),
                "{word} named but has no --preset"
            );
        }
    }
    // Every command that takes the configuration flags is named there.
    for command in &commands {
        if ok(&[command, "--help"]).contains("--preset <NAME>") {
            assert!(
                configuration.contains(&format!("{command},"))
                    || configuration.contains(&format!("{command})"))
                    || configuration.contains(&format!("{command} ")),
                "{command} takes --preset but the configuration paragraph omits it"
            );
        }
    }
}

#[test]
fn the_overview_names_every_exit_status() {
    let overview = overview();
    let exit = overview
        .split_once("Exit status:")
        .expect("an exit status paragraph")
        .1
        .replace('\n', " ");
    for needle in [
        "0 success",
        "2 bad input",
        "3 a fit that did not converge",
        "1 internal failure",
        "130 interrupted",
    ] {
        assert!(exit.contains(needle), "{needle:?} not in: {exit}");
    }
}

#[test]
fn completion_scripts_name_every_subcommand() {
    let commands = clap_commands();
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let script = ok(&["completions", shell]);
        assert!(script.len() > 1000, "{shell}: a short script:\n{script}");
        for command in &commands {
            assert!(
                script.contains(command.as_str()),
                "{shell}: {command} missing"
            );
        }
        // A flag that only one subcommand has, and a value of a fixed choice.
        assert!(
            script.contains("target-fraction"),
            "{shell}: size-valve's flag"
        );
        assert!(script.contains("hydraulic"), "{shell}: --actuator's values");
    }
}

#[test]
fn the_bash_script_parses() {
    let script = ok(&["completions", "bash"]);
    let path = temp_path("completions.bash");
    std::fs::write(&path, &script).expect("write the script");
    match std::process::Command::new("bash")
        .arg("-n")
        .arg(&path)
        .output()
    {
        Ok(out) => assert!(
            out.status.success(),
            "bash -n: {}",
            String::from_utf8_lossy(&out.stderr)
        ),
        // No bash on this machine: nothing to check the syntax with.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => panic!("cannot run bash: {e}"),
    }
    let _ = std::fs::remove_file(&path);
}

#[test]
fn a_bad_shell_is_one_error_with_the_shells() {
    let r = run(&["completions", "tcsh"]);
    assert_input_error(&r, &["'tcsh'", "shell"]);
    let hint = r.stderr.lines().nth(1).expect("a hint line");
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        assert!(hint.contains(shell), "{shell} not in {hint}");
    }
    // No shell at all is the parser's usage error.
    assert_eq!(run(&["completions"]).code, 2);
}

/// Roff text with its escaped hyphens made plain, for searching by name.
fn plain(roff: &str) -> String {
    roff.replace("\\-", "-")
}

#[test]
fn the_man_page_is_roff_and_names_every_subcommand() {
    let page = ok(&["man"]);
    // Every line of roff that is not text is a request or a comment starting with '.'.
    assert!(page.starts_with('.'), "{}", &page[..80.min(page.len())]);
    assert!(
        page.lines().any(|l| l.starts_with(".TH suspension 1")),
        "no .TH title line"
    );
    for section in [
        ".SH NAME",
        ".SH SYNOPSIS",
        ".SH DESCRIPTION",
        ".SH SUBCOMMANDS",
    ] {
        assert!(page.contains(section), "{section} missing");
    }
    let text = plain(&page);
    for command in clap_commands() {
        assert!(
            text.contains(&format!("suspension-{command}(1)")),
            "{command} missing from SUBCOMMANDS"
        );
    }
    // The overview and exit statuses reach the page too; the overview's command list is
    // one tagged paragraph per command, so that `man` fills it at any width.
    assert!(text.contains("3 a fit that did not converge"));
    let description = text
        .split_once(".SH DESCRIPTION")
        .expect("a description")
        .1
        .split_once(".SH ")
        .expect("a section after it")
        .0;
    for command in clap_commands() {
        assert!(
            description.contains(&format!(".TP 14\n\\fB{command}\\fR\n")),
            "{command} is not an item of the overview's list"
        );
    }
}

/// Warnings of groff (-ww: all of them; -k: UTF-8 input) on a page, when groff is here.
fn groff_warnings(page: &std::path::Path) -> Option<String> {
    let out = std::process::Command::new("groff")
        .args(["-k", "-man", "-Tutf8", "-ww", "-z"])
        .arg(page)
        .output();
    match out {
        Ok(out) => Some(String::from_utf8_lossy(&out.stderr).into_owned()),
        // No groff on this machine: nothing to check the pages with.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => panic!("cannot run groff: {e}"),
    }
}

#[test]
fn man_out_writes_one_page_per_command() {
    let dir = temp_path("man-pages");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a directory for the pages");
    let out = ok(&["man", "--out", dir.to_str().expect("a UTF-8 path")]);
    assert!(out.starts_with("Wrote 19 man pages"), "{out}");
    let mut names = vec!["suspension".to_string()];
    names.extend(clap_commands().iter().map(|c| format!("suspension-{c}")));
    for name in &names {
        let page = std::fs::read_to_string(dir.join(format!("{name}.1")))
            .unwrap_or_else(|e| panic!("{name}.1: {e}"));
        let title = format!(".TH {name} 1");
        assert!(
            page.lines().any(|l| l.starts_with(&title)),
            "{name}.1 has no {title}"
        );
        if let Some(warnings) = groff_warnings(&dir.join(format!("{name}.1"))) {
            assert!(warnings.is_empty(), "groff on {name}.1:\n{warnings}");
        }
    }
    // Nothing but the pages: no temporary file is left behind.
    let count = std::fs::read_dir(&dir).expect("the directory").count();
    assert_eq!(count, names.len());
    let design = plain(&std::fs::read_to_string(dir.join("suspension-design.1")).unwrap());
    assert!(design.contains("--preset") && design.contains("--set"));
    let _ = std::fs::remove_dir_all(&dir);
    // A directory that does not exist: nothing written, one error line.
    let missing = temp_path("no-such-man-dir");
    let r = run(&["man", "--out", missing.to_str().unwrap()]);
    assert_input_error(&r, &["does not exist"]);
    assert!(!missing.exists());
}
