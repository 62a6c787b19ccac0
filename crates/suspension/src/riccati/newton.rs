//! Newton's method for the CARE: refinement with exact line search (Benner & Byers 1998,
//! "An exact line search method for solving generalized continuous-time algebraic
//! Riccati equations", IEEE TAC 43(1)) and Kleinman's (1968) iteration as the thesis
//! used it (Appendix 3).
//!
//! Newton step at X: with Ac = A − G X and R(X) = AᵀX + XA − XGX + Q, solve
//! Acᵀ N + N Ac + R(X) = 0. Then R(X + tN) = (1 − t) R(X) − t² N G N exactly, and t is
//! the minimiser of ‖(1 − t) R − t² V‖_F² on [0, 2] (V = N G N): a quartic whose
//! derivative is a cubic; its minimiser is found by sampling [0, 2] and polishing each
//! sample with Newton's method on f'. Kleinman's iteration is the same step with t = 1 written for the gain:
//! (A − BK)ᵀ X + X (A − BK) + Q + Kᵀ R K = 0, K ← R⁻¹ Bᵀ X.

use nalgebra::DMatrix;

use super::{CareError, KleinmanIterate, KleinmanStop};
use crate::linalg::{
    self,
    lyapunov::{solve_lyapunov, LyapunovSolver},
};

/// The CARE data in the form the refinement uses: the quadratic term is always
/// evaluated as (L⁻¹BᵀX)ᵀ(L⁻¹BᵀX) with R = L Lᵀ, never through an explicitly formed
/// G = B R⁻¹ Bᵀ, whose rounding error grows with cond(R) (CAREX 2.2: cond(R) = 4e8).
pub(crate) struct RefinementData<'a> {
    pub(crate) a: &'a DMatrix<f64>,
    pub(crate) b: &'a DMatrix<f64>,
    pub(crate) q: &'a DMatrix<f64>,
    pub(crate) r_chol: &'a nalgebra::Cholesky<f64, nalgebra::Dyn>,
}

impl RefinementData<'_> {
    /// L⁻¹ Bᵀ M.
    fn whitened(&self, m: &DMatrix<f64>) -> DMatrix<f64> {
        let mut w = self.b.transpose() * m;
        self.r_chol.l_dirty().solve_lower_triangular_mut(&mut w);
        w
    }

    /// R(X) = AᵀX + XA − XBR⁻¹BᵀX + Q (symmetrised) and W = L⁻¹BᵀX.
    fn residual(&self, x: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
        let xa = x * self.a;
        let w = self.whitened(x);
        let r = &xa + xa.transpose() - w.transpose() * &w + self.q;
        (linalg::symmetric_part(&r), w)
    }
}

/// Minimiser on [0, 2] of f(t) = ‖(1 − t) R − t² V‖_F² given α = ‖R‖², β = ⟨R, V⟩,
/// γ = ‖V‖²: f(t) = α(1 − t)² − 2β(1 − t)t² + γt⁴.
fn line_search_step(alpha: f64, beta: f64, gamma: f64) -> f64 {
    let f = |t: f64| alpha * (1.0 - t).powi(2) - 2.0 * beta * (1.0 - t) * t * t + gamma * t.powi(4);
    // f'(t)/2 = −α(1 − t) − β(2t − 3t²) + 2γ t³ : cubic; sample densely and polish with
    // Newton on f' (f is a smooth quartic, at most two local minima on [0, 2]).
    let df = |t: f64| -alpha * (1.0 - t) - beta * (2.0 * t - 3.0 * t * t) + 2.0 * gamma * t.powi(3);
    let d2f = |t: f64| alpha - beta * (2.0 - 6.0 * t) + 6.0 * gamma * t * t;
    let mut best_t = 1.0;
    let mut best_f = f(1.0);
    let samples = 64;
    for k in 0..=samples {
        let mut t = 2.0 * k as f64 / samples as f64;
        for _ in 0..8 {
            let h = d2f(t);
            if h <= 0.0 {
                break;
            }
            let tn = (t - df(t) / h).clamp(0.0, 2.0);
            if (tn - t).abs() < 1e-15 {
                t = tn;
                break;
            }
            t = tn;
        }
        let v = f(t);
        if v < best_f {
            best_f = v;
            best_t = t;
        }
    }
    best_t
}

