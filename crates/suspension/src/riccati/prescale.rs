//! Scaling of the whole CARE to unit size before either method, so that data whose
//! entries reach 1e±300 are solved where the solution is representable.
//!
//! Three exact power-of-two changes of unit (no rounding, barring underflow of entries
//! that are negligible beside the others):
//!
//! * time: the CARE divided by τ has the same X, with A/τ, G/τ, Q/τ (the Hamiltonian's
//!   eigenvalues, of size max(‖A‖, √(‖G‖‖Q‖)), become of order one);
//! * solution: X = σ X̃ turns G into σG and Q into Q/σ, as SLICOT SB02MD's norm scaling;
//! * input: B/β with R/β² leaves G = B R⁻¹ Bᵀ unchanged, so G is formed from B and R of
//!   unit size and never overflows or underflows on its own.
//!
//! The level σ ≈ ‖X‖ comes from the scalar equation 2αx − γx² + κ = 0 with α = ‖A‖_F,
//! γ = ‖G‖_F, κ = ‖Q‖_F. When √(γκ) is not far below α (within 2²⁰), that is
//! σ = √(κ/γ) (SB02MD's choice, the geometric mean of the two limits below). When A
//! dominates, X is either about 2α/γ (an unstable or marginal mode must be moved: the
//! cost of control decides) or about κ/(2α) (A is stable: X is nearly the Lyapunov
//! solution of A and Q), and SB02MD's σ would leave X̃ at 2α/√(γκ) or its inverse, far
//! from one: the stable subspace of the Hamiltonian is then not a usable graph
//! (`{"a": 1, "b": 1, "q": 1, "r": 1e300}` failed so). The spectrum of A/τ decides which.
//!
//! A problem whose scales are all within 2^±64 and where A does not dominate is left
//! exactly as given (the scaling is the identity), so moderate problems, the thesis rig
//! among them, are solved bit for bit as before.

use nalgebra::DMatrix;

/// Largest |exponent| of the scales for which a problem counts as moderate.
const MODERATE_EXPONENT: i32 = 64;
/// How far (in powers of two) √(γκ) may fall below α before A is said to dominate.
const DOMINANCE_EXPONENT: f64 = 20.0;

/// Largest exponent of R̃'s entries: beyond it G̃ = B̃R̃⁻¹B̃ᵀ (below 2⁻⁹⁰⁰ beside the
/// unit-size Ã and Q̃) is negligible to far below rounding, and R̃ is capped there (`r_cap`)
/// rather than overflowing; the gain's exponent accounts for the cap, so K stays exact.
const R_EXPONENT_CAP: i32 = 900;

/// The problem's units as powers of two: A = 2^time Ã, X = 2^solution X̃, B = 2^input B̃,
/// R = 2^(2 input − time + solution + r_cap) R̃, Q = 2^(solution + time) Q̃; then
/// K = 2^(time − input − r_cap) K̃ and the closed-loop poles are 2^time those of the
/// scaled loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct ProblemScaling {
    pub(crate) time: i32,
    pub(crate) solution: i32,
    pub(crate) input: i32,
    pub(crate) r_cap: i32,
    /// The balancing after this scaling is centred (the level of X chosen here).
    pub(crate) centred: bool,
}

/// The scalings to try, in order: SB02MD's level of X, then (when A dominates) the level
/// the scalar model gives, with centred balancing.
pub(crate) struct Candidates {
    pub(crate) first: ProblemScaling,
    pub(crate) second: Option<ProblemScaling>,
    /// Every scale within 2^±64: when the candidates fail, the data as given are tried
    /// last, and their verdict stands.
    pub(crate) moderate: bool,
}

/// Exponent e with 2^e ≤ max |m_ij| < 2^(e+1) (0 for a zero matrix).
fn max_exponent(m: &DMatrix<f64>) -> i32 {
    let max = m.iter().fold(0.0_f64, |acc, v| acc.max(v.abs()));
    if max > 0.0 && max.is_finite() {
        max.log2().floor() as i32
    } else {
        0
    }
}

/// m · 2^e, in two exact steps so that 2^e itself never over- or underflows.
pub(crate) fn times_power_of_two(m: &DMatrix<f64>, e: i32) -> DMatrix<f64> {
    if e == 0 {
        return m.clone();
    }
    let e1 = e / 2;
    let (f1, f2) = (2f64.powi(e1), 2f64.powi(e - e1));
    m.map(|v| v * f1 * f2)
}

/// v · 2^e (as [`times_power_of_two`]).
pub(crate) fn scalar_times_power_of_two(v: f64, e: i32) -> f64 {
    let e1 = e / 2;
    v * 2f64.powi(e1) * 2f64.powi(e - e1)
}

impl ProblemScaling {
    pub(crate) const IDENTITY: Self = Self {
        time: 0,
        solution: 0,
        input: 0,
        r_cap: 0,
        centred: false,
    };

    pub(crate) fn is_identity(&self) -> bool {
        *self == Self::IDENTITY
    }

