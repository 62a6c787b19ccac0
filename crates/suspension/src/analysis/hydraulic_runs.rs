//! Runs of the hydraulic actuator model in closed loop with any controller: the choice of
//! integrator from the linearised model, time-domain runs (the thesis's step test, road
//! steps, sines, road profiles) and the nonlinear frequency response by the sinusoidal
//! steady state (docs/model.md sections 2.4–2.6).
//!
//! Integrators: fixed-step RK4 (as the thesis), adaptive Dormand–Prince 5(4), and RODAS4
//! with the model's analytic Jacobian for the stiff case (high servo gain: an eigenvalue
//! near −1e5 /s at Csp·Kf = 150e−9). `Auto` linearises the model at the initial state:
//! when the RK4 stability limit is below [`STIFF_STEP_LIMIT_S`] (fast pressure dynamics)
//! it takes RODAS4, otherwise RK4 at 0.7 of the stability limit (Dormand–Prince when the
//! linearisation has no limit, e.g. an unstable one). A requested RK4 step beyond the stability
//! limit is refused unless allowed: beyond it RK4 does not blow up (the spool clamp keeps
//! the state bounded), it is simply wrong.

use super::parallel::parallel_map;
use super::periodic::{
    run_propagator_to_periodic, shoot_to_periodic, PeriodicOptions, PeriodicResponse,
    PeriodicSignal, Propagator, Shooting, ShootingIntegrator, ShootingOptions, ShootingReport,
};
use super::AnalysisError;
use crate::budget::Estimate;
use crate::hydraulic::{
    rk4_stability_limit_s, rk4_stability_radius, DesiredForce, HydraulicModel, Linearisation,
    RestStability, RoadInput, StateLayout,
};
use crate::ode::{
    AdaptiveOptions, DormandPrince, FixedStepRk4, OdeError, OdeJacobian, Rodas4, Stepper,
};
use crate::params::{ParameterError, Study};

/// Below this RK4 stability limit (s) `Auto` treats the model as stiff.
pub const STIFF_STEP_LIMIT_S: f64 = 2e-4;

/// The fraction of the linearised RK4 stability limit `Auto` steps at when the model is
/// not stiff (a margin for the state moving away from the linearisation point).
pub const AUTO_RK4_FRACTION: f64 = 0.7;

/// The integrator the user asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "kebab-case"))]
pub enum IntegratorRequest {
    /// Chosen from the linearised model.
    Auto,
    /// Classical RK4 with this step (s); `None`: half the linearised stability limit.
    Rk4 {
        /// Step (s).
        step_s: Option<f64>,
    },
    /// Dormand–Prince 5(4) with error control.
    Adaptive,
    /// RODAS4 with the analytic Jacobian.
    Stiff,
}

/// The integrator used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum IntegratorKind {
    /// Fixed-step RK4.
    Rk4,
    /// Dormand–Prince 5(4).
    Adaptive,
    /// RODAS4.
    Stiff,
}

impl IntegratorKind {
    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Rk4 => "rk4",
            IntegratorKind::Adaptive => "adaptive",
            IntegratorKind::Stiff => "stiff",
        }
    }
}

/// How a run is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct RunSettings {
    /// Which integrator.
    pub integrator: IntegratorRequest,
    /// Relative tolerance of the adaptive integrators (1).
    pub relative_tolerance: f64,
    /// Run an RK4 step beyond the linearised stability limit anyway.
    pub allow_unstable_step: bool,
    /// Stop one run (a time series, or one frequency of a sweep) with
    /// [`OdeError::RunStepBudgetExceeded`] once its integrator has taken more than this many
    /// steps (accepted and rejected); `None` = no limit beyond the periodic detection's
    /// `max_periods`. A parameter search sets it so that a wildly unphysical trial point
    /// (a 10 g body, a stiff loop at a fixed step) fails quickly instead of running for
    /// minutes.
    pub max_steps_per_run: Option<usize>,
}

impl RunSettings {
    /// Automatic choice, relative tolerance 1e−6 for the adaptive and stiff integrators:
    /// at Csp·Kf = 150e−9 the RODAS4 sine responses then agree with rtol 1e−12
    /// Dormand–Prince runs to 4e−6 dB (the periodic tolerance, 1e−4 dB, dominates).
    pub const DEFAULT: Self = Self {
        integrator: IntegratorRequest::Auto,
        relative_tolerance: 1e-6,
        allow_unstable_step: false,
        max_steps_per_run: None,
    };
}

impl Default for RunSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The integrator chosen and why.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct IntegratorPlan {
    /// The integrator.
    pub kind: IntegratorKind,
    /// RK4's step (s), for RK4.
    pub rk4_step_s: Option<f64>,
    /// The largest stable RK4 step of the model linearised at the initial state (s);
    /// `None` when the linearisation is unstable or could not be formed.
    pub rk4_stability_limit_s: Option<f64>,
    /// max |λ| of the linearisation (1/s); NaN when it could not be formed.
    pub fastest_eigenvalue_per_s: f64,
    /// Stiffness ratio of the linearisation (1).
    pub stiffness_ratio: Option<f64>,
    /// Why this integrator.
    pub reason: String,
    /// A warning for the user (an RK4 step beyond the stability limit that was allowed).
    pub warning: Option<String>,
}

/// Choose the integrator for `model` started at `x0` (module documentation).
pub fn plan_integrator(
    model: &HydraulicModel,
    x0: &[f64],
    settings: &RunSettings,
) -> Result<IntegratorPlan, AnalysisError> {
    let lin = model.linearise(0.0, x0).ok();
    let mut plan = plan_from_linearisation(lin.as_ref(), settings)?;
    if model.state_layout().bristle.is_some() {
        account_for_bristles(&mut plan, &model.options().friction(), settings);
    }
    Ok(plan)
}

/// The sliding velocity (m/s) at which [`plan_integrator`] evaluates the LuGre bristle
/// relaxation rate: above the road velocity of the thesis's 4.1 mm sine at 15 Hz
/// (2π·15·0.0041 = 0.39 m/s) and about 4 times the peak extension rate of the thesis's
/// step test (0.13 m/s with Fc = 50 N, Fs = 80 N), so that an RK4 step planned from it
/// keeps h·σ0|v|/g(v) inside RK4's stability interval over those runs.
pub const BRISTLE_REFERENCE_VELOCITY_M_PER_S: f64 = 0.5;

