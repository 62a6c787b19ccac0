//! Tests of `road::welch_psd`: exact values for sinusoids (the Hann window's DFT is
//! known in closed form), Parseval's identity for the one-sided normalisation, white
//! noise against 2σ²Δt with the estimator's own sampling error, and the error paths.

use std::f64::consts::TAU;

use crate::support::road::{mean_ratio, welch_band_relative_sd, Z};
use suspension::random::Rng;
use suspension::road::{welch_psd, RoadError};

fn sine(amplitude: f64, frequency_hz: f64, phase: f64, dt: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| amplitude * (TAU * frequency_hz * k as f64 * dt + phase).cos())
        .collect()
}

#[test]
fn a_bin_centred_sine_gives_the_hann_lines_exactly() {
    // x = A cos(2π f t + φ) with f on bin j (j ≥ 2 away from 0 and L/2). The periodic
    // Hann window's DFT is L/2 at bin 0 and −L/4 at ±1, so |X_j| = A L/4 and
    // |X_{j±1}| = A L/8, with Σw² = 3L/8: PSD_j = 2Δt (A L/4)²/(3L/8) = Δt A² L/3 and
    // PSD_{j±1} = Δt A² L/12, zero elsewhere. Their integral is (L/3 + L/6) Δt A² Δf
    // = A²/2. Rounding: the FFT and the sums have relative errors of order
    // log2(L)·ε ≈ 2e−15; 1e−12 leaves room, and "zero" means below 1e−20 of the peak.
    let (a, dt, l) = (0.37, 0.01, 512);
    let j = 37;
    let f = j as f64 / (l as f64 * dt);
    let x = sine(a, f, 0.3, dt, 40 * l);
    let psd = welch_psd(&x, dt, l).unwrap();
    let peak = dt * a * a * l as f64 / 3.0;
    let side = dt * a * a * l as f64 / 12.0;
    let rel = |got: f64, want: f64| (got - want).abs() / want;
    assert!(rel(psd.one_sided_psd[j], peak) < 1e-12);
    assert!(rel(psd.one_sided_psd[j - 1], side) < 1e-12);
    assert!(rel(psd.one_sided_psd[j + 1], side) < 1e-12);
    for (k, &p) in psd.one_sided_psd.iter().enumerate() {
        if k.abs_diff(j) > 1 {
            assert!(p < 1e-20 * peak, "bin {k}: {p}");
        }
    }
    let integral: f64 = psd.one_sided_psd.iter().sum::<f64>() * psd.resolution_hz;
    assert!(rel(integral, a * a / 2.0) < 1e-12, "{integral}");
    assert_eq!(psd.frequency_hz[j], f);
}

#[test]
fn an_off_bin_sine_integrates_to_half_its_amplitude_squared() {
    // By Parseval, Σ_k PSD_k Δf = mean over segments of Σ_m (x_m w_m)² / Σ_m w_m². For
    // x = A cos(ω t + φ) this is A²/2 · (1 + Re(e^{j2φ_s} Σ_m w_m² e^{j2ωmΔt}) / Σ w²):
    // the bound below is that oscillating term, computed directly from the window.
    let (a, dt, l) = (2.5, 1e-3, 1000);
    let f = 123.456; // 123.456 bins of 1 Hz: far from any bin centre
    let x = sine(a, f, 1.1, dt, 30 * l);
    let psd = welch_psd(&x, dt, l).unwrap();
    let w = crate::support::road::hann(l);
    let w2: f64 = w.iter().map(|v| v * v).sum();
    let (mut re, mut im) = (0.0f64, 0.0f64);
    for (m, v) in w.iter().enumerate() {
        let angle = 2.0 * TAU * f * m as f64 * dt;
        re += v * v * angle.cos();
        im += v * v * angle.sin();
    }
    let bound = a * a / 2.0 * re.hypot(im) / w2 + 1e-12;
    let integral: f64 = psd.one_sided_psd.iter().sum::<f64>() * psd.resolution_hz;
    assert!(
        (integral - a * a / 2.0).abs() <= bound,
        "{integral}, bound {bound}"
    );
    // The peak is at the nearest bin.
    let peak = psd
        .one_sided_psd
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.total_cmp(y.1))
        .unwrap()
        .0;
    assert_eq!(peak, 123);
}

