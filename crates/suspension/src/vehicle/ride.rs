//! Exact ride metrics of a half or full car on a correlated two-track ISO 8608 road at a
//! speed: whole-body ISO 2631-1 comfort at the seat, tyre-load variation, travel, force
//! and power at every corner (docs/model.md section 4.5).
//!
//! The road heights under the wheels have the one-sided PSD matrix S(f) of
//! [`crate::road::full_car_input_psd`] (the half car: [`crate::road::half_car_input_psd`]):
//! each track the ISO 8608 spectrum, the left–right coherence of an isotropic surface and
//! the rear wheels L/V behind the front ones. With H(f) the loop's transfer matrix
//! (outputs × wheels, [`super::response::transfer_matrix`]) each output pair has the
//! cross-spectrum Φ_kl = Σ_ij conj(H_ki) S_ij H_lj, so
//!
//! ```text
//!     E[y_k²] = ∫_0^∞ Φ_kk df,   E[y_k y_l] = ∫_0^∞ Re Φ_kl df,
//!     a_w² = ∫_0^∞ |W(j2πf)|² Φ_kk df   (W = Wk at the seat, We for pitch and roll)
//! ```
//!
//! Neither the coherence (Bessel functions) nor the delay e^{−jωL/V} is rational, so no
//! Lyapunov equation applies: the integrals are computed together by the adaptive
//! Gauss–Kronrod quadrature of [`crate::analysis::spectral`], with its error control,
//! the loop's resonances as breakpoints. Each frequency costs one solve through the
//! loop's Hessenberg form ([`super::response::CarTransfer`]) for the responses to each
//! track's front and rear wheels, and only the cross-spectra the metrics need are formed.
//!
//! A law that feeds the measured road (tyre deflections) straight through to its forces
//! has outputs y = c x + d z_r with d ≠ 0 on both axles: their spectra fall only as the
//! road's, and the front–rear term d_k S d_l cos(2π f L/V) oscillates to the highest
//! frequencies. Above 100 Hz that term, a known scalar function of f (the road's PSD, the
//! coherence, the weighting), is integrated apart without any solve, to a quarter of the
//! tolerance on each quantity's scale; the solves integrate the rest, which falls faster,
//! so the band they must resolve ends much lower. The comfort total is the point vibration total
//! value a_v = √(a_wz² + (0.63 a_wrx)² + (0.40 a_wry)²) (ISO 2631-1 clause 8.2, seat
//! surface), and its Annex C reaction. The mean absolute power assumes Gaussian signals,
//! as the quarter car's does.

use nalgebra::Complex;

#[cfg(test)]
use super::response::transfer_matrix;
use super::response::{CarClosedLoop, CarOutput, CarOutputKind, CarTransfer};
use super::VehicleModel;
use crate::analysis::spectral::{integrate_spectra, resonance_breakpoints_hz, SpectralOptions};
use crate::analysis::stochastic::gaussian_mean_abs_product;
use crate::analysis::AnalysisError;
use crate::comfort::{self, point_vibration_total_value, Weighting};
use crate::params::{require_positive, ParameterError};
use crate::road::IsoRoad;

/// The road of a ride study: the surface, the speed and the track width of the coherence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarRoad {
    /// The ISO 8608 surface (each track's spectrum).
    pub road: IsoRoad,
    /// V, the speed (m/s), > 0.
    pub speed_m_per_s: f64,
    /// B, the distance between the left and right wheel tracks (m), > 0 (the full car's
    /// mean track; unused by the half car).
    pub track_width_m: f64,
}

impl CarRoad {
    /// Check the speed and the track width.
    pub fn validate(&self) -> Result<(), ParameterError> {
        require_positive("--speed", self.speed_m_per_s, "m/s")?;
        require_positive("--track-width", self.track_width_m, "m")?;
        Ok(())
    }
}

/// One corner's ride figures.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CornerRide {
    /// The corner (`fl`, …; the half car `f`, `r`).
    pub corner: &'static str,
    /// RMS suspension travel (m).
    pub travel_rms_m: f64,
    /// RMS dynamic tyre load over the static wheel load (1).
    pub tyre_load_ratio_rms: f64,
    /// RMS actuator force (N).
    pub force_rms_n: f64,
    /// Mean power the actuator delivers, E[u (ż_b − ż_u)] (W; negative: it dissipates).
    pub power_mean_w: f64,
    /// Mean absolute power E|u (ż_b − ż_u)| (W), for Gaussian signals.
    pub power_abs_mean_w: f64,
}

/// The ride metrics of one law on one road.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarRideMetrics {
    /// RMS vertical acceleration at the seat (m/s²), unweighted.
    pub seat_acceleration_rms: f64,
    /// a_wz: Wk-weighted RMS vertical acceleration at the seat (m/s²).
    pub seat_weighted_rms: f64,
    /// RMS pitch acceleration θ̈ (rad/s²).
    pub pitch_acceleration_rms: f64,
    /// a_wry: We-weighted RMS pitch acceleration (rad/s²).
    pub pitch_weighted_rms: f64,
    /// RMS roll acceleration φ̈ (rad/s²; 0 on the half car).
    pub roll_acceleration_rms: f64,
    /// a_wrx: We-weighted RMS roll acceleration (rad/s²; 0 on the half car).
    pub roll_weighted_rms: f64,
    /// a_v, the point vibration total value at the seat (m/s²).
    pub point_vibration_total_value: f64,
    /// ISO 2631-1 Annex C reaction(s) of a_v.
    pub comfort: String,
    /// Per corner, in the model's order.
    pub corners: Vec<CornerRide>,
    /// The largest relative error estimate of the integrals (their quadrature's).
    pub relative_error_estimate: f64,
    /// Integrand evaluations (one complex solve each).
    pub evaluations: usize,
}

