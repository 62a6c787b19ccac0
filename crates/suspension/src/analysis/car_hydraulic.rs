//! Time runs of the half and full car with the rig's hydraulic actuator at every corner
//! ([`crate::hydraulic::CarHydraulicModel`]), in closed loop with any whole-vehicle law.
//!
//! The integrator is chosen by the quarter car's rule
//! ([`super::hydraulic_runs::plan_from_linearisation`]: RODAS4 with the analytic
//! Jacobian when the linearised RK4 stability limit at rest is below
//! [`super::hydraulic_runs::STIFF_STEP_LIMIT_S`], else RK4 at 0.7 of it). The run starts
//! at rest and stops and restarts the integrator at every breakpoint of the road
//! ([`CarRoad::next_breakpoint_after`]): a delayed step (the rear wheels at L/V), the ends
//! of a bump, every sample of a sampled road (the rear wheels' samples fall between the
//! front wheels'). No step crosses a jump or a kink of the input, so the error control is
//! not spent on them: on a class C road sampled every 1 ms the 10 s full-car run takes
//! the two steps per ms its breakpoints impose (about 0.1 % rejected), where stepping
//! across the rear wheels' kinks took ten attempts per ms, a third of them rejected. Samples are handed to a callback as they are computed, so a caller can
//! stream them; the summary (peaks, RMS, the fraction of samples each corner's spool
//! command is clamped) is accumulated on the way.

use super::hydraulic_runs::{
    plan_from_linearisation, IntegratorKind, IntegratorPlan, RunSettings, STIFF_STEP_LIMIT_S,
};
use super::AnalysisError;
use crate::budget::Estimate;
use crate::hydraulic::{CarHydraulicModel, CarHydraulicOutputs, CarRoad, MAX_CORNERS};
use crate::ode::{AdaptiveOptions, DormandPrince, FixedStepRk4, OdeError, Rodas4, Stepper};
use crate::params::{ParameterError, Study};
use crate::vehicle::design::CarLaw;
use crate::vehicle::model::CarModel;

/// Peaks and RMS values of one corner over a run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarCornerSummary {
    /// The corner (`fl`, `fr`, `rl`, `rr`; half car `f`, `r`).
    pub corner: &'static str,
    /// max |d_s|, suspension travel (m).
    pub peak_travel_m: f64,
    /// RMS of d_s (m).
    pub rms_travel_m: f64,
    /// max |F|, actuator force (N).
    pub peak_force_n: f64,
    /// RMS of F (N).
    pub rms_force_n: f64,
    /// max |u − F|, the force loop's tracking error (N).
    pub peak_force_error_n: f64,
    /// max |Xsp| (m).
    pub peak_spool_m: f64,
    /// Fraction of the output samples at which the spool command is clamped (1).
    pub spool_saturation_fraction: f64,
    /// Largest chamber pressure (Pa).
    pub max_pressure_pa: f64,
    /// Smallest chamber pressure (Pa).
    pub min_pressure_pa: f64,
    /// max |d_t|, dynamic tyre deflection (m).
    pub peak_tyre_m: f64,
}

/// Peaks and RMS values of a run of the car.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarHydraulicSummary {
    /// max |z| (m).
    pub peak_heave_m: f64,
    /// max |θ| (rad).
    pub peak_pitch_rad: f64,
    /// max |φ| (rad; 0 on the half car).
    pub peak_roll_rad: f64,
    /// max |a_seat| (m/s²).
    pub peak_seat_acceleration_m_per_s2: f64,
    /// RMS of the seat acceleration over the samples (m/s², unweighted).
    pub rms_seat_acceleration_m_per_s2: f64,
    /// RMS of the heave acceleration (m/s²).
    pub rms_heave_acceleration_m_per_s2: f64,
    /// Each corner.
    pub corners: Vec<CarCornerSummary>,
    /// Output samples.
    pub samples: usize,
    /// Integrator work.
    pub statistics: crate::ode::IntegrationStatistics,
}

/// A finished run: its summary and the integrator used.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarHydraulicRun {
    /// Peaks and RMS.
    pub summary: CarHydraulicSummary,
    /// The integrator and why.
    pub plan: IntegratorPlan,
}

/// The model of `law` on `model` with the study's actuator and options at every corner.
pub fn car_hydraulic_model(
    study: &Study,
    model: &CarModel,
    law: &CarLaw,
    road: CarRoad,
) -> Result<CarHydraulicModel, AnalysisError> {
    Ok(CarHydraulicModel::new(
        model,
        law,
        study.actuator,
        study.hydraulic_options,
        road,
    )?)
}

/// The integrator for `model` from rest, by the quarter car's rule.
pub fn plan_car_integrator(
    model: &CarHydraulicModel,
    settings: &RunSettings,
) -> Result<IntegratorPlan, AnalysisError> {
    let lin = model.linearise(0.0, &model.rest_state()).ok();
    let mut plan = plan_from_linearisation(lin.as_ref(), settings)?;
    if plan.kind == IntegratorKind::Rk4 && plan.rk4_step_s.is_none() {
        plan.rk4_step_s = Some(STIFF_STEP_LIMIT_S);
    }
    Ok(plan)
}

