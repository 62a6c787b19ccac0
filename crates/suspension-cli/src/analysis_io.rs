//! What the analysis commands (`freq`, `step`, `compare`, `road`) share: controller lists,
//! the design and its loops, the mapping of library errors to exit codes, command-line
//! number checks, CSV text, and output files.
//!
//! Formatting and IO only: every number comes from the library.

use std::path::Path;

use suspension::analysis::{AnalysisError, Controller};
use suspension::baseline::semi_active::SimulationError;
use suspension::lqr::{design, DesignReport};
use suspension::road::RoadError;

use crate::config::Config;
use crate::design_cmd::design_error;
use crate::error::CliError;
use crate::output::fmt_shortest;

/// The accepted controller names, comma separated.
pub fn controller_names(linear_only: bool) -> String {
    Controller::ALL
        .iter()
        .filter(|c| !(linear_only && c.is_nonlinear()))
        .map(|c| c.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Parse a comma-separated controller list (`flag` names the option in messages).
/// `all` stands for every controller (every linear one when `linear_only`). Repeated names
/// count once. A nonlinear controller is refused when `linear_only`.
pub fn parse_controllers(
    text: &str,
    flag: &str,
    linear_only: bool,
) -> Result<Vec<Controller>, CliError> {
    let mut out: Vec<Controller> = Vec::new();
    let push = |c: Controller, out: &mut Vec<Controller>| {
        if !out.contains(&c) {
            out.push(c);
        }
    };
    let names: Vec<&str> = text.split(',').map(str::trim).collect();
    if names.iter().all(|n| n.is_empty()) {
        return Err(
            CliError::input(format!("{flag} is empty: name at least one controller")).with_hint(
                format!("the controllers are: {}", controller_names(linear_only)),
            ),
        );
    }
    for name in names {
        if name.is_empty() {
            continue;
        }
        if name.eq_ignore_ascii_case("all") {
            for c in Controller::ALL {
                if !(linear_only && c.is_nonlinear()) {
                    push(c, &mut out);
                }
            }
            continue;
        }
        let c: Controller = name.parse().map_err(|_| {
            CliError::input(format!("unknown controller '{name}' in {flag}")).with_hint(format!(
                "the controllers are: {} (comma separated)",
                controller_names(linear_only)
            ))
        })?;
        if linear_only && c.is_nonlinear() {
            return Err(CliError::input(format!(
                "the {} controller is nonlinear: it has no transfer function; use `step` or `compare`",
                c.name()
            ))
            .with_hint(format!(
                "the linear controllers are: {}",
                controller_names(true)
            )));
        }
        push(c, &mut out);
    }
    Ok(out)
}

/// The LQR designs of the configuration (the linear loops need them).
pub fn design_report(config: &Config) -> Result<DesignReport, CliError> {
    design(&config.study).map_err(|e| design_error(config, &e))
}

/// The CLI error for an analysis error: what the input explains is an input error
/// (exit 2), a numerical breakdown is internal (exit 1).
pub fn analysis_error(config: &Config, e: &AnalysisError) -> CliError {
    match e {
        AnalysisError::Parameter(p) => {
            if crate::config::find_key(&p.key).is_some() {
                config.parameter_error(p)
            } else {
                CliError::input(crate::config::parameter_message(p))
                    .with_hint("check the command-line values; `--help` lists each with its unit")
            }
        }
        AnalysisError::Design(d) => design_error(config, d),
        AnalysisError::Grid(message) => CliError::input(format!("invalid frequency grid: {message}"))
            .with_hint("give 0 < --from < --to (Hz) and --points from 2 up"),
        AnalysisError::Unstable { .. } | AnalysisError::SingularAt { .. } => {
            CliError::input(e.to_string()).with_hint(
                "the loop comes from the configuration: check the [weights], [frequency_shaped] and [baseline] values (`suspension config`)",
            )
        }
        AnalysisError::Nonlinear { .. } => CliError::input(e.to_string()).with_hint(format!(
            "the linear controllers are: {}",
            controller_names(true)
        )),
        AnalysisError::TooManySamples { .. } => CliError::input(e.to_string())
            .with_hint("shorten --duration or lengthen --time-step"),
        AnalysisError::NonFinite { .. } => CliError::input(e.to_string()).with_hint(
            "the response overflows: check the configuration (`suspension config`) and the command-line values",
        ),
        AnalysisError::Road(r) => road_error(r),
        AnalysisError::Simulation(s) => simulation_error(config, s),
        other => CliError::internal(other.to_string()),
    }
}

/// The CLI error for a semi-active simulation error.
pub fn simulation_error(config: &Config, e: &SimulationError) -> CliError {
    match e {
        SimulationError::Parameter(p) if crate::config::find_key(&p.key).is_some() => {
            config.parameter_error(p)
        }
        SimulationError::Parameter(p) => CliError::input(crate::config::parameter_message(p))
            .with_hint("check the [baseline] values (`suspension config`) and the time step"),
        SimulationError::Integration(_) | SimulationError::NonFiniteResponse { .. } => {
            CliError::input(format!("the semi-active simulation failed: {e}"))
                .with_hint("a shorter time step keeps the simulation stable")
        }
        other => CliError::internal(other.to_string()),
    }
}

/// The CLI error for a road error: every one is explained by the input (exit 2), except a
/// result that overflows.
pub fn road_error(e: &RoadError) -> CliError {
    match e {
        RoadError::UnknownClass { .. } => CliError::input(e.to_string()).with_hint(
            "give an ISO 8608 class A to H, e.g. --class C (or --psd M3 for Gd(n0) directly)",
        ),
        RoadError::NonFiniteResult { .. } => CliError::internal(e.to_string()),
        RoadError::BandAboveNyquist {
            max_time_step_s, ..
        } => CliError::input(e.to_string()).with_hint(format!(
            "give --time-step {} or less, a lower --speed, or --method filter (no band limit)",
            fmt_shortest(*max_time_step_s)
        )),
        RoadError::DurationShorterThanStep { .. } => {
            CliError::input(e.to_string()).with_hint("lengthen --duration or shorten --time-step")
        }
        RoadError::TooManySamples { .. } => {
            CliError::input(e.to_string()).with_hint("shorten --duration or lengthen --time-step")
        }
        _ => CliError::input(e.to_string()).with_hint(
            "check the road values given on the command line; `--help` lists each with its unit",
        ),
    }
}

/// `Ok(())` when `value` of `flag` is finite and > 0 (`unit` for the message).
pub fn require_positive(flag: &str, value: f64, unit: &str) -> Result<(), CliError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(CliError::input(format!(
            "{flag} {} {unit} is not accepted: a finite number > 0 {unit}",
            fmt_shortest(value)
        ))
        .with_hint(format!("give {flag} a positive value in {unit}")))
    }
}