/// Relative tolerance of the ride integrals: far below the third printed digit, and
/// loose enough that the delay's oscillating tails converge in a few thousand
/// evaluations.
pub const RIDE_TOLERANCE: f64 = 1e-6;

/// The frequency (Hz) above which the road feedthrough's oscillating term is integrated
/// apart from the solves (see `RideSpectra::feedthrough_split_hz`): well above the wheel
/// hop, where the feedthrough dominates the outputs that have one. A root-panel boundary
/// of the ride's quadrature (0.01 Hz × 10^(16/4)), so no panel straddles it.
const FEEDTHROUGH_SPLIT_HZ: f64 = 100.0;

/// The least number of delay periods τ below the split for it to be used: a shorter delay
/// (a very high speed) barely oscillates, and the whole integrand is left to the solves.
const FEEDTHROUGH_MIN_PERIODS: f64 = 1.0;

/// The part of the ride tolerance (on each quantity's scale) the feedthrough term's
/// separate integral may take.
const FEEDTHROUGH_SHARE: f64 = 0.25;

/// The ride metrics of a closed loop on `road` (exact up to the quadrature's tolerance).
pub fn car_ride_metrics(
    closed_loop: &CarClosedLoop,
    road: &CarRoad,
) -> Result<CarRideMetrics, AnalysisError> {
    ride_metrics(closed_loop, road, true)
}

