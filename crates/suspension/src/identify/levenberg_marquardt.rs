//! The projected Levenberg–Marquardt iteration of one start, in internal coordinates
//! u ∈ [0, 1]ⁿ (see the parent module for the method and its references).

use nalgebra::linalg::SVD;
use nalgebra::DMatrix;

use super::{FitOptions, Parameter, ParameterScale, Residuals, StartReport, Termination};

/// Minimum gain ratio ρ of an accepted step (Moré 1978 uses 10⁻⁴).
const ACCEPT_RATIO: f64 = 1e-4;

/// Initial damping relative to the largest diagonal entry of the scaled JᵀJ (Madsen,
/// Nielsen & Tingleff 2004, τ = 10⁻³ for a start that may be far from the minimum).
const INITIAL_DAMPING: f64 = 1e-3;

/// Damping beyond which no acceptable step is expected: the step is then ~10⁻²⁰⁰ of
/// the gradient and far below any step tolerance.
const MAX_DAMPING: f64 = 1e200;

/// Iteration limit of nalgebra's SVD (implicit-shift QR sweeps over all singular
/// values); a finite matrix of this size converges in a few per singular value.
pub(super) const SVD_MAX_ITERATIONS: usize = 10_000;

/// Why an evaluation of the model could not be used.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Failure {
    /// The model returned a [`super::ResidualError`].
    Model(String),
    /// A residual (or a difference quotient of it) is not finite.
    NonFinite {
        /// Index of the residual.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The residuals are finite but Σ r² overflows.
    CostOverflow,
}

impl Failure {
    /// The failure in words, with `where_` ("at the start point") appended.
    pub(super) fn message(&self, where_: &str) -> String {
        match self {
            Failure::Model(message) => format!("the model failed {where_}: {message}"),
            Failure::NonFinite { index, value } => {
                format!("residual {index} is {value} {where_}")
            }
            Failure::CostOverflow => format!("the sum of squared residuals overflows {where_}"),
        }
    }
}

/// p(u) for one parameter: lo + u (hi − lo), or exp(ln lo + u (ln hi − ln lo)); u is
/// clipped to [0, 1], u = 0 and u = 1 give the bounds exactly, and the result is clipped
/// to the bounds against rounding.
pub(super) fn to_physical(p: &Parameter, u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    if u == 0.0 {
        return p.lower;
    }
    if u == 1.0 {
        return p.upper;
    }
    let value = match p.scale {
        ParameterScale::Linear => p.lower + u * (p.upper - p.lower),
        ParameterScale::Logarithmic => {
            let ln_lo = p.lower.ln();
            (ln_lo + u * (p.upper.ln() - ln_lo)).exp()
        }
    };
    value.clamp(p.lower, p.upper)
}

/// u(p) for one parameter (the inverse of [`to_physical`]), clipped to [0, 1].
pub(super) fn to_internal(p: &Parameter, value: f64) -> f64 {
    let u = match p.scale {
        ParameterScale::Linear => (value - p.lower) / (p.upper - p.lower),
        ParameterScale::Logarithmic => {
            let ln_lo = p.lower.ln();
            (value.ln() - ln_lo) / (p.upper.ln() - ln_lo)
        }
    };
    if u.is_nan() {
        0.0
    } else {
        u.clamp(0.0, 1.0)
    }
}

/// dp/du at p: hi − lo, or p (ln hi − ln lo). Positive for a validated parameter.
pub(super) fn dp_du(p: &Parameter, value: f64) -> f64 {
    match p.scale {
        ParameterScale::Linear => p.upper - p.lower,
        ParameterScale::Logarithmic => value * (p.upper.ln() - p.lower.ln()),
    }
}

/// The model with its validated parameters.
pub(super) struct Problem<'a> {
    residuals: &'a dyn Residuals,
    parameters: &'a [Parameter],
    /// Number of residuals.
    pub(super) m: usize,
}

impl<'a> Problem<'a> {
    pub(super) fn new(residuals: &'a dyn Residuals, parameters: &'a [Parameter], m: usize) -> Self {
        Self {
            residuals,
            parameters,
            m,
        }
    }

