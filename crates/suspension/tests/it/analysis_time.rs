//! Time responses by exact discretisation, checked against an independent RK4 integration
//! of the physical equations, and the step characteristics.

use suspension::analysis::time::{step_metrics, time_response, Interpolation, RoadInput};
use suspension::analysis::{linear_closed_loop, Controller, LinearClosedLoop, Output};
use suspension::lqr::design;
use suspension::params::Study;

fn loop_of(study: &Study, c: Controller) -> LinearClosedLoop {
    let report = design(study).unwrap();
    linear_closed_loop(c, study, &report).unwrap()
}

/// RK4 of M1 x1'' = λ (x0 − x1) − u, M2 x2'' = u with u = K [x1 − x0, x2 − x0, x3, x4],
/// for a road x0 = H from t = 0, written in physical coordinates (independent of the
/// library's closed-loop matrices).
fn rk4_step_response(
    study: &Study,
    gain: &[f64],
    height: f64,
    t_end: f64,
    h: f64,
) -> Vec<[f64; 4]> {
    let v = &study.vehicle;
    let f = |x: &[f64; 4]| -> [f64; 4] {
        let u =
            gain[0] * (x[0] - height) + gain[1] * (x[1] - height) + gain[2] * x[2] + gain[3] * x[3];
        [
            x[2],
            x[3],
            (v.tyre_stiffness * (height - x[0]) - u) / v.axle_mass,
            u / v.body_mass,
        ]
    };
    let steps = (t_end / h).round() as usize;
    let mut x = [0.0; 4];
    let mut out = vec![x];
    for _ in 0..steps {
        let add = |a: &[f64; 4], b: &[f64; 4], s: f64| {
            [
                a[0] + s * b[0],
                a[1] + s * b[1],
                a[2] + s * b[2],
                a[3] + s * b[3],
            ]
        };
        let k1 = f(&x);
        let k2 = f(&add(&x, &k1, h / 2.0));
        let k3 = f(&add(&x, &k2, h / 2.0));
        let k4 = f(&add(&x, &k3, h));
        for i in 0..4 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        out.push(x);
    }
    out
}

#[test]
fn step_response_matches_an_independent_rk4_integration() {
    // RK4 at h = 1e−5 s on poles up to 62 rad/s has a global error ~ (hω)^4 ≈ 1e−13
    // relative: far below the 1e−9 of the test, which is the discretisation's rounding.
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let l = loop_of(&study, Controller::Optimal);
    let h = 1e-5;
    let reference = rk4_step_response(&study, &report.standard.gain, 0.05, 2.0, h);
    let r = time_response(
        &l,
        &RoadInput::Step { amplitude_m: 0.05 },
        1e-3,
        2.0,
        None,
        &[Output::AxleDisplacement, Output::BodyDisplacement],
    )
    .unwrap();
    for (k, t) in r.time_s.iter().enumerate() {
        let x = reference[(t / h).round() as usize];
        assert!((r.values[0][k] - x[0]).abs() < 1e-9 * 0.05, "axle at {t}");
        assert!((r.values[1][k] - x[1]).abs() < 1e-9 * 0.05, "body at {t}");
    }
}

#[test]
fn a_held_sampled_step_equals_the_step_input() {
    let study = Study::THESIS_RIG;
    let l = loop_of(&study, Controller::FrequencyShaped);
    let road = vec![0.02; 3001];
    let outs = [
        Output::BodyDisplacement,
        Output::SuspensionTravel,
        Output::ActuatorForce,
    ];
    let a = time_response(
        &l,
        &RoadInput::Step { amplitude_m: 0.02 },
        1e-3,
        3.0,
        None,
        &outs,
    )
    .unwrap();
    // A held road that is 0.02 m from the first sample on, starting from rest at 0 m:
    // the initial state is then z(0) = [−0.02, −0.02, 0, 0, 0] (the car 0.02 m below it).
    let z0 = [-0.02, -0.02, 0.0, 0.0, 0.0];
    let b = time_response(
        &l,
        &RoadInput::Sampled {
            displacement_m: &road,
            interpolation: Interpolation::Hold,
        },
        1e-3,
        0.0,
        Some(&z0),
        &outs,
    )
    .unwrap();
    for ((output, ya), yb) in outs.iter().zip(&a.values).zip(&b.values) {
        let scale = ya.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (k, (va, vb)) in ya.iter().zip(yb).enumerate() {
            assert!((va - vb).abs() <= 1e-12 * scale, "{output:?} {k}");
        }
    }
}

