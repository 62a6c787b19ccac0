//! Extreme scalings of the CARE (issue 12): data anywhere in 1e±300 are solved whenever X
//! and K are representable, checked against the scalar closed form; a solution beyond the
//! double range is `NotRepresentable`; stabilisability does not depend on the units.

use suspension::riccati::{solve_care, CareError, CareMethod, CareOptions};
use suspension::DMatrix;

fn s(v: f64) -> DMatrix<f64> {
    DMatrix::from_element(1, 1, v)
}

/// The scalar closed form x = (a + √(a² + g q))/g, g = b²/r, written without overflow or
/// cancellation: √(gq) through hypot of √g·√q, and q/(√(·) − a) for a < 0. A few roundings,
/// so relative error ≤ 8ε.
fn scalar_x(a: f64, b: f64, q: f64, r: f64) -> f64 {
    let sqrt_g = b.abs() / r.sqrt();
    let root = a.hypot(sqrt_g * q.sqrt());
    if a >= 0.0 {
        (a + root) / sqrt_g / sqrt_g
    } else {
        q / (root - a)
    }
}

fn options(method: CareMethod) -> CareOptions {
    CareOptions {
        method,
        ..CareOptions::default()
    }
}

#[test]
fn scalar_care_over_three_hundred_decades_matches_the_closed_form() {
    let mut cases = Vec::new();
    for e in [-300, -200, -100, -20, 0, 20, 100, 200, 300] {
        let v = 10f64.powi(e);
        cases.push((v, 1.0, 1.0, 1.0));
        cases.push((-v, 1.0, 1.0, 1.0));
        cases.push((1.0, v, 1.0, 1.0));
        cases.push((1.0, 1.0, v, 1.0));
        cases.push((1.0, 1.0, 1.0, v));
    }
    let mut solved = 0;
    for &(a, b, q, r) in &cases {
        let x_ref = scalar_x(a, b, q, r);
        let k_ref = x_ref * b / r;
        let representable = x_ref.is_normal() && (k_ref * r / b).is_finite() && k_ref.is_normal();
        for method in [CareMethod::Direct, CareMethod::Kleinman] {
            let result = solve_care(&s(a), &s(b), &s(q), &s(r), &options(method));
            match result {
                Ok(sol) => {
                    assert!(
                        representable,
                        "{a:e} {b:e} {q:e} {r:e} {method:?}: solved {:e}",
                        sol.x[(0, 0)]
                    );
                    // The solver's X against the closed form: the sign iteration and
                    // refinement leave a few ε, the closed form 8ε; 64ε covers both.
                    let x = sol.x[(0, 0)];
                    assert!(
                        ((x - x_ref) / x_ref).abs() <= 64.0 * f64::EPSILON,
                        "{a:e} {b:e} {q:e} {r:e} {method:?}: x = {x:e}, closed form {x_ref:e}"
                    );
                    let k = sol.gain[(0, 0)];
                    assert!(
                        ((k - k_ref) / k_ref).abs() <= 64.0 * f64::EPSILON,
                        "k = {k:e}, {k_ref:e}"
                    );
                    // Every diagnostic is finite, and the backward error is at rounding
                    // level (a backward-stable solve: a few ε).
                    let d = &sol.diagnostics;
                    assert!(
                        d.relative_residual.is_finite() && d.backward_error <= 16.0 * f64::EPSILON,
                        "{d:?}"
                    );
                    assert!(d
                        .closed_loop_poles
                        .iter()
                        .all(|p| p.re < 0.0 && p.re.is_finite()));
                    for it in &d.kleinman_iterates {
                        assert!(it.gain_norm_squared.is_finite());
                    }
                    solved += 1;
                }
                Err(CareError::NotRepresentable { log10_norm, .. }) => {
                    // Either X or K is out of range, or (Kleinman) ‖K‖² is.
                    let k2 = k_ref * k_ref;
                    assert!(
                        !representable || (method == CareMethod::Kleinman && !k2.is_finite()),
                        "{a:e} {b:e} {q:e} {r:e} {method:?}: refused a representable solution"
                    );
                    assert!(log10_norm.abs() > 300.0, "{log10_norm}");
                }
                Err(e) => panic!("{a:e} {b:e} {q:e} {r:e} {method:?}: {e}"),
            }
        }
    }
    // Of 90 solves, the refused ones are b = 1e−300, 1e−200 (X ≈ 2e600, 2e400) by both
    // methods and Kleinman's ‖K‖² ≈ 4e400, 4e600 for a = 1e200, 1e300: 84 are solved.
    assert_eq!(solved, 84);
}

