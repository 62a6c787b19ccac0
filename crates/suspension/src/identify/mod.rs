//! Parameter identification: bounded nonlinear least squares with the statistics of the
//! estimates.
//!
//! [`fit`] minimises the cost
//!
//! ```text
//!   c(p) = ½ Σᵢ rᵢ(p)²,        lowerⱼ ≤ pⱼ ≤ upperⱼ,
//! ```
//!
//! of an already weighted residual vector r(p) ∈ ℝᵐ ([`Residuals`]) over n bounded
//! parameters ([`Parameter`]), and reports the estimates with linearised standard
//! errors, confidence intervals, correlations and identifiability diagnostics ([`Fit`]).
//!
//! # Coordinates
//!
//! The optimiser works in internal coordinates u ∈ [0, 1]ⁿ, one per parameter
//! ([`ParameterScale`]):
//!
//! ```text
//!   linear:       u = (p − lo)/(hi − lo),          p = lo + u (hi − lo)
//!   logarithmic:  u = ln(p/lo)/ln(hi/lo),          p = lo · exp(u ln(hi/lo))
//! ```
//!
//! so that the box is the unit cube, every parameter has the same range whatever its
//! unit, and a parameter spanning decades is searched in relative terms.
//!
//! # Method
//!
//! Each start runs a projected Levenberg–Marquardt iteration on the unit cube
//! (Levenberg 1944; Marquardt 1963): at the current point u with residual r and
//! forward-difference Jacobian J = ∂r/∂u, the step δ solves
//!
//! ```text
//!   (JᵀJ + μ D) δ = −Jᵀr,
//! ```
//!
//! with Moré's scaling D = diag of the largest squared column norms of J seen so far
//! (Moré 1978, "The Levenberg–Marquardt algorithm: implementation and theory", Lecture
//! Notes in Mathematics 630, section 6), solved through the SVD of the column-scaled
//! Jacobian J D^{−½} (no normal equations are formed). The trial point is the projection
//! P(u + δ) onto [0, 1]ⁿ, and variables at a bound whose gradient component points out of
//! the box are held fixed, the projected Levenberg–Marquardt method of Kanzow, Yamashita
//! & Fukushima (2004, "Levenberg–Marquardt methods with strong local convergence
//! properties for solving nonlinear equations with convex constraints", J. Comput. Appl.
//! Math. 172). A step s = P(u + δ) − u is accepted when its gain ratio
//!
//! ```text
//!   ρ = (c(u) − c(u + s)) / (c(u) − ½‖r + J s‖²)
//! ```
//!
//! exceeds 10⁻⁴. The damping μ follows Nielsen's update (Nielsen 1999, "Damping parameter
//! in Marquardt's method", IMM-REP-1999-05; Madsen, Nielsen & Tingleff 2004, "Methods for
//! non-linear least squares problems", section 3.2): μ ← μ·max(⅓, 1 − (2ρ − 1)³) on
//! acceptance, μ ← μν, ν ← 2ν on rejection. Because D is positive and the variables that
//! could leave the box are fixed, the step tends to a scaled projected-gradient step as μ
//! grows, so a point that is not stationary always has an acceptable step.
//!
//! A trial point at which the model fails ([`ResidualError`]) or returns a non-finite
//! residual is a rejected step. A start point at which it does so is a failed start
//! ([`StartReport::error`]).
//!
//! # Convergence
//!
//! A start stops ([`Termination`]) when an accepted step reduces the cost by less than
//! `cost_tolerance` of it and the linear model predicts less than that too (Moré's ftol
//! test), when a step (accepted, or rejected with its unprojected length) is shorter
//! than `step_tolerance` in u, when the projected gradient ‖P(u − Jᵀr) − u‖∞ is at most
//! `gradient_tolerance` · c(u), or after `max_iterations` Jacobians (not converged). The
//! start with the lowest cost among the converged ones is chosen; if none converged, the
//! lowest cost overall, and the fit says it did not converge.
//!
//! # Statistics
//!
//! At the chosen estimate p̂ the Jacobian in physical units J_p = ∂r/∂p is recomputed by
//! central differences in u (one-sided at a bound) and the chain rule, its columns are
//! scaled to unit norm, J_s = J_p C⁻¹, and the linearised covariance (Bates & Watts 1988,
//! "Nonlinear regression analysis and its applications", chapter 2; Seber & Wild 1989,
//! "Nonlinear regression", chapter 2)
//!
//! ```text
//!   Cov(p̂) = s² (J_pᵀ J_p)⁻¹ = s² C⁻¹ V Σ⁻² Vᵀ C⁻¹,     s² = Σ rᵢ² / (m − n),
//! ```
//!
//! is formed from the SVD J_s = U Σ Vᵀ. The 100·level % interval of pⱼ is
//! p̂ⱼ ± t_{(1+level)/2, m−n} · se(p̂ⱼ) ([`student_t_quantile`]).
//!
//! [`Identifiability`] diagnostics come from the same decomposition: a column of J_p whose
//! norm is at most 1e−10 of the largest has no sensitivity (and is left out of the SVD);
//! a singular value below 1e−8 of the largest is a rank deficiency, whose right singular
//! vector is the direction the data cannot see (to first order); the covariance is then
//! the pseudo-inverse without those directions, and parameters with a component above
//! 1e−4 in them get no standard error. A correlation |ρ| > 0.99 between two estimates
//! with standard errors is reported too.

