//! `serialize_with` helpers of the `serde` feature, and the schemas that go with them.
//!
//! * A [`DMatrix`] is written row-major as nested arrays, `[[a11, a12], [a21, a22]]`
//!   (schema `Vec<Vec<f64>>`), so that a reader indexes it `m[row][column]` as printed.
//! * A [`DVector`] or [`RowDVector`] is a flat array (schema `Vec<f64>`).
//! * A [`Complex`] number is `{ "re": .., "im": .. }` (schema [`ComplexSchema`]).
//! * A `Result` inside a result (a law that could not be evaluated) is the value, or
//!   `{ "error": "<Display text>" }` (schema [`OrError`]).
//!
//! Non-finite numbers: `serde_json` writes NaN and ±∞ as `null`. Every number of a
//! library result is finite by the library's invariant (the solvers return typed errors
//! instead of non-finite results); where a value may be absent it is an `Option` and its
//! schema says `null` is allowed.

use std::fmt::Display;

use nalgebra::{Complex, DMatrix, DVector, RowDVector};
use serde::ser::{SerializeMap, SerializeSeq, SerializeStruct};
use serde::{Serialize, Serializer};

/// The schema of a complex number as written by [`complex`]: `{ "re": .., "im": .. }`.
#[derive(schemars::JsonSchema)]
#[schemars(rename = "Complex")]
#[allow(dead_code)] // only its schema is used
pub(crate) struct ComplexSchema {
    /// Real part (the unit of the quantity).
    re: f64,
    /// Imaginary part (the unit of the quantity).
    im: f64,
}

/// The schema of a value or an error as written by [`ok_or_error`].
#[derive(schemars::JsonSchema)]
#[serde(untagged)]
#[schemars(rename = "{T}OrError")]
#[allow(dead_code)] // only its schema is used
pub(crate) enum OrError<T> {
    /// The value.
    Value(T),
    /// The error's `Display` text.
    Error {
        /// Why the value could not be computed.
        error: String,
    },
}

/// One row of a matrix, serialised as a flat array without copying.
struct Row<'a> {
    matrix: &'a DMatrix<f64>,
    row: usize,
}

impl Serialize for Row<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut seq = serializer.serialize_seq(Some(self.matrix.ncols()))?;
        for column in 0..self.matrix.ncols() {
            seq.serialize_element(&self.matrix[(self.row, column)])?;
        }
        seq.end()
    }
}

/// A matrix, row-major, as nested arrays.
pub(crate) fn matrix<S: Serializer>(m: &DMatrix<f64>, serializer: S) -> Result<S::Ok, S::Error> {
    let mut seq = serializer.serialize_seq(Some(m.nrows()))?;
    for row in 0..m.nrows() {
        seq.serialize_element(&Row { matrix: m, row })?;
    }
    seq.end()
}

/// An optional matrix: `null` or [`matrix`].
pub(crate) fn optional_matrix<S: Serializer>(
    m: &Option<DMatrix<f64>>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    match m {
        Some(m) => matrix(m, serializer),
        None => serializer.serialize_none(),
    }
}

/// A column vector as a flat array.
pub(crate) fn vector<S: Serializer>(v: &DVector<f64>, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.collect_seq(v.iter())
}

/// A row vector as a flat array.
pub(crate) fn row_vector<S: Serializer>(
    v: &RowDVector<f64>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    serializer.collect_seq(v.iter())
}

/// A complex number as `{ "re": .., "im": .. }`.
pub(crate) fn complex<S: Serializer>(c: &Complex<f64>, serializer: S) -> Result<S::Ok, S::Error> {
    let mut object = serializer.serialize_struct("Complex", 2)?;
    object.serialize_field("re", &c.re)?;
    object.serialize_field("im", &c.im)?;
    object.end()
}

/// A complex number, by reference, for sequences.
struct ComplexRef<'a>(&'a Complex<f64>);

impl Serialize for ComplexRef<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        complex(self.0, serializer)
    }
}

/// A list of complex numbers, each as [`complex`].
pub(crate) fn complex_list<S: Serializer>(
    values: &[Complex<f64>],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    serializer.collect_seq(values.iter().map(ComplexRef))
}

/// A list of lists of complex numbers, each as [`complex`].
pub(crate) fn complex_lists<S: Serializer>(
    values: &[Vec<Complex<f64>>],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    struct List<'a>(&'a [Complex<f64>]);
    impl Serialize for List<'_> {
        fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
            complex_list(self.0, serializer)
        }
    }
    serializer.collect_seq(values.iter().map(|v| List(v)))
}

/// A value, or `{ "error": "<Display text>" }` for an error.
pub(crate) fn ok_or_error<T: Serialize, E: Display, S: Serializer>(
    result: &Result<T, E>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    match result {
        Ok(value) => value.serialize(serializer),
        Err(e) => {
            let mut object = serializer.serialize_map(Some(1))?;
            object.serialize_entry("error", &e.to_string())?;
            object.end()
        }
    }
}

