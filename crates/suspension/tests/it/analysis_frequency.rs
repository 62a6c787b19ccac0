//! Frequency responses: invariant points for every law, the passive closed form, the
//! thesis's 2 dB statement, and agreement with a simulated sine.

use suspension::analysis::frequency::{
    frequency_response, invariant_points, magnitude_db, phase_deg, transfer_at,
    unwrapped_phase_deg, FrequencyGrid, Spacing,
};
use suspension::analysis::time::{time_response, RoadInput};
use suspension::analysis::{linear_closed_loop, Controller, LinearClosedLoop, Output};
use suspension::lqr::design;
use suspension::params::Study;
use suspension::Complex;

fn loops(study: &Study) -> Vec<(Controller, LinearClosedLoop)> {
    let report = design(study).expect("design");
    Controller::ALL
        .iter()
        .filter(|c| !c.is_nonlinear())
        .map(|&c| (c, linear_closed_loop(c, study, &report).expect("loop")))
        .collect()
}

#[test]
fn invariant_points_hold_for_every_linear_law() {
    // The invariance is exact; the computed value is a 4×4 (5×5) complex solve with a
    // condition number below 1e4 at these frequencies, so 1e−10 relative is rounding.
    for study in [Study::THESIS_RIG, {
        let mut s = Study::THESIS_RIG;
        s.vehicle.axle_mass = 40.0;
        s.vehicle.body_mass = 320.0;
        s.vehicle.tyre_stiffness = 200_000.0;
        s.vehicle.spring_stiffness = 18_000.0;
        s.sub_optimal_spring_stiffness = 18_000.0;
        s
    }] {
        for (c, l) in loops(&study) {
            let points = invariant_points(&l).unwrap();
            assert_eq!(points.len(), 3);
            for p in points {
                assert!(
                    p.relative_error() < 1e-10,
                    "{c}: {:?} at {} Hz: {} vs {}",
                    p.output,
                    p.frequency_hz,
                    p.computed_magnitude,
                    p.predicted_magnitude
                );
            }
        }
    }
}

#[test]
fn thesis_invariant_point_is_minus_15_67_db_at_8_188_hz() {
    let study = Study::THESIS_RIG;
    let (_, l) = loops(&study).remove(0);
    let p = &invariant_points(&l).unwrap()[0];
    assert!((p.frequency_hz - 8.188).abs() < 5e-4, "{}", p.frequency_hz);
    assert!(
        (p.computed_db() + 15.67).abs() < 5e-3,
        "{}",
        p.computed_db()
    );
}

/// The passive quarter car in physical coordinates, solved independently:
/// [−ω²M1 + jωcs + ks + λ, −jωcs − ks; −jωcs − ks, −ω²M2 + jωcs + ks] [X1; X2] = [λ; 0] X0.
fn passive_closed_form(study: &Study, f: f64) -> (Complex<f64>, Complex<f64>) {
    let v = &study.vehicle;
    let cs = study.baselines.passive_damping;
    let w = 2.0 * std::f64::consts::PI * f;
    let jw = Complex::new(0.0, w);
    let k = jw * cs + v.spring_stiffness;
    let a11 = Complex::new(-w * w * v.axle_mass + v.tyre_stiffness, 0.0) + k;
    let a22 = Complex::new(-w * w * v.body_mass, 0.0) + k;
    let det = a11 * a22 - k * k;
    let x1 = a22 * v.tyre_stiffness / det;
    let x2 = k * v.tyre_stiffness / det;
    (x1, x2)
}

#[test]
fn passive_response_matches_the_two_mass_closed_form() {
    let study = Study::THESIS_RIG;
    let l = loops(&study)
        .into_iter()
        .find(|(c, _)| *c == Controller::Passive)
        .unwrap()
        .1;
    let grid = FrequencyGrid::new(0.1, 100.0, 400, Spacing::Logarithmic)
        .unwrap()
        .frequencies_hz();
    let outputs = [
        Output::AxleDisplacement,
        Output::BodyDisplacement,
        Output::SuspensionTravel,
        Output::TyreDeflection,
        Output::BodyAcceleration,
    ];
    let r = frequency_response(&l, &grid, &outputs).unwrap();
    for (i, &f) in grid.iter().enumerate() {
        let (x1, x2) = passive_closed_form(&study, f);
        let w = 2.0 * std::f64::consts::PI * f;
        let expected = [x1, x2, x1 - x2, x1 - 1.0, x2 * (-w * w)];
        for (o, e) in expected.iter().enumerate() {
            let got = r.values[o][i];
            // Two independent O(ε κ) solves; κ ≤ 1e6 near the tyre-deflection zero at low f.
            assert!(
                (got - e).norm() <= 1e-9 * e.norm().max(1e-6),
                "{:?} at {f} Hz: {got} vs {e}",
                outputs[o]
            );
        }
    }
}

