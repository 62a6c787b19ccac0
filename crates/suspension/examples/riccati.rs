//! Solve small continuous-time algebraic Riccati equations with [`solve_care`] and check
//! the answers by independent routes.
//!
//! ```text
//!     Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0
//! ```
//!
//! 1. The double integrator x'' = u with Q = I, R = 1, whose stabilising solution is
//!    known in closed form: X = [[√3, 1], [1, √3]], K = [1, √3], closed-loop poles
//!    −√3/2 ± j/2 (the roots of s² + √3 s + 1).
//! 2. The standard LQR of the thesis's quarter car (thesis eq 4.1–4.3), solved by the
//!    direct method and by Kleinman's iteration (thesis Appendix 3).
//!
//! For each: the solver's own relative residual, the residual recomputed here from the
//! returned X, and the closed-loop poles (eigenvalues of A − B K, rad/s).
//!
//! Run: `cargo run --release -p suspension --example riccati`

use std::error::Error;
use std::process::ExitCode;

use suspension::lqr::design;
use suspension::riccati::CareMethod;
use suspension::{solve_care, CareOptions, CareSolution, DMatrix, Study};

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// ‖Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q‖_F / ‖X‖_F, formed directly from the data.
fn residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> Result<f64, Box<dyn Error>> {
    let r_inv = r.clone().try_inverse().ok_or("R is singular")?;
    let lhs = a.transpose() * x + x * a - x * b * r_inv * b.transpose() * x + q;
    Ok(lhs.norm() / x.norm())
}

fn report(
    title: &str,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    solution: &CareSolution,
) -> Result<(), Box<dyn Error>> {
    let d = &solution.diagnostics;
    println!("{title}");
    println!(
        "  relative residual (solver):     {:.3e}",
        d.relative_residual
    );
    println!(
        "  relative residual (recomputed): {:.3e}",
        residual(a, b, q, r, &solution.x)?
    );
    println!(
        "  iterations {}, Newton refinement steps {}",
        d.iterations, d.refinement_steps
    );
    println!("  closed-loop poles (rad/s):");
    for p in &d.closed_loop_poles {
        println!("    {:>+14.6} {:>+14.6}j", p.re, p.im);
    }
    Ok(())
}

fn run() -> Result<(), Box<dyn Error>> {
    // 1. The double integrator.
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    let r = DMatrix::identity(1, 1);
    let s = solve_care(&a, &b, &q, &r, &CareOptions::default())?;
    let sqrt3 = 3.0_f64.sqrt();
    let exact = DMatrix::from_row_slice(2, 2, &[sqrt3, 1.0, 1.0, sqrt3]);
    report("Double integrator, Q = I, R = 1:", &a, &b, &q, &r, &s)?;
    println!(
        "  ‖X − X_exact‖_F / ‖X_exact‖_F = {:.3e}; K = [{:.15}, {:.15}] (exact [1, √3 = {sqrt3:.15}])",
        (&s.x - &exact).norm() / exact.norm(),
        s.gain[(0, 0)],
        s.gain[(0, 1)]
    );
    println!(
        "  exact poles: −√3/2 ± j/2 = {:+.6} ± {:.6}j",
        -sqrt3 / 2.0,
        0.5
    );
    println!();

    // 2. The thesis's standard LQR (the matrices the design builds, in its coordinates
    // x̂ = [x1 − x0, x2 − x0, x3, x4]: m, m, m/s, m/s; u in N).
    let standard = design(&Study::THESIS_RIG)?.standard;
    let (a, b, q) = (
        &standard.state_matrix,
        &standard.input_matrix,
        &standard.state_weight,
    );
    let r = DMatrix::from_element(1, 1, standard.control_weight);
    let direct = solve_care(a, b, q, &r, &CareOptions::default())?;
    report(
        "Quarter car, thesis eq 4.1-4.3, direct method:",
        a,
        b,
        q,
        &r,
        &direct,
    )?;
    let kleinman_options = CareOptions {
        method: CareMethod::Kleinman,
        ..CareOptions::default()
    };
    let kleinman = solve_care(a, b, q, &r, &kleinman_options)?;
    report("Quarter car, Kleinman's iteration:", a, b, q, &r, &kleinman)?;
    println!(
        "  ‖X_direct − X_Kleinman‖_F / ‖X_direct‖_F = {:.3e}",
        (&direct.x - &kleinman.x).norm() / direct.x.norm()
    );
    // The solver's gain is for u = −K x; the thesis writes u = +K x̂.
    let k = -&direct.gain;
    println!(
        "  thesis-sign gain K = [{:.1} N/m, {:.1} N/m, {:.1} N·s/m, {:.1} N·s/m] (thesis eq 4.3 prints [20825, −10000, 502.1, −1396])",
        k[(0, 0)],
        k[(0, 1)],
        k[(0, 2)],
        k[(0, 3)]
    );
    Ok(())
}
