//! The hydraulic actuator in closed loop: the thesis's behaviours (docs/model.md section 2.5),
//! integrator agreement and order, the small-signal limit, and the step-size guard.

use suspension::analysis::actuator::desired_force;
use suspension::analysis::frequency::transfer_at;
use suspension::analysis::hydraulic_runs::{
    hydraulic_frequency_response, plan_integrator, simulate_hydraulic, IntegratorKind,
    IntegratorRequest, RunInput, RunSettings,
};
use suspension::analysis::periodic::PeriodicOptions;
use suspension::analysis::{linear_closed_loop, AnalysisError, Controller, Output};
use suspension::hydraulic::{HydraulicModel, RoadInput};
use suspension::lqr::design;
use suspension::params::Study;

fn sub_optimal(study: &Study) -> suspension::hydraulic::DesiredForce {
    desired_force(Controller::SubOptimal, study, &design(study).unwrap()).unwrap()
}

#[test]
fn the_preset_locks_up_near_3_4_hz() {
    // docs/model.md section 2.5: with Csp·Kf = 3e−9 a sharp single resonance near 3.3–3.4 Hz,
    // body and axle moving almost together. Grid 2.5–4.5 Hz at 0.1 Hz: the peak of the
    // body response lies in 3.2–3.5 Hz, well above the ideal law's level there, and the
    // body and axle responses are within 3 dB of each other at the peak.
    let study = Study::THESIS_RIG;
    let law = sub_optimal(&study);
    let grid: Vec<f64> = (25..=45).map(|k| k as f64 / 10.0).collect();
    let r = hydraulic_frequency_response(
        &study,
        law,
        &grid,
        &RunSettings::DEFAULT,
        &PeriodicOptions::DEFAULT,
        2,
        |_, _| {},
    )
    .unwrap();
    let peak = r
        .iter()
        .max_by(|a, b| a.body_db.total_cmp(&b.body_db))
        .unwrap();
    assert!(
        (3.2..=3.5).contains(&peak.frequency_hz),
        "peak at {} Hz",
        peak.frequency_hz
    );
    assert!(
        (peak.body_db - peak.axle_db).abs() < 3.0,
        "{} vs {} dB",
        peak.body_db,
        peak.axle_db
    );
    let ideal =
        linear_closed_loop(Controller::SubOptimal, &study, &design(&study).unwrap()).unwrap();
    let ideal_db = 20.0
        * transfer_at(&ideal, peak.frequency_hz, Output::BodyDisplacement)
            .unwrap()
            .norm()
            .log10();
    assert!(
        peak.body_db > ideal_db + 10.0,
        "lock-up {} dB against ideal {ideal_db} dB",
        peak.body_db
    );
    // The literal constants do not reach the 1 mm spool limit (docs/model.md section 2.5: peak ≈ 0.47 mm).
    assert!(r.iter().all(|p| p.spool_saturated_fraction == 0.0));
    assert!(r.iter().map(|p| p.peak_spool_m).fold(0.0, f64::max) < 1e-3);
}

#[test]
fn a_stiff_force_loop_tracks_the_ideal_law_within_0_75_db() {
    // docs/model.md section 2.5 and the issue: with Csp·Kf = 150e−9 the responses are within
    // about 0.75 dB of the ideal linear sub-optimal loop from 1 to 15 Hz.
    let mut study = Study::THESIS_RIG;
    study.actuator.flow_coefficient = 1.5e-3;
    let report = design(&study).unwrap();
    let law = desired_force(Controller::SubOptimal, &study, &report).unwrap();
    let ideal = linear_closed_loop(Controller::SubOptimal, &study, &report).unwrap();
    let grid: Vec<f64> = (1..=15).map(f64::from).collect();
    let r = hydraulic_frequency_response(
        &study,
        law,
        &grid,
        &RunSettings::DEFAULT,
        &PeriodicOptions::DEFAULT,
        2,
        |_, _| {},
    )
    .unwrap();
    for p in &r {
        assert_eq!(
            p.plan_kind,
            IntegratorKind::Stiff,
            "auto picks the stiff integrator"
        );
        for (o, db) in [
            (Output::BodyDisplacement, p.body_db),
            (Output::AxleDisplacement, p.axle_db),
        ] {
            let e = 20.0
                * transfer_at(&ideal, p.frequency_hz, o)
                    .unwrap()
                    .norm()
                    .log10();
            assert!(
                (db - e).abs() < 0.75,
                "{} Hz {o:?}: {db} vs ideal {e} dB",
                p.frequency_hz
            );
        }
    }
}

