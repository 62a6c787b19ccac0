//! `suspension freq`: frequency responses of the linear closed loops to the road
//! displacement, with the invariant points, as a table, JSON, CSV or an SVG plot.
//!
//! Every number comes from `suspension::analysis::frequency`; this module only formats.

use serde_json::{json, Map, Value};
use suspension::analysis::frequency::{
    frequency_response, invariant_points, magnitude_db, phase_deg, FrequencyGrid,
    FrequencyResponse, InvariantPoint, Spacing,
};
use suspension::analysis::{linear_closed_loop, Controller, Output};

use crate::analysis_io::{
    analysis_error, csv_field, csv_number, design_report, is_stdout, parse_controllers, table,
    write_file,
};
use crate::cli::FreqArgs;
use crate::config::Config;
use crate::config_cmd::load;
use crate::error::CliError;
use crate::output::{fmt_shortest, fmt_sig, json_text, num};
use crate::plots;

/// The response of one controller.
pub struct ControllerResponse {
    /// The controller.
    pub controller: Controller,
    /// Every output on the grid.
    pub response: FrequencyResponse,
    /// Its invariant points.
    pub invariant_points: Vec<InvariantPoint>,
}

/// Run `suspension freq` and return the text to print.
pub fn run(args: &FreqArgs) -> Result<String, CliError> {
    let config = load(&args.config)?;
    let controllers = parse_controllers(&args.controller, "--controller", true)?;
    let spacing = if args.log {
        Spacing::Logarithmic
    } else {
        Spacing::Linear
    };
    let grid = FrequencyGrid::new(args.from, args.to, args.points, spacing)
        .map_err(|e| analysis_error(&config, &e))?;
    let frequencies = grid.frequencies_hz();
    let report = design_report(&config)?;
    let mut responses = Vec::with_capacity(controllers.len());
    for controller in controllers {
        let closed_loop = linear_closed_loop(controller, &config.study, &report)
            .map_err(|e| analysis_error(&config, &e))?;
        let response = frequency_response(&closed_loop, &frequencies, &Output::ALL)
            .map_err(|e| analysis_error(&config, &e))?;
        let invariant_points =
            invariant_points(&closed_loop).map_err(|e| analysis_error(&config, &e))?;
        responses.push(ControllerResponse {
            controller,
            response,
            invariant_points,
        });
    }

    let mut notes = Vec::new();
    if let Some(path) = &args.plot {
        let svg = plots::frequency_svg(&responses, &grid)?;
        write_file(path, &svg, "plot")?;
        notes.push(format!("Plot written to {}.", path.display()));
    }
    let mut csv_to_stdout = None;
    if let Some(destination) = &args.csv {
        let text = csv_text(&responses);
        if is_stdout(destination) {
            csv_to_stdout = Some(text);
        } else {
            write_file(std::path::Path::new(destination), &text, "CSV")?;
            notes.push(format!(
                "CSV written to {destination} ({} rows).",
                responses.len() * grid.points
            ));
        }
    }
    if let Some(text) = csv_to_stdout {
        return Ok(text);
    }
    if args.json {
        return Ok(json_text(&responses_json(&responses)));
    }
    let mut out = if args.csv.is_some() {
        summary_text(&config, &responses, &grid)
    } else {
        report_text(&config, &responses, &grid)
    };
    for note in notes {
        out.push_str(&note);
        out.push('\n');
    }
    Ok(out)
}

// ----------------------------------------------------------------------------- columns

/// The magnitude column of an output, e.g. `body_db`.
pub fn db_column(output: Output) -> String {
    format!("{}_db", output.key())
}

/// The phase column of an output, e.g. `body_phase_deg`.
pub fn phase_column(output: Output) -> String {
    format!("{}_phase_deg", output.key())
}

/// dB and phase of output `o` at grid point `i`, in the order of [`Output::ALL`].
fn point_values(r: &FrequencyResponse, i: usize) -> Vec<(Output, f64, f64)> {
    r.outputs
        .iter()
        .zip(&r.values)
        .map(|(&o, v)| (o, magnitude_db(v[i]), phase_deg(v[i])))
        .collect()
}

