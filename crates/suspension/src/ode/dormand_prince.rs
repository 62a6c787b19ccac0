//! The explicit Runge–Kutta pair of Dormand & Prince of orders 5(4) ("DOPRI5") with its
//! continuous extension of order 4, after E. Hairer, S. P. Nørsett, G. Wanner, *Solving
//! Ordinary Differential Equations I*, 2nd ed., Springer 1993: the method in section
//! II.5 (Table 5.2), the error estimate, error norm, step-size control and starting step
//! in section II.4, the dense output in section II.6, and the constants of the authors'
//! code DOPRI5. The PI step-size controller is that of K. Gustafsson, "Control theoretic
//! techniques for stepsize selection in explicit Runge–Kutta methods", ACM TOMS 17
//! (1991) 533–554, as used in DOPRI5.
//!
//! # One step
//!
//! Seven stages k1..k7; the fifth-order solution is the last stage's argument, so k7 =
//! f(t + h, x_new) is the next step's k1 ("first same as last", FSAL: six evaluations per
//! step):
//!
//! ```text
//!     k_i   = f(t + c_i h, x + h Σ_{j<i} a_ij k_j),        i = 1..7
//!     x_new = x + h Σ b_i k_i                               (order 5, b = a_7j)
//!     e     = h Σ (b_i − b̂_i) k_i                           (embedded order-4 difference)
//! ```
//!
//! # Error norm (Hairer II.4)
//!
//! ```text
//!     sc_i = atol_i + rtol · max(|x_i|, |x_new,i|)
//!     err  = sqrt( (1/n) Σ (e_i / sc_i)² )
//! ```
//!
//! A step is accepted when err ≤ 1.
//!
//! # Step-size control (PI, Gustafsson 1991; constants of DOPRI5)
//!
//! ```text
//!     h_new = h · min(10, max(0.2, 0.9 · err_n^(−α) · err_{n−1}^β)),   β = 0.04, α = 0.2 − 0.75 β
//! ```
//!
//! with err_{n−1} the previous accepted step's error, floored at 1e−4. After a rejection
//! the step shrinks by `max(0.2, 0.9 · err^(−α))`, and the next accepted step may not grow.
//! A step that would end within 1 % of a stop time is stretched to end on it exactly.
//!
//! # Starting step (Hairer II.4, "Starting step size")
//!
//! With sc_i = atol_i + rtol |x0_i|, d0 = ‖x0‖, d1 = ‖f(t0, x0)‖ (the norm above):
//! h0 = 0.01 d0/d1 (or 1e−6 s if d0 or d1 < 1e−5); one explicit Euler step gives
//! d2 = ‖f(t0 + h0, x0 + h0 f0) − f0‖/h0; h1 = (0.01/max(d1, d2))^(1/5) (or
//! max(1e−6 s, 1e−3 h0) if max(d1, d2) ≤ 1e−15); the first step is min(100 h0, h1).
//!
//! # Dense output (Hairer II.6, the continuous extension of DOPRI5)
//!
//! On the last accepted step [t, t + h], with θ = (s − t)/h and θ' = 1 − θ,
//!
//! ```text
//!     x(s) ≈ r1 + θ (r2 + θ' (r3 + θ (r4 + θ' r5)))
//!     r1 = x,  r2 = x_new − x,  r3 = h k1 − r2,  r4 = r2 − h k7 − r3,  r5 = h Σ d_i k_i
//! ```
//!
//! a polynomial of degree 4 of fourth order, continuous across steps, so output at any
//! time costs no extra evaluation of f and needs no shortened step.

use super::{
    check_initial, check_stop, check_system, drive_dense_outputs, first_non_finite, DenseStepping,
    IntegrationStatistics, OdeError, OdeSystem, Solution, Stepper,
};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;