mod levenberg_marquardt;
mod statistics;
mod student_t;

pub use statistics::DeterminedCombination;
pub use student_t::student_t_quantile;

use crate::analysis::parallel::parallel_map;
use crate::random::Rng;

use levenberg_marquardt::{run_start, Problem, StartOutcome};

/// How a parameter is mapped to the optimiser's internal coordinate in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum ParameterScale {
    /// u = (p − lower)/(upper − lower).
    Linear,
    /// u = ln(p/lower)/ln(upper/lower); needs lower > 0.
    Logarithmic,
}

impl ParameterScale {
    /// The scale suggested by the bounds: [`ParameterScale::Logarithmic`] when
    /// lower > 0 and upper/lower ≥ 100 (two decades or more), else
    /// [`ParameterScale::Linear`].
    pub fn auto(lower: f64, upper: f64) -> Self {
        if lower > 0.0 && upper / lower >= 100.0 {
            ParameterScale::Logarithmic
        } else {
            ParameterScale::Linear
        }
    }
}

/// One parameter to estimate: its name, initial value and bounds (in its own unit), and
/// how it is scaled for the optimiser.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct Parameter {
    /// Name used in messages and diagnostics (e.g. a dotted configuration key).
    pub name: String,
    /// Initial value, the point of start 0; lower ≤ initial ≤ upper.
    pub initial: f64,
    /// Lower bound (finite, < upper; > 0 for a logarithmic scale).
    pub lower: f64,
    /// Upper bound (finite, > lower).
    pub upper: f64,
    /// Mapping to the internal coordinate.
    pub scale: ParameterScale,
}

impl Parameter {
    /// A parameter with the scale chosen by [`ParameterScale::auto`].
    pub fn new(name: impl Into<String>, initial: f64, lower: f64, upper: f64) -> Self {
        Self {
            name: name.into(),
            initial,
            lower,
            upper,
            scale: ParameterScale::auto(lower, upper),
        }
    }
}

/// A model failure at some parameters (e.g. a simulation left its range): message in
/// words.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ResidualError {
    /// What went wrong, in words.
    pub message: String,
}

impl ResidualError {
    /// A failure with this message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

/// The weighted residual vector r(p) of a least-squares problem (already weighted: the
/// fit minimises ½ Σ rᵢ²).
///
/// `Sync` because the starts of a fit may be evaluated on several threads at once.
pub trait Residuals: Sync {
    /// Number of residuals m.
    fn len(&self) -> usize;

    /// Whether there are no residuals (m = 0).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Write r(p) into `residuals` (length [`Residuals::len`]) for the physical
    /// `parameters` (in the order of the fit's [`Parameter`] list). The slice is filled
    /// with NaN before each call, so an entry left unwritten is reported as non-finite.
    fn evaluate(&self, parameters: &[f64], residuals: &mut [f64]) -> Result<(), ResidualError>;
}

/// Options of [`fit`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct FitOptions {
    /// Number of starts, ≥ 1: start 0 is the given initial values, the others are points
    /// of a randomly shifted Halton sequence (Cranley & Patterson 1976) in
    /// (0.05, 0.95)ⁿ of the internal coordinates, seeded by `seed`.
    pub starts: usize,
    /// Iterations (Jacobian evaluations) per start, ≥ 1.
    pub max_iterations: usize,
    /// Convergence when an accepted step's actual and predicted relative reductions of
    /// the cost are both below this (Moré 1978, ftol), ≥ 0.
    pub cost_tolerance: f64,
    /// Convergence when a step's Euclidean norm in internal coordinates is below this,
    /// ≥ 0.
    pub step_tolerance: f64,
    /// Convergence when the projected gradient ‖P(u − ∇c) − u‖∞ in internal coordinates is
    /// at most this times the cost, ≥ 0.
    pub gradient_tolerance: f64,
    /// Forward-difference step in internal coordinates, in (0, 0.1] (a backward step where
    /// u + h > 1).
    pub difference_step: f64,
    /// Confidence level of the intervals, in (0, 1).
    pub confidence_level: f64,
    /// Seed of the start points.
    pub seed: u64,
    /// Threads over which the starts are run, ≥ 1; the result does not depend on it.
    pub threads: usize,
}

