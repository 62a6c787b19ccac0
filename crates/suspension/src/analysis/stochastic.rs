//! Exact stochastic ride metrics on a random road (docs/model.md sections 3.1–3.3).
//!
//! A road whose velocity is white noise of two-sided intensity q (the ISO 8608 road with
//! waviness 2 at speed V: q = 2π² n0² Gd(n0) V) drives `z' = A z + g v`; the stationary
//! covariance P of z solves one Lyapunov equation
//!
//! ```text
//!     A P + P Aᵀ + q g gᵀ = 0,
//! ```
//!
//! and every output `y = c z` has E\[y²\] = c P cᵀ. The ISO 2631-1 weighted body
//! acceleration is an output of the loop augmented with the weighting filter
//! `w' = A_w w + b_w x2''`, `a_w = c_w w` (relative degree 3 for Wk, so no feedthrough).
//! The mean actuator power is E[F (x4 − x3)] = c_F P c_vᵀ; since F and the relative
//! velocity are jointly Gaussian, E|F (x4 − x3)| = (2 σ_F σ_v / π)(sqrt(1 − ρ²) + ρ asin ρ)
//! exactly.

use std::sync::OnceLock;

use nalgebra::{DMatrix, DVector, RowDVector};

use super::closed_loop::{LinearClosedLoop, Output};
use super::AnalysisError;
use crate::comfort::{self, Weighting};
use crate::linalg::lyapunov::{
    solve_lyapunov, solve_quasi_triangular, solve_quasi_triangular_sylvester,
};
use crate::linalg::{quasi_triangular_eigenvalues, real_schur, symmetric_part};

/// The ride metrics of one controller on one road (SI units).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct RideMetrics {
    /// RMS body acceleration x2'' (m/s²).
    pub body_acceleration_rms: f64,
    /// RMS of the ISO 2631-1 Wk-weighted body acceleration a_w (m/s²).
    pub weighted_acceleration_rms: f64,
    /// ISO 2631-1 Annex C comfort reaction(s) of a_w (bands overlap).
    pub comfort: String,
    /// RMS suspension travel x1 − x2 (m).
    pub suspension_travel_rms: f64,
    /// RMS dynamic tyre deflection x1 − x0 (m).
    pub tyre_deflection_rms: f64,
    /// RMS dynamic tyre load over the static wheel load (1).
    pub tyre_load_ratio_rms: f64,
    /// RMS actuator force (N), the force beyond the passive spring and damper.
    pub force_rms: f64,
    /// Mean power the actuator delivers, E[F (x4 − x3)] (W; negative: it dissipates).
    pub power_mean: f64,
    /// Mean absolute power E|F (x4 − x3)| (W), what a hydraulic supply must at least
    /// provide when energy cannot be recovered.
    pub power_abs_mean: f64,
    /// Vibration dose value (m/s^1.75) over the simulated duration; only for metrics
    /// from a time series.
    pub vibration_dose_value: Option<f64>,
}

/// The stationary covariance P of the loop's state on a white road velocity of two-sided
/// intensity `intensity` (m²/s): `A P + P Aᵀ + q g gᵀ = 0`.
pub fn stationary_covariance(
    closed_loop: &LinearClosedLoop,
    intensity: f64,
) -> Result<DMatrix<f64>, AnalysisError> {
    check_intensity(intensity)?;
    require_stable(closed_loop)?;
    let g = &closed_loop.road_velocity_input;
    let q = g * g.transpose() * intensity;
    // solve_lyapunov solves Mᵀ X + X M + Q = 0; M = Aᵀ gives A P + P Aᵀ + Q = 0.
    solve_lyapunov(&closed_loop.state_matrix.transpose(), &q).map_err(|e| marginal(closed_loop, e))
}

