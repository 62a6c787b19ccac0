//! # CAREX: benchmark examples of continuous-time algebraic Riccati equations
//!
//! Benchmark data, not part of the suspension API: the CAREX collection, used by the
//! tests (`tests/it/riccati_carex.rs`), the benchmarks (`benches/riccati.rs`) and the
//! `carex_dump` example to measure the accuracy of [`super::solve_care`].
//!
//! The collection of
//!
//! > J. Abels and P. Benner, *CAREX — A collection of benchmark examples for
//! > continuous-time algebraic Riccati equations (version 2.0)*, SLICOT Working Note
//! > 1999-14, November 1999,
//!
//! an update of P. Benner, A. J. Laub and V. Mehrmann, *A collection of benchmark
//! examples for the numerical solution of algebraic Riccati equations I:
//! continuous-time case*, Technical Report SPC 95_22, TU Chemnitz-Zwickau, 1995.
//!
//! Every example is returned as the data of
//!
//! ```text
//!     Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0,
//! ```
//!
//! the form [`crate::riccati::solve_care`] takes. Where the note gives Q in factored form
//! `Q = Cᵀ W C` (W = I when the note gives only C) the product is formed here; R is the
//! note's control weight (the identity where the note gives none). The definitions follow
//! the note and the SLICOT benchmark generator `BB01AD`, whose numbering (group.number,
//! e.g. `"2.6"`) is used as the id. The numeric data of examples 1.3–1.6, 2.9 and 4.4 are
//! the SLICOT data files `BB01103.dat`–`BB01106.dat`, `BB012091.dat`, `BB012092.dat` and
//! `BB01404.dat` (BSD-3-Clause, see `data/carex/README.txt`), embedded at compile time;
//! the matrices are formed from them as `BB01AD` forms them.
//!
//! All quantities are dimensionless (the examples are test problems; where they come
//! from physical models the note does not fix units).
//!
//! ## The examples
//!
//! | id  | n × m (default)   | parameter (default)   | exact X | original source |
//! |-----|-------------------|-----------------------|---------|-----------------|
//! | 1.1 | 2 × 1             | –                     | yes     | A. J. Laub, "A Schur method for solving algebraic Riccati equations", IEEE Trans. Automat. Control AC-24 (1979) 913–921, Ex. 1 |
//! | 1.2 | 2 × 1             | –                     | yes     | Laub 1979, Ex. 2 (uncontrollable-unobservable data) |
//! | 1.3 | 4 × 2             | –                     | –       | S. Beale and B. Shafai (1989), L-1011 aircraft model |
//! | 1.4 | 8 × 2             | –                     | –       | S. P. Bhattacharyya et al. (1983), binary distillation column |
//! | 1.5 | 9 × 3             | –                     | –       | L. M. Patnaik, N. Viswanadham and I. G. Sarma (1980), tubular ammonia reactor |
//! | 1.6 | 30 × 3            | –                     | –       | E. J. Davison and W. Gesing (1978), J-100 jet engine |
//! | 2.1 | 2 × 1             | ε (1e−6)              | yes     | W. F. Arnold III and A. J. Laub, "Generalized eigenproblem algorithms and software for algebraic Riccati equations", Proc. IEEE 72 (1984) 1746–1754, Ex. 1 |
//! | 2.2 | 2 × 2             | ε (1e−8)              | –       | Arnold & Laub 1984, Ex. 3 (R singular as ε → 0) |
//! | 2.3 | 2 × 1             | ε (1e6)               | yes     | C. Kenney, A. J. Laub and M. Wette, "A stability-enhancing scaling procedure for Schur–Riccati solvers", Systems Control Lett. 12 (1989) 241–250, Ex. 2 |
//! | 2.4 | 2 × 2             | ε (1e−7)              | yes     | Z. Bai and Q. Qian (1994) |
//! | 2.5 | 2 × 1             | ε (0)                 | yes     | A. J. Laub (1992), H∞-type problem |
//! | 2.6 | 3 × 3             | ε (1e6)               | yes     | P. Hr. Petkov, N. D. Christov and M. M. Konstantinov, "On the numerical properties of the Schur approach for solving the matrix Riccati equation", Systems Control Lett. 9 (1987) 197–201 |
//! | 2.7 | 4 × 1             | ε (1e−6)              | –       | J. H. Chow and P. V. Kokotović, "A decomposition of near-optimum regulators for systems with slow and fast modes", IEEE Trans. Automat. Control AC-21 (1976) 701–705 (magnetic tape drive) |
//! | 2.8 | 4 × 1             | ε (1e−6)              | –       | Arnold & Laub 1984, Ex. 2 |
//! | 2.9 | 55 × 2            | variant (1: LQR; 2: Kalman filter) | – | IFAC benchmark problem #90-06, LQG design for a modified Boeing B-767 at flutter condition |
//! | 3.1 | (2l−1) × l, l = 20 | –                    | –       | Laub 1979, Ex. 4 (string of vehicles) |
//! | 3.2 | n × n, n = 64     | –                     | yes     | Laub 1979, Ex. 5 (circulant matrices) |
//! | 4.1 | n × 1, n = 21     | q (1); r = 1          | –       | Laub 1979, Ex. 6 |
//! | 4.2 | n × 1, n = 100    | a (0.01); b = c = 1   | –       | I. G. Rosen and C. Wang (1992), LQ control of 1-D heat flow |
//! | 4.3 | 2l × 2, l = 30    | μ (4); δ = 4, κ = 1   | –       | J. J. Hench, C. He, V. Kučera and V. Mehrmann (1995), damped mass-spring chain |
//! | 4.4 | (2l−1) × l, l = 211 | data file (BB01404.dat) | –     | Lang & Penzl (1994), rotating axle |
//!
//! Sources without a title are cited as the working note cites them. Every example's
//! matrices are described in the doc comment of its constructor in this file.
//!
//! Every example of the collection is included ([`NOT_INCLUDED`] is empty).

use nalgebra::{DMatrix, DVector};

/// One CAREX benchmark CARE `Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0`, as defined in the
/// working note (Abels & Benner 1999).
#[derive(Debug, Clone, PartialEq)]
pub struct CarexExample {
    /// Example number in the note, `"group.number"`, e.g. `"2.6"`.
    pub id: &'static str,
    /// Source and character of the example, as the note describes it.
    pub title: &'static str,
    /// The example's parameter (ε for 2.1–2.8; for 2.9 the variant, 1 = optimal state
    /// feedback, 2 = Kalman filter; the first parameter of a group-4 example: q for 4.1,
    /// a for 4.2, μ for 4.3), or `None` for parameter-free examples (groups 1 and 3, and
    /// 4.4, whose data come from its data file).
    pub parameter: Option<f64>,
    /// State matrix A (n × n).
    pub a: DMatrix<f64>,
    /// Input matrix B (n × m).
    pub b: DMatrix<f64>,
    /// State weight Q (n × n, symmetric; Cᵀ W C where the note gives C and W).
    pub q: DMatrix<f64>,
    /// Control weight R (m × m, symmetric positive definite).
    pub r: DMatrix<f64>,
    /// The stabilising solution in closed form, where the note gives one (examples 1.1,
    /// 1.2, 2.1, 2.3, 2.4, 2.5, 2.6 and 3.2); evaluated in double precision.
    ///
    /// For 2.5 with ε = 0 this is the solution of the CARE whose closed loop has its
    /// poles on the imaginary axis (no stabilising solution exists there).
    pub exact_solution: Option<DMatrix<f64>>,
}

