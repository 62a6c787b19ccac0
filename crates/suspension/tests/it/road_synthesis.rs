//! Tests of `road::synthesis`: each method reproduces the ISO 8608 spectrum (Welch
//! estimate against `temporal_psd`, with the estimator's own standard error) and the band
//! variance; the fast sum-of-sines evaluator against direct summation; the exact
//! shaping filter against its stationary variance at two time steps and against the
//! exact AR(1) spectrum; the white road velocity against its intensity; reproducibility;
//! and every error path.
//!
//! Tolerances are Z = 5 standard errors of the statistic (`support::road`), plus, for Welch
//! band averages, the window's smoothing bias: for a spectrum G ∝ f^−2 the Hann kernel
//! (second moment Δf²/3) biases the estimate by (Δf/f)² relative; 2 (Δf/f_lo)² is
//! allowed for it.

use std::f64::consts::{PI, TAU};

use crate::support::road::{bin_range, mean_ratio, welch_band_relative_sd, Z};
use suspension::road::synthesis::{sine_components, MAX_SAMPLES};
use suspension::road::{
    synthesize, welch_psd, white_velocity_road, IsoRoad, RoadClass, RoadError, RoadSeries,
    SeriesMethod, Spacing, SynthesisMethod, SynthesisSettings, VelocityMeaning,
};

const N0: f64 = 0.1;

fn settings(speed: f64, duration: f64, dt: f64, seed: u64) -> SynthesisSettings {
    SynthesisSettings {
        speed_m_per_s: speed,
        duration_s: duration,
        time_step_s: dt,
        seed,
    }
}

fn mean_square(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64
}

/// Checks that the Welch PSD of `series` (segments `l`), averaged over [f_lo, f_hi] as
/// the ratio to `expected`, is 1 within Z standard errors plus the smoothing bias.
fn assert_psd_matches(
    series: &RoadSeries,
    l: usize,
    f_lo: f64,
    f_hi: f64,
    expected: impl Fn(f64) -> f64,
    label: &str,
) {
    let psd = welch_psd(&series.displacement_m, series.time_step_s, l).unwrap();
    let (k_lo, k_hi) = bin_range(psd.resolution_hz, f_lo, f_hi);
    let ratio = mean_ratio(&psd.frequency_hz, &psd.one_sided_psd, k_lo, k_hi, expected);
    let sd = welch_band_relative_sd(l, psd.segments, k_lo, k_hi);
    let bias = 2.0 * (psd.resolution_hz / f_lo).powi(2);
    assert!(
        (ratio - 1.0).abs() < Z * sd + bias,
        "{label}: Welch/ISO = {ratio}, standard error {sd}, bias allowance {bias}"
    );
}

/// Gaussian bound on the relative standard error of a sample mean square over a record
/// of duration T for the one-sided spectrum C/f² on [f1, f2]:
/// var(mean z²)/σ⁴ = ∫ G² df / (T (∫ G df)²). Sums of sinusoids with fixed amplitudes
/// scatter less (no amplitude randomness), so this bounds them too.
fn mean_square_relative_sd(f1: f64, f2: f64, duration: f64) -> f64 {
    let g2 = (f1.powi(-3) - f2.powi(-3)) / 3.0;
    let g1 = 1.0 / f1 - 1.0 / f2;
    (g2 / (duration * g1 * g1)).sqrt()
}

