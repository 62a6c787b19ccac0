//! Semi-active skyhook suspensions on the quarter car (docs/model.md section 3.5): a passive
//! spring ks and a controllable damper c(t) ∈ [c_min, c_max] between the masses. Source
//! of the laws: S. M. Savaresi, C. Poussot-Vassal, C. Spelta, O. Sename, L. Dugard,
//! *Semi-Active Suspension Control Design for Vehicles*, Butterworth-Heinemann 2010,
//! p. 107 ff. (the skyhook family).
//!
//! # Model (physical coordinates, docs/model.md section 1.1)
//!
//! x1 axle, x2 body (m, upward from static equilibrium), x3 = x1', x4 = x2' (m/s), road
//! x0 (m):
//!
//! ```text
//!     M1 x1'' = λ (x0 − x1) − u
//!     M2 x2'' = u
//!     u       = ks (x1 − x2) + c(t) (x3 − x4)
//! ```
//!
//! u is the whole force between the masses (positive pushes the body up and the axle
//! down); F_d = c (x3 − x4) is the controllable damper's force. The damper can only
//! dissipate: c ≥ 0, so the power it delivers to the masses,
//! F_d x4 − F_d x3 = −c (x3 − x4)², is never positive.
//!
//! # Laws
//!
//! The ideal (active) skyhook force on the body is −c_sky x4. A damper can produce it only
//! when it opposes the relative velocity x4 − x3, i.e. when x4 (x4 − x3) ≥ 0.
//!
//! ```text
//!     on–off:   c = c_max  if x4 (x4 − x3) ≥ 0,  else c_min
//!     clipped:  c = clamp( c_sky x4 / (x4 − x3), c_min, c_max )
//! ```
//!
//! The clipped law gives F_d = −c (x4 − x3) = −c_sky x4, the ideal skyhook force, whenever
//! that force is realisable (x4 (x4 − x3) ≥ 0 and the required damping is within
//! [c_min, c_max]), and the nearest realisable damping otherwise. At x4 = x3 the ratio is
//! undefined and F_d = 0 whatever c is; both laws then take the on–off value c_max (no
//! division is done).
//!
//! # Simulation
//!
//! [`simulate_semi_active`] integrates the model over a sampled road ([`SampledRoad`]).
//! Every road sample is a breakpoint of the input (its slope changes for
//! [`RoadInterpolation::Linear`], its value for [`RoadInterpolation::Hold`]): the
//! integrator stops exactly at each sample and restarts there, so no step crosses one.
//! The damping is updated according to [`SwitchingUpdate`]:
//!
//! - [`SwitchingUpdate::EverySample`] (default): the controller evaluates its law from
//!   the state at each sample and holds c until the next one (sample-and-hold, a real
//!   controller whose update rate is the road's sample rate). The right-hand side is
//!   then smooth within each sample interval, so both integrators keep their order.
//! - [`SwitchingUpdate::Continuous`]: c is evaluated from the state at every evaluation
//!   of the right-hand side (the idealised law). The clipped law is then continuous in
//!   the state with a kink where it saturates: the fixed-step integrator loses some
//!   order there, and the adaptive one copes by rejecting and shortening steps near the
//!   kink. The on–off law is discontinuous across x4 (x4 − x3) = 0, and on x4 = 0 it can
//!   have a sliding regime (a Filippov solution, in which the exact law switches
//!   infinitely fast and holds x4 ≈ 0). A fixed-step integrator then chatters at its
//!   step rate: displacements still converge (at first order), but the acceleration and
//!   damping reported at a sample belong to one side of the switch. The adaptive
//!   integrator cannot accept a step across a sliding surface. Its step shrinks until
//!   `max_steps` is spent or the step falls below its minimum, and that is returned as a
//!   [`SimulationError::Integration`] error naming the time (no event location or
//!   sliding-mode handling is done). Use `EverySample` for the on–off law with the
//!   adaptive integrator.

