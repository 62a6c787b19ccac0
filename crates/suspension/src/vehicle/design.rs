//! Controllers of the half and full car (docs/model.md section 4.3): every law is a
//! linear feedback `u = F x + F_r z_r` on the state x = [q, q̇] and the road heights z_r,
//! with u the actuator forces, in parallel with the passive springs and dampers.
//!
//! - **Centralised LQR** (`centralised`): the cost J = ∫ Σ_i (q1 d_ti² + q2 d_si² + r u_i²) dt
//!   of the thesis's standard law summed over the corners, posed on x = [q, q̇] with the
//!   road at rest (the thesis's regulator form): Q = [[q1 EᵀE + q2 VᵀV, 0], [0, 0]],
//!   R = r I, one CARE ([`crate::riccati::solve_care`]). It is implemented through the
//!   measured deflections d = [d_t; d_s] and velocities: the position gain K_q is written
//!   G [E; V] with G = K_q [E; V]⁺ (the pseudo-inverse). On the full car [E; V] (8 × 7) has
//!   full column rank and its left null space is the warp combination ŵ, so G ŵ = 0: the
//!   law does not react to the road's warp. On the half car [E; V] is square and
//!   invertible.
//!
//!   Optional body-acceleration weights (`weights.heave_acceleration`,
//!   `weights.pitch_acceleration`, `weights.roll_acceleration`; W = diag(w_z, w_θ, w_φ))
//!   add ∫ aᵀ W a dt with a = [z̈, θ̈, φ̈] = C_a x + D_a u, the body rows of
//!   q̈ = M⁻¹(−C q̇ − K q + B_u u). Because a depends on u, the cost becomes
//!   xᵀQx + 2xᵀNu + uᵀRu with Q + C_aᵀWC_a, N = C_aᵀWD_a and R + D_aᵀWD_a
//!   ([`cost_matrices`]). The CARE solver has no cross term, so the input is changed to
//!   v = u + R⁻¹Nᵀx (Anderson & Moore 1990, "Optimal Control: Linear Quadratic Methods",
//!   section 3.4): the CARE of A − BR⁻¹Nᵀ, Q − NR⁻¹Nᵀ (the Schur complement of the
//!   positive semidefinite cost, so itself semidefinite) and R has the same stabilising P,
//!   and F = −R⁻¹(BᵀP + Nᵀ). With every weight 0 (the default) the design is exactly the
//!   one without them. Every law is then scored under this whole cost; the decentralised
//!   corners keep their own quarter-car cost (a corner has no body rotation).
//! - **Decentralised** (`decentralised`): an LQR for each corner alone, under the same
//!   cost as the centralised law: the corner's quarter car (body mass m_s b/(2L) at a
//!   front wheel, m_s a/(2L) at a rear one, by the lever rule; the half car the same
//!   share) with its passive spring and damper in the plant ([`corner_lqr_gain`]),
//!   implemented through the corner's tyre deflection, travel and the axle and body
//!   velocities. With decoupled corners (I_θ = m_s a b on the half car) it is the
//!   centralised law.
//! - **Sub-optimal** (`sub-optimal`): the thesis's four-signal law at each corner,
//!   u_i = −k2 d_si + k3 ż_ui + k4 ż_bi (no tyre deflection), its gains from the thesis's
//!   standard LQR of the corner's quarter car, where u is the whole force between body
//!   and axle: the actuator gives that force less the corner's passive spring and damper.
//! - **Skyhook** (`skyhook`): u_i = −c_sky ż_bi at each corner (`baseline.sky_damping`),
//!   beside the passive spring and damper.
//! - **Modal skyhook** (`modal-skyhook`): heave force −c_h ż, pitch moment −c_θ θ̇ and
//!   roll moment −c_φ φ̇ with c_h = Σ c_sky, c_θ = Σ c_sky x_i², c_φ = Σ c_sky y_i² (the
//!   modal parts of the corner skyhook without its heave–pitch coupling), shared among
//!   the corners by the least-norm forces.
//! - **Passive** (`passive`): u = 0.
//!
//! Every law is scored by J for the same initial state: the road stepped up by 1 m under
//! every wheel at once (x(0) = −[1, 0, 0, 1, 1, 1, 1, 0…] relative to the new
//! equilibrium), J = x(0)ᵀ P x(0) with P from a Lyapunov equation. The centralised LQR
//! minimises J, so every other law scores at least as much.