/// b_i − b̂_i (fifth-order weights minus the embedded fourth-order ones).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Coefficients of the continuous extension (DOPRI5, Hairer II.6).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Safety factor of the step-size controller.
const SAFETY: f64 = 0.9;
/// β of the PI controller (DOPRI5).
const BETA: f64 = 0.04;
/// α = 1/5 − 0.75 β, the exponent on the current error.
const ALPHA: f64 = 0.2 - 0.75 * BETA;
/// A step may shrink to no less than this fraction of the last one.
const MIN_FACTOR: f64 = 0.2;
/// A step may grow to no more than this multiple of the last one.
const MAX_FACTOR: f64 = 10.0;
/// Floor of the previous error in the PI formula.
const ERROR_FLOOR: f64 = 1e-4;
/// A step that ends within this factor of a stop time is stretched to it.
const STRETCH: f64 = 1.01;

/// Options of the adaptive Dormand–Prince integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveOptions {
    /// rtol, relative error tolerance per step (dimensionless, 0 ≤ rtol < 1).
    pub relative_tolerance: f64,
    /// atol, absolute error tolerance per step (units of the state, > 0; the same for
    /// every component unless [`DormandPrince::set_absolute_tolerances`] is used).
    pub absolute_tolerance: f64,
    /// Largest step (s, > 0; `f64::INFINITY` for no limit).
    pub max_step_s: f64,
    /// Smallest step (s, ≥ 0, ≤ `max_step_s`); a smaller step needed to meet the
    /// tolerance is an error. The integrator also never goes below 16 ε |t|.
    pub min_step_s: f64,
    /// First step (s, finite and > 0); `None` selects it automatically (Hairer II.4).
    pub initial_step_s: Option<f64>,
    /// Most steps (accepted and rejected) in one call of
    /// [`integrate_to`](Stepper::integrate_to), [`DormandPrince::step`],
    /// [`integrate_adaptive`] or [`integrate_adaptive_at`] (≥ 1).
    pub max_steps: usize,
}

impl Default for AdaptiveOptions {
    /// rtol = 1e−6, atol = 1e−9, no step limits, automatic first step, 100 000 steps.
    fn default() -> Self {
        Self {
            relative_tolerance: 1e-6,
            absolute_tolerance: 1e-9,
            max_step_s: f64::INFINITY,
            min_step_s: 0.0,
            initial_step_s: None,
            max_steps: 100_000,
        }
    }
}

impl AdaptiveOptions {
    /// Check every option; the error names the field.
    pub fn validate(&self) -> Result<(), OdeError> {
        let bad = |name, value, unit, accepted| {
            Err(OdeError::InvalidOption {
                name,
                value,
                unit,
                accepted,
            })
        };
        let rtol = self.relative_tolerance;
        if !(rtol.is_finite() && (0.0..1.0).contains(&rtol)) {
            return bad("relative_tolerance", rtol, "", "a number with 0 ≤ rtol < 1");
        }
        let atol = self.absolute_tolerance;
        if !(atol.is_finite() && atol > 0.0) {
            return bad("absolute_tolerance", atol, "", "a finite number > 0");
        }
        if !(self.max_step_s > 0.0) {
            return bad(
                "max_step_s",
                self.max_step_s,
                "s",
                "a step > 0 (infinity for no limit)",
            );
        }
        if !(self.min_step_s.is_finite()
            && self.min_step_s >= 0.0
            && self.min_step_s <= self.max_step_s)
        {
            return bad(
                "min_step_s",
                self.min_step_s,
                "s",
                "a finite step ≥ 0 and ≤ max_step_s",
            );
        }
        if let Some(h) = self.initial_step_s {
            if !(h.is_finite() && h > 0.0) {
                return bad("initial_step_s", h, "s", "a finite step > 0");
            }
        }
        if self.max_steps == 0 {
            return bad("max_steps", 0.0, "", "a count ≥ 1");
        }
        Ok(())
    }
}