impl FitOptions {
    /// The defaults: 4 starts, 100 iterations, cost tolerance 1e−10, step tolerance
    /// 1e−8, gradient tolerance 1e−10, difference step 1e−6, 95 % intervals, seed 1, one
    /// thread.
    pub const DEFAULT: Self = Self {
        starts: 4,
        max_iterations: 100,
        cost_tolerance: 1e-10,
        step_tolerance: 1e-8,
        gradient_tolerance: 1e-10,
        difference_step: 1e-6,
        confidence_level: 0.95,
        seed: 1,
        threads: 1,
    };
}

impl Default for FitOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Why a start stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Termination {
    /// The actual and predicted relative reductions of the cost fell below
    /// [`FitOptions::cost_tolerance`].
    CostConverged,
    /// The step fell below [`FitOptions::step_tolerance`].
    StepConverged,
    /// The projected gradient fell below [`FitOptions::gradient_tolerance`] × cost.
    GradientConverged,
    /// [`FitOptions::max_iterations`] were used up first.
    MaxIterations,
    /// No acceptable step can be found although the tests above are not met: the damping
    /// is exhausted, the model fails at every nearby trial point, or the Jacobian cannot
    /// be formed.
    Stalled,
}

impl Termination {
    /// Whether this is one of the three convergence tests.
    pub fn converged(self) -> bool {
        matches!(
            self,
            Termination::CostConverged
                | Termination::StepConverged
                | Termination::GradientConverged
        )
    }

    /// A short description in words.
    pub fn describe(self) -> &'static str {
        match self {
            Termination::CostConverged => "converged: the relative reduction of the cost is below the tolerance",
            Termination::StepConverged => "converged: the step is below the tolerance",
            Termination::GradientConverged => "converged: the projected gradient is below the tolerance",
            Termination::MaxIterations => "not converged: the iteration limit was reached",
            Termination::Stalled => "not converged: no acceptable step could be found (damping exhausted or the model fails near the point)",
        }
    }
}

/// The outcome of one start.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct StartReport {
    /// Start point (physical units).
    pub initial: Vec<f64>,
    /// Final point (physical units); the start point if the start failed.
    pub estimates: Vec<f64>,
    /// Final cost ½ Σ r²; +∞ if the start failed.
    pub cost: f64,
    /// Why it stopped; `None` if the start point itself failed.
    pub termination: Option<Termination>,
    /// Iterations used.
    pub iterations: usize,
    /// The [`ResidualError`] message (or the non-finite residual) if the start point itself
    /// failed.
    pub error: Option<String>,
}

/// A diagnostic of what the data cannot determine.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "snake_case"))]
pub enum Identifiability {
    /// The data do not depend on this parameter: its Jacobian column norm is at most
    /// 1e−10 times the largest one (or zero).
    NoSensitivity {
        /// Index of the parameter.
        parameter: usize,
    },
    /// |correlation| above 0.99 between two estimates.
    StronglyCorrelated {
        /// Index of the first parameter.
        first: usize,
        /// Index of the second parameter.
        second: usize,
        /// Their correlation coefficient.
        correlation: f64,
    },
    /// JᵀJ is numerically singular (a singular value of the column-scaled Jacobian below
    /// 1e−8 of the largest): only a combination of some parameters is determined.
    RankDeficient {
        /// Unit right singular vector of that singular value, converted to the internal
        /// coordinates u (one component per parameter, the largest one positive):
        /// moving the estimate along it leaves the fit unchanged to first order.
        direction: Vec<f64>,
        /// σ_max/σ of the column-scaled Jacobian for that singular value (+∞ for σ = 0).
        condition_number: f64,
    },
}

/// Components of a rank-deficient direction at least this fraction of the largest one are
/// the parameters named by [`Identifiability::describe`].
const DOMINANT_FRACTION: f64 = 0.1;

/// Relative tolerance within which a two-parameter combination is called a product,
/// ratio, sum or difference.
const COMBINATION_TOLERANCE: f64 = 0.05;

fn name_of<'a>(names: &[&'a str], index: usize) -> std::borrow::Cow<'a, str> {
    match names.get(index) {
        Some(name) => std::borrow::Cow::Borrowed(*name),
        None => std::borrow::Cow::Owned(format!("parameter {index}")),
    }
}

