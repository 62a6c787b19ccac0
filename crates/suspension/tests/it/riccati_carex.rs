//! The CARE solver on the CAREX benchmark collection (Abels & Benner, SLICOT Working
//! Note 1999-14), against the reference residuals of scipy and SLICOT SB02MD in
//! `tests/data/carex_reference.tsv` (produced by `tools/carex_reference.py`), and unit
//! tests of the `riccati::carex` module itself.
//!
//! Run `cargo test --release -p suspension --test it riccati_carex -- --nocapture` to see
//! the table of residuals.

use std::collections::BTreeSet;

use suspension::riccati::carex::{
    example, imaginary_axis_case, parse_fortran_data, parse_fortran_real, test_set, CarexError,
    CarexExample, IDS, NOT_INCLUDED,
};
use suspension::riccati::{solve_care, CareError, CareOptions};
use suspension::{Complex, DMatrix};

const REFERENCE_TSV: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/carex_reference.tsv"
));

/// Unit roundoff of IEEE double precision, 2⁻⁵³.
const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// Floor of the residual bound: below it, residuals are at the level of the rounding
/// errors of evaluating them, and differences between solvers are noise.
const RESIDUAL_FLOOR: f64 = 1e-14;

// ---------------------------------------------------------------------------------------
// The reference table.

/// One row of `carex_reference.tsv`.
#[derive(Debug, Clone)]
struct Reference {
    id: String,
    parameter: Option<f64>,
    n: usize,
    m: usize,
    /// Relative residual of scipy.linalg.solve_continuous_are (+∞ when it failed).
    scipy: f64,
    /// Relative residual of SLICOT SB02MD (+∞ when it failed).
    sb02md: f64,
    /// First-order relative condition estimate of the CARE (NaN where not computed).
    condition: f64,
    /// ‖X − X_exact‖_F/‖X_exact‖_F of scipy and SB02MD (NaN without closed form).
    scipy_error: f64,
    sb02md_error: f64,
}

impl Reference {
    /// The residual our solver has to reach: the better of the two references, but not
    /// below [`RESIDUAL_FLOOR`]; when both references failed, the floor itself.
    fn residual_bound(&self) -> f64 {
        let best = self.scipy.min(self.sb02md);
        if best.is_finite() {
            best.max(RESIDUAL_FLOOR)
        } else {
            RESIDUAL_FLOOR
        }
    }
}

/// A residual entry: a number, or +∞ for `nan`/`fail` (the solver raised).
fn residual_entry(s: &str) -> f64 {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => v,
        _ => f64::INFINITY,
    }
}

/// Any other numeric entry: a number, NaN where absent.
fn number_entry(s: &str) -> f64 {
    s.parse::<f64>().unwrap_or(f64::NAN)
}

fn parse_reference() -> Vec<Reference> {
    let mut lines = REFERENCE_TSV
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .expect("carex_reference.tsv has a header")
        .split('\t')
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("carex_reference.tsv has no column {name:?}"))
    };
    let (c_id, c_par, c_n, c_m) = (col("id"), col("parameter"), col("n"), col("m"));
    let (c_sc, c_sb) = (col("scipy_residual"), col("sb02md_residual"));
    let (c_cond, c_sce, c_sbe) = (col("condition"), col("scipy_error"), col("sb02md_error"));
    lines
        .map(|line| {
            let f: Vec<&str> = line.split('\t').collect();
            assert_eq!(f.len(), header.len(), "malformed TSV row {line:?}");
            Reference {
                id: f[c_id].to_string(),
                parameter: match f[c_par] {
                    "-" => None,
                    p => Some(p.parse().expect("parameter is a number or -")),
                },
                n: f[c_n].parse().expect("n is an integer"),
                m: f[c_m].parse().expect("m is an integer"),
                scipy: residual_entry(f[c_sc]),
                sb02md: residual_entry(f[c_sb]),
                condition: number_entry(f[c_cond]),
                scipy_error: number_entry(f[c_sce]),
                sb02md_error: number_entry(f[c_sbe]),
            }
        })
        .collect()
}

