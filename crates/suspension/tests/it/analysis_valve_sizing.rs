//! Valve sizing (docs/model.md section 3.6; thesis section 5.4): the lock-up factor against the
//! closed form and against the force-loop diagnosis at the scaled valve, the bandwidth
//! factor's closed form, the flow-capacity Csp against a direct computation by another
//! output of the linear loop, the simulated check (the recommended valve within 1 dB of
//! the ideal law, the configured one not), and every error path.

use suspension::analysis::frequency::{transfer_at, FrequencyGrid};
use suspension::analysis::valve_sizing::{
    check_valve, rated_flow_m3_per_s, size_valve, SizingCriterion, ValveCheckRequest,
    ValveSizingRequest, CATALOGUE_RATED_FLOW_LPM, RATED_EDGE_DROP_PA, TRACKING_TOLERANCE_DB,
};
use suspension::analysis::{linear_closed_loop, AnalysisError, Controller, Output};
use suspension::hydraulic::{force_loop_diagnosis, HydraulicError};
use suspension::lqr::{design, DesignReport};
use suspension::params::Study;
use suspension::Complex;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

fn rig() -> (Study, DesignReport) {
    let study = Study::THESIS_RIG;
    let report = design(&study).expect("the rig's design");
    (study, report)
}

fn request(fraction: f64, bandwidth_hz: f64) -> ValveSizingRequest {
    ValveSizingRequest {
        target_fraction_of_critical: fraction,
        bandwidth_hz,
        ..ValveSizingRequest::DEFAULT
    }
}

/// γ = 1 − ka/M2 of the sub-optimal law, from the design's actuator law (docs/model.md section
/// 3.6), written out here rather than through `DesiredForce::loop_factor`.
fn gamma(study: &Study, report: &DesignReport) -> f64 {
    1.0 - report.sub_optimal.actuator.body_acceleration_gain / study.vehicle.body_mass
}

/// c_eq = A/(γ Kf Csp d Klc) of the configured rig (Kce = 0), written out.
fn rig_equivalent_damping(study: &Study, report: &DesignReport) -> f64 {
    let a = &study.actuator;
    let area = 0.5 * (a.piston_area_y + a.piston_area_z);
    let d = (0.5 * (a.supply_pressure - a.return_pressure)).sqrt();
    area / (gamma(study, report) * a.spool_gain * a.flow_coefficient * d * a.load_cell_gain)
}

fn critical(study: &Study) -> f64 {
    2.0 * (study.vehicle.spring_stiffness * study.vehicle.body_mass).sqrt()
}

#[test]
fn the_thesis_fraction_gives_about_fifty_fold() {
    // Thesis section 5.4: "about 50-fold"; docs/model.md section 3.6: c_eq ≈ 2.45 kN·s/m at
    // Csp·Kf = 3e−9, ≈ 49 N·s/m at 150e−9, i.e. c_eq ≈ 0.022 of the critical 2.25 kN·s/m.
    // With Kce = 0 the factor is the closed form m = c_eq/(F c_crit); the library goes
    // through (A²/(F c_crit) − Kce)/(γ A Kq Kf Klc), so the two agree to rounding
    // (a few ulps of each product: 1e−12 relative).
    let (study, report) = rig();
    let c_eq = rig_equivalent_damping(&study, &report);
    assert!((c_eq - 2451.0).abs() < 1.0, "{c_eq}");
    assert!((critical(&study) - 2248.0).abs() < 1.0);
    for fraction in [0.022, 0.02, 0.1] {
        let s = size_valve(
            &study,
            &report,
            Controller::SubOptimal,
            &request(fraction, 15.0),
        )
        .unwrap();
        let closed_form = c_eq / (fraction * critical(&study));
        assert!(
            (s.damping_gain_factor - closed_form).abs() <= 1e-12 * closed_form,
            "{fraction}: {} vs {closed_form}",
            s.damping_gain_factor
        );
        assert_eq!(s.governing_criterion, SizingCriterion::LockUpDamping);
        assert_eq!(s.gain_factor, s.damping_gain_factor);
    }
    // "About 50": F = 0.022 gives 49.56, within 1 of 50 (the thesis's one significant
    // figure of the ratio 150/3).
    let thesis = size_valve(
        &study,
        &report,
        Controller::SubOptimal,
        &request(0.022, 15.0),
    )
    .unwrap();
    assert!(
        (thesis.gain_factor - 50.0).abs() < 1.0,
        "{}",
        thesis.gain_factor
    );
    assert!((thesis.required_flow_gain - 150e-9).abs() < 3e-9);
    // The default F = 0.02 gives ≈ 54.5 (the help text's "about 55").
    let default = size_valve(
        &study,
        &report,
        Controller::SubOptimal,
        &ValveSizingRequest::DEFAULT,
    )
    .unwrap();
    assert!(
        (default.gain_factor - 54.5).abs() < 0.1,
        "{}",
        default.gain_factor
    );
    // Csp·Kf = 3e−9 configured; the requirement is the factor times it (Kf kept): the
    // products associate differently, a few roundings: 1e−15 relative.
    assert!((default.current_flow_gain - 3e-9).abs() <= 1e-15 * 3e-9);
    let expected = default.gain_factor * default.current_flow_gain;
    assert!((default.required_flow_gain - expected).abs() <= 1e-15 * expected);
    assert_eq!(default.spool_gain_m_per_v, study.actuator.spool_gain);
    assert_eq!(default.spool_limit_m, study.actuator.spool_limit);
}