    /// Number of parameters.
    pub(super) fn n(&self) -> usize {
        self.parameters.len()
    }

    /// The parameters.
    pub(super) fn parameters(&self) -> &[Parameter] {
        self.parameters
    }

    /// Physical parameters at internal point u.
    pub(super) fn physical(&self, u: &[f64]) -> Vec<f64> {
        self.parameters
            .iter()
            .zip(u)
            .map(|(p, &u)| to_physical(p, u))
            .collect()
    }

    /// r(p(u)) into `r`, checked finite; counts one evaluation.
    pub(super) fn residuals_at(
        &self,
        u: &[f64],
        r: &mut [f64],
        evaluations: &mut usize,
    ) -> Result<(), Failure> {
        let p = self.physical(u);
        r.fill(f64::NAN);
        *evaluations += 1;
        self.residuals
            .evaluate(&p, r)
            .map_err(|e| Failure::Model(e.message))?;
        match r.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(Failure::NonFinite {
                index,
                value: r[index],
            }),
            None => Ok(()),
        }
    }

    /// As [`Problem::residuals_at`], returning the cost ½ Σ r².
    pub(super) fn cost_at(
        &self,
        u: &[f64],
        r: &mut [f64],
        evaluations: &mut usize,
    ) -> Result<f64, Failure> {
        self.residuals_at(u, r, evaluations)?;
        let cost = half_sum_of_squares(r);
        if cost.is_finite() {
            Ok(cost)
        } else {
            Err(Failure::CostOverflow)
        }
    }

    /// Difference quotient (r(u + t eⱼ) − r0)/t, column `j` of the Jacobian, for the
    /// first displacement t of `steps` that stays in [0, 1] and evaluates; `central`
    /// pairs (t, −t) use (r(u + t) − r(u − t))/(2t) when both sides evaluate.
    fn difference_column(
        &self,
        u: &[f64],
        r0: &[f64],
        j: usize,
        h: f64,
        central: bool,
        evaluations: &mut usize,
    ) -> Result<Vec<f64>, Failure> {
        let m = self.m;
        let mut point = u.to_vec();
        let mut plus = vec![0.0; m];
        let mut minus = vec![0.0; m];
        let mut last = Failure::Model("no difference step fits in the box".into());
        // Try the full step, then a step 100 times smaller (a model that fails just
        // beside an accepted point).
        for step in [h, 0.01 * h] {
            let mut side = |t: f64, out: &mut [f64], point: &mut Vec<f64>| -> Option<f64> {
                let target = u[j] + t;
                if !(0.0..=1.0).contains(&target) {
                    return None;
                }
                point[j] = target;
                let actual = target - u[j];
                let result = self.residuals_at(point, out, evaluations);
                point[j] = u[j];
                match result {
                    Ok(()) if actual != 0.0 => Some(actual),
                    Ok(()) => None,
                    Err(f) => {
                        last = f;
                        None
                    }
                }
            };
            let forward_first = u[j] + step <= 1.0;
            let (first, second) = if forward_first {
                (step, -step)
            } else {
                (-step, step)
            };
            let t1 = side(first, &mut plus, &mut point);
            let t2 = if central || t1.is_none() {
                side(second, &mut minus, &mut point)
            } else {
                None
            };
            let column: Option<Vec<f64>> = match (t1, t2) {
                (Some(a), Some(b)) => Some(
                    plus.iter()
                        .zip(&minus)
                        .map(|(p, q)| (p - q) / (a - b))
                        .collect(),
                ),
                (Some(a), None) => Some(plus.iter().zip(r0).map(|(p, r)| (p - r) / a).collect()),
                (None, Some(b)) => Some(minus.iter().zip(r0).map(|(q, r)| (q - r) / b).collect()),
                (None, None) => None,
            };
            if let Some(column) = column {
                if let Some(index) = column.iter().position(|v| !v.is_finite()) {
                    last = Failure::NonFinite {
                        index,
                        value: column[index],
                    };
                    continue;
                }
                return Ok(column);
            }
        }
        Err(last)
    }

    /// Jacobian ∂r/∂u (m × n) by forward differences with step h (backward where
    /// u + h > 1, or where the forward point fails).
    pub(super) fn forward_jacobian(
        &self,
        u: &[f64],
        r0: &[f64],
        h: f64,
        evaluations: &mut usize,
    ) -> Result<DMatrix<f64>, (usize, Failure)> {
        self.difference_jacobian(u, r0, h, false, evaluations)
    }

    /// Jacobian ∂r/∂u (m × n) by central differences with step h, one-sided where a side
    /// leaves [0, 1] or fails to evaluate. On failure, the column and the failure.
    pub(super) fn central_jacobian(
        &self,
        u: &[f64],
        r0: &[f64],
        h: f64,
        evaluations: &mut usize,
    ) -> Result<DMatrix<f64>, (usize, Failure)> {
        self.difference_jacobian(u, r0, h, true, evaluations)
    }

    /// The columns of [`Self::difference_column`], forward or central.
    fn difference_jacobian(
        &self,
        u: &[f64],
        r0: &[f64],
        h: f64,
        central: bool,
        evaluations: &mut usize,
    ) -> Result<DMatrix<f64>, (usize, Failure)> {
        let mut jacobian = DMatrix::zeros(self.m, self.n());
        for j in 0..self.n() {
            let column = self
                .difference_column(u, r0, j, h, central, evaluations)
                .map_err(|f| (j, f))?;
            jacobian.set_column(j, &nalgebra::DVector::from_vec(column));
        }
        Ok(jacobian)
    }
}

