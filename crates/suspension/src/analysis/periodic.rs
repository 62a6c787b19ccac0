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
    /// Try Newton shooting first ([`shoot_to_periodic`]) where the caller's integrator
    /// allows it (fixed-step RK4 or RODAS4, with an analytic Jacobian), falling back on integrating
    /// until periodic when it gives up; `false`: integrate until periodic only.
    pub shooting: bool,
}

impl PeriodicOptions {
    /// 1e−4 dB, at least 4 and at most 5000 periods, 64 samples per period, shooting first.
    pub const DEFAULT: Self = Self {
        tolerance_db: 1e-4,
        min_periods: 4,
        max_periods: 5000,
        samples_per_period: 64,
        shooting: true,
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
    /// Found by [`shoot_to_periodic`]: its iterations and the orbit's Floquet
    /// multipliers; `None` when found by integrating until periodic.
    pub shooting: Option<ShootingReport>,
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
    let n = propagator.dimension();
    check_run(options, frequency_hz, n, signals)?;
    propagator.reset(x0).map_err(ode_error)?;
    let period = 1.0 / frequency_hz;
    let m = options.samples_per_period;
    let mut previous: Vec<f64> = Vec::new();
    let mut changes: Vec<f64> = Vec::new();
    let mut steps: Vec<Vec<f64>> = Vec::new();
    let mut converged_runs = 0;
    let mut prev = propagator.state().to_vec();
    on_sample(0, 0.0, &prev);
    for k in 0..options.max_periods {
        let pp = one_period(
            propagator,
            k,
            period,
            m,
            signals,
            n,
            &mut prev,
            None,
            &mut on_sample,
        )?;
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
                    shooting: None,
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

/// The checks every periodic run makes before it starts: the options, a finite positive
/// frequency (Hz), and signals that index a state of the `n`.
fn check_run(
    options: &PeriodicOptions,
    frequency_hz: f64,
    n: usize,
    signals: &[PeriodicSignal],
) -> Result<(), AnalysisError> {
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
    if let Some(s) = signals
        .iter()
        .find(|s| s.position_index >= n || s.velocity_index >= n)
    {
        return Err(AnalysisError::InitialState {
            expected: n,
            found: s.position_index.max(s.velocity_index) + 1,
        });
    }
    Ok(())
}

/// Integrate period `k` (from k T to (k + 1) T, in `m` samples) from the state `prev`
/// (the propagator's whole state, updated to the period's end), and return the
/// peak-to-peak value of each signal over it. `on_sample` sees the first `n` states of
/// each sample; `magnitudes`, when given (length `n`), receives max |x_i| over the samples.
#[allow(clippy::too_many_arguments)]
fn one_period<P, F>(
    propagator: &mut P,
    k: usize,
    period: f64,
    m: usize,
    signals: &[PeriodicSignal],
    n: usize,
    prev: &mut [f64],
    mut magnitudes: Option<&mut [f64]>,
    on_sample: &mut F,
) -> Result<Vec<f64>, AnalysisError>
where
    P: Propagator + ?Sized,
    F: FnMut(usize, f64, &[f64]),
{
    let h = period / m as f64;
    let mut extremes: Vec<(f64, f64)> = signals
        .iter()
        .map(|s| (prev[s.position_index], prev[s.position_index]))
        .collect();
    if let Some(mags) = magnitudes.as_deref_mut() {
        for (g, v) in mags.iter_mut().zip(prev.iter()) {
            *g = v.abs();
        }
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
        if let Some(mags) = magnitudes.as_deref_mut() {
            for (g, v) in mags.iter_mut().zip(x.iter()) {
                *g = g.max(v.abs());
            }
        }
        prev.copy_from_slice(x);
        on_sample(k, t, &x[..n]);
    }
    let pp: Vec<f64> = extremes.iter().map(|(lo, hi)| hi - lo).collect();
    if let Some((i, v)) = pp.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(AnalysisError::NonFinite {
            what: format!("the peak-to-peak value of signal {i} ({v}) in period {k}"),
        });
    }
    Ok(pp)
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

/// The state x of a system with an analytic Jacobian by fixed-step RK4, and its
/// sensitivity Φ(t) = ∂x(t)/∂x(0) by the variational equations Φ̇ = J(t, x) Φ,
/// Φ(0) = I, integrated by the same RK4 with J frozen at the start of each step:
/// Φ ← R(hJ) Φ with R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 (RK4's stability function, in
/// Horner form: four n × n products and one Jacobian a step). Freezing J errs by O(h) in
/// M = Φ(T) (J changes over a step by O(h)); Newton's method then converges linearly at
/// that small rate instead of quadratically, and the Floquet multipliers carry the same
/// relative error: the step of a run is a few hundredths of the fastest time constant.
/// The state is x (n) followed by Φ row by row (n²).
struct FrozenSensitivity<'a, S: OdeJacobian + ?Sized> {
    system: &'a mut S,
    n: usize,
    max_step_s: f64,
    t_s: f64,
    y: Vec<f64>,
    jacobian: Vec<f64>,
    work: crate::ode::Rk4Workspace,
    /// Work of [`crate::ode::rk4_tangent`] (2 n²).
    horner: Vec<f64>,
    evaluations: usize,
}

impl<'a, S: OdeJacobian + ?Sized> FrozenSensitivity<'a, S> {
    fn new(system: &'a mut S, max_step_s: f64) -> Self {
        let n = system.dimension();
        Self {
            system,
            n,
            max_step_s,
            t_s: 0.0,
            y: vec![0.0; n * (n + 1)],
            jacobian: vec![0.0; n * n],
            work: crate::ode::Rk4Workspace::new(n),
            horner: vec![0.0; 2 * n * n],
            evaluations: 0,
        }
    }

    /// One step of length h from the current time.
    fn step(&mut self, h: f64) -> Result<(), OdeError> {
        let n = self.n;
        let (x, phi) = self.y.split_at_mut(n);
        self.system.jacobian(self.t_s, x, &mut self.jacobian);
        if let Some((index, &value)) = self
            .jacobian
            .iter()
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(OdeError::NonFiniteDerivative {
                time_s: self.t_s,
                index: index / n,
                value,
            });
        }
        crate::ode::rk4_step(self.system, self.t_s, x, h, &mut self.work)?;
        self.evaluations += 4;
        // Horner: W = Φ; for c in [1/4, 1/3, 1/2, 1]: W = Φ + c h J W. Then Φ = W.
        crate::ode::rk4_tangent(&self.jacobian, h, phi, &mut self.horner, n);
        if phi.iter().any(|v| !v.is_finite()) {
            return Err(OdeError::NonFiniteState {
                time_s: self.t_s,
                step_s: h,
            });
        }
        Ok(())
    }
}

impl<S: OdeJacobian + ?Sized> Propagator for FrozenSensitivity<'_, S> {
    fn dimension(&self) -> usize {
        self.n * (self.n + 1)
    }
    fn reset(&mut self, y0: &[f64]) -> Result<(), OdeError> {
        if y0.len() != self.y.len() {
            return Err(OdeError::DimensionMismatch {
                what: "state",
                expected: self.y.len(),
                found: y0.len(),
            });
        }
        self.y.copy_from_slice(y0);
        self.t_s = 0.0;
        self.evaluations = 0;
        Ok(())
    }
    fn advance_to(&mut self, t_s: f64) -> Result<(), OdeError> {
        let span = t_s - self.t_s;
        if !(span >= 0.0) {
            return Err(OdeError::InvalidTimeSpan {
                start_s: self.t_s,
                end_s: t_s,
            });
        }
        if span == 0.0 {
            return Ok(());
        }
        // Equal steps of at most max_step_s, as FixedStepRk4 takes them (a span a hair
        // above a whole number of steps is that number).
        let ratio = span / self.max_step_s;
        let nearest = ratio.round();
        let count = if (ratio - nearest).abs() <= 1e-9 * nearest.max(1.0) {
            nearest
        } else {
            ratio.ceil()
        }
        .max(1.0);
        if !(count <= 1e7) {
            return Err(OdeError::TooManySteps {
                span_s: span,
                step_s: self.max_step_s,
                limit: 10_000_000,
            });
        }
        let count = count as usize;
        let start = self.t_s;
        let h = span / count as f64;
        for i in 0..count {
            self.t_s = start + i as f64 * h;
            self.step(h)?;
        }
        self.t_s = t_s;
        Ok(())
    }
    fn state(&self) -> &[f64] {
        &self.y
    }
}

