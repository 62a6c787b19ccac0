//! Tests of `suspension::ode::rosenbrock`: the RODAS4 Rosenbrock integrator, checked for
//! its order (fixed steps on nonlinear problems with closed forms, autonomous and not),
//! its stability (L-stability, A-stability), its efficiency on stiff problems (a linear
//! system with eigenvalues −1 and −1e5 against Dormand–Prince, Van der Pol at μ = 1000,
//! Robertson's kinetics, Prothero–Robinson), its dense output, exact stops, the
//! finite-difference Jacobian, its statistics and every error path.
//!
//! (The order conditions of the coefficients themselves are checked by the unit tests of
//! the module, which can see the tableau.)

use crate::support::{max_abs_difference, scaled_error, PiecewiseInput};
use suspension::ode::{
    integrate_adaptive, integrate_stiff, integrate_stiff_at, AdaptiveOptions,
    FiniteDifferenceJacobian, OdeError, OdeJacobian, OdeSystem, Rodas4, Stepper, StiffStatistics,
};

/// Counts the evaluations of f and J and records the latest time f was evaluated at.
struct Counted<P> {
    problem: P,
    evaluations: usize,
    jacobians: usize,
    latest_time: f64,
}

impl<P> Counted<P> {
    fn new(problem: P) -> Self {
        Self {
            problem,
            evaluations: 0,
            jacobians: 0,
            latest_time: f64::NEG_INFINITY,
        }
    }
}

impl<P: OdeSystem> OdeSystem for Counted<P> {
    fn dimension(&self) -> usize {
        self.problem.dimension()
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.evaluations += 1;
        self.latest_time = self.latest_time.max(t);
        self.problem.derivative(t, x, dxdt);
    }
}

impl<P: OdeJacobian> OdeJacobian for Counted<P> {
    fn jacobian(&mut self, t_s: f64, x: &[f64], jacobian_row_major: &mut [f64]) {
        self.jacobians += 1;
        self.latest_time = self.latest_time.max(t_s);
        self.problem.jacobian(t_s, x, jacobian_row_major);
    }
    fn time_derivative(&mut self, t_s: f64, x: &[f64], dfdt: &mut [f64]) -> bool {
        self.problem.time_derivative(t_s, x, dfdt)
    }
}

fn tolerances(rtol: f64, atol: f64) -> AdaptiveOptions {
    AdaptiveOptions {
        relative_tolerance: rtol,
        absolute_tolerance: atol,
        ..AdaptiveOptions::default()
    }
}

// ---------------------------------------------------------------------------------------
// Problems with closed forms.

/// x' = −x², x(0) = 1: x = 1/(1 + t). Autonomous (∂f/∂t = 0 given).
struct Riccati;
impl OdeSystem for Riccati {
    fn dimension(&self) -> usize {
        1
    }
    fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        dxdt[0] = -x[0] * x[0];
    }
}
impl OdeJacobian for Riccati {
    fn jacobian(&mut self, _t: f64, x: &[f64], j: &mut [f64]) {
        j[0] = -2.0 * x[0];
    }
    fn time_derivative(&mut self, _t: f64, _x: &[f64], dfdt: &mut [f64]) -> bool {
        dfdt[0] = 0.0;
        true
    }
}

/// x' = −2 t x², x(0) = 1: x = 1/(1 + t²). Non-autonomous; ∂f/∂t = −2x² is given only
/// when `analytic_time_derivative`, else left to the integrator's difference.
struct NonAutonomous {
    analytic_time_derivative: bool,
}
impl OdeSystem for NonAutonomous {
    fn dimension(&self) -> usize {
        1
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        dxdt[0] = -2.0 * t * x[0] * x[0];
    }
}
impl OdeJacobian for NonAutonomous {
    fn jacobian(&mut self, t: f64, x: &[f64], j: &mut [f64]) {
        j[0] = -4.0 * t * x[0];
    }
    fn time_derivative(&mut self, _t: f64, x: &[f64], dfdt: &mut [f64]) -> bool {
        if self.analytic_time_derivative {
            dfdt[0] = -2.0 * x[0] * x[0];
        }
        self.analytic_time_derivative
    }
}

/// A rotation whose rate depends on the radius: x' = −ω y, y' = ω x, ω = 1 + x² + y².
/// r is invariant, so x = r0 cos(ω0 t + φ0), y = r0 sin(ω0 t + φ0).
#[derive(Clone)]
struct Rotation;
impl Rotation {
    fn exact(x0: [f64; 2], t: f64) -> [f64; 2] {
        let r2 = x0[0] * x0[0] + x0[1] * x0[1];
        let phase = x0[1].atan2(x0[0]) + (1.0 + r2) * t;
        let r = r2.sqrt();
        [r * phase.cos(), r * phase.sin()]
    }
}
impl OdeSystem for Rotation {
    fn dimension(&self) -> usize {
        2
    }
    fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        let omega = 1.0 + x[0] * x[0] + x[1] * x[1];
        dxdt[0] = -omega * x[1];
        dxdt[1] = omega * x[0];
    }
}
impl OdeJacobian for Rotation {
    fn jacobian(&mut self, _t: f64, x: &[f64], j: &mut [f64]) {
        let omega = 1.0 + x[0] * x[0] + x[1] * x[1];
        j[0] = -2.0 * x[0] * x[1];
        j[1] = -omega - 2.0 * x[1] * x[1];
        j[2] = omega + 2.0 * x[0] * x[0];
        j[3] = 2.0 * x[0] * x[1];
    }
    fn time_derivative(&mut self, _t: f64, _x: &[f64], dfdt: &mut [f64]) -> bool {
        dfdt.fill(0.0);
        true
    }
}