use nalgebra::{DMatrix, DVector};

use super::model::{CarModel, HEAVE};
use super::VehicleModel;
use crate::linalg::lyapunov::solve_lyapunov;
use crate::lqr::poles::{eigenvalue_poles, ClosedLoopPole};
use crate::lqr::standard::design_standard;
use crate::lqr::{check_weight_positive_semidefinite, DesignError};
use crate::params::{ParameterError, Study};
use crate::quarter_car::QuarterCar;
use crate::riccati::{solve_care, CareOptions};

/// The laws of the half and full car, by their CLI names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum CarController {
    /// The centralised LQR of the whole vehicle.
    Centralised,
    /// An LQR for each corner alone, under the centralised cost.
    Decentralised,
    /// The thesis's sub-optimal four-signal law at each corner.
    SubOptimal,
    /// Active skyhook at each corner.
    Skyhook,
    /// Modal (heave, pitch, roll) skyhook.
    ModalSkyhook,
    /// Springs, dampers and anti-roll bars only.
    Passive,
}

impl CarController {
    /// Every law, in display order.
    pub const ALL: [CarController; 6] = [
        CarController::Centralised,
        CarController::Decentralised,
        CarController::SubOptimal,
        CarController::Skyhook,
        CarController::ModalSkyhook,
        CarController::Passive,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            CarController::Centralised => "centralised",
            CarController::Decentralised => "decentralised",
            CarController::SubOptimal => "sub-optimal",
            CarController::Skyhook => "skyhook",
            CarController::ModalSkyhook => "modal-skyhook",
            CarController::Passive => "passive",
        }
    }

    /// What the law measures, for tables.
    pub fn signals(self) -> &'static str {
        match self {
            CarController::Centralised => {
                "every tyre deflection and travel, body and axle velocities"
            }
            CarController::Decentralised => {
                "at each corner: tyre deflection, travel, axle and body velocity"
            }
            CarController::SubOptimal => "at each corner: travel, axle and body velocity",
            CarController::Skyhook => "at each corner: body velocity",
            CarController::ModalSkyhook => "heave, pitch and roll rates",
            CarController::Passive => "none",
        }
    }

    /// The law of this name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The accepted names, comma-separated.
    pub fn names() -> String {
        Self::ALL.map(|c| c.name()).join(", ")
    }
}

impl std::fmt::Display for CarController {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One law as a linear feedback `u = F x + F_r z_r`.
#[derive(Debug, Clone, PartialEq)]
pub struct CarLaw {
    /// Which law.
    pub controller: CarController,
    /// F (corners × states): N per m, per rad, per m/s, per rad/s.
    pub state_gain: DMatrix<f64>,
    /// F_r (corners × corners): N per m of road height (the measured tyre deflections'
    /// share).
    pub road_gain: DMatrix<f64>,
}

/// The centralised LQR: the Riccati solution and its gains.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CentralisedLqr {
    /// Names of the states of x = [q, q̇] (`z`, `theta`, `phi`, `zu_fl`, …, `dz`, …).
    pub states: Vec<String>,
    /// Names of the actuator forces (`u_fl`, …).
    pub inputs: Vec<String>,
    /// F = −R⁻¹(BᵀP + Nᵀ) (inputs × states; u = F x, N per state unit; N = 0 without
    /// body-acceleration weights).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub state_gain: DMatrix<f64>,
    /// Names of the measured signals of the implementation (`tyre_fl`, …, `travel_fl`,
    /// …, then the velocities `dz`, …).
    pub measured: Vec<String>,
    /// The gain on the measured signals [d_t, d_s, q̇] (inputs × measured): the position
    /// part G = K_q [E; V]⁺, which does not react to road warp, then the velocity part.
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub measured_gain: DMatrix<f64>,
    /// The Riccati solution P (states × states).
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::matrix"),
        schemars(with = "Vec<Vec<f64>>")
    )]
    pub riccati_solution: DMatrix<f64>,
    /// The CARE's relative residual, as the solver reports it.
    pub riccati_relative_residual: f64,
    /// |G ŵ| / |G| (full car; 0 on the half car): how little the law sees road warp.
    pub warp_sensitivity: f64,
}