/// The passive body response X2/X0 = λ(cs s + ks) / (M1 M2 Π (s − pᵢ)) (the closed form
/// above, its determinant's roots pᵢ from a companion matrix), so its continuous phase is
/// arg(jω + ks/cs) − Σ arg(jω − pᵢ) (degrees): each term is continuous on ω > 0 because
/// every pᵢ and the zero −ks/cs lie in the left half plane, and the sum is 0 at ω = 0,
/// where X2/X0 = 1. An independent route to the unwrapped phase that no grid can fool.
fn passive_body_phase_closed_form(study: &Study, frequencies_hz: &[f64]) -> Vec<f64> {
    let v = &study.vehicle;
    let (m1, m2, l, ks) = (
        v.axle_mass,
        v.body_mass,
        v.tyre_stiffness,
        v.spring_stiffness,
    );
    let cs = study.baselines.passive_damping;
    // det(s) = (M1 s² + cs s + ks + λ)(M2 s² + cs s + ks) − (cs s + ks)², highest power first.
    let det = [
        m1 * m2,
        (m1 + m2) * cs,
        m1 * ks + m2 * (ks + l),
        cs * l,
        ks * l,
    ];
    let mut companion = suspension::DMatrix::<f64>::zeros(4, 4);
    for j in 0..4 {
        companion[(0, j)] = -det[j + 1] / det[0];
    }
    for i in 1..4 {
        companion[(i, i - 1)] = 1.0;
    }
    let poles = companion.complex_eigenvalues();
    assert!(poles.iter().all(|p| p.re < 0.0), "{poles:?}");
    frequencies_hz
        .iter()
        .map(|&f| {
            let jw = Complex::new(0.0, 2.0 * std::f64::consts::PI * f);
            let zero = (jw + ks / cs).arg();
            let sum: f64 = poles.iter().map(|&p| (jw - p).arg()).sum();
            (zero - sum).to_degrees()
        })
        .collect()
}

#[test]
fn unwrapped_phase_is_continuous_and_matches_the_passive_closed_form() {
    let study = Study::THESIS_RIG;
    let l = loops(&study)
        .into_iter()
        .find(|(c, _)| *c == Controller::Passive)
        .unwrap()
        .1;
    // Relative degree 3 (one zero, four poles): the phase falls from 0 to −270°, through
    // −180° near the wheel hop, where the wrapped phase jumps by 360°.
    let grid = FrequencyGrid::new(0.01, 1000.0, 601, Spacing::Logarithmic)
        .unwrap()
        .frequencies_hz();
    let r = frequency_response(&l, &grid, &[Output::BodyDisplacement]).unwrap();
    let unwrapped = unwrapped_phase_deg(&r.values[0]);
    let expected = passive_body_phase_closed_form(&study, &grid);
    for (i, &f) in grid.iter().enumerate() {
        // Both sides are rounding of O(ε κ) solves and root finding (κ ≤ 1e6, see
        // passive_response_matches_the_two_mass_closed_form): 1e−6° is far above it and far
        // below any unwrapping mistake (360°).
        assert!(
            (unwrapped[i] - expected[i]).abs() < 1e-6,
            "{f} Hz: {} vs {}°",
            unwrapped[i],
            expected[i]
        );
        // The unwrapped value is the library's wrapped arg plus whole turns.
        let wrapped = phase_deg(transfer_at(&l, f, Output::BodyDisplacement).unwrap());
        let turns = (unwrapped[i] - wrapped) / 360.0;
        assert!(
            (turns - turns.round()).abs() < 1e-9,
            "{f} Hz: {turns} turns"
        );
        if i > 0 {
            assert!((unwrapped[i] - unwrapped[i - 1]).abs() < 180.0, "{f} Hz");
        }
    }
    assert!(unwrapped[0].abs() < 0.1, "low frequency: {}°", unwrapped[0]);
    assert!(
        (unwrapped[600] + 270.0).abs() < 1.0,
        "high frequency: {}°",
        unwrapped[600]
    );
    assert!(grid.iter().zip(&unwrapped).any(|(_, &p)| p < -180.0 - 1.0));
}

