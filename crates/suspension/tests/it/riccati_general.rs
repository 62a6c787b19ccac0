//! The generalised CARE (descriptor E, cross term S) by reduction to the standard one:
//! its residual recomputed here from the caller's data, scipy's solution hard-coded, the
//! identity with `solve_care` when E and S are absent, exact scaling identities, and the
//! refusal of a singular or ill-conditioned E.

use suspension::riccati::carex::{example, test_set};
use suspension::riccati::general::{
    solve_care_general, GeneralCareError, MAX_DESCRIPTOR_CONDITION,
};
use suspension::riccati::{solve_care, CareOptions};
use suspension::DMatrix;

/// The test's descriptor: I + 0.1·((i + 2j) mod 5 − 2)/n (κ₁ ≈ 1.3 for these sizes).
fn e_of(n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| {
        let t = 0.1 * ((((i + 2 * j) % 5) as f64) - 2.0) / n as f64;
        if i == j {
            1.0 + t
        } else {
            t
        }
    })
}

/// The test's cross term: 0.1·((i + j) mod 3 − 1).
fn s_of(n: usize, m: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, m, |i, j| 0.1 * ((((i + j) % 3) as f64) - 1.0))
}

/// ‖AᵀXE + EᵀXA − (EᵀXB + S)R⁻¹(BᵀXE + Sᵀ) + Q‖_F / ‖X‖_F, written out independently of
/// the library (R⁻¹ by LU).
fn residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    e: &DMatrix<f64>,
    s: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let g = e.transpose() * x * b + s;
    let r_inv = r.clone().try_inverse().unwrap();
    let res = a.transpose() * x * e + e.transpose() * x * a - &g * r_inv * g.transpose() + q;
    res.norm() / x.norm()
}

#[test]
fn without_e_and_s_it_is_solve_care_bit_for_bit() {
    for ex in test_set().into_iter().filter(|e| e.n() <= 64) {
        let o = CareOptions::default();
        let (Ok(g), Ok(s)) = (
            solve_care_general(&ex.a, &ex.b, &ex.q, &ex.r, None, None, &o),
            solve_care(&ex.a, &ex.b, &ex.q, &ex.r, &o),
        ) else {
            continue;
        };
        assert_eq!(g.x, s.x, "CAREX {}", ex.id);
        assert_eq!(g.gain, s.gain, "CAREX {}", ex.id);
        assert_eq!(g.descriptor_condition, None);
    }
}

#[test]
fn carex_1_3_with_e_and_s_equals_scipy() {
    // scipy 1.17.1, scipy.linalg.solve_continuous_are(a, b, q, r, e=e_of(4), s=s_of(4, 2),
    // balanced=False) on CAREX 1.3. (With balanced=True scipy 1.17.1 returns an X whose
    // residual is 0.11 for a nonsymmetric E: its pencil balancing is wrong there, so the
    // unbalanced solution, residual 2e-15, is the reference.)
    let scipy = DMatrix::from_row_slice(
        4,
        4,
        &[
            1.562873373851386,
            1.0044538659498692,
            0.5523703769004409,
            -1.8841363229737746,
            1.0044538659498692,
            0.9452732519874174,
            0.42133161533466795,
            -1.1924601122522227,
            0.5523703769004409,
            0.42133161533466795,
            0.45168184979350934,
            -1.3514508710942794,
            -1.8841363229737746,
            -1.1924601122522227,
            -1.3514508710942794,
            4.544895762730211,
        ],
    );
    let ex = example("1.3", None, None).unwrap();
    let (e, s) = (e_of(4), s_of(4, 2));
    let sol = solve_care_general(
        &ex.a,
        &ex.b,
        &ex.q,
        &ex.r,
        Some(&e),
        Some(&s),
        &CareOptions::default(),
    )
    .unwrap();
    // Both are backward stable on a problem with κ(E) ≈ 1.3 and a well-conditioned CARE
    // (the two solutions agree to 5e-16 relative): 1e-13 leaves room for ~500 ulps.
    let rel = (&sol.x - &scipy).norm() / scipy.norm();
    assert!(rel < 1e-13, "‖X − X_scipy‖/‖X_scipy‖ = {rel:e}");
    assert!(residual(&ex.a, &ex.b, &ex.q, &ex.r, &e, &s, &sol.x) < 1e-14);
    // K = R⁻¹(BᵀXE + Sᵀ) from the returned X.
    let k = ex.r.clone().try_inverse().unwrap() * (ex.b.transpose() * &sol.x * &e + s.transpose());
    assert!((&sol.gain - k).norm() / sol.gain.norm() < 1e-14);
}

