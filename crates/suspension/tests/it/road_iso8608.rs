//! Tests of `road::iso8608`: the ISO 8608 class table (docs/model.md section 3.2), the spectrum in its
//! spatial, temporal and thesis forms, the white road-velocity intensity, band variances
//! against numerical quadrature, and the error paths.

use std::f64::consts::PI;

use suspension::road::{IsoRoad, RoadClass, RoadError};

const N0: f64 = 0.1;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn class_values_are_the_iso_geometric_means() {
    // ISO 8608 table 1, Gd(n0) in 1e−6 m³: the geometric means, not the upper limits.
    let table = [
        (RoadClass::A, 16.0),
        (RoadClass::B, 64.0),
        (RoadClass::C, 256.0),
        (RoadClass::D, 1024.0),
        (RoadClass::E, 4096.0),
        (RoadClass::F, 16384.0),
        (RoadClass::G, 65536.0),
        (RoadClass::H, 262144.0),
    ];
    assert_eq!(RoadClass::ALL.len(), 8);
    for (i, (class, micro)) in table.into_iter().enumerate() {
        assert_eq!(RoadClass::ALL[i], class);
        assert!(
            rel(class.geometric_mean_psd(), micro * 1e-6) < 1e-15,
            "{class}"
        );
        let road = IsoRoad::from_class(class);
        assert_eq!(road.waviness, 2.0);
        assert_eq!(
            road.displacement_psd_at_reference_m3,
            class.geometric_mean_psd()
        );
    }
}

#[test]
fn class_limits_are_geometric_midpoints() {
    // Upper limit of class k = lower limit of class k+1 = √(Gd_k Gd_{k+1}):
    // 32, 128, 512, …, 131072 (1e−6 m³). A starts at 0, H has no upper limit.
    let all = RoadClass::ALL;
    for pair in all.windows(2) {
        let (this, next) = (pair[0], pair[1]);
        let midpoint = (this.geometric_mean_psd() * next.geometric_mean_psd()).sqrt();
        let upper = this.limits().1.unwrap();
        assert!(rel(upper, midpoint) < 1e-15, "{this}");
        assert_eq!(upper, next.limits().0, "{this}/{next} share a limit");
    }
    assert_eq!(RoadClass::A.limits(), (0.0, Some(32e-6)));
    assert!(rel(RoadClass::H.limits().0, 131072e-6) < 1e-15);
    assert_eq!(RoadClass::H.limits().1, None);
    assert!(rel(RoadClass::C.limits().0, 128e-6) < 1e-15);
    assert!(rel(RoadClass::C.limits().1.unwrap(), 512e-6) < 1e-15);
}

#[test]
fn classify_inverts_the_limits() {
    for class in RoadClass::ALL {
        assert_eq!(RoadClass::classify(class.geometric_mean_psd()), Ok(class));
        let (lower, upper) = class.limits();
        if lower > 0.0 {
            assert_eq!(
                RoadClass::classify(lower),
                Ok(class),
                "lower limit belongs to {class}"
            );
        }
        if let Some(upper) = upper {
            let below = upper * (1.0 - 1e-12);
            assert_eq!(RoadClass::classify(below), Ok(class));
        }
    }
    assert_eq!(RoadClass::classify(1e-12), Ok(RoadClass::A));
    assert_eq!(RoadClass::classify(1.0), Ok(RoadClass::H));
    for bad in [0.0, -1e-6, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            RoadClass::classify(bad),
            Err(RoadError::InvalidValue { unit: "m³", .. })
        ));
    }
}