#[test]
fn unwrapped_phase_edge_cases() {
    let c = |deg: f64| Complex::from_polar(1.0, deg.to_radians());
    // A signed-zero −180° starts at +180; a falling phase keeps falling past −180.
    let start = unwrapped_phase_deg(&[Complex::new(-1.0, -0.0), c(170.0), c(-170.0)]);
    assert_eq!(start[0], 180.0);
    assert!((start[1] - 170.0).abs() < 1e-12 && (start[2] - 190.0).abs() < 1e-12);
    let falling: Vec<_> = (0..10).map(|k| c(-100.0 * k as f64)).collect();
    for (k, p) in unwrapped_phase_deg(&falling).iter().enumerate() {
        assert!((p + 100.0 * k as f64).abs() < 1e-9, "{k}: {p}");
    }
    // No phase for a zero or non-finite value; unwrapping goes on from the last defined.
    let gaps = unwrapped_phase_deg(&[
        c(170.0),
        Complex::new(0.0, 0.0),
        Complex::new(f64::NAN, 1.0),
        c(-170.0),
    ]);
    assert!(gaps[1].is_nan() && gaps[2].is_nan());
    assert!((gaps[3] - 190.0).abs() < 1e-12, "{}", gaps[3]);
    assert!(unwrapped_phase_deg(&[]).is_empty());
}

#[test]
fn optimal_and_sub_optimal_are_within_about_2_db_from_1_to_10_hz() {
    // docs/model.md section 1.3 quotes 1.84 dB (body) and 2.37 dB (axle). The body figure is
    // confirmed; the axle difference grows with frequency and peaks at the 10 Hz end of
    // the range at 2.4260 dB (an independent scipy computation from the same K gives
    // 2.42602), so the design notes' 2.37 (docs/model.md section 1.3) is not reproduced: both are "about 2 dB".
    let study = Study::THESIS_RIG;
    let all = loops(&study);
    let get = |c| &all.iter().find(|(k, _)| *k == c).unwrap().1;
    let grid = FrequencyGrid::new(1.0, 10.0, 9001, Spacing::Linear)
        .unwrap()
        .frequencies_hz();
    let outs = [Output::BodyDisplacement, Output::AxleDisplacement];
    let opt = frequency_response(get(Controller::Optimal), &grid, &outs).unwrap();
    let sub = frequency_response(get(Controller::SubOptimal), &grid, &outs).unwrap();
    let max_diff = |o: usize| {
        opt.values[o]
            .iter()
            .zip(&sub.values[o])
            .map(|(a, b)| (magnitude_db(*a) - magnitude_db(*b)).abs())
            .fold(0.0, f64::max)
    };
    let (body, axle) = (max_diff(0), max_diff(1));
    assert!((body - 1.8435).abs() < 1e-3, "body {body} dB");
    assert!((axle - 2.4260).abs() < 1e-3, "axle {axle} dB");
}

#[test]
fn five_signal_response_equals_the_optimal_one() {
    // The five-signal law is the optimal law rewritten; its gain equals K to ~1e−12.
    let study = Study::THESIS_RIG;
    let all = loops(&study);
    let get = |c| &all.iter().find(|(k, _)| *k == c).unwrap().1;
    for f in [1.0, 3.0, 8.0, 15.0] {
        for o in Output::ALL {
            let a = transfer_at(get(Controller::Optimal), f, o).unwrap();
            let b = transfer_at(get(Controller::FiveSignal), f, o).unwrap();
            assert!((a - b).norm() <= 1e-8 * a.norm().max(1.0), "{o:?} {f}");
        }
    }
}

