//! `suspension riccati`: exact and recomputed results through the JSON round trip, the
//! Kleinman iterates, timing fields, and every input error path.

use crate::support::schema::assert_valid;
use crate::support::{arg, assert_input_error, json, number, run, run_with_stdin, temp_file};
use serde_json::{json as j, Value};

type Matrix = Vec<Vec<f64>>;

fn matrix(v: &Value) -> Matrix {
    match v {
        Value::Number(n) => vec![vec![n.as_f64().unwrap()]],
        Value::Array(rows) => rows
            .iter()
            .map(|r| {
                r.as_array()
                    .expect("row")
                    .iter()
                    .map(|x| x.as_f64().expect("number"))
                    .collect()
            })
            .collect(),
        other => panic!("not a matrix: {other}"),
    }
}

fn dims(a: &Matrix) -> (usize, usize) {
    (a.len(), a.first().map_or(0, Vec::len))
}

fn mul(a: &Matrix, b: &Matrix) -> Matrix {
    let (n, k) = dims(a);
    let (k2, m) = dims(b);
    assert_eq!(k, k2);
    (0..n)
        .map(|i| {
            (0..m)
                .map(|j| (0..k).map(|l| a[i][l] * b[l][j]).sum())
                .collect()
        })
        .collect()
}

fn transpose(a: &Matrix) -> Matrix {
    let (n, m) = dims(a);
    (0..m).map(|j| (0..n).map(|i| a[i][j]).collect()).collect()
}

fn combine(a: &Matrix, b: &Matrix, sb: f64) -> Matrix {
    a.iter()
        .zip(b)
        .map(|(ra, rb)| ra.iter().zip(rb).map(|(x, y)| x + sb * y).collect())
        .collect()
}

fn frobenius(a: &Matrix) -> f64 {
    a.iter().flatten().map(|x| x * x).sum::<f64>().sqrt()
}

/// Inverse by Gauss–Jordan elimination with partial pivoting (small, well-conditioned R).
fn inverse(a: &Matrix) -> Matrix {
    let n = a.len();
    let mut m: Matrix = a
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let mut r = row.clone();
            r.extend((0..n).map(|j| if i == j { 1.0 } else { 0.0 }));
            r
        })
        .collect();
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))
            .unwrap();
        m.swap(col, pivot);
        let p = m[col][col];
        assert!(p != 0.0, "singular");
        for x in m[col].iter_mut() {
            *x /= p;
        }
        for row in 0..n {
            if row != col {
                let f = m[row][col];
                let pivot_row = m[col].clone();
                for (x, y) in m[row].iter_mut().zip(&pivot_row) {
                    *x -= f * y;
                }
            }
        }
    }
    m.into_iter().map(|r| r[n..].to_vec()).collect()
}

/// ‖Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q‖_F / ‖X‖_F, and the rounding level of evaluating it:
/// 2 n ε (‖Aᵀ X‖ + ‖X A‖ + ‖X B R⁻¹ Bᵀ X‖ + ‖Q‖) / ‖X‖ (Frobenius norms), the size of
/// the terms that cancel times a few units of rounding per entry.
fn residual(a: &Matrix, b: &Matrix, q: &Matrix, r: &Matrix, x: &Matrix) -> (f64, f64) {
    let g = mul(&mul(b, &inverse(r)), &transpose(b));
    let atx = mul(&transpose(a), x);
    let xa = mul(x, a);
    let xgx = mul(&mul(x, &g), x);
    let res = combine(&combine(&combine(&atx, &xa, 1.0), &xgx, -1.0), q, 1.0);
    let nx = frobenius(x);
    let n = a.len() as f64;
    let terms = frobenius(&atx) + frobenius(&xa) + frobenius(&xgx) + frobenius(q);
    (frobenius(&res) / nx, 2.0 * n * f64::EPSILON * terms / nx)
}

fn solve(input: &Value, extra: &[&str]) -> Value {
    let mut args = vec!["riccati", "--input", "-", "--json"];
    args.extend_from_slice(extra);
    let r = run_with_stdin(&args, &input.to_string());
    assert_eq!(r.code, 0, "riccati failed: {}", r.stderr);
    json(&r.stdout)
}

