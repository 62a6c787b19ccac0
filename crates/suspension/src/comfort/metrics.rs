//! Metrics of a sampled weighted acceleration `a_w[k] = a_w(k Δt)`, k = 0 … N − 1 (m/s²):
//! the r.m.s. value, the vibration dose value and the maximum transient vibration value
//! (ISO 2631-1:1997 clause 6; docs/model.md section 3.3).
//!
//! Each sample stands for an interval of length Δt (rectangle rule), so the series lasts
//! T = N Δt. All three are computed on the samples scaled by their largest magnitude, so
//! squares and fourth powers never overflow; a result that still cannot be represented is
//! an error, never an infinity.

use super::ComfortError;

/// Integration time τ (s) of the running r.m.s. value behind
/// [`maximum_transient_vibration_value`]: 1 s (ISO 2631-1:1997, 6.3.1).
pub const MTVV_INTEGRATION_TIME_S: f64 = 1.0;

/// Check that every sample is finite and that there is at least one; return max |a|.
fn checked_peak(samples_m_per_s2: &[f64]) -> Result<f64, ComfortError> {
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
    if samples_m_per_s2.is_empty() {
        return Err(ComfortError::EmptySeries);
    }
    Ok(samples_m_per_s2.iter().fold(0.0, |m, v| v.abs().max(m)))
}

fn check_time_step(time_step_s: f64) -> Result<(), ComfortError> {
    if time_step_s.is_finite() && time_step_s > 0.0 {
        Ok(())
    } else {
        Err(ComfortError::TimeStep {
            value_s: time_step_s,
        })
    }
}

/// The r.m.s. value (m/s²) of a sampled weighted acceleration (m/s²):
/// a_w = ((1/T) ∫0^T a_w(t)² dt)^{1/2} (ISO 2631-1:1997, 6.1; docs/model.md section 3.3), by the rectangle
/// rule: `a_w = ((1/N) Σ_k a_w[k]²)^{1/2}`, which needs no time step.
///
/// # Errors
/// [`ComfortError::Sample`] for the first non-finite sample;
/// [`ComfortError::EmptySeries`] without samples.
pub fn rms(samples_m_per_s2: &[f64]) -> Result<f64, ComfortError> {
    let peak = checked_peak(samples_m_per_s2)?;
    if peak == 0.0 {
        return Ok(0.0);
    }
    let sum: f64 = samples_m_per_s2.iter().map(|v| (v / peak).powi(2)).sum();
    // The mean of the scaled squares is ≤ 1; clamping the rounding keeps the result at
    // most the (finite) peak.
    Ok(peak * (sum / samples_m_per_s2.len() as f64).min(1.0).sqrt())
}

/// The vibration dose value (m/s^1.75) of a sampled weighted acceleration (m/s²) with
/// time step `time_step_s` (s): VDV = (∫0^T a_w(t)⁴ dt)^{1/4}, not divided by T
/// (ISO 2631-1:1997, 6.3.2; docs/model.md section 3.3), by the rectangle rule:
/// `VDV = (Δt Σ_k a_w[k]⁴)^{1/4}`. So a constant a gives |a| T^{1/4} with T = N Δt.
///
/// # Errors
/// [`ComfortError::TimeStep`] for a Δt that is not finite and > 0;
/// [`ComfortError::Sample`] for the first non-finite sample;
/// [`ComfortError::EmptySeries`] without samples;
/// [`ComfortError::NotFinite`] if the dose overflows.
pub fn vdv(samples_m_per_s2: &[f64], time_step_s: f64) -> Result<f64, ComfortError> {
    check_time_step(time_step_s)?;
    let peak = checked_peak(samples_m_per_s2)?;
    if peak == 0.0 {
        return Ok(0.0);
    }
    let sum: f64 = samples_m_per_s2.iter().map(|v| (v / peak).powi(4)).sum();
    let dose = peak * (time_step_s.sqrt().sqrt()) * sum.sqrt().sqrt();
    if dose.is_finite() {
        Ok(dose)
    } else {
        Err(ComfortError::NotFinite {
            quantity: "vibration dose value",
            unit: "m/s^1.75",
        })
    }
}

/// The maximum transient vibration value (m/s²) of a sampled weighted acceleration (m/s²)
/// with time step `time_step_s` (s): the largest running r.m.s. value with linear
/// integration over τ = [`MTVV_INTEGRATION_TIME_S`] = 1 s,
///
/// ```text
///     a_w(t0) = ((1/τ) ∫_{t0−τ}^{t0} a_w(t)² dt)^{1/2},     MTVV = max_{t0} a_w(t0)
/// ```
///
/// (ISO 2631-1:1997, 6.3.1). Discretely, a window is W = round(τ/Δt) consecutive samples
/// and `a_w(t0) = ((1/W) Σ a_w[k]²)^{1/2}` over each window that lies wholly inside the
/// series (windows reaching before the first sample are not formed). When τ/Δt is not an
/// integer, the window lasts W Δt, within Δt/2 of τ.
///
/// # Errors
/// [`ComfortError::TimeStep`] for a Δt that is not finite and > 0;
/// [`ComfortError::TimeStepTooLong`] for Δt > τ;
/// [`ComfortError::Sample`] for the first non-finite sample;
/// [`ComfortError::EmptySeries`] without samples;
/// [`ComfortError::SeriesTooShort`] for fewer than W samples.
pub fn maximum_transient_vibration_value(
    samples_m_per_s2: &[f64],
    time_step_s: f64,
) -> Result<f64, ComfortError> {
    check_time_step(time_step_s)?;
    if time_step_s > MTVV_INTEGRATION_TIME_S {
        return Err(ComfortError::TimeStepTooLong {
            value_s: time_step_s,
            limit_s: MTVV_INTEGRATION_TIME_S,
        });
    }
    let peak = checked_peak(samples_m_per_s2)?;
    let n = samples_m_per_s2.len();
    // Δt ≤ τ gives a window of at least one sample; compare as f64 before converting, so a
    // tiny Δt (a window longer than any slice) cannot wrap.
    let window_f = (MTVV_INTEGRATION_TIME_S / time_step_s).round();
    if window_f > n as f64 {
        return Err(ComfortError::SeriesTooShort {
            samples: n,
            duration_s: n as f64 * time_step_s,
            // Saturating conversion; only reported.
            required: window_f as usize,
            required_s: window_f * time_step_s,
        });
    }
    let window = (window_f as usize).max(1);
    if peak == 0.0 {
        return Ok(0.0);
    }
    let squares: Vec<f64> = samples_m_per_s2
        .iter()
        .map(|v| (v / peak).powi(2))
        .collect();
    // Sliding sum, recomputed from scratch at every multiple of the window length so that
    // the rounding of the additions and subtractions cannot accumulate over the series.
    let mut sum: f64 = squares[..window].iter().sum();
    let mut best = sum;
    for end in window..n {
        if end % window == 0 {
            sum = squares[end + 1 - window..=end].iter().sum();
        } else {
            sum += squares[end] - squares[end - window];
        }
        best = best.max(sum);
    }
    // The window mean of the scaled squares lies in [0, 1]; clamping the rounding of the
    // sliding sum keeps the result at most the (finite) peak.
    Ok(peak * (best / window as f64).clamp(0.0, 1.0).sqrt())
}