#[test]
fn the_factor_brings_the_diagnosed_damping_to_the_target() {
    // Residual route: scale Csp by the factor, diagnose the scaled actuator afresh, and
    // c_eq must equal F·c_crit. One division and a few products each side: 1e−12
    // relative. With a small leakage (Kce ≠ 0) too, so that the Kce term is exercised.
    let (study, report) = rig();
    for leakage in [0.0, 2e-12] {
        let mut s = study;
        s.actuator.leakage_coefficient = leakage;
        for fraction in [0.02, 0.05, 0.5] {
            let sizing = size_valve(
                &s,
                &report,
                Controller::SubOptimal,
                &request(fraction, 15.0),
            )
            .unwrap();
            let mut scaled = s.actuator;
            scaled.flow_coefficient *= sizing.damping_gain_factor;
            let g = gamma(&s, &report);
            let d = force_loop_diagnosis(&scaled, &s.vehicle, g).unwrap();
            let target = fraction * d.body_critical_damping_n_s_per_m;
            assert!(
                (d.equivalent_damping_n_s_per_m - target).abs() <= 1e-12 * target,
                "Cp {leakage}, F {fraction}: {} vs {target}",
                d.equivalent_damping_n_s_per_m
            );
            // The recommended valve's c_eq as reported is the same damper.
            if sizing.governing_criterion == SizingCriterion::LockUpDamping {
                assert!(
                    (sizing.required_equivalent_damping_n_s_per_m - target).abs() <= 1e-12 * target
                );
            }
        }
    }
}

#[test]
fn the_bandwidth_factor_closed_form() {
    // With Kce = 0, ω_F = k_h/c_eq grows in proportion to the loop gain, so the factor
    // that meets f_bw is f_bw/f_F(configured) exactly (1e−12: rounding). The rig's
    // blocked-load bandwidth is 316 Hz (README), so 15 Hz is not binding (factor 0.047).
    let (study, report) = rig();
    let g = gamma(&study, &report);
    let base = force_loop_diagnosis(&study.actuator, &study.vehicle, g).unwrap();
    assert!((base.force_bandwidth_hz - 316.4).abs() < 0.1);
    for f_bw in [15.0, 1000.0, 30_000.0] {
        let s = size_valve(
            &study,
            &report,
            Controller::SubOptimal,
            &request(0.02, f_bw),
        )
        .unwrap();
        let closed_form = f_bw / base.force_bandwidth_hz;
        assert!(
            (s.bandwidth_gain_factor - closed_form).abs() <= 1e-12 * closed_form,
            "{f_bw} Hz: {} vs {closed_form}",
            s.bandwidth_gain_factor
        );
        assert_eq!(s.bandwidth_binding, closed_form > 1.0);
        // Residual route: the diagnosis of the valve scaled by m_bw has bandwidth f_bw.
        let mut scaled = study.actuator;
        scaled.flow_coefficient *= s.bandwidth_gain_factor;
        let d = force_loop_diagnosis(&scaled, &study.vehicle, g).unwrap();
        assert!((d.force_bandwidth_hz - f_bw).abs() <= 1e-12 * f_bw);
    }
    // 30 kHz asks 94.8-fold, more than the lock-up's 54.5: the bandwidth governs and the
    // recommended valve meets it exactly.
    let s = size_valve(
        &study,
        &report,
        Controller::SubOptimal,
        &request(0.02, 30_000.0),
    )
    .unwrap();
    assert_eq!(s.governing_criterion, SizingCriterion::ForceBandwidth);
    assert!((s.required_force_bandwidth_hz - 30_000.0).abs() <= 1e-9 * 30_000.0);
    assert!(s.required_damping_ratio_to_critical < 0.02);

    // With leakage, ω_F = k_h (Kce + γ A L m)/A²: the factor solves it exactly.
    let mut leaky = study;
    leaky.actuator.leakage_coefficient = 1e-11;
    let s = size_valve(
        &leaky,
        &report,
        Controller::SubOptimal,
        &request(0.02, 1000.0),
    )
    .unwrap();
    let d = s.diagnosis;
    let area = d.piston_area_m2;
    let omega = |m: f64| {
        d.hydraulic_stiffness_n_per_m
            * (d.flow_pressure_coefficient_kce + g * area * d.loop_flow_gain_m3_per_s_per_n * m)
            / (area * area)
    };
    let w = omega(s.bandwidth_gain_factor);
    assert!((w - TWO_PI * 1000.0).abs() <= 1e-12 * w, "{w}");
}

