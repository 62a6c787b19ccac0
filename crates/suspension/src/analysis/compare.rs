//! One row of ride metrics per controller on one ISO 8608 road at one speed.
//!
//! Linear laws get the exact values of [`stochastic_metrics`] on the white road velocity of
//! the road (q = 2π² n0² Gd(n0) V, docs/model.md section 3.2). Nonlinear (semi-active) laws, and
//! linear ones when asked, are simulated on a seeded white-velocity road of the same q, so
//! that both routes describe the same random road; their rows carry the record length and
//! the seed, and the vibration dose value of the record.

use super::closed_loop::{Controller, LinearClosedLoop, Output};
use super::stochastic::{
    metrics_from_signals, stochastic_metrics, RideAccumulator, RideMetrics, RideSample, RideSignals,
};
use super::time::{time_response, Interpolation, RoadInput, TimeResponse};
use super::{linear_closed_loop, AnalysisError, STANDARD_GRAVITY};
use crate::baseline::semi_active::{
    simulate_semi_active, simulate_semi_active_each, Integrator, RoadInterpolation, SampledRoad,
    SemiActiveKind, SemiActiveSkyhook,
};
use crate::lqr::DesignReport;
use crate::params::{ParameterError, Study};
use crate::road::{white_velocity_road, IsoRoad, RoadSeries, SynthesisSettings};

/// How a simulated row is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct SimulationSettings {
    /// Length of the simulated record (s).
    pub duration_s: f64,
    /// Sample interval (s).
    pub time_step_s: f64,
    /// Seed of the road.
    pub seed: u64,
    /// Start transient left out of the averages (s).
    pub warm_up_s: f64,
}

impl SimulationSettings {
    /// 200 s at 1 kHz after a 5 s warm-up, seed 1. On the thesis rig the RMS values then
    /// scatter by 1–3 % between seeds (one standard deviation; measured for the passive
    /// car against its exact values: 1 % for a_w, 2 % for the travel).
    pub const DEFAULT: Self = Self {
        duration_s: 200.0,
        time_step_s: 1e-3,
        seed: 1,
        warm_up_s: 5.0,
    };

    fn validate(&self) -> Result<(), AnalysisError> {
        let positive = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ParameterError::new(key, v, "s", "a finite number > 0 s"))
            }
        };
        positive("simulation.duration", self.duration_s)?;
        positive("simulation.time_step", self.time_step_s)?;
        if !(self.warm_up_s >= 0.0 && self.warm_up_s < self.duration_s) {
            return Err(ParameterError::new(
                "simulation.warm_up",
                self.warm_up_s,
                "s",
                format!("a number ≥ 0 s and < the duration {} s", self.duration_s),
            )
            .into());
        }
        Ok(())
    }
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The road and how to compare on it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ComparisonSettings {
    /// The road roughness.
    pub road: IsoRoad,
    /// Vehicle speed (m/s).
    pub speed_m_per_s: f64,
    /// Simulation of the nonlinear laws.
    pub simulation: SimulationSettings,
    /// Also simulate the linear laws (for the vibration dose value and as a check).
    pub simulate_linear: bool,
}

/// Where a row's values come from.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(tag = "method", rename_all = "snake_case"))]
pub enum MetricsSource {
    /// Exact, from the Lyapunov equation.
    Exact,
    /// Estimated from a simulated record.
    Simulated {
        /// Record length (s), warm-up excluded.
        duration_s: f64,
        /// Road seed.
        seed: u64,
    },
}

/// One controller's metrics.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ComparisonRow {
    /// The controller.
    pub controller: Controller,
    /// Its metrics.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub metrics: RideMetrics,
    /// How they were computed.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub source: MetricsSource,
}

