//! Two results about the whole vehicle that follow from its linearity and its
//! mechanics, used to summarise a car without re-running its integrals.
//!
//! **Road classes scale the ride metrics.** Every output of a linear closed loop is a
//! linear function of the road, and two ISO 8608 roads of the same waviness w differ
//! only by the factor Gd₂(n0)/Gd₁(n0) of their spectra at every frequency (and on both
//! tracks, whose coherence depends on w alone). So every RMS value scales by
//! sqrt(Gd₂/Gd₁) exactly, and every mean product (a mean power) by Gd₂/Gd₁: the ISO
//! classes are a factor 4 apart in Gd(n0), 2 in every RMS value ([`class_rms_factor`],
//! [`scale_ride_metrics`]).
//!
//! **Invariant points of the corners.** In the quarter car with any force u between the
//! masses, the axle's equation m_u z̈_u = k_t (z_r − z_u) − F gives F = k_t Z_r at
//! ω₁ = sqrt(k_t/m_u) whatever the law: the body acceleration there is k_t/m_b per metre
//! of road for every law. In the half or full car each corner's force moves the whole
//! body, so the body point above a corner feels the other corners' forces too, and the
//! point survives only when the body decouples into independent corners: a pitch inertia
//! I_θ = m_s a b ([`decoupled`]), with the in-phase road (no roll). Then the body point
//! above a corner moves as a quarter car of body mass m_s b/L (front) or m_s a/L (rear),
//! shared by the axle's wheels, and its acceleration at ω₁ is k_t/m_b for every law
//! ([`corner_invariant_points`]).

use nalgebra::Complex;

use super::model::{Axle, CarModel, HEAVE};
use super::response::{transfer_matrix, CarClosedLoop, CarInput, CarOutput, CarOutputKind};
use super::ride::CarRideMetrics;
use super::{CarParameters, VehicleModel};
use crate::analysis::AnalysisError;
use crate::params::ParameterError;
use crate::road::{IsoRoad, RoadClass};

/// sqrt(Gd_to(n0)/Gd_from(n0)): the factor from an RMS value on a road of class `from`
/// to the same RMS value on a road of class `to` (dimensionless; 2 per class up, ½ per
/// class down), for any linear loop.
pub fn class_rms_factor(from: RoadClass, to: RoadClass) -> f64 {
    (to.geometric_mean_psd() / from.geometric_mean_psd()).sqrt()
}

/// The ride metrics `metrics` of a linear closed loop on the road `from`, carried over
/// to the road `to` of the same waviness (module documentation): every RMS value times
/// s = sqrt(Gd_to(n0)/Gd_from(n0)), the mean powers times s², the ISO 2631-1 reaction of
/// the scaled point vibration total value; the quadrature's relative error estimate and
/// evaluation count are those of the evaluation on `from`.
///
/// Errors: an invalid road, or roads of different waviness (the spectra's ratio then
/// depends on the frequency, so no single factor exists).
pub fn scale_ride_metrics(
    metrics: &CarRideMetrics,
    from: &IsoRoad,
    to: &IsoRoad,
) -> Result<CarRideMetrics, AnalysisError> {
    from.validate()?;
    to.validate()?;
    if to.waviness != from.waviness {
        return Err(ParameterError::new(
            "road.waviness",
            to.waviness,
            "1",
            format!(
                "the waviness of the evaluated road ({}): ride metrics scale between roads \
                 of one waviness only",
                crate::config::format_number(from.waviness)
            ),
        )
        .into());
    }
    let ratio = to.displacement_psd_at_reference_m3 / from.displacement_psd_at_reference_m3;
    let s = ratio.sqrt();
    let mut out = metrics.clone();
    out.seat_acceleration_rms *= s;
    out.seat_weighted_rms *= s;
    out.pitch_acceleration_rms *= s;
    out.pitch_weighted_rms *= s;
    out.roll_acceleration_rms *= s;
    out.roll_weighted_rms *= s;
    out.point_vibration_total_value *= s;
    for c in &mut out.corners {
        c.travel_rms_m *= s;
        c.tyre_load_ratio_rms *= s;
        c.force_rms_n *= s;
        c.power_mean_w *= ratio;
        c.power_abs_mean_w *= ratio;
    }
    if !out.point_vibration_total_value.is_finite() {
        return Err(AnalysisError::NonFinite {
            what: "a scaled ride metric".into(),
        });
    }
    out.comfort = crate::comfort::comfort_label(out.point_vibration_total_value)?;
    Ok(out)
}

