//! Linearised statistics of the estimates: covariance, standard errors, confidence
//! intervals, correlations, and the identifiability diagnostics (see the parent module).

use nalgebra::linalg::SVD;
use nalgebra::DMatrix;

use super::levenberg_marquardt::{dp_du, Failure, Problem, StartOutcome, SVD_MAX_ITERATIONS};
use super::{student_t_quantile, FitError, FitOptions, Identifiability, ParameterScale};

/// A column whose norm is at most this times the largest has no sensitivity.
const NO_SENSITIVITY: f64 = 1e-10;

/// A singular value below this times the largest makes JᵀJ numerically singular: ten
/// thousand times the ~1e−12 relative noise of a central-difference Jacobian with the
/// default step (rounding ε/h ≈ 2e−10 of each entry, truncation O(h²)), and far below
/// the conditioning of any parameter set the data determine.
const RANK_DEFICIENT: f64 = 1e-8;

/// A parameter whose component in a rank-deficient direction (unit vector, column-scaled
/// coordinates) exceeds this is not identifiable. Components of parameters that do not
/// take part are at the noise level of the singular vector (~1e−10 / gap).
const SIGNIFICANT_COMPONENT: f64 = 1e-4;

/// |correlation| above this is reported as [`Identifiability::StronglyCorrelated`].
const STRONG_CORRELATION: f64 = 0.99;

/// The statistics of [`super::Fit`].
pub(super) struct Statistics {
    pub(super) standard_errors: Vec<Option<f64>>,
    pub(super) confidence_intervals: Vec<Option<(f64, f64)>>,
    pub(super) correlation: Vec<Vec<f64>>,
    pub(super) identifiability: Vec<Identifiability>,
    pub(super) condition_number: f64,
    pub(super) combinations: Vec<DeterminedCombination>,
}

/// The share of the least-determined direction's squared norm that two parameters must
/// carry for it to be read as their combination (the rest on other parameters).
const PAIR_SHARE: f64 = 0.99;

/// A combination a·b^β of two logarithmic parameters that the data determine although a
/// and b separately are not (strongly correlated or rank deficient): the exponent makes
/// ln a + β ln b orthogonal to the least-determined direction, and its standard error is
/// the linearised one over the other directions (the pseudo-inverse), so it does not
/// inherit the huge variances of a and b.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct DeterminedCombination {
    /// Index of a.
    pub first: usize,
    /// Index of b.
    pub second: usize,
    /// β (dimensionless; 1 for a product, −1 for a ratio).
    pub exponent: f64,
    /// a·b^β at the estimates (in the units of a times those of b to the β).
    pub value: f64,
    /// Standard error of ln(a·b^β), i.e. the relative standard error of the value
    /// (dimensionless).
    pub relative_standard_error: f64,
    /// value·exp(±t·relative_standard_error), the interval at the fit's confidence level.
    pub confidence_interval: (f64, f64),
}

/// Euclidean norm without overflow or underflow (scaled by the largest entry).
fn stable_norm<'a>(values: impl Iterator<Item = &'a f64> + Clone) -> f64 {
    let largest = values.clone().fold(0.0_f64, |m, v| m.max(v.abs()));
    if !(largest > 0.0) || !largest.is_finite() {
        return largest;
    }
    largest * values.map(|v| (v / largest).powi(2)).sum::<f64>().sqrt()
}

fn jacobian_error(problem: &Problem<'_>, column: usize, failure: Failure) -> FitError {
    match failure {
        Failure::NonFinite { index, value } => FitError::NonFiniteResidual { index, value },
        other => FitError::AllStartsFailed {
            message: format!(
                "the best start converged, but {} so the Jacobian for {} cannot be formed there",
                other.message("on both sides of the estimate"),
                problem.parameters()[column].name
            ),
        },
    }
}