#[test]
fn step_characteristics_of_the_body() {
    let study = Study::THESIS_RIG;
    let l = loop_of(&study, Controller::Passive);
    let r = time_response(
        &l,
        &RoadInput::Step { amplitude_m: 0.01 },
        1e-4,
        10.0,
        None,
        &[Output::BodyDisplacement, Output::SuspensionTravel],
    )
    .unwrap();
    let m = step_metrics(&r, 0.01);
    let body = &m[0];
    assert_eq!(body.final_value, 0.01);
    // The samples themselves: the peak is the largest sample, overshoot follows from it.
    let peak = r.values[0].iter().cloned().fold(f64::MIN, f64::max);
    assert_eq!(body.peak_value, peak);
    assert!((body.overshoot_percent.unwrap() - 100.0 * (peak / 0.01 - 1.0)).abs() < 1e-9);
    let rise = body.rise_time_s.unwrap();
    assert!(rise > 0.0 && rise < body.peak_time_s);
    let settle = body.settling_time_s.unwrap();
    // After the settling time every sample is within 2 % of the final value.
    let k = (settle / 1e-4).round() as usize;
    assert!(r.values[0][k..]
        .iter()
        .all(|v| (v - 0.01).abs() <= 0.02 * 0.01));
    assert!((r.values[0][k - 1] - 0.01).abs() > 0.02 * 0.01);
    // The travel settles to zero; it has no rise time or overshoot.
    assert_eq!(m[1].final_value, 0.0);
    assert!(m[1].rise_time_s.is_none() && m[1].overshoot_percent.is_none());
}

#[test]
fn bad_time_inputs_are_errors() {
    let study = Study::THESIS_RIG;
    let l = loop_of(&study, Controller::Optimal);
    let o = [Output::BodyDisplacement];
    let step = RoadInput::Step { amplitude_m: 0.01 };
    assert!(time_response(&l, &step, 0.0, 1.0, None, &o).is_err());
    assert!(time_response(&l, &step, 1e-3, -1.0, None, &o).is_err());
    assert!(time_response(&l, &step, 1e-3, f64::NAN, None, &o).is_err());
    assert!(time_response(&l, &step, 1e-9, 1e9, None, &o).is_err());
    assert!(time_response(&l, &step, 1e-3, 1.0, Some(&[0.0; 3]), &o).is_err());
    assert!(time_response(
        &l,
        &RoadInput::Step {
            amplitude_m: f64::INFINITY
        },
        1e-3,
        1.0,
        None,
        &o
    )
    .is_err());
    let bad = [0.0, f64::NAN];
    assert!(time_response(
        &l,
        &RoadInput::Sampled {
            displacement_m: &bad,
            interpolation: Interpolation::Linear
        },
        1e-3,
        0.0,
        None,
        &o
    )
    .is_err());
}

#[test]
fn step_final_values_are_the_static_equilibrium_of_every_law() {
    // step_metrics takes the final value from the output kind; for every linear law that
    // is the steady state of the loop, d·H with d the road feed-through of the output map.
    let study = Study::THESIS_RIG;
    for c in Controller::ALL.iter().filter(|c| !c.is_nonlinear()) {
        let l = loop_of(&study, *c);
        for o in Output::ALL {
            let (_, d) = l.output_map(o);
            assert_eq!(d == 1.0, o.is_absolute_displacement(), "{c} {o:?}");
        }
        let r = time_response(
            &l,
            &RoadInput::Step { amplitude_m: 0.01 },
            1e-3,
            30.0,
            None,
            &Output::ALL,
        )
        .unwrap();
        for m in step_metrics(&r, 0.01) {
            let last = *r.of(m.output).unwrap().last().unwrap();
            assert!(
                (last - m.final_value).abs() < 1e-6 * m.peak_value.abs().max(1e-12),
                "{c} {:?}: {last} vs {}",
                m.output,
                m.final_value
            );
        }
    }
}
