//! `suspension simulate --vehicle half|full`: the rig's hydraulic actuator at every corner
//! of the half or full car, in closed loop with a whole-vehicle law
//! (`suspension::analysis::car_hydraulic`), on a road step, a (1 − cos) bump, a
//! synthesised ISO 8608 road or a two-track road from a CSV file. The CSV is streamed row
//! by row as the run goes; the JSON is the summary (peaks, RMS, spool saturation per
//! corner) and the integrator's plan. Every number comes from the library.

use std::io::Write;

use serde_json::{json, Value};
use suspension::analysis::car_hydraulic::{
    car_hydraulic_model, estimate_car_run, simulate_car_hydraulic_into, CarHydraulicRun,
};
use suspension::analysis::hydraulic_runs::RunSettings;
use suspension::budget::Budget;
use suspension::hydraulic::{CarHydraulicOutputs, CarRoad};
use suspension::road::{synthesize, IsoRoad, RoadClass, SynthesisMethod, SynthesisSettings};
use suspension::vehicle::design::{car_law, CarController};
use suspension::vehicle::model::CarModel;
use suspension::vehicle::response::CarInput;
use suspension::vehicle::VehicleModel;

use crate::cli::{ActuatorArg, SimulateArgs, VehicleArg};
use crate::config::Config;
use crate::error::{analysis_error, budget_error, road_error, CliError};
use crate::files::{is_stdout, write_csv_number, write_plot, AtomicFile};
use crate::flags::run_settings;
use crate::output::{fmt_shortest, fmt_sig, json_text};
use crate::plots::{panels_svg, CurvePanel, Decimator};
use crate::tables::table;
use suspension_plot::Axis;

/// The whole vehicle this run is for: `--vehicle`, else the configuration's
/// `vehicle.model`; `None` for the quarter car (the thesis rig's path, unchanged).
pub fn whole_vehicle(
    config: &Config,
    args: &SimulateArgs,
) -> Result<Option<VehicleModel>, CliError> {
    let kind = match args.vehicle {
        Some(VehicleArg::Quarter) => VehicleModel::Quarter,
        Some(VehicleArg::Half) => VehicleModel::Half,
        Some(VehicleArg::Full) => VehicleModel::Full,
        None => config.study().car.model,
    };
    if kind == VehicleModel::Quarter {
        if args.road_csv.is_some() {
            return Err(CliError::input(
                "--road-csv gives a road per wheel of the half or full car: the quarter car takes --input road:CLASS:SPEED",
            )
            .with_hint("give --vehicle half or --vehicle full, or leave --road-csv out"));
        }
        return Ok(None);
    }
    Ok(Some(kind))
}