/// Direct computation of the flow-capacity Csp on the 1–15 Hz, 0.05 Hz sweep: the
/// relative velocity by differentiating the travel output (x4 − x3 = −jω (x1 − x2)),
/// the force from the actuator-force output, one `transfer_at` per frequency.
fn direct_flow_coefficient(study: &Study, report: &DesignReport) -> (f64, f64) {
    let l = linear_closed_loop(Controller::SubOptimal, study, report).unwrap();
    let a = &study.actuator;
    let area = 0.5 * (a.piston_area_y + a.piston_area_z);
    let c = (a.chamber_volume_y + a.chamber_volume_z) / (4.0 * a.bulk_modulus);
    let x0 = study.road.amplitude;
    let mut best = (0.0_f64, f64::NAN);
    for i in 0..=280 {
        let f = 1.0 + 0.05 * f64::from(i);
        let w = TWO_PI * f;
        let travel = transfer_at(&l, f, Output::SuspensionTravel).unwrap();
        let v = -Complex::new(0.0, w) * travel;
        let force = transfer_at(&l, f, Output::ActuatorForce).unwrap();
        let q = x0 * (v * area + Complex::new(a.leakage_coefficient, w * c) * force / area).norm();
        let p = x0 * force.norm() / area;
        let csp = q / (a.spool_limit * (0.5 * (a.supply_pressure - a.return_pressure - p)).sqrt());
        if csp > best.0 {
            best = (csp, f);
        }
    }
    best
}

#[test]
fn the_flow_capacity_against_a_direct_computation() {
    // The relative velocity by another output map (the travel, differentiated), so the
    // two routes share only the loop's state solve; the grid points differ by rounding
    // of 1 + 0.05 i against the library's interpolation (≤ 1 ulp of f). Agreement to
    // 1e−10 relative (the complex solves are conditioned below 1e4).
    for leakage in [0.0, 1e-11] {
        let (mut study, report) = rig();
        study.actuator.leakage_coefficient = leakage;
        let s = size_valve(
            &study,
            &report,
            Controller::SubOptimal,
            &ValveSizingRequest::DEFAULT,
        )
        .unwrap();
        let (csp, f) = direct_flow_coefficient(&study, &report);
        let fc = s.flow_capacity;
        assert!(
            (fc.required_flow_coefficient - csp).abs() <= 1e-10 * csp,
            "Cp {leakage}: {} vs {csp}",
            fc.required_flow_coefficient
        );
        assert!(
            (fc.frequency_hz - f).abs() < 1e-9,
            "{} vs {f}",
            fc.frequency_hz
        );
        // Fully open at the governing frequency, Csp_flow passes exactly Q_L.
        let open = fc.required_flow_coefficient * s.spool_limit_m * fc.edge_drop_pa.sqrt();
        assert!((open - fc.load_flow_m3_per_s).abs() <= 1e-12 * open);
        let ratio = fc.required_flow_coefficient / study.actuator.flow_coefficient;
        assert!((s.flow_capacity_gain_factor - ratio).abs() <= 1e-15 * ratio);
    }
    // On the rig the ideal law needs about 4.2 L/min at 8.25 Hz, a little more than the
    // configured valve passes there (factor 1.09): not the governing criterion.
    let (study, report) = rig();
    let s = size_valve(
        &study,
        &report,
        Controller::SubOptimal,
        &ValveSizingRequest::DEFAULT,
    )
    .unwrap();
    assert!((s.flow_capacity_gain_factor - 1.09).abs() < 0.01);

    // A spool limit of 10 µm needs 100 times the Csp for the same flow: the flow
    // capacity then governs (109-fold against the lock-up's 54.5).
    let mut short = study;
    short.actuator.spool_limit = 1e-5;
    let s = size_valve(
        &short,
        &report,
        Controller::SubOptimal,
        &ValveSizingRequest::DEFAULT,
    )
    .unwrap();
    assert_eq!(s.governing_criterion, SizingCriterion::FlowCapacity);
    assert_eq!(s.gain_factor, s.flow_capacity_gain_factor);
    assert!((s.flow_capacity_gain_factor - 108.9).abs() < 1.0);
}