/// A singular Lyapunov operator of a loop that passed the stability test is an undamped
/// mode within rounding of the axis (zero damping from the configuration, e.g.
/// `baseline.passive_damping = 0`): say so, with the pole closest to the axis.
fn marginal(
    closed_loop: &LinearClosedLoop,
    e: crate::linalg::lyapunov::LyapunovError,
) -> AnalysisError {
    use crate::linalg::lyapunov::LyapunovError;
    match e {
        LyapunovError::Singular { min_separation } => {
            let closest = crate::linalg::eigenvalues(&closed_loop.state_matrix)
                .and_then(|ev| ev.into_iter().max_by(|a, b| a.re.total_cmp(&b.re)));
            match closest {
                Some(p) => AnalysisError::MarginallyStable {
                    re: p.re,
                    im: p.im,
                    separation: min_separation,
                },
                None => AnalysisError::Lyapunov(LyapunovError::Singular { min_separation }),
            }
        }
        other => AnalysisError::Lyapunov(other),
    }
}

fn check_intensity(intensity: f64) -> Result<(), AnalysisError> {
    if intensity.is_finite() && intensity >= 0.0 {
        Ok(())
    } else {
        Err(AnalysisError::Parameter(
            crate::params::ParameterError::new(
                "road velocity intensity",
                intensity,
                "m²/s",
                "a finite number ≥ 0 m²/s",
            ),
        ))
    }
}

fn require_stable(closed_loop: &LinearClosedLoop) -> Result<(), AnalysisError> {
    let ev = crate::linalg::eigenvalues(&closed_loop.state_matrix).ok_or_else(|| {
        AnalysisError::NonFinite {
            what: "the closed-loop eigenvalues".into(),
        }
    })?;
    match ev.iter().find(|l| !(l.re < 0.0)) {
        Some(l) => Err(AnalysisError::Unstable { re: l.re, im: l.im }),
        None => Ok(()),
    }
}

/// c P cᵀ.
fn quadratic(p: &DMatrix<f64>, c: &RowDVector<f64>, d: &RowDVector<f64>) -> f64 {
    (c * p * d.transpose())[(0, 0)]
}

/// The loop augmented with a weighting filter on the body acceleration: the state
/// matrix, the road-velocity column and the row of the weighted acceleration.
pub fn augment_with_weighting(
    closed_loop: &LinearClosedLoop,
    weighting: Weighting,
) -> (DMatrix<f64>, DMatrix<f64>, RowDVector<f64>) {
    let filter = weighting.state_space();
    let n = closed_loop.order();
    let m = filter.a.nrows();
    let (c_acc, _) = closed_loop.output_map(Output::BodyAcceleration);
    let mut a = DMatrix::zeros(n + m, n + m);
    a.view_mut((0, 0), (n, n))
        .copy_from(&closed_loop.state_matrix);
    a.view_mut((n, n), (m, m)).copy_from(&filter.a);
    // w' = A_w w + b_w (c_acc z)
    for i in 0..m {
        for j in 0..n {
            a[(n + i, j)] = filter.b[i] * c_acc[j];
        }
    }
    let mut g = DMatrix::zeros(n + m, 1);
    for i in 0..n {
        g[(i, 0)] = closed_loop.road_velocity_input[i];
    }
    // a_w = c_w w + d_w c_acc z
    let mut c = RowDVector::zeros(n + m);
    for j in 0..n {
        c[j] = filter.d * c_acc[j];
    }
    for i in 0..m {
        c[n + i] = filter.c[i];
    }
    (a, g, c)
}

/// E|X Y| of zero-mean jointly Gaussian X, Y with variances sx², sy² and covariance sxy.
pub fn gaussian_mean_abs_product(sx2: f64, sy2: f64, sxy: f64) -> f64 {
    let (sx, sy) = (sx2.max(0.0).sqrt(), sy2.max(0.0).sqrt());
    if sx == 0.0 || sy == 0.0 {
        return 0.0;
    }
    let rho = (sxy / (sx * sy)).clamp(-1.0, 1.0);
    2.0 * sx * sy / std::f64::consts::PI * ((1.0 - rho * rho).sqrt() + rho * rho.asin())
}

