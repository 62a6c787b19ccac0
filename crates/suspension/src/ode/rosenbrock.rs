//! A linearly implicit (Rosenbrock) integrator for stiff systems: the stiffly accurate,
//! L-stable method RODAS of order 4 with an embedded method of order 3 and a continuous
//! extension of order 3 ("RODAS4"), after E. Hairer, G. Wanner, *Solving Ordinary
//! Differential Equations II*, 2nd ed., Springer 1996: Rosenbrock methods, their
//! transformed form and order conditions in section IV.7; RODAS, its embedded method and
//! dense output in section VI.4. The coefficients are those of the authors' code RODAS
//! (`rodas.f`, subroutine `ROCOE`, METH = 1), reproduced below to all their printed
//! digits. The order conditions (order 4 for the solution, 3 for the embedded method and
//! for the dense output at every θ) are checked numerically from these coefficients by
//! the unit tests of this module. The predictive step-size controller is that of K.
//! Gustafsson, "Control-theoretic techniques for stepsize selection in implicit
//! Runge–Kutta methods", ACM TOMS 20 (1994) 496–517, as used in RODAS (Hairer & Wanner
//! II, section IV.8).
//!
//! Use it where x' = f(t, x) is stiff: a hydraulic actuator's pressure dynamics at an
//! eigenvalue of −1e5 /s beside mechanics at 20 rad/s limit an explicit method to steps
//! of tens of µs for stability alone, while this method's steps follow the accuracy of the
//! slow motion.
//!
//! # One step (transformed form, one LU per step)
//!
//! With J = ∂f/∂x(t, x), f_t = ∂f/∂t(t, x), γ = 1/4 and the iteration matrix
//! E = I/(hγ) − J, factorised once per attempt (LU with partial pivoting, or the
//! system's own factorisation where it has one:
//! [`OdeJacobian::factor_iteration_matrix`]) and used for all six stages i = 1..6:
//!
//! ```text
//!     E u_i = f(t + α_i h, x + Σ_{j<i} a_ij u_j) + Σ_{j<i} (c_ij / h) u_j + h γ_i f_t
//!     x_new = x + Σ_{j≤4} a_5j u_j + u_5 + u_6          (order 4)
//!     e     = u_6                                        (x_new − the order-3 solution)
//! ```
//!
//! where a_6j = a_5j (j ≤ 4), a_65 = 1, α_5 = α_6 = 1, γ_5 = γ_6 = 0: stages 5 and 6 are
//! evaluated at t + h, and the
//! order-3 solution is the argument of stage 6 (the method is stiffly accurate, so the
//! stiff components are damped completely: R(∞) = 0). Five new evaluations of f per
//! attempt plus f(t, x) once per step (kept across rejected attempts), no FSAL.
//!
//! # Jacobian and time derivative
//!
//! J is evaluated once per step, at its start (t, x), and kept across the rejected
//! attempts of that step (only E is refactorised for the new h); it is never reused for a
//! later step, because RODAS is not a W-method: its order needs the exact Jacobian of the
//! step's starting point. For n ≤ ~20 the Jacobian costs little beside the LU.
//!
//! - [`Rodas4::integrate_to_with_jacobian`], [`integrate_stiff`] and
//!   [`integrate_stiff_at`] take a system implementing [`OdeJacobian`] (an analytic J;
//!   wrap a plain [`OdeSystem`] in [`FiniteDifferenceJacobian`] if it has none).
//! - [`Stepper::integrate_to`] of [`Rodas4`] accepts any [`OdeSystem`] and forms J by
//!   forward differences (n extra evaluations of f per step, counted in the statistics),
//!   so the stepper also works in code written against [`Stepper`].
//!
//! Forward differences use column j's increment δ_j = √ε · max(|x_j|, typical_j) (ε the
//! machine epsilon; typical_j = 1 unless set with [`Rodas4::set_typical_magnitudes`] or
//! [`FiniteDifferenceJacobian::with_typical_magnitudes`]), rounded so that x_j + δ_j is
//! exact. Set the typical magnitudes for states whose scale is far from 1 in SI units.
//!
//! A non-autonomous system needs f_t; without it the method loses order. A system that
//! knows it returns `true` from [`OdeJacobian::time_derivative`] (an autonomous one writes
//! zeros); otherwise (the default, and always for [`Stepper::integrate_to`]) the stepper
//! forms it by a forward difference in t with δ_t = √ε · max(|t|, 1 s), shortened to the
//! step so that f is never evaluated beyond the stop time (one evaluation of f per step).
//!
//! # Error norm and step-size control
//!
//! The error norm is that of [`super::DormandPrince`], with the same
//! [`AdaptiveOptions`]: sc_i = atol_i + rtol · max(|x_i|, |x_new,i|),
//! err = sqrt((1/n) Σ (e_i/sc_i)²); a step is accepted when err ≤ 1. Then (RODAS)
//!
//! ```text
//!     fac   = clamp(err^(1/4) / 0.9, 1/6, 5),                       h_new = h / fac
//!     after an accepted step with an accepted predecessor (h_acc, err_acc):
//!     fac_G = clamp((h_acc / h) (err² / err_acc)^(1/4) / 0.9, 1/6, 5),   fac ← max(fac, fac_G)
//! ```
//!
//! with err_acc floored at 0.01; the step after a rejection may not grow, a step that
//! would end within 1 % of a stop time is stretched to end on it exactly, and an attempt
//! with a non-finite state shrinks the step by 5. An iteration matrix with a zero (or
//! non-finite) pivot halves the step; five such attempts in a row at the same time are
//! reported as [`OdeError::NonFiniteState`] (the stage equations have no finite solution
//! there). The first step is chosen as in [`super::DormandPrince`] (Hairer I, II.4), with
//! the exponent 1/4 of a method of order 4.
//!
//! # Dense output (order 3)
//!
//! On the last accepted step [t, t + h], with θ = (s − t)/h,
//!
//! ```text
//!     x(s) ≈ (1 − θ) x + θ (x_new + (1 − θ) (q1 + θ q2)),   q_k = Σ_{j≤5} d_kj u_j
//! ```
//!
//! continuous across steps and free of further evaluations of f. [`integrate_stiff_at`]
//! reports output times from it. Where f changes at the output times (road samples),
//! stop there with [`Rodas4::integrate_to_with_jacobian`] and [`Stepper::restart`]
//! instead.
//!
//! # Errors
//!
//! As for [`super::DormandPrince`]; besides, a non-finite entry of J (row i) or of f_t
//! (component i) is an [`OdeError::NonFiniteDerivative`] of component i at the step's
//! start time, and a persistently singular iteration matrix an
//! [`OdeError::NonFiniteState`] (above).