/// Integrate with `steps` fixed steps of length `t_end / steps`; the final time and state.
fn fixed_steps<S: OdeJacobian>(system: &mut S, x0: &[f64], t_end: f64, steps: usize) -> Vec<f64> {
    let mut stepper = Rodas4::new(x0.len(), AdaptiveOptions::default()).unwrap();
    stepper.reset(0.0, x0).unwrap();
    let h = t_end / steps as f64;
    for _ in 0..steps {
        stepper.fixed_step_with_jacobian(system, h).unwrap();
    }
    assert!((stepper.time_s() - t_end).abs() <= 1e-12);
    stepper.state().to_vec()
}

/// Observed orders and the errors they come from.
type Convergence = (Vec<f64>, Vec<f64>);

/// The observed orders log2(e(h)/e(h/2)) for 32, 64, 128, 256 steps, and the errors.
fn observed_orders(mut run: impl FnMut(usize) -> Vec<f64>, exact: &[f64]) -> Convergence {
    let errors: Vec<f64> = [32, 64, 128, 256]
        .iter()
        .map(|&n| max_abs_difference(&run(n), exact))
        .collect();
    let orders = errors.windows(2).map(|p| (p[0] / p[1]).log2()).collect();
    (orders, errors)
}

#[test]
fn fixed_steps_converge_with_order_four() {
    // Autonomous scalar, non-autonomous scalar (∂f/∂t analytic and by differences), and a
    // nonlinear rotation. The errors at 64 steps (≥ 1e−12 here) stay far above rounding.
    let cases: Vec<(&str, Convergence)> = vec![
        (
            "x' = -x^2",
            observed_orders(|n| fixed_steps(&mut Riccati, &[1.0], 2.0, n), &[1.0 / 3.0]),
        ),
        (
            "x' = -2t x^2, analytic f_t",
            observed_orders(
                |n| {
                    let mut s = NonAutonomous {
                        analytic_time_derivative: true,
                    };
                    fixed_steps(&mut s, &[1.0], 2.0, n)
                },
                &[0.2],
            ),
        ),
        (
            "x' = -2t x^2, f_t by differences",
            observed_orders(
                |n| {
                    let mut s = NonAutonomous {
                        analytic_time_derivative: false,
                    };
                    fixed_steps(&mut s, &[1.0], 2.0, n)
                },
                &[0.2],
            ),
        ),
        (
            "rotation",
            observed_orders(
                |n| fixed_steps(&mut Rotation, &[1.0, 0.0], 1.0, n),
                &Rotation::exact([1.0, 0.0], 1.0),
            ),
        ),
    ];
    // Observed orders (32 → 64 → 128 → 256 steps): 4.07, 4.05, 4.03 (−x²); 4.24, 4.14,
    // 4.07 (−2t x², either f_t); 3.83, 3.92, 3.96 (rotation), converging to 4.
    for (name, (orders, errors)) in cases {
        assert!(
            errors[3] > 1e-13,
            "{name}: errors {errors:?} reach rounding"
        );
        for order in &orders {
            assert!(
                (order - 4.0).abs() <= 0.3,
                "{name}: observed orders {orders:?} from errors {errors:?}"
            );
        }
    }
}

#[test]
fn local_error_and_its_estimate_have_orders_five_and_four() {
    // One step from (t, x) = (0.3, x(0.3)) of x' = −2t x²: the local error is C h⁵ (order
    // 4), the embedded estimate (the difference to the order-3 solution) C' h⁴.
    let t0 = 0.3;
    let x0 = 1.0 / (1.0 + t0 * t0);
    let mut local = Vec::new();
    let mut estimate = Vec::new();
    for h in [0.04, 0.02, 0.01] {
        let mut stepper = Rodas4::new(1, tolerances(1e-6, 1.0)).unwrap();
        stepper.reset(t0, &[x0]).unwrap();
        let mut system = NonAutonomous {
            analytic_time_derivative: true,
        };
        // rtol = 1e−6, atol = 1: the norm is |e| / (1 + 1e−6 max|x|) ≈ |e|.
        estimate.push(stepper.fixed_step_with_jacobian(&mut system, h).unwrap());
        let t1: f64 = t0 + h;
        local.push((stepper.state()[0] - 1.0 / (1.0 + t1 * t1)).abs());
    }
    for pair in local.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((order - 5.0).abs() <= 0.5, "local {local:?}");
    }
    for pair in estimate.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((order - 4.0).abs() <= 0.5, "estimate {estimate:?}");
    }
}

/// x' = λ x for a scalar, or the linear system with a given matrix (row-major).
struct LinearSystem {
    n: usize,
    a: Vec<f64>,
}
impl OdeSystem for LinearSystem {
    fn dimension(&self) -> usize {
        self.n
    }
    fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        for (i, d) in dxdt.iter_mut().enumerate() {
            *d = (0..self.n).map(|j| self.a[i * self.n + j] * x[j]).sum();
        }
    }
}
impl OdeJacobian for LinearSystem {
    fn jacobian(&mut self, _t: f64, _x: &[f64], j: &mut [f64]) {
        j.copy_from_slice(&self.a);
    }
    fn time_derivative(&mut self, _t: f64, _x: &[f64], dfdt: &mut [f64]) -> bool {
        dfdt.fill(0.0);
        true
    }
}

#[test]
fn method_is_l_stable_and_a_stable() {
    // Stiffly accurate: R(∞) = 0, and R(z) = O(1/z) for large |z|.
    for z in [-1e4, -1e8, -1e12] {
        let mut system = LinearSystem { n: 1, a: vec![z] };
        let x = fixed_steps(&mut system, &[1.0], 1.0, 1);
        assert!(x[0].abs() <= 10.0 / z.abs(), "R({z}) = {}", x[0]);
    }
    // A-stability on the imaginary axis: a rotation with ωh up to 1e4 never grows.
    for omega_h in [0.5, 3.0, 30.0, 1e4] {
        let mut system = LinearSystem {
            n: 2,
            a: vec![0.0, -omega_h, omega_h, 0.0],
        };
        let x = fixed_steps(&mut system, &[1.0, 0.0], 1.0, 1);
        let r = x[0].hypot(x[1]);
        assert!(r <= 1.0 + 1e-14, "|R(i {omega_h})| = {r}");
    }
    // And in the left half-plane: z = −1 ± 10 i, −100 ± 1000 i.
    for (re, im) in [(-1.0, 10.0), (-100.0, 1000.0)] {
        let mut system = LinearSystem {
            n: 2,
            a: vec![re, -im, im, re],
        };
        let x = fixed_steps(&mut system, &[1.0, 0.0], 1.0, 1);
        assert!(x[0].hypot(x[1]) <= 1.0, "|R({re} + {im} i)| > 1");
    }
}

