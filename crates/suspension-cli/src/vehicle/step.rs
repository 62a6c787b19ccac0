//! `suspension step` on a half or full car: the exact response of the whole vehicle's laws
//! to a road step met by the front wheels at t = 0 and by the rear ones L/V later
//! ([`suspension::vehicle::response::car_step_response_into`]), streamed sample by sample
//! to the CSV, the plot's decimators and the step characteristics
//! ([`suspension::vehicle::step`]), so the memory does not
//! grow with the duration.

use std::io::Write;
use std::path::Path;

use suspension::analysis::AnalysisError;
use suspension::budget::{Budget, Estimate};
use suspension::vehicle::design::CarController;
use suspension::vehicle::model::CarModel;
use suspension::vehicle::response::{car_step_response_into, CarInput, CarOutput, CarStep};
use suspension::vehicle::step::{car_step_final_values, CarStepMetrics, CarStepMetricsAccumulator};
use suspension_plot::Axis;

use super::{
    closed_loops, input_line, parse_car_controllers, parse_car_input, parse_car_outputs,
    parse_speed,
};
use crate::cli::StepArgs;
use crate::config::Config;
use crate::error::{analysis_error, budget_error, CliError};
use crate::files::{csv_field, is_stdout, write_csv_row, write_plot, AtomicFile};
use crate::model::car::CarStepJson;
use crate::model::step::car_step_json;
use crate::output::{fmt_shortest, fmt_sig, json_text};
use crate::plots::{panels_svg, CurvePanel, Decimator};
use crate::tables::{table, unit_suffix};

/// The whole vehicle's step: what `step` parsed for a half or full car.
pub struct CarStepPlan {
    model: CarModel,
    controllers: Vec<CarController>,
    input: CarInput,
    speed: Option<f64>,
    outputs: Vec<CarOutput>,
}

/// Parse the whole vehicle's flags of `step` (before any work).
pub fn plan(args: &StepArgs, model: CarModel) -> Result<CarStepPlan, CliError> {
    let controllers = parse_car_controllers(args.controller.as_deref())?;
    let input = parse_car_input(&model, args.input.as_deref())?;
    let speed = parse_speed(args.speed)?;
    let outputs = parse_car_outputs(&model, args.output.as_deref())?;
    Ok(CarStepPlan {
        model,
        controllers,
        input,
        speed,
        outputs,
    })
}

/// One law's step response.
pub struct CarStepResult {
    /// The law.
    pub controller: CarController,
    /// Samples, the one at t = 0 included.
    pub samples: usize,
    /// The last sample's time (s).
    pub duration_s: f64,
    /// The characteristics of every output.
    pub metrics: Vec<CarStepMetrics>,
    /// The plotted points of every output (empty without --plot).
    pub curves: Vec<Vec<(f64, f64)>>,
}

/// Where the CSV rows go: a temporary file renamed when whole, or a buffer for standard
/// output.
enum CsvSink {
    File(AtomicFile),
    Buffer(Vec<u8>),
}

impl CsvSink {
    fn writer(&mut self) -> &mut dyn Write {
        match self {
            CsvSink::File(f) => f.writer(),
            CsvSink::Buffer(b) => b,
        }
    }
}

/// Bytes of one CSV row per output (a shortest round-trip number and a comma).
const CSV_BYTES_PER_VALUE: f64 = 25.0;

fn csv_write_error(destination: &str, e: &std::io::Error) -> CliError {
    CliError::input(format!("cannot write the CSV file '{destination}': {e}"))
        .with_hint("give a path in an existing, writable directory with room for the file; nothing was written")
}