/// Check the JSON output against the input: the residual recomputed from the printed X
/// matches the reported one to rounding, K = R⁻¹ Bᵀ X, and the poles are stable.
fn check_round_trip(input: &Value, out: &Value) {
    let a = matrix(&input["a"]);
    let b = matrix(&input["b"]);
    let q = matrix(&input["q"]);
    let r = matrix(&input["r"]);
    let x = matrix(&out["x"]);
    let k = matrix(&out["k"]);
    let (n, _) = dims(&a);
    let (_, m) = dims(&b);
    assert_eq!(dims(&x), (n, n));
    assert_eq!(dims(&k), (m, n));
    assert_eq!(out["n"].as_u64(), Some(n as u64));
    assert_eq!(out["m"].as_u64(), Some(m as u64));

    let reported = number(out, "/relative_residual");
    let (recomputed, bound) = residual(&a, &b, &q, &r, &x);
    assert!(
        (recomputed - reported).abs() <= bound,
        "recomputed residual {recomputed:e} vs reported {reported:e} (rounding bound {bound:e})"
    );
    assert!(
        reported <= bound,
        "residual {reported:e} above rounding level {bound:e}"
    );

    let k_expected = mul(&mul(&inverse(&r), &transpose(&b)), &x);
    let scale = frobenius(&k_expected);
    let diff = frobenius(&combine(&k, &k_expected, -1.0));
    assert!(diff <= 1e-12 * scale, "K ≠ R⁻¹ Bᵀ X: {diff:e}");

    let symmetric = (0..n).all(|i| (0..n).all(|jj| x[i][jj] == x[jj][i]));
    assert!(symmetric, "X is symmetric");
    let poles = out["closed_loop_poles"].as_array().expect("poles");
    assert_eq!(poles.len(), n);
    for p in poles {
        assert!(p["re"].as_f64().unwrap() < 0.0, "unstable pole {p}");
        p["im"].as_f64().expect("im");
    }
    for key in ["symmetry_error", "solve_seconds", "solve_seconds_min"] {
        let v = number(out, &format!("/{key}"));
        assert!(v.is_finite() && v >= 0.0, "{key} = {v}");
    }
    out["iterations"].as_u64().expect("iterations");
    out["refinement_steps"].as_u64().expect("refinement_steps");
    assert!(out["method"].is_string());
}

fn quarter_car() -> Value {
    let (m1, m2, lambda) = (11.9, 72.3, 31_500.0);
    let (q1, q2) = (10.0, 1.0);
    j!({
        "a": [[0, 0, 1, 0], [0, 0, 0, 1], [-lambda / m1, 0, 0, 0], [0, 0, 0, 0]],
        "b": [[0], [0], [-1.0 / m1], [1.0 / m2]],
        "q": [[q1 + q2, -q2, 0, 0], [-q2, q2, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]],
        "r": [[1e-8]],
    })
}

fn three_by_two() -> Value {
    j!({
        "a": [[1, 2, 0], [0, -1, 1], [3, 0, 0.5]],
        "b": [[1, 0], [0, 1], [1, 1]],
        "q": [[2, 0.5, 0], [0.5, 1, 0], [0, 0, 1]],
        "r": [[2, 0.5], [0.5, 1]],
    })
}

#[test]
fn scalar_equation_gives_one_plus_root_two() {
    let input = j!({"a": 1, "b": 1, "q": 1, "r": 1});
    let out = solve(&input, &[]);
    let expected = 1.0 + 2f64.sqrt();
    let x = number(&out, "/x/0/0");
    assert!(
        (x - expected).abs() <= 4.0 * f64::EPSILON * expected,
        "x = {x:e}, 1 + √2 = {expected:e}"
    );
    assert_eq!(number(&out, "/k/0/0"), x, "K = R⁻¹ Bᵀ X = X");
    let pole = number(&out, "/closed_loop_poles/0/re");
    assert!(
        (pole + 2f64.sqrt()).abs() <= 8.0 * f64::EPSILON,
        "pole {pole}"
    );
    assert_eq!(number(&out, "/closed_loop_poles/0/im"), 0.0);
    assert_eq!(out["method"], "direct");
    assert_eq!(out["repeat"], 1);
    check_round_trip(&input, &out);
}