fn find_reference<'a>(refs: &'a [Reference], e: &CarexExample) -> Option<&'a Reference> {
    refs.iter()
        .find(|r| r.id == e.id && r.parameter == e.parameter && r.n == e.n())
}

fn label(e: &CarexExample) -> String {
    match e.parameter {
        Some(p) => format!("{} (p = {p:e}, n = {})", e.id, e.n()),
        None => format!("{} (n = {})", e.id, e.n()),
    }
}

// ---------------------------------------------------------------------------------------
// Independent checks (not relying on the solver's own diagnostics).

fn g_matrix(e: &CarexExample) -> DMatrix<f64> {
    let rinv_bt =
        e.r.clone()
            .cholesky()
            .expect("R is symmetric positive definite")
            .solve(&e.b.transpose());
    &e.b * rinv_bt
}

/// ‖AᵀX + XA − XGX + Q‖_F / ‖X‖_F, and the rounding level of evaluating it,
/// u·(2‖A‖‖X‖ + ‖G‖‖X‖² + ‖Q‖)/‖X‖.
fn residual(e: &CarexExample, x: &DMatrix<f64>) -> (f64, f64) {
    let g = g_matrix(e);
    let res = e.a.transpose() * x + x * &e.a - x * &g * x + &e.q;
    let nx = x.norm();
    let scale = (2.0 * e.a.norm() * nx + g.norm() * nx * nx + e.q.norm()) / nx;
    (res.norm() / nx, UNIT_ROUNDOFF * scale)
}

/// `value > bound`, counting NaN as exceeding.
fn exceeds(value: f64, bound: f64) -> bool {
    value.is_nan() || value > bound
}

/// Re p ≥ 0, counting NaN as not stable.
fn not_in_left_half_plane(p: &Complex<f64>) -> bool {
    p.re.is_nan() || p.re >= 0.0
}

fn eigenvalues(m: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    // nalgebra's Francis iteration, independent of the solver's pole computation (faer).
    // Its deflation test at ε can stall on the badly scaled closed loop of CAREX 1.6; a
    // deflation threshold of 64ε still resolves eigenvalues far better than the stability
    // margins checked here.
    nalgebra::linalg::Schur::try_new(m.clone(), f64::EPSILON, 100_000)
        .or_else(|| nalgebra::linalg::Schur::try_new(m.clone(), 64.0 * f64::EPSILON, 100_000))
        .map(|s| s.complex_eigenvalues().iter().copied().collect())
}

// ---------------------------------------------------------------------------------------
// The solver on the collection.

