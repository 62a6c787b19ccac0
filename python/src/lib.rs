//! `suspension._core`: the PyO3 extension behind the Python package `suspension`.
//!
//! Three kinds of functions, all releasing the GIL while they compute (`Python::detach`):
//!
//! - **`Study`**: an immutable `suspension::Configuration` (a preset, then a TOML
//!   document, then `set` overrides, each validated as the CLI validates them). Its
//!   [`PyStudy::cli_args`] are the `--preset`/`--set` arguments that give the CLI the same
//!   study bit for bit: every key whose value differs from the preset's, written as the
//!   shortest decimal that parses back to the same double.
//! - **`run_cli(args)`**: one command of the `suspension` binary (its library,
//!   `suspension_cli::run`) and its standard output. The package's `design`, `step`,
//!   `compare`, `batch`, ... call it with `--json`, so their dicts are the CLI's JSON
//!   documents exactly (same code, same numbers).
//! - **direct bindings** returning NumPy arrays: `care` (the generalised CARE of
//!   `suspension::riccati::general`, scipy's `solve_continuous_are` arguments),
//!   `state_space` (the closed loop from road displacement to `Output::ALL`) and `freq`
//!   (the exact linear response at any frequencies, or the hydraulic actuator's).
//!
//! Errors are raised as the classes of `suspension._errors` (all `SuspensionError`, a
//! `ValueError`), with the typed fields of the library's errors as attributes.

use numpy::{Complex64, PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use suspension::analysis::actuator::desired_force;
use suspension::analysis::frequency::{frequency_response, magnitude_db, phase_deg};
use suspension::analysis::hydraulic_runs::{
    estimate_frequency_response, hydraulic_frequency_response, IntegratorRequest, RunSettings,
};
use suspension::analysis::periodic::PeriodicOptions;
use suspension::analysis::{linear_closed_loop, AnalysisError, Controller, Output};
use suspension::budget::{Budget, BudgetError, Quantity};
use suspension::config::{find_key, ConfigError, Configuration, Value, KEYS};
use suspension::lqr::design as lqr_design;
use suspension::params::ParameterError;
use suspension::riccati::general::{solve_care_general, GeneralCareError};
use suspension::riccati::{CareError, CareOptions};
use suspension::DMatrix;

// ------------------------------------------------------------------------------ errors

/// An instance of `suspension._errors.<class>` with `message` and keyword attributes.
fn raise(py: Python<'_>, class: &str, message: String, attrs: &[(&str, Py<PyAny>)]) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py.import("suspension._errors")?.getattr(class)?;
        let kwargs = PyDict::new(py);
        for (k, v) in attrs {
            kwargs.set_item(*k, v)?;
        }
        let value = cls.call((message.clone(),), Some(&kwargs))?;
        Ok(PyErr::from_value(value))
    };
    build().unwrap_or_else(|e| e)
}

fn obj<'py, T: IntoPyObject<'py>>(py: Python<'py>, v: T) -> Py<PyAny> {
    use pyo3::IntoPyObjectExt;
    v.into_py_any(py).unwrap_or_else(|_| py.None())
}

fn parameter_error(py: Python<'_>, e: &ParameterError) -> PyErr {
    raise(
        py,
        "ParameterError",
        suspension::config::parameter_message(e),
        &[
            ("key", obj(py, e.key.as_str())),
            ("value", obj(py, e.value)),
            ("unit", obj(py, e.unit)),
            ("accepted", obj(py, e.accepted.as_str())),
        ],
    )
}

fn config_error(py: Python<'_>, e: &ConfigError) -> PyErr {
    match e {
        ConfigError::Parameter(p) => parameter_error(py, p),
        other => raise(py, "ConfigError", other.to_string(), &[]),
    }
}

fn budget_error(py: Python<'_>, e: &BudgetError) -> PyErr {
    raise(
        py,
        "BudgetError",
        e.to_string(),
        &[
            ("what", obj(py, e.what.as_str())),
            ("quantity", obj(py, format!("{:?}", e.quantity))),
            ("unit", obj(py, e.quantity.unit())),
            ("estimate", obj(py, e.estimate)),
            ("limit", obj(py, e.limit)),
            ("raisable", obj(py, e.raisable)),
        ],
    )
}

fn analysis_error(py: Python<'_>, e: &AnalysisError) -> PyErr {
    match e {
        AnalysisError::Parameter(p) => parameter_error(py, p),
        other => raise(py, "AnalysisError", other.to_string(), &[]),
    }
}

fn care_error(py: Python<'_>, e: &GeneralCareError) -> PyErr {
    let reason = match e {
        GeneralCareError::SingularDescriptor { .. } => "singular_descriptor",
        GeneralCareError::Care(c) => match c {
            CareError::DimensionMismatch { .. } => "dimension_mismatch",
            CareError::Empty { .. } => "empty",
            CareError::NonFinite { .. } => "non_finite",
            CareError::QNotSymmetric { .. } => "q_not_symmetric",
            CareError::RNotSymmetric { .. } => "r_not_symmetric",
            CareError::RNotPositiveDefinite { .. } => "r_not_positive_definite",
            CareError::NotStabilisable { .. } => "not_stabilisable",
            CareError::ImaginaryAxisEigenvalues { .. } => "imaginary_axis_eigenvalues",
            CareError::InitialGainNotStabilising { .. } => "initial_gain_not_stabilising",
            CareError::InitialGainTooLarge { .. } => "initial_gain_too_large",
            CareError::NotRepresentable { .. } => "not_representable",
            CareError::BadlyScaled { .. } => "badly_scaled",
            CareError::NonFiniteDiagnostic { .. } => "non_finite_diagnostic",
            CareError::NoConvergence { .. } => "no_convergence",
            CareError::Lyapunov(_) => "lyapunov",
        },
    };
    raise(
        py,
        "CareError",
        e.to_string(),
        &[("reason", obj(py, reason))],
    )
}

