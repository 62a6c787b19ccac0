//! The step characteristics of the whole vehicle: the exact final value, the peak and the
//! 2 % settling time of every output of a road step met by the front wheels at t = 0 and
//! by the rear ones L/V later ([`car_step_response_into`]).
//!
//! **Final values.** For an asymptotically stable loop ẋ = A x + B z_r with the wheels'
//! final heights u, the response tends to the equilibrium x_ss = −A⁻¹ B u, and each output
//! y = c x + d z_r to c x_ss + d u: one LU solve, exact to rounding. A value within
//! 1e−10 (Σ|c_i| ‖x_ss‖_∞ + Σ|d_j| ‖u‖_∞) of zero is written 0: the outputs that return
//! to 0 by symmetry or, as the accelerations and velocities, always.
//!
//! **Settling in bounded memory** ([`CarStepMetricsAccumulator`]). The settling time is
//! the time after the last sample outside a band of ±2 % around the final value
//! ([`SETTLING_FRACTION`], as the quarter car's step). With a non-zero final value the
//! band, 2 % of |final|, is known before the run and only the last time outside it is
//! kept. With a zero final value the band is 2 % of the peak, known only at the end: the
//! candidates are the samples larger in deviation than every later one (a stack of
//! decreasing deviation); a sample below 2 % of the peak so far can never count and is not
//! kept. So a response of any length is characterised in one pass.

use nalgebra::DVector;

pub use crate::analysis::time::SETTLING_FRACTION;
use crate::analysis::AnalysisError;

use super::response::{car_step_response_into, CarClosedLoop, CarOutput, CarStep};

/// The step characteristics of one output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarStepMetrics {
    /// The output.
    pub output: CarOutput,
    /// The exact final value (the output's unit, [`super::response::CarOutputKind::unit`]);
    /// `None` for a loop that is not asymptotically stable.
    pub final_value: Option<f64>,
    /// The sample of largest magnitude (the output's unit).
    pub peak_value: f64,
    /// Its time (s).
    pub peak_time_s: f64,
    /// The time after the last sample outside ±2 % around the final value (s); `None`
    /// when the response ends outside the band, or the loop is not stable.
    pub settling_time_s: Option<f64>,
}

/// Peak and settling time of one output, from its samples in one pass and bounded memory
/// (module documentation).
#[derive(Debug, Clone)]
pub struct CarStepMetricsAccumulator {
    output: CarOutput,
    final_value: Option<f64>,
    band: Option<f64>,
    peak_value: f64,
    peak_time_s: f64,
    /// Fixed band: the time after the last sample outside (`Some(None)`: the last sample
    /// was outside).
    last_outside: Option<Option<f64>>,
    /// Zero final value: (|deviation|, time of the next sample), decreasing deviation.
    candidates: Vec<(f64, Option<f64>)>,
}

impl CarStepMetricsAccumulator {
    /// An accumulator for `output`, whose exact final value is `final_value` (`None`: the
    /// loop does not settle; only the peak is measured).
    pub fn new(output: CarOutput, final_value: Option<f64>) -> Self {
        let band = final_value
            .filter(|v| *v != 0.0)
            .map(|v| SETTLING_FRACTION * v.abs());
        Self {
            output,
            final_value,
            band,
            peak_value: 0.0,
            peak_time_s: 0.0,
            last_outside: None,
            candidates: Vec::new(),
        }
    }

    /// Add the sample `v` at time `t` (s), times increasing.
    pub fn push(&mut self, t: f64, v: f64) {
        if v.abs() > self.peak_value.abs() {
            self.peak_value = v;
            self.peak_time_s = t;
        }
        let Some(final_value) = self.final_value else {
            return;
        };
        let deviation = (v - final_value).abs();
        if let Some(band) = self.band {
            if let Some(None) = self.last_outside {
                self.last_outside = Some(Some(t));
            }
            // A NaN sample counts as outside.
            if !(deviation <= band) {
                self.last_outside = Some(None);
            }
            return;
        }
        if let Some(top) = self.candidates.last_mut() {
            if top.1.is_none() {
                top.1 = Some(t);
            }
        }
        while self.candidates.last().is_some_and(|c| c.0 <= deviation) {
            self.candidates.pop();
        }
        if deviation > SETTLING_FRACTION * self.peak_value.abs() || deviation.is_nan() {
            self.candidates.push((deviation, None));
        }
    }

