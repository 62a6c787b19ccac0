//! Time responses of a linear closed loop by exact discretisation (Van Loan 1978).
//!
//! In the coordinates of [`LinearClosedLoop`] the road enters through its velocity, so:
//!
//! * a road that is linear between samples (first-order hold of x0) has a velocity that is
//!   constant on each step: `z[k+1] = Φ z[k] + Γ0 (x0[k+1] − x0[k]) / h` is exact;
//! * a road held between samples (a staircase, e.g. a step) jumps at each sample:
//!   `z[k]⁺ = z[k] + g (x0[k] − x0[k−1])`, then `z[k+1] = Φ z[k]⁺`, also exact;
//! * a road step of height H at t = 0 is the free response from `z(0⁺) = z(0) + g H`.
//!
//! Φ = e^{Ah}, Γ0 = ∫0^h e^{As} ds g. The only approximation is the interpolation of a
//! sampled road itself (for a sine sampled at h the FOH error is O((ωh)²)).

use std::ops::ControlFlow;

use nalgebra::DVector;

use super::closed_loop::{LinearClosedLoop, Output};
use super::AnalysisError;
use crate::linalg::expm::Discretisation;

/// Largest number of samples a time response held in memory ([`time_response`]) may have:
/// the hard cap of one allocation, so that a mistyped duration cannot exhaust memory
/// before the caller's [`crate::budget`] check (which normally refuses far earlier). A
/// streamed response ([`time_response_into`]) holds nothing per sample; its hard cap is the
/// large budget's streamed samples.
pub const MAX_SAMPLES: usize = 50_000_000;

/// How a sampled road varies between samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Interpolation {
    /// Linear between samples (first-order hold).
    Linear,
    /// Constant on each step (zero-order hold): jumps at the samples.
    Hold,
}

/// The road under the wheel.
#[derive(Debug, Clone, PartialEq)]
pub enum RoadInput<'a> {
    /// Flat road: the free response from the initial state.
    Flat,
    /// A step of `amplitude_m` (m) at t = 0.
    Step {
        /// Step height (m).
        amplitude_m: f64,
    },
    /// x0 = amplitude sin(2π f t), sampled and linearly interpolated.
    Sine {
        /// Amplitude (m).
        amplitude_m: f64,
        /// Frequency (Hz).
        frequency_hz: f64,
    },
    /// Samples x0\[k\] at t = k h (m); the response has as many samples.
    Sampled {
        /// Road displacement samples (m).
        displacement_m: &'a [f64],
        /// Between samples.
        interpolation: Interpolation,
    },
}

/// Samples of the outputs of a loop.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct TimeResponse {
    /// Sample times (s).
    pub time_s: Vec<f64>,
    /// Road displacement at the samples (m); after the jump for a held road.
    pub road_m: Vec<f64>,
    /// The outputs, in the order of `values`.
    pub outputs: Vec<Output>,
    /// `values[o][k]`, unit [`Output::unit`].
    pub values: Vec<Vec<f64>>,
}

impl TimeResponse {
    /// The samples of `output`, if computed.
    pub fn of(&self, output: Output) -> Option<&[f64]> {
        self.outputs
            .iter()
            .position(|&o| o == output)
            .map(|i| self.values[i].as_slice())
    }
}