fn join_names(names: &[String]) -> String {
    match names {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

impl Identifiability {
    /// A plain English sentence naming the parameters (`names[i]` for parameter i; an
    /// index without a name is called "parameter i").
    ///
    /// For [`Identifiability::RankDeficient`] the parameters named are those whose
    /// component is at least a tenth of the largest; the sentence gives the direction in
    /// internal coordinates. [`Identifiability::describe_for`] also knows the scales and
    /// can say "product", "ratio", "sum" or "difference".
    pub fn describe(&self, names: &[&str]) -> String {
        self.describe_with(names, None)
    }

    /// As [`Identifiability::describe`], with the names, scales and bounds taken from the
    /// fit's parameters. For a rank-deficient pair this names the combination that is
    /// determined: moving along the direction d changes ln pⱼ by dⱼ ln(hiⱼ/loⱼ) for a
    /// logarithmic parameter and pⱼ by dⱼ (hiⱼ − loⱼ) for a linear one, so for two
    /// logarithmic parameters with changes w₁, w₂ the fit determines ln p₁ + β ln p₂ with
    /// β = −w₁/w₂: the product p₁·p₂ when w₁ = −w₂ (equal and opposite), the ratio p₁/p₂
    /// when w₁ = w₂, else p₁·p₂^β; for two linear parameters p₁ + β p₂ (a sum or a
    /// difference). A 5 % tolerance on β = ±1 is used.
    pub fn describe_for(&self, parameters: &[Parameter]) -> String {
        let names: Vec<&str> = parameters.iter().map(|p| p.name.as_str()).collect();
        let scales: Vec<(ParameterScale, f64, f64)> = parameters
            .iter()
            .map(|p| (p.scale, p.lower, p.upper))
            .collect();
        self.describe_with(&names, Some(&scales))
    }

    fn describe_with(
        &self,
        names: &[&str],
        scales: Option<&[(ParameterScale, f64, f64)]>,
    ) -> String {
        match self {
            Identifiability::NoSensitivity { parameter } => format!(
                "{} has no effect on these data (its sensitivity is zero relative to the other \
                 parameters), so it cannot be estimated from them: fix it or give data that \
                 depend on it",
                name_of(names, *parameter)
            ),
            Identifiability::StronglyCorrelated {
                first,
                second,
                correlation,
            } => {
                let (a, b) = (name_of(names, *first), name_of(names, *second));
                // Two positive, log-scaled parameters with a correlation near ∓1 are
                // determined only through ln a ± β ln b with β > 0: a product-like
                // combination a·b^β for a negative correlation, a ratio a/b^β for a
                // positive one.
                let both_log = scales.is_some_and(|s| {
                    [*first, *second].iter().all(|&j| {
                        s.get(j)
                            .is_some_and(|(scale, _, _)| *scale == ParameterScale::Logarithmic)
                    })
                });
                let kind = if !both_log {
                    String::new()
                } else if *correlation < 0.0 {
                    format!(" of the form {a}·{b}^β with β > 0 (such as their product)")
                } else {
                    format!(" of the form {a}/{b}^β with β > 0 (such as their ratio)")
                };
                format!(
                    "{a} and {b} are not separately identifiable from these data (correlation \
                     {correlation:.3}): only a combination of them{kind} is determined"
                )
            }
            Identifiability::RankDeficient {
                direction,
                condition_number,
            } => {
                let largest = direction.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
                let dominant: Vec<usize> = (0..direction.len())
                    .filter(|&j| largest > 0.0 && direction[j].abs() >= DOMINANT_FRACTION * largest)
                    .collect();
                let labels: Vec<String> = dominant
                    .iter()
                    .map(|&j| name_of(names, j).into_owned())
                    .collect();
                let along: Vec<String> = dominant
                    .iter()
                    .map(|&j| format!("{:+.2} for {}", direction[j], name_of(names, j)))
                    .collect();
                if dominant.len() < 2 {
                    return format!(
                        "{} is not identifiable from these data (condition number \
                         {condition_number:.1e}): changing it leaves the fit unchanged",
                        join_names(&labels)
                    );
                }
                let combination = match (dominant.as_slice(), scales) {
                    ([a, b], Some(scales)) => {
                        two_parameter_combination(*a, *b, direction, scales, names)
                    }
                    _ => None,
                };
                match combination {
                    Some(combination) => format!(
                        "{} are not separately identifiable from these data (condition \
                         number {condition_number:.1e}): only {combination} is determined",
                        join_names(&labels)
                    ),
                    None => format!(
                        "{} are not separately identifiable from these data (condition \
                         number {condition_number:.1e}): only a combination of them is \
                         determined (moving the internal coordinates along {} leaves the \
                         fit unchanged)",
                        join_names(&labels),
                        along.join(", ")
                    ),
                }
            }
        }
    }
}

/// The determined combination of two parameters a, b along a null direction (see
/// [`Identifiability::describe_for`]), in words.
fn two_parameter_combination(
    a: usize,
    b: usize,
    direction: &[f64],
    scales: &[(ParameterScale, f64, f64)],
    names: &[&str],
) -> Option<String> {
    let (scale_a, lo_a, hi_a) = *scales.get(a)?;
    let (scale_b, lo_b, hi_b) = *scales.get(b)?;
    let change = |scale: ParameterScale, lo: f64, hi: f64, d: f64| match scale {
        ParameterScale::Logarithmic => d * (hi.ln() - lo.ln()),
        ParameterScale::Linear => d * (hi - lo),
    };
    let w_a = change(scale_a, lo_a, hi_a, direction[a]);
    let w_b = change(scale_b, lo_b, hi_b, direction[b]);
    if !(w_b != 0.0) || !w_a.is_finite() || !w_b.is_finite() {
        return None;
    }
    let beta = -w_a / w_b;
    let (name_a, name_b) = (name_of(names, a), name_of(names, b));
    let near = |x: f64, target: f64| (x - target).abs() <= COMBINATION_TOLERANCE;
    match (scale_a, scale_b) {
        (ParameterScale::Logarithmic, ParameterScale::Logarithmic) => Some(if near(beta, 1.0) {
            format!("their product {name_a}·{name_b}")
        } else if near(beta, -1.0) {
            format!("their ratio {name_a}/{name_b}")
        } else {
            format!("the combination {name_a}·{name_b}^{beta:.2}")
        }),
        (ParameterScale::Linear, ParameterScale::Linear) => Some(if near(beta, 1.0) {
            format!("their sum {name_a} + {name_b}")
        } else if near(beta, -1.0) {
            format!("their difference {name_a} − {name_b}")
        } else {
            format!(
                "the combination {name_a} {} {:.2}·{name_b}",
                if beta < 0.0 { "−" } else { "+" },
                beta.abs()
            )
        }),
        _ => None,
    }
}

/// The result of [`fit`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct Fit {
    /// Parameter names, in the order of the input.
    pub names: Vec<String>,
    /// Estimates p̂ (physical units), always within the bounds.
    pub estimates: Vec<f64>,
    /// Linearised standard errors √Cov(p̂)ⱼⱼ; `None` where the parameter is not
    /// identifiable (no sensitivity, or a significant component, above 1e−4 in the
    /// column-scaled coordinates, in a rank-deficient direction) or the value is not
    /// finite. The others come from the pseudo-inverse without the rank-deficient
    /// directions. A standard error of an estimate at a bound (see `at_bound`) is not a
    /// meaningful uncertainty.
    pub standard_errors: Vec<Option<f64>>,
    /// Linearised (Wald) intervals with t = t_{(1+level)/2, m−n}, where the standard error
    /// exists, in the coordinate the parameter was fitted in: p̂ⱼ ± t·seⱼ for a linear
    /// parameter; p̂ⱼ·exp(±t·seⱼ/p̂ⱼ) for a logarithmic one (ln p̂ⱼ ± t·se(ln p̂ⱼ) with the
    /// delta method's se(ln p) = se/p: positive, and symmetric in ratio, lo·hi = p̂ⱼ²).
    /// `None` where the bound is not finite (exp overflow of an undetermined parameter).
    /// The intervals are not clipped to the bounds, so an interval may extend beyond
    /// them.
    pub confidence_intervals: Vec<Option<(f64, f64)>>,
    /// n × n correlation matrix of the estimates; NaN in the rows and columns of
    /// parameters without a standard error.
    pub correlation: Vec<Vec<f64>>,
    /// Residuals at the estimates.
    pub residuals: Vec<f64>,
    /// ½ Σ r² at the estimates.
    pub cost: f64,
    /// s = √(Σ r² / (m − n)).
    pub residual_standard_deviation: f64,
    /// m − n (≥ 1).
    pub degrees_of_freedom: usize,
    /// Whether the chosen start converged (`termination.converged()`).
    pub converged: bool,
    /// Why the chosen start stopped.
    pub termination: Termination,
    /// Iterations of the chosen start.
    pub iterations: usize,
    /// Residual evaluations over all starts and the statistics.
    pub evaluations: usize,
    /// Whether each estimate is on a bound (within 1e−9 in internal coordinates).
    pub at_bound: Vec<bool>,
    /// What the data cannot determine: [`Identifiability::NoSensitivity`] first, then
    /// [`Identifiability::RankDeficient`] (smallest singular value first), then
    /// [`Identifiability::StronglyCorrelated`] pairs.
    pub identifiability: Vec<Identifiability>,
    /// Condition number σ_max/σ_min of the column-scaled Jacobian at the estimates; +∞ when
    /// a parameter has no sensitivity or σ_min = 0, NaN if its SVD failed.
    pub condition_number: f64,
    /// One report per start, in start order.
    pub starts: Vec<StartReport>,
    /// The combination a·b^β the data determine when two logarithmic parameters are not
    /// separately identifiable (at most one: that of the least-determined direction),
    /// with its relative standard error and interval; empty when every parameter is
    /// identifiable.
    pub combinations: Vec<DeterminedCombination>,
    /// Scales of the parameters (for [`Fit::describe_identifiability`]).
    pub scales: Vec<ParameterScale>,
    /// Bounds (lower, upper) of the parameters.
    pub bounds: Vec<(f64, f64)>,
}

impl Fit {
    /// [`Identifiability::describe_for`] of every diagnostic, with this fit's names,
    /// scales and bounds.
    pub fn describe_identifiability(&self) -> Vec<String> {
        let parameters: Vec<Parameter> = self
            .names
            .iter()
            .zip(self.scales.iter().zip(&self.bounds))
            .zip(&self.estimates)
            .map(|((name, (&scale, &(lower, upper))), &initial)| Parameter {
                name: name.clone(),
                initial,
                lower,
                upper,
                scale,
            })
            .collect();
        self.identifiability
            .iter()
            .map(|d| d.describe_for(&parameters))
            .collect()
    }
}

/// Why [`fit`] could not run or produced no estimate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// The parameter list is empty.
    #[error("no parameters to estimate")]
    NoParameters,
    /// A parameter's value or bounds are not acceptable.
    #[error("parameter {name}: {value} is not accepted: {detail}")]
    InvalidParameter {
        /// Its name.
        name: String,
        /// The offending value.
        value: f64,
        /// What is wrong and what is accepted.
        detail: String,
    },
    /// An option is out of range.
    #[error("invalid fit options: {detail}")]
    InvalidOptions {
        /// Which option, its value and what is accepted.
        detail: String,
    },
    /// The problem needs more residuals than parameters (m > n).
    #[error(
        "{residuals} residuals cannot determine {parameters} parameters: more residuals \
         than parameters are needed"
    )]
    TooFewResiduals {
        /// m.
        residuals: usize,
        /// n.
        parameters: usize,
    },
    /// Every start point failed to evaluate.
    #[error("every start failed: {message}")]
    AllStartsFailed {
        /// The failures, in words.
        message: String,
    },
    /// The model returned a non-finite residual where the statistics need it (next to the
    /// chosen estimate, on both sides).
    #[error("residual {index} is {value} next to the estimate, so its Jacobian cannot be formed")]
    NonFiniteResidual {
        /// Index of the residual.
        index: usize,
        /// Its value.
        value: f64,
    },
}