#[test]
fn rated_flows_at_the_moog_rating() {
    // docs/model.md section 2.5: the literal Csp matches the 3.8 L/min rating, 3.3–4.0 L/min at
    // 1 mm; here Csp·Xmax·sqrt(35 bar) = 3e−5 · 1e−3 · 1870.8 m³/s = 3.367 L/min.
    let (study, report) = rig();
    let s = size_valve(
        &study,
        &report,
        Controller::SubOptimal,
        &ValveSizingRequest::DEFAULT,
    )
    .unwrap();
    let by_hand = 3e-5 * 1e-3 * 35e5_f64.sqrt() * 60_000.0;
    assert!((s.current_rated_flow_lpm() - by_hand).abs() <= 1e-12 * by_hand);
    assert!((s.current_rated_flow_lpm() - 3.37).abs() < 0.005);
    assert_eq!(RATED_EDGE_DROP_PA, 35e5);
    assert_eq!(CATALOGUE_RATED_FLOW_LPM, 3.8);
    let required = s.gain_factor * by_hand;
    assert!((s.required_rated_flow_lpm() - required).abs() <= 1e-12 * required);
    // A substantially larger valve: about 184 L/min.
    assert!(s.required_rated_flow_lpm() > 40.0 * CATALOGUE_RATED_FLOW_LPM);
    assert_eq!(
        rated_flow_m3_per_s(3e-5, 1e-3),
        s.current_rated_flow_m3_per_s
    );
}

#[test]
fn the_recommended_valve_tracks_the_ideal_law_and_the_configured_does_not() {
    // The issue: the recommended valve's nonlinear response within 1 dB of the ideal law
    // from 1 to 15 Hz (the thesis's 150e−9 is within 0.75 dB); the configured valve locks
    // up (+6 dB near 3 Hz where the ideal law has −5.7 dB, i.e. more than 10 dB off).
    let (study, report) = rig();
    let s = size_valve(
        &study,
        &report,
        Controller::SubOptimal,
        &ValveSizingRequest::DEFAULT,
    )
    .unwrap();
    let request = ValveCheckRequest::thesis(2);
    let good = check_valve(
        &study,
        &report,
        Controller::SubOptimal,
        s.required_flow_coefficient,
        &request,
    )
    .unwrap();
    assert_eq!(good.points.len(), 15);
    assert!(good.tracks_ideal(), "{}", good.max_abs_difference_db);
    assert!(good.max_abs_difference_db < TRACKING_TOLERANCE_DB);
    assert_eq!(good.max_spool_saturated_fraction, 0.0);

    let bad = check_valve(
        &study,
        &report,
        Controller::SubOptimal,
        s.current_flow_coefficient,
        &request,
    )
    .unwrap();
    assert!(!bad.tracks_ideal());
    assert!(
        bad.max_abs_difference_db > 10.0,
        "{}",
        bad.max_abs_difference_db
    );
    assert!((2.5..=4.5).contains(&bad.peak_body_frequency_hz));

    // The ideal columns are the exact linear response (another call, same loop: equal
    // to rounding), and each difference is hydraulic − ideal.
    let l = linear_closed_loop(Controller::SubOptimal, &study, &report).unwrap();
    for p in &good.points {
        let ideal = 20.0
            * transfer_at(&l, p.frequency_hz, Output::BodyDisplacement)
                .unwrap()
                .norm()
                .log10();
        assert!((p.ideal_body_db - ideal).abs() < 1e-12);
        assert_eq!(p.body_difference_db, p.body_db - p.ideal_body_db);
        assert_eq!(p.axle_difference_db, p.axle_db - p.ideal_axle_db);
        assert!(p.body_difference_db.abs() <= good.max_abs_body_difference_db);
        assert!(p.axle_difference_db.abs() <= good.max_abs_axle_difference_db);
    }
    assert_eq!(
        good.max_abs_difference_db,
        good.max_abs_body_difference_db
            .max(good.max_abs_axle_difference_db)
    );
    assert!((good.flow_gain - s.required_flow_gain).abs() <= 1e-15 * s.required_flow_gain);
}