#[test]
fn integrators_agree_on_the_thesis_step_test() {
    // The step test (axle 10.6 mm up, released) over 0.5 s: RK4 at a quarter of the
    // stability limit, Dormand–Prince and RODAS4 at rtol 1e−9 against RK4 at h/8
    // (error ~ 8⁴ times smaller). Agreement to 1e−6 of the peak displacement.
    let study = Study::THESIS_RIG;
    let law = sub_optimal(&study);
    let input = RunInput::ThesisStep {
        axle_offset_m: 0.0106,
        balanced: false,
    };
    let run = |integrator, rtol| {
        let s = RunSettings {
            integrator,
            relative_tolerance: rtol,
            allow_unstable_step: false,
            max_steps_per_run: None,
        };
        simulate_hydraulic(&study, law, &input, 0.5, 1e-3, &s).unwrap()
    };
    let reference = run(
        IntegratorRequest::Rk4 {
            step_s: Some(1.25e-5),
        },
        1e-9,
    );
    let scale = reference.summary.peak_axle_m;
    for (name, r) in [
        (
            "rk4",
            run(IntegratorRequest::Rk4 { step_s: Some(1e-4) }, 1e-9),
        ),
        ("adaptive", run(IntegratorRequest::Adaptive, 1e-9)),
        ("stiff", run(IntegratorRequest::Stiff, 1e-9)),
    ] {
        for c in ["axle_m", "body_m"] {
            let a = r.column(c).unwrap();
            let b = reference.column(c).unwrap();
            let err = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-6 * scale, "{name} {c}: {err:e} m");
        }
    }
}

#[test]
fn rk4_converges_with_order_four() {
    // Errors at h, h/2 against h/16 on the step test; observed order log2(e1/e2) ≈ 4.
    let study = Study::THESIS_RIG;
    let law = sub_optimal(&study);
    let input = RunInput::ThesisStep {
        axle_offset_m: 0.0106,
        balanced: false,
    };
    let run = |h: f64| {
        let s = RunSettings {
            integrator: IntegratorRequest::Rk4 { step_s: Some(h) },
            ..RunSettings::DEFAULT
        };
        simulate_hydraulic(&study, law, &input, 0.2, 2e-3, &s).unwrap()
    };
    let h = 4e-4;
    let fine = run(h / 16.0);
    let err = |r: &suspension::analysis::hydraulic_runs::HydraulicSeries| {
        r.column("body_m")
            .unwrap()
            .iter()
            .zip(fine.column("body_m").unwrap())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(&run(h)), err(&run(h / 2.0)));
    let order = (e1 / e2).log2();
    assert!(
        (3.6..=4.4).contains(&order),
        "observed order {order} ({e1:e}, {e2:e})"
    );
}