use crate::ode::{
    AdaptiveOptions, DormandPrince, FixedStepRk4, IntegrationStatistics, OdeError, OdeSystem,
    Stepper,
};
use crate::params::{require_non_negative, require_positive, ParameterError};
use crate::quarter_car::QuarterCar;

/// Which skyhook approximation the damper follows (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SemiActiveKind {
    /// c = c_max if x4 (x4 − x3) ≥ 0, else c_min.
    OnOff,
    /// c = clamp(c_sky x4 / (x4 − x3), c_min, c_max).
    Clipped,
}

/// When the controller re-evaluates its damping (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SwitchingUpdate {
    /// From the state at each road sample, held until the next sample.
    #[default]
    EverySample,
    /// From the current state at every evaluation of the right-hand side (see the module
    /// documentation for the on–off law's sliding regime).
    Continuous,
}

/// A semi-active skyhook suspension: spring ks and a damper c ∈ [c_min, c_max] between
/// the masses, c chosen by the skyhook law `kind` (Savaresi et al. 2010, p. 107 ff.).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SemiActiveSkyhook {
    /// The law.
    pub kind: SemiActiveKind,
    /// When the damping is updated.
    pub update: SwitchingUpdate,
    /// ks, suspension spring stiffness (N/m, ≥ 0). This spring, not
    /// [`QuarterCar::spring_stiffness`], is the one simulated.
    pub spring_stiffness_n_per_m: f64,
    /// c_sky, damping of the ideal skyhook damper (N·s/m, ≥ 0; only the clipped law uses
    /// it).
    pub sky_damping_n_s_per_m: f64,
    /// c_min, the damper's softest setting (N·s/m, ≥ 0).
    pub min_damping_n_s_per_m: f64,
    /// c_max, the damper's hardest setting (N·s/m, ≥ c_min, finite).
    pub max_damping_n_s_per_m: f64,
}

impl SemiActiveSkyhook {
    /// A law whose spring is the vehicle's body spring
    /// ([`QuarterCar::spring_stiffness`], N/m), with damping settings in N·s/m.
    pub fn with_vehicle_spring(
        vehicle: &QuarterCar,
        kind: SemiActiveKind,
        sky_damping_n_s_per_m: f64,
        min_damping_n_s_per_m: f64,
        max_damping_n_s_per_m: f64,
    ) -> Self {
        Self {
            kind,
            update: SwitchingUpdate::default(),
            spring_stiffness_n_per_m: vehicle.spring_stiffness,
            sky_damping_n_s_per_m,
            min_damping_n_s_per_m,
            max_damping_n_s_per_m,
        }
    }

    /// Check every value; `prefix` is the configuration section (e.g. `semi_active`), so
    /// the keys are `{prefix}.spring_stiffness`, `.sky_damping`, `.min_damping`,
    /// `.max_damping`. Requires finite values with ks, c_sky, c_min ≥ 0 and c_max ≥ c_min.
    pub fn validate(&self, prefix: &str) -> Result<(), ParameterError> {
        require_non_negative(
            &format!("{prefix}.spring_stiffness"),
            self.spring_stiffness_n_per_m,
            "N/m",
        )?;
        require_non_negative(
            &format!("{prefix}.sky_damping"),
            self.sky_damping_n_s_per_m,
            "N·s/m",
        )?;
        require_non_negative(
            &format!("{prefix}.min_damping"),
            self.min_damping_n_s_per_m,
            "N·s/m",
        )?;
        let max = self.max_damping_n_s_per_m;
        if !(max.is_finite() && max >= self.min_damping_n_s_per_m) {
            return Err(ParameterError::new(
                &format!("{prefix}.max_damping"),
                max,
                "N·s/m",
                format!(
                    "a finite number ≥ {prefix}.min_damping = {} N·s/m",
                    self.min_damping_n_s_per_m
                ),
            ));
        }
        Ok(())
    }