/// ½ Σ rᵢ².
pub(super) fn half_sum_of_squares(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|v| v * v).sum::<f64>()
}

/// The outcome of one start.
#[derive(Debug, Clone)]
pub(super) struct StartOutcome {
    /// Start point (physical).
    pub(super) initial: Vec<f64>,
    /// Final internal point.
    pub(super) u: Vec<f64>,
    /// Final physical point.
    pub(super) estimates: Vec<f64>,
    /// Residuals at the final point (empty if the start failed).
    pub(super) residuals: Vec<f64>,
    /// Final cost (+∞ if the start failed).
    pub(super) cost: f64,
    /// Why it stopped; `None` if the start point failed.
    pub(super) termination: Option<Termination>,
    /// Iterations.
    pub(super) iterations: usize,
    /// Residual evaluations.
    pub(super) evaluations: usize,
    /// The start-point failure.
    pub(super) error: Option<String>,
}

impl StartOutcome {
    /// The public report.
    pub(super) fn report(&self) -> StartReport {
        StartReport {
            initial: self.initial.clone(),
            estimates: self.estimates.clone(),
            cost: self.cost,
            termination: self.termination,
            iterations: self.iterations,
            error: self.error.clone(),
        }
    }
}

/// The damped step of one iteration, from the SVD of the column-scaled Jacobian of the
/// free variables J̃ = J_F D_F^{−½} = U Σ Vᵀ:
/// δ_F = −D_F^{−½} Σₖ σₖ/(σₖ² + μ) (uₖᵀ r) vₖ, which solves (JᵀJ + μD) δ = −Jᵀr on the
/// free variables (the fixed ones do not move).
struct DampedStep {
    free: Vec<usize>,
    scale: Vec<f64>,
    sigma: Vec<f64>,
    /// Uᵀ r.
    projection: Vec<f64>,
    /// Vᵀ (k × k).
    v_t: DMatrix<f64>,
    /// Singular values at or below this are treated as zero (the pseudo-inverse cutoff
    /// max(m, k) ε σ_max), so that rounding-level singular values of a rank-deficient
    /// Jacobian cannot produce a large step along a direction the model ignores.
    cutoff: f64,
}

