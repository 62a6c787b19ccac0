//! `suspension riccati`: solve a CARE given as JSON and report X, K and the diagnostics.

use std::io::Read;
use std::time::Instant;

use serde_json::{Map, Value};
use suspension::riccati::{
    solve_care, CareError, CareMethod, CareOptions, CareSolution, KleinmanStop,
};
use suspension::DMatrix;

use crate::cli::{Method, RiccatiArgs};
use crate::error::CliError;
use crate::model::riccati::{riccati_json, SolveTimes};
use crate::output::{fmt_matrix, fmt_poles, fmt_sig, json_text};

/// Read a file, or standard input for `-`. Returns the text and a label for messages.
fn read_source(path: &str, what: &str) -> Result<(String, String), CliError> {
    if path == "-" {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .map_err(|e| CliError::input(format!("cannot read {what} from standard input: {e}")))?;
        Ok((text, format!("{what} on standard input")))
    } else {
        let text = std::fs::read_to_string(path).map_err(|e| {
            CliError::input(format!("cannot read {what} file '{path}': {e}"))
                .with_hint("give the path of a JSON file, or - to read standard input")
        })?;
        Ok((text, format!("{what} file '{path}'")))
    }
}

/// Parse JSON, with the line and column of a syntax error.
fn parse_json(text: &str, label: &str, example: &str) -> Result<Value, CliError> {
    serde_json::from_str(text).map_err(|e| {
        let at = if e.line() > 0 {
            format!(" at line {}, column {}", e.line(), e.column())
        } else {
            String::new()
        };
        // serde_json appends its own " at line L column C"; keep the message only.
        let full = e.to_string();
        let message = full
            .rsplit_once(" at line ")
            .map_or(full.as_str(), |(m, _)| m)
            .to_string();
        CliError::input(format!("cannot parse {label} as JSON{at}: {message}"))
            .with_hint(format!("expected an object such as {example}"))
    })
}

/// The JSON type of a value, for messages.
fn json_type(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// A matrix from nested arrays (row-major), or a bare number for a 1×1 matrix. `name` is
/// the JSON key, used in messages as `name[row][col]`.
pub fn matrix_from_json(value: &Value, name: &str, label: &str) -> Result<DMatrix<f64>, CliError> {
    let shape_hint = format!(
        "write \"{name}\" as an array of rows of numbers, e.g. [[1, 0], [0, 1]], or a number for a 1×1 matrix"
    );
    let rows = match value {
        Value::Number(n) => {
            let v = n.as_f64().ok_or_else(|| {
                CliError::input(format!(
                    "\"{name}\" in {label} = {n} is not a representable number"
                ))
            })?;
            return Ok(DMatrix::from_element(1, 1, v));
        }
        Value::Array(rows) => rows,
        other => {
            return Err(CliError::input(format!(
                "\"{name}\" in {label} must be a matrix (an array of rows), found {}",
                json_type(other)
            ))
            .with_hint(shape_hint))
        }
    };
    if rows.is_empty() {
        return Err(CliError::input(format!(
            "\"{name}\" in {label} is empty: a matrix needs at least one row and one column"
        ))
        .with_hint(shape_hint));
    }
    let mut columns: Option<usize> = None;
    let mut entries = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let Value::Array(cells) = row else {
            return Err(CliError::input(format!(
                "{name}[{i}] in {label} must be a row (an array of numbers), found {}",
                json_type(row)
            ))
            .with_hint(shape_hint));
        };
        if cells.is_empty() {
            return Err(CliError::input(format!(
                "{name}[{i}] in {label} is an empty row: a matrix needs at least one column"
            ))
            .with_hint(shape_hint));
        }
        match columns {
            None => columns = Some(cells.len()),
            Some(c) if c != cells.len() => {
                return Err(CliError::input(format!(
                    "\"{name}\" in {label} is ragged: row {name}[{i}] has {} but row {name}[0] has {}",
                    entries_count(cells.len()),
                    entries_count(c)
                ))
                .with_hint("every row of a matrix must have the same number of entries"));
            }
            Some(_) => {}
        }
        for (j, cell) in cells.iter().enumerate() {
            let v = match cell {
                Value::Number(n) => n.as_f64(),
                _ => None,
            };
            let Some(v) = v else {
                return Err(CliError::input(format!(
                    "{name}[{i}][{j}] in {label} must be a number, found {}",
                    json_type(cell)
                ))
                .with_hint("JSON numbers are written without quotes, e.g. 1.5e-3; NaN and infinity are not allowed"));
            };
            entries.push(v);
        }
    }
    let ncols = columns.unwrap_or(0);
    Ok(DMatrix::from_row_slice(rows.len(), ncols, &entries))
}

