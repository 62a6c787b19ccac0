//! `suspension freq` on a half or full car: the exact frequency responses of the whole
//! vehicle's laws ([`suspension::vehicle::response::car_frequency_response`], with the
//! wheelbase delay e^{−jωL/V} at a speed) as a table, JSON, CSV or an SVG plot.

use suspension::analysis::frequency::{magnitude_db, phase_deg, FrequencyGrid};
use suspension::vehicle::design::CarController;
use suspension::vehicle::model::CarModel;
use suspension::vehicle::response::{car_frequency_response, CarFrequencyResponse, CarOutput};

use super::{
    closed_loops, input_line, parse_car_controllers, parse_car_input, parse_car_outputs,
    parse_speed, refuse_quarter_flags,
};
use crate::cli::AxisArg;
use crate::cli::{ActuatorArg, FreqArgs};
use crate::config::Config;
use crate::error::{analysis_error, CliError};
use crate::files::{csv_field, csv_number, is_stdout, write_file, write_plot};
use crate::flags::integrator_args_given;
use crate::model::car::CarFreqJson;
use crate::model::freq::car_json;
use crate::output::{fmt_shortest, fmt_sig, json_text};
use crate::plots::{frequency_axis, panels_svg, phase_points, CurvePanel};
use crate::responses::{db_cell, grid_line, grid_of};
use crate::tables::table;

/// One law's response.
pub struct CarResponse {
    /// The law.
    pub controller: CarController,
    /// Its response, every output on the grid.
    pub response: CarFrequencyResponse,
}

/// Bytes held per frequency, law and output: a complex value (16 bytes) and a table, CSV
/// or JSON cell of at most 100 characters (the JSON repeats the key).
const BYTES_PER_VALUE: f64 = 16.0 + 100.0;

