//! The sampled LQR: ZOH discretisation against scipy, the sampled cost against quadrature
//! and against the simulated continuous cost, and the convergence of the DARE solution to
//! the CARE's as the sample time goes to zero.

use suspension::linalg::expm::expm;
use suspension::quarter_car::QuarterCar;
use suspension::riccati::discrete::DareOptions;
use suspension::riccati::{solve_care, CareOptions};
use suspension::sampled::{s_plane_pole, sampled_cost, SampledError, SampledLqr};
use suspension::{Complex, DMatrix};

/// The thesis rig's LQR data (thesis eq 4.1–4.2): A, b, Q, r.
fn thesis() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let car = QuarterCar::THESIS_RIG;
    let w = suspension::params::LqrWeights::THESIS;
    (
        car.state_matrix(),
        car.input_matrix(),
        suspension::lqr::standard::standard_state_weight(&w),
        DMatrix::from_element(1, 1, w.control),
    )
}

#[test]
fn zero_order_hold_matches_scipy_cont2discrete() {
    // scipy 1.17.1 `scipy.signal.cont2discrete((A, b, I, 0), 1e-3, method="zoh")` on the
    // thesis rig (computed 2026-12-22), row-major.
    let phi = [
        0.998676762517493,
        0.0,
        0.0009995588819167354,
        0.0,
        0.0,
        1.0,
        0.0,
        0.0010000000000000002,
        -2.6458911580148876,
        0.0,
        0.998676762517493,
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
    ];
    let gamma = [
        -4.2007539127203944e-08,
        6.91562932226833e-09,
        -8.399654469888532e-05,
        1.3831258644536656e-05,
    ];
    let (a, b, q, r) = thesis();
    let s = SampledLqr::new(&a, &b, &q, &r, None, 1e-3, 0.0).unwrap();
    let phi = DMatrix::from_row_slice(4, 4, &phi);
    let gamma = DMatrix::from_row_slice(4, 1, &gamma);
    // Both are Padé scaling-and-squaring exponentials of ‖Ah‖ ≈ 0.05: a few ulps.
    assert!((&s.transition - &phi).amax() < 1e-15);
    assert!((&s.input - &gamma).norm() < 1e-14 * gamma.norm());
}

