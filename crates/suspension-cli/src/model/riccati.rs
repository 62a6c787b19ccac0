//! The JSON document of `suspension riccati --json`: the stabilising solution X, the gain
//! K and the solver's diagnostics (the library's [`CareSolution`]), the options the
//! solver ran with, the solve times, and for `--method kleinman` every iterate (the
//! library's [`KleinmanIterate`] with its index).
//!
//! The document does not flatten [`CareSolution`] itself: its serialised form always has
//! `kleinman_iterates` (empty for the direct method) and no iterate index, while this
//! document has the key for `--method kleinman` only, each iterate with its `iteration`.

use schemars::{JsonSchema, Schema};
use serde::{Serialize, Serializer};
use serde_json::Value;
use suspension::riccati::{CareMethod, CareOptions, CareSolution, KleinmanIterate, KleinmanStop};
use suspension::{Complex, DMatrix};

use crate::error::CliError;
use crate::output::{matrix_json, poles_json, SCHEMA_VERSION};

/// The schema of the document.
pub fn schema() -> Schema {
    super::schema_for::<RiccatiJson>()
}

/// A matrix row-major as nested arrays, `[[a11, a12], [a21, a22]]`, written by the
/// CLI's [`matrix_json`] (a non-finite entry would be `null`; the solver returns finite
/// matrices or an error). Schema: `#[schemars(with = "Vec<Vec<f64>>")]`.
pub(crate) fn matrix<S: Serializer>(m: &DMatrix<f64>, serializer: S) -> Result<S::Ok, S::Error> {
    matrix_json(m).serialize(serializer)
}

/// Complex numbers as `[{"re": .., "im": ..}, ..]`, written by the CLI's [`poles_json`].
/// Schema: `#[schemars(with = "Vec<Pole>")]`.
fn complex_list<S: Serializer>(values: &[Complex<f64>], serializer: S) -> Result<S::Ok, S::Error> {
    poles_json(values).serialize(serializer)
}

/// The schema of a closed-loop pole λ as [`complex_list`] writes it.
#[derive(JsonSchema)]
#[allow(dead_code)] // only its schema is used
struct Pole {
    /// Re λ (rad/s).
    re: f64,
    /// Im λ (rad/s).
    im: f64,
}

/// The solver options as given on the command line (and their defaults).
#[derive(Serialize, JsonSchema)]
struct OptionsJson<'a> {
    /// Whether the direct method balances the Hamiltonian first.
    balance: bool,
    /// The most Newton refinement steps after the sign-function iteration.
    max_refinement_steps: usize,
    /// The stopping test of Kleinman's iteration.
    kleinman_stop: &'a KleinmanStop,
    /// The most Kleinman iterations.
    kleinman_max_iterations: usize,
    /// Whether `--initial-gain` gave the iteration's start K0.
    initial_gain_given: bool,
}

/// One Kleinman iterate with its index (0 is the initial gain).
#[derive(Serialize, JsonSchema)]
struct IterateJson<'a> {
    /// The iterate's index, 0 for the initial gain K0.
    iteration: usize,
    #[serde(flatten)]
    iterate: &'a KleinmanIterate,
}

/// The document of `riccati --json`.
#[derive(Serialize, JsonSchema)]
pub struct RiccatiJson<'a> {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    /// `direct` or `kleinman`.
    method: CareMethod,
    /// Number of states (rows of A).
    n: usize,
    /// Number of inputs (columns of B).
    m: usize,
    /// The stabilising solution X (n × n), row-major.
    #[serde(serialize_with = "matrix")]
    #[schemars(with = "Vec<Vec<f64>>")]
    x: &'a DMatrix<f64>,
    /// K = R⁻¹ Bᵀ X (m × n), row-major: the optimal control is u = −K x.
    #[serde(serialize_with = "matrix")]
    #[schemars(with = "Vec<Vec<f64>>")]
    k: &'a DMatrix<f64>,
    /// ‖Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q‖_F / ‖X‖_F (in the units of A, 1/s for a model in
    /// seconds).
    relative_residual: f64,
    /// Normwise backward error ‖Aᵀ X + X A − X G X + Q‖_F / (2‖A‖_F‖X‖_F + ‖G‖_F‖X‖_F² +
    /// ‖Q‖_F), G = B R⁻¹ Bᵀ (dimensionless; the same in any units).
    backward_error: f64,
    /// ‖X − Xᵀ‖_F / ‖X‖_F before symmetrising (dimensionless).
    symmetry_error: f64,
    /// The eigenvalues of A − B K (rad/s).
    #[serde(serialize_with = "complex_list")]
    #[schemars(with = "Vec<Pole>")]
    closed_loop_poles: &'a [Complex<f64>],
    /// Sign-function or Kleinman iterations.
    iterations: usize,
    /// Newton refinement steps of the direct method.
    refinement_steps: usize,
    /// The median wall-clock time of one solve (s).
    solve_seconds: f64,
    /// The shortest wall-clock time of one solve (s).
    solve_seconds_min: f64,
    /// How many times the equation was solved (`--repeat`).
    repeat: u32,
    options: OptionsJson<'a>,
    /// Every Kleinman iterate; for `--method kleinman` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Vec<IterateJson<'static>>")]
    kleinman_iterates: Option<Vec<IterateJson<'a>>>,
}

/// How long the solves took.
pub struct SolveTimes {
    /// How many solves were run.
    pub repeat: u32,
    /// Their median wall-clock time (s).
    pub median_s: f64,
    /// Their shortest wall-clock time (s).
    pub min_s: f64,
}

/// The document for `solution` of the CARE with `n` states and `m` inputs, solved with
/// `options`.
pub fn riccati_json(
    n: usize,
    m: usize,
    solution: &CareSolution,
    options: &CareOptions,
    times: &SolveTimes,
) -> Result<Value, CliError> {
    let d = &solution.diagnostics;
    let kleinman_iterates = (options.method == CareMethod::Kleinman).then(|| {
        d.kleinman_iterates
            .iter()
            .enumerate()
            .map(|(iteration, iterate)| IterateJson { iteration, iterate })
            .collect()
    });
    serde_json::to_value(RiccatiJson {
        schema_version: SCHEMA_VERSION,
        method: options.method,
        n,
        m,
        x: &solution.x,
        k: &solution.gain,
        relative_residual: d.relative_residual,
        backward_error: d.backward_error,
        symmetry_error: d.symmetry_error,
        closed_loop_poles: &d.closed_loop_poles,
        iterations: d.iterations,
        refinement_steps: d.refinement_steps,
        solve_seconds: times.median_s,
        solve_seconds_min: times.min_s,
        repeat: times.repeat,
        options: OptionsJson {
            balance: options.balance,
            max_refinement_steps: options.max_refinement_steps,
            kleinman_stop: &options.kleinman_stop,
            kleinman_max_iterations: options.kleinman_max_iterations,
            initial_gain_given: options.initial_gain.is_some(),
        },
        kleinman_iterates,
    })
    .map_err(|e| CliError::internal(format!("cannot serialise the Riccati solution: {e}")))
}
