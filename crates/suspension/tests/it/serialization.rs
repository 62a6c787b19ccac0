//! The `serde` feature: the JSON of the result types, checked against the Rust values
//! (to the bit: `serde_json` is built with `float_roundtrip`, so a number written and
//! read back is the same `f64`) and against the JSON Schema that schemars generates from
//! the same derives. The schemas of the commands' result types are checked in under
//! `tests/it/schemas/`, so any change to the JSON is a visible change in review: rerun
//! with `SUSPENSION_UPDATE_SCHEMAS=1` to rewrite them after a deliberate change.

use std::collections::BTreeSet;

use schemars::generate::SchemaSettings;
use schemars::JsonSchema;
use serde::Serialize;
use serde_json::{json, Value};

use suspension::analysis::compare::{ComparisonRow, MetricsSource};
use suspension::analysis::frequency::{frequency_response, invariant_points, FrequencyResponse};
use suspension::analysis::hydraulic_runs::{HydraulicPoint, HydraulicSeries, IntegratorKind};
use suspension::analysis::stochastic::RideMetrics;
use suspension::analysis::time::{step_metrics, time_response, RoadInput, StepMetrics};
use suspension::analysis::valve_sizing::{SizingCriterion, ValveCheck, ValveSizing};
use suspension::analysis::{linear_closed_loop, Controller, Output};
use suspension::comfort::{ComfortReaction, Weighting};
use suspension::config::{LEAKAGE_FORMS, SUPPLIES, VELOCITY_ESTIMATIONS};
use suspension::hydraulic::{
    force_loop_diagnosis, ForceLoopDiagnosis, LeakageForm, RestStability, SupplyPressure,
    VelocityEstimation,
};
use suspension::identify::Fit;
use suspension::lqr::{design, labels, DesignError, DesignReport};
use suspension::params::Study;
use suspension::riccati::{solve_care, CareMethod, CareOptions, CareSolution, KleinmanStop};
use suspension::DMatrix;

// ------------------------------------------------------------------------- helpers

/// The schema of `T` as serialised (not as deserialised: some types serialise through
/// helpers or `into`).
fn schema_of<T: JsonSchema>() -> Value {
    SchemaSettings::draft2020_12()
        .for_serialize()
        .into_generator()
        .into_root_schema_for::<T>()
        .to_value()
}

/// `value` as JSON text and parsed back, so the checks see what a reader sees.
fn json_of<T: Serialize>(value: &T) -> Value {
    let text = serde_json::to_string(value).expect("serialises");
    serde_json::from_str(&text).expect("parses")
}

fn number(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what}: {v} is not a number"))
}

/// `a` and `b` are the same f64 to the bit.
fn same_bits(what: &str, json: &Value, rust: f64) {
    let j = number(json, what);
    assert_eq!(
        j.to_bits(),
        rust.to_bits(),
        "{what}: JSON {j:e}, Rust {rust:e}"
    );
}

fn same_vector(what: &str, json: &Value, rust: &[f64]) {
    let a = json
        .as_array()
        .unwrap_or_else(|| panic!("{what}: not an array"));
    assert_eq!(a.len(), rust.len(), "{what}: length");
    for (i, (j, r)) in a.iter().zip(rust).enumerate() {
        same_bits(&format!("{what}[{i}]"), j, *r);
    }
}

/// A row-major nested array equals the matrix entry by entry.
fn same_matrix(what: &str, json: &Value, rust: &DMatrix<f64>) {
    let rows = json
        .as_array()
        .unwrap_or_else(|| panic!("{what}: not an array"));
    assert_eq!(rows.len(), rust.nrows(), "{what}: rows");
    for (i, row) in rows.iter().enumerate() {
        let row = row
            .as_array()
            .unwrap_or_else(|| panic!("{what}[{i}]: not a row"));
        assert_eq!(row.len(), rust.ncols(), "{what}[{i}]: columns");
        for (j, v) in row.iter().enumerate() {
            same_bits(&format!("{what}[{i}][{j}]"), v, rust[(i, j)]);
        }
    }
}

fn keys(v: &Value) -> BTreeSet<&str> {
    v.as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect()
}

// ---------------------------------------------------------------- schema validator