use super::{
    check_initial, check_stop, check_system, drive_dense_outputs, first_non_finite,
    AdaptiveOptions, DenseStepping, IntegrationStatistics, OdeError, OdeSystem, Solution, Stepper,
};

/// γ, the diagonal of the method.
const GAMMA: f64 = 0.25;

/// α_i: stage i is evaluated at t + α_i h.
const ALPHA: [f64; 6] = [0.0, 0.386, 0.21, 0.63, 1.0, 1.0];

/// γ_i = Σ_j γ_ij: the weight of h f_t in stage i (`D1`..`D4` of `rodas.f`).
const GAMMA_SUM: [f64; 6] = [0.25, -0.1043, 0.1035, -0.362_000_000_000_002_3e-1, 0.0, 0.0];

/// a_ij of the transformed form (row 6 = row 5 followed by a_65 = 1).
const A: [[f64; 5]; 6] = [
    [0.0; 5],
    [1.544, 0.0, 0.0, 0.0, 0.0],
    [
        0.946_678_528_081_582_6,
        0.255_701_169_898_328_4,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.331_482_518_706_852_1e1,
        0.289_612_401_597_220_1e1,
        0.998_641_913_997_781_7,
        0.0,
        0.0,
    ],
    [
        0.122_122_450_922_664_1e1,
        0.601_913_448_128_862_9e1,
        0.125_370_833_293_208_7e2,
        -0.687_886_036_105_895,
        0.0,
    ],
    [
        0.122_122_450_922_664_1e1,
        0.601_913_448_128_862_9e1,
        0.125_370_833_293_208_7e2,
        -0.687_886_036_105_895,
        1.0,
    ],
];

/// c_ij of the transformed form.
const C: [[f64; 5]; 6] = [
    [0.0; 5],
    [-0.56688e1, 0.0, 0.0, 0.0, 0.0],
    [
        -0.243_009_335_683_387_5e1,
        -0.206_359_915_709_191_5,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.107_352_905_815_137_5,
        -0.959_456_225_102_335_5e1,
        -0.204_702_861_480_961_6e2,
        0.0,
        0.0,
    ],
    [
        0.749_644_331_396_764_7e1,
        -0.102_468_043_146_435_2e2,
        -0.339_999_035_281_990_5e2,
        0.117_089_089_320_616e2,
        0.0,
    ],
    [
        0.808_324_679_592_152_2e1,
        -0.798_113_298_806_489_3e1,
        -0.315_215_943_287_437_1e2,
        0.163_193_054_312_313_6e2,
        -0.605_881_823_883_405_4e1,
    ],
];

/// d_1j, d_2j of the dense output (`D21`..`D25`, `D31`..`D35` of `rodas.f`).
const DENSE: [[f64; 5]; 2] = [
    [
        0.101_262_350_834_458_6e2,
        -0.748_799_587_761_016_7e1,
        -0.348_009_186_155_574_7e2,
        -0.799_277_170_756_882_3e1,
        0.102_513_772_329_566_2e1,
    ],
    [
        -0.676_280_339_280_125_3,
        0.608_771_465_168_001_5e1,
        0.164_308_432_089_247_8e2,
        0.247_672_251_141_838_6e2,
        -0.659_438_912_571_687_2e1,
    ],
];

/// Safety factor of the step-size controller.
const SAFETY: f64 = 0.9;
/// A step may shrink to no less than 1/`SHRINK_LIMIT` of the last one.
const SHRINK_LIMIT: f64 = 5.0;
/// A step may grow to no more than `GROWTH_LIMIT` times the last one.
const GROWTH_LIMIT: f64 = 6.0;
/// Floor of the previous accepted error in Gustafsson's predictor.
const ERROR_FLOOR: f64 = 1e-2;
/// A step that ends within this factor of a stop time is stretched to it.
const STRETCH: f64 = 1.01;
/// Consecutive singular iteration matrices at one time before giving up.
const MAX_SINGULAR: usize = 5;

/// A system whose Jacobian ∂f/∂x is known: what a Rosenbrock method needs besides f.
pub trait OdeJacobian: OdeSystem {
    /// Write J = ∂f/∂x at (t, x) (t in s) into `jacobian_row_major`, n × n row by row:
    /// `jacobian_row_major[i * n + j]` = ∂f_i/∂x_j (units of f_i per unit of x_j). The
    /// integrator passes slices of the right lengths and checks the result for
    /// non-finite entries. Must not allocate in a hot loop.
    fn jacobian(&mut self, t_s: f64, x: &[f64], jacobian_row_major: &mut [f64]);

    /// Write ∂f/∂t at (t, x) into `dfdt` and return `true`; return `false` (the default)
    /// to let the integrator form it by a forward difference in t (one evaluation of f
    /// per step). An autonomous system should write zeros and return `true`.
    fn time_derivative(&mut self, t_s: f64, x: &[f64], dfdt: &mut [f64]) -> bool {
        let _ = (t_s, x, dfdt);
        false
    }

    /// Factorise the iteration matrix E = `diagonal`·I − J by the system's own structure,
    /// with J the `jacobian_row_major` last written by [`jacobian`](Self::jacobian), and
    /// return `true`; [`solve_iteration_matrix`](Self::solve_iteration_matrix) then solves
    /// with these factors until the next call. Return `false` (the default, and whenever
    /// the structure is not there or a pivot fails) to let the integrator factorise E
    /// itself (dense LU with partial pivoting). A system made of a few states coupled to
    /// many small independent blocks saves most of the O(n³) work of a step here.
    fn factor_iteration_matrix(&mut self, diagonal: f64, jacobian_row_major: &[f64]) -> bool {
        let _ = (diagonal, jacobian_row_major);
        false
    }

    /// Solve E y = `rhs` in place (`rhs` becomes y) with the factors of the last
    /// [`factor_iteration_matrix`](Self::factor_iteration_matrix) that returned `true`.
    fn solve_iteration_matrix(&mut self, rhs: &mut [f64]) {
        let _ = rhs;
    }
}

/// Scratch of the forward-difference Jacobian: typical magnitudes and two vectors.
#[derive(Debug, Clone)]
struct DifferenceWork {
    typical: Vec<f64>,
    x: Vec<f64>,
    f: Vec<f64>,
}

impl DifferenceWork {
    fn new(dimension: usize) -> Self {
        Self {
            typical: vec![1.0; dimension],
            x: vec![0.0; dimension],
            f: vec![0.0; dimension],
        }
    }
}

/// Check typical magnitudes: the right length, finite and > 0.
fn check_typical(typical: &[f64], dimension: usize) -> Result<(), OdeError> {
    if typical.len() != dimension {
        return Err(OdeError::DimensionMismatch {
            what: "typical magnitude vector",
            expected: dimension,
            found: typical.len(),
        });
    }
    if let Some(&value) = typical.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(OdeError::InvalidOption {
            name: "typical_magnitude",
            value,
            unit: "",
            accepted: "a finite number > 0 for every component",
        });
    }
    Ok(())
}