    /// The damping c (N·s/m) the law commands for axle velocity x3 and body velocity x4
    /// (m/s), module documentation. Always within [c_min, c_max] for a validated law
    /// (a non-finite input gives c_min); never panics.
    pub fn damping_n_s_per_m(&self, axle_velocity_m_per_s: f64, body_velocity_m_per_s: f64) -> f64 {
        let (x3, x4) = (axle_velocity_m_per_s, body_velocity_m_per_s);
        let (c_min, c_max) = (self.min_damping_n_s_per_m, self.max_damping_n_s_per_m);
        let relative = x4 - x3;
        match self.kind {
            SemiActiveKind::OnOff => {
                if x4 * relative >= 0.0 {
                    c_max
                } else {
                    c_min
                }
            }
            SemiActiveKind::Clipped => {
                if relative == 0.0 {
                    return c_max;
                }
                let required = self.sky_damping_n_s_per_m * (x4 / relative);
                // NaN (0 · ∞, or a non-finite input) fails the first test: c_min.
                if !(required >= c_min) {
                    c_min
                } else if required > c_max {
                    c_max
                } else {
                    required
                }
            }
        }
    }

    /// The damper force F_d = c (x3 − x4) (N, positive pushes the body up) with c from
    /// [`damping_n_s_per_m`](Self::damping_n_s_per_m).
    pub fn damper_force_n(&self, axle_velocity_m_per_s: f64, body_velocity_m_per_s: f64) -> f64 {
        self.damping_n_s_per_m(axle_velocity_m_per_s, body_velocity_m_per_s)
            * (axle_velocity_m_per_s - body_velocity_m_per_s)
    }
}

/// How the road displacement is defined between samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RoadInterpolation {
    /// x0 piecewise linear between samples (continuous; its slope changes at samples).
    #[default]
    Linear,
    /// x0 constant on each interval [t_k, t_k+1), equal to sample k (a step road).
    Hold,
}

/// A road profile sampled in time: sample k is x0(k Δt), k = 0..N−1, starting at t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledRoad<'a> {
    /// Δt, time between samples (s, > 0).
    pub time_step_s: f64,
    /// x0 at each sample (m, upward; finite).
    pub displacement_m: &'a [f64],
    /// The profile between samples.
    pub interpolation: RoadInterpolation,
}

impl SampledRoad<'_> {
    /// Time of the last sample, (N − 1) Δt (s); 0 for a road of one sample or none.
    pub fn duration_s(&self) -> f64 {
        self.displacement_m.len().saturating_sub(1) as f64 * self.time_step_s
    }

    /// x0(t) (m) for t (s) within [0, (N − 1) Δt], by the road's interpolation; `None`
    /// outside that interval or for an empty road.
    pub fn displacement_at_m(&self, t_s: f64) -> Option<f64> {
        let last = self.displacement_m.len().checked_sub(1)?;
        if !(t_s >= 0.0 && t_s <= self.duration_s()) {
            return None;
        }
        // floor of a value in [0, last] (up to rounding), so the conversion is in range.
        let segment = ((t_s / self.time_step_s).floor() as usize).min(last);
        Some(self.segment_displacement_m(segment, t_s))
    }

    /// x0(t) (m) by the formula of interval k = [k Δt, (k+1) Δt] (extended linearly
    /// beyond it for `Linear`; the last sample is held for k = N − 1).
    fn segment_displacement_m(&self, segment: usize, t_s: f64) -> f64 {
        let d = self.displacement_m;
        let start = d[segment];
        match (self.interpolation, d.get(segment + 1)) {
            (RoadInterpolation::Linear, Some(&end)) => {
                let t_k = segment as f64 * self.time_step_s;
                start + (end - start) * ((t_s - t_k) / self.time_step_s)
            }
            _ => start,
        }
    }
}

/// The integrator of [`simulate_semi_active`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical RK4 with `substeps_per_sample` (≥ 1) equal steps per road interval.
    FixedStep {
        /// Steps per road sample interval.
        substeps_per_sample: usize,
    },
    /// Adaptive Dormand–Prince 5(4), stopped and restarted at every road sample;
    /// `max_steps` applies to each sample interval.
    Adaptive(AdaptiveOptions),
}