/// A `suspension_cli::CliError` as the closest Python class: a budget refusal (its hint
/// names `--allow-large` or its message the budget) as `BudgetError`, other input errors
/// as `AnalysisError`, an unconverged run as `AnalysisError` with its partial `output`.
fn cli_error(py: Python<'_>, e: &suspension_cli::CliError) -> PyErr {
    use suspension_cli::ErrorKind;
    let budget = e.message.contains("budget")
        || e.hint
            .as_deref()
            .is_some_and(|h| h.contains("--allow-large"));
    let class = match e.kind {
        ErrorKind::Input if budget => "BudgetError",
        ErrorKind::Input | ErrorKind::NotConverged => "AnalysisError",
        ErrorKind::Internal => "SuspensionError",
    };
    raise(
        py,
        class,
        e.message.clone(),
        &[
            ("hint", obj(py, e.hint.clone())),
            ("output", obj(py, e.output.clone())),
        ],
    )
}

// ------------------------------------------------------------------------------- Study

/// A validated study: a preset, a TOML document and `set` overrides (immutable).
#[pyclass(frozen, module = "suspension._core", name = "Study")]
#[derive(Clone)]
struct PyStudy {
    config: Configuration,
    /// The configuration the CLI builds of [`PyStudy::cli_args`] (the same study, with
    /// the `--set` list of those arguments): the `configuration` of a document and the
    /// origins of an error's hint. Built on first use, once per study (a study is
    /// immutable: `set` makes a new one).
    canonical: std::sync::OnceLock<Configuration>,
}

fn validated(py: Python<'_>, config: Configuration) -> PyResult<PyStudy> {
    config.validate().map_err(|e| parameter_error(py, &e))?;
    Ok(PyStudy {
        config,
        canonical: std::sync::OnceLock::new(),
    })
}

impl PyStudy {
    /// [`PyStudy::canonical`], built now if it was not.
    fn canonical(&self) -> Result<&Configuration, ConfigError> {
        if let Some(c) = self.canonical.get() {
            return Ok(c);
        }
        let mut config = preset_configuration(self.config.preset)?;
        for arg in self.set_args() {
            config.apply_set(&arg)?;
        }
        Ok(self.canonical.get_or_init(|| config))
    }

    /// `KEY=VALUE` of every key whose value differs from the preset's (the `--set`
    /// arguments of [`PyStudy::cli_args`]).
    fn set_args(&self) -> Vec<String> {
        let Ok(base) = preset_base(self.config.preset) else {
            return Vec::new();
        };
        KEYS.iter()
            .filter_map(|key| {
                let v = key.raw(&self.config.study);
                (v.to_bits() != key.raw(&base).to_bits())
                    .then(|| format!("{}={}", key.key, set_text(key, v)))
            })
            .collect()
    }
}

fn value_object(py: Python<'_>, v: Value<'static>) -> Py<PyAny> {
    match v {
        Value::Number(x) => obj(py, x),
        Value::Choice(name) => obj(py, name),
    }
}

/// The `--set` text of a key's value: a choice's name, or the shortest decimal that
/// parses back to the same double (Rust's `Display` of `f64`).
fn set_text(key: &suspension::config::Key, raw: f64) -> String {
    match key.choice_name(raw) {
        Some(name) if key.choices().is_some() => name.to_string(),
        _ => format!("{raw}"),
    }
}

