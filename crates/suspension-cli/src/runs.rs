//! One simulated run as the commands show it (simulate, sweep, report): the input
//! forms, the run specification, hydraulic and ideal runs, their summary and JSON.

use crate::cli::ActuatorArg;
use crate::config::Config;
use crate::error::analysis_error;
use crate::error::road_error;
use crate::error::CliError;
use crate::flags::require_positive;
use crate::output::fmt_shortest;
use crate::output::fmt_sig;
use schemars::JsonSchema;
use serde::Serialize;
use suspension::analysis::actuator::desired_force;
use suspension::analysis::hydraulic_runs::simulate_hydraulic;
use suspension::analysis::hydraulic_runs::HydraulicSeries;
use suspension::analysis::hydraulic_runs::IntegratorKind;
use suspension::analysis::hydraulic_runs::IntegratorPlan;
use suspension::analysis::hydraulic_runs::RunInput;
use suspension::analysis::hydraulic_runs::RunSettings;
use suspension::analysis::linear_closed_loop;
use suspension::analysis::time::step_metrics;
use suspension::analysis::time::time_response;
use suspension::analysis::time::Interpolation;
use suspension::analysis::time::RoadInput;
use suspension::analysis::Controller;
use suspension::analysis::LinearClosedLoop;
use suspension::analysis::Output;
use suspension::hydraulic::HydraulicModel;
use suspension::lqr::DesignReport;
use suspension::ode::IntegrationStatistics;
use suspension::road::synthesize;
use suspension::road::IsoRoad;
use suspension::road::RoadClass;
use suspension::road::SynthesisMethod;
use suspension::road::SynthesisSettings;

/// The accepted `--input` forms, for messages.
pub const INPUT_FORMS: &str =
    "step:thesis, step:M (a road step of M m), sine:HZ, road:CLASS:SPEED (ISO 8608 class A–H, m/s), startup:V (frequency-shaped start-up, integrator at V volts)";

/// What drives a run (`--input`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InputForm {
    /// The thesis's step test: the axle held 10.6 mm up and released on a flat road.
    ThesisStep,
    /// A road step of this height (m) at t = 0.
    RoadStep(f64),
    /// The road x0 = X0 sin(2π f t) of this frequency (Hz), X0 = road.amplitude.
    Sine(f64),
    /// A seeded ISO 8608 road of this class at this speed (m/s).
    Road(RoadClass, f64),
    /// The frequency-shaped law's start-up: the valve connected at t = 0 to an integrator
    /// whose output has drifted to this voltage (V).
    StartUp(f64),
}

fn input_error(text: &str, why: &str) -> CliError {
    CliError::input(format!("--input {text}: {why}")).with_hint(format!(
        "the forms are {INPUT_FORMS}; e.g. --input step:thesis or --input sine:3.3"
    ))
}

/// Parse `--input`.
pub fn parse_input(text: &str) -> Result<InputForm, CliError> {
    let t = text.trim();
    let parts: Vec<&str> = t.split(':').map(str::trim).collect();
    let number = |s: &str| crate::config::parse_number(s).filter(|v| v.is_finite());
    match parts.as_slice() {
        [kind, value] if kind.eq_ignore_ascii_case("step") => {
            if value.eq_ignore_ascii_case("thesis") {
                return Ok(InputForm::ThesisStep);
            }
            match number(value) {
                Some(h) if h != 0.0 => Ok(InputForm::RoadStep(h)),
                Some(_) => Err(input_error(t, "a road step of 0 m does nothing")),
                None => Err(input_error(
                    t,
                    &format!("'{value}' is neither `thesis` nor a step height in m"),
                )),
            }
        }
        [kind, value] if kind.eq_ignore_ascii_case("sine") => match number(value) {
            Some(f) if f > 0.0 => Ok(InputForm::Sine(f)),
            _ => Err(input_error(
                t,
                &format!("'{value}' is not a frequency in Hz > 0"),
            )),
        },
        [kind, value] if kind.eq_ignore_ascii_case("startup") => match number(value) {
            Some(v) => Ok(InputForm::StartUp(v)),
            None => Err(input_error(
                t,
                &format!("'{value}' is not an integrator output in V"),
            )),
        },
        [kind, class, speed] if kind.eq_ignore_ascii_case("road") => {
            let class: RoadClass = class.parse().map_err(|e| road_error(&e))?;
            match number(speed) {
                Some(v) if v > 0.0 => Ok(InputForm::Road(class, v)),
                _ => Err(input_error(
                    t,
                    &format!("'{speed}' is not a speed in m/s > 0"),
                )),
            }
        }
        _ => Err(input_error(t, "unknown form")),
    }
}