/// `1 entry`, `3 entries`.
fn entries_count(n: usize) -> String {
    if n == 1 {
        "1 entry".to_string()
    } else {
        format!("{n} entries")
    }
}

/// The member `name` of a JSON object (or its upper-case spelling).
fn member<'a>(
    object: &'a Map<String, Value>,
    name: &str,
    label: &str,
    example: &str,
) -> Result<&'a Value, CliError> {
    object
        .get(name)
        .or_else(|| object.get(&name.to_uppercase()))
        .ok_or_else(|| {
            CliError::input(format!("{label} has no matrix \"{name}\""))
                .with_hint(format!("expected an object such as {example}"))
        })
}

const INPUT_EXAMPLE: &str =
    r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]]}"#;
const GAIN_EXAMPLE: &str = r#"{"k": [[1, 2]]}"#;

/// The four matrices of a CARE.
pub struct CareInput {
    /// State matrix, n × n.
    pub a: DMatrix<f64>,
    /// Input matrix, n × m.
    pub b: DMatrix<f64>,
    /// State weight, n × n.
    pub q: DMatrix<f64>,
    /// Control weight, m × m.
    pub r: DMatrix<f64>,
}

/// Parse the CARE input document.
pub fn parse_input(text: &str, label: &str) -> Result<CareInput, CliError> {
    let value = parse_json(text, label, INPUT_EXAMPLE)?;
    let Value::Object(object) = &value else {
        return Err(CliError::input(format!(
            "{label} must hold a JSON object with matrices a, b, q, r, found {}",
            json_type(&value)
        ))
        .with_hint(format!("expected an object such as {INPUT_EXAMPLE}")));
    };
    let get = |name: &str| {
        member(object, name, label, INPUT_EXAMPLE).and_then(|v| matrix_from_json(v, name, label))
    };
    Ok(CareInput {
        a: get("a")?,
        b: get("b")?,
        q: get("q")?,
        r: get("r")?,
    })
}

/// Parse the initial-gain document `{"k": [[..]]}`.
pub fn parse_gain(text: &str, label: &str) -> Result<DMatrix<f64>, CliError> {
    let value = parse_json(text, label, GAIN_EXAMPLE)?;
    match &value {
        Value::Object(object) => {
            let k = member(object, "k", label, GAIN_EXAMPLE)?;
            matrix_from_json(k, "k", label)
        }
        other => Err(CliError::input(format!(
            "{label} must hold a JSON object with the gain \"k\", found {}",
            json_type(other)
        ))
        .with_hint(format!("expected an object such as {GAIN_EXAMPLE}"))),
    }
}

/// The input error for a solver error, with a hint for the common causes that fits the
/// method that was used.
pub fn care_error(e: &CareError, method: Method) -> CliError {
    let hint = match e {
        CareError::DimensionMismatch { .. } => {
            "A is n×n, B is n×m, Q is n×n, R is m×m and the initial gain m×n"
        }
        CareError::Empty { .. } => "give at least one state and one input",
        CareError::NonFinite { .. } => "every entry must be a finite number",
        CareError::QNotSymmetric { .. } | CareError::RNotSymmetric { .. } => {
            "Q and R must be symmetric; give both triangles with the same values"
        }
        CareError::RNotPositiveDefinite { .. } => {
            "every input needs a positive weight: R must be symmetric positive definite"
        }
        CareError::NotStabilisable { .. } => {
            "an unstable mode that B does not reach cannot be stabilised; check A and B"
        }
        CareError::ImaginaryAxisEigenvalues { .. } => {
            "give Q a weight on every undamped mode of A (make (Q, A) detectable)"
        }
        CareError::InitialGainNotStabilising { .. } => {
            "give a gain K0 with every eigenvalue of A − B K0 in the left half plane, or omit --initial-gain"
        }
        CareError::InitialGainTooLarge { .. } => {
            "give an initial gain of the size of the optimal one, or omit --initial-gain to let the toolkit find one"
        }
        CareError::NotRepresentable { .. } => {
            "change the units of the data as the message says; the equation itself is solvable"
        }
        CareError::NonFiniteDiagnostic { .. } | CareError::BadlyScaled { .. } => {
            "bring the entries of A, B, Q and R closer to unit size by a change of units (time, states, inputs)"
        }
        CareError::NoConvergence { .. } | CareError::Lyapunov(_) => match method {
            Method::Kleinman => {
                "try a larger --max-iterations or a looser --tolerance, or use --method direct"
            }
            Method::Direct => {
                "the problem is nearly without a stabilising solution or too badly scaled; try --method kleinman, or bring A, B, Q and R closer to unit size"
            }
        },
    };
    CliError::input(format!("no solution: {e}")).with_hint(hint)
}

