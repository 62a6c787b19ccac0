//! Sampled-data implementation of a continuous linear-quadratic design: the exact discrete
//! equivalent of a continuous plant and cost under a zero-order hold (ZOH) with a
//! computation delay.
//!
//! The plant `x' = A x + B u` is sampled every h seconds; the input computed from x[k] is
//! applied τ seconds later (0 ≤ τ ≤ h) and held until the next update, so u[k−1] acts on
//! [kh, kh + τ) and u[k] on [kh + τ, (k+1)h) (Åström & Wittenmark, "Computer-Controlled
//! Systems", 3rd ed. 1997, sections 2.3–2.4). With Φ(t) = e^{At}, Γ(t) = ∫0^t e^{As} ds B:
//!
//! ```text
//!   τ = 0:  x[k+1] = Φ(h) x[k] + Γ(h) u[k]
//!   τ > 0:  z = [x; u[k−1]],   z[k+1] = [Φ(h)  Φ(h−τ)Γ(τ); 0 0] z[k] + [Γ(h−τ); I] u[k]
//! ```
//!
//! The continuous cost J = ∫0^∞ (xᵀQx + 2xᵀNu + uᵀRu) dt of the sampled loop is a sum of
//! one quadratic form per sample, exactly (the "sampled cost": Van Loan, "Computing
//! integrals involving the matrix exponential", IEEE Trans. Autom. Control 23(3), 1978;
//! Franklin, Powell & Workman, "Digital Control of Dynamic Systems", 3rd ed. 1998, ch. 9).
//! With Â = [A B; 0 0], Q̂ = [Q N; Nᵀ R] and the block exponential
//!
//! ```text
//!   exp([−Âᵀ Q̂; 0 Â] t) = [F11 F12; 0 F22]:   F22 = e^{Ât} = [Φ(t) Γ(t); 0 I],
//!   W(t) = ∫0^t e^{Âᵀs} Q̂ e^{Âs} ds = F22ᵀ F12
//! ```
//!
//! the cost of one sample is [x; u]ᵀ W(h) [x; u] for τ = 0, and with a delay, on
//! ξ = [x; u[k−1]; u[k]], `[x; u[k−1]]ᵀ W(τ) [x; u[k−1]] + (Mξ)ᵀ W(h−τ) (Mξ)` with
//! Mξ = [x(kh+τ); u[k]] = [Φ(τ) Γ(τ) 0; 0 0 I] ξ. Its blocks are the discrete weights
//! Q_d, N_d, R_d, so the DARE of (Φ, Γ, Q_d, R_d, N_d) ([`crate::riccati::discrete`]) gives
//! the sampled controller that minimises the *continuous* cost among all ZOH inputs, and
//! for any sampled gain the cost from z[0] is z[0]ᵀ P z[0] with P the solution of the
//! closed loop's Stein equation `A_clᵀ P A_cl − P + [I; −K]ᵀ W [I; −K] = 0`.
//!
//! Convergence as h → 0 (τ = 0): the DARE solution X_d tends to the CARE solution X with
//! a second-order error, X_d − X = O(h²) (the ZOH restriction changes the optimal input
//! by O(h), and the cost is stationary at the optimum), while the gain K_d − K = O(h).
//! A naive discrete cost (Q h, R h, N = 0) gives only X_d − X = O(h). Tests check both
//! orders on the thesis rig.

use nalgebra::{Complex, DMatrix, DVector};

use crate::linalg::expm::expm;
use crate::linalg::stein::{SteinError, SteinSolver};
use crate::riccati::discrete::{solve_dare, DareError, DareOptions, DareSolution};

/// Why a sampled problem could not be formed or evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SampledError {
    /// The sample time is not a finite positive number of seconds.
    #[error("sample time {value} s is not accepted: a finite number > 0 s")]
    SampleTime {
        /// The offending sample time (s).
        value: f64,
    },
    /// The computation delay is not in [0, h].
    #[error("computation delay {value} s is not accepted: a finite number from 0 s to the sample time {sample_time} s")]
    Delay {
        /// The offending delay (s).
        value: f64,
        /// The sample time h (s).
        sample_time: f64,
    },
    /// The matrices are not finite or their shapes do not match.
    #[error("the sampled problem's matrices are not usable: {detail}")]
    Matrices {
        /// What is wrong.
        detail: String,
    },
    /// The block exponential overflowed.
    #[error("the matrix exponential over {time} s is not finite: the sample time is too long for this plant")]
    NotFinite {
        /// The interval (s).
        time: f64,
    },
    /// The sampled closed loop is not stable, so its cost is infinite.
    #[error("the sampled closed loop is unstable (spectral radius {spectral_radius} ≥ 1): its cost is infinite")]
    Unstable {
        /// max |z| of the closed-loop poles.
        spectral_radius: f64,
    },
    /// The closed-loop Stein equation failed.
    #[error("the closed loop's Stein equation could not be solved: {0}")]
    Stein(#[from] SteinError),
}