/// The configuration of a preset, parsed from its TOML once per process (parsing takes
/// ~0.2 ms, which `cli_args` and `design` would otherwise pay on every call).
fn preset_configuration(name: &str) -> Result<Configuration, ConfigError> {
    use std::sync::OnceLock;
    type Presets = Vec<(&'static str, Result<Configuration, ConfigError>)>;
    static PRESETS: OnceLock<Presets> = OnceLock::new();
    let presets = PRESETS.get_or_init(|| {
        suspension::config::PRESETS
            .iter()
            .map(|(p, _)| (*p, Configuration::preset(p)))
            .collect()
    });
    match presets.iter().find(|(p, _)| *p == name) {
        Some((_, config)) => config.clone(),
        None => Configuration::preset(name),
    }
}

/// The study of a preset ([`preset_configuration`]'s).
fn preset_base(name: &str) -> Result<suspension::Study, ConfigError> {
    preset_configuration(name).map(|c| c.study)
}

#[pymethods]
impl PyStudy {
    /// The study of a preset (`thesis-rig`, `passenger-car`).
    #[staticmethod]
    fn preset(py: Python<'_>, name: &str) -> PyResult<Self> {
        let config = Configuration::preset(name).map_err(|e| config_error(py, &e))?;
        validated(py, config)
    }

    /// A preset with the keys of a TOML document applied (`label` names it in errors).
    #[staticmethod]
    #[pyo3(signature = (text, preset = "thesis-rig", label = "TOML document"))]
    fn from_toml_text(py: Python<'_>, text: &str, preset: &str, label: &str) -> PyResult<Self> {
        let mut config = Configuration::preset(preset).map_err(|e| config_error(py, &e))?;
        config
            .apply_file(text, label)
            .map_err(|e| config_error(py, &e))?;
        validated(py, config)
    }

    /// A preset with a TOML configuration applied: `source` is the document's text, or
    /// the path of a file (a `str` naming an existing file without a newline or `=`, or
    /// any `os.PathLike`), which is read here.
    #[staticmethod]
    #[pyo3(signature = (source, preset = "thesis-rig"))]
    fn from_toml(py: Python<'_>, source: &Bound<'_, PyAny>, preset: &str) -> PyResult<Self> {
        let path: Option<std::path::PathBuf> = if let Ok(text) = source.extract::<String>() {
            let p = std::path::PathBuf::from(&text);
            if !text.contains('\n') && !text.contains('=') && p.is_file() {
                Some(p)
            } else {
                return Self::from_toml_text(py, &text, preset, "TOML document");
            }
        } else {
            Some(source.extract::<std::path::PathBuf>()?)
        };
        let path = path.unwrap_or_default();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            raise(
                py,
                "ConfigError",
                format!("cannot read the config file '{}': {e}", path.display()),
                &[],
            )
        })?;
        Self::from_toml_text(py, &text, preset, &path.display().to_string())
    }

    /// A new study with `key` set to `value` (a number in the key's SI unit, or a
    /// choice's name), validated as a whole; this study is unchanged.
    fn set(&self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<Self> {
        let mut config = self.config.clone();
        let arg = if let Ok(name) = value.extract::<String>() {
            format!("{key}={name}")
        } else if let Ok(x) = value.extract::<f64>() {
            if value.is_instance_of::<pyo3::types::PyBool>() {
                return Err(PyTypeError::new_err(format!(
                    "{key}: a number or a choice's name, not a bool"
                )));
            }
            format!("{key}={x}")
        } else {
            return Err(PyTypeError::new_err(format!(
                "{key}: a number (the key's SI unit) or a choice's name, got {}",
                value.get_type().name()?
            )));
        };
        config.apply_set(&arg).map_err(|e| config_error(py, &e))?;
        validated(py, config)
    }

    /// The value of `key`: a float in the key's SI unit, or a choice's name.
    fn get(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        let v = self
            .config
            .study
            .get(key)
            .map_err(|e| config_error(py, &e))?;
        Ok(value_object(py, v))
    }

    /// Every key (as `suspension config --list`), in the registry's order.
    #[staticmethod]
    fn keys() -> Vec<&'static str> {
        KEYS.iter().map(|k| k.key).collect()
    }

    /// Each key's SI unit (`""` for a dimensionless number or a choice).
    #[staticmethod]
    fn units() -> Vec<(&'static str, &'static str)> {
        KEYS.iter().map(|k| (k.key, k.unit)).collect()
    }

    /// `{key: value}` of every key.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for k in KEYS {
            d.set_item(k.key, value_object(py, k.value(&self.config.study)))?;
        }
        Ok(d)
    }

    /// The study as a TOML document (every key, as `suspension config` prints it).
    fn to_toml(&self) -> String {
        self.config.to_toml()
    }

    /// The base preset's name.
    #[getter]
    fn preset_name(&self) -> &'static str {
        self.config.preset
    }

    /// The CLI arguments that give the same study bit for bit: `--preset NAME`, then
    /// `--set KEY=VALUE` for every key whose value differs from the preset's.
    fn cli_args(&self) -> Vec<String> {
        let mut args = vec!["--preset".to_string(), self.config.preset.to_string()];
        for set in self.set_args() {
            args.push("--set".to_string());
            args.push(set);
        }
        args
    }

    /// Rebuild from `cli_args`' overrides (for pickling).
    #[staticmethod]
    fn _from_sets(py: Python<'_>, preset: &str, sets: Vec<String>) -> PyResult<Self> {
        let mut config = Configuration::preset(preset).map_err(|e| config_error(py, &e))?;
        for s in &sets {
            config.apply_set(s).map_err(|e| config_error(py, &e))?;
        }
        validated(py, config)
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let sets = self.set_args();
        let ctor = py.get_type::<PyStudy>().getattr("_from_sets")?;
        let inner = PyTuple::new(py, [obj(py, self.config.preset), obj(py, sets)])?;
        PyTuple::new(py, [ctor.unbind(), inner.into_any().unbind()])
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.extract::<PyRef<'_, PyStudy>>().is_ok_and(|o| {
            KEYS.iter()
                .all(|k| k.raw(&o.config.study).to_bits() == k.raw(&self.config.study).to_bits())
        })
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for k in KEYS {
            k.raw(&self.config.study).to_bits().hash(&mut h);
        }
        h.finish()
    }

    fn __repr__(&self) -> String {
        let sets: Vec<String> = self.set_args().iter().map(|s| format!("{s:?}")).collect();
        format!(
            "Study(preset={:?}, set=[{}])",
            self.config.preset,
            sets.join(", ")
        )
    }
}

// ----------------------------------------------------------------------------- the CLI