/// A small validator for the subset of JSON Schema (2020-12) that schemars emits:
/// `$ref` into `$defs`, `type` (one or a list), `const`, `enum`, `properties`,
/// `required`, `additionalProperties`, `items`, `prefixItems`, `minItems`/`maxItems`,
/// `minimum`, `anyOf`, `oneOf`, `allOf`. Objects are checked strictly: every key of an
/// instance must be declared (by `properties` of the schema or of the branch of
/// `anyOf`/`oneOf`/`allOf` that matched) unless `additionalProperties` allows it.
struct Validator<'a> {
    root: &'a Value,
}

impl<'a> Validator<'a> {
    fn resolve(&self, schema: &'a Value) -> &'a Value {
        match schema.get("$ref").and_then(Value::as_str) {
            Some(r) => {
                let name = r
                    .strip_prefix("#/$defs/")
                    .unwrap_or_else(|| panic!("ref {r}"));
                self.resolve(&self.root["$defs"][name])
            }
            None => schema,
        }
    }

    /// Validate `v` at `path` against `schema`, checking its keys strictly.
    fn strict(&self, v: &Value, schema: &'a Value, path: &str) -> Result<(), String> {
        let schema = self.resolve(schema);
        let declared = self.check(v, schema, path)?;
        if let Some(object) = v.as_object() {
            let additional = schema.get("additionalProperties");
            for (k, value) in object {
                if declared.contains(k.as_str()) {
                    continue;
                }
                match additional {
                    Some(Value::Bool(true)) => {}
                    Some(s @ Value::Object(_)) => self.strict(value, s, &format!("{path}.{k}"))?,
                    _ => return Err(format!("{path}: key `{k}` is not in the schema")),
                }
            }
        }
        Ok(())
    }

    /// Validate `v` against `schema` (not checking undeclared keys); return the keys the
    /// schema declares for it.
    fn check(&self, v: &Value, schema: &'a Value, path: &str) -> Result<BTreeSet<String>, String> {
        let schema = self.resolve(schema);
        let mut declared = BTreeSet::new();
        if let Value::Bool(b) = schema {
            return if *b {
                Ok(declared)
            } else {
                Err(format!("{path}: schema false"))
            };
        }
        if let Some(t) = schema.get("type") {
            let types: Vec<&str> = match t {
                Value::String(s) => vec![s.as_str()],
                Value::Array(a) => a.iter().filter_map(Value::as_str).collect(),
                _ => return Err(format!("{path}: odd type {t}")),
            };
            let ok = types.iter().any(|t| match *t {
                "null" => v.is_null(),
                "boolean" => v.is_boolean(),
                "string" => v.is_string(),
                "number" => v.is_number(),
                "integer" => v.is_i64() || v.is_u64(),
                "array" => v.is_array(),
                "object" => v.is_object(),
                other => panic!("type {other}"),
            });
            if !ok {
                return Err(format!("{path}: {v} is not of type {t}"));
            }
        }
        if let Some(c) = schema.get("const") {
            if c != v {
                return Err(format!("{path}: {v} is not {c}"));
            }
        }
        if let Some(Value::Array(options)) = schema.get("enum") {
            if !options.contains(v) {
                return Err(format!("{path}: {v} is not one of {options:?}"));
            }
        }
        if let (Some(min), Some(x)) = (schema.get("minimum").and_then(Value::as_f64), v.as_f64()) {
            if x < min {
                return Err(format!("{path}: {x} < minimum {min}"));
            }
        }
        if let Some(object) = v.as_object() {
            if let Some(Value::Object(properties)) = schema.get("properties") {
                for (k, s) in properties {
                    declared.insert(k.clone());
                    if let Some(value) = object.get(k) {
                        self.strict(value, s, &format!("{path}.{k}"))?;
                    }
                }
            }
            if let Some(Value::Array(required)) = schema.get("required") {
                for k in required.iter().filter_map(Value::as_str) {
                    if !object.contains_key(k) {
                        return Err(format!("{path}: required key `{k}` is missing"));
                    }
                }
            }
        }
        if let Some(array) = v.as_array() {
            let prefix = match schema.get("prefixItems") {
                Some(Value::Array(p)) => p.as_slice(),
                _ => &[],
            };
            for (i, item) in array.iter().enumerate() {
                let p = format!("{path}[{i}]");
                match (prefix.get(i), schema.get("items")) {
                    (Some(s), _) => self.strict(item, s, &p)?,
                    (None, Some(s)) => self.strict(item, s, &p)?,
                    (None, None) => {}
                }
            }
            let len = array.len() as u64;
            if let Some(min) = schema.get("minItems").and_then(Value::as_u64) {
                if len < min {
                    return Err(format!("{path}: {len} items < minItems {min}"));
                }
            }
            if let Some(max) = schema.get("maxItems").and_then(Value::as_u64) {
                if len > max {
                    return Err(format!("{path}: {len} items > maxItems {max}"));
                }
            }
        }
        if let Some(Value::Array(all)) = schema.get("allOf") {
            for s in all {
                declared.extend(self.check(v, s, path)?);
            }
        }
        for (word, exactly_one) in [("anyOf", false), ("oneOf", true)] {
            if let Some(Value::Array(branches)) = schema.get(word) {
                let mut matched = Vec::new();
                let mut reasons = Vec::new();
                for s in branches {
                    // A branch matches when it validates and declares every key it is
                    // given beyond the parent's (strict per branch).
                    match self.check(v, s, path) {
                        Ok(d) => {
                            let all_declared = v.as_object().is_none_or(|o| {
                                o.keys().all(|k| d.contains(k) || declared.contains(k))
                            });
                            if all_declared {
                                matched.push(d);
                            } else {
                                reasons.push("undeclared keys".to_string());
                            }
                        }
                        Err(e) => reasons.push(e),
                    }
                }
                if matched.is_empty() || (exactly_one && matched.len() > 1) {
                    return Err(format!(
                        "{path}: {} of the {word} branches match ({reasons:?})",
                        matched.len()
                    ));
                }
                for d in matched {
                    declared.extend(d);
                }
            }
        }
        Ok(declared)
    }
}

/// `value` serialised validates against the schema of `T`.
fn validate<T: JsonSchema + Serialize>(value: &T) -> Value {
    let schema = schema_of::<T>();
    let json = json_of(value);
    Validator { root: &schema }
        .strict(&json, &schema, "$")
        .unwrap_or_else(|e| panic!("{}: {e}", std::any::type_name::<T>()));
    json
}

#[test]
fn the_validator_rejects_what_the_schema_does_not_allow() {
    // The validator must be able to fail, or the schema checks below prove nothing.
    let schema = schema_of::<DesignReport>();
    let v = Validator { root: &schema };
    let good = json_of(&design(&Study::THESIS_RIG).unwrap());
    assert_eq!(v.strict(&good, &schema, "$"), Ok(()));
    let mut extra = good.clone();
    extra["lqr"]["unexpected"] = json!(1.0);
    assert!(v
        .strict(&extra, &schema, "$")
        .unwrap_err()
        .contains("unexpected"));
    let mut missing = good.clone();
    missing["lqr"].as_object_mut().unwrap().remove("k");
    assert!(v
        .strict(&missing, &schema, "$")
        .unwrap_err()
        .contains("`k`"));
    let mut wrong_type = good.clone();
    wrong_type["vehicle"]["axle_mass"] = json!("heavy");
    assert!(v.strict(&wrong_type, &schema, "$").is_err());
    let mut nested = good.clone();
    nested["lqr"]["riccati"]["x"][0] = json!([1.0, "a"]);
    assert!(v.strict(&nested, &schema, "$").is_err());
    let mut pole = good;
    pole["five_signal"]["poles"][0]["natural_frequency_hz"] = Value::Null;
    assert!(v.strict(&pole, &schema, "$").is_err());
}

// ------------------------------------------------------------------- design report

#[test]
fn design_report_of_the_thesis_rig() {
    let r = design(&Study::THESIS_RIG).expect("thesis rig");
    let j = validate(&r);
    assert_eq!(
        keys(&j),
        BTreeSet::from([
            "vehicle",
            "lqr",
            "sub_optimal",
            "five_signal",
            "frequency_shaped",
            "thesis"
        ])
    );
    // Vehicle: the field names.
    same_bits(
        "vehicle.axle_mass",
        &j["vehicle"]["axle_mass"],
        r.vehicle.axle_mass,
    );
    same_bits(
        "vehicle.tyre_stiffness",
        &j["vehicle"]["tyre_stiffness"],
        r.vehicle.tyre_stiffness,
    );

    // Standard LQR, under the CLI's keys.
    let s = &r.standard;
    let l = &j["lqr"];
    same_vector("lqr.k", &l["k"], &s.gain);
    same_bits(
        "lqr.weights.q1",
        &l["weights"]["q1"],
        s.weights.road_holding,
    );
    same_bits(
        "lqr.weights.q2",
        &l["weights"]["q2"],
        s.weights.suspension_travel,
    );
    same_bits("lqr.weights.r", &l["weights"]["r"], s.weights.control);
    same_bits(
        "lqr.performance_index",
        &l["performance_index"],
        s.performance_index,
    );
    same_vector("lqr.initial_state", &l["initial_state"], &s.initial_state);
    same_matrix("lqr.state_matrix", &l["state_matrix"], &s.state_matrix);
    same_matrix("lqr.input_matrix", &l["input_matrix"], &s.input_matrix);
    let riccati = &l["riccati"];
    same_matrix("lqr.riccati.x", &riccati["x"], &s.riccati.x);
    same_matrix("lqr.riccati.k", &riccati["k"], &s.riccati.gain);
    same_bits(
        "lqr.riccati.relative_residual",
        &riccati["relative_residual"],
        s.riccati.diagnostics.relative_residual,
    );
    assert_eq!(
        riccati["iterations"],
        json!(s.riccati.diagnostics.iterations)
    );
    assert_eq!(
        l["poles"].as_array().unwrap().len(),
        s.closed_loop_poles.len()
    );
    for (i, (p, q)) in l["poles"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&s.closed_loop_poles)
        .enumerate()
    {
        assert_eq!(
            keys(p),
            BTreeSet::from([
                "re",
                "im",
                "natural_frequency_rad_per_s",
                "natural_frequency_hz",
                "damping_ratio"
            ])
        );
        same_bits(&format!("pole {i} re"), &p["re"], q.re);
        same_bits(&format!("pole {i} im"), &p["im"], q.im);
        same_bits(
            &format!("pole {i} Hz"),
            &p["natural_frequency_hz"],
            q.natural_frequency_hz(),
        );
        same_bits(&format!("pole {i} ζ"), &p["damping_ratio"], q.damping_ratio);
    }
    // The Riccati matrix is written row by row: P[0][1] is row 0, column 1. P is
    // symmetric, so check against an unsymmetric matrix too: A[2][0] = −λ/M1 (the axle
    // row of the state matrix), A[0][2] = 1.
    let a = &l["state_matrix"];
    same_bits("A[0][2]", &a[0][2], 1.0);
    same_bits("A[2][0]", &a[2][0], s.state_matrix[(2, 0)]);
    assert!(number(&a[2][0], "A[2][0]") < 0.0 && number(&a[0][2], "A[0][2]") > 0.0);

    // Sub-optimal: the coefficients flattened under the thesis's symbols.
    let sub = &r.sub_optimal;
    let js = &j["sub_optimal"];
    same_bits("sub.ks", &js["ks"], sub.coefficients.spring_stiffness);
    same_bits("sub.ka", &js["ka"], sub.coefficients.body_acceleration_gain);
    same_bits("sub.kd", &js["kd"], sub.coefficients.relative_velocity_gain);
    same_bits("sub.kv", &js["kv"], sub.coefficients.body_velocity_gain);
    same_bits("sub.loop_factor", &js["loop_factor"], sub.loop_factor);
    same_bits(
        "sub.actuator.body_velocity_gain",
        &js["actuator"]["body_velocity_gain"],
        sub.actuator.body_velocity_gain,
    );
    same_vector(
        "sub.equivalent_gain",
        &js["equivalent_gain"],
        &sub.equivalent_gain,
    );
    same_bits(
        "sub.increase_percent",
        &js["increase_percent"],
        sub.increase_percent,
    );
    // The labels' symbols are the JSON keys, in the same order as the fields.
    for (label, value) in sub.coefficients.labelled() {
        same_bits(label.symbol, &js[label.symbol], value);
    }

    // Five-signal: the optimal law flattened, the thesis's kb beside it.
    let five = &r.five_signal.optimal;
    let jf = &j["five_signal"];
    for (label, value) in five.coefficients.labelled() {
        same_bits(label.symbol, &jf[label.symbol], value);
    }
    same_bits(
        "five.kb",
        &jf["kb"],
        five.coefficients.axle_acceleration_gain,
    );
    same_bits(
        "five.performance_index",
        &jf["performance_index"],
        five.performance_index,
    );
    let with_kb = r
        .five_signal
        .with_thesis_axle_acceleration_gain
        .as_ref()
        .expect("stable on the rig");
    same_bits(
        "five.with_thesis_kb.kb",
        &jf["with_thesis_kb"]["kb"],
        with_kb.coefficients.axle_acceleration_gain,
    );
    same_bits("thesis kb", &jf["with_thesis_kb"]["kb"], -5.325);
    same_bits(
        "five.with_thesis_kb.performance_index",
        &jf["with_thesis_kb"]["performance_index"],
        with_kb.performance_index,
    );

    // Frequency-shaped: settings under the configuration's keys, gain k, coefficients c.
    let fs = &r.frequency_shaped.optimal;
    let jq = &j["frequency_shaped"];
    let st = &jq["settings"];
    assert_eq!(
        keys(st),
        BTreeSet::from(["kp", "ki", "kd", "q1", "q2", "q3", "r"])
    );
    same_bits("settings.kp", &st["kp"], fs.settings.filter.proportional);
    same_bits("settings.ki", &st["ki"], fs.settings.filter.integral);
    same_bits("settings.kd", &st["kd"], fs.settings.filter.derivative);
    same_bits("settings.q3", &st["q3"], fs.settings.filtered_travel);
    same_bits("settings.r", &st["r"], fs.settings.control);
    same_vector("fs.k", &jq["k"], &fs.gain);
    same_vector("fs.c", &jq["c"], &fs.coefficients);
    same_bits("fs.phi", &jq["phi"], fs.phi);
    same_vector(
        "fs.filter_output_vector",
        &jq["filter_output_vector"],
        &fs.filter_output_vector,
    );
    same_matrix("fs.riccati.x", &jq["riccati"]["x"], &fs.riccati.x);
    let printed = r.frequency_shaped.thesis_printed.as_ref().expect("stable");
    same_vector(
        "fs.thesis_printed.c",
        &jq["thesis_printed"]["c"],
        &printed.coefficients,
    );
    same_bits(
        "fs.thesis_printed.increase_percent",
        &jq["thesis_printed"]["increase_percent"],
        printed.increase_percent,
    );

    // Thesis values and errata.
    same_vector(
        "thesis.standard_gain",
        &j["thesis"]["standard_gain"],
        &r.thesis.standard_gain,
    );
    assert_eq!(
        j["thesis"]["errata"].as_array().unwrap().len(),
        r.thesis.errata.len()
    );
    assert_eq!(j["thesis"]["errata"][1]["id"], json!(r.thesis.errata[1].id));
}

#[test]
fn a_law_that_cannot_be_evaluated_is_an_error_object() {
    let mut r = design(&Study::THESIS_RIG).unwrap();
    let e = DesignError::UnstableClosedLoop {
        law: "five-signal law".into(),
        re: 0.5,
        im: 0.0,
    };
    r.five_signal.with_thesis_axle_acceleration_gain = Err(e.clone());
    r.frequency_shaped.thesis_printed = Err(DesignError::SingularPhysicalForm { phi: 0.0 });
    let j = validate(&r);
    assert_eq!(
        j["five_signal"]["with_thesis_kb"],
        json!({ "error": e.to_string() })
    );
    assert_eq!(
        j["frequency_shaped"]["thesis_printed"],
        json!({ "error": DesignError::SingularPhysicalForm { phi: 0.0 }.to_string() })
    );
}

// ------------------------------------------------------------------------- Riccati

#[test]
fn care_solution_matrices_round_trip() {
    // A non-symmetric 3-state, 2-input problem, so that row-major and column-major
    // writing differ in every matrix.
    let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -2.0, -0.3, 0.7, 0.1, 0.0, -1.0]);
    let b = DMatrix::from_row_slice(3, 2, &[0.0, 0.2, 1.0, 0.0, 0.5, 1.0]);
    let q = DMatrix::from_diagonal(&suspension::DVector::from_column_slice(&[1.0, 2.0, 3.0]));
    let r = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.1, 2.0]);
    let options = CareOptions {
        method: CareMethod::Kleinman,
        ..CareOptions::default()
    };
    let s: CareSolution = solve_care(&a, &b, &q, &r, &options).expect("solvable");
    let j = validate(&s);
    same_matrix("x", &j["x"], &s.x);
    same_matrix("k", &j["k"], &s.gain);
    assert_eq!(j["k"].as_array().unwrap().len(), 2, "K is m × n = 2 × 3");
    assert_eq!(j["k"][0].as_array().unwrap().len(), 3);
    let d = &s.diagnostics;
    same_bits("symmetry_error", &j["symmetry_error"], d.symmetry_error);
    assert_eq!(j["refinement_steps"], json!(d.refinement_steps));
    for (p, c) in j["closed_loop_poles"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&d.closed_loop_poles)
    {
        assert_eq!(keys(p), BTreeSet::from(["re", "im"]));
        same_bits("pole re", &p["re"], c.re);
        same_bits("pole im", &p["im"], c.im);
    }
    assert!(!d.kleinman_iterates.is_empty());
    for (ji, it) in j["kleinman_iterates"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&d.kleinman_iterates)
    {
        same_matrix("iterate gain", &ji["gain"], &it.gain);
        same_bits(
            "gain_norm_squared",
            &ji["gain_norm_squared"],
            it.gain_norm_squared,
        );
    }
    // The options: the stop rule as the CLI writes it.
    let o = json_of(&options);
    assert_eq!(o["method"], json!("kleinman"));
    assert_eq!(o["initial_gain"], Value::Null);
    assert_eq!(
        json_of(&KleinmanStop::Relative(1e-12)),
        json!({ "kind": "relative", "tolerance": 1e-12 })
    );
    assert_eq!(
        json_of(&KleinmanStop::Absolute(2.5)),
        json!({ "kind": "absolute", "tolerance": 2.5 })
    );
    let given = CareOptions {
        initial_gain: Some(s.gain.clone()),
        ..CareOptions::default()
    };
    same_matrix("initial_gain", &json_of(&given)["initial_gain"], &s.gain);
}