fn check_times(duration_s: f64, output_step_s: f64) -> Result<usize, AnalysisError> {
    for (key, v) in [("duration", duration_s), ("output step", output_step_s)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(ParameterError::new(key, v, "s", "a finite number > 0 s").into());
        }
    }
    let steps = (duration_s / output_step_s).round();
    let limit = super::hydraulic_runs::MAX_RUN_SAMPLES;
    if !(steps < limit as f64) {
        return Err(AnalysisError::TooManySamples {
            samples: steps + 1.0,
            limit,
        });
    }
    // 0 ≤ steps < MAX_RUN_SAMPLES is a whole number: the conversion is exact.
    Ok(steps as usize)
}

/// The estimated work of [`simulate_car_hydraulic_into`] (as
/// [`super::hydraulic_runs::estimate_run`]): the integration steps of the plan (RK4:
/// exact; Dormand–Prince: the lower bound duration / stability limit; RODAS4: one per
/// output interval, nominal) and the output samples, `values_per_sample` each, which the
/// caller holds (0 when it streams them).
pub fn estimate_car_run(
    model: &CarHydraulicModel,
    duration_s: f64,
    output_step_s: f64,
    settings: &RunSettings,
    values_per_sample: usize,
) -> Result<Estimate, AnalysisError> {
    let intervals = check_times(duration_s, output_step_s)? as f64;
    let plan = plan_car_integrator(model, settings)?;
    let per_interval = |h: f64| (output_step_s / h).ceil().max(1.0);
    let steps = match plan.kind {
        IntegratorKind::Rk4 => intervals * plan.rk4_step_s.map_or(1.0, per_interval),
        IntegratorKind::Adaptive => plan
            .rk4_stability_limit_s
            .map_or(intervals, |l| (intervals * output_step_s / l).floor()),
        IntegratorKind::Stiff => intervals,
    };
    let what = format!("the {duration_s} s run of the car at an output step of {output_step_s} s");
    let mut estimate = if values_per_sample > 0 {
        Estimate::in_memory_series(what, intervals + 1.0, values_per_sample)
    } else {
        Estimate::streamed_series(what, intervals + 1.0)
    };
    estimate.steps = steps;
    Ok(estimate)
}

enum Engine {
    Rk4(FixedStepRk4),
    Adaptive(DormandPrince),
    Stiff(Rodas4),
}

/// Absolute tolerances: the relative tolerance times a typical magnitude per state
/// (1 mm and 1 mrad for q, 1 cm/s for q̇, 1 MPa for the pressures, 1 mm for the rest).
fn absolute_tolerances(model: &CarHydraulicModel, rtol: f64) -> Vec<f64> {
    let l = model.state_layout();
    let mut typical = vec![1e-3; l.dimension];
    for v in &mut typical[l.coordinates..2 * l.coordinates] {
        *v = 1e-2;
    }
    for i in 0..l.corners {
        typical[l.pressure_y(i)] = 1e6;
        typical[l.pressure_z(i)] = 1e6;
    }
    typical.iter().map(|t| rtol * t).collect()
}

#[derive(Default)]
struct Accumulator {
    sum_sq: f64,
    peak: f64,
}

impl Accumulator {
    fn add(&mut self, v: f64) {
        self.sum_sq += v * v;
        self.peak = self.peak.max(v.abs());
    }
    fn rms(&self, n: usize) -> f64 {
        if n == 0 {
            0.0
        } else {
            (self.sum_sq / n as f64).sqrt()
        }
    }
}