#[test]
fn the_issue_rows_are_solved_exactly() {
    // {"a":1,"b":1,"q":1,"r":1e300}: X = 2e300 (+1e−300), K = 2; failed "not a graph".
    let sol = solve_care(
        &s(1.0),
        &s(1.0),
        &s(1.0),
        &s(1e300),
        &CareOptions::default(),
    )
    .unwrap();
    assert!((sol.x[(0, 0)] / 2e300 - 1.0).abs() < 4.0 * f64::EPSILON);
    assert!((sol.gain[(0, 0)] - 2.0).abs() < 8.0 * f64::EPSILON);
    // Kleinman gave X = 2e300 with a NaN residual as a success.
    let k = solve_care(
        &s(1.0),
        &s(1.0),
        &s(1.0),
        &s(1e300),
        &options(CareMethod::Kleinman),
    )
    .unwrap();
    assert!(k.diagnostics.relative_residual.is_finite());
    assert!((k.x[(0, 0)] / 2e300 - 1.0).abs() < 16.0 * f64::EPSILON);
    // {"a":1e200,"b":1,"q":1,"r":1}: X = 2e200; was "not stabilisable".
    let sol = solve_care(
        &s(1e200),
        &s(1.0),
        &s(1.0),
        &s(1.0),
        &CareOptions::default(),
    )
    .unwrap();
    assert!((sol.x[(0, 0)] / 2e200 - 1.0).abs() < 4.0 * f64::EPSILON);
    // b = 1e−200 needs X ≈ 2e400: a true "not representable", not "not stabilisable".
    let e = solve_care(
        &s(1.0),
        &s(1e-200),
        &s(1.0),
        &s(1.0),
        &CareOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, CareError::NotRepresentable { quantity: "‖X‖_F", log10_norm, .. } if (log10_norm - 400.3).abs() < 0.5),
        "{e}"
    );
}

/// x' = T x with T = diag(1, t): A' = T A T⁻¹, B' = T B, Q' = T⁻ᵀ Q T⁻¹, and X = Tᵀ X' T.
fn state_scaled(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, t: f64) -> [DMatrix<f64>; 3] {
    let tm = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, t]));
    let ti = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1.0 / t]));
    [&tm * a * &ti, &tm * b, &ti * q * &ti]
}

#[test]
fn stabilisability_does_not_depend_on_the_units() {
    // The double integrator: X = [[√3, 1], [1, √3]] in closed form, Q = I, R = 1.
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    let r = DMatrix::identity(1, 1);
    let sqrt3 = 3f64.sqrt();
    let exact = DMatrix::from_row_slice(2, 2, &[sqrt3, 1.0, 1.0, sqrt3]);
    for e in [-100, -50, -20, 20, 50, 100] {
        let t = 10f64.powi(e);
        let [a_t, b_t, q_t] = state_scaled(&a, &b, &q, t);
        for method in [CareMethod::Direct, CareMethod::Kleinman] {
            match solve_care(&a_t, &b_t, &q_t, &r, &options(method)) {
                Ok(sol) => {
                    // Back to the original states: Tᵀ X' T, against the closed form. The
                    // transformation is exact for powers of ten only to rounding; the
                    // solve on data spanning 2e decades keeps normwise accuracy: 1e−12.
                    let tm = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, t]));
                    let x = tm.transpose() * &sol.x * &tm;
                    assert!(
                        (&x - &exact).norm() <= 1e-12 * exact.norm(),
                        "t = 1e{e} {method:?}: {x}"
                    );
                }
                // Never "not stabilisable": the pair is controllable in any units.
                Err(err) => assert!(
                    !matches!(err, CareError::NotStabilisable { .. }),
                    "t = 1e{e} {method:?}: {err}"
                ),
            }
        }
        // The PBH test itself, through a failure path that reaches it: the same pair with
        // B in 1e±200 units is still stabilisable (scaled B: never NotStabilisable).
        for s_b in [1e-200, 1e200] {
            let result = solve_care(&a_t, &(&b_t * s_b), &q_t, &r, &CareOptions::default());
            assert!(
                !matches!(result, Err(CareError::NotStabilisable { .. })),
                "t = 1e{e}, B·{s_b:e}"
            );
        }
    }
    // A truly unstabilisable pair is found so in every unit: the mode at +1 is not reached.
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    for t in [1e-100, 1.0, 1e100] {
        for s_b in [1e-200, 1.0, 1e200] {
            let [a_t, b_t, q_t] = state_scaled(&a, &b, &q, t);
            let err =
                solve_care(&a_t, &(&b_t * s_b), &q_t, &r, &CareOptions::default()).unwrap_err();
            assert!(
                matches!(err, CareError::NotStabilisable { re, .. } if (re - 1.0).abs() < 1e-12),
                "t = {t:e}, B·{s_b:e}: {err}"
            );
        }
    }
}

#[test]
fn a_huge_initial_gain_is_called_too_large_not_unstabilising() {
    // K0 = [1e100, 1e100] on the double integrator: A − B K0 has eigenvalues ≈ −1 and
    // −1e100; the slow one is below the rounding of the fast one (was "not stabilising").
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    let r = DMatrix::identity(1, 1);
    let opts = CareOptions {
        method: CareMethod::Kleinman,
        initial_gain: Some(DMatrix::from_row_slice(1, 2, &[1e100, 1e100])),
        ..CareOptions::default()
    };
    let err = solve_care(&a, &b, &q, &r, &opts).unwrap_err();
    assert!(
        matches!(err, CareError::InitialGainTooLarge { .. }),
        "{err}"
    );
    // A moderate gain that really does not stabilise is still called so.
    let opts = CareOptions {
        initial_gain: Some(DMatrix::from_row_slice(1, 2, &[-1.0, 1.0])),
        ..opts
    };
    let err = solve_care(&a, &b, &q, &r, &opts).unwrap_err();
    assert!(
        matches!(err, CareError::InitialGainNotStabilising { .. }),
        "{err}"
    );
}
