//! Integrators for ordinary differential equations x' = f(t, x), forward in time
//! (t_end ≥ t0), with time in seconds and the state in the system's own SI units.
//!
//! - [`rk4`]: the classical fourth-order Runge–Kutta method with a fixed step
//!   ([`rk4_step`], [`integrate_fixed_step`], [`integrate_fixed_step_at`] and the stepper
//!   [`FixedStepRk4`]).
//! - [`dormand_prince`]: the adaptive Dormand–Prince 5(4) pair (DOPRI5) with its
//!   fourth-order continuous extension (dense output), a mixed relative/absolute error
//!   norm and PI step-size control ([`DormandPrince`], [`integrate_adaptive`],
//!   [`integrate_adaptive_at`]). Source: E. Hairer, S. P. Nørsett, G. Wanner, *Solving
//!   Ordinary Differential Equations I*, 2nd ed., Springer 1993, sections II.4–II.6.
//!
//! # Design
//!
//! A model implements [`OdeSystem`]: it writes f(t, x) into a slice the integrator owns,
//! so the hot path allocates nothing. A [`Stepper`] is a stateful integrator. It advances
//! to a stop time *exactly* ([`Stepper::integrate_to`]) and can be told that the
//! right-hand side changes there ([`Stepper::restart`]). This is how a caller integrates
//! across known discontinuities, for example the samples of a road profile where the
//! input's slope (or, for a step road, its value) changes: stop at every breakpoint,
//! change the input, restart, go on. No method step crosses a breakpoint, so the
//! integrator's order is not lost there.
//!
//! - [`rosenbrock`]: RODAS4 (Hairer & Wanner, *Solving ODEs II*, 2nd ed. 1996, VI.4), an
//!   L-stable, stiffly accurate Rosenbrock method of order 4(3) with dense output, for
//!   stiff models such as the hydraulic actuator at high servo gain ([`Rodas4`],
//!   [`integrate_stiff`]). Systems give their Jacobian through [`OdeJacobian`]
//!   (`Rodas4::integrate_to_with_jacobian`); through the plain [`Stepper`] trait it uses
//!   a forward-difference Jacobian ([`FiniteDifferenceJacobian`]).
//!
//! # Errors
//!
//! Every function returns an [`OdeError`]; nothing panics on any input. A non-finite
//! derivative or state is never returned: the error names the time where it happened.

pub mod dormand_prince;
pub mod rk4;
pub mod rosenbrock;
mod small;
pub(crate) use small::rk4_tangent;

pub use dormand_prince::{
    integrate_adaptive, integrate_adaptive_at, AdaptiveOptions, DormandPrince,
};
pub use rk4::{
    integrate_fixed_step, integrate_fixed_step_at, rk4_step, FixedStepRk4, Rk4Workspace,
    MAX_FIXED_STEPS,
};
pub use rosenbrock::{
    integrate_stiff, integrate_stiff_at, FiniteDifferenceJacobian, OdeJacobian, Rodas4,
    StiffStatistics,
};

/// A system of ordinary differential equations x' = f(t, x) of fixed dimension.
pub trait OdeSystem {
    /// Number of state components n.
    fn dimension(&self) -> usize;

    /// Write f(t, x) into `dxdt`. `t` is in seconds; `x` and `dxdt` have
    /// [`dimension`](OdeSystem::dimension) components (the integrators check this before
    /// the first call). Must not allocate in a hot loop. A non-finite value written here
    /// is detected by the integrator and reported as an [`OdeError`].
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]);
}

/// A stateful integrator that advances a solution to given stop times exactly.
pub trait Stepper {
    /// Dimension n of the state this stepper was built for.
    fn dimension(&self) -> usize;

    /// Set the initial condition x(t0) = x0 (t0 in s) and forget all history (step-size
    /// memory, statistics).
    fn reset(&mut self, t0_s: f64, x0: &[f64]) -> Result<(), OdeError>;

    /// Advance from the current time to `t_stop_s` (s, ≥ the current time), never
    /// evaluating f beyond `t_stop_s`, and end exactly at `t_stop_s`.
    fn integrate_to<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t_stop_s: f64,
    ) -> Result<(), OdeError>;

    /// Declare a discontinuity of f at the current time: the next step re-evaluates
    /// f(t, x) instead of reusing a derivative from before (FSAL), and the step-size
    /// controller forgets its error history.
    fn restart(&mut self);

    /// Current time t (s).
    fn time_s(&self) -> f64;

    /// Current state x(t).
    fn state(&self) -> &[f64];

    /// Work done since the last [`reset`](Stepper::reset).
    fn statistics(&self) -> IntegrationStatistics;
}

/// Work counters of an integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct IntegrationStatistics {
    /// Steps accepted (for a fixed-step method: all steps).
    pub accepted_steps: usize,
    /// Steps rejected by the error control (always 0 for a fixed-step method).
    pub rejected_steps: usize,
    /// Calls of [`OdeSystem::derivative`].
    pub function_evaluations: usize,
}

