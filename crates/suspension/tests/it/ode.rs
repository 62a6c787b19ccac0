//! Tests of `suspension::ode`: the fixed-step RK4 and the adaptive Dormand–Prince 5(4)
//! integrators, checked against closed-form solutions (damped oscillator, polynomials,
//! the scalar test equation), against each other, and on every error path.

use crate::support::{max_abs_difference, scaled_error, PiecewiseInput};
use suspension::ode::{
    integrate_adaptive, integrate_adaptive_at, integrate_fixed_step, integrate_fixed_step_at,
    rk4_step, AdaptiveOptions, DormandPrince, FixedStepRk4, IntegrationStatistics, OdeError,
    OdeSystem, Rk4Workspace, Stepper,
};

/// x'' + 2ζω x' + ω² x = 0 as x = [position, velocity]; counts evaluations and records
/// the latest time at which f was evaluated.
struct DampedOscillator {
    omega: f64,
    zeta: f64,
    evaluations: usize,
    latest_time: f64,
}

impl DampedOscillator {
    fn new(omega: f64, zeta: f64) -> Self {
        Self {
            omega,
            zeta,
            evaluations: 0,
            latest_time: f64::NEG_INFINITY,
        }
    }

    /// Closed form of the underdamped free response from [x0, v0] at time t, with
    /// σ = ζω and ω_d = ω √(1 − ζ²):
    /// x(t) = e^{−σt} (x0 cos ω_d t + (v0 + σ x0)/ω_d sin ω_d t),
    /// v(t) = e^{−σt} (v0 cos ω_d t − (σ v0 + ω² x0)/ω_d sin ω_d t).
    fn exact(&self, x0: [f64; 2], t: f64) -> [f64; 2] {
        let sigma = self.zeta * self.omega;
        let wd = self.omega * (1.0 - self.zeta * self.zeta).sqrt();
        let (s, c) = (wd * t).sin_cos();
        let decay = (-sigma * t).exp();
        [
            decay * (x0[0] * c + (x0[1] + sigma * x0[0]) / wd * s),
            decay * (x0[1] * c - (sigma * x0[1] + self.omega * self.omega * x0[0]) / wd * s),
        ]
    }
}

impl OdeSystem for DampedOscillator {
    fn dimension(&self) -> usize {
        2
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.evaluations += 1;
        self.latest_time = self.latest_time.max(t);
        dxdt[0] = x[1];
        dxdt[1] = -2.0 * self.zeta * self.omega * x[1] - self.omega * self.omega * x[0];
    }
}

/// A 1 Hz oscillator with 10 % damping, started from [1 m, 0 m/s].
fn oscillator() -> DampedOscillator {
    DampedOscillator::new(2.0 * std::f64::consts::PI, 0.1)
}
const X0: [f64; 2] = [1.0, 0.0];

#[test]
fn rk4_error_shrinks_sixteen_fold_per_halving() {
    let t_end = 2.0;
    let steps = [0.02, 0.01, 0.005];
    let exact = oscillator().exact(X0, t_end);
    let finals: Vec<Vec<f64>> = steps
        .iter()
        .map(|&h| {
            integrate_fixed_step(&mut oscillator(), 0.0, &X0, t_end, h)
                .unwrap()
                .state
        })
        .collect();
    let errors: Vec<f64> = finals
        .iter()
        .map(|x| max_abs_difference(x, &exact))
        .collect();
    // ωh ≤ 0.126: the error is C h⁴ (1 + a ωh + …) with |a| of order 1, so the observed
    // order log2(e(h)/e(h/2)) is 4 + a ωh/(2 ln 2) + … , within 0.1 of 4 (observed 4.04
    // and 4.02); the bound 0.2 has a margin of 2. The errors (≥ 1e−7) are far above
    // rounding (1e−16 per step × 400 steps).
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(
            (order - 4.0).abs() <= 0.2,
            "observed order {order} from errors {errors:?}"
        );
    }
    // Route without the exact solution: the order from three step sizes,
    // p = log2(|x_h − x_{h/2}| / |x_{h/2} − x_{h/4}|).
    let order = (max_abs_difference(&finals[0], &finals[1])
        / max_abs_difference(&finals[1], &finals[2]))
    .log2();
    assert!(
        (order - 4.0).abs() <= 0.2,
        "three-step order estimate {order}"
    );
}

