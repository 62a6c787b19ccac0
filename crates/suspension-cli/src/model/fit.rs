//! The JSON document of `suspension fit --json`: the library's [`Fit`] keyed by the
//! estimated configuration keys, with the residual of every data point against its
//! [`ResidualLabel`], the report of every start ([`StartReport`]), the determined
//! combinations ([`DeterminedCombination`]) in words, and the warnings.
//!
//! The library's own serialisation of these types indexes the parameters by position and
//! names terminations by their machine names; the document keys them by configuration key
//! and gives each termination in words, as it always has, so it is written with the
//! records below, every number taken from the library's values.
//!
//! [`StartReport`]: suspension::identify::StartReport

use std::collections::BTreeMap;

use schemars::{JsonSchema, Schema};
use serde::Serialize;
use serde_json::Value;
use suspension::analysis::identification::{ResidualLabel, Signal};
use suspension::identify::{DeterminedCombination, Fit, Parameter};

use crate::error::CliError;
use crate::output::SCHEMA_VERSION;

/// The schema of the document.
pub fn schema() -> Schema {
    super::schema_for::<FitJson>()
}

/// A number, `None` (JSON `null`) where it is NaN or ±∞ (JSON has no such numbers).
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// One estimated parameter, as the command has it: its configuration key and the range
/// the fit searched.
pub struct FittedKey<'a> {
    /// The dotted configuration key.
    pub key: &'static str,
    /// Initial value, bounds and scale, in the key's unit.
    pub parameter: &'a Parameter,
}

/// A determined combination in words (see `commands::fit`).
pub struct CombinationWords {
    /// E.g. `hydraulic.flow_coefficient·hydraulic.spool_gain`.
    pub name: String,
    /// Its unit, from the keys' units.
    pub unit: String,
}

/// Where a residual sits: the frequency of a frequency-response point or the time of a
/// step sample.
#[derive(Serialize, JsonSchema)]
#[serde(untagged)]
enum Abscissa {
    Frequency {
        /// Frequency (Hz).
        freq_hz: f64,
    },
    Time {
        /// Time (s).
        t: f64,
    },
}

/// One residual: a data point, the model's value there and their difference. (Its
/// schema stays open to other keys: the abscissa's key, `freq_hz` or `t`, is one of two
/// flattened alternatives, which `additionalProperties: false` would reject.)
#[derive(Serialize, JsonSchema)]
struct ResidualJson<'a> {
    /// The data file of the point.
    file: &'a str,
    /// The data row, counted from 1.
    row: usize,
    #[serde(flatten)]
    at: Abscissa,
    /// The signal's column name (`body_db`, `axle_db`, `x1`, `x2`, `force`).
    signal: &'static str,
    /// The signal's unit (`dB`, `m`, `N`).
    unit: &'static str,
    /// The measured value (`unit`).
    measured: f64,
    /// The fitted model's value (`unit`).
    model: f64,
    /// model − measured (`unit`).
    difference: f64,
    /// The weighted residual (the difference times the signal's weight).
    weighted_residual: f64,
}

/// One start of the multi-start search.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct StartJson<'a> {
    /// Start point, in the order of `parameters` (their units).
    initial: &'a [f64],
    /// Final point, in the order of `parameters`; the start point if the start failed.
    estimates: &'a [f64],
    /// Final cost ½ Σ r²; `null` if the start failed.
    cost: Option<f64>,
    /// Why it stopped, in words; `null` if the start point itself failed.
    termination: Option<&'static str>,
    /// Whether it stopped on a convergence test.
    converged: bool,
    /// Iterations used.
    iterations: usize,
    /// Why the start point failed, if it did.
    error: &'a Option<String>,
}

/// A combination a·b^β that the data determine although a and b are not.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct CombinationJson {
    /// The keys of a and b.
    parameters: [&'static str; 2],
    /// The combination in words.
    name: String,
    /// β (dimensionless).
    exponent: f64,
    /// a·b^β at the estimates (`unit`).
    value: f64,
    /// The unit of `value`.
    unit: String,
    /// The relative standard error of the value (dimensionless).
    relative_standard_error: f64,
    /// The interval at `confidence_level` (`unit`); an end is `null` where it overflows.
    confidence_interval: [Option<f64>; 2],
}

/// The document of `fit --json`. The maps are keyed by the estimated configuration keys;
/// each value is in its key's unit.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct FitJson<'a> {
    /// The version of the document's shape ([`SCHEMA_VERSION`]).
    schema_version: u32,
    /// The estimated keys, in the order of `--params`.
    parameters: Vec<&'static str>,
    /// The start values.
    initial: BTreeMap<&'static str, f64>,
    /// The search range `[lower, upper]`.
    bounds: BTreeMap<&'static str, [f64; 2]>,
    /// The estimates.
    estimates: BTreeMap<&'static str, f64>,
    /// Linearised standard errors; `null` where the key is not identifiable.
    standard_errors: BTreeMap<&'static str, Option<f64>>,
    /// The confidence level of the intervals (a probability).
    confidence_level: f64,
    /// The intervals `[lo, hi]` at `confidence_level`; `null` without a standard error.
    confidence_intervals: BTreeMap<&'static str, Option<[Option<f64>; 2]>>,
    /// Correlations of the estimates, in the order of `parameters`; `null` in the rows
    /// and columns of keys without a standard error.
    correlation: Vec<Vec<Option<f64>>>,
    /// Every residual.
    residuals: Vec<ResidualJson<'a>>,
    /// ½ Σ r² at the estimates.
    cost: f64,
    /// √(Σ r² / (m − n)).
    residual_standard_deviation: f64,
    /// m − n.
    degrees_of_freedom: usize,
    /// Whether the chosen start converged.
    converged: bool,
    /// Why the chosen start stopped, in words.
    termination: &'static str,
    /// Iterations of the chosen start.
    iterations: usize,
    /// Model evaluations over all starts and the statistics.
    evaluations: usize,
    /// Condition number of the column-scaled Jacobian; `null` where it is infinite (a
    /// key without sensitivity) or could not be computed.
    condition_number: Option<f64>,
    /// Whether each estimate ended on a bound.
    at_bound: BTreeMap<&'static str, bool>,
    /// One record per start, in start order.
    starts: Vec<StartJson<'a>>,
    /// The determined combinations (at most one).
    combinations: Vec<CombinationJson>,
    /// The warnings, as sentences.
    warnings: &'a [String],
    /// Wall-clock time of the fit (s).
    elapsed_s: f64,
}