/// The ride metrics of a stable loop on a white road velocity of two-sided intensity
/// `intensity` (m²/s), exactly.
///
/// The loop augmented with the Wk filter is block lower triangular,
/// `[A 0; b_w c_acc A_w]`, so its covariance is found block by block (the module's
/// equation taken apart; Bartels & Stewart 1972 for each block):
///
/// ```text
///     A P11 + P11 Aᵀ + q g gᵀ = 0                      (the loop, n × n)
///     A_w P21 + P21 Aᵀ + b_w c_acc P11 = 0             (Sylvester, m × n)
///     a_w² = d² c_acc P11 c_accᵀ + 2 (d c_w + hᵀ) P21 c_accᵀ,   h = G b_w,
/// ```
///
/// where G, the observability Gramian of the filter (A_wᵀ G + G A_w + c_wᵀ c_w = 0), and
/// the real Schur form of A_w are the filter's own and computed once per process. The
/// last line is c_w P22 c_wᵀ = tr(G R) for A_w P22 + P22 A_wᵀ + R = 0,
/// R = b_w c_acc P12 + P21 c_accᵀ b_wᵀ, so P22 is never formed. One real Schur form of
/// the n × n loop then serves the stability test, P11 and P21, where the augmented route
/// needed the eigenvalues of A and the Schur form of the (n + 8) × (n + 8) augmented
/// matrix. A loop with states that the others do not drive (the preview law's delay
/// chain, 40 of its 44 states) is taken apart the same way once more
/// (`covariance_with_upstream`): that block's Schur forms and covariance do not depend
/// on the car, and are reused from one plant of a robustness study to the next.
/// A loop with an eigenvalue within 1e−8 max|A| of the imaginary axis, or one
/// whose Schur form fails, takes the reference route
/// [`stochastic_metrics_augmented`] (same values; its checks and errors decide).
pub fn stochastic_metrics(
    closed_loop: &LinearClosedLoop,
    intensity: f64,
) -> Result<RideMetrics, AnalysisError> {
    check_intensity(intensity)?;
    if let Some(m) =
        covariance_by_blocks(closed_loop, intensity).and_then(|(p, weighted_variance)| {
            metrics_from_covariance(closed_loop, &p, weighted_variance).ok()
        })
    {
        return Ok(m);
    }
    stochastic_metrics_augmented(closed_loop, intensity)
}

/// The reference route of [`stochastic_metrics`]: the eigenvalues of A for stability,
/// then one Lyapunov solve of the loop augmented with the Wk filter
/// ([`augment_with_weighting`]), whose leading block is the loop's covariance.
pub fn stochastic_metrics_augmented(
    closed_loop: &LinearClosedLoop,
    intensity: f64,
) -> Result<RideMetrics, AnalysisError> {
    check_intensity(intensity)?;
    require_stable(closed_loop)?;
    let (a, g, c_w) = augment_with_weighting(closed_loop, Weighting::Wk);
    let q = &g * g.transpose() * intensity;
    let p_aug = solve_lyapunov(&a.transpose(), &q).map_err(|e| marginal(closed_loop, e))?;
    let n = closed_loop.order();
    // The loop's own covariance is the leading block of the augmented one.
    let p = p_aug.view((0, 0), (n, n)).into_owned();
    metrics_from_covariance(closed_loop, &p, quadratic(&p_aug, &c_w, &c_w))
}

/// A clearly stable loop's eigenvalues have real parts below −this · max|A| (a backward
/// stable Schur form moves them by about ε·max|A| times their condition number; nearer
/// the axis the reference route's own eigenvalues and its errors decide).
const CLEARLY_STABLE: f64 = 1e-8;

/// The Wk filter's factors shared by every loop: its real Schur form A_w = V S Vᵀ, b_w,
/// c_w, d_w and h = G b_w (G its observability Gramian).
struct FilterFactors {
    v: DMatrix<f64>,
    s: DMatrix<f64>,
    b: DVector<f64>,
    c: DVector<f64>,
    d: f64,
    h: DVector<f64>,
}