#[test]
fn quarter_car_round_trip() {
    let input = quarter_car();
    let out = solve(&input, &[]);
    check_round_trip(&input, &out);
    // docs/model.md section 1.2: thesis sign K = −R⁻¹ bᵀ P, so the solver's K is its negative.
    let k1 = -number(&out, "/k/0/0");
    assert!((k1 - 20_819.3).abs() < 0.5, "k1 = {k1}");
    let k2 = -number(&out, "/k/0/1");
    assert!((k2 + 10_000.0).abs() < 1e-6, "k2 = {k2}");
}

#[test]
fn multi_input_round_trip_and_methods_agree() {
    let input = three_by_two();
    let direct = solve(&input, &[]);
    check_round_trip(&input, &direct);
    let unbalanced = solve(&input, &["--no-balance"]);
    check_round_trip(&input, &unbalanced);
    let kleinman = solve(&input, &["--method", "kleinman", "--tolerance", "1e-14"]);
    assert_eq!(kleinman["method"], "kleinman");
    let xd = matrix(&direct["x"]);
    let xk = matrix(&kleinman["x"]);
    let diff = frobenius(&combine(&xd, &xk, -1.0));
    assert!(
        diff <= 1e-8 * frobenius(&xd),
        "Kleinman and direct differ by {diff:e}"
    );
}