/// The LuGre bristle deflection relaxes at ∂ż/∂z = −σ0|v|/g(v) while sliding (module
/// `hydraulic::friction`), which the linearisation at rest (v = 0, where that rate is 0)
/// cannot show. Evaluated at [`BRISTLE_REFERENCE_VELOCITY_M_PER_S`], its RK4 limit
/// 2.785/rate joins the linearised limit: `Auto` takes RODAS4 when either is below
/// [`STIFF_STEP_LIMIT_S`] and otherwise steps RK4 at 0.7 of the smaller; a requested RK4
/// step beyond it gets a warning.
fn account_for_bristles(
    plan: &mut IntegratorPlan,
    friction: &crate::hydraulic::FrictionParameters,
    settings: &RunSettings,
) {
    let v = BRISTLE_REFERENCE_VELOCITY_M_PER_S;
    let rate = friction.bristle_stiffness_n_per_m * v / friction.stribeck_level_n(v);
    let bristle_limit = rk4_stability_radius(std::f64::consts::PI) / rate;
    if !(bristle_limit.is_finite() && bristle_limit > 0.0) {
        return;
    }
    let describe = format!(
        "the LuGre bristle state relaxes at σ0|v|/g(v) = {rate:.3e} /s at |v| = {v} m/s \
         (RK4 limit {bristle_limit:.3e} s)"
    );
    match settings.integrator {
        IntegratorRequest::Auto => {
            let combined = plan
                .rk4_stability_limit_s
                .map_or(bristle_limit, |l| l.min(bristle_limit));
            if combined < STIFF_STEP_LIMIT_S {
                if plan.kind != IntegratorKind::Stiff {
                    plan.kind = IntegratorKind::Stiff;
                    plan.rk4_step_s = None;
                    plan.reason = format!(
                        "stiff: {describe}, below {STIFF_STEP_LIMIT_S:e} s; {}",
                        plan.reason
                    );
                } else {
                    plan.reason = format!("{}; {describe}", plan.reason);
                }
            } else if plan.kind == IntegratorKind::Rk4 {
                plan.rk4_step_s = Some(AUTO_RK4_FRACTION * combined);
                plan.reason = format!(
                    "not stiff: {describe}; RK4 at {AUTO_RK4_FRACTION} of the smaller limit, \
                     {:.3e} s; {}",
                    AUTO_RK4_FRACTION * combined,
                    plan.reason
                );
            } else {
                plan.reason = format!("{}; {describe}", plan.reason);
            }
        }
        IntegratorRequest::Rk4 { .. } => {
            if plan.rk4_step_s.is_some_and(|h| h > bristle_limit) {
                let bristle = format!(
                    "the RK4 step exceeds the sliding limit of the LuGre bristle state: {describe}"
                );
                plan.warning = Some(match plan.warning.take() {
                    Some(w) => format!("{w}; {bristle}"),
                    None => bristle,
                });
            }
            plan.reason = format!("{}; {describe}", plan.reason);
        }
        IntegratorRequest::Adaptive | IntegratorRequest::Stiff => {
            plan.reason = format!("{}; {describe}", plan.reason);
        }
    }
}

/// The choice of [`plan_integrator`] from a model's linearisation at its initial state
/// (`None` when it could not be formed), for any hydraulic model: the quarter-car rig
/// and the whole vehicle ([`super::car_hydraulic`]) choose by the same rule.
pub fn plan_from_linearisation(
    lin: Option<&Linearisation>,
    settings: &RunSettings,
) -> Result<IntegratorPlan, AnalysisError> {
    if !(settings.relative_tolerance.is_finite()
        && settings.relative_tolerance > 0.0
        && settings.relative_tolerance < 1.0)
    {
        return Err(ParameterError::new(
            "relative_tolerance",
            settings.relative_tolerance,
            "",
            "a number in (0, 1)",
        )
        .into());
    }
    let limit = lin.and_then(|l| rk4_stability_limit_s(l).ok());
    let fastest = lin.map_or(f64::NAN, |l| l.fastest_eigenvalue_magnitude);
    let stiffness_ratio = lin.and_then(|l| l.stiffness_ratio);
    let describe = |l: Option<f64>| match l {
        Some(l) => format!("the linearised RK4 stability limit is {:.3e} s", l),
        None => "the linearisation at the initial state is not stable or not defined".into(),
    };
    let mut plan = IntegratorPlan {
        kind: IntegratorKind::Adaptive,
        rk4_step_s: None,
        rk4_stability_limit_s: limit,
        fastest_eigenvalue_per_s: fastest,
        stiffness_ratio,
        reason: String::new(),
        warning: None,
    };
    match settings.integrator {
        IntegratorRequest::Auto => {
            if limit.is_some_and(|l| l < STIFF_STEP_LIMIT_S) {
                plan.kind = IntegratorKind::Stiff;
                plan.reason = format!(
                    "stiff: {}, below {STIFF_STEP_LIMIT_S:e} s (fastest eigenvalue {:.3e} /s)",
                    describe(limit),
                    fastest
                );
            } else if let Some(l) = limit {
                plan.kind = IntegratorKind::Rk4;
                plan.rk4_step_s = Some(AUTO_RK4_FRACTION * l);
                plan.reason = format!(
                    "not stiff: {}; RK4 at {AUTO_RK4_FRACTION} of it, {:.3e} s (on the rig \
                     the sine responses agree with rtol 1e−12 Dormand–Prince runs to 5e−5 dB \
                     at 0.5, 0.6 and 0.7 of the limit alike)",
                    describe(limit),
                    AUTO_RK4_FRACTION * l
                );
            } else {
                plan.kind = IntegratorKind::Adaptive;
                plan.reason = format!("no RK4 step limit: {}", describe(limit));
            }
        }
        IntegratorRequest::Adaptive => {
            plan.kind = IntegratorKind::Adaptive;
            plan.reason = format!("requested; {}", describe(limit));
        }
        IntegratorRequest::Stiff => {
            plan.kind = IntegratorKind::Stiff;
            plan.reason = format!("requested; {}", describe(limit));
        }
        IntegratorRequest::Rk4 { step_s } => {
            plan.kind = IntegratorKind::Rk4;
            let step = match (step_s, limit) {
                (Some(h), _) => h,
                (None, Some(l)) => 0.5 * l,
                (None, None) => {
                    return Err(ParameterError::new(
                        "step",
                        f64::NAN,
                        "s",
                        "a step given explicitly: the linearisation has no stability limit",
                    )
                    .into())
                }
            };
            if !(step.is_finite() && step > 0.0) {
                return Err(ParameterError::new("step", step, "s", "a finite number > 0 s").into());
            }
            plan.rk4_step_s = Some(step);
            plan.reason = format!("requested with step {step:e} s; {}", describe(limit));
            if let Some(l) = limit {
                if step > l {
                    if settings.allow_unstable_step {
                        plan.warning = Some(format!(
                            "the RK4 step {step:e} s exceeds the linearised stability limit {l:.3e} s: \
                             the spool clamp keeps the solution finite but it is wrong"
                        ));
                    } else {
                        return Err(AnalysisError::UnstableStep {
                            step_s: step,
                            limit_s: l,
                        });
                    }
                }
            }
        }
    }
    Ok(plan)
}