#[test]
fn carex_set_with_e_and_s_solves_the_generalised_equation() {
    // Every example of n ≤ 64 whose reduced CARE has a stabilising solution: the residual
    // of the generalised equation, recomputed here, at the level of the reduced solve
    // (the reduction by E⁻¹ with κ₁(E) ≈ 1.3 adds a few ulps), and a stable closed loop.
    let mut solved = 0;
    let mut tried = 0;
    for ex in test_set().into_iter().filter(|e| e.n() <= 64) {
        let (n, m) = (ex.n(), ex.m());
        for (e, s) in [
            (Some(e_of(n)), None),
            (None, Some(s_of(n, m))),
            (Some(e_of(n)), Some(s_of(n, m))),
        ] {
            tried += 1;
            let Ok(sol) = solve_care_general(
                &ex.a,
                &ex.b,
                &ex.q,
                &ex.r,
                e.as_ref(),
                s.as_ref(),
                &CareOptions::default(),
            ) else {
                continue;
            };
            solved += 1;
            let e = e.unwrap_or_else(|| DMatrix::identity(n, n));
            let s = s.unwrap_or_else(|| DMatrix::zeros(n, m));
            let own = residual(&ex.a, &ex.b, &ex.q, &ex.r, &e, &s, &sol.x);
            // The library's figure (quadratic term through R's Cholesky factor) and ours
            // (R⁻¹ by LU) are both evaluations of the same residual; they differ by the
            // evaluation's own rounding, ε‖G R⁻¹ Gᵀ‖/‖X‖, which is 1e−8 for CAREX 2.2
            // (r = 1e−8), so each is checked against the bound rather than the other.
            assert!(sol.relative_residual < 1e-6, "CAREX {}", ex.id);
            // CAREX 2.2 at r = 1e−8 has ‖G‖ = 1e8 and reaches 1e−7 in either evaluation;
            // the others are at 1.4e−9 or below (measured), the ill-conditioned 2.6 at 1e6
            // the largest.
            let bound = if ex.id == "2.2" { 1e-6 } else { 1e-8 };
            assert!(
                own < bound,
                "CAREX {} {:?}: residual {own:e}",
                ex.id,
                ex.parameter
            );
            assert!(sol
                .reduced
                .diagnostics
                .closed_loop_poles
                .iter()
                .all(|p| p.re < 0.0));
        }
    }
    // 24 examples of n ≤ 64, three combinations each. 60 of the 72 are solved (measured);
    // the other 12 (CAREX 1.6, 2.4 at 1e−7, 2.8 at 1e−6, 2.9 and 3.2 with S; 2.5 at 1e−2
    // and 1e−4 with E) are refused with Hamiltonian eigenvalues on the imaginary axis
    // (Q − SR⁻¹Sᵀ indefinite with r ≪ 1, or E moving a weakly damped mode); scipy 1.17.1
    // refuses 11 of those 12 as well.
    assert_eq!(tried, 72, "the test set changed");
    assert!(solved >= 60, "only {solved} of {tried} solved");
}

#[test]
fn scalar_closed_form_and_power_of_two_descriptor() {
    let m = |v: f64| DMatrix::from_element(1, 1, v);
    // 2·a·x·e − (e·x·b + s)²/r + q = 0, a = −1, b = 2, q = 5, r = 4, e = 3, s = 1:
    // −6x − (6x + 1)²/4 + 5 = 0 → 36x² + 36x − 19 = 0, stabilising root (closed loop
    // (a − bK)/e < 0) x = (−36 + √(36² + 4·36·19))/72.
    let x = (-36.0 + (36.0f64 * 36.0 + 4.0 * 36.0 * 19.0).sqrt()) / 72.0;
    let sol = solve_care_general(
        &m(-1.0),
        &m(2.0),
        &m(5.0),
        &m(4.0),
        Some(&m(3.0)),
        Some(&m(1.0)),
        &CareOptions::default(),
    )
    .unwrap();
    assert!((sol.x[(0, 0)] - x).abs() < 4.0 * f64::EPSILON * x);
    assert!((sol.gain[(0, 0)] - (6.0 * x + 1.0) / 4.0).abs() < 8.0 * f64::EPSILON);
    // E = 2I: X(E) = X(A/2, B/2)/4 (Y = EᵀXE = 4X solves the CARE of E⁻¹A, E⁻¹B), and
    // halving is exact, so the two routes agree to the reduced solve's rounding.
    let ex = example("1.4", None, None).unwrap();
    let two = DMatrix::identity(ex.n(), ex.n()) * 2.0;
    let g = solve_care_general(
        &ex.a,
        &ex.b,
        &ex.q,
        &ex.r,
        Some(&two),
        None,
        &Default::default(),
    )
    .unwrap();
    let s = solve_care(
        &(&ex.a * 0.5),
        &(&ex.b * 0.5),
        &ex.q,
        &ex.r,
        &Default::default(),
    )
    .unwrap();
    assert_eq!(g.x, &s.x * 0.25);
    assert_eq!(g.descriptor_condition, Some(1.0));
}

#[test]
fn singular_or_ill_conditioned_e_is_refused() {
    let ex = example("1.1", None, None).unwrap();
    let singular = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
    let err = solve_care_general(
        &ex.a,
        &ex.b,
        &ex.q,
        &ex.r,
        Some(&singular),
        None,
        &Default::default(),
    )
    .unwrap_err();
    assert!(
        matches!(err, GeneralCareError::SingularDescriptor { condition, .. } if condition.is_infinite())
    );
    let bad = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1e-13]);
    let err = solve_care_general(
        &ex.a,
        &ex.b,
        &ex.q,
        &ex.r,
        Some(&bad),
        None,
        &Default::default(),
    )
    .unwrap_err();
    match err {
        GeneralCareError::SingularDescriptor { condition, limit } => {
            assert_eq!(limit, MAX_DESCRIPTOR_CONDITION);
            assert!((condition - 1e13).abs() < 1e-3 * 1e13, "{condition:e}");
        }
        other => panic!("{other}"),
    }
    // A wrong shape or a NaN in E or S names the matrix.
    let e3 = DMatrix::identity(3, 3);
    let msg = solve_care_general(
        &ex.a,
        &ex.b,
        &ex.q,
        &ex.r,
        Some(&e3),
        None,
        &Default::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(msg.contains("E is 3×3"), "{msg}");
    let s_nan = DMatrix::from_element(2, 1, f64::NAN);
    let msg = solve_care_general(
        &ex.a,
        &ex.b,
        &ex.q,
        &ex.r,
        None,
        Some(&s_nan),
        &Default::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(msg.contains("S[0][0]"), "{msg}");
}