/// Named columns `[(name, values)]` as one object `{ name: [values] }`, in their order.
pub(crate) fn named_columns<S: Serializer>(
    columns: &[(&'static str, Vec<f64>)],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    let mut object = serializer.serialize_map(Some(columns.len()))?;
    for (name, values) in columns {
        object.serialize_entry(name, values)?;
    }
    object.end()
}

#[cfg(test)]
mod tests {
    //! Round trips of each helper: serialise, read the JSON back by hand, compare to the
    //! bit (JSON numbers from `serde_json` with `float_roundtrip` are exact).
    use super::*;
    use serde_json::value::Serializer as ValueSerializer;
    use serde_json::{json, Value};

    fn number(v: &Value) -> f64 {
        v.as_f64().expect("a number")
    }

    /// A matrix read back from nested arrays, checking that every row has `ncols` entries.
    fn matrix_back(v: &Value) -> DMatrix<f64> {
        let rows = v.as_array().expect("an array of rows");
        let ncols = rows
            .first()
            .map_or(0, |r| r.as_array().expect("a row").len());
        let mut m = DMatrix::zeros(rows.len(), ncols);
        for (i, row) in rows.iter().enumerate() {
            let row = row.as_array().expect("a row");
            assert_eq!(row.len(), ncols, "ragged row {i}");
            for (j, x) in row.iter().enumerate() {
                m[(i, j)] = number(x);
            }
        }
        m
    }

    fn complex_back(v: &Value) -> Complex<f64> {
        let object = v.as_object().expect("an object");
        assert_eq!(object.len(), 2, "{v}");
        Complex::new(number(&object["re"]), number(&object["im"]))
    }

    #[test]
    fn matrices_are_row_major_nested_arrays() {
        // Values with no short decimal form, so a lossy writer would show.
        let m = DMatrix::from_row_slice(2, 3, &[0.1, -2.0 / 3.0, 1e-300, 4.0, 5e300, 6.5]);
        let v = matrix(&m, ValueSerializer).unwrap();
        assert_eq!(v[0][1], json!(-2.0 / 3.0));
        assert_eq!(v[1][0], json!(4.0));
        assert_eq!(matrix_back(&v), m);
        let back = matrix_back(&serde_json::from_str(&v.to_string()).unwrap());
        assert!(back
            .iter()
            .zip(m.iter())
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        // A column (n × 1) is a list of one-element rows.
        let c = DMatrix::from_column_slice(3, 1, &[1.0, 2.0, 3.0]);
        assert_eq!(
            matrix(&c, ValueSerializer).unwrap(),
            json!([[1.0], [2.0], [3.0]])
        );
        assert_eq!(
            optional_matrix(&Some(c.clone()), ValueSerializer).unwrap(),
            json!([[1.0], [2.0], [3.0]])
        );
        assert_eq!(
            optional_matrix(&None, ValueSerializer).unwrap(),
            Value::Null
        );
    }

    #[test]
    fn vectors_are_flat_arrays() {
        let v = DVector::from_column_slice(&[0.1, -0.2, 1.0 / 3.0]);
        let j = vector(&v, ValueSerializer).unwrap();
        let back: Vec<f64> = j.as_array().unwrap().iter().map(number).collect();
        assert_eq!(back, v.as_slice());
        let r = RowDVector::from_row_slice(&[7.0, -1e-9]);
        assert_eq!(
            row_vector(&r, ValueSerializer).unwrap(),
            json!([7.0, -1e-9])
        );
    }

    #[test]
    fn complex_numbers_are_re_im_objects() {
        let c = Complex::new(-0.3, 2.0 / 7.0);
        let j = complex(&c, ValueSerializer).unwrap();
        assert_eq!(j, json!({ "re": -0.3, "im": 2.0 / 7.0 }));
        assert_eq!(complex_back(&j), c);
        let list = [c, c.conj()];
        let j = complex_list(&list, ValueSerializer).unwrap();
        let back: Vec<_> = j.as_array().unwrap().iter().map(complex_back).collect();
        assert_eq!(back, list);
        let lists = vec![list.to_vec(), vec![Complex::new(1.0, 0.0)]];
        let j = complex_lists(&lists, ValueSerializer).unwrap();
        let back: Vec<Vec<_>> = j
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l.as_array().unwrap().iter().map(complex_back).collect())
            .collect();
        assert_eq!(back, lists);
    }

    #[test]
    fn results_are_the_value_or_an_error_object() {
        let ok: Result<f64, String> = Ok(1.5);
        assert_eq!(ok_or_error(&ok, ValueSerializer).unwrap(), json!(1.5));
        let err: Result<f64, String> = Err("no stable pole".into());
        assert_eq!(
            ok_or_error(&err, ValueSerializer).unwrap(),
            json!({ "error": "no stable pole" })
        );
    }

    #[test]
    fn named_columns_keep_their_order() {
        let columns = vec![("z", vec![1.0]), ("a", vec![2.0, 3.0])];
        let text = serde_json::to_string(&Columns(&columns)).unwrap();
        assert_eq!(text, r#"{"z":[1.0],"a":[2.0,3.0]}"#);
    }

    struct Columns<'a>(&'a [(&'static str, Vec<f64>)]);
    impl Serialize for Columns<'_> {
        fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
            named_columns(self.0, serializer)
        }
    }
}