/// Run `suspension freq` for the configuration's half or full car.
pub fn run(config: &Config, args: &FreqArgs, model: CarModel) -> Result<String, CliError> {
    refuse_quarter_flags(
        &model,
        &[
            (
                "--actuator hydraulic",
                args.actuator == ActuatorArg::Hydraulic,
                "the whole vehicle's responses are exact, through ideal actuators at the corners",
            ),
            (
                "--threads",
                args.threads.is_some(),
                "it sets the threads of the hydraulic runs",
            ),
            (
                "the integrator flags (--integrator, --step, --force, --tolerance)",
                integrator_args_given(&args.integrator),
                "they set the hydraulic runs' integrator",
            ),
        ],
    )?;
    let controllers = parse_car_controllers(args.controller.as_deref())?;
    let input = parse_car_input(&model, args.input.as_deref())?;
    let speed = parse_speed(args.speed)?;
    let outputs = parse_car_outputs(&model, args.output.as_deref())?;
    let grid = grid_of(config, args.from, args.to, args.points, args.log)?;
    let mut estimate = suspension::budget::Estimate::new(format!(
        "the frequency responses of {} law(s) at {} frequencies",
        controllers.len(),
        grid.points
    ));
    estimate.add_bytes(
        grid.points as f64 * controllers.len() as f64 * outputs.len() as f64 * BYTES_PER_VALUE,
    );
    suspension::budget::Budget::new(args.allow_large)
        .check(&estimate)
        .map_err(|e| {
            crate::error::budget_error(&e, "give fewer --points, controllers or outputs")
        })?;
    let frequencies = grid.frequencies_hz();
    let loops = closed_loops(config, &model, &controllers)?;
    let mut responses = Vec::with_capacity(loops.len());
    for (controller, closed_loop) in controllers.iter().zip(&loops) {
        let response = car_frequency_response(closed_loop, &outputs, input, speed, &frequencies)
            .map_err(|e| analysis_error(config, &e))?;
        responses.push(CarResponse {
            controller: *controller,
            response,
        });
    }

    let mut notes = Vec::new();
    let mut plot_to_stdout = None;
    if let Some(path) = &args.plot {
        let svg = plot(&model, &outputs, &responses, &grid, args.phase, args.axis)?;
        plot_to_stdout = write_plot(path, svg, &mut notes)?;
    }
    let mut csv_to_stdout = None;
    if let Some(destination) = &args.csv {
        let text = csv_text(&model, &outputs, &responses);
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
    if let Some(svg) = plot_to_stdout {
        return Ok(svg);
    }
    if let Some(text) = csv_to_stdout {
        return Ok(text);
    }
    if args.json {
        return Ok(json_text(&car_json(CarFreqJson::new(
            &model, input, speed, &outputs, &responses,
        ))?));
    }
    let mut out = format!(
        "Frequency responses of the {} car to the road ({}): 20 log10 |Y/Z_r| (dB) per metre of road at the front wheels.\n{}\n{}",
        model.kind,
        config.describe_sources(),
        input_line(&model, input, speed),
        grid_line(&grid)
    );
    out.push_str(" Phases (degrees): --json or --csv.\n");
    if args.csv.is_none() {
        out.push_str(&tables_text(&model, &outputs, &responses));
    } else {
        out.push_str(&peaks_text(&model, &outputs, &responses));
    }
    for note in notes {
        out.push_str(&note);
        out.push('\n');
    }
    Ok(out)
}

/// The CSV: `freq_hz`, then `<output>_db` and `<output>_phase_deg`; with several laws a
/// leading `controller` column.
fn csv_text(model: &CarModel, outputs: &[CarOutput], responses: &[CarResponse]) -> String {
    let several = responses.len() > 1;
    let mut header: Vec<String> = Vec::new();
    if several {
        header.push("controller".into());
    }
    header.push("freq_hz".into());
    for o in outputs {
        let key = o.key(model);
        header.push(format!("{key}_db"));
        header.push(format!("{key}_phase_deg"));
    }
    let mut out = header.join(",");
    out.push('\n');
    for r in responses {
        for (i, &f) in r.response.frequencies_hz.iter().enumerate() {
            let mut row: Vec<String> = Vec::with_capacity(header.len());
            if several {
                row.push(csv_field(r.controller.name()));
            }
            row.push(fmt_shortest(f));
            for v in &r.response.values {
                row.push(csv_number(Some(magnitude_db(v[i]))));
                row.push(csv_number(Some(phase_deg(v[i]))));
            }
            out.push_str(&row.join(","));
            out.push('\n');
        }
    }
    out
}

/// The magnitudes of every law on the whole grid.
fn tables_text(model: &CarModel, outputs: &[CarOutput], responses: &[CarResponse]) -> String {
    let mut out = String::new();
    let mut names = vec!["freq".to_string()];
    let mut units = vec!["Hz".to_string()];
    for o in outputs {
        names.push(o.key(model));
        units.push(format!("dB re {}", o.kind.per_road_unit()));
    }
    for r in responses {
        out.push_str(&format!("\n{}:\n", r.controller.name()));
        let rows: Vec<Vec<String>> = r
            .response
            .frequencies_hz
            .iter()
            .enumerate()
            .map(|(i, &f)| {
                let mut row = vec![fmt_sig(f, 5)];
                row.extend(
                    r.response
                        .values
                        .iter()
                        .map(|v| db_cell(magnitude_db(v[i]))),
                );
                row
            })
            .collect();
        out.push_str(&table(&[names.clone(), units.clone()], &rows, &[], "  "));
    }
    out
}

/// The largest magnitude of every output and law on the grid (when the grid went to a
/// file).
fn peaks_text(model: &CarModel, outputs: &[CarOutput], responses: &[CarResponse]) -> String {
    let mut header = vec![vec!["law".to_string()], vec![String::new()]];
    for o in outputs {
        header[0].push(format!("peak {}", o.key(model)));
        header[1].push(format!("dB re {} @ Hz", o.kind.per_road_unit()));
    }
    let rows: Vec<Vec<String>> = responses
        .iter()
        .map(|r| {
            let mut row = vec![r.controller.name().to_string()];
            for v in &r.response.values {
                let peak = v
                    .iter()
                    .zip(&r.response.frequencies_hz)
                    .map(|(h, &f)| (magnitude_db(*h), f))
                    .filter(|(db, _)| db.is_finite())
                    .max_by(|a, b| a.0.total_cmp(&b.0));
                row.push(match peak {
                    Some((db, f)) => format!("{} @ {}", db_cell(db), fmt_sig(f, 4)),
                    None => "—".to_string(),
                });
            }
            row
        })
        .collect();
    format!(
        "\nLargest magnitude on the grid:\n{}",
        table(&header, &rows, &[0], "  ")
    )
}

/// One panel per output (magnitude, dB), one series per law; with `phase`, each output's
/// phase (degrees, unwrapped along the grid) in a panel below its magnitude.
fn plot(
    model: &CarModel,
    outputs: &[CarOutput],
    responses: &[CarResponse],
    grid: &FrequencyGrid,
    phase: bool,
    axis: AxisArg,
) -> Result<crate::plots::Plot, CliError> {
    let x = frequency_axis(grid, axis);
    let mut panels = Vec::with_capacity(outputs.len() * if phase { 2 } else { 1 });
    for (k, o) in outputs.iter().enumerate() {
        let title = format!("{} ({})", o.kind.description(), o.key(model));
        panels.push(CurvePanel {
            title: title.clone(),
            y_label: format!("magnitude (dB re 1 {})", o.kind.per_road_unit()),
            series: responses
                .iter()
                .map(|r| {
                    (
                        r.controller.name().to_string(),
                        r.response
                            .frequencies_hz
                            .iter()
                            .zip(&r.response.values[k])
                            .map(|(&f, &h)| (f, magnitude_db(h)))
                            .collect(),
                    )
                })
                .collect(),
        });
        if phase {
            panels.push(CurvePanel {
                title: format!("{title}: phase"),
                y_label: "phase (°)".to_string(),
                series: responses
                    .iter()
                    .map(|r| {
                        (
                            r.controller.name().to_string(),
                            phase_points(&r.response.frequencies_hz, &r.response.values[k]),
                        )
                    })
                    .collect(),
            });
        }
    }
    panels_svg(
        &format!(
            "Frequency response of the {} car to the road, 20 log10 |Y/Z_r|",
            model.kind
        ),
        x,
        panels,
        false,
    )
}