// ---------------------------------------------------------------------------------------
// Stiff problems.

/// A = V diag(−1, −1e5) V⁻¹ with V = [[1, 1], [1, −2]] (columns: eigenvectors).
fn stiff_linear() -> LinearSystem {
    let (l1, l2) = (-1.0, -1e5);
    // V⁻¹ = [[2, 1], [1, −1]] / 3.
    let v = [[1.0, 1.0], [1.0, -2.0]];
    let w = [[2.0 / 3.0, 1.0 / 3.0], [1.0 / 3.0, -1.0 / 3.0]];
    let a = (0..4)
        .map(|k| {
            let (i, j) = (k / 2, k % 2);
            v[i][0] * l1 * w[0][j] + v[i][1] * l2 * w[1][j]
        })
        .collect();
    LinearSystem { n: 2, a }
}

/// x(t) = V e^{Λt} V⁻¹ x0 for [`stiff_linear`].
fn stiff_linear_exact(x0: [f64; 2], t: f64) -> [f64; 2] {
    let c1 = (2.0 * x0[0] + x0[1]) / 3.0 * (-t).exp();
    let c2 = (x0[0] - x0[1]) / 3.0 * (-1e5 * t).exp();
    [c1 + c2, c1 - 2.0 * c2]
}

#[test]
fn stiff_linear_system_takes_far_fewer_steps_than_dormand_prince() {
    let x0 = [1.0, 0.0];
    let t_end = 1.0;
    let (rtol, atol) = (1e-6, 1e-9);
    let options = tolerances(rtol, atol);
    let exact = stiff_linear_exact(x0, t_end);
    let mut system = Counted::new(stiff_linear());
    let rodas = integrate_stiff(&mut system, 0.0, &x0, t_end, &options).unwrap();
    let dopri = integrate_adaptive(&mut stiff_linear(), 0.0, &x0, t_end, &options).unwrap();
    let rodas_error = scaled_error(&rodas.state, &exact, rtol, atol);
    let dopri_error = scaled_error(&dopri.state, &exact, rtol, atol);
    let rodas_steps = rodas.statistics.accepted_steps + rodas.statistics.rejected_steps;
    let dopri_steps = dopri.statistics.accepted_steps + dopri.statistics.rejected_steps;
    // Both meet the tolerance at the end (observed 0.10 and 0.20 tolerance units).
    assert!(rodas_error <= 1.0, "RODAS4 scaled error {rodas_error}");
    assert!(dopri_error <= 1.0, "DOPRI5 scaled error {dopri_error}");
    // DOPRI5 is held at h ≈ 3.3e−5 s by stability (observed 30 270 steps); RODAS4 only
    // by the accuracy of the slow mode (observed 55 steps, none rejected).
    assert!(
        20 * rodas_steps < dopri_steps,
        "RODAS4 {rodas_steps} steps, DOPRI5 {dopri_steps}"
    );
    assert!(rodas_steps <= 100, "RODAS4 {:?}", rodas.statistics);
    assert_eq!(system.evaluations, rodas.statistics.function_evaluations);
}

/// Van der Pol: y1' = y2, y2' = μ (1 − y1²) y2 − y1.
#[derive(Clone)]
struct VanDerPol {
    mu: f64,
}
impl OdeSystem for VanDerPol {
    fn dimension(&self) -> usize {
        2
    }
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
    }
}
impl OdeJacobian for VanDerPol {
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) {
        j[0] = 0.0;
        j[1] = 1.0;
        j[2] = -2.0 * self.mu * y[0] * y[1] - 1.0;
        j[3] = self.mu * (1.0 - y[0] * y[0]);
    }
    fn time_derivative(&mut self, _t: f64, _y: &[f64], dfdt: &mut [f64]) -> bool {
        dfdt.fill(0.0);
        true
    }
}

#[test]
fn van_der_pol_mu_1000_over_a_period() {
    // The period is ≈ (3 − 2 ln 2) μ ≈ 1614 s; from y = (2, 0) the solution drifts on the
    // slow branch, jumps near t ≈ 807 s and t ≈ 1614 s, and is on the slow branch again
    // at t = 2000 s, where errors of the jump times matter least.
    let y0 = [2.0, 0.0];
    let t_end = 2000.0;
    let reference_options = AdaptiveOptions {
        max_steps: 1_000_000,
        ..tolerances(1e-11, 1e-11)
    };
    let reference = integrate_stiff(
        &mut VanDerPol { mu: 1000.0 },
        0.0,
        &y0,
        t_end,
        &reference_options,
    )
    .unwrap();
    let (rtol, atol) = (1e-6, 1e-6);
    let solution = integrate_stiff(
        &mut VanDerPol { mu: 1000.0 },
        0.0,
        &y0,
        t_end,
        &tolerances(rtol, atol),
    )
    .unwrap();
    // Observed: 604 accepted and 15 rejected steps (the reference: 15 176).
    let steps = solution.statistics.accepted_steps + solution.statistics.rejected_steps;
    assert!(steps < 1000, "{:?}", solution.statistics);
    // Self-convergence: the tight solution is the reference. Across two jumps the error
    // stays at the tolerance's level (observed 1.8 tolerance units).
    let error = scaled_error(&solution.state, &reference.state, rtol, atol);
    assert!(
        error <= 10.0,
        "scaled error {error}: {:?} vs {:?}",
        solution.state,
        reference.state
    );
    // On the slow branch after the second jump: y1 between 1 and 2, y2 ≈ −y1/(μ(y1² − 1)).
    let y = &reference.state;
    assert!(y[0] > 1.0 && y[0] < 2.0, "{y:?}");
    let slow = -y[0] / (1000.0 * (y[0] * y[0] - 1.0));
    assert!((y[1] - slow).abs() <= 0.05 * slow.abs(), "{y:?}");
}