/// The simulated response at every road sample time. All vectors have one entry per
/// road sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SemiActiveResponse {
    /// t_k = k Δt (s).
    pub time_s: Vec<f64>,
    /// x0, road displacement (m).
    pub road_displacement_m: Vec<f64>,
    /// x1, axle displacement (m).
    pub axle_displacement_m: Vec<f64>,
    /// x2, body displacement (m).
    pub body_displacement_m: Vec<f64>,
    /// x3, axle velocity (m/s).
    pub axle_velocity_m_per_s: Vec<f64>,
    /// x4, body velocity (m/s).
    pub body_velocity_m_per_s: Vec<f64>,
    /// x2'' = u / M2, body acceleration (m/s²), with the damping of the next column.
    pub body_acceleration_m_per_s2: Vec<f64>,
    /// F_d = c (x3 − x4), the controllable damper's ("actuator") force (N, positive
    /// pushes the body up).
    pub damper_force_n: Vec<f64>,
    /// u = ks (x1 − x2) + F_d, the whole force between the masses (N).
    pub total_force_n: Vec<f64>,
    /// c, the damping the law commands from this sample's state (N·s/m). With
    /// [`SwitchingUpdate::EverySample`] it is held until the next sample.
    pub damping_n_s_per_m: Vec<f64>,
    /// Work done by the integrator.
    pub statistics: IntegrationStatistics,
}

impl SemiActiveResponse {
    fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            time_s: v(),
            road_displacement_m: v(),
            axle_displacement_m: v(),
            body_displacement_m: v(),
            axle_velocity_m_per_s: v(),
            body_velocity_m_per_s: v(),
            body_acceleration_m_per_s2: v(),
            damper_force_n: v(),
            total_force_n: v(),
            damping_n_s_per_m: v(),
            statistics: IntegrationStatistics::default(),
        }
    }
}

/// Why a semi-active simulation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// A vehicle, law, road or integrator parameter is not usable.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The road has no samples.
    #[error("the road has no samples: at least one is needed")]
    EmptyRoad,
    /// A road sample is not finite.
    #[error("road sample {index} (t = {time_s} s) is {value_m} m: road samples must be finite")]
    NonFiniteRoadSample {
        /// Sample index.
        index: usize,
        /// Its time (s).
        time_s: f64,
        /// The offending value (m).
        value_m: f64,
    },
    /// A component of the initial state [x1, x2, x3, x4] is not finite.
    #[error(
        "initial state component {index} is {value} (m for x1, x2; m/s for x3, x4): it \
         must be finite"
    )]
    NonFiniteInitialState {
        /// Component index (0..4).
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The integration failed; the integrator's error names the time (for example, a
    /// diverging fixed-step solution or a step size that collapsed).
    #[error("the semi-active simulation failed: {0}")]
    Integration(#[from] OdeError),
    /// A reported quantity is not finite (the response overflowed).
    #[error("the {quantity} at t = {time_s} s is {value}: the simulation diverged")]
    NonFiniteResponse {
        /// Time of the sample (s).
        time_s: f64,
        /// Which output.
        quantity: &'static str,
        /// The offending value.
        value: f64,
    },
}

/// The quarter car with a semi-active suspension, over road interval `segment`.
struct SemiActiveModel<'a> {
    axle_mass_kg: f64,
    body_mass_kg: f64,
    tyre_stiffness_n_per_m: f64,
    law: SemiActiveSkyhook,
    road: SampledRoad<'a>,
    segment: usize,
    /// c held over the segment (N·s/m), used with `SwitchingUpdate::EverySample`.
    held_damping_n_s_per_m: f64,
}

impl OdeSystem for SemiActiveModel<'_> {
    fn dimension(&self) -> usize {
        4
    }

    /// [x1', x2', x3', x4'] = [x3, x4, (λ (x0 − x1) − u)/M1, u/M2].
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let x0 = self.road.segment_displacement_m(self.segment, t);
        let c = match self.law.update {
            SwitchingUpdate::EverySample => self.held_damping_n_s_per_m,
            SwitchingUpdate::Continuous => self.law.damping_n_s_per_m(x[2], x[3]),
        };
        let u = self.law.spring_stiffness_n_per_m * (x[0] - x[1]) + c * (x[2] - x[3]);
        dxdt[0] = x[2];
        dxdt[1] = x[3];
        dxdt[2] = (self.tyre_stiffness_n_per_m * (x0 - x[0]) - u) / self.axle_mass_kg;
        dxdt[3] = u / self.body_mass_kg;
    }
}