// -------------------------------------------------------------------------------- JSON

fn invariant_json(p: &InvariantPoint) -> Value {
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

// --------------------------------------------------------------------------------- CSV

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

// -------------------------------------------------------------------------------- text

/// A magnitude for the table: two decimals, `—` for a zero response (−∞ dB).
fn db_cell(db: f64) -> String {
    if db.is_finite() {
        format!("{db:.2}")
    } else {
        "—".to_string()
    }
}

fn grid_line(grid: &FrequencyGrid) -> String {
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

/// What the invariance predicts, in words.
fn invariant_rule(output: Output) -> &'static str {
    match output {
        Output::BodyDisplacement => "|X2/X0| = M1/M2 at sqrt(λ/M1)",
        Output::BodyAcceleration => "|X2''/X0| = λ/M2 at sqrt(λ/M1)",
        Output::SuspensionTravel => "|X1 − X2|/|X0| = (M1 + M2)/M2 at sqrt(λ/(M1 + M2))",
        _ => "",
    }
}

fn invariant_text(points: &[InvariantPoint]) -> String {
    let header = vec![
        vec![
            "output".to_string(),
            "frequency".into(),
            "predicted".into(),
            "computed".into(),
            "relative error".into(),
            "rule".into(),
        ],
        vec![
            String::new(),
            "Hz".into(),
            "dB".into(),
            "dB".into(),
            String::new(),
            String::new(),
        ],
    ];
    let rows: Vec<Vec<String>> = points
        .iter()
        .map(|p| {
            vec![
                p.output.key().to_string(),
                fmt_sig(p.frequency_hz, 4),
                format!("{:.2}", p.predicted_db()),
                format!("{:.2}", p.computed_db()),
                format!("{:.1e}", p.relative_error()),
                invariant_rule(p.output).to_string(),
            ]
        })
        .collect();
    let body = table(&header, &rows, &[0, 5], "  ");
    format!(
        "Invariant points (the same for every force acting only between the masses, thesis section 2.3.9):\n{body}"
    )
}

/// The whole grid as a table of magnitudes (dB), then the invariant points.
fn report_text(config: &Config, responses: &[ControllerResponse], grid: &FrequencyGrid) -> String {
    let mut out = String::new();
    for (k, c) in responses.iter().enumerate() {
        if k > 0 {
            out.push('\n');
        }
        out.push_str(&format!(
            "Frequency response of the {} controller to the road displacement X0: 20 log10 |Y/X0| (dB) (configuration: {}).\n",
            c.controller.name(),
            config.describe_sources()
        ));
        out.push_str(&grid_line(grid));
        out.push_str(" Phases (degrees): --json or --csv.\n\n");
        let mut names = vec!["freq".to_string()];
        let mut units = vec!["Hz".to_string()];
        for o in Output::ALL {
            names.push(o.key().to_string());
            units.push(format!("dB re {}", o.per_road_unit()));
        }
        let r = &c.response;
        let rows: Vec<Vec<String>> = r
            .frequency_hz
            .iter()
            .enumerate()
            .map(|(i, &f)| {
                let mut row = vec![fmt_sig(f, 5)];
                row.extend(point_values(r, i).into_iter().map(|(_, db, _)| db_cell(db)));
                row
            })
            .collect();
        out.push_str(&table(&[names, units], &rows, &[], "  "));
        out.push('\n');
        out.push_str(&invariant_text(&c.invariant_points));
    }
    out
}

/// A short report when the responses went to a file: the grid and the invariant points.
fn summary_text(config: &Config, responses: &[ControllerResponse], grid: &FrequencyGrid) -> String {
    let names: Vec<&str> = responses.iter().map(|c| c.controller.name()).collect();
    let mut out = format!(
        "Frequency responses of {} (configuration: {}).\n{}\n",
        names.join(", "),
        config.describe_sources(),
        grid_line(grid)
    );
    for c in responses {
        out.push_str(&format!("\n{}: ", c.controller.name()));
        out.push_str(&invariant_text(&c.invariant_points));
    }
    out
}