/// x' = λ x, dimension 1.
struct Linear(f64);
impl OdeSystem for Linear {
    fn dimension(&self) -> usize {
        1
    }
    fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        dxdt[0] = self.0 * x[0];
    }
}

/// x' = t³, dimension 1.
struct Cubic;
impl OdeSystem for Cubic {
    fn dimension(&self) -> usize {
        1
    }
    fn derivative(&mut self, t: f64, _x: &[f64], dxdt: &mut [f64]) {
        dxdt[0] = t * t * t;
    }
}

#[test]
fn rk4_step_is_the_classical_formula() {
    // On x' = λx one step multiplies x by the degree-4 Taylor polynomial of e^z, z = λh
    // (the stability function of classical RK4). Rounding: a few ulps.
    let (lambda, h) = (-3.0, 0.1);
    let mut x = [2.0];
    let mut work = Rk4Workspace::new(1);
    rk4_step(&mut Linear(lambda), 0.0, &mut x, h, &mut work).unwrap();
    let z: f64 = lambda * h;
    let expected = 2.0 * (1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0);
    assert!((x[0] - expected).abs() <= 4.0 * f64::EPSILON * expected.abs());
    // On x' = t³ a step is Simpson's rule, exact for cubics: x(1.5) − x(0.5) =
    // (1.5⁴ − 0.5⁴)/4 = 1.25.
    let mut x = [0.0];
    rk4_step(&mut Cubic, 0.5, &mut x, 1.0, &mut work).unwrap();
    assert!((x[0] - 1.25).abs() <= 4.0 * f64::EPSILON);
}

#[test]
fn rk4_step_errors_leave_the_state_unchanged() {
    let mut work = Rk4Workspace::new(1);
    let mut x = [1.0];
    for step in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let err = rk4_step(&mut Linear(1.0), 0.0, &mut x, step, &mut work).unwrap_err();
        assert!(
            matches!(err, OdeError::InvalidOption { name: "step_s", .. }),
            "{err}"
        );
    }
    let mut wrong = [1.0, 2.0];
    assert!(matches!(
        rk4_step(&mut Linear(1.0), 0.0, &mut wrong, 0.1, &mut work),
        Err(OdeError::DimensionMismatch { .. })
    ));
    // A step that overflows: e^{1e3·1} is far beyond f64.
    let err = rk4_step(&mut Linear(1e300), 0.0, &mut x, 1.0, &mut work).unwrap_err();
    assert!(
        matches!(err, OdeError::NonFiniteState { time_s, step_s } if time_s == 0.0 && step_s == 1.0),
        "{err}"
    );
    assert_eq!(x, [1.0]);
}

#[test]
fn fixed_step_output_times_are_step_boundaries() {
    let mut system = oscillator();
    let outputs = [0.0, 0.1, 0.25, 0.7];
    let mut seen = Vec::new();
    let solution = integrate_fixed_step_at(&mut system, 0.0, &X0, &outputs, 0.05, |t, x| {
        seen.push((t, x.to_vec()));
    })
    .unwrap();
    let times: Vec<f64> = seen.iter().map(|(t, _)| *t).collect();
    assert_eq!(times, outputs);
    assert_eq!(seen[0].1, X0.to_vec());
    // 0.1/0.05 = 2, 0.15/0.05 = 3 (2.9999999999999996 in floating point counts as 3),
    // 0.45/0.05 = 9 steps.
    assert_eq!(
        solution.statistics,
        IntegrationStatistics {
            accepted_steps: 14,
            rejected_steps: 0,
            function_evaluations: 56,
        }
    );
    assert_eq!(system.evaluations, 56);
    assert_eq!(solution.time_s, 0.7);
    // RK4 error with ωh = 0.31: about (ωh)⁴/120 · ωT ≈ 3e−4 of the amplitude; bound 1e−3.
    let check = oscillator();
    for (t, x) in &seen {
        assert!(
            max_abs_difference(x, &check.exact(X0, *t)) <= 1e-3,
            "t = {t}"
        );
    }
}

