//! The error type of the command line: one line of message, an optional hint, and the
//! exit code it maps to (2 for input the user can fix, 1 for an internal failure, 3 for a
//! result that did not converge), and the mapping of the library's errors
//! (`DesignError`, `AnalysisError`, `HydraulicError`, `SimulationError`, `RoadError`) to
//! it, with hints that name where an offending value came from.

use crate::controllers::controller_names;

use crate::config::Config;
use crate::output::fmt_shortest;
use std::fmt;
use suspension::analysis::AnalysisError;
use suspension::baseline::semi_active::SimulationError;
use suspension::hydraulic::HydraulicError;
use suspension::lqr::DesignError;
use suspension::road::RoadError;

/// Exit code for bad input: an unknown key, an unparsable or unacceptable value, a missing
/// or malformed file, a Riccati equation without a stabilising solution.
pub const EXIT_INPUT: i32 = 2;
/// Exit code for an internal failure (a bug or an unexpected numerical breakdown).
pub const EXIT_INTERNAL: i32 = 1;
/// Exit code for an iterative result that did not converge (`fit`): the result is
/// printed, with a warning on standard error.
pub const EXIT_NOT_CONVERGED: i32 = 3;

/// Which kind of failure, and so which exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The user's input cannot be used (exit 2).
    Input,
    /// Something failed that the input does not explain (exit 1).
    Internal,
    /// An iteration ended without converging (exit 3); the result is in `output`.
    NotConverged,
}

/// An error to report on stderr as `error: MESSAGE` and, if any, `hint: HINT`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    /// Input or internal.
    pub kind: Kind,
    /// One line, without the `error: ` prefix.
    pub message: String,
    /// One line telling how to fix it, without the `hint: ` prefix.
    pub hint: Option<String>,
    /// What to print on standard output anyway (a result that did not converge).
    pub output: Option<String>,
}

/// Collapse any line breaks so that the message stays on one line.
fn one_line(s: &str) -> String {
    s.split(['\n', '\r'])
        .map(str::trim)
        .filter(|part| !part.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

impl CliError {
    /// An input error (exit 2).
    pub fn input(message: impl AsRef<str>) -> Self {
        Self {
            kind: Kind::Input,
            message: one_line(message.as_ref()),
            hint: None,
            output: None,
        }
    }

    /// An internal error (exit 1).
    pub fn internal(message: impl AsRef<str>) -> Self {
        Self {
            kind: Kind::Internal,
            message: one_line(message.as_ref()),
            hint: None,
            output: None,
        }
    }

    /// A result that did not converge (exit 3): `output` is printed on standard output,
    /// the message as a warning on standard error.
    pub fn not_converged(message: impl AsRef<str>, output: String) -> Self {
        Self {
            kind: Kind::NotConverged,
            message: one_line(message.as_ref()),
            hint: None,
            output: Some(output),
        }
    }

    /// Attach a hint.
    pub fn with_hint(mut self, hint: impl AsRef<str>) -> Self {
        self.hint = Some(one_line(hint.as_ref()));
        self
    }

    /// The process exit code of this error.
    pub fn exit_code(&self) -> i32 {
        match self.kind {
            Kind::Input => EXIT_INPUT,
            Kind::Internal => EXIT_INTERNAL,
            Kind::NotConverged => EXIT_NOT_CONVERGED,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let prefix = match self.kind {
            Kind::NotConverged => "warning",
            _ => "error",
        };
        write!(f, "{prefix}: {}", self.message)?;
        if let Some(hint) = &self.hint {
            write!(f, "\nhint: {hint}")?;
        }
        Ok(())
    }
}

/// The CLI error for a design error: bad parameters and weights are input errors (exit 2),
/// a numerical breakdown the input does not explain is internal (exit 1).
pub fn design_error(config: &Config, e: &DesignError) -> CliError {
    match e {
        DesignError::Parameter(p) => config.parameter_error(p),
        DesignError::NotStabilising { .. } | DesignError::EigenvaluesFailed { .. } => {
            CliError::internal(format!("design failed: {e}"))
        }
        _ => CliError::input(format!("design failed: {e}")).with_hint(
            "check the [weights] and [frequency_shaped] values; `suspension config` prints the effective configuration",
        ),
    }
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
        AnalysisError::MarginallyStable { .. } => CliError::input(e.to_string()).with_hint(format!(
            "an undamped mode comes from a zero or tiny damping or weight in the configuration{}; give it a positive value (`suspension config --list` shows each key with its unit)",
            config.changed_values()
        )),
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
                suspension::hydraulic::SupplyPressure::AccumulatorCycle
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_stay_on_one_line() {
        let e = CliError::input("first\nsecond\r\n  third").with_hint("a\nb");
        assert_eq!(e.message, "first; second; third");
        assert_eq!(e.hint.as_deref(), Some("a; b"));
        assert_eq!(e.exit_code(), 2);
        assert_eq!(e.to_string(), "error: first; second; third\nhint: a; b");
        assert_eq!(CliError::internal("x").exit_code(), 1);
    }
}