/// The factors of the Wk filter, computed on first use (`None` if they cannot be: the
/// caller then takes the reference route).
fn wk_factors() -> Option<&'static FilterFactors> {
    static WK: OnceLock<Option<FilterFactors>> = OnceLock::new();
    WK.get_or_init(|| {
        let f = Weighting::Wk.state_space();
        let (v, s) = real_schur(&f.a)?;
        let c = DVector::from_iterator(f.c.len(), f.c.iter().copied());
        let b = DVector::from_iterator(f.b.len(), f.b.iter().copied());
        // solve_lyapunov solves Mᵀ X + X M + Q = 0: M = A_w gives the Gramian.
        let gramian = solve_lyapunov(&f.a, &(&c * c.transpose())).ok()?;
        let h = &gramian * &b;
        Some(FilterFactors {
            v,
            s,
            b,
            c,
            d: f.d,
            h,
        })
    })
    .as_ref()
}

/// The loop's covariance P11 and the variance of a_w by the block route of
/// [`stochastic_metrics`], or `None` where it does not apply.
fn covariance_by_blocks(
    closed_loop: &LinearClosedLoop,
    intensity: f64,
) -> Option<(DMatrix<f64>, f64)> {
    let f = wk_factors()?;
    let a = &closed_loop.state_matrix;
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if a.nrows() == 0 || !scale.is_finite() {
        return None;
    }
    let upstream = upstream_states(a);
    if !upstream.is_empty() {
        return covariance_with_upstream(closed_loop, intensity, f, scale, &upstream);
    }
    // Aᵀ = U T Uᵀ: the form solve_quasi_triangular takes (Tᵀ Y + Y T + Uᵀ Q U = 0 gives
    // A P + P Aᵀ + Q = 0 with P = U Y Uᵀ), and Aᵀ's eigenvalues are A's.
    let (u, t) = real_schur(&a.transpose())?;
    if !quasi_triangular_eigenvalues(&t)
        .iter()
        .all(|l| l.re < -CLEARLY_STABLE * scale)
    {
        return None;
    }
    let g = &closed_loop.road_velocity_input;
    let q = g * g.transpose() * intensity;
    // P11 as `stationary_covariance` finds it: up to 6 states the equilibrated Kronecker
    // solve of `LyapunovSolver` (more accurate on the cross moments, e.g. the mean power,
    // than the Schur route), above it from the Schur form at hand.
    let p = if a.nrows() <= 6 {
        solve_lyapunov(&a.transpose(), &q).ok()?
    } else {
        let y = solve_quasi_triangular(&t, &(u.tr_mul(&q) * &u)).ok()?;
        symmetric_part(&(&u * y * u.transpose()))
    };
    let (c_acc, _) = closed_loop.output_map(Output::BodyAcceleration);
    // A_w P21 + P21 Aᵀ + C = 0, C = b_w (c_acc P11): with A_w = V S Vᵀ and Aᵀ = U T Uᵀ,
    // P21 = V Y21 Uᵀ and S Y21 + Y21 T + Vᵀ C U = 0.
    let c = &f.b * (&c_acc * &p);
    let y21 = solve_quasi_triangular_sylvester(&f.s, &t, &(f.v.tr_mul(&c) * &u)).ok()?;
    let p21 = &f.v * y21 * u.transpose();
    let s = &p21 * c_acc.transpose();
    let acceleration_variance = quadratic(&p, &c_acc, &c_acc);
    let weighted_variance =
        f.d * f.d * acceleration_variance + 2.0 * (f.d * f.c.dot(&s) + f.h.dot(&s));
    Some((p, weighted_variance))
}