#[test]
fn dormand_prince_meets_its_tolerance() {
    let t_end = 5.0;
    let check = oscillator();
    let mut previous_error = f64::INFINITY;
    let mut previous_steps = 0;
    for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let options = AdaptiveOptions {
            relative_tolerance: tol,
            absolute_tolerance: tol,
            ..AdaptiveOptions::default()
        };
        let grid: Vec<f64> = (1..=500).map(|i| i as f64 * t_end / 500.0).collect();
        let mut worst: f64 = 0.0;
        let mut absolute: f64 = 0.0;
        let solution =
            integrate_adaptive_at(&mut oscillator(), 0.0, &X0, &grid, &options, |t, x| {
                let exact = check.exact(X0, t);
                worst = worst.max(scaled_error(x, &exact, tol, tol));
                absolute = absolute.max(max_abs_difference(x, &exact));
            })
            .unwrap();
        // The tolerance bounds the local error per step; on this contractive problem the
        // global error over 5 periods stays of the same size: at most 10× the tolerance
        // in the tolerance norm (observed ≤ 5.3 at every tolerance), also at the dense
        // output times, whose interpolation error is of the same order as the step's.
        assert!(worst <= 10.0, "tol {tol}: scaled error {worst}");
        // Tighter tolerance, smaller error and more steps.
        assert!(absolute < previous_error, "tol {tol}: error {absolute}");
        assert!(solution.statistics.accepted_steps > previous_steps);
        previous_error = absolute;
        previous_steps = solution.statistics.accepted_steps;
    }
}

#[test]
fn dense_output_does_not_shorten_steps() {
    // The same integration with and without 1000 output times takes the same steps:
    // output comes from the continuous extension, not from steps ending there.
    let options = AdaptiveOptions {
        relative_tolerance: 1e-7,
        absolute_tolerance: 1e-7,
        ..AdaptiveOptions::default()
    };
    let t_end = 3.0;
    let plain = integrate_adaptive(&mut oscillator(), 0.0, &X0, t_end, &options).unwrap();
    let grid: Vec<f64> = (1..=1000).map(|i| i as f64 * t_end / 1000.0).collect();
    let mut count = 0;
    let mut worst: f64 = 0.0;
    let check = oscillator();
    let dense = integrate_adaptive_at(&mut oscillator(), 0.0, &X0, &grid, &options, |t, x| {
        count += 1;
        worst = worst.max(scaled_error(x, &check.exact(X0, t), 1e-7, 1e-7));
    })
    .unwrap();
    assert_eq!(count, 1000);
    assert_eq!(dense.statistics, plain.statistics);
    assert_eq!(dense.state, plain.state);
    assert!(
        plain.statistics.accepted_steps < 200,
        "{:?}",
        plain.statistics
    );
    // Order-4 interpolant with a local error of the same size as the step's (see
    // dormand_prince_meets_its_tolerance for the 10×).
    assert!(worst <= 10.0, "dense output scaled error {worst}");
}