#[test]
fn bad_requests_are_typed_errors() {
    let (study, report) = rig();
    let sub = Controller::SubOptimal;
    let parameter = |r: Result<_, AnalysisError>, key: &str| match r {
        Err(AnalysisError::Parameter(p)) => {
            assert_eq!(p.key, key);
            p.value
        }
        other => panic!("expected a parameter error on {key}, got {other:?}"),
    };
    for f in [0.0, -0.02, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let v = parameter(
            size_valve(&study, &report, sub, &request(f, 15.0)).map(|_| ()),
            "valve_sizing.target_fraction_of_critical",
        );
        assert!(v.to_bits() == f.to_bits(), "{v} vs {f}");
    }
    for b in [0.0, -15.0, f64::NAN, f64::INFINITY] {
        let v = parameter(
            size_valve(&study, &report, sub, &request(0.02, b)).map(|_| ()),
            "valve_sizing.bandwidth",
        );
        assert!(v.to_bits() == b.to_bits(), "{v} vs {b}");
    }
    // An invalid sweep.
    let mut r = ValveSizingRequest::DEFAULT;
    r.sweep = FrequencyGrid {
        from_hz: -1.0,
        ..FrequencyGrid::THESIS
    };
    assert!(matches!(
        size_valve(&study, &report, sub, &r),
        Err(AnalysisError::Grid(_))
    ));
    // A semi-active law does not drive the actuator.
    assert!(matches!(
        size_valve(
            &study,
            &report,
            Controller::SemiActiveSkyhook,
            &ValveSizingRequest::DEFAULT
        ),
        Err(AnalysisError::NotThroughActuator { .. })
    ));
    // Leakage alone already damps less than asked: A²/(F c_crit) = 8.1e−8/45 < Kce.
    let mut leaky = study;
    leaky.actuator.leakage_coefficient = 1e-8;
    assert!(matches!(
        size_valve(&leaky, &report, sub, &ValveSizingRequest::DEFAULT),
        Err(AnalysisError::Hydraulic(
            HydraulicError::UnreachableDamping { .. }
        ))
    ));
    // A road so large that the ideal force needs more than the supply pressure: the
    // error names road.amplitude with its value.
    let mut rough = study;
    rough.road.amplitude = 1.0;
    match size_valve(&rough, &report, sub, &ValveSizingRequest::DEFAULT) {
        Err(AnalysisError::Parameter(p)) => {
            assert_eq!(p.key, "road.amplitude");
            assert_eq!(p.value, 1.0);
            assert_eq!(p.unit, "m");
            assert!(p.accepted.contains("less than"), "{}", p.accepted);
        }
        other => panic!("{other:?}"),
    }
    // Non-finite actuator data.
    let mut broken = study;
    broken.actuator.spool_gain = f64::NAN;
    assert!(size_valve(&broken, &report, sub, &ValveSizingRequest::DEFAULT).is_err());

    // The check: no frequency, a bad frequency, a bad Csp; zero threads run on one.
    let mut check = ValveCheckRequest::thesis(0);
    check.frequencies_hz = vec![];
    assert!(matches!(
        check_valve(&study, &report, sub, 1e-3, &check),
        Err(AnalysisError::Grid(_))
    ));
    for bad in [0.0, -3.0, f64::NAN] {
        check.frequencies_hz = vec![3.0, bad];
        assert!(matches!(
            check_valve(&study, &report, sub, 1e-3, &check),
            Err(AnalysisError::Grid(_))
        ));
    }
    check.frequencies_hz = vec![3.0];
    for csp in [0.0, -1e-5, f64::NAN, f64::INFINITY] {
        match check_valve(&study, &report, sub, csp, &check) {
            Err(AnalysisError::Parameter(p)) => {
                assert_eq!(p.key, "hydraulic.flow_coefficient");
            }
            other => panic!("{csp}: {other:?}"),
        }
    }
    assert_eq!(
        check_valve(&study, &report, sub, 1e-3, &check)
            .unwrap()
            .points
            .len(),
        1
    );
}

