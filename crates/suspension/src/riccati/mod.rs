//! Continuous-time algebraic Riccati equation (CARE)
//!
//! ```text
//!     Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0
//! ```
//!
//! solved for the symmetric stabilising solution X (all eigenvalues of A − B R⁻¹ Bᵀ X in
//! the open left half plane). Two methods:
//!
//! * [`CareMethod::Direct`]: symplectic balancing and norm scaling of the Hamiltonian,
//!   the scaled Newton iteration for the matrix sign function (Byers 1987; Kenney & Laub
//!   1995, determinantal scaling), then Newton refinement with exact line search
//!   (Benner & Byers 1998) on the original equation.
//! * [`CareMethod::Kleinman`]: Kleinman's (1968) iteration as the thesis used it
//!   (Appendix 3): from a stabilising gain, one Lyapunov solve per step, stop when the
//!   change of ‖K‖² is below a tolerance; every iterate's closed-loop eigenvalues are
//!   recorded.
//!
//! Conventions: the returned gain is `K = R⁻¹ Bᵀ X`, so the optimal control is
//! `u = −K x`. (The thesis writes `u = +K x` with `K = −R⁻¹ bᵀ P`; the LQR design module
//! converts.)

// Benchmark data (the CAREX collection), used by the tests and benchmarks of
// `solve_care`; not part of the suspension API. Its own doc says so.
pub mod carex;
mod checks;
mod newton;
mod scaling;
mod sign;

use nalgebra::{Complex, DMatrix};

pub use checks::CareError;

/// Which algorithm computes the stabilising solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum CareMethod {
    /// Balanced, scaled matrix-sign-function method followed by Newton refinement.
    #[default]
    Direct,
    /// Kleinman's iteration (thesis Appendix 3) from a stabilising initial gain.
    Kleinman,
}

/// Options of [`solve_care`].
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CareOptions {
    /// Algorithm.
    pub method: CareMethod,
    /// Apply symplectic balancing and norm scaling before the direct method.
    pub balance: bool,
    /// Maximum Newton refinement steps after the direct method (0 disables refinement).
    pub max_refinement_steps: usize,
    /// Kleinman only: stabilising initial gain K0 (m × n, convention `u = −K0 x`).
    /// `None` lets the toolkit find one.
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::optional_matrix"),
        schemars(with = "Option<Vec<Vec<f64>>>")
    )]
    pub initial_gain: Option<DMatrix<f64>>,
    /// Kleinman only: when to stop.
    pub kleinman_stop: KleinmanStop,
    /// Kleinman only: maximum number of iterations.
    pub kleinman_max_iterations: usize,
}

impl Default for CareOptions {
    fn default() -> Self {
        Self {
            method: CareMethod::Direct,
            balance: true,
            max_refinement_steps: 10,
            initial_gain: None,
            kleinman_stop: KleinmanStop::default(),
            kleinman_max_iterations: 100,
        }
    }
}

/// Stopping test of Kleinman's iteration, on the change of the squared Frobenius norm
/// of the gain between two iterates, Δ = |‖K_{k+1}‖_F² − ‖K_k‖_F²|.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "kind", content = "tolerance", rename_all = "kebab-case")
)]
pub enum KleinmanStop {
    /// Δ ≤ tol · ‖K_{k+1}‖_F²: scale-free; the default (tol = 1e−10).
    Relative(f64),
    /// Δ ≤ tol in the squared units of the gain, as the thesis's Pascal program
    /// (Appendix 3: `UNTIL ABS(diff) < 1E-3`). Meaningful only when ‖K‖ is of order one
    /// or larger: for a tiny gain it stops at once.
    Absolute(f64),
}

impl Default for KleinmanStop {
    fn default() -> Self {
        Self::Relative(1e-10)
    }
}

impl KleinmanStop {
    /// The thesis's test, `|Δ‖K‖²| < 1e−3`.
    pub const THESIS: Self = Self::Absolute(1e-3);

