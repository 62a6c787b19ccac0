//! The linearised force loop (docs/model.md section 3.6; thesis section 5.4): the
//! documented numbers, a reduced 5-state model with the equivalent damper against the 8-state
//! linearisation's lock-up poles, and the gain factor of the thesis's "50-fold".

use crate::support::hydraulic::{actuator, model, rig_vehicle, thesis_law};
use suspension::hydraulic::{
    force_loop_diagnosis, DesiredForce, HydraulicError, HydraulicOptions, RoadInput,
};
use suspension::params::HydraulicActuator;
use suspension::{Complex, DMatrix};

fn gamma() -> f64 {
    DesiredForce::from_actuator_law(&thesis_law()).loop_factor(&rig_vehicle())
}

#[test]
fn spec_numbers_of_the_rig() {
    // docs/model.md section 3.6 prints: γ = 1.748, d = 2217 √Pa, c_eq ≈ 2.45 kN·s/m at Csp·Kf = 3e−9 and
    // ≈ 49 N·s/m at 150e−9, 2 sqrt(ks M2) ≈ 2.25 kN·s/m ("about 1.1 times"), k_h ≈ 4.9e6
    // N/m, 41 Hz (body), 102 Hz (axle), about 110 Hz (relative). Each is checked to half
    // a unit of its last printed digit.
    let g = gamma();
    assert!((g - 1.748).abs() <= 0.0005, "{g}");
    let rig = force_loop_diagnosis(&actuator(3e-5, 1e-4), &rig_vehicle(), g).unwrap();
    assert!((rig.valve_drop_root_sqrt_pa - 2217.0).abs() <= 0.5);
    assert!(
        (rig.equivalent_damping_n_s_per_m - 2450.0).abs() <= 5.0,
        "{rig:?}"
    );
    assert!((rig.body_critical_damping_n_s_per_m - 2250.0).abs() <= 5.0);
    assert!((rig.damping_ratio_to_critical - 1.1).abs() <= 0.05);
    assert!((rig.hydraulic_stiffness_n_per_m - 4.9e6).abs() <= 0.05e6);
    assert!((rig.hydraulic_natural_frequency_body_hz - 41.0).abs() <= 0.5);
    assert!((rig.hydraulic_natural_frequency_axle_hz - 102.0).abs() <= 0.5);
    assert!((rig.hydraulic_natural_frequency_relative_hz - 110.0).abs() <= 0.5);
    assert_eq!(rig.flow_pressure_coefficient_kce, 0.0);
    let high = force_loop_diagnosis(&actuator(1.5e-3, 1e-4), &rig_vehicle(), g).unwrap();
    assert!(
        (high.equivalent_damping_n_s_per_m - 49.0).abs() <= 0.5,
        "{high:?}"
    );

    // The closed forms, written out here: with Kce = 0, c_eq = A/(γ Kf Csp d Klc),
    // k_h = 4 β A²/Vt, ω_F = k_h/c_eq. Rounding only: 1e−12.
    let a = 0.285e-3;
    let d = (0.5 * (9.93e6 - 0.1e6_f64)).sqrt();
    let c_eq = a / (g * 1e-4 * 3e-5 * d * 0.01);
    assert!((rig.equivalent_damping_n_s_per_m - c_eq).abs() <= 1e-12 * c_eq);
    let k_h = 4.0 * 1500e6 * a * a / 0.1e-3;
    assert!((rig.hydraulic_stiffness_n_per_m - k_h).abs() <= 1e-12 * k_h);
    let omega = k_h / c_eq;
    assert!((rig.force_bandwidth_hz - omega / (2.0 * std::f64::consts::PI)).abs() <= 1e-9);
    assert!((rig.force_time_constant_s * omega - 1.0).abs() <= 1e-12);
}

#[test]
fn the_thesis_fifty_fold_gain_increase() {
    // Section 5.4: "the product of Kf, Klc, Csp and d must be increased approximately 50
    // fold". The factor that brings c_eq to the 150e−9 value is exactly 150/3 = 50.
    let g = gamma();
    let rig = force_loop_diagnosis(&actuator(3e-5, 1e-4), &rig_vehicle(), g).unwrap();
    let high = force_loop_diagnosis(&actuator(1.5e-3, 1e-4), &rig_vehicle(), g).unwrap();
    let factor = rig
        .gain_factor_to_reach(high.damping_ratio_to_critical)
        .unwrap();
    assert!((factor - 50.0).abs() <= 1e-9, "{factor}");
    let c50 = rig.equivalent_damping_at_gain_factor(50.0);
    assert!((c50 - high.equivalent_damping_n_s_per_m).abs() <= 1e-12 * c50);
    // Critical damping needs a factor of c_eq/c_crit ≈ 1.09.
    let critical = rig.gain_factor_to_reach(1.0).unwrap();
    assert!((critical - rig.damping_ratio_to_critical).abs() <= 1e-12);
}