#[test]
fn dense_output_interpolates_within_the_last_step() {
    let mut system = oscillator();
    let mut stepper = DormandPrince::new(2, AdaptiveOptions::default()).unwrap();
    stepper.reset(0.0, &X0).unwrap();
    let mut out = [0.0; 2];
    // Before a step only the current time.
    stepper.dense_output(0.0, &mut out).unwrap();
    assert_eq!(out, X0);
    assert!(matches!(
        stepper.dense_output(0.1, &mut out),
        Err(OdeError::OutsideDenseInterval { .. })
    ));
    stepper.step(&mut system, 10.0).unwrap();
    let (a, b) = stepper.last_step_interval_s().unwrap();
    assert_eq!(a, 0.0);
    assert_eq!(b, stepper.time_s());
    // Ends of the interval reproduce the states (θ = 0: r1 = x exactly; θ = 1: x_new).
    stepper.dense_output(a, &mut out).unwrap();
    assert_eq!(out, X0);
    stepper.dense_output(b, &mut out).unwrap();
    assert_eq!(out.to_vec(), stepper.state().to_vec());
    for t in [b + 1e-9, a - 1e-9, f64::NAN] {
        assert!(matches!(
            stepper.dense_output(t, &mut out),
            Err(OdeError::OutsideDenseInterval { .. })
        ));
    }
    assert!(matches!(
        stepper.dense_output(a, &mut [0.0; 3]),
        Err(OdeError::DimensionMismatch { .. })
    ));
}

#[test]
fn statistics_count_every_evaluation() {
    for initial_step_s in [None, Some(1e-3), Some(2.0)] {
        let options = AdaptiveOptions {
            relative_tolerance: 1e-8,
            absolute_tolerance: 1e-8,
            initial_step_s,
            ..AdaptiveOptions::default()
        };
        let mut system = oscillator();
        let solution = integrate_adaptive(&mut system, 0.0, &X0, 4.0, &options).unwrap();
        let s = solution.statistics;
        // FSAL: 6 evaluations per attempt, plus f(t0, x0), plus the Euler probe of the
        // automatic starting step.
        let probe = usize::from(initial_step_s.is_none());
        assert_eq!(s.function_evaluations, system.evaluations);
        assert_eq!(
            s.function_evaluations,
            6 * (s.accepted_steps + s.rejected_steps) + 1 + probe
        );
        if initial_step_s == Some(2.0) {
            // Two periods in one step cannot meet 1e−8: rejected at least once.
            assert!(s.rejected_steps >= 1, "{s:?}");
        }
        assert!(s.rejected_steps < s.accepted_steps, "{s:?}");
    }
    // Accepted steps grow like tol^(−1/5) (h ∝ tol^(1/5) for a fifth-order method):
    // a factor 1e5 in tolerance is 10× the steps; the bounds [5, 20] leave room for the
    // start-up and the last step.
    let steps = |tol: f64| {
        let options = AdaptiveOptions {
            relative_tolerance: tol,
            absolute_tolerance: tol,
            ..AdaptiveOptions::default()
        };
        integrate_adaptive(&mut oscillator(), 0.0, &X0, 20.0, &options)
            .unwrap()
            .statistics
            .accepted_steps as f64
    };
    let ratio = steps(1e-10) / steps(1e-5);
    assert!((5.0..=20.0).contains(&ratio), "step ratio {ratio}");
}

/// Integrate the piecewise system segment by segment with any stepper, stopping and
/// restarting at every breakpoint; return the final state and check the stop times.
fn integrate_piecewise<St: Stepper>(stepper: &mut St, tau: f64) -> Vec<f64> {
    let mut system = PiecewiseInput {
        slopes: vec![1.0, -3.0, 0.5, 2.0, -1.0],
        segment: 0,
        latest_time: f64::NEG_INFINITY,
    };
    stepper.reset(0.0, &[0.0, 0.0]).unwrap();
    for k in 0..system.slopes.len() {
        system.segment = k;
        stepper.restart();
        let t_stop = (k + 1) as f64 * tau;
        stepper.integrate_to(&mut system, t_stop).unwrap();
        assert_eq!(stepper.time_s(), t_stop, "ends exactly on the breakpoint");
        assert!(system.latest_time <= t_stop, "f evaluated beyond the stop");
    }
    stepper.state().to_vec()
}