/// The state at the end of an integration.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct Solution {
    /// Final time (s).
    pub time_s: f64,
    /// State x at `time_s` (units of the system's state).
    pub state: Vec<f64>,
    /// Work done.
    pub statistics: IntegrationStatistics,
}

impl Solution {
    /// The current time, state and work of a stepper.
    pub(crate) fn of<St: Stepper + ?Sized>(stepper: &St) -> Self {
        Self {
            time_s: stepper.time_s(),
            state: stepper.state().to_vec(),
            statistics: stepper.statistics(),
        }
    }
}

/// Why an integration failed. Every variant carries the offending value (with its unit)
/// or the time where the failure happened.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// An integrator option or step size is not usable.
    #[error("integrator option {name} = {value} {unit} is not accepted: {accepted}")]
    InvalidOption {
        /// Name of the option (the field name, e.g. `relative_tolerance`).
        name: &'static str,
        /// The offending value (in `unit`).
        value: f64,
        /// Unit of the value (`s`, or empty for dimensionless counts and ratios).
        unit: &'static str,
        /// What is accepted.
        accepted: &'static str,
    },
    /// A state or tolerance vector does not have the system's dimension.
    #[error("{what} has {found} components, the system has dimension {expected}")]
    DimensionMismatch {
        /// Which vector.
        what: &'static str,
        /// The system's (or stepper's) dimension.
        expected: usize,
        /// Components found.
        found: usize,
    },
    /// Start or stop time not finite, or the stop before the start (integration runs
    /// forward only).
    #[error(
        "cannot integrate from t = {start_s} s to t = {end_s} s: both must be finite and \
         the end must not be before the start"
    )]
    InvalidTimeSpan {
        /// Start time (s).
        start_s: f64,
        /// Requested end time (s).
        end_s: f64,
    },
    /// Output times must be finite, non-decreasing and not before the start.
    #[error(
        "output time {index} is t = {time_s} s: output times must be finite, \
         non-decreasing and not before t = {after_s} s"
    )]
    InvalidOutputTime {
        /// Index in the output-time list.
        index: usize,
        /// The offending time (s).
        time_s: f64,
        /// The start or the previous output time (s).
        after_s: f64,
    },
    /// A component of the initial state is not finite.
    #[error("initial state component {index} is {value}: it must be finite")]
    NonFiniteInitialState {
        /// Component index.
        index: usize,
        /// The offending value (units of the state).
        value: f64,
    },
    /// f(t, x) is not finite at an accepted state.
    #[error("the derivative at t = {time_s} s is not finite (component {index} = {value})")]
    NonFiniteDerivative {
        /// Time (s).
        time_s: f64,
        /// Component index.
        index: usize,
        /// The offending value (units of the state per second).
        value: f64,
    },
    /// A fixed step produced a non-finite state: the numerical solution diverges (or f is
    /// not finite inside the step).
    #[error(
        "the step from t = {time_s} s of length {step_s} s gave a non-finite state: \
         the solution diverges (step too large for the system, or f not finite there)"
    )]
    NonFiniteState {
        /// Start of the step (s).
        time_s: f64,
        /// Step length (s).
        step_s: f64,
    },
    /// The adaptive step size fell below its minimum: the tolerance cannot be met there.
    #[error(
        "step size {step_s} s at t = {time_s} s is below the minimum {min_step_s} s: the \
         error tolerance cannot be met (the solution may diverge, be non-smooth or f may \
         be non-finite just after this time)"
    )]
    StepSizeTooSmall {
        /// Time reached (s).
        time_s: f64,
        /// The step size the controller asked for (s).
        step_s: f64,
        /// The minimum step size (s): the larger of the option and 16 ε |t|.
        min_step_s: f64,
    },
    /// More than `max_steps` steps (accepted and rejected) in one call.
    #[error(
        "{max_steps} steps did not reach t = {target_s} s (stopped at t = {time_s} s): \
         raise max_steps or loosen the tolerance"
    )]
    MaxStepsExceeded {
        /// Time reached (s).
        time_s: f64,
        /// The stop time requested (s).
        target_s: f64,
        /// The limit.
        max_steps: usize,
    },
    /// A whole run (a time series, or one frequency of a sweep) took more integrator steps
    /// than its budget before it ended: it is stopped there rather than left to run on.
    #[error(
        "the run took more than its budget of {limit} integrator steps (accepted and \
         rejected) by t = {time_s} s, before its end"
    )]
    RunStepBudgetExceeded {
        /// Time reached when the budget ran out (s).
        time_s: f64,
        /// The budget (steps).
        limit: usize,
    },
    /// A fixed-step integration would need more than [`MAX_FIXED_STEPS`] steps.
    #[error(
        "integrating {span_s} s with steps of at most {step_s} s needs more than {limit} \
         steps"
    )]
    TooManySteps {
        /// Length of the interval (s).
        span_s: f64,
        /// Largest step allowed (s).
        step_s: f64,
        /// The limit.
        limit: usize,
    },
    /// A stepper was used before [`Stepper::reset`].
    #[error("the stepper has no initial state: call reset first")]
    NotInitialized,
    /// Dense output asked for outside the last accepted step.
    #[error("dense output at t = {time_s} s is outside the last step [{start_s} s, {end_s} s]")]
    OutsideDenseInterval {
        /// Requested time (s).
        time_s: f64,
        /// Start of the last step (s).
        start_s: f64,
        /// End of the last step (s).
        end_s: f64,
    },
}