/// The semi-active law of `controller` from the study's baseline settings.
pub fn semi_active_law(controller: Controller, study: &Study) -> Option<SemiActiveSkyhook> {
    let kind = match controller {
        Controller::SemiActiveSkyhook => SemiActiveKind::OnOff,
        Controller::SemiActiveClipped => SemiActiveKind::Clipped,
        _ => return None,
    };
    let b = &study.baselines;
    Some(SemiActiveSkyhook::with_vehicle_spring(
        &study.vehicle,
        kind,
        b.sky_damping,
        b.semi_active_min_damping,
        b.semi_active_max_damping,
    ))
}

/// Owned ride signals of a simulation.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct SimulatedSignals {
    /// Sample interval (s).
    pub time_step_s: f64,
    /// Body acceleration (m/s²).
    pub body_acceleration: Vec<f64>,
    /// Suspension travel x1 − x2 (m).
    pub suspension_travel: Vec<f64>,
    /// Tyre deflection x1 − x0 (m).
    pub tyre_deflection: Vec<f64>,
    /// Tyre load ratio (1).
    pub tyre_load_ratio: Vec<f64>,
    /// Actuator (or controllable damper) force (N).
    pub actuator_force: Vec<f64>,
    /// Relative velocity x4 − x3 (m/s).
    pub relative_velocity: Vec<f64>,
}

impl SimulatedSignals {
    /// Borrowed view for [`metrics_from_signals`].
    pub fn view(&self) -> RideSignals<'_> {
        RideSignals {
            time_step_s: self.time_step_s,
            body_acceleration: &self.body_acceleration,
            suspension_travel: &self.suspension_travel,
            tyre_deflection: &self.tyre_deflection,
            tyre_load_ratio: &self.tyre_load_ratio,
            actuator_force: &self.actuator_force,
            relative_velocity: &self.relative_velocity,
        }
    }
}

/// The signals of a linear loop on a sampled road (exact discretisation, the road linear
/// between samples), from rest on the road's initial height.
pub fn linear_signals(
    closed_loop: &LinearClosedLoop,
    road: &RoadSeries,
) -> Result<SimulatedSignals, AnalysisError> {
    let outputs = [
        Output::BodyAcceleration,
        Output::SuspensionTravel,
        Output::TyreDeflection,
        Output::TyreLoadRatio,
        Output::ActuatorForce,
        Output::RelativeVelocity,
    ];
    let r = time_response(
        closed_loop,
        &RoadInput::Sampled {
            displacement_m: &road.displacement_m,
            interpolation: Interpolation::Linear,
        },
        road.time_step_s,
        0.0,
        None,
        &outputs,
    )?;
    let mut v = r.values.into_iter();
    let mut next = || v.next().unwrap_or_default();
    Ok(SimulatedSignals {
        time_step_s: road.time_step_s,
        body_acceleration: next(),
        suspension_travel: next(),
        tyre_deflection: next(),
        tyre_load_ratio: next(),
        actuator_force: next(),
        relative_velocity: next(),
    })
}