impl OdeJacobian for HydraulicModel {
    fn jacobian(&mut self, t_s: f64, x: &[f64], jacobian_row_major: &mut [f64]) {
        if HydraulicModel::jacobian(self, t_s, x, jacobian_row_major).is_err() {
            // RODAS4 reports a non-finite Jacobian as an error naming the time.
            jacobian_row_major.iter_mut().for_each(|v| *v = f64::NAN);
        }
    }
}

/// Absolute tolerances per state: the relative tolerance times a typical magnitude
/// (Pa for pressures, m, m/s, V…), so that every state is controlled to the same
/// relative accuracy.
fn absolute_tolerances(model: &HydraulicModel, rtol: f64) -> Vec<f64> {
    let layout = model.state_layout();
    let mut typical = vec![1e-3; layout.dimension];
    typical[StateLayout::PY] = 1e6;
    typical[StateLayout::PZ] = 1e6;
    typical[StateLayout::X1] = 1e-3;
    typical[StateLayout::X2] = 1e-3;
    typical[StateLayout::X3] = 1e-2;
    typical[StateLayout::X4] = 1e-2;
    typical[StateLayout::VLPD] = 1e-5;
    typical[StateLayout::VLPOUT] = 1e-5;
    typical.iter().map(|t| rtol * t).collect()
}

/// The adaptive integrators' options for `settings` (the per-state absolute tolerances
/// are [`absolute_tolerances`]).
fn adaptive_options(settings: &RunSettings) -> AdaptiveOptions {
    AdaptiveOptions {
        relative_tolerance: settings.relative_tolerance,
        absolute_tolerance: 1e-12,
        max_steps: 10_000_000,
        ..AdaptiveOptions::default()
    }
}

enum Engine {
    Rk4(FixedStepRk4),
    Adaptive(DormandPrince),
    Stiff(Rodas4),
}

/// The model with its integrator, as a [`Propagator`].
struct ModelPropagator<'a> {
    model: &'a mut HydraulicModel,
    engine: Engine,
    /// [`RunSettings::max_steps_per_run`].
    step_budget: Option<usize>,
}

impl ModelPropagator<'_> {
    fn new<'a>(
        model: &'a mut HydraulicModel,
        plan: &IntegratorPlan,
        settings: &RunSettings,
    ) -> Result<ModelPropagator<'a>, AnalysisError> {
        let n = model.state_layout().dimension;
        let atol = absolute_tolerances(model, settings.relative_tolerance);
        let options = adaptive_options(settings);
        let engine = match plan.kind {
            IntegratorKind::Rk4 => Engine::Rk4(FixedStepRk4::new(
                n,
                plan.rk4_step_s.unwrap_or(STIFF_STEP_LIMIT_S),
            )?),
            IntegratorKind::Adaptive => {
                let mut s = DormandPrince::new(n, options)?;
                s.set_absolute_tolerances(&atol)?;
                Engine::Adaptive(s)
            }
            IntegratorKind::Stiff => {
                let mut s = Rodas4::new(n, options)?;
                s.set_absolute_tolerances(&atol)?;
                Engine::Stiff(s)
            }
        };
        Ok(ModelPropagator {
            model,
            engine,
            step_budget: settings.max_steps_per_run,
        })
    }

    fn restart(&mut self) {
        match &mut self.engine {
            Engine::Rk4(s) => s.restart(),
            Engine::Adaptive(s) => s.restart(),
            Engine::Stiff(s) => s.restart(),
        }
    }

    fn statistics(&self) -> crate::ode::IntegrationStatistics {
        match &self.engine {
            Engine::Rk4(s) => s.statistics(),
            Engine::Adaptive(s) => s.statistics(),
            Engine::Stiff(s) => s.statistics(),
        }
    }
}

impl Propagator for ModelPropagator<'_> {
    fn dimension(&self) -> usize {
        self.model.state_layout().dimension
    }
    fn reset(&mut self, x0: &[f64]) -> Result<(), OdeError> {
        match &mut self.engine {
            Engine::Rk4(s) => s.reset(0.0, x0),
            Engine::Adaptive(s) => s.reset(0.0, x0),
            Engine::Stiff(s) => s.reset(0.0, x0),
        }
    }
    fn advance_to(&mut self, t_s: f64) -> Result<(), OdeError> {
        match &mut self.engine {
            Engine::Rk4(s) => s.integrate_to(self.model, t_s),
            Engine::Adaptive(s) => s.integrate_to(self.model, t_s),
            Engine::Stiff(s) => s.integrate_to_with_jacobian(self.model, t_s),
        }?;
        if let Some(limit) = self.step_budget {
            let stats = self.statistics();
            if stats.accepted_steps + stats.rejected_steps > limit {
                return Err(OdeError::RunStepBudgetExceeded { time_s: t_s, limit });
            }
        }
        Ok(())
    }
    fn state(&self) -> &[f64] {
        match &self.engine {
            Engine::Rk4(s) => s.state(),
            Engine::Adaptive(s) => s.state(),
            Engine::Stiff(s) => s.state(),
        }
    }
}