    /// The characteristics of the samples pushed.
    pub fn finish(self) -> CarStepMetrics {
        let settling_time_s = match (self.final_value, self.band) {
            (None, _) => None,
            (Some(_), Some(_)) => match self.last_outside {
                None => Some(0.0),
                Some(t) => t,
            },
            (Some(_), None) => {
                let band = SETTLING_FRACTION * self.peak_value.abs();
                match self.candidates.iter().rev().find(|c| !(c.0 <= band)) {
                    None => Some(0.0),
                    Some(c) => c.1,
                }
            }
        };
        CarStepMetrics {
            output: self.output,
            final_value: self.final_value,
            peak_value: self.peak_value,
            peak_time_s: self.peak_time_s,
            settling_time_s,
        }
    }
}

/// The exact final values of `outputs` after the whole of `step` (module documentation);
/// every entry `None` when the loop is not asymptotically stable.
///
/// # Errors
/// [`AnalysisError::SingularAt`] (at 0 Hz) when A is singular to working precision.
pub fn car_step_final_values(
    closed_loop: &CarClosedLoop,
    outputs: &[CarOutput],
    step: &CarStep,
) -> Result<Vec<Option<f64>>, AnalysisError> {
    if !closed_loop.is_stable() {
        return Ok(vec![None; outputs.len()]);
    }
    let wheels = step.input.wheels(&closed_loop.model, step.speed_m_per_s);
    let u = DVector::from_iterator(
        wheels.len(),
        wheels.iter().map(|&(a, _)| a * step.amplitude_m),
    );
    let x = (-&closed_loop.a)
        .lu()
        .solve(&(&closed_loop.b * &u))
        .ok_or(AnalysisError::SingularAt { frequency_hz: 0.0 })?;
    let (x_max, u_max) = (x.amax(), u.amax());
    Ok(outputs
        .iter()
        .map(|&o| {
            let (c, d) = closed_loop.output_map(o);
            let value = (&c * &x)[0] + (&d * &u)[0];
            // 1e-10 of the terms' size: far above the rounding of the LU solve of the
            // order-14 loop (about 1e-13 relative for its condition), far below any
            // physical static deflection.
            let scale = c.abs().sum() * x_max + d.abs().sum() * u_max;
            Some(if value.abs() <= 1e-10 * scale {
                0.0
            } else {
                value
            })
        })
        .collect())
}

