//! Tests of `suspension::baseline::semi_active`: the skyhook laws, their passive limit
//! against the exact transfer function and the exact zero-order-hold recursion, the two
//! integrators against each other, dissipativity on every sample, and every error path.

#![allow(clippy::needless_range_loop)]

use crate::support::passive_state_matrix;
use suspension::baseline::semi_active::{
    simulate_semi_active, Integrator, RoadInterpolation, SampledRoad, SemiActiveKind,
    SemiActiveResponse, SemiActiveSkyhook, SimulationError, SwitchingUpdate,
};
use suspension::ode::{AdaptiveOptions, OdeError};
use suspension::quarter_car::QuarterCar;
use suspension::{Complex, DVector};

const VEHICLE: QuarterCar = QuarterCar::THESIS_RIG;
const TAU: f64 = 2.0 * std::f64::consts::PI;

fn law(kind: SemiActiveKind, update: SwitchingUpdate, c_min: f64, c_max: f64) -> SemiActiveSkyhook {
    SemiActiveSkyhook {
        kind,
        update,
        spring_stiffness_n_per_m: VEHICLE.spring_stiffness,
        sky_damping_n_s_per_m: 2500.0,
        min_damping_n_s_per_m: c_min,
        max_damping_n_s_per_m: c_max,
    }
}

const KINDS: [SemiActiveKind; 2] = [SemiActiveKind::OnOff, SemiActiveKind::Clipped];
const UPDATES: [SwitchingUpdate; 2] = [SwitchingUpdate::EverySample, SwitchingUpdate::Continuous];

/// RK4 with 8 steps per 1 ms sample: ωh ≤ 64 rad/s · 1.25e−4 s = 0.008 for the fastest
/// (wheel-hop) mode and |λh| ≤ 0.04 for the damper's real modes (c ≤ 3000 N·s/m), so
/// the relative error per period is about (ωh)⁴/120 ≈ 4e−11.
const RK4: Integrator = Integrator::FixedStep {
    substeps_per_sample: 8,
};

/// DOPRI5 at rtol = 1e−10, atol = 1e−13 (m, m/s: states are ≥ 1e−3).
fn tight_adaptive() -> Integrator {
    Integrator::Adaptive(AdaptiveOptions {
        relative_tolerance: 1e-10,
        absolute_tolerance: 1e-13,
        ..AdaptiveOptions::default()
    })
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn max_abs_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0, |m, (a, b)| m.max((a - b).abs()))
}

/// Passive quarter car (spring ks, damper c between the masses) in the frequency domain,
/// derived from M1 x1'' = λ (x0 − x1) − u, M2 x2'' = u, u = ks (x1 − x2) + c (x1' − x2'):
/// with k = ks + jωc,
///
/// ```text
///     [ λ + k − M1 ω²    −k          ] [X1]   [λ X0]
///     [ −k               k − M2 ω²   ] [X2] = [ 0  ]
/// ```
///
/// solved by Cramer's rule. Returns (X1/X0, X2/X0).
fn passive_transfer(omega: f64, c: f64) -> (Complex<f64>, Complex<f64>) {
    let (m1, m2, lambda, ks) = (
        VEHICLE.axle_mass,
        VEHICLE.body_mass,
        VEHICLE.tyre_stiffness,
        VEHICLE.spring_stiffness,
    );
    let k = Complex::new(ks, omega * c);
    let a11 = Complex::new(lambda - m1 * omega * omega, 0.0) + k;
    let a22 = k - m2 * omega * omega;
    let det = a11 * a22 - k * k;
    let rhs = Complex::new(lambda, 0.0);
    (rhs * a22 / det, k * rhs / det)
}

/// sinc²(f Δt) = (sin(π f Δt)/(π f Δt))²: the gain of linear interpolation between
/// samples (the triangle kernel) at frequency f; its phase is zero. A sine sampled every
/// Δt and interpolated linearly has this fundamental (the images near multiples of the
/// sample rate reach the body attenuated by |X2/X0| < 1e−6 and are negligible).
fn linear_interpolation_gain(frequency_hz: f64, dt: f64) -> f64 {
    let x = std::f64::consts::PI * frequency_hz * dt;
    (x.sin() / x).powi(2)
}