/// [`car_ride_metrics`], with the road feedthrough's high-frequency oscillating term
/// integrated apart (`split`, the default) or left to the solves (the tests' second
/// route).
fn ride_metrics(
    closed_loop: &CarClosedLoop,
    road: &CarRoad,
    split: bool,
) -> Result<CarRideMetrics, AnalysisError> {
    road.validate()?;
    closed_loop.require_stable()?;
    let model = &closed_loop.model;
    let full = model.kind == VehicleModel::Full;
    let nc = model.corner_count();
    let body = [
        CarOutputKind::SeatAcceleration,
        CarOutputKind::PitchAcceleration,
        CarOutputKind::RollAcceleration,
    ];
    let per_corner = [
        CarOutputKind::Travel,
        CarOutputKind::TyreLoadRatio,
        CarOutputKind::Force,
        CarOutputKind::ExtensionRate,
    ];
    let mut outputs: Vec<CarOutput> = body
        .iter()
        .map(|&kind| CarOutput { kind, corner: None })
        .collect();
    for i in 0..nc {
        outputs.extend(per_corner.iter().map(|&kind| CarOutput {
            kind,
            corner: Some(i),
        }));
    }
    let maps: Vec<_> = outputs.iter().map(|&o| closed_loop.output_map(o)).collect();
    // The quantities: seat, seat·Wk, pitch, pitch·We, roll, roll·We, then per corner
    // travel, tyre load, force, extension rate and the force–rate cross term. Each is
    // integrated as two integrands, its smooth part and the delay's oscillating part
    // (whose tolerance is set by the smooth part's size).
    let m = 6 + 5 * nc;
    let poles = crate::linalg::eigenvalues(&closed_loop.a).unwrap_or_default();
    let pairs = quantity_pairs(nc);
    let mut spectra = RideSpectra::new(closed_loop, &maps, road, pairs.clone())?;
    let split = if split {
        spectra.feedthrough_split_hz()
    } else {
        None
    };
    spectra.split_hz = split;
    let mut breakpoints_hz = resonance_breakpoints_hz(&poles);
    breakpoints_hz.extend(split);
    let options = SpectralOptions {
        relative_tolerance: RIDE_TOLERANCE,
        panels_per_decade: 4,
        max_panels: 20_000,
        breakpoints_hz,
        tolerance_reference: (0..2 * m).map(|k| k % m).collect(),
        // The oscillating parts vary as cos(2π f L/V + φ).
        oscillation_rad_per_hz: (0..2 * m)
            .map(|k| {
                if k < m {
                    0.0
                } else {
                    std::f64::consts::TAU * model.wheelbase_m / road.speed_m_per_s
                }
            })
            .collect(),
        ..SpectralOptions::default()
    };
    let (mut smooth, mut oscillating) = (vec![0.0; m], vec![0.0; m]);
    let integral = integrate_spectra(
        2 * m,
        |f: f64, g: &mut [f64]| -> Result<(), AnalysisError> {
            spectra.fill(f, &mut smooth, &mut oscillating)?;
            let wk = comfort::weighting::magnitude(Weighting::Wk, f)?.powi(2);
            let we = comfort::weighting::magnitude(Weighting::We, f)?.powi(2);
            for (q, &(k, _, weight)) in pairs.iter().enumerate() {
                let w = match weight {
                    Weight::None => 1.0,
                    Weight::Wk => wk,
                    Weight::We => we,
                };
                // The half car has no roll: exactly zero, not rounding to integrate.
                let zero = !full && k == 2;
                g[q] = if zero { 0.0 } else { w * smooth[q] };
                g[m + q] = if zero { 0.0 } else { w * oscillating[q] };
            }
            Ok(())
        },
        &options,
    )?;
    // The feedthrough's oscillating part above the split, integrated apart (no solve).
    let tail = match split {
        Some(split_hz) => {
            let scales: Vec<f64> = (0..m)
                .map(|q| integral.absolute_integrals[q].max(integral.absolute_integrals[m + q]))
                .collect();
            spectra.feedthrough_tail(split_hz, &scales)?
        }
        None => vec![(0.0, 0.0); m],
    };
    let sum: Vec<f64> = (0..m)
        .map(|q| integral.values[q] + integral.values[m + q] + tail[q].0)
        .collect();
    let error: Vec<f64> = (0..m)
        .map(|q| integral.error_estimates[q] + integral.error_estimates[m + q] + tail[q].1)
        .collect();
    let scale: Vec<f64> = (0..m)
        .map(|q| integral.absolute_integrals[q].max(integral.absolute_integrals[m + q]))
        .collect();
    let integral = Summed {
        values: sum,
        error_estimates: error,
        absolute_integrals: scale,
        evaluations: integral.evaluations,
    };
    let v = &integral.values;
    let rms = |x: f64| x.max(0.0).sqrt();
    let relative_error_estimate = integral
        .error_estimates
        .iter()
        .zip(&integral.absolute_integrals)
        .map(|(e, a)| if *a > 0.0 { e / a } else { 0.0 })
        .fold(0.0, f64::max);
    let corners = (0..nc)
        .map(|c| {
            let out = 6 + 5 * c;
            CornerRide {
                corner: model.corners[c].name,
                travel_rms_m: rms(v[out]),
                tyre_load_ratio_rms: rms(v[out + 1]),
                force_rms_n: rms(v[out + 2]),
                power_mean_w: v[out + 4],
                power_abs_mean_w: gaussian_mean_abs_product(v[out + 2], v[out + 3], v[out + 4]),
            }
        })
        .collect();
    let (a_wz, a_wry, a_wrx) = (rms(v[1]), rms(v[3]), if full { rms(v[5]) } else { 0.0 });
    let a_v = point_vibration_total_value(a_wz, a_wrx, a_wry)?;
    let metrics = CarRideMetrics {
        seat_acceleration_rms: rms(v[0]),
        seat_weighted_rms: a_wz,
        pitch_acceleration_rms: rms(v[2]),
        pitch_weighted_rms: a_wry,
        roll_acceleration_rms: if full { rms(v[4]) } else { 0.0 },
        roll_weighted_rms: a_wrx,
        point_vibration_total_value: a_v,
        comfort: comfort::comfort_label(a_v)?,
        corners,
        relative_error_estimate,
        evaluations: integral.evaluations,
    };
    let mut figures = vec![
        metrics.seat_acceleration_rms,
        metrics.pitch_acceleration_rms,
        metrics.roll_acceleration_rms,
        a_v,
    ];
    for c in &metrics.corners {
        figures.extend([
            c.travel_rms_m,
            c.tyre_load_ratio_rms,
            c.force_rms_n,
            c.power_mean_w,
            c.power_abs_mean_w,
        ]);
    }
    let finite = figures.iter().all(|x| x.is_finite());
    if !finite {
        return Err(AnalysisError::NonFinite {
            what: "a ride metric".into(),
        });
    }
    Ok(metrics)
}

struct Summed {
    values: Vec<f64>,
    error_estimates: Vec<f64>,
    absolute_integrals: Vec<f64>,
    evaluations: usize,
}

/// The weighting of a quantity's integrand.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Weight {
    None,
    Wk,
    We,
}

/// The index of a weighting among 1, Wk², We² (the feedthrough tail's basis integrals).
fn weight_index(weight: Weight) -> usize {
    match weight {
        Weight::None => 0,
        Weight::Wk => 1,
        Weight::We => 2,
    }
}

/// The quantities as (output k, output l, weighting) over the outputs of
/// [`car_ride_metrics`]: the seat, pitch and roll accelerations (outputs 0–2), then per
/// corner c the outputs 3 + 4c … (travel, tyre load, force, extension rate).
fn quantity_pairs(corners: usize) -> Vec<(usize, usize, Weight)> {
    let mut v = vec![
        (0, 0, Weight::None),
        (0, 0, Weight::Wk),
        (1, 1, Weight::None),
        (1, 1, Weight::We),
        (2, 2, Weight::None),
        (2, 2, Weight::We),
    ];
    for c in 0..corners {
        let b = 3 + 4 * c;
        v.extend([
            (b, b, Weight::None),
            (b + 1, b + 1, Weight::None),
            (b + 2, b + 2, Weight::None),
            (b + 3, b + 3, Weight::None),
            (b + 2, b + 3, Weight::None),
        ]);
    }
    v
}