/// What a time-domain run is driven by.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "kebab-case"))]
pub enum RunInput {
    /// The thesis's step test (docs/model.md section 2.4): the axle held `axle_offset_m` up
    /// (0.0106 m) and released at t = 0 on a flat road; `balanced` pre-loads the position
    /// filter so that the valve error is zero at t = 0.
    ThesisStep {
        /// Initial axle displacement (m).
        axle_offset_m: f64,
        /// Pre-balanced variant.
        balanced: bool,
    },
    /// The frequency-shaped law's start-up (thesis section 5.2): the rig at rest on a
    /// flat road, the valve connected at t = 0 to an integrator whose output has drifted
    /// to `integrator_output_v` (V) while the valve was disconnected
    /// ([`HydraulicModel::initial_state_startup`]).
    #[cfg_attr(feature = "serde", serde(rename = "startup"))]
    StartUp {
        /// Integrator output Klc·g_int·I(0) at connection (V).
        integrator_output_v: f64,
    },
    /// A road step of `height_m` (m) at t = 0 from rest.
    RoadStep {
        /// Step height (m).
        height_m: f64,
    },
    /// x0 = amplitude sin(2π f t) from the thesis's sine start (zero state, Py = Pz = Py0).
    Sine {
        /// Frequency (Hz).
        frequency_hz: f64,
        /// Amplitude (m).
        amplitude_m: f64,
    },
    /// A sampled road profile (m) every `time_step_s`, linear between samples; the output
    /// step must equal the road's.
    Road {
        /// Sample interval (s).
        time_step_s: f64,
        /// Samples (m).
        displacement_m: Vec<f64>,
    },
}

/// Peaks and times of a run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct HydraulicSummary {
    /// max |x2| (m).
    pub peak_body_m: f64,
    /// max |x1| (m).
    pub peak_axle_m: f64,
    /// max |F| (N).
    pub peak_force_n: f64,
    /// max |Xsp| (m).
    pub peak_spool_m: f64,
    /// max |Kf·Vdrive|, the spool command before any clamp (m): the drive the valve is
    /// asked for; above the spool limit the drive current exceeds the valve's rating.
    pub peak_spool_command_m: f64,
    /// Time the spool command is clamped (s), counted over the output samples (each
    /// saturated sample counts one output step).
    pub time_at_spool_limit_s: f64,
    /// Last time x2 is outside ±2 % of its peak around its final value (s); `None` when
    /// the run ends outside.
    pub body_settling_time_s: Option<f64>,
    /// Largest chamber pressure (Pa).
    pub max_pressure_pa: f64,
    /// Smallest chamber pressure (Pa).
    pub min_pressure_pa: f64,
    /// Integrator work: accepted steps, rejected steps, function evaluations.
    pub statistics: crate::ode::IntegrationStatistics,
}

/// A time-domain run: samples of every signal, the summary and the integrator used.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct HydraulicSeries {
    /// Sample times (s).
    pub time_s: Vec<f64>,
    /// Named columns (name with unit, e.g. `body_m`), each one value per sample.
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::named_columns"),
        schemars(with = "std::collections::BTreeMap<String, Vec<f64>>")
    )]
    pub columns: Vec<(&'static str, Vec<f64>)>,
    /// Peaks and times.
    pub summary: HydraulicSummary,
    /// The integrator.
    pub plan: IntegratorPlan,
}

impl HydraulicSeries {
    /// The column `name`, if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_slice())
    }
}

/// The column names of [`HydraulicSeries`], in order.
pub const COLUMNS: [&str; 17] = [
    "road_m",
    "axle_m",
    "body_m",
    "axle_velocity_m_per_s",
    "body_velocity_m_per_s",
    "force_n",
    "desired_force_n",
    "pressure_y_pa",
    "pressure_z_pa",
    "spool_m",
    "spool_command_m",
    "flow_y_m3_per_s",
    "flow_z_m3_per_s",
    "hydraulic_power_w",
    "body_acceleration_m_per_s2",
    "travel_m",
    "tyre_m",
];

/// Largest number of output samples of one run held in memory: the hard cap of its
/// allocation (20 million samples of 18 values, 2.9 GB). A command checks its run against
/// its [`crate::budget::Budget`] first ([`estimate_run`]), which normally refuses earlier.
pub const MAX_RUN_SAMPLES: usize = 20_000_000;

/// The closed loop of `law` through the study's actuator (with its configured options),
/// linearised at rest ([`HydraulicModel::rest_stability`]): every mode of the rig with
/// its frequency, damping ratio and growth rate. A run whose rest state is unstable
/// shows the growth, or the limit cycle the spool limit makes of it, on top of the
/// response to its input.
pub fn rest_stability(study: &Study, law: DesiredForce) -> Result<RestStability, AnalysisError> {
    let model = HydraulicModel::from_study(study, law, RoadInput::flat())?;
    Ok(model.rest_stability()?)
}

/// The estimated cost of [`simulate_hydraulic`] with the same arguments ([`crate::budget`]),
/// computed before any integration: the output samples it holds (one time and
/// [`COLUMNS`] values each), and its integration steps from the integrator
/// [`plan_integrator`] chooses: for RK4 the output intervals times the RK4 steps per
/// interval (exact); for Dormand–Prince the duration over the linearised stability limit
/// (a lower bound: an explicit method cannot step beyond it on this model); for RODAS4,
/// whose steps are set by accuracy alone, one step per output interval (nominal, neither
/// bound). Where the estimate is not an upper bound, set
/// [`RunSettings::max_steps_per_run`] to bound the run itself.
pub fn estimate_run(
    study: &Study,
    law: DesiredForce,
    input: &RunInput,
    duration_s: f64,
    output_step_s: f64,
    settings: &RunSettings,
) -> Result<Estimate, AnalysisError> {
    let (model, x0, intervals) = run_model(study, law, input, duration_s, output_step_s, false)?;
    let plan = plan_integrator(&model, &x0, settings)?;
    let per_interval = |h: f64| (output_step_s / h).ceil().max(1.0);
    let steps = match plan.kind {
        IntegratorKind::Rk4 => intervals * plan.rk4_step_s.map_or(1.0, per_interval),
        IntegratorKind::Adaptive => plan
            .rk4_stability_limit_s
            .map_or(intervals, |l| (intervals * output_step_s / l).floor()),
        IntegratorKind::Stiff => intervals,
    };
    let mut estimate = Estimate::in_memory_series(
        format!("the {duration_s} s run at an output step of {output_step_s} s"),
        intervals + 1.0,
        COLUMNS.len() + 1,
    );
    estimate.steps = steps;
    Ok(estimate)
}

