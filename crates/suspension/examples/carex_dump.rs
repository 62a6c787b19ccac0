//! Write every CAREX example of `suspension::riccati::carex::test_set()`, followed by
//! `imaginary_axis_case()`, to stdout as JSON lines, one example per line:
//!
//! ```text
//! {"id": "2.6", "parameter": 1e6, "set": "test_set", "n": 3, "m": 3,
//!  "a": [[..], ..], "b": .., "q": .., "r": .., "x_exact": [[..], ..] | null}
//! ```
//!
//! Matrices are row-major nested arrays; numbers are written with Rust's `{:?}` f64
//! formatting, which round-trips exactly. `parameter` is `null` for parameter-free
//! examples. Used by `tools/carex_reference.py` to compute the reference residuals.
//!
//! Run: `cargo run -q -p suspension --example carex_dump > carex.jsonl`

use std::fmt::Write as _;
use std::io::Write as _;

use suspension::riccati::carex::{imaginary_axis_case, test_set, CarexExample};
use suspension::DMatrix;

fn matrix_json(m: &DMatrix<f64>) -> String {
    let mut s = String::from("[");
    for i in 0..m.nrows() {
        if i > 0 {
            s.push(',');
        }
        s.push('[');
        for j in 0..m.ncols() {
            if j > 0 {
                s.push(',');
            }
            write!(s, "{:?}", m[(i, j)]).expect("writing to a String cannot fail");
        }
        s.push(']');
    }
    s.push(']');
    s
}

fn example_json(e: &CarexExample, set: &str) -> String {
    let parameter = e
        .parameter
        .map_or_else(|| "null".to_string(), |p| format!("{p:?}"));
    let exact = e
        .exact_solution
        .as_ref()
        .map_or_else(|| "null".to_string(), matrix_json);
    format!(
        "{{\"id\":\"{}\",\"parameter\":{},\"set\":\"{}\",\"n\":{},\"m\":{},\"a\":{},\"b\":{},\"q\":{},\"r\":{},\"x_exact\":{}}}",
        e.id,
        parameter,
        set,
        e.n(),
        e.m(),
        matrix_json(&e.a),
        matrix_json(&e.b),
        matrix_json(&e.q),
        matrix_json(&e.r),
        exact
    )
}

fn main() -> std::io::Result<()> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for e in test_set() {
        writeln!(out, "{}", example_json(&e, "test_set"))?;
    }
    writeln!(
        out,
        "{}",
        example_json(&imaginary_axis_case(), "imaginary_axis")
    )?;
    Ok(())
}