#[test]
fn small_signals_follow_the_linearisation() {
    // With a 1 µm road the model stays within its linear range: the sine steady state
    // equals the linearisation's transfer function |C (jωI − A)⁻¹ b| to ~1e−3 dB
    // (the nonlinearity enters at second order in the amplitude).
    let mut study = Study::THESIS_RIG;
    study.road.amplitude = 1e-6;
    let law = sub_optimal(&study);
    let grid = [2.0, 3.4, 8.0];
    let r = hydraulic_frequency_response(
        &study,
        law,
        &grid,
        &RunSettings::DEFAULT,
        &PeriodicOptions::DEFAULT,
        1,
        |_, _| {},
    )
    .unwrap();
    // Independent route: linearise at rest with the pressures centred, b by differencing.
    use suspension::ode::OdeSystem;
    let model = HydraulicModel::from_study(&study, law, RoadInput::flat()).unwrap();
    let mut rest = model.initial_state_sine();
    let mean = 0.5 * (study.actuator.supply_pressure + study.actuator.return_pressure);
    rest[0] = mean;
    rest[1] = mean;
    let lin = model.linearise(0.0, &rest).unwrap();
    let n = rest.len();
    let mut lifted = model.clone();
    lifted.set_road(RoadInput::step(1e-6, 0.0).unwrap());
    let (mut f0, mut f1) = (vec![0.0; n], vec![0.0; n]);
    let mut flat = model.clone();
    flat.derivative(0.0, &rest, &mut f0);
    lifted.derivative(0.0, &rest, &mut f1);
    use suspension::{Complex, DMatrix, DVector};
    for p in &r {
        let w = 2.0 * std::f64::consts::PI * p.frequency_hz;
        let m = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(0.0, if i == j { w } else { 0.0 })
                - Complex::new(lin.state_matrix[(i, j)], 0.0)
        });
        let b =
            DVector::from_iterator(n, (0..n).map(|i| Complex::new((f1[i] - f0[i]) / 1e-6, 0.0)));
        let z = m.lu().solve(&b).unwrap();
        let body = 20.0 * z[3].norm().log10();
        let axle = 20.0 * z[2].norm().log10();
        assert!(
            (p.body_db - body).abs() < 1e-3,
            "{} Hz body {} vs {body}",
            p.frequency_hz,
            p.body_db
        );
        assert!(
            (p.axle_db - axle).abs() < 1e-3,
            "{} Hz axle {} vs {axle}",
            p.frequency_hz,
            p.axle_db
        );
    }
}

#[test]
fn an_rk4_step_beyond_the_stability_limit_is_refused_unless_allowed() {
    // docs/model.md section 2.6: at Csp·Kf = 150e−9 RK4 needs h < 28 µs.
    let mut study = Study::THESIS_RIG;
    study.actuator.flow_coefficient = 1.5e-3;
    let law = sub_optimal(&study);
    let model = HydraulicModel::from_study(&study, law, RoadInput::flat()).unwrap();
    let x0 = model.initial_state_sine();
    let ask = |allow| RunSettings {
        integrator: IntegratorRequest::Rk4 { step_s: Some(1e-4) },
        allow_unstable_step: allow,
        max_steps_per_run: None,
        ..RunSettings::DEFAULT
    };
    match plan_integrator(&model, &x0, &ask(false)) {
        Err(AnalysisError::UnstableStep { limit_s, .. }) => {
            assert!((limit_s - 2.8e-5).abs() < 0.2e-5, "{limit_s}")
        }
        other => panic!("{other:?}"),
    }
    let plan = plan_integrator(&model, &x0, &ask(true)).unwrap();
    assert!(plan.warning.is_some());
    let auto = plan_integrator(&model, &x0, &RunSettings::DEFAULT).unwrap();
    assert_eq!(auto.kind, IntegratorKind::Stiff);
    let rig = HydraulicModel::from_study(
        &Study::THESIS_RIG,
        sub_optimal(&Study::THESIS_RIG),
        RoadInput::flat(),
    )
    .unwrap();
    let plan = plan_integrator(&rig, &rig.initial_state_sine(), &RunSettings::DEFAULT).unwrap();
    assert_eq!(plan.kind, IntegratorKind::Rk4);
    assert!(plan.rk4_stability_limit_s.unwrap() > 1.4e-3);
}

#[test]
fn the_other_reading_of_the_valve_saturates_between_2_5_and_4_hz() {
    // docs/model.md section 2.5, the unresolved tension: the same product Csp·Kf = 3e−9 split
    // as Kf = 3e−4 m/V, Csp = 1e−5 drives the spool into its 1 mm limit around the
    // lock-up frequency (the thesis's "limiting over about 2.5–4.0 Hz"), while the literal
    // split (Kf = 1e−4, Csp = 3e−5) never reaches it (tested above).
    let mut study = Study::THESIS_RIG;
    study.actuator.spool_gain = 3e-4;
    study.actuator.flow_coefficient = 1e-5;
    let law = sub_optimal(&study);
    let grid = [1.5, 3.0, 3.4, 6.0];
    let r = hydraulic_frequency_response(
        &study,
        law,
        &grid,
        &RunSettings::DEFAULT,
        &PeriodicOptions::DEFAULT,
        2,
        |_, _| {},
    )
    .unwrap();
    let fraction = |f: f64| {
        r.iter()
            .find(|p| p.frequency_hz == f)
            .unwrap()
            .spool_saturated_fraction
    };
    assert!(fraction(3.0) > 0.0 && fraction(3.4) > 0.0, "{r:?}");
    assert_eq!(fraction(1.5), 0.0);
    assert_eq!(fraction(6.0), 0.0);
}