#[test]
fn equal_damping_limits_reproduce_the_passive_transfer_function() {
    let dt = 1e-3;
    let c = 1500.0;
    let amplitude = 0.01;
    for frequency_hz in [2.0, 10.0] {
        let omega = TAU * frequency_hz;
        let road: Vec<f64> = (0..=6000)
            .map(|k| amplitude * (omega * k as f64 * dt).sin())
            .collect();
        let gain = linear_interpolation_gain(frequency_hz, dt);
        let (h1, h2) = passive_transfer(omega, c);
        let (x1, x2) = (h1 * amplitude * gain, h2 * amplitude * gain);
        // Start on the steady state of x0 = Im(A e^{jωt}) so that only a transient of
        // the size of the interpolation effect (3e−4) remains; it is e^{−40} smaller
        // after the 4 s that are skipped.
        let j = Complex::new(0.0, omega);
        let initial = [x1.im, x2.im, (j * x1).im, (j * x2).im];
        let sampled = SampledRoad {
            time_step_s: dt,
            displacement_m: &road,
            interpolation: RoadInterpolation::Linear,
        };
        for kind in KINDS {
            for update in UPDATES {
                for integrator in [RK4, tight_adaptive()] {
                    let law = law(kind, update, c, c);
                    let r = simulate_semi_active(&VEHICLE, &law, &sampled, integrator, initial)
                        .unwrap();
                    assert!(r.damping_n_s_per_m.iter().all(|&d| d == c));
                    // Phasor of the body displacement over the last 2 s (a whole number
                    // of periods: discrete orthogonality makes the fit exact for a sine):
                    // x2 = a sin ωt + b cos ωt = Im((a + jb) e^{jωt}).
                    let window = 4000..=5999;
                    let n = window.clone().count() as f64;
                    let (mut a, mut b) = (0.0, 0.0);
                    for k in window {
                        let (s, co) = (omega * r.time_s[k]).sin_cos();
                        a += 2.0 / n * r.body_displacement_m[k] * s;
                        b += 2.0 / n * r.body_displacement_m[k] * co;
                    }
                    let error = (Complex::new(a, b) - x2).norm() / x2.norm();
                    // Integrator errors: ≈ 4e−11 (RK4, see RK4) and ≈ 1e−9 (DOPRI5 at
                    // 1e−10, within 10× its tolerance); 1e−7 leaves a margin of 100.
                    assert!(
                        error <= 1e-7,
                        "{frequency_hz} Hz, {kind:?}, {update:?}, {integrator:?}: relative \
                         phasor error {error:e}, |X2/X0| = {}",
                        h2.norm()
                    );
                }
            }
        }
    }
}

#[test]
fn step_road_matches_the_exact_zero_order_hold_recursion() {
    // With x0 = d_k held on [t_k, t_k+1) the passive car's equilibrium is e_k =
    // [d_k, d_k, 0, 0], so exactly x_{k+1} = e_k + Φ (x_k − e_k), Φ = exp(A Δt)
    // (nalgebra's Padé exponential, accurate to ~1e−15 here).
    let dt = 2e-3;
    let c = 1200.0;
    let road: Vec<f64> = (0..1500)
        .map(|k| match k {
            0..=9 => 0.0,
            10..=499 => 0.05,
            500..=519 => -0.02 * (k - 499) as f64 / 20.0,
            _ => 0.01 * ((k / 100) % 3) as f64,
        })
        .collect();
    let phi = (passive_state_matrix(&VEHICLE, c) * dt).exp();
    let mut x = DVector::from_column_slice(&[0.001, -0.002, 0.05, 0.0]);
    let initial = [x[0], x[1], x[2], x[3]];
    let mut exact = vec![x.clone()];
    for &d in &road[..road.len() - 1] {
        let e = DVector::from_column_slice(&[d, d, 0.0, 0.0]);
        x = &e + &phi * (&x - &e);
        exact.push(x.clone());
    }
    let sampled = SampledRoad {
        time_step_s: dt,
        displacement_m: &road,
        interpolation: RoadInterpolation::Hold,
    };
    for integrator in [RK4, tight_adaptive()] {
        let r = simulate_semi_active(
            &VEHICLE,
            &law(SemiActiveKind::OnOff, SwitchingUpdate::EverySample, c, c),
            &sampled,
            integrator,
            initial,
        )
        .unwrap();
        let columns = [
            &r.axle_displacement_m,
            &r.body_displacement_m,
            &r.axle_velocity_m_per_s,
            &r.body_velocity_m_per_s,
        ];
        for (i, column) in columns.iter().enumerate() {
            let reference: Vec<f64> = exact.iter().map(|x| x[i]).collect();
            let error = max_abs_difference(column, &reference) / max_abs(&reference);
            // RK4 with h = 0.25 ms: (ωh)⁴/120 · (periods) ≲ 1e−9; DOPRI5 ≤ 10 × 1e−10
            // per step. The jumps of x0 are handled by stopping and restarting (a stale
            // first stage would be wrong by the jump, 1e−2 of the scale). Bound 1e−7.
            assert!(
                error <= 1e-7,
                "{integrator:?}, state {i}: relative error {error:e}"
            );
        }
        // The sample times are exactly k Δt (not accumulated).
        assert!(r
            .time_s
            .iter()
            .enumerate()
            .all(|(k, &t)| t == k as f64 * dt));
    }
}