#[test]
fn sine_components_carry_the_band_variance_bin_by_bin() {
    let road = IsoRoad::from_class(RoadClass::C);
    let gd = road.displacement_psd_at_reference_m3;
    let (n1, n2) = (0.01, 10.0);
    let m = 500;
    for spacing in [Spacing::Logarithmic, Spacing::Linear] {
        let sines = sine_components(&road, m, (n1, n2), spacing, 11).unwrap();
        assert_eq!(sines.len(), m);
        let mut total = 0.0;
        for (i, s) in sines.iter().enumerate() {
            // The bin edges, computed here from the documented spacing.
            let (a, b) = match spacing {
                Spacing::Logarithmic => (
                    n1 * (n2 / n1).powf(i as f64 / m as f64),
                    n1 * (n2 / n1).powf((i + 1) as f64 / m as f64),
                ),
                Spacing::Linear => (
                    n1 + (n2 - n1) * i as f64 / m as f64,
                    n1 + (n2 - n1) * (i + 1) as f64 / m as f64,
                ),
            };
            let n = s.spatial_frequency_cycles_per_m;
            let slack = 1e-12 * b;
            assert!(
                n >= a - slack && n <= b + slack,
                "{spacing:?} bin {i}: {n} not in [{a}, {b}]"
            );
            assert!((0.0..TAU).contains(&s.phase_rad));
            // A² / 2 = ∫_a^b Gd n0² / n² dn = Gd n0² (1/a − 1/b).
            let bin_variance = gd * N0 * N0 * (1.0 / a - 1.0 / b);
            let variance = s.amplitude_m * s.amplitude_m / 2.0;
            assert!(
                (variance - bin_variance).abs() < 1e-10 * bin_variance,
                "bin {i}"
            );
            total += variance;
        }
        let band = road.band_variance(n1, n2).unwrap();
        assert!(
            (total - band).abs() < 1e-12 * band,
            "{spacing:?}: {total} vs {band}"
        );
    }
    // The jitter is random: two seeds give different frequencies, one seed the same.
    let a = sine_components(&road, 50, (n1, n2), Spacing::Logarithmic, 1).unwrap();
    let b = sine_components(&road, 50, (n1, n2), Spacing::Logarithmic, 1).unwrap();
    let c = sine_components(&road, 50, (n1, n2), Spacing::Logarithmic, 2).unwrap();
    assert_eq!(a, b);
    assert!(a
        .iter()
        .zip(&c)
        .all(|(x, y)| x.spatial_frequency_cycles_per_m != y.spatial_frequency_cycles_per_m));
}

#[test]
fn fast_sum_of_sines_equals_direct_summation() {
    // The library advances each sinusoid by a rotation per step and re-anchors every
    // 1024 steps; here every sample is summed directly. Error budget per sinusoid of
    // amplitude A: ≤ 1024 rotations of ~4ε each (1024·4ε ≈ 9e−13) plus the rounding of
    // the phase 2π n x, ≈ 2π n x · 4ε here and in the library; the sum of those bounds
    // over the sinusoids is the tolerance (and Σ A ω · the same for the velocity).
    let road = IsoRoad::from_class(RoadClass::E);
    let band = (0.02, 3.0);
    let m = 300;
    let s = settings(15.0, 5.0, 0.002, 77); // 2501 samples: crosses two re-anchorings
    let method = SynthesisMethod::Sines {
        components: m,
        band,
        spacing: Spacing::Linear,
    };
    let series = synthesize(&road, &method, &s).unwrap();
    assert_eq!(series.len(), 2501);
    assert_eq!(series.velocity_meaning, VelocityMeaning::Instantaneous);
    let sines = sine_components(&road, m, band, Spacing::Linear, 77).unwrap();
    let eps = f64::EPSILON;
    for k in 0..series.len() {
        let x = s.speed_m_per_s * k as f64 * s.time_step_s;
        let (mut z, mut v, mut z_tol, mut v_tol) = (0.0, 0.0, 0.0, 0.0);
        for c in &sines {
            let n = c.spatial_frequency_cycles_per_m;
            let omega = TAU * n * s.speed_m_per_s;
            let psi = TAU * (n * x).fract() + c.phase_rad;
            z += c.amplitude_m * psi.cos();
            v -= c.amplitude_m * omega * psi.sin();
            let per_unit = 1024.0 * 4.0 * eps + TAU * n * x * 4.0 * eps + 8.0 * eps;
            z_tol += c.amplitude_m * per_unit;
            v_tol += c.amplitude_m * omega * per_unit;
        }
        assert!((series.displacement_m[k] - z).abs() <= z_tol, "z at {k}");
        assert!((series.velocity_m_per_s[k] - v).abs() <= v_tol, "v at {k}");
    }
}

