//! The centralised LQR's optional body-acceleration weights (`weights.*_acceleration`):
//! none leaves the law bit for bit as without them; with weights the gain is optimal for
//! the whole cost with its cross term N (against the zero-weight gain, by Lyapunov
//! solutions of the closed loops), J = x0ᵀ P x0, the CARE with the cross term holds, and
//! the weighted acceleration falls as its weight rises.

use nalgebra::{DMatrix, DVector};
use suspension::config::Configuration;
use suspension::linalg::lyapunov::solve_lyapunov;
use suspension::params::Study;
use suspension::vehicle::design::{
    centralised_lqr, cost_matrices, cost_weights, design_model, step_initial_state,
};
use suspension::vehicle::model::CarModel;
use suspension::vehicle::VehicleModel;
use suspension::{solve_care, CareOptions};

fn with_weights(kind: VehicleModel, heave: f64, pitch: f64, roll: f64) -> Study {
    let mut study = Study::PASSENGER_CAR;
    study.car.model = kind;
    study.car.acceleration_weights.heave = heave;
    study.car.acceleration_weights.pitch = pitch;
    study.car.acceleration_weights.roll = roll;
    study
}

/// The cost built here from its definition, independently of `cost_matrices`: the body
/// rows of q̈ = the body rows of the acceleration half of A x + B u.
fn cost_by_definition(
    study: &Study,
    model: &CarModel,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (q, r) = cost_weights(study, model);
    let n = model.coordinates();
    let body = n - model.corner_count();
    let (a, b) = (model.state_matrix(), model.input_matrix());
    let w = study.car.acceleration_weights;
    let weights = [w.heave, w.pitch, w.roll];
    let mut q_full = q;
    let mut cross = DMatrix::zeros(a.nrows(), b.ncols());
    let mut r_full = r;
    for (k, weight) in weights.iter().enumerate().take(body) {
        let c = a.row(n + k).transpose();
        let d = b.row(n + k).transpose();
        q_full += &c * c.transpose() * *weight;
        cross += &c * d.transpose() * *weight;
        r_full += &d * d.transpose() * *weight;
    }
    (q_full, cross, r_full)
}

/// J of u = F x from x0 under the cost (Q, N, R): x0ᵀ P x0 with
/// (A + BF)ᵀP + P(A + BF) + Q + NF + FᵀNᵀ + FᵀRF = 0.
fn cost_of_gain(
    model: &CarModel,
    f: &DMatrix<f64>,
    (q, n, r): &(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>),
) -> DMatrix<f64> {
    let a_cl = model.state_matrix() + model.input_matrix() * f;
    let nf = n * f;
    let weight = q + &nf + nf.transpose() + f.transpose() * r * f;
    solve_lyapunov(&a_cl, &weight).unwrap()
}

#[test]
fn without_weights_the_law_is_bit_for_bit_the_one_without_them() {
    for kind in [VehicleModel::Half, VehicleModel::Full] {
        let study = with_weights(kind, 0.0, 0.0, 0.0);
        let model = CarModel::of_kind(&study.car, kind);
        let cost = cost_matrices(&study, &model);
        let (q, r) = cost_weights(&study, &model);
        assert!(cost.cross.is_none());
        assert_eq!(cost.state, q);
        assert_eq!(cost.control, r);
        // The gain F = −BᵀP/r of the plain CARE, solved here.
        let b = model.input_matrix();
        let s = solve_care(&model.state_matrix(), &b, &q, &r, &CareOptions::default()).unwrap();
        let expected = -(b.transpose() * &s.x) / study.weights.control;
        let lqr = centralised_lqr(&study, &model).unwrap();
        assert_eq!(lqr.state_gain, expected);
        assert_eq!(lqr.riccati_solution, s.x);
        // The preset carries no weights, so its design is this one.
        assert!(Study::PASSENGER_CAR.car.acceleration_weights.is_none());
    }
}