/// Run one `suspension` command (arguments after the program name) and return its
/// standard output; the GIL is released while it runs.
#[pyfunction]
fn run_cli(py: Python<'_>, args: Vec<String>) -> PyResult<String> {
    use clap::Parser;
    let argv = std::iter::once("suspension".to_string()).chain(args);
    let cli = suspension_cli::Cli::try_parse_from(argv).map_err(|e| {
        raise(
            py,
            "SuspensionError",
            e.to_string().lines().next().unwrap_or("").to_string(),
            &[],
        )
    })?;
    py.detach(|| suspension_cli::run(&cli))
        .map_err(|e| cli_error(py, &e))
}

/// A JSON value as Python objects (dict, list, float, int, str, bool, None).
fn json_to_py(py: Python<'_>, v: &serde_json::Value) -> PyResult<Py<PyAny>> {
    use pyo3::IntoPyObjectExt;
    use serde_json::Value as J;
    Ok(match v {
        J::Null => py.None(),
        J::Bool(b) => b.into_py_any(py)?,
        J::Number(n) => match n.as_i64() {
            Some(i) if !n.is_f64() => i.into_py_any(py)?,
            _ => n.as_f64().unwrap_or(f64::NAN).into_py_any(py)?,
        },
        J::String(s) => s.into_py_any(py)?,
        J::Array(items) => {
            let list = PyList::empty(py);
            for x in items {
                list.append(json_to_py(py, x)?)?;
            }
            list.into_any().unbind()
        }
        J::Object(map) => {
            let d = PyDict::new(py);
            for (k, x) in map {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}

/// A JSON number as a float (the value of a numeric list's entry), `None` for anything
/// else (a bool is not a number here, as in Python's `_arrays`).
fn json_number(v: &serde_json::Value) -> Option<f64> {
    match v {
        serde_json::Value::Number(n) => n.as_f64(),
        _ => None,
    }
}

/// A JSON value as Python objects with the package's arrays, the rules of
/// `suspension._arrays` (which converts the JSON of the other commands): a non-empty list
/// of numbers is a float array; a non-empty list of non-empty number lists of one length a
/// 2-D float array; a `poles` list of {re, im, ...} records a complex array, the records
/// kept (as JSON gave them) under `pole_details`; a list holding a `null` stays a list.
fn json_to_arrays(py: Python<'_>, v: &serde_json::Value) -> PyResult<Py<PyAny>> {
    use serde_json::Value as J;
    match v {
        J::Object(map) => {
            let d = PyDict::new(py);
            for (k, x) in map {
                let poles = match x {
                    J::Array(items) if k == "poles" && !items.is_empty() => items
                        .iter()
                        .map(|p| {
                            let re = p.get("re").and_then(json_number)?;
                            let im = p.get("im").and_then(json_number)?;
                            Some(Complex64::new(re, im))
                        })
                        .collect::<Option<Vec<_>>>(),
                    _ => None,
                };
                match poles {
                    Some(poles) => {
                        d.set_item(k, PyArray1::from_vec(py, poles))?;
                        d.set_item("pole_details", json_to_py(py, x)?)?;
                    }
                    None => d.set_item(k, json_to_arrays(py, x)?)?,
                }
            }
            Ok(d.into_any().unbind())
        }
        J::Array(items) if !items.is_empty() => {
            if let Some(row) = items.iter().map(json_number).collect::<Option<Vec<f64>>>() {
                return Ok(PyArray1::from_vec(py, row).into_any().unbind());
            }
            let rows = items
                .iter()
                .map(|r| match r {
                    J::Array(r) if !r.is_empty() => {
                        r.iter().map(json_number).collect::<Option<Vec<f64>>>()
                    }
                    _ => None,
                })
                .collect::<Option<Vec<Vec<f64>>>>();
            if let Some(rows) = rows.filter(|rows| rows.iter().all(|r| r.len() == rows[0].len())) {
                let matrix = PyArray2::from_vec2(py, &rows)
                    .map_err(|e| PyTypeError::new_err(e.to_string()))?;
                return Ok(matrix.into_any().unbind());
            }
            let list = PyList::empty(py);
            for x in items {
                list.append(json_to_arrays(py, x)?)?;
            }
            Ok(list.into_any().unbind())
        }
        other => json_to_py(py, other),
    }
}

/// The designs of one study (`suspension_cli::documents::Design`: the library's
/// `design`), computed by [`design`]; each key of the `design --json` document is built
/// from them when it is read ([`PyDesign::section`]), the LQOF law only for `lqof`.
#[pyclass(frozen, module = "suspension._core", name = "DesignHandle")]
struct PyDesign {
    study: Py<PyStudy>,
    design: suspension_cli::documents::Design,
}

#[pymethods]
impl PyDesign {
    /// The top-level keys of the `design --json` document, in its order.
    #[staticmethod]
    fn keys() -> Vec<&'static str> {
        suspension_cli::documents::Design::KEYS.to_vec()
    }

    /// The value under `key` of the `design --json` document, built now (GIL released):
    /// with `arrays`, numeric lists as NumPy arrays and poles as complex arrays (the
    /// rules of `suspension._arrays`), else plain Python objects (dict, list, float, int,
    /// str, bool, None). `KeyError` for a key the document does not have.
    #[pyo3(signature = (key, arrays = true))]
    fn section(&self, py: Python<'_>, key: &str, arrays: bool) -> PyResult<Py<PyAny>> {
        let config = self
            .study
            .get()
            .canonical()
            .map_err(|e| config_error(py, &e))?;
        match py.detach(|| self.design.section(config, key)) {
            Some(Ok(v)) if arrays => json_to_arrays(py, &v),
            Some(Ok(v)) => json_to_py(py, &v),
            Some(Err(e)) => Err(cli_error(py, &e)),
            None => Err(pyo3::exceptions::PyKeyError::new_err(key.to_string())),
        }
    }
}

/// Every LQR design of a quarter-car study (`suspension::design`, the work of `design
/// --json` before the LQOF law and the document), GIL released; `None` for a half or
/// full car, whose document only the command builds.
#[pyfunction]
fn design(py: Python<'_>, study: &Bound<'_, PyAny>) -> PyResult<Option<PyDesign>> {
    let bound = study.cast::<PyStudy>()?;
    let s = bound.get();
    let computed = py.detach(|| {
        let start = std::time::Instant::now();
        let computed = suspension_cli::documents::Design::compute(&s.config.study);
        DESIGN_COMPUTE_NS.fetch_add(
            u64::try_from(start.elapsed().as_nanos()).unwrap_or(u64::MAX),
            std::sync::atomic::Ordering::Relaxed,
        );
        computed
    });
    match computed {
        None => Ok(None),
        Some(Ok(design)) => Ok(Some(PyDesign {
            study: bound.clone().unbind(),
            design,
        })),
        Some(Err(e)) => {
            let config = s.canonical().map_err(|c| config_error(py, &c))?.clone();
            Err(cli_error(
                py,
                &suspension_cli::documents::design_error(config, &e),
            ))
        }
    }
}

// ------------------------------------------------------------------------------- numpy

fn matrix_in(a: &PyReadonlyArray2<'_, f64>) -> DMatrix<f64> {
    let v = a.as_array();
    let (r, c) = (a.shape()[0], a.shape()[1]);
    DMatrix::from_fn(r, c, |i, j| v[[i, j]])
}

fn matrix_out<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows: Vec<Vec<f64>> = (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect();
    if m.nrows() == 0 {
        return Ok(PyArray2::zeros(py, [0, m.ncols()], false));
    }
    PyArray2::from_vec2(py, &rows).map_err(|e| PyTypeError::new_err(e.to_string()))
}

fn complex_out<'py>(
    py: Python<'py>,
    v: &[suspension::Complex<f64>],
) -> Bound<'py, PyArray1<Complex64>> {
    let c: Vec<Complex64> = v.iter().map(|z| Complex64::new(z.re, z.im)).collect();
    PyArray1::from_vec(py, c)
}

// -------------------------------------------------------------------------------- care

/// The stabilising solution of Aᵀ X E + Eᵀ X A − (Eᵀ X B + S) R⁻¹ (Bᵀ X E + Sᵀ) + Q = 0
/// and K = R⁻¹ (Bᵀ X E + Sᵀ) (u = −K x), with its diagnostics.
#[pyfunction]
#[pyo3(signature = (a, b, q, r, e = None, s = None, balanced = true))]
#[allow(clippy::too_many_arguments)]
fn care<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    q: PyReadonlyArray2<'py, f64>,
    r: PyReadonlyArray2<'py, f64>,
    e: Option<PyReadonlyArray2<'py, f64>>,
    s: Option<PyReadonlyArray2<'py, f64>>,
    balanced: bool,
) -> PyResult<Bound<'py, PyTuple>> {
    let (a, b, q, r) = (matrix_in(&a), matrix_in(&b), matrix_in(&q), matrix_in(&r));
    let e = e.map(|m| matrix_in(&m));
    let s = s.map(|m| matrix_in(&m));
    let options = CareOptions {
        balance: balanced,
        ..CareOptions::default()
    };
    let solution = py
        .detach(|| solve_care_general(&a, &b, &q, &r, e.as_ref(), s.as_ref(), &options))
        .map_err(|err| care_error(py, &err))?;
    let d = &solution.reduced.diagnostics;
    let info = PyDict::new(py);
    info.set_item("relative_residual", solution.relative_residual)?;
    info.set_item("reduced_relative_residual", d.relative_residual)?;
    info.set_item("backward_error", d.backward_error)?;
    info.set_item("symmetry_error", d.symmetry_error)?;
    info.set_item("closed_loop_poles", complex_out(py, &d.closed_loop_poles))?;
    info.set_item("iterations", d.iterations)?;
    info.set_item("refinement_steps", d.refinement_steps)?;
    info.set_item("descriptor_condition", solution.descriptor_condition)?;
    PyTuple::new(
        py,
        [
            matrix_out(py, &solution.x)?.into_any().unbind(),
            matrix_out(py, &solution.gain)?.into_any().unbind(),
            info.into_any().unbind(),
        ],
    )
}