    /// Whether the change `delta` of ‖K‖² passes, given the new ‖K‖².
    pub fn is_met(&self, delta: f64, new_norm_squared: f64) -> bool {
        // Never ask for less than the rounding level of ‖K‖² itself.
        let floor = 64.0 * f64::EPSILON * new_norm_squared;
        match *self {
            Self::Relative(tol) => delta <= (tol * new_norm_squared).max(floor),
            Self::Absolute(tol) => delta <= tol.max(floor),
        }
    }
}

/// One Kleinman iterate.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct KleinmanIterate {
    /// Gain of this iterate, `K_k = R⁻¹ Bᵀ X_k` (m × n).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub gain: DMatrix<f64>,
    /// Squared Frobenius norm of the gain.
    pub gain_norm_squared: f64,
    /// Eigenvalues of A − B K_k (rad/s), the closed loop this iterate solves the Lyapunov
    /// equation for.
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::complex_list"),
        schemars(with = "Vec<crate::linalg::serialization::ComplexSchema>")
    )]
    pub closed_loop_poles: Vec<Complex<f64>>,
}

/// Accuracy report attached to every solution.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CareDiagnostics {
    /// ‖Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q‖_F / ‖X‖_F, evaluated in the original coordinates.
    pub relative_residual: f64,
    /// ‖X − Xᵀ‖_F / ‖X‖_F of the computed X before it was symmetrised.
    pub symmetry_error: f64,
    /// Eigenvalues of A − B K (rad/s).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::complex_list"),
        schemars(with = "Vec<crate::linalg::serialization::ComplexSchema>")
    )]
    pub closed_loop_poles: Vec<Complex<f64>>,
    /// Sign-function iterations (Direct) or Kleinman iterations (Kleinman).
    pub iterations: usize,
    /// Newton refinement steps taken after the direct method.
    pub refinement_steps: usize,
    /// Kleinman only: every iterate, in order, starting with the initial gain.
    pub kleinman_iterates: Vec<KleinmanIterate>,
}

/// The stabilising solution with its gain and diagnostics.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CareSolution {
    /// Stabilising solution X (n × n, symmetric).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub x: DMatrix<f64>,
    /// Gain K = R⁻¹ Bᵀ X (m × n); optimal control u = −K x.
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    #[cfg_attr(feature = "serde", serde(rename = "k"))]
    pub gain: DMatrix<f64>,
    /// Accuracy report.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub diagnostics: CareDiagnostics,
}

/// Solve `Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0` for the stabilising solution.
///
/// * `a`: n × n, `b`: n × m, `q`: n × n symmetric (need not be semidefinite),
///   `r`: m × m symmetric positive definite.
///
/// Returns X, K = R⁻¹ Bᵀ X and the diagnostics, or a [`CareError`] that says why no
/// stabilising solution exists or why the data are unusable.
///
/// ```
/// use suspension::riccati::{solve_care, CareOptions};
/// use suspension::DMatrix;
///
/// // The double integrator x'' = u with Q = I, R = 1. Its stabilising solution is known
/// // in closed form: X = [[√3, 1], [1, √3]], K = [1, √3], closed-loop poles −√3/2 ± j/2.
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
/// let q = DMatrix::identity(2, 2);
/// let r = DMatrix::identity(1, 1);
/// let s = solve_care(&a, &b, &q, &r, &CareOptions::default()).unwrap();
///
/// let sqrt3 = 3.0_f64.sqrt();
/// let exact = DMatrix::from_row_slice(2, 2, &[sqrt3, 1.0, 1.0, sqrt3]);
/// // A well-conditioned 2 × 2 problem: X to a few units of rounding.
/// assert!((&s.x - &exact).norm() < 1e-13 * exact.norm());
/// assert!((s.gain[(0, 1)] - sqrt3).abs() < 1e-13);
/// assert!(s.diagnostics.relative_residual < 1e-14);
///
/// // The residual recomputed here from X, by the equation itself.
/// let lhs = a.transpose() * &s.x + &s.x * &a - &s.x * &b * b.transpose() * &s.x + &q;
/// assert!(lhs.norm() < 1e-14 * s.x.norm());
///
/// for p in &s.diagnostics.closed_loop_poles {
///     assert!((p.re + sqrt3 / 2.0).abs() < 1e-13 && (p.im.abs() - 0.5).abs() < 1e-13);
/// }
/// ```
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    options: &CareOptions,
) -> Result<CareSolution, CareError> {
    let data = CareData::new(a, b, q, r)?;
    let (x, iterations, refinement_steps, symmetry_error, iterates) = match options.method {
        CareMethod::Direct => {
            let (x, its, steps, sym) = data.direct(options)?;
            (x, its, steps, sym, Vec::new())
        }
        CareMethod::Kleinman => {
            let k0 = match &options.initial_gain {
                Some(k0) => {
                    checks::check_shape("initial gain", k0, data.m(), data.n())?;
                    checks::check_finite("initial gain", k0)?;
                    k0.clone()
                }
                None => data.stabilising_gain(options)?,
            };
            let out = newton::kleinman(
                &data.a,
                &data.b,
                &data.q,
                &data.r,
                &data.r_chol,
                k0,
                options.kleinman_stop,
                options.kleinman_max_iterations,
            )?;
            (out.x, out.iterations, 0, 0.0, out.iterates)
        }
    };
    data.finish(x, iterations, refinement_steps, symmetry_error, iterates)
}