/// The road of a whole-vehicle run and its default duration (s).
fn road(
    args: &SimulateArgs,
    model: &CarModel,
    output_step_s: f64,
) -> Result<(CarRoad, f64, String), CliError> {
    let hint =
        "give --input step:M[:SPEED], bump:H:LENGTH:SPEED or road:CLASS:SPEED, or --road-csv FILE";
    let bad =
        |what: &str| CliError::input(format!("--input '{}': {what}", args.input)).with_hint(hint);
    let number = |s: &str, what: &str| -> Result<f64, CliError> {
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(&format!("{what} '{s}' is not a finite number")))
    };
    let lib = |e: suspension::hydraulic::HydraulicError| {
        CliError::input(format!("the road is not accepted: {e}")).with_hint(hint)
    };
    if let Some(path) = &args.road_csv {
        let (step, left, right) = read_road_csv(path)?;
        let duration = step * (left.len().saturating_sub(1)) as f64;
        let road = CarRoad::sampled(model, step, &left, &right, args.speed).map_err(|e| {
            CliError::input(format!(
                "the road of '{}' is not accepted: {e}",
                path.display()
            ))
            .with_hint("give --speed in m/s (> 0) and a file with finite samples")
        })?;
        let what = format!(
            "the two-track road of '{}' ({} samples every {} s) at {} m/s",
            path.display(),
            left.len(),
            fmt_shortest(step),
            fmt_shortest(args.speed)
        );
        return Ok((road, duration.max(output_step_s), what));
    }
    let parts: Vec<&str> = args.input.split(':').collect();
    match parts.as_slice() {
        ["step", "thesis"] => Err(bad(
            "the thesis's step test is the quarter-car rig's (the axle held up and released)",
        )),
        ["step", h] | ["step", h, _] => {
            let height = number(h, "the step height")?;
            let speed = match parts.get(2) {
                Some(v) => Some(number(v, "the speed")?),
                None => None,
            };
            let road = CarRoad::step(model, CarInput::InPhase, height, speed).map_err(lib)?;
            let what = match speed {
                Some(v) => format!(
                    "a road step of {} m under the front wheels at t = 0 and the rear ones L/V = {} s later ({} m/s)",
                    fmt_shortest(height),
                    fmt_sig(model.wheelbase_m / v, 4),
                    fmt_shortest(v)
                ),
                None => format!("a road step of {} m under every wheel at t = 0", fmt_shortest(height)),
            };
            Ok((road, 3.0, what))
        }
        ["bump", h, l, v] => {
            let (height, length, speed) = (
                number(h, "the bump height")?,
                number(l, "the bump length")?,
                number(v, "the speed")?,
            );
            let road =
                CarRoad::bump(model, CarInput::InPhase, height, length, speed).map_err(lib)?;
            let what = format!(
                "a (1 − cos) bump {} m high and {} m long at {} m/s (rear wheels L/V later)",
                fmt_shortest(height),
                fmt_shortest(length),
                fmt_shortest(speed)
            );
            Ok((road, 3.0, what))
        }
        ["road", class, v] => {
            let class: RoadClass = class.parse().map_err(|e| road_error(&e))?;
            let speed = number(v, "the speed")?;
            let duration = args.duration.unwrap_or(10.0);
            let settings = SynthesisSettings {
                speed_m_per_s: speed,
                duration_s: duration,
                time_step_s: output_step_s,
                seed: args.seed,
            };
            let track = synthesize(
                &IsoRoad::from_class(class),
                &SynthesisMethod::sines(),
                &settings,
            )
            .map_err(|e| road_error(&e))?
            .displacement_m;
            let road =
                CarRoad::sampled(model, output_step_s, &track, &track, speed).map_err(lib)?;
            let what = format!(
                "an ISO 8608 class {} road at {} m/s (seed {}; one track on both sides, rear wheels L/V later)",
                class.letter(),
                fmt_shortest(speed),
                args.seed
            );
            Ok((road, duration, what))
        }
        _ => Err(bad("not a form of the half or full car")),
    }
}

/// Read `time_s,left_m,right_m` rows with a uniform time step from 0.
fn read_road_csv(path: &std::path::Path) -> Result<(f64, Vec<f64>, Vec<f64>), CliError> {
    let hint = "give a CSV file with the header time_s,left_m,right_m and rows at a uniform time step from t = 0";
    let text = std::fs::read_to_string(path).map_err(|e| {
        CliError::input(format!(
            "cannot read the road file '{}': {e}",
            path.display()
        ))
        .with_hint(hint)
    })?;
    let bad = |line: usize, what: String| {
        CliError::input(format!(
            "road file '{}', line {line}: {what}",
            path.display()
        ))
        .with_hint(hint)
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    match lines.next() {
        Some((_, h))
            if h.split(',')
                .map(str::trim)
                .eq(["time_s", "left_m", "right_m"]) => {}
        Some((i, h)) => {
            return Err(bad(
                i + 1,
                format!("header '{h}' is not time_s,left_m,right_m"),
            ))
        }
        None => return Err(bad(1, "the file is empty".into())),
    }
    let (mut time, mut left, mut right) = (Vec::new(), Vec::new(), Vec::new());
    for (i, l) in lines {
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        if cells.len() != 3 {
            return Err(bad(i + 1, format!("{} columns, expected 3", cells.len())));
        }
        let mut v = [0.0; 3];
        for (k, c) in cells.iter().enumerate() {
            v[k] = c
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(i + 1, format!("'{c}' is not a finite number")))?;
        }
        time.push(v[0]);
        left.push(v[1]);
        right.push(v[2]);
    }
    if time.len() < 2 {
        return Err(bad(
            2,
            format!("{} sample(s): at least 2 are needed", time.len()),
        ));
    }
    let step = time[1] - time[0];
    if !(step > 0.0) || time[0] != 0.0 {
        return Err(bad(
            2,
            format!(
                "the times must start at 0 and increase (first {} s, step {step} s)",
                time[0]
            ),
        ));
    }
    for (k, t) in time.iter().enumerate() {
        if (t - k as f64 * step).abs() > 1e-9 * step * (k as f64).max(1.0) {
            return Err(bad(
                k + 2,
                format!("time {t} s is off the uniform step {step} s"),
            ));
        }
    }
    Ok((step, left, right))
}

