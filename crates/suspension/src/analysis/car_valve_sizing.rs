//! Sizing the hydraulic actuator of the half and full car for its design road, and the
//! nonlinear check of the sized actuator (the quarter car's sizing is
//! [`super::valve_sizing`]).
//!
//! Every corner carries the same actuator. Each corner's demand comes from the linear
//! closed loop of the whole-vehicle law with the ideal actuator, on an ISO 8608 road at a
//! speed: the exact RMS σ of the law's force u_i, of the extension rate v_i and of the
//! valve's load flow, from the frequency integral of |H(f)|² times the road's temporal
//! PSD S(f) = Gd(f/V)/V over the spatial band of the synthesised roads
//! ([`SynthesisMethod::DEFAULT_BAND`]), the rear wheels meeting the road L/V later. The
//! two tracks are taken both fully coherent (the same track on both sides, as the
//! simulated road) and independent; the variance of any coherence in [0, 1] lies between
//! the two, so the larger is used (the half car has one track).
//!
//! The design peak of a signal is k_p σ with k_p = [`CarSizingRequest::peak_factor`]
//! (3 by default: a Gaussian signal exceeds 3σ 0.27 % of the time). Then, for the most
//! demanding corner:
//!
//! 1. **Cylinder** (force). The peak force must be produced at a load pressure P_L = F/A
//!    of at most a fraction η of the drop Ps − Pe (η = 2/3 by default: the load pressure
//!    of the valve's maximum power transfer, Merritt 1967 section 5.4, which leaves a third
//!    of the drop across the metering edges to pass the flow at that force):
//!    `A = k_p σ_F / (η (Ps − Pe))`, the same on both sides (Ay = Az = A). The chamber
//!    volumes are scaled with the area (Vy0·A/Ay, Vz0·A/Az: the configured chamber
//!    lengths are kept, so the stroke is unchanged).
//! 2. **Valve flow**. The fully open valve must pass the peak load flow
//!    Q_L = A v + (Kce + jω Vt/(4β)) u/A (the piston flow plus the leakage and
//!    compressibility flows of the load pressure, as [`super::valve_sizing`]) with the
//!    peak load pressure opposing it: `Csp ≥ k_p σ_Q / (Xmax sqrt((Ps − Pe − k_p σ_F/A)/2))`
//!    (peak flow and peak pressure together: conservative, they are not in phase).
//! 3. **Tracking**. With the load moving, the linearised force loop misses the law's
//!    force by e = A Q_L/(Kce + A Kq Kf Klc + jω Vt/(4β)): the flow the valve must pass
//!    needs a force error to open it. |e| ≤ A |Q_L|/(Kce + A Kq Kf Klc), so
//!    σ_e ≤ ε σ_F when `Csp ≥ (A σ_Q/(ε σ_F) − Kce)/(A d Kf Klc)`, d = sqrt((Ps − Pe)/2)
//!    (ε = [`CarSizingRequest::tracking_fraction`], 0.05 by default: half the check's
//!    10 %, because the valve's flow gain at a load pressure P_L falls by
//!    sqrt(1 − |P_L|/(Ps − Pe)), to 0.58 at the design peak η = 2/3).
//! 4. **Lock-up** and 5. **force bandwidth** as the quarter car
//!    ([`super::valve_sizing`]) with the sized cylinder, at each corner's quarter car
//!    ([`corner_quarter_car`]) and γ = 1 (a whole-vehicle law is a state feedback with no
//!    acceleration feedback).
//!
//! Kf, Klc and Xmax are kept; the recommended Csp is the largest over the corners and the
//! criteria. Neither the area nor the flow coefficient depends on the configured area or
//! Csp (only on the configured chamber lengths), so an actuator sized this way is sized
//! again to itself.
//!
//! [`check_car_actuator`] runs the nonlinear four-corner model
//! ([`super::car_hydraulic`]) on a seeded road of the same spectrum and reports whether
//! each corner tracks its law ([`CarTrackingCriterion`]).

