//! Linear and hydraulic frequency responses as the commands show them (freq, sweep,
//! report): the responses of several controllers, their columns and JSON.

use crate::config::Config;
use crate::error::analysis_error;
use crate::error::CliError;
use crate::files::csv_field;
use crate::files::csv_number;
use crate::output::fmt_shortest;
use crate::output::num;
use crate::stderr::progress_bar;
use serde_json::json;
use serde_json::Map;
use serde_json::Value;
use suspension::analysis::actuator::desired_force;
use suspension::analysis::frequency::frequency_response;
use suspension::analysis::frequency::invariant_points;
use suspension::analysis::frequency::magnitude_db;
use suspension::analysis::frequency::phase_deg;
use suspension::analysis::frequency::FrequencyGrid;
use suspension::analysis::frequency::FrequencyResponse;
use suspension::analysis::frequency::InvariantPoint;
use suspension::analysis::frequency::Spacing;
use suspension::analysis::hydraulic_runs::hydraulic_frequency_response;
use suspension::analysis::hydraulic_runs::HydraulicPoint;
use suspension::analysis::hydraulic_runs::RunSettings;
use suspension::analysis::linear_closed_loop;
use suspension::analysis::periodic::PeriodicOptions;
use suspension::analysis::Controller;
use suspension::analysis::Output;
use suspension::lqr::DesignReport;

/// The response of one controller.
pub struct ControllerResponse {
    /// The controller.
    pub controller: Controller,
    /// Every output on the grid.
    pub response: FrequencyResponse,
    /// Its invariant points.
    pub invariant_points: Vec<InvariantPoint>,
}

/// The frequency grid of `--from`, `--to`, `--points`, `--log`.
pub fn grid_of(
    config: &Config,
    from: f64,
    to: f64,
    points: usize,
    log: bool,
) -> Result<FrequencyGrid, CliError> {
    let spacing = if log {
        Spacing::Logarithmic
    } else {
        Spacing::Linear
    };
    FrequencyGrid::new(from, to, points, spacing).map_err(|e| analysis_error(config, &e))
}

/// The magnitude column of an output, e.g. `body_db`.
pub fn db_column(output: Output) -> String {
    format!("{}_db", output.key())
}

/// The phase column of an output, e.g. `body_phase_deg`.
pub fn phase_column(output: Output) -> String {
    format!("{}_phase_deg", output.key())
}

/// dB and phase of output `o` at grid point `i`, in the order of [`Output::ALL`].
pub fn point_values(r: &FrequencyResponse, i: usize) -> Vec<(Output, f64, f64)> {
    r.outputs
        .iter()
        .zip(&r.values)
        .map(|(&o, v)| (o, magnitude_db(v[i]), phase_deg(v[i])))
        .collect()
}

pub fn invariant_json(p: &InvariantPoint) -> Value {
    json!({
        "output": p.output.key(),
        "description": p.output.description(),
        "unit": p.output.per_road_unit(),
        "frequency_hz": num(p.frequency_hz),
        "predicted_magnitude": num(p.predicted_magnitude),
        "computed_magnitude": num(p.computed_magnitude),
        "predicted_db": num(p.predicted_db()),
        "computed_db": num(p.computed_db()),
        "relative_error": num(p.relative_error()),
    })
}

/// One controller: `{"controller", "points": [..], "invariant_points": [..]}`.
fn response_json(c: &ControllerResponse) -> Value {
    let r = &c.response;
    let points: Vec<Value> = r
        .frequency_hz
        .iter()
        .enumerate()
        .map(|(i, &f)| {
            let mut point = Map::new();
            point.insert("freq_hz".into(), num(f));
            for (o, db, phase) in point_values(r, i) {
                point.insert(db_column(o), num(db));
                point.insert(phase_column(o), num(phase));
            }
            Value::Object(point)
        })
        .collect();
    json!({
        "controller": c.controller.name(),
        "points": points,
        "invariant_points": c.invariant_points.iter().map(invariant_json).collect::<Vec<_>>(),
    })
}

/// The JSON document: one controller's object, or `{"responses": [..]}` for several.
pub fn responses_json(responses: &[ControllerResponse]) -> Value {
    match responses {
        [one] => response_json(one),
        many => json!({ "responses": many.iter().map(response_json).collect::<Vec<_>>() }),
    }
}