/// J by forward differences around (t, x) with f0 = f(t, x) (module documentation);
/// n evaluations of f. All slices have the system's dimension (`jacobian`: n²).
fn forward_difference_jacobian<S: OdeSystem + ?Sized>(
    system: &mut S,
    t_s: f64,
    x: &[f64],
    f0: &[f64],
    work: &mut DifferenceWork,
    jacobian: &mut [f64],
) {
    let n = x.len();
    let root_epsilon = f64::EPSILON.sqrt();
    work.x.copy_from_slice(x);
    for j in 0..n {
        let xj = x[j];
        let shifted = xj + root_epsilon * xj.abs().max(work.typical[j]);
        let delta = shifted - xj;
        work.x[j] = shifted;
        system.derivative(t_s, &work.x, &mut work.f);
        work.x[j] = xj;
        for (i, (f, f0)) in work.f.iter().zip(f0).enumerate() {
            jacobian[i * n + j] = (f - f0) / delta;
        }
    }
}

/// A plain [`OdeSystem`] with its Jacobian formed by forward differences (module
/// documentation), so that it can be given to the functions that need an
/// [`OdeJacobian`]. Each Jacobian costs n + 1 evaluations of f (f(t, x) included), made
/// here and counted by [`function_evaluations`](Self::function_evaluations), not by the
/// integrator. ∂f/∂t is left to the integrator.
#[derive(Debug, Clone)]
pub struct FiniteDifferenceJacobian<S> {
    system: S,
    f0: Vec<f64>,
    work: DifferenceWork,
    evaluations: usize,
}

impl<S: OdeSystem> FiniteDifferenceJacobian<S> {
    /// Wrap `system`, with typical magnitude 1 for every component.
    pub fn new(system: S) -> Self {
        let n = system.dimension();
        Self {
            system,
            f0: vec![0.0; n],
            work: DifferenceWork::new(n),
            evaluations: 0,
        }
    }

    /// Wrap `system` with one typical magnitude per component (units of that component,
    /// finite and > 0): the increment of component j is √ε · max(|x_j|, typical_j).
    pub fn with_typical_magnitudes(system: S, typical: &[f64]) -> Result<Self, OdeError> {
        check_typical(typical, system.dimension())?;
        let mut wrapped = Self::new(system);
        wrapped.work.typical.copy_from_slice(typical);
        Ok(wrapped)
    }

    /// The wrapped system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// The wrapped system, mutably (to change its inputs between integrations).
    pub fn system_mut(&mut self) -> &mut S {
        &mut self.system
    }

    /// Unwrap the system.
    pub fn into_inner(self) -> S {
        self.system
    }

    /// Evaluations of f made here for Jacobians (n + 1 per Jacobian).
    pub fn function_evaluations(&self) -> usize {
        self.evaluations
    }
}

impl<S: OdeSystem> OdeSystem for FiniteDifferenceJacobian<S> {
    fn dimension(&self) -> usize {
        self.system.dimension()
    }

    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.system.derivative(t, x, dxdt);
    }
}

impl<S: OdeSystem> OdeJacobian for FiniteDifferenceJacobian<S> {
    /// Forward differences (module documentation). Slices of the wrong length (or a
    /// system whose dimension changed) give NaN entries, which the integrator reports.
    fn jacobian(&mut self, t_s: f64, x: &[f64], jacobian_row_major: &mut [f64]) {
        let n = self.f0.len();
        if self.system.dimension() != n || x.len() != n || jacobian_row_major.len() != n * n {
            jacobian_row_major.fill(f64::NAN);
            return;
        }
        self.system.derivative(t_s, x, &mut self.f0);
        forward_difference_jacobian(
            &mut self.system,
            t_s,
            x,
            &self.f0,
            &mut self.work,
            jacobian_row_major,
        );
        self.evaluations += n + 1;
    }
}

/// Work counters of a stiff integration, beside [`IntegrationStatistics`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StiffStatistics {
    /// Jacobians formed (analytic calls or forward differences): one per step.
    pub jacobian_evaluations: usize,
    /// LU decompositions of the iteration matrix: one per attempt.
    pub lu_decompositions: usize,
    /// Evaluations of f for forward-difference Jacobians and ∂f/∂t made by the stepper
    /// (included in [`IntegrationStatistics::function_evaluations`]).
    pub finite_difference_evaluations: usize,
}

/// How the stepper linearises the system: analytic ([`OdeJacobian`]) or by differences.
trait Linearisation {
    fn evaluate(&mut self, t_s: f64, x: &[f64], dxdt: &mut [f64]);
    /// Write J at (t, x), f0 = f(t, x); return the evaluations of f spent.
    fn jacobian(
        &mut self,
        t_s: f64,
        x: &[f64],
        f0: &[f64],
        work: &mut DifferenceWork,
        jacobian: &mut [f64],
    ) -> usize;
    fn time_derivative(&mut self, t_s: f64, x: &[f64], dfdt: &mut [f64]) -> bool;
    /// [`OdeJacobian::factor_iteration_matrix`]; false: the stepper's dense LU.
    fn factor(&mut self, diagonal: f64, jacobian: &[f64]) -> bool;
    /// [`OdeJacobian::solve_iteration_matrix`].
    fn solve(&mut self, rhs: &mut [f64]);
}

struct Analytic<'a, S: ?Sized>(&'a mut S);

impl<S: OdeJacobian + ?Sized> Linearisation for Analytic<'_, S> {
    fn evaluate(&mut self, t_s: f64, x: &[f64], dxdt: &mut [f64]) {
        self.0.derivative(t_s, x, dxdt);
    }
    fn jacobian(
        &mut self,
        t_s: f64,
        x: &[f64],
        _f0: &[f64],
        _work: &mut DifferenceWork,
        jacobian: &mut [f64],
    ) -> usize {
        self.0.jacobian(t_s, x, jacobian);
        0
    }
    fn time_derivative(&mut self, t_s: f64, x: &[f64], dfdt: &mut [f64]) -> bool {
        self.0.time_derivative(t_s, x, dfdt)
    }
    fn factor(&mut self, diagonal: f64, jacobian: &[f64]) -> bool {
        self.0.factor_iteration_matrix(diagonal, jacobian)
    }
    fn solve(&mut self, rhs: &mut [f64]) {
        self.0.solve_iteration_matrix(rhs);
    }
}

struct Differences<'a, S: ?Sized>(&'a mut S);