impl CarexExample {
    /// Number of states n (order of A).
    pub fn n(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs m (columns of B).
    pub fn m(&self) -> usize {
        self.b.ncols()
    }
}

/// Why [`example`] cannot build the requested CARE.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CarexError {
    /// No example of the collection has this id.
    #[error("unknown CAREX example id {id:?}: the collection has 1.1–1.6, 2.1–2.9, 3.1, 3.2 and 4.1–4.4")]
    UnknownId {
        /// The id asked for.
        id: String,
    },
    /// The example exists in the collection but its data are not shipped (no example
    /// currently: [`NOT_INCLUDED`] is empty).
    #[error("CAREX example {id} is not included in this toolkit: {reason}")]
    NotIncluded {
        /// The example id.
        id: &'static str,
        /// Why it is missing.
        reason: &'static str,
    },
    /// The parameter is outside the range where the example is defined (or the example
    /// has no parameter).
    #[error("CAREX example {id}: parameter {name} = {value:e} is not accepted: {accepted}")]
    BadParameter {
        /// The example id.
        id: &'static str,
        /// Name of the parameter in the note (`ε`, `q`, `a`, `μ`; `variant` for 2.9), or
        /// `none`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is accepted.
        accepted: &'static str,
    },
    /// The size is outside the range where the example is defined (or the example has a
    /// fixed size that differs).
    #[error("CAREX example {id}: size {size} is not accepted: {accepted}")]
    BadSize {
        /// The example id.
        id: &'static str,
        /// The size given.
        size: usize,
        /// What is accepted.
        accepted: String,
    },
    /// A token of an embedded data file is not a number in Fortran notation.
    #[error("{token:?} is not a finite number in Fortran notation (e.g. 1.5D-03)")]
    BadNumber {
        /// The offending token.
        token: String,
    },
    /// An embedded data file has the wrong number of entries.
    #[error("CAREX data file {file}: {count} numbers, expected {expected}")]
    DataFile {
        /// File name.
        file: &'static str,
        /// Numbers found.
        count: usize,
        /// Numbers expected.
        expected: usize,
    },
}

/// Ids of the examples this module provides, in the order of the note.
pub const IDS: [&str; 21] = [
    "1.1", "1.2", "1.3", "1.4", "1.5", "1.6", "2.1", "2.2", "2.3", "2.4", "2.5", "2.6", "2.7",
    "2.8", "2.9", "3.1", "3.2", "4.1", "4.2", "4.3", "4.4",
];

/// Examples of the collection that are not included, with the reason. Empty: since the
/// data files of 2.9 and 4.4 are embedded, every example of the collection is included.
pub const NOT_INCLUDED: [(&str, &str); 0] = [];

const BB01103: &str = include_str!("../../data/carex/BB01103.dat");
const BB01104: &str = include_str!("../../data/carex/BB01104.dat");
const BB01105: &str = include_str!("../../data/carex/BB01105.dat");
const BB01106: &str = include_str!("../../data/carex/BB01106.dat");
const BB012091: &str = include_str!("../../data/carex/BB012091.dat");
const BB012092: &str = include_str!("../../data/carex/BB012092.dat");
const BB01404: &str = include_str!("../../data/carex/BB01404.dat");

/// The number of masses l of example 4.4 that its data file `BB01404.dat` defines
/// (BB01AD's default; n = 2l − 1 = 421, m = l).
const L_4_4: usize = 211;

/// Parse one real number written in Fortran notation: `1.000D+00`, `-4.3d-2`, `2.5E1`,
/// `7`, `.5`. The exponent letter may be `D`, `d`, `E` or `e`; as in Fortran input
/// (F editing, also list-directed), an exponent may instead be a signed integer with no
/// letter: `0.12317-02` = 0.12317 × 10⁻² (one entry of `BB012091.dat` is written so).
/// Non-finite values are rejected.
pub fn parse_fortran_real(token: &str) -> Result<f64, CarexError> {
    let bad = || CarexError::BadNumber {
        token: token.to_string(),
    };
    let t = token.trim();
    if t.is_empty()
        || !t
            .chars()
            .all(|c| c.is_ascii_digit() || "+-.DdEe".contains(c))
    {
        return Err(bad());
    }
    let normalised = if t.contains(['D', 'd', 'E', 'e']) {
        t.replacen(['D', 'd'], "E", 1)
    } else {
        // The token is ASCII (checked above), so byte offsets are character offsets.
        match t[1..].find(['+', '-']) {
            Some(k) => format!("{}E{}", &t[..=k], &t[k + 1..]),
            None => t.to_string(),
        }
    };
    let v: f64 = normalised.parse().map_err(|_| bad())?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad())
    }
}

/// Parse a whitespace-separated list of Fortran-notation numbers (the format of the
/// SLICOT benchmark data files).
pub fn parse_fortran_data(text: &str) -> Result<Vec<f64>, CarexError> {
    text.split_whitespace().map(parse_fortran_real).collect()
}