/// Run `suspension step` for the configuration's half or full car, `samples` samples.
pub fn run(
    config: &Config,
    args: &StepArgs,
    plan: CarStepPlan,
    samples: usize,
) -> Result<String, CliError> {
    let n = samples as f64;
    let laws = plan.controllers.len();
    let mut estimate = Estimate::new(format!(
        "the step responses of {laws} law(s) ({samples} samples each)"
    ));
    for _ in 0..laws {
        estimate = estimate.and(&Estimate::streamed_series("", n));
    }
    let to_stdout = args.csv.as_deref().is_some_and(is_stdout);
    if to_stdout {
        estimate.add_bytes(n * laws as f64 * plan.outputs.len() as f64 * CSV_BYTES_PER_VALUE);
    }
    Budget::new(args.allow_large).check(&estimate).map_err(|e| {
        budget_error(
            &e,
            if to_stdout {
                "shorten --duration or lengthen --time-step (a --csv FILE is streamed to disk, --csv - is held in memory)"
            } else {
                "shorten --duration or lengthen --time-step"
            },
        )
    })?;
    let loops = closed_loops(config, &plan.model, &plan.controllers)?;
    let destination = args.csv.as_deref().unwrap_or("-");
    let mut csv = match args.csv.as_deref() {
        None => None,
        Some(d) if is_stdout(d) => Some(CsvSink::Buffer(Vec::new())),
        Some(d) => Some(CsvSink::File(
            AtomicFile::create(Path::new(d)).map_err(|e| csv_write_error(d, &e))?,
        )),
    };
    let several = laws > 1;
    if let Some(sink) = csv.as_mut() {
        let mut header: Vec<String> = Vec::new();
        if several {
            header.push("controller".into());
        }
        header.push("time_s".into());
        for o in &plan.outputs {
            header.push(format!(
                "{}{}",
                o.key(&plan.model),
                unit_suffix(o.kind.unit())
            ));
        }
        writeln!(sink.writer(), "{}", header.join(","))
            .map_err(|e| csv_write_error(destination, &e))?;
    }
    let step = CarStep {
        input: plan.input,
        speed_m_per_s: plan.speed,
        amplitude_m: args.amplitude,
        time_step_s: args.time_step,
        samples,
    };
    let mut results = Vec::with_capacity(laws);
    for (&controller, closed_loop) in plan.controllers.iter().zip(&loops) {
        let error = |e| analysis_error(config, &e);
        let finals = car_step_final_values(closed_loop, &plan.outputs, &step).map_err(error)?;
        let mut online: Vec<CarStepMetricsAccumulator> = plan
            .outputs
            .iter()
            .zip(finals)
            .map(|(&o, f)| CarStepMetricsAccumulator::new(o, f))
            .collect();
        let mut curves: Vec<Decimator> = if args.plot.is_some() {
            plan.outputs
                .iter()
                .map(|_| Decimator::new(samples))
                .collect()
        } else {
            Vec::new()
        };
        let name = csv_field(controller.name());
        let mut io_error: Option<std::io::Error> = None;
        let (mut count, mut last_t) = (0usize, 0.0);
        car_step_response_into(closed_loop, &plan.outputs, &step, |t, y| {
            for (m, v) in online.iter_mut().zip(y) {
                m.push(t, *v);
            }
            for (c, v) in curves.iter_mut().zip(y) {
                c.push(t, *v);
            }
            if let Some(sink) = csv.as_mut() {
                if let Err(e) =
                    write_csv_row(sink.writer(), several.then_some(name.as_str()), &[t], y)
                {
                    io_error = Some(e);
                    return Err(AnalysisError::NonFinite {
                        what: "the CSV output".into(),
                    });
                }
            }
            count += 1;
            last_t = t;
            Ok(())
        })
        .or_else(|e| if io_error.is_some() { Ok(()) } else { Err(e) })
        .map_err(error)?;
        if let Some(e) = io_error {
            return Err(csv_write_error(destination, &e));
        }
        results.push(CarStepResult {
            controller,
            samples: count,
            duration_s: last_t,
            metrics: online
                .into_iter()
                .map(CarStepMetricsAccumulator::finish)
                .collect(),
            curves: curves.into_iter().map(Decimator::finish).collect(),
        });
    }

    let mut notes = Vec::new();
    let mut plot_to_stdout = None;
    if let Some(path) = &args.plot {
        let svg = plot(&plan, &results)?;
        plot_to_stdout = write_plot(path, svg, &mut notes)?;
    }
    match csv {
        Some(CsvSink::Buffer(bytes)) => {
            return String::from_utf8(bytes)
                .map_err(|e| CliError::internal(format!("the CSV is not UTF-8: {e}")));
        }
        Some(CsvSink::File(file)) => {
            file.commit()
                .map_err(|e| csv_write_error(destination, &e))?;
            let rows: usize = results.iter().map(|r| r.samples).sum();
            notes.push(format!("CSV written to {destination} ({rows} rows)."));
        }
        None => {}
    }
    if let Some(svg) = plot_to_stdout {
        return Ok(svg);
    }
    if args.json {
        return Ok(json_text(&car_step_json(CarStepJson::new(
            &plan.model,
            plan.input,
            plan.speed,
            args.amplitude,
            args.time_step,
            &results,
        ))?));
    }
    let mut out = report_text(config, args, &plan, &results);
    for note in notes {
        out.push_str(&note);
        out.push('\n');
    }
    Ok(out)
}