/// The integrator of [`shoot_to_periodic`]: each period is integrated by it from t = 0,
/// with the sensitivities when the iteration needs them and without otherwise; both
/// integrate the same discrete map of the state.
#[derive(Debug, Clone, PartialEq)]
pub enum ShootingIntegrator {
    /// Fixed-step RK4 in equal steps of at most `step_s` (s) between the samples, the
    /// sensitivities by RK4's stability function with J frozen over each step.
    Rk4 {
        /// The largest step (s).
        step_s: f64,
    },
    /// Adaptive RODAS4 (stiff systems), the sensitivities by the same step on the
    /// variational equations ([`Rodas4::set_tangent`]).
    Rodas4 {
        /// Its options (tolerances, step limits).
        options: crate::ode::AdaptiveOptions,
        /// One absolute tolerance per state (units of each state); `None`: the options'
        /// scalar one.
        absolute_tolerances: Option<Vec<f64>>,
        /// At most this many step attempts over all the periods of the iteration (a bound
        /// on the work of a run: [`AnalysisError::Integration`] with
        /// [`OdeError::RunStepBudgetExceeded`] beyond it, and the caller falls back);
        /// `None`: only the options' `max_steps` per sample interval.
        max_steps_per_run: Option<usize>,
    },
}

/// RODAS4 with or without the sensitivities, as a [`Propagator`] of x (n) or of x
/// followed by Φ row by row (n + n²).
struct StiffSensitivity<'a, S: OdeJacobian + ?Sized> {
    system: &'a mut S,
    stepper: Rodas4,
    n: usize,
    /// x then Φ row by row, while the tangent is on.
    y: Vec<f64>,
    with_tangent: bool,
    max_steps: Option<usize>,
    /// Step attempts of the periods before the current one.
    spent: usize,
}