/// Build the example `id` of the collection.
///
/// * `parameter`: ε for the examples 2.1–2.8; for 2.9 the variant, `1.0` for the CARE of
///   the optimal state feedback (LQR), `2.0` for the Kalman filter CARE (BB01AD's
///   `IPAR(1)`); for group 4 the note's first parameter (4.1: q, 4.2: a, 4.3: μ; the
///   others stay at their defaults). `None` takes the note's default. Parameter-free
///   examples (groups 1 and 3, and 4.4) accept only `None`.
/// * `size`: for the scalable examples the note's size parameter — 3.1: the number of
///   vehicles l (n = 2l − 1); 3.2, 4.1, 4.2: the order n; 4.3: the number of masses l
///   (n = 2l); 4.4: the number of masses l (n = 2l − 1), which its data file fixes at
///   l = 211. `None` takes the note's default. Fixed-size examples accept `None` or
///   their own order (4.4: `Some(211)`).
///
/// Defaults (from the note): 2.1 ε = 1e−6, 2.2 ε = 1e−8, 2.3 ε = 1e6, 2.4 ε = 1e−7,
/// 2.5 ε = 0, 2.6 ε = 1e6, 2.7 ε = 1e−6, 2.8 ε = 1e−6, 2.9 variant 1 (LQR); 3.1 l = 20,
/// 3.2 n = 64; 4.1 n = 21, q = r = 1; 4.2 n = 100, a = 0.01, b = c = 1,
/// β = γ = [0.2, 0.3]; 4.3 l = 30, μ = 4, δ = 4, κ = 1; 4.4 l = 211 (the data file).
pub fn example(
    id: &str,
    parameter: Option<f64>,
    size: Option<usize>,
) -> Result<CarexExample, CarexError> {
    if let Some(&(nid, reason)) = NOT_INCLUDED.iter().find(|(k, _)| *k == id) {
        return Err(CarexError::NotIncluded { id: nid, reason });
    }
    let Some(&id) = IDS.iter().find(|&&k| k == id) else {
        return Err(CarexError::UnknownId { id: id.to_string() });
    };
    match id {
        "1.1" => {
            fixed(id, parameter, size, 2)?;
            Ok(ex_1_1())
        }
        "1.2" => {
            fixed(id, parameter, size, 2)?;
            Ok(ex_1_2())
        }
        "1.3" | "1.4" | "1.5" | "1.6" => {
            let n = match id {
                "1.3" => 4,
                "1.4" => 8,
                "1.5" => 9,
                _ => 30,
            };
            fixed(id, parameter, size, n)?;
            ex_data_file(id)
        }
        "2.1" => {
            fixed_size(id, size, 2)?;
            let eps = positive(id, "ε", parameter.unwrap_or(1e-6))?;
            Ok(ex_2_1(eps))
        }
        "2.2" => {
            fixed_size(id, size, 2)?;
            let eps = positive(id, "ε", parameter.unwrap_or(1e-8))?;
            Ok(ex_2_2(eps))
        }
        "2.3" => {
            fixed_size(id, size, 2)?;
            let eps = positive(id, "ε", parameter.unwrap_or(1e6))?;
            Ok(ex_2_3(eps))
        }
        "2.4" => {
            fixed_size(id, size, 2)?;
            let eps = positive(id, "ε", parameter.unwrap_or(1e-7))?;
            Ok(ex_2_4(eps))
        }
        "2.5" => {
            fixed_size(id, size, 2)?;
            let eps = parameter.unwrap_or(0.0);
            if !(eps.is_finite() && eps >= 0.0) {
                return Err(CarexError::BadParameter {
                    id,
                    name: "ε",
                    value: eps,
                    accepted: "a finite number ≥ 0 (ε = 0 puts the Hamiltonian eigenvalues on the imaginary axis)",
                });
            }
            Ok(ex_2_5(eps))
        }
        "2.6" => {
            fixed_size(id, size, 3)?;
            let eps = positive(id, "ε", parameter.unwrap_or(1e6))?;
            Ok(ex_2_6(eps))
        }
        "2.7" => {
            fixed_size(id, size, 4)?;
            let eps = positive(id, "ε", parameter.unwrap_or(1e-6))?;
            Ok(ex_2_7(eps))
        }
        "2.8" => {
            fixed_size(id, size, 4)?;
            let eps = positive(id, "ε", parameter.unwrap_or(1e-6))?;
            Ok(ex_2_8(eps))
        }
        "2.9" => {
            fixed_size(id, size, 55)?;
            let variant = parameter.unwrap_or(1.0);
            let kalman_filter = if variant == 1.0 {
                false
            } else if variant == 2.0 {
                true
            } else {
                return Err(CarexError::BadParameter {
                    id,
                    name: "variant",
                    value: variant,
                    accepted: "1 (CARE of the optimal state feedback, the default) or 2 (Kalman filter CARE)",
                });
            };
            ex_2_9(kalman_filter)
        }
        "3.1" => {
            no_parameter(id, parameter)?;
            let l = size.unwrap_or(20);
            min_size(id, l, 2, "the number of vehicles l ≥ 2 (n = 2l − 1)")?;
            Ok(ex_3_1(l))
        }
        "3.2" => {
            no_parameter(id, parameter)?;
            let n = size.unwrap_or(64);
            min_size(id, n, 3, "the order n ≥ 3")?;
            Ok(ex_3_2(n))
        }
        "4.1" => {
            let n = size.unwrap_or(21);
            min_size(id, n, 2, "the order n ≥ 2")?;
            let q = positive(id, "q", parameter.unwrap_or(1.0))?;
            Ok(ex_4_1(n, q))
        }
        "4.2" => {
            let n = size.unwrap_or(100);
            min_size(id, n, 2, "the order n ≥ 2")?;
            let a = positive(id, "a", parameter.unwrap_or(0.01))?;
            Ok(ex_4_2(n, a))
        }
        "4.3" => {
            let l = size.unwrap_or(30);
            min_size(id, l, 2, "the number of masses l ≥ 2 (n = 2l)")?;
            let mu = positive(id, "μ", parameter.unwrap_or(4.0))?;
            Ok(ex_4_3(l, mu))
        }
        "4.4" => {
            no_parameter(id, parameter)?;
            if let Some(l) = size.filter(|&l| l != L_4_4) {
                return Err(CarexError::BadSize {
                    id,
                    size: l,
                    accepted: format!(
                        "the data file BB01404.dat defines l = {L_4_4} masses (n = {}); pass None or Some({L_4_4})",
                        2 * L_4_4 - 1
                    ),
                });
            }
            ex_4_4()
        }
        _ => unreachable!("every id of IDS has a constructor"),
    }
}

/// The benchmark set the CARE solver is tested on: every included example at the note's
/// default parameters and sizes, except 2.5 (whose default ε = 0 has no stabilising
/// solution, see [`imaginary_axis_case`]), plus the hard and intermediate cases:
///
/// * 2.1 with ε = 1e−3 (default 1e−6: (A, B) nearly unstabilisable);
/// * 2.3 with ε = 1e3 (default 1e6: ill-conditioned CARE);
/// * 2.5 with ε = 1, 1e−2 and 1e−4 (indefinite Q; Hamiltonian eigenvalues ±ε ± i close to
///   the imaginary axis);
/// * 2.6 with ε = 1e3 (default 1e6: badly scaled Hamiltonian);
/// * 4.2 at n = 200 and 4.3 at l = 100 (n = 200).
///
/// 2.9 is in the set with its default variant (the LQR CARE) and 4.4 at its only size
/// (l = 211, n = 421, m = 211; the largest example of the set).
///
/// Ordered by id, then parameter, then size.
pub fn test_set() -> Vec<CarexExample> {
    let cases: &[(&str, Option<f64>, Option<usize>)] = &[
        ("1.1", None, None),
        ("1.2", None, None),
        ("1.3", None, None),
        ("1.4", None, None),
        ("1.5", None, None),
        ("1.6", None, None),
        ("2.1", Some(1e-3), None),
        ("2.1", None, None),
        ("2.2", None, None),
        ("2.3", Some(1e3), None),
        ("2.3", None, None),
        ("2.4", None, None),
        ("2.5", Some(1.0), None),
        ("2.5", Some(1e-2), None),
        ("2.5", Some(1e-4), None),
        ("2.6", Some(1e3), None),
        ("2.6", None, None),
        ("2.7", None, None),
        ("2.8", None, None),
        ("2.9", None, None),
        ("3.1", None, None),
        ("3.2", None, None),
        ("4.1", None, None),
        ("4.2", None, None),
        ("4.2", None, Some(200)),
        ("4.3", None, None),
        ("4.3", None, Some(100)),
        ("4.4", None, None),
    ];
    cases
        .iter()
        .map(|&(id, p, s)| example(id, p, s).expect("test_set cases are valid"))
        .collect()
}

/// Example 2.5 (Laub 1992) with ε = 0: the Hamiltonian matrix has its eigenvalues
/// exactly at ±i, on the imaginary axis, so the CARE has no stabilising solution
/// (its solution `[[2, 1], [1, 1]]` leaves the closed-loop poles at ±i). A solver must
/// report this rather than return a solution.
pub fn imaginary_axis_case() -> CarexExample {
    ex_2_5(0.0)
}

// ---------------------------------------------------------------------------------------
// Validation helpers.

fn no_parameter(id: &'static str, parameter: Option<f64>) -> Result<(), CarexError> {
    match parameter {
        None => Ok(()),
        Some(value) => Err(CarexError::BadParameter {
            id,
            name: "none",
            value,
            accepted: "this example has no parameter; pass None",
        }),
    }
}