/// The response of `outputs` to `road`, sampled every `time_step_s` for `duration_s`
/// (ignored for a sampled road, whose length sets it), from `initial_state` (z(0), in
/// the loop's coordinates; `None` is rest in equilibrium on the road's initial height).
///
/// ```
/// use suspension::analysis::time::{time_response, Interpolation, RoadInput};
/// use suspension::analysis::{linear_closed_loop, Controller, Output};
/// use suspension::lqr::design;
/// use suspension::params::Study;
///
/// let study = Study::THESIS_RIG;
/// let report = design(&study).unwrap();
/// let closed_loop = linear_closed_loop(Controller::Optimal, &study, &report).unwrap();
/// let outputs = [Output::BodyDisplacement, Output::SuspensionTravel];
/// let (h_s, height_m) = (1e-3, 0.01);
///
/// // A 10 mm road step at t = 0, 2 s at 1 ms.
/// let step = RoadInput::Step { amplitude_m: height_m };
/// let a = time_response(&closed_loop, &step, h_s, 2.0, None, &outputs).unwrap();
/// assert_eq!(a.time_s.len(), 2001);
///
/// // Independent route: the same step as a sampled road held between samples, rising at
/// // the second sample. Both are exact discretisations, so the response is the same one
/// // sample later, to rounding.
/// let mut road_m = vec![height_m; 2002];
/// road_m[0] = 0.0;
/// let held = RoadInput::Sampled { displacement_m: &road_m, interpolation: Interpolation::Hold };
/// let b = time_response(&closed_loop, &held, h_s, 0.0, None, &outputs).unwrap();
/// for o in 0..outputs.len() {
///     for k in 0..a.time_s.len() {
///         assert!((a.values[o][k] - b.values[o][k + 1]).abs() < 1e-12 * height_m);
///     }
/// }
/// // The body cannot jump: it starts at rest and ends on the new road height.
/// let body_m = a.of(Output::BodyDisplacement).unwrap();
/// assert_eq!(body_m[0], 0.0);
/// assert!((body_m[2000] - height_m).abs() < 1e-3 * height_m);
/// ```
pub fn time_response(
    closed_loop: &LinearClosedLoop,
    road: &RoadInput<'_>,
    time_step_s: f64,
    duration_s: f64,
    initial_state: Option<&[f64]>,
    outputs: &[Output],
) -> Result<TimeResponse, AnalysisError> {
    let samples = sample_count(road, time_step_s, duration_s)?;
    if samples > MAX_SAMPLES {
        return Err(AnalysisError::TooManySamples {
            samples: samples as f64,
            limit: MAX_SAMPLES,
        });
    }
    let mut values = vec![Vec::with_capacity(samples); outputs.len()];
    let mut time_s = Vec::with_capacity(samples);
    let mut road_m = Vec::with_capacity(samples);
    time_response_into(
        closed_loop,
        road,
        time_step_s,
        duration_s,
        initial_state,
        outputs,
        |t, x0, y| {
            time_s.push(t);
            road_m.push(x0);
            for (column, v) in values.iter_mut().zip(y) {
                column.push(*v);
            }
            ControlFlow::Continue(())
        },
    )?;
    Ok(TimeResponse {
        time_s,
        road_m,
        outputs: outputs.to_vec(),
        values,
    })
}

/// The number of samples [`time_response`] and [`time_response_into`] deliver for this
/// road, time step and duration: `round(duration / time step) + 1`, or the length of a
/// sampled road. An error for a time step or duration that is not a finite number > 0,
/// a sampled road that is empty or not finite, or more than the large budget's streamed
/// samples ([`crate::budget::Budget::LARGE`], the hard cap of a streamed run).
pub fn sample_count(
    road: &RoadInput<'_>,
    time_step_s: f64,
    duration_s: f64,
) -> Result<usize, AnalysisError> {
    if !(time_step_s.is_finite() && time_step_s > 0.0) {
        return Err(AnalysisError::Parameter(
            crate::params::ParameterError::new(
                "time_step",
                time_step_s,
                "s",
                "a finite number > 0 s",
            ),
        ));
    }
    let hard_cap = crate::budget::Budget::LARGE.streamed_samples as f64;
    match road {
        RoadInput::Sampled { displacement_m, .. } => {
            if displacement_m.is_empty() {
                return Err(AnalysisError::NonFinite {
                    what: "the road (it has no samples)".into(),
                });
            }
            if let Some(k) = displacement_m.iter().position(|v| !v.is_finite()) {
                return Err(AnalysisError::NonFinite {
                    what: format!("road sample {k} ({} m)", displacement_m[k]),
                });
            }
            Ok(displacement_m.len())
        }
        _ => {
            if !(duration_s.is_finite() && duration_s > 0.0) {
                return Err(AnalysisError::Parameter(
                    crate::params::ParameterError::new(
                        "duration",
                        duration_s,
                        "s",
                        "a finite number > 0 s",
                    ),
                ));
            }
            let n = (duration_s / time_step_s).round();
            if !(n < hard_cap) {
                return Err(AnalysisError::TooManySamples {
                    samples: n + 1.0,
                    limit: hard_cap as usize,
                });
            }
            // 0 ≤ n < 1e10 is a whole number: the conversion is exact.
            Ok(n as usize + 1)
        }
    }
}

/// Fewest time steps over a step test's duration ([`check_step_sampling`]): fewer cannot
/// resolve a peak, a rise or a settling time.
pub const MIN_STEP_INTERVALS: f64 = 10.0;