/// Robertson's chemical kinetics (Robertson 1966; Hairer & Wanner II, IV.1).
#[derive(Clone)]
struct Robertson;
impl OdeSystem for Robertson {
    fn dimension(&self) -> usize {
        3
    }
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        let r1 = 0.04 * y[0];
        let r2 = 1e4 * y[1] * y[2];
        let r3 = 3e7 * y[1] * y[1];
        dydt[0] = -r1 + r2;
        dydt[1] = r1 - r2 - r3;
        dydt[2] = r3;
    }
}
impl OdeJacobian for Robertson {
    fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) {
        j.copy_from_slice(&[
            -0.04,
            1e4 * y[2],
            1e4 * y[1],
            0.04,
            -1e4 * y[2] - 6e7 * y[1],
            -1e4 * y[1],
            0.0,
            6e7 * y[1],
            0.0,
        ]);
    }
    fn time_derivative(&mut self, _t: f64, _y: &[f64], dfdt: &mut [f64]) -> bool {
        dfdt.fill(0.0);
        true
    }
}

#[test]
fn robertson_kinetics_conserve_mass_to_one_e_minus_8() {
    let y0 = [1.0, 0.0, 0.0];
    let outputs: Vec<f64> = (-6..=5).map(|k| 10f64.powi(k)).collect();
    let (rtol, atol) = (1e-6, 1e-10);
    let mut seen = Vec::new();
    let solution = integrate_stiff_at(
        &mut Robertson,
        0.0,
        &y0,
        &outputs,
        &tolerances(rtol, atol),
        |t, y| seen.push((t, y.to_vec())),
    )
    .unwrap();
    assert_eq!(seen.len(), outputs.len());
    for (t, y) in &seen {
        let mass = y[0] + y[1] + y[2];
        assert!(
            (mass - 1.0).abs() <= 1e-8,
            "t = {t}: y1 + y2 + y3 − 1 = {}",
            mass - 1.0
        );
        assert!(y.iter().all(|v| *v >= -1e-9), "t = {t}: {y:?}");
    }
    // Twelve decades of time in few steps (observed 180 accepted, 2 rejected); the linear
    // invariant is kept to rounding (observed ≤ 9e−16), since every stage of a
    // Rosenbrock method with the exact Jacobian conserves it.
    let steps = solution.statistics.accepted_steps + solution.statistics.rejected_steps;
    assert!(steps <= 300, "{:?}", solution.statistics);
    // Against a tight reference of the same method at t = 40 and t = 1e5 (observed 0.11
    // and 0.002 tolerance units). The reference at t = 40 reproduces the classic values
    // y(40) = (0.7158270687193, 9.185534764930e−6, 0.2841637457460) of this problem.
    let tight = AdaptiveOptions {
        max_steps: 1_000_000,
        ..tolerances(1e-12, 1e-16)
    };
    for t in [40.0, 1e5] {
        let reference = integrate_stiff(&mut Robertson, 0.0, &y0, t, &tight).unwrap();
        let solution =
            integrate_stiff(&mut Robertson, 0.0, &y0, t, &tolerances(rtol, atol)).unwrap();
        let error = scaled_error(&solution.state, &reference.state, rtol, atol);
        assert!(error <= 1.0, "t = {t}: scaled error {error}");
        if t == 40.0 {
            let classic = [
                0.715_827_068_719_3,
                9.185_534_764_930e-6,
                0.284_163_745_746_0,
            ];
            assert!(
                max_abs_difference(&reference.state, &classic) <= 1e-10,
                "{:?}",
                reference.state
            );
        }
    }
}

/// Prothero–Robinson: x' = λ (x − sin t) + cos t, x(0) = 0: x = sin t, with λ = −1e6.
/// ∂f/∂t = −λ cos t − sin t, analytic or by differences.
struct ProtheroRobinson {
    analytic_time_derivative: bool,
    latest_time: f64,
}
impl OdeSystem for ProtheroRobinson {
    fn dimension(&self) -> usize {
        1
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.latest_time = self.latest_time.max(t);
        dxdt[0] = -1e6 * (x[0] - t.sin()) + t.cos();
    }
}
impl OdeJacobian for ProtheroRobinson {
    fn jacobian(&mut self, _t: f64, _x: &[f64], j: &mut [f64]) {
        j[0] = -1e6;
    }
    fn time_derivative(&mut self, t: f64, _x: &[f64], dfdt: &mut [f64]) -> bool {
        if self.analytic_time_derivative {
            dfdt[0] = 1e6 * t.cos() - t.sin();
        }
        self.analytic_time_derivative
    }
}

#[test]
fn stiff_non_autonomous_problem_with_and_without_analytic_time_derivative() {
    let (rtol, atol) = (1e-6, 1e-8);
    for analytic in [true, false] {
        let mut stepper = Rodas4::new(1, tolerances(rtol, atol)).unwrap();
        let mut system = ProtheroRobinson {
            analytic_time_derivative: analytic,
            latest_time: f64::NEG_INFINITY,
        };
        stepper.reset(0.0, &[0.0]).unwrap();
        for k in 1..=10 {
            let t_stop = k as f64;
            stepper
                .integrate_to_with_jacobian(&mut system, t_stop)
                .unwrap();
            assert_eq!(stepper.time_s(), t_stop);
            assert!(system.latest_time <= t_stop, "f evaluated beyond the stop");
            let error = scaled_error(stepper.state(), &[t_stop.sin()], rtol, atol);
            assert!(
                error <= 3.0,
                "analytic f_t {analytic}: t = {t_stop}: error {error}"
            );
        }
        // Observed: 17 steps over 10 s, none rejected, either way; the error stays below
        // the tolerance although |λ| h reaches 1e6.
        let stats = stepper.statistics();
        assert!(
            stats.accepted_steps + stats.rejected_steps <= 40,
            "analytic f_t {analytic}: {stats:?}"
        );
        let difference_evaluations = stepper.stiff_statistics().finite_difference_evaluations;
        let expected = if analytic { 0 } else { stats.accepted_steps };
        assert_eq!(difference_evaluations, expected);
    }
}