#[test]
fn sum_of_sines_reproduces_the_iso_spectrum_and_band_variance() {
    let road = IsoRoad::from_class(RoadClass::C);
    let speed = 20.0;
    let band = (0.01, 2.0); // 0.2–40 Hz at 20 m/s, below the Nyquist frequency 50 Hz
    let iso = |f: f64| road.temporal_psd(f, speed).unwrap();
    for (spacing, duration, f_lo, f_hi) in [
        // Log spacing is dense at low frequencies: ≥ 1 sinusoid per Welch bin below 8 Hz.
        (Spacing::Logarithmic, 3000.0, 2.0, 8.0),
        // Linear: 0.02 Hz between sinusoids everywhere.
        (Spacing::Linear, 1500.0, 4.0, 30.0),
    ] {
        let method = SynthesisMethod::Sines {
            components: 2000,
            band,
            spacing,
        };
        let s = settings(speed, duration, 0.01, 2024);
        let series = synthesize(&road, &method, &s).unwrap();
        assert_psd_matches(&series, 4096, f_lo, f_hi, iso, &format!("{spacing:?}"));
        let variance = road.band_variance(band.0, band.1).unwrap();
        let sd = mean_square_relative_sd(band.0 * speed, band.1 * speed, duration);
        let ms = mean_square(&series.displacement_m);
        assert!(
            (ms / variance - 1.0).abs() < Z * sd,
            "{spacing:?}: mean square {ms} vs band variance {variance} (sd {sd})"
        );
    }
}

#[test]
fn inverse_fft_reproduces_the_iso_spectrum_and_the_band_variance_exactly() {
    let road = IsoRoad::from_class(RoadClass::D);
    let speed = 20.0;
    let band = (0.01, 2.0);
    let s = settings(speed, 1000.0, 0.01, 9);
    // 100001 samples ≥ 1/(n1 V Δt) = 500 points: one period of exactly N samples.
    let series = synthesize(&road, &SynthesisMethod::InverseFft { band }, &s).unwrap();
    let n = series.len();
    assert_eq!(n, 100_001);
    assert_eq!(series.velocity_meaning, VelocityMeaning::Instantaneous);
    // Over a whole period the grid lines are orthogonal, so the mean square is the sum
    // of the line variances = band_variance, to FFT rounding (≈ log2(N)·ε ≈ 4e−15
    // relative to the signal; 1e−10 is ample). The mean is zero (no line at 0 Hz).
    let variance = road.band_variance(band.0, band.1).unwrap();
    let ms = mean_square(&series.displacement_m);
    assert!(
        (ms - variance).abs() < 1e-10 * variance,
        "{ms} vs {variance}"
    );
    let mean = series.displacement_m.iter().sum::<f64>() / n as f64;
    assert!(mean.abs() < 1e-10 * variance.sqrt(), "{mean}");
    // The same with an even number of samples and the band reaching the Nyquist
    // frequency (2.5 cycles/m · 20 m/s = 50 Hz): the real Nyquist line ±A/√2 carries its
    // share A²/2 of the variance too.
    let even = settings(speed, 999.99, 0.01, 3);
    let top = (0.01, 2.5);
    let series_even = synthesize(&road, &SynthesisMethod::InverseFft { band: top }, &even).unwrap();
    assert_eq!(series_even.len(), 100_000);
    let variance_even = road.band_variance(top.0, top.1).unwrap();
    let ms_even = mean_square(&series_even.displacement_m);
    assert!(
        (ms_even - variance_even).abs() < 1e-10 * variance_even,
        "{ms_even}"
    );
    // Velocity: Σ ω_k² A_k²/2 over the lines. Against ∫ (2π n V)² Gd(n) dn
    // = 4π² V² Gd n0² (n2 − n1) the grid differs by the bins' curvature, relative
    // ≤ (Δn/(2 n1))², and by the two edge bins, ≤ 2 Δn²/(n1 (n2 − n1)); Δn = 1/(N V Δt).
    let gd = road.displacement_psd_at_reference_m3;
    let dn = 1.0 / (n as f64 * speed * s.time_step_s);
    let v_var = 4.0 * PI * PI * speed * speed * gd * N0 * N0 * (band.1 - band.0);
    let v_tol =
        (dn / (2.0 * band.0)).powi(2) + 2.0 * dn * dn / (band.0 * (band.1 - band.0)) + 1e-10;
    let v_ms = mean_square(&series.velocity_m_per_s);
    assert!((v_ms / v_var - 1.0).abs() < v_tol, "{v_ms} vs {v_var}");
    // Velocity = derivative, on a finer time step (ω_max Δt = 0.25): for a grid line ω
    // the periodic central difference is v · sinc(ωΔt), and the lines stay orthogonal
    // over the period, so rms(difference − v) / rms(v) ≤ 1 − sinc(ω_max Δt) ≈ 0.0105.
    let fine = settings(speed, 50.0, 1e-3, 10);
    let fine_series = synthesize(&road, &SynthesisMethod::InverseFft { band }, &fine).unwrap();
    let (z, v) = (&fine_series.displacement_m, &fine_series.velocity_m_per_s);
    let (n_fine, dt) = (z.len(), fine.time_step_s);
    assert!(
        n_fine as f64 >= 1.0 / (band.0 * speed * dt),
        "one whole period"
    );
    let mut err = 0.0;
    for k in 0..n_fine {
        let central = (z[(k + 1) % n_fine] - z[(k + n_fine - 1) % n_fine]) / (2.0 * dt);
        err += (central - v[k]).powi(2);
    }
    let x = TAU * band.1 * speed * dt;
    let rel = (err / n_fine as f64).sqrt() / mean_square(v).sqrt();
    assert!(rel <= 1.0 - x.sin() / x, "{rel}");
    // Spectrum.
    assert_psd_matches(
        &series,
        4096,
        1.0,
        30.0,
        |f| road.temporal_psd(f, speed).unwrap(),
        "IFFT",
    );
}