/// Simulate the quarter car `vehicle` (its masses and tyre stiffness; the spring is the
/// law's) with the semi-active suspension `law` over `road`, from `initial_state` =
/// [x1 (m), x2 (m), x3 (m/s), x4 (m/s)] at t = 0, and report the response at every road
/// sample (module documentation for the model, the laws and the switching update).
///
/// The integrator stops exactly at every road sample and restarts there
/// ([`Stepper::restart`]), so no step crosses an input breakpoint.
///
/// Errors: [`SimulationError::Parameter`] for an invalid vehicle (keys `vehicle.*`), law
/// (`semi_active.*`), road time step (`road.time_step`) or step count
/// (`integrator.substeps_per_sample`); [`SimulationError::EmptyRoad`],
/// [`SimulationError::NonFiniteRoadSample`], [`SimulationError::NonFiniteInitialState`]
/// for bad data; [`SimulationError::Integration`] (invalid adaptive options, or a
/// failure naming the time) and [`SimulationError::NonFiniteResponse`] when the
/// simulation diverges. No non-finite number is ever returned.
pub fn simulate_semi_active(
    vehicle: &QuarterCar,
    law: &SemiActiveSkyhook,
    road: &SampledRoad,
    integrator: Integrator,
    initial_state: [f64; 4],
) -> Result<SemiActiveResponse, SimulationError> {
    let mut response = SemiActiveResponse::with_capacity(road.displacement_m.len());
    response.statistics =
        simulate_semi_active_each(vehicle, law, road, integrator, initial_state, |s| {
            response.push(s)
        })?;
    Ok(response)
}

/// [`simulate_semi_active`] without storing the response: `on_sample` receives every
/// sample in time order (each finite), for callers that reduce the response on the fly
/// (a long random-road run). Returns the integrator's statistics; same errors.
pub fn simulate_semi_active_each<F: FnMut(&SemiActiveSample)>(
    vehicle: &QuarterCar,
    law: &SemiActiveSkyhook,
    road: &SampledRoad,
    integrator: Integrator,
    initial_state: [f64; 4],
    mut on_sample: F,
) -> Result<IntegrationStatistics, SimulationError> {
    let sink = &mut on_sample;
    vehicle.validate("vehicle")?;
    law.validate("semi_active")?;
    require_positive("road.time_step", road.time_step_s, "s")?;
    let samples = road.displacement_m.len();
    if samples == 0 {
        return Err(SimulationError::EmptyRoad);
    }
    if !road.duration_s().is_finite() {
        return Err(ParameterError::new(
            "road.time_step",
            road.time_step_s,
            "s",
            "a step whose road duration (samples − 1) · Δt is finite",
        )
        .into());
    }
    if let Some((index, &value_m)) = road
        .displacement_m
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
    {
        return Err(SimulationError::NonFiniteRoadSample {
            index,
            time_s: index as f64 * road.time_step_s,
            value_m,
        });
    }
    if let Some((index, &value)) = initial_state
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
    {
        return Err(SimulationError::NonFiniteInitialState { index, value });
    }
    let mut model = SemiActiveModel {
        axle_mass_kg: vehicle.axle_mass,
        body_mass_kg: vehicle.body_mass,
        tyre_stiffness_n_per_m: vehicle.tyre_stiffness,
        law: *law,
        road: *road,
        segment: 0,
        held_damping_n_s_per_m: law.min_damping_n_s_per_m,
    };
    match integrator {
        Integrator::FixedStep {
            substeps_per_sample,
        } => {
            if substeps_per_sample == 0 {
                return Err(ParameterError::new(
                    "integrator.substeps_per_sample",
                    0.0,
                    "",
                    "a whole number ≥ 1",
                )
                .into());
            }
            let step_s = road.time_step_s / substeps_per_sample as f64;
            let mut stepper = FixedStepRk4::new(4, step_s)?;
            if law.update == SwitchingUpdate::EverySample {
                // The same RK4 steps as the generic stepper, on fixed-size arrays.
                return run_rk4_held(&model, substeps_per_sample, initial_state, sink);
            }
            run(&mut stepper, &mut model, initial_state, sink)
        }
        Integrator::Adaptive(options) => {
            let mut stepper = DormandPrince::new(4, options)?;
            run(&mut stepper, &mut model, initial_state, sink)
        }
    }
}