    /// The scaling of (A, B, Q, R) (finite, shapes checked). When R/2^e is not positive
    /// definite the identity is returned: the caller's own check reports R.
    pub(crate) fn compute(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> Candidates {
        let identity = Candidates {
            first: Self::IDENTITY,
            second: None,
            moderate: true,
        };
        let eb = max_exponent(b);
        let er = max_exponent(r);
        let b0 = times_power_of_two(b, -eb);
        let r0 = crate::linalg::symmetric_part(&times_power_of_two(r, -er));
        let Some(chol) = r0.cholesky() else {
            return identity;
        };
        // G = 2^(2eb − er) B0 R0⁻¹ B0ᵀ = 2^(2eb − er) WᵀW with W = L⁻¹ B0ᵀ.
        let Some(w) = chol.l().solve_lower_triangular(&b0.transpose()) else {
            return identity;
        };
        let g0 = w.transpose() * &w;
        let log2 = |v: f64| if v > 0.0 { v.log2() } else { f64::NEG_INFINITY };
        let lg = log2(crate::linalg::frobenius_norm(&g0)) + f64::from(2 * eb - er);
        let la = log2(crate::linalg::frobenius_norm(a));
        let lq = log2(crate::linalg::frobenius_norm(q));
        let lgq = 0.5 * (lg + lq);
        if !lg.is_finite() && !la.is_finite() {
            return identity;
        }
        let lmu = la.max(lgq);
        let time = if lmu.is_finite() {
            lmu.round() as i32
        } else {
            0
        };
        let a_dominates = la.is_finite() && lgq.is_finite() && !(lgq >= la - DOMINANCE_EXPONENT);
        let geometric = if lg.is_finite() && lq.is_finite() {
            (0.5 * (lq - lg)).round() as i32
        } else {
            0
        };
        let dominant = if a_dominates && lg.is_finite() {
            // Unstable or marginal modes (judged on A/τ, of unit size) set X ≈ 2α/γ.
            let a_unit = times_power_of_two(a, -time);
            let moves = crate::linalg::eigenvalues(&crate::linalg::balance(&a_unit).0)
                .is_none_or(|ev| ev.iter().any(|z| z.re >= -1e-8));
            if moves {
                Some(((la + 1.0 - lg).round() as i32, false))
            } else if lq.is_finite() {
                Some(((lq - la - 1.0).round() as i32, true))
            } else {
                None
            }
        } else {
            None
        };
        let moderate = [time, geometric, eb, er]
            .iter()
            .all(|e| e.abs() <= MODERATE_EXPONENT);
        if moderate && dominant.is_none() {
            return identity;
        }
        // R̃ may be capped only where X̃ is of order one (A stable and dominant): there
        // X̃G̃X̃ ≤ 2⁻⁹⁰⁰ is far below rounding. Elsewhere a cap would change the problem
        // (a tiny G̃ is what makes X̃ large), so such a candidate is not tried.
        let make = |solution: i32, centred: bool, may_cap: bool| {
            let r_top = er - (2 * eb - time + solution);
            let r_cap = (r_top - R_EXPONENT_CAP).max(0);
            (r_cap == 0 || may_cap).then_some(Self {
                time,
                solution,
                input: eb,
                r_cap,
                centred,
            })
        };
        let first = make(geometric, false, false);
        let second = dominant.and_then(|(s, stable)| make(s, true, stable));
        match (first, second) {
            (Some(first), second) => Candidates {
                first,
                second,
                moderate,
            },
            (None, Some(second)) => Candidates {
                first: second,
                second: None,
                moderate,
            },
            // Nothing representable to try: the unscaled data go to the solver, whose
            // own checks then report what fails.
            (None, None) => identity,
        }
    }

    /// (Ã, B̃, Q̃, R̃).
    pub(crate) fn apply(
        &self,
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> [DMatrix<f64>; 4] {
        [
            times_power_of_two(a, -self.time),
            times_power_of_two(b, -self.input),
            times_power_of_two(q, -(self.solution + self.time)),
            times_power_of_two(
                r,
                -(2 * self.input - self.time + self.solution + self.r_cap),
            ),
        ]
    }

    /// log2 of the gain's unit: K = 2^gain_exponent K̃.
    pub(crate) fn gain_exponent(&self) -> i32 {
        self.time - self.input - self.r_cap
    }
}

/// ‖B R⁻¹ Bᵀ‖_F formed from B and R of unit size (∞ beyond the double range), for
/// messages.
pub(crate) fn gain_weight_norm(b: &DMatrix<f64>, r: &DMatrix<f64>) -> f64 {
    let eb = max_exponent(b);
    let er = max_exponent(r);
    let b0 = times_power_of_two(b, -eb);
    let r0 = crate::linalg::symmetric_part(&times_power_of_two(r, -er));
    let Some(w) = r0
        .cholesky()
        .and_then(|c| c.l().solve_lower_triangular(&b0.transpose()))
    else {
        return f64::NAN;
    };
    scalar_times_power_of_two(
        crate::linalg::frobenius_norm(&(w.transpose() * &w)),
        2 * eb - er,
    )
}

/// K = R⁻¹BᵀX = 2^(eb − er) R0⁻¹ B0ᵀ X with B0, R0 of unit size (B = 2^eb B0,
/// R = 2^er R0), so that neither R⁻¹ nor BᵀX over- or underflows on its own; `None` if R0
/// has no Cholesky factor.
pub(crate) fn gain_from_solution(
    b: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let eb = max_exponent(b);
    let er = max_exponent(r);
    let ex = max_exponent(x);
    let b0 = times_power_of_two(b, -eb);
    let r0 = crate::linalg::symmetric_part(&times_power_of_two(r, -er));
    let x0 = times_power_of_two(x, -ex);
    let k0 = r0.cholesky()?.solve(&(b0.transpose() * x0));
    Some(times_power_of_two(&k0, eb - er + ex))
}
