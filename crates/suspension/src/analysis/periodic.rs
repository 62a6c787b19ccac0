//! Sinusoidal steady state of a nonlinear model: integrate period by period until the
//! response has become periodic, and measure peak-to-peak values without sampling bias.
//!
//! The thesis integrated "until the transient has died" for a fixed time (docs/model.md
//! section 2.4). Here each period T = 1/f ends exactly at k T, and the peak-to-peak value
//! of each monitored signal is measured in every period; the run stops when the
//! cycle-to-cycle change, *and* the change still to come estimated from the geometric
//! decay of the changes, are below a tolerance in dB:
//!
//! ```text
//!     δ_k = |20 log10(pp_k / pp_{k−1})|,   r = δ_k / δ_{k−1},
//!     remaining ≤ δ_k · r / (1 − r)  (for 0 < r < 1),  converged when δ_k + remaining < tol
//! ```
//!
//! for two consecutive periods. A transient that decays as e^{σt} makes the changes a
//! geometric sequence of ratio e^{σT}, so the bound is the tail of that sequence.
//!
//! A run that cannot reach the tolerance within the allowed periods stops early. Every
//! [`SETTLING_WINDOW`] periods (from the second window on) the largest change of the last
//! window, Δ_new = max |pp_k − pp_{k−1}| (absolute, per signal), is compared with that of
//! the window before, Δ_old. For a transient e^{σt} the ratio is e^{σWT}, so the periods
//! still needed are about W·ln(Δ_tol/Δ_new)/ln(Δ_new/Δ_old), with Δ_tol the change that
//! is the tolerance in dB of the current pp. If Δ_new ≥ Δ_old (an undamped or growing
//! mode: the changes beat or grow) or the projection ends beyond three times
//! `max_periods` (a margin for the slower apparent decay while the transient dominates),
//! the run stops with
//! [`AnalysisError::NotSettling`] instead of running to `max_periods` for nothing.
//!
//! Extrema are found where the signal's velocity (another state) changes sign between
//! two samples, by the cubic Hermite interpolant through the two samples' values and
//! derivatives: its error is O(h⁴), so 64 samples per period leave ~1e−6 relative.

use super::AnalysisError;
use crate::ode::{OdeError, OdeJacobian, OdeSystem, Rodas4, Stepper};

/// Periods per window of the settling check (module documentation): long enough to span
/// many beat periods of lightly damped modes, short against the default 5000 periods.
pub const SETTLING_WINDOW: usize = 250;

/// A run whose projection ends within this many times `max_periods` goes on: while a
/// transient is larger than the steady response its peak-to-peak changes shrink more
/// slowly than e^{σt} (the extremes of the sum move with the transient's phase; on the
/// passive car at 5 Hz the window ratio is 0.8 there against e^{σWT} = 0.67 once the
/// transient is small), so an early projection can be about twice too long.
const PROJECTION_MARGIN: f64 = 3.0;

/// Something that advances a state to given times exactly: a system with its stepper.
pub trait Propagator {
    /// Number of states.
    fn dimension(&self) -> usize;
    /// Start again from `x0` at t = 0.
    fn reset(&mut self, x0: &[f64]) -> Result<(), OdeError>;
    /// Advance to `t_s` (s) exactly.
    fn advance_to(&mut self, t_s: f64) -> Result<(), OdeError>;
    /// The current state.
    fn state(&self) -> &[f64];
}

/// A system integrated by any [`Stepper`].
pub struct StepperPropagator<'a, S: OdeSystem + ?Sized, St: Stepper> {
    /// The system.
    pub system: &'a mut S,
    /// Its stepper.
    pub stepper: &'a mut St,
}

impl<S: OdeSystem + ?Sized, St: Stepper> Propagator for StepperPropagator<'_, S, St> {
    fn dimension(&self) -> usize {
        self.system.dimension()
    }
    fn reset(&mut self, x0: &[f64]) -> Result<(), OdeError> {
        self.stepper.reset(0.0, x0)
    }
    fn advance_to(&mut self, t_s: f64) -> Result<(), OdeError> {
        self.stepper.integrate_to(self.system, t_s)
    }
    fn state(&self) -> &[f64] {
        self.stepper.state()
    }
}