/// The sample loop, for any stepper: at each sample record the response, set the
/// segment and the held damping, restart, integrate to the next sample.
fn run<St: Stepper, F: FnMut(&SemiActiveSample)>(
    stepper: &mut St,
    model: &mut SemiActiveModel,
    initial_state: [f64; 4],
    sink: &mut F,
) -> Result<IntegrationStatistics, SimulationError> {
    let road = model.road;
    let samples = road.displacement_m.len();
    stepper.reset(0.0, &initial_state)?;
    for k in 0..samples {
        let t_k = k as f64 * road.time_step_s;
        let x: [f64; 4] = match stepper.state() {
            &[x1, x2, x3, x4] => [x1, x2, x3, x4],
            other => {
                return Err(OdeError::DimensionMismatch {
                    what: "semi-active state",
                    expected: 4,
                    found: other.len(),
                }
                .into())
            }
        };
        let c = model.law.damping_n_s_per_m(x[2], x[3]);
        record(sink, model, t_k, road.displacement_m[k], x, c)?;
        if k + 1 < samples {
            model.segment = k;
            model.held_damping_n_s_per_m = c;
            stepper.restart();
            stepper.integrate_to(model, (k + 1) as f64 * road.time_step_s)?;
        }
    }
    Ok(stepper.statistics())
}

/// Fixed-step RK4 with the damping held over each sample interval: the steps of
/// [`FixedStepRk4`] (equal substeps of Δt / substeps, classical RK4 tableau) written out
/// on `[f64; 4]`, with the road linear (or held) over the interval, so that the hot loop
/// has no dispatch, no slices and no per-step allocation. The generic path gives the
/// same samples to rounding (tested).
fn run_rk4_held<F: FnMut(&SemiActiveSample)>(
    model: &SemiActiveModel,
    substeps: usize,
    initial_state: [f64; 4],
    sink: &mut F,
) -> Result<IntegrationStatistics, SimulationError> {
    let road = model.road;
    let samples = road.displacement_m.len();
    let dt = road.time_step_s;
    let h = dt / substeps as f64;
    let (inv_m1, inv_m2) = (1.0 / model.axle_mass_kg, 1.0 / model.body_mass_kg);
    let (ks, kt) = (
        model.law.spring_stiffness_n_per_m,
        model.tyre_stiffness_n_per_m,
    );
    let mut x = initial_state;
    for k in 0..samples {
        let t_k = k as f64 * dt;
        let c = model.law.damping_n_s_per_m(x[2], x[3]);
        record(sink, model, t_k, road.displacement_m[k], x, c)?;
        if k + 1 == samples {
            break;
        }
        let start = road.displacement_m[k];
        let slope = match road.interpolation {
            RoadInterpolation::Linear => (road.displacement_m[k + 1] - start) / dt,
            RoadInterpolation::Hold => 0.0,
        };
        // τ is the time since the sample.
        let f = |x: &[f64; 4], tau: f64| -> [f64; 4] {
            let x0 = start + slope * tau;
            let u = ks * (x[0] - x[1]) + c * (x[2] - x[3]);
            [x[2], x[3], (kt * (x0 - x[0]) - u) * inv_m1, u * inv_m2]
        };
        let add = |x: &[f64; 4], a: f64, d: &[f64; 4]| {
            [
                x[0] + a * d[0],
                x[1] + a * d[1],
                x[2] + a * d[2],
                x[3] + a * d[3],
            ]
        };
        for i in 0..substeps {
            let tau = i as f64 * h;
            let k1 = f(&x, tau);
            let k2 = f(&add(&x, 0.5 * h, &k1), tau + 0.5 * h);
            let k3 = f(&add(&x, 0.5 * h, &k2), tau + 0.5 * h);
            let k4 = f(&add(&x, h, &k3), tau + h);
            for j in 0..4 {
                x[j] += (h / 6.0) * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
            }
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(OdeError::NonFiniteState {
                time_s: t_k,
                step_s: h,
            }
            .into());
        }
    }
    Ok(IntegrationStatistics {
        accepted_steps: (samples - 1) * substeps,
        rejected_steps: 0,
        function_evaluations: 4 * (samples - 1) * substeps,
    })
}