/// What the document is built from.
pub struct FitInputs<'a> {
    /// The library's result.
    pub result: &'a Fit,
    /// The estimated keys, in the order of the fit.
    pub keys: &'a [FittedKey<'a>],
    /// The residuals' labels, in the order of `result.residuals`.
    pub labels: &'a [ResidualLabel],
    /// The model's value at each label.
    pub model: &'a [f64],
    /// The frequency-response file and the step-test file (empty when not given).
    pub files: &'a [String],
    /// The combinations of `result.combinations` in words.
    pub combinations: Vec<CombinationWords>,
    /// The warnings.
    pub warnings: &'a [String],
    /// Wall-clock time of the fit (s).
    pub elapsed_s: f64,
    /// The confidence level of the intervals.
    pub confidence_level: f64,
}

/// The data file a signal comes from: the frequency response's or the step test's.
pub fn file_of(signal: Signal, files: &[String]) -> &str {
    match signal {
        Signal::BodyDb | Signal::AxleDb => &files[0],
        _ => &files[1],
    }
}

/// The document of `fit --json`, as a JSON value.
pub fn fit_json(i: &FitInputs<'_>) -> Result<Value, CliError> {
    let r = i.result;
    let keyed = |f: &dyn Fn(usize) -> f64| -> BTreeMap<&'static str, f64> {
        i.keys
            .iter()
            .enumerate()
            .map(|(j, k)| (k.key, f(j)))
            .collect()
    };
    let residuals = i
        .labels
        .iter()
        .zip(i.model)
        .zip(&r.residuals)
        .map(|((l, &m), &weighted)| ResidualJson {
            file: file_of(l.signal, i.files),
            row: l.row + 1,
            at: match l.signal {
                Signal::BodyDb | Signal::AxleDb => Abscissa::Frequency {
                    freq_hz: l.abscissa,
                },
                _ => Abscissa::Time { t: l.abscissa },
            },
            signal: l.signal.column(),
            unit: l.signal.unit(),
            measured: l.measured,
            model: m,
            difference: m - l.measured,
            weighted_residual: weighted,
        })
        .collect();
    let starts = r
        .starts
        .iter()
        .map(|s| StartJson {
            initial: &s.initial,
            estimates: &s.estimates,
            cost: finite(s.cost),
            termination: s.termination.map(|t| t.describe()),
            converged: s.termination.is_some_and(|t| t.converged()),
            iterations: s.iterations,
            error: &s.error,
        })
        .collect();
    let combinations = r
        .combinations
        .iter()
        .zip(&i.combinations)
        .map(|(c, words): (&DeterminedCombination, _)| CombinationJson {
            parameters: [i.keys[c.first].key, i.keys[c.second].key],
            name: words.name.clone(),
            exponent: c.exponent,
            value: c.value,
            unit: words.unit.clone(),
            relative_standard_error: c.relative_standard_error,
            confidence_interval: [
                finite(c.confidence_interval.0),
                finite(c.confidence_interval.1),
            ],
        })
        .collect();
    let doc = FitJson {
        schema_version: SCHEMA_VERSION,
        parameters: i.keys.iter().map(|k| k.key).collect(),
        initial: keyed(&|j| i.keys[j].parameter.initial),
        bounds: i
            .keys
            .iter()
            .map(|k| (k.key, [k.parameter.lower, k.parameter.upper]))
            .collect(),
        estimates: keyed(&|j| r.estimates[j]),
        standard_errors: i
            .keys
            .iter()
            .zip(&r.standard_errors)
            .map(|(k, s)| (k.key, s.and_then(finite)))
            .collect(),
        confidence_level: i.confidence_level,
        confidence_intervals: i
            .keys
            .iter()
            .zip(&r.confidence_intervals)
            .map(|(k, c)| (k.key, c.map(|(lo, hi)| [finite(lo), finite(hi)])))
            .collect(),
        correlation: r
            .correlation
            .iter()
            .map(|row| row.iter().map(|&c| finite(c)).collect())
            .collect(),
        residuals,
        cost: r.cost,
        residual_standard_deviation: r.residual_standard_deviation,
        degrees_of_freedom: r.degrees_of_freedom,
        converged: r.converged,
        termination: r.termination.describe(),
        iterations: r.iterations,
        evaluations: r.evaluations,
        condition_number: finite(r.condition_number),
        at_bound: i
            .keys
            .iter()
            .zip(&r.at_bound)
            .map(|(k, &b)| (k.key, b))
            .collect(),
        starts,
        combinations,
        warnings: i.warnings,
        elapsed_s: i.elapsed_s,
    };
    serde_json::to_value(doc)
        .map_err(|e| CliError::internal(format!("cannot serialise the fit: {e}")))
}