/// Run `suspension simulate` for the half or full car.
pub fn run(config: &Config, args: &SimulateArgs, kind: VehicleModel) -> Result<String, CliError> {
    let vehicle = "--vehicle half and full";
    if args.actuator == ActuatorArg::Ideal {
        return Err(CliError::input(format!(
            "{vehicle} run the hydraulic actuator at every corner; the ideal actuator's whole-vehicle response is `suspension step`"
        ))
        .with_hint("leave --actuator out (hydraulic), or give --vehicle quarter"));
    }
    if args.balanced {
        return Err(CliError::input(
            "--balanced pre-loads the quarter-car rig's position filter: the half and full car start at rest",
        )
        .with_hint("leave --balanced out, or give --vehicle quarter"));
    }
    let controller = CarController::from_name(&args.controller).ok_or_else(|| {
        CliError::input(format!(
            "unknown controller '{}' for the {kind} car",
            args.controller
        ))
        .with_hint(format!(
            "give --controller one of: {}",
            CarController::names()
        ))
    })?;
    let study = config.study();
    let model = CarModel::of_kind(&study.car, kind);
    let law = car_law(study, &model, controller, None)
        .map_err(|e| crate::error::design_error(config, &e))?;
    let settings = run_settings(&args.integrator)?;
    let (road, default_duration, road_text) = road(args, &model, args.output_step)?;
    let duration = args.duration.unwrap_or(default_duration);
    let mut hydraulic =
        car_hydraulic_model(study, &model, &law, road).map_err(|e| analysis_error(config, &e))?;
    let budget = Budget::new(args.allow_large);
    let stdout_csv = args.csv.as_deref().is_some_and(is_stdout);
    let held = if stdout_csv {
        column_names(&model).len()
    } else {
        0
    };
    let estimate = estimate_car_run(&hydraulic, duration, args.output_step, &settings, held)
        .map_err(|e| analysis_error(config, &e))?;
    budget
        .check(&estimate)
        .map_err(|e| budget_error(&e, "shorten --duration or lengthen --output-step"))?;
    let settings = RunSettings {
        max_steps_per_run: settings
            .max_steps_per_run
            .or(Some(usize::try_from(budget.steps).unwrap_or(usize::MAX))),
        ..settings
    };
    let columns = column_names(&model);
    let run_error = |e| analysis_error(config, &e);
    let mut note = None;
    // The plot's series, decimated as the run streams (display only).
    let samples = (duration / args.output_step).ceil() as usize + 1;
    let mut plot = args.plot.as_ref().map(|_| CarPlot::new(&model, samples));
    let run: CarHydraulicRun = match args.csv.as_deref() {
        Some(dest) if is_stdout(dest) => {
            let mut out = columns.join(",");
            out.push('\n');
            simulate_car_hydraulic_into(
                &mut hydraulic,
                duration,
                args.output_step,
                &settings,
                |o| {
                    if let Some(p) = plot.as_mut() {
                        p.push(o);
                    }
                    let mut row = Vec::new();
                    write_row(&mut row, o).ok();
                    out.push_str(&String::from_utf8_lossy(&row));
                    Ok(())
                },
            )
            .map_err(run_error)?;
            // --csv - and --plot - are exclusive (check_outputs): a plot goes to its file.
            if let (Some(p), Some(path)) = (plot, &args.plot) {
                let mut notes = Vec::new();
                write_plot(
                    path,
                    p.svg(&plot_title(kind, controller, &road_text))?,
                    &mut notes,
                )?;
                for n in notes {
                    crate::stderr::write_stderr(&format!("{n}\n"));
                }
            }
            return Ok(out);
        }
        Some(dest) => {
            let failed = |e: std::io::Error| {
                CliError::input(format!("cannot write the CSV file '{dest}': {e}")).with_hint(
                    "give a path in an existing, writable directory with room for the file; nothing was written",
                )
            };
            let mut file = AtomicFile::create(std::path::Path::new(dest)).map_err(failed)?;
            writeln!(file.writer(), "{}", columns.join(",")).map_err(failed)?;
            let mut io_error = None;
            let r = simulate_car_hydraulic_into(
                &mut hydraulic,
                duration,
                args.output_step,
                &settings,
                |o| {
                    if let Some(p) = plot.as_mut() {
                        p.push(o);
                    }
                    if io_error.is_none() {
                        if let Err(e) = write_row(file.writer(), o) {
                            io_error = Some(e);
                        }
                    }
                    Ok(())
                },
            )
            .map_err(run_error)?;
            if let Some(e) = io_error {
                return Err(failed(e));
            }
            file.commit().map_err(failed)?;
            note = Some(format!(
                "CSV written to {dest} ({} rows).",
                r.summary.samples
            ));
            r
        }
        None => simulate_car_hydraulic_into(
            &mut hydraulic,
            duration,
            args.output_step,
            &settings,
            |o| {
                if let Some(p) = plot.as_mut() {
                    p.push(o);
                }
                Ok(())
            },
        )
        .map_err(run_error)?,
    };
    let mut notes: Vec<String> = note.into_iter().collect();
    if let (Some(p), Some(path)) = (plot, &args.plot) {
        let svg = p.svg(&plot_title(kind, controller, &road_text))?;
        if let Some(svg) = write_plot(path, svg, &mut notes)? {
            if let Some(w) = &run.plan.warning {
                crate::stderr::warn(w);
            }
            return Ok(svg);
        }
    }
    if let Some(w) = &run.plan.warning {
        crate::stderr::warn(w);
    }
    if args.json {
        return Ok(json_text(&summary_json(
            config, kind, controller, &road_text, duration, args, &run,
        )?));
    }
    let mut out = report_text(config, kind, controller, &road_text, duration, args, &run);
    if notes.is_empty() {
        out.push_str(
            "\nThe time series: --csv FILE (or --csv -); a plot: --plot FILE.svg; the summary as JSON: --json.\n",
        );
    }
    for n in notes {
        out.push_str(&n);
        out.push('\n');
    }
    Ok(out)
}