fn invalid(parameter: &Parameter, value: f64, detail: impl Into<String>) -> FitError {
    FitError::InvalidParameter {
        name: parameter.name.clone(),
        value,
        detail: detail.into(),
    }
}

fn validate_parameter(p: &Parameter) -> Result<(), FitError> {
    for (what, value) in [
        ("lower bound", p.lower),
        ("upper bound", p.upper),
        ("initial value", p.initial),
    ] {
        if !value.is_finite() {
            return Err(invalid(p, value, format!("the {what} must be finite")));
        }
    }
    if !(p.lower < p.upper) {
        return Err(invalid(
            p,
            p.lower,
            format!("the lower bound must be below the upper bound {}", p.upper),
        ));
    }
    if !(p.initial >= p.lower && p.initial <= p.upper) {
        return Err(invalid(
            p,
            p.initial,
            format!("the initial value must lie in [{}, {}]", p.lower, p.upper),
        ));
    }
    match p.scale {
        ParameterScale::Linear => {
            if !(p.upper - p.lower).is_finite() {
                return Err(invalid(
                    p,
                    p.upper,
                    format!("the range [{}, {}] overflows", p.lower, p.upper),
                ));
            }
        }
        ParameterScale::Logarithmic => {
            if !(p.lower > 0.0) {
                return Err(invalid(
                    p,
                    p.lower,
                    "a logarithmic scale needs a positive lower bound",
                ));
            }
        }
    }
    Ok(())
}