/// Every test-set example: (a) the solver's relative residual is at most the better of
/// scipy's and SB02MD's (not below 1e−14), (b) the closed loop is stable, (c) where a
/// closed-form solution exists, the forward error is within the condition-based bound.
/// All failures are collected and reported together.
#[test]
fn solver_matches_or_beats_the_references_on_carex() {
    let refs = parse_reference();
    let mut failures: Vec<String> = Vec::new();
    let mut table = vec![format!(
        "{:<5} {:>10} {:>4} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}  status",
        "id", "parameter", "n", "ours", "scipy", "sb02md", "bound", "x_error", "x_bound"
    )];
    for e in test_set() {
        let name = label(&e);
        let Some(r) = find_reference(&refs, &e) else {
            failures.push(format!(
                "{name}: no row in tests/data/carex_reference.tsv; rerun tools/carex_reference.py"
            ));
            continue;
        };
        if r.m != e.m() {
            failures.push(format!(
                "{name}: the TSV row has m = {}, the example m = {}; rerun tools/carex_reference.py",
                r.m,
                e.m()
            ));
        }
        let bound = r.residual_bound();
        let parameter = e.parameter.map_or("-".to_string(), |p| format!("{p:e}"));
        let mut problems: Vec<String> = Vec::new();
        let (mut ours, mut x_error, mut x_bound) = (f64::NAN, f64::NAN, f64::NAN);
        match solve_care(&e.a, &e.b, &e.q, &e.r, &CareOptions::default()) {
            Err(err) => problems.push(format!("solve_care failed: {err}")),
            Ok(sol) => {
                ours = sol.diagnostics.relative_residual;
                // (a) residual, as the solver reports it ...
                if exceeds(ours, bound) {
                    problems.push(format!(
                        "relative residual {ours:e} > bound {bound:e} (scipy {:e}, SB02MD {:e})",
                        r.scipy, r.sb02md
                    ));
                }
                // ... and recomputed here, allowing for the rounding errors of evaluating
                // it (so a misreported residual is caught, not evaluation noise).
                let (recomputed, level) = residual(&e, &sol.x);
                let allowed = (10.0 * bound).max(100.0 * level);
                if exceeds(recomputed, allowed) {
                    problems.push(format!(
                        "recomputed relative residual {recomputed:e} > {allowed:e} (reported {ours:e})"
                    ));
                }
                // (b) closed-loop stability: the reported poles, and an independent
                // eigenvalue computation of A − B K.
                let poles = &sol.diagnostics.closed_loop_poles;
                if poles.len() != e.n() {
                    problems.push(format!(
                        "{} closed-loop poles reported, expected {}",
                        poles.len(),
                        e.n()
                    ));
                }
                if let Some(p) = poles.iter().find(|p| not_in_left_half_plane(p)) {
                    problems.push(format!("reported closed-loop pole {p} has Re ≥ 0"));
                }
                let closed_loop = &e.a - &e.b * &sol.gain;
                match eigenvalues(&closed_loop) {
                    None => problems.push("eigenvalues of A − B K did not converge".into()),
                    Some(ev) => {
                        if let Some(p) = ev.iter().find(|p| not_in_left_half_plane(p)) {
                            problems.push(format!("eigenvalue {p} of A − B K has Re ≥ 0"));
                        }
                    }
                }
                // (c) forward error against the closed-form solution.
                if let Some(x_exact) = &e.exact_solution {
                    x_error = (&sol.x - x_exact).norm() / x_exact.norm();
                    // First-order perturbation theory of the CARE (Byers 1985; Kenney &
                    // Hewer 1990): relative perturbations δ of the data change X by at
                    // most κ·δ (relative), κ the condition estimate of the TSV. The data
                    // and X_exact are formed in floating point (δ ≈ u), and a backward
                    // stable solver perturbs the data by a modest multiple of n·u; so
                    // 10·n·κ·u bounds the error any accurate solver should meet. (scipy
                    // and SB02MD meet it except where they are not backward stable, e.g.
                    // scipy on the badly scaled 2.6 and on 2.1.)
                    if r.condition.is_finite() {
                        x_bound = 10.0 * e.n() as f64 * r.condition * UNIT_ROUNDOFF;
                        if exceeds(x_error, x_bound) {
                            problems.push(format!(
                                "‖X − X_exact‖/‖X_exact‖ = {x_error:e} > 10·n·κ·u = {x_bound:e} (κ = {:e}; scipy {:e}, SB02MD {:e})",
                                r.condition, r.scipy_error, r.sb02md_error
                            ));
                        }
                    } else {
                        problems.push(
                            "no condition estimate in the TSV for an example with a closed-form solution"
                                .into(),
                        );
                    }
                }
            }
        }
        table.push(format!(
            "{:<5} {:>10} {:>4} {:>12.3e} {:>12.3e} {:>12.3e} {:>12.3e} {:>12.3e} {:>12.3e}  {}",
            e.id,
            parameter,
            e.n(),
            ours,
            r.scipy,
            r.sb02md,
            bound,
            x_error,
            x_bound,
            if problems.is_empty() { "ok" } else { "FAIL" }
        ));
        failures.extend(problems.into_iter().map(|p| format!("{name}: {p}")));
    }
    eprintln!("CAREX: relative residuals ‖AᵀX + XA − XBR⁻¹BᵀX + Q‖_F/‖X‖_F");
    for line in &table {
        eprintln!("{line}");
    }
    assert!(
        failures.is_empty(),
        "{} CAREX check(s) failed:\n  {}",
        failures.len(),
        failures.join("\n  ")
    );
}