// -------------------------------------------------------------------- analysis runs

#[test]
fn frequency_and_step_results() {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let closed_loop = linear_closed_loop(Controller::SubOptimal, &study, &report).unwrap();
    let outputs = [Output::BodyDisplacement, Output::SuspensionTravel];
    let response: FrequencyResponse =
        frequency_response(&closed_loop, &[0.5, 1.0, 8.0], &outputs).unwrap();
    let j = validate(&response);
    assert_eq!(j["outputs"], json!(["body", "travel"]));
    same_vector("frequency_hz", &j["frequency_hz"], &response.frequency_hz);
    for (o, (jo, ro)) in j["values"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&response.values)
        .enumerate()
    {
        for (i, (h, c)) in jo.as_array().unwrap().iter().zip(ro).enumerate() {
            same_bits(&format!("H[{o}][{i}].re"), &h["re"], c.re);
            same_bits(&format!("H[{o}][{i}].im"), &h["im"], c.im);
        }
    }
    for p in invariant_points(&closed_loop).unwrap() {
        let jp = validate(&p);
        assert_eq!(jp["output"], json!(p.output.key()));
        same_bits("frequency_hz", &jp["frequency_hz"], p.frequency_hz);
        same_bits(
            "predicted_magnitude",
            &jp["predicted_magnitude"],
            p.predicted_magnitude,
        );
    }
    let t = time_response(
        &closed_loop,
        &RoadInput::Step { amplitude_m: 0.01 },
        0.01,
        1.0,
        None,
        &outputs,
    )
    .unwrap();
    let jt = validate(&t);
    same_vector("time_s", &jt["time_s"], &t.time_s);
    same_vector("values[1]", &jt["values"][1], &t.values[1]);
    for m in step_metrics(&t, 0.01) {
        let jm = validate::<StepMetrics>(&m);
        assert_eq!(jm["output"], json!(m.output.key()));
        same_bits("peak_value", &jm["peak_value"], m.peak_value);
        match m.settling_time_s {
            Some(v) => same_bits("settling_time_s", &jm["settling_time_s"], v),
            None => assert_eq!(jm["settling_time_s"], Value::Null),
        }
    }
}