/// The road inputs of [`RideSpectra`] as wheel weights (corners × inputs): per track t,
/// its front wheels (column 2t) and its rear wheels (column 2t + 1). The full car's tracks
/// are the sum (Z_L + Z_R)/2 and the difference (Z_L − Z_R)/2 (corners fl, fr, rl, rr),
/// the half car's the one track (corners f, r).
fn track_weights(full: bool) -> nalgebra::DMatrix<f64> {
    if full {
        nalgebra::DMatrix::from_column_slice(
            4,
            4,
            &[
                1.0, 1.0, 0.0, 0.0, //
                0.0, 0.0, 1.0, 1.0, //
                1.0, -1.0, 0.0, 0.0, //
                0.0, 0.0, 1.0, -1.0,
            ],
        )
    } else {
        nalgebra::DMatrix::identity(2, 2)
    }
}

/// The real parts of the cross-spectra Φ_kl of chosen output pairs, split as in
/// [`output_spectra`] into the part without the wheelbase delay and the delay's
/// oscillating part, from one Hessenberg evaluation per frequency ([`CarTransfer`]) of
/// the outputs' responses to each track's front and rear wheels.
struct RideSpectra {
    transfer: CarTransfer,
    /// H(j2πf), outputs × (tracks × {front, rear}), row-major.
    h: Vec<Complex<f64>>,
    pairs: Vec<(usize, usize, Weight)>,
    full: bool,
    road: CarRoad,
    delay_s: f64,
    /// Per pair and track t, c_t = d_ak d_bl + d_bk d_al: the road feedthrough D's
    /// product between the track's front (a) and rear (b) wheels, so that the pair's
    /// oscillating part has the feedthrough term Σ_t S_t c_t cos(2π f τ).
    feedthrough: Vec<[f64; 2]>,
    /// Above this frequency (Hz) [`RideSpectra::fill`] leaves the feedthrough term out of
    /// the oscillating parts ([`RideSpectra::feedthrough_split_hz`]).
    split_hz: Option<f64>,
}

impl RideSpectra {
    fn new(
        closed_loop: &CarClosedLoop,
        maps: &[(nalgebra::RowDVector<f64>, nalgebra::RowDVector<f64>)],
        road: &CarRoad,
        pairs: Vec<(usize, usize, Weight)>,
    ) -> Result<Self, AnalysisError> {
        let model = &closed_loop.model;
        let full = model.kind == VehicleModel::Full;
        let weights = track_weights(full);
        let transfer = CarTransfer::new(closed_loop, maps, &weights)?;
        let h = vec![Complex::new(0.0, 0.0); transfer.outputs() * transfer.inputs()];
        let q = transfer.inputs();
        let dw: Vec<f64> = maps
            .iter()
            .flat_map(|(_, d)| {
                let row = d * &weights;
                (0..q).map(move |j| row[j])
            })
            .collect();
        let feedthrough = pairs
            .iter()
            .map(|&(k, l, _)| {
                let mut c = [0.0; 2];
                for (t, ct) in c.iter_mut().enumerate().take(q / 2) {
                    let (ak, bk) = (dw[k * q + 2 * t], dw[k * q + 2 * t + 1]);
                    let (al, bl) = (dw[l * q + 2 * t], dw[l * q + 2 * t + 1]);
                    *ct = ak * bl + bk * al;
                }
                c
            })
            .collect();
        let delay_s = model.wheelbase_m / road.speed_m_per_s;
        let mut spectra = Self {
            transfer,
            h,
            pairs,
            full,
            road: *road,
            delay_s,
            feedthrough,
            split_hz: None,
        };
        spectra.split_hz = spectra.feedthrough_split_hz();
        Ok(spectra)
    }

    /// Where the road feedthrough's oscillating term is split off, or `None` where it is
    /// zero (no pair has a feedthrough on both axles of a track) or the delay is too short
    /// to oscillate below it (fewer than [`FEEDTHROUGH_MIN_PERIODS`] periods).
    ///
    /// The feedthrough D of the road makes an output's spectrum fall only as the road's
    /// does, and its term between the front and rear wheels oscillates as cos(2π f τ) to
    /// the highest frequencies, where resolving it took most of the evaluations. Above
    /// the split, that term is a known scalar function of f (the road's PSD, the
    /// coherence, the weighting), integrated on its own without any solve
    /// ([`RideSpectra::feedthrough_tail`]); what the solves integrate there, the
    /// oscillating part less that term, falls faster.
    fn feedthrough_split_hz(&self) -> Option<f64> {
        let any = self.feedthrough.iter().flatten().any(|c| *c != 0.0);
        (any && FEEDTHROUGH_SPLIT_HZ * self.delay_s >= FEEDTHROUGH_MIN_PERIODS)
            .then_some(FEEDTHROUGH_SPLIT_HZ)
    }

    /// Σ_t S_t(f) c_t of every pair at `f_hz` is `psd_sum·(c_0 + c_1)/2 + psd_diff·(c_0 −
    /// c_1)/2` on the full car (S_0,1 = G (1 ± ρ)/2): G and G ρ; the half car's G c_0.
    fn feedthrough_term(&self, p: usize, g: f64, g_rho: f64) -> f64 {
        let c = self.feedthrough[p];
        if self.full {
            0.5 * (g * (c[0] + c[1]) + g_rho * (c[0] - c[1]))
        } else {
            g * c[0]
        }
    }