/// Relative change of X since the closed loop was factorised beyond which a slow chord
/// step is blamed on the stale operator rather than on rounding: the contraction factor
/// of the chord method is about ‖G‖‖ΔX‖/sep(Ac), negligible while ‖ΔX‖/‖X‖ ≤ 1e−8 for
/// any problem whose solution is accurate to more than eight digits.
const STALE_OPERATOR_CHANGE: f64 = 1e-8;

/// Newton refinement with exact line search from a (nearly) stabilising X. Returns the
/// iterate with the smallest residual and the number of steps taken.
pub(crate) fn refine(
    data: &RefinementData<'_>,
    x0: DMatrix<f64>,
    max_steps: usize,
) -> (DMatrix<f64>, usize) {
    let mut x = x0;
    let (mut r, mut w) = data.residual(&x);
    let mut r_norm = r.norm();
    let mut steps = 0;
    // The Schur form of the closed loop is computed once, at the starting X, and reused
    // (the chord, or simplified Newton, method): the direct method's X is accurate to
    // far better than the closed loop's separation, so the frozen operator contracts the
    // error by a factor ‖G ΔX‖/sep(Ac) ≪ 1 per step at a ninth of the cost. If a frozen
    // step gains less than a factor 2 although X has moved by more than
    // `STALE_OPERATOR_CHANGE` since the factorisation, the operator is stale and is
    // refreshed (a full Newton step); otherwise the stall is rounding, and refinement
    // stops.
    let closed_loop = |w: &DMatrix<f64>| {
        // Ac = A − B R⁻¹ Bᵀ X = A − B L⁻ᵀ W.
        let mut k = w.clone();
        data.r_chol.l_dirty().tr_solve_lower_triangular_mut(&mut k);
        data.a - data.b * k
    };
    let Ok(mut operator) = LyapunovSolver::new(&closed_loop(&w)) else {
        return (x, 0);
    };
    let mut x_at_operator = x.clone();
    let mut budget = max_steps;
    // Steps are taken while they reduce the residual; the first step that does not (the
    // rounding level has been reached) is discarded.
    while budget > 0 {
        budget -= 1;
        if r_norm == 0.0 {
            break;
        }
        let Ok(step) = operator.solve(&r) else {
            break;
        };
        // V = N G N = (L⁻¹BᵀN)ᵀ (L⁻¹BᵀN).
        let wn = data.whitened(&step);
        let v = wn.transpose() * wn;
        let alpha = r_norm * r_norm;
        let beta = r.dot(&v);
        let gamma = v.norm_squared();
        let t = line_search_step(alpha, beta, gamma);
        let x_new = linalg::symmetric_part(&(&x + &step * t));
        let (r_new, w_new) = data.residual(&x_new);
        let r_new_norm = r_new.norm();
        if !(r_new_norm < r_norm) || !r_new_norm.is_finite() {
            break;
        }
        steps += 1;
        let improvement = r_new_norm / r_norm;
        x = x_new;
        r = r_new;
        w = w_new;
        r_norm = r_new_norm;
        // Less than a factor 2 gained: either rounding dominates, or the frozen operator
        // has gone stale. Refresh it (a full Newton step) once; stop if already fresh.
        if improvement > 0.5 {
            let moved = (&x - &x_at_operator).norm();
            if !(moved > STALE_OPERATOR_CHANGE * x.norm()) {
                break;
            }
            match LyapunovSolver::new(&closed_loop(&w)) {
                Ok(fresh) => operator = fresh,
                Err(_) => break,
            }
            x_at_operator = x.clone();
        }
    }
    (x, steps)
}