#[test]
fn equivalent_damper_reproduces_the_lock_up_poles() {
    // docs/model.md section 3.6: "a damper of 2.45 kN·s/m between the masses reproduces the 8-state
    // model's lock-up poles, −4.03 ± 20.97j against −4.00 ± 20.96j". The reduced model,
    // built here by hand: the two masses on ks and λ, the ideal sub-optimal law with its
    // acceleration loop solved (F_law = [kd x3 + (kv − kd) x4 + ka ks dy/M2]/γ), and the
    // force loop's response to relative motion, a Maxwell element (k_h in series with
    // c_eq): F_m' = k_h (x3 − x4) − (k_h/c_eq) F_m. States [x1, x2, x3, x4, F_m].
    let g = gamma();
    let v = rig_vehicle();
    let diag = force_loop_diagnosis(&actuator(3e-5, 1e-4), &v, g).unwrap();
    let (kh, c) = (
        diag.hydraulic_stiffness_n_per_m,
        diag.equivalent_damping_n_s_per_m,
    );
    let (kd, kv_minus_kd, ka) = (879.0, -2441.5, -54.08);
    let (m1, m2, ks, la) = (
        v.axle_mass,
        v.body_mass,
        v.spring_stiffness,
        v.tyre_stiffness,
    );
    // Force on the body as a row over the state.
    let mut force = [0.0; 5];
    force[0] = ka * ks / m2 / g;
    force[1] = -ka * ks / m2 / g;
    force[2] = kd / g;
    force[3] = kv_minus_kd / g;
    force[4] = 1.0;
    let mut a = DMatrix::<f64>::zeros(5, 5);
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for j in 0..5 {
        a[(2, j)] = -force[j] / m1;
        a[(3, j)] = force[j] / m2;
    }
    a[(2, 0)] -= (ks + la) / m1;
    a[(2, 1)] += ks / m1;
    a[(3, 0)] += ks / m2;
    a[(3, 1)] -= ks / m2;
    a[(4, 2)] = kh;
    a[(4, 3)] = -kh;
    a[(4, 4)] = -kh / c;
    let reduced: Vec<Complex<f64>> = suspension::linalg::eigenvalues(&a)
        .unwrap()
        .into_iter()
        .filter(|z| z.im > 10.0 && z.im < 40.0)
        .collect();
    assert_eq!(reduced.len(), 1);
    assert!((reduced[0].re - -4.03).abs() <= 0.005, "{}", reduced[0]);
    assert!((reduced[0].im - 20.97).abs() <= 0.005, "{}", reduced[0]);

    // Against the 8-state linearisation: the reduced model neglects the position filter,
    // the pressure-dependence of Kq and the compliance of the mean pressure, so it is
    // close but not equal: 1 % on the real part, 0.1 % on the imaginary part.
    let m = model(
        actuator(3e-5, 1e-4),
        HydraulicOptions::THESIS,
        RoadInput::flat(),
    );
    let lin = m.linearise(0.0, &m.initial_state_sine()).unwrap();
    let full: Vec<Complex<f64>> = lin
        .eigenvalues
        .iter()
        .copied()
        .filter(|z| z.im > 10.0 && z.im < 40.0)
        .collect();
    assert_eq!(full.len(), 1);
    assert!((full[0].re - reduced[0].re).abs() <= 0.01 * full[0].re.abs());
    assert!((full[0].im - reduced[0].im).abs() <= 0.001 * full[0].im);
}

#[test]
fn leakage_enters_as_the_flow_pressure_coefficient() {
    // Kce = Cp for the mass-conserving leakage (Ql = Cp·P_L), which lowers c_eq.
    let a = HydraulicActuator {
        leakage_coefficient: 3e-11,
        ..actuator(3e-5, 1e-4)
    };
    let g = gamma();
    let d = force_loop_diagnosis(&a, &rig_vehicle(), g).unwrap();
    assert_eq!(d.flow_pressure_coefficient_kce, 3e-11);
    let area = 0.285e-3;
    let expected = area * area / (3e-11 + g * area * d.loop_flow_gain_m3_per_s_per_n);
    assert!((d.equivalent_damping_n_s_per_m - expected).abs() <= 1e-12 * expected);
    // With enough leakage no gain increase can make the damper stiffer than A²/Kce.
    let very_leaky = HydraulicActuator {
        leakage_coefficient: 1e-7,
        ..a
    };
    let d = force_loop_diagnosis(&very_leaky, &rig_vehicle(), g).unwrap();
    assert!(matches!(
        d.gain_factor_to_reach(1.0),
        Err(HydraulicError::UnreachableDamping { .. })
    ));
}

#[test]
fn force_loop_errors() {
    let a = actuator(3e-5, 1e-4);
    for gamma in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            force_loop_diagnosis(&a, &rig_vehicle(), gamma),
            Err(HydraulicError::LoopFactor { .. })
        ));
    }
    let bad = HydraulicActuator {
        bulk_modulus: -1.0,
        ..a
    };
    match force_loop_diagnosis(&bad, &rig_vehicle(), 1.7) {
        Err(HydraulicError::Parameter(e)) => assert_eq!(e.key, "hydraulic.bulk_modulus"),
        other => panic!("{other:?}"),
    }
    let mut v = rig_vehicle();
    v.spring_stiffness = f64::NAN;
    assert!(matches!(
        force_loop_diagnosis(&a, &v, 1.7),
        Err(HydraulicError::Parameter(_))
    ));
    let d = force_loop_diagnosis(&a, &rig_vehicle(), 1.7).unwrap();
    for fraction in [0.0, -0.5, f64::NAN] {
        assert!(d.gain_factor_to_reach(fraction).is_err());
    }
}