    /// ∫_split^∞ w(f) Σ_t S_t(f) c_t cos(2π f τ) df of every pair (its weighting w), with
    /// its error estimate: six scalar integrals (G and G ρ, times 1, Wk² and We²) by the
    /// same adaptive quadrature with its oscillation bound, combined per pair, each
    /// pair's error within [`FEEDTHROUGH_SHARE`] of the ride tolerance on its scale
    /// `scales[p]` (the pair's ∫|g| df from the solves).
    fn feedthrough_tail(
        &self,
        split_hz: f64,
        scales: &[f64],
    ) -> Result<Vec<(f64, f64)>, AnalysisError> {
        let k = std::f64::consts::TAU * self.delay_s;
        let mut options = SpectralOptions {
            relative_tolerance: 0.1,
            // Four zero root panels below the split: no low-frequency tail.
            lower_hz: split_hz / 10.0,
            upper_hz: split_hz * 10.0,
            min_hz: split_hz / 10.0,
            panels_per_decade: 4,
            max_panels: 20_000,
            breakpoints_hz: vec![split_hz],
            oscillation_rad_per_hz: vec![k; 6],
            ..SpectralOptions::default()
        };
        let road = self.road;
        let full = self.full;
        let integrand = |f: f64, out: &mut [f64]| -> Result<(), AnalysisError> {
            if f < split_hz {
                return Ok(());
            }
            let g = road.road.temporal_psd(f, road.speed_m_per_s)?;
            let rho = if full {
                crate::road::left_right_coherence(
                    f / road.speed_m_per_s,
                    road.track_width_m,
                    road.road.waviness,
                )?
            } else {
                0.0
            };
            let c = (k * f).cos();
            let wk = comfort::weighting::magnitude(Weighting::Wk, f)?.powi(2);
            let we = comfort::weighting::magnitude(Weighting::We, f)?.powi(2);
            for (i, w) in [1.0, wk, we].into_iter().enumerate() {
                out[2 * i] = w * g * c;
                out[2 * i + 1] = w * g * rho * c;
            }
            Ok(())
        };
        // The error each pair may take: a quarter of the ride's tolerance on its scale
        // (the pair's ∫|g| from the solves), shared by its two basis integrals. The first,
        // coarse pass (ε = 0.1) gives each basis integral's magnitude ∫|g|, hence the
        // relative tolerance that meets every pair's share.
        let allowed = |basis: usize| -> f64 {
            (0..self.pairs.len())
                .filter(|&p| weight_index(self.pairs[p].2) == basis / 2)
                .map(|p| {
                    let c = self.feedthrough[p];
                    let coefficient = if !full {
                        if basis.is_multiple_of(2) {
                            c[0].abs()
                        } else {
                            0.0
                        }
                    } else if basis.is_multiple_of(2) {
                        0.5 * (c[0] + c[1]).abs()
                    } else {
                        0.5 * (c[0] - c[1]).abs()
                    };
                    if coefficient > 0.0 {
                        0.5 * FEEDTHROUGH_SHARE * RIDE_TOLERANCE * scales[p] / coefficient
                    } else {
                        f64::INFINITY
                    }
                })
                .fold(f64::INFINITY, f64::min)
        };
        let coarse = integrate_spectra(6, integrand, &options)?;
        let epsilon = (0..6)
            .map(|i| {
                let a = coarse.absolute_integrals[i];
                if a > 0.0 {
                    allowed(i) / a
                } else {
                    f64::INFINITY
                }
            })
            .fold(0.1f64, f64::min)
            .max(crate::analysis::spectral::MIN_RELATIVE_TOLERANCE);
        let basis = if epsilon < options.relative_tolerance {
            options.relative_tolerance = epsilon;
            integrate_spectra(6, integrand, &options)?
        } else {
            coarse
        };
        Ok((0..self.pairs.len())
            .map(|p| {
                let i = weight_index(self.pairs[p].2);
                let value = self.feedthrough_term(p, basis.values[2 * i], basis.values[2 * i + 1]);
                let c = self.feedthrough[p];
                let error = if full {
                    0.5 * ((c[0] + c[1]).abs() * basis.error_estimates[2 * i]
                        + (c[0] - c[1]).abs() * basis.error_estimates[2 * i + 1])
                } else {
                    c[0].abs() * basis.error_estimates[2 * i]
                };
                (value, error)
            })
            .collect())
    }