#[test]
fn steppers_stop_exactly_at_breakpoints() {
    let tau = 0.3;
    // Exact: x and y by summing the segments.
    let (mut x, mut y) = (0.0, 0.0);
    for a in [1.0, -3.0, 0.5, 2.0, -1.0] {
        y += x * tau + 0.5 * a * tau * tau;
        x += a * tau;
    }
    // Both methods are exact for polynomial solutions of degree ≤ 4 when no step crosses
    // a breakpoint, so only rounding remains (bound 1e−14 for values of order 1).
    let mut dopri = DormandPrince::new(2, AdaptiveOptions::default()).unwrap();
    let state = integrate_piecewise(&mut dopri, tau);
    assert!(
        max_abs_difference(&state, &[x, y]) <= 1e-14,
        "{state:?} vs {x}, {y}"
    );
    // The error estimate vanishes on a polynomial solution: nothing is rejected.
    assert_eq!(dopri.statistics().rejected_steps, 0);
    let mut rk4 = FixedStepRk4::new(2, 0.07).unwrap();
    let state = integrate_piecewise(&mut rk4, tau);
    assert!(
        max_abs_difference(&state, &[x, y]) <= 1e-14,
        "{state:?} vs {x}, {y}"
    );
    // 0.3/0.07 = 4.3 → 5 equal steps per segment.
    assert_eq!(rk4.statistics().accepted_steps, 25);
}

#[test]
fn restart_reevaluates_the_first_stage() {
    let mut system = oscillator();
    let mut stepper = DormandPrince::new(2, AdaptiveOptions::default()).unwrap();
    stepper.reset(0.0, &X0).unwrap();
    stepper.integrate_to(&mut system, 0.5).unwrap();
    let before = stepper.statistics();
    // Without restart the next call reuses f(t, x) (FSAL): 6 per attempt.
    stepper.integrate_to(&mut system, 1.0).unwrap();
    let middle = stepper.statistics();
    let attempts = |a: IntegrationStatistics, b: IntegrationStatistics| {
        b.accepted_steps + b.rejected_steps - a.accepted_steps - a.rejected_steps
    };
    assert_eq!(
        middle.function_evaluations - before.function_evaluations,
        6 * attempts(before, middle)
    );
    stepper.restart();
    stepper.integrate_to(&mut system, 1.5).unwrap();
    let after = stepper.statistics();
    assert_eq!(
        after.function_evaluations - middle.function_evaluations,
        6 * attempts(middle, after) + 1
    );
    assert_eq!(system.evaluations, after.function_evaluations);
    // The step proposal survives the stops: the last call took few steps.
    assert!(attempts(middle, after) <= 40, "{after:?}");
    // Stopping changes nothing beyond the step's error level.
    assert!(max_abs_difference(stepper.state(), &oscillator().exact(X0, 1.5)) <= 1e-5);
}

#[test]
fn no_evaluation_beyond_the_stop_time() {
    for t_stop in [1e-9, 0.013, 2.7] {
        let mut system = oscillator();
        integrate_adaptive(&mut system, 0.0, &X0, t_stop, &AdaptiveOptions::default()).unwrap();
        assert!(
            system.latest_time <= t_stop,
            "{} > {t_stop}",
            system.latest_time
        );
        let mut system = oscillator();
        integrate_fixed_step(&mut system, 0.0, &X0, t_stop, 0.01).unwrap();
        assert!(system.latest_time <= t_stop);
    }
}

#[test]
fn empty_interval_returns_the_initial_state() {
    let mut system = oscillator();
    let a = integrate_adaptive(&mut system, 1.0, &X0, 1.0, &AdaptiveOptions::default()).unwrap();
    let b = integrate_fixed_step(&mut system, 1.0, &X0, 1.0, 0.1).unwrap();
    for s in [a, b] {
        assert_eq!(s.state, X0.to_vec());
        assert_eq!(s.time_s, 1.0);
        assert_eq!(s.statistics, IntegrationStatistics::default());
    }
    assert_eq!(system.evaluations, 0);
}