/// x0 = Σ a_i sin(2π f_i t + φ_i): a few incommensurate sines from 0.7 to 11 Hz.
fn multisine_road(dt: f64, samples: usize) -> Vec<f64> {
    let parts = [
        (0.010, 0.7, 0.3),
        (0.005, 1.9, 1.1),
        (0.002, 4.3, 2.0),
        (0.001, 11.1, 0.5),
    ];
    (0..samples)
        .map(|k| {
            let t = k as f64 * dt;
            parts
                .iter()
                .map(|(a, f, phase)| a * (TAU * f * t + phase).sin())
                .sum()
        })
        .collect()
}

fn compare(a: &SemiActiveResponse, b: &SemiActiveResponse) -> [f64; 4] {
    let rel = |x: &[f64], y: &[f64]| max_abs_difference(x, y) / max_abs(y);
    [
        rel(&a.body_displacement_m, &b.body_displacement_m),
        rel(&a.axle_velocity_m_per_s, &b.axle_velocity_m_per_s),
        rel(&a.body_acceleration_m_per_s2, &b.body_acceleration_m_per_s2),
        rel(&a.damper_force_n, &b.damper_force_n),
    ]
}

#[test]
fn fixed_step_and_adaptive_agree_with_sample_and_hold_switching() {
    let dt = 1e-3;
    let road = multisine_road(dt, 5001);
    for interpolation in [RoadInterpolation::Linear, RoadInterpolation::Hold] {
        let sampled = SampledRoad {
            time_step_s: dt,
            displacement_m: &road,
            interpolation,
        };
        for kind in KINDS {
            let law = law(kind, SwitchingUpdate::EverySample, 300.0, 3000.0);
            let fixed = simulate_semi_active(&VEHICLE, &law, &sampled, RK4, [0.0; 4]).unwrap();
            let adaptive =
                simulate_semi_active(&VEHICLE, &law, &sampled, tight_adaptive(), [0.0; 4]).unwrap();
            // The law really switches.
            let hard = fixed
                .damping_n_s_per_m
                .iter()
                .filter(|&&c| c == 3000.0)
                .count();
            assert!(hard > 500 && hard < 4500, "{kind:?}: {hard} hard samples");
            // Both integrate the same ODE, smooth within each sample (held damping, no
            // step across a sample): the difference is their errors, ≈ 4e−11 (RK4, see
            // RK4) and ≲ 1e−9 (DOPRI5 within 10× its 1e−10) of each state's scale. Forces
            // and the acceleration are sums ks (x1 − x2) + c (x3 − x4) up to ~10× smaller
            // than their terms, so ≲ 1e−8; bound 1e−7 on every output. The on–off
            // decisions coincide (a flip would need a switching function within 1e−9 of
            // zero at a sample). The clipped damping c_sky x4/(x4 − x3) is not compared:
            // it is ill-conditioned where x4 − x3 is small (its force, compared, is not).
            let errors = compare(&fixed, &adaptive);
            assert!(
                errors.iter().all(|&e| e <= 1e-7),
                "{interpolation:?}, {kind:?}: relative differences {errors:?}"
            );
            if kind == SemiActiveKind::OnOff {
                let flips = fixed
                    .damping_n_s_per_m
                    .iter()
                    .zip(&adaptive.damping_n_s_per_m)
                    .filter(|(a, b)| a != b)
                    .count();
                assert_eq!(flips, 0, "{interpolation:?}: damping decisions differ");
            }
            assert_eq!(fixed.statistics.rejected_steps, 0);
            assert_eq!(fixed.statistics.accepted_steps, 8 * 5000);
        }
    }
}