fn fixed_size(id: &'static str, size: Option<usize>, n: usize) -> Result<(), CarexError> {
    match size {
        Some(s) if s != n => Err(CarexError::BadSize {
            id,
            size: s,
            accepted: format!("the example has the fixed order n = {n}; pass None or Some({n})"),
        }),
        _ => Ok(()),
    }
}

fn fixed(
    id: &'static str,
    parameter: Option<f64>,
    size: Option<usize>,
    n: usize,
) -> Result<(), CarexError> {
    no_parameter(id, parameter)?;
    fixed_size(id, size, n)
}

fn min_size(id: &'static str, size: usize, min: usize, what: &str) -> Result<(), CarexError> {
    if size >= min {
        Ok(())
    } else {
        Err(CarexError::BadSize {
            id,
            size,
            accepted: what.to_string(),
        })
    }
}

fn positive(id: &'static str, name: &'static str, value: f64) -> Result<f64, CarexError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CarexError::BadParameter {
            id,
            name,
            value,
            accepted: "a finite number > 0",
        })
    }
}

// ---------------------------------------------------------------------------------------
// Small constructors.

fn rows(nr: usize, nc: usize, data: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(nr, nc, data)
}

/// Cᵀ C.
fn gram(c: &DMatrix<f64>) -> DMatrix<f64> {
    c.transpose() * c
}

/// Cᵀ diag(w) C (C is p × n, w has p entries), exactly symmetric: the lower triangle is
/// summed over the rows of C in order, skipping the zero entries of C, and mirrored. This
/// is how `BB01AD` forms Q = Cᵀ W C for a diagonal W (its zero terms add nothing).
fn weighted_gram(c: &DMatrix<f64>, w: &[f64]) -> DMatrix<f64> {
    let n = c.ncols();
    let mut q = DMatrix::zeros(n, n);
    for (k, &wk) in w.iter().enumerate() {
        let nonzero: Vec<usize> = (0..n).filter(|&j| c[(k, j)] != 0.0).collect();
        for &i in &nonzero {
            let wc = wk * c[(k, i)];
            for &j in nonzero.iter().filter(|&&j| j <= i) {
                q[(i, j)] += wc * c[(k, j)];
            }
        }
    }
    for i in 0..n {
        for j in 0..i {
            q[(j, i)] = q[(i, j)];
        }
    }
    q
}

/// The numbers of an embedded data file, checked against the count its example reads.
fn read_data_file(file: &'static str, text: &str, expected: usize) -> Result<Vec<f64>, CarexError> {
    let data = parse_fortran_data(text)?;
    if data.len() == expected {
        Ok(data)
    } else {
        Err(CarexError::DataFile {
            file,
            count: data.len(),
            expected,
        })
    }
}

/// V D V for symmetric V and diagonal D = diag(d).
fn sandwich(v: &DMatrix<f64>, d: &[f64]) -> DMatrix<f64> {
    v * DMatrix::from_diagonal(&DVector::from_column_slice(d)) * v
}

impl CarexExample {
    fn build(
        id: &'static str,
        title: &'static str,
        parameter: Option<f64>,
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        q: DMatrix<f64>,
        r: DMatrix<f64>,
    ) -> Self {
        Self {
            id,
            title,
            parameter,
            a,
            b,
            q,
            r,
            exact_solution: None,
        }
    }

    fn with_exact(mut self, x: DMatrix<f64>) -> Self {
        self.exact_solution = Some(x);
        self
    }
}

// ---------------------------------------------------------------------------------------
// Group 1: parameter-free problems of fixed size.

/// 1.1 — A. J. Laub, "A Schur method for solving algebraic Riccati equations", IEEE
/// Trans. Automat. Control AC-24 (1979) 913–921, Example 1. Double integrator;
/// X = [[2, 1], [1, 2]].
fn ex_1_1() -> CarexExample {
    CarexExample::build(
        "1.1",
        "Laub 1979, Ex. 1",
        None,
        rows(2, 2, &[0.0, 1.0, 0.0, 0.0]),
        rows(2, 1, &[0.0, 1.0]),
        rows(2, 2, &[1.0, 0.0, 0.0, 2.0]),
        DMatrix::identity(1, 1),
    )
    .with_exact(rows(2, 2, &[2.0, 1.0, 1.0, 2.0]))
}

/// 1.2 — Laub 1979, Example 2: uncontrollable and unobservable data (the stable mode of A
/// at −1/2 is neither controllable nor observable); X = (1 + √2)·[[9, 6], [6, 4]].
fn ex_1_2() -> CarexExample {
    let t = 1.0 + std::f64::consts::SQRT_2;
    CarexExample::build(
        "1.2",
        "Laub 1979, Ex. 2: uncontrollable-unobservable data",
        None,
        rows(2, 2, &[4.0, 3.0, -4.5, -3.5]),
        rows(2, 1, &[1.0, -1.0]),
        rows(2, 2, &[9.0, 6.0, 6.0, 4.0]),
        DMatrix::identity(1, 1),
    )
    .with_exact(rows(2, 2, &[9.0 * t, 6.0 * t, 6.0 * t, 4.0 * t]))
}

/// 1.3–1.6 from the embedded SLICOT data files:
///
/// * 1.3 — S. Beale and B. Shafai (1989), model of the L-1011 aircraft (n = 4, m = 2);
///   file: A, B, W; Q = W, R = I.
/// * 1.4 — S. P. Bhattacharyya et al. (1983), binary distillation column (n = 8, m = 2);
///   file: A, B, W; Q = W, R = I.
/// * 1.5 — L. M. Patnaik, N. Viswanadham and I. G. Sarma (1980), tubular ammonia reactor
///   (n = 9, m = 3); file: A, B; Q = I, R = I.
/// * 1.6 — E. J. Davison and W. Gesing (1978), J-100 jet engine (n = 30, m = 3); file:
///   A, B, C (5 × 30); Q = Cᵀ C, R = I.
fn ex_data_file(id: &'static str) -> Result<CarexExample, CarexError> {
    /// What follows A and B in the file.
    enum Weight {
        /// Q = W, W (n × n) in the file.
        W,
        /// Q = I, nothing more in the file.
        Identity,
        /// Q = Cᵀ C, C (p × n) in the file.
        C(usize),
    }
    let (file, text, title, n, m, weight) = match id {
        "1.3" => (
            "BB01103.dat",
            BB01103,
            "Beale & Shafai 1989: model of L-1011 aircraft",
            4,
            2,
            Weight::W,
        ),
        "1.4" => (
            "BB01104.dat",
            BB01104,
            "Bhattacharyya et al. 1983: binary distillation column",
            8,
            2,
            Weight::W,
        ),
        "1.5" => (
            "BB01105.dat",
            BB01105,
            "Patnaik et al. 1980: tubular ammonia reactor",
            9,
            3,
            Weight::Identity,
        ),
        _ => (
            "BB01106.dat",
            BB01106,
            "Davison & Gesing 1978: J-100 jet engine",
            30,
            3,
            Weight::C(5),
        ),
    };
    let weight_rows = match weight {
        Weight::W => n,
        Weight::Identity => 0,
        Weight::C(p) => p,
    };
    let data = parse_fortran_data(text)?;
    let expected = n * n + n * m + weight_rows * n;
    if data.len() != expected {
        return Err(CarexError::DataFile {
            file,
            count: data.len(),
            expected,
        });
    }
    let a = rows(n, n, &data[..n * n]);
    let b = rows(n, m, &data[n * n..n * n + n * m]);
    let rest = &data[n * n + n * m..];
    let q = match weight {
        // W is stored in full and is exactly symmetric in the files.
        Weight::W => rows(n, n, rest),
        Weight::Identity => DMatrix::identity(n, n),
        Weight::C(p) => gram(&rows(p, n, rest)),
    };
    Ok(CarexExample::build(
        id,
        title,
        None,
        a,
        b,
        q,
        DMatrix::identity(m, m),
    ))
}

