//! The hydraulic actuator at every corner of the half and full car
//! (`hydraulic::CarHydraulicModel`, `analysis::car_hydraulic`), by independent routes:
//! rest stays at rest, the analytic Jacobian against central differences, the fluid
//! balance of every chamber pair, mirror symmetry and the half car, the ideal linear
//! loop of the same law as the limit of a stiff, fast force loop, the block solve of
//! RODAS4's iteration matrix against a dense LU, and a sampled road against fine RK4.

use suspension::analysis::car_hydraulic::{car_hydraulic_model, simulate_car_hydraulic_into};
use suspension::analysis::hydraulic_runs::{IntegratorKind, IntegratorRequest, RunSettings};
use suspension::hydraulic::{force_loop_diagnosis, CarHydraulicModel, CarRoad};
use suspension::ode::{OdeJacobian, OdeSystem};
use suspension::params::Study;
use suspension::vehicle::design::{car_law, corner_quarter_car, CarController, CarLaw};
use suspension::vehicle::model::CarModel;
use suspension::vehicle::response::{
    car_step_response_into, CarClosedLoop, CarInput, CarOutput, CarOutputKind, CarStep,
};
use suspension::vehicle::VehicleModel;

fn car(kind: VehicleModel, controller: CarController) -> (Study, CarModel, CarLaw) {
    let study = Study::PASSENGER_CAR;
    let model = CarModel::of_kind(&study.car, kind);
    let law = car_law(&study, &model, controller, None).unwrap();
    (study, model, law)
}

/// A state away from rest, deterministic: every displacement, velocity and pressure moved.
fn perturbed(model: &CarHydraulicModel) -> Vec<f64> {
    let mut x = model.rest_state();
    let l = model.state_layout();
    for (k, v) in x.iter_mut().enumerate() {
        let s = ((k as f64 + 1.0) * 0.754_877_666).sin();
        if k < l.coordinates {
            *v += 2e-3 * s;
        } else if k < 2 * l.coordinates {
            *v += 5e-2 * s;
        } else if l.name(k) == "Py" || l.name(k) == "Pz" {
            *v += 4e5 * s;
        } else {
            *v += 1e-5 * s;
        }
    }
    x
}

#[test]
fn the_car_at_rest_stays_at_rest() {
    for kind in [VehicleModel::Half, VehicleModel::Full] {
        let (study, model, law) = car(kind, CarController::Centralised);
        let mut m = car_hydraulic_model(&study, &model, &law, CarRoad::flat(&model)).unwrap();
        let x0 = m.rest_state();
        let mut dx = vec![1.0; x0.len()];
        m.derivative(0.0, &x0, &mut dx);
        // Py Ay = Pz Az at rest, the spool at null: every rate is exactly 0.
        assert!(dx.iter().all(|v| *v == 0.0), "{dx:?}");
        let run = simulate_car_hydraulic_into(&mut m, 0.2, 1e-2, &RunSettings::DEFAULT, |o| {
            assert_eq!(o.heave_m, 0.0);
            for c in &o.corners[..o.corner_count] {
                assert_eq!(c.force_n, 0.0);
                assert_eq!(c.pressure_y_pa, x0[2 * model.coordinates()]);
            }
            Ok(())
        })
        .unwrap();
        assert_eq!(run.summary.samples, 21);
        assert_eq!(run.summary.peak_seat_acceleration_m_per_s2, 0.0);
    }
}

#[test]
fn the_analytic_jacobian_matches_central_differences() {
    // With a valve lag, a drive filter, leakage, friction and flow smoothing, so that
    // every row of the model is differentiated (the smoothing makes the flow law
    // differentiable at every state).
    let (mut study, model, law) = car(VehicleModel::Full, CarController::Centralised);
    study.hydraulic_options.valve_time_constant_s = 2e-3;
    study.hydraulic_options.drive_filter_cutoff_hz = Some(60.0);
    study.hydraulic_options.coulomb_friction_n = 20.0;
    study.hydraulic_options.friction_velocity_scale_m_per_s = 0.1;
    study.hydraulic_options.flow_smoothing_pressure_pa = 1e4;
    study.actuator.leakage_coefficient = 1e-12;
    let road = CarRoad::step(&model, CarInput::InPhase, 0.01, Some(10.0)).unwrap();
    let m = car_hydraulic_model(&study, &model, &law, road).unwrap();
    let mut x = perturbed(&m);
    let n = x.len();
    assert_eq!(n, 14 + 4 * 6);
    let mut jac = vec![0.0; n * n];
    m.jacobian(0.05, &x, &mut jac).unwrap();
    let mut sys = m.clone();
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        // Central differences: truncation h² f''' and rounding ε|f|/h; h = 1e-6 of the
        // state's scale balances them at ≈ 1e-8 relative to the column's scale.
        let scale = x[j].abs().max(if j < 14 { 1e-2 } else { 1e-4 });
        let h = 1e-6 * scale;
        let xj = x[j];
        x[j] = xj + h;
        sys.derivative(0.05, &x, &mut fp);
        x[j] = xj - h;
        sys.derivative(0.05, &x, &mut fm);
        x[j] = xj;
        for i in 0..n {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            let a = jac[i * n + j];
            let size = a.abs().max(fd.abs());
            // 1e-5 relative, plus an absolute floor for entries that cancel to near 0.
            assert!(
                (a - fd).abs() <= 1e-5 * size + 1e-7 * (fp[i].abs() + 1.0) / scale,
                "entry ({i}, {j}) [{} / {}]: analytic {a:e}, differences {fd:e}",
                m.state_layout().name(i),
                m.state_layout().name(j)
            );
        }
    }
}