// ---------------------------------------------------------------------------------------
// Dense output, stops, statistics, finite differences.

#[test]
fn dense_output_is_accurate_between_steps() {
    let x0 = [1.0, 0.0];
    let outputs: Vec<f64> = (0..=200).map(|k| k as f64 * 0.01).collect();
    let (rtol, atol) = (1e-7, 1e-9);
    let mut worst = 0.0_f64;
    let mut count = 0;
    let solution = integrate_stiff_at(
        &mut Rotation,
        0.0,
        &x0,
        &outputs,
        &tolerances(rtol, atol),
        |t, x| {
            count += 1;
            worst = worst.max(max_abs_difference(x, &Rotation::exact(x0, t)));
        },
    )
    .unwrap();
    assert_eq!(count, outputs.len());
    // Order 3 between steps, order 4 at the steps: observed 3.8e−8 at most (|x| ≤ 1).
    assert!(worst <= 3.0 * rtol, "worst dense-output error {worst}");
    // Steps are not shortened to the 201 output times (observed 101 steps).
    assert!(
        solution.statistics.accepted_steps < 150,
        "{:?}",
        solution.statistics
    );
    // Outside the last step is refused.
    let mut stepper = Rodas4::new(2, tolerances(rtol, atol)).unwrap();
    stepper.reset(0.0, &x0).unwrap();
    stepper
        .integrate_to_with_jacobian(&mut Rotation, 0.5)
        .unwrap();
    let (start, end) = stepper.last_step_interval_s().unwrap();
    assert_eq!(end, 0.5);
    let mut out = [0.0; 2];
    stepper.dense_output(0.5 * (start + end), &mut out).unwrap();
    assert!(matches!(
        stepper.dense_output(start - 1e-3, &mut out),
        Err(OdeError::OutsideDenseInterval { .. })
    ));
    assert!(matches!(
        stepper.dense_output(0.6, &mut out),
        Err(OdeError::OutsideDenseInterval { .. })
    ));
    assert!(matches!(
        stepper.dense_output(0.5, &mut [0.0; 3]),
        Err(OdeError::DimensionMismatch { .. })
    ));
    stepper.dense_output(0.5, &mut out).unwrap();
    assert_eq!(out.as_slice(), stepper.state());
}

#[test]
fn stepper_stops_exactly_at_breakpoints_and_restarts() {
    let tau = 0.3;
    let slopes = vec![1.0, -3.0, 0.5, 2.0, -1.0];
    let (mut x, mut y) = (0.0, 0.0);
    for a in &slopes {
        y += x * tau + 0.5 * a * tau * tau;
        x += a * tau;
    }
    let mut system = PiecewiseInput {
        slopes,
        segment: 0,
        latest_time: f64::NEG_INFINITY,
    };
    // Through the `Stepper` trait: Jacobian by differences (exact for this linear f up to
    // rounding), so generic code can use the stiff stepper.
    let mut stepper = Rodas4::new(2, AdaptiveOptions::default()).unwrap();
    stepper.reset(0.0, &[0.0, 0.0]).unwrap();
    for k in 0..system.slopes.len() {
        system.segment = k;
        stepper.restart();
        let t_stop = (k + 1) as f64 * tau;
        stepper.integrate_to(&mut system, t_stop).unwrap();
        assert_eq!(stepper.time_s(), t_stop, "ends exactly on the breakpoint");
        assert!(system.latest_time <= t_stop, "f evaluated beyond the stop");
    }
    // Order 4 is exact for the quadratic solution of each segment; only rounding remains
    // (the difference Jacobian is exact to ~1e−8, which only perturbs zero terms here).
    assert!(
        max_abs_difference(stepper.state(), &[x, y]) <= 1e-12,
        "{:?} vs {x}, {y}",
        stepper.state()
    );
    assert_eq!(stepper.statistics().rejected_steps, 0);
}

#[test]
fn statistics_count_every_evaluation() {
    let x0 = [1.0, 0.0];
    let options = tolerances(1e-8, 1e-10);
    // Analytic Jacobian and ∂f/∂t: per attempt one LU and five evaluations of f; per step
    // one f(t, x) and one Jacobian; plus one probe for the starting step.
    let mut stepper = Rodas4::new(2, options).unwrap();
    let mut system = Counted::new(Rotation);
    stepper.reset(0.0, &x0).unwrap();
    stepper
        .integrate_to_with_jacobian(&mut system, 3.0)
        .unwrap();
    let s = stepper.statistics();
    let attempts = s.accepted_steps + s.rejected_steps;
    assert_eq!(s.function_evaluations, system.evaluations);
    assert_eq!(s.function_evaluations, 5 * attempts + s.accepted_steps + 1);
    assert_eq!(
        stepper.stiff_statistics(),
        StiffStatistics {
            jacobian_evaluations: s.accepted_steps,
            lu_decompositions: attempts,
            finite_difference_evaluations: 0,
        }
    );
    assert_eq!(system.jacobians, s.accepted_steps);
    // Through `Stepper::integrate_to`: n = 2 difference columns and one difference in t
    // per step on top.
    let mut stepper = Rodas4::new(2, options).unwrap();
    let mut system = Counted::new(Rotation);
    stepper.reset(0.0, &x0).unwrap();
    stepper.integrate_to(&mut system, 3.0).unwrap();
    let s = stepper.statistics();
    let attempts = s.accepted_steps + s.rejected_steps;
    assert_eq!(s.function_evaluations, system.evaluations);
    assert_eq!(
        s.function_evaluations,
        5 * attempts + 4 * s.accepted_steps + 1
    );
    assert_eq!(
        stepper.stiff_statistics().finite_difference_evaluations,
        3 * s.accepted_steps
    );
    assert_eq!(system.jacobians, 0);
    // A reset clears everything.
    stepper.reset(0.0, &x0).unwrap();
    assert_eq!(stepper.statistics(), Default::default());
    assert_eq!(stepper.stiff_statistics(), StiffStatistics::default());
    assert_eq!(stepper.proposed_step_s(), None);
}