/// The exact discrete equivalent of a continuous plant and cost under a ZOH with a
/// computation delay.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct SampledLqr {
    /// Sample time h (s).
    pub sample_time_s: f64,
    /// Computation delay τ (s), 0 ≤ τ ≤ h.
    pub delay_s: f64,
    /// States of the continuous plant (n).
    pub plant_states: usize,
    /// Inputs (m).
    pub inputs: usize,
    /// Transition matrix of the sampled state z (n × n without delay, (n + m) × (n + m)
    /// with the previous input as the last m states).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub transition: DMatrix<f64>,
    /// Input matrix of u[k] (states × m).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub input: DMatrix<f64>,
    /// Q_d: the sampled cost's weight on z (units of the cost per state unit²).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub state_weight: DMatrix<f64>,
    /// N_d: the cross weight between z and u[k].
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub cross_weight: DMatrix<f64>,
    /// R_d: the weight on u[k] (0 when τ = h: u[k] acts only from the next sample on).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub input_weight: DMatrix<f64>,
}

/// W(t) = ∫0^t e^{Âᵀs} Q̂ e^{Âs} ds and e^{Ât} (Â = [A B; 0 0], Q̂ = [Q N; Nᵀ R]), both
/// from one block exponential (Van Loan 1978). `t` ≥ 0 (s); t = 0 gives W = 0, e^{Ât} = I.
pub fn sampled_cost(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n_cross: Option<&DMatrix<f64>>,
    t: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>), SampledError> {
    let n = a.nrows();
    let m = b.ncols();
    check_data(a, b, q, r, n_cross)?;
    if !(t.is_finite() && t >= 0.0) {
        return Err(SampledError::SampleTime { value: t });
    }
    let p = n + m;
    if t == 0.0 {
        return Ok((DMatrix::zeros(p, p), DMatrix::identity(p, p)));
    }
    let mut a_hat = DMatrix::<f64>::zeros(p, p);
    a_hat.view_mut((0, 0), (n, n)).copy_from(a);
    a_hat.view_mut((0, n), (n, m)).copy_from(b);
    let mut q_hat = DMatrix::<f64>::zeros(p, p);
    q_hat.view_mut((0, 0), (n, n)).copy_from(q);
    q_hat.view_mut((n, n), (m, m)).copy_from(r);
    if let Some(s) = n_cross {
        q_hat.view_mut((0, n), (n, m)).copy_from(s);
        q_hat.view_mut((n, 0), (m, n)).copy_from(&s.transpose());
    }
    let mut c = DMatrix::<f64>::zeros(2 * p, 2 * p);
    c.view_mut((0, 0), (p, p))
        .copy_from(&(-a_hat.transpose() * t));
    c.view_mut((0, p), (p, p)).copy_from(&(&q_hat * t));
    c.view_mut((p, p), (p, p)).copy_from(&(&a_hat * t));
    let e = expm(&c).ok_or(SampledError::NotFinite { time: t })?;
    let f12 = e.view((0, p), (p, p)).into_owned();
    let mut f22 = e.view((p, p), (p, p)).into_owned();
    // The lower rows of e^{Ât} are exactly [0 I] (Â has zero rows there).
    f22.view_mut((n, 0), (m, p)).fill(0.0);
    f22.view_mut((n, n), (m, m)).fill_with_identity();
    let w = crate::linalg::symmetric_part(&(f22.transpose() * f12));
    if w.iter().any(|v| !v.is_finite()) {
        return Err(SampledError::NotFinite { time: t });
    }
    Ok((w, f22))
}