// ------------------------------------------------------------------ state space, freq

fn controller(py: Python<'_>, name: &str) -> PyResult<Controller> {
    name.parse::<Controller>().map_err(|_| {
        let names: Vec<&str> = Controller::ALL.iter().map(|c| c.name()).collect();
        raise(
            py,
            "ConfigError",
            format!("unknown controller '{name}': one of {}", names.join(", ")),
            &[],
        )
    })
}

fn study_of(s: &Bound<'_, PyAny>) -> PyResult<suspension::Study> {
    Ok(s.extract::<PyRef<'_, PyStudy>>()?.config.study)
}

/// The closed loop of `law` from road displacement x0 (m) to the outputs of
/// `Output::ALL`: (A, B, C, D, outputs, units). States: the absolute displacements and
/// velocities [x1, x2, x3, x4] (m, m, m/s, m/s) and the controller's own states.
#[pyfunction]
fn state_space<'py>(
    py: Python<'py>,
    study: &Bound<'py, PyAny>,
    law: &str,
) -> PyResult<Bound<'py, PyTuple>> {
    let study = study_of(study)?;
    let controller = controller(py, law)?;
    let closed_loop = py
        .detach(|| {
            let report = lqr_design(&study).map_err(AnalysisError::from)?;
            linear_closed_loop(controller, &study, &report)
        })
        .map_err(|e| analysis_error(py, &e))?;
    // z' = A z + g x0' with z the LQR coordinates; w = z − g x0 gives
    // w' = A w + (A g) x0 and y = c z + d x0 = c w + (c g + d) x0.
    let a = &closed_loop.state_matrix;
    let g = &closed_loop.road_velocity_input;
    let n = closed_loop.order();
    let bmat = DMatrix::from_column_slice(n, 1, (a * g).as_slice());
    let outputs = Output::ALL;
    let mut c = DMatrix::zeros(outputs.len(), n);
    let mut dmat = DMatrix::zeros(outputs.len(), 1);
    for (i, &o) in outputs.iter().enumerate() {
        let (row, d) = closed_loop.output_map(o);
        for j in 0..n {
            c[(i, j)] = row[j];
        }
        dmat[(i, 0)] = (&row * g)[0] + d;
    }
    let names: Vec<&str> = outputs.iter().map(|o| o.key()).collect();
    let units: Vec<&str> = outputs.iter().map(|o| o.unit()).collect();
    PyTuple::new(
        py,
        [
            matrix_out(py, a)?.into_any().unbind(),
            matrix_out(py, &bmat)?.into_any().unbind(),
            matrix_out(py, &c)?.into_any().unbind(),
            matrix_out(py, &dmat)?.into_any().unbind(),
            obj(py, names),
            obj(py, units),
        ],
    )
}

