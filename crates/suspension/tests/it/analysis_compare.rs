//! The comparison table, and the agreement of simulated road metrics with the exact ones
//! within their statistical error.

use suspension::analysis::compare::{
    compare, linear_signals, semi_active_law, semi_active_signals, ComparisonSettings,
    MetricsSource, SimulationSettings, SEMI_ACTIVE_INTEGRATOR,
};
use suspension::analysis::stochastic::{metrics_from_signals, stochastic_metrics};
use suspension::analysis::{linear_closed_loop, Controller};
use suspension::comfort::{weight_series, Weighting};
use suspension::lqr::design;
use suspension::params::Study;
use suspension::road::{white_velocity_road, IsoRoad, RoadClass, SynthesisSettings};

/// Mean of x² over the record and the standard error of that mean by batch means
/// (20 batches, each much longer than the ≈ 1 s correlation time of the responses).
fn mean_square_with_error(x: &[f64]) -> (f64, f64) {
    let batches = 20;
    let len = x.len() / batches;
    let means: Vec<f64> = (0..batches)
        .map(|b| x[b * len..(b + 1) * len].iter().map(|v| v * v).sum::<f64>() / len as f64)
        .collect();
    let m = means.iter().sum::<f64>() / batches as f64;
    let var = means.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (batches - 1) as f64;
    (m, (var / batches as f64).sqrt())
}

#[test]
fn simulated_road_metrics_agree_with_the_exact_ones() {
    // A 400 s seeded white-velocity road (ISO class C at 20 m/s); the estimate of each
    // mean square must be within 4 standard errors (batch means) of the exact value, plus
    // 1 % for the sampled road: a velocity held over 1 ms has the spectrum q sinc²(ωh/2),
    // which differs from white by < 1 % below 50 Hz where these outputs have their power.
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let road = IsoRoad::from_class(RoadClass::C);
    let q = road.velocity_intensity(20.0).unwrap();
    let series = white_velocity_road(
        q,
        &SynthesisSettings {
            speed_m_per_s: 20.0,
            duration_s: 405.0,
            time_step_s: 1e-3,
            seed: 7,
        },
    )
    .unwrap();
    let warm_up = 5000;
    for c in [
        Controller::Optimal,
        Controller::FrequencyShaped,
        Controller::Passive,
        Controller::Skyhook,
    ] {
        let l = linear_closed_loop(c, &study, &report).unwrap();
        let exact = stochastic_metrics(&l, q).unwrap();
        let s = linear_signals(&l, &series).unwrap();
        let weighted = weight_series(Weighting::Wk, &s.body_acceleration, 1e-3).unwrap();
        for (name, signal, rms) in [
            (
                "body acceleration",
                &s.body_acceleration,
                exact.body_acceleration_rms,
            ),
            (
                "weighted acceleration",
                &weighted,
                exact.weighted_acceleration_rms,
            ),
            ("travel", &s.suspension_travel, exact.suspension_travel_rms),
            (
                "tyre deflection",
                &s.tyre_deflection,
                exact.tyre_deflection_rms,
            ),
        ] {
            let (ms, se) = mean_square_with_error(&signal[warm_up..]);
            let e = rms * rms;
            assert!(
                (ms - e).abs() <= 4.0 * se + 0.01 * e,
                "{c} {name}: simulated {ms:e} ± {se:e}, exact {e:e}"
            );
        }
        let m = metrics_from_signals(&s.view(), warm_up).unwrap();
        assert!(m.vibration_dose_value.unwrap() > 0.0);
    }
}