#[test]
fn class_names_parse_case_insensitively_and_display_as_letters() {
    for class in RoadClass::ALL {
        let letter = class.to_string();
        assert_eq!(letter.len(), 1);
        assert_eq!(letter.parse::<RoadClass>(), Ok(class));
        assert_eq!(letter.to_lowercase().parse::<RoadClass>(), Ok(class));
        assert_eq!(format!(" {letter}\n").parse::<RoadClass>(), Ok(class));
    }
    for bad in ["", "I", "AB", "class A", "1", "é"] {
        let err = bad.parse::<RoadClass>().unwrap_err();
        assert_eq!(
            err,
            RoadError::UnknownClass {
                given: bad.to_string()
            }
        );
        let message = err.to_string();
        assert!(
            message.contains("A, B, C, D, E, F, G, H"),
            "the message lists the accepted classes: {message}"
        );
    }
}

#[test]
fn spatial_and_temporal_psd_follow_the_power_law() {
    let road = IsoRoad::from_class(RoadClass::D);
    let gd = road.displacement_psd_at_reference_m3;
    assert_eq!(road.spatial_psd(N0).unwrap(), gd);
    // w = 2: doubling n quarters the PSD; n = 1 cycle/m is 100 times below n0.
    assert!(rel(road.spatial_psd(0.2).unwrap(), gd / 4.0) < 1e-15);
    assert!(rel(road.spatial_psd(1.0).unwrap(), gd / 100.0) < 1e-15);
    // G_z(f) = Gd n0² V / f² (docs/model.md section 3.2), checked at a few (f, V).
    for (f, v) in [(0.5, 10.0), (3.0, 20.0), (12.5, 27.7)] {
        let expected = gd * N0 * N0 * v / (f * f);
        assert!(rel(road.temporal_psd(f, v).unwrap(), expected) < 1e-14);
    }
    // General w: Gd(n) = Gd (n/n0)^−w.
    let rough = IsoRoad::new(5e-5, 2.5).unwrap();
    assert!(rel(rough.spatial_psd(1.0).unwrap(), 5e-5 * 10f64.powf(-2.5)) < 1e-14);
    assert!(
        rel(
            rough.temporal_psd(20.0, 20.0).unwrap(),
            5e-5 * 10f64.powf(-2.5) / 20.0
        ) < 1e-14
    );
}

#[test]
fn velocity_intensity_is_two_pi_squared_n0_squared_gd_v() {
    // q = 2π² n0² Gd V ≈ 0.19739 Gd V (docs/model.md section 3.1/3.2).
    let road = IsoRoad::from_class(RoadClass::C);
    let gd = road.displacement_psd_at_reference_m3;
    let v = 20.0;
    let q = road.velocity_intensity(v).unwrap();
    assert!(rel(q, 2.0 * PI * PI * N0 * N0 * gd * v) < 1e-15);
    assert!(rel(q, 0.197_392_088_021_787_17 * gd * v) < 1e-15);
    // Independent route: the road velocity's one-sided PSD (2πf)² G_z(f) is flat and
    // equal to 2q (two-sided intensity q, docs/model.md section 3.1), at every frequency.
    for f in [0.1, 1.0, 7.3, 100.0] {
        let one_sided = (2.0 * PI * f).powi(2) * road.temporal_psd(f, v).unwrap();
        assert!(rel(one_sided, 2.0 * q) < 1e-14, "f = {f}");
    }
    // Thesis form: q = 2π² θ V.
    let theta = road.thesis_theta().unwrap();
    assert!(rel(q, 2.0 * PI * PI * theta * v) < 1e-15);
    // Linear in V.
    assert!(rel(road.velocity_intensity(2.0 * v).unwrap(), 2.0 * q) < 1e-15);
}

#[test]
fn velocity_intensity_needs_waviness_two() {
    let road = IsoRoad::new(1e-4, 2.5).unwrap();
    let err = road.velocity_intensity(10.0).unwrap_err();
    assert!(matches!(err, RoadError::WavinessNotTwo { waviness, .. } if waviness == 2.5));
    assert!(err.to_string().contains("w = 2.5"), "{err}");
}