use super::car_hydraulic::{car_hydraulic_model, simulate_car_hydraulic_into, CarCornerSummary};
use super::hydraulic_runs::{IntegratorPlan, RunSettings};
use super::spectral::{integrate_spectra, SpectralOptions};
use super::AnalysisError;
use crate::hydraulic::{force_loop_diagnosis, CarRoad, HydraulicError, MAX_CORNERS};
use crate::params::{HydraulicActuator, ParameterError, Study};
use crate::road::{synthesize, IsoRoad, SynthesisMethod, SynthesisSettings};
use crate::vehicle::design::{corner_quarter_car, CarLaw};
use crate::vehicle::model::{Axle, CarModel};
use crate::vehicle::response::{transfer_matrix, CarClosedLoop, CarOutput, CarOutputKind};
use crate::Complex;

/// What to size the car's actuator for.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarSizingRequest {
    /// The design road's spectrum.
    pub road: IsoRoad,
    /// V, the design speed (m/s, finite, > 0).
    pub speed_m_per_s: f64,
    /// The spatial band of the road (cycles/m), 0 < n1 < n2: the synthesised roads'.
    pub band_cycles_per_m: (f64, f64),
    /// k_p, design peak over RMS (dimensionless, ≥ 1).
    pub peak_factor: f64,
    /// η, the largest load pressure at the peak force as a fraction of Ps − Pe
    /// (dimensionless, in (0, 1)).
    pub load_pressure_fraction: f64,
    /// F, the largest c_eq accepted as a fraction of each corner's critical damping
    /// (dimensionless, as [`super::valve_sizing::ValveSizingRequest`]).
    pub target_fraction_of_critical: f64,
    /// f_bw, the smallest force bandwidth with the load blocked (Hz).
    pub bandwidth_hz: f64,
    /// ε, the largest RMS force error of the linearised loop as a fraction of the RMS
    /// force (dimensionless, in (0, 1)).
    pub tracking_fraction: f64,
}

impl CarSizingRequest {
    /// Class C at 20 m/s over (0.01, 10) cycles/m, k_p = 3, η = 2/3, F = 0.02,
    /// f_bw = 15 Hz, ε = 0.05.
    pub const DEFAULT: Self = Self {
        // ISO 8608 class C: Gd(n0) = 256e−6 m³ (RoadClass::C), w = 2.
        road: IsoRoad {
            displacement_psd_at_reference_m3: 256e-6,
            waviness: IsoRoad::DEFAULT_WAVINESS,
        },
        speed_m_per_s: 20.0,
        band_cycles_per_m: SynthesisMethod::DEFAULT_BAND,
        peak_factor: 3.0,
        load_pressure_fraction: 2.0 / 3.0,
        target_fraction_of_critical: 0.02,
        bandwidth_hz: 15.0,
        tracking_fraction: 0.05,
    };
}

/// The demand of one corner on the design road, and the actuator it alone would need.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CornerDemand {
    /// The corner (`fl`, `fr`, `rl`, `rr`; half car `f`, `r`).
    pub corner: &'static str,
    /// σ of the law's force u_i (N).
    pub rms_force_n: f64,
    /// k_p σ_F, the design peak force (N).
    pub peak_force_n: f64,
    /// σ of the extension rate (m/s).
    pub rms_extension_rate_m_per_s: f64,
    /// σ of the suspension travel (m).
    pub rms_travel_m: f64,
    /// k_p σ_F/(η (Ps − Pe)), the piston area this corner needs (m²).
    pub required_piston_area_m2: f64,
    /// σ of the load flow with the sized cylinder (m³/s).
    pub rms_load_flow_m3_per_s: f64,
    /// k_p σ_Q (m³/s).
    pub peak_load_flow_m3_per_s: f64,
    /// k_p σ_F/A with the sized cylinder (Pa).
    pub peak_load_pressure_pa: f64,
    /// Csp for the flow (m³/s per m of spool per √Pa).
    pub flow_coefficient_for_flow: f64,
    /// Csp for σ_e ≤ ε σ_F (m³/s per m of spool per √Pa).
    pub flow_coefficient_for_tracking: f64,
    /// Csp for c_eq ≤ F × this corner's critical damping (m³/s per m of spool per √Pa).
    pub flow_coefficient_for_lock_up: f64,
    /// Csp for the force bandwidth (m³/s per m of spool per √Pa; ≤ 0 when the leakage
    /// alone meets it).
    pub flow_coefficient_for_bandwidth: f64,
    /// 2 sqrt(ks M2) of the corner's quarter car (N·s/m).
    pub body_critical_damping_n_s_per_m: f64,
    /// c_eq with the sized actuator (N·s/m).
    pub sized_equivalent_damping_n_s_per_m: f64,
    /// ω_F/(2π) with the sized actuator (Hz).
    pub sized_force_bandwidth_hz: f64,
    /// True when the independent tracks give the larger force variance (false: the
    /// coherent ones).
    pub independent_tracks_govern: bool,
}