#[test]
fn every_chamber_pair_conserves_fluid() {
    // Cy Py' + Cz Pz' + Vy' + Vz' = Qy − Qz (C = V/β, Vy' = Ay·v, Vz' = −Az·v with the
    // extension rate v): the mass-conserving leakage moves oil from y to z only.
    let (mut study, model, law) = car(VehicleModel::Full, CarController::Decentralised);
    study.actuator.leakage_coefficient = 3e-12;
    study.actuator.piston_area_z = 0.2e-3;
    let m = car_hydraulic_model(&study, &model, &law, CarRoad::flat(&model)).unwrap();
    let x = perturbed(&m);
    let o = m.outputs(0.0, &x).unwrap();
    let beta = study.actuator.bulk_modulus;
    for c in &o.corners[..o.corner_count] {
        let v = c.extension_rate_m_per_s;
        let lhs = c.chamber_volume_y_m3 / beta * c.pressure_rate_y_pa_per_s
            + c.chamber_volume_z_m3 / beta * c.pressure_rate_z_pa_per_s
            + study.actuator.piston_area_y * v
            - study.actuator.piston_area_z * v;
        let rhs = c.flow_y_m3_per_s - c.flow_z_m3_per_s;
        // Each term is at most a few 1e-5 m³/s: rounding of a few ulps of those.
        let size = c.flow_y_m3_per_s.abs()
            + c.flow_z_m3_per_s.abs()
            + study.actuator.piston_area_y * v.abs();
        assert!(
            (lhs - rhs).abs() <= 1e-13 * size.max(1e-9),
            "{lhs:e} vs {rhs:e}"
        );
    }
}

#[test]
fn a_symmetric_car_in_phase_has_no_roll_and_each_side_is_the_half_car() {
    let settings = RunSettings::DEFAULT;
    let run = |kind| {
        let (study, model, law) = car(kind, CarController::Decentralised);
        let road = CarRoad::bump(&model, CarInput::InPhase, 0.02, 2.0, 10.0).unwrap();
        let mut m = car_hydraulic_model(&study, &model, &law, road).unwrap();
        let mut rows = Vec::new();
        let r = simulate_car_hydraulic_into(&mut m, 0.8, 2e-3, &settings, |o| {
            rows.push(*o);
            Ok(())
        })
        .unwrap();
        (rows, r)
    };
    let (full, full_run) = run(VehicleModel::Full);
    let (half, half_run) = run(VehicleModel::Half);
    assert_eq!(full_run.plan.kind, half_run.plan.kind);
    let peak_heave = full_run.summary.peak_heave_m;
    let peak_travel = full_run.summary.corners[0].peak_travel_m;
    assert!(peak_heave > 1e-3, "the bump moves the body: {peak_heave}");
    for (f, h) in full.iter().zip(&half) {
        // Left and right see the same road and the same law: the mirror states stay
        // equal, so the roll is rounding only.
        assert!(
            f.roll_rad.abs() < 1e-12,
            "roll {} at {}",
            f.roll_rad,
            f.time_s
        );
        let (fl, fr, rl, rr) = (f.corners[0], f.corners[1], f.corners[2], f.corners[3]);
        assert!((fl.travel_m - fr.travel_m).abs() < 1e-12 * peak_travel.max(1e-3));
        assert!((rl.force_n - rr.force_n).abs() < 1e-9 * fl.force_n.abs().max(1.0));
        // The half car (half the body mass and pitch inertia, one wheel per axle) moves
        // as each side. The two runs take different step sequences (RODAS4 controls
        // the error of 22 against 12 states), so they agree to the integrator's
        // tolerance, 1e-6 relative, with a margin of 100.
        let tol = 1e-4;
        assert!(
            (f.heave_m - h.heave_m).abs() < tol * peak_heave,
            "{} {}",
            f.heave_m,
            h.heave_m
        );
        assert!((fl.travel_m - h.corners[0].travel_m).abs() < tol * peak_travel);
        assert!((rl.travel_m - h.corners[1].travel_m).abs() < tol * peak_travel);
    }
}