fn invalid_option_name(options: AdaptiveOptions) -> &'static str {
    match options.validate() {
        Err(OdeError::InvalidOption { name, .. }) => {
            // The constructor and the one-shot functions refuse the same options.
            assert!(DormandPrince::new(2, options).is_err());
            assert!(integrate_adaptive(&mut oscillator(), 0.0, &X0, 1.0, &options).is_err());
            name
        }
        other => panic!("{options:?} gave {other:?}"),
    }
}

#[test]
fn bad_options_are_refused_by_name() {
    let d = AdaptiveOptions::default();
    assert!(d.validate().is_ok());
    let nan = f64::NAN;
    for value in [nan, -1e-6, 1.0, f64::INFINITY] {
        let o = AdaptiveOptions {
            relative_tolerance: value,
            ..d
        };
        assert_eq!(invalid_option_name(o), "relative_tolerance");
    }
    for value in [nan, 0.0, -1e-9, f64::INFINITY] {
        let o = AdaptiveOptions {
            absolute_tolerance: value,
            ..d
        };
        assert_eq!(invalid_option_name(o), "absolute_tolerance");
    }
    for value in [nan, 0.0, -1.0] {
        let o = AdaptiveOptions {
            max_step_s: value,
            ..d
        };
        assert_eq!(invalid_option_name(o), "max_step_s");
    }
    for (min, max) in [
        (nan, 1.0),
        (-1.0, 1.0),
        (2.0, 1.0),
        (f64::INFINITY, f64::INFINITY),
    ] {
        let o = AdaptiveOptions {
            min_step_s: min,
            max_step_s: max,
            ..d
        };
        assert_eq!(invalid_option_name(o), "min_step_s");
    }
    for value in [nan, 0.0, -1e-3, f64::INFINITY] {
        let o = AdaptiveOptions {
            initial_step_s: Some(value),
            ..d
        };
        assert_eq!(invalid_option_name(o), "initial_step_s");
    }
    let o = AdaptiveOptions { max_steps: 0, ..d };
    assert_eq!(invalid_option_name(o), "max_steps");
    // rtol = 0 (pure absolute control) and a finite max step are fine.
    let o = AdaptiveOptions {
        relative_tolerance: 0.0,
        max_step_s: 0.1,
        min_step_s: 0.1,
        ..d
    };
    assert!(o.validate().is_ok());
}

#[test]
fn component_tolerances_are_checked() {
    let mut stepper = DormandPrince::new(2, AdaptiveOptions::default()).unwrap();
    assert!(matches!(
        stepper.set_absolute_tolerances(&[1e-9]),
        Err(OdeError::DimensionMismatch {
            expected: 2,
            found: 1,
            ..
        })
    ));
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            stepper.set_absolute_tolerances(&[1e-9, bad]),
            Err(OdeError::InvalidOption {
                name: "absolute_tolerance",
                ..
            })
        ));
    }
    // A loose tolerance on the velocity only: fewer steps than the default.
    stepper.set_absolute_tolerances(&[1e-9, 1e-3]).unwrap();
    let options = AdaptiveOptions {
        relative_tolerance: 0.0,
        ..AdaptiveOptions::default()
    };
    let mut loose = DormandPrince::new(2, options).unwrap();
    loose.set_absolute_tolerances(&[1e-3, 1e-3]).unwrap();
    let mut tight = DormandPrince::new(2, options).unwrap();
    tight.set_absolute_tolerances(&[1e-9, 1e-3]).unwrap();
    for s in [&mut loose, &mut tight] {
        s.reset(0.0, &X0).unwrap();
        s.integrate_to(&mut oscillator(), 2.0).unwrap();
    }
    assert!(loose.statistics().accepted_steps < tight.statistics().accepted_steps);
}