/// The estimated cost of [`hydraulic_frequency_response`] on `frequencies_hz`
/// ([`crate::budget`]): one run per frequency, and per run at least
/// `periodic.min_periods` periods of the samples per period a sine run takes (with
/// RK4 one per step, so 1/(f·h) at frequency f and step h). That is the work every run
/// does at least; a run that becomes periodic late does up to `max_periods` periods,
/// so the worst case is `max_periods / min_periods` times the estimate.
pub fn estimate_frequency_response(
    study: &Study,
    law: DesiredForce,
    frequencies_hz: &[f64],
    settings: &RunSettings,
    periodic: &PeriodicOptions,
) -> Result<Estimate, AnalysisError> {
    let mut estimate = Estimate::new(format!(
        "the nonlinear frequency response at {} frequencies",
        frequencies_hz.len()
    ));
    let Some(&first) = frequencies_hz.first() else {
        return Ok(estimate);
    };
    study.road.validate("road")?;
    let road = RoadInput::sine(study.road.amplitude, first)?;
    let model = HydraulicModel::from_study(study, law, road)?;
    let plan = plan_integrator(&model, &model.initial_state_sine(), settings)?;
    let samples = periodic.samples_per_period as f64;
    for &f in frequencies_hz {
        let per_period = match (plan.kind, plan.rk4_step_s, plan.rk4_stability_limit_s) {
            (IntegratorKind::Rk4, Some(h), _) | (IntegratorKind::Adaptive, _, Some(h)) => {
                (1.0 / (f * h)).ceil().max(samples)
            }
            _ => samples,
        };
        // A frequency that is not finite and > 0 is refused by the run itself.
        let per_period = if per_period.is_finite() {
            per_period
        } else {
            0.0
        };
        estimate.steps += periodic.min_periods as f64 * per_period;
    }
    estimate.runs = frequencies_hz.len() as f64;
    Ok(estimate)
}

/// The model, initial state and number of output intervals of a run (as
/// [`simulate_hydraulic`] builds them); `checked_cap` refuses more than
/// [`MAX_RUN_SAMPLES`] samples.
fn run_model(
    study: &Study,
    law: DesiredForce,
    input: &RunInput,
    duration_s: f64,
    output_step_s: f64,
    checked_cap: bool,
) -> Result<(HydraulicModel, Vec<f64>, f64), AnalysisError> {
    let positive = |key: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(ParameterError::new(key, v, "s", "a finite number > 0 s"))
        }
    };
    positive("duration", duration_s)?;
    positive("output step", output_step_s)?;
    let road = match input {
        RunInput::ThesisStep { .. } | RunInput::StartUp { .. } => RoadInput::flat(),
        RunInput::RoadStep { height_m } => RoadInput::step(*height_m, 0.0)?,
        RunInput::Sine {
            frequency_hz,
            amplitude_m,
        } => RoadInput::sine(*amplitude_m, *frequency_hz)?,
        RunInput::Road {
            time_step_s,
            displacement_m,
        } => {
            if (time_step_s - output_step_s).abs() > 1e-12 * output_step_s {
                return Err(ParameterError::new(
                    "output step",
                    output_step_s,
                    "s",
                    format!("the road's sample interval {time_step_s} s"),
                )
                .into());
            }
            RoadInput::sampled(0.0, *time_step_s, displacement_m.clone())?
        }
    };
    let steps = match input {
        RunInput::Road { displacement_m, .. } => displacement_m.len().saturating_sub(1) as f64,
        _ => (duration_s / output_step_s).round(),
    };
    if checked_cap && !(steps < MAX_RUN_SAMPLES as f64) {
        return Err(AnalysisError::TooManySamples {
            samples: steps + 1.0,
            limit: MAX_RUN_SAMPLES,
        });
    }
    let model = HydraulicModel::from_study(study, law, road)?;
    let x0 = match input {
        RunInput::ThesisStep {
            axle_offset_m,
            balanced: false,
        } => model.initial_state_step(*axle_offset_m)?,
        RunInput::ThesisStep {
            axle_offset_m,
            balanced: true,
        } => model.initial_state_step_balanced(*axle_offset_m)?,
        RunInput::StartUp {
            integrator_output_v,
        } => model.initial_state_startup(*integrator_output_v)?,
        _ => model.initial_state_sine(),
    };
    Ok((model, x0, steps))
}