/// The most starts a fit accepts: each start keeps its own trajectory report, so the
/// count bounds the fit's memory and time before any start runs (10 000 starts of a rig fit
/// take hours; more are never useful with a Halton sequence in a box).
pub const MAX_STARTS: usize = 10_000;

fn validate_options(o: &FitOptions) -> Result<(), FitError> {
    let fail = |detail: String| Err(FitError::InvalidOptions { detail });
    if o.starts == 0 {
        return fail("starts is 0; at least 1 start is needed".into());
    }
    if o.starts > MAX_STARTS {
        return fail(format!(
            "starts is {}; at most {MAX_STARTS} starts are accepted",
            o.starts
        ));
    }
    if o.max_iterations == 0 {
        return fail("max_iterations is 0; at least 1 is needed".into());
    }
    if o.threads == 0 {
        return fail("threads is 0; at least 1 is needed".into());
    }
    for (what, value) in [
        ("cost_tolerance", o.cost_tolerance),
        ("step_tolerance", o.step_tolerance),
        ("gradient_tolerance", o.gradient_tolerance),
    ] {
        if !(value >= 0.0 && value.is_finite()) {
            return fail(format!("{what} = {value}; a finite value ≥ 0 is needed"));
        }
    }
    if !(o.difference_step > 0.0 && o.difference_step <= 0.1) {
        return fail(format!(
            "difference_step = {}; a value in (0, 0.1] (internal coordinates) is needed",
            o.difference_step
        ));
    }
    if !(o.confidence_level > 0.0 && o.confidence_level < 1.0) {
        return fail(format!(
            "confidence_level = {}; a value in (0, 1) is needed",
            o.confidence_level
        ));
    }
    Ok(())
}