/// The plot's title.
fn plot_title(kind: VehicleModel, controller: CarController, road_text: &str) -> String {
    format!("{kind} car, {controller} law, hydraulic actuator at every corner: {road_text}")
}

/// The series of `simulate --plot` on the car, decimated as the run streams: the body's
/// heave, pitch (and roll), the seat acceleration, and per corner the travel, the
/// actuator force and its error against the law's force.
struct CarPlot {
    corners: Vec<&'static str>,
    full: bool,
    /// The largest |y_i| of the corners (m): the lever of roll at the wheels.
    half_track_m: f64,
    /// max |φ| (rad) and max |travel| (m) over the run.
    roll_peak_rad: f64,
    travel_peak_m: f64,
    heave: Decimator,
    pitch: Decimator,
    roll: Decimator,
    seat: Decimator,
    travel: Vec<Decimator>,
    force: Vec<Decimator>,
    error: Vec<Decimator>,
}

impl CarPlot {
    fn new(model: &CarModel, samples: usize) -> Self {
        let per_corner = || {
            (0..model.corners.len())
                .map(|_| Decimator::new(samples))
                .collect()
        };
        Self {
            corners: model.corners.iter().map(|c| c.name).collect(),
            full: model.kind == VehicleModel::Full,
            half_track_m: model
                .corners
                .iter()
                .map(|c| c.y_m.abs())
                .fold(0.0, f64::max),
            roll_peak_rad: 0.0,
            travel_peak_m: 0.0,
            heave: Decimator::new(samples),
            pitch: Decimator::new(samples),
            roll: Decimator::new(samples),
            seat: Decimator::new(samples),
            travel: per_corner(),
            force: per_corner(),
            error: per_corner(),
        }
    }