impl InputForm {
    /// The default length of a run (s): 3 s for a step, 5 periods for a sine, 10 s for a
    /// road.
    pub fn default_duration_s(self) -> f64 {
        match self {
            InputForm::ThesisStep | InputForm::RoadStep(_) => 3.0,
            InputForm::StartUp(_) => 5.0,
            InputForm::Sine(f) => 5.0 / f,
            InputForm::Road(..) => 10.0,
        }
    }

    /// The input in a few words, for plot titles.
    pub fn short(self) -> String {
        match self {
            InputForm::ThesisStep => "thesis step test (axle released from 10.6 mm)".to_string(),
            InputForm::StartUp(v) => format!("start-up, integrator at {} V", fmt_shortest(v)),
            InputForm::RoadStep(h) => format!("{} m road step", fmt_shortest(h)),
            InputForm::Sine(f) => format!("{} Hz sine road", fmt_shortest(f)),
            InputForm::Road(class, v) => {
                format!(
                    "ISO class {} road at {} m/s",
                    class.letter(),
                    fmt_shortest(v)
                )
            }
        }
    }

    /// The input in words.
    pub fn describe(self, config: &Config) -> String {
        match self {
            InputForm::ThesisStep => format!(
                "the thesis's step test: the axle held {} m up and released at t = 0 on a flat road",
                fmt_shortest(HydraulicModel::THESIS_STEP_AXLE_OFFSET_M)
            ),
            InputForm::RoadStep(h) => format!("a {} m road step at t = 0, from rest", fmt_shortest(h)),
            InputForm::StartUp(v) => format!(
                "the frequency-shaped law's start-up (thesis section 5.2): the rig at rest, the valve connected at t = 0 to an integrator whose output has drifted to {} V",
                fmt_shortest(v)
            ),
            InputForm::Sine(f) => format!(
                "the road x0 = {} m · sin(2π · {} Hz · t) (road.amplitude)",
                fmt_shortest(config.study().road.amplitude),
                fmt_shortest(f)
            ),
            InputForm::Road(class, v) => format!(
                "a seeded ISO 8608 class {} road at {} m/s (sum of sinusoids)",
                class.letter(),
                fmt_shortest(v)
            ),
        }
    }
}

/// A time run's input, duration and sampling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    /// The input.
    pub form: InputForm,
    /// The thesis step with the position filter pre-loaded.
    pub balanced: bool,
    /// Length (s).
    pub duration_s: f64,
    /// Sample interval (s).
    pub output_step_s: f64,
    /// Seed of a road profile.
    pub seed: u64,
}