#[test]
fn inverse_fft_of_a_short_record_still_has_the_band_variance_on_average() {
    // T V = 40 m < 1/n1 = 100 m: the FFT has P = 1/(n1 V Δt) = 500 points and the series
    // is its first 201. For uniform phases every sample has E[z²] = Σ A²/2 = band
    // variance, so the mean over seeds of the mean square is unbiased; its standard
    // error is estimated from the seeds' scatter.
    let road = IsoRoad::from_class(RoadClass::B);
    let band = (0.01, 2.0);
    let method = SynthesisMethod::InverseFft { band };
    let runs = 400;
    let values: Vec<f64> = (0..runs)
        .map(|seed| {
            let series = synthesize(&road, &method, &settings(20.0, 2.0, 0.01, seed)).unwrap();
            assert_eq!(series.len(), 201);
            mean_square(&series.displacement_m)
        })
        .collect();
    let m = values.iter().sum::<f64>() / runs as f64;
    let sd = (values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (runs - 1) as f64).sqrt();
    let variance = road.band_variance(band.0, band.1).unwrap();
    assert!(
        (m - variance).abs() < Z * sd / (runs as f64).sqrt(),
        "{m} vs {variance}, sd {sd}"
    );
}

#[test]
fn shaping_filter_variance_is_independent_of_the_time_step() {
    // Stationary variance b²/(2a) = π n0² Gd/(2 n_c) for every Δt. The mean square of
    // N samples of the AR(1) process with coefficient α has relative variance
    // (2/N)(1 + α²)/(1 − α²); the two records are independent (different seeds).
    let road = IsoRoad::from_class(RoadClass::C);
    let gd = road.displacement_psd_at_reference_m3;
    let (speed, cutoff, duration) = (20.0, 0.2, 5000.0);
    let method = SynthesisMethod::Filter {
        cutoff_cycles_per_m: cutoff,
    };
    let theory = PI * N0 * N0 * gd / (2.0 * cutoff);
    let a = TAU * cutoff * speed;
    let mut estimates = Vec::new();
    for (dt, seed) in [(0.01, 1u64), (0.002, 2)] {
        let series = synthesize(&road, &method, &settings(speed, duration, dt, seed)).unwrap();
        assert_eq!(series.velocity_meaning, VelocityMeaning::StepAverage);
        let alpha: f64 = (-a * dt).exp();
        let n = series.len() as f64;
        let rel_sd = (2.0 / n * (1.0 + alpha * alpha) / (1.0 - alpha * alpha)).sqrt();
        let ms = mean_square(&series.displacement_m);
        assert!(
            (ms / theory - 1.0).abs() < Z * rel_sd,
            "Δt {dt}: {ms} vs {theory} (sd {rel_sd})"
        );
        estimates.push((ms, rel_sd));
    }
    let (a1, s1) = estimates[0];
    let (a2, s2) = estimates[1];
    let combined = theory * (s1 * s1 + s2 * s2).sqrt();
    assert!((a1 - a2).abs() < Z * combined, "{a1} vs {a2}");
}

