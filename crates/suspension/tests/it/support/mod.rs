//! Shared helpers of the integration tests: a seeded generator (so every "random" case is
//! reproducible), residual norms and error measures computed independently of the
//! library, and fixtures shared by several areas. The fixtures of one area live in its
//! submodule: `hydraulic` (the rig model), `lqr` (printed-digit assertions and the RK4
//! cost quadrature), `properties` (the reliability checks shared with the fuzz targets),
//! `road` (the sampling error of a Welch estimate).

pub mod hydraulic;
pub mod lqr;
pub mod properties;
pub mod road;

use suspension::ode::OdeSystem;
use suspension::quarter_car::QuarterCar;
use suspension::DMatrix;

/// xorshift64* (Vigna 2016): deterministic, seedable, no dependency (deliberately not the
/// library's `random::Rng`, so the tests' inputs do not depend on the code under test).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform on [lo, hi).
    pub fn uniform_in(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    /// Uniform on [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        self.uniform_in(-1.0, 1.0)
    }
    pub fn matrix(&mut self, rows: usize, cols: usize) -> DMatrix<f64> {
        DMatrix::from_fn(rows, cols, |_, _| self.uniform())
    }
}

/// ‖AᵀX + XA − XBR⁻¹BᵀX + Q‖_F / ‖X‖_F with R⁻¹ by a plain inverse (independent of the
/// library's Cholesky route).
pub fn care_relative_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let rinv = r.clone().try_inverse().expect("R invertible");
    let res = a.transpose() * x + x * a - x * b * rinv * b.transpose() * x + q;
    res.norm() / x.norm()
}

/// max_i |a_i − b_i|.
pub fn max_abs_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

/// The mixed error of the tolerance norm: max_i |x_i − exact_i| / (atol + rtol |exact_i|).
pub fn scaled_error(x: &[f64], exact: &[f64], rtol: f64, atol: f64) -> f64 {
    x.iter()
        .zip(exact)
        .map(|(x, e)| (x - e).abs() / (atol + rtol * e.abs()))
        .fold(0.0, f64::max)
}

/// x' = a_k (constant on segment k = [k τ, (k+1) τ)), y' = x: a piecewise-constant input
/// the caller switches at each breakpoint (`segment`). y is piecewise quadratic.
/// `latest_time` records the latest time f was evaluated at, to check that an integrator
/// stopping at a breakpoint never looks past it.
pub struct PiecewiseInput {
    pub slopes: Vec<f64>,
    pub segment: usize,
    pub latest_time: f64,
}

impl OdeSystem for PiecewiseInput {
    fn dimension(&self) -> usize {
        2
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.latest_time = self.latest_time.max(t);
        dxdt[0] = self.slopes[self.segment];
        dxdt[1] = x[0];
    }
}

/// The passive car's state matrix in physical coordinates [x1, x2, x3, x4] (road input
/// excluded), assembled by hand from the equations of motion with damper `cs` (N·s/m).
pub fn passive_state_matrix(car: &QuarterCar, cs: f64) -> DMatrix<f64> {
    let (m1, m2, ks, kt) = (
        car.axle_mass,
        car.body_mass,
        car.spring_stiffness,
        car.tyre_stiffness,
    );
    DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0,
            0.0,
            1.0,
            0.0, //
            0.0,
            0.0,
            0.0,
            1.0, //
            -(kt + ks) / m1,
            ks / m1,
            -cs / m1,
            cs / m1, //
            ks / m2,
            -ks / m2,
            cs / m2,
            -cs / m2,
        ],
    )
}