fn integrator(py: Python<'_>, name: &str, step: Option<f64>) -> PyResult<IntegratorRequest> {
    Ok(match name {
        "auto" => IntegratorRequest::Auto,
        "adaptive" => IntegratorRequest::Adaptive,
        "stiff" => IntegratorRequest::Stiff,
        "rk4" => IntegratorRequest::Rk4 { step_s: step },
        other => {
            return Err(raise(
                py,
                "ConfigError",
                format!("unknown integrator '{other}': auto, rk4, adaptive or stiff"),
                &[],
            ))
        }
    })
}

/// The frequency response of `law` at `freqs_hz` (Hz): the ideal actuator's exact
/// complex response of every output of `Output::ALL`, or the hydraulic actuator's
/// steady-state magnitudes beside the ideal ones.
#[pyfunction]
#[pyo3(signature = (study, law, freqs_hz, actuator = "ideal", integrator_name = "auto",
    time_step_s = None, relative_tolerance = 1e-6, allow_unstable_step = false,
    allow_large = false, threads = 0))]
#[allow(clippy::too_many_arguments)]
fn freq<'py>(
    py: Python<'py>,
    study: &Bound<'py, PyAny>,
    law: &str,
    freqs_hz: Vec<f64>,
    actuator: &str,
    integrator_name: &str,
    time_step_s: Option<f64>,
    relative_tolerance: f64,
    allow_unstable_step: bool,
    allow_large: bool,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let study = study_of(study)?;
    let controller = controller(py, law)?;
    let out = PyDict::new(py);
    out.set_item("controller", controller.name())?;
    out.set_item("actuator", actuator)?;
    let ideal = |study: &suspension::Study| {
        let report = lqr_design(study).map_err(AnalysisError::from)?;
        let closed_loop = linear_closed_loop(controller, study, &report)?;
        frequency_response(&closed_loop, &freqs_hz, &Output::ALL)
    };
    match actuator {
        "ideal" => {
            let response = py
                .detach(|| ideal(&study))
                .map_err(|e| analysis_error(py, &e))?;
            out.set_item("freq_hz", PyArray1::from_slice(py, &response.frequency_hz))?;
            let complex = PyDict::new(py);
            let units = PyDict::new(py);
            for (o, v) in response.outputs.iter().zip(&response.values) {
                let db: Vec<f64> = v.iter().map(|h| magnitude_db(*h)).collect();
                let ph: Vec<f64> = v.iter().map(|h| phase_deg(*h)).collect();
                out.set_item(format!("{}_db", o.key()), PyArray1::from_vec(py, db))?;
                out.set_item(format!("{}_phase_deg", o.key()), PyArray1::from_vec(py, ph))?;
                complex.set_item(o.key(), complex_out(py, v))?;
                units.set_item(o.key(), format!("({})/m", o.unit()))?;
            }
            out.set_item("response", complex)?;
            out.set_item("response_units", units)?;
        }
        "hydraulic" => {
            let mut settings = RunSettings {
                integrator: integrator(py, integrator_name, time_step_s)?,
                relative_tolerance,
                allow_unstable_step,
                max_steps_per_run: None,
            };
            // As `freq --actuator hydraulic`: each frequency stopped at its share of the
            // budget's steps, the whole sweep's estimate checked before any run.
            let budget = Budget::new(allow_large);
            let runs = freqs_hz.len().max(1) as u64;
            settings.max_steps_per_run =
                Some(usize::try_from(budget.limit(Quantity::Steps) / runs).unwrap_or(usize::MAX));
            let threads = if threads == 0 {
                suspension::analysis::parallel::default_threads()
            } else {
                threads
            };
            enum Failure {
                Analysis(AnalysisError),
                Budget(BudgetError),
            }
            let result = py.detach(|| {
                let report =
                    lqr_design(&study).map_err(|e| Failure::Analysis(AnalysisError::from(e)))?;
                let law = desired_force(controller, &study, &report).map_err(Failure::Analysis)?;
                let estimate = estimate_frequency_response(
                    &study,
                    law,
                    &freqs_hz,
                    &settings,
                    &PeriodicOptions::DEFAULT,
                )
                .map_err(Failure::Analysis)?;
                budget.check(&estimate).map_err(Failure::Budget)?;
                let points = suspension::analysis::parallel::with_pool(threads, || {
                    hydraulic_frequency_response(
                        &study,
                        law,
                        &freqs_hz,
                        &settings,
                        &PeriodicOptions::DEFAULT,
                        threads,
                        |_, _| {},
                    )
                })
                .map_err(Failure::Analysis)?;
                let ideal = ideal(&study).map_err(Failure::Analysis)?;
                Ok((points, ideal))
            });
            let (points, ideal) = result.map_err(|f| match f {
                Failure::Analysis(e) => analysis_error(py, &e),
                Failure::Budget(e) => budget_error(py, &e),
            })?;
            let col = |f: &dyn Fn(&suspension::analysis::hydraulic_runs::HydraulicPoint) -> f64| {
                PyArray1::from_vec(py, points.iter().map(f).collect())
            };
            out.set_item("freq_hz", col(&|p| p.frequency_hz))?;
            out.set_item("body_db", col(&|p| p.body_db))?;
            out.set_item("axle_db", col(&|p| p.axle_db))?;
            for o in [Output::BodyDisplacement, Output::AxleDisplacement] {
                let v = ideal.of(o).unwrap_or(&[]);
                let db: Vec<f64> = v.iter().map(|h| magnitude_db(*h)).collect();
                out.set_item(format!("ideal_{}_db", o.key()), PyArray1::from_vec(py, db))?;
            }
            out.set_item(
                "spool_saturated_fraction",
                col(&|p| p.spool_saturated_fraction),
            )?;
            out.set_item("peak_spool_m", col(&|p| p.peak_spool_m))?;
            out.set_item(
                "periods",
                PyArray1::from_vec(py, points.iter().map(|p| p.periods as u64).collect()),
            )?;
            let kinds: Vec<String> = points
                .iter()
                .map(|p| {
                    let s = serde_json::to_value(p.plan_kind).unwrap_or_default();
                    s.as_str().unwrap_or("").to_string()
                })
                .collect();
            out.set_item("integrator", PyList::new(py, kinds)?)?;
            out.set_item(
                "function_evaluations",
                PyArray1::from_vec(
                    py,
                    points
                        .iter()
                        .map(|p| p.function_evaluations as u64)
                        .collect(),
                ),
            )?;
        }
        other => {
            return Err(raise(
                py,
                "ConfigError",
                format!("unknown actuator '{other}': ideal or hydraulic"),
                &[],
            ))
        }
    }
    Ok(out)
}