#[test]
fn shaping_filter_reproduces_the_iso_spectrum_above_its_cutoff() {
    // The sampled filter is an AR(1) sequence z_{k+1} = α z_k + e_k, var e = σ²(1 − α²),
    // whose one-sided PSD is 2Δt var(e) / |1 − α e^{−j2πfΔt}|². Welch must match that.
    // Two deterministic links to ISO: (1) that PSD is the continuous filter's PSD
    // 2b²/(a² + ω²) folded at the Nyquist frequency (sampling theorem, summed here over
    // 2·10⁵ aliases: truncation ≤ 2 f²/(M fs²) ≈ 5e−7 relative, checked to 1e−6);
    // (2) the continuous PSD is ISO's Gd(n0) n0² V/f² times n²/(n² + n_c²).
    let road = IsoRoad::from_class(RoadClass::C);
    let gd = road.displacement_psd_at_reference_m3;
    let (speed, dt, cutoff) = (20.0, 0.005, SynthesisMethod::DEFAULT_FILTER_CUTOFF);
    let series = synthesize(
        &road,
        &SynthesisMethod::filter(),
        &settings(speed, 1000.0, dt, 4),
    )
    .unwrap();
    let a = TAU * cutoff * speed;
    let b2 = PI * PI * N0 * N0 * 2.0 * gd * speed;
    let alpha = (-a * dt).exp();
    let sigma2 = b2 / (2.0 * a);
    assert!((sigma2 / (PI * N0 * N0 * gd / (2.0 * cutoff)) - 1.0).abs() < 1e-14);
    let ar1 = |f: f64| {
        let (re, im) = (
            1.0 - alpha * (TAU * f * dt).cos(),
            alpha * (TAU * f * dt).sin(),
        );
        2.0 * dt * sigma2 * (1.0 - alpha * alpha) / (re * re + im * im)
    };
    let (f_lo, f_hi) = (2.0, 30.0);
    assert_psd_matches(&series, 4096, f_lo, f_hi, ar1, "filter vs AR(1)");
    let continuous = |f: f64| 2.0 * b2 / (a * a + (TAU * f).powi(2));
    let fs = 1.0 / dt;
    let mut f = f_lo;
    while f <= f_hi {
        let folded: f64 = (-100_000..=100_000)
            .map(|m| continuous(f + m as f64 * fs))
            .sum();
        assert!(
            (ar1(f) / folded - 1.0).abs() < 1e-6,
            "f {f}: AR(1) {} folded {folded}",
            ar1(f)
        );
        let n = f / speed;
        let iso = road.temporal_psd(f, speed).unwrap();
        let shaped = iso * n * n / (n * n + cutoff * cutoff);
        assert!((continuous(f) / shaped - 1.0).abs() < 1e-13, "f {f}");
        f += 0.5;
    }
    // Step-mean velocity: z_{k+1} = z_k + Δt v_k to rounding.
    let z = &series.displacement_m;
    let v = &series.velocity_m_per_s;
    for k in 0..z.len() - 1 {
        let tol = 4.0 * f64::EPSILON * (z[k].abs() + z[k + 1].abs());
        assert!((z[k] + dt * v[k] - z[k + 1]).abs() <= tol, "{k}");
    }
}