#[test]
fn a_semi_active_damper_with_fixed_damping_is_the_passive_car() {
    // With c_min = c_max = cs the semi-active law is the passive damper, so its simulated
    // metrics estimate the passive car's exact ones (same statistical bound as above).
    let mut study = Study::THESIS_RIG;
    study.baselines.semi_active_min_damping = study.baselines.passive_damping;
    study.baselines.semi_active_max_damping = study.baselines.passive_damping;
    let report = design(&study).unwrap();
    let road = IsoRoad::from_class(RoadClass::B);
    let q = road.velocity_intensity(25.0).unwrap();
    let series = white_velocity_road(
        q,
        &SynthesisSettings {
            speed_m_per_s: 25.0,
            duration_s: 405.0,
            time_step_s: 1e-3,
            seed: 11,
        },
    )
    .unwrap();
    let passive = linear_closed_loop(Controller::Passive, &study, &report).unwrap();
    let exact = stochastic_metrics(&passive, q).unwrap();
    let law = semi_active_law(Controller::SemiActiveSkyhook, &study).unwrap();
    let s = semi_active_signals(&study, &law, &series, SEMI_ACTIVE_INTEGRATOR).unwrap();
    for (name, signal, rms) in [
        (
            "body acceleration",
            &s.body_acceleration,
            exact.body_acceleration_rms,
        ),
        ("travel", &s.suspension_travel, exact.suspension_travel_rms),
        (
            "tyre deflection",
            &s.tyre_deflection,
            exact.tyre_deflection_rms,
        ),
    ] {
        let (ms, se) = mean_square_with_error(&signal[5000..]);
        let e = rms * rms;
        assert!(
            (ms - e).abs() <= 4.0 * se + 0.01 * e,
            "{name}: {ms:e} ± {se:e} vs {e:e}"
        );
    }
    // The linear simulation of the passive car on the same road gives the same samples
    // up to the integrator's error (RK4, 2 substeps per ms: ~1e−6 relative).
    let lin = linear_signals(&passive, &series).unwrap();
    let scale = lin
        .suspension_travel
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    for (a, b) in lin.suspension_travel.iter().zip(&s.suspension_travel) {
        assert!((a - b).abs() <= 1e-5 * scale);
    }
}

#[test]
fn compare_gives_one_row_per_controller() {
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let settings = ComparisonSettings {
        road: IsoRoad::from_class(RoadClass::C),
        speed_m_per_s: 20.0,
        simulation: SimulationSettings {
            duration_s: 30.0,
            ..SimulationSettings::DEFAULT
        },
        simulate_linear: false,
    };
    let rows = compare(&study, &report, &Controller::ALL, &settings).unwrap();
    assert_eq!(rows.len(), Controller::ALL.len());
    for r in &rows {
        assert_eq!(
            r.source == MetricsSource::Exact,
            !r.controller.is_nonlinear(),
            "{}",
            r.controller
        );
        let m = &r.metrics;
        for v in [
            m.body_acceleration_rms,
            m.weighted_acceleration_rms,
            m.suspension_travel_rms,
            m.tyre_deflection_rms,
            m.tyre_load_ratio_rms,
        ] {
            assert!(v.is_finite() && v > 0.0, "{}", r.controller);
        }
        assert!(!m.comfort.is_empty());
        // Semi-active dampers can only dissipate.
        if r.controller.is_nonlinear() {
            assert!(m.power_mean <= 0.0);
        }
    }
    // The optimal laws agree: five-signal is the optimal law rewritten.
    let a = &rows[0].metrics;
    let b = &rows[2].metrics;
    assert!((a.weighted_acceleration_rms / b.weighted_acceleration_rms - 1.0).abs() < 1e-9);
    // Bad speed is an error.
    let bad = ComparisonSettings {
        speed_m_per_s: -1.0,
        ..settings
    };
    assert!(compare(&study, &report, &Controller::ALL, &bad).is_err());
}

#[test]
fn streamed_semi_active_metrics_equal_the_stored_record_route() {
    // Same simulation, reduced on the fly or from the stored signals: the sums are taken
    // in the same order, so the results agree to rounding.
    use suspension::analysis::compare::semi_active_metrics;
    let study = Study::THESIS_RIG;
    let q = IsoRoad::from_class(RoadClass::D)
        .velocity_intensity(15.0)
        .unwrap();
    let series = white_velocity_road(
        q,
        &SynthesisSettings {
            speed_m_per_s: 15.0,
            duration_s: 30.0,
            time_step_s: 1e-3,
            seed: 3,
        },
    )
    .unwrap();
    for c in [Controller::SemiActiveSkyhook, Controller::SemiActiveClipped] {
        let law = semi_active_law(c, &study).unwrap();
        let streamed =
            semi_active_metrics(&study, &law, &series, SEMI_ACTIVE_INTEGRATOR, 2000).unwrap();
        let s = semi_active_signals(&study, &law, &series, SEMI_ACTIVE_INTEGRATOR).unwrap();
        let stored = metrics_from_signals(&s.view(), 2000).unwrap();
        let pairs = [
            (streamed.body_acceleration_rms, stored.body_acceleration_rms),
            (
                streamed.weighted_acceleration_rms,
                stored.weighted_acceleration_rms,
            ),
            (streamed.suspension_travel_rms, stored.suspension_travel_rms),
            (streamed.tyre_load_ratio_rms, stored.tyre_load_ratio_rms),
            (streamed.power_mean, stored.power_mean),
            (
                streamed.vibration_dose_value.unwrap(),
                stored.vibration_dose_value.unwrap(),
            ),
        ];
        for (a, b) in pairs {
            assert!((a - b).abs() <= 1e-12 * b.abs(), "{c}: {a} vs {b}");
        }
    }
}