    fn push(&mut self, o: &CarHydraulicOutputs) {
        let t = o.time_s;
        self.heave.push(t, 1e3 * o.heave_m);
        self.pitch.push(t, 1e3 * o.pitch_rad);
        self.roll.push(t, 1e3 * o.roll_rad);
        if o.roll_rad.is_finite() {
            self.roll_peak_rad = self.roll_peak_rad.max(o.roll_rad.abs());
        }
        self.seat.push(t, o.seat_acceleration_m_per_s2);
        for (i, c) in o.corners[..o.corner_count.min(self.travel.len())]
            .iter()
            .enumerate()
        {
            self.travel[i].push(t, 1e3 * c.travel_m);
            if c.travel_m.is_finite() {
                self.travel_peak_m = self.travel_peak_m.max(c.travel_m.abs());
            }
            self.force[i].push(t, 1e-3 * c.force_n);
            self.error[i].push(t, c.desired_force_n - c.force_n);
        }
    }

    fn svg(self, title: &str) -> Result<crate::plots::Plot, CliError> {
        let one = |title: &str, label: &str, d: Decimator| CurvePanel {
            title: title.to_string(),
            y_label: label.to_string(),
            // An empty legend label: the panel's title says what the curve is.
            series: vec![(String::new(), d.finish())],
        };
        let corners = |title: &str, label: &str, d: Vec<Decimator>| CurvePanel {
            title: title.to_string(),
            y_label: label.to_string(),
            series: self
                .corners
                .iter()
                .zip(d)
                .map(|(c, d)| ((*c).to_string(), d.finish()))
                .collect(),
        };
        let mut panels = vec![
            one("body heave at the CG", "heave (mm)", self.heave),
            one("body pitch (front up)", "pitch (mrad)", self.pitch),
        ];
        // A symmetric input leaves the roll at rounding level (≈1e−16 of the motion): a
        // panel of that noise would read as a response, so it is left out and the title
        // says why.
        let roll_at_rounding = self.roll_peak_rad * self.half_track_m <= 1e-9 * self.travel_peak_m;
        let title = if self.full && roll_at_rounding {
            format!("{title} (roll zero to rounding: not drawn)")
        } else {
            title.to_string()
        };
        if self.full && !roll_at_rounding {
            panels.push(one("body roll (left up)", "roll (mrad)", self.roll));
        }
        panels.push(one(
            "vertical acceleration at the seat",
            "acceleration (m/s²)",
            self.seat,
        ));
        panels.push(corners("suspension travel", "travel (mm)", self.travel));
        panels.push(corners("actuator force F", "force (kN)", self.force));
        panels.push(corners(
            "force error u − F (law's force minus actuator's)",
            "error (N)",
            self.error,
        ));
        panels_svg(&title, Axis::linear("time (s)"), panels, true)
    }
}

fn column_names(model: &CarModel) -> Vec<String> {
    let mut c: Vec<String> = vec!["time_s".into(), "heave_m".into(), "pitch_rad".into()];
    if model.kind == VehicleModel::Full {
        c.push("roll_rad".into());
    }
    c.push("seat_acceleration_m_per_s2".into());
    for corner in &model.corners {
        for stem in [
            "road_{}_m",
            "travel_{}_m",
            "force_{}_n",
            "desired_force_{}_n",
            "spool_{}_m",
            "pressure_y_{}_pa",
            "pressure_z_{}_pa",
        ] {
            c.push(stem.replace("{}", corner.name));
        }
    }
    c
}

fn write_row(w: &mut impl Write, o: &CarHydraulicOutputs) -> std::io::Result<()> {
    let full = o.corner_count == 4;
    let mut values = vec![o.time_s, o.heave_m, o.pitch_rad];
    if full {
        values.push(o.roll_rad);
    }
    values.push(o.seat_acceleration_m_per_s2);
    for c in &o.corners[..o.corner_count] {
        values.extend([
            c.road_m,
            c.travel_m,
            c.force_n,
            c.desired_force_n,
            c.spool_m,
            c.pressure_y_pa,
            c.pressure_z_pa,
        ]);
    }
    for (k, v) in values.iter().enumerate() {
        if k > 0 {
            w.write_all(b",")?;
        }
        write_csv_number(w, Some(*v))?;
    }
    w.write_all(b"\n")
}