/// One law's closed loop, scored.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarLawSummary {
    /// Which law.
    pub controller: CarController,
    /// What it measures.
    pub signals: &'static str,
    /// Closed-loop poles (rad/s), sorted by real part.
    pub closed_loop_poles: Vec<ClosedLoopPole>,
    /// J for the 1 m road step under every wheel (the cost's units, s); `None` when the
    /// closed loop is not asymptotically stable (J is infinite), see `note`.
    pub performance_index: Option<f64>,
    /// (J − J_centralised)/J_centralised in percent; `None` with `performance_index`.
    pub increase_percent: Option<f64>,
    /// Why a law has no index (its unstable or neutral pole), if it has none.
    pub note: Option<String>,
}

/// The whole-vehicle design of a study.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct CarDesign {
    /// Half or full.
    pub model: VehicleModel,
    /// The corners, in the order of the gains' rows.
    pub corners: Vec<&'static str>,
    /// The centralised LQR.
    pub centralised: CentralisedLqr,
    /// Every law, centralised first.
    pub laws: Vec<CarLawSummary>,
}

/// Names of the states of x = [q, q̇] of a model.
pub fn state_names(model: &CarModel) -> Vec<String> {
    let mut q: Vec<String> = match model.kind {
        VehicleModel::Full => vec!["z".into(), "theta".into(), "phi".into()],
        _ => vec!["z".into(), "theta".into()],
    };
    q.extend(model.corners.iter().map(|c| format!("zu_{}", c.name)));
    let dq: Vec<String> = q.iter().map(|s| format!("d{s}")).collect();
    q.extend(dq);
    q
}

/// The state weight and the control weight of the centralised cost.
pub fn cost_weights(study: &Study, model: &CarModel) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = model.coordinates();
    let q1 = study.weights.road_holding;
    let q2 = study.weights.suspension_travel;
    let position = model.axles.transpose() * &model.axles * q1
        + model.travels.transpose() * &model.travels * q2;
    let mut q = DMatrix::zeros(2 * n, 2 * n);
    q.view_mut((0, 0), (n, n)).copy_from(&position);
    let r = DMatrix::identity(model.corner_count(), model.corner_count()) * study.weights.control;
    (q, r)
}

/// The centralised cost as matrices, J = ∫ (xᵀQx + 2xᵀNu + uᵀRu) dt on x = [q, q̇]: Q and
/// R of [`cost_weights`], plus, with body-acceleration weights W (`weights.*_acceleration`),
/// the accelerations a = C_a x + D_a u (the body rows of q̈): Q + C_aᵀWC_a, N = C_aᵀWD_a,
/// R + D_aᵀWD_a.
#[derive(Debug, Clone, PartialEq)]
pub struct CarCost {
    /// Q (states × states), in the units of J per state unit squared.
    pub state: DMatrix<f64>,
    /// N (states × inputs), J per state unit per N; `None` without acceleration weights.
    pub cross: Option<DMatrix<f64>>,
    /// R (inputs × inputs), 1/N².
    pub control: DMatrix<f64>,
}

/// The body accelerations [z̈, θ̈(, φ̈)] as C_a x + D_a u with the road at rest: the body
/// rows of the state and input matrices' acceleration half (m/s² or rad/s² per state unit
/// and per N).
pub fn body_acceleration_map(model: &CarModel) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = model.coordinates();
    let body = n - model.corner_count();
    let a = model.state_matrix();
    let b = model.input_matrix();
    (a.rows(n, body).into_owned(), b.rows(n, body).into_owned())
}