#[test]
fn kleinman_reports_its_iterates() {
    let input = j!({"a": 1, "b": 1, "q": 1, "r": 1});
    let gain = temp_file("k0.json", r#"{"k": [[3]]}"#);
    let out = solve(
        &input,
        &["--method", "kleinman", "--initial-gain", arg(&gain)],
    );
    assert_eq!(out["method"], "kleinman");
    assert_eq!(out["options"]["initial_gain_given"], true);
    let iterates = out["kleinman_iterates"].as_array().expect("iterates");
    assert!(iterates.len() >= 2, "{iterates:?}");
    assert_eq!(
        number(&iterates[0], "/gain_norm_squared"),
        9.0,
        "iterate 0 is K0 = 3"
    );
    assert_eq!(number(&iterates[0], "/closed_loop_poles/0/re"), -2.0);
    for it in iterates {
        number(it, "/gain_norm_squared");
        let re = number(it, "/closed_loop_poles/0/re");
        assert!(re < 0.0, "every iterate is stabilising");
    }
    let x = number(&out, "/x/0/0");
    assert!((x - (1.0 + 2f64.sqrt())).abs() < 1e-6, "x = {x}");
    check_round_trip(&input, &out);

    // Without an initial gain the toolkit finds one.
    let out = solve(&input, &["--method", "kleinman"]);
    assert!((number(&out, "/x/0/0") - (1.0 + 2f64.sqrt())).abs() < 1e-6);
    assert_eq!(out["options"]["initial_gain_given"], false);
}

#[test]
fn repeat_reports_the_median_time() {
    let out = solve(&quarter_car(), &["--repeat", "5"]);
    assert_eq!(out["repeat"], 5);
    let median = number(&out, "/solve_seconds");
    let min = number(&out, "/solve_seconds_min");
    assert!(median > 0.0 && min > 0.0 && min <= median);
}

#[test]
fn readable_output() {
    let file = temp_file(
        "scalar.json",
        r#"{"a": [[1]], "b": [[1]], "q": [[1]], "r": [[1]]}"#,
    );
    let r = run(&["riccati", "--input", arg(&file)]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for needle in [
        "X, stabilising solution",
        "2.414213562",
        "K = R⁻¹ Bᵀ X",
        "relative residual",
        "closed-loop poles",
        "-1.41421",
        "iterations",
    ] {
        assert!(
            r.stdout.contains(needle),
            "{needle:?} missing:\n{}",
            r.stdout
        );
    }
}

// ------------------------------------------------------------------------ error paths

fn riccati_error(input: &str, needles: &[&str]) -> String {
    let r = run_with_stdin(&["riccati", "--input", "-"], input);
    assert_input_error(&r, needles)
}

#[test]
fn malformed_matrices_name_the_matrix_and_row() {
    riccati_error(
        r#"{"a": [[1, 2], [3]], "b": [[1], [1]], "q": [[1, 0], [0, 1]], "r": 1}"#,
        &["\"a\"", "ragged", "a[1]", "a[0]"],
    );
    riccati_error(r#"{"a": [], "b": 1, "q": 1, "r": 1}"#, &["\"a\"", "empty"]);
    riccati_error(
        r#"{"a": [[]], "b": 1, "q": 1, "r": 1}"#,
        &["a[0]", "empty row"],
    );
    riccati_error(
        r#"{"a": 1, "b": 1, "q": [[1, "x"]], "r": 1}"#,
        &["q[0][1]", "must be a number", "a string"],
    );
    riccati_error(
        r#"{"a": 1, "b": [1, 2], "q": 1, "r": 1}"#,
        &["b[0]", "must be a row"],
    );
    riccati_error(r#"{"a": 1, "b": 1, "q": 1, "r": null}"#, &["\"r\"", "null"]);
    riccati_error(r#"{"a": 1, "b": 1, "q": 1}"#, &["no matrix \"r\""]);
    riccati_error(r#"[[1]]"#, &["JSON object", "an array"]);
}

#[test]
fn bad_json_is_rejected() {
    riccati_error(
        r#"{"a": [[1, 2], [3"#,
        &["cannot parse", "as JSON at line 1"],
    );
    riccati_error(
        r#"{"a": NaN, "b": 1, "q": 1, "r": 1}"#,
        &["cannot parse", "JSON"],
    );
    riccati_error("", &["cannot parse", "JSON"]);
    riccati_error(
        r#"{"a": 1e999, "b": 1, "q": 1, "r": 1}"#,
        &["cannot parse", "JSON"],
    );
}

#[test]
fn missing_file_is_rejected() {
    let missing = temp_file("present.json", "{}").with_extension("absent");
    let r = run(&["riccati", "--input", arg(&missing)]);
    assert_input_error(&r, &["cannot read input file", arg(&missing)]);
    let input = temp_file("ok.json", r#"{"a": 1, "b": 1, "q": 1, "r": 1}"#);
    let r = run(&[
        "riccati",
        "--input",
        arg(&input),
        "--method",
        "kleinman",
        "--initial-gain",
        arg(&missing),
    ]);
    assert_input_error(&r, &["cannot read initial gain file"]);
}

#[test]
fn equations_without_a_stabilising_solution_are_input_errors() {
    // Unstable and uncontrollable.
    riccati_error(
        r#"{"a": 1, "b": 0, "q": 1, "r": 1}"#,
        &["no solution", "stabilisable"],
    );
    // An imaginary-axis mode that Q does not see.
    riccati_error(r#"{"a": 0, "b": 1, "q": 0, "r": 1}"#, &["no solution"]);
    // R not positive definite.
    riccati_error(
        r#"{"a": 1, "b": 1, "q": 1, "r": -1}"#,
        &["no solution", "positive definite"],
    );
    // Q not symmetric.
    riccati_error(
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 2], [0, 1]], "r": 1}"#,
        &["no solution", "symmetric"],
    );
    // Shapes that do not fit.
    riccati_error(
        r#"{"a": 1, "b": [[1], [1]], "q": 1, "r": 1}"#,
        &["no solution", "dimension"],
    );
}

#[test]
fn initial_gain_errors() {
    let input = temp_file("gain-input.json", r#"{"a": 1, "b": 1, "q": 1, "r": 1}"#);
    let not_stabilising = temp_file("k-zero.json", r#"{"k": [[0]]}"#);
    let r = run(&[
        "riccati",
        "--input",
        arg(&input),
        "--method",
        "kleinman",
        "--initial-gain",
        arg(&not_stabilising),
    ]);
    assert_input_error(&r, &["no solution", "initial gain"]);

    let r = run(&[
        "riccati",
        "--input",
        arg(&input),
        "--initial-gain",
        arg(&not_stabilising),
    ]);
    assert_input_error(&r, &["--initial-gain applies only to --method kleinman"]);

    let ragged = temp_file("k-ragged.json", r#"{"k": [[1, 2], [3]]}"#);
    let r = run(&[
        "riccati",
        "--input",
        arg(&input),
        "--method",
        "kleinman",
        "--initial-gain",
        arg(&ragged),
    ]);
    assert_input_error(&r, &["\"k\"", "ragged", "k[1]"]);

    let wrong_key = temp_file("k-missing.json", r#"{"gain": [[1]]}"#);
    let r = run(&[
        "riccati",
        "--input",
        arg(&input),
        "--method",
        "kleinman",
        "--initial-gain",
        arg(&wrong_key),
    ]);
    assert_input_error(&r, &["no matrix \"k\""]);

    let r = run(&[
        "riccati",
        "--input",
        arg(&input),
        "--method",
        "kleinman",
        "--tolerance",
        "nan",
    ]);
    assert_input_error(&r, &["--tolerance", "not accepted"]);
}

#[test]
fn argument_errors_exit_two() {
    let r = run(&["riccati"]);
    assert_eq!(r.code, 2, "missing --input");
    let r = run(&["riccati", "--input", "-", "--repeat", "0"]);
    assert_eq!(r.code, 2, "--repeat 0");
    let r = run(&["riccati", "--input", "-", "--method", "schur"]);
    assert_eq!(r.code, 2, "unknown method");
    let r = run(&[
        "riccati",
        "--input",
        "-",
        "--initial-gain",
        "-",
        "--method",
        "kleinman",
    ]);
    assert_input_error(&r, &["standard input"]);
}

#[test]
fn iterates_only_for_kleinman_each_with_its_index() {
    // The document keeps the shape it had when it was written by hand: no
    // `kleinman_iterates` key for the direct method, and each Kleinman iterate carries
    // its index, 0 being the initial gain.
    let input = three_by_two();
    let direct = solve(&input, &[]);
    assert_eq!(direct["method"], "direct");
    assert!(direct.get("kleinman_iterates").is_none(), "{direct}");
    assert_eq!(
        direct["options"]["kleinman_stop"],
        j!({ "kind": "relative", "tolerance": 1e-10 })
    );
    let kleinman = solve(
        &input,
        &["--method", "kleinman", "--absolute-tolerance", "1e-3"],
    );
    assert_eq!(
        kleinman["options"]["kleinman_stop"],
        j!({ "kind": "absolute", "tolerance": 1e-3 })
    );
    let iterates = kleinman["kleinman_iterates"].as_array().expect("iterates");
    assert!(!iterates.is_empty());
    for (i, it) in iterates.iter().enumerate() {
        assert_eq!(it["iteration"], i, "{it}");
        assert_eq!(
            it["gain"].as_array().map(Vec::len),
            Some(2),
            "K is m × n = 2 × 3"
        );
        assert_eq!(it["closed_loop_poles"].as_array().map(Vec::len), Some(3));
    }
}

#[test]
fn riccati_json_matches_its_schema() {
    let input = temp_file("schema-3x2.json", &three_by_two().to_string());
    let gain = temp_file("schema-k0.json", r#"{"k": [[5, 0, 0], [0, 5, 0]]}"#);
    let golden = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/golden/care.json");
    assert_valid("riccati", &["riccati", "--input", golden, "--json"]);
    assert_valid(
        "riccati",
        &["riccati", "--input", arg(&input), "--json", "--no-balance"],
    );
    assert_valid(
        "riccati",
        &[
            "riccati",
            "--input",
            arg(&input),
            "--json",
            "--method",
            "kleinman",
            "--initial-gain",
            arg(&gain),
            "--tolerance",
            "1e-14",
        ],
    );
}