/// Check that a step test of `duration_s` sampled every `time_step_s` has at least
/// [`MIN_STEP_INTERVALS`] steps (so the time step is at most the duration / 10): a time
/// step as long as the duration gives one or two samples, a peak of 0 and an overshoot of
/// −100 %, which describe the sampling, not the response.
pub fn check_step_sampling(duration_s: f64, time_step_s: f64) -> Result<(), AnalysisError> {
    let largest_s = duration_s / MIN_STEP_INTERVALS;
    if time_step_s.is_finite() && duration_s.is_finite() && !(time_step_s <= largest_s) {
        return Err(AnalysisError::Parameter(
            crate::params::ParameterError::new(
                "time_step",
                time_step_s,
                "s",
                format!(
                    "at most {largest_s} s: the {duration_s} s duration needs at least \
                     {MIN_STEP_INTERVALS} steps (this time step gives {} step(s))",
                    (duration_s / time_step_s).round()
                ),
            ),
        ));
    }
    Ok(())
}

/// As [`time_response`], but each sample goes to `sink` as it is computed, so that nothing
/// is held per sample (a long run is limited by the sink, e.g. a file, not by memory):
/// `sink(t_s, road_m, values)` with `values[o]` the output `outputs[o]` (unit
/// [`Output::unit`]); it returns [`ControlFlow::Break`] to stop early. Returns the number
/// of samples delivered. The samples are bit for bit those of [`time_response`], which
/// collects them through this function; the sample count is [`sample_count`].
///
/// ```
/// use std::ops::ControlFlow;
/// use suspension::analysis::time::{
///     step_metrics, time_response, time_response_into, RoadInput, StepMetricsAccumulator,
/// };
/// use suspension::analysis::{linear_closed_loop, Controller, Output};
/// use suspension::lqr::design;
/// use suspension::params::Study;
///
/// let study = Study::THESIS_RIG;
/// let report = design(&study).unwrap();
/// let closed_loop = linear_closed_loop(Controller::Optimal, &study, &report).unwrap();
/// let step = RoadInput::Step { amplitude_m: 0.01 };
/// let outputs = [Output::BodyDisplacement, Output::BodyAcceleration];
/// // Streamed: the step characteristics computed online, nothing stored.
/// let mut online: Vec<_> =
///     outputs.iter().map(|&o| StepMetricsAccumulator::new(o, 0.01)).collect();
/// let n = time_response_into(&closed_loop, &step, 1e-3, 2.0, None, &outputs, |t, _, y| {
///     online.iter_mut().zip(y).for_each(|(m, v)| m.push(t, *v));
///     ControlFlow::Continue(())
/// })
/// .unwrap();
/// assert_eq!(n, 2001);
/// // In memory: the same figures, bit for bit.
/// let stored = time_response(&closed_loop, &step, 1e-3, 2.0, None, &outputs).unwrap();
/// let metrics = step_metrics(&stored, 0.01);
/// for (m, a) in metrics.iter().zip(online) {
///     assert_eq!(*m, a.finish());
/// }
/// ```
pub fn time_response_into<F>(
    closed_loop: &LinearClosedLoop,
    road: &RoadInput<'_>,
    time_step_s: f64,
    duration_s: f64,
    initial_state: Option<&[f64]>,
    outputs: &[Output],
    mut sink: F,
) -> Result<usize, AnalysisError>
where
    F: FnMut(f64, f64, &[f64]) -> ControlFlow<()>,
{
    let samples = sample_count(road, time_step_s, duration_s)?;
    let check_finite = |name: &str, v: f64, unit: &'static str| {
        if v.is_finite() {
            Ok(())
        } else {
            Err(AnalysisError::Parameter(
                crate::params::ParameterError::new(name, v, unit, "a finite number"),
            ))
        }
    };
    match road {
        RoadInput::Step { amplitude_m } => check_finite("amplitude", *amplitude_m, "m")?,
        RoadInput::Sine {
            amplitude_m,
            frequency_hz,
        } => {
            check_finite("amplitude", *amplitude_m, "m")?;
            if !(frequency_hz.is_finite() && *frequency_hz >= 0.0) {
                return Err(AnalysisError::Parameter(
                    crate::params::ParameterError::new(
                        "frequency",
                        *frequency_hz,
                        "Hz",
                        "a finite number ≥ 0 Hz",
                    ),
                ));
            }
        }
        _ => {}
    }
    let n = closed_loop.order();
    let mut z = match initial_state {
        None => DVector::zeros(n),
        Some(s) => {
            if s.len() != n {
                return Err(AnalysisError::InitialState {
                    expected: n,
                    found: s.len(),
                });
            }
            if let Some(k) = s.iter().position(|v| !v.is_finite()) {
                return Err(AnalysisError::NonFinite {
                    what: format!("initial state entry {k} ({})", s[k]),
                });
            }
            DVector::from_column_slice(s)
        }
    };
    let g = &closed_loop.road_velocity_input;
    let b = nalgebra::DMatrix::from_column_slice(n, 1, g.as_slice());
    let disc = Discretisation::new(&closed_loop.state_matrix, &b, time_step_s)?;
    let phi = &disc.transition;
    let gamma = disc.hold_input.column(0).into_owned();

    let road_at = |k: usize| -> f64 {
        let t = k as f64 * time_step_s;
        match road {
            RoadInput::Flat => 0.0,
            RoadInput::Step { amplitude_m } => *amplitude_m,
            RoadInput::Sine {
                amplitude_m,
                frequency_hz,
            } => amplitude_m * (2.0 * std::f64::consts::PI * frequency_hz * t).sin(),
            RoadInput::Sampled { displacement_m, .. } => displacement_m[k],
        }
    };
    // The step happens at t = 0: the sample at t = 0 is taken after it.
    if let RoadInput::Step { amplitude_m } = road {
        z += g * *amplitude_m;
    }
    let hold = matches!(
        road,
        RoadInput::Step { .. }
            | RoadInput::Sampled {
                interpolation: Interpolation::Hold,
                ..
            }
    );
    let maps: Vec<_> = outputs.iter().map(|&o| closed_loop.output_map(o)).collect();
    let mut y = vec![0.0; outputs.len()];
    let mut x0 = road_at(0);
    let mut next = DVector::zeros(n);
    for k in 0..samples {
        let t = k as f64 * time_step_s;
        for (yo, (c, d)) in y.iter_mut().zip(&maps) {
            *yo = c.iter().zip(z.iter()).map(|(ci, zi)| ci * zi).sum::<f64>() + d * x0;
        }
        if z.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::NonFinite {
                what: format!("the state at t = {t} s (the loop diverges)"),
            });
        }
        if sink(t, x0, &y).is_break() {
            return Ok(k + 1);
        }
        if k + 1 == samples {
            break;
        }
        let x0_next = road_at(k + 1);
        phi.mul_to(&z, &mut next);
        if hold {
            std::mem::swap(&mut z, &mut next);
            if x0_next != x0 {
                z += g * (x0_next - x0);
            }
        } else {
            next.axpy((x0_next - x0) / time_step_s, &gamma, 1.0);
            std::mem::swap(&mut z, &mut next);
        }
        x0 = x0_next;
    }
    Ok(samples)
}

