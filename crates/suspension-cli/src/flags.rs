//! Checks of command-line values that the library does not own (flag ranges, thread
//! counts, integrator flags), each an input error naming the flag and its unit.

use crate::cli::IntegratorArg;
use crate::cli::IntegratorArgs;
use crate::error::CliError;
use crate::output::fmt_shortest;
use suspension::analysis::hydraulic_runs::IntegratorRequest;
use suspension::analysis::hydraulic_runs::RunSettings;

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_checks() {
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