/// The response of a semi-active law on a sampled road (m, at `time_step_s`), as every
/// output of [`Output::ALL`], from `initial_state` = [x1 (m), x2 (m), x3 (m/s), x4 (m/s)]
/// or, when `None`, from rest at the height of the first sample (a step of the road at
/// t = 0 is a held road with every sample at the step height and `Some([0.0; 4])`). The
/// actuator force is the controllable damper's force c (x3 − x4).
pub fn semi_active_time_response(
    study: &Study,
    law: &SemiActiveSkyhook,
    road_m: &[f64],
    time_step_s: f64,
    interpolation: RoadInterpolation,
    integrator: Integrator,
    initial_state: Option<[f64; 4]>,
) -> Result<TimeResponse, AnalysisError> {
    let v = &study.vehicle;
    let x0 = road_m.first().copied().unwrap_or(0.0);
    let initial_state = initial_state.unwrap_or([x0, x0, 0.0, 0.0]);
    let r = simulate_semi_active(
        v,
        law,
        &SampledRoad {
            time_step_s,
            displacement_m: road_m,
            interpolation,
        },
        integrator,
        initial_state,
    )?;
    let load = -v.tyre_stiffness / (STANDARD_GRAVITY * (v.axle_mass + v.body_mass));
    let n = r.time_s.len();
    let tyre: Vec<f64> = (0..n)
        .map(|k| r.axle_displacement_m[k] - r.road_displacement_m[k])
        .collect();
    let values = Output::ALL
        .iter()
        .map(|o| match o {
            Output::BodyDisplacement => r.body_displacement_m.clone(),
            Output::AxleDisplacement => r.axle_displacement_m.clone(),
            Output::BodyAcceleration => r.body_acceleration_m_per_s2.clone(),
            Output::SuspensionTravel => (0..n)
                .map(|k| r.axle_displacement_m[k] - r.body_displacement_m[k])
                .collect(),
            Output::TyreDeflection => tyre.clone(),
            Output::TyreLoadRatio => tyre.iter().map(|d| load * d).collect(),
            Output::ActuatorForce => r.damper_force_n.clone(),
            Output::RelativeVelocity => (0..n)
                .map(|k| r.body_velocity_m_per_s[k] - r.axle_velocity_m_per_s[k])
                .collect(),
            Output::AxleVelocity => r.axle_velocity_m_per_s.clone(),
            Output::BodyVelocity => r.body_velocity_m_per_s.clone(),
        })
        .collect();
    Ok(TimeResponse {
        time_s: r.time_s,
        road_m: r.road_displacement_m,
        outputs: Output::ALL.to_vec(),
        values,
    })
}

/// The signals of a semi-active law on a sampled road (the road linear between samples),
/// from rest on the road's initial height.
pub fn semi_active_signals(
    study: &Study,
    law: &SemiActiveSkyhook,
    road: &RoadSeries,
    integrator: Integrator,
) -> Result<SimulatedSignals, AnalysisError> {
    let r = semi_active_time_response(
        study,
        law,
        &road.displacement_m,
        road.time_step_s,
        RoadInterpolation::Linear,
        integrator,
        None,
    )?;
    let take = |o: Output| r.of(o).map(<[f64]>::to_vec).unwrap_or_default();
    Ok(SimulatedSignals {
        time_step_s: road.time_step_s,
        body_acceleration: take(Output::BodyAcceleration),
        suspension_travel: take(Output::SuspensionTravel),
        tyre_deflection: take(Output::TyreDeflection),
        tyre_load_ratio: take(Output::TyreLoadRatio),
        actuator_force: take(Output::ActuatorForce),
        relative_velocity: take(Output::RelativeVelocity),
    })
}

/// The ride metrics of a semi-active law on a sampled road, reduced while it is simulated
/// (the same model and integrator as [`semi_active_signals`], without storing the record).
pub fn semi_active_metrics(
    study: &Study,
    law: &SemiActiveSkyhook,
    road: &RoadSeries,
    integrator: Integrator,
    warm_up: usize,
) -> Result<RideMetrics, AnalysisError> {
    let v = &study.vehicle;
    let load = -v.tyre_stiffness / (STANDARD_GRAVITY * (v.axle_mass + v.body_mass));
    let x0 = road.displacement_m.first().copied().unwrap_or(0.0);
    let mut acc = RideAccumulator::new(road.time_step_s, warm_up)?;
    simulate_semi_active_each(
        v,
        law,
        &SampledRoad {
            time_step_s: road.time_step_s,
            displacement_m: &road.displacement_m,
            interpolation: RoadInterpolation::Linear,
        },
        integrator,
        [x0, x0, 0.0, 0.0],
        |s| {
            let tyre = s.axle_displacement_m - s.road_displacement_m;
            acc.push(&RideSample {
                body_acceleration: s.body_acceleration_m_per_s2,
                suspension_travel: s.axle_displacement_m - s.body_displacement_m,
                tyre_deflection: tyre,
                tyre_load_ratio: load * tyre,
                actuator_force: s.damper_force_n,
                relative_velocity: s.body_velocity_m_per_s - s.axle_velocity_m_per_s,
            })
        },
    )?;
    acc.finish()
}