/// Step-response characteristics of one output.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct StepMetrics {
    /// The output.
    pub output: Output,
    /// Final value, exact (the loop is stable and the road is constant): the step height
    /// for the absolute displacements, 0 otherwise (unit: [`Output::unit`]).
    pub final_value: f64,
    /// Value of largest magnitude (unit: [`Output::unit`]).
    pub peak_value: f64,
    /// When it occurs (s).
    pub peak_time_s: f64,
    /// 100 (peak − final)/final (%), for outputs with a non-zero final value.
    pub overshoot_percent: Option<f64>,
    /// Time from 10 % to 90 % of the final value (s), for outputs with a non-zero final
    /// value that reach 90 % within the response.
    pub rise_time_s: Option<f64>,
    /// Last time the output is outside a band of ±2 % around the final value, the band
    /// being 2 % of |final| or, when the final value is 0, 2 % of |peak| (s). `None`
    /// when the response ends outside the band (lengthen the duration).
    pub settling_time_s: Option<f64>,
}

/// Settling band as a fraction of the reference (2 %).
pub const SETTLING_FRACTION: f64 = 0.02;

/// The characteristics of each output of a step response of height `amplitude_m` (m),
/// from a linear loop or a simulation. The final values are exact for every controller
/// of the toolkit, because each returns to equilibrium relative to the road: the
/// absolute displacements end at the step height, every other output at 0.
///
/// ```
/// use suspension::analysis::time::{step_metrics, time_response, RoadInput};
/// use suspension::analysis::{linear_closed_loop, Controller, Output};
/// use suspension::lqr::design;
/// use suspension::params::Study;
///
/// let study = Study::THESIS_RIG;
/// let report = design(&study).unwrap();
/// let closed_loop = linear_closed_loop(Controller::Optimal, &study, &report).unwrap();
/// let step = RoadInput::Step { amplitude_m: 0.01 };
/// let response =
///     time_response(&closed_loop, &step, 1e-3, 2.0, None, &[Output::BodyDisplacement]).unwrap();
/// let body = &step_metrics(&response, 0.01)[0];
///
/// assert_eq!(body.final_value, 0.01);
/// // The overshoot, recomputed from the samples themselves.
/// let samples = response.of(Output::BodyDisplacement).unwrap();
/// let peak = samples.iter().copied().fold(f64::NEG_INFINITY, f64::max);
/// assert_eq!(body.peak_value, peak);
/// let overshoot = body.overshoot_percent.unwrap();
/// assert!((overshoot - 100.0 * (peak - 0.01) / 0.01).abs() < 1e-9);
/// // It settles within the run, and every sample after the settling time is in the band.
/// let settled_s = body.settling_time_s.unwrap();
/// assert!(settled_s < 2.0);
/// for (t, y) in response.time_s.iter().zip(samples) {
///     if *t > settled_s {
///         assert!((y - 0.01).abs() <= 0.02 * 0.01);
///     }
/// }
/// ```
pub fn step_metrics(response: &TimeResponse, amplitude_m: f64) -> Vec<StepMetrics> {
    response
        .outputs
        .iter()
        .zip(&response.values)
        .map(|(&output, y)| {
            let final_value = if output.is_absolute_displacement() {
                amplitude_m
            } else {
                0.0
            };
            let (mut peak_value, mut peak_time_s) = (0.0_f64, 0.0);
            for (k, &v) in y.iter().enumerate() {
                if v.abs() > peak_value.abs() {
                    peak_value = v;
                    peak_time_s = response.time_s[k];
                }
            }
            let nonzero_final = final_value != 0.0;
            let overshoot_percent =
                nonzero_final.then(|| 100.0 * (peak_value - final_value) / final_value);
            let rise_time_s = if nonzero_final {
                let cross = |level: f64| {
                    y.iter()
                        .position(|&v| v / final_value >= level)
                        .map(|k| interpolate_crossing(&response.time_s, y, k, level * final_value))
                };
                match (cross(0.1), cross(0.9)) {
                    (Some(t10), Some(t90)) => Some(t90 - t10),
                    _ => None,
                }
            } else {
                None
            };
            let band = SETTLING_FRACTION
                * if nonzero_final {
                    final_value.abs()
                } else {
                    peak_value.abs()
                };
            let settling_time_s = match y.iter().rposition(|&v| (v - final_value).abs() > band) {
                None => Some(0.0),
                Some(k) if k + 1 < y.len() => Some(response.time_s[k + 1]),
                Some(_) => None,
            };
            StepMetrics {
                output,
                final_value,
                peak_value,
                peak_time_s,
                overshoot_percent,
                rise_time_s,
                settling_time_s,
            }
        })
        .collect()
}