#[test]
fn finite_difference_jacobian_agrees_with_the_analytic_one() {
    // Robertson (scales 1, 1e−5, 1), Van der Pol, rotation, at a few states; forward
    // differences are accurate to about √ε relative to the column's scale.
    fn compare<S: OdeJacobian + Clone>(system: S, states: &[Vec<f64>], typical: &[f64]) {
        let n = system.dimension();
        let mut wrapped =
            FiniteDifferenceJacobian::with_typical_magnitudes(system.clone(), typical).unwrap();
        let mut analytic = system;
        for x in states {
            let mut a = vec![0.0; n * n];
            let mut d = vec![0.0; n * n];
            analytic.jacobian(0.5, x, &mut a);
            wrapped.jacobian(0.5, x, &mut d);
            let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let difference = max_abs_difference(&a, &d);
            assert!(
                difference <= 1e-6 * scale,
                "at {x:?}: {difference} vs scale {scale}: {a:?} vs {d:?}"
            );
        }
        assert_eq!(wrapped.function_evaluations(), states.len() * (n + 1));
    }
    compare(
        Robertson,
        &[vec![0.9, 3e-5, 0.1], vec![0.2, 1e-6, 0.8]],
        &[1.0, 1e-5, 1.0],
    );
    compare(
        VanDerPol { mu: 1000.0 },
        &[vec![2.0, 0.0], vec![-1.5, 0.7], vec![0.1, -1300.0]],
        &[1.0, 1.0],
    );
    compare(Rotation, &[vec![1.0, 0.0], vec![-0.3, 2.0]], &[1.0, 1.0]);
    // Bad typical magnitudes are refused by name.
    assert!(matches!(
        FiniteDifferenceJacobian::with_typical_magnitudes(Rotation, &[1.0, 0.0]),
        Err(OdeError::InvalidOption {
            name: "typical_magnitude",
            ..
        })
    ));
    assert!(matches!(
        FiniteDifferenceJacobian::with_typical_magnitudes(Rotation, &[1.0]),
        Err(OdeError::DimensionMismatch { .. })
    ));
}

#[test]
fn difference_jacobians_give_the_analytic_accuracy() {
    // Van der Pol at μ = 1000 with its Jacobian by differences: the wrapper and the
    // `Stepper` route form the same J from the same f values, so they agree exactly; both
    // meet the tolerance against the analytic-Jacobian solution.
    let y0 = [2.0, 0.0];
    let t_end = 500.0;
    let (rtol, atol) = (1e-6, 1e-6);
    let options = tolerances(rtol, atol);
    let analytic =
        integrate_stiff(&mut VanDerPol { mu: 1000.0 }, 0.0, &y0, t_end, &options).unwrap();
    let mut wrapped = FiniteDifferenceJacobian::new(VanDerPol { mu: 1000.0 });
    let mut through_wrapper = Rodas4::new(2, options).unwrap();
    through_wrapper.reset(0.0, &y0).unwrap();
    through_wrapper
        .integrate_to_with_jacobian(&mut wrapped, t_end)
        .unwrap();
    let mut through_stepper = Rodas4::new(2, options).unwrap();
    through_stepper.reset(0.0, &y0).unwrap();
    through_stepper
        .integrate_to(&mut VanDerPol { mu: 1000.0 }, t_end)
        .unwrap();
    assert_eq!(through_wrapper.state(), through_stepper.state());
    // Observed 2e−6 tolerance units, with the same steps as the analytic Jacobian.
    let error = scaled_error(through_stepper.state(), &analytic.state, rtol, atol);
    assert!(error <= 0.1, "scaled error {error}");
    let wrapper_steps = through_wrapper.statistics().accepted_steps;
    assert_eq!(wrapped.function_evaluations(), 3 * wrapper_steps);
}

#[test]
fn empty_interval_and_max_step() {
    let mut stepper = Rodas4::new(2, AdaptiveOptions::default()).unwrap();
    stepper.reset(1.0, &[1.0, 0.0]).unwrap();
    stepper
        .integrate_to_with_jacobian(&mut Rotation, 1.0)
        .unwrap();
    assert_eq!(stepper.state(), &[1.0, 0.0]);
    assert_eq!(stepper.statistics(), Default::default());
    let options = AdaptiveOptions {
        max_step_s: 0.01,
        ..AdaptiveOptions::default()
    };
    let solution = integrate_stiff(&mut Riccati, 0.0, &[1.0], 1.0, &options).unwrap();
    assert!(solution.statistics.accepted_steps >= 100);
    assert!((solution.state[0] - 0.5).abs() <= 1e-8);
}

// ---------------------------------------------------------------------------------------
// Errors.