/// The first `count` primes (bases of the Halton sequence).
fn primes(count: usize) -> Vec<u64> {
    let mut found: Vec<u64> = Vec::with_capacity(count);
    let mut candidate = 2u64;
    while found.len() < count {
        if found
            .iter()
            .take_while(|&&p| p * p <= candidate)
            .all(|&p| !candidate.is_multiple_of(p))
        {
            found.push(candidate);
        }
        candidate += 1;
    }
    found
}

/// Radical inverse φ_b(k) = Σ dᵢ b^{−i−1} of k = Σ dᵢ bⁱ (van der Corput 1935; Halton 1960).
fn radical_inverse(mut k: u64, base: u64) -> f64 {
    let inverse = 1.0 / base as f64;
    let mut factor = inverse;
    let mut value = 0.0;
    while k > 0 {
        value += (k % base) as f64 * factor;
        k /= base;
        factor *= inverse;
    }
    value
}

/// Internal start points of starts 1..count: the Halton points k = 1, 2, … in the first n
/// prime bases, shifted modulo 1 by a uniform vector from `Rng::new(seed)` (Cranley &
/// Patterson 1976), mapped to (0.05, 0.95)ⁿ.
fn start_points(n: usize, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let bases = primes(n);
    let mut rng = Rng::new(seed);
    let shift: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
    (1..count as u64)
        .map(|k| {
            bases
                .iter()
                .zip(&shift)
                .map(|(&b, &s)| {
                    let v = radical_inverse(k, b) + s;
                    0.05 + 0.9 * (v - v.floor())
                })
                .collect()
        })
        .collect()
}