// ------------------------------------------------------------- the half and full car

mod car {
    use suspension::analysis::car_valve_sizing::{
        check_car_actuator, size_car_actuator, CarCheckRequest, CarSizingRequest,
    };
    use suspension::params::{HydraulicActuator, Study};
    use suspension::vehicle::design::{car_law, CarController};
    use suspension::vehicle::model::CarModel;
    use suspension::vehicle::VehicleModel;

    /// The passenger car's preset holds its own sizing (rounded up to 4 digits: within
    /// one unit of the 4th digit, < 4.3e−4 relative for these mantissas ≥ 2.3), and the
    /// sizing does not depend on the configured area or Csp (sizing the rig's actuator
    /// gives the same area and Csp; the chamber volumes follow the configured chamber
    /// length, the same for both).
    #[test]
    fn the_passenger_car_preset_is_its_own_sizing() {
        let study = Study::PASSENGER_CAR;
        let model = CarModel::of_kind(&study.car, VehicleModel::Full);
        let law = car_law(&study, &model, CarController::SubOptimal, None).unwrap();
        let s = size_car_actuator(&study, &model, &law, &CarSizingRequest::DEFAULT).unwrap();
        let a = study.actuator;
        for (what, sized, preset) in [
            ("Ay", s.sized.piston_area_y, a.piston_area_y),
            ("Az", s.sized.piston_area_z, a.piston_area_z),
            ("Vy0", s.sized.chamber_volume_y, a.chamber_volume_y),
            ("Vz0", s.sized.chamber_volume_z, a.chamber_volume_z),
            ("Csp", s.sized.flow_coefficient, a.flow_coefficient),
        ] {
            assert!(preset >= sized, "{what}: the preset rounds up");
            assert!(
                (preset / sized - 1.0) < 4.3e-4,
                "{what}: {sized} vs {preset}"
            );
        }
        // The sizing of the rig's actuator on the same car.
        let mut rig = study;
        rig.actuator = HydraulicActuator::THESIS_RIG;
        let r = size_car_actuator(&rig, &model, &law, &CarSizingRequest::DEFAULT).unwrap();
        assert_eq!(r.piston_area_m2, s.piston_area_m2, "the area is absolute");
        // Csp depends on the configured volumes only through the compressibility flow.
        assert!((r.flow_coefficient / s.flow_coefficient - 1.0).abs() < 1e-3);
        // The front corners, with the smaller RMS force, set Csp by the tracking
        // criterion; the rear corners the area: A = 3 σ_F/((2/3)(Ps − Pe)).
        // (Mirror corners tie to rounding: either of the pair.)
        assert!(s.area_corner.starts_with('r'), "{}", s.area_corner);
        assert!(
            s.flow_coefficient_corner.starts_with('f'),
            "{}",
            s.flow_coefficient_corner
        );
        assert_eq!(s.flow_coefficient_criterion.key(), "tracking");
        let rear = &s.corners[2];
        let drop = a.supply_pressure - a.return_pressure;
        assert!(
            (rear.required_piston_area_m2 - 3.0 * rear.rms_force_n / (2.0 / 3.0 * drop)).abs()
                < 1e-12 * rear.required_piston_area_m2
        );
        // The half car's front and rear equal the full car's front-left and rear-left
        // (the in-phase road of one track: symmetric motion, no roll) to the integral's
        // tolerance (1e−8 relative on the variance).
        let half = CarModel::of_kind(&study.car, VehicleModel::Half);
        let half_law = car_law(&study, &half, CarController::SubOptimal, None).unwrap();
        let h = size_car_actuator(&study, &half, &half_law, &CarSizingRequest::DEFAULT).unwrap();
        for (hc, fc) in [
            (&h.corners[0], &s.corners[0]),
            (&h.corners[1], &s.corners[2]),
        ] {
            assert!((hc.rms_force_n / fc.rms_force_n - 1.0).abs() < 1e-6);
            assert!(
                (hc.rms_extension_rate_m_per_s / fc.rms_extension_rate_m_per_s - 1.0).abs() < 1e-6
            );
        }
    }