impl<S: OdeSystem + ?Sized> Linearisation for Differences<'_, S> {
    fn evaluate(&mut self, t_s: f64, x: &[f64], dxdt: &mut [f64]) {
        self.0.derivative(t_s, x, dxdt);
    }
    fn jacobian(
        &mut self,
        t_s: f64,
        x: &[f64],
        f0: &[f64],
        work: &mut DifferenceWork,
        jacobian: &mut [f64],
    ) -> usize {
        forward_difference_jacobian(self.0, t_s, x, f0, work, jacobian);
        x.len()
    }
    fn time_derivative(&mut self, _t_s: f64, _x: &[f64], _dfdt: &mut [f64]) -> bool {
        false
    }
    fn factor(&mut self, _diagonal: f64, _jacobian: &[f64]) -> bool {
        false
    }
    fn solve(&mut self, _rhs: &mut [f64]) {}
}

/// LU decomposition with partial pivoting of the row-major n × n matrix `a`, in place
/// (unit lower factor below the diagonal, upper factor on and above it); `pivots[k]` is
/// the row exchanged with row k at elimination step k. False on a zero or non-finite
/// pivot.
pub(crate) fn lu_factor(a: &mut [f64], n: usize, pivots: &mut [usize]) -> bool {
    for k in 0..n {
        let mut row = k;
        let mut largest = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > largest {
                largest = v;
                row = i;
            }
        }
        if !(largest > 0.0 && largest.is_finite()) {
            return false;
        }
        pivots[k] = row;
        if row != k {
            for j in 0..n {
                a.swap(k * n + j, row * n + j);
            }
        }
        let pivot = a[k * n + k];
        let (upper, lower) = a.split_at_mut((k + 1) * n);
        let pivot_row = &upper[k * n + k + 1..k * n + n];
        for lower_row in lower.chunks_exact_mut(n) {
            let l = lower_row[k] / pivot;
            lower_row[k] = l;
            if l != 0.0 {
                for (v, p) in lower_row[k + 1..].iter_mut().zip(pivot_row) {
                    *v -= l * p;
                }
            }
        }
    }
    true
}