/// Estimate the parameters of `residuals` by bounded nonlinear least squares (see the
/// module documentation for the method and the statistics).
///
/// Every start is run (on `options.threads` threads); the chosen one is the lowest cost
/// among the converged starts, or, if none converged, the lowest cost overall, in which
/// case [`Fit::converged`] is false. Ties go to the lower start index, so the result is a
/// function of the inputs and the seed only.
///
/// # Errors
///
/// [`FitError::NoParameters`], [`FitError::InvalidParameter`],
/// [`FitError::InvalidOptions`], [`FitError::TooFewResiduals`] (m ≤ n) before any
/// evaluation; [`FitError::AllStartsFailed`] when no start point evaluates; and
/// [`FitError::NonFiniteResidual`] (or `AllStartsFailed` for a model error) when the
/// model fails on both sides of the chosen estimate, so that the statistics cannot be
/// formed.
///
/// ```
/// use suspension::identify::{fit, FitOptions, Parameter, ResidualError, Residuals};
///
/// /// Samples y(t) of a decay a e^(−b t), and the residuals r = a e^(−b t) − y.
/// struct Decay {
///     time_s: Vec<f64>,
///     measured: Vec<f64>,
/// }
///
/// impl Residuals for Decay {
///     fn len(&self) -> usize {
///         self.time_s.len()
///     }
///     fn evaluate(&self, p: &[f64], r: &mut [f64]) -> Result<(), ResidualError> {
///         for ((r, t), y) in r.iter_mut().zip(&self.time_s).zip(&self.measured) {
///             *r = p[0] * (-p[1] * t).exp() - y;
///         }
///         Ok(())
///     }
/// }
///
/// let time_s: Vec<f64> = (0..21).map(|k| 0.1 * k as f64).collect();
/// let exact = |t: f64| 2.0 * (-3.0 * t).exp();
/// let measured = time_s.iter().map(|&t| exact(t)).collect();
/// let data = Decay { time_s, measured };
/// let parameters = [
///     Parameter::new("a", 1.0, 0.1, 10.0),
///     Parameter::new("b", 1.0, 0.1, 10.0),
/// ];
/// let result = fit(&data, &parameters, &FitOptions::DEFAULT).unwrap();
///
/// // Noiseless samples of 2 e^(−3 t) at 21 times over 2 s: the fit recovers a = 2 and
/// // b = 3 to the optimiser's tolerances (step 1e-8 in the unit box; 1e-6 leaves a
/// // margin; measured 2e-14) ...
/// assert!(result.converged);
/// assert!((result.estimates[0] - 2.0).abs() < 1e-6);
/// assert!((result.estimates[1] - 3.0).abs() < 1e-6);
/// // ... the cost is near its exact minimum of zero, and both parameters are identifiable.
/// assert!(result.cost < 1e-12);
/// assert!(result.identifiability.is_empty());
/// ```
pub fn fit(
    residuals: &dyn Residuals,
    parameters: &[Parameter],
    options: &FitOptions,
) -> Result<Fit, FitError> {
    if parameters.is_empty() {
        return Err(FitError::NoParameters);
    }
    for p in parameters {
        validate_parameter(p)?;
    }
    validate_options(options)?;
    let n = parameters.len();
    let m = residuals.len();
    if m <= n {
        return Err(FitError::TooFewResiduals {
            residuals: m,
            parameters: n,
        });
    }
    let problem = Problem::new(residuals, parameters, m);
    let mut starts: Vec<Vec<f64>> = Vec::with_capacity(options.starts);
    starts.push(
        parameters
            .iter()
            .map(|p| levenberg_marquardt::to_internal(p, p.initial))
            .collect(),
    );
    starts.extend(start_points(n, options.starts, options.seed));

    let outcomes: Vec<StartOutcome> = parallel_map(
        &starts,
        options.threads,
        |_, u0| run_start(&problem, u0, options),
        |_, _| {},
    );
    let mut evaluations: usize = outcomes.iter().map(|o| o.evaluations).sum();

    let best = choose(&outcomes);
    let reports: Vec<StartReport> = outcomes.iter().map(StartOutcome::report).collect();
    let Some(best) = best else {
        let failures: Vec<String> = reports
            .iter()
            .enumerate()
            .map(|(i, r)| {
                format!(
                    "start {i}: {}",
                    r.error.as_deref().unwrap_or("did not evaluate")
                )
            })
            .collect();
        return Err(FitError::AllStartsFailed {
            message: failures.join("; "),
        });
    };
    let chosen = &outcomes[best];
    let termination = chosen.termination.unwrap_or(Termination::Stalled);
    let stats = statistics::compute(&problem, chosen, options, &mut evaluations)?;
    let dof = m - n;
    Ok(Fit {
        names: parameters.iter().map(|p| p.name.clone()).collect(),
        estimates: chosen.estimates.clone(),
        standard_errors: stats.standard_errors,
        confidence_intervals: stats.confidence_intervals,
        correlation: stats.correlation,
        residuals: chosen.residuals.clone(),
        cost: chosen.cost,
        residual_standard_deviation: (2.0 * chosen.cost / dof as f64).sqrt(),
        degrees_of_freedom: dof,
        converged: termination.converged(),
        termination,
        iterations: chosen.iterations,
        evaluations,
        at_bound: chosen
            .u
            .iter()
            .map(|&u| u <= 1e-9 || u >= 1.0 - 1e-9)
            .collect(),
        identifiability: stats.identifiability,
        condition_number: stats.condition_number,
        combinations: stats.combinations,
        starts: reports,
        scales: parameters.iter().map(|p| p.scale).collect(),
        bounds: parameters.iter().map(|p| (p.lower, p.upper)).collect(),
    })
}

/// Index of the chosen start: lowest cost among the converged ones, else lowest cost
/// among those that evaluated; `None` if every start failed.
fn choose(outcomes: &[StartOutcome]) -> Option<usize> {
    let lowest = |converged_only: bool| {
        outcomes
            .iter()
            .enumerate()
            .filter(|(_, o)| match o.termination {
                Some(t) => !converged_only || t.converged(),
                None => false,
            })
            .fold(None::<(usize, f64)>, |best, (i, o)| match best {
                Some((_, c)) if !(o.cost < c) => best,
                _ => Some((i, o.cost)),
            })
            .map(|(i, _)| i)
    };
    lowest(true).or_else(|| lowest(false))
}