impl<'a, S: OdeJacobian + ?Sized> StiffSensitivity<'a, S> {
    fn new(
        system: &'a mut S,
        options: crate::ode::AdaptiveOptions,
        absolute_tolerances: Option<&[f64]>,
        max_steps: Option<usize>,
    ) -> Result<Self, OdeError> {
        let n = system.dimension();
        let mut stepper = Rodas4::new(n, options)?;
        if let Some(atol) = absolute_tolerances {
            stepper.set_absolute_tolerances(atol)?;
        }
        Ok(Self {
            system,
            stepper,
            n,
            y: vec![0.0; n * (n + 1)],
            with_tangent: false,
            max_steps,
            spent: 0,
        })
    }

    /// Switch the sensitivities on or off for the next [`Propagator::reset`].
    fn set_tangent(&mut self, on: bool) {
        if on != self.with_tangent {
            self.stepper.set_tangent(on);
            self.with_tangent = on;
        }
    }

    fn gather(&mut self) {
        let n = self.n;
        self.y[..n].copy_from_slice(self.stepper.state());
        if let Some(phi) = self.stepper.tangent() {
            self.y[n..].copy_from_slice(phi);
        }
    }
}

impl<S: OdeJacobian + ?Sized> Propagator for StiffSensitivity<'_, S> {
    fn dimension(&self) -> usize {
        if self.with_tangent {
            self.n * (self.n + 1)
        } else {
            self.n
        }
    }
    fn reset(&mut self, y0: &[f64]) -> Result<(), OdeError> {
        let n = self.n;
        if y0.len() != self.dimension() {
            return Err(OdeError::DimensionMismatch {
                what: "state",
                expected: self.dimension(),
                found: y0.len(),
            });
        }
        // Φ(0) = I: a shooting period always starts its sensitivities afresh.
        let stats = self.stepper.statistics();
        self.spent += stats.accepted_steps + stats.rejected_steps;
        self.stepper.reset(0.0, &y0[..n])?;
        self.gather();
        Ok(())
    }
    fn advance_to(&mut self, t_s: f64) -> Result<(), OdeError> {
        self.stepper.integrate_to_with_jacobian(self.system, t_s)?;
        if let Some(limit) = self.max_steps {
            let stats = self.stepper.statistics();
            if self.spent + stats.accepted_steps + stats.rejected_steps > limit {
                return Err(OdeError::RunStepBudgetExceeded { time_s: t_s, limit });
            }
        }
        self.gather();
        Ok(())
    }
    fn state(&self) -> &[f64] {
        if self.with_tangent {
            &self.y
        } else {
            self.stepper.state()
        }
    }
}