#[test]
fn a_stiff_fast_force_loop_approaches_the_ideal_linear_loop() {
    // With 1000 times the rig's flow coefficient the force loop puts only the damper
    // c_eq = A/(Kq Kf Klc) in series with the hydraulic spring between body and axle
    // (docs/model.md section 3.6), and lags the desired force by τ_F = c_eq/k_h. Its
    // effect on the response is bounded by the extra damping against the passive
    // damper, c_eq/c_s, plus the lag over the fastest mode the step excites (wheel hop,
    // about 10 Hz): ω τ_F.
    let (mut study, model, law) = car(VehicleModel::Full, CarController::Centralised);
    study.actuator.flow_coefficient *= 1000.0;
    let quarter = corner_quarter_car(&model, 0);
    let diagnosis = force_loop_diagnosis(&study.actuator, &quarter, 1.0).unwrap();
    let c_eq = diagnosis.equivalent_damping_n_s_per_m;
    let tau = diagnosis.force_time_constant_s;
    let bound = c_eq / study.car.front.damping + 2.0 * std::f64::consts::PI * 10.0 * tau;
    assert!(
        bound < 0.02,
        "the loop is fast enough for the comparison: {bound}"
    );
    let height = 0.01;
    let speed = 10.0;
    let road = CarRoad::step(&model, CarInput::InPhase, height, Some(speed)).unwrap();
    let mut m = car_hydraulic_model(&study, &model, &law, road).unwrap();
    let h = 1e-3;
    let duration = 1.0;
    let mut nonlinear = Vec::new();
    let settings = RunSettings {
        integrator: IntegratorRequest::Auto,
        relative_tolerance: 1e-7,
        ..RunSettings::DEFAULT
    };
    let run = simulate_car_hydraulic_into(&mut m, duration, h, &settings, |o| {
        nonlinear.push((
            o.heave_m,
            o.pitch_rad,
            o.corners[0].travel_m,
            o.corners[2].force_n,
        ));
        Ok(())
    })
    .unwrap();
    assert_eq!(run.plan.kind, IntegratorKind::Stiff);
    let cl = CarClosedLoop::new(&model, &law);
    let outputs = [
        CarOutput {
            kind: CarOutputKind::Heave,
            corner: None,
        },
        CarOutput {
            kind: CarOutputKind::Pitch,
            corner: None,
        },
        CarOutput {
            kind: CarOutputKind::Travel,
            corner: Some(0),
        },
        CarOutput {
            kind: CarOutputKind::Force,
            corner: Some(2),
        },
    ];
    let step = CarStep {
        input: CarInput::InPhase,
        speed_m_per_s: Some(speed),
        amplitude_m: height,
        time_step_s: h,
        samples: nonlinear.len(),
    };
    let mut ideal = Vec::new();
    car_step_response_into(&cl, &outputs, &step, |_, y| {
        ideal.push((y[0], y[1], y[2], y[3]));
        Ok(())
    })
    .unwrap();
    assert_eq!(ideal.len(), nonlinear.len());
    let peak =
        |f: fn(&(f64, f64, f64, f64)) -> f64| ideal.iter().map(|v| f(v).abs()).fold(0.0, f64::max);
    let peaks = [peak(|v| v.0), peak(|v| v.1), peak(|v| v.2)];
    let mut worst = [0.0_f64; 3];
    for (a, b) in nonlinear.iter().zip(&ideal) {
        for (k, (x, y)) in [(a.0, b.0), (a.1, b.1), (a.2, b.2)].into_iter().enumerate() {
            worst[k] = worst[k].max((x - y).abs() / peaks[k]);
        }
    }
    // Three times the bound: the estimate is first order in both effects (measured:
    // 1.0e-3 of the peak against a bound of 3.4e-3).
    for w in worst {
        assert!(
            w < 3.0 * bound,
            "worst relative error {worst:?}, bound {bound}"
        );
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    let (mut study, model, law) = car(VehicleModel::Full, CarController::Skyhook);
    assert!(CarRoad::step(&model, CarInput::InPhase, 0.01, Some(0.0)).is_err());
    assert!(CarRoad::bump(&model, CarInput::InPhase, 0.01, -1.0, 10.0).is_err());
    assert!(CarRoad::sampled(&model, 1e-3, &[0.0, 1.0], &[0.0], 10.0).is_err());
    let half = CarModel::of_kind(&study.car, VehicleModel::Half);
    assert!(CarHydraulicModel::new(
        &model,
        &law,
        study.actuator,
        study.hydraulic_options,
        CarRoad::flat(&half)
    )
    .is_err());
    study.hydraulic_options.velocity_estimation =
        suspension::hydraulic::VelocityEstimation::BandPass;
    let e = car_hydraulic_model(&study, &model, &law, CarRoad::flat(&model)).unwrap_err();
    assert!(
        e.to_string().contains("hydraulic.velocity_estimation"),
        "{e}"
    );
}

#[test]
fn a_sampled_road_run_stops_at_every_sample_and_agrees_with_fine_rk4() {
    // A class C track at 20 m/s, one sample per ms: the road is linear between samples,
    // so its slope jumps at every sample, the front wheels' on the ms and the rear
    // wheels' L/V = 0.1407 s later, between them. The run stops at each of those
    // breakpoints, so no RODAS4 step crosses a kink: the error control accepts almost
    // every step, and the steps are the breakpoints' intervals.
    use suspension::road::{synthesize, IsoRoad, RoadClass, SynthesisMethod, SynthesisSettings};
    let (study, model, law) = car(VehicleModel::Full, CarController::Centralised);
    let (duration, step, speed) = (0.4, 1e-3, 20.0);
    let settings = SynthesisSettings {
        speed_m_per_s: speed,
        duration_s: duration,
        time_step_s: step,
        seed: 1,
    };
    let track = synthesize(
        &IsoRoad::from_class(RoadClass::C),
        &SynthesisMethod::sines(),
        &settings,
    )
    .unwrap()
    .displacement_m;
    let road = CarRoad::sampled(&model, step, &track, &track, speed).unwrap();
    let mut breakpoints = 0usize;
    let mut t = 0.0;
    while let Some(b) = road.next_breakpoint_after(t) {
        if b > duration {
            break;
        }
        breakpoints += 1;
        t = b;
    }
    // 400 front samples (1 ms to 0.4 s) and 260 rear ones (0.1407 s to 0.3997 s).
    assert_eq!(breakpoints, 400 + 260);
    let run = |integrator| {
        let mut m = car_hydraulic_model(&study, &model, &law, road.clone()).unwrap();
        let mut series = Vec::new();
        let settings = RunSettings {
            integrator,
            ..RunSettings::DEFAULT
        };
        let run = simulate_car_hydraulic_into(&mut m, duration, step, &settings, |o| {
            series.push([
                o.heave_m,
                o.pitch_rad,
                o.corners[0].travel_m,
                o.corners[2].travel_m,
                o.corners[0].force_n,
                o.corners[2].force_n,
            ]);
            Ok(())
        })
        .unwrap();
        (run, series)
    };
    let (stiff, implicit) = run(IntegratorRequest::Auto);
    assert_eq!(stiff.plan.kind, IntegratorKind::Stiff);
    let stats = stiff.summary.statistics;
    // Every breakpoint ends a step; between them the error control needs no more, and
    // rejects few (measured: 675 accepted, 3 rejected; before the run stopped at the
    // breakpoints, the 10 s run of this road took 10 attempts per ms, 36 % rejected).
    assert!(stats.accepted_steps >= breakpoints, "{stats:?}");
    assert!(
        stats.accepted_steps <= breakpoints + breakpoints / 10,
        "{stats:?}"
    );
    assert!(stats.rejected_steps <= breakpoints / 20, "{stats:?}");
    // The independent route: RK4 at a fixed 10 µs (a third of the linearised stability
    // limit, 32 µs; its error, O(h⁴), is far below RODAS4's at rtol 1e-6).
    let (_, explicit) = run(IntegratorRequest::Rk4 { step_s: Some(1e-5) });
    assert_eq!(implicit.len(), explicit.len());
    let mut worst = [0.0_f64; 6];
    let mut peak = [0.0_f64; 6];
    for (a, b) in implicit.iter().zip(&explicit) {
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            worst[k] = worst[k].max((x - y).abs());
            peak[k] = peak[k].max(y.abs());
        }
    }
    // The motion to the relative tolerance, 1e-6 of its peak (measured: 3e-8 at most).
    for (k, (w, p)) in worst.iter().zip(&peak).enumerate().take(4) {
        assert!(w < &(1e-6 * p), "output {k}: {w} of {p}");
    }
    // The force F = Ay Py − Az Pz is the difference of two pressures near Ps/2, each
    // held to rtol·P ≈ 1e-6 · Ps per step: its error scale is rtol · Ps · A (2.4 mN
    // here); allow 10 of them for what the steps accumulate (measured: 8.0 mN, 3.4 scales).
    let a = &study.actuator;
    let force_scale = RunSettings::DEFAULT.relative_tolerance * a.supply_pressure * a.piston_area_y;
    for (k, w) in worst.iter().enumerate().skip(4) {
        assert!(
            *w < 10.0 * force_scale,
            "force {k}: {w} N against a scale of {force_scale} N"
        );
    }
}