// ---------------------------------------------------------------------------------------
// Group 2: parameter-dependent problems of fixed size.

/// 2.1 — W. F. Arnold III and A. J. Laub, "Generalized eigenproblem algorithms and
/// software for algebraic Riccati equations", Proc. IEEE 72 (1984) 1746–1754, Example 1:
/// A = diag(1, −2), B = [ε, 0]ᵀ, C = [1, 1], Q = Cᵀ C, R = 1; (A, B) becomes
/// unstabilisable as ε → 0. Exact solution (with s = √(1 + ε²)):
/// x₁₁ = (1 + s)/ε², x₁₂ = 1/(2 + s), x₂₂ = (1 − ε² x₁₂²)/4.
fn ex_2_1(eps: f64) -> CarexExample {
    let s = (1.0 + eps * eps).sqrt();
    let x11 = (1.0 + s) / eps / eps;
    let x12 = 1.0 / (2.0 + s);
    let ex12 = eps * x12;
    let x22 = (1.0 - ex12) * (1.0 + ex12) / 4.0;
    CarexExample::build(
        "2.1",
        "Arnold & Laub 1984, Ex. 1: (A, B) unstabilisable as ε → 0",
        Some(eps),
        rows(2, 2, &[1.0, 0.0, 0.0, -2.0]),
        rows(2, 1, &[eps, 0.0]),
        rows(2, 2, &[1.0, 1.0, 1.0, 1.0]),
        DMatrix::identity(1, 1),
    )
    .with_exact(rows(2, 2, &[x11, x12, x12, x22]))
}

/// 2.2 — Arnold & Laub 1984, Example 3: A = diag(−0.1, −0.02),
/// B = [[0.1, 0], [0.001, 0.01]], R = [[1 + ε, 1], [1, 1]] (singular as ε → 0),
/// C = [10, 100], Q = Cᵀ C. No closed-form solution.
fn ex_2_2(eps: f64) -> CarexExample {
    let c = rows(1, 2, &[10.0, 100.0]);
    CarexExample::build(
        "2.2",
        "Arnold & Laub 1984, Ex. 3: control weighting matrix singular as ε → 0",
        Some(eps),
        rows(2, 2, &[-0.1, 0.0, 0.0, -0.02]),
        rows(2, 2, &[0.1, 0.0, 0.001, 0.01]),
        gram(&c),
        rows(2, 2, &[1.0 + eps, 1.0, 1.0, 1.0]),
    )
}

/// 2.3 — C. Kenney, A. J. Laub and M. Wette, "A stability-enhancing scaling procedure
/// for Schur–Riccati solvers", Systems Control Lett. 12 (1989) 241–250, Example 2:
/// A = [[0, ε], [0, 0]], B = [0, 1]ᵀ, Q = I, R = 1; ill-conditioned as ε → ∞.
/// Exact solution X = [[√(1 + 2ε)/ε, 1], [1, √(1 + 2ε)]].
fn ex_2_3(eps: f64) -> CarexExample {
    let s = (1.0 + 2.0 * eps).sqrt();
    CarexExample::build(
        "2.3",
        "Kenney, Laub & Wette 1989, Ex. 2: CARE ill-conditioned as ε → ∞",
        Some(eps),
        rows(2, 2, &[0.0, eps, 0.0, 0.0]),
        rows(2, 1, &[0.0, 1.0]),
        DMatrix::identity(2, 2),
        DMatrix::identity(1, 1),
    )
    .with_exact(rows(2, 2, &[s / eps, 1.0, 1.0, s]))
}

/// 2.4 — Z. Bai and Q. Qian (1994), as cited in the note: A = [[1 + ε, 1], [1, 1 + ε]],
/// B = I, Q = ε² I, R = I; the Hamiltonian becomes ill-conditioned as ε → 0.
/// Exact solution with t = 1 + ε: x₁₁ = x₂₂ = t + (√(t² + 1) + ε)/√2,
/// x₁₂ = x₁₁/(x₁₁ − t).
fn ex_2_4(eps: f64) -> CarexExample {
    let t = eps + 1.0;
    let x11 = (2.0 * t + std::f64::consts::SQRT_2 * ((t * t + 1.0).sqrt() + eps)) / 2.0;
    let x12 = x11 / (x11 - t);
    CarexExample::build(
        "2.4",
        "Bai & Qian 1994: ill-conditioned Hamiltonian as ε → 0",
        Some(eps),
        rows(2, 2, &[t, 1.0, 1.0, t]),
        DMatrix::identity(2, 2),
        DMatrix::identity(2, 2) * (eps * eps),
        DMatrix::identity(2, 2),
    )
    .with_exact(rows(2, 2, &[x11, x12, x12, x11]))
}

/// 2.5 — A. J. Laub (1992), as cited in the note (an H∞-type problem):
/// A = [[3 − ε, 1], [4, 2 − ε]], B = [1, 1]ᵀ, R = 1,
/// Q = [[4ε − 11, 2ε − 5], [2ε − 5, 2ε − 2]] (indefinite). The Hamiltonian eigenvalues
/// are ±ε ± i; the solution X = [[2, 1], [1, 1]] (for every ε) gives the closed-loop
/// poles −ε ± i, stabilising for ε > 0.
fn ex_2_5(eps: f64) -> CarexExample {
    CarexExample::build(
        "2.5",
        "Laub 1992: H-infinity problem, Hamiltonian eigenvalues ±ε ± i",
        Some(eps),
        rows(2, 2, &[3.0 - eps, 1.0, 4.0, 2.0 - eps]),
        rows(2, 1, &[1.0, 1.0]),
        rows(
            2,
            2,
            &[
                4.0 * eps - 11.0,
                2.0 * eps - 5.0,
                2.0 * eps - 5.0,
                2.0 * eps - 2.0,
            ],
        ),
        DMatrix::identity(1, 1),
    )
    .with_exact(rows(2, 2, &[2.0, 1.0, 1.0, 1.0]))
}

/// 2.6 — P. Hr. Petkov, N. D. Christov and M. M. Konstantinov, "On the numerical
/// properties of the Schur approach for solving the matrix Riccati equation", Systems
/// Control Lett. 9 (1987) 197–201: with the symmetric orthogonal V = I − (2/3) 𝟙𝟙ᵀ,
/// A = V diag(ε, 2ε, 3ε) V, B = I, R = ε I, Q = V diag(1/ε, 1, ε) V; the Hamiltonian is
/// increasingly badly scaled as ε → ∞. Exact solution
/// X = V diag(ε² + √(ε⁴ + 1), 2ε² + √(4ε⁴ + ε), 3ε² + ε √(9ε² + 1)) V.
fn ex_2_6(eps: f64) -> CarexExample {
    let v = DMatrix::identity(3, 3) - DMatrix::from_element(3, 3, 2.0 / 3.0);
    let e2 = eps * eps;
    let x = sandwich(
        &v,
        &[
            e2 + (e2 * e2 + 1.0).sqrt(),
            2.0 * e2 + (4.0 * e2 * e2 + eps).sqrt(),
            3.0 * e2 + eps * (9.0 * e2 + 1.0).sqrt(),
        ],
    );
    CarexExample::build(
        "2.6",
        "Petkov et al. 1987: increasingly badly scaled Hamiltonian as ε → ∞",
        Some(eps),
        sandwich(&v, &[eps, 2.0 * eps, 3.0 * eps]),
        DMatrix::identity(3, 3),
        sandwich(&v, &[1.0 / eps, 1.0, eps]),
        DMatrix::identity(3, 3) * eps,
    )
    .with_exact(x)
}