/// Solve A y = b in place (b becomes y) from [`lu_factor`]'s output (a kernel compiled
/// per dimension up to 18: [`super::small`]).
pub(crate) fn lu_solve(lu: &[f64], n: usize, pivots: &[usize], b: &mut [f64]) {
    super::small::lu_solve(lu, n, pivots, b);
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

/// The stateful RODAS4 stepper (module documentation). All work vectors and matrices are
/// allocated once, in [`new`](Rodas4::new).
#[derive(Debug, Clone)]
pub struct Rodas4 {
    options: AdaptiveOptions,
    absolute_tolerance: Vec<f64>,
    t_s: f64,
    x: Vec<f64>,
    /// f(t, x) at the current point, when `f0_valid`.
    f0: Vec<f64>,
    f0_valid: bool,
    /// J (row-major) and ∂f/∂t at the current point, when `linearised`.
    jacobian: Vec<f64>,
    dfdt: Vec<f64>,
    linearised: bool,
    /// LU factors of E = I/(hγ) − J and the pivot rows.
    matrix: Vec<f64>,
    pivots: Vec<usize>,
    /// The stages u_1..u_6 of the last attempt.
    u: [Vec<f64>; 6],
    stage: Vec<f64>,
    x_new: Vec<f64>,
    difference: DifferenceWork,
    /// Dense output on [dense_start_s, t_s]: the state at the start and q1, q2.
    x_previous: Vec<f64>,
    dense: [Vec<f64>; 2],
    dense_start_s: f64,
    has_dense: bool,
    /// Proposed next step (s); 0 before the first step is chosen.
    step_s: f64,
    /// Length and error of the previous accepted step, for Gustafsson's predictor.
    previous_step: Option<(f64, f64)>,
    last_rejected: bool,
    singular_in_a_row: usize,
    statistics: IntegrationStatistics,
    stiff_statistics: StiffStatistics,
    initialized: bool,
    /// Whether the last attempt's iteration matrix was factorised by the system
    /// ([`OdeJacobian::factor_iteration_matrix`]) rather than in `matrix`.
    structured: bool,
    /// The sensitivity ∂x(t)/∂x(t0) since the last reset, when enabled
    /// ([`Rodas4::set_tangent`]).
    tangent: Option<Box<Tangent>>,
}

/// The sensitivity matrix Φ (row-major) and the stages of its step, all n × n.
#[derive(Debug, Clone)]
struct Tangent {
    phi: Vec<f64>,
    u: [Vec<f64>; 6],
    stage: Vec<f64>,
    column: Vec<f64>,
}

impl Rodas4 {
    /// A stepper for a system of `dimension` components; the options are validated here.
    pub fn new(dimension: usize, options: AdaptiveOptions) -> Result<Self, OdeError> {
        options.validate()?;
        let zeros = || vec![0.0; dimension];
        Ok(Self {
            options,
            absolute_tolerance: vec![options.absolute_tolerance; dimension],
            t_s: 0.0,
            x: zeros(),
            f0: zeros(),
            f0_valid: false,
            jacobian: vec![0.0; dimension * dimension],
            dfdt: zeros(),
            linearised: false,
            matrix: vec![0.0; dimension * dimension],
            pivots: vec![0; dimension],
            u: std::array::from_fn(|_| zeros()),
            stage: zeros(),
            x_new: zeros(),
            difference: DifferenceWork::new(dimension),
            x_previous: zeros(),
            dense: std::array::from_fn(|_| zeros()),
            dense_start_s: 0.0,
            has_dense: false,
            step_s: 0.0,
            previous_step: None,
            last_rejected: false,
            singular_in_a_row: 0,
            statistics: IntegrationStatistics::default(),
            stiff_statistics: StiffStatistics::default(),
            initialized: false,
            structured: false,
            tangent: None,
        })
    }

    /// Propagate (or stop propagating) the sensitivity Φ(t) = ∂x(t)/∂x(t0) alongside the
    /// state, from Φ(t0) = I at the next [`reset`](Stepper::reset) (and now, if enabled
    /// here). Each accepted step applies the same RODAS4 step, with the step's iteration
    /// matrix, to the variational equations Φ' = J Φ with J frozen at the step's start:
    ///
    /// ```text
    ///     E U_i = J (Φ + Σ_{j<i} a_ij U_j) + Σ_{j<i} (c_ij / h) U_j,   Φ_new = Φ + Σ_{j≤4} a_5j U_j + U_5 + U_6
    /// ```
    ///
    /// That is the derivative of the step's map x ↦ x_new but for the change of J (and
    /// ∂f/∂t) over the step and with x: O(h) per unit time, like any frozen-Jacobian
    /// sensitivity, and L-stable as the method is (the stiff directions are damped, not
    /// amplified). Shooting methods need no more: Newton's iteration with this matrix
    /// converges linearly at a rate of the same order. The step-size control never looks
    /// at Φ, so the states integrated with and without it are the same to the bit. The
    /// cost is n more solves and n products with J per stage.
    pub fn set_tangent(&mut self, enabled: bool) {
        if !enabled {
            self.tangent = None;
            return;
        }
        let n = self.x.len();
        let zeros = || vec![0.0; n * n];
        let mut tangent = Tangent {
            phi: zeros(),
            u: std::array::from_fn(|_| zeros()),
            stage: zeros(),
            column: vec![0.0; n],
        };
        for k in 0..n {
            tangent.phi[k * n + k] = 1.0;
        }
        self.tangent = Some(Box::new(tangent));
    }

    /// Φ(t) = ∂x(t)/∂x(t0) since the last reset when enabled by
    /// [`set_tangent`](Rodas4::set_tangent), row-major: ∂x_i/∂x0_k at `[i n + k]`.
    pub fn tangent(&self) -> Option<&[f64]> {
        self.tangent.as_ref().map(|t| t.phi.as_slice())
    }

    /// Apply the accepted attempt of length `h` to Φ (see [`set_tangent`]); the attempt's
    /// J and factorisation are still current. All n columns at once, by rows (the
    /// products and the triangular solves run along contiguous rows of n). Returns false
    /// if Φ is no longer finite.
    fn step_tangent<L: Linearisation>(&mut self, model: &mut L, h: f64) -> bool {
        let Some(tangent) = self.tangent.as_mut() else {
            return true;
        };
        let n = self.x.len();
        let jacobian = &self.jacobian;
        let Tangent {
            phi,
            u,
            stage,
            column,
        } = &mut **tangent;
        for s in 0..6 {
            let (done, rest) = u.split_at_mut(s);
            let out = &mut rest[0];
            // The stage's argument Φ + Σ a_sj U_j, then J times it plus Σ (c_sj / h) U_j.
            stage.copy_from_slice(phi);
            for (j, uj) in done.iter().enumerate() {
                let a = A[s][j];
                if a != 0.0 {
                    for (g, v) in stage.iter_mut().zip(uj.iter()) {
                        *g += a * v;
                    }
                }
            }
            out.fill(0.0);
            for (j, uj) in done.iter().enumerate() {
                let c = C[s][j] / h;
                if c != 0.0 {
                    for (o, v) in out.iter_mut().zip(uj.iter()) {
                        *o += c * v;
                    }
                }
            }
            super::small::add_product(out, 1.0, jacobian, stage, n);
            if self.structured {
                for k in 0..n {
                    for i in 0..n {
                        column[i] = out[i * n + k];
                    }
                    model.solve(column);
                    for i in 0..n {
                        out[i * n + k] = column[i];
                    }
                }
            } else {
                super::small::lu_solve_rows(&self.matrix, n, &self.pivots, out);
            }
        }
        // Φ_new = (Φ + Σ_{j<5} a_5j U_j) + U_6: the last stage's argument plus U_6.
        for ((p, g), v) in phi.iter_mut().zip(stage.iter()).zip(u[5].iter()) {
            *p = g + v;
        }
        phi.iter().all(|v| v.is_finite())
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

    /// Typical magnitudes (units of each component, finite and > 0) of the
    /// forward-difference Jacobian of [`Stepper::integrate_to`] (module documentation);
    /// 1 for every component until set.
    pub fn set_typical_magnitudes(&mut self, typical: &[f64]) -> Result<(), OdeError> {
        check_typical(typical, self.x.len())?;
        self.difference.typical.copy_from_slice(typical);
        Ok(())
    }

    /// The step (s) the controller proposes next; `None` before the first step.
    pub fn proposed_step_s(&self) -> Option<f64> {
        (self.step_s > 0.0).then_some(self.step_s)
    }

    /// Jacobians, LU decompositions and difference evaluations since the last
    /// [`reset`](Stepper::reset).
    pub fn stiff_statistics(&self) -> StiffStatistics {
        self.stiff_statistics
    }

    /// The interval [start, end] (s) of the last accepted step, on which
    /// [`dense_output`](Rodas4::dense_output) is valid.
    pub fn last_step_interval_s(&self) -> Option<(f64, f64)> {
        self.has_dense.then_some((self.dense_start_s, self.t_s))
    }

    /// Write the dense output's x(`t_s`) into `out`, for `t_s` (s) in the last accepted
    /// step (module documentation; at the step's end this is the state itself). Before
    /// any step only the current time is accepted.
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
        let [q1, q2] = &self.dense;
        for (i, out) in out.iter_mut().enumerate() {
            *out = theta1 * self.x_previous[i]
                + theta * (self.x[i] + theta1 * (q1[i] + theta * q2[i]));
        }
        Ok(())
    }

    /// Like [`Stepper::integrate_to`], with the system's own Jacobian (and ∂f/∂t where it
    /// provides it): advance to `t_stop_s` (s) exactly, never evaluating f beyond it, with
    /// at most `max_steps` attempts in this call. The step-size proposal is kept for the
    /// next call.
    pub fn integrate_to_with_jacobian<S: OdeJacobian + ?Sized>(
        &mut self,
        system: &mut S,
        t_stop_s: f64,
    ) -> Result<(), OdeError> {
        check_system(system, self.x.len())?;
        self.run(&mut Analytic(system), t_stop_s)
    }

    /// One step of exactly `step_s` (s, finite, > 0) from the current time, without error
    /// control (for fixed-step use and convergence tests); returns the step's error norm
    /// (module documentation; > 1 where the adaptive stepper would have rejected it). The
    /// step-size controller's state is left as it was. Errors: non-finite f, J or f_t at
    /// the start ([`OdeError::NonFiniteDerivative`]), a singular iteration matrix or a
    /// non-finite new state ([`OdeError::NonFiniteState`]); the state is then unchanged.
    pub fn fixed_step_with_jacobian<S: OdeJacobian + ?Sized>(
        &mut self,
        system: &mut S,
        step_s: f64,
    ) -> Result<f64, OdeError> {
        if !self.initialized {
            return Err(OdeError::NotInitialized);
        }
        check_system(system, self.x.len())?;
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(OdeError::InvalidOption {
                name: "step_s",
                value: step_s,
                unit: "s",
                accepted: "a finite step > 0",
            });
        }
        let t_new = self.t_s + step_s;
        if !t_new.is_finite() || t_new == self.t_s {
            return Err(OdeError::InvalidTimeSpan {
                start_s: self.t_s,
                end_s: t_new,
            });
        }
        let model = &mut Analytic(system);
        self.evaluate_start(model)?;
        let h = t_new - self.t_s;
        self.linearise(model, t_new)?;
        let failed = OdeError::NonFiniteState {
            time_s: self.t_s,
            step_s: h,
        };
        let Some(err) = self.attempt(model, h, t_new) else {
            return Err(failed);
        };
        if first_non_finite(&self.x_new).is_some() || !self.step_tangent(model, h) {
            return Err(failed);
        }
        self.accept(t_new);
        Ok(err)
    }

    /// The advancing loop shared by every integrating call.
    fn run<L: Linearisation>(&mut self, model: &mut L, t_stop_s: f64) -> Result<(), OdeError> {
        if !self.begin(model, t_stop_s)? {
            return Ok(());
        }
        let mut left = self.options.max_steps;
        while self.t_s < t_stop_s {
            self.advance(model, t_stop_s, &mut left)?;
        }
        Ok(())
    }

    /// Checks common to every advancing call, f at the start and the first step. Returns
    /// false when there is nothing to do (`t_stop_s` is the current time).
    fn begin<L: Linearisation>(&mut self, model: &mut L, t_stop_s: f64) -> Result<bool, OdeError> {
        if !self.initialized {
            return Err(OdeError::NotInitialized);
        }
        check_stop(self.t_s, t_stop_s)?;
        if t_stop_s == self.t_s {
            return Ok(false);
        }
        self.evaluate_start(model)?;
        if self.step_s == 0.0 {
            self.step_s = match self.options.initial_step_s {
                Some(h) => h,
                None => self.starting_step(model, t_stop_s),
            }
            .min(self.options.max_step_s);
        }
        Ok(true)
    }

    /// f(t, x) at the current point, unless already known.
    fn evaluate_start<L: Linearisation>(&mut self, model: &mut L) -> Result<(), OdeError> {
        if self.f0_valid {
            return Ok(());
        }
        model.evaluate(self.t_s, &self.x, &mut self.f0);
        self.statistics.function_evaluations += 1;
        if let Some((index, value)) = first_non_finite(&self.f0) {
            return Err(OdeError::NonFiniteDerivative {
                time_s: self.t_s,
                index,
                value,
            });
        }
        self.f0_valid = true;
        Ok(())
    }

    /// J and ∂f/∂t at the current point (f0 known), unless already known; a difference
    /// in t evaluates f no later than `t_end_s` (s, the end of the attempt).
    fn linearise<L: Linearisation>(&mut self, model: &mut L, t_end_s: f64) -> Result<(), OdeError> {
        if self.linearised {
            return Ok(());
        }
        let n = self.x.len();
        let t = self.t_s;
        let mut spent = model.jacobian(
            t,
            &self.x,
            &self.f0,
            &mut self.difference,
            &mut self.jacobian,
        );
        self.stiff_statistics.jacobian_evaluations += 1;
        if let Some((entry, value)) = first_non_finite(&self.jacobian) {
            self.count_differences(spent);
            return Err(OdeError::NonFiniteDerivative {
                time_s: t,
                index: entry / n.max(1),
                value,
            });
        }
        if !model.time_derivative(t, &self.x, &mut self.dfdt) {
            let t_shifted = (t + f64::EPSILON.sqrt() * t.abs().max(1.0)).min(t_end_s);
            let delta = t_shifted - t;
            if delta > 0.0 {
                model.evaluate(t_shifted, &self.x, &mut self.difference.f);
                spent += 1;
                for ((d, f), f0) in self.dfdt.iter_mut().zip(&self.difference.f).zip(&self.f0) {
                    *d = (f - f0) / delta;
                }
            } else {
                self.dfdt.fill(0.0);
            }
        }
        self.count_differences(spent);
        if let Some((index, value)) = first_non_finite(&self.dfdt) {
            return Err(OdeError::NonFiniteDerivative {
                time_s: t,
                index,
                value,
            });
        }
        self.linearised = true;
        Ok(())
    }

    fn count_differences(&mut self, evaluations: usize) {
        self.statistics.function_evaluations += evaluations;
        self.stiff_statistics.finite_difference_evaluations += evaluations;
    }

    /// RMS of v_i / sc_i with sc_i = atol_i + rtol |x_i|.
    fn start_norm(&self, v: &[f64]) -> f64 {
        rms(v
            .iter()
            .zip(&self.x)
            .zip(&self.absolute_tolerance)
            .map(|((v, x), atol)| v / (atol + self.options.relative_tolerance * x.abs())))
    }

    /// The automatic first step (Hairer I, II.4; exponent 1/4), never probing f beyond
    /// `t_stop_s`. One evaluation of f.
    fn starting_step<L: Linearisation>(&mut self, model: &mut L, t_stop_s: f64) -> f64 {
        let span_s = t_stop_s - self.t_s;
        let d0 = self.start_norm(&self.x);
        let d1 = self.start_norm(&self.f0);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(self.options.max_step_s)
        .min(span_s);
        for i in 0..self.x.len() {
            self.stage[i] = self.x[i] + h0 * self.f0[i];
        }
        model.evaluate((self.t_s + h0).min(t_stop_s), &self.stage, &mut self.x_new);
        self.statistics.function_evaluations += 1;
        for (d, f0) in self.x_new.iter_mut().zip(&self.f0) {
            *d -= f0;
        }
        let d2 = self.start_norm(&self.x_new) / h0;
        if !d2.is_finite() {
            return h0;
        }
        let d12 = d1.max(d2);
        let h1 = if d12 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d12).powf(0.25)
        };
        (100.0 * h0).min(h1)
    }

    /// One attempt of length `h` from the current point (f0, J, f_t known), ending at
    /// `t_new`: fills the stages and `x_new`, returns the error norm (∞ if anything is not
    /// finite), or `None` if the iteration matrix is singular.
    fn attempt<L: Linearisation>(&mut self, model: &mut L, h: f64, t_new: f64) -> Option<f64> {
        let n = self.x.len();
        let diagonal = 1.0 / (h * GAMMA);
        self.stiff_statistics.lu_decompositions += 1;
        let structured = model.factor(diagonal, &self.jacobian);
        self.structured = structured;
        if !structured {
            for (e, j) in self.matrix.iter_mut().zip(&self.jacobian) {
                *e = -j;
            }
            for i in 0..n {
                self.matrix[i * n + i] += diagonal;
            }
            if !lu_factor(&mut self.matrix, n, &mut self.pivots) {
                return None;
            }
        }
        let x = &self.x;
        let stage = &mut self.stage;
        for s in 0..6 {
            let (done, rest) = self.u.split_at_mut(s);
            let rhs = &mut rest[0];
            if s == 0 {
                rhs.copy_from_slice(&self.f0);
            } else {
                for i in 0..n {
                    stage[i] = x[i] + (0..s).map(|j| A[s][j] * done[j][i]).sum::<f64>();
                }
                let t_stage = if ALPHA[s] == 1.0 {
                    t_new
                } else {
                    self.t_s + ALPHA[s] * h
                };
                model.evaluate(t_stage, stage, rhs);
                for i in 0..n {
                    rhs[i] += (0..s).map(|j| C[s][j] * done[j][i]).sum::<f64>() / h;
                }
            }
            if GAMMA_SUM[s] != 0.0 {
                for (r, d) in rhs.iter_mut().zip(&self.dfdt) {
                    *r += h * GAMMA_SUM[s] * d;
                }
            }
            if structured {
                model.solve(rhs);
            } else {
                lu_solve(&self.matrix, n, &self.pivots, rhs);
            }
        }
        self.statistics.function_evaluations += 5;
        for ((x_new, stage), u6) in self.x_new.iter_mut().zip(stage.iter()).zip(&self.u[5]) {
            *x_new = stage + u6;
        }
        if first_non_finite(&self.x_new).is_some() {
            return Some(f64::INFINITY);
        }
        let rtol = self.options.relative_tolerance;
        let atol = &self.absolute_tolerance;
        let err = rms((0..n)
            .map(|i| self.u[5][i] / (atol[i] + rtol * self.x[i].abs().max(self.x_new[i].abs()))));
        Some(if err.is_finite() { err } else { f64::INFINITY })
    }

    /// One accepted step towards `t_stop_s`, spending attempts from `left`.
    fn advance<L: Linearisation>(
        &mut self,
        model: &mut L,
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
            self.evaluate_start(model)?;
            self.linearise(model, t_new)?;
            let Some(err) = self.attempt(model, h, t_new) else {
                self.singular_in_a_row += 1;
                if self.singular_in_a_row >= MAX_SINGULAR {
                    return Err(OdeError::NonFiniteState {
                        time_s: self.t_s,
                        step_s: h,
                    });
                }
                self.reject(0.5 * h)?;
                continue;
            };
            self.singular_in_a_row = 0;
            let fac = (err.powf(0.25) / SAFETY).clamp(1.0 / GROWTH_LIMIT, SHRINK_LIMIT);
            if err <= 1.0 {
                let mut fac = fac;
                if let Some((h_previous, err_previous)) = self.previous_step {
                    let predicted =
                        (h_previous / h) * (err * err / err_previous).powf(0.25) / SAFETY;
                    fac = fac.max(predicted.clamp(1.0 / GROWTH_LIMIT, SHRINK_LIMIT));
                }
                let mut next = h / fac;
                if self.last_rejected {
                    next = next.min(h);
                }
                if lands && h < proposal {
                    // The step was shortened to hit the stop: keep the untested proposal.
                    next = next.max(proposal);
                }
                if !self.step_tangent(model, h) {
                    return Err(OdeError::NonFiniteState {
                        time_s: self.t_s,
                        step_s: h,
                    });
                }
                self.previous_step = Some((h, err.max(ERROR_FLOOR)));
                self.accept(t_new);
                self.last_rejected = false;
                self.step_s = next;
                if !lands {
                    self.check_min_step(next)?;
                }
                return Ok(());
            }
            self.reject(h / fac)?;
        }
    }

    /// Record a rejected attempt and propose `h_next` (s).
    fn reject(&mut self, h_next: f64) -> Result<(), OdeError> {
        self.statistics.rejected_steps += 1;
        self.last_rejected = true;
        self.step_s = h_next;
        self.check_min_step(h_next)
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

    /// Accept the attempt ending at `t_new`: dense-output coefficients, new state; the
    /// next step starts with a fresh f, J and f_t.
    fn accept(&mut self, t_new: f64) {
        for (q, d) in self.dense.iter_mut().zip(&DENSE) {
            for (i, q) in q.iter_mut().enumerate() {
                *q = d.iter().zip(&self.u).map(|(d, u)| d * u[i]).sum();
            }
        }
        self.dense_start_s = self.t_s;
        self.has_dense = true;
        self.t_s = t_new;
        std::mem::swap(&mut self.x_previous, &mut self.x);
        std::mem::swap(&mut self.x, &mut self.x_new);
        self.f0_valid = false;
        self.linearised = false;
        self.singular_in_a_row = 0;
        self.statistics.accepted_steps += 1;
    }
}