/// The Floquet multipliers are taken from the monodromy matrix of an iterate whose
/// closure is at most this (1), or whose Newton path was linear to [`FLOQUET_SECANT`]: M
/// changes with the iterate by about its distance from the orbit times the map's
/// nonlinearity, so they are then within ~1e−3 relative of the orbit's (plus the O(h) of
/// the frozen Jacobian). Otherwise the accepted orbit gets one more period with its
/// sensitivities, on the orbit itself.
const FLOQUET_CLOSURE: f64 = 1e-3;

/// The largest relative secant mismatch ‖Δg − B Δx‖ / ‖B Δx‖ of the Broyden steps (1)
/// below which the period map counts as linear along the Newton path: the matrix B that
/// predicted every step within this fraction is M to about this fraction along it. On the
/// thesis rig's sweep the mismatch is ~1e−4 and the multipliers from the start agree with
/// those on the orbit to 1e−8; a hardening spring at twice its linear force gives 1e−1.
const FLOQUET_SECANT: f64 = 1e-3;

/// The shortest fraction of a Newton step tried (halving from 1) before the iteration
/// gives up: the spool clamp makes the map only piecewise smooth, and near the rig's
/// lock-up a half step is sometimes needed.
const MIN_STEP_FRACTION: f64 = 1.0 / 16.0;

/// Settings of [`shoot_to_periodic`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingOptions {
    /// Newton iterations (each one period with its sensitivities) before giving up.
    pub max_iterations: usize,
    /// Orbit closure accepted: max over the states of |x_i(T) − x_i(0)| / max_t |x_i(t)|
    /// (1). 1e−8 leaves the peak-to-peak values exact to ~1e−7 dB, far inside the 1e−4 dB
    /// of [`PeriodicOptions::DEFAULT`].
    pub closure_tolerance: f64,
    /// An orbit is accepted only when every Floquet multiplier has a modulus below this
    /// (1): a multiplier on or outside the unit circle is an orbit the response would not
    /// settle on (unstable, or a period-doubling at −1).
    pub max_floquet_modulus: f64,
}

impl ShootingOptions {
    /// 12 iterations, closure 1e−8, multipliers inside |μ| < 1 − 1e−6.
    pub const DEFAULT: Self = Self {
        max_iterations: 12,
        closure_tolerance: 1e-8,
        max_floquet_modulus: 1.0 - 1e-6,
    };

    /// [`ShootingOptions::DEFAULT`] for a run of `options`: at most `max_periods`
    /// iterations, and a closure a hundredth of the relative change that is
    /// `tolerance_db` (10^(tol/20) − 1, 1.15e−5 at 1e−4 dB), if that is tighter than 1e−8.
    pub fn for_run(options: &PeriodicOptions) -> Self {
        let relative = 10f64.powf(options.tolerance_db / 20.0) - 1.0;
        Self {
            max_iterations: Self::DEFAULT.max_iterations.min(options.max_periods),
            closure_tolerance: Self::DEFAULT.closure_tolerance.min(relative / 100.0),
            ..Self::DEFAULT
        }
    }
}

