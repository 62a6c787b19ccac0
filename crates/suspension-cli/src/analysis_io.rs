//! What the analysis commands (`freq`, `step`, `compare`, `road`, `simulate`, `sweep`,
//! `force-loop`) share: controller lists, the design and its loops, the mapping of library
//! errors to exit codes, command-line number checks, the integrator settings of the
//! hydraulic runs, the progress bar, CSV text, and output files.
//!
//! Formatting and IO only: every number comes from the library.

use std::io::IsTerminal;
use std::path::Path;

use suspension::analysis::actuator::desired_force;
use suspension::analysis::hydraulic_runs::{rest_stability, IntegratorRequest, RunSettings};
use suspension::analysis::{AnalysisError, Controller};
use suspension::baseline::semi_active::SimulationError;
use suspension::hydraulic::{HydraulicError, RestStability};
use suspension::lqr::{design, DesignReport};
use suspension::road::RoadError;

use crate::cli::{IntegratorArg, IntegratorArgs};
use crate::config::Config;
use crate::design_cmd::design_error;
use crate::error::CliError;
use crate::output::{fmt_shortest, fmt_sig};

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
    design(config.study()).map_err(|e| design_error(config, &e))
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
        AnalysisError::UnstableStep { step_s, limit_s } => CliError::input(format!(
            "the RK4 step {} s exceeds the linearised stability limit {} s of this run",
            fmt_shortest(*step_s),
            crate::output::fmt_sig(*limit_s, 4)
        ))
        .with_hint(format!(
            "give --step {} or less (or leave --step out: half the limit), choose --integrator auto, stiff or adaptive, or add --force to run it anyway (beyond the limit the spool clamp keeps the run finite but it is wrong)",
            crate::output::fmt_sig(*limit_s, 3)
        )),
        AnalysisError::NotThroughActuator { .. } => CliError::input(e.to_string()).with_hint(
            "the hydraulic actuator runs the active laws: --controller optimal, sub-optimal, five-signal, frequency-shaped, passive, skyhook, groundhook or hybrid",
        ),
        AnalysisError::NotPeriodic { .. } => CliError::input(e.to_string()).with_hint(
            "the response does not settle to a periodic one at that frequency: check the configuration (`suspension config`), or leave that frequency out of the grid",
        ),
        AnalysisError::NotSettling { .. } => CliError::input(e.to_string()).with_hint(
            if matches!(
                config.study().hydraulic_options.supply,
                suspension::hydraulic::SupplyPressure::AccumulatorCycle { .. }
            ) {
                "the accumulator's supply cycle (hydraulic.accumulator_period) is not a multiple of the road's period, so the response never repeats: give hydraulic.supply=constant for a frequency response, and use `simulate` to see the cycle's effect"
            } else {
                "`suspension force-loop` lists the closed loop's modes at rest: an undamped or growing one never settles; check the configuration (`suspension config`), or leave that frequency out of the grid"
            },
        ),
        AnalysisError::Integration(_) => CliError::input(format!(
            "the hydraulic run could not be integrated: {e}"
        ))
        .with_hint(
            "try --integrator stiff (or auto), a looser --tolerance, or check the [hydraulic] values (`suspension config`)",
        ),
        AnalysisError::Hydraulic(h) => hydraulic_error(config, h),
        other => CliError::internal(other.to_string()),
    }
}

/// The CLI error for a hydraulic-model error: parameters and states the input explains
/// are input errors (exit 2).
pub fn hydraulic_error(config: &Config, e: &HydraulicError) -> CliError {
    match e {
        HydraulicError::Parameter(p) => {
            if crate::config::find_key(&p.key).is_some() {
                config.parameter_error(p)
            } else {
                CliError::input(crate::config::parameter_message(p))
                    .with_hint("check the command-line values; `--help` lists each with its unit")
            }
        }
        HydraulicError::ChamberVolume { .. } | HydraulicError::NegativePressure { .. } => {
            CliError::input(format!("the hydraulic run left the model's range: {e}")).with_hint(
                "the motion is too large for the actuator: give a smaller road input, or check the [hydraulic] chamber volumes, pressures and gains (`suspension config`)",
            )
        }
        HydraulicError::InvalidRoad { .. } => CliError::input(e.to_string())
            .with_hint("check the --input values; `suspension simulate --help` lists the forms"),
        HydraulicError::LoopFactor { .. } => CliError::input(e.to_string()).with_hint(
            "choose a controller whose acceleration feedback leaves γ > 0 (--controller), or change the design (`suspension design`)",
        ),
        HydraulicError::UnreachableDamping { .. } => CliError::input(e.to_string())
            .with_hint("give a larger --fraction of the critical damping"),
        HydraulicError::CannotBalance { .. } => CliError::input(e.to_string()).with_hint(
            "--balanced needs a law with the thesis's position feedback (sub-optimal, five-signal) and hydraulic.position_filter_gain ≠ 0",
        ),
        HydraulicError::NoIntegralState => CliError::input(e.to_string())
            .with_hint("give --controller frequency-shaped with --input startup:V"),
        HydraulicError::UnboundedFlowSlope { .. } => CliError::input(e.to_string())
            .with_hint("set --set hydraulic.flow_smoothing_pressure=1000 (Pa) or more"),
        HydraulicError::UnstableLinearisation { .. }
        | HydraulicError::NonFiniteResult { .. }
        | HydraulicError::NonFiniteState { .. } => CliError::input(e.to_string()).with_hint(
            "check the configuration (`suspension config`): the model is outside its range at these values",
        ),
        other => CliError::internal(other.to_string()),
    }
}