/// Validated CARE data with G = B R⁻¹ Bᵀ formed once.
struct CareData {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    r_chol: nalgebra::Cholesky<f64, nalgebra::Dyn>,
    g: DMatrix<f64>,
}

impl CareData {
    fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> Result<Self, CareError> {
        let n = a.nrows();
        if n == 0 {
            return Err(CareError::Empty { matrix: "A" });
        }
        checks::check_shape("A", a, n, n)?;
        let m = b.ncols();
        if m == 0 {
            return Err(CareError::Empty { matrix: "B" });
        }
        checks::check_shape("B", b, n, m)?;
        checks::check_shape("Q", q, n, n)?;
        checks::check_shape("R", r, m, m)?;
        checks::check_finite("A", a)?;
        checks::check_finite("B", b)?;
        checks::check_finite("Q", q)?;
        checks::check_finite("R", r)?;
        let qa = checks::relative_asymmetry(q);
        if qa > checks::SYMMETRY_TOLERANCE {
            return Err(CareError::QNotSymmetric {
                relative_asymmetry: qa,
                tolerance: checks::SYMMETRY_TOLERANCE,
            });
        }
        let ra = checks::relative_asymmetry(r);
        if ra > checks::SYMMETRY_TOLERANCE {
            return Err(CareError::RNotSymmetric {
                relative_asymmetry: ra,
                tolerance: checks::SYMMETRY_TOLERANCE,
            });
        }
        let r_sym = crate::linalg::symmetric_part(r);
        let r_chol = r_sym
            .clone()
            .cholesky()
            .ok_or_else(|| CareError::RNotPositiveDefinite {
                min_eigenvalue: crate::linalg::min_symmetric_eigenvalue(&r_sym),
            })?;
        let rinv_bt = r_chol.solve(&b.transpose());
        let g = crate::linalg::symmetric_part(&(b * rinv_bt));
        Ok(Self {
            a: a.clone(),
            b: b.clone(),
            q: crate::linalg::symmetric_part(q),
            r: r_sym,
            r_chol,
            g,
        })
    }

    fn n(&self) -> usize {
        self.a.nrows()
    }

    fn m(&self) -> usize {
        self.b.ncols()
    }