#[test]
fn bad_options_and_arguments_are_refused() {
    let bad = [
        AdaptiveOptions {
            relative_tolerance: -1.0,
            ..AdaptiveOptions::default()
        },
        AdaptiveOptions {
            absolute_tolerance: 0.0,
            ..AdaptiveOptions::default()
        },
        AdaptiveOptions {
            max_steps: 0,
            ..AdaptiveOptions::default()
        },
    ];
    let names = ["relative_tolerance", "absolute_tolerance", "max_steps"];
    for (options, expected) in bad.iter().zip(names) {
        let e = integrate_stiff(&mut Riccati, 0.0, &[1.0], 1.0, options).unwrap_err();
        assert!(
            matches!(e, OdeError::InvalidOption { name, .. } if name == expected),
            "{e}"
        );
        assert!(Rodas4::new(1, *options).is_err());
    }
    let mut stepper = Rodas4::new(2, AdaptiveOptions::default()).unwrap();
    assert_eq!(
        stepper.integrate_to_with_jacobian(&mut Rotation, 1.0),
        Err(OdeError::NotInitialized)
    );
    assert_eq!(
        stepper.fixed_step_with_jacobian(&mut Rotation, 0.1),
        Err(OdeError::NotInitialized)
    );
    assert!(matches!(
        stepper.reset(0.0, &[1.0]),
        Err(OdeError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        stepper.reset(0.0, &[1.0, f64::NAN]),
        Err(OdeError::NonFiniteInitialState { index: 1, .. })
    ));
    stepper.reset(0.0, &[1.0, 0.0]).unwrap();
    assert!(matches!(
        stepper.integrate_to_with_jacobian(&mut Riccati, 1.0),
        Err(OdeError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        stepper.integrate_to(&mut Riccati, 1.0),
        Err(OdeError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        stepper.integrate_to_with_jacobian(&mut Rotation, -1.0),
        Err(OdeError::InvalidTimeSpan { .. })
    ));
    assert!(matches!(
        stepper.integrate_to_with_jacobian(&mut Rotation, f64::NAN),
        Err(OdeError::InvalidTimeSpan { .. })
    ));
    for h in [0.0, -1.0, f64::INFINITY] {
        assert!(matches!(
            stepper.fixed_step_with_jacobian(&mut Rotation, h),
            Err(OdeError::InvalidOption { name: "step_s", .. })
        ));
    }
    assert!(matches!(
        stepper.set_absolute_tolerances(&[1e-9, -1.0]),
        Err(OdeError::InvalidOption {
            name: "absolute_tolerance",
            ..
        })
    ));
    assert!(matches!(
        stepper.set_typical_magnitudes(&[1.0, f64::NAN]),
        Err(OdeError::InvalidOption {
            name: "typical_magnitude",
            ..
        })
    ));
    assert!(matches!(
        stepper.set_typical_magnitudes(&[1.0]),
        Err(OdeError::DimensionMismatch { .. })
    ));
    let e = integrate_stiff_at(
        &mut Riccati,
        0.0,
        &[1.0],
        &[0.5, 0.2],
        &AdaptiveOptions::default(),
        |_, _| {},
    )
    .unwrap_err();
    assert!(
        matches!(e, OdeError::InvalidOutputTime { index: 1, .. }),
        "{e}"
    );
}

/// f = NaN from `bad_from_s` on (or everywhere in J when `bad_jacobian`).
struct Broken {
    bad_from_s: f64,
    bad_jacobian: bool,
}
impl OdeSystem for Broken {
    fn dimension(&self) -> usize {
        2
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let bad = if t >= self.bad_from_s { f64::NAN } else { 0.0 };
        dxdt[0] = -x[0] + bad;
        dxdt[1] = -x[1];
    }
}
impl OdeJacobian for Broken {
    fn jacobian(&mut self, _t: f64, _x: &[f64], j: &mut [f64]) {
        j.copy_from_slice(&[-1.0, 0.0, 0.0, -1.0]);
        if self.bad_jacobian {
            j[2] = f64::INFINITY;
        }
    }
    fn time_derivative(&mut self, _t: f64, _x: &[f64], dfdt: &mut [f64]) -> bool {
        dfdt.fill(0.0);
        true
    }
}

#[test]
fn non_finite_derivative_or_jacobian_is_an_error_naming_the_time() {
    let options = AdaptiveOptions::default();
    let e = integrate_stiff(
        &mut Broken {
            bad_from_s: 0.0,
            bad_jacobian: false,
        },
        0.0,
        &[1.0, 1.0],
        1.0,
        &options,
    )
    .unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteDerivative { time_s, index: 0, .. } if time_s == 0.0),
        "{e}"
    );
    // J's entry (1, 0) is infinite: a non-finite derivative of component 1.
    let e = integrate_stiff(
        &mut Broken {
            bad_from_s: f64::INFINITY,
            bad_jacobian: true,
        },
        0.25,
        &[1.0, 1.0],
        1.0,
        &options,
    )
    .unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteDerivative { time_s, index: 1, value } if time_s == 0.25 && value == f64::INFINITY),
        "{e}"
    );
    // f turns NaN at t = 0.5: the steps shrink towards it until the tolerance cannot be
    // met (or the steps run out), just before 0.5.
    let e = integrate_stiff(
        &mut Broken {
            bad_from_s: 0.5,
            bad_jacobian: false,
        },
        0.0,
        &[1.0, 1.0],
        1.0,
        &options,
    )
    .unwrap_err();
    match e {
        OdeError::StepSizeTooSmall { time_s, .. } | OdeError::MaxStepsExceeded { time_s, .. } => {
            assert!(time_s < 0.5 && time_s > 0.49, "{e}")
        }
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn singular_iteration_matrix_is_an_error_naming_the_time() {
    // J = 1e300 [[1, 1], [1, 1]]: I/(hγ) − J rounds to −J (rank one) for every step the
    // stepper can try, so the LU has a zero pivot five times in a row.
    let mut system = LinearSystem {
        n: 2,
        a: vec![1e300, 1e300, 1e300, 1e300],
    };
    let options = AdaptiveOptions {
        initial_step_s: Some(1e-3),
        ..AdaptiveOptions::default()
    };
    let e = integrate_stiff(&mut system, 2.0, &[1.0, -1.0], 3.0, &options).unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteState { time_s, step_s } if time_s == 2.0 && step_s == 1e-3 / 16.0),
        "{e}"
    );
    let mut stepper = Rodas4::new(2, options).unwrap();
    stepper.reset(2.0, &[1.0, -1.0]).unwrap();
    let e = stepper
        .fixed_step_with_jacobian(&mut system, 0.1)
        .unwrap_err();
    assert!(
        matches!(e, OdeError::NonFiniteState { time_s, .. } if time_s == 2.0),
        "{e}"
    );
    assert_eq!(stepper.state(), &[1.0, -1.0]);
}

