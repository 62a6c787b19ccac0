//! `suspension simulate`: one run of a controller through the hydraulic actuator model
//! (`suspension::analysis::hydraulic_runs::simulate_hydraulic`) or through an ideal
//! actuator (the exact linear loop of `suspension::analysis::time`), as a summary, CSV,
//! JSON or an SVG plot.
//!
//! The input forms (`--input`) and the run functions are shared with `sweep`. Every number
//! comes from the library; this module parses, chooses and formats.

use crate::runs::hydraulic_run;
use crate::runs::ideal_run;
use crate::runs::plan_text;
use crate::runs::summary_rows;
use crate::runs::InputForm;
use crate::runs::RunSpec;
use crate::runs::SimRun;

use suspension::analysis::hydraulic_runs::RunSettings;

use crate::cli::{ActuatorArg, SimulateArgs};
use crate::config::load;
use crate::config::Config;
use crate::controllers::{design_report, parse_controller};
use crate::error::CliError;
use crate::files::check_outputs;
use crate::files::{csv_number, is_stdout, write_file, write_or_stdout};
use crate::flags::{reject_integrator_args, run_settings};
use crate::model::simulate::simulate_json;
use crate::output::{fmt_shortest, fmt_sig, json_text};
use crate::plots;
use crate::stderr::{warn, warn_if_unstable_at_rest};
use crate::tables::table;

/// Run `suspension simulate` and return the text to print.
pub fn run(args: &SimulateArgs) -> Result<String, CliError> {
    check_outputs(args.plot.as_deref(), args.csv.as_deref(), args.json)?;
    let config = load(&args.config)?;
    let hydraulic = args.actuator == ActuatorArg::Hydraulic;
    let controller = parse_controller(&args.controller, "--controller", hydraulic)?;
    let spec = RunSpec::new(
        &args.input,
        args.balanced,
        args.duration,
        args.output_step,
        args.seed,
    )?;
    if !hydraulic && spec.balanced {
        return Err(CliError::input(
            "--balanced pre-loads the hydraulic actuator's position filter: it does not apply to --actuator ideal",
        )
        .with_hint("leave --balanced out, or give --actuator hydraulic"));
    }
    let settings = if hydraulic {
        Some(run_settings(&args.integrator)?)
    } else {
        reject_integrator_args(
            &args.integrator,
            "the ideal actuator's run is exact (no integrator)",
        )?;
        None
    };
    let report = design_report(&config)?;
    let sim = match &settings {
        Some(settings) => hydraulic_run(&config, &report, controller, &spec, settings)?,
        None => ideal_run(&config, &report, controller, &spec)?,
    };
    if let Some(warning) = sim.plan.as_ref().and_then(|p| p.warning.as_deref()) {
        warn(warning);
    }
    if settings.is_some() {
        warn_if_unstable_at_rest(&config, &report, controller, "");
    }

    let mut notes = Vec::new();
    let mut plot_to_stdout = None;
    if let Some(path) = &args.plot {
        let title = format!(
            "{}, {} actuator: {}",
            controller.name(),
            sim.actuator.name(),
            spec.form.short()
        );
        let svg = plots::simulate_svg(&sim, &title, config.study().actuator.spool_limit)?;
        plot_to_stdout = write_or_stdout(path, svg, "plot")?;
        if plot_to_stdout.is_none() {
            notes.push(format!("Plot written to {}.", path.display()));
        }
    }
    if let Some(destination) = &args.csv {
        let text = csv_text(&sim);
        if is_stdout(destination) {
            return Ok(text);
        }
        write_file(std::path::Path::new(destination), &text, "CSV")?;
        notes.push(format!(
            "CSV written to {destination} ({} rows).",
            sim.time_s.len()
        ));
    }
    if let Some(svg) = plot_to_stdout {
        return Ok(svg);
    }
    if args.json {
        return Ok(json_text(&simulate_json(
            &config,
            &sim,
            &spec,
            settings.as_ref(),
        )?));
    }
    let hint = args.csv.is_none() && args.plot.is_none();
    let mut out = report_text(&config, &sim, &spec, settings.as_ref(), hint);
    for note in notes {
        out.push_str(&note);
        out.push('\n');
    }
    Ok(out)
}

// --------------------------------------------------------------------------------- CSV

/// The time series: `time_s`, then every column.
pub fn csv_text(sim: &SimRun) -> String {
    let mut header = vec!["time_s"];
    header.extend(sim.columns.iter().map(|(n, _)| *n));
    let mut out = header.join(",");
    out.push('\n');
    for (k, t) in sim.time_s.iter().enumerate() {
        let mut row = Vec::with_capacity(header.len());
        row.push(fmt_shortest(*t));
        for (_, values) in &sim.columns {
            row.push(csv_number(values.get(k).copied()));
        }
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

// -------------------------------------------------------------------------------- text

fn report_text(
    config: &Config,
    sim: &SimRun,
    spec: &RunSpec,
    settings: Option<&RunSettings>,
    hint: bool,
) -> String {
    let actuator = match sim.actuator {
        ActuatorArg::Hydraulic => "the hydraulic actuator",
        ActuatorArg::Ideal => "an ideal actuator",
    };
    let mut out = format!(
        "Run of the {} controller through {actuator} (configuration: {}).\n",
        sim.controller.name(),
        config.describe_sources()
    );
    let balanced = if spec.balanced {
        ", the position filter pre-loaded (valve error 0 at t = 0)"
    } else {
        ""
    };
    out.push_str(&format!(
        "Input: {}{balanced}.\n",
        spec.form.describe(config)
    ));
    out.push_str(&format!(
        "{} s sampled every {} s ({} samples).\n",
        fmt_sig(sim.time_s.last().copied().unwrap_or(0.0), 6),
        fmt_shortest(spec.output_step_s),
        sim.time_s.len()
    ));
    out.push_str(&plan_text(sim, settings));
    out.push('\n');
    let header = vec![vec!["quantity".to_string(), "unit".into(), "value".into()]];
    let step = matches!(
        spec.form,
        InputForm::ThesisStep | InputForm::RoadStep(_) | InputForm::StartUp(_)
    );
    out.push_str(&table(
        &header,
        &summary_rows(&sim.summary, step),
        &[0, 1],
        "  ",
    ));
    if hint {
        out.push_str("\nThe time series: --csv FILE (or --csv -), --json, --plot FILE.svg.\n");
    }
    out
}