/// Time at which y crosses `level` between samples k − 1 and k (linear interpolation).
fn interpolate_crossing(t: &[f64], y: &[f64], k: usize, level: f64) -> f64 {
    if k == 0 {
        return t[0];
    }
    let (y0, y1) = (y[k - 1], y[k]);
    if y1 == y0 {
        return t[k];
    }
    t[k - 1] + (level - y0) / (y1 - y0) * (t[k] - t[k - 1])
}

/// The step characteristics of one output computed online, sample by sample, for a
/// streamed response ([`time_response_into`]): [`StepMetricsAccumulator::finish`] gives
/// bit for bit what [`step_metrics`] gives on the stored samples, with the same
/// comparisons and the same arithmetic in the same order.
///
/// It holds a few numbers, plus, for an output whose final value is 0 (its settling band
/// is 2 % of the peak, known only at the end), the samples that may still be the last one
/// outside that band: the ones larger in magnitude than every later sample and than 2 %
/// of the peak so far (a decreasing stack). These are at most the samples of the final
/// decay from the peak into the band; a run that stays near its peak grows it by one
/// entry per new record only.
#[derive(Debug, Clone)]
pub struct StepMetricsAccumulator {
    output: Output,
    final_value: f64,
    peak_value: f64,
    peak_time_s: f64,
    samples: usize,
    previous: Option<(f64, f64)>,
    t10: Option<f64>,
    t90: Option<f64>,
    /// Final value ≠ 0: the fixed band; the time after the last sample outside it
    /// (`Some(None)`: the last sample was outside, no later sample yet).
    last_outside: Option<Option<f64>>,
    /// Final value 0: (|v|, time of the next sample) of the candidates, |v| decreasing.
    candidates: Vec<(f64, Option<f64>)>,
}