fn summary_json(
    config: &Config,
    kind: VehicleModel,
    controller: CarController,
    road_text: &str,
    duration: f64,
    args: &SimulateArgs,
    run: &CarHydraulicRun,
) -> Result<Value, CliError> {
    let to = |v: Value| v;
    Ok(json!({
        "vehicle": kind.name(),
        "controller": controller.name(),
        "actuator": "hydraulic",
        "configuration": config.describe_sources(),
        "input": road_text,
        "duration_s": duration,
        "output_step_s": args.output_step,
        "plan": to(serde_json::to_value(&run.plan).map_err(|e| CliError::internal(e.to_string()))?),
        "summary": to(serde_json::to_value(&run.summary).map_err(|e| CliError::internal(e.to_string()))?),
    }))
}

fn report_text(
    config: &Config,
    kind: VehicleModel,
    controller: CarController,
    road_text: &str,
    duration: f64,
    args: &SimulateArgs,
    run: &CarHydraulicRun,
) -> String {
    let s = &run.summary;
    let mut out = format!(
        "Run of the {} law on the {kind} car with the hydraulic actuator at every corner (configuration: {}).\n",
        controller.name(),
        config.describe_sources()
    );
    out.push_str(&format!("Input: {road_text}.\n"));
    out.push_str(&format!(
        "{} s sampled every {} s ({} samples).\n",
        fmt_sig(duration, 6),
        fmt_shortest(args.output_step),
        s.samples
    ));
    let p = &run.plan;
    out.push_str(&format!(
        "Integrator: {}{} ({}); {} steps, {} rejected.\n\n",
        p.kind.name(),
        p.rk4_step_s
            .map_or(String::new(), |h| format!(" at {} s", fmt_sig(h, 3))),
        p.reason,
        s.statistics.accepted_steps,
        s.statistics.rejected_steps
    ));
    let rows = vec![
        vec![
            "peak heave".to_string(),
            "m".into(),
            fmt_sig(s.peak_heave_m, 4),
        ],
        vec![
            "peak pitch".into(),
            "rad".into(),
            fmt_sig(s.peak_pitch_rad, 4),
        ],
        vec![
            "peak roll".into(),
            "rad".into(),
            fmt_sig(s.peak_roll_rad, 4),
        ],
        vec![
            "peak seat acceleration".into(),
            "m/s²".into(),
            fmt_sig(s.peak_seat_acceleration_m_per_s2, 4),
        ],
        vec![
            "RMS seat acceleration".into(),
            "m/s²".into(),
            fmt_sig(s.rms_seat_acceleration_m_per_s2, 4),
        ],
    ];
    let header = vec![vec!["quantity".to_string(), "unit".into(), "value".into()]];
    out.push_str(&table(&header, &rows, &[0, 1], "  "));
    out.push('\n');
    let header = vec![[
        "corner",
        "peak travel (m)",
        "RMS travel (m)",
        "peak force (N)",
        "peak force error (N)",
        "peak spool (m)",
        "spool clamped",
        "pressures (MPa)",
    ]
    .map(String::from)
    .to_vec()];
    let rows: Vec<Vec<String>> = s
        .corners
        .iter()
        .map(|c| {
            vec![
                c.corner.to_string(),
                fmt_sig(c.peak_travel_m, 4),
                fmt_sig(c.rms_travel_m, 4),
                fmt_sig(c.peak_force_n, 4),
                fmt_sig(c.peak_force_error_n, 4),
                fmt_sig(c.peak_spool_m, 4),
                format!("{}%", fmt_sig(100.0 * c.spool_saturation_fraction, 3)),
                format!(
                    "{}–{}",
                    fmt_sig(c.min_pressure_pa / 1e6, 4),
                    fmt_sig(c.max_pressure_pa / 1e6, 4)
                ),
            ]
        })
        .collect();
    out.push_str(&table(&header, &rows, &[0], "  "));
    out
}
