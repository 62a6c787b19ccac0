//! Closed-loop pole information (natural frequency, damping ratio).

use suspension::lqr::{closed_loop_poles, eigenvalue_poles, ClosedLoopPole};
use suspension::nalgebra::Complex;
use suspension::DMatrix;

#[test]
fn pole_of_a_known_second_order_system() {
    // s² + 2ζωn s + ωn² with ωn = 10 rad/s, ζ = 0.3: poles −3 ± j·sqrt(91).
    let wn = 10.0;
    let zeta = 0.3;
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -wn * wn, -2.0 * zeta * wn]);
    let poles = eigenvalue_poles(&a, "test").expect("poles");
    assert_eq!(poles.len(), 2);
    // Exact data: the eigenvalues of a 2 × 2 are accurate to a few ulps; 1e−13.
    assert!((poles[0].re + 3.0).abs() < 1e-13);
    assert!((poles[0].im - 91f64.sqrt()).abs() < 1e-13);
    assert!((poles[1].im + 91f64.sqrt()).abs() < 1e-13);
    for p in &poles {
        assert!((p.natural_frequency_rad_per_s - wn).abs() < 1e-13);
        assert!((p.damping_ratio - zeta).abs() < 1e-14);
        assert!((p.natural_frequency_hz() - wn / (2.0 * std::f64::consts::PI)).abs() < 1e-14);
        assert!(p.is_stable());
    }
}

#[test]
fn real_and_unstable_poles() {
    let p = ClosedLoopPole::from_eigenvalue(Complex::new(-4.0, 0.0));
    assert_eq!(p.damping_ratio, 1.0);
    assert_eq!(p.natural_frequency_rad_per_s, 4.0);
    let u = ClosedLoopPole::from_eigenvalue(Complex::new(2.0, 0.0));
    assert_eq!(u.damping_ratio, -1.0);
    assert!(!u.is_stable());
    let origin = ClosedLoopPole::from_eigenvalue(Complex::new(0.0, 0.0));
    assert_eq!(origin.damping_ratio, 0.0);
    assert!(!origin.is_stable());
    assert_eq!(u.as_complex(), Complex::new(2.0, 0.0));
}

#[test]
fn poles_sorted_by_real_part() {
    let a = DMatrix::from_diagonal(&suspension::DVector::from_column_slice(&[-1.0, -5.0, -3.0]));
    let b = DMatrix::zeros(3, 1);
    let poles = closed_loop_poles(&a, &b, &[0.0, 0.0, 0.0]).expect("poles");
    let re: Vec<f64> = poles.iter().map(|p| p.re).collect();
    assert_eq!(re, vec![-5.0, -3.0, -1.0]);
}

#[test]
fn non_finite_matrix_is_an_error() {
    let a = DMatrix::from_element(2, 2, f64::NAN);
    assert!(eigenvalue_poles(&a, "test").is_err());
}