/// The criterion that sets the flow coefficient.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum CarValveCriterion {
    /// The peak load flow at the peak load pressure.
    FlowCapacity,
    /// The linearised loop's RMS force error ≤ ε × the RMS force.
    Tracking,
    /// c_eq ≤ F × critical damping.
    LockUpDamping,
    /// ω_F/(2π) ≥ f_bw.
    ForceBandwidth,
}

impl CarValveCriterion {
    /// Machine name (snake case).
    pub fn key(self) -> &'static str {
        match self {
            CarValveCriterion::FlowCapacity => "flow_capacity",
            CarValveCriterion::Tracking => "tracking",
            CarValveCriterion::LockUpDamping => "lock_up_damping",
            CarValveCriterion::ForceBandwidth => "force_bandwidth",
        }
    }
}

/// The sized actuator of a half or full car.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarValveSizing {
    /// The request.
    pub request: CarSizingRequest,
    /// Every corner's demand, in the model's order.
    pub corners: Vec<CornerDemand>,
    /// The corner that sets the area.
    pub area_corner: &'static str,
    /// The corner that sets Csp.
    pub flow_coefficient_corner: &'static str,
    /// The criterion that sets Csp.
    pub flow_coefficient_criterion: CarValveCriterion,
    /// A = Ay = Az (m²).
    pub piston_area_m2: f64,
    /// Vy0 (m³).
    pub chamber_volume_y_m3: f64,
    /// Vz0 (m³).
    pub chamber_volume_z_m3: f64,
    /// Csp (m³/s per m of spool per √Pa).
    pub flow_coefficient: f64,
    /// Csp·Xmax·sqrt(35e5 Pa), the rated flow (m³/s).
    pub rated_flow_m3_per_s: f64,
    /// The configured actuator.
    pub configured: HydraulicActuator,
    /// The sized actuator (the configured one with A, Vy0, Vz0 and Csp replaced).
    pub sized: HydraulicActuator,
}

/// The squared magnitudes integrated per corner in one pass.
const PER_CORNER: usize = 3;