/// Median of a non-empty list of durations (s).
fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// A stopping tolerance must be a finite number > 0.
fn check_tolerance(flag: &str, tol: f64) -> Result<(), CliError> {
    if tol.is_finite() && tol > 0.0 {
        Ok(())
    } else {
        Err(
            CliError::input(format!("{flag} {tol} is not accepted: a finite number > 0"))
                .with_hint(
                "for example --tolerance 1e-10, or --absolute-tolerance 1e-3 (the thesis's test)",
            ),
        )
    }
}

/// Build the solver options from the arguments, rejecting options of the other method.
fn options(
    args: &RiccatiArgs,
    initial_gain: Option<DMatrix<f64>>,
) -> Result<CareOptions, CliError> {
    if args.method == Method::Direct && initial_gain.is_some() {
        return Err(
            CliError::input("--initial-gain applies only to --method kleinman")
                .with_hint("add --method kleinman, or drop --initial-gain"),
        );
    }
    let stop = match (args.tolerance, args.absolute_tolerance) {
        (_, Some(tol)) => {
            check_tolerance("--absolute-tolerance", tol)?;
            KleinmanStop::Absolute(tol)
        }
        (Some(tol), None) => {
            check_tolerance("--tolerance", tol)?;
            KleinmanStop::Relative(tol)
        }
        (None, None) => KleinmanStop::default(),
    };
    if args.max_iterations == 0 {
        return Err(
            CliError::input("--max-iterations 0 is not accepted: at least 1")
                .with_hint("for example --max-iterations 100"),
        );
    }
    Ok(CareOptions {
        method: match args.method {
            Method::Direct => CareMethod::Direct,
            Method::Kleinman => CareMethod::Kleinman,
        },
        balance: !args.no_balance,
        max_refinement_steps: args.max_refinement_steps,
        initial_gain,
        kleinman_stop: stop,
        kleinman_max_iterations: args.max_iterations,
    })
}

/// Run `suspension riccati` and return the text to print.
/// Matrices of the 2n × 2n Hamiltonian the solver holds at once (the iterate, its inverse,
/// the scaled copy and the work space of the Schur and Newton steps).
const HAMILTONIAN_COPIES: f64 = 8.0;

/// Refuse, before any solve, a CARE whose 2n × 2n Hamiltonian is over the budget's matrix
/// order (the solve costs O(n³) time and O(n²) memory).
fn check_size(n: usize, allow_large: bool) -> Result<(), CliError> {
    let order = 2.0 * n as f64;
    let estimate = suspension::budget::Estimate::dense(
        format!(
            "the Riccati equation with n = {n} (its Hamiltonian is {0} × {0})",
            2 * n
        ),
        order,
        HAMILTONIAN_COPIES,
    );
    suspension::budget::Budget::new(allow_large)
        .check(&estimate)
        .map_err(|e| crate::error::budget_error(&e, "give smaller matrices"))
}

pub fn run(args: &RiccatiArgs) -> Result<String, CliError> {
    if args.input == "-" && args.initial_gain.as_deref() == Some("-") {
        return Err(
            CliError::input("--input and --initial-gain cannot both read standard input")
                .with_hint("give one of them as a file"),
        );
    }
    let (text, label) = read_source(&args.input, "input")?;
    let input = parse_input(&text, &label)?;
    check_size(input.a.nrows(), args.allow_large)?;
    let initial_gain = match &args.initial_gain {
        Some(path) => {
            let (text, label) = read_source(path, "initial gain")?;
            Some(parse_gain(&text, &label)?)
        }
        None => None,
    };
    let options = options(args, initial_gain)?;

    let mut times = Vec::with_capacity(args.repeat as usize);
    let mut solution: Option<CareSolution> = None;
    for _ in 0..args.repeat {
        let start = Instant::now();
        let result = solve_care(&input.a, &input.b, &input.q, &input.r, &options);
        times.push(start.elapsed().as_secs_f64());
        solution = Some(result.map_err(|e| care_error(&e, args.method))?);
    }
    let Some(solution) = solution else {
        return Err(CliError::internal("no solve was run"));
    };
    if solution
        .x
        .iter()
        .chain(solution.gain.iter())
        .any(|v| !v.is_finite())
    {
        return Err(CliError::internal(
            "the solver returned a non-finite solution without reporting an error",
        ));
    }
    let solve_min = times.iter().copied().fold(f64::INFINITY, f64::min);
    let solve_median = median(&mut times);
    let report = Report {
        method: args.method,
        input: &input,
        solution: &solution,
        repeat: args.repeat,
        solve_seconds: solve_median,
        solve_seconds_min: solve_min,
    };
    Ok(if args.json {
        json_text(&report.json(&options)?)
    } else {
        report.text()
    })
}