impl Default for ShootingOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// How [`shoot_to_periodic`] found its orbit.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ShootingReport {
    /// Newton iterations (periods integrated with their sensitivities).
    pub iterations: usize,
    /// The orbit's closure max_i |x_i(T) − x_i(0)| / max_t |x_i(t)| (1).
    pub closure: f64,
    /// The largest modulus of the Floquet multipliers (the eigenvalues of the monodromy
    /// matrix Φ(T) on the orbit; 1): below 1 for an orbit that attracts, the transient
    /// decaying by this factor per period.
    pub largest_floquet_modulus: f64,
    /// Right-hand side evaluations spent (each with a Jacobian and the n × n product of
    /// the variational equations).
    pub function_evaluations: usize,
    /// Every Floquet multiplier (1), sorted by real part.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub floquet_multipliers: Vec<nalgebra::Complex<f64>>,
}

/// What [`shoot_to_periodic`] returns.
#[derive(Debug, Clone, PartialEq)]
pub enum Shooting {
    /// The orbit, its peak-to-peak values measured over the accepted period.
    Converged(PeriodicResponse),
    /// No orbit accepted; `best_state` is the start of least closure found (a start for
    /// [`run_propagator_to_periodic`]), `reason` says why.
    GaveUp {
        /// The iterate whose period closed best.
        best_state: Vec<f64>,
        /// Why the iteration stopped.
        reason: String,
        /// Periods integrated.
        periods: usize,
        /// Right-hand side evaluations spent (each with a Jacobian).
        function_evaluations: usize,
    },
}