#[test]
fn bad_arguments_are_refused() {
    let options = AdaptiveOptions::default();
    // Backward or non-finite spans.
    for (t0, t1) in [
        (1.0, 0.5),
        (0.0, f64::NAN),
        (f64::NAN, 1.0),
        (0.0, f64::INFINITY),
    ] {
        let a = integrate_adaptive(&mut oscillator(), t0, &X0, t1, &options).unwrap_err();
        let b = integrate_fixed_step(&mut oscillator(), t0, &X0, t1, 0.1).unwrap_err();
        for e in [a, b] {
            assert!(matches!(e, OdeError::InvalidTimeSpan { .. }), "{e}");
        }
    }
    // Wrong length and non-finite initial states.
    let e = integrate_adaptive(&mut oscillator(), 0.0, &[1.0], 1.0, &options).unwrap_err();
    assert!(
        matches!(
            e,
            OdeError::DimensionMismatch {
                expected: 2,
                found: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = integrate_fixed_step(&mut oscillator(), 0.0, &[1.0, f64::NAN], 1.0, 0.1).unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteInitialState { index: 1, .. }),
        "{e}"
    );
    // Fixed steps: invalid and absurdly small.
    for step in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let e = integrate_fixed_step(&mut oscillator(), 0.0, &X0, 1.0, step).unwrap_err();
        assert!(
            matches!(e, OdeError::InvalidOption { name: "step_s", .. }),
            "{e}"
        );
    }
    let e = integrate_fixed_step(&mut oscillator(), 0.0, &X0, 1.0, 1e-300).unwrap_err();
    assert!(matches!(e, OdeError::TooManySteps { .. }), "{e}");
    // Output times: decreasing, before the start, NaN.
    for grid in [vec![0.5, 0.2], vec![-0.1], vec![0.1, f64::NAN]] {
        let e = integrate_adaptive_at(&mut oscillator(), 0.0, &X0, &grid, &options, |_, _| {})
            .unwrap_err();
        assert!(matches!(e, OdeError::InvalidOutputTime { .. }), "{e}");
        let e = integrate_fixed_step_at(&mut oscillator(), 0.0, &X0, &grid, 0.1, |_, _| {})
            .unwrap_err();
        assert!(matches!(e, OdeError::InvalidOutputTime { .. }), "{e}");
    }
    // A stepper used before reset, or with a system of another dimension.
    let mut stepper = DormandPrince::new(2, options).unwrap();
    assert_eq!(
        stepper.integrate_to(&mut oscillator(), 1.0),
        Err(OdeError::NotInitialized)
    );
    let mut rk4 = FixedStepRk4::new(2, 0.1).unwrap();
    assert_eq!(
        rk4.integrate_to(&mut oscillator(), 1.0),
        Err(OdeError::NotInitialized)
    );
    stepper.reset(0.0, &X0).unwrap();
    assert!(matches!(
        stepper.integrate_to(&mut Linear(1.0), 1.0),
        Err(OdeError::DimensionMismatch { .. })
    ));
    // Going back in time.
    stepper.integrate_to(&mut oscillator(), 1.0).unwrap();
    assert!(matches!(
        stepper.integrate_to(&mut oscillator(), 0.5),
        Err(OdeError::InvalidTimeSpan { .. })
    ));
}

/// f = NaN from `from_s` on (x' = −x before).
struct NanAfter {
    from_s: f64,
}
impl OdeSystem for NanAfter {
    fn dimension(&self) -> usize {
        1
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        dxdt[0] = if t >= self.from_s { f64::NAN } else { -x[0] };
    }
}

#[test]
fn non_finite_derivative_is_an_error_naming_the_time() {
    let options = AdaptiveOptions::default();
    // NaN from the start.
    let e =
        integrate_adaptive(&mut NanAfter { from_s: 0.0 }, 0.0, &[1.0], 1.0, &options).unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteDerivative { time_s, .. } if time_s == 0.0),
        "{e}"
    );
    let e = integrate_fixed_step(&mut NanAfter { from_s: 0.0 }, 0.0, &[1.0], 1.0, 0.1).unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteDerivative { time_s, .. } if time_s == 0.0),
        "{e}"
    );
    // NaN from t = 0.55: RK4 with h = 0.1 fails in the step [0.5, 0.6] (stages at 0.55
    // and 0.6).
    let e =
        integrate_fixed_step(&mut NanAfter { from_s: 0.55 }, 0.0, &[1.0], 1.0, 0.1).unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteState { time_s, .. } if (time_s - 0.5).abs() < 1e-12),
        "{e}"
    );
    // DoPri rejects every step that reaches 0.55 and creeps up to it until the step is
    // below 16 ε t: the error names a time just before 0.55.
    let e =
        integrate_adaptive(&mut NanAfter { from_s: 0.55 }, 0.0, &[1.0], 1.0, &options).unwrap_err();
    match e {
        OdeError::StepSizeTooSmall { time_s, .. } | OdeError::MaxStepsExceeded { time_s, .. } => {
            assert!((0.55 - 1e-9..0.55).contains(&time_s), "{e}");
        }
        other => panic!("unexpected {other}"),
    }
}