/// The centralised cost of a study, with its body-acceleration weights (none: N = `None`
/// and Q, R exactly those of [`cost_weights`]). The half car has no roll, so its roll
/// weight is not used.
pub fn cost_matrices(study: &Study, model: &CarModel) -> CarCost {
    let (q, r) = cost_weights(study, model);
    let w = study.car.acceleration_weights;
    if w.is_none() {
        return CarCost {
            state: q,
            cross: None,
            control: r,
        };
    }
    let (ca, da) = body_acceleration_map(model);
    let weights = [w.heave, w.pitch, w.roll];
    let w = DMatrix::from_diagonal(&DVector::from_fn(ca.nrows(), |k, _| weights[k]));
    let wc = &w * &ca;
    let wd = &w * &da;
    CarCost {
        state: crate::linalg::symmetric_part(&(q + ca.transpose() * &wc)),
        cross: Some(ca.transpose() * &wd),
        control: crate::linalg::symmetric_part(&(r + da.transpose() * &wd)),
    }
}

/// The initial state of the step score: x(0) = −[1 m heave, 0, 0, 1 m every axle; 0].
pub fn step_initial_state(model: &CarModel) -> DVector<f64> {
    let n = model.coordinates();
    let mut x = DVector::zeros(2 * n);
    x[HEAVE] = -1.0;
    for i in 0..model.corner_count() {
        x[n - model.corner_count() + i] = -1.0;
    }
    x
}

const DESIGN: &str = "centralised LQR of the whole vehicle";
const HINT: &str = "check weights.q1, weights.q2 and weights.r (all > 0)";

/// The centralised LQR of `model` under the study's weights.
///
/// With body-acceleration weights the cost has a cross term N, which the CARE solver
/// does not take: the standard change of input u = v − R⁻¹Nᵀx (Anderson & Moore 1990,
/// "Optimal Control: Linear Quadratic Methods", section 3.4) gives the CARE of
/// A − BR⁻¹Nᵀ, Q − NR⁻¹Nᵀ and R, whose stabilising P is that of the original cost, and
/// u = −R⁻¹(BᵀP + Nᵀ)x.
pub fn centralised_lqr(study: &Study, model: &CarModel) -> Result<CentralisedLqr, DesignError> {
    study.weights.validate("weights")?;
    study.car.acceleration_weights.validate()?;
    let cost = cost_matrices(study, model);
    check_weight_positive_semidefinite(DESIGN, &cost.state)?;
    let a = model.state_matrix();
    let b = model.input_matrix();
    let riccati = |a: &DMatrix<f64>, q: &DMatrix<f64>| {
        solve_care(a, &b, q, &cost.control, &CareOptions::default()).map_err(|source| {
            DesignError::Riccati {
                design: DESIGN,
                hint: HINT.to_string(),
                source,
            }
        })
    };
    let (solution, state_gain) = match &cost.cross {
        None => {
            let solution = riccati(&a, &cost.state)?;
            // u = F x with F = −R⁻¹BᵀP (R = r I), from P so the sign does not depend on
            // the solver.
            let state_gain = -(b.transpose() * &solution.x) / study.weights.control;
            (solution, state_gain)
        }
        Some(cross) => {
            // R = r I + D_aᵀWD_a is positive definite (r > 0).
            let r_chol = cost.control.clone().cholesky().ok_or_else(|| {
                DesignError::Parameter(ParameterError::new(
                    "weights.r",
                    study.weights.control,
                    "1/N²",
                    "a finite number > 0",
                ))
            })?;
            let rinv_nt = r_chol.solve(&cross.transpose());
            let a_v = &a - &b * &rinv_nt;
            let q_v = crate::linalg::symmetric_part(&(&cost.state - cross * &rinv_nt));
            let solution = riccati(&a_v, &q_v)?;
            let state_gain = -r_chol.solve(&(b.transpose() * &solution.x + cross.transpose()));
            (solution, state_gain)
        }
    };
    let n = model.coordinates();
    let nc = model.corner_count();
    let position = state_gain.columns(0, n).into_owned();
    let map = model.deflection_map();
    let pseudo_inverse = map
        .clone()
        .pseudo_inverse(1e-12 * map.norm())
        .map_err(|_| DesignError::EigenvaluesFailed {
            law: DESIGN.to_string(),
        })?;
    let g = &position * &pseudo_inverse;
    let mut measured_gain = DMatrix::zeros(nc, 2 * nc + n);
    measured_gain.columns_mut(0, 2 * nc).copy_from(&g);
    measured_gain
        .columns_mut(2 * nc, n)
        .copy_from(&state_gain.columns(n, n));
    let warp_sensitivity = match model.warp_weights() {
        Some(w) => {
            let w = DVector::from_vec(w);
            (&g * &w).norm() / (g.norm() * w.norm())
        }
        None => 0.0,
    };
    let mut measured: Vec<String> = model
        .corners
        .iter()
        .map(|c| format!("tyre_{}", c.name))
        .collect();
    measured.extend(model.corners.iter().map(|c| format!("travel_{}", c.name)));
    measured.extend(state_names(model).into_iter().skip(n));
    Ok(CentralisedLqr {
        states: state_names(model),
        inputs: model
            .corners
            .iter()
            .map(|c| format!("u_{}", c.name))
            .collect(),
        state_gain,
        measured,
        measured_gain,
        riccati_solution: solution.x,
        riccati_relative_residual: solution.diagnostics.relative_residual,
        warp_sensitivity,
    })
}

