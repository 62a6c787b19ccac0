//! Welch's power spectral density estimate (Welch, "The use of fast Fourier transform
//! for the estimation of power spectra: a method based on time averaging over short,
//! modified periodograms", IEEE Trans. Audio Electroacoust. 15(2), 1967).

use std::f64::consts::TAU;

use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;

use super::{require_positive, RoadError};

/// A one-sided power spectral density estimate.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct Psd {
    /// Frequencies f_k = k/(L Δt), k = 0 … ⌊L/2⌋ (Hz).
    pub frequency_hz: Vec<f64>,
    /// One-sided PSD at `frequency_hz` (unit²/Hz, where unit is that of the samples), so
    /// that Σ_k PSD_k · Δf approximates the mean square.
    pub one_sided_psd: Vec<f64>,
    /// Number of averaged segments K (1).
    pub segments: usize,
    /// Segment length L (samples, 1).
    pub segment_length: usize,
    /// Frequency spacing Δf = 1/(L Δt) (Hz).
    pub resolution_hz: f64,
}

impl Psd {
    /// The estimate averaged over fractional-octave bands (`bands_per_octave` ≥ 1 per
    /// octave, e.g. 6), for display on a logarithmic frequency axis: each band
    /// [f_c 2^(−1/(2b)), f_c 2^(1/(2b))) with centres f_c = 2^(i/b) Hz holds the mean of
    /// the PSD values in it (unit²/Hz) and is reported at the mean of their frequencies.
    /// Empty bands (below a few times the resolution) are skipped, so at low frequency the
    /// result keeps the individual bins. The mean of a PSD over a band is the band's
    /// power divided by its width, so band powers are preserved to the bin quantisation.
    /// The DC bin is left out. `bands_per_octave` of 0 gives an empty result.
    pub fn band_averaged(&self, bands_per_octave: usize) -> Psd {
        let mut frequency_hz = Vec::new();
        let mut one_sided_psd = Vec::new();
        if bands_per_octave > 0 {
            let b = bands_per_octave as f64;
            let band_of = |f: f64| (b * f.log2() + 0.5).floor() as i64;
            let mut current: Option<(i64, f64, f64, usize)> = None;
            for (&f, &p) in self.frequency_hz.iter().zip(&self.one_sided_psd) {
                if !(f > 0.0) {
                    continue;
                }
                let band = band_of(f);
                match &mut current {
                    Some((id, sf, sp, n)) if *id == band => {
                        *sf += f;
                        *sp += p;
                        *n += 1;
                    }
                    _ => {
                        if let Some((_, sf, sp, n)) = current.take() {
                            frequency_hz.push(sf / n as f64);
                            one_sided_psd.push(sp / n as f64);
                        }
                        current = Some((band, f, p, 1));
                    }
                }
            }
            if let Some((_, sf, sp, n)) = current {
                frequency_hz.push(sf / n as f64);
                one_sided_psd.push(sp / n as f64);
            }
        }
        Psd {
            frequency_hz,
            one_sided_psd,
            segments: self.segments,
            segment_length: self.segment_length,
            resolution_hz: self.resolution_hz,
        }
    }
}

/// Welch PSD of `samples` taken every `time_step_s` Δt (finite, > 0 s), with segments of
/// `segment_length` L (≥ 2, ≤ the number of samples) samples, a periodic Hann window
/// w_m = ½ (1 − cos(2π m/L)), and 50 % overlap (hop ⌊L/2⌋); K = ⌊(N − L)/hop⌋ + 1
/// segments, the samples after the last whole segment unused. No detrending.
///
/// PSD_k = (c_k Δt / Σ_m w_m²) · (1/K) Σ_segments |Σ_m w_m x_m e^{−j2πkm/L}|², with
/// c_k = 2 except c_0 = 1 and, for even L, c_{L/2} = 1 (one-sided). With this
/// normalisation white noise of variance σ² has the expected PSD 2σ²Δt at every
/// 0 < k < L/2, and Σ_k PSD_k Δf is the window-weighted mean square of the data
/// (Parseval), A²/2 for a sinusoid of amplitude A.
pub fn welch_psd(
    samples: &[f64],
    time_step_s: f64,
    segment_length: usize,
) -> Result<Psd, RoadError> {
    require_positive("time step", time_step_s, "s", "a finite number > 0 s")?;
    if segment_length < 2 {
        return Err(RoadError::InvalidCount {
            name: "Welch segment length",
            value: segment_length,
            accepted: "at least 2 samples",
        });
    }
    if samples.len() < segment_length {
        return Err(RoadError::TooFewSamples {
            samples: samples.len(),
            segment_length,
        });
    }
    if let Some((index, &value)) = samples.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(RoadError::NonFiniteSample { index, value });
    }
    let length = segment_length;
    let hop = length / 2;
    let segments = (samples.len() - length) / hop + 1;
    let window: Vec<f64> = (0..length)
        .map(|m| 0.5 * (1.0 - (TAU * m as f64 / length as f64).cos()))
        .collect();
    let window_power: f64 = window.iter().map(|w| w * w).sum();

    let mut planner = FftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(length);
    let mut buffer = vec![Complex64::new(0.0, 0.0); length];
    let mut scratch = vec![Complex64::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    let bins = length / 2 + 1;
    let mut sum = vec![0.0; bins];
    for segment in 0..segments {
        let data = &samples[segment * hop..segment * hop + length];
        for ((b, &x), &w) in buffer.iter_mut().zip(data).zip(&window) {
            *b = Complex64::new(x * w, 0.0);
        }
        fft.process_with_scratch(&mut buffer, &mut scratch);
        for (s, b) in sum.iter_mut().zip(&buffer) {
            *s += b.norm_sqr();
        }
    }
    let base = time_step_s / (window_power * segments as f64);
    let one_sided_psd: Vec<f64> = sum
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let doubled = k != 0 && 2 * k != length;
            if doubled {
                2.0 * base * s
            } else {
                base * s
            }
        })
        .collect();
    if !one_sided_psd.iter().all(|p| p.is_finite()) {
        return Err(RoadError::NonFiniteResult {
            quantity: "Welch PSD",
        });
    }
    let resolution_hz = 1.0 / (length as f64 * time_step_s);
    let frequency_hz = (0..bins).map(|k| k as f64 * resolution_hz).collect();
    Ok(Psd {
        frequency_hz,
        one_sided_psd,
        segments,
        segment_length: length,
        resolution_hz,
    })
}