#[test]
fn white_velocity_road_has_intensity_q() {
    // v_k ~ N(0, q/Δt): one-sided PSD 2q, which for an ISO road is the velocity PSD
    // (2πf)² G_z(f) = 4π² n0² Gd V (docs/model.md section 3.1); displacement its exact integral from 0.
    let road = IsoRoad::from_class(RoadClass::D);
    let speed = 25.0;
    let q = road.velocity_intensity(speed).unwrap();
    let s = settings(speed, 100.0, 1e-3, 8);
    let series = white_velocity_road(q, &s).unwrap();
    assert_eq!(series.len(), 100_001);
    assert_eq!(series.velocity_meaning, VelocityMeaning::StepAverage);
    assert_eq!(
        series.method,
        SeriesMethod::WhiteVelocity {
            intensity_m2_per_s: q
        }
    );
    let n = series.len() as f64;
    let var = mean_square(&series.velocity_m_per_s);
    assert!(
        (var / (q / s.time_step_s) - 1.0).abs() < Z * (2.0 / n).sqrt(),
        "{var}"
    );
    let l = 1024;
    let psd = welch_psd(&series.velocity_m_per_s, s.time_step_s, l).unwrap();
    let (k_lo, k_hi) = (1, l / 2 - 1);
    let ratio = mean_ratio(&psd.frequency_hz, &psd.one_sided_psd, k_lo, k_hi, |f| {
        (TAU * f).powi(2) * road.temporal_psd(f, speed).unwrap()
    });
    let sd = welch_band_relative_sd(l, psd.segments, k_lo, k_hi);
    assert!((ratio - 1.0).abs() < Z * sd, "{ratio} ± {sd}");
    let z = &series.displacement_m;
    assert_eq!(z[0], 0.0);
    let mut sum = 0.0;
    for k in 0..z.len() - 1 {
        sum += s.time_step_s * series.velocity_m_per_s[k];
        // Both are the same running sum of the same products, in the same order.
        assert_eq!(z[k + 1], sum, "{k}");
    }
}

#[test]
fn a_seed_reproduces_a_series_and_another_seed_does_not() {
    let road = IsoRoad::from_class(RoadClass::C);
    let methods = [
        SynthesisMethod::Sines {
            components: 100,
            band: (0.01, 2.0),
            spacing: Spacing::Logarithmic,
        },
        SynthesisMethod::filter(),
        SynthesisMethod::InverseFft { band: (0.01, 2.0) },
    ];
    for method in methods {
        let a = synthesize(&road, &method, &settings(20.0, 10.0, 0.01, 5)).unwrap();
        let b = synthesize(&road, &method, &settings(20.0, 10.0, 0.01, 5)).unwrap();
        let c = synthesize(&road, &method, &settings(20.0, 10.0, 0.01, 6)).unwrap();
        assert_eq!(a, b, "{method:?}");
        assert_ne!(a.displacement_m, c.displacement_m, "{method:?}");
        assert_eq!(a.seed, 5);
        assert_eq!(a.speed_m_per_s, 20.0);
        assert_eq!(a.time_step_s, 0.01);
        assert_eq!(a.method, SeriesMethod::Iso { road, method });
        assert_eq!(a.velocity_m_per_s.len(), a.len());
        assert!(!a.is_empty());
        assert_eq!(a.time_s(3), 0.03);
        assert_eq!(a.duration_s(), 10.0);
    }
    let q = road.velocity_intensity(20.0).unwrap();
    let a = white_velocity_road(q, &settings(20.0, 10.0, 0.01, 5)).unwrap();
    let b = white_velocity_road(q, &settings(20.0, 10.0, 0.01, 5)).unwrap();
    let c = white_velocity_road(q, &settings(20.0, 10.0, 0.01, 6)).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.velocity_m_per_s, c.velocity_m_per_s);
}