/// 2.7 — J. H. Chow and P. V. Kokotović, "A decomposition of near-optimum regulators for
/// systems with slow and fast modes", IEEE Trans. Automat. Control AC-21 (1976) 701–705:
/// magnetic tape control system, singularly perturbed with small ε; n = 4, m = 1,
/// C = [e₁ᵀ; e₃ᵀ], Q = Cᵀ C, R = 1. No closed-form solution.
fn ex_2_7(eps: f64) -> CarexExample {
    let mut a = DMatrix::zeros(4, 4);
    a[(0, 1)] = 0.400;
    a[(1, 2)] = 0.345;
    a[(2, 1)] = -0.524 / eps;
    a[(2, 2)] = -0.465 / eps;
    a[(2, 3)] = 0.262 / eps;
    a[(3, 3)] = -1.0 / eps;
    let mut b = DMatrix::zeros(4, 1);
    b[(3, 0)] = 1.0 / eps;
    let c = rows(2, 4, &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    CarexExample::build(
        "2.7",
        "Chow & Kokotović 1976: magnetic tape control system",
        Some(eps),
        a,
        b,
        gram(&c),
        DMatrix::identity(1, 1),
    )
}

/// 2.8 — Arnold & Laub 1984, Example 2: A = diag([[−ε, 1], [−1, −ε]], [[ε, 1], [−1, ε]]),
/// B = [1, 1, 1, 1]ᵀ, C = [1, 1, 1, 1], Q = Cᵀ C, R = 1; the closed-loop spectrum is
/// poorly separated as ε → 0. No closed-form solution.
fn ex_2_8(eps: f64) -> CarexExample {
    let a = rows(
        4,
        4,
        &[
            -eps, 1.0, 0.0, 0.0, //
            -1.0, -eps, 0.0, 0.0, //
            0.0, 0.0, eps, 1.0, //
            0.0, 0.0, -1.0, eps,
        ],
    );
    let c = DMatrix::from_element(1, 4, 1.0);
    CarexExample::build(
        "2.8",
        "Arnold & Laub 1984, Ex. 2: poor separation of the closed-loop spectrum as ε → 0",
        Some(eps),
        a,
        DMatrix::from_element(4, 1, 1.0),
        gram(&c),
        DMatrix::identity(1, 1),
    )
}

/// 2.9 — IFAC benchmark problem #90-06, as cited in the note: LQG design for a modified
/// Boeing B-767 at flutter condition; n = 55, m = 2. `BB01AD` generates two CAREs from
/// the two data files (its `IPAR(1)` = 1 or 2), formed here as it forms them (indices
/// 1-based as in `BB01AD`):
///
/// * A (both files): the 2 × 2 diagonal blocks at rows and columns (i, i + 1) for
///   i = 1, 3, …, 27 and i = 30, 32, …, 44, then columns 46–55 of every row, read from
///   the file; A(29, 29) = −5.301; the rest is zero. `BB012092.dat` holds the same
///   numbers, which `BB01AD` reads transposed, so the Kalman filter CARE has Aᵀ.
/// * Optimal state feedback (variant 1, the default; `BB012091.dat`): B(48, 1) =
///   B(51, 2) = 8·10⁵; R = diag(364.7, 14.59); C (10 × 55) has rows 1–6, columns 1–45
///   from the file and C(7, 47) = C(8, 46) = C(9, 50) = C(10, 49) = 1;
///   W = diag(0, 3.76·10⁻¹⁴, 1.20·10⁻¹³, 0, 0, 2.45·10⁻¹², 0, 0, 0, 0) (BB01AD sets only
///   these three entries of W, so rows 1, 4, 5 and 7–10 of C carry no weight).
/// * Kalman filter (variant 2; `BB012092.dat`): B (55 × 2) read from the file column by
///   column; R = diag(6.85·10⁻⁶, 373); C (3 × 55) with C(1, 52) = 0.3713,
///   C(1, 53) = 1.245, C(2, 48) = C(3, 51) = 8·10⁵, C(2, 54) = C(3, 55) = 1;
///   W = diag(28224, 2.742·10⁻⁵, 6.854·10⁻⁴). `BB01AD` writes C(1, 52) as the
///   single-precision constant `.3713`; its value is reproduced (0.3713 rounded to
///   single precision, 0.37130001187…).
///
/// Q = Cᵀ W C. No closed-form solution.
fn ex_2_9(kalman_filter: bool) -> Result<CarexExample, CarexError> {
    const N: usize = 55;
    let (file, text, rest) = if kalman_filter {
        ("BB012092.dat", BB012092, N * 2)
    } else {
        ("BB012091.dat", BB012091, 6 * 45)
    };
    let data = read_data_file(file, text, 22 * 4 + N * 10 + rest)?;
    let mut values = data.iter().copied();
    let mut next = || values.next().unwrap_or(f64::NAN);
    let mut a = DMatrix::zeros(N, N);
    // 0-based first index of each 2 × 2 block.
    for i in (0..28).step_by(2).chain((29..45).step_by(2)) {
        for j in 0..2 {
            for k in 0..2 {
                let v = next();
                if kalman_filter {
                    a[(i + k, i + j)] = v;
                } else {
                    a[(i + j, i + k)] = v;
                }
            }
        }
    }
    for i in 0..N {
        for j in 45..N {
            let v = next();
            if kalman_filter {
                a[(j, i)] = v;
            } else {
                a[(i, j)] = v;
            }
        }
    }
    a[(28, 28)] = -5.301;
    let mut b = DMatrix::zeros(N, 2);
    let (c, w, r, title) = if kalman_filter {
        for j in 0..2 {
            for i in 0..N {
                b[(i, j)] = next();
            }
        }
        let mut c = DMatrix::zeros(3, N);
        c[(0, 51)] = f64::from(0.3713_f32);
        c[(0, 52)] = 1.245;
        c[(1, 47)] = 8e5;
        c[(1, 53)] = 1.0;
        c[(2, 50)] = 8e5;
        c[(2, 54)] = 1.0;
        (
            c,
            vec![28224.0, 2.742e-5, 6.854e-4],
            rows(2, 2, &[6.85e-6, 0.0, 0.0, 373.0]),
            "IFAC benchmark problem #90-06: LQG design for a modified Boeing B-767 at flutter condition (Kalman filter CARE)",
        )
    } else {
        b[(47, 0)] = 8e5;
        b[(50, 1)] = 8e5;
        let mut c = DMatrix::zeros(10, N);
        for i in 0..6 {
            for j in 0..45 {
                c[(i, j)] = next();
            }
        }
        c[(6, 46)] = 1.0;
        c[(7, 45)] = 1.0;
        c[(8, 49)] = 1.0;
        c[(9, 48)] = 1.0;
        let mut w = vec![0.0; 10];
        w[1] = 3.76e-14;
        w[2] = 1.20e-13;
        w[5] = 2.45e-12;
        (
            c,
            w,
            rows(2, 2, &[364.7, 0.0, 0.0, 14.59]),
            "IFAC benchmark problem #90-06: LQG design for a modified Boeing B-767 at flutter condition (optimal state-feedback CARE)",
        )
    };
    Ok(CarexExample::build(
        "2.9",
        title,
        Some(if kalman_filter { 2.0 } else { 1.0 }),
        a,
        b,
        weighted_gram(&c, &w),
        r,
    ))
}

// ---------------------------------------------------------------------------------------
// Group 3: parameter-free problems of scalable size.

/// 3.1 — Laub 1979, Example 4: string of l high-speed vehicles; n = 2l − 1 (velocities at
/// odd, distances at even positions), m = l, C selects the l − 1 distances, Q = 10 Cᵀ C,
/// R = I. No closed-form solution.
fn ex_3_1(l: usize) -> CarexExample {
    let n = 2 * l - 1;
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, l);
    let mut q = DMatrix::zeros(n, n);
    for i in 0..n {
        // Position i + 1 in the note's 1-based numbering.
        if i % 2 == 0 {
            a[(i, i)] = -1.0;
            b[(i, i / 2)] = 1.0;
        } else {
            a[(i, i - 1)] = 1.0;
            a[(i, i + 1)] = -1.0;
            q[(i, i)] = 10.0;
        }
    }
    CarexExample::build(
        "3.1",
        "Laub 1979, Ex. 4: string of high-speed vehicles",
        None,
        a,
        b,
        q,
        DMatrix::identity(l, l),
    )
}