/// The car `car` with the pitch inertia I_θ = m_s a b (kg·m²) that decouples its front
/// and rear corners (a "dynamic index" of 1); every other value kept.
pub fn decoupled(car: &CarParameters) -> CarParameters {
    let mut c = *car;
    c.body.pitch_inertia =
        car.body.mass * car.geometry.front_axle_to_cg * car.geometry.rear_axle_to_cg;
    c
}

/// One corner at its quarter car's invariant frequency.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CornerInvariant {
    /// The corner (`fl`, `fr`, `rl`, `rr`; half car `f`, `r`).
    pub corner: &'static str,
    /// f₁ = sqrt(k_t/m_u)/2π, the corner's quarter-car invariant frequency (Hz).
    pub frequency_hz: f64,
    /// k_t/m_b with m_b the body mass the corner carries in the decoupled car (m_s b/L or
    /// m_s a/L, over the axle's wheels): the decoupled car's value at f₁
    /// ((m/s²)/m, per metre of road).
    pub decoupled_prediction: f64,
    /// |z̈_b/Z_r| at f₁: the acceleration of the body point above the corner per metre of
    /// the in-phase road ((m/s²)/m).
    pub body_acceleration: f64,
}

/// Each corner's body-point acceleration at its quarter car's invariant frequency
/// (module documentation) under the in-phase road at `speed_m_per_s` (the rear wheels
/// L/V later; `None`: every wheel at once), beside the decoupled car's law-independent
/// value.
pub fn corner_invariant_points(
    closed_loop: &CarClosedLoop,
    speed_m_per_s: Option<f64>,
) -> Result<Vec<CornerInvariant>, AnalysisError> {
    let model: &CarModel = &closed_loop.model;
    let full = model.kind == VehicleModel::Full;
    let of = |kind| closed_loop.output_map(CarOutput { kind, corner: None });
    let (heave, pitch, roll) = (
        of(CarOutputKind::HeaveAcceleration),
        of(CarOutputKind::PitchAcceleration),
        of(CarOutputKind::RollAcceleration),
    );
    let wheels = CarInput::InPhase.wheels(model, speed_m_per_s);
    let body_mass = model.mass[(HEAVE, HEAVE)];
    let wheels_per_axle = if full { 2.0 } else { 1.0 };
    let mut out = Vec::with_capacity(model.corner_count());
    for c in &model.corners {
        // z̈_b = z̈ + x θ̈ + y φ̈ at the corner.
        let map = (
            &heave.0 + &pitch.0 * c.x_m + &roll.0 * if full { c.y_m } else { 0.0 },
            &heave.1 + &pitch.1 * c.x_m + &roll.1 * if full { c.y_m } else { 0.0 },
        );
        let kt = c.values.tyre_stiffness;
        let f1 = (kt / c.values.axle_mass).sqrt() / std::f64::consts::TAU;
        let h = transfer_matrix(closed_loop, std::slice::from_ref(&map), f1)?;
        let w = std::f64::consts::TAU * f1;
        let mut y = Complex::new(0.0, 0.0);
        for (j, (amplitude, tau)) in wheels.iter().enumerate() {
            y += h[(0, j)] * Complex::from_polar(*amplitude, -w * tau);
        }
        let carried = body_mass * model_share(model, c.axle) / wheels_per_axle;
        let body_acceleration = y.norm();
        if !body_acceleration.is_finite() {
            return Err(AnalysisError::NonFinite {
                what: format!("the body acceleration above corner {}", c.name),
            });
        }
        out.push(CornerInvariant {
            corner: c.name,
            frequency_hz: f1,
            decoupled_prediction: kt / carried,
            body_acceleration,
        });
    }
    Ok(out)
}