#[test]
fn the_block_factorisation_solves_the_iteration_matrix_as_a_dense_lu() {
    // E = d·I − J at a state away from rest, for d = 1/(h γ) over steps h from 0.1 s to
    // 1 µs (γ = 1/4), half and full car, with and without the valve lag and the drive
    // filter (2 and 6 states per corner): the model's block solve against nalgebra's LU
    // of the whole matrix. E's rows mix Pa/s with m/s, so its normwise condition number
    // (1e11 to 1e22) bounds nothing useful; the block solve's componentwise backward
    // error is at rounding level, 100 ε allowed (measured: 12 ε at most, where the dense
    // LU's reaches 2e-5 on the badly scaled rows), and the two solutions agree to 1e-11
    // (measured: 2e-13).
    use suspension::nalgebra::{DMatrix, DVector};
    for kind in [VehicleModel::Half, VehicleModel::Full] {
        for extra_states in [false, true] {
            let (mut study, model, law) = car(kind, CarController::Centralised);
            if extra_states {
                study.hydraulic_options.valve_time_constant_s = 2e-3;
                study.hydraulic_options.drive_filter_cutoff_hz = Some(60.0);
            }
            let road = CarRoad::step(&model, CarInput::InPhase, 0.01, Some(10.0)).unwrap();
            let mut m = car_hydraulic_model(&study, &model, &law, road).unwrap();
            let x = perturbed(&m);
            let n = x.len();
            let mut jac = vec![0.0; n * n];
            m.jacobian(0.05, &x, &mut jac).unwrap();
            for h in [1e-1, 1e-3, 1e-6] {
                let d = 1.0 / (0.25 * h);
                assert!(m.factor_iteration_matrix(d, &jac), "{kind:?} h = {h}");
                let e = DMatrix::from_fn(n, n, |i, j| {
                    if i == j {
                        d - jac[i * n + j]
                    } else {
                        -jac[i * n + j]
                    }
                });
                // A right-hand side with every state's scale: RODAS4's stages are
                // increments of the state over a step.
                let r = DVector::from_fn(n, |i, _| {
                    let scale = if i < 2 * m.state_layout().coordinates {
                        1e-3
                    } else {
                        1e3
                    };
                    scale * ((i as f64 + 1.0) * 0.618_034).sin()
                });
                let mut y = r.as_slice().to_vec();
                m.solve_iteration_matrix(&mut y);
                let y = DVector::from_vec(y);
                let dense = e.clone().lu().solve(&r).unwrap();
                let difference = (&y - &dense).norm() / dense.norm();
                // The componentwise backward error (Oettli–Prager) of each solution:
                // max_i |E y − r|_i / (|E| |y| + |r|)_i, free of the units' scales.
                let backward = |y: &DVector<f64>| {
                    let residual = &e * y - &r;
                    let bound = e.abs() * y.abs() + r.abs();
                    (0..n).fold(0.0_f64, |w, i| w.max(residual[i].abs() / bound[i]))
                };
                let (ours, theirs) = (backward(&y), backward(&dense));
                assert!(
                    ours < 1e2 * f64::EPSILON,
                    "{kind:?} h = {h}: backward error {ours:e} (dense LU: {theirs:e})"
                );
                assert!(
                    difference < 1e-11,
                    "{kind:?} h = {h}: {difference:e} from the dense LU"
                );
            }
            // A Jacobian without the structure (a corner's row depending on another
            // corner's pressure) is left to the integrator's dense LU.
            let l = m.state_layout();
            let mut other = jac.clone();
            other[l.pressure_y(0) * n + l.pressure_y(1)] = 1.0;
            assert!(!m.factor_iteration_matrix(4e3, &other));
            let mut rows = jac.clone();
            rows[1] = 1.0; // q0' depending on q1
            assert!(!m.factor_iteration_matrix(4e3, &rows));
        }
    }
}