/// ∫ |H_k|² S df for every corner's outputs, coherent and independent tracks; `values`
/// returns for each corner and output the pair (coherent, independent) of variances.
fn variances(
    closed_loop: &CarClosedLoop,
    request: &CarSizingRequest,
    rows: impl Fn(usize, f64, &[Complex<f64>; 3]) -> [Complex<f64>; PER_CORNER],
) -> Result<Vec<[(f64, f64); PER_CORNER]>, AnalysisError> {
    let model = &closed_loop.model;
    let nc = model.corner_count();
    let v = request.speed_m_per_s;
    let (n1, n2) = request.band_cycles_per_m;
    let delay = model.wheelbase_m / v;
    let maps: Vec<_> = (0..nc)
        .flat_map(|i| {
            [
                CarOutputKind::Force,
                CarOutputKind::ExtensionRate,
                CarOutputKind::Travel,
            ]
            .map(|kind| {
                closed_loop.output_map(CarOutput {
                    kind,
                    corner: Some(i),
                })
            })
        })
        .collect();
    let outputs = nc * PER_CORNER * 2;
    let (f1, f2) = (n1 * v, n2 * v);
    let options = SpectralOptions {
        relative_tolerance: 1e-8,
        // The integrand is zero outside [f1, f2]: a band one root panel wider on each
        // side makes both tails zero, and the breakpoints put the band's ends on panel
        // edges.
        lower_hz: f1 * 0.5,
        upper_hz: f2 * 2.0,
        min_hz: f1 * 0.5,
        max_hz: f2 * 2.0,
        panels_per_decade: 8,
        max_panels: 20_000,
        breakpoints_hz: vec![f1, f2],
        tolerance_reference: Vec::new(),
        oscillation_rad_per_hz: Vec::new(),
    };
    let road = request.road;
    let integral = integrate_spectra(
        outputs,
        |f, out: &mut [f64]| {
            if !(f >= f1 && f <= f2) {
                return Ok(());
            }
            let s = road.spatial_psd(f / v).map_err(AnalysisError::from)? / v;
            let h = transfer_matrix(closed_loop, &maps, f)?;
            let w = 2.0 * std::f64::consts::PI * f;
            for i in 0..nc {
                // Each output's response to the left and to the right track.
                let mut left = [Complex::new(0.0, 0.0); 3];
                let mut right = [Complex::new(0.0, 0.0); 3];
                for (j, c) in model.corners.iter().enumerate() {
                    let tau = if c.axle == Axle::Rear { delay } else { 0.0 };
                    let p = Complex::from_polar(1.0, -w * tau);
                    for k in 0..3 {
                        let hk = h[(i * PER_CORNER + k, j)] * p;
                        if c.y_m < 0.0 {
                            right[k] += hk;
                        } else {
                            left[k] += hk;
                        }
                    }
                }
                let both: [Complex<f64>; 3] = std::array::from_fn(|k| left[k] + right[k]);
                let (a, b, c) = (rows(i, w, &both), rows(i, w, &left), rows(i, w, &right));
                for k in 0..PER_CORNER {
                    out[(i * PER_CORNER + k) * 2] = s * a[k].norm_sqr();
                    out[(i * PER_CORNER + k) * 2 + 1] = s * (b[k].norm_sqr() + c[k].norm_sqr());
                }
            }
            Ok::<(), AnalysisError>(())
        },
        &options,
    )?;
    Ok((0..nc)
        .map(|i| {
            std::array::from_fn(|k| {
                let base = (i * PER_CORNER + k) * 2;
                (integral.values[base], integral.values[base + 1])
            })
        })
        .collect())
}

fn check_request(r: &CarSizingRequest) -> Result<(), AnalysisError> {
    r.road.validate()?;
    let checks: [(&str, f64, &str, bool, &str); 7] = [
        (
            "tracking_fraction",
            r.tracking_fraction,
            "",
            r.tracking_fraction > 0.0 && r.tracking_fraction < 1.0,
            "a number in (0, 1)",
        ),
        (
            "speed",
            r.speed_m_per_s,
            "m/s",
            r.speed_m_per_s.is_finite() && r.speed_m_per_s > 0.0,
            "a finite number > 0",
        ),
        (
            "peak_factor",
            r.peak_factor,
            "",
            r.peak_factor.is_finite() && r.peak_factor >= 1.0,
            "a finite number ≥ 1",
        ),
        (
            "load_pressure_fraction",
            r.load_pressure_fraction,
            "",
            r.load_pressure_fraction > 0.0 && r.load_pressure_fraction < 1.0,
            "a number in (0, 1)",
        ),
        (
            "target_fraction_of_critical",
            r.target_fraction_of_critical,
            "",
            r.target_fraction_of_critical >= super::valve_sizing::TARGET_FRACTION_RANGE.0
                && r.target_fraction_of_critical <= super::valve_sizing::TARGET_FRACTION_RANGE.1,
            "a fraction from 0.001 to 1",
        ),
        (
            "bandwidth",
            r.bandwidth_hz,
            "Hz",
            r.bandwidth_hz.is_finite() && r.bandwidth_hz > 0.0,
            "a finite number > 0",
        ),
        (
            "band",
            r.band_cycles_per_m.0,
            "cycles/m",
            r.band_cycles_per_m.0 > 0.0
                && r.band_cycles_per_m.0 < r.band_cycles_per_m.1
                && r.band_cycles_per_m.1.is_finite(),
            "0 < n1 < n2, finite",
        ),
    ];
    for (key, value, unit, ok, accepted) in checks {
        if !ok {
            return Err(ParameterError::new(
                &format!("car_sizing.{key}"),
                value,
                unit,
                accepted.to_string(),
            )
            .into());
        }
    }
    Ok(())
}

fn finite(what: &str, value: f64) -> Result<f64, AnalysisError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(AnalysisError::NonFinite {
            what: what.to_string(),
        })
    }
}