/// 3.2 — Laub 1979, Example 5: circulant A with −2 on the diagonal and 1 on the
/// (cyclic) neighbouring diagonals, B = Q = R = I. X is circulant with eigenvalues
/// λ_k + √(λ_k² + 1) for the eigenvalues λ_k = −2 + 2 cos(2πk/n) of A, so its first
/// column is x_j = (1/n) Σ_k (λ_k + √(λ_k² + 1)) cos(2πjk/n).
fn ex_3_2(n: usize) -> CarexExample {
    let mut a = DMatrix::zeros(n, n);
    for i in 0..n {
        a[(i, i)] = -2.0;
        a[(i, (i + 1) % n)] = 1.0;
        a[((i + 1) % n, i)] = 1.0;
    }
    let theta = 2.0 * std::f64::consts::PI / n as f64;
    // λ + √(λ² + 1) = 1/(√(λ² + 1) − λ), free of cancellation for λ ≤ 0.
    let d: Vec<f64> = (0..n)
        .map(|k| {
            let lambda = -2.0 + 2.0 * (theta * k as f64).cos();
            1.0 / ((lambda * lambda + 1.0).sqrt() - lambda)
        })
        .collect();
    let first: Vec<f64> = (0..n)
        .map(|j| {
            d.iter()
                .enumerate()
                .map(|(k, dk)| dk * (theta * ((j * k) % n) as f64).cos())
                .sum::<f64>()
                / n as f64
        })
        .collect();
    let x = DMatrix::from_fn(n, n, |r, c| first[(r + n - c) % n]);
    CarexExample::build(
        "3.2",
        "Laub 1979, Ex. 5: circulant matrices",
        None,
        a,
        DMatrix::identity(n, n),
        DMatrix::identity(n, n),
        DMatrix::identity(n, n),
    )
    .with_exact(x)
}

// ---------------------------------------------------------------------------------------
// Group 4: parameter-dependent problems of scalable size.

/// 4.1 — Laub 1979, Example 6: A = the n × n upper shift (ones on the superdiagonal),
/// B = eₙ, C = e₁ᵀ, Q = q Cᵀ C, R = r = 1; ill-conditioned (X grows fast with n).
/// Only q/r matters up to a scaling of X, so r is kept at its default 1.
fn ex_4_1(n: usize, q: f64) -> CarexExample {
    let mut a = DMatrix::zeros(n, n);
    for i in 0..n - 1 {
        a[(i, i + 1)] = 1.0;
    }
    let mut b = DMatrix::zeros(n, 1);
    b[(n - 1, 0)] = 1.0;
    let mut qm = DMatrix::zeros(n, n);
    qm[(0, 0)] = q;
    CarexExample::build(
        "4.1",
        "Laub 1979, Ex. 6: ill-conditioned Riccati equation",
        Some(q),
        a,
        b,
        qm,
        DMatrix::identity(1, 1),
    )
}

/// ∫ over [lo, hi] of the piecewise-linear hat function centred at node `i` of the
/// uniform grid with spacing 1/`np1` on [0, 1] (support [(i−1)/np1, (i+1)/np1], peak 1).
fn hat_integral(i: usize, np1: f64, lo: f64, hi: f64) -> f64 {
    let fi = i as f64;
    let (left, peak, right) = ((fi - 1.0) / np1, fi / np1, (fi + 1.0) / np1);
    let mut sum = 0.0;
    // Rising part: φ(x) = np1·x − (i − 1).
    let (a, b) = (lo.max(left), hi.min(peak));
    if a < b {
        sum += np1 * (b * b - a * a) / 2.0 - (fi - 1.0) * (b - a);
    }
    // Falling part: φ(x) = (i + 1) − np1·x.
    let (a, b) = (lo.max(peak), hi.min(right));
    if a < b {
        sum += (fi + 1.0) * (b - a) - np1 * (b * b - a * a) / 2.0;
    }
    sum
}

/// 4.2 — I. G. Rosen and C. Wang (1992), as cited in the note: LQ control of
/// one-dimensional heat flow, discretised by linear finite elements on n interior nodes
/// of [0, 1]. With the mass (Gram) matrix M = tridiag(1, 4, 1)/(6(n + 1)) and the
/// stiffness matrix K = a (n + 1) tridiag(1, −2, 1): A = M⁻¹ K, B = M⁻¹ b̂ with
/// b̂_i = b ∫_β φ_i, C = c ĉᵀ with ĉ_i = ∫_γ φ_i (φ_i the hat functions,
/// β = γ = [0.2, 0.3], b = c = 1), Q = Cᵀ C, R = 1.
fn ex_4_2(n: usize, a_diff: f64) -> CarexExample {
    let np1 = (n + 1) as f64;
    let (b_gain, c_gain) = (1.0, 1.0);
    let (beta, gamma) = ((0.2, 0.3), (0.2, 0.3));
    let mass = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            4.0 / (6.0 * np1)
        } else if i.abs_diff(j) == 1 {
            1.0 / (6.0 * np1)
        } else {
            0.0
        }
    });
    let stiffness = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            -2.0 * a_diff * np1
        } else if i.abs_diff(j) == 1 {
            a_diff * np1
        } else {
            0.0
        }
    });
    let bhat = DMatrix::from_fn(n, 1, |i, _| {
        b_gain * hat_integral(i + 1, np1, beta.0, beta.1)
    });
    let chat = DMatrix::from_fn(1, n, |_, i| {
        c_gain * hat_integral(i + 1, np1, gamma.0, gamma.1)
    });
    let chol = mass
        .cholesky()
        .expect("the finite-element mass matrix is symmetric positive definite");
    CarexExample::build(
        "4.2",
        "Rosen & Wang 1992: LQ control of one-dimensional heat flow",
        Some(a_diff),
        chol.solve(&stiffness),
        chol.solve(&bhat),
        gram(&chat),
        DMatrix::identity(1, 1),
    )
}

