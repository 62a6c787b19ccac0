//! The classical fourth-order Runge–Kutta method with a fixed step (Kutta 1901; Hairer,
//! Nørsett & Wanner, *Solving ODEs I*, 2nd ed. 1993, section II.1, the "classical
//! Runge–Kutta method" of Table 1.2):
//!
//! ```text
//!     k1 = f(t, x)
//!     k2 = f(t + h/2, x + (h/2) k1)
//!     k3 = f(t + h/2, x + (h/2) k2)
//!     k4 = f(t + h,   x + h k3)
//!     x(t + h) ≈ x + (h/6) (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! The global error is O(h⁴) for a smooth f. An interval [t_a, t_b] is covered by
//! N equal steps h = (t_b − t_a)/N with N the smallest whole number such that h is not
//! larger than the requested step (a ratio within 1e−9 of a whole number counts as that
//! number, so that an interval of m steps of Δt/m is not split into m + 1 by rounding).
//! Every stop time is therefore hit exactly, and no step crosses it.

use super::{
    check_initial, check_output_times, check_stop, check_system, first_non_finite,
    IntegrationStatistics, OdeError, OdeSystem, Solution, Stepper,
};

/// The most steps one fixed-step call may take (about an hour of CPU for a small
/// system): a larger count means a step that is far too small for the interval.
pub const MAX_FIXED_STEPS: usize = 1_000_000_000;

/// Scratch vectors of one RK4 step (stages and the new state), so that [`rk4_step`]
/// allocates nothing.
#[derive(Debug, Clone)]
pub struct Rk4Workspace {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    stage: Vec<f64>,
    next: Vec<f64>,
}

impl Rk4Workspace {
    /// Workspace for a system of `dimension` components.
    pub fn new(dimension: usize) -> Self {
        Self {
            k1: vec![0.0; dimension],
            k2: vec![0.0; dimension],
            k3: vec![0.0; dimension],
            k4: vec![0.0; dimension],
            stage: vec![0.0; dimension],
            next: vec![0.0; dimension],
        }
    }

    /// The dimension this workspace was built for.
    pub fn dimension(&self) -> usize {
        self.k1.len()
    }
}

/// One classical RK4 step of length `step_s` (s, finite and > 0) from time `t_s` (s):
/// replaces `x` by the approximation of x(t + h) (see the module documentation for the
/// formula). Four evaluations of f.
///
/// On error `x` is left unchanged: [`OdeError::NonFiniteDerivative`] if f(t, x) itself is
/// not finite, [`OdeError::NonFiniteState`] if the new state is not (the step diverges or
/// f is not finite inside it), [`OdeError::DimensionMismatch`] if `x`, the workspace and
/// the system disagree, [`OdeError::InvalidOption`] for a bad step or time.
pub fn rk4_step<S: OdeSystem + ?Sized>(
    system: &mut S,
    t_s: f64,
    x: &mut [f64],
    step_s: f64,
    work: &mut Rk4Workspace,
) -> Result<(), OdeError> {
    check_system(system, work.dimension())?;
    if x.len() != work.dimension() {
        return Err(OdeError::DimensionMismatch {
            what: "state",
            expected: work.dimension(),
            found: x.len(),
        });
    }
    if !(step_s.is_finite() && step_s > 0.0) {
        return Err(OdeError::InvalidOption {
            name: "step_s",
            value: step_s,
            unit: "s",
            accepted: "a finite step > 0",
        });
    }
    if !t_s.is_finite() {
        return Err(OdeError::InvalidTimeSpan {
            start_s: t_s,
            end_s: t_s + step_s,
        });
    }
    step_unchecked(system, t_s, x, step_s, t_s + step_s, work)
}

/// The RK4 step with the checks done by the caller; `t_end_s` is the time used for the
/// last stage (t + h, passed in so that a step ending on a stop time evaluates f exactly
/// there).
fn step_unchecked<S: OdeSystem + ?Sized>(
    system: &mut S,
    t_s: f64,
    x: &mut [f64],
    h: f64,
    t_end_s: f64,
    w: &mut Rk4Workspace,
) -> Result<(), OdeError> {
    let t_mid = t_s + 0.5 * h;
    system.derivative(t_s, x, &mut w.k1);
    if let Some((index, value)) = first_non_finite(&w.k1) {
        return Err(OdeError::NonFiniteDerivative {
            time_s: t_s,
            index,
            value,
        });
    }
    axpy(&mut w.stage, x, 0.5 * h, &w.k1);
    system.derivative(t_mid, &w.stage, &mut w.k2);
    axpy(&mut w.stage, x, 0.5 * h, &w.k2);
    system.derivative(t_mid, &w.stage, &mut w.k3);
    axpy(&mut w.stage, x, h, &w.k3);
    system.derivative(t_end_s, &w.stage, &mut w.k4);
    for (i, next) in w.next.iter_mut().enumerate() {
        *next = x[i] + (h / 6.0) * (w.k1[i] + 2.0 * (w.k2[i] + w.k3[i]) + w.k4[i]);
    }
    if first_non_finite(&w.next).is_some() {
        return Err(OdeError::NonFiniteState {
            time_s: t_s,
            step_s: h,
        });
    }
    x.copy_from_slice(&w.next);
    Ok(())
}

/// out = x + a k, component-wise.
fn axpy(out: &mut [f64], x: &[f64], a: f64, k: &[f64]) {
    for ((o, x), k) in out.iter_mut().zip(x).zip(k) {
        *o = x + a * k;
    }
}