fn value_cell(v: Option<f64>) -> String {
    v.map_or("—".to_string(), |v| fmt_sig(v, 4))
}

fn report_text(
    config: &Config,
    args: &StepArgs,
    plan: &CarStepPlan,
    results: &[CarStepResult],
) -> String {
    let model = &plan.model;
    let mut out = format!(
        "Step responses of the {} car to a road step of {} m ({}), {} s sampled every {} s.\n{}\n",
        model.kind,
        fmt_shortest(args.amplitude),
        config.describe_sources(),
        fmt_shortest(args.duration),
        fmt_shortest(args.time_step),
        input_line(model, plan.input, plan.speed)
    );
    let header = vec![
        vec![
            "output".to_string(),
            "unit".into(),
            "final".into(),
            "peak".into(),
            "peak time".into(),
            "settling (2 %)".into(),
        ],
        vec![
            String::new(),
            String::new(),
            String::new(),
            String::new(),
            "s".into(),
            "s".into(),
        ],
    ];
    for r in results {
        out.push_str(&format!("\n{}:\n", r.controller.name()));
        let rows: Vec<Vec<String>> = r
            .metrics
            .iter()
            .map(|m| {
                vec![
                    m.output.key(model),
                    m.output.kind.unit().to_string(),
                    value_cell(m.final_value),
                    fmt_sig(m.peak_value, 4),
                    fmt_sig(m.peak_time_s, 4),
                    m.settling_time_s.map_or_else(
                        || {
                            if m.final_value.is_some() {
                                "not within the duration".to_string()
                            } else {
                                "— (loop not stable)".to_string()
                            }
                        },
                        |t| fmt_sig(t, 4),
                    ),
                ]
            })
            .collect();
        out.push_str(&table(&header, &rows, &[0, 1], "  "));
    }
    out
}

/// One panel per output against time, one series per law.
fn plot(plan: &CarStepPlan, results: &[CarStepResult]) -> Result<crate::plots::Plot, CliError> {
    let duration = results.iter().map(|r| r.duration_s).fold(0.0_f64, f64::max);
    let x = if duration > 0.0 {
        Axis::linear("time (s)").with_range(0.0, duration)
    } else {
        Axis::linear("time (s)")
    };
    let panels = plan
        .outputs
        .iter()
        .enumerate()
        .map(|(k, o)| CurvePanel {
            title: format!("{} ({})", o.kind.description(), o.key(&plan.model)),
            y_label: format!("{} ({})", o.key(&plan.model), o.kind.unit()),
            series: results
                .iter()
                .map(|r| {
                    (
                        r.controller.name().to_string(),
                        r.curves.get(k).cloned().unwrap_or_default(),
                    )
                })
                .collect(),
        })
        .collect();
    panels_svg(
        &format!("Step response of the {} car", plan.model.kind),
        x,
        panels,
        true,
    )
}