/// The default integrator of the semi-active simulations: classical RK4 with two
/// substeps per road sample (at 1 kHz the fastest mode, ≈ 120 rad/s, has h|λ| ≈ 0.06).
pub const SEMI_ACTIVE_INTEGRATOR: Integrator = Integrator::FixedStep {
    substeps_per_sample: 2,
};

/// The metrics of a loop whose every signal is √`intensity_ratio` times as large: each
/// RMS value and the vibration dose value times √r, the mean powers (second moments)
/// times r, the comfort reaction read again at the scaled a_w. `intensity_ratio` must be
/// finite and > 0 (a zero, negative or non-finite ratio gives non-finite or meaningless
/// values; [`rescaled_rows`] checks it).
pub fn scale_metrics(metrics: &RideMetrics, intensity_ratio: f64) -> RideMetrics {
    let r = intensity_ratio.sqrt();
    let aw = metrics.weighted_acceleration_rms * r;
    RideMetrics {
        body_acceleration_rms: metrics.body_acceleration_rms * r,
        weighted_acceleration_rms: aw,
        comfort: crate::comfort::comfort_label(aw).unwrap_or_default(),
        suspension_travel_rms: metrics.suspension_travel_rms * r,
        tyre_deflection_rms: metrics.tyre_deflection_rms * r,
        tyre_load_ratio_rms: metrics.tyre_load_ratio_rms * r,
        force_rms: metrics.force_rms * r,
        power_mean: metrics.power_mean * intensity_ratio,
        power_abs_mean: metrics.power_abs_mean * intensity_ratio,
        vibration_dose_value: metrics.vibration_dose_value.map(|v| v * r),
    }
}

/// The rows [`compare`] gives on a road of `intensity_ratio` times the intensity of the
/// road `rows` were computed on, at the same speed and with the same simulation settings,
/// from those rows: exact, not an approximation.
///
/// - A linear law's exact row: q enters the Lyapunov equation only as a factor of its
///   right-hand side, so the covariance scales with q and every RMS value with √q.
/// - A simulated row: the white-velocity road of intensity r q with the same seed is
///   √r times the road of intensity q, sample by sample ([`white_velocity_road`] draws
///   σ = √(q/Δt) times the same normal numbers). A linear loop's response then scales by
///   √r; so does a semi-active law's, which is positively homogeneous of degree one: its
///   damping depends on the velocities only through their ratio (on–off: the sign of
///   x4 (x4 − x3); clipped: c_sky x4 / (x4 − x3)), so the state (x, α x) of the scaled
///   road is α times the state of the other at every RK4 stage.
///
/// Where √r is a power of two, as between ISO 8608 classes (each Gd(n0) four times the
/// one before), every operation of the solve or the simulation scales exactly in binary
/// floating point and the rows equal those of a direct run bit for bit (the vibration
/// dose value, a fourth root, to rounding); otherwise to rounding.
///
/// # Errors
/// A ratio that is not finite and > 0.
pub fn rescaled_rows(
    rows: &[ComparisonRow],
    intensity_ratio: f64,
) -> Result<Vec<ComparisonRow>, AnalysisError> {
    if !(intensity_ratio.is_finite() && intensity_ratio > 0.0) {
        return Err(ParameterError::new(
            "road intensity ratio",
            intensity_ratio,
            "",
            "a finite number > 0",
        )
        .into());
    }
    Ok(rows
        .iter()
        .map(|row| ComparisonRow {
            controller: row.controller,
            metrics: scale_metrics(&row.metrics, intensity_ratio),
            source: row.source,
        })
        .collect())
}