/// The stateful Dormand–Prince 5(4) stepper (module documentation). All work vectors are
/// allocated once, in [`new`](DormandPrince::new).
#[derive(Debug, Clone)]
pub struct DormandPrince {
    options: AdaptiveOptions,
    absolute_tolerance: Vec<f64>,
    t_s: f64,
    x: Vec<f64>,
    /// Stages k1..k7; k[0] holds f(t, x) when `fsal_valid`.
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    x_new: Vec<f64>,
    /// r1..r5 of the continuous extension on [dense_start_s, t_s].
    dense: [Vec<f64>; 5],
    dense_start_s: f64,
    has_dense: bool,
    fsal_valid: bool,
    /// Proposed next step (s); 0 before the first step is chosen.
    step_s: f64,
    previous_error: f64,
    last_rejected: bool,
    statistics: IntegrationStatistics,
    initialized: bool,
}

impl DormandPrince {
    /// A stepper for a system of `dimension` components; the options are validated here.
    pub fn new(dimension: usize, options: AdaptiveOptions) -> Result<Self, OdeError> {
        options.validate()?;
        let zeros = || vec![0.0; dimension];
        Ok(Self {
            options,
            absolute_tolerance: vec![options.absolute_tolerance; dimension],
            t_s: 0.0,
            x: zeros(),
            k: std::array::from_fn(|_| zeros()),
            stage: zeros(),
            x_new: zeros(),
            dense: std::array::from_fn(|_| zeros()),
            dense_start_s: 0.0,
            has_dense: false,
            fsal_valid: false,
            step_s: 0.0,
            previous_error: ERROR_FLOOR,
            last_rejected: false,
            statistics: IntegrationStatistics::default(),
            initialized: false,
        })
    }

    /// The options.
    pub fn options(&self) -> &AdaptiveOptions {
        &self.options
    }

    /// Replace the scalar absolute tolerance by one per component (units of each
    /// component, finite and > 0), for states whose components have very different
    /// scales (pressures in Pa beside displacements in m).
    pub fn set_absolute_tolerances(&mut self, absolute_tolerance: &[f64]) -> Result<(), OdeError> {
        if absolute_tolerance.len() != self.x.len() {
            return Err(OdeError::DimensionMismatch {
                what: "absolute tolerance vector",
                expected: self.x.len(),
                found: absolute_tolerance.len(),
            });
        }
        if let Some(&value) = absolute_tolerance
            .iter()
            .find(|v| !(v.is_finite() && **v > 0.0))
        {
            return Err(OdeError::InvalidOption {
                name: "absolute_tolerance",
                value,
                unit: "",
                accepted: "a finite number > 0 for every component",
            });
        }
        self.absolute_tolerance.copy_from_slice(absolute_tolerance);
        Ok(())
    }

    /// The step (s) the controller proposes next; `None` before the first step.
    pub fn proposed_step_s(&self) -> Option<f64> {
        (self.step_s > 0.0).then_some(self.step_s)
    }

    /// The interval [start, end] (s) of the last accepted step, on which
    /// [`dense_output`](DormandPrince::dense_output) is valid.
    pub fn last_step_interval_s(&self) -> Option<(f64, f64)> {
        self.has_dense.then_some((self.dense_start_s, self.t_s))
    }