#[test]
fn the_thesis_theta_form_converts_both_ways() {
    // θ = n0² Gd(n0) for n = 2 (docs/model.md section 3.2): class C, 256e−6 m³ → θ = 2.56e−6 m.
    let c = IsoRoad::from_class(RoadClass::C);
    assert!(rel(c.thesis_theta().unwrap(), 2.56e-6) < 1e-15);
    let back = IsoRoad::from_thesis(2.56e-6, 2.0).unwrap();
    assert!(rel(back.displacement_psd_at_reference_m3, 256e-6) < 1e-14);
    assert_eq!(back.waviness, 2.0);
    // General exponent: S(n) = θ n^−w must equal spatial_psd(n) at every n.
    for (theta, w) in [(3e-6, 2.0), (1e-7, 2.7), (4e-5, 1.5)] {
        let road = IsoRoad::from_thesis(theta, w).unwrap();
        for n in [0.01f64, 0.1, 0.37, 2.0, 9.0] {
            let s = theta * n.powf(-w);
            assert!(
                rel(road.spatial_psd(n).unwrap(), s) < 1e-13,
                "θ {theta}, w {w}, n {n}"
            );
        }
        assert!(rel(road.thesis_theta().unwrap(), theta) < 1e-14);
    }
    for (theta, w) in [
        (0.0, 2.0),
        (-1.0, 2.0),
        (f64::NAN, 2.0),
        (1e-6, 0.0),
        (1e-6, f64::INFINITY),
    ] {
        assert!(matches!(
            IsoRoad::from_thesis(theta, w),
            Err(RoadError::InvalidValue { .. })
        ));
    }
}

/// ∫_{n1}^{n2} f(n) dn by composite Simpson in u = ln n (the integrand n f(n) is smooth
/// and slowly varying there). For f = c n^−w, g(u) = c e^{(1−w)u}, Simpson's error is at
/// most (b − a) h⁴ max|g⁗| / 180 = (b − a) h⁴ (1 − w)⁴ max g / 180, while the integral
/// is max g (1 − e^{−|1−w|(b−a)}) / |1 − w|. With h = (b − a)/4000 and the widest band
/// here (b − a = ln 1000 = 6.9) at w = 3 the relative error is below 2e−11, so 1e−10
/// holds for every case below (w = 1 is integrated exactly).
fn simpson_log(f: impl Fn(f64) -> f64, n1: f64, n2: f64) -> f64 {
    let intervals = 4000;
    let (a, b) = (n1.ln(), n2.ln());
    let h = (b - a) / intervals as f64;
    let g = |u: f64| {
        let n = u.exp();
        f(n) * n
    };
    let mut sum = g(a) + g(b);
    for i in 1..intervals {
        let weight = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += weight * g(a + i as f64 * h);
    }
    sum * h / 3.0
}

#[test]
fn band_variance_has_the_closed_form_and_matches_quadrature() {
    // w = 2 closed form (docs/model.md section 3.2): Gd n0² (1/n1 − 1/n2).
    let road = IsoRoad::from_class(RoadClass::B);
    let gd = road.displacement_psd_at_reference_m3;
    for (n1, n2) in [(0.01, 10.0), (0.1, 1.0), (0.05, 0.06), (1.0, 100.0)] {
        let closed = gd * N0 * N0 * (1.0 / n1 - 1.0 / n2);
        assert!(
            rel(road.band_variance(n1, n2).unwrap(), closed) < 1e-14,
            "{n1}–{n2}"
        );
    }
    // Any w, against quadrature of spatial_psd (including w = 1, where the general
    // formula is 0/0, and values next to it).
    for w in [0.5, 1.0, 1.0 + 1e-9, 1.0 - 1e-7, 1.5, 2.0, 2.5, 3.0] {
        let road = IsoRoad::new(1e-4, w).unwrap();
        for (n1, n2) in [(0.01, 10.0), (0.2, 0.3), (0.05, 5.0)] {
            let numeric = simpson_log(|n| road.spatial_psd(n).unwrap(), n1, n2);
            let closed = road.band_variance(n1, n2).unwrap();
            assert!(
                rel(closed, numeric) < 1e-10,
                "w {w}, {n1}–{n2}: {closed} vs {numeric}"
            );
        }
    }
    // w = 1: Gd n0 ln(n2/n1).
    let flat = IsoRoad::new(1e-4, 1.0).unwrap();
    assert!(
        rel(
            flat.band_variance(0.01, 10.0).unwrap(),
            1e-4 * N0 * 1000f64.ln()
        ) < 1e-14
    );
    // Additive over adjacent bands.
    let total = road.band_variance(0.01, 10.0).unwrap();
    let parts = road.band_variance(0.01, 0.3).unwrap() + road.band_variance(0.3, 10.0).unwrap();
    assert!(rel(parts, total) < 1e-14);
}

