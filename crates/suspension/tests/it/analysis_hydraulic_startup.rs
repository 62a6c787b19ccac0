//! The frequency-shaped law's start-up problem through the hydraulic actuator (thesis
//! section 5.2) and its two remedies: the integral's soft start and back-calculation
//! anti-windup; and the integrator's input offset.

use suspension::analysis::actuator::desired_force;
use suspension::analysis::hydraulic_runs::{
    simulate_hydraulic, HydraulicSeries, IntegratorRequest, RunInput, RunSettings,
};
use suspension::analysis::{AnalysisError, Controller};
use suspension::hydraulic::{DesiredForce, HydraulicError, HydraulicModel, RoadInput};
use suspension::lqr::design;
use suspension::ode::OdeSystem;
use suspension::params::Study;

fn frequency_shaped(study: &Study) -> DesiredForce {
    desired_force(Controller::FrequencyShaped, study, &design(study).unwrap()).unwrap()
}

/// The rig preset with the integrator options set.
fn study(soft_start_s: f64, anti_windup_s: f64, offset_m: f64) -> Study {
    let mut s = Study::THESIS_RIG;
    s.hydraulic_options.integrator_soft_start_s = soft_start_s;
    s.hydraulic_options.integrator_anti_windup_s = anti_windup_s;
    s.hydraulic_options.integrator_offset_m = offset_m;
    s
}

/// A start-up run with the integrator at `volts` when the valve is connected. RK4 at
/// 0.1 ms, well inside the rig's 2.9 ms stability limit, so the figures below are not
/// integrator error (the automatic choice differs between the saturated and unsaturated
/// starts).
fn startup(study: &Study, volts: f64, duration_s: f64) -> HydraulicSeries {
    let settings = RunSettings {
        integrator: IntegratorRequest::Rk4 { step_s: Some(1e-4) },
        ..RunSettings::DEFAULT
    };
    simulate_hydraulic(
        study,
        frequency_shaped(study),
        &RunInput::StartUp {
            integrator_output_v: volts,
        },
        duration_s,
        1e-3,
        &settings,
    )
    .unwrap()
}

/// The rig's full spool travel is reached at Xmax/Kf = 1 mm / 1e−4 m/V = 10 V of drive;
/// the thesis says the drifted integrator was "well in excess" of it. 30 V: a 2.4 mm
/// zero error of the relative-displacement transducer integrated for 10 s with the valve
/// disconnected (0.01 V/N · 126 491 N/(m·s) · 2.37e−3 m · 10 s).
const DRIFTED_V: f64 = 30.0;

#[test]
fn the_drifted_integrator_drives_the_valve_past_its_limit_at_connection() {
    let s = study(0.0, 0.0, 0.0);
    let run = startup(&s, DRIFTED_V, 5.0);
    let limit = s.actuator.spool_limit;
    // At t = 0 the rig is at rest, so the whole command is the integrator's:
    // Xcmd = Kf·V exactly (3 mm, three times the spool's travel).
    let command = run.column("spool_command_m").unwrap();
    let expected = s.actuator.spool_gain * DRIFTED_V;
    assert!(
        (command[0] - expected).abs() <= 1e-12 * expected,
        "{} vs {expected}",
        command[0]
    );
    assert!(run.summary.peak_spool_command_m > 2.5 * limit);
    assert_eq!(run.summary.peak_spool_m, limit);
    // The valve stays on its stop for about 0.1 s while the actuator throws the body
    // (observed 0.105 s and 58 mm); the bounds leave a factor two of margin.
    assert!(
        run.summary.time_at_spool_limit_s > 0.05,
        "{}",
        run.summary.time_at_spool_limit_s
    );
    assert!(
        run.summary.peak_body_m > 0.04,
        "{}",
        run.summary.peak_body_m
    );
}

#[test]
fn a_soft_start_keeps_the_drive_inside_the_limit_and_discharges_the_integrator() {
    let bare = startup(&study(0.0, 0.0, 0.0), DRIFTED_V, 10.0);
    let s = study(2.0, 0.0, 0.0);
    let run = startup(&s, DRIFTED_V, 10.0);
    let limit = s.actuator.spool_limit;
    let command = run.column("spool_command_m").unwrap();
    // r(0) = 0 exactly: the valve is connected with no drive at all.
    assert_eq!(command[0], 0.0);
    // Observed peak command 0.18 mm, 18 % of the travel: the loop unwinds the integrator
    // while its gain rises.
    assert!(
        run.summary.peak_spool_command_m < 0.5 * limit,
        "{}",
        run.summary.peak_spool_command_m
    );
    assert_eq!(run.summary.time_at_spool_limit_s, 0.0);
    assert!(run.summary.peak_body_m < 0.5 * bare.summary.peak_body_m);
    // The integrator must be discharged by ∫(x2 − x1) dt = −I(0), so the body has to
    // move; by 10 s it is back within 2 % of its peak of rest.
    let body = run.column("body_m").unwrap();
    let last = *body.last().unwrap();
    assert!(
        last.abs() < 0.02 * run.summary.peak_body_m,
        "{last} m at 10 s"
    );
}