/// Size the actuator of every corner of `model` for `law` on the design road of
/// `request` (module documentation: the criteria and their equations).
///
/// Errors: a request out of range, an invalid actuator, an unstable loop (the spectral
/// integral is infinite), or a peak force whose load pressure leaves no drop for the
/// flow.
pub fn size_car_actuator(
    study: &Study,
    model: &CarModel,
    law: &CarLaw,
    request: &CarSizingRequest,
) -> Result<CarValveSizing, AnalysisError> {
    check_request(request)?;
    let configured = study.actuator;
    configured.validate("hydraulic")?;
    let closed_loop = CarClosedLoop::new(model, law);
    closed_loop.require_stable()?;
    let nc = model.corner_count();
    let drop = configured.supply_pressure - configured.return_pressure;
    let k_p = request.peak_factor;
    let eta = request.load_pressure_fraction;

    // Pass 1: force, extension rate and travel.
    let pass1 = variances(&closed_loop, request, |_, _, h| *h)?;
    let sigma = |pair: (f64, f64)| pair.0.max(pair.1).sqrt();
    let rms_force: Vec<f64> = pass1.iter().map(|p| sigma(p[0])).collect();
    let required_area: Vec<f64> = rms_force.iter().map(|s| k_p * s / (eta * drop)).collect();
    let (area_index, &area) = required_area
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .ok_or_else(|| AnalysisError::NonFinite {
            what: "the corners' demands".into(),
        })?;
    let area = finite("the required piston area", area)?;
    let mut sized = configured;
    sized.piston_area_y = area;
    sized.piston_area_z = area;
    sized.chamber_volume_y = configured.chamber_volume_y * area / configured.piston_area_y;
    sized.chamber_volume_z = configured.chamber_volume_z * area / configured.piston_area_z;
    sized.validate("hydraulic")?;

    // Pass 2: the load flow with the sized cylinder.
    let kce = sized.leakage_coefficient;
    let compliance = (sized.chamber_volume_y + sized.chamber_volume_z) / (4.0 * sized.bulk_modulus);
    let pass2 = variances(&closed_loop, request, |_, w, h| {
        let q = h[1] * area + Complex::new(kce, w * compliance) * h[0] / area;
        [q, h[0], h[1]]
    })?;

    let mut corners = Vec::with_capacity(nc);
    let (mut csp, mut csp_corner, mut criterion) = (0.0_f64, 0, CarValveCriterion::FlowCapacity);
    for i in 0..nc {
        let vehicle = corner_quarter_car(model, i);
        let diagnosis = force_loop_diagnosis(&sized, &vehicle, 1.0)?;
        let peak_force = k_p * rms_force[i];
        let peak_pressure = peak_force / area;
        let rms_flow = sigma(pass2[i][0]);
        let peak_flow = k_p * rms_flow;
        let edge = 0.5 * (drop - peak_pressure);
        if !(edge > 0.0) {
            return Err(AnalysisError::NonFinite {
                what: format!(
                    "the edge drop at corner {} (peak load pressure {peak_pressure} Pa)",
                    model.corners[i].name
                ),
            });
        }
        let for_flow = finite(
            "the flow coefficient for the flow",
            peak_flow / (sized.spool_limit * edge.sqrt()),
        )?;
        let for_lock_up = diagnosis.gain_factor_to_reach(request.target_fraction_of_critical)?
            * sized.flow_coefficient;
        let loop_gain = area * diagnosis.loop_flow_gain_m3_per_s_per_n;
        // Loop gain per unit Csp: A d Kf Klc.
        let per_csp = loop_gain / sized.flow_coefficient;
        let for_tracking = finite(
            "the flow coefficient for tracking",
            (area * rms_flow / (request.tracking_fraction * rms_force[i]) - kce) / per_csp,
        )?;
        let omega_bw = 2.0 * std::f64::consts::PI * request.bandwidth_hz;
        let for_bandwidth = (omega_bw * area * area / diagnosis.hydraulic_stiffness_n_per_m - kce)
            / loop_gain
            * sized.flow_coefficient;
        for (value, c) in [
            (for_flow, CarValveCriterion::FlowCapacity),
            (for_tracking, CarValveCriterion::Tracking),
            (for_lock_up, CarValveCriterion::LockUpDamping),
            (for_bandwidth, CarValveCriterion::ForceBandwidth),
        ] {
            if value > csp {
                (csp, csp_corner, criterion) = (value, i, c);
            }
        }
        corners.push(CornerDemand {
            corner: model.corners[i].name,
            rms_force_n: rms_force[i],
            peak_force_n: peak_force,
            rms_extension_rate_m_per_s: sigma(pass1[i][1]),
            rms_travel_m: sigma(pass1[i][2]),
            required_piston_area_m2: required_area[i],
            rms_load_flow_m3_per_s: rms_flow,
            peak_load_flow_m3_per_s: peak_flow,
            peak_load_pressure_pa: peak_pressure,
            flow_coefficient_for_flow: for_flow,
            flow_coefficient_for_tracking: for_tracking,
            flow_coefficient_for_lock_up: for_lock_up,
            flow_coefficient_for_bandwidth: for_bandwidth,
            body_critical_damping_n_s_per_m: diagnosis.body_critical_damping_n_s_per_m,
            sized_equivalent_damping_n_s_per_m: f64::NAN,
            sized_force_bandwidth_hz: f64::NAN,
            independent_tracks_govern: pass1[i][0].1 > pass1[i][0].0,
        });
    }
    sized.flow_coefficient = finite("the required flow coefficient", csp)?;
    sized.validate("hydraulic")?;
    for (i, c) in corners.iter_mut().enumerate() {
        let d = force_loop_diagnosis(&sized, &corner_quarter_car(model, i), 1.0)?;
        c.sized_equivalent_damping_n_s_per_m = d.equivalent_damping_n_s_per_m;
        c.sized_force_bandwidth_hz = d.force_bandwidth_hz;
    }
    Ok(CarValveSizing {
        request: *request,
        area_corner: model.corners[area_index].name,
        flow_coefficient_corner: model.corners[csp_corner].name,
        flow_coefficient_criterion: criterion,
        piston_area_m2: area,
        chamber_volume_y_m3: sized.chamber_volume_y,
        chamber_volume_z_m3: sized.chamber_volume_z,
        flow_coefficient: sized.flow_coefficient,
        rated_flow_m3_per_s: super::valve_sizing::rated_flow_m3_per_s(
            sized.flow_coefficient,
            sized.spool_limit,
        ),
        corners,
        configured,
        sized,
    })
}