/// The law `controller` of `model` as `u = F x + F_r z_r`. `centralised` is needed for
/// [`CarController::Centralised`] (pass the design's, so it is solved once).
pub fn car_law(
    study: &Study,
    model: &CarModel,
    controller: CarController,
    centralised: Option<&CentralisedLqr>,
) -> Result<CarLaw, DesignError> {
    let n = model.coordinates();
    let nc = model.corner_count();
    let mut f = DMatrix::zeros(nc, 2 * n);
    let mut f_r = DMatrix::zeros(nc, nc);
    match controller {
        CarController::Passive => {}
        CarController::Centralised => {
            let owned;
            let lqr = match centralised {
                Some(l) => l,
                None => {
                    owned = centralised_lqr(study, model)?;
                    &owned
                }
            };
            f.copy_from(&lqr.state_gain);
            // The measured tyre deflection d_t = E q − z_r: its gain feeds the road.
            f_r.copy_from(&(-lqr.measured_gain.columns(0, nc)));
        }
        CarController::Decentralised => {
            for i in 0..nc {
                let [f1, f2, f3, f4] = corner_lqr_gain(study, model, i)?;
                let v = model.travels.row(i);
                let e = model.axles.row(i);
                let p = model.body_points.row(i);
                // f1 z_u + f2 z_b relative to the road: z_u − z_r = d_t and
                // z_b − z_r = d_t − d_s, so (f1 + f2) d_t − f2 d_s.
                for k in 0..n {
                    f[(i, k)] = (f1 + f2) * e[k] - f2 * v[k];
                    f[(i, n + k)] = f3 * e[k] + f4 * p[k];
                }
                f_r[(i, i)] = -(f1 + f2);
            }
        }
        CarController::SubOptimal => {
            for (i, c) in model.corners.iter().enumerate() {
                let quarter = corner_quarter_car(model, i);
                let lqr = design_standard(&quarter, &study.weights)?;
                let [k2, k3, k4] = [lqr.gain[1], lqr.gain[2], lqr.gain[3]];
                let v = model.travels.row(i);
                let e = model.axles.row(i);
                let p = model.body_points.row(i);
                // The whole corner force −k2 d_s + k3 ż_u + k4 ż_b of the thesis's law,
                // less the passive spring and damper (d_s = v q, ḋ_s = v q̇).
                let ks = c.values.spring_stiffness;
                let cs = c.values.damping;
                for k in 0..n {
                    f[(i, k)] = (-k2 - ks) * v[k];
                    f[(i, n + k)] = k3 * e[k] + k4 * p[k] - cs * v[k];
                }
            }
        }
        CarController::Skyhook => {
            let c_sky = study.baselines.sky_damping;
            for i in 0..nc {
                for k in 0..n {
                    f[(i, n + k)] = -c_sky * model.body_points[(i, k)];
                }
            }
        }
        CarController::ModalSkyhook => {
            let c_sky = study.baselines.sky_damping;
            let body = n - nc;
            // T (body coordinates × corners): the generalised body force of unit corner
            // forces, the body rows of −B_u = pᵢᵀ.
            let t = model.body_points.columns(0, body).transpose();
            let modal: Vec<f64> = (0..body)
                .map(|k| {
                    c_sky
                        * (0..nc)
                            .map(|i| model.body_points[(i, k)].powi(2))
                            .sum::<f64>()
                })
                .collect();
            // u = Tᵀ (T Tᵀ)⁻¹ [−c_k q̇_k]: the least-norm forces giving the modal forces.
            let ttt = &t * t.transpose();
            let inverse = ttt
                .try_inverse()
                .ok_or_else(|| DesignError::EigenvaluesFailed {
                    law: "modal skyhook".to_string(),
                })?;
            let distribution = t.transpose() * inverse;
            for i in 0..nc {
                for (k, c) in modal.iter().enumerate() {
                    f[(i, n + k)] = -c * distribution[(i, k)];
                }
            }
        }
    }
    Ok(CarLaw {
        controller,
        state_gain: f,
        road_gain: f_r,
    })
}