impl RunSpec {
    /// Check the arguments of a time run.
    pub fn new(
        input: &str,
        balanced: bool,
        duration: Option<f64>,
        output_step: f64,
        seed: u64,
    ) -> Result<Self, CliError> {
        let form = parse_input(input)?;
        if balanced && form != InputForm::ThesisStep {
            return Err(CliError::input(
                "--balanced applies to the thesis's step test only (--input step:thesis)",
            )
            .with_hint("leave --balanced out, or give --input step:thesis"));
        }
        let duration_s = duration.unwrap_or_else(|| form.default_duration_s());
        require_positive("--duration", duration_s, "s")?;
        require_positive("--output-step", output_step, "s")?;
        if output_step > duration_s {
            return Err(CliError::input(format!(
                "--output-step {} s is longer than the run ({} s)",
                fmt_shortest(output_step),
                fmt_shortest(duration_s)
            ))
            .with_hint("give a shorter --output-step or a longer --duration"));
        }
        Ok(Self {
            form,
            balanced,
            duration_s,
            output_step_s: output_step,
            seed,
        })
    }

    /// The input as its JSON record: the library's [`RunInput`] for a step, a sine or the
    /// start-up (the values the run is given), the class, speed and seed for a road (the
    /// profile itself is the `road_m` series).
    pub fn input_json(&self, config: &Config) -> InputJson {
        match self.form {
            InputForm::Road(class, speed_m_per_s) => InputJson::Road(RoadInputJson::Road {
                class,
                speed_m_per_s,
                seed: self.seed,
            }),
            InputForm::ThesisStep => InputJson::Run(RunInput::ThesisStep {
                axle_offset_m: HydraulicModel::THESIS_STEP_AXLE_OFFSET_M,
                balanced: self.balanced,
            }),
            InputForm::RoadStep(h) => InputJson::Run(RunInput::RoadStep { height_m: h }),
            InputForm::StartUp(v) => InputJson::Run(RunInput::StartUp {
                integrator_output_v: v,
            }),
            InputForm::Sine(f) => InputJson::Run(RunInput::Sine {
                frequency_hz: f,
                amplitude_m: config.study().road.amplitude,
            }),
        }
    }

    /// The library's run input (a road profile is synthesised here, by the library).
    pub fn run_input(&self, config: &Config) -> Result<RunInput, CliError> {
        Ok(match self.form {
            InputForm::ThesisStep => RunInput::ThesisStep {
                axle_offset_m: HydraulicModel::THESIS_STEP_AXLE_OFFSET_M,
                balanced: self.balanced,
            },
            InputForm::RoadStep(h) => RunInput::RoadStep { height_m: h },
            InputForm::StartUp(v) => RunInput::StartUp {
                integrator_output_v: v,
            },
            InputForm::Sine(f) => RunInput::Sine {
                frequency_hz: f,
                amplitude_m: config.study().road.amplitude,
            },
            InputForm::Road(class, speed) => {
                let settings = SynthesisSettings {
                    speed_m_per_s: speed,
                    duration_s: self.duration_s,
                    time_step_s: self.output_step_s,
                    seed: self.seed,
                };
                let series = synthesize(
                    &IsoRoad::from_class(class),
                    &SynthesisMethod::sines(),
                    &settings,
                )
                .map_err(|e| road_error(&e))?;
                RunInput::Road {
                    time_step_s: self.output_step_s,
                    displacement_m: series.displacement_m,
                }
            }
        })
    }
}

/// Peaks and times of a run (what the actuator does not have is `None`).
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// max |x2| (m).
    pub peak_body_m: f64,
    /// max |x1| (m).
    pub peak_axle_m: f64,
    /// max |F| (N).
    pub peak_force_n: f64,
    /// max |Xsp| (m).
    pub peak_spool_m: Option<f64>,
    /// max |Kf·Vdrive|, the spool command before any clamp (m): the drive asked of the
    /// valve.
    pub peak_spool_command_m: Option<f64>,
    /// Time with the spool command clamped (s).
    pub time_at_spool_limit_s: Option<f64>,
    /// The body's 2 % settling time (s); `None` when it ends outside the band.
    pub body_settling_time_s: Option<f64>,
    /// Largest chamber pressure (Pa).
    pub max_pressure_pa: Option<f64>,
    /// Smallest chamber pressure (Pa).
    pub min_pressure_pa: Option<f64>,
    /// Integrator work.
    pub statistics: Option<IntegrationStatistics>,
}