/// Simulate the hydraulic actuator with the desired force `law` on `input` for
/// `duration_s`, reporting every `output_step_s` (module documentation).
///
/// ```
/// use suspension::analysis::actuator::desired_force;
/// use suspension::analysis::hydraulic_runs::{
///     simulate_hydraulic, IntegratorKind, IntegratorRequest, RunInput, RunSettings,
/// };
/// use suspension::analysis::Controller;
/// use suspension::lqr::design;
/// use suspension::params::Study;
///
/// let study = Study::THESIS_RIG;
/// let report = design(&study).unwrap();
/// let law = desired_force(Controller::SubOptimal, &study, &report).unwrap();
/// // The thesis's step test: the axle held 10.6 mm up and released, 0.5 s at 1 ms.
/// let input = RunInput::ThesisStep { axle_offset_m: 0.0106, balanced: false };
/// let run = |integrator| {
///     let settings = RunSettings {
///         integrator,
///         relative_tolerance: 1e-9,
///         ..RunSettings::DEFAULT
///     };
///     simulate_hydraulic(&study, law, &input, 0.5, 1e-3, &settings).unwrap()
/// };
/// let explicit = run(IntegratorRequest::Adaptive);
/// let implicit = run(IntegratorRequest::Stiff);
/// assert_eq!(explicit.plan.kind, IntegratorKind::Adaptive);
/// assert_eq!(implicit.plan.kind, IntegratorKind::Stiff);
///
/// // Independent routes: Dormand–Prince 5(4) and RODAS4 at rtol 1e-9 agree to 1e-6 of
/// // the peak body displacement (measured: 2e-9 of it).
/// let peak_m = explicit.summary.peak_body_m;
/// let (x, y) = (explicit.column("body_m").unwrap(), implicit.column("body_m").unwrap());
/// assert_eq!(x.len(), 501);
/// for (a, b) in x.iter().zip(y) {
///     assert!((a - b).abs() < 1e-6 * peak_m);
/// }
/// // The spool stays inside its 1 mm travel on this test.
/// assert!(explicit.summary.peak_spool_m < study.actuator.spool_limit);
/// ```
pub fn simulate_hydraulic(
    study: &Study,
    law: DesiredForce,
    input: &RunInput,
    duration_s: f64,
    output_step_s: f64,
    settings: &RunSettings,
) -> Result<HydraulicSeries, AnalysisError> {
    let (mut model, x0, steps) = run_model(study, law, input, duration_s, output_step_s, true)?;
    let sampled = matches!(input, RunInput::Road { .. });
    // 0 ≤ steps < MAX_RUN_SAMPLES is a whole number: the conversion is exact.
    let steps = steps as usize;
    let plan = plan_integrator(&model, &x0, settings)?;
    let probe = model.clone();
    let mut prop = ModelPropagator::new(&mut model, &plan, settings)?;
    prop.reset(&x0)?;
    let mut time_s = Vec::with_capacity(steps + 1);
    let mut columns: Vec<Vec<f64>> = (0..COLUMNS.len())
        .map(|_| Vec::with_capacity(steps + 1))
        .collect();
    let mut saturated = 0usize;
    for k in 0..=steps {
        let t = k as f64 * output_step_s;
        if k > 0 {
            prop.advance_to(t)?;
            if sampled {
                prop.restart();
            }
        }
        let x = prop.state();
        probe.check_state(t, x)?;
        let o = probe.outputs(t, x)?;
        if o.spool_saturated {
            saturated += 1;
        }
        let values = [
            o.road_displacement_m,
            x[StateLayout::X1],
            x[StateLayout::X2],
            x[StateLayout::X3],
            x[StateLayout::X4],
            o.actuator_force_n,
            o.desired_force_n,
            x[StateLayout::PY],
            x[StateLayout::PZ],
            o.spool_m,
            o.spool_command_m,
            o.flow_y_m3_per_s,
            o.flow_z_m3_per_s,
            o.hydraulic_power_w,
            o.body_acceleration_m_per_s2,
            o.relative_displacement_m,
            o.tyre_deflection_m,
        ];
        for (c, v) in columns.iter_mut().zip(values) {
            c.push(v);
        }
        time_s.push(t);
    }
    let statistics = prop.statistics();
    let peak = |i: usize| columns[i].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let body = &columns[2];
    let body_final = *body.last().unwrap_or(&0.0);
    let band = 0.02 * peak(2);
    let body_settling_time_s = match body.iter().rposition(|v| (v - body_final).abs() > band) {
        None => Some(0.0),
        Some(k) if k + 1 < body.len() => Some(time_s[k + 1]),
        Some(_) => None,
    };
    let pressures = columns[7].iter().chain(&columns[8]);
    let (min_p, max_p) = pressures.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(*v), hi.max(*v))
    });
    let summary = HydraulicSummary {
        peak_body_m: peak(2),
        peak_axle_m: peak(1),
        peak_force_n: peak(5),
        peak_spool_m: peak(9),
        peak_spool_command_m: peak(10),
        time_at_spool_limit_s: saturated as f64 * output_step_s,
        body_settling_time_s,
        max_pressure_pa: max_p,
        min_pressure_pa: min_p,
        statistics,
    };
    Ok(HydraulicSeries {
        time_s,
        columns: COLUMNS.iter().copied().zip(columns).collect(),
        summary,
        plan,
    })
}

/// One frequency of a nonlinear frequency response.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct HydraulicPoint {
    /// Frequency (Hz).
    #[cfg_attr(feature = "serde", serde(rename = "freq_hz"))]
    pub frequency_hz: f64,
    /// 20 log10(peak-to-peak x2 / peak-to-peak x0) (dB; thesis eq 5.1).
    pub body_db: f64,
    /// 20 log10(peak-to-peak x1 / peak-to-peak x0) (dB).
    pub axle_db: f64,
    /// Fraction of the last period's samples with the spool command clamped (1).
    pub spool_saturated_fraction: f64,
    /// max |Xsp| over the last period (m).
    pub peak_spool_m: f64,
    /// Periods integrated until periodic.
    pub periods: usize,
    /// The integrator used.
    #[cfg_attr(feature = "serde", serde(rename = "integrator"))]
    pub plan_kind: IntegratorKind,
    /// Function evaluations spent.
    pub function_evaluations: usize,
    /// The Newton shooting that found the orbit (its iterations, closure and largest
    /// Floquet multiplier); `None` when the run integrated until periodic (the adaptive
    /// Dormand–Prince plan, a supply that is not constant, or shooting gave up).
    pub shooting: Option<ShootingReport>,
}