/// The states of A that no other state drives, directly or through others: the closed
/// set U (every nonzero A(i, j) with i in U has j in U) of the states whose dependencies
/// do not reach every state; empty when there is none, or when every state is in it
/// (or A has more than 128 states). The preview law's delay chain is such a set: the road
/// ahead drives it, and the car does not.
fn upstream_states(a: &DMatrix<f64>) -> Vec<usize> {
    let n = a.nrows();
    if n > 128 {
        return Vec::new();
    }
    let mut reach: Vec<u128> = (0..n)
        .map(|i| {
            (0..n)
                .filter(|&j| a[(i, j)] != 0.0)
                .fold(1u128 << i, |m, j| m | (1u128 << j))
        })
        .collect();
    loop {
        let mut changed = false;
        for i in 0..n {
            let mut r = reach[i];
            let mut rest = r;
            while rest != 0 {
                let j = rest.trailing_zeros() as usize;
                rest &= rest - 1;
                r |= reach[j];
            }
            if r != reach[i] {
                reach[i] = r;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let all = if n == 128 {
        u128::MAX
    } else {
        (1u128 << n) - 1
    };
    let upstream: Vec<usize> = (0..n).filter(|&i| reach[i] != all).collect();
    if upstream.len() == n {
        Vec::new()
    } else {
        upstream
    }
}

/// The factors of the upstream block A1 = A(U, U) with its input g1 at intensity q, the
/// same for every plant of a robustness study (the car does not drive it): both real Schur
/// forms, A1 = V1 S1 V1ᵀ and A1ᵀ = U1 T1 U1ᵀ, and its covariance P11.
struct UpstreamFactors {
    key: (Vec<usize>, Vec<f64>, Vec<f64>, u64),
    v1: DMatrix<f64>,
    s1: DMatrix<f64>,
    u1: DMatrix<f64>,
    t1: DMatrix<f64>,
    p11: DMatrix<f64>,
}

thread_local! {
    /// The last upstream block's factors on this thread: the plants of one law follow one
    /// another, and a hit is the very matrices computed again (results never depend on it).
    static LAST_UPSTREAM: std::cell::RefCell<Option<std::rc::Rc<UpstreamFactors>>> =
        const { std::cell::RefCell::new(None) };
}

fn upstream_factors(
    a1: DMatrix<f64>,
    g1: &DVector<f64>,
    intensity: f64,
    upstream: &[usize],
) -> Option<std::rc::Rc<UpstreamFactors>> {
    let key = (
        upstream.to_vec(),
        a1.as_slice().to_vec(),
        g1.as_slice().to_vec(),
        intensity.to_bits(),
    );
    if let Some(hit) = LAST_UPSTREAM.with(|c| c.borrow().as_ref().filter(|f| f.key == key).cloned())
    {
        return Some(hit);
    }
    let (v1, s1) = real_schur(&a1)?;
    let (u1, t1) = real_schur(&a1.transpose())?;
    let q11 = g1 * g1.transpose() * intensity;
    let y = solve_quasi_triangular(&t1, &(u1.tr_mul(&q11) * &u1)).ok()?;
    let p11 = symmetric_part(&(&u1 * y * u1.transpose()));
    let f = std::rc::Rc::new(UpstreamFactors {
        key,
        v1,
        s1,
        u1,
        t1,
        p11,
    });
    LAST_UPSTREAM.with(|c| *c.borrow_mut() = Some(f.clone()));
    Some(f)
}

/// [`covariance_by_blocks`] for a loop with upstream states U (the others R): with the
/// states ordered (U, R), A = [A1 0; E A2] and g = [g1; g2], and
///
/// ```text
///     A1 P11 + P11 A1ᵀ + q g1 g1ᵀ = 0                          (upstream, shared)
///     A1 P12 + P12 A2ᵀ + P11 Eᵀ + q g1 g2ᵀ = 0                 (Sylvester)
///     A2 P22 + P22 A2ᵀ + E P12 + P21 Eᵀ + q g2 g2ᵀ = 0         (Lyapunov)
/// ```
///
/// and the filter's Sylvester equation A_w X + X Aᵀ + C = 0 by its column blocks,
/// A_w X1 + X1 A1ᵀ + C1 = 0 then A_w X2 + X2 A2ᵀ + C2 + X1 Eᵀ = 0.
fn covariance_with_upstream(
    closed_loop: &LinearClosedLoop,
    intensity: f64,
    f: &FilterFactors,
    scale: f64,
    upstream: &[usize],
) -> Option<(DMatrix<f64>, f64)> {
    let a = &closed_loop.state_matrix;
    let n = a.nrows();
    let rest: Vec<usize> = (0..n).filter(|i| !upstream.contains(i)).collect();
    let g = &closed_loop.road_velocity_input;
    let pick = |rows: &[usize], cols: &[usize]| {
        DMatrix::from_fn(rows.len(), cols.len(), |i, j| a[(rows[i], cols[j])])
    };
    let g1 = DVector::from_iterator(upstream.len(), upstream.iter().map(|&i| g[i]));
    let g2 = DVector::from_iterator(rest.len(), rest.iter().map(|&i| g[i]));
    let up = upstream_factors(pick(upstream, upstream), &g1, intensity, upstream)?;
    let e = pick(&rest, upstream);
    let a2 = pick(&rest, &rest);
    let (u2, t2) = real_schur(&a2.transpose())?;
    let clearly_stable = |t: &DMatrix<f64>| {
        quasi_triangular_eigenvalues(t)
            .iter()
            .all(|l| l.re < -CLEARLY_STABLE * scale)
    };
    if !(clearly_stable(&up.t1) && clearly_stable(&t2)) {
        return None;
    }
    // P12 = V1 Y U2ᵀ: S1 Y + Y T2 + V1ᵀ C12 U2 = 0.
    let c12 = &up.p11 * e.transpose() + &g1 * g2.transpose() * intensity;
    let y12 = solve_quasi_triangular_sylvester(&up.s1, &t2, &(up.v1.tr_mul(&c12) * &u2)).ok()?;
    let p12 = &up.v1 * y12 * u2.transpose();
    let ep12 = &e * &p12;
    let r22 = &ep12 + ep12.transpose() + &g2 * g2.transpose() * intensity;
    let y22 = solve_quasi_triangular(&t2, &(u2.tr_mul(&r22) * &u2)).ok()?;
    let p22 = symmetric_part(&(&u2 * y22 * u2.transpose()));
    let mut p = DMatrix::zeros(n, n);
    for (i, &ri) in upstream.iter().enumerate() {
        for (j, &cj) in upstream.iter().enumerate() {
            p[(ri, cj)] = up.p11[(i, j)];
        }
        for (j, &cj) in rest.iter().enumerate() {
            p[(ri, cj)] = p12[(i, j)];
            p[(cj, ri)] = p12[(i, j)];
        }
    }
    for (i, &ri) in rest.iter().enumerate() {
        for (j, &cj) in rest.iter().enumerate() {
            p[(ri, cj)] = p22[(i, j)];
        }
    }
    let (c_acc, _) = closed_loop.output_map(Output::BodyAcceleration);
    let r = &c_acc * &p;
    let r1 = RowDVector::from_iterator(upstream.len(), upstream.iter().map(|&i| r[i]));
    let r2 = RowDVector::from_iterator(rest.len(), rest.iter().map(|&i| r[i]));
    let x1 = {
        let c1 = &f.b * r1;
        let y = solve_quasi_triangular_sylvester(&f.s, &up.t1, &(f.v.tr_mul(&c1) * &up.u1)).ok()?;
        &f.v * y * up.u1.transpose()
    };
    let x2 = {
        let c2 = &f.b * r2 + &x1 * e.transpose();
        let y = solve_quasi_triangular_sylvester(&f.s, &t2, &(f.v.tr_mul(&c2) * &u2)).ok()?;
        &f.v * y * u2.transpose()
    };
    let c1 = DVector::from_iterator(upstream.len(), upstream.iter().map(|&i| c_acc[i]));
    let c2 = DVector::from_iterator(rest.len(), rest.iter().map(|&i| c_acc[i]));
    let s = &x1 * c1 + &x2 * c2;
    let acceleration_variance = quadratic(&p, &c_acc, &c_acc);
    let weighted_variance =
        f.d * f.d * acceleration_variance + 2.0 * (f.d * f.c.dot(&s) + f.h.dot(&s));
    Some((p, weighted_variance))
}

/// The metrics from the loop's covariance P and the variance of a_w.
fn metrics_from_covariance(
    closed_loop: &LinearClosedLoop,
    p: &DMatrix<f64>,
    weighted_variance: f64,
) -> Result<RideMetrics, AnalysisError> {
    let var = |o: Output| {
        let (c, _) = closed_loop.output_map(o);
        quadratic(p, &c, &c)
    };
    let rms = |o: Output| var(o).max(0.0).sqrt();
    let (c_f, _) = closed_loop.output_map(Output::ActuatorForce);
    let (c_v, _) = closed_loop.output_map(Output::RelativeVelocity);
    let sfv = quadratic(p, &c_f, &c_v);
    let weighted = weighted_variance.max(0.0).sqrt();
    let metrics = RideMetrics {
        body_acceleration_rms: rms(Output::BodyAcceleration),
        weighted_acceleration_rms: weighted,
        comfort: comfort::comfort_label(weighted).unwrap_or_default(),
        suspension_travel_rms: rms(Output::SuspensionTravel),
        tyre_deflection_rms: rms(Output::TyreDeflection),
        tyre_load_ratio_rms: rms(Output::TyreLoadRatio),
        force_rms: rms(Output::ActuatorForce),
        power_mean: sfv,
        power_abs_mean: gaussian_mean_abs_product(
            var(Output::ActuatorForce),
            var(Output::RelativeVelocity),
            sfv,
        ),
        vibration_dose_value: None,
    };
    check_metrics(&metrics)?;
    Ok(metrics)
}

pub(crate) fn check_metrics(m: &RideMetrics) -> Result<(), AnalysisError> {
    let values = [
        m.body_acceleration_rms,
        m.weighted_acceleration_rms,
        m.suspension_travel_rms,
        m.tyre_deflection_rms,
        m.tyre_load_ratio_rms,
        m.force_rms,
        m.power_mean,
        m.power_abs_mean,
    ];
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(AnalysisError::NonFinite {
            what: "a ride metric".into(),
        })
    }
}

/// Samples of the signals the ride metrics are computed from (SI units, equal length).
#[derive(Debug, Clone, Copy)]
pub struct RideSignals<'a> {
    /// Sample interval (s).
    pub time_step_s: f64,
    /// Body acceleration (m/s²).
    pub body_acceleration: &'a [f64],
    /// Suspension travel x1 − x2 (m).
    pub suspension_travel: &'a [f64],
    /// Tyre deflection x1 − x0 (m).
    pub tyre_deflection: &'a [f64],
    /// Tyre load ratio (1).
    pub tyre_load_ratio: &'a [f64],
    /// Actuator force (N).
    pub actuator_force: &'a [f64],
    /// Relative velocity x4 − x3 (m/s).
    pub relative_velocity: &'a [f64],
}

/// One sample of the signals the ride metrics are computed from (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct RideSample {
    /// Body acceleration (m/s²).
    pub body_acceleration: f64,
    /// Suspension travel x1 − x2 (m).
    pub suspension_travel: f64,
    /// Tyre deflection x1 − x0 (m).
    pub tyre_deflection: f64,
    /// Tyre load ratio (1).
    pub tyre_load_ratio: f64,
    /// Actuator force (N).
    pub actuator_force: f64,
    /// Relative velocity x4 − x3 (m/s).
    pub relative_velocity: f64,
}