/// The lever-rule share of the body's weight on `axle`: b/L on the front, a/L on the
/// rear.
fn model_share(model: &CarModel, axle: Axle) -> f64 {
    let a = model
        .corners
        .iter()
        .find(|c| c.axle == Axle::Front)
        .map_or(0.0, |c| c.x_m);
    let b = model
        .corners
        .iter()
        .find(|c| c.axle == Axle::Rear)
        .map_or(0.0, |c| -c.x_m);
    match axle {
        Axle::Front => b / (a + b),
        Axle::Rear => a / (a + b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Study;
    use crate::vehicle::design::{car_law, CarController};
    use crate::vehicle::ride::{car_ride_metrics, CarRoad, RIDE_TOLERANCE};

    #[test]
    fn the_class_factor_is_two_per_class() {
        assert_eq!(class_rms_factor(RoadClass::C, RoadClass::D), 2.0);
        assert_eq!(class_rms_factor(RoadClass::C, RoadClass::A), 0.25);
        assert_eq!(class_rms_factor(RoadClass::B, RoadClass::B), 1.0);
    }

    /// The scaled metrics equal a direct evaluation on the other class to the
    /// integrals' tolerance (each RMS value is the square root of an integral with a
    /// relative error below RIDE_TOLERANCE, so it agrees to about half of it; 10× margin
    /// for the two evaluations' independent errors).
    #[test]
    fn scaling_a_class_equals_evaluating_it() {
        let study = Study::PASSENGER_CAR;
        let model = CarModel::new(&study.car).unwrap();
        let law = car_law(&study, &model, CarController::Decentralised, None).unwrap();
        let cl = CarClosedLoop::new(&model, &law);
        let road = |class| CarRoad {
            road: IsoRoad::from_class(class),
            speed_m_per_s: 20.0,
            track_width_m: 1.522,
        };
        let c = car_ride_metrics(&cl, &road(RoadClass::C)).unwrap();
        let a = car_ride_metrics(&cl, &road(RoadClass::A)).unwrap();
        let scaled = scale_ride_metrics(
            &c,
            &IsoRoad::from_class(RoadClass::C),
            &IsoRoad::from_class(RoadClass::A),
        )
        .unwrap();
        let close = |x: f64, y: f64, what: &str| {
            assert!(
                (x - y).abs() <= 10.0 * RIDE_TOLERANCE * y.abs(),
                "{what}: scaled {x} vs direct {y}"
            );
        };
        close(scaled.seat_weighted_rms, a.seat_weighted_rms, "a_wz");
        close(
            scaled.point_vibration_total_value,
            a.point_vibration_total_value,
            "a_v",
        );
        close(scaled.roll_weighted_rms, a.roll_weighted_rms, "a_wrx");
        for (s, d) in scaled.corners.iter().zip(&a.corners) {
            close(s.travel_rms_m, d.travel_rms_m, "travel");
            close(s.tyre_load_ratio_rms, d.tyre_load_ratio_rms, "tyre load");
            close(s.force_rms_n, d.force_rms_n, "force");
            close(s.power_abs_mean_w, d.power_abs_mean_w, "|power|");
        }
        assert_eq!(scaled.comfort, a.comfort);
        // A different waviness has no single factor.
        let wavy = IsoRoad::new(256e-6, 2.5).unwrap();
        assert!(scale_ride_metrics(&c, &IsoRoad::from_class(RoadClass::C), &wavy).is_err());
    }

    /// The decoupled car keeps each corner's invariant point under every law (to the
    /// complex solves' rounding, ~1e−12 relative); the preset's coupled car does not.
    #[test]
    fn the_invariant_point_survives_only_decoupled() {
        let study = Study::PASSENGER_CAR;
        for kind in [VehicleModel::Full, VehicleModel::Half] {
            let spread = |car: &CarParameters| -> Vec<f64> {
                let model = CarModel::of_kind(car, kind);
                let mut per_corner: Vec<Vec<(f64, f64)>> = vec![Vec::new(); model.corner_count()];
                for controller in [
                    CarController::Passive,
                    CarController::Centralised,
                    CarController::Decentralised,
                    CarController::Skyhook,
                ] {
                    let law = car_law(&study, &model, controller, None).unwrap();
                    let cl = CarClosedLoop::new(&model, &law);
                    for (k, p) in corner_invariant_points(&cl, Some(20.0))
                        .unwrap()
                        .into_iter()
                        .enumerate()
                    {
                        per_corner[k].push((p.body_acceleration, p.decoupled_prediction));
                    }
                }
                per_corner
                    .iter()
                    .map(|v| v.iter().map(|(x, p)| (x - p).abs() / p).fold(0.0, f64::max))
                    .collect()
            };
            for s in spread(&decoupled(&study.car)) {
                assert!(s < 1e-9, "{kind}: decoupled spread {s}");
            }
            // The coupled car: the point is lost (a finding; the preset's value moves
            // more than a percent off k_t/m_b at some corner).
            let coupled = spread(&study.car);
            assert!(coupled.iter().any(|&s| s > 1e-2), "{kind}: {coupled:?}");
        }
    }
}
