//! Periodic steady state: the period-by-period detection and the unbiased peak-to-peak
//! values, checked on linear loops against their exact transfer functions.

use crate::support::passive_state_matrix;
use suspension::analysis::frequency::transfer_at;
use suspension::analysis::periodic::{
    run_to_periodic, PeriodicOptions, PeriodicSignal, SETTLING_WINDOW,
};
use suspension::analysis::{linear_closed_loop, AnalysisError, Controller, Output};
use suspension::lqr::design;
use suspension::ode::{AdaptiveOptions, DormandPrince, FixedStepRk4, OdeSystem};
use suspension::params::Study;
use suspension::quarter_car::QuarterCar;

/// The passive quarter car in physical coordinates [x1, x2, x3, x4] on x0 = X0 sin 2πft,
/// written independently of the library's closed loops.
struct PassiveOnSine {
    car: QuarterCar,
    cs: f64,
    amplitude: f64,
    omega: f64,
}

impl OdeSystem for PassiveOnSine {
    fn dimension(&self) -> usize {
        4
    }
    fn derivative(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let x0 = self.amplitude * (self.omega * t).sin();
        let u = self.car.spring_stiffness * (x[0] - x[1]) + self.cs * (x[2] - x[3]);
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = (self.car.tyre_stiffness * (x0 - x[0]) - u) / self.car.axle_mass;
        dx[3] = u / self.car.body_mass;
    }
}

/// The tolerance the bounds below are derived for.
const TIGHT: PeriodicOptions = PeriodicOptions {
    tolerance_db: 1e-5,
    ..PeriodicOptions::DEFAULT
};

const AXLE: PeriodicSignal = PeriodicSignal {
    position_index: 0,
    velocity_index: 2,
};
const BODY: PeriodicSignal = PeriodicSignal {
    position_index: 1,
    velocity_index: 3,
};

#[test]
fn steady_peak_to_peak_equals_the_transfer_function() {
    // The convergence test stops within 1e−5 dB of the steady state; the Hermite extrema
    // at 64 samples per period are within ~1e−6 relative (1e−5 dB); DoPri at rtol 1e−10
    // adds ~1e−9. So the dB values agree with the exact |H| to 5e−5 dB.
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let passive = linear_closed_loop(Controller::Passive, &study, &report).unwrap();
    for f in [1.0, 2.0, 3.3, 8.188, 15.0] {
        let mut system = PassiveOnSine {
            car: study.vehicle,
            cs: study.baselines.passive_damping,
            amplitude: 0.0041,
            omega: 2.0 * std::f64::consts::PI * f,
        };
        let options = AdaptiveOptions {
            relative_tolerance: 1e-10,
            absolute_tolerance: 1e-14,
            ..AdaptiveOptions::default()
        };
        let mut stepper = DormandPrince::new(4, options).unwrap();
        let r = run_to_periodic(
            &mut system,
            &mut stepper,
            &[0.0; 4],
            f,
            &[AXLE, BODY],
            &TIGHT,
            |_, _, _| {},
        )
        .unwrap();
        for (i, o) in [Output::AxleDisplacement, Output::BodyDisplacement]
            .iter()
            .enumerate()
        {
            let exact = 20.0 * transfer_at(&passive, f, *o).unwrap().norm().log10();
            let got = 20.0 * (r.peak_to_peak[i] / (2.0 * 0.0041)).log10();
            assert!(
                (got - exact).abs() < 5e-5,
                "{f} Hz {o:?}: {got} vs {exact} dB"
            );
        }
        assert!(r.periods >= 4 && r.last_change_db < 1e-5);
    }
}