/// The LQR of corner `i` alone, as the centralised cost poses it: its quarter car
/// (axle, tyre, the body mass its wheel carries) with its passive spring and damper in
/// the plant, the actuator force in parallel, J = ∫ (q1 z_u² + q2 (z_u − z_b)² + r u²) dt
/// on [z_u, z_b, ż_u, ż_b] with the road at rest. Returns F (u = F x, thesis sign).
pub fn corner_lqr_gain(study: &Study, model: &CarModel, i: usize) -> Result<[f64; 4], DesignError> {
    let c = &model.corners[i];
    let quarter = corner_quarter_car(model, i);
    let (mu, mb) = (quarter.axle_mass, quarter.body_mass);
    let (k, cs, kt) = (
        c.values.spring_stiffness,
        c.values.damping,
        c.values.tyre_stiffness,
    );
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(4, 4, &[
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -(k + kt) / mu, k / mu, -cs / mu, cs / mu,
        k / mb, -k / mb, cs / mb, -cs / mb,
    ]);
    let b = DMatrix::from_column_slice(4, 1, &[0.0, 0.0, -1.0 / mu, 1.0 / mb]);
    let (q1, q2, r) = (
        study.weights.road_holding,
        study.weights.suspension_travel,
        study.weights.control,
    );
    #[rustfmt::skip]
    let q = DMatrix::from_row_slice(4, 4, &[
        q1 + q2, -q2, 0.0, 0.0,
        -q2, q2, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.0,
    ]);
    let rm = DMatrix::from_element(1, 1, r);
    const CORNER: &str = "LQR of one corner";
    let solution = solve_care(&a, &b, &q, &rm, &CareOptions::default()).map_err(|source| {
        DesignError::Riccati {
            design: CORNER,
            hint: HINT.to_string(),
            source,
        }
    })?;
    let g = -(b.transpose() * &solution.x) / r;
    Ok([g[0], g[1], g[2], g[3]])
}

/// The quarter car of corner `i`: its axle and tyre, and the body mass its wheel carries
/// (the lever rule, per wheel).
pub fn corner_quarter_car(model: &CarModel, i: usize) -> QuarterCar {
    let c = &model.corners[i];
    let gravity = crate::analysis::closed_loop::STANDARD_GRAVITY;
    QuarterCar {
        axle_mass: c.values.axle_mass,
        body_mass: model.static_wheel_load_n[i] / gravity - c.values.axle_mass,
        tyre_stiffness: c.values.tyre_stiffness,
        // The thesis's quarter car needs ks > 0 for its sub-optimal realisation; the
        // standard design does not use it.
        spring_stiffness: c.values.spring_stiffness.max(f64::MIN_POSITIVE),
    }
}

