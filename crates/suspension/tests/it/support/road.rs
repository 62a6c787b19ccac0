//! Shared statistics for the road tests: the sampling error of a Welch estimate, from
//! the window alone (no library code).

use std::f64::consts::TAU;

/// Number of standard errors allowed for a statistic of a correct implementation. With
/// fixed seeds every test is deterministic; 5 σ is what a correct implementation meets
/// with probability 1 − 6e−7 for any seed.
pub const Z: f64 = 5.0;

/// Periodic Hann window of length `l` (the window the library documents).
pub fn hann(l: usize) -> Vec<f64> {
    (0..l)
        .map(|m| 0.5 * (1.0 - (TAU * m as f64 / l as f64).cos()))
        .collect()
}

/// |Σ_m w_m w_{m+shift} e^{−j2π d m / l}| for the periodic Hann window, the overlap of a
/// segment with one `shift` samples later, at a bin offset `d`.
fn overlap_transform(w: &[f64], shift: usize, d: i64) -> f64 {
    let l = w.len();
    let (mut re, mut im) = (0.0, 0.0);
    for m in 0..l - shift {
        let weight = w[m] * w[m + shift];
        let angle = -TAU * d as f64 * m as f64 / l as f64;
        re += weight * angle.cos();
        im += weight * angle.sin();
    }
    re.hypot(im)
}

/// Relative standard deviation of (1/B) Σ_{k=k_lo}^{k_hi} P̂_k / E[P̂_k], the Welch
/// estimate (Hann, segments `l`, hop l/2, `segments` K) averaged over the bins
/// k_lo..=k_hi, for a Gaussian process whose spectrum is flat over a few bins.
///
/// Derivation: the windowed DFTs X_s(k) of segments s are jointly Gaussian, and for
/// such variables cov(|X|², |Y|²) = |E[X Ȳ]|² + |E[X Y]|² (Isserlis). For a locally
/// white input E[X_s(i) X̄_{s'}(j)] ∝ Σ_m w_m w_{m+Δ h} e^{−j2π(i−j)m/l} with Δ = s' − s,
/// and E[X_s(i) X_{s'}(j)] the same at i + j; segments more than one hop apart do not
/// overlap. So var = Σ_{Δ=−1}^{1} (K − |Δ|) Σ_{i,j} (|C_Δ(i−j)|² + |C_Δ(i+j)|²) / (K B C_0)²,
/// C_0 = Σ w².
pub fn welch_band_relative_sd(l: usize, segments: usize, k_lo: usize, k_hi: usize) -> f64 {
    assert!(k_lo >= 1 && k_hi >= k_lo && 2 * k_hi < l);
    let w = hann(l);
    let h = l / 2;
    let c0: f64 = w.iter().map(|x| x * x).sum();
    let bins = (k_hi - k_lo + 1) as i64;
    let mut total = 0.0;
    for shift_segments in [0usize, 1] {
        let pairs = if shift_segments == 0 {
            segments as f64
        } else {
            // Δ = +1 and Δ = −1, K − 1 pairs each; |C_{−1}(d)| = |C_{+1}(−d)| and the
            // sum over i, j is symmetric in d, so both lags give the same total.
            2.0 * (segments as f64 - 1.0)
        };
        if pairs <= 0.0 {
            continue;
        }
        let shift = shift_segments * h;
        // Σ_{i,j} |C(i − j)|²: offset d occurs B − |d| times.
        let mut sum = 0.0;
        for d in -(bins - 1)..bins {
            let c = overlap_transform(&w, shift, d) / c0;
            sum += (bins - d.abs()) as f64 * c * c;
        }
        // Σ_{i,j} |C(i + j)|²: i + j = t occurs min(t − 2k_lo, 2k_hi − t) + 1 times.
        let (lo, hi) = (2 * k_lo as i64, 2 * k_hi as i64);
        for t in lo..=hi {
            let count = ((t - lo).min(hi - t) + 1) as f64;
            let c = overlap_transform(&w, shift, t) / c0;
            sum += count * c * c;
        }
        total += pairs * sum;
    }
    let kb = segments as f64 * bins as f64;
    (total / (kb * kb)).sqrt()
}

/// The bins k with f_lo ≤ k Δf ≤ f_hi.
pub fn bin_range(resolution_hz: f64, f_lo: f64, f_hi: f64) -> (usize, usize) {
    let k_lo = (f_lo / resolution_hz).ceil() as usize;
    let k_hi = (f_hi / resolution_hz).floor() as usize;
    (k_lo, k_hi)
}

/// (1/B) Σ_{k=k_lo}^{k_hi} psd_k / expected(f_k).
pub fn mean_ratio(
    frequency_hz: &[f64],
    psd: &[f64],
    k_lo: usize,
    k_hi: usize,
    expected: impl Fn(f64) -> f64,
) -> f64 {
    let sum: f64 = (k_lo..=k_hi)
        .map(|k| psd[k] / expected(frequency_hz[k]))
        .sum();
    sum / (k_hi - k_lo + 1) as f64
}