#[test]
fn continuous_switching_converges() {
    // With c evaluated at every right-hand-side call the clipped law is continuous with
    // kinks and the on–off law is discontinuous (with a sliding regime on x4 = 0).
    // Reference: RK4 with 1024 steps per sample (h ≈ 1 µs).
    let dt = 1e-3;
    let road = multisine_road(dt, 3001);
    let sampled = SampledRoad {
        time_step_s: dt,
        displacement_m: &road,
        interpolation: RoadInterpolation::Linear,
    };
    let rk4 = |law: &SemiActiveSkyhook, substeps_per_sample| {
        simulate_semi_active(
            &VEHICLE,
            law,
            &sampled,
            Integrator::FixedStep {
                substeps_per_sample,
            },
            [0.0; 4],
        )
        .unwrap()
    };
    let relative = |a: &[f64], b: &[f64]| max_abs_difference(a, b) / max_abs(b);

    // Clipped: RK4 converges fast in spite of the kinks, and DOPRI5 at 1e−8 agrees with
    // the reference within 10× its tolerance relative to the displacement scale (1e−2 m).
    let clipped = law(
        SemiActiveKind::Clipped,
        SwitchingUpdate::Continuous,
        300.0,
        3000.0,
    );
    let reference = rk4(&clipped, 1024);
    let mut previous = f64::INFINITY;
    for substeps in [4, 16, 64] {
        let error = relative(
            &rk4(&clipped, substeps).body_displacement_m,
            &reference.body_displacement_m,
        );
        // At least second order at the kinks: ×4 finer gives ≥ ×8 smaller (observed ≥ 14).
        assert!(
            error <= previous / 8.0,
            "clipped, {substeps} substeps: {error:e}"
        );
        previous = error;
    }
    let adaptive = simulate_semi_active(
        &VEHICLE,
        &clipped,
        &sampled,
        Integrator::Adaptive(AdaptiveOptions {
            relative_tolerance: 1e-8,
            absolute_tolerance: 1e-11,
            ..AdaptiveOptions::default()
        }),
        [0.0; 4],
    )
    .unwrap();
    let error = relative(
        &adaptive.body_displacement_m,
        &reference.body_displacement_m,
    );
    assert!(error <= 1e-7, "clipped, adaptive: {error:e}");
    // The error control sees the kinks: some steps are rejected.
    assert!(
        adaptive.statistics.rejected_steps > 0,
        "{:?}",
        adaptive.statistics
    );

    // On–off: RK4 chatters at its step rate in the sliding regime, so convergence is
    // irregular (observed ×4.1 then ×2.2 per ×4 refinement). Require a monotone decrease
    // and at least half order overall: ×16 finer gives ≥ ×4 smaller (observed ×9).
    let on_off = law(
        SemiActiveKind::OnOff,
        SwitchingUpdate::Continuous,
        300.0,
        3000.0,
    );
    let reference = rk4(&on_off, 1024);
    let errors: Vec<f64> = [4, 16, 64]
        .iter()
        .map(|&m| {
            relative(
                &rk4(&on_off, m).body_displacement_m,
                &reference.body_displacement_m,
            )
        })
        .collect();
    assert!(
        errors[1] < errors[0] && errors[2] < errors[1] && errors[2] <= errors[0] / 4.0,
        "on–off errors {errors:?}"
    );
    // DOPRI5 cannot step across the sliding surface: an error naming the time, no NaN
    // (module documentation; sliding-mode handling would change this).
    let result = simulate_semi_active(
        &VEHICLE,
        &on_off,
        &sampled,
        Integrator::Adaptive(AdaptiveOptions::default()),
        [0.0; 4],
    );
    match result {
        Err(SimulationError::Integration(
            OdeError::MaxStepsExceeded { time_s, .. } | OdeError::StepSizeTooSmall { time_s, .. },
        )) => assert!(time_s > 0.0 && time_s < sampled.duration_s(), "{time_s}"),
        other => panic!(
            "expected a step-size failure, got {:?}",
            other.map(|r| r.statistics)
        ),
    }
}