/// One run, ideal or hydraulic.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRun {
    /// The actuator.
    pub actuator: ActuatorArg,
    /// The controller.
    pub controller: Controller,
    /// Sample times (s).
    pub time_s: Vec<f64>,
    /// Named columns (with their unit), one value per sample, in CSV order.
    pub columns: Vec<(&'static str, Vec<f64>)>,
    /// Peaks and times.
    pub summary: Summary,
    /// The integrator of a hydraulic run.
    pub plan: Option<IntegratorPlan>,
}

impl SimRun {
    /// The column `name`, if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_slice())
    }
}

/// The budget estimate of the hydraulic run that [`hydraulic_run`] would make (samples held,
/// integration steps). A road profile is not synthesised to estimate its run: the plan is
/// that of the rest state every road input starts from.
pub fn estimate_hydraulic_run(
    config: &Config,
    report: &DesignReport,
    controller: Controller,
    spec: &RunSpec,
    settings: &RunSettings,
) -> Result<suspension::budget::Estimate, CliError> {
    let error = |e| analysis_error(config, &e);
    let law = desired_force(controller, config.study(), report).map_err(error)?;
    let input = match spec.form {
        InputForm::Road(..) => RunInput::RoadStep { height_m: 0.0 },
        _ => spec.run_input(config)?,
    };
    suspension::analysis::hydraulic_runs::estimate_run(
        config.study(),
        law,
        &input,
        spec.duration_s,
        spec.output_step_s,
        settings,
    )
    .map_err(error)
}

/// Run `controller` through the hydraulic actuator.
pub fn hydraulic_run(
    config: &Config,
    report: &DesignReport,
    controller: Controller,
    spec: &RunSpec,
    settings: &RunSettings,
) -> Result<SimRun, CliError> {
    let error = |e| analysis_error(config, &e);
    let law = desired_force(controller, config.study(), report).map_err(error)?;
    let input = spec.run_input(config)?;
    let series: HydraulicSeries = simulate_hydraulic(
        config.study(),
        law,
        &input,
        spec.duration_s,
        spec.output_step_s,
        settings,
    )
    .map_err(error)?;
    let s = &series.summary;
    let summary = Summary {
        peak_body_m: s.peak_body_m,
        peak_axle_m: s.peak_axle_m,
        peak_force_n: s.peak_force_n,
        peak_spool_m: Some(s.peak_spool_m),
        peak_spool_command_m: Some(s.peak_spool_command_m),
        time_at_spool_limit_s: Some(s.time_at_spool_limit_s),
        body_settling_time_s: s.body_settling_time_s,
        max_pressure_pa: Some(s.max_pressure_pa),
        min_pressure_pa: Some(s.min_pressure_pa),
        statistics: Some(s.statistics),
    };
    Ok(SimRun {
        actuator: ActuatorArg::Hydraulic,
        controller,
        time_s: series.time_s,
        columns: series.columns,
        summary,
        plan: Some(series.plan),
    })
}

/// The outputs of an ideal run, with their CSV columns, in CSV order around the
/// velocities.
const IDEAL_OUTPUTS: [(Output, &str); 6] = [
    (Output::AxleDisplacement, "axle_m"),
    (Output::BodyDisplacement, "body_m"),
    (Output::ActuatorForce, "force_n"),
    (Output::BodyAcceleration, "body_acceleration_m_per_s2"),
    (Output::SuspensionTravel, "travel_m"),
    (Output::TyreDeflection, "tyre_m"),
];