#[test]
fn the_sampled_cost_is_the_integral_of_the_continuous_cost() {
    // W(h) = ∫0^h e^{Âᵀs} Q̂ e^{Âs} ds by composite Simpson on 200 panels of expm(Âs): an
    // independent route to Van Loan's block exponential. Simpson's error is
    // h⁵/2880·max|f⁗|/N⁴ ≈ (‖Â‖h)⁴/N⁴ relative ≈ 1e−14 at h = 2 ms.
    let (a, b, q, r) = thesis();
    let h = 2e-3;
    let (w, e) = sampled_cost(&a, &b, &q, &r, None, h).unwrap();
    let mut a_hat = DMatrix::zeros(5, 5);
    a_hat.view_mut((0, 0), (4, 4)).copy_from(&a);
    a_hat.view_mut((0, 4), (4, 1)).copy_from(&b);
    let mut q_hat = DMatrix::zeros(5, 5);
    q_hat.view_mut((0, 0), (4, 4)).copy_from(&q);
    q_hat[(4, 4)] = r[(0, 0)];
    let panels = 200;
    let step = h / panels as f64;
    let f = |s: f64| {
        let e = expm(&(&a_hat * s)).unwrap();
        e.transpose() * &q_hat * e
    };
    let mut integral = f(0.0) + f(h);
    for k in 1..panels {
        integral += f(k as f64 * step) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    integral *= step / 3.0;
    for i in 0..5 {
        for j in 0..5 {
            // Entry-wise against the size of its row and column (the input weight r = 1e−8
            // is 1e9 below the state weights).
            let size = (integral[(i, i)] * integral[(j, j)]).sqrt();
            assert!(
                (w[(i, j)] - integral[(i, j)]).abs() <= 1e-12 * size,
                "{i} {j}"
            );
        }
    }
    assert!((e - expm(&(&a_hat * h)).unwrap()).amax() < 1e-15);
}

#[test]
fn the_cost_of_a_sampled_loop_equals_the_simulated_continuous_cost() {
    // The thesis's continuous gain run at h with delay τ (emulation), its cost
    // ∫(x̂ᵀQx̂ + r u²) dt from x̂(0) = [−1, −1, 0, 0], u[−1] = 0, by simulation in scipy
    // 1.17.1: solve_ivp DOP853 (rtol 1e−12, atol 1e−15) of the ODE and the running cost,
    // restarted at every switching instant, over 3 s (the remaining cost is below 1e−13)
    // (computed 2026-12-22).
    let cases = [
        (1e-3, 0.0, 0.341230121639638),
        (1e-3, 5e-4, 0.3421788115154063),
        (2e-3, 2e-3, 0.34837948459127666),
    ];
    let (a, b, q, r) = thesis();
    let care = solve_care(&a, &b, &q, &r, &CareOptions::default()).unwrap();
    let x0 = QuarterCar::unit_step_initial_state();
    for (h, tau, simulated) in cases {
        let s = SampledLqr::new(&a, &b, &q, &r, None, h, tau).unwrap();
        assert_eq!(s.states(), if tau > 0.0 { 5 } else { 4 });
        let k = s.emulated_gain(&care.gain).unwrap();
        let p = s.cost_matrix(&k).unwrap();
        let z0 = s.initial_state(&x0);
        let j = (z0.transpose() * &p * &z0)[(0, 0)];
        // The simulation's tolerance (1e−12 relative per step over 3000 steps) bounds the
        // agreement to about 1e−10.
        assert!(
            (j / simulated - 1.0).abs() < 1e-9,
            "h {h} τ {tau}: {j} vs {simulated}"
        );
    }
}

#[test]
fn the_sampled_lqr_converges_to_the_continuous_one_at_second_order() {
    // With the exact sampled cost, X_d − X = O(h²) and K_d − K = O(h); with the naive cost
    // (Q h, R h, N = 0), X_d − X = O(h). The observed orders from h, h/2, h/4 at 1–4 kHz
    // (well inside the asymptotic range: ‖A − BK‖h ≤ 0.06).
    let (a, b, q, r) = thesis();
    let care = solve_care(&a, &b, &q, &r, &CareOptions::default()).unwrap();
    let x = &care.x;
    let mut xe = Vec::new();
    let mut ke = Vec::new();
    let mut naive = Vec::new();
    for h in [1e-3, 5e-4, 2.5e-4] {
        let s = SampledLqr::new(&a, &b, &q, &r, None, h, 0.0).unwrap();
        let d = s.solve(&DareOptions::default()).unwrap();
        xe.push((&d.x - x).norm() / x.norm());
        ke.push((&d.gain - &care.gain).norm() / care.gain.norm());
        // The same solution is the cost of its own loop (the Stein equation of the
        // closed loop with the sampled cost): the DARE's value is the continuous cost.
        let p = s.cost_matrix(&d.gain).unwrap();
        assert!((&p - &d.x).norm() < 1e-11 * d.x.norm());
        let n = suspension::riccati::discrete::solve_dare(
            &s.transition,
            &s.input,
            &(&q * h),
            &(&r * h),
            None,
            &DareOptions::default(),
        )
        .unwrap();
        naive.push((&n.x - x).norm() / x.norm());
    }
    let order = |e: &[f64]| [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
    for o in order(&xe) {
        assert!((o - 2.0).abs() < 0.02, "X order {o}");
    }
    for o in order(&ke) {
        assert!((o - 1.0).abs() < 0.05, "K order {o}");
    }
    for o in order(&naive) {
        assert!((o - 1.0).abs() < 0.02, "naive order {o}");
    }
    // scipy 1.17.1 solve_discrete_are on the same sampled data at 1 kHz:
    // ‖X_d − X‖_F/‖X‖_F = 2.0150707307871077e−4 (computed 2026-12-22).
    assert!((xe[0] / 2.0150707307871077e-4 - 1.0).abs() < 1e-6);
}

#[test]
fn a_whole_sample_of_delay_is_designed_through_the_shifted_equation() {
    // τ = h: u[k] acts only from the next sample, R_d = 0. The DARE is solved for X − P₀;
    // its value is still the cost of its own loop, and it is no worse than the emulation.
    let (a, b, q, r) = thesis();
    let care = solve_care(&a, &b, &q, &r, &CareOptions::default()).unwrap();
    let h = 2e-3;
    let s = SampledLqr::new(&a, &b, &q, &r, None, h, h).unwrap();
    assert_eq!(s.input_weight[(0, 0)], 0.0);
    let d = s.solve(&DareOptions::default()).unwrap();
    assert!(d.diagnostics.shifted && d.diagnostics.spectral_radius < 1.0);
    let p = s.cost_matrix(&d.gain).unwrap();
    assert!((&p - &d.x).norm() < 1e-10 * d.x.norm());
    let z0 = s.initial_state(&QuarterCar::unit_step_initial_state());
    let j_opt = (z0.transpose() * &d.x * &z0)[(0, 0)];
    let k_emu = s.emulated_gain(&care.gain).unwrap();
    let j_emu = (z0.transpose() * s.cost_matrix(&k_emu).unwrap() * &z0)[(0, 0)];
    // The simulated emulation cost of the test above, 0.34837948459127666.
    assert!((j_emu / 0.34837948459127666 - 1.0).abs() < 1e-9);
    // Optimal among the sampled laws, and (ZOH inputs being a subset of all inputs) no
    // better than the continuous LQR.
    let x0 = QuarterCar::unit_step_initial_state();
    let j_continuous = (x0.transpose() * &care.x * &x0)[(0, 0)];
    assert!(
        j_opt < j_emu && j_opt > j_continuous,
        "{j_opt} {j_emu} {j_continuous}"
    );
}

#[test]
fn bad_sample_times_and_delays_are_errors_and_poles_map_to_the_s_plane() {
    let (a, b, q, r) = thesis();
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let e = SampledLqr::new(&a, &b, &q, &r, None, h, 0.0).unwrap_err();
        assert!(matches!(e, SampledError::SampleTime { .. }), "{h}");
    }
    for tau in [-1e-6, 1.5e-3, f64::NAN] {
        let e = SampledLqr::new(&a, &b, &q, &r, None, 1e-3, tau).unwrap_err();
        assert!(matches!(e, SampledError::Delay { .. }), "{tau}");
    }
    // An hour's sample of the rig: the exponential of the undamped wheel mode (1.8e5 rad)
    // is finite, but an unstable loop's cost is an error, never ∞.
    let care = solve_care(&a, &b, &q, &r, &CareOptions::default()).unwrap();
    let s = SampledLqr::new(&a, &b, &q, &r, None, 0.2, 0.0).unwrap();
    let e = s
        .cost_matrix(&s.emulated_gain(&care.gain).unwrap())
        .unwrap_err();
    assert!(matches!(e, SampledError::Unstable { .. }), "{e}");
    // s = ln(z)/h: z = e^{(−3 + 4j)h} maps back; z = 0 has no equivalent.
    let h = 1e-2;
    let z = (Complex::new(-3.0, 4.0) * h).exp();
    let s = s_plane_pole(z, h).unwrap();
    assert!((s - Complex::new(-3.0, 4.0)).norm() < 1e-12);
    assert!(s_plane_pole(Complex::new(0.0, 0.0), h).is_none());
}

#[test]
fn the_thesis_lqr_study_over_rates_and_delays() {
    use suspension::lqr::sampled::{sampled_study, SampledStudyError};
    let study = suspension::Study::THESIS_RIG;
    let rates = [1000.0, 500.0, 100.0, 20.0];
    let out = sampled_study(&study, &rates, &[0.0]).unwrap();
    let j = out.continuous_performance_index;
    let mut last_increase = 0.0;
    for c in &out.cases {
        // The sampled design is stable at every rate, never better than the continuous
        // LQR, never worse than emulation, and its J equals x̂(0)ᵀ X_d x̂(0).
        let d = &c.designed;
        assert!(d.stable && d.spectral_radius < 1.0);
        let jd = d.performance_index.unwrap();
        assert!(jd > j, "{}", c.sample_rate_hz);
        if let Some(je) = c.emulation.performance_index {
            assert!(jd <= je * (1.0 + 1e-12), "{}", c.sample_rate_hz);
        }
        // The loss grows as the rate falls.
        let inc = d.increase_percent.unwrap();
        assert!(inc > last_increase);
        last_increase = inc;
        // s = ln(z)/h maps the poles back (the CARE's poles at 1 kHz within O(h)).
        for p in &d.poles {
            let z = Complex::new(p.z_re, p.z_im);
            let s = Complex::new(p.s_re_rad_per_s.unwrap(), p.s_im_rad_per_s.unwrap());
            assert!(((s * c.sample_time_s).exp() - z).norm() < 1e-14);
        }
    }
    // At 1 kHz the design is within 0.012 % of the continuous J (X_d − X = O(h²)).
    assert!(out.cases[0].designed.increase_percent.unwrap() < 0.012);
    // The whole-sample delay at 100 Hz: the delay state's gain is reported (5 entries).
    let out = sampled_study(&study, &[100.0], &[0.01]).unwrap();
    assert_eq!(out.cases[0].designed.gain.len(), 5);
    assert!(out.cases[0].designed.stable);
    // Bad input is a typed error before any work.
    for (rates, delays) in [
        (vec![0.0], vec![0.0]),
        (vec![-5.0], vec![0.0]),
        (vec![f64::NAN], vec![0.0]),
    ] {
        let e = sampled_study(&study, &rates, &delays).unwrap_err();
        assert!(matches!(e, SampledStudyError::SampleRate { .. }), "{e}");
    }
    let e = sampled_study(&study, &[1000.0], &[2e-3]).unwrap_err();
    assert!(matches!(e, SampledStudyError::Delay { .. }), "{e}");
    let e = sampled_study(&study, &[], &[0.0]).unwrap_err();
    assert!(matches!(e, SampledStudyError::Cases { .. }), "{e}");
}
