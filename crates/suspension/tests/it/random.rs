//! Tests of `random`: published reference vectors of SplitMix64 and xoshiro256**, an
//! independent polar Box–Muller on the same uniforms with the platform's `ln`, and the
//! moments of the variates against their sampling distributions.
//!
//! Statistical tolerances are 5 standard errors of the sample statistic (a two-sided
//! normal tail of 6e−7); the seeds are fixed, so each test is deterministic, and the
//! bound is what a correct generator meets with that probability for *any* seed.

use std::f64::consts::TAU;

use suspension::random::{Rng, ZeroStateError};

/// Number of standard errors allowed for a statistic of a correct generator.
const Z: f64 = 5.0;

#[test]
fn xoshiro256starstar_matches_the_reference_outputs_from_state_1_2_3_4() {
    // The first ten outputs of Blackman & Vigna's reference xoshiro256starstar.c from the
    // state {1, 2, 3, 4}, as used by the test suites of rand_xoshiro and others.
    let expected: [u64; 10] = [
        11520,
        0,
        1509978240,
        1215971899390074240,
        1216172134540287360,
        607988272756665600,
        16172922978634559625,
        8476171486693032832,
        10595114339597558777,
        2904607092377533576,
    ];
    let mut rng = Rng::from_state([1, 2, 3, 4]).unwrap();
    for (i, &e) in expected.iter().enumerate() {
        assert_eq!(rng.next_u64(), e, "output {i}");
    }
}

#[test]
fn seeding_is_splitmix64_as_in_the_reference() {
    // SplitMix64 from 0: the published first four outputs (Vigna's splitmix64.c).
    let rng = Rng::new(0);
    assert_eq!(
        rng.state(),
        [
            0xE220_A839_7B1D_CDAF,
            0x6E78_9E6A_A1B9_65F4,
            0x06C4_5D18_8009_454F,
            0xF88B_B8A8_724C_81EC
        ]
    );
    // xoshiro256** seeded by SplitMix64 from 42: outputs of independent public
    // implementations of the same seeding.
    let mut rng = Rng::new(42);
    assert_eq!(rng.next_u64(), 1546998764402558742);
    assert_eq!(rng.next_u64(), 6990951692964543102);
    assert_eq!(rng.next_u64(), 12544586762248559009);
}

#[test]
fn the_all_zero_state_is_refused() {
    assert_eq!(Rng::from_state([0; 4]), Err(ZeroStateError));
    let message = ZeroStateError.to_string();
    assert!(message.contains("[0, 0, 0, 0]"), "{message}");
    assert!(Rng::from_state([0, 0, 0, 1]).is_ok());
}

#[test]
fn a_seed_gives_the_same_stream_and_other_seeds_differ() {
    let draw = |seed: u64| -> Vec<u64> {
        let mut rng = Rng::new(seed);
        (0..64)
            .map(|i| match i % 4 {
                0 => rng.next_u64(),
                1 => rng.uniform().to_bits(),
                2 => rng.uniform_phase().to_bits(),
                _ => rng.standard_normal().to_bits(),
            })
            .collect()
    };
    assert_eq!(draw(12345), draw(12345));
    let reference = draw(12345);
    for other in [0, 1, 12344, 12346, u64::MAX] {
        let stream = draw(other);
        // Two different 64-bit streams agree in a word with probability 2^-64 (for the
        // float outputs at most 2^-52); all 64 agreeing never happens.
        let same = reference
            .iter()
            .zip(&stream)
            .filter(|(a, b)| a == b)
            .count();
        assert!(
            same < 4,
            "seed {other}: {same} of 64 values equal to seed 12345"
        );
    }
    // Neighbouring seeds give unrelated states (SplitMix64 mixing).
    let a = Rng::new(1).state();
    let b = Rng::new(2).state();
    for (x, y) in a.iter().zip(&b) {
        let differing_bits = (x ^ y).count_ones();
        // Binomial(64, 1/2): mean 32, sd 4; 5 sd either side.
        assert!((12..=52).contains(&differing_bits), "{differing_bits}");
    }
}

#[test]
fn uniform_and_phase_are_in_their_half_open_ranges_with_the_right_moments() {
    let mut rng = Rng::new(2024);
    let n = 1_000_000;
    let mut sum = 0.0;
    let mut sum_sq = 0.0;
    for _ in 0..n {
        let u = rng.uniform();
        assert!((0.0..1.0).contains(&u), "{u}");
        assert_eq!(
            u,
            (u * 2f64.powi(53)).round() / 2f64.powi(53),
            "a multiple of 2^-53"
        );
        sum += u;
        sum_sq += u * u;
    }
    let nf = n as f64;
    let mean = sum / nf;
    let variance = sum_sq / nf - mean * mean;
    // U(0,1): mean 1/2 with standard error sqrt(1/12 / n); variance 1/12 with standard
    // error sqrt((μ4 − σ⁴)/n) = sqrt((1/80 − 1/144)/n).
    assert!((mean - 0.5).abs() < Z * (1.0 / 12.0 / nf).sqrt(), "{mean}");
    assert!(
        (variance - 1.0 / 12.0).abs() < Z * ((1.0 / 80.0 - 1.0 / 144.0) / nf).sqrt(),
        "{variance}"
    );

    let mut phase_sum = 0.0;
    for _ in 0..n {
        let phi = rng.uniform_phase();
        assert!((0.0..TAU).contains(&phi), "{phi}");
        phase_sum += phi;
    }
    let phase_mean = phase_sum / nf;
    assert!(
        (phase_mean - std::f64::consts::PI).abs() < Z * TAU * (1.0 / 12.0 / nf).sqrt(),
        "{phase_mean}"
    );
    // The largest uniform 1 − 2^-53 maps below 2π.
    assert!(TAU * (1.0 - 2f64.powi(-53)) < TAU);
}