/// Run `controller` through an ideal actuator: the linear loop, exactly.
pub fn ideal_run(
    config: &Config,
    report: &DesignReport,
    controller: Controller,
    spec: &RunSpec,
) -> Result<SimRun, CliError> {
    let error = |e| analysis_error(config, &e);
    let closed_loop = linear_closed_loop(controller, config.study(), report).map_err(error)?;
    let input = spec.run_input(config)?;
    let mut initial = None;
    let road = match &input {
        RunInput::ThesisStep { axle_offset_m, .. } => {
            // z = [x1 − x0, x2 − x0, x3, x4, ..] with the axle up, the body at rest.
            let mut z = vec![0.0; closed_loop.order()];
            z[0] = *axle_offset_m;
            initial = Some(z);
            RoadInput::Flat
        }
        RunInput::RoadStep { height_m } => RoadInput::Step {
            amplitude_m: *height_m,
        },
        RunInput::StartUp { .. } => {
            return Err(CliError::input(
                "--input startup:V models the valve being connected to a drifted integrator: it needs --actuator hydraulic",
            )
            .with_hint("give --actuator hydraulic --controller frequency-shaped"))
        }
        RunInput::Sine {
            frequency_hz,
            amplitude_m,
        } => RoadInput::Sine {
            amplitude_m: *amplitude_m,
            frequency_hz: *frequency_hz,
        },
        RunInput::Road { displacement_m, .. } => RoadInput::Sampled {
            displacement_m,
            interpolation: Interpolation::Linear,
        },
    };
    let outputs: Vec<Output> = IDEAL_OUTPUTS.iter().map(|(o, _)| *o).collect();
    let respond = |l: &LinearClosedLoop, outputs: &[Output]| {
        time_response(
            l,
            &road,
            spec.output_step_s,
            spec.duration_s,
            initial.as_deref(),
            outputs,
        )
        .map_err(error)
    };
    let response = respond(&closed_loop, &outputs)?;
    let velocities = respond(&closed_loop, &[Output::AxleVelocity, Output::BodyVelocity])?;
    let mut v = velocities.values.into_iter();
    let axle_velocity = v.next().unwrap_or_default();
    let body_velocity = v.next().unwrap_or_default();
    let of = |o: Output| response.of(o).map(<[f64]>::to_vec).unwrap_or_default();
    let mut columns: Vec<(&'static str, Vec<f64>)> = vec![("road_m", response.road_m.clone())];
    columns.push(("axle_m", of(Output::AxleDisplacement)));
    columns.push(("body_m", of(Output::BodyDisplacement)));
    columns.push(("axle_velocity_m_per_s", axle_velocity));
    columns.push(("body_velocity_m_per_s", body_velocity));
    for (o, name) in &IDEAL_OUTPUTS[2..] {
        columns.push((name, of(*o)));
    }
    // The final value the step characteristics measure settling against.
    let final_height = match spec.form {
        InputForm::RoadStep(h) => h,
        _ => 0.0,
    };
    let metrics = step_metrics(&response, final_height);
    let metric = |o: Output| metrics.iter().find(|m| m.output == o);
    let peak = |o: Output| metric(o).map_or(f64::NAN, |m| m.peak_value.abs());
    let summary = Summary {
        peak_body_m: peak(Output::BodyDisplacement),
        peak_axle_m: peak(Output::AxleDisplacement),
        peak_force_n: peak(Output::ActuatorForce),
        peak_spool_m: None,
        peak_spool_command_m: None,
        time_at_spool_limit_s: None,
        body_settling_time_s: metric(Output::BodyDisplacement).and_then(|m| m.settling_time_s),
        max_pressure_pa: None,
        min_pressure_pa: None,
        statistics: None,
    };
    Ok(SimRun {
        actuator: ActuatorArg::Ideal,
        controller,
        time_s: response.time_s,
        columns,
        summary,
        plan: None,
    })
}

/// A run's input in a JSON document (`input`).
#[derive(Serialize, JsonSchema)]
#[serde(untagged)]
pub enum InputJson {
    /// A step, a sine or the start-up: the library's run input as the run was given it
    /// (`kind` `thesis-step`, `road-step`, `sine` or `startup`; a road is never written
    /// in this form, its samples are the `road_m` series).
    Run(RunInput),
    /// A seeded ISO 8608 road.
    Road(RoadInputJson),
}

/// A seeded ISO 8608 road as `input` (`kind` `road`).
#[derive(Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum RoadInputJson {
    /// The road's class, speed and seed.
    Road {
        /// ISO 8608 class, `A` to `H`.
        class: RoadClass,
        /// Vehicle speed (m/s).
        speed_m_per_s: f64,
        /// Seed of the synthesised profile.
        seed: u64,
    },
}