/// A system with an analytic Jacobian integrated by RODAS4.
pub struct JacobianPropagator<'a, S: OdeJacobian + ?Sized> {
    /// The system.
    pub system: &'a mut S,
    /// The stiff stepper.
    pub stepper: &'a mut Rodas4,
}

impl<S: OdeJacobian + ?Sized> Propagator for JacobianPropagator<'_, S> {
    fn dimension(&self) -> usize {
        self.system.dimension()
    }
    fn reset(&mut self, x0: &[f64]) -> Result<(), OdeError> {
        self.stepper.reset(0.0, x0)
    }
    fn advance_to(&mut self, t_s: f64) -> Result<(), OdeError> {
        self.stepper.integrate_to_with_jacobian(self.system, t_s)
    }
    fn state(&self) -> &[f64] {
        self.stepper.state()
    }
}

/// A monitored signal: a state and the state that is its time derivative (x2 and x4 = x2').
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PeriodicSignal {
    /// Index of the signal in the state vector.
    pub position_index: usize,
    /// Index of its time derivative in the state vector.
    pub velocity_index: usize,
}

/// When a response counts as periodic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicOptions {
    /// Largest cycle-to-cycle change plus extrapolated remaining change accepted (dB).
    pub tolerance_db: f64,
    /// Periods always run before convergence is tested (the first is the start-up).
    pub min_periods: usize,
    /// Give up after this many periods (an error says so).
    pub max_periods: usize,
    /// Samples per period at which the integrator stops exactly (≥ 8).
    pub samples_per_period: usize,
}

impl PeriodicOptions {
    /// 1e−4 dB, at least 4 and at most 5000 periods, 64 samples per period.
    pub const DEFAULT: Self = Self {
        tolerance_db: 1e-4,
        min_periods: 4,
        max_periods: 5000,
        samples_per_period: 64,
    };

    fn validate(&self) -> Result<(), AnalysisError> {
        if !(self.tolerance_db.is_finite() && self.tolerance_db > 0.0) {
            return Err(crate::params::ParameterError::new(
                "periodic.tolerance",
                self.tolerance_db,
                "dB",
                "a finite number > 0 dB",
            )
            .into());
        }
        if self.samples_per_period < 8 {
            return Err(crate::params::ParameterError::new(
                "periodic.samples_per_period",
                self.samples_per_period as f64,
                "",
                "a whole number ≥ 8",
            )
            .into());
        }
        if self.max_periods < self.min_periods.max(2) {
            return Err(crate::params::ParameterError::new(
                "periodic.max_periods",
                self.max_periods as f64,
                "",
                format!("a whole number ≥ {}", self.min_periods.max(2)),
            )
            .into());
        }
        Ok(())
    }
}

impl Default for PeriodicOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The periodic steady state reached.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicResponse {
    /// Excitation frequency (Hz).
    pub frequency_hz: f64,
    /// Periods integrated.
    pub periods: usize,
    /// Peak-to-peak value of each monitored signal over the last period (its unit).
    pub peak_to_peak: Vec<f64>,
    /// Largest cycle-to-cycle change of the last period (dB).
    pub last_change_db: f64,
    /// The state at the end of the last period.
    pub final_state: Vec<f64>,
    /// End time (s).
    pub time_s: f64,
}

/// Integrate `system` with `stepper` from `x0` at t = 0 under an excitation of
/// `frequency_hz` until the peak-to-peak values of `signals` are periodic
/// (module documentation). `on_sample(period, t, x)` sees every sample (the caller can
/// accumulate per-period quantities, e.g. the time the spool spends at its limit; a new
/// `period` index means a new period has begun).
pub fn run_to_periodic<S, St, F>(
    system: &mut S,
    stepper: &mut St,
    x0: &[f64],
    frequency_hz: f64,
    signals: &[PeriodicSignal],
    options: &PeriodicOptions,
    on_sample: F,
) -> Result<PeriodicResponse, AnalysisError>
where
    S: OdeSystem + ?Sized,
    St: Stepper,
    F: FnMut(usize, f64, &[f64]),
{
    let mut p = StepperPropagator { system, stepper };
    run_propagator_to_periodic(&mut p, x0, frequency_hz, signals, options, on_sample)
}