/// The nonlinear frequency response of the hydraulic actuator with the desired force
/// `law` on the sine road of amplitude `study.road.amplitude`, one sinusoidal steady
/// state per frequency, spread over `threads` threads; `progress(done, total)` after each.
///
/// Load a configuration, change a key, design, and sweep:
///
/// ```
/// use suspension::analysis::actuator::desired_force;
/// use suspension::analysis::frequency::{magnitude_db, transfer_at};
/// use suspension::analysis::hydraulic_runs::{hydraulic_frequency_response, RunSettings};
/// use suspension::analysis::periodic::PeriodicOptions;
/// use suspension::analysis::{linear_closed_loop, Controller, Output};
/// use suspension::lqr::design;
/// use suspension::params::Study;
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// // A configuration file's text (the library reads no file); the keys it leaves out
/// // keep the values of the thesis-rig preset.
/// let toml = "[road]\namplitude = 0.0041\n\n[hydraulic]\nflow_coefficient = 3.0e-5\n";
/// let loaded = Study::from_toml_str(toml)?;
/// // Raise the spool flow coefficient fifty-fold: Csp·Kf from 3e−9 to 150e−9.
/// let stiff = loaded.with("hydraulic.flow_coefficient", 1.5e-3)?;
///
/// let frequencies_hz = [2.0, 3.4, 8.0];
/// let sweep = |study: &Study| -> Result<_, Box<dyn std::error::Error>> {
///     let report = design(study)?;
///     let law = desired_force(Controller::SubOptimal, study, &report)?;
///     let points = hydraulic_frequency_response(
///         study,
///         law,
///         &frequencies_hz,
///         &RunSettings::DEFAULT,
///         &PeriodicOptions::DEFAULT,
///         1,
///         |_, _| {},
///     )?;
///     // Independent route: the same law through an ideal actuator, exactly.
///     let ideal = linear_closed_loop(Controller::SubOptimal, study, &report)?;
///     let mut rows = Vec::new();
///     for p in points {
///         let h = transfer_at(&ideal, p.frequency_hz, Output::BodyDisplacement)?;
///         rows.push((p.frequency_hz, p.body_db, magnitude_db(h)));
///     }
///     Ok(rows)
/// };
///
/// // The rig as the thesis simulates it locks up near 3.4 Hz (docs/model.md section 2.5): the
/// // body moves far more than through an ideal actuator (measured: 13 dB more).
/// let (_, body_db, ideal_db) = sweep(&loaded)?[1];
/// assert!(body_db > ideal_db + 10.0);
///
/// // The stiff force loop tracks the ideal law within 0.75 dB from 1 to 15 Hz (docs/model.md chapter 2
/// // section 2.5; the gap is the loop's finite bandwidth, measured at most 0.5 dB here).
/// for (f_hz, body_db, ideal_db) in sweep(&stiff)? {
///     assert!((body_db - ideal_db).abs() < 0.75, "{f_hz} Hz");
/// }
/// # Ok(())
/// # }
/// ```
pub fn hydraulic_frequency_response<P>(
    study: &Study,
    law: DesiredForce,
    frequencies_hz: &[f64],
    settings: &RunSettings,
    periodic: &PeriodicOptions,
    threads: usize,
    progress: P,
) -> Result<Vec<HydraulicPoint>, AnalysisError>
where
    P: FnMut(usize, usize) + Send,
{
    study.road.validate("road")?;
    let amplitude = study.road.amplitude;
    let Some(&first) = frequencies_hz.first() else {
        return Ok(Vec::new());
    };
    // The model at rest is the same for every frequency (x0(0) = 0): one plan and one
    // linearisation serve the whole sweep.
    let road = RoadInput::sine(amplitude, first)?;
    let model = HydraulicModel::from_study(study, law, road)?;
    let rest = model.initial_state_sine();
    let plan = plan_integrator(&model, &rest, settings)?;
    // The sine steady state self-centres the mean chamber pressure to about (Ps + Pe)/2
    // (docs/model.md section 2.3); that neutral mode is slow, so start the periodic guess there.
    let mut centred = rest.clone();
    let mean = 0.5 * (study.actuator.supply_pressure + study.actuator.return_pressure);
    centred[StateLayout::PY] = mean;
    centred[StateLayout::PZ] = mean;
    let linear = LinearStart::new(&model, &centred, amplitude);
    let results = parallel_map(
        frequencies_hz,
        threads,
        |_, &f| {
            let start = linear
                .as_ref()
                .and_then(|l| l.state_at(&model, f))
                .unwrap_or_else(|| rest.clone());
            sine_point(study, law, amplitude, f, &start, &plan, settings, periodic)
        },
        progress,
    );
    results.into_iter().collect()
}

/// The periodic solution of the model linearised about a rest state under
/// x0 = X0 sin(2π f t): its state at t = 0 is `rest + Im((jωI − A)⁻¹ b X0)`, with A the
/// analytic Jacobian and b = ∂f/∂x0 by a forward difference in the road height (the model
/// is affine in x0 away from the clamps). Starting there, the remaining transient is only
/// the nonlinear model's departure from its linearisation, so the run becomes periodic in
/// fewer periods than from rest (where the position filter's pole at −0.5 /s must decay).
/// The steady state reached does not depend on the start.
struct LinearStart {
    rest: Vec<f64>,
    a: nalgebra::DMatrix<f64>,
    b: Vec<f64>,
}

impl LinearStart {
    fn new(model: &HydraulicModel, rest: &[f64], amplitude: f64) -> Option<Self> {
        use crate::ode::OdeSystem;
        let lin = model.linearise(0.0, rest).ok()?;
        let n = rest.len();
        let eps = 1e-7;
        let mut flat = model.clone();
        flat.set_road(RoadInput::flat());
        let mut lifted = model.clone();
        lifted.set_road(RoadInput::step(eps, 0.0).ok()?);
        let (mut f0, mut f1) = (vec![0.0; n], vec![0.0; n]);
        flat.derivative(0.0, rest, &mut f0);
        lifted.derivative(0.0, rest, &mut f1);
        let b: Vec<f64> = (0..n).map(|i| (f1[i] - f0[i]) / eps * amplitude).collect();
        b.iter().all(|v| v.is_finite()).then(|| Self {
            rest: rest.to_vec(),
            a: lin.state_matrix,
            b,
        })
    }

    fn state_at(&self, model: &HydraulicModel, f: f64) -> Option<Vec<f64>> {
        use nalgebra::{Complex, DMatrix, DVector};
        let n = self.rest.len();
        let w = 2.0 * std::f64::consts::PI * f;
        let m = DMatrix::from_fn(n, n, |i, j| {
            let d = if i == j {
                Complex::new(0.0, w)
            } else {
                Complex::new(0.0, 0.0)
            };
            d - Complex::new(self.a[(i, j)], 0.0)
        });
        let b = DVector::from_iterator(n, self.b.iter().map(|v| Complex::new(*v, 0.0)));
        let z = m.lu().solve(&b)?;
        let x: Vec<f64> = (0..n).map(|i| self.rest[i] + z[i].im).collect();
        (x.iter().all(|v| v.is_finite()) && model.check_state(0.0, &x).is_ok()).then_some(x)
    }
}