/// 4.3 — J. J. Hench, C. He, V. Kučera and V. Mehrmann (1995), as cited in the note:
/// a chain of l masses μ coupled by springs κ, each with a dashpot δ; the state is
/// (positions, velocities), n = 2l, with forces at the first and the last mass (m = 2):
/// A = [[0, I], [κ/μ·T, −δ/μ·I]] with T the tridiagonal (1, −2, 1) matrix whose first
/// and last rows are (−1, 1) and (1, −1), B = [0; (e₁, −e_l)/μ], Q = I, R = I
/// (δ = 4, κ = 1).
fn ex_4_3(l: usize, mu: f64) -> CarexExample {
    let (delta, kappa) = (4.0, 1.0);
    let n = 2 * l;
    let t = kappa / mu;
    let mut a = DMatrix::zeros(n, n);
    for i in 0..l {
        a[(i, l + i)] = 1.0;
        a[(l + i, l + i)] = -delta / mu;
    }
    a[(l, 0)] = -t;
    a[(l, 1)] = t;
    a[(n - 1, l - 2)] = t;
    a[(n - 1, l - 1)] = -t;
    for i in 1..l - 1 {
        a[(l + i, i)] = -2.0 * t;
        a[(l + i, i + 1)] = t;
        a[(l + i, i - 1)] = t;
    }
    let mut b = DMatrix::zeros(n, 2);
    b[(l, 0)] = 1.0 / mu;
    b[(n - 1, 1)] = -1.0 / mu;
    CarexExample::build(
        "4.3",
        "Hench et al. 1995: coupled springs, dashpots and masses",
        Some(mu),
        a,
        b,
        DMatrix::identity(n, n),
        DMatrix::identity(2, 2),
    )
}

/// 4.4 — Lang & Penzl (1994), as cited in the note: model of a rotating axle with l = 211
/// masses; n = 2l − 1 = 421, m = p = l = 211. The data file `BB01404.dat` holds the
/// vectors μ (l entries), δ (l), γ (l − 1) and κ (l − 1), in this order, and the
/// matrices are formed from them as `BB01AD` forms them (indices 1-based, i = 2, …, l
/// unless stated):
///
/// * A, columns 2 … l: A(1, 2) = −γ₁/μ₁; A(i − 1, i) = γ_{i−1}/μ_{i−1} (i > 2),
///   A(i, i) = −γ_{i−1}(1/μ_{i−1} + 1/μ_i), A(i + 1, i) = γ_{i−1}/μ_i (i < l);
/// * A, columns l + 1 … 2l − 1: the same pattern with κ, in column l + i − 1:
///   A(1, l + 1) = −κ₁/μ₁; A(i − 1, l + i − 1) = κ_{i−1}/μ_{i−1} (i > 2),
///   A(i, l + i − 1) = −κ_{i−1}(1/μ_{i−1} + 1/μ_i), A(i + 1, l + i − 1) = κ_{i−1}/μ_i
///   (i < l);
/// * A, the δ terms, with d_i = δ_i/μ_i and s_i = d_{i−1} − d_i: A(1, 1) = −d₁;
///   A(i, 1) = −s_i, A(i, i) −= d_i, A(i, j) = s_i for 2 ≤ j ≤ i − 2,
///   A(i, i − 1) += s_i (i > 2);
/// * A(l + i, i + 1) = 1 for i = 1, …, l − 1; the rest of A is zero;
/// * B (n × l): B(1, 1) = B(2, 1) = 1/μ₁, B(i, i) = −1/μ_i, B(i + 1, i) = 1/μ_i (i < l);
/// * C (l × n): C(1, 1) = 1, C(i, i) = γ_{i−1}, C(i, l + i − 1) = κ_{i−1};
///   W = diag(1, 1/(γ_{i−1}² + κ_{i−1}²)); Q = Cᵀ W C, R = I.
///
/// No closed-form solution. (κ is of order 10⁹–10¹¹, so A is badly scaled.)
fn ex_4_4() -> Result<CarexExample, CarexError> {
    let l = L_4_4;
    let n = 2 * l - 1;
    let data = read_data_file("BB01404.dat", BB01404, 4 * l - 2)?;
    // The vectors, 1-based (BB01AD's DWORK: μ, δ, γ, κ one after the other).
    let mu = |i: usize| data[i - 1];
    let delta = |i: usize| data[l + i - 1];
    let gamma = |i: usize| data[2 * l + i - 1];
    let kappa = |i: usize| data[3 * l + i - 2];
    // A(i, j) with BB01AD's 1-based indices.
    let mut a = DMatrix::zeros(n, n);
    let at = |i: usize, j: usize| (i - 1, j - 1);
    for i in 1..l {
        a[at(l + i, i + 1)] = 1.0;
    }
    a[at(1, 2)] = -gamma(1) / mu(1);
    for i in 2..=l {
        let temp = gamma(i - 1) / mu(i - 1);
        let ttemp = gamma(i - 1) / mu(i);
        if i > 2 {
            a[at(i - 1, i)] = temp;
        }
        a[at(i, i)] = -(temp + ttemp);
        if i < l {
            a[at(i + 1, i)] = ttemp;
        }
    }
    let mut temp = delta(1) / mu(1);
    a[at(1, 1)] = -temp;
    for i in 2..=l {
        let ttemp = temp;
        temp = delta(i) / mu(i);
        let sum = ttemp - temp;
        a[at(i, 1)] = -sum;
        a[at(i, i)] -= temp;
        for j in 2..i.saturating_sub(1) {
            a[at(i, j)] = sum;
        }
        if i > 2 {
            a[at(i, i - 1)] += sum;
        }
    }
    a[at(1, l + 1)] = -kappa(1) / mu(1);
    for i in 2..=l {
        let temp = kappa(i - 1) / mu(i - 1);
        let ttemp = kappa(i - 1) / mu(i);
        if i > 2 {
            a[at(i - 1, l + i - 1)] = temp;
        }
        a[at(i, l + i - 1)] = -(temp + ttemp);
        if i < l {
            a[at(i + 1, l + i - 1)] = ttemp;
        }
    }
    let mut b = DMatrix::zeros(n, l);
    b[at(1, 1)] = 1.0 / mu(1);
    for i in 1..=l {
        let temp = 1.0 / mu(i);
        if i > 1 {
            b[at(i, i)] = -temp;
        }
        if i < l {
            b[at(i + 1, i)] = temp;
        }
    }
    let mut c = DMatrix::zeros(l, n);
    let mut w = vec![0.0; l];
    c[at(1, 1)] = 1.0;
    w[0] = 1.0;
    for i in 2..=l {
        let (g, k) = (gamma(i - 1), kappa(i - 1));
        c[at(i, i)] = g;
        c[at(i, l + i - 1)] = k;
        w[i - 1] = 1.0 / (g * g + k * k);
    }
    Ok(CarexExample::build(
        "4.4",
        "Lang & Penzl 1994: rotating axle",
        None,
        a,
        b,
        weighted_gram(&c, &w),
        DMatrix::identity(l, l),
    ))
}