    /// Balanced sign-function solve, then Newton refinement in the scaled coordinates.
    fn direct(
        &self,
        options: &CareOptions,
    ) -> Result<(DMatrix<f64>, usize, usize, f64), CareError> {
        let scaling = if options.balance {
            scaling::Scaling::compute(&self.a, &self.g, &self.q)
        } else {
            scaling::Scaling::identity(self.n())
        };
        let (a_s, g_s, q_s) = scaling.apply(&self.a, &self.g, &self.q);
        // With refinement to follow, the sign iteration can stop early (its error is then
        // about 1e−12, one Newton step from the rounding level); without, it runs on.
        let stop_change = if options.max_refinement_steps > 0 {
            1e-6
        } else {
            1e-9
        };
        let outcome = match sign::solve(&a_s, &g_s, &q_s, stop_change) {
            Ok(o) => o,
            Err(failure) => return Err(self.diagnose(failure, &a_s, &g_s, &q_s)),
        };
        // Scaled B̃ = D⁻¹B and R̃ = R/σ give G̃ = B̃ R̃⁻¹ B̃ᵀ exactly (powers of two).
        let b_s = DMatrix::from_fn(self.n(), self.m(), |i, j| self.b[(i, j)] / scaling.d[i]);
        let r_s_chol = (&self.r / scaling.sigma).cholesky().ok_or_else(|| {
            CareError::RNotPositiveDefinite {
                min_eigenvalue: crate::linalg::min_symmetric_eigenvalue(&self.r),
            }
        })?;
        let data = newton::RefinementData {
            a: &a_s,
            b: &b_s,
            q: &q_s,
            r_chol: &r_s_chol,
        };
        let (x_s, steps) = newton::refine(&data, outcome.x, options.max_refinement_steps);
        let x = scaling.unscale_solution(&x_s);
        Ok((x, outcome.iterations, steps, outcome.symmetry_error))
    }

    /// Explain a failure of the direct method: an uncontrollable unstable mode, a
    /// Hamiltonian eigenvalue on the imaginary axis, or plain non-convergence.
    /// The Hamiltonian test uses the balanced, scaled data (`a_s`, `g_s`, `q_s`), whose
    /// norm is the meaningful reference for "numerically on the axis".
    fn diagnose(
        &self,
        failure: sign::SignFailure,
        a_s: &DMatrix<f64>,
        g_s: &DMatrix<f64>,
        q_s: &DMatrix<f64>,
    ) -> CareError {
        if let Some(err) = checks::stabilisability_error(&self.a, &self.b) {
            return err;
        }
        if let Some(err) = checks::imaginary_axis_error(a_s, g_s, q_s) {
            return err;
        }
        let detail = match failure {
            sign::SignFailure::Singular => "a sign-function iterate became singular".to_string(),
            sign::SignFailure::NoConvergence { last_change } => format!(
                "the sign-function iteration stalled (relative change {last_change:e}); the Hamiltonian has eigenvalues close to the imaginary axis"
            ),
            sign::SignFailure::Extraction => {
                "the stable invariant subspace is not a graph [I; X] (rank deficient)".to_string()
            }
        };
        CareError::NoConvergence {
            method: "matrix sign function",
            detail,
        }
    }

    /// A stabilising gain for Kleinman's start: Bass's method (Armstrong 1975): with
    /// β > max Re λ(A), −(A + βI) Z − Z (A + βI)ᵀ + 2 B R⁻¹ Bᵀ = 0 and K0 = R⁻¹ Bᵀ Z⁻¹
    /// makes A − B K0 stable when (A, B) is controllable. Otherwise the direct method's
    /// gain for Q = I is used.
    fn stabilising_gain(&self, options: &CareOptions) -> Result<DMatrix<f64>, CareError> {
        let n = self.n();
        // β just beyond the rightmost eigenvalue of A, with a margin of a tenth of its
        // spectral radius: the closed loop then has Re λ < −β, and a small β keeps the
        // gain moderate (β = ‖A‖_F + 1 gives gains of order 1e8 on the thesis rig).
        let spectrum = crate::linalg::eigenvalues(&self.a).unwrap_or_default();
        let rightmost = spectrum.iter().map(|z| z.re).fold(0.0_f64, f64::max);
        let radius = spectrum.iter().map(|z| z.norm()).fold(0.0_f64, f64::max);
        let beta = rightmost + 0.1 * radius.max(1.0);
        let shifted = -(&self.a + DMatrix::identity(n, n) * beta).transpose();
        if let Ok(z) = crate::linalg::lyapunov::solve_lyapunov(&shifted, &(&self.g * 2.0)) {
            if let Some(zc) = z.clone().cholesky() {
                let zinv = zc.inverse();
                let k0 = self.r_chol.solve(&(self.b.transpose() * zinv));
                let ac = &self.a - &self.b * &k0;
                if crate::linalg::eigenvalues(&ac).is_some_and(|ev| ev.iter().all(|p| p.re < 0.0)) {
                    return Ok(k0);
                }
            }
        }
        let identity = DMatrix::identity(n, n);
        let fallback = CareData {
            q: identity,
            ..self.clone_data()
        };
        let direct_options = CareOptions {
            method: CareMethod::Direct,
            ..options.clone()
        };
        let (x, _, _, _) = fallback.direct(&direct_options)?;
        Ok(self.r_chol.solve(&(self.b.transpose() * x)))
    }