    /// Re Φ_kl at `f_hz` of every pair, its smooth part into `smooth` and its oscillating
    /// part into `oscillating` (one value per pair).
    fn fill(
        &mut self,
        f_hz: f64,
        smooth: &mut [f64],
        oscillating: &mut [f64],
    ) -> Result<(), AnalysisError> {
        self.transfer.evaluate(f_hz, &mut self.h)?;
        let q = self.transfer.inputs();
        let g = self.road.road.temporal_psd(f_hz, self.road.speed_m_per_s)?;
        let psd = if self.full {
            let n = f_hz / self.road.speed_m_per_s;
            let rho = crate::road::left_right_coherence(
                n,
                self.road.track_width_m,
                self.road.road.waviness,
            )?;
            [0.5 * g * (1.0 + rho), 0.5 * g * (1.0 - rho)]
        } else {
            [g, 0.0]
        };
        let e = Complex::from_polar(1.0, -std::f64::consts::TAU * f_hz * self.delay_s);
        // Above the split the feedthrough's oscillating term is integrated apart.
        let split = self.split_hz.is_some_and(|s| f_hz >= s);
        let (g_rho, cos) = (psd[0] - psd[1], e.re);
        let h = &self.h;
        for (p, &(k, l, _)) in self.pairs.iter().enumerate() {
            let (mut sm, mut os) = (0.0, 0.0);
            for (t, &s) in psd.iter().enumerate().take(q / 2) {
                let (ak, bk) = (h[k * q + 2 * t], h[k * q + 2 * t + 1]);
                let (al, bl) = (h[l * q + 2 * t], h[l * q + 2 * t + 1]);
                sm += s * (ak.conj() * al + bk.conj() * bl).re;
                os += s * (ak.conj() * bl * e + bk.conj() * al * e.conj()).re;
            }
            if split {
                os -= self.feedthrough_term(p, g, g_rho) * cos;
            }
            smooth[p] = sm;
            oscillating[p] = os;
        }
        Ok(())
    }
}