impl DampedStep {
    fn new(jacobian: &DMatrix<f64>, r: &[f64], free: Vec<usize>, d: &[f64]) -> Option<Self> {
        let m = jacobian.nrows();
        let scale: Vec<f64> = free
            .iter()
            .map(|&i| if d[i] > 0.0 { d[i].sqrt() } else { 1.0 })
            .collect();
        let scaled = DMatrix::from_fn(m, free.len(), |row, c| jacobian[(row, free[c])] / scale[c]);
        let svd = SVD::try_new(scaled, true, true, f64::EPSILON, SVD_MAX_ITERATIONS)?;
        let u = svd.u?;
        let v_t = svd.v_t?;
        let sigma: Vec<f64> = svd.singular_values.iter().copied().collect();
        let projection: Vec<f64> = (0..sigma.len())
            .map(|k| u.column(k).iter().zip(r).map(|(a, b)| a * b).sum())
            .collect();
        let sigma_max = sigma.iter().fold(0.0_f64, |a, &b| a.max(b));
        let cutoff = m.max(free.len()) as f64 * f64::EPSILON * sigma_max;
        Some(Self {
            free,
            scale,
            sigma,
            projection,
            v_t,
            cutoff,
        })
    }

    fn sigma_max(&self) -> f64 {
        self.sigma.iter().fold(0.0_f64, |a, &b| a.max(b))
    }