#[test]
fn sample_count_rounds_only_within_1e9_of_an_integer() {
    assert_eq!(settings(1.0, 0.3, 0.1, 0).sample_count(), Ok(4)); // 0.3/0.1 = 2.9999999999999996
    assert_eq!(settings(1.0, 1.05, 0.1, 0).sample_count(), Ok(11)); // 10.5 steps → 10
    assert_eq!(settings(1.0, 60.0, 1e-3, 0).sample_count(), Ok(60_001));
    assert_eq!(settings(1.0, 0.1, 0.1, 0).sample_count(), Ok(2));
    // The cap counts samples, K + 1 (nothing is allocated by sample_count).
    let limit = MAX_SAMPLES as f64;
    assert_eq!(
        settings(1.0, limit - 1.0, 1.0, 0).sample_count(),
        Ok(MAX_SAMPLES)
    );
    assert!(matches!(
        settings(1.0, limit, 1.0, 0).sample_count(),
        Err(RoadError::TooManySamples { samples, .. }) if samples == limit + 1.0
    ));
    assert!(matches!(
        settings(1.0, 1e300, 1e-300, 0).sample_count(),
        Err(RoadError::TooManySamples { .. })
    ));
    let short = settings(1.0, 0.05, 0.1, 0).sample_count().unwrap_err();
    assert_eq!(
        short,
        RoadError::DurationShorterThanStep {
            duration_s: 0.05,
            time_step_s: 0.1
        }
    );
}

#[test]
fn bad_settings_and_methods_are_typed_errors() {
    let road = IsoRoad::from_class(RoadClass::C);
    let sines = SynthesisMethod::sines();
    let ok = settings(20.0, 1.0, 1e-3, 0);
    // The project's example message.
    let err = synthesize(&road, &sines, &settings(-3.0, 1.0, 1e-3, 0)).unwrap_err();
    assert_eq!(
        err.to_string(),
        "speed -3 m/s is not accepted: a finite number > 0 m/s"
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        for s in [
            settings(bad, 1.0, 1e-3, 0),
            settings(20.0, bad, 1e-3, 0),
            settings(20.0, 1.0, bad, 0),
        ] {
            for method in [
                sines,
                SynthesisMethod::filter(),
                SynthesisMethod::inverse_fft(),
            ] {
                assert!(matches!(
                    synthesize(&road, &method, &s),
                    Err(RoadError::InvalidValue { .. })
                ));
            }
            assert!(matches!(
                white_velocity_road(1e-3, &s),
                Err(RoadError::InvalidValue { .. })
            ));
        }
    }
    // Too many samples: refused before anything is allocated.
    for (duration, dt) in [(1e6, 1e-3), (1e300, 1e-3), (1.0, 1e-300)] {
        let err = synthesize(
            &road,
            &SynthesisMethod::filter(),
            &settings(20.0, duration, dt, 0),
        )
        .unwrap_err();
        assert!(
            matches!(err, RoadError::TooManySamples { limit, .. } if limit == MAX_SAMPLES),
            "{err}"
        );
    }
    // The inverse FFT would need 1/(n1 V Δt) = 5e9 points to resolve n1 = 1e−9.
    let tiny = SynthesisMethod::InverseFft { band: (1e-9, 1.0) };
    assert!(matches!(
        synthesize(&road, &tiny, &ok),
        Err(RoadError::TooManySamples { .. })
    ));
    // Bands.
    for band in [
        (0.0, 1.0),
        (1.0, 0.5),
        (0.1, 0.1),
        (f64::NAN, 1.0),
        (0.1, f64::INFINITY),
    ] {
        for method in [
            SynthesisMethod::Sines {
                components: 10,
                band,
                spacing: Spacing::Linear,
            },
            SynthesisMethod::InverseFft { band },
        ] {
            assert!(matches!(
                synthesize(&road, &method, &ok),
                Err(RoadError::InvalidBand { .. })
            ));
        }
    }
    // Components.
    for components in [0, SynthesisMethod::MAX_COMPONENTS + 1] {
        let method = SynthesisMethod::Sines {
            components,
            band: (0.01, 2.0),
            spacing: Spacing::Logarithmic,
        };
        assert!(matches!(
            synthesize(&road, &method, &ok),
            Err(RoadError::InvalidCount { value, .. }) if value == components
        ));
    }
    // Filter cut-off and waviness.
    for cutoff in [0.0, -0.01, f64::NAN] {
        let method = SynthesisMethod::Filter {
            cutoff_cycles_per_m: cutoff,
        };
        assert!(matches!(
            synthesize(&road, &method, &ok),
            Err(RoadError::InvalidValue {
                unit: "cycles/m",
                ..
            })
        ));
    }
    let steep = IsoRoad::new(1e-4, 2.5).unwrap();
    assert!(matches!(
        synthesize(&steep, &SynthesisMethod::filter(), &ok),
        Err(RoadError::WavinessNotTwo { .. })
    ));
    // The other methods accept any waviness.
    let small = settings(20.0, 1.0, 1e-3, 0);
    let m = SynthesisMethod::Sines {
        components: 20,
        band: (0.01, 10.0),
        spacing: Spacing::Logarithmic,
    };
    assert!(synthesize(&steep, &m, &small).is_ok());
    assert!(synthesize(&steep, &SynthesisMethod::inverse_fft(), &small).is_ok());
    // Invalid road in public fields.
    let broken = IsoRoad {
        displacement_psd_at_reference_m3: f64::NAN,
        waviness: 2.0,
    };
    assert!(synthesize(&broken, &sines, &ok).is_err());
    // White velocity intensity.
    for q in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = white_velocity_road(q, &ok).unwrap_err();
        assert!(
            matches!(err, RoadError::InvalidValue { unit: "m²/s", .. }),
            "{err}"
        );
    }
    // Overflow: valid inputs whose amplitudes are not finite.
    let huge = IsoRoad::new(1e300, 2.0).unwrap();
    let m = SynthesisMethod::Sines {
        components: 4,
        band: (1e-12, 1e-11),
        spacing: Spacing::Linear,
    };
    assert!(matches!(
        synthesize(&huge, &m, &ok),
        Err(RoadError::NonFiniteResult { .. })
    ));
    assert!(matches!(
        synthesize(
            &huge,
            &SynthesisMethod::filter(),
            &settings(1e300, 1.0, 0.5, 0)
        ),
        Err(RoadError::NonFiniteResult { .. })
    ));
    assert!(matches!(
        white_velocity_road(1e300, &settings(1.0, 1e-9, 1e-10, 0)),
        Err(RoadError::NonFiniteResult { .. })
    ));
}

