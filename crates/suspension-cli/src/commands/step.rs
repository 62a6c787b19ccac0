//! `suspension step`: responses to a road step, the step characteristics of every output,
//! the time series as CSV, and an SVG plot.
//!
//! Linear laws: `suspension::analysis::time` (exact discretisation). Semi-active laws:
//! `suspension::baseline::semi_active::simulate_semi_active` on a road held at the step
//! height from t = 0, from rest at zero. This module formats, and names the simulated
//! signals as the outputs of `Output` (differences of the simulated displacements and
//! velocities).

use schemars::JsonSchema;
use serde::Serialize;
use suspension::analysis::compare::{
    semi_active_law, semi_active_time_response, SEMI_ACTIVE_INTEGRATOR,
};
use suspension::analysis::time::{
    step_metrics, time_response, RoadInput, StepMetrics, TimeResponse, MAX_SAMPLES,
};
use suspension::analysis::{linear_closed_loop, Controller, Output};
use suspension::baseline::semi_active::RoadInterpolation;
use suspension::lqr::DesignReport;

use crate::cli::StepArgs;
use crate::config::load;
use crate::config::Config;
use crate::controllers::{design_report, parse_controllers};
use crate::error::analysis_error;
use crate::error::CliError;
use crate::files::check_outputs;
use crate::files::{csv_field, csv_number, is_stdout, write_file, write_or_stdout};
use crate::flags::require_positive;
use crate::model::step::step_json;
use crate::output::{fmt_shortest, fmt_sig, json_text};
use crate::plots::{self, StepCurve};
use crate::tables::{cell, table, unit_suffix};

/// How a response was computed (in JSON: `exact` or `simulated`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Exact discretisation of the linear loop.
    Exact,
    /// RK4 simulation of the nonlinear law.
    Simulated,
}

/// One controller's step response.
pub struct StepResult {
    /// The controller.
    pub controller: Controller,
    /// How it was computed.
    pub method: Method,
    /// Every output.
    pub response: TimeResponse,
    /// The characteristics of every output.
    pub metrics: Vec<StepMetrics>,
}

/// Run `suspension step` and return the text to print.
pub fn run(args: &StepArgs) -> Result<String, CliError> {
    check_outputs(args.plot.as_deref(), args.csv.as_deref(), args.json)?;
    let config = load(&args.config)?;
    let controllers = parse_controllers(&args.controller, "--controller", false)?;
    if !(args.amplitude.is_finite() && args.amplitude != 0.0) {
        return Err(CliError::input(format!(
            "--amplitude {} m is not accepted: a finite, non-zero step height in m",
            fmt_shortest(args.amplitude)
        ))
        .with_hint("for example --amplitude 0.01 (a 10 mm step up) or --amplitude -0.01"));
    }
    require_positive("--duration", args.duration, "s")?;
    require_positive("--time-step", args.time_step, "s")?;
    let report = design_report(&config)?;
    let mut results = Vec::with_capacity(controllers.len());
    for controller in controllers {
        results.push(step_response(&config, &report, controller, args)?);
    }

    let mut notes = Vec::new();
    let mut plot_to_stdout = None;
    if let Some(path) = &args.plot {
        let curves: Vec<StepCurve<'_>> = results
            .iter()
            .map(|r| StepCurve {
                controller: r.controller,
                response: &r.response,
            })
            .collect();
        let svg = plots::step_svg(&curves, args.amplitude)?;
        plot_to_stdout = write_or_stdout(path, svg, "plot")?;
        if plot_to_stdout.is_none() {
            notes.push(format!("Plot written to {}.", path.display()));
        }
    }
    if let Some(destination) = &args.csv {
        let text = csv_text(&results);
        if is_stdout(destination) {
            return Ok(text);
        }
        write_file(std::path::Path::new(destination), &text, "CSV")?;
        let rows: usize = results.iter().map(|r| r.response.time_s.len()).sum();
        notes.push(format!("CSV written to {destination} ({rows} rows)."));
    }
    if let Some(svg) = plot_to_stdout {
        return Ok(svg);
    }
    if args.json {
        return Ok(json_text(&step_json(
            &results,
            args.amplitude,
            args.time_step,
        )?));
    }
    let mut out = report_text(&config, &results, args);
    for note in notes {
        out.push_str(&note);
        out.push('\n');
    }
    Ok(out)
}

/// The step response of one controller.
fn step_response(
    config: &Config,
    report: &DesignReport,
    controller: Controller,
    args: &StepArgs,
) -> Result<StepResult, CliError> {
    let study = config.study();
    let error = |e| analysis_error(config, &e);
    if controller.is_nonlinear() {
        let response = semi_active_step(config, controller, args)?;
        let metrics = step_metrics(&response, args.amplitude);
        return Ok(StepResult {
            controller,
            method: Method::Simulated,
            response,
            metrics,
        });
    }
    let closed_loop = linear_closed_loop(controller, study, report).map_err(error)?;
    let response = time_response(
        &closed_loop,
        &RoadInput::Step {
            amplitude_m: args.amplitude,
        },
        args.time_step,
        args.duration,
        None,
        &Output::ALL,
    )
    .map_err(error)?;
    let metrics = step_metrics(&response, args.amplitude);
    Ok(StepResult {
        controller,
        method: Method::Exact,
        response,
        metrics,
    })
}