#[test]
fn max_steps_and_min_step_are_errors() {
    let options = AdaptiveOptions {
        max_steps: 5,
        ..tolerances(1e-10, 1e-12)
    };
    let e = integrate_stiff(&mut Rotation, 0.0, &[1.0, 0.0], 10.0, &options).unwrap_err();
    assert!(
        matches!(e, OdeError::MaxStepsExceeded { max_steps: 5, target_s, time_s } if target_s == 10.0 && time_s > 0.0),
        "{e}"
    );
    let options = AdaptiveOptions {
        min_step_s: 0.5,
        max_step_s: 1.0,
        ..tolerances(1e-10, 1e-12)
    };
    let e = integrate_stiff(&mut Rotation, 0.0, &[1.0, 0.0], 10.0, &options).unwrap_err();
    assert!(
        matches!(e, OdeError::StepSizeTooSmall { min_step_s, .. } if min_step_s == 0.5),
        "{e}"
    );
}

// ---------------------------------------------------------------------------------------
// The sensitivity ∂x(t)/∂x(0) (Rodas4::set_tangent).

/// Fixed steps from x0 with the tangent on: the state and Φ(t_end) (row-major).
fn fixed_steps_with_tangent<S: OdeJacobian>(
    system: &mut S,
    x0: &[f64],
    t_end: f64,
    steps: usize,
) -> (Vec<f64>, Vec<f64>) {
    let mut stepper = Rodas4::new(x0.len(), AdaptiveOptions::default()).unwrap();
    stepper.set_tangent(true);
    stepper.reset(0.0, x0).unwrap();
    let h = t_end / steps as f64;
    for _ in 0..steps {
        stepper.fixed_step_with_jacobian(system, h).unwrap();
    }
    (
        stepper.state().to_vec(),
        stepper.tangent().unwrap().to_vec(),
    )
}

#[test]
fn tangent_of_a_linear_system_is_the_step_map_applied_to_the_identity() {
    // For x' = A x the frozen Jacobian is exact: each column of Φ is the RODAS4 map
    // applied to a unit vector, so Φ equals the states integrated from e_0 and e_1 (the
    // same operations grouped otherwise: rounding of the stages, which cancel to the
    // damped stiff component, a few hundred ε a step, so 1e−12 over 8–64 steps), and Φ
    // converges to V e^{Λt} V⁻¹ with the method's order 4 (observed 4.0 ± 0.3).
    let t = 1.0;
    let (c0, c1) = (
        stiff_linear_exact([1.0, 0.0], t),
        stiff_linear_exact([0.0, 1.0], t),
    );
    let exact = [c0[0], c1[0], c0[1], c1[1]];
    let mut errors = Vec::new();
    for n in [8, 16, 32, 64] {
        let (_, phi) = fixed_steps_with_tangent(&mut stiff_linear(), &[1.0, 0.0], t, n);
        let e0 = fixed_steps(&mut stiff_linear(), &[1.0, 0.0], t, n);
        let e1 = fixed_steps(&mut stiff_linear(), &[0.0, 1.0], t, n);
        let columns = [e0[0], e1[0], e0[1], e1[1]];
        assert!(
            max_abs_difference(&phi, &columns) < 1e-12,
            "{n} steps: Φ {phi:?} against the map's columns {columns:?}"
        );
        errors.push(max_abs_difference(&phi, &exact));
    }
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((order - 4.0).abs() < 0.3, "orders from {errors:?}");
    }
}

#[test]
fn tangent_of_a_nonlinear_system_converges_with_order_one() {
    // x' = −x², x(0) = x0: x = x0/(1 + x0 t), ∂x/∂x0 = 1/(1 + x0 t)², 1/4 at x0 = t = 1.
    // J frozen at each step's start errs by O(h) (module documentation of RODAS4's
    // tangent): the observed orders are 1.0 ± 0.1, and the error halves with h.
    let exact = [0.25];
    let (orders, errors) = observed_orders(
        |n| fixed_steps_with_tangent(&mut Riccati, &[1.0], 1.0, n).1,
        &exact,
    );
    for p in &orders {
        assert!((p - 1.0).abs() < 0.1, "orders {orders:?} from {errors:?}");
    }
    // The states are those of the stepper without the tangent, to the bit: the step-size
    // control never looks at Φ.
    let options = tolerances(1e-8, 1e-10);
    let run = |tangent: bool| {
        let mut stepper = Rodas4::new(2, options).unwrap();
        stepper.set_tangent(tangent);
        stepper.reset(0.0, &[2.0, 0.0]).unwrap();
        let mut system = VanDerPol { mu: 50.0 };
        let mut states = Vec::new();
        for k in 1..=20 {
            stepper
                .integrate_to_with_jacobian(&mut system, k as f64 * 0.5)
                .unwrap();
            states.extend_from_slice(stepper.state());
        }
        (
            states,
            stepper.statistics(),
            stepper.tangent().map(<[f64]>::to_vec),
        )
    };
    let (with, with_stats, phi) = run(true);
    let (without, without_stats, none) = run(false);
    assert_eq!(with, without);
    assert_eq!(with_stats, without_stats);
    assert!(none.is_none());
    let phi = phi.unwrap();
    assert!(phi.iter().all(|v| v.is_finite()), "{phi:?}");
    // Along Van der Pol's limit cycle the flow contracts across it (det Φ = e^{∫ tr J}
    // < 1) and keeps the direction along it: Φ is finite and not zero.
    assert!(phi.iter().any(|v| v.abs() > 1e-6), "{phi:?}");
}