// ------------------------------------------------------------------------------ report

/// `suspension report` of `study` written to the directory `out` (made if missing) on
/// `threads` threads (`None`: every core), GIL released: the page `out/index.html` and,
/// unless `single_file`, its data `out/data/<id>.csv`. Returns what was written: the
/// paths, the counts, the sizes (bytes), the summary's findings and the time (s).
#[pyfunction]
#[pyo3(signature = (study, out, single_file = false, threads = None))]
fn report<'py>(
    py: Python<'py>,
    study: &Bound<'py, PyAny>,
    out: std::path::PathBuf,
    single_file: bool,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = study.cast::<PyStudy>()?.get();
    let threads = match threads {
        None => None,
        Some(n) => match u32::try_from(n) {
            Ok(n) if (1..=4096).contains(&n) => Some(n),
            _ => {
                return Err(raise(
                    py,
                    "ConfigError",
                    format!("threads = {n}: a count from 1 to 4096, or None for every core"),
                    &[],
                ))
            }
        },
    };
    if out.as_os_str().is_empty() || out.as_os_str() == "-" {
        return Err(raise(
            py,
            "ConfigError",
            format!(
                "out = {:?}: the directory to write the report to",
                out.display().to_string()
            ),
            &[],
        ));
    }
    let config = s.canonical().map_err(|e| config_error(py, &e))?.clone();
    // The CLI command that writes the same page (the provenance section shows it).
    let mut command = format!("suspension report --out {}", out.display());
    if single_file {
        command.push_str(" --single-file");
    }
    if let Some(n) = threads {
        command.push_str(&format!(" --threads {n}"));
    }
    for arg in s.cli_args() {
        command.push(' ');
        command.push_str(&arg);
    }
    let written = py
        .detach(|| {
            suspension_cli::report::write(config, &out, threads, single_file, command.clone())
        })
        .map_err(|e| {
            let unwritable =
                e.kind == suspension_cli::ErrorKind::Input && e.message.starts_with("cannot ");
            if unwritable {
                raise(
                    py,
                    "OutputError",
                    e.message.clone(),
                    &[
                        ("path", obj(py, out.display().to_string())),
                        ("hint", obj(py, e.hint.clone())),
                    ],
                )
            } else {
                cli_error(py, &e)
            }
        })?;
    let path = |p: &std::path::Path| p.display().to_string();
    let d = PyDict::new(py);
    d.set_item("page", written.page.as_deref().map(path))?;
    d.set_item(
        "data_files",
        written
            .data_files
            .iter()
            .map(|p| path(p))
            .collect::<Vec<_>>(),
    )?;
    d.set_item("sections", written.sections)?;
    d.set_item("appendices", written.appendices)?;
    d.set_item("figures", written.figures)?;
    d.set_item("page_bytes", written.page_bytes)?;
    d.set_item("data_bytes", written.data_bytes)?;
    let findings = PyList::empty(py);
    for (section, f) in &written.findings {
        let item = PyDict::new(py);
        item.set_item("section", *section)?;
        item.set_item("lead", &f.lead)?;
        item.set_item("text", &f.text)?;
        item.set_item("link", &f.link)?;
        item.set_item("label", &f.label)?;
        findings.append(item)?;
    }
    d.set_item("findings", findings)?;
    d.set_item("elapsed_s", written.elapsed_s)?;
    d.set_item("command", command)?;
    Ok(d)
}