/// The closed-loop state matrix A + B F of a law.
pub fn closed_loop_matrix(model: &CarModel, law: &CarLaw) -> DMatrix<f64> {
    model.state_matrix() + model.input_matrix() * &law.state_gain
}

/// J of a law for the step score, by a Lyapunov equation.
pub fn performance_index(
    study: &Study,
    model: &CarModel,
    law: &CarLaw,
) -> Result<(Vec<ClosedLoopPole>, f64), DesignError> {
    let a_cl = closed_loop_matrix(model, law);
    let poles = eigenvalue_poles(&a_cl, law.controller.name())?;
    let j = index_of_closed_loop(study, model, law, &a_cl, &poles)?;
    Ok((poles, j))
}

/// J of a law whose closed loop `a_cl` and its poles are already known: an error naming
/// the first pole with Re ≥ 0, else the Lyapunov solve.
fn index_of_closed_loop(
    study: &Study,
    model: &CarModel,
    law: &CarLaw,
    a_cl: &DMatrix<f64>,
    poles: &[ClosedLoopPole],
) -> Result<f64, DesignError> {
    let name = law.controller.name();
    if let Some(p) = poles.iter().find(|p| !p.is_stable()) {
        return Err(DesignError::UnstableClosedLoop {
            law: format!("{name} law of the {} car", model.kind),
            re: p.re,
            im: p.im,
        });
    }
    // The integrand xᵀ(Q + NF + FᵀNᵀ + FᵀRF)x of u = F x.
    let cost = cost_matrices(study, model);
    let f = &law.state_gain;
    let mut weight = cost.state + f.transpose() * cost.control * f;
    if let Some(cross) = &cost.cross {
        let nf = cross * f;
        weight += &nf + nf.transpose();
    }
    let p = solve_lyapunov(a_cl, &weight).map_err(|source| DesignError::Lyapunov {
        law: name.to_string(),
        source,
    })?;
    let x0 = step_initial_state(model);
    Ok((x0.transpose() * p * &x0)[(0, 0)])
}

/// The design of the study's half or full car: the centralised LQR and every law scored.
pub fn design_car(study: &Study) -> Result<CarDesign, DesignError> {
    let model = CarModel::new(&study.car).ok_or_else(|| {
        DesignError::Parameter(ParameterError::new(
            "vehicle.model",
            0.0,
            "",
            "\"half\" or \"full\" for a whole-vehicle design (the quarter car is designed \
             by the thesis's laws)",
        ))
    })?;
    design_model(study, &model)
}

/// [`design_car`] for a given model.
pub fn design_model(study: &Study, model: &CarModel) -> Result<CarDesign, DesignError> {
    crate::config::validate(study)?;
    let centralised = centralised_lqr(study, model)?;
    let mut laws = Vec::with_capacity(CarController::ALL.len());
    let mut optimum = f64::NAN;
    for controller in CarController::ALL {
        let law = car_law(study, model, controller, Some(&centralised))?;
        let a_cl = closed_loop_matrix(model, &law);
        let closed_loop_poles = eigenvalue_poles(&a_cl, controller.name())?;
        // The poles once, for the summary and the stability test of the index.
        let (performance_index, note) =
            match index_of_closed_loop(study, model, &law, &a_cl, &closed_loop_poles) {
                Ok(j) => (Some(j), None),
                // The centralised law is stabilising by construction: its failure is the
                // design's.
                Err(e) if controller == CarController::Centralised => return Err(e),
                Err(e) => (None, Some(e.to_string())),
            };
        if controller == CarController::Centralised {
            optimum = performance_index.unwrap_or(f64::NAN);
        }
        laws.push(CarLawSummary {
            controller,
            signals: controller.signals(),
            closed_loop_poles,
            performance_index,
            increase_percent: performance_index.map(|j| 100.0 * (j - optimum) / optimum),
            note,
        });
    }
    Ok(CarDesign {
        model: model.kind,
        corners: model.corners.iter().map(|c| c.name).collect(),
        centralised,
        laws,
    })
}
