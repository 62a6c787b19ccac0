//! Time-domain frequency weighting of a sampled acceleration: the exact first-order-hold
//! discretisation of the realisation [`WeightingFilter`](super::WeightingFilter)
//! (ISO 2631-1:1997 Annex A; ISO 8041-1:2017; docs/model.md section 3.3).

use crate::linalg::expm::Discretisation;

use super::{ComfortError, Weighting};

/// Weight a sampled acceleration: `a_w[k]` (m/s²) for samples `a[k] = a(k Δt)` (m/s²),
/// k = 0 … N − 1, with `time_step_s` = Δt (s).
///
/// The continuous input is taken to be the linear interpolation of the samples (first-order
/// hold), and the filter x' = A x + b a, a_w = c x + d a of [`Weighting::state_space`]
/// starts at rest, x(0) = 0. The step is the exact solution for that input
/// ([`Discretisation`], Van Loan 1978):
///
/// ```text
///     x[k+1] = Φ x[k] + (Γ0 − Γ1) a[k] + Γ1 a[k+1],     a_w[k] = c x[k] + d a[k]
/// ```
///
/// with Φ = e^{AΔt}, Γ0 = ∫0^Δt e^{As} ds b and Γ1 = (1/Δt) ∫0^Δt e^{A(Δt−s)} s ds b.
/// The result is exact for a piecewise-linear input at any Δt, so there is no stability
/// or accuracy limit on the step itself. Δt must instead resolve the *signal*: for a
/// sampled sine of frequency f, the linear interpolation has the fundamental amplitude
/// sinc²(fΔt) ≈ 1 − (π f Δt)²/3 of the sine (e.g. −1.3·10⁻⁴ at 6.3 Hz and −1.3·10⁻³ at
/// 20 Hz with Δt = 1 ms), plus images at n/Δt ± f that alias back onto f at the samples;
/// the discrete gain is Σ_n sinc²(fΔt + n) H(f + n/Δt).
///
/// Because the filter starts at rest, `a_w[0] = d a[0] = 0`, and a signal that does not
/// start from rest (a sine, a constant offset such as gravity) shows the filter's start-up
/// transient. It decays like e^{−t ω1/√2} (ω1/√2 ≈ 1.78 1/s, the slowest pole), to about
/// 2·10⁻⁸ of its initial size after 10 s; discard that part before computing a metric of
/// a steady signal.
///
/// An empty series gives an empty result.
///
/// # Errors
/// [`ComfortError::TimeStep`] for a Δt that is not finite and > 0;
/// [`ComfortError::Sample`] for the first non-finite sample;
/// [`ComfortError::Discretisation`] if the matrix exponential over Δt cannot be formed;
/// [`ComfortError::Overflow`] if the filter state or output overflows (inputs near the
/// largest `f64`).
pub fn weight_series(
    weighting: Weighting,
    samples_m_per_s2: &[f64],
    time_step_s: f64,
) -> Result<Vec<f64>, ComfortError> {
    if !(time_step_s.is_finite() && time_step_s > 0.0) {
        return Err(ComfortError::TimeStep {
            value_s: time_step_s,
        });
    }
    if let Some((index, &value)) = samples_m_per_s2
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
    {
        return Err(ComfortError::Sample {
            index,
            value_m_per_s2: value,
        });
    }
    let Some(&first) = samples_m_per_s2.first() else {
        return Ok(Vec::new());
    };
    let mut stepper = WeightingStepper::new(weighting, time_step_s)?;
    let mut out = Vec::with_capacity(samples_m_per_s2.len());
    out.push(stepper.start(first));
    for (k, &u_next) in samples_m_per_s2.iter().enumerate().skip(1) {
        let y = stepper.step(u_next);
        if !(y.is_finite() && stepper.state_is_finite()) {
            return Err(ComfortError::Overflow {
                index: k,
                input_m_per_s2: u_next,
            });
        }
        out.push(y);
    }
    Ok(out)
}

/// The weighting filter as a sample-by-sample recursion, for signals that are produced
/// one sample at a time and need not be stored: the same exact first-order-hold step as
/// [`weight_series`], which is built on it.
#[derive(Debug, Clone)]
pub struct WeightingStepper {
    n: usize,
    /// Φ, row-major.
    phi: Vec<f64>,
    gamma_now: Vec<f64>,
    gamma_next: Vec<f64>,
    c: Vec<f64>,
    d: f64,
    x: Vec<f64>,
    x_next: Vec<f64>,
    u_prev: f64,
}

impl WeightingStepper {
    /// The recursion for `weighting` at time step `time_step_s` (s), at rest.
    ///
    /// # Errors
    /// [`ComfortError::TimeStep`] for a Δt that is not finite and > 0;
    /// [`ComfortError::Discretisation`] if the matrix exponential cannot be formed.
    pub fn new(weighting: Weighting, time_step_s: f64) -> Result<Self, ComfortError> {
        if !(time_step_s.is_finite() && time_step_s > 0.0) {
            return Err(ComfortError::TimeStep {
                value_s: time_step_s,
            });
        }
        let filter = weighting.state_space();
        let disc = Discretisation::new(&filter.a, &filter.b, time_step_s).map_err(|reason| {
            ComfortError::Discretisation {
                time_step_s,
                reason,
            }
        })?;
        let n = filter.order();
        Ok(Self {
            n,
            phi: (0..n * n)
                .map(|k| disc.transition[(k / n, k % n)])
                .collect(),
            gamma_now: (0..n)
                .map(|i| disc.hold_input[(i, 0)] - disc.ramp_input[(i, 0)])
                .collect(),
            gamma_next: (0..n).map(|i| disc.ramp_input[(i, 0)]).collect(),
            c: (0..n).map(|j| filter.c[(0, j)]).collect(),
            d: filter.d,
            x: vec![0.0; n],
            x_next: vec![0.0; n],
            u_prev: 0.0,
        })
    }

    /// Restart at rest with the first sample `a0` (m/s²); returns a_w\[0\] = d a0 (m/s²).
    pub fn start(&mut self, a0_m_per_s2: f64) -> f64 {
        self.x.iter_mut().for_each(|v| *v = 0.0);
        self.u_prev = a0_m_per_s2;
        self.d * a0_m_per_s2
    }

    /// Advance by one sample to the input `a_next` (m/s²); returns a_w at that sample
    /// (m/s²). Non-finite values propagate: check [`Self::state_is_finite`].
    pub fn step(&mut self, a_next_m_per_s2: f64) -> f64 {
        let n = self.n;
        let u_now = self.u_prev;
        for (i, xi) in self.x_next.iter_mut().enumerate() {
            let row = &self.phi[i * n..(i + 1) * n];
            let mut s = self.gamma_now[i] * u_now + self.gamma_next[i] * a_next_m_per_s2;
            for (p, xj) in row.iter().zip(&self.x) {
                s += p * xj;
            }
            *xi = s;
        }
        std::mem::swap(&mut self.x, &mut self.x_next);
        self.u_prev = a_next_m_per_s2;
        self.c
            .iter()
            .zip(&self.x)
            .map(|(ci, xi)| ci * xi)
            .sum::<f64>()
            + self.d * a_next_m_per_s2
    }

    /// True while every filter state is finite.
    pub fn state_is_finite(&self) -> bool {
        self.x.iter().all(|v| v.is_finite())
    }
}