/// What an actuator can deliver at most: the force with the whole drop across the
/// piston, and the rate with the valve fully open and no load.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct ActuatorCapacity {
    /// F_max = A (Ps − Pe), the stall force (N): the load pressure cannot exceed the
    /// drop, so no force beyond it is produced at any rate. A is the smaller piston area.
    pub force_n: f64,
    /// Q_max = Csp Xmax sqrt((Ps − Pe)/2), the load flow of the fully open valve with no
    /// load pressure (m³/s): half the drop across each metering edge.
    pub no_load_flow_m3_per_s: f64,
    /// v_max = Q_max / A, the fastest extension rate (m/s), at no force. A is the larger
    /// piston area.
    pub velocity_m_per_s: f64,
}

impl ActuatorCapacity {
    /// The capacity of `actuator` (validated first).
    pub fn of(actuator: &HydraulicActuator) -> Result<Self, AnalysisError> {
        actuator.validate("hydraulic")?;
        let drop = actuator.supply_pressure - actuator.return_pressure;
        let small = actuator.piston_area_y.min(actuator.piston_area_z);
        let large = actuator.piston_area_y.max(actuator.piston_area_z);
        let flow = actuator.flow_coefficient * actuator.spool_limit * (0.5 * drop).sqrt();
        Ok(Self {
            force_n: finite("the stall force", small * drop)?,
            no_load_flow_m3_per_s: finite("the no-load flow", flow)?,
            velocity_m_per_s: finite("the no-load rate", flow / large)?,
        })
    }

    /// The fastest extension rate at the force `force_n` (N) along the valve's
    /// flow–pressure limit: v_max sqrt(1 − |F|/F_max) (m/s; 0 at and beyond the stall
    /// force). The flow through the metering edges falls with the root of their drop.
    pub fn velocity_at_force_m_per_s(&self, force_n: f64) -> f64 {
        let left = 1.0 - force_n.abs() / self.force_n;
        if left > 0.0 {
            self.velocity_m_per_s * left.sqrt()
        } else {
            0.0
        }
    }