/// The first non-finite component of `x`, if any.
pub(crate) fn first_non_finite(x: &[f64]) -> Option<(usize, f64)> {
    x.iter().copied().enumerate().find(|(_, v)| !v.is_finite())
}

/// Check an initial condition: finite time, right length, finite components.
pub(crate) fn check_initial(t0_s: f64, x0: &[f64], dimension: usize) -> Result<(), OdeError> {
    if !t0_s.is_finite() {
        return Err(OdeError::InvalidTimeSpan {
            start_s: t0_s,
            end_s: t0_s,
        });
    }
    if x0.len() != dimension {
        return Err(OdeError::DimensionMismatch {
            what: "initial state",
            expected: dimension,
            found: x0.len(),
        });
    }
    if let Some((index, value)) = first_non_finite(x0) {
        return Err(OdeError::NonFiniteInitialState { index, value });
    }
    Ok(())
}

/// Check that `system` has the stepper's dimension.
pub(crate) fn check_system<S: OdeSystem + ?Sized>(
    system: &S,
    dimension: usize,
) -> Result<(), OdeError> {
    if system.dimension() == dimension {
        Ok(())
    } else {
        Err(OdeError::DimensionMismatch {
            what: "stepper state",
            expected: system.dimension(),
            found: dimension,
        })
    }
}

/// Check a stop time against the current time: finite and not before it.
pub(crate) fn check_stop(t_s: f64, t_stop_s: f64) -> Result<(), OdeError> {
    if t_stop_s.is_finite() && t_stop_s >= t_s {
        Ok(())
    } else {
        Err(OdeError::InvalidTimeSpan {
            start_s: t_s,
            end_s: t_stop_s,
        })
    }
}

/// Check a list of output times: finite, non-decreasing, none before `t0_s`.
/// A stepper driven one accepted step at a time, with dense output over its last step:
/// what the `*_at` drivers of the adaptive methods share. `M` is the model the stepper
/// steps (the system, or a wrapper that supplies a Jacobian).
pub(crate) trait DenseStepping<M: ?Sized>: Stepper {
    /// Checks and the first step before advancing; false when there is nothing to do.
    fn begin(&mut self, model: &mut M, t_stop_s: f64) -> Result<bool, OdeError>;
    /// One accepted step towards `t_stop_s`, spending attempts from `left`.
    fn advance(&mut self, model: &mut M, t_stop_s: f64, left: &mut usize) -> Result<(), OdeError>;
    /// The solution at `t_s` inside the last step.
    fn dense_at(&self, t_s: f64, out: &mut [f64]) -> Result<(), OdeError>;
}

/// Report x at each of `output_times_s` through `on_output`, from the dense output of a
/// stepper already reset to (t0, x0): output times equal to t0 report x0, the steps are
/// chosen by the error control alone, and `max_steps` bounds the whole call.
pub(crate) fn drive_dense_outputs<M, St, F>(
    stepper: &mut St,
    model: &mut M,
    t0_s: f64,
    x0: &[f64],
    output_times_s: &[f64],
    max_steps: usize,
    mut on_output: F,
) -> Result<Solution, OdeError>
where
    M: ?Sized,
    St: DenseStepping<M>,
    F: FnMut(f64, &[f64]),
{
    check_output_times(t0_s, output_times_s)?;
    let t_end_s = output_times_s.last().copied().unwrap_or(t0_s);
    let mut buffer = vec![0.0; x0.len()];
    let mut next = 0;
    while next < output_times_s.len() && output_times_s[next] == t0_s {
        on_output(t0_s, x0);
        next += 1;
    }
    if stepper.begin(model, t_end_s)? {
        let mut left = max_steps;
        while stepper.time_s() < t_end_s {
            stepper.advance(model, t_end_s, &mut left)?;
            while next < output_times_s.len() && output_times_s[next] <= stepper.time_s() {
                stepper.dense_at(output_times_s[next], &mut buffer)?;
                on_output(output_times_s[next], &buffer);
                next += 1;
            }
        }
    }
    Ok(Solution::of(stepper))
}

pub(crate) fn check_output_times(t0_s: f64, output_times_s: &[f64]) -> Result<(), OdeError> {
    let mut after = t0_s;
    for (index, &time_s) in output_times_s.iter().enumerate() {
        if !(time_s.is_finite() && time_s >= after) {
            return Err(OdeError::InvalidOutputTime {
                index,
                time_s,
                after_s: after,
            });
        }
        after = time_s;
    }
    Ok(())
}