/// Example 2.5 with ε = 0: Hamiltonian eigenvalues ±i on the imaginary axis, so there is
/// no stabilising solution and the solver must say so.
#[test]
fn imaginary_axis_case_is_reported() {
    let e = imaginary_axis_case();
    let result = solve_care(&e.a, &e.b, &e.q, &e.r, &CareOptions::default());
    assert!(
        matches!(result, Err(CareError::ImaginaryAxisEigenvalues { .. })),
        "expected Err(ImaginaryAxisEigenvalues), got {:?}",
        result.map(|s| s.diagnostics.closed_loop_poles)
    );
}

// ---------------------------------------------------------------------------------------
// The riccati::carex module.

/// (id, parameter, size) → (n, m) for every included example at its defaults and some
/// non-default sizes.
#[test]
fn every_example_has_the_dimensions_of_the_note() {
    let cases: &[(&str, Option<usize>, usize, usize)] = &[
        ("1.1", None, 2, 1),
        ("1.2", None, 2, 1),
        ("1.3", None, 4, 2),
        ("1.4", None, 8, 2),
        ("1.5", None, 9, 3),
        ("1.6", None, 30, 3),
        ("2.1", None, 2, 1),
        ("2.2", None, 2, 2),
        ("2.3", None, 2, 1),
        ("2.4", None, 2, 2),
        ("2.5", None, 2, 1),
        ("2.6", None, 3, 3),
        ("2.7", None, 4, 1),
        ("2.8", None, 4, 1),
        ("2.9", None, 55, 2),
        ("2.9", Some(55), 55, 2),
        ("3.1", None, 39, 20),
        ("3.1", Some(5), 9, 5),
        ("3.2", None, 64, 64),
        ("3.2", Some(10), 10, 10),
        ("4.1", None, 21, 1),
        ("4.1", Some(5), 5, 1),
        ("4.2", None, 100, 1),
        ("4.2", Some(7), 7, 1),
        ("4.3", None, 60, 2),
        ("4.3", Some(4), 8, 2),
        ("4.4", None, 421, 211),
        ("4.4", Some(211), 421, 211),
    ];
    let covered: BTreeSet<&str> = cases.iter().map(|c| c.0).collect();
    assert_eq!(covered, IDS.iter().copied().collect::<BTreeSet<_>>());
    let with_exact: BTreeSet<&str> = ["1.1", "1.2", "2.1", "2.3", "2.4", "2.5", "2.6", "3.2"]
        .into_iter()
        .collect();
    for &(id, size, n, m) in cases {
        let e = example(id, None, size).unwrap_or_else(|err| panic!("{id}: {err}"));
        assert_eq!(e.id, id);
        assert!(!e.title.is_empty());
        assert_eq!((e.a.nrows(), e.a.ncols()), (n, n), "{id}: A");
        assert_eq!((e.b.nrows(), e.b.ncols()), (n, m), "{id}: B");
        assert_eq!((e.q.nrows(), e.q.ncols()), (n, n), "{id}: Q");
        assert_eq!((e.r.nrows(), e.r.ncols()), (m, m), "{id}: R");
        assert_eq!((e.n(), e.m()), (n, m));
        for (what, mat) in [("A", &e.a), ("B", &e.b), ("Q", &e.q), ("R", &e.r)] {
            assert!(mat.iter().all(|v| v.is_finite()), "{id}: {what} not finite");
        }
        assert!(
            (&e.q - e.q.transpose()).norm() <= 1e-15 * e.q.norm(),
            "{id}: Q not symmetric"
        );
        assert_eq!(e.r, e.r.transpose(), "{id}: R not symmetric");
        assert!(
            e.r.clone().cholesky().is_some(),
            "{id}: R not positive definite"
        );
        assert_eq!(e.exact_solution.is_some(), with_exact.contains(id), "{id}");
        if let Some(x) = &e.exact_solution {
            assert_eq!((x.nrows(), x.ncols()), (n, n));
            assert!((x - x.transpose()).norm() <= 1e-15 * x.norm(), "{id}: X");
        }
    }
}