/// The CSV: `freq_hz`, then `<output>_db`, `<output>_phase_deg` for every output; with
/// several controllers a leading `controller` column.
pub fn csv_text(responses: &[ControllerResponse]) -> String {
    let several = responses.len() > 1;
    let mut header: Vec<String> = Vec::new();
    if several {
        header.push("controller".into());
    }
    header.push("freq_hz".into());
    for o in Output::ALL {
        header.push(db_column(o));
        header.push(phase_column(o));
    }
    let mut out = header.join(",");
    out.push('\n');
    for c in responses {
        let r = &c.response;
        for (i, &f) in r.frequency_hz.iter().enumerate() {
            let mut row: Vec<String> = Vec::with_capacity(header.len());
            if several {
                row.push(csv_field(c.controller.name()));
            }
            row.push(fmt_shortest(f));
            for (_, db, phase) in point_values(r, i) {
                row.push(csv_number(Some(db)));
                row.push(csv_number(Some(phase)));
            }
            out.push_str(&row.join(","));
            out.push('\n');
        }
    }
    out
}

/// A magnitude for the table: two decimals, `—` for a zero response (−∞ dB).
pub fn db_cell(db: f64) -> String {
    if db.is_finite() {
        format!("{db:.2}")
    } else {
        "—".to_string()
    }
}

pub fn grid_line(grid: &FrequencyGrid) -> String {
    format!(
        "Grid: {} points from {} to {} Hz, {} spacing.",
        grid.points,
        fmt_shortest(grid.from_hz),
        fmt_shortest(grid.to_hz),
        match grid.spacing {
            Spacing::Linear => "linear",
            Spacing::Logarithmic => "logarithmic",
        }
    )
}

/// One controller through the hydraulic actuator, beside its ideal (linear) response.
pub struct HydraulicResponse {
    /// The controller.
    pub controller: Controller,
    /// The nonlinear response, one point per frequency.
    pub points: Vec<HydraulicPoint>,
    /// The ideal actuator's exact body and axle response on the same grid.
    pub ideal: FrequencyResponse,
    /// The invariant points of the ideal response.
    pub invariant_points: Vec<InvariantPoint>,
}

/// The nonlinear frequency response of `controller` through the hydraulic actuator, on
/// `threads` threads, with a progress bar labelled `label` on a terminal.
pub fn hydraulic_points(
    config: &Config,
    report: &DesignReport,
    controller: Controller,
    frequencies: &[f64],
    settings: &RunSettings,
    threads: usize,
    label: String,
) -> Result<Vec<HydraulicPoint>, CliError> {
    let error = |e| analysis_error(config, &e);
    let law = desired_force(controller, config.study(), report).map_err(error)?;
    hydraulic_frequency_response(
        config.study(),
        law,
        frequencies,
        settings,
        &PeriodicOptions::DEFAULT,
        threads,
        progress_bar(label),
    )
    .map_err(error)
}

/// The ideal actuator's body and axle response of `controller`, with its invariant points.
pub fn ideal_response(
    config: &Config,
    report: &DesignReport,
    controller: Controller,
    frequencies: &[f64],
) -> Result<(FrequencyResponse, Vec<InvariantPoint>), CliError> {
    let error = |e| analysis_error(config, &e);
    let closed_loop = linear_closed_loop(controller, config.study(), report).map_err(error)?;
    let response = frequency_response(
        &closed_loop,
        frequencies,
        &[Output::BodyDisplacement, Output::AxleDisplacement],
    )
    .map_err(error)?;
    let invariants = invariant_points(&closed_loop).map_err(error)?;
    Ok((response, invariants))
}

/// The ideal dB of `output` at grid point `i`.
pub fn ideal_db(response: &FrequencyResponse, output: Output, i: usize) -> f64 {
    response
        .of(output)
        .and_then(|v| v.get(i))
        .map_or(f64::NAN, |h| magnitude_db(*h))
}

/// One point of a nonlinear response as a JSON object (with the ideal dB at the same
/// frequency when `ideal` is given).
pub fn hydraulic_point_json(
    p: &HydraulicPoint,
    ideal: Option<(&FrequencyResponse, usize)>,
) -> Value {
    let mut point = Map::new();
    point.insert("freq_hz".into(), num(p.frequency_hz));
    point.insert("body_db".into(), num(p.body_db));
    point.insert("axle_db".into(), num(p.axle_db));
    point.insert(
        "spool_saturated_fraction".into(),
        num(p.spool_saturated_fraction),
    );
    point.insert("peak_spool_m".into(), num(p.peak_spool_m));
    point.insert("periods".into(), json!(p.periods));
    point.insert("integrator".into(), json!(p.plan_kind.name()));
    if let Some((r, i)) = ideal {
        point.insert(
            "ideal_body_db".into(),
            num(ideal_db(r, Output::BodyDisplacement, i)),
        );
        point.insert(
            "ideal_axle_db".into(),
            num(ideal_db(r, Output::AxleDisplacement, i)),
        );
    }
    Value::Object(point)
}