impl StepMetricsAccumulator {
    /// An empty accumulator for `output` in a step response of height `amplitude_m` (m).
    pub fn new(output: Output, amplitude_m: f64) -> Self {
        let final_value = if output.is_absolute_displacement() {
            amplitude_m
        } else {
            0.0
        };
        Self {
            output,
            final_value,
            peak_value: 0.0,
            peak_time_s: 0.0,
            samples: 0,
            previous: None,
            t10: None,
            t90: None,
            last_outside: None,
            candidates: Vec::new(),
        }
    }

    /// Add the sample `value` at `t_s` (s); samples come in time order.
    pub fn push(&mut self, t_s: f64, value: f64) {
        let v = value;
        if v.abs() > self.peak_value.abs() {
            self.peak_value = v;
            self.peak_time_s = t_s;
        }
        let final_value = self.final_value;
        if final_value != 0.0 {
            for (level, slot) in [(0.1, &mut self.t10), (0.9, &mut self.t90)] {
                if slot.is_none() && v / final_value >= level {
                    let target = level * final_value;
                    *slot = Some(match self.previous {
                        None => t_s,
                        Some((t0, y0)) => {
                            if v == y0 {
                                t_s
                            } else {
                                t0 + (target - y0) / (v - y0) * (t_s - t0)
                            }
                        }
                    });
                }
            }
            if let Some(None) = self.last_outside {
                self.last_outside = Some(Some(t_s));
            }
            let band = SETTLING_FRACTION * final_value.abs();
            if (v - final_value).abs() > band {
                self.last_outside = Some(None);
            }
        } else {
            if let Some(last) = self.candidates.last_mut() {
                if last.1.is_none() {
                    last.1 = Some(t_s);
                }
            }
            // Candidates no larger than this sample can no longer be the last outside
            // any band this sample is outside of; those within 2 % of the peak so far
            // never will be (the peak only grows).
            let magnitude = (v - final_value).abs();
            while self.candidates.last().is_some_and(|c| c.0 <= magnitude) {
                self.candidates.pop();
            }
            let floor = SETTLING_FRACTION * self.peak_value.abs();
            if magnitude > floor {
                self.candidates.push((magnitude, None));
            }
            let keep = self.candidates.partition_point(|c| c.0 > floor);
            self.candidates.truncate(keep);
        }
        self.previous = Some((t_s, v));
        self.samples += 1;
    }

    /// The characteristics of the samples pushed (as [`step_metrics`]).
    pub fn finish(&self) -> StepMetrics {
        let final_value = self.final_value;
        let nonzero_final = final_value != 0.0;
        let overshoot_percent =
            nonzero_final.then(|| 100.0 * (self.peak_value - final_value) / final_value);
        let rise_time_s = match (self.t10, self.t90) {
            (Some(t10), Some(t90)) if nonzero_final => Some(t90 - t10),
            _ => None,
        };
        let settling_time_s = if nonzero_final {
            match self.last_outside {
                None => Some(0.0),
                Some(next) => next,
            }
        } else {
            let band = SETTLING_FRACTION * self.peak_value.abs();
            // The last candidate outside the final band is the last sample outside it.
            let k = self.candidates.partition_point(|c| c.0 > band);
            if k == 0 {
                Some(0.0)
            } else {
                self.candidates[k - 1].1
            }
        };
        StepMetrics {
            output: self.output,
            final_value,
            peak_value: self.peak_value,
            peak_time_s: self.peak_time_s,
            overshoot_percent,
            rise_time_s,
            settling_time_s,
        }
    }

    /// The number of samples pushed.
    pub fn samples(&self) -> usize {
        self.samples
    }
}