/// Metrics of every controller in `controllers` on the road of `settings`.
///
/// ```
/// use suspension::analysis::compare::{
///     compare, ComparisonSettings, MetricsSource, SimulationSettings,
/// };
/// use suspension::analysis::Controller;
/// use suspension::lqr::design;
/// use suspension::params::Study;
/// use suspension::road::{IsoRoad, RoadClass};
///
/// let study = Study::THESIS_RIG;
/// let report = design(&study).unwrap();
/// let on = |class| ComparisonSettings {
///     road: IsoRoad::from_class(class),
///     speed_m_per_s: 20.0,
///     simulation: SimulationSettings::DEFAULT,
///     simulate_linear: false,
/// };
/// let controllers = [Controller::Passive, Controller::Optimal];
/// let c = compare(&study, &report, &controllers, &on(RoadClass::C)).unwrap();
/// let d = compare(&study, &report, &controllers, &on(RoadClass::D)).unwrap();
///
/// // Linear laws get exact values (one Lyapunov solve each), no simulation.
/// assert!(c.iter().all(|row| row.source == MetricsSource::Exact));
/// // The optimal law rides better than the passive car: lower ISO 2631-1 a_w
/// // (measured 1.18 against 1.73 m/s²).
/// assert!(c[1].metrics.weighted_acceleration_rms < c[0].metrics.weighted_acceleration_rms);
///
/// // Independent check of the scaling: class D has four times the PSD of class C
/// // (ISO 8608 table 1), and an RMS value of a linear loop scales with the square root
/// // of the road intensity, so every RMS doubles, to rounding.
/// for (rc, rd) in c.iter().zip(&d) {
///     let ratio = rd.metrics.weighted_acceleration_rms / rc.metrics.weighted_acceleration_rms;
///     assert!((ratio - 2.0).abs() < 1e-12);
///     let ratio = rd.metrics.suspension_travel_rms / rc.metrics.suspension_travel_rms;
///     assert!((ratio - 2.0).abs() < 1e-12);
/// }
/// ```
pub fn compare(
    study: &Study,
    report: &DesignReport,
    controllers: &[Controller],
    settings: &ComparisonSettings,
) -> Result<Vec<ComparisonRow>, AnalysisError> {
    settings.simulation.validate()?;
    let q = settings.road.velocity_intensity(settings.speed_m_per_s)?;
    let sim = &settings.simulation;
    let needs_road = settings.simulate_linear || controllers.iter().any(|c| c.is_nonlinear());
    let road = if needs_road {
        Some(white_velocity_road(
            q,
            &SynthesisSettings {
                speed_m_per_s: settings.speed_m_per_s,
                duration_s: sim.duration_s + sim.warm_up_s,
                time_step_s: sim.time_step_s,
                seed: sim.seed,
            },
        )?)
    } else {
        None
    };
    let warm_up = (sim.warm_up_s / sim.time_step_s).round() as usize;
    let simulated = MetricsSource::Simulated {
        duration_s: sim.duration_s,
        seed: sim.seed,
    };
    let mut rows = Vec::with_capacity(controllers.len());
    for &controller in controllers {
        let (metrics, source) = match (semi_active_law(controller, study), &road) {
            (Some(law), Some(road)) => (
                semi_active_metrics(study, &law, road, SEMI_ACTIVE_INTEGRATOR, warm_up)?,
                simulated,
            ),
            _ => {
                let l = linear_closed_loop(controller, study, report)?;
                match (&road, settings.simulate_linear) {
                    (Some(road), true) => {
                        let s = linear_signals(&l, road)?;
                        (metrics_from_signals(&s.view(), warm_up)?, simulated)
                    }
                    _ => (stochastic_metrics(&l, q)?, MetricsSource::Exact),
                }
            }
        };
        rows.push(ComparisonRow {
            controller,
            metrics,
            source,
        });
    }
    Ok(rows)
}