#[test]
fn force_loop_and_comparison_rows() {
    let study = Study::THESIS_RIG;
    let d: ForceLoopDiagnosis =
        force_loop_diagnosis(&study.actuator, &study.vehicle, 1.748).unwrap();
    let j = validate(&d);
    // The CLI's keys, with the units the field names lack.
    same_bits("kq", &j["flow_gain_kq_m2_per_s"], d.flow_gain_kq);
    same_bits(
        "kce",
        &j["flow_pressure_coefficient_kce_m3_per_s_per_pa"],
        d.flow_pressure_coefficient_kce,
    );
    same_bits(
        "c_eq",
        &j["equivalent_damping_n_s_per_m"],
        d.equivalent_damping_n_s_per_m,
    );
    assert_eq!(keys(&j).len(), 16);

    let metrics = RideMetrics {
        body_acceleration_rms: 1.25,
        weighted_acceleration_rms: 0.5,
        comfort: "fairly uncomfortable".into(),
        suspension_travel_rms: 0.01,
        tyre_deflection_rms: 0.002,
        tyre_load_ratio_rms: 0.1,
        force_rms: 300.0,
        power_mean: -1.0,
        power_abs_mean: 20.0,
        vibration_dose_value: None,
    };
    for source in [
        MetricsSource::Exact,
        MetricsSource::Simulated {
            duration_s: 60.0,
            seed: 7,
        },
    ] {
        let row = ComparisonRow {
            controller: Controller::SemiActiveSkyhook,
            metrics: metrics.clone(),
            source,
        };
        let j = validate(&row);
        assert_eq!(j["controller"], json!("semi-active-skyhook"));
        same_bits("force_rms", &j["force_rms"], 300.0);
        assert_eq!(j["vibration_dose_value"], Value::Null);
        match source {
            MetricsSource::Exact => assert_eq!(j["method"], json!("exact")),
            MetricsSource::Simulated { .. } => {
                assert_eq!(j["method"], json!("simulated"));
                assert_eq!(j["seed"], json!(7));
            }
        }
    }
}