#[test]
fn fixed_step_rk4_gives_the_same_steady_state() {
    // RK4 at 256 steps per period of 3.3 Hz (h ≈ 1.2 ms, h|λ| ≤ 0.1) is accurate to ~1e−7.
    let study = Study::THESIS_RIG;
    let f = 3.3;
    let mut system = PassiveOnSine {
        car: study.vehicle,
        cs: study.baselines.passive_damping,
        amplitude: 0.0041,
        omega: 2.0 * std::f64::consts::PI * f,
    };
    let mut stepper = FixedStepRk4::new(4, 1.0 / (f * 256.0)).unwrap();
    let rk4 = run_to_periodic(
        &mut system,
        &mut stepper,
        &[0.0; 4],
        f,
        &[BODY],
        &TIGHT,
        |_, _, _| {},
    )
    .unwrap();
    let mut stepper = DormandPrince::new(
        4,
        AdaptiveOptions {
            relative_tolerance: 1e-10,
            absolute_tolerance: 1e-14,
            ..AdaptiveOptions::default()
        },
    )
    .unwrap();
    let dopri = run_to_periodic(
        &mut system,
        &mut stepper,
        &[0.0; 4],
        f,
        &[BODY],
        &TIGHT,
        |_, _, _| {},
    )
    .unwrap();
    assert!((rk4.peak_to_peak[0] / dopri.peak_to_peak[0] - 1.0).abs() < 1e-6);
}

/// The undamped passive car (cs = 0) on the 4.1 mm road at 5 Hz, with RK4 at 1 ms.
fn undamped_at_5_hz() -> (PassiveOnSine, FixedStepRk4) {
    let system = PassiveOnSine {
        car: Study::THESIS_RIG.vehicle,
        cs: 0.0,
        amplitude: 0.0041,
        omega: 2.0 * std::f64::consts::PI * 5.0,
    };
    (system, FixedStepRk4::new(4, 1e-3).unwrap())
}

#[test]
fn a_response_that_never_settles_is_an_error() {
    // Undamped passive car (cs = 0) started at rest: the free oscillation never decays.
    let (mut system, mut stepper) = undamped_at_5_hz();
    let options = PeriodicOptions {
        max_periods: 50,
        ..TIGHT
    };
    let r = run_to_periodic(
        &mut system,
        &mut stepper,
        &[0.0; 4],
        5.0,
        &[BODY],
        &options,
        |_, _, _| {},
    );
    assert!(
        matches!(r, Err(AnalysisError::NotPeriodic { periods: 50, .. })),
        "{r:?}"
    );
    let bad = PeriodicOptions {
        samples_per_period: 2,
        ..TIGHT
    };
    assert!(run_to_periodic(
        &mut system,
        &mut stepper,
        &[0.0; 4],
        5.0,
        &[BODY],
        &bad,
        |_, _, _| {}
    )
    .is_err());
    assert!(run_to_periodic(
        &mut system,
        &mut stepper,
        &[0.0; 4],
        -1.0,
        &[BODY],
        &TIGHT,
        |_, _, _| {}
    )
    .is_err());
}