/// [`run_to_periodic`] for any [`Propagator`] (e.g. RODAS4 with an analytic Jacobian).
pub fn run_propagator_to_periodic<P, F>(
    propagator: &mut P,
    x0: &[f64],
    frequency_hz: f64,
    signals: &[PeriodicSignal],
    options: &PeriodicOptions,
    mut on_sample: F,
) -> Result<PeriodicResponse, AnalysisError>
where
    P: Propagator + ?Sized,
    F: FnMut(usize, f64, &[f64]),
{
    options.validate()?;
    if !(frequency_hz.is_finite() && frequency_hz > 0.0) {
        return Err(crate::params::ParameterError::new(
            "frequency",
            frequency_hz,
            "Hz",
            "a finite number > 0 Hz",
        )
        .into());
    }
    let n = propagator.dimension();
    if let Some(s) = signals
        .iter()
        .find(|s| s.position_index >= n || s.velocity_index >= n)
    {
        return Err(AnalysisError::InitialState {
            expected: n,
            found: s.position_index.max(s.velocity_index) + 1,
        });
    }
    propagator.reset(x0).map_err(ode_error)?;
    let period = 1.0 / frequency_hz;
    let m = options.samples_per_period;
    let h = period / m as f64;
    let mut previous: Vec<f64> = Vec::new();
    let mut changes: Vec<f64> = Vec::new();
    let mut steps: Vec<Vec<f64>> = Vec::new();
    let mut converged_runs = 0;
    let mut prev = propagator.state().to_vec();
    let mut extremes = vec![(f64::INFINITY, f64::NEG_INFINITY); signals.len()];
    on_sample(0, 0.0, &prev);
    for k in 0..options.max_periods {
        for e in extremes.iter_mut() {
            *e = (f64::INFINITY, f64::NEG_INFINITY);
        }
        for (e, s) in extremes.iter_mut().zip(signals) {
            let p = prev[s.position_index];
            *e = (p, p);
        }
        for j in 1..=m {
            let t = if j == m {
                (k + 1) as f64 * period
            } else {
                k as f64 * period + j as f64 * h
            };
            propagator.advance_to(t).map_err(ode_error)?;
            let x = propagator.state();
            for (e, s) in extremes.iter_mut().zip(signals) {
                let (pa, va) = (prev[s.position_index], prev[s.velocity_index]);
                let (pb, vb) = (x[s.position_index], x[s.velocity_index]);
                e.0 = e.0.min(pb);
                e.1 = e.1.max(pb);
                if va * vb < 0.0 {
                    let extremum = hermite_extremum(pa, va, pb, vb, h);
                    e.0 = e.0.min(extremum);
                    e.1 = e.1.max(extremum);
                }
            }
            prev.copy_from_slice(x);
            on_sample(k, t, x);
        }
        let pp: Vec<f64> = extremes.iter().map(|(lo, hi)| hi - lo).collect();
        if let Some((i, v)) = pp.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(AnalysisError::NonFinite {
                what: format!("the peak-to-peak value of signal {i} ({v}) in period {k}"),
            });
        }
        if !previous.is_empty() {
            let change = pp
                .iter()
                .zip(&previous)
                .map(|(a, b)| {
                    if *a == *b {
                        0.0
                    } else if *a > 0.0 && *b > 0.0 {
                        (20.0 * (a / b).log10()).abs()
                    } else {
                        f64::INFINITY
                    }
                })
                .fold(0.0, f64::max);
            let remaining = match changes.last() {
                Some(&last) if last > 0.0 && change < last => {
                    let r = change / last;
                    change * r / (1.0 - r)
                }
                Some(_) if change == 0.0 => 0.0,
                _ => f64::INFINITY,
            };
            changes.push(change);
            steps.push(
                pp.iter()
                    .zip(&previous)
                    .map(|(a, b)| (a - b).abs())
                    .collect(),
            );
            settling_check(&changes, &steps, &pp, k + 1, frequency_hz, options)?;
            if k + 1 >= options.min_periods && change + remaining < options.tolerance_db {
                converged_runs += 1;
            } else {
                converged_runs = 0;
            }
            if converged_runs >= 2 {
                return Ok(PeriodicResponse {
                    frequency_hz,
                    periods: k + 1,
                    peak_to_peak: pp,
                    last_change_db: change,
                    final_state: prev,
                    time_s: (k + 1) as f64 * period,
                });
            }
        }
        previous = pp;
    }
    Err(AnalysisError::NotPeriodic {
        frequency_hz,
        periods: options.max_periods,
        last_change_db: changes.last().copied().unwrap_or(f64::INFINITY),
        tolerance_db: options.tolerance_db,
    })
}