#[test]
fn clipped_law_tracks_the_ideal_skyhook_force_when_it_is_realisable() {
    let dt = 1e-3;
    let road = multisine_road(dt, 4001);
    let sampled = SampledRoad {
        time_step_s: dt,
        displacement_m: &road,
        interpolation: RoadInterpolation::Linear,
    };
    let c_max = 1e5;
    let c_sky = 2500.0;
    for update in UPDATES {
        let law = SemiActiveSkyhook {
            sky_damping_n_s_per_m: c_sky,
            ..law(SemiActiveKind::Clipped, update, 0.0, c_max)
        };
        // c up to 1e5 N·s/m gives real modes down to −c (1/M1 + 1/M2) ≈ −1e4 1/s: RK4
        // needs |λh| < 2.78, so 20 steps per sample (|λh| ≈ 0.5).
        for integrator in [
            Integrator::FixedStep {
                substeps_per_sample: 20,
            },
            Integrator::Adaptive(AdaptiveOptions::default()),
        ] {
            let r = simulate_semi_active(&VEHICLE, &law, &sampled, integrator, [0.0; 4]).unwrap();
            let (mut active, mut tracked) = (0, 0);
            for k in 0..r.time_s.len() {
                let (x3, x4) = (r.axle_velocity_m_per_s[k], r.body_velocity_m_per_s[k]);
                let ideal = -c_sky * x4;
                let force = r.damper_force_n[k];
                let t = r.time_s[k];
                if x4 * (x4 - x3) > 0.0 {
                    active += 1;
                    // Realisable when the required damping c_sky x4/(x4 − x3) ≤ c_max.
                    if c_sky * x4 / (x4 - x3) <= c_max {
                        tracked += 1;
                        // F_d = c (x3 − x4) with c = c_sky x4/(x4 − x3): the ideal force up
                        // to a few roundings.
                        assert!(
                            (force - ideal).abs() <= 1e-12 * ideal.abs(),
                            "t = {t}: {force} vs {ideal}"
                        );
                    } else {
                        // Saturated at c_max: the same direction, less force.
                        assert_eq!(r.damping_n_s_per_m[k], c_max);
                        assert!(
                            force * ideal >= 0.0 && force.abs() <= ideal.abs(),
                            "t = {t}"
                        );
                    }
                } else {
                    // Not realisable (the ideal force would push energy in): c = c_min = 0.
                    assert_eq!(force, 0.0, "t = {t}");
                }
            }
            // Not vacuous: about half the samples are active and over 1000 are tracked.
            // (The rest of the active ones are saturated: a huge c_max nearly locks the
            // suspension, x3 ≈ x4, whenever it is reached, and the lock then persists.)
            assert!(active > 2000, "{update:?}: {active} active samples");
            assert!(tracked > 1000, "{update:?}: {tracked} of {active} tracked");
        }
    }
}

#[test]
fn the_damper_only_dissipates() {
    let dt = 1e-3;
    let road = multisine_road(dt, 3001);
    for interpolation in [RoadInterpolation::Linear, RoadInterpolation::Hold] {
        let sampled = SampledRoad {
            time_step_s: dt,
            displacement_m: &road,
            interpolation,
        };
        for kind in KINDS {
            for update in UPDATES {
                for integrator in [RK4, Integrator::Adaptive(AdaptiveOptions::default())] {
                    if kind == SemiActiveKind::OnOff
                        && update == SwitchingUpdate::Continuous
                        && integrator != RK4
                    {
                        continue; // sliding regime: see continuous_switching_converges
                    }
                    let law = law(kind, update, 300.0, 3000.0);
                    let r = simulate_semi_active(&VEHICLE, &law, &sampled, integrator, [0.0; 4])
                        .unwrap();
                    for k in 0..r.time_s.len() {
                        let (x1, x2) = (r.axle_displacement_m[k], r.body_displacement_m[k]);
                        let (x3, x4) = (r.axle_velocity_m_per_s[k], r.body_velocity_m_per_s[k]);
                        let f = r.damper_force_n[k];
                        // Power delivered to the masses: F_d on the body (velocity x4),
                        // −F_d on the axle (velocity x3).
                        let power = f * x4 - f * x3;
                        assert!(power <= 0.0, "t = {}: damper power {power} W", r.time_s[k]);
                        let c = r.damping_n_s_per_m[k];
                        assert!((300.0..=3000.0).contains(&c));
                        // The reported columns are consistent: F_d = c (x3 − x4),
                        // u = ks (x1 − x2) + F_d, x2'' = u/M2 (a few roundings).
                        assert!((f - c * (x3 - x4)).abs() <= 1e-12 * f.abs().max(1e-300));
                        let u = law.spring_stiffness_n_per_m * (x1 - x2) + f;
                        assert!((r.total_force_n[k] - u).abs() <= 1e-12 * u.abs().max(1e-9));
                        let a = r.body_acceleration_m_per_s2[k];
                        assert!((a - u / VEHICLE.body_mass).abs() <= 1e-12 * a.abs().max(1e-9));
                        assert_eq!(r.road_displacement_m[k], road[k]);
                    }
                }
            }
        }
    }
}