/// `v` if finite, otherwise `None` (written `null`: JSON has no NaN or ±∞).
pub fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The integrator of a run in a JSON document (`integrator`).
#[derive(Serialize, JsonSchema)]
#[serde(untagged)]
pub enum PlanJson {
    /// A hydraulic run: the library's plan, the tolerance it ran at and its work.
    Integrated(IntegratedPlanJson),
    /// An ideal run: exact, no integrator.
    Exact(ExactPlanJson),
}

/// `kind` of an ideal run's integrator: `exact`.
#[derive(Serialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ExactKind {
    /// Exact discretisation by the matrix exponential.
    Exact,
}

/// The integrator of an ideal run.
#[derive(Serialize, JsonSchema)]
pub struct ExactPlanJson {
    kind: ExactKind,
    reason: &'static str,
}

/// The integrator of a hydraulic run: the fields of the library's [`IntegratorPlan`]
/// (`fastest_eigenvalue_per_s` is NaN there when the linearisation could not be formed,
/// so it is optional here), the relative tolerance of the adaptive integrators and the
/// work ([`IntegrationStatistics`]).
#[derive(Serialize, JsonSchema)]
pub struct IntegratedPlanJson {
    kind: IntegratorKind,
    /// RK4's step (s), for RK4.
    rk4_step_s: Option<f64>,
    /// The largest stable RK4 step of the linearisation at the start (s).
    rk4_stability_limit_s: Option<f64>,
    /// max |λ| of the linearisation (1/s); `null` when it could not be formed.
    fastest_eigenvalue_per_s: Option<f64>,
    /// Stiffness ratio of the linearisation (1).
    stiffness_ratio: Option<f64>,
    /// Relative tolerance of the adaptive and stiff integrators (1); `null` for RK4.
    relative_tolerance: Option<f64>,
    reason: String,
    warning: Option<String>,
    accepted_steps: Option<usize>,
    rejected_steps: Option<usize>,
    function_evaluations: Option<usize>,
}

/// The integrator of a run as its JSON record: the plan of a hydraulic run, `exact` for
/// an ideal one.
pub fn plan_json(sim: &SimRun, settings: Option<&RunSettings>) -> PlanJson {
    let Some(plan) = &sim.plan else {
        return PlanJson::Exact(ExactPlanJson {
            kind: ExactKind::Exact,
            reason:
                "the ideal actuator's loop is linear: exact discretisation by the matrix exponential",
        });
    };
    let stats: Option<IntegrationStatistics> = sim.summary.statistics;
    PlanJson::Integrated(IntegratedPlanJson {
        kind: plan.kind,
        rk4_step_s: plan.rk4_step_s.and_then(finite),
        rk4_stability_limit_s: plan.rk4_stability_limit_s.and_then(finite),
        fastest_eigenvalue_per_s: finite(plan.fastest_eigenvalue_per_s),
        stiffness_ratio: plan.stiffness_ratio.and_then(finite),
        relative_tolerance: match plan.kind {
            IntegratorKind::Rk4 => None,
            _ => settings.and_then(|s| finite(s.relative_tolerance)),
        },
        reason: plan.reason.clone(),
        warning: plan.warning.clone(),
        accepted_steps: stats.map(|s| s.accepted_steps),
        rejected_steps: stats.map(|s| s.rejected_steps),
        function_evaluations: stats.map(|s| s.function_evaluations),
    })
}