/// The simulated step response of a semi-active law, as the outputs of [`Output::ALL`].
fn semi_active_step(
    config: &Config,
    controller: Controller,
    args: &StepArgs,
) -> Result<TimeResponse, CliError> {
    // As `time_response` samples a step: round(duration / time step) + 1 samples.
    let steps = (args.duration / args.time_step).round();
    if !(steps < MAX_SAMPLES as f64) {
        return Err(CliError::input(format!(
            "--duration {} s at --time-step {} s is {steps} samples, more than the limit of {MAX_SAMPLES}",
            fmt_shortest(args.duration),
            fmt_shortest(args.time_step)
        ))
        .with_hint("shorten --duration or lengthen --time-step"));
    }
    let samples = steps as usize + 1;
    let road = vec![args.amplitude; samples];
    let law = semi_active_law(controller, config.study()).ok_or_else(|| {
        CliError::internal(format!("{} has no semi-active law", controller.name()))
    })?;
    semi_active_time_response(
        config.study(),
        &law,
        &road,
        args.time_step,
        RoadInterpolation::Hold,
        SEMI_ACTIVE_INTEGRATOR,
        Some([0.0; 4]),
    )
    .map_err(|e| analysis_error(config, &e))
}

// ----------------------------------------------------------------------------- columns

/// The CSV column of an output: its key with its unit, e.g. `body_acceleration_m_per_s2`.
pub fn column(output: Output) -> String {
    format!("{}{}", output.key(), unit_suffix(output.unit()))
}

// -------------------------------------------------------------------------------- JSON

// The document: crate::model::step.

// --------------------------------------------------------------------------------- CSV

/// The time series: `time_s`, `road_m`, then every output; with several controllers a
/// leading `controller` column.
fn csv_text(results: &[StepResult]) -> String {
    let several = results.len() > 1;
    let mut header: Vec<String> = Vec::new();
    if several {
        header.push("controller".into());
    }
    header.push("time_s".into());
    header.push("road_m".into());
    header.extend(Output::ALL.iter().map(|&o| column(o)));
    let mut out = header.join(",");
    out.push('\n');
    for r in results {
        let t = &r.response;
        for k in 0..t.time_s.len() {
            let mut row: Vec<String> = Vec::with_capacity(header.len());
            if several {
                row.push(csv_field(r.controller.name()));
            }
            row.push(fmt_shortest(t.time_s[k]));
            row.push(csv_number(t.road_m.get(k).copied()));
            for o in Output::ALL {
                row.push(csv_number(t.of(o).and_then(|v| v.get(k)).copied()));
            }
            out.push_str(&row.join(","));
            out.push('\n');
        }
    }
    out
}

// -------------------------------------------------------------------------------- text

fn report_text(config: &Config, results: &[StepResult], args: &StepArgs) -> String {
    let mut out = String::new();
    for (i, r) in results.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        let how = match r.method {
            Method::Exact => "exact discretisation",
            Method::Simulated => "RK4 simulation, 2 steps per sample",
        };
        out.push_str(&format!(
            "Response of the {} controller to a {} m road step at t = 0 (configuration: {}).\n",
            r.controller.name(),
            fmt_shortest(args.amplitude),
            config.describe_sources()
        ));
        out.push_str(&format!(
            "{} s sampled every {} s ({} samples, {how}).\n\n",
            fmt_shortest(r.response.time_s.last().copied().unwrap_or(0.0)),
            fmt_shortest(args.time_step),
            r.response.time_s.len()
        ));
        let header = vec![
            vec![
                "output".to_string(),
                "unit".into(),
                "final".into(),
                "peak".into(),
                "peak time".into(),
                "overshoot".into(),
                "rise time".into(),
                "settling time".into(),
            ],
            vec![
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                "s".into(),
                "%".into(),
                "s".into(),
                "s".into(),
            ],
        ];
        let rows: Vec<Vec<String>> = r
            .metrics
            .iter()
            .map(|m| {
                vec![
                    m.output.key().to_string(),
                    crate::config::unit_label(m.output.unit()).to_string(),
                    if m.final_value == 0.0 {
                        "0".to_string()
                    } else {
                        fmt_sig(m.final_value, 4)
                    },
                    fmt_sig(m.peak_value, 4),
                    fmt_sig(m.peak_time_s, 4),
                    cell(m.overshoot_percent, 4),
                    cell(m.rise_time_s, 4),
                    cell(m.settling_time_s, 4),
                ]
            })
            .collect();
        out.push_str(&table(&header, &rows, &[0, 1], "  "));
    }
    out.push_str(
        "\nPeak: the value of largest magnitude. Overshoot and 10–90 % rise time: for the outputs that\n\
end at the step height. Settling: the last time outside ±2 % of the final value (of the peak\n\
when the final value is 0); — when the response ends outside the band (lengthen --duration).\n",
    );
    out
}