#[test]
fn normals_equal_an_independent_polar_method_with_the_platform_logarithm() {
    // Same uniforms, Marsaglia–Bray polar method written here with f64::ln. The library
    // uses its own logarithm for bit reproducibility; both are accurate to a few ulp, so
    // the variates agree to a few ulp of the factor sqrt(−2 ln s / s): 1e−14 relative is
    // ~50 ulp, ample for that and far below any algorithmic difference.
    let mut library = Rng::new(99);
    let mut uniforms = Rng::new(99);
    let mut pending: Option<f64> = None;
    let mut reference = move || -> f64 {
        if let Some(z) = pending.take() {
            return z;
        }
        loop {
            let u = 2.0 * uniforms.uniform() - 1.0;
            let v = 2.0 * uniforms.uniform() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * s.ln() / s).sqrt();
                pending = Some(v * f);
                return u * f;
            }
        }
    };
    let mut largest = 0.0f64;
    for _ in 0..200_000 {
        let a = library.standard_normal();
        let b = reference();
        let relative = (a - b).abs() / b.abs().max(f64::MIN_POSITIVE);
        largest = largest.max(relative);
        assert!(relative < 1e-14, "{a} vs {b}");
    }
    assert!(largest < 1e-14);
}

#[test]
fn normal_moments_and_a_probability_are_within_their_standard_errors() {
    let mut rng = Rng::new(7);
    let n = 2_000_000;
    let (mut s1, mut s2, mut s3, mut s4) = (0.0, 0.0, 0.0, 0.0);
    let mut inside_one_sigma = 0usize;
    for _ in 0..n {
        let z = rng.standard_normal();
        assert!(z.is_finite());
        let z2 = z * z;
        s1 += z;
        s2 += z2;
        s3 += z2 * z;
        s4 += z2 * z2;
        if z.abs() < 1.0 {
            inside_one_sigma += 1;
        }
    }
    let nf = n as f64;
    let (m1, m2, m3, m4) = (s1 / nf, s2 / nf, s3 / nf, s4 / nf);
    // Standard errors of the raw moments of N(0,1): var(z) = 1, var(z²) = 2,
    // var(z³) = 15, var(z⁴) = 105 − 9 = 96 (moments 1, 3, 15, 105 of even order).
    assert!(m1.abs() < Z * (1.0 / nf).sqrt(), "mean {m1}");
    assert!((m2 - 1.0).abs() < Z * (2.0 / nf).sqrt(), "variance {m2}");
    assert!(m3.abs() < Z * (15.0 / nf).sqrt(), "third moment {m3}");
    assert!(
        (m4 - 3.0).abs() < Z * (96.0 / nf).sqrt(),
        "fourth moment {m4}"
    );
    // Kurtosis m4/m2² = 3; by the delta method its standard error is sqrt(24/n).
    let kurtosis = m4 / (m2 * m2);
    assert!(
        (kurtosis - 3.0).abs() < Z * (24.0 / nf).sqrt(),
        "kurtosis {kurtosis}"
    );
    // P(|z| < 1) = erf(1/√2) = 0.682689492137086; binomial standard error.
    let p = 0.682_689_492_137_086;
    let fraction = inside_one_sigma as f64 / nf;
    assert!(
        (fraction - p).abs() < Z * (p * (1.0 - p) / nf).sqrt(),
        "P(|z|<1) {fraction}"
    );
}

#[test]
fn successive_normals_are_uncorrelated() {
    // Lag-1 and lag-2 sample autocorrelations of an i.i.d. sequence have standard error
    // 1/√n. The pair of a polar draw (lag 1 inside a pair) is included.
    let mut rng = Rng::new(31337);
    let n = 1_000_000;
    let z: Vec<f64> = (0..n).map(|_| rng.standard_normal()).collect();
    let variance: f64 = z.iter().map(|x| x * x).sum::<f64>() / n as f64;
    for lag in [1, 2] {
        let c: f64 = z.windows(lag + 1).map(|w| w[0] * w[lag]).sum::<f64>() / n as f64;
        let rho = c / variance;
        assert!(rho.abs() < Z / (n as f64).sqrt(), "lag {lag}: {rho}");
    }
}