fn check_data(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n_cross: Option<&DMatrix<f64>>,
) -> Result<(), SampledError> {
    let n = a.nrows();
    let m = b.ncols();
    let shapes_ok = n > 0
        && m > 0
        && a.ncols() == n
        && b.nrows() == n
        && q.shape() == (n, n)
        && r.shape() == (m, m)
        && n_cross.is_none_or(|s| s.shape() == (n, m));
    if !shapes_ok {
        return Err(SampledError::Matrices {
            detail: format!(
                "A is {}×{}, B {}×{}, Q {}×{}, R {}×{}{}: expected n × n, n × m, n × n, m × m (n, m ≥ 1)",
                a.nrows(),
                a.ncols(),
                b.nrows(),
                b.ncols(),
                q.nrows(),
                q.ncols(),
                r.nrows(),
                r.ncols(),
                n_cross
                    .map(|s| format!(", N {}×{}", s.nrows(), s.ncols()))
                    .unwrap_or_default()
            ),
        });
    }
    let finite = a
        .iter()
        .chain(b.iter())
        .chain(q.iter())
        .chain(r.iter())
        .chain(n_cross.into_iter().flat_map(|s| s.iter()))
        .all(|v| v.is_finite());
    if !finite {
        return Err(SampledError::Matrices {
            detail: "an entry is NaN or infinite".into(),
        });
    }
    Ok(())
}