#[test]
fn the_laws_follow_their_definitions() {
    let on_off = law(
        SemiActiveKind::OnOff,
        SwitchingUpdate::EverySample,
        100.0,
        1000.0,
    );
    let clipped = SemiActiveSkyhook {
        kind: SemiActiveKind::Clipped,
        ..on_off
    };
    // (x3, x4): on–off picks c_max when x4 (x4 − x3) ≥ 0.
    assert_eq!(on_off.damping_n_s_per_m(0.0, 1.0), 1000.0);
    assert_eq!(on_off.damping_n_s_per_m(2.0, 1.0), 100.0);
    assert_eq!(on_off.damping_n_s_per_m(-1.0, -2.0), 1000.0);
    assert_eq!(on_off.damping_n_s_per_m(1.0, 1.0), 1000.0);
    assert_eq!(on_off.damping_n_s_per_m(1.0, 0.0), 1000.0);
    // Clipped: c_sky x4/(x4 − x3) = 2500 · 0.1/0.5 = 500 within the limits.
    assert!((clipped.damping_n_s_per_m(-0.4, 0.1) - 500.0).abs() <= 1e-12);
    assert!((clipped.damper_force_n(-0.4, 0.1) - (-2500.0 * 0.1)).abs() <= 1e-12);
    // Above c_max, below c_min (sign), and the undefined ratio at x4 = x3.
    assert_eq!(clipped.damping_n_s_per_m(0.9, 1.0), 1000.0);
    assert_eq!(clipped.damping_n_s_per_m(2.0, 1.0), 100.0);
    assert_eq!(clipped.damping_n_s_per_m(0.3, 0.3), 1000.0);
    assert_eq!(clipped.damper_force_n(0.3, 0.3), 0.0);
    // Non-finite inputs and an unvalidated law do not panic; NaN gives c_min.
    assert_eq!(clipped.damping_n_s_per_m(f64::NAN, 1.0), 100.0);
    let inverted = SemiActiveSkyhook {
        min_damping_n_s_per_m: 2000.0,
        ..clipped
    };
    let _ = inverted.damping_n_s_per_m(0.0, 1.0);
    // The vehicle-spring constructor.
    let from_vehicle = SemiActiveSkyhook::with_vehicle_spring(
        &VEHICLE,
        SemiActiveKind::OnOff,
        2500.0,
        100.0,
        1000.0,
    );
    assert_eq!(from_vehicle, on_off);
}

#[test]
fn sampled_road_interpolates() {
    let samples = [0.0, 1.0, -1.0];
    let linear = SampledRoad {
        time_step_s: 0.5,
        displacement_m: &samples,
        interpolation: RoadInterpolation::Linear,
    };
    let hold = SampledRoad {
        interpolation: RoadInterpolation::Hold,
        ..linear
    };
    assert_eq!(linear.duration_s(), 1.0);
    assert_eq!(linear.displacement_at_m(0.25), Some(0.5));
    assert_eq!(linear.displacement_at_m(0.75), Some(0.0));
    assert_eq!(linear.displacement_at_m(1.0), Some(-1.0));
    assert_eq!(hold.displacement_at_m(0.25), Some(0.0));
    assert_eq!(hold.displacement_at_m(0.5), Some(1.0));
    assert_eq!(hold.displacement_at_m(0.99), Some(1.0));
    for t in [-0.1, 1.01, f64::NAN] {
        assert_eq!(linear.displacement_at_m(t), None);
    }
    let empty = SampledRoad {
        displacement_m: &[],
        ..linear
    };
    assert_eq!(empty.displacement_at_m(0.0), None);
}