/// The Rust work behind [`design`] alone (`suspension_cli::documents::Design::compute`:
/// `suspension::design`), `repeat` times, with the GIL released: the
/// seconds per call (for measuring the binding's overhead; nothing is returned to
/// Python, no document is built).
#[pyfunction]
fn _time_design(py: Python<'_>, study: &Bound<'_, PyAny>, repeat: usize) -> PyResult<f64> {
    let study = study_of(study)?;
    let seconds = py.detach(|| {
        let start = std::time::Instant::now();
        for _ in 0..repeat.max(1) {
            let computed = suspension_cli::documents::Design::compute(std::hint::black_box(&study));
            std::hint::black_box(computed.is_some_and(|r| r.is_ok()));
        }
        start.elapsed().as_secs_f64() / repeat.max(1) as f64
    });
    Ok(seconds)
}

/// Nanoseconds spent in `Design::compute` by [`design`] calls since the last
/// [`_design_compute_seconds`] (two clock reads a call, ~50 ns: the binding's overhead is
/// then the Python-side time of the same calls minus this sum, free of the noise of
/// comparing two separate loops).
static DESIGN_COMPUTE_NS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// The seconds [`design`] calls spent in the Rust computation since the last call of this
/// function (which resets the sum): for measuring the binding's overhead.
#[pyfunction]
fn _design_compute_seconds() -> f64 {
    DESIGN_COMPUTE_NS.swap(0, std::sync::atomic::Ordering::Relaxed) as f64 * 1e-9
}

/// The SI unit of one key (`None` for an unknown key).
#[pyfunction]
fn key_unit(key: &str) -> Option<&'static str> {
    find_key(key).map(|(_, k)| k.unit)
}

/// The labels of every gain vector of `design` (the library's `lqr::labels`): for each
/// of `lqr.k`, `frequency_shaped.k`, `frequency_shaped.c` and the sub-optimal and
/// five-signal coefficients, one dict per entry: symbol, signal, description, unit.
#[pyfunction]
fn gain_labels<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    use suspension::lqr::labels::{
        GainLabel, FIVE_SIGNAL_COEFFICIENTS, FREQUENCY_SHAPED_COEFFICIENTS, FREQUENCY_SHAPED_GAIN,
        STANDARD_GAIN, SUB_OPTIMAL_COEFFICIENTS,
    };
    let list = |labels: &[GainLabel]| -> PyResult<Bound<'py, PyList>> {
        let items = labels
            .iter()
            .map(|l| {
                let d = PyDict::new(py);
                d.set_item("symbol", l.symbol)?;
                d.set_item("signal", l.signal)?;
                d.set_item("description", l.description)?;
                d.set_item("unit", l.unit)?;
                Ok(d)
            })
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, items)
    };
    let out = PyDict::new(py);
    out.set_item("lqr.k", list(&STANDARD_GAIN)?)?;
    out.set_item("sub_optimal", list(&SUB_OPTIMAL_COEFFICIENTS)?)?;
    out.set_item("five_signal", list(&FIVE_SIGNAL_COEFFICIENTS)?)?;
    out.set_item("frequency_shaped.k", list(&FREQUENCY_SHAPED_GAIN)?)?;
    out.set_item("frequency_shaped.c", list(&FREQUENCY_SHAPED_COEFFICIENTS)?)?;
    Ok(out)
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<PyStudy>()?;
    m.add_function(wrap_pyfunction!(run_cli, m)?)?;
    m.add_function(wrap_pyfunction!(care, m)?)?;
    m.add_function(wrap_pyfunction!(state_space, m)?)?;
    m.add_function(wrap_pyfunction!(freq, m)?)?;
    m.add_function(wrap_pyfunction!(_time_design, m)?)?;
    m.add_function(wrap_pyfunction!(_design_compute_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(key_unit, m)?)?;
    m.add_function(wrap_pyfunction!(gain_labels, m)?)?;
    m.add_class::<PyDesign>()?;
    m.add_function(wrap_pyfunction!(design, m)?)?;
    m.add_function(wrap_pyfunction!(report, m)?)?;
    Ok(())
}