impl SampledLqr {
    /// The sampled plant and cost of `x' = A x + B u` with cost weights Q, R (and cross
    /// weight N) at sample time `h` (s) with computation delay `delay` (s, 0 ≤ τ ≤ h).
    pub fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        n_cross: Option<&DMatrix<f64>>,
        h: f64,
        delay: f64,
    ) -> Result<Self, SampledError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(SampledError::SampleTime { value: h });
        }
        if !(delay.is_finite() && (0.0..=h).contains(&delay)) {
            return Err(SampledError::Delay {
                value: delay,
                sample_time: h,
            });
        }
        check_data(a, b, q, r, n_cross)?;
        let n = a.nrows();
        let m = b.ncols();
        if delay == 0.0 {
            let (w, e) = sampled_cost(a, b, q, r, n_cross, h)?;
            return Ok(Self {
                sample_time_s: h,
                delay_s: 0.0,
                plant_states: n,
                inputs: m,
                transition: e.view((0, 0), (n, n)).into_owned(),
                input: e.view((0, n), (n, m)).into_owned(),
                state_weight: w.view((0, 0), (n, n)).into_owned(),
                cross_weight: w.view((0, n), (n, m)).into_owned(),
                input_weight: w.view((n, n), (m, m)).into_owned(),
            });
        }
        let (w1, e1) = sampled_cost(a, b, q, r, n_cross, delay)?;
        let (w2, e2) = sampled_cost(a, b, q, r, n_cross, h - delay)?;
        let phi1 = e1.view((0, 0), (n, n));
        let gam1 = e1.view((0, n), (n, m));
        let phi2 = e2.view((0, 0), (n, n));
        let gam2 = e2.view((0, n), (n, m));
        let p = n + m;
        let mut transition = DMatrix::<f64>::zeros(p, p);
        transition
            .view_mut((0, 0), (n, n))
            .copy_from(&(phi2 * phi1));
        transition
            .view_mut((0, n), (n, m))
            .copy_from(&(phi2 * gam1));
        let mut input = DMatrix::<f64>::zeros(p, m);
        input.view_mut((0, 0), (n, m)).copy_from(&gam2);
        input.view_mut((n, 0), (m, m)).fill_with_identity();
        // The cost on ξ = [x; u[k−1]; u[k]] (n + 2m).
        let size = n + 2 * m;
        let mut joint = DMatrix::<f64>::zeros(size, size);
        joint.view_mut((0, 0), (p, p)).copy_from(&w1);
        let mut map = DMatrix::<f64>::zeros(p, size);
        map.view_mut((0, 0), (n, n)).copy_from(&phi1);
        map.view_mut((0, n), (n, m)).copy_from(&gam1);
        map.view_mut((n, p), (m, m)).fill_with_identity();
        joint += map.transpose() * w2 * &map;
        let joint = crate::linalg::symmetric_part(&joint);
        if joint
            .iter()
            .chain(transition.iter())
            .any(|v| !v.is_finite())
        {
            return Err(SampledError::NotFinite { time: h });
        }
        Ok(Self {
            sample_time_s: h,
            delay_s: delay,
            plant_states: n,
            inputs: m,
            transition,
            input,
            state_weight: joint.view((0, 0), (p, p)).into_owned(),
            cross_weight: joint.view((0, p), (p, m)).into_owned(),
            input_weight: joint.view((p, p), (m, m)).into_owned(),
        })
    }

    /// Whether the previous input is a state (τ > 0).
    pub fn has_delay_state(&self) -> bool {
        self.delay_s > 0.0
    }

    /// States of the sampled model: n, or n + m with a delay.
    pub fn states(&self) -> usize {
        self.transition.nrows()
    }

    /// The sampled LQR: the stabilising DARE solution of (Φ, Γ, Q_d, R_d, N_d); its cost
    /// from z[0] is z[0]ᵀ X z[0], the continuous cost of the sampled loop.
    pub fn solve(&self, options: &DareOptions) -> Result<DareSolution, DareError> {
        solve_dare(
            &self.transition,
            &self.input,
            &self.state_weight,
            &self.input_weight,
            Some(&self.cross_weight),
            options,
        )
    }

    /// The continuous gain K (m × n, u = −K x) implemented by the sampler (emulation):
    /// [K, 0] on z, the previous input unused.
    pub fn emulated_gain(
        &self,
        continuous_gain: &DMatrix<f64>,
    ) -> Result<DMatrix<f64>, SampledError> {
        if continuous_gain.shape() != (self.inputs, self.plant_states)
            || continuous_gain.iter().any(|v| !v.is_finite())
        {
            return Err(SampledError::Matrices {
                detail: format!(
                    "the continuous gain is {}×{} (or not finite), expected {}×{}",
                    continuous_gain.nrows(),
                    continuous_gain.ncols(),
                    self.inputs,
                    self.plant_states
                ),
            });
        }
        let mut k = DMatrix::<f64>::zeros(self.inputs, self.states());
        k.view_mut((0, 0), (self.inputs, self.plant_states))
            .copy_from(continuous_gain);
        Ok(k)
    }

    /// The closed loop Φ − Γ K of a sampled gain K (m × states, u[k] = −K z[k]).
    pub fn closed_loop(&self, gain: &DMatrix<f64>) -> Result<DMatrix<f64>, SampledError> {
        if gain.shape() != (self.inputs, self.states()) || gain.iter().any(|v| !v.is_finite()) {
            return Err(SampledError::Matrices {
                detail: format!(
                    "the sampled gain is {}×{} (or not finite), expected {}×{}",
                    gain.nrows(),
                    gain.ncols(),
                    self.inputs,
                    self.states()
                ),
            });
        }
        Ok(&self.transition - &self.input * gain)
    }

    /// P with z[0]ᵀ P z[0] = the continuous cost ∫0^∞ (xᵀQx + 2xᵀNu + uᵀRu) dt of the loop
    /// u[k] = −K z[k]: the closed-loop Stein equation with the sampled cost. An unstable
    /// loop is [`SampledError::Unstable`].
    pub fn cost_matrix(&self, gain: &DMatrix<f64>) -> Result<DMatrix<f64>, SampledError> {
        let acl = self.closed_loop(gain)?;
        let rho = crate::riccati::discrete::spectral_radius(&acl).unwrap_or(f64::INFINITY);
        if !(rho < 1.0) {
            return Err(SampledError::Unstable {
                spectral_radius: rho,
            });
        }
        let ng = &self.cross_weight * gain;
        let stage = &self.state_weight - &ng - ng.transpose()
            + gain.transpose() * &self.input_weight * gain;
        Ok(SteinSolver::new(&acl)?.solve(&stage)?)
    }

    /// z[0] for a plant state x(0), the previous input (if a state) zero.
    pub fn initial_state(&self, x0: &DVector<f64>) -> DVector<f64> {
        let mut z = DVector::zeros(self.states());
        for (i, v) in x0.iter().take(self.plant_states).enumerate() {
            z[i] = *v;
        }
        z
    }
}

/// The s-plane pole equivalent to a z-plane pole: s = ln(z)/h (rad/s), principal branch
/// (|Im s| ≤ π/h). `None` for z = 0 (a pure delay's pole, which has no equivalent) or a
/// non-finite result.
pub fn s_plane_pole(z: Complex<f64>, h: f64) -> Option<Complex<f64>> {
    if z.norm() == 0.0 {
        return None;
    }
    let s = z.ln() / h;
    (s.re.is_finite() && s.im.is_finite()).then_some(s)
}