#[test]
fn the_weighted_law_is_optimal_for_the_whole_cost() {
    for (kind, weights) in [
        (VehicleModel::Half, (0.05, 0.2, 0.0)),
        (VehicleModel::Full, (0.05, 0.2, 0.5)),
        (VehicleModel::Full, (1.0, 0.0, 0.0)),
    ] {
        let study = with_weights(kind, weights.0, weights.1, weights.2);
        let model = CarModel::of_kind(&study.car, kind);
        let cost = cost_by_definition(&study, &model);
        // The library's cost is the definition (up to the symmetrisation's rounding).
        let lib = cost_matrices(&study, &model);
        let cross = lib.cross.clone().unwrap();
        assert!((&lib.state - &cost.0).norm() <= 1e-14 * cost.0.norm());
        assert!((&cross - &cost.1).norm() <= 1e-14 * cost.1.norm());
        assert!((&lib.control - &cost.2).norm() <= 1e-14 * cost.2.norm());

        let lqr = centralised_lqr(&study, &model).unwrap();
        let p = &lqr.riccati_solution;
        let (a, b) = (model.state_matrix(), model.input_matrix());
        // The CARE with the cross term: AᵀP + PA − (PB + N)R⁻¹(BᵀP + Nᵀ) + Q = 0, and
        // F = −R⁻¹(BᵀP + Nᵀ). Both to the rounding of the transformed solve (≈1e−13 of
        // the terms' size: the transformation's products carry ‖N R⁻¹ Nᵀ‖ ≈ ‖Q‖).
        let (q, n, r) = &cost;
        let r_inv = r.clone().try_inverse().unwrap();
        let pb_n = p * &b + n;
        let residual = a.transpose() * p + p * &a - &pb_n * &r_inv * pb_n.transpose() + q;
        let scale = (a.transpose() * p).norm() + q.norm();
        assert!(
            residual.norm() <= 1e-10 * scale,
            "{kind}: {:e}",
            residual.norm() / scale
        );
        let gain = -(&r_inv * pb_n.transpose());
        assert!((&gain - &lqr.state_gain).norm() <= 1e-9 * gain.norm());

        // J = x0ᵀ P x0 by the closed loop's Lyapunov solution of the whole cost: the
        // Riccati P itself (both well conditioned here: 1e−9).
        let x0 = step_initial_state(&model);
        let p_cl = cost_of_gain(&model, &lqr.state_gain, &cost);
        let j = (x0.transpose() * &p_cl * &x0)[(0, 0)];
        let j_riccati = (x0.transpose() * p * &x0)[(0, 0)];
        assert!(
            (j - j_riccati).abs() <= 1e-9 * j,
            "{kind}: {j} vs {j_riccati}"
        );
        // The design scores the centralised law by the same number.
        let design = design_model(&study, &model).unwrap();
        let scored = design.laws[0].performance_index.unwrap();
        assert!((scored - j).abs() <= 1e-9 * j);

        // Optimality: the gain designed without the weights costs more under the whole
        // cost, for the step state and for every initial state (P_0 − P ⪰ 0).
        let plain = centralised_lqr(&with_weights(kind, 0.0, 0.0, 0.0), &model).unwrap();
        let p_plain = cost_of_gain(&model, &plain.state_gain, &cost);
        let j_plain = (x0.transpose() * &p_plain * &x0)[(0, 0)];
        assert!(j_plain > j, "{kind}: {j_plain} ≤ {j}");
        let gap = suspension::linalg::min_symmetric_eigenvalue(&(&p_plain - &p_cl));
        assert!(
            gap >= -1e-9 * p_cl.norm(),
            "{kind}: λ_min(P_0 − P) = {gap:e}"
        );
        // Every other law scores at least the optimum under the whole cost.
        for law in &design.laws[1..] {
            if let Some(other) = law.performance_index {
                assert!(
                    other >= scored * (1.0 - 1e-9),
                    "{}: {other} < {scored}",
                    law.controller
                );
            }
        }
    }
}

#[test]
fn the_weighted_acceleration_falls_as_its_weight_rises() {
    // For a fixed initial state, the optimum of J_rest + w J_a has J_a non-increasing in w
    // (compare the optima at two weights): here J_a = ∫ z̈² dt (or θ̈², φ̈²) from one
    // initial state, from the closed loop's Lyapunov solution with output C_a + D_a F.
    for (kind, axis) in [
        (VehicleModel::Half, 0),
        (VehicleModel::Half, 1),
        (VehicleModel::Full, 0),
        (VehicleModel::Full, 2),
    ] {
        let mut last = f64::INFINITY;
        let mut first = f64::NAN;
        for w in [0.0, 0.003, 0.03, 0.3, 3.0] {
            let mut ws = [0.0; 3];
            ws[axis] = w;
            let study = with_weights(kind, ws[0], ws[1], ws[2]);
            let model = CarModel::of_kind(&study.car, kind);
            let lqr = centralised_lqr(&study, &model).unwrap();
            let n = model.coordinates();
            let (a, b) = (model.state_matrix(), model.input_matrix());
            let f = &lqr.state_gain;
            let out: DVector<f64> = (a.row(n + axis) + b.row(n + axis) * f).transpose();
            let a_cl = &a + &b * f;
            let p = solve_lyapunov(&a_cl, &(&out * out.transpose())).unwrap();
            // The step state with the body also pitched and rolled by 0.05 rad (the step
            // alone does not roll the car).
            let mut x0 = step_initial_state(&model);
            for k in 1..n - model.corner_count() {
                x0[k] = 0.05;
            }
            let j_a = (x0.transpose() * p * &x0)[(0, 0)];
            assert!(
                j_a <= last * (1.0 + 1e-9),
                "{kind} axis {axis}, w = {w}: {j_a} > {last}"
            );
            if first.is_nan() {
                first = j_a;
            }
            last = j_a;
        }
        // And it falls substantially over three decades of weight.
        assert!(last < 0.7 * first, "{kind} axis {axis}: {last} vs {first}");
    }
}

#[test]
fn the_keys_belong_to_the_half_and_full_car() {
    // Set on the full car: accepted and used.
    let c = Configuration::preset("passenger-car")
        .and_then(|mut c| {
            c.apply_set("weights.heave_acceleration=0.1")?;
            c.apply_set("weights.roll_acceleration=0.2")?;
            Ok(c)
        })
        .unwrap();
    c.validate().unwrap();
    assert_eq!(c.study.car.acceleration_weights.heave, 0.1);
    assert_eq!(c.study.car.acceleration_weights.roll, 0.2);
    // Refused by name on the quarter car, whose laws have no body rotation.
    let mut q = Configuration::preset("thesis-rig").unwrap();
    q.apply_set("weights.pitch_acceleration=1").unwrap();
    let e = q.validate().unwrap_err().to_string();
    assert!(
        e.contains("weights.pitch_acceleration") && e.contains("half and full car"),
        "{e}"
    );
    // A negative or non-finite weight is refused with its unit.
    for bad in ["-1", "nan", "inf"] {
        let mut c = Configuration::preset("passenger-car").unwrap();
        if c.apply_set(&format!("weights.heave_acceleration={bad}"))
            .is_err()
        {
            continue; // the parser already refuses it
        }
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("weights.heave_acceleration") && e.contains("s⁴/m²"),
            "{e}"
        );
    }
}