/// The closed-form solutions solve their CARE (to the rounding level of evaluating the
/// residual, scaled by a generous factor) and, except for 2.5 with ε = 0, stabilise it.
#[test]
fn closed_form_solutions_solve_the_care_and_stabilise() {
    let mut examples: Vec<CarexExample> = test_set()
        .into_iter()
        .filter(|e| e.exact_solution.is_some())
        .collect();
    examples.push(example("2.3", Some(1.0), None).unwrap());
    examples.push(example("2.6", Some(1.0), None).unwrap());
    examples.push(example("3.2", None, Some(7)).unwrap());
    for e in &examples {
        let x = e.exact_solution.as_ref().unwrap();
        let (res, level) = residual(e, x);
        assert!(
            res <= 1e3 * level,
            "{}: relative residual of X_exact {res:e} (rounding level {level:e})",
            label(e)
        );
        let ev = eigenvalues(&(&e.a - g_matrix(e) * x)).unwrap();
        assert!(ev.iter().all(|p| p.re < 0.0), "{}: {ev:?}", label(e));
    }
    // ε = 0: X = [[2, 1], [1, 1]] still solves the CARE, with closed-loop poles ±i.
    let e = imaginary_axis_case();
    let x = e.exact_solution.as_ref().unwrap();
    assert_eq!(residual(&e, x).0, 0.0);
    let ev = eigenvalues(&(&e.a - g_matrix(&e) * x)).unwrap();
    for p in ev {
        assert!(
            p.re.abs() < 1e-14 && (p.im.abs() - 1.0).abs() < 1e-14,
            "{p}"
        );
    }
}

#[test]
fn test_set_holds_the_hard_cases() {
    let set = test_set();
    let has = |id: &str, p: Option<f64>, n: usize| {
        set.iter()
            .any(|e| e.id == id && e.parameter == p && e.n() == n)
    };
    assert!(has("2.1", Some(1e-6), 2));
    assert!(has("2.1", Some(1e-3), 2));
    assert!(has("2.3", Some(1e6), 2));
    assert!(has("2.6", Some(1e6), 3));
    assert!(has("2.6", Some(1e3), 3));
    assert!(has("2.7", Some(1e-6), 4));
    assert!(has("4.1", Some(1.0), 21));
    assert!(has("4.2", Some(0.01), 200));
    assert!(has("4.3", Some(4.0), 200));
    assert!(has("2.9", Some(1.0), 55));
    assert!(has("4.4", None, 421));
    // 2.5 only with ε > 0; ε = 0 is the separate imaginary-axis case.
    assert!(set.iter().any(|e| e.id == "2.5"));
    assert!(set
        .iter()
        .filter(|e| e.id == "2.5")
        .all(|e| e.parameter.unwrap() > 0.0));
    assert_eq!(imaginary_axis_case().parameter, Some(0.0));
    // Every included id appears.
    let ids: BTreeSet<&str> = set.iter().map(|e| e.id).collect();
    assert_eq!(ids, IDS.iter().copied().collect::<BTreeSet<_>>());
    // The reference table has a row for every example of the set.
    let refs = parse_reference();
    for e in &set {
        assert!(find_reference(&refs, e).is_some(), "{}", label(e));
    }
}