// ---------------------------------------------------------------- enum spellings

/// Every enum the CLI prints serialises as the string the CLI prints for it.
#[test]
fn enums_serialise_as_the_cli_names() {
    for c in Controller::ALL {
        assert_eq!(json_of(&c), json!(c.name()), "{c:?}");
    }
    for o in Output::ALL
        .into_iter()
        .chain([Output::AxleVelocity, Output::BodyVelocity])
    {
        assert_eq!(json_of(&o), json!(o.key()), "{o:?}");
    }
    for k in [
        IntegratorKind::Rk4,
        IntegratorKind::Adaptive,
        IntegratorKind::Stiff,
    ] {
        assert_eq!(json_of(&k), json!(k.name()), "{k:?}");
    }
    for s in [
        SizingCriterion::LockUpDamping,
        SizingCriterion::ForceBandwidth,
        SizingCriterion::FlowCapacity,
        SizingCriterion::ConfiguredValve,
    ] {
        assert_eq!(json_of(&s), json!(s.key()), "{s:?}");
    }
    for w in Weighting::ALL {
        assert_eq!(json_of(&w), json!(w.key()));
    }
    for c in [
        ComfortReaction::NotUncomfortable,
        ComfortReaction::ALittleUncomfortable,
        ComfortReaction::FairlyUncomfortable,
        ComfortReaction::Uncomfortable,
        ComfortReaction::VeryUncomfortable,
        ComfortReaction::ExtremelyUncomfortable,
    ] {
        assert_eq!(json_of(&c), json!(c.key()));
    }
    // The configuration's choice names (index 0 and 1 of each list).
    let names =
        |choices: &[(&str, &str)]| -> Vec<Value> { choices.iter().map(|c| json!(c.0)).collect() };
    assert_eq!(
        vec![
            json_of(&LeakageForm::MassConserving),
            json_of(&LeakageForm::ThesisFigure511)
        ],
        names(LEAKAGE_FORMS)
    );
    assert_eq!(
        vec![
            json_of(&VelocityEstimation::Ideal),
            json_of(&VelocityEstimation::BandPass)
        ],
        names(VELOCITY_ESTIMATIONS)
    );
    assert_eq!(
        vec![
            json_of(&SupplyPressure::Constant),
            json_of(&SupplyPressure::AccumulatorCycle)
        ],
        names(SUPPLIES)
    );
    for class in suspension::road::RoadClass::ALL {
        assert_eq!(json_of(&class), json!(class.letter().to_string()));
    }
}