#[test]
fn an_undamped_loop_stops_early_instead_of_running_to_the_limit() {
    // Without the damper the car's two modes ring for ever: the forced response beats and
    // the cycle-to-cycle changes never shrink. The settling check stops after two windows
    // (2 × 250 periods, plus the first period that has no change) rather than 5000: the
    // window maxima are equal but for where the beat falls in each window, so either
    // "not shrinking" or a projection far beyond the limit.
    let (mut system, mut stepper) = undamped_at_5_hz();
    let r = run_to_periodic(
        &mut system,
        &mut stepper,
        &[0.0; 4],
        5.0,
        &[BODY],
        &PeriodicOptions::DEFAULT,
        |_, _, _| {},
    );
    match r {
        Err(AnalysisError::NotSettling {
            periods,
            projected_periods,
            recent_relative_change,
            earlier_relative_change,
            ..
        }) => {
            assert_eq!(periods, 2 * SETTLING_WINDOW + 1);
            assert!(
                (recent_relative_change / earlier_relative_change - 1.0).abs() < 0.05,
                "{recent_relative_change} {earlier_relative_change}"
            );
            if let Some(p) = projected_periods {
                assert!(p > 100.0 * 5000.0, "{p}");
            }
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_slow_transient_is_projected_from_its_decay_rate() {
    // A weak damper (3 N·s/m) leaves the body mode decaying at σ ≈ −0.008 /s (the
    // eigenvalues of the hand-built state matrix, by nalgebra's Schur form, not the
    // library's routine). The run starts on the exact steady state at 5 Hz (the phasor
    // solve (jωI − A) X = b X0) with the body moved 0.1 mm, 5 % of its steady peak to
    // peak, so the peak-to-peak changes are linear in the transient and shrink by
    // e^{σ·250·T} per window. The check reads σ from two windows (within 5 %: the window
    // maxima fall up to one beat, 1.3 periods, from the window ends), and, with 1000
    // periods allowed, projects about 6900 in all, beyond the margin of 3 × 1000.
    let study = Study::THESIS_RIG;
    let cs = 3.0;
    let f = 5.0;
    let omega = 2.0 * std::f64::consts::PI * f;
    let amplitude = 0.0041;
    let a = passive_state_matrix(&study.vehicle, cs);
    let slowest = a
        .clone()
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(slowest < 0.0 && slowest > -0.05, "{slowest}");
    // x(t) = Im(X e^{jωt}) with (jωI − A) X = b X0, b = [0, 0, kt/M1, 0].
    let j_omega = suspension::Complex::new(0.0, omega);
    let lhs = suspension::DMatrix::from_fn(4, 4, |r, c| {
        let diagonal = if r == c {
            j_omega
        } else {
            suspension::Complex::new(0.0, 0.0)
        };
        diagonal - suspension::Complex::new(a[(r, c)], 0.0)
    });
    let mut rhs = suspension::DVector::from_element(4, suspension::Complex::new(0.0, 0.0));
    rhs[2] = suspension::Complex::new(
        study.vehicle.tyre_stiffness / study.vehicle.axle_mass * amplitude,
        0.0,
    );
    let phasor = lhs.lu().solve(&rhs).unwrap();
    let mut x0: Vec<f64> = phasor.iter().map(|z| z.im).collect();
    x0[1] += 1e-4;
    let mut system = PassiveOnSine {
        car: study.vehicle,
        cs,
        amplitude,
        omega,
    };
    let mut stepper = FixedStepRk4::new(4, 1e-3).unwrap();
    let options = PeriodicOptions {
        max_periods: 1000,
        ..TIGHT
    };
    let r = run_to_periodic(
        &mut system,
        &mut stepper,
        &x0,
        f,
        &[BODY],
        &options,
        |_, _, _| {},
    );
    match r {
        Err(AnalysisError::NotSettling {
            periods,
            window,
            projected_periods: Some(projected),
            recent_relative_change,
            earlier_relative_change,
            ..
        }) => {
            assert_eq!(periods, 2 * window + 1);
            let sigma = (recent_relative_change / earlier_relative_change).ln() * f / window as f64;
            assert!(
                (sigma / slowest - 1.0).abs() < 0.05,
                "σ from the windows {sigma} /s, eigenvalue {slowest} /s"
            );
            println!("σ {sigma} /s against {slowest} /s; projected {projected} periods");
            assert!(projected > 3000.0, "{projected}");
        }
        other => panic!("{other:?}"),
    }
}

// ---- Newton shooting (analysis::periodic::shoot_to_periodic) ----

use suspension::analysis::periodic::{
    shoot_to_periodic, Shooting, ShootingIntegrator, ShootingOptions,
};
use suspension::ode::OdeJacobian;

impl OdeJacobian for PassiveOnSine {
    fn jacobian(&mut self, _t_s: f64, _x: &[f64], j: &mut [f64]) {
        let (k, c, kt) = (self.car.spring_stiffness, self.cs, self.car.tyre_stiffness);
        let (m1, m2) = (self.car.axle_mass, self.car.body_mass);
        j.iter_mut().for_each(|v| *v = 0.0);
        j[2] = 1.0; // dx1/dt = x3
        j[4 + 3] = 1.0; // dx2/dt = x4
        j[8] = (-kt - k) / m1;
        j[8 + 1] = k / m1;
        j[8 + 2] = -c / m1;
        j[8 + 3] = c / m1;
        j[12] = k / m2;
        j[12 + 1] = -k / m2;
        j[12 + 2] = c / m2;
        j[12 + 3] = -c / m2;
    }
}

/// A hardening spring between axle and body (k (d + d³/d_ref²)), so the period map is
/// nonlinear and Newton needs several iterations.
struct HardeningOnSine {
    linear: PassiveOnSine,
    /// The deflection at which the cubic term equals the linear one (m).
    d_ref: f64,
}

impl OdeSystem for HardeningOnSine {
    fn dimension(&self) -> usize {
        4
    }
    fn derivative(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let car = &self.linear.car;
        let x0 = self.linear.amplitude * (self.linear.omega * t).sin();
        let d = x[0] - x[1];
        let u = car.spring_stiffness * (d + d * d * d / (self.d_ref * self.d_ref))
            + self.linear.cs * (x[2] - x[3]);
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = (car.tyre_stiffness * (x0 - x[0]) - u) / car.axle_mass;
        dx[3] = u / car.body_mass;
    }
}

impl OdeJacobian for HardeningOnSine {
    fn jacobian(&mut self, t_s: f64, x: &[f64], j: &mut [f64]) {
        self.linear.jacobian(t_s, x, j);
        let car = &self.linear.car;
        let d = x[0] - x[1];
        // ∂u/∂d = k (1 + 3 d²/d_ref²).
        let du = car.spring_stiffness * (1.0 + 3.0 * d * d / (self.d_ref * self.d_ref));
        j[8] = (-car.tyre_stiffness - du) / car.axle_mass;
        j[8 + 1] = du / car.axle_mass;
        j[12] = du / car.body_mass;
        j[12 + 1] = -du / car.body_mass;
    }
}

fn passive_on(f: f64) -> PassiveOnSine {
    let study = Study::THESIS_RIG;
    PassiveOnSine {
        car: study.vehicle,
        cs: study.baselines.passive_damping,
        amplitude: 0.0041,
        omega: 2.0 * std::f64::consts::PI * f,
    }
}

#[test]
fn shooting_a_linear_loop_gives_its_transfer_function_and_floquet_multipliers() {
    // Linear: the period map is affine, so one Newton step lands on the orbit (the
    // frozen Jacobian is exact) and the second period confirms it. The peak-to-peak
    // values equal |H| (RK4 at 256 steps a period: ~1e−7 relative; Hermite extrema
    // ~1e−6), and the Floquet multipliers equal e^{λT} of the passive car's eigenvalues
    // (R(hλ)^N differs from e^{λT} by N·O((hλ)⁵) ≈ 1e−8 relative at h|λ| ≤ 0.1).
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let passive = linear_closed_loop(Controller::Passive, &study, &report).unwrap();
    let a = passive_state_matrix(&study.vehicle, study.baselines.passive_damping);
    let lambdas = suspension::linalg::eigenvalues(&a).unwrap();
    for f in [1.0, 3.3, 8.188, 15.0] {
        let mut system = passive_on(f);
        let options = PeriodicOptions {
            samples_per_period: 256,
            ..PeriodicOptions::DEFAULT
        };
        let h = 1.0 / (f * 256.0);
        let r = shoot_to_periodic(
            &mut system,
            &ShootingIntegrator::Rk4 { step_s: h },
            &[0.0; 4],
            f,
            &[AXLE, BODY],
            &options,
            &ShootingOptions::DEFAULT,
            |_, _, _| {},
        )
        .unwrap();
        let Shooting::Converged(r) = r else {
            panic!("{f} Hz: {r:?}");
        };
        let s = r.shooting.as_ref().unwrap();
        assert_eq!(s.iterations, 2, "{f} Hz: {s:?}");
        for (i, o) in [Output::AxleDisplacement, Output::BodyDisplacement]
            .iter()
            .enumerate()
        {
            let exact = 20.0 * transfer_at(&passive, f, *o).unwrap().norm().log10();
            let got = 20.0 * (r.peak_to_peak[i] / (2.0 * 0.0041)).log10();
            assert!(
                (got - exact).abs() < 2e-5,
                "{f} Hz {o:?}: {got} vs {exact} dB"
            );
        }
        let t = 1.0 / f;
        let mut expected: Vec<f64> = lambdas.iter().map(|l| (l.re * t).exp()).collect();
        let mut got: Vec<f64> = s.floquet_multipliers.iter().map(|m| m.norm()).collect();
        expected.sort_by(f64::total_cmp);
        got.sort_by(f64::total_cmp);
        for (g, e) in got.iter().zip(&expected) {
            assert!(
                (g - e).abs() <= 1e-6 * e.max(1e-3),
                "{f} Hz: |μ| {got:?} vs {expected:?}"
            );
        }
        assert!((s.largest_floquet_modulus - expected[3]).abs() <= 1e-6 * expected[3]);
    }
}

/// The state after one period from `x` by plain RK4 at the sample times of the runs.
fn period_map(system: &mut HardeningOnSine, x: &[f64], f: f64, samples: usize) -> Vec<f64> {
    let mut stepper = FixedStepRk4::new(4, 1.0 / (f * samples as f64)).unwrap();
    use suspension::ode::Stepper;
    stepper.reset(0.0, x).unwrap();
    for j in 1..=samples {
        let t = if j == samples {
            1.0 / f
        } else {
            j as f64 / (f * samples as f64)
        };
        stepper.integrate_to(system, t).unwrap();
    }
    stepper.state().to_vec()
}

#[test]
fn shooting_a_nonlinear_loop_finds_the_orbit_integration_settles_on() {
    // A hardening spring at half the deflection of the resonance: the response is
    // clearly nonlinear. Shooting and integration until periodic (at 1e−8 dB) use the
    // same RK4 map, so their orbits agree to the closure (1e−8) and the settling
    // tolerance: 1e−5 dB allows ten times the sum. The orbit closes: one more period by
    // an independent RK4 loop returns to its start (1e−8 relative). The Floquet
    // multipliers match those of the monodromy matrix by central differences of that
    // map (ε = 1e−7 of each state's scale: error ~ε² M'' + u/ε ≈ 1e−8 relative); the
    // frozen Jacobian errs by O(h) (h = T/256) in M, allowed as 2e−3 of the modulus.
    for f in [2.0, 8.0, 12.0] {
        let make = || HardeningOnSine {
            linear: passive_on(f),
            d_ref: 0.002,
        };
        let samples = 256;
        let h = 1.0 / (f * samples as f64);
        let options = PeriodicOptions {
            samples_per_period: samples,
            ..PeriodicOptions::DEFAULT
        };
        let shot = shoot_to_periodic(
            &mut make(),
            &ShootingIntegrator::Rk4 { step_s: h },
            &[0.0; 4],
            f,
            &[AXLE, BODY],
            &options,
            &ShootingOptions::DEFAULT,
            |_, _, _| {},
        )
        .unwrap();
        let Shooting::Converged(shot) = shot else {
            panic!("{f} Hz: {shot:?}");
        };
        let s = shot.shooting.clone().unwrap();
        assert!(s.iterations >= 3 && s.iterations <= 8, "{f} Hz: {s:?}");
        let tight = PeriodicOptions {
            tolerance_db: 1e-8,
            samples_per_period: samples,
            shooting: false,
            ..PeriodicOptions::DEFAULT
        };
        let mut stepper = FixedStepRk4::new(4, h).unwrap();
        let settled = run_to_periodic(
            &mut make(),
            &mut stepper,
            &[0.0; 4],
            f,
            &[AXLE, BODY],
            &tight,
            |_, _, _| {},
        )
        .unwrap();
        assert!(settled.periods > s.iterations, "{f} Hz");
        for i in 0..2 {
            let db = 20.0 * (shot.peak_to_peak[i] / settled.peak_to_peak[i]).log10();
            assert!(db.abs() < 1e-5, "{f} Hz signal {i}: {db} dB");
        }
        // The orbit closes under an independent loop.
        let start = &shot.final_state;
        let back = period_map(&mut make(), start, f, samples);
        let scale = start.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for (b, x) in back.iter().zip(start) {
            assert!(
                (b - x).abs() <= 1e-7 * scale,
                "{f} Hz: {back:?} vs {start:?}"
            );
        }
        // The monodromy matrix by central differences.
        let mut m = suspension::nalgebra::DMatrix::<f64>::zeros(4, 4);
        for j in 0..4 {
            let eps = 1e-7 * start[j].abs().max(1e-3 * scale);
            let mut plus = start.clone();
            let mut minus = start.clone();
            plus[j] += eps;
            minus[j] -= eps;
            let (p, q) = (
                period_map(&mut make(), &plus, f, samples),
                period_map(&mut make(), &minus, f, samples),
            );
            for i in 0..4 {
                m[(i, j)] = (p[i] - q[i]) / (2.0 * eps);
            }
        }
        let fd = suspension::linalg::eigenvalues(&m).unwrap();
        let largest = fd.iter().map(|z| z.norm()).fold(0.0, f64::max);
        assert!(largest < 1.0);
        assert!(
            (s.largest_floquet_modulus - largest).abs() <= 2e-3 * largest,
            "{f} Hz: {} vs {largest} by differences",
            s.largest_floquet_modulus
        );
    }
}