/// The summary of a run in a JSON document (`summary`): [`Summary`] without the
/// integrator's work (that is under `integrator`); `null` for what the actuator does not
/// have, and for a peak an ideal run could not measure.
#[derive(Serialize, JsonSchema)]
pub struct SummaryJson {
    /// max |x2| (m).
    peak_body_m: Option<f64>,
    /// max |x1| (m).
    peak_axle_m: Option<f64>,
    /// max |F| (N).
    peak_force_n: Option<f64>,
    /// max |Xsp| (m).
    peak_spool_m: Option<f64>,
    /// max |Kf·Vdrive|, the spool command before the clamp (m).
    peak_spool_command_m: Option<f64>,
    /// Time with the spool command clamped (s).
    time_at_spool_limit_s: Option<f64>,
    /// The body's 2 % settling time (s); `null` when it ends outside the band.
    body_settling_time_s: Option<f64>,
    /// Largest chamber pressure (Pa).
    max_pressure_pa: Option<f64>,
    /// Smallest chamber pressure (Pa).
    min_pressure_pa: Option<f64>,
}

/// The summary of a run as its JSON record.
pub fn summary_json(s: &Summary) -> SummaryJson {
    SummaryJson {
        peak_body_m: finite(s.peak_body_m),
        peak_axle_m: finite(s.peak_axle_m),
        peak_force_n: finite(s.peak_force_n),
        peak_spool_m: s.peak_spool_m.and_then(finite),
        peak_spool_command_m: s.peak_spool_command_m.and_then(finite),
        time_at_spool_limit_s: s.time_at_spool_limit_s.and_then(finite),
        body_settling_time_s: s.body_settling_time_s.and_then(finite),
        max_pressure_pa: s.max_pressure_pa.and_then(finite),
        min_pressure_pa: s.min_pressure_pa.and_then(finite),
    }
}

/// The integrator in words: kind, reason, limit, eigenvalue, work.
pub fn plan_text(sim: &SimRun, settings: Option<&RunSettings>) -> String {
    let Some(plan) = &sim.plan else {
        return "Exact: the ideal actuator's loop is linear (discretisation by the matrix exponential).\n"
            .to_string();
    };
    let name = match plan.kind {
        IntegratorKind::Rk4 => format!(
            "fixed-step RK4, step {} s",
            plan.rk4_step_s.map_or("—".into(), |h| fmt_sig(h, 4))
        ),
        IntegratorKind::Adaptive => "adaptive Dormand–Prince 5(4)".to_string(),
        IntegratorKind::Stiff => "stiff RODAS4 with the analytic Jacobian".to_string(),
    };
    let tolerance = match (plan.kind, settings) {
        (IntegratorKind::Rk4, _) | (_, None) => String::new(),
        (_, Some(s)) => format!(
            ", relative tolerance {}",
            fmt_shortest(s.relative_tolerance)
        ),
    };
    let mut out = format!("Integrator: {name}{tolerance} ({}).\n", plan.reason);
    out.push_str(&format!(
        "Linearised at the start: RK4 stability limit {} s, fastest eigenvalue |λ| = {} 1/s, stiffness ratio {}.\n",
        plan.rk4_stability_limit_s.map_or("— (none)".into(), |l| fmt_sig(l, 4)),
        // Not finite when the linearisation at the start is not defined (the plan's
        // reason says so; JSON writes null): "—" as for the other two.
        if plan.fastest_eigenvalue_per_s.is_finite() {
            fmt_sig(plan.fastest_eigenvalue_per_s, 4)
        } else {
            "— (not defined)".to_string()
        },
        plan.stiffness_ratio.map_or("—".into(), |r| fmt_sig(r, 3)),
    ));
    if let Some(s) = sim.summary.statistics {
        out.push_str(&format!(
            "Work: {} steps accepted, {} rejected, {} evaluations of the model.\n",
            s.accepted_steps, s.rejected_steps, s.function_evaluations
        ));
    }
    if let Some(w) = &plan.warning {
        out.push_str(&format!("Warning: {w}.\n"));
    }
    out
}