fn parameter_key(result: Result<SemiActiveResponse, SimulationError>) -> String {
    match result {
        Err(SimulationError::Parameter(e)) => {
            assert!(!e.unit.is_empty() || e.key.starts_with("integrator"), "{e}");
            e.key
        }
        other => panic!("expected a parameter error, got {other:?}"),
    }
}

#[test]
fn bad_parameters_are_parameter_errors() {
    let road = [0.0, 0.01, 0.0];
    let sampled = SampledRoad {
        time_step_s: 1e-3,
        displacement_m: &road,
        interpolation: RoadInterpolation::Linear,
    };
    let good = law(
        SemiActiveKind::Clipped,
        SwitchingUpdate::EverySample,
        300.0,
        3000.0,
    );
    let run = |vehicle: &QuarterCar, law: &SemiActiveSkyhook| {
        simulate_semi_active(vehicle, law, &sampled, RK4, [0.0; 4])
    };
    assert!(run(&VEHICLE, &good).is_ok());
    let cases = [
        (
            SemiActiveSkyhook {
                spring_stiffness_n_per_m: -1.0,
                ..good
            },
            "semi_active.spring_stiffness",
        ),
        (
            SemiActiveSkyhook {
                sky_damping_n_s_per_m: f64::NAN,
                ..good
            },
            "semi_active.sky_damping",
        ),
        (
            SemiActiveSkyhook {
                min_damping_n_s_per_m: -10.0,
                ..good
            },
            "semi_active.min_damping",
        ),
        (
            SemiActiveSkyhook {
                max_damping_n_s_per_m: 200.0,
                ..good
            },
            "semi_active.max_damping",
        ),
        (
            SemiActiveSkyhook {
                max_damping_n_s_per_m: f64::INFINITY,
                ..good
            },
            "semi_active.max_damping",
        ),
    ];
    for (bad, key) in cases {
        assert_eq!(bad.validate("semi_active").unwrap_err().key, key);
        assert_eq!(parameter_key(run(&VEHICLE, &bad)), key);
    }
    // The message names the key, the value and the unit.
    let message = cases[3].0.validate("semi_active").unwrap_err().to_string();
    assert!(
        message.contains("semi_active.max_damping = 200 N·s/m"),
        "{message}"
    );
    let vehicle = QuarterCar {
        axle_mass: 0.0,
        ..VEHICLE
    };
    assert_eq!(parameter_key(run(&vehicle, &good)), "vehicle.axle_mass");
    for dt in [0.0, -1e-3, f64::NAN] {
        let r = simulate_semi_active(
            &VEHICLE,
            &good,
            &SampledRoad {
                time_step_s: dt,
                ..sampled
            },
            RK4,
            [0.0; 4],
        );
        assert_eq!(parameter_key(r), "road.time_step");
    }
    let r = simulate_semi_active(
        &VEHICLE,
        &good,
        &SampledRoad {
            time_step_s: 1e308,
            ..sampled
        },
        RK4,
        [0.0; 4],
    );
    assert_eq!(parameter_key(r), "road.time_step");
    let r = simulate_semi_active(
        &VEHICLE,
        &good,
        &sampled,
        Integrator::FixedStep {
            substeps_per_sample: 0,
        },
        [0.0; 4],
    );
    assert_eq!(parameter_key(r), "integrator.substeps_per_sample");
    // Other bad input.
    let r = simulate_semi_active(
        &VEHICLE,
        &good,
        &SampledRoad {
            displacement_m: &[],
            ..sampled
        },
        RK4,
        [0.0; 4],
    );
    assert_eq!(r.unwrap_err(), SimulationError::EmptyRoad);
    let r = simulate_semi_active(
        &VEHICLE,
        &good,
        &sampled,
        RK4,
        [0.0, f64::INFINITY, 0.0, 0.0],
    );
    assert!(matches!(
        r,
        Err(SimulationError::NonFiniteInitialState { index: 1, .. })
    ));
    let bad_options = Integrator::Adaptive(AdaptiveOptions {
        relative_tolerance: -1.0,
        ..AdaptiveOptions::default()
    });
    let r = simulate_semi_active(&VEHICLE, &good, &sampled, bad_options, [0.0; 4]);
    assert!(matches!(
        r,
        Err(SimulationError::Integration(OdeError::InvalidOption {
            name: "relative_tolerance",
            ..
        }))
    ));
}

