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

use nalgebra::DVector;

use super::closed_loop::{LinearClosedLoop, Output};
use super::AnalysisError;
use crate::linalg::expm::Discretisation;

/// Largest number of samples a time response may have, so that a mistyped duration
/// cannot exhaust memory.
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
    let samples = match road {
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
            displacement_m.len()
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
            if !(n < MAX_SAMPLES as f64) {
                return Err(AnalysisError::TooManySamples {
                    samples: n,
                    limit: MAX_SAMPLES,
                });
            }
            n as usize + 1
        }
    };
    if samples > MAX_SAMPLES {
        return Err(AnalysisError::TooManySamples {
            samples: samples as f64,
            limit: MAX_SAMPLES,
        });
    }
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
    let mut values = vec![Vec::with_capacity(samples); outputs.len()];
    let mut time_s = Vec::with_capacity(samples);
    let mut road_m = Vec::with_capacity(samples);
    let mut x0 = road_at(0);
    let mut next = DVector::zeros(n);
    for k in 0..samples {
        time_s.push(k as f64 * time_step_s);
        road_m.push(x0);
        for (o, (c, d)) in maps.iter().enumerate() {
            let y = c.iter().zip(z.iter()).map(|(ci, zi)| ci * zi).sum::<f64>() + d * x0;
            values[o].push(y);
        }
        if z.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::NonFinite {
                what: format!("the state at t = {} s (the loop diverges)", time_s[k]),
            });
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
    Ok(TimeResponse {
        time_s,
        road_m,
        outputs: outputs.to_vec(),
        values,
    })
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