#[test]
fn the_one_sided_normalisation_satisfies_parseval_for_even_and_odd_lengths() {
    // Σ_k PSD_k Δf equals (1/K) Σ_s Σ_m (x w)² / Σ w², computed here without an FFT.
    // This holds only with weight 1 at k = 0 and, for even L, at k = L/2, and 2
    // elsewhere; any other choice changes it by a bin's share, ≫ 1e−12.
    let mut rng = Rng::new(5);
    let x: Vec<f64> = (0..5000)
        .map(|_| 3.0 * rng.standard_normal() + 0.5)
        .collect();
    let dt = 0.02;
    for l in [64, 65, 250, 251] {
        let psd = welch_psd(&x, dt, l).unwrap();
        let hop = l / 2;
        let k = (x.len() - l) / hop + 1;
        assert_eq!(psd.segments, k);
        let w = crate::support::road::hann(l);
        let w2: f64 = w.iter().map(|v| v * v).sum();
        let mut expected = 0.0;
        for s in 0..k {
            let e: f64 = (0..l).map(|m| (x[s * hop + m] * w[m]).powi(2)).sum();
            expected += e / w2;
        }
        expected /= k as f64;
        let integral: f64 = psd.one_sided_psd.iter().sum::<f64>() * psd.resolution_hz;
        assert!(
            (integral - expected).abs() < 1e-12 * expected,
            "L = {l}: {integral} vs {expected}"
        );
    }
}

#[test]
fn the_frequency_grid_and_segment_count_are_as_documented() {
    let x = vec![1.0; 1000];
    let even = welch_psd(&x, 0.5, 100).unwrap();
    assert_eq!(even.segments, 19); // (1000 − 100)/50 + 1
    assert_eq!(even.segment_length, 100);
    assert_eq!(even.frequency_hz.len(), 51);
    assert_eq!(even.one_sided_psd.len(), 51);
    assert_eq!(even.resolution_hz, 1.0 / 50.0);
    assert_eq!(even.frequency_hz[50], 1.0); // the Nyquist frequency 1/(2Δt)
    let odd = welch_psd(&x, 0.5, 101).unwrap();
    assert_eq!(odd.segments, 18); // ⌊(1000 − 101)/50⌋ + 1
    assert_eq!(odd.frequency_hz.len(), 51);
    let exact = welch_psd(&x, 0.5, 1000).unwrap();
    assert_eq!(exact.segments, 1);
    // A constant c: the window's DFT puts c Σw at bin 0, so PSD_0 = Δt c² (Σw)²/Σw²
    // = Δt c² (L/2)²/(3L/8) = Δt c² 2L/3.
    assert!((even.one_sided_psd[0] - 0.5 * 2.0 * 100.0 / 3.0).abs() < 1e-12);
}

#[test]
fn white_noise_has_psd_two_sigma_squared_dt() {
    // Unit-variance Gaussian samples scaled by σ: E[PSD_k] = 2σ²Δt exactly for
    // 0 < k < L/2. The mean of PSD_k/(2σ²Δt) over all those bins is within Z of its
    // standard error, computed from the window (crate::support::road::welch_band_relative_sd:
    // overlap of neighbouring segments and bins included).
    let (sigma, dt, l) = (1.7, 0.01, 256);
    let mut rng = Rng::new(271828);
    let x: Vec<f64> = (0..1 << 18)
        .map(|_| sigma * rng.standard_normal())
        .collect();
    let psd = welch_psd(&x, dt, l).unwrap();
    let (k_lo, k_hi) = (1, l / 2 - 1);
    let level = 2.0 * sigma * sigma * dt;
    let ratio = mean_ratio(&psd.frequency_hz, &psd.one_sided_psd, k_lo, k_hi, |_| level);
    let sd = welch_band_relative_sd(l, psd.segments, k_lo, k_hi);
    assert!(sd > 0.0 && sd < 0.01, "{sd}");
    assert!((ratio - 1.0).abs() < Z * sd, "ratio {ratio}, sd {sd}");
    // And bin by bin over a narrower band, with its own (larger) standard error.
    let (a, b) = (10, 20);
    let narrow = mean_ratio(&psd.frequency_hz, &psd.one_sided_psd, a, b, |_| level);
    let sd_narrow = welch_band_relative_sd(l, psd.segments, a, b);
    assert!(
        (narrow - 1.0).abs() < Z * sd_narrow,
        "{narrow} ± {sd_narrow}"
    );
}