/// The periodic steady state under an excitation of `frequency_hz` by Newton's method
/// on the period map (shooting; Aprille & Trick 1972, "Steady-state analysis of
/// nonlinear circuits with periodic inputs", Proc. IEEE 60(1)): find x with
/// P(x) = Φ_T(x) − x = 0, where Φ_T is the flow over one period T = 1/f, by
///
/// ```text
///     (M(x) − I) δ = −P(x),   x ← x + λ δ,
/// ```
///
/// with the monodromy matrix M = ∂Φ_T/∂x from the variational equations
/// Φ̇ = J Φ, Φ(0) = I, integrated along each period with the state by `integrator`
/// ([`ShootingIntegrator`]): fixed-step RK4 (the same sample times as
/// [`run_propagator_to_periodic`], so both integrate the same discrete map), or, for a
/// stiff system, adaptive RODAS4 with the same step applied to Φ
/// ([`Rodas4::set_tangent`]; each period starts afresh from t = 0 with the automatic
/// first step, so the period map is a function of x alone). Both freeze J over a step,
/// so M errs by O(h) and Newton converges linearly at that small rate (Broyden's
/// updates between the periods with sensitivities make up most of it). λ = 1, halved
/// (down to 1/16) while the closure does not fall: the spool clamp makes the map only
/// piecewise smooth. A step from a Broyden-updated matrix that does not reduce the
/// closure sends the iteration back to its base for the sensitivities there; after the
/// first such failure every period integrates its sensitivities (Newton's method proper,
/// which converges near the rig's lock-up with the spool clamped, where the secant
/// updates stall).
///
/// The system must be periodic in time at the excitation's period, f(t + T, x) = f(t, x):
/// every period is integrated from t = 0. (A model with another time dependence, such
/// as an accumulator's supply cycle, is not, and must be run by
/// [`run_propagator_to_periodic`].)
///
/// The orbit is accepted when its closure is within `shooting.closure_tolerance` and
/// every Floquet multiplier (eigenvalue of M) lies inside `max_floquet_modulus`; the
/// peak-to-peak values and `on_sample` are those of that last period (`on_sample` sees
/// every period integrated, each with its index). Otherwise, and on any integration
/// error of an iterate, it returns [`Shooting::GaveUp`] with the best start found, for
/// the caller to fall back on integrating until periodic.
#[allow(clippy::too_many_arguments)]
pub fn shoot_to_periodic<S, F>(
    system: &mut S,
    integrator: &ShootingIntegrator,
    x0: &[f64],
    frequency_hz: f64,
    signals: &[PeriodicSignal],
    options: &PeriodicOptions,
    shooting: &ShootingOptions,
    mut on_sample: F,
) -> Result<Shooting, AnalysisError>
where
    S: OdeJacobian + ?Sized,
    F: FnMut(usize, f64, &[f64]),
{
    let n = system.dimension();
    if x0.len() != n {
        return Err(AnalysisError::InitialState {
            expected: n,
            found: x0.len(),
        });
    }
    check_run(options, frequency_hz, n, signals)?;
    let period = 1.0 / frequency_hz;
    let m = options.samples_per_period;
    // One engine per call, on the stack: the size difference of the variants is moot.
    #[allow(clippy::large_enum_variant)]
    enum Engine<'a, S: OdeJacobian + ?Sized> {
        Rk4 {
            variational: FrozenSensitivity<'a, S>,
            plain: crate::ode::FixedStepRk4,
        },
        Stiff(StiffSensitivity<'a, S>),
    }
    let mut engine = match integrator {
        ShootingIntegrator::Rk4 { step_s } => Engine::Rk4 {
            plain: crate::ode::FixedStepRk4::new(n, *step_s).map_err(AnalysisError::Integration)?,
            variational: FrozenSensitivity::new(system, *step_s),
        },
        ShootingIntegrator::Rodas4 {
            options,
            absolute_tolerances,
            max_steps_per_run,
        } => Engine::Stiff(
            StiffSensitivity::new(
                system,
                *options,
                absolute_tolerances.as_deref(),
                *max_steps_per_run,
            )
            .map_err(AnalysisError::Integration)?,
        ),
    };
    let mut evaluations = 0usize;
    let mut periods = 0usize;
    // One period from `x`, with its sensitivities when `sensitivities`:
    // (pp, x(T), M if computed, closure).
    type Period = (Vec<f64>, Vec<f64>, Option<nalgebra::DMatrix<f64>>, f64);
    let mut period_from = |x: &[f64],
                           k: usize,
                           sensitivities: bool,
                           on_sample: &mut F,
                           evaluations: &mut usize|
     -> Result<Period, AnalysisError> {
        let width = if sensitivities { n * (n + 1) } else { n };
        let mut y = vec![0.0; width];
        y[..n].copy_from_slice(x);
        if sensitivities {
            for i in 0..n {
                y[n + i * n + i] = 1.0;
            }
        }
        let mut prev = y;
        let mut magnitudes = vec![0.0; width];
        // `on_sample` sees the period's samples after its start, j = 1..m, as in
        // `run_propagator_to_periodic` (the start is the previous period's end).
        let mut forward = |_: usize, t: f64, xs: &[f64]| on_sample(k, t, xs);
        // Each period starts at t = 0: the excitation is T-periodic.
        let mut plain_rk4;
        let propagator: &mut dyn Propagator = match &mut engine {
            Engine::Rk4 { variational, .. } if sensitivities => variational,
            Engine::Rk4 { variational, plain } => {
                plain_rk4 = StepperPropagator {
                    system: &mut *variational.system,
                    stepper: plain,
                };
                &mut plain_rk4
            }
            Engine::Stiff(stiff) => {
                stiff.set_tangent(sensitivities);
                stiff
            }
        };
        propagator.reset(&prev).map_err(ode_error)?;
        let pp = one_period(
            propagator,
            0,
            period,
            m,
            signals,
            n,
            &mut prev,
            Some(&mut magnitudes),
            &mut forward,
        )?;
        *evaluations += match &engine {
            Engine::Rk4 { variational, .. } if sensitivities => variational.evaluations,
            Engine::Rk4 { plain, .. } => plain.statistics().function_evaluations,
            Engine::Stiff(stiff) => stiff.stepper.statistics().function_evaluations,
        };
        let end = prev[..n].to_vec();
        let monodromy = sensitivities.then(|| nalgebra::DMatrix::from_row_slice(n, n, &prev[n..]));
        let mut closure = 0.0_f64;
        for i in 0..n {
            let r = (end[i] - x[i]).abs();
            let scale = magnitudes[i];
            let c = if r == 0.0 {
                0.0
            } else if scale > 0.0 {
                r / scale
            } else {
                f64::INFINITY
            };
            closure = closure.max(c);
        }
        Ok((pp, end, monodromy, closure))
    };
    let give_up = |best: &[f64], reason: String, periods: usize, evaluations: usize| {
        Ok(Shooting::GaveUp {
            best_state: best.to_vec(),
            reason,
            periods,
            function_evaluations: evaluations,
        })
    };
    use nalgebra::{DMatrix, DVector};
    // The accepted iterate: its state, closure and residual g = Φ_T(x) − x; the matrix B
    // standing for M − I (the monodromy's, updated by Broyden between), the last monodromy
    // integrated and where; the Newton step from the base and its length factor.
    let mut base = x0.to_vec();
    let mut base_closure = f64::INFINITY;
    let mut base_residual = DVector::<f64>::zeros(n);
    let mut jacobian: Option<DMatrix<f64>> = None;
    let mut monodromy: Option<DMatrix<f64>> = None;
    let mut step = DVector::<f64>::zeros(n);
    let mut lambda = 1.0_f64;
    let mut refresh = true;
    // Whether `jacobian` is M − I of the base itself (no Broyden update since): a step
    // from it that does not reduce the closure is shortened, never blamed on the matrix.
    let mut fresh = false;
    // Set at the first trial that does not reduce the closure (the map is far from
    // linear along the path, as near the rig's lock-up with the spool clamped): from then
    // on every period integrates its sensitivities, so each accepted iterate has its own
    // M (Newton's method proper; Broyden's updates were measured to stall there).
    let mut careful = false;
    let mut trial = x0.to_vec();
    // The closure of the iterate whose monodromy matrix is `monodromy`: M moves with the
    // iterate by about as much as the iterate is off the orbit.
    let mut monodromy_closure = f64::INFINITY;
    // The largest relative secant mismatch of the Broyden steps since (FLOQUET_SECANT).
    let mut secant_mismatch = 0.0_f64;
    for k in 0..shooting.max_iterations {
        periods += 1;
        let sensitivities = refresh || careful;
        let (pp, end, m_now, closure) =
            match period_from(&trial, k, sensitivities, &mut on_sample, &mut evaluations) {
                Ok(r) => r,
                Err(e) if base_closure.is_finite() => {
                    // An iterate the model cannot integrate (e.g. beyond a stop): shorten
                    // the step as for a closure that does not fall.
                    lambda *= 0.5;
                    if lambda < MIN_STEP_FRACTION {
                        return give_up(
                            &base,
                            format!("no iterate along the Newton step could be integrated ({e})"),
                            periods,
                            evaluations,
                        );
                    }
                    trial = (DVector::from_column_slice(&base) + &step * lambda)
                        .iter()
                        .copied()
                        .collect();
                    continue;
                }
                Err(e) => return give_up(&base, format!("{e}"), periods, evaluations),
            };
        if let Some(mm) = &m_now {
            monodromy = Some(mm.clone());
            monodromy_closure = closure;
            secant_mismatch = 0.0;
        }
        if !closure.is_finite() {
            return give_up(
                &base,
                "the period's closure is not finite".into(),
                periods,
                evaluations,
            );
        }
        if closure <= shooting.closure_tolerance {
            if monodromy_closure > FLOQUET_CLOSURE && secant_mismatch > FLOQUET_SECANT {
                // The multipliers at hand belong to an iterate too far from the orbit:
                // one more period, with its sensitivities, on the orbit itself.
                periods += 1;
                match period_from(&trial, k + 1, true, &mut on_sample, &mut evaluations) {
                    Ok((_, _, Some(mm), _)) => monodromy = Some(mm),
                    Ok(_) => {}
                    Err(e) => return give_up(&trial, format!("{e}"), periods, evaluations),
                }
            }
            let Some(mm) = &monodromy else {
                return give_up(&trial, "no monodromy matrix".into(), periods, evaluations);
            };
            let Some(multipliers) = crate::linalg::balanced_eigenvalues(mm) else {
                return give_up(
                    &trial,
                    "the monodromy matrix's eigenvalues could not be computed".into(),
                    periods,
                    evaluations,
                );
            };
            let largest = multipliers.iter().map(|z| z.norm()).fold(0.0, f64::max);
            if !(largest < shooting.max_floquet_modulus) {
                return give_up(
                    &trial,
                    format!(
                        "the orbit found has a Floquet multiplier of modulus {largest:.6} (not inside the unit circle): it does not attract"
                    ),
                    periods,
                    evaluations,
                );
            }
            return Ok(Shooting::Converged(PeriodicResponse {
                frequency_hz,
                periods,
                peak_to_peak: pp,
                last_change_db: 0.0,
                final_state: end,
                time_s: period,
                shooting: Some(ShootingReport {
                    iterations: k + 1,
                    closure,
                    largest_floquet_modulus: largest,
                    function_evaluations: evaluations,
                    floquet_multipliers: multipliers,
                }),
            }));
        }
        let residual = DVector::from_iterator(n, end.iter().zip(&trial).map(|(e, x)| e - x));
        if closure < base_closure {
            let dx = DVector::from_iterator(n, trial.iter().zip(&base).map(|(t, b)| t - b));
            match (m_now, jacobian.as_mut()) {
                (Some(mm), _) => {
                    jacobian = Some(mm - DMatrix::<f64>::identity(n, n));
                    fresh = true;
                    refresh = false;
                }
                (None, Some(b)) => {
                    // Broyden's update (Broyden 1965, Math. Comp. 19): B Δx = Δg after it.
                    let dg = &residual - &base_residual;
                    let denominator = dx.dot(&dx);
                    if denominator > 0.0 {
                        let predicted = &*b * &dx;
                        let miss = &dg - &predicted;
                        let size = predicted.norm();
                        secant_mismatch = secant_mismatch.max(if size > 0.0 {
                            miss.norm() / size
                        } else {
                            f64::INFINITY
                        });
                        let correction = miss / denominator;
                        *b += correction * dx.transpose();
                    }
                    // Slow progress, or a step that had to be shortened (the map is far
                    // from linear here): integrate the sensitivities again at the next
                    // iterate.
                    fresh = false;
                    refresh = closure > 0.25 * base_closure || lambda < 1.0;
                }
                (None, None) => refresh = true,
            }
            base.clone_from(&trial);
            base_closure = closure;
            base_residual = residual;
            lambda = 1.0;
            let Some(b) = &jacobian else {
                return give_up(
                    &base,
                    "no Jacobian of the period map".into(),
                    periods,
                    evaluations,
                );
            };
            let Some(d) = b
                .clone()
                .lu()
                .solve(&(-&base_residual))
                .filter(|d| d.iter().all(|v| v.is_finite()))
            else {
                return give_up(
                    &base,
                    "the monodromy matrix has a multiplier at 1 (M − I is singular)".into(),
                    periods,
                    evaluations,
                );
            };
            step = d;
        } else if !fresh {
            // The Broyden matrix misled: back to the base, with its sensitivities.
            careful = true;
            refresh = true;
            trial.clone_from(&base);
            base_closure = f64::INFINITY;
            continue;
        } else {
            careful = true;
            lambda *= 0.5;
            // (While careful, the trials along the step integrate their sensitivities too:
            // an accepted trial then has its own M.)
            refresh = false;
            if lambda < MIN_STEP_FRACTION {
                return give_up(
                    &base,
                    format!(
                        "the closure stopped falling at {base_closure:e} (the period map is not smooth enough here)"
                    ),
                    periods,
                    evaluations,
                );
            }
        }
        trial = (DVector::from_column_slice(&base) + &step * lambda)
            .iter()
            .copied()
            .collect();
    }
    give_up(
        &base,
        format!(
            "{} Newton iterations left the closure at {base_closure:e}",
            shooting.max_iterations
        ),
        periods,
        evaluations,
    )
}