struct Report<'a> {
    method: Method,
    input: &'a CareInput,
    solution: &'a CareSolution,
    repeat: u32,
    solve_seconds: f64,
    solve_seconds_min: f64,
}

impl Report<'_> {
    fn json(&self, options: &CareOptions) -> Result<Value, CliError> {
        riccati_json(
            self.input.a.nrows(),
            self.input.b.ncols(),
            self.solution,
            options,
            &SolveTimes {
                repeat: self.repeat,
                median_s: self.solve_seconds,
                min_s: self.solve_seconds_min,
            },
        )
    }

    fn text(&self) -> String {
        let d = &self.solution.diagnostics;
        let n = self.input.a.nrows();
        let m = self.input.b.ncols();
        let mut out = String::new();
        out.push_str(&format!(
            "CARE  Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0   n = {n} state{}, m = {m} input{}, method {}\n\n",
            if n == 1 { "" } else { "s" },
            if m == 1 { "" } else { "s" },
            self.method.name()
        ));
        out.push_str("X, stabilising solution:\n");
        out.push_str(&fmt_matrix(&self.solution.x, 10, "  "));
        out.push_str("\nK = R⁻¹ Bᵀ X, optimal control u = −K x:\n");
        out.push_str(&fmt_matrix(&self.solution.gain, 10, "  "));
        out.push_str(&format!(
            "\nrelative residual  ‖Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q‖_F / ‖X‖_F = {:.3e}\n",
            d.relative_residual
        ));
        out.push_str(&format!(
            "backward error     ‖residual‖_F / (2‖A‖‖X‖ + ‖B R⁻¹ Bᵀ‖‖X‖² + ‖Q‖) = {:.3e}\n",
            d.backward_error
        ));
        out.push_str(&format!(
            "symmetry error     ‖X − Xᵀ‖_F / ‖X‖_F before symmetrising  = {:.3e}\n",
            d.symmetry_error
        ));
        out.push_str(&format!(
            "closed-loop poles  eig(A − B K), rad/s: {}\n",
            fmt_poles(&d.closed_loop_poles, 6)
        ));
        match self.method {
            Method::Direct => out.push_str(&format!(
                "iterations         {} sign-function iterations, {} Newton refinement steps\n",
                d.iterations, d.refinement_steps
            )),
            Method::Kleinman => {
                out.push_str(&format!(
                    "iterations         {} Kleinman iterations\n",
                    d.iterations
                ));
                if !d.kleinman_iterates.is_empty() {
                    out.push_str("\nKleinman iterates (iterate 0 is the initial gain):\n");
                    out.push_str("  iter  ‖K‖_F²            closed-loop poles of A − B K, rad/s\n");
                    for (i, it) in d.kleinman_iterates.iter().enumerate() {
                        out.push_str(&format!(
                            "  {i:>4}  {:<16}  {}\n",
                            fmt_sig(it.gain_norm_squared, 10),
                            fmt_poles(&it.closed_loop_poles, 5)
                        ));
                    }
                }
            }
        }
        out.push_str(&format!(
            "solve time         {:.3e} s (median of {} solve{})\n",
            self.solve_seconds,
            self.repeat,
            if self.repeat == 1 { "" } else { "s" }
        ));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn matrices_parse_and_reject_bad_shapes() {
        let m = matrix_from_json(&json!([[1, 2], [3, 4.5]]), "a", "t").unwrap();
        assert_eq!(m, DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.5]));
        let s = matrix_from_json(&json!(2.5), "r", "t").unwrap();
        assert_eq!(s, DMatrix::from_element(1, 1, 2.5));
        let e = matrix_from_json(&json!([[1, 2], [3]]), "b", "t").unwrap_err();
        assert!(
            e.message.contains("ragged") && e.message.contains("b[1]"),
            "{}",
            e.message
        );
        let e = matrix_from_json(&json!([]), "q", "t").unwrap_err();
        assert!(e.message.contains("empty"), "{}", e.message);
        let e = matrix_from_json(&json!([[1, "x"]]), "q", "t").unwrap_err();
        assert!(e.message.contains("q[0][1]"), "{}", e.message);
        let e = matrix_from_json(&json!([1, 2]), "b", "t").unwrap_err();
        assert!(e.message.contains("b[0]"), "{}", e.message);
    }

    #[test]
    fn median_of_times() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}