/// Ride metrics of a simulated record, accumulated sample by sample so that a long
/// record need not be stored. The Wk filter runs over every sample from rest; the
/// averages (and the VDV) leave out the first `warm_up` samples (the start transient).
#[derive(Debug, Clone)]
pub struct RideAccumulator {
    time_step_s: f64,
    warm_up: usize,
    seen: usize,
    weighting: comfort::WeightingStepper,
    sums: [f64; 6],
    power: f64,
    power_abs: f64,
    fourth: f64,
}

impl RideAccumulator {
    /// An accumulator for samples every `time_step_s` (s), skipping `warm_up` samples.
    pub fn new(time_step_s: f64, warm_up: usize) -> Result<Self, AnalysisError> {
        Ok(Self {
            time_step_s,
            warm_up,
            seen: 0,
            weighting: comfort::WeightingStepper::new(Weighting::Wk, time_step_s)?,
            sums: [0.0; 6],
            power: 0.0,
            power_abs: 0.0,
            fourth: 0.0,
        })
    }

    /// Add the next sample.
    pub fn push(&mut self, s: &RideSample) {
        let a_w = if self.seen == 0 {
            self.weighting.start(s.body_acceleration)
        } else {
            self.weighting.step(s.body_acceleration)
        };
        self.seen += 1;
        if self.seen <= self.warm_up {
            return;
        }
        let values = [
            s.body_acceleration,
            a_w,
            s.suspension_travel,
            s.tyre_deflection,
            s.tyre_load_ratio,
            s.actuator_force,
        ];
        for (sum, v) in self.sums.iter_mut().zip(values) {
            *sum += v * v;
        }
        let p = s.actuator_force * s.relative_velocity;
        self.power += p;
        self.power_abs += p.abs();
        self.fourth += (a_w * a_w) * (a_w * a_w);
    }