impl Stepper for Rodas4 {
    fn dimension(&self) -> usize {
        self.x.len()
    }

    fn reset(&mut self, t0_s: f64, x0: &[f64]) -> Result<(), OdeError> {
        check_initial(t0_s, x0, self.x.len())?;
        self.t_s = t0_s;
        self.x.copy_from_slice(x0);
        self.f0_valid = false;
        self.linearised = false;
        self.has_dense = false;
        self.step_s = 0.0;
        self.previous_step = None;
        self.last_rejected = false;
        self.singular_in_a_row = 0;
        self.statistics = IntegrationStatistics::default();
        self.stiff_statistics = StiffStatistics::default();
        self.initialized = true;
        if let Some(t) = self.tangent.as_mut() {
            let n = x0.len();
            t.phi.fill(0.0);
            for k in 0..n {
                t.phi[k * n + k] = 1.0;
            }
        }
        Ok(())
    }

    /// Steps (at most `max_steps` attempts in this call) until `t_stop_s`, which the last
    /// step hits exactly; no stage is evaluated beyond it. J is formed by forward
    /// differences of f (module documentation); use
    /// [`integrate_to_with_jacobian`](Rodas4::integrate_to_with_jacobian) for an analytic
    /// one. The step-size proposal is kept for the next call.
    fn integrate_to<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t_stop_s: f64,
    ) -> Result<(), OdeError> {
        check_system(system, self.x.len())?;
        self.run(&mut Differences(system), t_stop_s)
    }

    /// The next step re-evaluates f(t, x), J and ∂f/∂t, and the step-size controller
    /// forgets its error history; the step-size proposal and the last step's dense output
    /// are kept.
    fn restart(&mut self) {
        self.f0_valid = false;
        self.linearised = false;
        self.previous_step = None;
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

/// Integrate the stiff system x' = f(t, x), x(t0) = x0 from `t0_s` to `t_end_s` (s,
/// t_end ≥ t0) with the adaptive RODAS4 method and the system's Jacobian (wrap a system
/// without one in [`FiniteDifferenceJacobian`]); returns the state at `t_end_s` (hit
/// exactly). [`Rodas4::stiff_statistics`] has the Jacobian and LU counts.
pub fn integrate_stiff<S: OdeJacobian + ?Sized>(
    system: &mut S,
    t0_s: f64,
    x0: &[f64],
    t_end_s: f64,
    options: &AdaptiveOptions,
) -> Result<Solution, OdeError> {
    let mut stepper = Rodas4::new(system.dimension(), *options)?;
    stepper.reset(t0_s, x0)?;
    stepper.integrate_to_with_jacobian(system, t_end_s)?;
    Ok(Solution::of(&stepper))
}

/// Integrate with the adaptive RODAS4 method and report x at each of `output_times_s`
/// (s; finite, non-decreasing, none before `t0_s`) through `on_output(t, x)`, from the
/// dense output of order 3: the steps are chosen by the error control alone, not
/// shortened to hit output times (only the last output time ends a step). An output time
/// equal to `t0_s` reports `x0`. `max_steps` bounds the whole call. Use [`Rodas4`] with
/// [`Rodas4::integrate_to_with_jacobian`] instead where f changes at known times.
pub fn integrate_stiff_at<S, F>(
    system: &mut S,
    t0_s: f64,
    x0: &[f64],
    output_times_s: &[f64],
    options: &AdaptiveOptions,
    mut on_output: F,
) -> Result<Solution, OdeError>
where
    S: OdeJacobian + ?Sized,
    F: FnMut(f64, &[f64]),
{
    let mut stepper = Rodas4::new(system.dimension(), *options)?;
    stepper.reset(t0_s, x0)?;
    check_system(system, x0.len())?;
    drive_dense_outputs(
        &mut stepper,
        &mut Analytic(system),
        t0_s,
        x0,
        output_times_s,
        options.max_steps,
        &mut on_output,
    )
}

impl<L: Linearisation> DenseStepping<L> for Rodas4 {
    fn begin(&mut self, model: &mut L, t_stop_s: f64) -> Result<bool, OdeError> {
        Rodas4::begin(self, model, t_stop_s)
    }
    fn advance(&mut self, model: &mut L, t_stop_s: f64, left: &mut usize) -> Result<(), OdeError> {
        Rodas4::advance(self, model, t_stop_s, left)
    }
    fn dense_at(&self, t_s: f64, out: &mut [f64]) -> Result<(), OdeError> {
        self.dense_output(t_s, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// The original coefficients from the transformed ones (Hairer & Wanner II, VI.4):
    /// Γ = (I/γ − C)⁻¹, α = A Γ, b = m Γ; returns (α, Γ).
    fn original() -> (DMatrix<f64>, DMatrix<f64>) {
        let a = DMatrix::from_fn(6, 6, |i, j| if j < 5 { A[i][j] } else { 0.0 });
        let c = DMatrix::from_fn(6, 6, |i, j| if j < 5 { C[i][j] } else { 0.0 });
        let gamma = (DMatrix::identity(6, 6) / GAMMA - c).try_inverse().unwrap();
        (a * &gamma, gamma)
    }

    /// The residuals of the order conditions (Hairer & Wanner II, IV.7) up to `order`
    /// for the weights b(θ) at θ, with β'_ij = α_ij + γ_ij (j < i); at θ ≠ 1 only the
    /// conditions up to order 3 are θ-dependent here (those of the dense output).
    fn residuals(b: &DVector<f64>, theta: f64, order: usize) -> Vec<f64> {
        let (alpha, gamma) = original();
        let g = GAMMA;
        let beta = &alpha + &gamma - DMatrix::identity(6, 6) * g;
        let one = DVector::from_element(6, 1.0);
        let a = &alpha * &one;
        let b1 = &beta * &one;
        let dot = |v: &DVector<f64>| b.dot(v);
        let t = theta;
        let mut r = vec![
            dot(&one) - t,
            dot(&b1) - (t * t / 2.0 - g * t),
            dot(&a.component_mul(&a)) - t.powi(3) / 3.0,
            dot(&(&beta * &b1)) - (t.powi(3) / 6.0 - g * t * t + g * g * t),
        ];
        if order >= 4 {
            let a2 = a.component_mul(&a);
            r.push(dot(&a2.component_mul(&a)) - 0.25);
            r.push(dot(&a.component_mul(&(&alpha * &b1))) - (1.0 / 8.0 - g / 3.0));
            r.push(dot(&(&beta * &a2)) - (1.0 / 12.0 - g / 3.0));
            r.push(
                dot(&(&beta * (&beta * &b1))) - (1.0 / 24.0 - g / 2.0 + 1.5 * g * g - g * g * g),
            );
        }
        r
    }

    fn weights(m: [f64; 6]) -> DVector<f64> {
        let (_, gamma) = original();
        (DVector::from_row_slice(&m).transpose() * gamma).transpose()
    }

    const M: [f64; 6] = [A[5][0], A[5][1], A[5][2], A[5][3], 1.0, 1.0];

    #[test]
    fn nodes_and_gamma_sums_match_the_tableau() {
        let (alpha, gamma) = original();
        for i in 0..6 {
            assert!((alpha.row(i).sum() - ALPHA[i]).abs() < 1e-14, "α_{i}");
            assert!((gamma.row(i).sum() - GAMMA_SUM[i]).abs() < 1e-14, "γ_{i}");
        }
    }

    #[test]
    fn solution_has_order_four_and_embedded_order_three() {
        for r in residuals(&weights(M), 1.0, 4) {
            assert!(r.abs() < 1e-13, "{r}");
        }
        let mut embedded = M;
        embedded[5] = 0.0;
        for r in residuals(&weights(embedded), 1.0, 3) {
            assert!(r.abs() < 1e-13, "{r}");
        }
        // The embedded method is only of order 3: the error estimate is not trivially 0.
        let r4 = residuals(&weights(embedded), 1.0, 4);
        assert!(r4[4..].iter().any(|r| r.abs() > 1e-4), "{r4:?}");
    }

    #[test]
    fn dense_output_has_order_three_at_every_theta() {
        for k in 0..=10 {
            let theta = k as f64 / 10.0;
            let m: [f64; 6] = std::array::from_fn(|j| {
                let d = if j < 5 {
                    DENSE[0][j] + theta * DENSE[1][j]
                } else {
                    0.0
                };
                theta * M[j] + theta * (1.0 - theta) * d
            });
            for r in residuals(&weights(m), theta, 3) {
                assert!(r.abs() < 1e-13, "θ = {theta}: {r}");
            }
        }
    }

    #[test]
    fn lu_solves_a_pivoting_system() {
        let n = 4;
        let a0 = [
            0.0, 2.0, 1.0, -1.0, 3.0, -1.0, 0.5, 2.0, 1.0, 1.0, 4.0, 0.0, -2.0, 0.3, 1.0, 5.0,
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a0[i * n + j] * x[j]).sum())
            .collect();
        let mut a = a0;
        let mut pivots = [0; 4];
        assert!(lu_factor(&mut a, n, &mut pivots));
        lu_solve(&a, n, &pivots, &mut b);
        for (b, x) in b.iter().zip(x) {
            assert!((b - x).abs() < 1e-14, "{b} vs {x}");
        }
        let mut singular = [1.0, 2.0, 2.0, 4.0];
        assert!(!lu_factor(&mut singular, 2, &mut [0; 2]));
    }
}