/// The step characteristics of every output of `outputs` under `step`, in one pass over
/// the exact response (no samples kept).
///
/// # Errors
/// As [`car_step_response_into`] and [`car_step_final_values`].
pub fn car_step_metrics(
    closed_loop: &CarClosedLoop,
    outputs: &[CarOutput],
    step: &CarStep,
) -> Result<Vec<CarStepMetrics>, AnalysisError> {
    let finals = car_step_final_values(closed_loop, outputs, step)?;
    let mut online: Vec<CarStepMetricsAccumulator> = outputs
        .iter()
        .zip(finals)
        .map(|(&o, f)| CarStepMetricsAccumulator::new(o, f))
        .collect();
    car_step_response_into(closed_loop, outputs, step, |t, y| {
        for (m, v) in online.iter_mut().zip(y) {
            m.push(t, *v);
        }
        Ok(())
    })?;
    Ok(online
        .into_iter()
        .map(CarStepMetricsAccumulator::finish)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Study;
    use crate::vehicle::design::{car_law, CarController};
    use crate::vehicle::model::CarModel;
    use crate::vehicle::response::{CarInput, CarOutputKind};
    use crate::vehicle::VehicleModel;

    fn heave() -> CarOutput {
        CarOutput {
            kind: CarOutputKind::Heave,
            corner: None,
        }
    }

    /// 1 − e^(−t/τ) leaves the ±2 % band of its final value 1 for good at τ ln 50; the
    /// settling time is the sample after the last one outside, within one step of it.
    /// e^(−t/τ), final 0, peak 1 at t = 0, has the same settling time.
    #[test]
    fn settling_of_exponentials_is_tau_ln_50() {
        let (tau, h) = (0.1, 1e-4);
        let exact = tau * 50f64.ln();
        for (final_value, f) in [
            (
                1.0,
                Box::new(move |t: f64| 1.0 - (-t / tau).exp()) as Box<dyn Fn(f64) -> f64>,
            ),
            (0.0, Box::new(move |t: f64| (-t / tau).exp())),
        ] {
            let mut m = CarStepMetricsAccumulator::new(heave(), Some(final_value));
            for k in 0..20_000 {
                let t = k as f64 * h;
                m.push(t, f(t));
            }
            let r = m.finish();
            let ts = r.settling_time_s.expect("settles");
            assert!(ts >= exact && ts <= exact + h, "{ts} vs {exact}");
            let peak_time = if final_value == 0.0 {
                0.0
            } else {
                19_999.0 * h
            };
            assert!((r.peak_time_s - peak_time).abs() < 1e-12);
        }
        // Ending outside the band: no settling time; an unstable loop: none either.
        let mut m = CarStepMetricsAccumulator::new(heave(), Some(1.0));
        m.push(0.0, 0.0);
        m.push(1.0, 0.5);
        assert_eq!(m.finish().settling_time_s, None);
        let mut m = CarStepMetricsAccumulator::new(heave(), None);
        m.push(0.0, 2.0);
        let r = m.finish();
        assert_eq!((r.settling_time_s, r.peak_value), (None, 2.0));
    }

    /// The closed form: with every wheel raised by h the equilibrium is the whole car
    /// raised by h (every spring, tyre and damper at rest, every law's force 0), so heave
    /// ends at h and pitch, roll, travel and tyre deflection at 0 — for every stable law,
    /// and the exact response's last sample after 20 s agrees.
    #[test]
    fn final_values_of_an_in_phase_step_are_the_car_raised_by_h() {
        let study = Study::PASSENGER_CAR;
        let model = CarModel::of_kind(&study.car, VehicleModel::Full);
        let h = 0.01;
        let outputs: Vec<CarOutput> = [
            CarOutputKind::Heave,
            CarOutputKind::Pitch,
            CarOutputKind::Roll,
        ]
        .into_iter()
        .map(|kind| CarOutput { kind, corner: None })
        .chain(
            [CarOutputKind::Travel, CarOutputKind::Tyre]
                .into_iter()
                .map(|kind| CarOutput {
                    kind,
                    corner: Some(2),
                }),
        )
        .collect();
        let step = CarStep {
            input: CarInput::InPhase,
            speed_m_per_s: Some(20.0),
            amplitude_m: h,
            time_step_s: 1e-3,
            samples: 20_001,
        };
        for controller in CarController::ALL {
            let law = car_law(&study, &model, controller, None).expect("design");
            let closed_loop = CarClosedLoop::new(&model, &law);
            let finals = car_step_final_values(&closed_loop, &outputs, &step).expect("finals");
            // The LU solve of the order-14 loop: rounding of a few ulps of h.
            let heave = finals[0].expect("stable");
            assert!(
                (heave - h).abs() <= 1e-12 * h,
                "{controller:?} heave {heave}"
            );
            for f in &finals[1..] {
                assert_eq!(*f, Some(0.0), "{controller:?}");
            }
            let metrics = car_step_metrics(&closed_loop, &outputs, &step).expect("metrics");
            let mut last = vec![0.0; outputs.len()];
            car_step_response_into(&closed_loop, &outputs, &step, |_, y| {
                last.copy_from_slice(y);
                Ok(())
            })
            .expect("response");
            // 20 s is many times the slowest time constant of every law (< 1 s).
            assert!(
                (last[0] - h).abs() < 1e-6 * h,
                "{controller:?}: {}",
                last[0]
            );
            assert!(metrics[0].settling_time_s.is_some_and(|t| t < 20.0));
            assert!(metrics[0].peak_value >= h * (1.0 - 1e-6));
        }
    }
}