#[test]
fn data_file_examples_read_the_slicot_files() {
    // First rows of BB01103.dat (L-1011): A row 2 = [0, −1.89, 0.39, −5.53].
    let e = example("1.3", None, None).unwrap();
    assert_eq!(e.a[(1, 1)], -1.89);
    assert_eq!(e.a[(1, 2)], 0.39);
    assert_eq!(e.a[(1, 3)], -5.53);
    assert_eq!(e.a[(3, 0)], 0.034);
    // 1.5 (ammonia reactor): Q = I.
    let e = example("1.5", None, None).unwrap();
    assert_eq!(e.q, DMatrix::identity(9, 9));
    // 1.6 (J-100): Q = CᵀC has rank ≤ 5.
    let e = example("1.6", None, None).unwrap();
    let sv = e.q.clone().singular_values();
    let rank = sv.iter().filter(|s| **s > 1e-12 * sv.max()).count();
    assert!(rank <= 5, "rank(Q) = {rank}");
}

#[test]
fn example_2_9_reads_bb01209_as_bb01ad() {
    // BB012091.dat (optimal state feedback): first 2 × 2 block, row-major.
    let e = example("2.9", None, None).unwrap();
    assert_eq!(e.parameter, Some(1.0));
    assert_eq!(e.a[(0, 0)], 0.1015);
    assert_eq!(e.a[(0, 1)], -19.77);
    assert_eq!(e.a[(1, 0)], 19.77);
    // The constant of BB01AD, and the one entry written without exponent letter
    // (0.12317-02, row 5, column 51).
    assert_eq!(e.a[(28, 28)], -5.301);
    assert_eq!(e.a[(4, 50)], 0.0012317);
    // Rows 46–55 have entries in columns 46–55 only.
    assert_eq!(e.a[(46, 44)], 0.0);
    assert_eq!(e.a[(45, 46)], 1.0);
    assert_eq!(e.a[(47, 45)], -0.8e6);
    assert_eq!(e.a[(47, 53)], -0.16e8);
    assert_eq!(e.b[(47, 0)], 8e5);
    assert_eq!(e.b[(50, 1)], 8e5);
    assert_eq!(e.b.iter().filter(|v| **v != 0.0).count(), 2);
    assert_eq!(
        e.r,
        DMatrix::from_row_slice(2, 2, &[364.7, 0.0, 0.0, 14.59])
    );
    // Q = Cᵀ W C, W = diag(0, w₂, w₃, 0, 0, w₆, 0, 0, 0, 0): rank 3.
    let sv = e.q.clone().singular_values();
    let rank = sv.iter().filter(|s| **s > 1e-10 * sv.max()).count();
    assert_eq!(rank, 3, "{sv}");
    assert_eq!(e.q, e.q.transpose());
    // BB012092.dat (Kalman filter): the same A data read transposed.
    let k = example("2.9", Some(2.0), None).unwrap();
    assert_eq!(k.parameter, Some(2.0));
    assert_eq!((k.n(), k.m()), (55, 2));
    assert_eq!(k.a, e.a.transpose());
    assert_eq!(k.b[(0, 0)], 0.44247e-4);
    assert_eq!(k.b[(0, 1)], 0.3592e2);
    assert_eq!(k.b[(54, 1)], 0.0);
    assert_eq!(
        k.r,
        DMatrix::from_row_slice(2, 2, &[6.85e-6, 0.0, 0.0, 373.0])
    );
    // Q = Cᵀ W C with C(2, 54) = 1, W = diag(28224, 2.742e−5, 6.854e−4).
    assert_eq!(k.q[(53, 53)], 2.742e-5);
    assert_eq!(k.q[(54, 54)], 6.854e-4);
    assert_eq!(k.q[(51, 51)], 28224.0 * f64::from(0.3713_f32).powi(2));
    assert_eq!(k.q, k.q.transpose());
    assert!(k.r.clone().cholesky().is_some());
}