#[test]
fn simulated_sine_amplitude_matches_the_transfer_function() {
    // Exact discretisation of a linearly interpolated sine: the interpolation alone
    // changes the effective input by O((ωh)²/12) ≈ 1e−4 at 10 Hz and h = 0.2 ms; the
    // transient decays as e^{σ t} with σ the slowest pole's real part: after 14/|σ| it is
    // below 1e−6 of its start.
    let study = Study::THESIS_RIG;
    for (c, l) in loops(&study) {
        let sigma = suspension::linalg::eigenvalues(&l.state_matrix)
            .unwrap()
            .iter()
            .map(|e| e.re)
            .fold(f64::NEG_INFINITY, f64::max);
        let settle = 14.0 / sigma.abs();
        for f in [2.0, 8.188, 12.0] {
            let h = 2e-4;
            let duration = settle + 4.0 / f;
            let r = time_response(
                &l,
                &RoadInput::Sine {
                    amplitude_m: 0.01,
                    frequency_hz: f,
                },
                h,
                duration,
                None,
                &[Output::BodyDisplacement, Output::SuspensionTravel],
            )
            .unwrap();
            let start = (settle / h) as usize;
            for (o, output) in r.outputs.iter().enumerate() {
                let y = &r.values[o][start..];
                let peak = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                let expected = 0.01 * transfer_at(&l, f, *output).unwrap().norm();
                // Sampling the peak at h misses it by at most 1 − cos(πfh·2) ≈ 2e−4.
                assert!(
                    (peak / expected - 1.0).abs() < 2e-3,
                    "{c} {output:?} {f} Hz: {peak} vs {expected}"
                );
            }
        }
    }
}

#[test]
fn grids_reject_bad_input() {
    assert!(FrequencyGrid::new(0.0, 10.0, 10, Spacing::Linear).is_err());
    assert!(FrequencyGrid::new(10.0, 10.0, 10, Spacing::Linear).is_err());
    assert!(FrequencyGrid::new(1.0, 10.0, 0, Spacing::Linear).is_err());
    assert!(FrequencyGrid::new(f64::NAN, 10.0, 10, Spacing::Linear).is_err());
    assert!(FrequencyGrid::new(1.0, f64::INFINITY, 10, Spacing::Logarithmic).is_err());
    let g = FrequencyGrid::new(1.0, 100.0, 3, Spacing::Logarithmic)
        .unwrap()
        .frequencies_hz();
    assert_eq!(g[0], 1.0);
    assert!((g[1] - 10.0).abs() < 1e-12);
    assert_eq!(g[2], 100.0);
}

#[test]
fn per_road_velocity_integrates_to_the_lyapunov_rms() {
    // Independent route: a white road velocity of intensity q (E[v(t)v(s)] = q δ(t − s))
    // has the one-sided spectrum 2q per Hz, so σ² = 2q ∫₀^∞ |H(f)/ω|² df for the body
    // acceleration, and with |Wk(f)|² for the weighted one; the Lyapunov solve of the
    // Wk-augmented loop gives the same variances exactly. The trapezoid on 40 001
    // logarithmic points from 1e−3 to 2e3 Hz is accurate to ~1e−4 (the integrand is
    // smooth and decays as f⁻⁴ beyond the axle mode): tolerance 1e−3.
    use suspension::analysis::frequency::per_road_velocity;
    use suspension::analysis::stochastic::stochastic_metrics;
    use suspension::comfort::Weighting;
    use suspension::road::{IsoRoad, RoadClass};
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    for controller in [
        Controller::Passive,
        Controller::Optimal,
        Controller::SubOptimal,
    ] {
        let l = linear_closed_loop(controller, &study, &report).unwrap();
        let q = IsoRoad::from_class(RoadClass::C)
            .velocity_intensity(20.0)
            .unwrap();
        let exact = stochastic_metrics(&l, q).unwrap();
        let grid = FrequencyGrid::new(1e-3, 2e3, 40_001, Spacing::Logarithmic).unwrap();
        let f = grid.frequencies_hz();
        let r = frequency_response(&l, &f, &[Output::BodyAcceleration]).unwrap();
        let integral = |weighting| {
            let v = per_road_velocity(&r, Output::BodyAcceleration, weighting)
                .unwrap()
                .unwrap();
            (1..f.len())
                .map(|i| 0.5 * (f[i] - f[i - 1]) * (v[i].powi(2) + v[i - 1].powi(2)))
                .sum::<f64>()
        };
        let plain = (2.0 * q * integral(None)).sqrt();
        let weighted = (2.0 * q * integral(Some(Weighting::Wk))).sqrt();
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(
            rel(plain, exact.body_acceleration_rms) < 1e-3,
            "{controller:?}"
        );
        assert!(
            rel(weighted, exact.weighted_acceleration_rms) < 1e-3,
            "{controller:?}"
        );
    }
    // An output the response does not hold is None, not an error.
    let l = linear_closed_loop(Controller::Passive, &study, &report).unwrap();
    let r = frequency_response(&l, &[1.0], &[Output::BodyDisplacement]).unwrap();
    assert!(per_road_velocity(&r, Output::SuspensionTravel, None)
        .unwrap()
        .is_none());
}