#[test]
fn mass_conserving_leakage_relieves_lock_up_and_the_thesis_form_creates_fluid() {
    // docs/model.md section 2.5: with the mass-conserving form a leak of Cp = 1e−10 m³/s/Pa
    // bypasses the piston and removes the lock-up peak, changing the response by several
    // dB at 3.3 Hz. The thesis's Figure 5.11 form adds the leak to both chambers' net
    // flow with the same sign, which does not conserve fluid: the mean chamber pressure
    // drifts until a chamber falls below 0 Pa absolute (within 10 s here), and the model
    // reports it instead of returning a periodic answer.
    use suspension::hydraulic::LeakageForm;
    let grid = [3.3];
    let run = |form: LeakageForm, cp: f64, periods: usize| {
        let mut study = Study::THESIS_RIG;
        study.actuator.leakage_coefficient = cp;
        study.hydraulic_options.leakage_form = form;
        let law = sub_optimal(&study);
        let options = PeriodicOptions {
            max_periods: periods,
            ..PeriodicOptions::DEFAULT
        };
        hydraulic_frequency_response(
            &study,
            law,
            &grid,
            &RunSettings::DEFAULT,
            &options,
            1,
            |_, _| {},
        )
    };
    let none = run(LeakageForm::MassConserving, 0.0, 5000).unwrap()[0].body_db;
    let conserving = run(LeakageForm::MassConserving, 1e-10, 5000).unwrap()[0].body_db;
    assert!(
        none - conserving > 5.0,
        "mass-conserving: {conserving} vs {none} dB"
    );
    let thesis = run(LeakageForm::ThesisFigure511, 1e-10, 200);
    assert!(
        matches!(
            thesis,
            Err(AnalysisError::Hydraulic(
                suspension::hydraulic::HydraulicError::NegativePressure { .. }
            ))
        ),
        "{thesis:?}"
    );
}

#[test]
fn a_run_stops_with_an_error_past_its_step_budget() {
    // The thesis step over 1 s takes about 500 RK4 steps at the automatic step; a budget
    // of 100 must stop it with RunStepBudgetExceeded before its end (never a silent
    // truncation), and a budget
    // of 10 000 must not change the answer.
    let study = Study::THESIS_RIG;
    let law = sub_optimal(&study);
    let input = RunInput::ThesisStep {
        axle_offset_m: 0.0106,
        balanced: false,
    };
    let with = |budget| {
        let s = RunSettings {
            max_steps_per_run: budget,
            ..RunSettings::DEFAULT
        };
        simulate_hydraulic(&study, law, &input, 1.0, 1e-3, &s)
    };
    match with(Some(100)) {
        Err(AnalysisError::Integration(suspension::ode::OdeError::RunStepBudgetExceeded {
            time_s,
            limit,
        })) => {
            assert_eq!(limit, 100);
            assert!(time_s > 0.0 && time_s < 1.0, "stopped at {time_s} s");
        }
        other => panic!("{other:?}"),
    }
    let free = with(None).unwrap();
    let bounded = with(Some(10_000)).unwrap();
    assert_eq!(free.column("body_m"), bounded.column("body_m"));
}