    /// The metrics of the samples after the warm-up.
    pub fn finish(&self) -> Result<RideMetrics, AnalysisError> {
        let kept = self.seen.saturating_sub(self.warm_up);
        if kept == 0 {
            return Err(AnalysisError::NonFinite {
                what: format!(
                    "the simulated metrics (the warm-up of {} samples leaves none of {})",
                    self.warm_up, self.seen
                ),
            });
        }
        let count = kept as f64;
        let rms = |i: usize| (self.sums[i] / count).sqrt();
        let a_w = rms(1);
        let metrics = RideMetrics {
            body_acceleration_rms: rms(0),
            weighted_acceleration_rms: a_w,
            comfort: comfort::comfort_label(a_w).unwrap_or_default(),
            suspension_travel_rms: rms(2),
            tyre_deflection_rms: rms(3),
            tyre_load_ratio_rms: rms(4),
            force_rms: rms(5),
            power_mean: self.power / count,
            power_abs_mean: self.power_abs / count,
            // VDV = (Δt Σ a_w⁴)^{1/4}, rectangle rule (ISO 2631-1 6.3.2).
            vibration_dose_value: Some((self.time_step_s * self.fourth).sqrt().sqrt()),
        };
        check_metrics(&metrics)?;
        if !metrics.vibration_dose_value.is_some_and(f64::is_finite) {
            return Err(AnalysisError::NonFinite {
                what: "the vibration dose value".into(),
            });
        }
        Ok(metrics)
    }
}