#[test]
fn example_4_4_reads_bb01404_as_bb01ad() {
    let e = example("4.4", None, None).unwrap();
    assert_eq!(e.parameter, None);
    let (l, n) = (211, 421);
    assert_eq!((e.n(), e.m()), (n, l));
    // μ₁ = 2.955, δ₁ = 192.38, γ₁ = 1.1174, κ₁ = 3.823e9 (the first entry of each
    // vector in BB01404.dat); μ₂ = 3.522.
    let (mu1, mu2, delta1, gamma1, kappa1) = (2.955, 3.522, 192.38, 1.1174, 3.823e9);
    assert_eq!(e.a[(0, 0)], -(delta1 / mu1));
    assert_eq!(e.a[(0, 1)], -gamma1 / mu1);
    assert_eq!(e.a[(1, 1)], -(gamma1 / mu1 + gamma1 / mu2) - 3.6315e1 / mu2);
    assert_eq!(e.a[(0, l)], -kappa1 / mu1);
    assert_eq!(e.a[(l, 1)], 1.0);
    assert_eq!(e.a[(n - 1, l - 1)], 1.0);
    assert_eq!(e.b[(0, 0)], 1.0 / mu1);
    assert_eq!(e.b[(1, 0)], 1.0 / mu1);
    assert_eq!(e.b[(1, 1)], -1.0 / mu2);
    assert!(e.b.rows(l, n - l).iter().all(|v| *v == 0.0));
    assert_eq!(e.r, DMatrix::identity(l, l));
    // Q = Cᵀ W C: Q(1, 1) = 1, and the 2 × 2 block of (γ₁, κ₁) in rows/columns 2, l + 1.
    let w = 1.0 / (gamma1 * gamma1 + kappa1 * kappa1);
    assert_eq!(e.q[(0, 0)], 1.0);
    assert_eq!(e.q[(1, 1)], w * gamma1 * gamma1);
    assert_eq!(e.q[(1, l)], w * gamma1 * kappa1);
    assert_eq!(e.q[(l, l)], w * kappa1 * kappa1);
    assert_eq!(e.q, e.q.transpose());
}

#[test]
fn fortran_numbers_parse() {
    let ok = [
        ("1.000D+00", 1.0),
        ("-4.328D+00", -4.328),
        ("3.9d-1", 0.39),
        ("2.5E1", 25.0),
        ("-1.100D-03", -0.0011),
        ("7", 7.0),
        (".5", 0.5),
        ("+1.0D0", 1.0),
        ("0.000D+00", 0.0),
        // Exponent without letter, as Fortran input accepts it (BB012091.dat).
        ("0.12317-02", 0.0012317),
        ("-1.5+3", -1500.0),
        ("2+0", 2.0),
    ];
    for (s, v) in ok {
        assert_eq!(parse_fortran_real(s), Ok(v), "{s}");
    }
    for s in [
        "", "abc", "1.0D+00D", "1.0DD1", "NaN", "inf", "1.0D+999", "1,0", "0x10", "1-", "+", "-",
        "1-2-3", "1.0-2D0", "1+999",
    ] {
        assert!(
            matches!(parse_fortran_real(s), Err(CarexError::BadNumber { ref token }) if token == s),
            "{s:?} was accepted"
        );
    }
    assert_eq!(
        parse_fortran_data("  1.0D+00 -2.0D-01\n\t3D0 \n"),
        Ok(vec![1.0, -0.2, 3.0])
    );
    assert!(parse_fortran_data("1.0D+00 x").is_err());
}