#[test]
fn a_single_sample_road_reports_the_initial_state() {
    let good = law(
        SemiActiveKind::OnOff,
        SwitchingUpdate::EverySample,
        300.0,
        3000.0,
    );
    let road = [0.02];
    let sampled = SampledRoad {
        time_step_s: 1e-3,
        displacement_m: &road,
        interpolation: RoadInterpolation::Hold,
    };
    let r = simulate_semi_active(&VEHICLE, &good, &sampled, RK4, [0.01, 0.0, 0.0, 0.1]).unwrap();
    assert_eq!(r.time_s, vec![0.0]);
    assert_eq!(r.axle_displacement_m, vec![0.01]);
    assert_eq!(r.statistics.function_evaluations, 0);
}

#[test]
fn a_nan_road_sample_is_an_error() {
    let good = law(
        SemiActiveKind::OnOff,
        SwitchingUpdate::EverySample,
        300.0,
        3000.0,
    );
    let mut road = multisine_road(1e-3, 100);
    road[42] = f64::NAN;
    let sampled = SampledRoad {
        time_step_s: 1e-3,
        displacement_m: &road,
        interpolation: RoadInterpolation::Linear,
    };
    for integrator in [RK4, tight_adaptive()] {
        let r = simulate_semi_active(&VEHICLE, &good, &sampled, integrator, [0.0; 4]);
        match r {
            Err(SimulationError::NonFiniteRoadSample {
                index,
                time_s,
                value_m,
            }) => {
                assert_eq!(index, 42);
                assert!((time_s - 0.042).abs() < 1e-15);
                assert!(value_m.is_nan());
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn a_diverging_simulation_is_an_error_naming_the_time() {
    // An absurdly stiff, light wheel: ω = sqrt(1e12/1e−3) ≈ 3e7 rad/s, so one RK4 step
    // per 1 ms sample (ωh ≈ 3e4) amplifies by ~(ωh)⁴/24 ≈ 4e16 per step and overflows
    // within a few dozen samples.
    let vehicle = QuarterCar {
        axle_mass: 1e-3,
        tyre_stiffness: 1e12,
        ..VEHICLE
    };
    let good = law(
        SemiActiveKind::Clipped,
        SwitchingUpdate::EverySample,
        300.0,
        3000.0,
    );
    let road = multisine_road(1e-3, 1000);
    let sampled = SampledRoad {
        time_step_s: 1e-3,
        displacement_m: &road,
        interpolation: RoadInterpolation::Linear,
    };
    let r = simulate_semi_active(
        &vehicle,
        &good,
        &sampled,
        Integrator::FixedStep {
            substeps_per_sample: 1,
        },
        [0.0; 4],
    );
    match r {
        Err(SimulationError::Integration(OdeError::NonFiniteState { time_s, .. }))
        | Err(SimulationError::Integration(OdeError::NonFiniteDerivative { time_s, .. }))
        | Err(SimulationError::NonFiniteResponse { time_s, .. }) => {
            assert!((0.0..1.0).contains(&time_s), "{time_s}");
        }
        other => panic!("{other:?}"),
    }
    // The adaptive integrator stays stable but needs ~1e4 steps per sample: with at most
    // 50 per sample it stops with an error at the first sample.
    let r = simulate_semi_active(
        &vehicle,
        &good,
        &sampled,
        Integrator::Adaptive(AdaptiveOptions {
            max_steps: 50,
            ..AdaptiveOptions::default()
        }),
        [0.0, 0.0, 0.1, 0.0],
    );
    match r {
        Err(SimulationError::Integration(OdeError::MaxStepsExceeded {
            time_s, target_s, ..
        })) => {
            assert!(time_s < target_s && target_s <= 1e-3, "{time_s} {target_s}");
        }
        other => panic!("{other:?}"),
    }
}