/// The ride metrics estimated from simulated signals, discarding the first `warm_up`
/// samples (the start transient) from the averages; the Wk filter runs over the whole
/// record. Also gives the vibration dose value of the kept part.
pub fn metrics_from_signals(
    signals: &RideSignals<'_>,
    warm_up: usize,
) -> Result<RideMetrics, AnalysisError> {
    let len = signals.body_acceleration.len();
    let all = [
        signals.suspension_travel,
        signals.tyre_deflection,
        signals.tyre_load_ratio,
        signals.actuator_force,
        signals.relative_velocity,
    ];
    if all.iter().any(|s| s.len() != len) {
        return Err(AnalysisError::NonFinite {
            what: "the signals (their lengths differ)".into(),
        });
    }
    let mut acc = RideAccumulator::new(signals.time_step_s, warm_up)?;
    for k in 0..len {
        acc.push(&RideSample {
            body_acceleration: signals.body_acceleration[k],
            suspension_travel: signals.suspension_travel[k],
            tyre_deflection: signals.tyre_deflection[k],
            tyre_load_ratio: signals.tyre_load_ratio[k],
            actuator_force: signals.actuator_force[k],
            relative_velocity: signals.relative_velocity[k],
        });
    }
    acc.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The upstream set of a block-triangular matrix with its states interleaved, of a
    /// coupled one (none), and of a block-diagonal one whose every state is upstream (none:
    /// the whole-loop route takes it).
    #[test]
    fn upstream_states_of_small_matrices() {
        // States 1 and 3 drive each other and nothing else; 0 and 2 are driven by them.
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                -1.0, 2.0, 0.5, 0.0, //
                0.0, -3.0, 0.0, 1.0, //
                0.3, 0.0, -2.0, 4.0, //
                0.0, -1.0, 0.0, -5.0,
            ],
        );
        assert_eq!(upstream_states(&a), vec![1, 3]);
        let mut coupled = a.clone();
        coupled[(1, 0)] = 0.1;
        assert!(upstream_states(&coupled).is_empty());
        let diagonal = DMatrix::from_diagonal(&DVector::from_vec(vec![-1.0, -2.0]));
        assert!(upstream_states(&diagonal).is_empty());
    }
}