    /// True when a peak force `force_n` (N) and a peak rate `rate_m_per_s` (m/s) met at
    /// once lie within the flow–pressure limit (conservative: peaks are not in phase).
    pub fn holds(&self, force_n: f64, rate_m_per_s: f64) -> bool {
        rate_m_per_s.abs() <= self.velocity_at_force_m_per_s(force_n)
    }
}

/// What a corner must achieve in the nonlinear check ([`check_car_actuator`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarTrackingCriterion {
    /// Largest RMS(u − F)/RMS(u) (dimensionless).
    pub max_relative_rms_force_error: f64,
    /// Largest fraction of the samples with the spool command clamped (1).
    pub max_spool_saturation_fraction: f64,
}

impl CarTrackingCriterion {
    /// RMS force error at most 10 % of the RMS force (the ideal law's comfort and road
    /// holding figures then change by about as much at most), the spool clamped at most
    /// 1 % of the time (the design peak k_p = 3 is exceeded 0.27 % of the time by a
    /// Gaussian flow; the margin covers the non-Gaussian peaks of a 10 s run).
    pub const DEFAULT: Self = Self {
        max_relative_rms_force_error: 0.10,
        max_spool_saturation_fraction: 0.01,
    };
}

/// How the check runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarCheckRequest {
    /// The road's spectrum.
    pub road: IsoRoad,
    /// V (m/s).
    pub speed_m_per_s: f64,
    /// Seed of the synthesised track.
    pub seed: u64,
    /// Duration (s).
    pub duration_s: f64,
    /// Output (and road sample) step (s).
    pub output_step_s: f64,
    /// The integrator.
    pub settings: RunSettings,
    /// The criterion.
    pub criterion: CarTrackingCriterion,
}

impl CarCheckRequest {
    /// The design road of `sizing` (class C at 20 m/s by default), seed 1, 10 s sampled
    /// every 1 ms (the `simulate --vehicle full --input road:C:20` run), automatic
    /// integrator, [`CarTrackingCriterion::DEFAULT`].
    pub fn of(sizing: &CarSizingRequest) -> Self {
        Self {
            road: sizing.road,
            speed_m_per_s: sizing.speed_m_per_s,
            seed: 1,
            duration_s: 10.0,
            output_step_s: 1e-3,
            settings: RunSettings::DEFAULT,
            criterion: CarTrackingCriterion::DEFAULT,
        }
    }
}

/// One corner of the check.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarCheckCorner {
    /// The run's summary of the corner.
    pub summary: CarCornerSummary,
    /// RMS of u (N).
    pub rms_desired_force_n: f64,
    /// RMS of u − F (N).
    pub rms_force_error_n: f64,
    /// RMS(u − F)/RMS(u) (dimensionless).
    pub relative_rms_force_error: f64,
    /// Whether the corner meets the criterion.
    pub tracks: bool,
}

/// The nonlinear check of one actuator.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarActuatorCheck {
    /// The actuator simulated.
    pub actuator: HydraulicActuator,
    /// The criterion applied.
    pub criterion: CarTrackingCriterion,
    /// Each corner (empty when the run left the model's range).
    pub corners: Vec<CarCheckCorner>,
    /// Why the run stopped, when it left the model's range (a chamber pressure below 0 Pa:
    /// cavitation; or a chamber emptied); None when it ran to the end.
    pub left_range: Option<String>,
    /// The integrator (None when the run stopped).
    pub plan: Option<IntegratorPlan>,
    /// Steps accepted plus rejected (0 when the run stopped).
    pub steps: usize,
    /// True when the run ended and every corner tracks.
    pub tracks: bool,
}