/// Statistics at the chosen start's estimate.
pub(super) fn compute(
    problem: &Problem<'_>,
    chosen: &StartOutcome,
    options: &FitOptions,
    evaluations: &mut usize,
) -> Result<Statistics, FitError> {
    let n = problem.n();
    let m = problem.m;
    let dof = m - n;
    let jacobian_u = problem
        .central_jacobian(
            &chosen.u,
            &chosen.residuals,
            options.difference_step,
            evaluations,
        )
        .map_err(|(column, failure)| jacobian_error(problem, column, failure))?;
    // Physical Jacobian column norms: ‖∂r/∂pⱼ‖ = ‖∂r/∂uⱼ‖ / (dp/du)ⱼ.
    let norms_u: Vec<f64> = (0..n)
        .map(|j| stable_norm(jacobian_u.column(j).iter()))
        .collect();
    let norms_p: Vec<f64> = (0..n)
        .map(|j| norms_u[j] / dp_du(&problem.parameters()[j], chosen.estimates[j]))
        .collect();
    let largest = norms_p.iter().fold(0.0_f64, |a, &b| a.max(b));
    let insensitive: Vec<bool> = norms_p
        .iter()
        .map(|&c| !(c > NO_SENSITIVITY * largest) || !(c > 0.0))
        .collect();
    let sensitive: Vec<usize> = (0..n).filter(|&j| !insensitive[j]).collect();
    let mut identifiability: Vec<Identifiability> = (0..n)
        .filter(|&j| insensitive[j])
        .map(|parameter| Identifiability::NoSensitivity { parameter })
        .collect();

    let mut standard_errors = vec![None; n];
    let mut confidence_intervals = vec![None; n];
    let mut correlation = vec![vec![f64::NAN; n]; n];
    let undetermined = Statistics {
        standard_errors: vec![None; n],
        confidence_intervals: vec![None; n],
        correlation: vec![vec![f64::NAN; n]; n],
        identifiability: identifiability.clone(),
        condition_number: f64::INFINITY,
        combinations: Vec::new(),
    };
    if sensitive.is_empty() {
        return Ok(undetermined);
    }
    // J_s = J_p C⁻¹ with unit columns; in u: column j of J_u divided by its norm.
    let k = sensitive.len();
    let scaled = DMatrix::from_fn(m, k, |i, c| {
        let j = sensitive[c];
        jacobian_u[(i, j)] / norms_u[j]
    });
    let Some(svd) = SVD::try_new(scaled, false, true, f64::EPSILON, SVD_MAX_ITERATIONS) else {
        return Ok(Statistics {
            condition_number: f64::NAN,
            ..undetermined
        });
    };
    let Some(v_t) = svd.v_t else {
        return Ok(Statistics {
            condition_number: f64::NAN,
            ..undetermined
        });
    };
    let sigma: Vec<f64> = svd.singular_values.iter().copied().collect();
    let sigma_max = sigma.iter().fold(0.0_f64, |a, &b| a.max(b));
    let sigma_min = sigma.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    let condition_number = if identifiability.is_empty() && sigma_min > 0.0 {
        sigma_max / sigma_min
    } else {
        f64::INFINITY
    };

    // Rank-deficient directions, smallest singular value first.
    let mut order: Vec<usize> = (0..sigma.len()).collect();
    order.sort_by(|&a, &b| sigma[a].total_cmp(&sigma[b]));
    let mut identifiable: Vec<bool> = insensitive.iter().map(|&x| !x).collect();
    let mut retained = vec![true; sigma.len()];
    for &i in &order {
        if !(sigma[i] < RANK_DEFICIENT * sigma_max) {
            continue;
        }
        retained[i] = false;
        // Column-scaled ζ = C δp; δuⱼ = ζⱼ / ‖∂r/∂uⱼ‖.
        let mut direction = vec![0.0; n];
        for (c, &j) in sensitive.iter().enumerate() {
            let zeta = v_t[(i, c)];
            if zeta.abs() > SIGNIFICANT_COMPONENT {
                identifiable[j] = false;
            }
            direction[j] = zeta / norms_u[j];
        }
        let length = stable_norm(direction.iter());
        let largest_component =
            direction
                .iter()
                .copied()
                .fold(0.0_f64, |a, b| if b.abs() > a.abs() { b } else { a });
        let sign = if largest_component < 0.0 { -1.0 } else { 1.0 };
        if length > 0.0 && length.is_finite() {
            for v in &mut direction {
                *v *= sign / length;
            }
        }
        identifiability.push(Identifiability::RankDeficient {
            direction,
            condition_number: if sigma[i] > 0.0 {
                sigma_max / sigma[i]
            } else {
                f64::INFINITY
            },
        });
    }

    // Cov_ζ = V_r Σ_r⁻² V_rᵀ over the retained singular values (unit s²).
    let mut covariance = vec![vec![0.0; k]; k];
    for (i, &s) in sigma.iter().enumerate() {
        if !retained[i] {
            continue;
        }
        let w = 1.0 / (s * s);
        for (a, row) in covariance.iter_mut().enumerate() {
            for (b, value) in row.iter_mut().enumerate() {
                *value += w * v_t[(i, a)] * v_t[(i, b)];
            }
        }
    }
    let s2 = 2.0 * chosen.cost / dof as f64;
    let t = student_t_quantile(0.5 * (1.0 + options.confidence_level), dof as f64);
    for (a, &j) in sensitive.iter().enumerate() {
        if !identifiable[j] {
            continue;
        }
        let scale_p = norms_p[j];
        let se = (s2 * covariance[a][a]).sqrt() / scale_p;
        if se.is_finite() {
            standard_errors[j] = Some(se);
            let p = chosen.estimates[j];
            let interval = match problem.parameters()[j].scale {
                ParameterScale::Linear => (p - t * se, p + t * se),
                // The Wald interval in ln p, the coordinate the fit moved in: by the
                // delta method se(ln p) = se/p, so ln p ± t·se/p. Positive, and
                // symmetric in ratio about p (lo·hi = p²).
                ParameterScale::Logarithmic => {
                    let factor = (t * se / p).exp();
                    (p / factor, p * factor)
                }
            };
            if interval.0.is_finite() && interval.1.is_finite() {
                confidence_intervals[j] = Some(interval);
            }
        }
    }
    for (a, &i) in sensitive.iter().enumerate() {
        for (b, &j) in sensitive.iter().enumerate() {
            if standard_errors[i].is_some() && standard_errors[j].is_some() {
                let rho = covariance[a][b] / (covariance[a][a] * covariance[b][b]).sqrt();
                correlation[i][j] = if i == j { 1.0 } else { rho.clamp(-1.0, 1.0) };
            }
        }
    }
    for (i, row) in correlation.iter().enumerate() {
        for (j, &rho) in row.iter().enumerate().skip(i + 1) {
            if rho.abs() > STRONG_CORRELATION {
                identifiability.push(Identifiability::StronglyCorrelated {
                    first: i,
                    second: j,
                    correlation: rho,
                });
            }
        }
    }
    // Only where a pair is flagged (strongly correlated or rank deficient).
    let combinations = if identifiability
        .iter()
        .any(|d| !matches!(d, Identifiability::NoSensitivity { .. }))
    {
        determined_pair(problem, chosen, &sensitive, &norms_u, &sigma, &v_t, s2, t)
            .into_iter()
            .collect()
    } else {
        Vec::new()
    };
    Ok(Statistics {
        standard_errors,
        confidence_intervals,
        correlation,
        identifiability,
        condition_number,
        combinations,
    })
}