/// Outcome of Kleinman's iteration.
pub(crate) struct KleinmanOutcome {
    pub(crate) x: DMatrix<f64>,
    pub(crate) iterations: usize,
    pub(crate) iterates: Vec<KleinmanIterate>,
}

/// Kleinman's iteration (thesis Appendix 3) from the stabilising gain `k0` (u = −K0 x).
///
/// Stops by `stop` (the thesis's absolute test or a relative one), after which X is
/// recomputed for the last gain.
#[allow(clippy::too_many_arguments)]
pub(crate) fn kleinman(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    r_chol: &nalgebra::Cholesky<f64, nalgebra::Dyn>,
    k0: DMatrix<f64>,
    stop: KleinmanStop,
    max_iterations: usize,
) -> Result<KleinmanOutcome, CareError> {
    let mut k = k0;
    let mut iterates = Vec::new();
    let mut norm_sq = k.norm_squared();
    for it in 0..max_iterations {
        let ac = a - b * &k;
        let poles = linalg::eigenvalues(&ac).ok_or(CareError::NoConvergence {
            method: "Kleinman iteration",
            detail: "eigenvalues of the closed loop could not be computed".into(),
        })?;
        iterates.push(KleinmanIterate {
            gain: k.clone(),
            gain_norm_squared: norm_sq,
            closed_loop_poles: poles.clone(),
        });
        if let Some(p) = poles.iter().find(|p| !(p.re < 0.0)) {
            return if it == 0 {
                // A gain that dwarfs A leaves its slow closed-loop eigenvalues at the
                // rounding level of the fast ones: say so rather than "not stabilising".
                let closed_loop_norm = linalg::frobenius_norm(&ac);
                let rounding_level = 1e3 * (a.nrows() as f64) * f64::EPSILON * closed_loop_norm;
                let bk = linalg::frobenius_norm(&(b * &k));
                if p.re.abs() <= rounding_level && bk > 1e8 * linalg::frobenius_norm(a) {
                    Err(CareError::InitialGainTooLarge {
                        re: p.re,
                        im: p.im,
                        closed_loop_norm,
                        rounding_level,
                    })
                } else {
                    Err(CareError::InitialGainNotStabilising { re: p.re, im: p.im })
                }
            } else {
                Err(CareError::NoConvergence {
                    method: "Kleinman iteration",
                    detail: format!(
                        "iterate {it} lost stability (closed-loop eigenvalue {:e} {:+e}j)",
                        p.re, p.im
                    ),
                })
            };
        }
        let rhs = q + k.transpose() * r * &k;
        let x = solve_lyapunov(&ac, &rhs)?;
        let k_new = r_chol.solve(&(b.transpose() * &x));
        let new_norm_sq = k_new.norm_squared();
        if !new_norm_sq.is_finite() {
            return Err(CareError::NoConvergence {
                method: "Kleinman iteration",
                detail: format!("iterate {} is not finite", it + 1),
            });
        }
        let change = (new_norm_sq - norm_sq).abs();
        k = k_new;
        norm_sq = new_norm_sq;
        if stop.is_met(change, new_norm_sq) {
            // The thesis's test has passed; X is then taken as the Lyapunov solution of
            // the last gain (one more solve), so that X and K belong together.
            let ac = a - b * &k;
            let poles = linalg::eigenvalues(&ac).unwrap_or_default();
            let x = match poles.iter().all(|p| p.re < 0.0) {
                true => solve_lyapunov(&ac, &(q + k.transpose() * r * &k))?,
                false => x,
            };
            iterates.push(KleinmanIterate {
                gain: k.clone(),
                gain_norm_squared: norm_sq,
                closed_loop_poles: poles,
            });
            return Ok(KleinmanOutcome {
                x,
                iterations: it + 2,
                iterates,
            });
        }
    }
    Err(CareError::NoConvergence {
        method: "Kleinman iteration",
        detail: format!(
            "the stopping test {stop:?} is not met after {max_iterations} iterations (‖K‖² = {norm_sq:e})"
        ),
    })
}