    /// The sized actuator tracks the sub-optimal law on the design road (RMS force error
    /// within 10 % of the RMS force, the spool never clamped, no cavitation) and its
    /// simulated RMS force and error agree with the sizing's exact linear figures; the
    /// rig's actuator cavitates on the same road.
    #[test]
    fn the_sized_actuator_tracks_and_the_rigs_does_not() {
        let study = Study::PASSENGER_CAR;
        let model = CarModel::of_kind(&study.car, VehicleModel::Full);
        let law = car_law(&study, &model, CarController::SubOptimal, None).unwrap();
        let request = CarSizingRequest::DEFAULT;
        let s = size_car_actuator(&study, &model, &law, &request).unwrap();
        let check = CarCheckRequest::of(&request);
        let sized = check_car_actuator(&study, &model, &law, &study.actuator, &check).unwrap();
        assert!(sized.tracks, "{sized:?}");
        assert!(sized.left_range.is_none());
        for (c, d) in sized.corners.iter().zip(&s.corners) {
            assert!(c.relative_rms_force_error <= 0.10, "{c:?}");
            assert_eq!(c.summary.spool_saturation_fraction, 0.0);
            assert!(c.summary.min_pressure_pa > 0.0);
            // A 10 s sample of a random road against the exact RMS: its statistical
            // error (a few % for the ~0.3 s correlation time of the force) bounds
            // the agreement; 5 % covers it.
            assert!(
                (c.rms_desired_force_n / d.rms_force_n - 1.0).abs() < 0.05,
                "{c:?}"
            );
            // The sizing's 5 % of the linearised loop, against the nonlinear run: within
            // the flow gain's fall at load (1/0.58 at the design peak).
            assert!(c.relative_rms_force_error < 0.05 / 0.58, "{c:?}");
        }
        let rig = check_car_actuator(&study, &model, &law, &HydraulicActuator::THESIS_RIG, &check)
            .unwrap();
        assert!(!rig.tracks);
        assert!(
            rig.left_range
                .as_deref()
                .is_some_and(|w| w.contains("cavitates")),
            "{rig:?}"
        );
    }
}

#[test]
fn a_check_from_a_shared_sweep_is_the_check() {
    // check_valve_from_points with the sweep check_valve would run gives the same check,
    // to the bit (the same points and the same ideal response); points at other
    // frequencies, or too few, are a grid error naming the counts.
    use suspension::analysis::actuator::desired_force;
    use suspension::analysis::hydraulic_runs::hydraulic_frequency_response;
    use suspension::analysis::valve_sizing::check_valve_from_points;
    let (study, report) = rig();
    let request = ValveCheckRequest::thesis(2);
    let csp = study.actuator.flow_coefficient;
    let direct = check_valve(&study, &report, Controller::SubOptimal, csp, &request).unwrap();
    let law = desired_force(Controller::SubOptimal, &study, &report).unwrap();
    let points = hydraulic_frequency_response(
        &study,
        law,
        &request.frequencies_hz,
        &request.settings,
        &request.periodic,
        2,
        |_, _| {},
    )
    .unwrap();
    let shared = check_valve_from_points(
        &study,
        &report,
        Controller::SubOptimal,
        csp,
        &request,
        &points,
    )
    .unwrap();
    assert_eq!(shared, direct);
    for wrong in [&points[1..], &points[..3]] {
        let e = check_valve_from_points(
            &study,
            &report,
            Controller::SubOptimal,
            csp,
            &request,
            wrong,
        )
        .unwrap_err();
        assert!(
            matches!(&e, AnalysisError::Grid(m) if m.contains(&format!("{} points", wrong.len()))),
            "{e}"
        );
    }
    let mut shifted = points.clone();
    shifted[4].frequency_hz += 1e-9;
    assert!(check_valve_from_points(
        &study,
        &report,
        Controller::SubOptimal,
        csp,
        &request,
        &shifted
    )
    .is_err());
}