#[test]
fn a_band_above_the_nyquist_frequency_is_an_error_that_says_what_to_change() {
    let road = IsoRoad::from_class(RoadClass::C);
    let s = settings(20.0, 1.0, 0.01, 0); // Nyquist 50 Hz; 10 cycles/m at 20 m/s = 200 Hz
    for method in [SynthesisMethod::sines(), SynthesisMethod::inverse_fft()] {
        let err = synthesize(&road, &method, &s).unwrap_err();
        match err {
            RoadError::BandAboveNyquist {
                frequency_hz,
                nyquist_hz,
                max_time_step_s,
                max_upper_cycles_per_m,
                ..
            } => {
                assert!((frequency_hz - 200.0).abs() < 1e-12);
                assert!((nyquist_hz - 50.0).abs() < 1e-12);
                assert!((max_time_step_s - 0.0025).abs() < 1e-15);
                assert!((max_upper_cycles_per_m - 2.5).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        let message = err.to_string();
        assert!(
            message.contains("reduce the time step to at most 0.0025 s"),
            "{message}"
        );
        assert!(message.contains("2.5 cycles/m"), "{message}");
    }
    // Exactly at the Nyquist frequency is accepted; the filter has no band to check.
    for method in [
        SynthesisMethod::Sines {
            components: 50,
            band: (0.01, 2.5),
            spacing: Spacing::Logarithmic,
        },
        SynthesisMethod::InverseFft { band: (0.01, 2.5) },
        SynthesisMethod::filter(),
    ] {
        assert!(synthesize(&road, &method, &s).is_ok(), "{method:?}");
    }
}