/// Run `actuator` at every corner of `model` under `law` on the seeded road of `request`
/// (one track on both sides, the rear wheels L/V later), and compare each corner's force
/// with the law's (module documentation).
pub fn check_car_actuator(
    study: &Study,
    model: &CarModel,
    law: &CarLaw,
    actuator: &HydraulicActuator,
    request: &CarCheckRequest,
) -> Result<CarActuatorCheck, AnalysisError> {
    let settings = SynthesisSettings {
        speed_m_per_s: request.speed_m_per_s,
        duration_s: request.duration_s,
        time_step_s: request.output_step_s,
        seed: request.seed,
    };
    let track = synthesize(&request.road, &SynthesisMethod::sines(), &settings)?.displacement_m;
    let road = CarRoad::sampled(
        model,
        request.output_step_s,
        &track,
        &track,
        request.speed_m_per_s,
    )?;
    let mut s = *study;
    s.actuator = *actuator;
    let mut hydraulic = car_hydraulic_model(&s, model, law, road)?;
    let nc = model.corner_count();
    let mut sums = [[0.0_f64; 2]; MAX_CORNERS];
    let run = simulate_car_hydraulic_into(
        &mut hydraulic,
        request.duration_s,
        request.output_step_s,
        &request.settings,
        |o| {
            for (i, c) in o.corners[..nc].iter().enumerate() {
                sums[i][0] += c.desired_force_n * c.desired_force_n;
                let e = c.desired_force_n - c.force_n;
                sums[i][1] += e * e;
            }
            Ok(())
        },
    );
    let run = match run {
        Ok(r) => r,
        Err(AnalysisError::Hydraulic(
            e @ (HydraulicError::NegativePressure { .. } | HydraulicError::ChamberVolume { .. }),
        )) => {
            return Ok(CarActuatorCheck {
                actuator: *actuator,
                criterion: request.criterion,
                corners: Vec::new(),
                left_range: Some(e.to_string()),
                plan: None,
                steps: 0,
                tracks: false,
            })
        }
        Err(e) => return Err(e),
    };
    let n = run.summary.samples as f64;
    let criterion = request.criterion;
    let corners: Vec<CarCheckCorner> = run
        .summary
        .corners
        .iter()
        .enumerate()
        .map(|(i, summary)| {
            let rms_u = (sums[i][0] / n).sqrt();
            let rms_e = (sums[i][1] / n).sqrt();
            let relative = rms_e / rms_u;
            CarCheckCorner {
                tracks: relative <= criterion.max_relative_rms_force_error
                    && summary.spool_saturation_fraction <= criterion.max_spool_saturation_fraction
                    && summary.min_pressure_pa > 0.0,
                summary: summary.clone(),
                rms_desired_force_n: rms_u,
                rms_force_error_n: rms_e,
                relative_rms_force_error: relative,
            }
        })
        .collect();
    let stats = run.summary.statistics;
    Ok(CarActuatorCheck {
        actuator: *actuator,
        criterion,
        tracks: corners.iter().all(|c| c.tracks),
        corners,
        left_range: None,
        plan: Some(run.plan),
        steps: stats.accepted_steps + stats.rejected_steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The preset's actuator by hand: A = 2.35945e−4 m², Ps − Pe = 9.83 MPa (the sizing
    /// text's drop), Csp = 0.00225925, Xmax = 1 mm.
    #[test]
    fn the_capacity_is_the_stall_force_and_the_no_load_rate() {
        let a = Study::PASSENGER_CAR.actuator;
        let c = ActuatorCapacity::of(&a).unwrap();
        let drop = a.supply_pressure - a.return_pressure;
        assert_eq!(c.force_n, a.piston_area_y * drop);
        let q = a.flow_coefficient * a.spool_limit * (drop / 2.0).sqrt();
        assert!((c.no_load_flow_m3_per_s - q).abs() <= 1e-15 * q);
        assert!((c.velocity_m_per_s - q / a.piston_area_y).abs() <= 1e-15 * c.velocity_m_per_s);
        // The limit: full rate at no force, none at the stall force, sqrt(½) at half.
        assert_eq!(c.velocity_at_force_m_per_s(0.0), c.velocity_m_per_s);
        assert_eq!(c.velocity_at_force_m_per_s(c.force_n), 0.0);
        assert_eq!(c.velocity_at_force_m_per_s(-2.0 * c.force_n), 0.0);
        let half = c.velocity_at_force_m_per_s(0.5 * c.force_n);
        assert!((half - c.velocity_m_per_s * 0.5_f64.sqrt()).abs() <= 1e-15 * half);
        assert!(c.holds(0.5 * c.force_n, 0.99 * half));
        assert!(!c.holds(0.5 * c.force_n, 1.01 * half));
        let mut bad = a;
        bad.flow_coefficient = -1.0;
        assert!(ActuatorCapacity::of(&bad).is_err());
    }
}