/// The [`DeterminedCombination`] of the least-determined direction, when two logarithmic
/// parameters carry it (module documentation of [`DeterminedCombination`]).
///
/// In the column-scaled coordinates ζ of the SVD, δ ln pⱼ = Dⱼ ζⱼ with
/// Dⱼ = ln(hiⱼ/loⱼ)/‖∂r/∂uⱼ‖. Along the least-determined singular vector v, ln a + β ln b
/// is unchanged when D_a v_a + β D_b v_b = 0; its gradient g = (D_a, β D_b) is then
/// orthogonal to v, and var = s² Σ_{i ≠ min} (g·vᵢ)²/σᵢ² is computed without the
/// cancellation that the full covariance of a and b would suffer.
#[allow(clippy::too_many_arguments)]
fn determined_pair(
    problem: &Problem<'_>,
    chosen: &StartOutcome,
    sensitive: &[usize],
    norms_u: &[f64],
    sigma: &[f64],
    v_t: &DMatrix<f64>,
    s2: f64,
    t: f64,
) -> Option<DeterminedCombination> {
    let k = sensitive.len();
    if k < 2 {
        return None;
    }
    let weakest = (0..sigma.len()).min_by(|&a, &b| sigma[a].total_cmp(&sigma[b]))?;
    let v: Vec<f64> = (0..k).map(|c| v_t[(weakest, c)]).collect();
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&a, &b| v[b].abs().total_cmp(&v[a].abs()));
    let (ca, cb) = (order[0].min(order[1]), order[0].max(order[1]));
    if !(v[ca] * v[ca] + v[cb] * v[cb] >= PAIR_SHARE) {
        return None;
    }
    let parameters = problem.parameters();
    let (ja, jb) = (sensitive[ca], sensitive[cb]);
    let log_scale = |j: usize| {
        let p = &parameters[j];
        (p.scale == ParameterScale::Logarithmic).then(|| (p.upper / p.lower).ln() / norms_u[j])
    };
    let (d_a, d_b) = (log_scale(ja)?, log_scale(jb)?);
    let exponent = -d_a * v[ca] / (d_b * v[cb]);
    let mut g = vec![0.0; k];
    g[ca] = d_a;
    g[cb] = exponent * d_b;
    let variance: f64 = (0..sigma.len())
        .filter(|&i| i != weakest)
        .map(|i| {
            let projection: f64 = (0..k).map(|c| g[c] * v_t[(i, c)]).sum();
            projection * projection / (sigma[i] * sigma[i])
        })
        .sum::<f64>()
        * s2;
    let relative_standard_error = variance.sqrt();
    let (a, b) = (chosen.estimates[ja], chosen.estimates[jb]);
    let value = (a.ln() + exponent * b.ln()).exp();
    let factor = (t * relative_standard_error).exp();
    let interval = (value / factor, value * factor);
    [
        exponent,
        value,
        relative_standard_error,
        interval.0,
        interval.1,
    ]
    .iter()
    .all(|x| x.is_finite())
    .then_some(DeterminedCombination {
        first: ja,
        second: jb,
        exponent,
        value,
        relative_standard_error,
        confidence_interval: interval,
    })
}