/// Outputs evaluated per period for the spool statistics (the fraction's resolution).
const SPOOL_PROBES_PER_PERIOD: usize = 64;

#[allow(clippy::too_many_arguments)]
fn sine_point(
    study: &Study,
    law: DesiredForce,
    amplitude: f64,
    f: f64,
    x0: &[f64],
    plan: &IntegratorPlan,
    settings: &RunSettings,
    periodic: &PeriodicOptions,
) -> Result<HydraulicPoint, AnalysisError> {
    let road = RoadInput::sine(amplitude, f)?;
    let mut model = HydraulicModel::from_study(study, law, road)?;
    let probe = model.clone();
    let signals = [
        PeriodicSignal {
            position_index: StateLayout::X1,
            velocity_index: StateLayout::X3,
        },
        PeriodicSignal {
            position_index: StateLayout::X2,
            velocity_index: StateLayout::X4,
        },
    ];
    // With RK4, one sample per step (at least the requested samples per period), so that
    // no sample interval is split into shorter steps than the plan's.
    let mut periodic = *periodic;
    if let Some(h) = plan.rk4_step_s {
        let per_period = (1.0 / (f * h)).ceil();
        if per_period.is_finite() && per_period > periodic.samples_per_period as f64 {
            periodic.samples_per_period = per_period.min(1e7) as usize;
        }
    }
    let stride = (periodic.samples_per_period / SPOOL_PROBES_PER_PERIOD).max(1);
    // The spool statistics and the state checks of the last period seen. While shooting,
    // a state check that fails in one Newton iterate's period is that iterate's, not the
    // orbit's: it is forgotten when the next period starts (and the iteration gives up
    // on an iterate the model cannot integrate).
    struct Probe {
        current: usize,
        count: usize,
        saturated: usize,
        peak_spool: f64,
        sample: usize,
        failure: Option<AnalysisError>,
        forget_failures: bool,
    }
    let mut st = Probe {
        current: usize::MAX,
        count: 0,
        saturated: 0,
        peak_spool: 0.0,
        sample: 0,
        failure: None,
        forget_failures: true,
    };
    let on_sample = |st: &mut Probe, k: usize, t: f64, x: &[f64]| {
        if k != st.current {
            st.current = k;
            st.count = 0;
            st.saturated = 0;
            st.peak_spool = 0.0;
            st.sample = 0;
            if st.forget_failures {
                st.failure = None;
            }
        }
        st.sample += 1;
        if !st.sample.is_multiple_of(stride) {
            return;
        }
        if let Err(e) = probe.check_state(t, x) {
            if st.failure.is_none() {
                st.failure = Some(e.into());
            }
            return;
        }
        match probe.outputs(t, x) {
            Ok(o) => {
                st.count += 1;
                st.saturated += usize::from(o.spool_saturated);
                st.peak_spool = st.peak_spool.max(o.spool_m.abs());
            }
            Err(e) => {
                if st.failure.is_none() {
                    st.failure = Some(e.into());
                }
            }
        }
    };
    // Shooting first (RK4 plans: the sensitivities share RK4's discrete map; stiff plans:
    // RODAS4 with its own sensitivities; a constant supply: shooting needs a model
    // periodic at the road's period), then, if it gives up, integration until periodic
    // from the best start it found.
    let mut start = x0.to_vec();
    let (mut shooting_periods, mut shooting_evaluations) = (0usize, 0usize);
    let mut shot: Option<PeriodicResponse> = None;
    let integrator = match (plan.kind, plan.rk4_step_s) {
        (IntegratorKind::Rk4, Some(h)) => Some(ShootingIntegrator::Rk4 { step_s: h }),
        (IntegratorKind::Stiff, _) => Some(ShootingIntegrator::Rodas4 {
            options: adaptive_options(settings),
            absolute_tolerances: Some(absolute_tolerances(&model, settings.relative_tolerance)),
            max_steps_per_run: settings.max_steps_per_run,
        }),
        _ => None,
    };
    if let (true, true, Some(integrator)) =
        (periodic.shooting, model.has_constant_supply(), integrator)
    {
        let outcome = shoot_to_periodic(
            &mut model,
            &integrator,
            x0,
            f,
            &signals,
            &periodic,
            &ShootingOptions::for_run(&periodic),
            |k, t, x| on_sample(&mut st, k, t, x),
        )?;
        match outcome {
            Shooting::Converged(r) if st.failure.is_none() => shot = Some(r),
            Shooting::Converged(r) => {
                shooting_periods = r.periods;
                shooting_evaluations = r.shooting.as_ref().map_or(0, |s| s.function_evaluations);
                start = r.final_state;
            }
            Shooting::GaveUp {
                best_state,
                periods,
                function_evaluations,
                ..
            } => {
                shooting_periods = periods;
                shooting_evaluations = function_evaluations;
                start = best_state;
            }
        }
    }
    let (r, evaluations) = match shot {
        Some(r) => {
            let evaluations = r.shooting.as_ref().map_or(0, |s| s.function_evaluations);
            (r, evaluations)
        }
        None => {
            st.failure = None;
            st.current = usize::MAX;
            st.forget_failures = false;
            let mut prop = ModelPropagator::new(&mut model, plan, settings)?;
            let r =
                run_propagator_to_periodic(&mut prop, &start, f, &signals, &periodic, |k, t, x| {
                    on_sample(&mut st, k, t, x)
                });
            if let Some(e) = st.failure.take() {
                return Err(e);
            }
            let mut r = r?;
            r.periods += shooting_periods;
            (
                r,
                shooting_evaluations + prop.statistics().function_evaluations,
            )
        }
    };
    let (count, saturated, peak_spool) = (st.count, st.saturated, st.peak_spool);
    let scale = 2.0 * amplitude;
    Ok(HydraulicPoint {
        frequency_hz: f,
        axle_db: 20.0 * (r.peak_to_peak[0] / scale).log10(),
        body_db: 20.0 * (r.peak_to_peak[1] / scale).log10(),
        spool_saturated_fraction: if count > 0 {
            saturated as f64 / count as f64
        } else {
            0.0
        },
        peak_spool_m: peak_spool,
        periods: r.periods,
        plan_kind: plan.kind,
        function_evaluations: evaluations,
        shooting: r.shooting,
    })
}