/// x' = x², x(0) = 1: x = 1/(1 − t), infinite at t = 1.
struct BlowUp;
impl OdeSystem for BlowUp {
    fn dimension(&self) -> usize {
        1
    }
    fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        dxdt[0] = x[0] * x[0];
    }
}

#[test]
fn diverging_solution_is_an_error_not_infinity() {
    // The numerical solution has its pole where a perturbed solution 1/(1 + δ − t) has
    // it, with δ of the order of the accumulated relative error (rtol = 1e−6): the step
    // size collapses within 1e−4 of t = 1 (observed: 2.4e−7 after it).
    let e =
        integrate_adaptive(&mut BlowUp, 0.0, &[1.0], 2.0, &AdaptiveOptions::default()).unwrap_err();
    match e {
        OdeError::StepSizeTooSmall { time_s, .. } | OdeError::MaxStepsExceeded { time_s, .. } => {
            assert!((0.99..1.0 + 1e-4).contains(&time_s), "{e}");
        }
        other => panic!("unexpected {other}"),
    }
    let e = integrate_fixed_step(&mut BlowUp, 0.0, &[1.0], 2.0, 0.01).unwrap_err();
    match e {
        OdeError::NonFiniteState { time_s, .. } | OdeError::NonFiniteDerivative { time_s, .. } => {
            assert!((0.9..2.0).contains(&time_s), "{e}");
        }
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn max_steps_is_an_error() {
    let options = AdaptiveOptions {
        max_steps: 10,
        ..AdaptiveOptions::default()
    };
    let e = integrate_adaptive(&mut oscillator(), 0.0, &X0, 100.0, &options).unwrap_err();
    match e {
        OdeError::MaxStepsExceeded {
            time_s,
            target_s,
            max_steps,
        } => {
            assert_eq!((target_s, max_steps), (100.0, 10));
            assert!(time_s > 0.0 && time_s < 100.0);
        }
        other => panic!("unexpected {other}"),
    }
    // A minimum step the tolerance cannot live with.
    let options = AdaptiveOptions {
        min_step_s: 0.5,
        ..AdaptiveOptions::default()
    };
    let e = integrate_adaptive(&mut oscillator(), 0.0, &X0, 10.0, &options).unwrap_err();
    assert!(
        matches!(e, OdeError::StepSizeTooSmall { min_step_s, .. } if min_step_s == 0.5),
        "{e}"
    );
}

#[test]
fn max_step_is_respected() {
    let options = AdaptiveOptions {
        max_step_s: 0.01,
        relative_tolerance: 1e-3,
        absolute_tolerance: 1e-3,
        ..AdaptiveOptions::default()
    };
    let mut stepper = DormandPrince::new(2, options).unwrap();
    stepper.reset(0.0, &X0).unwrap();
    let mut system = oscillator();
    let mut previous = 0.0;
    while stepper.time_s() < 1.0 {
        stepper.step(&mut system, 1.0).unwrap();
        assert!(stepper.time_s() - previous <= 0.01 + 1e-15);
        previous = stepper.time_s();
    }
    assert_eq!(stepper.time_s(), 1.0);
    assert!(stepper.statistics().accepted_steps >= 100);
}