#[test]
fn shooting_finds_the_orbit_that_integration_until_periodic_settles_on() {
    // The sweep's default (Newton shooting on the period map, RK4 plans) against
    // integration until periodic at 1e−8 dB (PeriodicOptions::shooting = false): both run
    // the same RK4 map at the same sample times, so their orbits agree to the closure
    // (1e−8 relative, ~1e−7 dB) plus the settling tolerance; 1e−5 dB allows ten times
    // that and is ten times inside the sweep's 1e−4 dB. Three rigs: the preset, the
    // thesis's doubled servo gain (Figure 5.9's lock-up), and a spool limit low enough
    // that the command clamps (the map only piecewise smooth: shooting must still agree,
    // or fall back). Each orbit found by shooting attracts (|μ| < 1) in a few periods.
    let mut doubled = Study::THESIS_RIG;
    doubled.actuator.spool_gain *= 2.0;
    let mut clamped = Study::THESIS_RIG;
    clamped.actuator.spool_limit *= 0.05;
    let grid = [1.0, 3.3, 6.0, 11.0, 15.0];
    let mut saturated_points = 0;
    for (label, study) in [
        ("preset", Study::THESIS_RIG),
        ("doubled servo gain", doubled),
        ("spool clamped", clamped),
    ] {
        let law = sub_optimal(&study);
        let sweep = |options: &PeriodicOptions| {
            hydraulic_frequency_response(
                &study,
                law,
                &grid,
                &RunSettings::DEFAULT,
                options,
                2,
                |_, _| {},
            )
            .unwrap()
        };
        let shot = sweep(&PeriodicOptions::DEFAULT);
        let settled = sweep(&PeriodicOptions {
            tolerance_db: 1e-8,
            shooting: false,
            ..PeriodicOptions::DEFAULT
        });
        for (a, b) in shot.iter().zip(&settled) {
            assert!(b.shooting.is_none());
            for (x, y, what) in [
                (a.body_db, b.body_db, "body"),
                (a.axle_db, b.axle_db, "axle"),
            ] {
                assert!(
                    (x - y).abs() < 1e-5,
                    "{label}, {} Hz {what}: {x} dB shooting vs {y} dB settled",
                    a.frequency_hz
                );
            }
            assert!(
                (a.peak_spool_m - b.peak_spool_m).abs() <= 1e-5 * b.peak_spool_m,
                "{label}, {} Hz",
                a.frequency_hz
            );
            if a.spool_saturated_fraction > 0.0 {
                saturated_points += 1;
            }
            if let Some(s) = &a.shooting {
                assert!(s.largest_floquet_modulus < 1.0 && s.closure <= 1e-8);
                // Smooth maps converge in a few periods; with the clamp active Newton
                // converges only linearly (measured: up to 11 periods), still fewer than
                // integrating until periodic.
                if label != "spool clamped" {
                    assert!(
                        a.periods <= 6,
                        "{label}, {} Hz: {} periods",
                        a.frequency_hz,
                        a.periods
                    );
                }
                assert!(
                    a.periods < b.periods,
                    "{label}, {} Hz: {} periods shooting, {} settling",
                    a.frequency_hz,
                    a.periods,
                    b.periods
                );
            }
        }
        assert!(
            shot.iter().filter(|p| p.shooting.is_some()).count() >= 3,
            "{label}: shooting found too few orbits"
        );
    }
    assert!(saturated_points > 0, "no point clamped the spool command");
}