#[test]
fn invalid_roads_and_arguments_are_typed_errors_with_units() {
    // The example message of the project rules.
    let road = IsoRoad::from_class(RoadClass::A);
    let err = road.temporal_psd(1.0, -3.0).unwrap_err();
    assert_eq!(
        err.to_string(),
        "speed -3 m/s is not accepted: a finite number > 0 m/s"
    );
    assert!(matches!(
        road.velocity_intensity(0.0),
        Err(RoadError::InvalidValue { name: "speed", .. })
    ));
    assert!(matches!(
        road.velocity_intensity(f64::NAN),
        Err(RoadError::InvalidValue { .. })
    ));
    for f in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            road.temporal_psd(f, 10.0),
            Err(RoadError::InvalidValue { unit: "Hz", .. })
        ));
        assert!(matches!(
            road.spatial_psd(f),
            Err(RoadError::InvalidValue {
                unit: "cycles/m",
                ..
            })
        ));
    }
    for (n1, n2) in [
        (0.0, 1.0),
        (1.0, 1.0),
        (2.0, 1.0),
        (-1.0, 1.0),
        (0.1, f64::INFINITY),
        (f64::NAN, 1.0),
    ] {
        let err = road.band_variance(n1, n2).unwrap_err();
        assert!(matches!(err, RoadError::InvalidBand { .. }), "{err}");
        assert!(err.to_string().contains("cycles/m"));
    }
    for (gd, w) in [
        (0.0, 2.0),
        (-1e-6, 2.0),
        (f64::NAN, 2.0),
        (1e-6, -2.0),
        (1e-6, f64::NAN),
    ] {
        assert!(IsoRoad::new(gd, w).is_err(), "{gd} {w}");
        // The same values written into the public fields: every method refuses them.
        let bad = IsoRoad {
            displacement_psd_at_reference_m3: gd,
            waviness: w,
        };
        assert!(bad.validate().is_err());
        assert!(bad.spatial_psd(1.0).is_err());
        assert!(bad.temporal_psd(1.0, 1.0).is_err());
        assert!(bad.velocity_intensity(1.0).is_err());
        assert!(bad.band_variance(0.1, 1.0).is_err());
        assert!(bad.thesis_theta().is_err());
    }
    let err = IsoRoad::new(-1e-6, 2.0).unwrap_err().to_string();
    assert!(err.contains("m³"), "{err}");
    // Valid inputs whose result overflows: an error, not infinity.
    let huge = IsoRoad::new(1e300, 2.0).unwrap();
    assert!(matches!(
        huge.spatial_psd(1e-10),
        Err(RoadError::NonFiniteResult { .. })
    ));
    assert!(matches!(
        huge.velocity_intensity(1e300),
        Err(RoadError::NonFiniteResult { .. })
    ));
    assert!(matches!(
        huge.band_variance(1e-300, 1.0),
        Err(RoadError::NonFiniteResult { .. })
    ));
    assert!(matches!(
        IsoRoad::from_thesis(1e300, 400.0),
        Err(RoadError::NonFiniteResult { .. })
    ));
}