/// The cross-spectra Φ_kl (outputs × outputs, row-major into `smooth` and `oscillating`)
/// of the outputs `maps` at `f_hz` on `road`, split into the part without the wheelbase
/// delay and the delay's oscillating part: Φ = smooth + oscillating.
///
/// The full car's road is taken as a sum track Z_s = (Z_L + Z_R)/2 and a difference
/// track Z_d = (Z_L − Z_R)/2, which are uncorrelated (the coherence is real) with the PSDs
/// G(1 + ρ)/2 and G(1 − ρ)/2; the rear wheels get each track's road e = e^{−j2πfL/V}
/// later. With a_t = H·(front wheels of track t) and b_t = H·(rear wheels of track t):
///
/// ```text
///     smooth_kl      = Σ_t S_t (conj(a_tk) a_tl + conj(b_tk) b_tl)
///     oscillating_kl = Σ_t S_t (conj(a_tk) b_tl e + conj(b_tk) a_tl ē)
/// ```
///
/// the same as Σ_ij conj(H_ki) S_ij H_lj with the wheel-input PSD matrix
/// ([`crate::road::full_car_input_psd`], tested against it), without its cancellation
/// when the tracks are nearly equal. The half car has one track, S = G. (The reference
/// route of the tests; [`RideSpectra`] computes the pairs the ride needs.)
#[cfg(test)]
pub(crate) fn output_spectra(
    closed_loop: &CarClosedLoop,
    maps: &[(nalgebra::RowDVector<f64>, nalgebra::RowDVector<f64>)],
    road: &CarRoad,
    f_hz: f64,
    smooth: &mut [Complex<f64>],
    oscillating: &mut [Complex<f64>],
) -> Result<(), AnalysisError> {
    let h = transfer_matrix(closed_loop, maps, f_hz)?;
    let model = &closed_loop.model;
    let no = maps.len();
    let g = road.road.temporal_psd(f_hz, road.speed_m_per_s)?;
    let tau = model.wheelbase_m / road.speed_m_per_s;
    let e = Complex::from_polar(1.0, -std::f64::consts::TAU * f_hz * tau);
    // Tracks: (PSD, front weights, rear weights) over the corners.
    let tracks: Vec<(f64, Vec<f64>, Vec<f64>)> = if model.kind == VehicleModel::Full {
        let n = f_hz / road.speed_m_per_s;
        let rho = crate::road::left_right_coherence(n, road.track_width_m, road.road.waviness)?;
        vec![
            (
                0.5 * g * (1.0 + rho),
                vec![1.0, 1.0, 0.0, 0.0],
                vec![0.0, 0.0, 1.0, 1.0],
            ),
            (
                0.5 * g * (1.0 - rho),
                vec![1.0, -1.0, 0.0, 0.0],
                vec![0.0, 0.0, 1.0, -1.0],
            ),
        ]
    } else {
        vec![(g, vec![1.0, 0.0], vec![0.0, 1.0])]
    };
    smooth.iter_mut().for_each(|z| *z = Complex::new(0.0, 0.0));
    oscillating
        .iter_mut()
        .for_each(|z| *z = Complex::new(0.0, 0.0));
    let mut a = vec![Complex::new(0.0, 0.0); no];
    let mut b = a.clone();
    for (s, front, rear) in &tracks {
        for k in 0..no {
            a[k] = (0..front.len()).map(|i| h[(k, i)] * front[i]).sum();
            b[k] = (0..rear.len()).map(|i| h[(k, i)] * rear[i]).sum();
        }
        for k in 0..no {
            for l in 0..no {
                smooth[k * no + l] += (a[k].conj() * a[l] + b[k].conj() * b[l]) * *s;
                oscillating[k * no + l] +=
                    (a[k].conj() * b[l] * e + b[k].conj() * a[l] * e.conj()) * *s;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Study;
    use crate::road::RoadClass;
    use crate::vehicle::design::{car_law, CarController};
    use crate::vehicle::model::CarModel;

    /// The feedthrough's oscillating term integrated apart above the split gives the
    /// metrics of the whole integrand left to the solves (the laws whose road feedthrough
    /// reaches both axles: centralised and decentralised). Each route meets the ride
    /// tolerance 1e-6 (its estimate is QUADPACK's, usually far above the error), so they
    /// agree within 4e-6 of each figure's scale (a mean power: of the force and rate RMS
    /// product); the split route needs far fewer solves.
    #[test]
    fn the_split_feedthrough_gives_the_whole_integral() {
        let study = Study::PASSENGER_CAR;
        let model = CarModel::of_kind(&study.car, VehicleModel::Full);
        let road = CarRoad {
            road: IsoRoad::from_class(RoadClass::C),
            speed_m_per_s: 20.0,
            track_width_m: 1.522,
        };
        for controller in [CarController::Centralised, CarController::Decentralised] {
            let law = car_law(&study, &model, controller, None).unwrap();
            let cl = CarClosedLoop::new(&model, &law);
            let split = ride_metrics(&cl, &road, true).unwrap();
            let whole = ride_metrics(&cl, &road, false).unwrap();
            assert!(split.evaluations < whole.evaluations / 2, "{controller:?}");
            let close = |a: f64, b: f64, scale: f64, what: &str| {
                assert!(
                    (a - b).abs() <= 4e-6 * scale,
                    "{controller:?} {what}: {a} vs {b}"
                );
            };
            for (a, b, what) in [
                (
                    split.seat_acceleration_rms,
                    whole.seat_acceleration_rms,
                    "seat",
                ),
                (split.seat_weighted_rms, whole.seat_weighted_rms, "a_wz"),
                (
                    split.pitch_acceleration_rms,
                    whole.pitch_acceleration_rms,
                    "pitch",
                ),
                (split.pitch_weighted_rms, whole.pitch_weighted_rms, "a_wry"),
                (
                    split.roll_acceleration_rms,
                    whole.roll_acceleration_rms,
                    "roll",
                ),
                (split.roll_weighted_rms, whole.roll_weighted_rms, "a_wrx"),
            ] {
                close(a, b, b, what);
            }
            for (a, b) in split.corners.iter().zip(&whole.corners) {
                close(a.travel_rms_m, b.travel_rms_m, b.travel_rms_m, "travel");
                close(
                    a.tyre_load_ratio_rms,
                    b.tyre_load_ratio_rms,
                    b.tyre_load_ratio_rms,
                    "tyre",
                );
                close(a.force_rms_n, b.force_rms_n, b.force_rms_n, "force");
                // |Re Φ_uv| ≤ √(Φ_uu Φ_vv): the cross term's scale is at most σ_u σ_v,
                // which is at most π/2 E|u v| for Gaussian signals.
                let power_scale = 2.0 * b.power_abs_mean_w;
                close(a.power_mean_w, b.power_mean_w, power_scale, "power");
                close(
                    a.power_abs_mean_w,
                    b.power_abs_mean_w,
                    b.power_abs_mean_w,
                    "|power|",
                );
            }
            assert!(split.relative_error_estimate <= RIDE_TOLERANCE * 4.0);
        }
    }

    /// The ride's integrand (Hessenberg route, only the pairs it needs) equals the
    /// cross-spectra of every output pair from the dense LU route, for every law, half and
    /// full car, from below the body modes to far above the wheel hop.
    #[test]
    fn the_ride_pairs_equal_the_dense_route() {
        let study = Study::PASSENGER_CAR;
        for kind in [VehicleModel::Half, VehicleModel::Full] {
            let model = CarModel::of_kind(&study.car, kind);
            let nc = model.corner_count();
            for controller in CarController::ALL {
                let law = car_law(&study, &model, controller, None).unwrap();
                let cl = CarClosedLoop::new(&model, &law);
                let mut outputs: Vec<CarOutput> = [
                    CarOutputKind::SeatAcceleration,
                    CarOutputKind::PitchAcceleration,
                    CarOutputKind::RollAcceleration,
                ]
                .iter()
                .map(|&kind| CarOutput { kind, corner: None })
                .collect();
                for i in 0..nc {
                    outputs.extend(
                        [
                            CarOutputKind::Travel,
                            CarOutputKind::TyreLoadRatio,
                            CarOutputKind::Force,
                            CarOutputKind::ExtensionRate,
                        ]
                        .iter()
                        .map(|&kind| CarOutput {
                            kind,
                            corner: Some(i),
                        }),
                    );
                }
                let maps: Vec<_> = outputs.iter().map(|&o| cl.output_map(o)).collect();
                let road = CarRoad {
                    road: IsoRoad::from_class(RoadClass::C),
                    speed_m_per_s: 20.0,
                    track_width_m: 1.5,
                };
                let pairs = quantity_pairs(nc);
                let mut fast = RideSpectra::new(&cl, &maps, &road, pairs.clone()).unwrap();
                let no = maps.len();
                let mut smooth = vec![Complex::new(0.0, 0.0); no * no];
                let mut osc = smooth.clone();
                let (mut s, mut o) = (vec![0.0; pairs.len()], vec![0.0; pairs.len()]);
                for f in [0.03, 0.9, 1.4, 7.0, 12.0, 90.0, 3000.0] {
                    output_spectra(&cl, &maps, &road, f, &mut smooth, &mut osc).unwrap();
                    fast.fill(f, &mut s, &mut o).unwrap();
                    // Rounding scale: both routes solve (jωI − A) X = B W backward stably
                    // (W the track weights), so each response h_kt is within
                    // δ_k = 20 n ε (κ + 1) σ_k of the exact one (the bound of
                    // `the_hessenberg_route_equals_the_lu_route`), with κ the condition
                    // number of jωI − A and σ_k = ‖c_k‖ max_t ‖x_t‖ + max_t |d_kt|.
                    // Each Φ_kl is a sum over 2 tracks × 2 products of S ≤ G times two
                    // responses, so the routes differ by at most 8 G (σ_k δ_l + δ_k σ_l).
                    let n = cl.a.nrows();
                    let w = std::f64::consts::TAU * f;
                    let mut a = cl.a.map(|v| Complex::new(-v, 0.0));
                    for i in 0..n {
                        a[(i, i)] += Complex::new(0.0, w);
                    }
                    let sv = a.clone().singular_values();
                    let kappa = sv.max() / sv.min();
                    let bw = &cl.b * track_weights(kind == VehicleModel::Full);
                    let x = a.lu().solve(&bw.map(|v| Complex::new(v, 0.0))).unwrap();
                    let xmax = x.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
                    let dw: Vec<f64> = maps
                        .iter()
                        .map(|(_, d)| (d * track_weights(kind == VehicleModel::Full)).amax())
                        .collect();
                    let sigma: Vec<f64> = maps
                        .iter()
                        .zip(&dw)
                        .map(|((c, _), d)| c.norm() * xmax + d)
                        .collect();
                    let delta =
                        |k: usize| 20.0 * n as f64 * f64::EPSILON * (kappa + 1.0) * sigma[k];
                    let g = road.road.temporal_psd(f, road.speed_m_per_s).unwrap();
                    for (p, &(k, l, _)) in pairs.iter().enumerate() {
                        let bound = 8.0 * g * (sigma[k] * delta(l) + delta(k) * sigma[l]);
                        // Above the split the fast route leaves the feedthrough's
                        // oscillating term out (integrated apart): add it back.
                        let split = fast.split_hz.is_some_and(|s| f >= s);
                        let term = if split {
                            let rho = if kind == VehicleModel::Full {
                                crate::road::left_right_coherence(f / 20.0, 1.5, 2.0).unwrap()
                            } else {
                                0.0
                            };
                            let cos = (std::f64::consts::TAU * f * model.wheelbase_m / 20.0).cos();
                            fast.feedthrough_term(p, g, g * rho) * cos
                        } else {
                            0.0
                        };
                        for (fast, dense) in [
                            (s[p], smooth[k * no + l].re),
                            (o[p] + term, osc[k * no + l].re),
                        ] {
                            assert!(
                                (fast - dense).abs() <= bound,
                                "{kind} {controller:?} at {f} Hz, ({k}, {l}): {fast} vs {dense}, \
                                 bound {bound:e}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn the_track_decomposition_is_the_wheel_input_psd_matrix() {
        let study = Study::PASSENGER_CAR;
        for kind in [VehicleModel::Half, VehicleModel::Full] {
            let model = CarModel::of_kind(&study.car, kind);
            let law = car_law(&study, &model, CarController::Centralised, None).unwrap();
            let cl = CarClosedLoop::new(&model, &law);
            let outs = CarOutput::all(&model);
            let maps: Vec<_> = outs.iter().map(|&o| cl.output_map(o)).collect();
            let road = CarRoad {
                road: IsoRoad::from_class(RoadClass::C),
                speed_m_per_s: 17.0,
                track_width_m: 1.4,
            };
            let no = maps.len();
            let mut smooth = vec![Complex::new(0.0, 0.0); no * no];
            let mut osc = smooth.clone();
            for f in [0.05, 0.7, 1.3, 4.0, 11.0, 40.0] {
                output_spectra(&cl, &maps, &road, f, &mut smooth, &mut osc).unwrap();
                let h = transfer_matrix(&cl, &maps, f).unwrap();
                let nc = model.corner_count();
                let s: Vec<Complex<f64>> = if kind == VehicleModel::Full {
                    crate::road::full_car_input_psd(&road.road, 17.0, model.wheelbase_m, 1.4, f)
                        .unwrap()
                        .iter()
                        .copied()
                        .collect()
                } else {
                    crate::road::half_car_input_psd(&road.road, 17.0, model.wheelbase_m, f)
                        .unwrap()
                        .iter()
                        .copied()
                        .collect()
                };
                for k in 0..no {
                    for l in 0..no {
                        let mut direct = Complex::new(0.0, 0.0);
                        for i in 0..nc {
                            for j in 0..nc {
                                direct += h[(k, i)].conj() * s[i + j * nc] * h[(l, j)];
                            }
                        }
                        let split = smooth[k * no + l] + osc[k * no + l];
                        let scale = (smooth[k * no + k].norm() * smooth[l * no + l].norm()).sqrt();
                        assert!(
                            (split - direct).norm() <= 1e-12 * scale.max(1e-300),
                            "{kind} at {f} Hz, ({k}, {l}): {split} vs {direct}"
                        );
                    }
                }
            }
        }
    }
}