/// `Ok(())` when `value` of `flag` is finite and ≥ 0.
pub fn require_non_negative(flag: &str, value: f64, unit: &str) -> Result<(), CliError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(CliError::input(format!(
            "{flag} {} {unit} is not accepted: a finite number ≥ 0 {unit}",
            fmt_shortest(value)
        ))
        .with_hint(format!("give {flag} a value ≥ 0 in {unit}")))
    }
}

/// A CSV field: as it is, or quoted when it holds a comma, a quote or a line break.
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// A CSV number: shortest round-trip decimal; empty for a missing or non-finite value.
pub fn csv_number(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => fmt_shortest(x),
        _ => String::new(),
    }
}

/// True when a `--csv` destination is standard output.
pub fn is_stdout(destination: &str) -> bool {
    destination == "-"
}

/// Write `contents` to `path`; `what` names the file in the message (e.g. `CSV`).
pub fn write_file(path: &Path, contents: &str, what: &str) -> Result<(), CliError> {
    std::fs::write(path, contents).map_err(|e| {
        CliError::input(format!(
            "cannot write the {what} file '{}': {e}",
            path.display()
        ))
        .with_hint("give a path in an existing, writable directory")
    })
}

/// An aligned plain-text table: `header` lines, then `rows`; the columns listed in `left`
/// are left-aligned, the others right-aligned; columns are separated by two spaces and
/// each line is indented by `indent`.
pub fn table(header: &[Vec<String>], rows: &[Vec<String>], left: &[usize], indent: &str) -> String {
    let columns = header.iter().chain(rows).map(Vec::len).max().unwrap_or(0);
    let mut widths = vec![0usize; columns];
    for row in header.iter().chain(rows) {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let mut out = String::new();
    for row in header.iter().chain(rows) {
        let mut line = String::from(indent);
        for (i, w) in widths.iter().enumerate() {
            let cell = row.get(i).map_or("", String::as_str);
            let pad = " ".repeat(w - cell.chars().count());
            if i > 0 {
                line.push_str("  ");
            }
            if left.contains(&i) {
                line.push_str(cell);
                line.push_str(&pad);
            } else {
                line.push_str(&pad);
                line.push_str(cell);
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// A value for a human table: `digits` significant digits, `—` when missing.
pub fn cell(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "—".to_string(), |x| crate::output::fmt_sig(x, digits))
}

/// The column-name suffix of an SI unit: `m` → `_m`, `m/s²` → `_m_per_s2`, `N` → `_n`,
/// `m/s` → `_m_per_s`; nothing for a pure number.
pub fn unit_suffix(unit: &str) -> String {
    match unit {
        "" | "1" => String::new(),
        "m/s²" => "_m_per_s2".into(),
        "m/s" => "_m_per_s".into(),
        other => format!("_{}", other.to_ascii_lowercase().replace('/', "_per_")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controller_lists() {
        let all = parse_controllers("all", "--controllers", false).unwrap();
        assert_eq!(all.len(), Controller::ALL.len());
        let linear = parse_controllers("all", "--controller", true).unwrap();
        assert!(linear.iter().all(|c| !c.is_nonlinear()));
        let two = parse_controllers(" optimal , passive,optimal", "--controller", true).unwrap();
        assert_eq!(two, vec![Controller::Optimal, Controller::Passive]);
        let e = parse_controllers("optimal,bogus", "--controller", false).unwrap_err();
        assert!(e.message.contains("'bogus'"), "{}", e.message);
        assert!(e.hint.unwrap().contains("semi-active-skyhook"));
        let e = parse_controllers("semi-active-skyhook", "--controller", true).unwrap_err();
        assert!(e.message.contains("no transfer function"), "{}", e.message);
        assert!(parse_controllers(" , ", "--controller", true).is_err());
    }

    #[test]
    fn helpers() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
        assert_eq!(csv_number(None), "");
        assert_eq!(csv_number(Some(f64::NAN)), "");
        assert_eq!(csv_number(Some(0.25)), "0.25");
        assert_eq!(unit_suffix("m/s²"), "_m_per_s2");
        assert_eq!(unit_suffix("N"), "_n");
        assert_eq!(unit_suffix("1"), "");
        assert_eq!(unit_suffix("m"), "_m");
        let t = table(
            &[vec!["a".into(), "bb".into()]],
            &[vec!["xyz".into(), "1".into()]],
            &[0],
            "  ",
        );
        assert_eq!(t, "  a    bb\n  xyz   1\n");
        assert!(require_positive("--speed", -1.0, "m/s").is_err());
        assert!(require_positive("--speed", f64::NAN, "m/s").is_err());
        assert!(require_non_negative("--warm-up", 0.0, "s").is_ok());
    }
}