/// The one controller of `text` (`flag` names the option): an active law that the
/// hydraulic actuator can run when `through_actuator`.
pub fn parse_controller(
    text: &str,
    flag: &str,
    through_actuator: bool,
) -> Result<Controller, CliError> {
    let list = parse_controllers(text, flag, false)?;
    let [controller] = list.as_slice() else {
        return Err(CliError::input(format!(
            "{flag} takes one controller here, got {}",
            list.len()
        ))
        .with_hint(format!(
            "the controllers are: {}",
            controller_names(through_actuator)
        )));
    };
    if through_actuator && controller.is_nonlinear() {
        return Err(CliError::input(format!(
            "the {} controller commands a damper, not the hydraulic actuator",
            controller.name()
        ))
        .with_hint(format!(
            "the hydraulic actuator runs the active laws: {}",
            controller_names(true)
        )));
    }
    Ok(*controller)
}

/// True when any integrator option is given (they apply only to the hydraulic actuator).
pub fn integrator_args_given(args: &IntegratorArgs) -> bool {
    args.integrator.is_some()
        || args.step.is_some()
        || args.force
        || args.tolerance.to_bits() != RunSettings::DEFAULT.relative_tolerance.to_bits()
}

/// An error when integrator options are given for a run that has no integrator.
pub fn reject_integrator_args(args: &IntegratorArgs, why: &str) -> Result<(), CliError> {
    if integrator_args_given(args) {
        return Err(CliError::input(format!(
            "--integrator, --step, --force and --tolerance apply to the hydraulic actuator only: {why}"
        ))
        .with_hint("leave them out, or give --actuator hydraulic"));
    }
    Ok(())
}

/// The library's run settings of the integrator options.
pub fn run_settings(args: &IntegratorArgs) -> Result<RunSettings, CliError> {
    let mut settings = RunSettings::DEFAULT;
    if let Some(step) = args.step {
        require_positive("--step", step, "s")?;
    }
    settings.integrator = match (args.integrator, args.step) {
        (None | Some(IntegratorArg::Rk4), Some(step)) => {
            IntegratorRequest::Rk4 { step_s: Some(step) }
        }
        (Some(IntegratorArg::Rk4), None) => IntegratorRequest::Rk4 { step_s: None },
        (Some(other), Some(_)) => {
            return Err(CliError::input(format!(
                "--step is the fixed RK4 step: it does not go with --integrator {}",
                other.name()
            ))
            .with_hint("give --integrator rk4 --step S, or leave --step out"))
        }
        (None | Some(IntegratorArg::Auto), None) => IntegratorRequest::Auto,
        (Some(IntegratorArg::Adaptive), None) => IntegratorRequest::Adaptive,
        (Some(IntegratorArg::Stiff), None) => IntegratorRequest::Stiff,
    };
    let tolerance = args.tolerance;
    if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
        return Err(CliError::input(format!(
            "--tolerance {} is not accepted: a relative tolerance in (0, 1)",
            fmt_shortest(tolerance)
        ))
        .with_hint("for example --tolerance 1e-6 (faster) or 1e-10 (more accurate)"));
    }
    settings.relative_tolerance = tolerance;
    settings.allow_unstable_step = args.force;
    Ok(settings)
}

/// Threads for a parallel run: `--threads N`, or the available parallelism.
pub fn threads(arg: Option<u32>) -> usize {
    arg.map_or_else(suspension::analysis::parallel::default_threads, |n| {
        n.max(1) as usize
    })
}

/// A progress callback for the parallel runs: a bar on standard error when it is a
/// terminal (rewritten in place with a carriage return and cleared when done), nothing
/// when it is piped or redirected.
pub fn progress_bar(label: String) -> impl FnMut(usize, usize) + Send {
    let enabled = std::io::stderr().is_terminal();
    move |done: usize, total: usize| {
        if !enabled || total == 0 {
            return;
        }
        const WIDTH: usize = 30;
        let filled = (done * WIDTH / total).min(WIDTH);
        let line = format!(
            "{label} [{}{}] {done}/{total}",
            "#".repeat(filled),
            " ".repeat(WIDTH - filled)
        );
        if done >= total {
            eprint!("\r{}\r", " ".repeat(line.chars().count()));
        } else {
            eprint!("\r{line}");
        }
    }
}