/// The summary as rows of a table: quantity, unit, value (the settling time only for a
/// step input, where it has a meaning).
pub fn summary_rows(s: &Summary, step: bool) -> Vec<Vec<String>> {
    let cell = |v: Option<f64>| v.map_or("—".to_string(), |x| fmt_sig(x, 5));
    let mut rows = vec![
        vec![
            "peak body displacement |x2|".into(),
            "m".into(),
            cell(Some(s.peak_body_m)),
        ],
        vec![
            "peak axle displacement |x1|".into(),
            "m".into(),
            cell(Some(s.peak_axle_m)),
        ],
        vec![
            "peak actuator force |F|".into(),
            "N".into(),
            cell(Some(s.peak_force_n)),
        ],
    ];
    if s.peak_spool_m.is_some() {
        rows.push(vec![
            "peak spool position |Xsp|".into(),
            "m".into(),
            cell(s.peak_spool_m),
        ]);
        rows.push(vec![
            "peak spool command |Kf·Vdrive| (drive asked)".into(),
            "m".into(),
            cell(s.peak_spool_command_m),
        ]);
        rows.push(vec![
            "time at the spool limit".into(),
            "s".into(),
            cell(s.time_at_spool_limit_s),
        ]);
    }
    if step {
        rows.push(vec![
            "body settling time (2 % of peak)".into(),
            "s".into(),
            s.body_settling_time_s
                .map_or("— (not settled)".to_string(), |t| fmt_sig(t, 4)),
        ]);
    }
    if let (Some(lo), Some(hi)) = (s.min_pressure_pa, s.max_pressure_pa) {
        rows.push(vec![
            "chamber pressure range".into(),
            "Pa".into(),
            format!("{} – {}", fmt_sig(lo, 4), fmt_sig(hi, 4)),
        ]);
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use suspension::road::RoadClass;

    #[test]
    fn input_forms() {
        assert_eq!(parse_input("step:thesis").unwrap(), InputForm::ThesisStep);
        assert_eq!(parse_input(" STEP:Thesis ").unwrap(), InputForm::ThesisStep);
        assert_eq!(parse_input("step:0.01").unwrap(), InputForm::RoadStep(0.01));
        assert_eq!(
            parse_input("step:-5e-3").unwrap(),
            InputForm::RoadStep(-5e-3)
        );
        assert_eq!(parse_input("sine:3.3").unwrap(), InputForm::Sine(3.3));
        assert_eq!(
            parse_input("road:c:20").unwrap(),
            InputForm::Road(RoadClass::C, 20.0)
        );
        for bad in [
            "",
            "step",
            "step:",
            "step:0",
            "step:inf",
            "sine:0",
            "sine:-1",
            "sine:x",
            "road:C",
            "road:C:0",
            "road:Z:20",
            "ramp:1",
            "step:1:2",
        ] {
            assert!(parse_input(bad).is_err(), "{bad:?}");
        }
        assert_eq!(InputForm::Sine(2.0).default_duration_s(), 2.5);
        assert_eq!(InputForm::ThesisStep.default_duration_s(), 3.0);
    }

    #[test]
    fn run_specs() {
        assert!(RunSpec::new("step:0.01", true, None, 1e-3, 1).is_err());
        assert!(RunSpec::new("step:thesis", false, Some(0.0), 1e-3, 1).is_err());
        assert!(RunSpec::new("step:thesis", false, Some(0.1), 0.2, 1).is_err());
        let spec = RunSpec::new("sine:4", false, None, 1e-3, 1).unwrap();
        assert_eq!(spec.duration_s, 1.25);
    }
}