#[test]
fn study_serialises_under_the_configuration_stems() {
    let j = validate(&Study::THESIS_RIG);
    let s = &Study::THESIS_RIG;
    same_bits("weights.q1", &j["weights"]["q1"], s.weights.road_holding);
    same_bits(
        "frequency_shaped.kp",
        &j["frequency_shaped"]["kp"],
        s.frequency_shaped.filter.proportional,
    );
    same_bits(
        "actuator.spool_gain",
        &j["actuator"]["spool_gain"],
        s.actuator.spool_gain,
    );
    assert_eq!(
        j["hydraulic_options"]["leakage_form"],
        json!("mass-conserving")
    );
}

// ------------------------------------------------------------- checked-in schemas

/// `schema` without its `description` and `title` texts (the doc comments): the
/// checked-in files record the shape of the JSON, so that editing a doc comment does not
/// count as a change of the output.
fn shape(schema: &Value) -> Value {
    match schema {
        Value::Object(map) => Value::Object(
            map.iter()
                .filter(|(k, _)| !matches!(k.as_str(), "description" | "title"))
                .map(|(k, v)| (k.clone(), shape(v)))
                .collect(),
        ),
        Value::Array(items) => Value::Array(items.iter().map(shape).collect()),
        other => other.clone(),
    }
}