/// Run `model` from rest for `duration_s`, handing every `output_step_s` the signals
/// to `emit` (t = 0 first), with the integrator `plan` (from
/// [`plan_car_integrator`]). `settings.max_steps_per_run` bounds the steps.
pub fn simulate_car_hydraulic_into<F>(
    model: &mut CarHydraulicModel,
    duration_s: f64,
    output_step_s: f64,
    settings: &RunSettings,
    mut emit: F,
) -> Result<CarHydraulicRun, AnalysisError>
where
    F: FnMut(&CarHydraulicOutputs) -> Result<(), AnalysisError>,
{
    let steps = check_times(duration_s, output_step_s)?;
    let plan = plan_car_integrator(model, settings)?;
    let n = model.state_layout().dimension;
    let x0 = model.rest_state();
    let options = AdaptiveOptions {
        relative_tolerance: settings.relative_tolerance,
        absolute_tolerance: 1e-12,
        max_steps: 10_000_000,
        ..AdaptiveOptions::default()
    };
    let atol = absolute_tolerances(model, settings.relative_tolerance);
    let mut engine = match plan.kind {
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
    match &mut engine {
        Engine::Rk4(s) => s.reset(0.0, &x0),
        Engine::Adaptive(s) => s.reset(0.0, &x0),
        Engine::Stiff(s) => s.reset(0.0, &x0),
    }?;
    let road = model.road().clone();
    let probe = model.clone();
    let nc = probe.state_layout().corners;
    let names: Vec<&'static str> = probe.model().corners.iter().map(|c| c.name).collect();
    let mut seat = Accumulator::default();
    let mut heave_acc = Accumulator::default();
    let (mut heave, mut pitch, mut roll) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut travel: [Accumulator; MAX_CORNERS] = Default::default();
    let mut force: [Accumulator; MAX_CORNERS] = Default::default();
    let mut peaks = [[0.0_f64; 3]; MAX_CORNERS]; // force error, spool, tyre
    let mut saturated = [0usize; MAX_CORNERS];
    let mut pressure = [(f64::INFINITY, f64::NEG_INFINITY); MAX_CORNERS];
    let advance = |engine: &mut Engine, model: &mut CarHydraulicModel, t: f64| {
        let r = match engine {
            Engine::Rk4(s) => s.integrate_to(model, t),
            Engine::Adaptive(s) => s.integrate_to(model, t),
            Engine::Stiff(s) => s.integrate_to_with_jacobian(model, t),
        };
        r?;
        if let Some(limit) = settings.max_steps_per_run {
            let stats = statistics(engine);
            if stats.accepted_steps + stats.rejected_steps > limit {
                return Err(OdeError::RunStepBudgetExceeded { time_s: t, limit });
            }
        }
        Ok::<(), OdeError>(())
    };
    for k in 0..=steps {
        let t = k as f64 * output_step_s;
        if k > 0 {
            // Stop and restart at every breakpoint of the road up to t (a delayed step,
            // the ends of a bump, every sample of a sampled road, the rear wheels' ones
            // between the front wheels'): no step crosses a kink or jump of the input,
            // so the error estimate is not spent on it.
            let mut now = (k - 1) as f64 * output_step_s;
            while let Some(b) = road.next_breakpoint_after(now) {
                if b > t {
                    break;
                }
                advance(&mut engine, model, b)?;
                restart(&mut engine);
                now = b;
            }
            if now < t {
                advance(&mut engine, model, t)?;
            }
        }
        let x = match &engine {
            Engine::Rk4(s) => s.state(),
            Engine::Adaptive(s) => s.state(),
            Engine::Stiff(s) => s.state(),
        };
        probe.check_state(t, x)?;
        let o = probe.outputs(t, x)?;
        seat.add(o.seat_acceleration_m_per_s2);
        heave_acc.add(o.heave_acceleration_m_per_s2);
        heave = heave.max(o.heave_m.abs());
        pitch = pitch.max(o.pitch_rad.abs());
        roll = roll.max(o.roll_rad.abs());
        for (i, c) in o.corners[..nc].iter().enumerate() {
            travel[i].add(c.travel_m);
            force[i].add(c.force_n);
            let p = &mut peaks[i];
            p[0] = p[0].max((c.desired_force_n - c.force_n).abs());
            p[1] = p[1].max(c.spool_m.abs());
            p[2] = p[2].max(c.tyre_m.abs());
            if c.spool_saturated {
                saturated[i] += 1;
            }
            let (lo, hi) = &mut pressure[i];
            *lo = lo.min(c.pressure_y_pa).min(c.pressure_z_pa);
            *hi = hi.max(c.pressure_y_pa).max(c.pressure_z_pa);
        }
        emit(&o)?;
    }
    let samples = steps + 1;
    let corners = (0..nc)
        .map(|i| CarCornerSummary {
            corner: names[i],
            peak_travel_m: travel[i].peak,
            rms_travel_m: travel[i].rms(samples),
            peak_force_n: force[i].peak,
            rms_force_n: force[i].rms(samples),
            peak_force_error_n: peaks[i][0],
            peak_spool_m: peaks[i][1],
            spool_saturation_fraction: saturated[i] as f64 / samples as f64,
            max_pressure_pa: pressure[i].1,
            min_pressure_pa: pressure[i].0,
            peak_tyre_m: peaks[i][2],
        })
        .collect();
    Ok(CarHydraulicRun {
        summary: CarHydraulicSummary {
            peak_heave_m: heave,
            peak_pitch_rad: pitch,
            peak_roll_rad: roll,
            peak_seat_acceleration_m_per_s2: seat.peak,
            rms_seat_acceleration_m_per_s2: seat.rms(samples),
            rms_heave_acceleration_m_per_s2: heave_acc.rms(samples),
            corners,
            samples,
            statistics: statistics(&engine),
        },
        plan,
    })
}

fn restart(engine: &mut Engine) {
    match engine {
        Engine::Rk4(s) => s.restart(),
        Engine::Adaptive(s) => s.restart(),
        Engine::Stiff(s) => s.restart(),
    }
}

fn statistics(engine: &Engine) -> crate::ode::IntegrationStatistics {
    match engine {
        Engine::Rk4(s) => s.statistics(),
        Engine::Adaptive(s) => s.statistics(),
        Engine::Stiff(s) => s.statistics(),
    }
}