/// The early stop of the module documentation, after `periods` periods: `changes` holds
/// the change in dB and `steps` the absolute change of each signal's peak-to-peak value,
/// one entry per period from the second; `latest` is the last peak-to-peak per signal.
///
/// The decision uses the absolute changes: while a transient is larger than the steady
/// response, the dB change measures the phase of the transient, not its size, and does
/// not shrink although the transient decays; the absolute change shrinks as e^{σt}
/// throughout.
fn settling_check(
    changes: &[f64],
    steps: &[Vec<f64>],
    latest: &[f64],
    periods: usize,
    frequency_hz: f64,
    options: &PeriodicOptions,
) -> Result<(), AnalysisError> {
    let w = SETTLING_WINDOW;
    if changes.len() < 2 * w || !changes.len().is_multiple_of(w) {
        return Ok(());
    }
    let largest = |s: &[f64]| s.iter().copied().fold(0.0_f64, f64::max);
    if largest(&changes[changes.len() - w..]) < options.tolerance_db {
        return Ok(());
    }
    let recent_steps = &steps[steps.len() - w..];
    let earlier_steps = &steps[steps.len() - 2 * w..steps.len() - w];
    // The absolute change that is `tolerance_db` of the current peak-to-peak value.
    let tolerance_factor = 10f64.powf(options.tolerance_db / 20.0) - 1.0;
    let mut slowest_ratio = 0.0_f64;
    let mut needed = 0.0_f64;
    let (mut recent_relative, mut earlier_relative) = (0.0_f64, 0.0_f64);
    for (s, &pp) in latest.iter().enumerate() {
        let recent = recent_steps.iter().map(|d| d[s]).fold(0.0_f64, f64::max);
        let earlier = earlier_steps.iter().map(|d| d[s]).fold(0.0_f64, f64::max);
        let target = pp * tolerance_factor;
        if !(recent > target) {
            continue;
        }
        recent_relative = recent_relative.max(recent / pp);
        earlier_relative = earlier_relative.max(earlier / pp);
        let ratio = if earlier > 0.0 {
            recent / earlier
        } else {
            f64::INFINITY
        };
        slowest_ratio = slowest_ratio.max(ratio);
        if ratio < 1.0 {
            needed = needed.max(w as f64 * (target / recent).ln() / ratio.ln());
        }
    }
    if slowest_ratio == 0.0 {
        return Ok(());
    }
    let projected = if slowest_ratio < 1.0 {
        if periods as f64 + needed <= PROJECTION_MARGIN * options.max_periods as f64 {
            return Ok(());
        }
        Some(periods as f64 + needed)
    } else {
        None
    };
    Err(AnalysisError::NotSettling {
        frequency_hz,
        periods,
        window: w,
        recent_relative_change: recent_relative,
        earlier_relative_change: earlier_relative,
        projected_periods: projected,
        max_periods: options.max_periods,
        tolerance_db: options.tolerance_db,
    })
}

fn ode_error(e: OdeError) -> AnalysisError {
    AnalysisError::Integration(e)
}

/// The extremum of the cubic Hermite interpolant of a signal with values pa, pb and
/// derivatives va, vb (of opposite signs) at the ends of an interval of length h.
fn hermite_extremum(pa: f64, va: f64, pb: f64, vb: f64, h: f64) -> f64 {
    // p(s) = h00 pa + h10 h va + h01 pb + h11 h vb, s ∈ [0, 1];
    // dp/ds = a s² + b s + c with:
    let d = pa - pb;
    let a = 6.0 * d + 3.0 * h * (va + vb);
    let b = -6.0 * d - h * (4.0 * va + 2.0 * vb);
    let c = h * va;
    let root = if a.abs() < 1e-300 {
        if b == 0.0 {
            0.5
        } else {
            -c / b
        }
    } else {
        let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
        // Numerically stable roots; pick the one in [0, 1].
        let q = -0.5 * (b + b.signum() * disc);
        let r1 = if q != 0.0 { c / q } else { 0.5 };
        let r2 = q / a;
        if (0.0..=1.0).contains(&r1) {
            r1
        } else {
            r2
        }
    };
    let s = root.clamp(0.0, 1.0);
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    h00 * pa + h10 * h * va + h01 * pb + h11 * h * vb
}