/// The schema of every command's library result type equals the checked-in file.
#[test]
fn schemas_are_checked_in() {
    let schemas: Vec<(&str, Value)> = vec![
        ("design_report", schema_of::<DesignReport>()),
        ("care_solution", schema_of::<CareSolution>()),
        (
            "dare_solution",
            schema_of::<suspension::riccati::discrete::DareSolution>(),
        ),
        (
            "sampled_study",
            schema_of::<suspension::lqr::sampled::SampledStudy>(),
        ),
        ("frequency_response", schema_of::<FrequencyResponse>()),
        (
            "invariant_point",
            schema_of::<suspension::analysis::frequency::InvariantPoint>(),
        ),
        (
            "time_response",
            schema_of::<suspension::analysis::time::TimeResponse>(),
        ),
        ("step_metrics", schema_of::<StepMetrics>()),
        ("comparison_row", schema_of::<ComparisonRow>()),
        ("hydraulic_series", schema_of::<HydraulicSeries>()),
        ("hydraulic_point", schema_of::<HydraulicPoint>()),
        ("force_loop_diagnosis", schema_of::<ForceLoopDiagnosis>()),
        ("rest_stability", schema_of::<RestStability>()),
        ("valve_sizing", schema_of::<ValveSizing>()),
        ("valve_check", schema_of::<ValveCheck>()),
        ("fit", schema_of::<Fit>()),
        ("study", schema_of::<Study>()),
    ];
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/it/schemas");
    let update = std::env::var_os("SUSPENSION_UPDATE_SCHEMAS").is_some();
    let mut stale = Vec::new();
    for (name, schema) in &schemas {
        let path = dir.join(format!("{name}.schema.json"));
        let text = format!(
            "{}\n",
            serde_json::to_string_pretty(&shape(schema)).unwrap()
        );
        if update {
            std::fs::write(&path, &text).unwrap();
            continue;
        }
        match std::fs::read_to_string(&path) {
            Ok(old) if old == text => {}
            _ => stale.push(path.display().to_string()),
        }
    }
    assert!(
        stale.is_empty(),
        "the JSON output changed: these schemas differ from the checked-in files {stale:?}; \
         if the change is deliberate, rerun with SUSPENSION_UPDATE_SCHEMAS=1 and commit them"
    );
    // Every checked-in file is one of the schemas (none left behind by a rename).
    let names: BTreeSet<String> = schemas
        .iter()
        .map(|(n, _)| format!("{n}.schema.json"))
        .collect();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let file = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(names.contains(&file), "stale schema file {file}");
    }
}

#[test]
fn gain_labels_are_the_design_fields() {
    // Labels pair with the gains in order and are as long as the vectors.
    let r = design(&Study::THESIS_RIG).unwrap();
    let pairs: Vec<_> = r.standard.labelled_gain().collect();
    assert_eq!(pairs.len(), r.standard.gain.len());
    assert_eq!(pairs[1].0.symbol, "k2");
    assert_eq!(pairs[1].1.to_bits(), r.standard.gain[1].to_bits());
    let fs = &r.frequency_shaped.optimal;
    assert_eq!(fs.labelled_gain().count(), fs.gain.len());
    assert_eq!(fs.labelled_coefficients().count(), fs.coefficients.len());
    // Each label's JSON: the four strings.
    let j = json_of(&labels::FREQUENCY_SHAPED_GAIN[4]);
    assert_eq!(
        j,
        json!({ "symbol": "K5", "signal": "∫(x2 − x1) dt", "description": "integral-of-travel gain", "unit": "N/(m·s)" })
    );
}