/// The one-line description of a closed loop with undamped oscillations at rest (and no
/// growing mode), or `None`.
pub fn undamped_at_rest(stability: &RestStability) -> Option<String> {
    if stability.growing_modes().next().is_some() {
        return None;
    }
    let frequencies: Vec<String> = stability
        .undamped_oscillations()
        .map(|m| format!("{} Hz", fmt_sig(m.damped_frequency_hz, 4)))
        .collect();
    if frequencies.is_empty() {
        return None;
    }
    Some(format!(
        "the closed loop has undamped oscillations at rest (linearised at null, |Re λ| ≤ {} /s): {}; after any disturbance they ring on (a response from rest never settles; `freq` starts on the linearised periodic solution, and stops early if the nonlinear remainder keeps ringing)",
        fmt_sig(stability.rounding_per_s, 2),
        frequencies.join(", ")
    ))
}

/// The one-line description of a closed loop that is unstable at rest (its
/// fastest-growing mode), or `None` if no mode grows.
pub fn unstable_at_rest(stability: &RestStability) -> Option<String> {
    let mode = stability.growing_modes().next()?;
    let what = if mode.damped_frequency_hz > 0.0 {
        format!("the {} Hz mode", fmt_sig(mode.damped_frequency_hz, 4))
    } else {
        "a real mode".to_string()
    };
    let doubling = mode.doubling_time_s().map_or(String::new(), |t| {
        format!(" (amplitude doubling every {} s)", fmt_sig(t, 3))
    });
    Some(format!(
        "the closed loop is unstable at rest (linearised at null): {what} grows at {} /s{doubling}",
        fmt_sig(mode.growth_rate_per_s, 3)
    ))
}

/// Warn on standard error when `controller` through the configured hydraulic actuator is
/// unstable at rest (`prefix` names the run, e.g. a sweep value). The check is a
/// linearisation and an 8–16 state eigenvalue problem (microseconds); a configuration it
/// cannot linearise is left to the run itself, which reports the error.
pub fn warn_if_unstable_at_rest(
    config: &Config,
    report: &DesignReport,
    controller: Controller,
    prefix: &str,
) {
    let Ok(law) = desired_force(controller, config.study(), report) else {
        return;
    };
    let Ok(rest) = rest_stability(config.study(), law) else {
        return;
    };
    if let Some(line) = undamped_at_rest(&rest) {
        warn(&format!("{prefix}{line}"));
    }
    if let Some(line) = unstable_at_rest(&rest) {
        warn(&format!(
            "{prefix}{line}, so the response includes that growth or the limit cycle the spool limit makes of it; `suspension force-loop` lists every mode, and piston leakage (hydraulic.leakage) damps the hydraulic mode"
        ));
    }
}

/// Print a warning line on standard error (`warning: ...`).
pub fn warn(message: &str) {
    eprintln!("warning: {message}");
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

    fn integrator(
        integrator: Option<IntegratorArg>,
        step: Option<f64>,
        force: bool,
    ) -> IntegratorArgs {
        IntegratorArgs {
            integrator,
            step,
            force,
            tolerance: RunSettings::DEFAULT.relative_tolerance,
        }
    }

    #[test]
    fn integrator_settings() {
        let s = run_settings(&integrator(None, None, false)).unwrap();
        assert_eq!(s, RunSettings::DEFAULT);
        let s = run_settings(&integrator(None, Some(1e-4), true)).unwrap();
        assert_eq!(s.integrator, IntegratorRequest::Rk4 { step_s: Some(1e-4) });
        assert!(s.allow_unstable_step);
        let s = run_settings(&integrator(Some(IntegratorArg::Rk4), None, false)).unwrap();
        assert_eq!(s.integrator, IntegratorRequest::Rk4 { step_s: None });
        let s = run_settings(&integrator(Some(IntegratorArg::Stiff), None, false)).unwrap();
        assert_eq!(s.integrator, IntegratorRequest::Stiff);
        assert!(run_settings(&integrator(
            Some(IntegratorArg::Adaptive),
            Some(1e-4),
            false
        ))
        .is_err());
        assert!(run_settings(&integrator(None, Some(0.0), false)).is_err());
        let mut a = integrator(None, None, false);
        assert!(!integrator_args_given(&a));
        a.tolerance = 1.0;
        assert!(integrator_args_given(&a));
        assert!(run_settings(&a).is_err());
        assert!(reject_integrator_args(&a, "x").is_err());
        assert_eq!(threads(Some(3)), 3);
        assert!(threads(None) >= 1);
    }
}