#[test]
fn example_rejects_bad_requests_and_names_the_value() {
    let err = example("9.9", None, None).unwrap_err();
    assert_eq!(err, CarexError::UnknownId { id: "9.9".into() });
    assert!(err.to_string().contains("9.9"));
    assert!(matches!(
        example("", None, None),
        Err(CarexError::UnknownId { .. })
    ));
    for (id, _) in NOT_INCLUDED {
        let err = example(id, None, None).unwrap_err();
        assert!(matches!(err, CarexError::NotIncluded { .. }), "{id}");
        assert!(err.to_string().contains(id));
    }
    // A parameter where the example has none.
    let err = example("1.1", Some(2.5), None).unwrap_err();
    assert!(matches!(err, CarexError::BadParameter { id: "1.1", .. }));
    assert!(err.to_string().contains("2.5"), "{err}");
    assert!(matches!(
        example("3.2", Some(1.0), None),
        Err(CarexError::BadParameter { .. })
    ));
    // Parameters outside the range of the example.
    for (id, p) in [
        ("2.1", 0.0),
        ("2.2", -1.0),
        ("2.3", f64::INFINITY),
        ("2.4", 0.0),
        ("2.5", -1e-3),
        ("2.6", f64::NAN),
        ("2.7", 0.0),
        ("2.8", -1.0),
        ("4.1", -1.0),
        ("4.2", 0.0),
        ("4.3", 0.0),
        ("2.9", 0.0),
        ("2.9", 1.5),
        ("2.9", 3.0),
        ("2.9", f64::NAN),
        ("4.4", 1.0),
    ] {
        let err = example(id, Some(p), None).unwrap_err();
        assert!(
            matches!(err, CarexError::BadParameter { id: eid, value, .. } if eid == id && (value == p || (value.is_nan() && p.is_nan()))),
            "{id} {p}: {err:?}"
        );
        assert!(err.to_string().contains(id), "{err}");
    }
    assert!(example("2.2", Some(-1.0), None)
        .unwrap_err()
        .to_string()
        .contains("-1e0"));
    // Sizes.
    for (id, s) in [
        ("1.3", 5),
        ("2.6", 2),
        ("3.1", 1),
        ("3.2", 2),
        ("4.1", 1),
        ("4.2", 0),
        ("4.3", 1),
        ("2.9", 54),
        ("4.4", 210),
        ("4.4", 421),
    ] {
        let err = example(id, None, Some(s)).unwrap_err();
        assert!(
            matches!(err, CarexError::BadSize { id: eid, size, .. } if eid == id && size == s),
            "{id} {s}: {err:?}"
        );
        assert!(err.to_string().contains(&s.to_string()), "{err}");
    }
    // A fixed-size example accepts its own order.
    assert!(example("1.3", None, Some(4)).is_ok());
    assert!(example("2.6", Some(2.0), Some(3)).is_ok());
}

#[test]
fn defaults_are_those_of_the_note() {
    let p = |id: &str| example(id, None, None).unwrap().parameter;
    assert_eq!(p("1.1"), None);
    assert_eq!(p("2.1"), Some(1e-6));
    assert_eq!(p("2.2"), Some(1e-8));
    assert_eq!(p("2.3"), Some(1e6));
    assert_eq!(p("2.4"), Some(1e-7));
    assert_eq!(p("2.5"), Some(0.0));
    assert_eq!(p("2.6"), Some(1e6));
    assert_eq!(p("2.7"), Some(1e-6));
    assert_eq!(p("2.8"), Some(1e-6));
    assert_eq!(p("3.1"), None);
    assert_eq!(p("4.1"), Some(1.0));
    assert_eq!(p("4.2"), Some(0.01));
    assert_eq!(p("4.3"), Some(4.0));
    assert_eq!(p("2.9"), Some(1.0));
    assert_eq!(p("4.4"), None);
    // The parameter enters the matrices.
    let e = example("2.1", Some(0.5), None).unwrap();
    assert_eq!(e.b[(0, 0)], 0.5);
    let e = example("2.6", Some(2.0), None).unwrap();
    assert_eq!(e.r, DMatrix::identity(3, 3) * 2.0);
}