    /// The step δ (n entries, zero for the fixed variables) for damping μ.
    fn step(&self, mu: f64, n: usize) -> Vec<f64> {
        let mut scaled = vec![0.0; self.free.len()];
        for (k, (&s, &b)) in self.sigma.iter().zip(&self.projection).enumerate() {
            if s <= self.cutoff {
                continue;
            }
            let coefficient = -s / (s * s + mu) * b;
            for (c, value) in scaled.iter_mut().enumerate() {
                *value += coefficient * self.v_t[(k, c)];
            }
        }
        let mut delta = vec![0.0; n];
        for ((&i, &s), &v) in self.free.iter().zip(&self.scale).zip(&scaled) {
            delta[i] = v / s;
        }
        delta
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Run one start from internal point `u0` (clipped to [0, 1]ⁿ).
pub(super) fn run_start(problem: &Problem<'_>, u0: &[f64], options: &FitOptions) -> StartOutcome {
    let n = problem.n();
    let m = problem.m;
    let mut evaluations = 0;
    let mut u: Vec<f64> = u0.iter().map(|v| v.clamp(0.0, 1.0)).collect();
    let initial = problem.physical(&u);
    let mut r = vec![0.0; m];
    let mut cost = match problem.cost_at(&u, &mut r, &mut evaluations) {
        Ok(cost) => cost,
        Err(failure) => {
            return StartOutcome {
                estimates: initial.clone(),
                initial,
                u,
                residuals: Vec::new(),
                cost: f64::INFINITY,
                termination: None,
                iterations: 0,
                evaluations,
                error: Some(failure.message("at the start point")),
            }
        }
    };
    let mut mu: Option<f64> = None;
    let mut nu = 2.0;
    let mut d = vec![0.0_f64; n];
    let mut iterations = 0;
    let mut trial_u = vec![0.0; n];
    let mut trial_r = vec![0.0; m];
    let mut js = vec![0.0; m];
    let termination = 'outer: loop {
        if iterations >= options.max_iterations {
            break Termination::MaxIterations;
        }
        let Ok(jacobian) =
            problem.forward_jacobian(&u, &r, options.difference_step, &mut evaluations)
        else {
            break Termination::Stalled;
        };
        iterations += 1;
        // g = Jᵀ r, the gradient of the cost in u.
        let g: Vec<f64> = (0..n)
            .map(|j| jacobian.column(j).iter().zip(&r).map(|(a, b)| a * b).sum())
            .collect();
        let projected_gradient = u
            .iter()
            .zip(&g)
            .map(|(&ui, &gi)| ((ui - gi).clamp(0.0, 1.0) - ui).abs())
            .fold(0.0_f64, f64::max);
        if projected_gradient <= options.gradient_tolerance * cost {
            break Termination::GradientConverged;
        }
        // Fix the variables at a bound whose descent direction leaves the box.
        let free: Vec<usize> = (0..n)
            .filter(|&i| !((u[i] <= 0.0 && g[i] > 0.0) || (u[i] >= 1.0 && g[i] < 0.0)))
            .collect();
        if free.is_empty() {
            break Termination::GradientConverged;
        }
        // Moré's scaling: D = diag of the largest squared column norms so far.
        for (j, dj) in d.iter_mut().enumerate() {
            let norm2: f64 = jacobian.column(j).iter().map(|v| v * v).sum();
            if norm2.is_finite() {
                *dj = dj.max(norm2);
            }
        }
        let Some(solver) = DampedStep::new(&jacobian, &r, free, &d) else {
            break Termination::Stalled;
        };
        let sigma_max = solver.sigma_max();
        let mut damping = match mu {
            Some(mu) => mu,
            None => {
                let largest_diagonal = solver
                    .free
                    .iter()
                    .map(|&i| {
                        let norm2: f64 = jacobian.column(i).iter().map(|v| v * v).sum();
                        let s = if d[i] > 0.0 { d[i] } else { 1.0 };
                        norm2 / s
                    })
                    .fold(0.0_f64, f64::max);
                let start = INITIAL_DAMPING * largest_diagonal;
                if start > 0.0 {
                    start
                } else {
                    INITIAL_DAMPING
                }
            }
        };
        loop {
            // Floor: below ε σ_max² the damping no longer changes the step in floating
            // point, and Nielsen's decrease would otherwise underflow it.
            damping = damping.max(f64::EPSILON * sigma_max * sigma_max);
            let delta = solver.step(damping, n);
            let small = norm(&delta) <= options.step_tolerance;
            for ((t, &ui), &di) in trial_u.iter_mut().zip(&u).zip(&delta) {
                *t = (ui + di).clamp(0.0, 1.0);
            }
            let s: Vec<f64> = trial_u.iter().zip(&u).map(|(a, b)| a - b).collect();
            let s_norm = norm(&s);
            // Predicted reduction of the linear model: c − ½‖r + J s‖² = −(rᵀJs + ½‖Js‖²).
            for (i, value) in js.iter_mut().enumerate() {
                *value = (0..n).map(|j| jacobian[(i, j)] * s[j]).sum();
            }
            let predicted =
                -(r.iter().zip(&js).map(|(a, b)| a * b).sum::<f64>() + half_sum_of_squares(&js));
            let mut model_failed = false;
            if s_norm > 0.0 && predicted > 0.0 {
                match problem.cost_at(&trial_u, &mut trial_r, &mut evaluations) {
                    Ok(new_cost) => {
                        let actual = cost - new_cost;
                        let ratio = actual / predicted;
                        if ratio > ACCEPT_RATIO {
                            let relative_actual = actual / cost;
                            let relative_predicted = predicted / cost;
                            std::mem::swap(&mut u, &mut trial_u);
                            std::mem::swap(&mut r, &mut trial_r);
                            cost = new_cost;
                            let factor = 1.0 - (2.0 * ratio - 1.0).powi(3);
                            mu = Some(damping * factor.max(1.0 / 3.0));
                            nu = 2.0;
                            if relative_actual <= options.cost_tolerance
                                && relative_predicted <= options.cost_tolerance
                            {
                                break 'outer Termination::CostConverged;
                            }
                            if s_norm <= options.step_tolerance {
                                break 'outer Termination::StepConverged;
                            }
                            continue 'outer;
                        }
                    }
                    Err(_) => model_failed = true,
                }
            }
            // Rejected.
            if small {
                break 'outer if model_failed {
                    Termination::Stalled
                } else {
                    Termination::StepConverged
                };
            }
            damping *= nu;
            nu *= 2.0;
            if !(damping < MAX_DAMPING) {
                break 'outer Termination::Stalled;
            }
        }
    };
    StartOutcome {
        initial,
        estimates: problem.physical(&u),
        u,
        residuals: r,
        cost,
        termination: Some(termination),
        iterations,
        evaluations,
        error: None,
    }
}