/// Number of equal steps of at most `max_step_s` that cover `span_s` (> 0).
fn step_count(span_s: f64, max_step_s: f64) -> Result<usize, OdeError> {
    let ratio = span_s / max_step_s;
    let too_many = OdeError::TooManySteps {
        span_s,
        step_s: max_step_s,
        limit: MAX_FIXED_STEPS,
    };
    if !(ratio <= MAX_FIXED_STEPS as f64) {
        return Err(too_many);
    }
    let nearest = ratio.round();
    let count = if (ratio - nearest).abs() <= 1e-9 * nearest.max(1.0) {
        nearest
    } else {
        ratio.ceil()
    };
    // `count` is a whole number in [0, MAX_FIXED_STEPS], so the conversion is exact.
    Ok((count as usize).max(1))
}

/// A fixed-step RK4 [`Stepper`]: each [`integrate_to`](Stepper::integrate_to) covers its
/// interval with equal steps of at most `max_step_s` (module documentation), ending
/// exactly at the stop time. [`restart`](Stepper::restart) does nothing (RK4 carries no
/// information from one step to the next).
#[derive(Debug, Clone)]
pub struct FixedStepRk4 {
    max_step_s: f64,
    t_s: f64,
    x: Vec<f64>,
    work: Rk4Workspace,
    statistics: IntegrationStatistics,
    initialized: bool,
}

impl FixedStepRk4 {
    /// A stepper for `dimension` components with steps of at most `max_step_s` (s, finite
    /// and > 0).
    pub fn new(dimension: usize, max_step_s: f64) -> Result<Self, OdeError> {
        if !(max_step_s.is_finite() && max_step_s > 0.0) {
            return Err(OdeError::InvalidOption {
                name: "step_s",
                value: max_step_s,
                unit: "s",
                accepted: "a finite step > 0",
            });
        }
        Ok(Self {
            max_step_s,
            t_s: 0.0,
            x: vec![0.0; dimension],
            work: Rk4Workspace::new(dimension),
            statistics: IntegrationStatistics::default(),
            initialized: false,
        })
    }

    /// The largest step (s).
    pub fn max_step_s(&self) -> f64 {
        self.max_step_s
    }
}

impl Stepper for FixedStepRk4 {
    fn dimension(&self) -> usize {
        self.x.len()
    }

    fn reset(&mut self, t0_s: f64, x0: &[f64]) -> Result<(), OdeError> {
        check_initial(t0_s, x0, self.x.len())?;
        self.t_s = t0_s;
        self.x.copy_from_slice(x0);
        self.statistics = IntegrationStatistics::default();
        self.initialized = true;
        Ok(())
    }

    fn integrate_to<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t_stop_s: f64,
    ) -> Result<(), OdeError> {
        if !self.initialized {
            return Err(OdeError::NotInitialized);
        }
        check_system(system, self.x.len())?;
        check_stop(self.t_s, t_stop_s)?;
        let t_start = self.t_s;
        let span = t_stop_s - t_start;
        if span == 0.0 {
            return Ok(());
        }
        let count = step_count(span, self.max_step_s)?;
        let h = span / count as f64;
        for i in 0..count {
            let t = if i == 0 {
                t_start
            } else {
                t_start + i as f64 * h
            };
            let t_end = if i + 1 == count {
                t_stop_s
            } else {
                t_start + (i + 1) as f64 * h
            };
            step_unchecked(system, t, &mut self.x, t_end - t, t_end, &mut self.work)?;
            self.statistics.accepted_steps += 1;
            self.statistics.function_evaluations += 4;
            self.t_s = t_end;
        }
        self.t_s = t_stop_s;
        Ok(())
    }

    fn restart(&mut self) {}

    fn time_s(&self) -> f64 {
        self.t_s
    }

    fn state(&self) -> &[f64] {
        &self.x
    }

    fn statistics(&self) -> IntegrationStatistics {
        self.statistics
    }
}

/// Integrate x' = f(t, x), x(t0) = x0 from `t0_s` to `t_end_s` (s, t_end ≥ t0) with the
/// classical RK4 method and equal steps of at most `step_s` (s). Returns the state at
/// `t_end_s` (hit exactly).
pub fn integrate_fixed_step<S: OdeSystem + ?Sized>(
    system: &mut S,
    t0_s: f64,
    x0: &[f64],
    t_end_s: f64,
    step_s: f64,
) -> Result<Solution, OdeError> {
    let mut stepper = FixedStepRk4::new(system.dimension(), step_s)?;
    stepper.reset(t0_s, x0)?;
    stepper.integrate_to(system, t_end_s)?;
    Ok(Solution::of(&stepper))
}

/// Like [`integrate_fixed_step`], reporting the state at each of `output_times_s` (s;
/// finite, non-decreasing, none before `t0_s`) through `on_output(t, x)`. Every output
/// time is a step boundary: each interval between consecutive output times is covered by
/// equal steps of at most `step_s`, so the reported states are RK4 states, not
/// interpolations. The integration ends at the last output time (at `t0_s` if there is
/// none); an output time equal to `t0_s` reports `x0`.
pub fn integrate_fixed_step_at<S, F>(
    system: &mut S,
    t0_s: f64,
    x0: &[f64],
    output_times_s: &[f64],
    step_s: f64,
    mut on_output: F,
) -> Result<Solution, OdeError>
where
    S: OdeSystem + ?Sized,
    F: FnMut(f64, &[f64]),
{
    let mut stepper = FixedStepRk4::new(system.dimension(), step_s)?;
    stepper.reset(t0_s, x0)?;
    check_output_times(t0_s, output_times_s)?;
    for &t_out in output_times_s {
        stepper.integrate_to(system, t_out)?;
        on_output(t_out, stepper.state());
    }
    Ok(Solution::of(&stepper))
}