#[test]
fn the_standard_error_model_matches_the_scatter_of_independent_estimates() {
    // Check of the test helper itself against the empirical scatter: 400 independent
    // white-noise records, each giving the band mean of PSD_k/(2σ²Δt). Their sample
    // standard deviation s estimates the helper's sd with relative standard error
    // ≈ 1/√(2·399) = 0.035 (normal approximation); 5 of those is 0.18.
    let (dt, l, n) = (1.0, 64, 64 * 20);
    let (k_lo, k_hi) = (3, 12);
    let mut rng = Rng::new(3);
    let mut ratios = Vec::new();
    let mut segments = 0;
    for _ in 0..400 {
        let x: Vec<f64> = (0..n).map(|_| rng.standard_normal()).collect();
        let psd = welch_psd(&x, dt, l).unwrap();
        segments = psd.segments;
        ratios.push(mean_ratio(
            &psd.frequency_hz,
            &psd.one_sided_psd,
            k_lo,
            k_hi,
            |_| 2.0 * dt,
        ));
    }
    let m = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let s =
        (ratios.iter().map(|r| (r - m).powi(2)).sum::<f64>() / (ratios.len() - 1) as f64).sqrt();
    let model = welch_band_relative_sd(l, segments, k_lo, k_hi);
    assert!(
        (s / model - 1.0).abs() < Z * 0.035,
        "empirical {s}, model {model}"
    );
    assert!(
        (m - 1.0).abs() < Z * model / (ratios.len() as f64).sqrt(),
        "{m}"
    );
}

#[test]
fn bad_inputs_are_typed_errors() {
    let x = vec![0.0; 100];
    assert_eq!(
        welch_psd(&x, 0.01, 101),
        Err(RoadError::TooFewSamples {
            samples: 100,
            segment_length: 101
        })
    );
    assert!(matches!(
        welch_psd(&x, 0.01, 1),
        Err(RoadError::InvalidCount { value: 1, .. })
    ));
    assert!(matches!(
        welch_psd(&[], 0.01, 2),
        Err(RoadError::TooFewSamples { .. })
    ));
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        let e = welch_psd(&x, dt, 10).unwrap_err();
        assert!(
            matches!(
                e,
                RoadError::InvalidValue {
                    name: "time step",
                    ..
                }
            ),
            "{e}"
        );
    }
    let e = welch_psd(&x, -0.01, 10).unwrap_err().to_string();
    assert_eq!(
        e,
        "time step -0.01 s is not accepted: a finite number > 0 s"
    );
    let mut bad = x.clone();
    bad[42] = f64::NAN;
    bad[70] = f64::INFINITY;
    match welch_psd(&bad, 0.01, 10) {
        Err(RoadError::NonFiniteSample { index: 42, value }) => assert!(value.is_nan()),
        other => panic!("{other:?}"),
    }
    // Finite samples whose squares overflow.
    let huge = vec![1e300; 64];
    assert!(matches!(
        welch_psd(&huge, 1.0, 16),
        Err(RoadError::NonFiniteResult { .. })
    ));
    assert!(
        welch_psd(&x, 0.01, 2).is_ok(),
        "L = 2 is the smallest segment"
    );
}

#[test]
fn band_averaging_keeps_a_flat_spectrum_flat_and_orders_the_bands() {
    use suspension::road::Psd;
    // A flat PSD averages to the same level in every band; the reported frequencies are
    // increasing, inside (0, f_max], and the DC bin is dropped; at low frequency, where a
    // band holds at most one bin, the bins come through unchanged.
    let n = 4097;
    let df = 0.05;
    let psd = Psd {
        frequency_hz: (0..n).map(|k| k as f64 * df).collect(),
        one_sided_psd: vec![3.5e-6; n],
        segments: 1,
        segment_length: 8192,
        resolution_hz: df,
    };
    let b = psd.band_averaged(12);
    assert!(!b.frequency_hz.is_empty() && b.frequency_hz.len() < n - 1);
    assert!(b
        .one_sided_psd
        .iter()
        .all(|p| (p / 3.5e-6 - 1.0).abs() < 1e-12));
    assert!(b.frequency_hz.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(b.frequency_hz[0], df);
    assert!(*b.frequency_hz.last().unwrap() <= (n - 1) as f64 * df);
    // A line in one bin keeps its power spread over its band: band mean × bins = line.
    let mut line = psd.clone();
    line.one_sided_psd = vec![0.0; n];
    line.one_sided_psd[3000] = 1.0;
    let lb = line.band_averaged(12);
    let f = 3000.0 * df;
    let bins_in_band = (0..n)
        .map(|k| k as f64 * df)
        .filter(|&x| x > 0.0 && (12.0 * x.log2() + 0.5).floor() == (12.0 * f.log2() + 0.5).floor())
        .count();
    let peak = lb.one_sided_psd.iter().cloned().fold(0.0, f64::max);
    assert!((peak * bins_in_band as f64 - 1.0).abs() < 1e-12);
    assert!(psd.band_averaged(0).frequency_hz.is_empty());
}