#[test]
fn the_soft_start_leaves_the_law_unchanged_after_its_ramp() {
    // For t ≥ T_soft the factor is exactly 1: the derivative equals the plain model's.
    let base = Study::THESIS_RIG;
    let law = frequency_shaped(&base);
    let road = RoadInput::sine(0.0041, 3.0).unwrap();
    let soft = study(0.5, 0.0, 0.0);
    let mut plain = HydraulicModel::from_study(&base, law, road.clone()).unwrap();
    let mut ramped = HydraulicModel::from_study(&soft, law, road).unwrap();
    let mut x = plain.initial_state_startup(5.0).unwrap();
    x[3] = 2e-3;
    x[5] = 0.05;
    let n = x.len();
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    for t in [0.5, 0.7, 3.0] {
        plain.derivative(t, &x, &mut a);
        ramped.derivative(t, &x, &mut b);
        assert_eq!(a, b, "t = {t}");
    }
    // Half way up the ramp r = 1/2: the integral's share of the force is halved.
    let fd = |m: &HydraulicModel, t: f64| m.outputs(t, &x).unwrap().desired_force_n;
    let mut x_no_integral = x.clone();
    x_no_integral[plain.state_layout().integral.unwrap()] = 0.0;
    let rest = plain.outputs(0.25, &x_no_integral).unwrap().desired_force_n;
    let full = fd(&plain, 0.25) - rest;
    let half = fd(&ramped, 0.25) - rest;
    assert!(
        (half - 0.5 * full).abs() <= 1e-12 * full.abs(),
        "{half} vs {full}/2"
    );
}

#[test]
fn anti_windup_shortens_the_time_on_the_spool_stop() {
    let bare = startup(&study(0.0, 0.0, 0.0), DRIFTED_V, 5.0);
    let guarded = startup(&study(0.0, 0.005, 0.0), DRIFTED_V, 5.0);
    // Back-calculation cannot remove the drifted charge at t = 0 (the command starts at
    // 3 mm either way), but bleeds it while the spool is on its stop: observed 8 ms
    // against 105 ms, and a body excursion of 39 mm against 58 mm.
    assert_eq!(
        guarded.column("spool_command_m").unwrap()[0],
        bare.column("spool_command_m").unwrap()[0]
    );
    assert!(
        guarded.summary.time_at_spool_limit_s < 0.2 * bare.summary.time_at_spool_limit_s,
        "{} vs {}",
        guarded.summary.time_at_spool_limit_s,
        bare.summary.time_at_spool_limit_s
    );
    assert!(guarded.summary.peak_body_m < 0.8 * bare.summary.peak_body_m);
}

#[test]
fn anti_windup_does_nothing_inside_the_limit() {
    // A start inside the clamp (5 V: 0.5 mm) with a soft start never saturates, so the
    // back-calculation term is identically zero and the runs agree exactly.
    let a = startup(&study(1.0, 0.0, 0.0), 5.0, 2.0);
    let b = startup(&study(1.0, 0.005, 0.0), 5.0, 2.0);
    assert_eq!(a.summary.time_at_spool_limit_s, 0.0);
    assert_eq!(a.column("body_m").unwrap(), b.column("body_m").unwrap());
}

#[test]
fn an_integrator_offset_settles_the_travel_at_delta() {
    // In closed loop the integral drives x2 − x1 + δ to 0: the travel x1 − x2 settles at δ
    // (here from rest with an uncharged integrator: startup at 0 V).
    let delta = 1e-3;
    let s = study(0.0, 0.0, delta);
    let run = startup(&s, 0.0, 20.0);
    let travel = *run.column("travel_m").unwrap().last().unwrap();
    assert!(
        (travel - delta).abs() < 1e-3 * delta,
        "travel {travel} m, expected {delta} m"
    );
}

#[test]
fn a_start_up_run_needs_an_integral_state() {
    let s = Study::THESIS_RIG;
    let law = desired_force(Controller::SubOptimal, &s, &design(&s).unwrap()).unwrap();
    let e = simulate_hydraulic(
        &s,
        law,
        &RunInput::StartUp {
            integrator_output_v: 10.0,
        },
        1.0,
        1e-3,
        &RunSettings::DEFAULT,
    )
    .unwrap_err();
    assert!(
        matches!(e, AnalysisError::Hydraulic(HydraulicError::NoIntegralState)),
        "{e:?}"
    );
}

#[test]
fn negative_or_non_finite_integrator_options_are_refused() {
    for (soft, windup, offset, key) in [
        (-1.0, 0.0, 0.0, "hydraulic.integrator_soft_start"),
        (0.0, f64::NAN, 0.0, "hydraulic.integrator_anti_windup"),
        (0.0, 0.0, f64::INFINITY, "hydraulic.integrator_offset"),
    ] {
        let s = study(soft, windup, offset);
        let e = s.hydraulic_options.validate("hydraulic").unwrap_err();
        assert_eq!(e.key, key);
    }
}