/// Hand the outputs of one sample to `sink`, refusing non-finite values.
fn record<F: FnMut(&SemiActiveSample)>(
    sink: &mut F,
    model: &SemiActiveModel,
    t_s: f64,
    road_m: f64,
    x: [f64; 4],
    damping: f64,
) -> Result<(), SimulationError> {
    let damper_force = damping * (x[2] - x[3]);
    let total_force = model.law.spring_stiffness_n_per_m * (x[0] - x[1]) + damper_force;
    let acceleration = total_force / model.body_mass_kg;
    let values = [
        ("axle displacement (m)", x[0]),
        ("body displacement (m)", x[1]),
        ("axle velocity (m/s)", x[2]),
        ("body velocity (m/s)", x[3]),
        ("damping (N·s/m)", damping),
        ("damper force (N)", damper_force),
        ("total force (N)", total_force),
        ("body acceleration (m/s²)", acceleration),
    ];
    if let Some(&(quantity, value)) = values.iter().find(|(_, v)| !v.is_finite()) {
        return Err(SimulationError::NonFiniteResponse {
            time_s: t_s,
            quantity,
            value,
        });
    }
    sink(&SemiActiveSample {
        time_s: t_s,
        road_displacement_m: road_m,
        axle_displacement_m: x[0],
        body_displacement_m: x[1],
        axle_velocity_m_per_s: x[2],
        body_velocity_m_per_s: x[3],
        body_acceleration_m_per_s2: acceleration,
        damper_force_n: damper_force,
        total_force_n: total_force,
        damping_n_s_per_m: damping,
    });
    Ok(())
}

/// The response at one road sample (the fields of [`SemiActiveResponse`], one value each).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SemiActiveSample {
    /// t_k (s).
    pub time_s: f64,
    /// x0 (m).
    pub road_displacement_m: f64,
    /// x1 (m).
    pub axle_displacement_m: f64,
    /// x2 (m).
    pub body_displacement_m: f64,
    /// x3 (m/s).
    pub axle_velocity_m_per_s: f64,
    /// x4 (m/s).
    pub body_velocity_m_per_s: f64,
    /// x2'' (m/s²).
    pub body_acceleration_m_per_s2: f64,
    /// F_d = c (x3 − x4) (N).
    pub damper_force_n: f64,
    /// u = ks (x1 − x2) + F_d (N).
    pub total_force_n: f64,
    /// c (N·s/m).
    pub damping_n_s_per_m: f64,
}

impl SemiActiveResponse {
    fn push(&mut self, s: &SemiActiveSample) {
        self.time_s.push(s.time_s);
        self.road_displacement_m.push(s.road_displacement_m);
        self.axle_displacement_m.push(s.axle_displacement_m);
        self.body_displacement_m.push(s.body_displacement_m);
        self.axle_velocity_m_per_s.push(s.axle_velocity_m_per_s);
        self.body_velocity_m_per_s.push(s.body_velocity_m_per_s);
        self.body_acceleration_m_per_s2
            .push(s.body_acceleration_m_per_s2);
        self.damper_force_n.push(s.damper_force_n);
        self.total_force_n.push(s.total_force_n);
        self.damping_n_s_per_m.push(s.damping_n_s_per_m);
    }
}