    /// Write the continuous extension's x(`t_s`) into `out`, for `t_s` (s) in the last
    /// accepted step (module documentation; at the step's end this is the state itself).
    /// Before any step only the current time is accepted.
    pub fn dense_output(&self, t_s: f64, out: &mut [f64]) -> Result<(), OdeError> {
        if out.len() != self.x.len() {
            return Err(OdeError::DimensionMismatch {
                what: "dense output vector",
                expected: self.x.len(),
                found: out.len(),
            });
        }
        let start = if self.has_dense {
            self.dense_start_s
        } else {
            self.t_s
        };
        if !(self.initialized && t_s >= start && t_s <= self.t_s) {
            return Err(OdeError::OutsideDenseInterval {
                time_s: t_s,
                start_s: start,
                end_s: self.t_s,
            });
        }
        if t_s == self.t_s {
            out.copy_from_slice(&self.x);
            return Ok(());
        }
        let theta = (t_s - start) / (self.t_s - start);
        let theta1 = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.dense;
        for i in 0..out.len() {
            out[i] = r1[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])));
        }
        Ok(())
    }

    /// Take one accepted step towards `t_stop_s` (s), not beyond it (landing on it when
    /// within reach), with as many rejected attempts as needed (at most `max_steps`).
    pub fn step<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t_stop_s: f64,
    ) -> Result<(), OdeError> {
        if !self.begin(system, t_stop_s)? {
            return Ok(());
        }
        let mut left = self.options.max_steps;
        self.advance(system, t_stop_s, &mut left)
    }

    /// Checks common to every advancing call, the FSAL derivative and the first step.
    /// Returns false when there is nothing to do (`t_stop_s` is the current time).
    fn begin<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t_stop_s: f64,
    ) -> Result<bool, OdeError> {
        if !self.initialized {
            return Err(OdeError::NotInitialized);
        }
        check_system(system, self.x.len())?;
        check_stop(self.t_s, t_stop_s)?;
        if t_stop_s == self.t_s {
            return Ok(false);
        }
        if !self.fsal_valid {
            system.derivative(self.t_s, &self.x, &mut self.k[0]);
            self.statistics.function_evaluations += 1;
            if let Some((index, value)) = first_non_finite(&self.k[0]) {
                return Err(OdeError::NonFiniteDerivative {
                    time_s: self.t_s,
                    index,
                    value,
                });
            }
            self.fsal_valid = true;
        }
        if self.step_s == 0.0 {
            self.step_s = match self.options.initial_step_s {
                Some(h) => h,
                None => self.starting_step(system, t_stop_s - self.t_s),
            }
            .min(self.options.max_step_s);
        }
        Ok(true)
    }

    /// RMS of v_i / sc_i with sc_i = atol_i + rtol |x_i|.
    fn start_norm(&self, v: &[f64]) -> f64 {
        rms(v
            .iter()
            .zip(&self.x)
            .zip(&self.absolute_tolerance)
            .map(|((v, x), atol)| v / (atol + self.options.relative_tolerance * x.abs())))
    }

    /// The automatic first step of Hairer II.4 (module documentation), never probing f
    /// beyond `span_s` from the current time. One evaluation of f.
    fn starting_step<S: OdeSystem + ?Sized>(&mut self, system: &mut S, span_s: f64) -> f64 {
        let d0 = self.start_norm(&self.x);
        let d1 = self.start_norm(&self.k[0]);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(self.options.max_step_s)
        .min(span_s);
        for i in 0..self.x.len() {
            self.stage[i] = self.x[i] + h0 * self.k[0][i];
        }
        system.derivative(self.t_s + h0, &self.stage, &mut self.k[1]);
        self.statistics.function_evaluations += 1;
        for i in 0..self.x.len() {
            self.x_new[i] = self.k[1][i] - self.k[0][i];
        }
        let d2 = self.start_norm(&self.x_new) / h0;
        if !d2.is_finite() {
            return h0;
        }
        let d12 = d1.max(d2);
        let h1 = if d12 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d12).powf(0.2)
        };
        (100.0 * h0).min(h1)
    }

    /// One attempt of length `h` from the current state, ending at `t_new`; fills
    /// `x_new` and k2..k7 and returns the error norm (∞ if anything is not finite).
    fn attempt<S: OdeSystem + ?Sized>(&mut self, system: &mut S, h: f64, t_new: f64) -> f64 {
        let t = self.t_s;
        let n = self.x.len();
        let x = &self.x;
        let stage = &mut self.stage;
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        for i in 0..n {
            stage[i] = x[i] + h * (A21 * k1[i]);
        }
        system.derivative(t + C2 * h, stage, k2);
        for i in 0..n {
            stage[i] = x[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        system.derivative(t + C3 * h, stage, k3);
        for i in 0..n {
            stage[i] = x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        system.derivative(t + C4 * h, stage, k4);
        for i in 0..n {
            stage[i] = x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        system.derivative(t + C5 * h, stage, k5);
        for i in 0..n {
            stage[i] =
                x[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        system.derivative(t_new, stage, k6);
        let x_new = &mut self.x_new;
        for i in 0..n {
            x_new[i] =
                x[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        system.derivative(t_new, x_new, k7);
        self.statistics.function_evaluations += 6;
        if first_non_finite(x_new).is_some() || first_non_finite(k7).is_some() {
            return f64::INFINITY;
        }
        let rtol = self.options.relative_tolerance;
        let atol = &self.absolute_tolerance;
        let err = rms((0..n).map(|i| {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            e / (atol[i] + rtol * x[i].abs().max(x_new[i].abs()))
        }));
        if err.is_finite() {
            err
        } else {
            f64::INFINITY
        }
    }

    /// One accepted step towards `t_stop_s`, spending attempts from `left`.
    fn advance<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t_stop_s: f64,
        left: &mut usize,
    ) -> Result<(), OdeError> {
        loop {
            if *left == 0 {
                return Err(OdeError::MaxStepsExceeded {
                    time_s: self.t_s,
                    target_s: t_stop_s,
                    max_steps: self.options.max_steps,
                });
            }
            *left -= 1;
            let remaining = t_stop_s - self.t_s;
            let proposal = self.step_s.min(self.options.max_step_s);
            let lands = remaining <= STRETCH * proposal && remaining <= self.options.max_step_s;
            let (h, t_new) = if lands {
                (remaining, t_stop_s)
            } else {
                (proposal, self.t_s + proposal)
            };
            let err = self.attempt(system, h, t_new);
            if err <= 1.0 {
                let factor = (err.powf(ALPHA) / self.previous_error.powf(BETA) / SAFETY)
                    .clamp(1.0 / MAX_FACTOR, 1.0 / MIN_FACTOR);
                let mut next = h / factor;
                if self.last_rejected {
                    next = next.min(h);
                }
                if lands && h < proposal {
                    // The step was shortened to hit the stop: keep the untested proposal.
                    next = next.max(proposal);
                }
                self.accept(h, t_new);
                self.previous_error = err.max(ERROR_FLOOR);
                self.last_rejected = false;
                self.step_s = next;
                if !lands {
                    self.check_min_step(next)?;
                }
                return Ok(());
            }
            let shrink = if err.is_finite() {
                (err.powf(ALPHA) / SAFETY).min(1.0 / MIN_FACTOR)
            } else {
                1.0 / MIN_FACTOR
            };
            self.statistics.rejected_steps += 1;
            self.last_rejected = true;
            self.step_s = h / shrink;
            self.check_min_step(self.step_s)?;
        }
    }

    /// Error if a proposed step is below the minimum at the current time.
    fn check_min_step(&self, h: f64) -> Result<(), OdeError> {
        let min_step_s = self
            .options
            .min_step_s
            .max(16.0 * f64::EPSILON * self.t_s.abs());
        if h > 0.0 && h >= min_step_s {
            Ok(())
        } else {
            Err(OdeError::StepSizeTooSmall {
                time_s: self.t_s,
                step_s: h,
                min_step_s,
            })
        }
    }

    /// Accept the attempt of length `h` ending at `t_new`: dense-output coefficients,
    /// new state, FSAL.
    fn accept(&mut self, h: f64, t_new: f64) {
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let [r1, r2, r3, r4, r5] = &mut self.dense;
        for i in 0..self.x.len() {
            let difference = self.x_new[i] - self.x[i];
            let b = h * k1[i] - difference;
            r1[i] = self.x[i];
            r2[i] = difference;
            r3[i] = b;
            r4[i] = difference - h * k7[i] - b;
            r5[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        self.dense_start_s = self.t_s;
        self.has_dense = true;
        self.t_s = t_new;
        std::mem::swap(&mut self.x, &mut self.x_new);
        self.k.swap(0, 6);
        self.statistics.accepted_steps += 1;
    }
}

/// Root mean square of the values (0 for none).
fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(s, c), v| (s + v * v, c + 1));
    if count == 0 {
        0.0
    } else {
        (sum / count as f64).sqrt()
    }
}

impl Stepper for DormandPrince {
    fn dimension(&self) -> usize {
        self.x.len()
    }

    fn reset(&mut self, t0_s: f64, x0: &[f64]) -> Result<(), OdeError> {
        check_initial(t0_s, x0, self.x.len())?;
        self.t_s = t0_s;
        self.x.copy_from_slice(x0);
        self.has_dense = false;
        self.fsal_valid = false;
        self.step_s = 0.0;
        self.previous_error = ERROR_FLOOR;
        self.last_rejected = false;
        self.statistics = IntegrationStatistics::default();
        self.initialized = true;
        Ok(())
    }

    /// Steps (at most `max_steps` attempts in this call) until `t_stop_s`, which the last
    /// step hits exactly; no stage is evaluated beyond it. The step-size proposal is kept
    /// for the next call.
    fn integrate_to<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t_stop_s: f64,
    ) -> Result<(), OdeError> {
        if !self.begin(system, t_stop_s)? {
            return Ok(());
        }
        let mut left = self.options.max_steps;
        while self.t_s < t_stop_s {
            self.advance(system, t_stop_s, &mut left)?;
        }
        Ok(())
    }

    /// The next step re-evaluates k1 = f(t, x) and the PI controller forgets the previous
    /// error; the step-size proposal and the last step's dense output are kept.
    fn restart(&mut self) {
        self.fsal_valid = false;
        self.previous_error = ERROR_FLOOR;
        self.last_rejected = false;
    }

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
/// adaptive Dormand–Prince 5(4) method; returns the state at `t_end_s` (hit exactly).
pub fn integrate_adaptive<S: OdeSystem + ?Sized>(
    system: &mut S,
    t0_s: f64,
    x0: &[f64],
    t_end_s: f64,
    options: &AdaptiveOptions,
) -> Result<Solution, OdeError> {
    let mut stepper = DormandPrince::new(system.dimension(), *options)?;
    stepper.reset(t0_s, x0)?;
    stepper.integrate_to(system, t_end_s)?;
    Ok(Solution::of(&stepper))
}

/// Integrate with the adaptive Dormand–Prince method and report x at each of
/// `output_times_s` (s; finite, non-decreasing, none before `t0_s`) through
/// `on_output(t, x)`, from the dense output: the steps are chosen by the error control
/// alone, not shortened to hit output times (only the last output time ends a step).
/// An output time equal to `t0_s` reports `x0`. `max_steps` bounds the whole call.
/// Use [`DormandPrince`] with [`Stepper::integrate_to`] instead where f changes at known
/// times.
pub fn integrate_adaptive_at<S, F>(
    system: &mut S,
    t0_s: f64,
    x0: &[f64],
    output_times_s: &[f64],
    options: &AdaptiveOptions,
    mut on_output: F,
) -> Result<Solution, OdeError>
where
    S: OdeSystem + ?Sized,
    F: FnMut(f64, &[f64]),
{
    let mut stepper = DormandPrince::new(system.dimension(), *options)?;
    stepper.reset(t0_s, x0)?;
    drive_dense_outputs(
        &mut stepper,
        system,
        t0_s,
        x0,
        output_times_s,
        options.max_steps,
        &mut on_output,
    )
}

impl<S: OdeSystem + ?Sized> DenseStepping<S> for DormandPrince {
    fn begin(&mut self, model: &mut S, t_stop_s: f64) -> Result<bool, OdeError> {
        DormandPrince::begin(self, model, t_stop_s)
    }
    fn advance(&mut self, model: &mut S, t_stop_s: f64, left: &mut usize) -> Result<(), OdeError> {
        DormandPrince::advance(self, model, t_stop_s, left)
    }
    fn dense_at(&self, t_s: f64, out: &mut [f64]) -> Result<(), OdeError> {
        self.dense_output(t_s, out)
    }
}