    fn clone_data(&self) -> Self {
        Self {
            a: self.a.clone(),
            b: self.b.clone(),
            q: self.q.clone(),
            r: self.r.clone(),
            r_chol: self.r_chol.clone(),
            g: self.g.clone(),
        }
    }

    /// Diagnostics in the original coordinates and the stability verdict.
    fn finish(
        &self,
        x: DMatrix<f64>,
        iterations: usize,
        refinement_steps: usize,
        symmetry_error: f64,
        kleinman_iterates: Vec<KleinmanIterate>,
    ) -> Result<CareSolution, CareError> {
        let x = crate::linalg::symmetric_part(&x);
        if x.iter().any(|v| !v.is_finite()) {
            return Err(CareError::NoConvergence {
                method: "CARE solver",
                detail: "the computed solution is not finite".into(),
            });
        }
        let gain = self.r_chol.solve(&(self.b.transpose() * &x));
        let relative_residual = relative_residual(&self.a, &self.b, &self.q, &self.r_chol, &x);
        let ac = &self.a - &self.b * &gain;
        let closed_loop_poles =
            crate::linalg::eigenvalues(&ac).ok_or_else(|| CareError::NoConvergence {
                method: "CARE solver",
                detail: "eigenvalues of the closed loop could not be computed".into(),
            })?;
        if let Some(p) = closed_loop_poles.iter().find(|p| !(p.re < 0.0)) {
            if let Some(err) = checks::stabilisability_error(&self.a, &self.b) {
                return Err(err);
            }
            let scaling = scaling::Scaling::compute(&self.a, &self.g, &self.q);
            let (a_s, g_s, q_s) = scaling.apply(&self.a, &self.g, &self.q);
            if let Some(err) = checks::imaginary_axis_error(&a_s, &g_s, &q_s) {
                return Err(err);
            }
            return Err(CareError::NoConvergence {
                method: "CARE solver",
                detail: format!(
                    "the solution found is not stabilising (closed-loop eigenvalue {:e} {:+e}j)",
                    p.re, p.im
                ),
            });
        }
        Ok(CareSolution {
            x,
            gain,
            diagnostics: CareDiagnostics {
                relative_residual,
                symmetry_error,
                closed_loop_poles,
                iterations,
                refinement_steps,
                kleinman_iterates,
            },
        })
    }
}

/// ‖Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q‖_F / ‖X‖_F, with the quadratic term formed as WᵀW,
/// W = L⁻¹ Bᵀ X (R = L Lᵀ), which keeps it symmetric and accurate. When X = 0 the
/// absolute residual ‖Q‖_F is returned.
pub fn relative_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r_chol: &nalgebra::Cholesky<f64, nalgebra::Dyn>,
    x: &DMatrix<f64>,
) -> f64 {
    let xa = x * a;
    let w = r_chol
        .l()
        .solve_lower_triangular(&(b.transpose() * x))
        .unwrap_or_else(|| DMatrix::from_element(b.ncols(), x.ncols(), f64::NAN));
    let res = &xa + xa.transpose() - w.transpose() * w + q;
    let xn = x.norm();
    if xn > 0.0 {
        res.norm() / xn
    } else {
        res.norm()
    }
}