#[test]
fn stiff_shooting_agrees_with_rk4_shooting_and_with_settling() {
    // Csp·Kf = 150e−9 (Figures 5.3/5.4): the automatic plan is RODAS4, and the sweep
    // shoots with RODAS4's own sensitivities. Against two independent routes:
    // - RK4 at half its stability limit, shooting on its own map (another integrator):
    //   RODAS4 at rtol 1e−6 leaves the amplitudes within ~1e−6 relative (RunSettings),
    //   i.e. ~1e−5 dB, and both close their orbits to 1e−8, so 1e−4 dB (the sweep's
    //   tolerance) holds with a margin of ten; the Floquet moduli agree to the O(h) of the
    //   frozen Jacobians (measured 1e−10; allowed 1e−6);
    // - RODAS4 integrated until periodic at 1e−8 dB (no shooting): the same method at
    //   other step sequences, so again ~1e−5 dB.
    // Shooting needs at most 4 periods where the settling runs need at least 5.
    let mut study = Study::THESIS_RIG;
    study.actuator.flow_coefficient = 150e-9 / study.actuator.spool_gain;
    let law = sub_optimal(&study);
    let grid = [1.0, 3.3, 8.0, 15.0];
    let sweep = |settings: &RunSettings, options: &PeriodicOptions| {
        hydraulic_frequency_response(&study, law, &grid, settings, options, 2, |_, _| {}).unwrap()
    };
    let stiff = sweep(&RunSettings::DEFAULT, &PeriodicOptions::DEFAULT);
    let rk4 = sweep(
        &RunSettings {
            integrator: IntegratorRequest::Rk4 { step_s: None },
            ..RunSettings::DEFAULT
        },
        &PeriodicOptions::DEFAULT,
    );
    let settled = sweep(
        &RunSettings::DEFAULT,
        &PeriodicOptions {
            tolerance_db: 1e-8,
            shooting: false,
            ..PeriodicOptions::DEFAULT
        },
    );
    for ((a, b), c) in stiff.iter().zip(&rk4).zip(&settled) {
        let f = a.frequency_hz;
        assert_eq!(a.plan_kind, IntegratorKind::Stiff, "{f} Hz");
        assert_eq!(b.plan_kind, IntegratorKind::Rk4, "{f} Hz");
        let (sa, sb) = (a.shooting.as_ref(), b.shooting.as_ref());
        let (Some(sa), Some(sb)) = (sa, sb) else {
            panic!("{f} Hz: shooting gave up: {a:?} / {b:?}");
        };
        assert!(
            a.periods <= 4 && c.periods >= 5,
            "{f} Hz: {} vs {}",
            a.periods,
            c.periods
        );
        assert!(
            (sa.largest_floquet_modulus - sb.largest_floquet_modulus).abs() < 1e-6,
            "{f} Hz: |μ| {} (RODAS4) vs {} (RK4)",
            sa.largest_floquet_modulus,
            sb.largest_floquet_modulus
        );
        for other in [b, c] {
            for (x, y, what) in [
                (a.body_db, other.body_db, "body"),
                (a.axle_db, other.axle_db, "axle"),
            ] {
                assert!(
                    (x - y).abs() < 1e-4,
                    "{f} Hz {what}: {x} dB (RODAS4 shooting) vs {y} dB"
                );
            }
        }
    }
}

#[test]
fn shooting_converges_at_the_lock_up_with_the_spool_clamped() {
    // The second reading of the rig's valve (Kf × 3, Csp / 3: the report's Figure 5.8
    // "same Csp·Kf" curve) clamps the spool command over part of each cycle near the
    // lock-up peak; there the Broyden updates stalled and the runs fell back on 64–165
    // settling periods. Newton with the sensitivities of every iterate after the first
    // failed step converges (measured 9–12 periods), to the orbit that integration until
    // periodic at 1e−8 dB settles on (the same RK4 map: within 1e−5 dB, as in
    // `shooting_finds_the_orbit_that_integration_until_periodic_settles_on`).
    let mut study = Study::THESIS_RIG;
    study.actuator.spool_gain *= 3.0;
    study.actuator.flow_coefficient /= 3.0;
    let law = sub_optimal(&study);
    let grid = [3.2, 3.25];
    let sweep = |options: &PeriodicOptions| {
        hydraulic_frequency_response(
            &study,
            law,
            &grid,
            &RunSettings::DEFAULT,
            options,
            2,
            |_, _| {},
        )
        .unwrap()
    };
    let shot = sweep(&PeriodicOptions::DEFAULT);
    let settled = sweep(&PeriodicOptions {
        tolerance_db: 1e-8,
        shooting: false,
        ..PeriodicOptions::DEFAULT
    });
    for (a, b) in shot.iter().zip(&settled) {
        let f = a.frequency_hz;
        assert!(
            a.spool_saturated_fraction > 0.0,
            "{f} Hz: the spool never clamps"
        );
        let s = a
            .shooting
            .as_ref()
            .unwrap_or_else(|| panic!("{f} Hz: {a:?}"));
        assert!(
            s.largest_floquet_modulus < 1.0 && a.periods <= 12,
            "{f} Hz: {s:?}"
        );
        assert!(
            a.periods < b.periods,
            "{f} Hz: {} vs {}",
            a.periods,
            b.periods
        );
        for (x, y) in [(a.body_db, b.body_db), (a.axle_db, b.axle_db)] {
            assert!(
                (x - y).abs() < 1e-5,
                "{f} Hz: {x} dB shooting vs {y} dB settled"
            );
        }
    }
}