/// `rescaled_rows` against direct runs on the other roads: ISO classes are a factor 4
/// apart in Gd(n0), so the rescaled rows equal the direct ones bit for bit (every
/// operation of the Lyapunov solves and of the RK4 simulations scales exactly by a power
/// of two; the vibration dose value, a fourth root by `powf`, to rounding, 1e−14
/// relative); on a road 3 times as
/// rough, to rounding (1e−12 relative). Every law of `Controller::ALL`, the semi-active
/// ones simulated, the linear ones both exact and simulated.
#[test]
fn rescaled_rows_equal_direct_runs() {
    use suspension::analysis::compare::rescaled_rows;
    let study = Study::THESIS_RIG;
    let report = design(&study).unwrap();
    let simulation = SimulationSettings {
        duration_s: 20.0,
        time_step_s: 1e-3,
        seed: 5,
        warm_up_s: 2.0,
    };
    let on = |road: IsoRoad, simulate_linear: bool| ComparisonSettings {
        road,
        speed_m_per_s: 20.0,
        simulation,
        simulate_linear,
    };
    let c_road = IsoRoad::from_class(RoadClass::C);
    let rough = IsoRoad::new(3.0 * c_road.displacement_psd_at_reference_m3, 2.0).unwrap();
    for simulate_linear in [false, true] {
        let base = compare(
            &study,
            &report,
            &Controller::ALL,
            &on(c_road, simulate_linear),
        )
        .unwrap();
        let q = |r: IsoRoad| r.velocity_intensity(20.0).unwrap();
        for (road, exact) in [
            (IsoRoad::from_class(RoadClass::B), true),
            (IsoRoad::from_class(RoadClass::D), true),
            (rough, false),
        ] {
            let direct = compare(
                &study,
                &report,
                &Controller::ALL,
                &on(road, simulate_linear),
            )
            .unwrap();
            let scaled = rescaled_rows(&base, q(road) / q(c_road)).unwrap();
            for (d, s) in direct.iter().zip(&scaled) {
                assert_eq!(d.controller, s.controller);
                assert_eq!(d.source, s.source);
                assert_eq!(d.metrics.comfort, s.metrics.comfort);
                let pairs = [
                    (
                        d.metrics.body_acceleration_rms,
                        s.metrics.body_acceleration_rms,
                    ),
                    (
                        d.metrics.weighted_acceleration_rms,
                        s.metrics.weighted_acceleration_rms,
                    ),
                    (
                        d.metrics.suspension_travel_rms,
                        s.metrics.suspension_travel_rms,
                    ),
                    (d.metrics.tyre_deflection_rms, s.metrics.tyre_deflection_rms),
                    (d.metrics.tyre_load_ratio_rms, s.metrics.tyre_load_ratio_rms),
                    (d.metrics.force_rms, s.metrics.force_rms),
                    (d.metrics.power_mean, s.metrics.power_mean),
                    (d.metrics.power_abs_mean, s.metrics.power_abs_mean),
                ];
                for (a, b) in pairs {
                    if exact {
                        assert_eq!(a, b, "{}: {a} vs {b}", d.controller);
                    } else {
                        assert!(
                            (a - b).abs() <= 1e-12 * a.abs(),
                            "{}: {a} vs {b}",
                            d.controller
                        );
                    }
                }
                match (
                    d.metrics.vibration_dose_value,
                    s.metrics.vibration_dose_value,
                ) {
                    (None, None) => {}
                    (Some(a), Some(b)) => {
                        assert!((a - b).abs() <= 1e-14 * a, "{a} vs {b}")
                    }
                    other => panic!("{}: {other:?}", d.controller),
                }
            }
        }
    }
    assert!(rescaled_rows(&[], 0.0).is_err());
    assert!(rescaled_rows(&[], f64::NAN).is_err());
}
