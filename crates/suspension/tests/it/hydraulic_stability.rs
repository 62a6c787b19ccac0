//! Small-signal stability of the rig at rest (`HydraulicModel::rest_stability`): the
//! grouping into modes against hand-made eigenvalues, the preset's lock-up pair, the drive
//! filter that destabilises the hydraulic mode (against the closed-form relative
//! hydraulic frequency), the growth rate against a nonlinear simulation from a small
//! perturbation, and the leakage that restores stability.

use crate::support::hydraulic::{actuator, model, rig_vehicle};
use suspension::hydraulic::{
    classify, force_loop_diagnosis, HydraulicModel, HydraulicOptions, Linearisation, RoadInput,
    StabilityVerdict, StateLayout,
};
use suspension::ode::{rk4_step, Rk4Workspace};
use suspension::{Complex, DMatrix};

/// The rig (Csp·Kf = 3e−9, sub-optimal law) with a drive filter of `cutoff_hz` and a
/// piston leakage of `leakage` (m³/s/Pa).
fn rig(cutoff_hz: Option<f64>, leakage: f64) -> HydraulicModel {
    let options = HydraulicOptions {
        drive_filter_cutoff_hz: cutoff_hz,
        ..HydraulicOptions::THESIS
    };
    let mut a = actuator(3e-5, 1e-4);
    a.leakage_coefficient = leakage;
    model(a, options, RoadInput::flat())
}

/// A linearisation carrying only the given eigenvalues (the rest of it is not read by
/// `classify`).
fn with_eigenvalues(eigenvalues: Vec<Complex<f64>>) -> Linearisation {
    let fastest = eigenvalues.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let max_re = eigenvalues
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    Linearisation {
        time_s: 0.0,
        state: vec![0.0; eigenvalues.len()],
        state_matrix: DMatrix::zeros(eigenvalues.len(), eigenvalues.len()),
        eigenvalues,
        stiffness_ratio: None,
        fastest_eigenvalue_magnitude: fastest,
        max_real_part: max_re,
    }
}

#[test]
fn modes_group_pairs_and_order_least_damped_first() {
    // λ = −ζω ± iω sqrt(1 − ζ²) has natural frequency ω and damping ratio ζ exactly (to
    // rounding of the products: 1e−14 relative).
    let two_pi = 2.0 * std::f64::consts::PI;
    let pair = |zeta: f64, omega: f64| {
        let im = omega * (1.0 - zeta * zeta).sqrt();
        [
            Complex::new(-zeta * omega, -im),
            Complex::new(-zeta * omega, im),
        ]
    };
    let mut eig = Vec::new();
    eig.extend(pair(0.3, 100.0));
    eig.extend(pair(0.05, 20.0));
    eig.push(Complex::new(-7.0, 0.0));
    eig.push(Complex::new(1e-12, 0.0)); // neutral: within 1e−9 · 100 /s
    let s = classify(with_eigenvalues(eig.clone()));
    assert_eq!(s.verdict, StabilityVerdict::Neutral);
    assert_eq!(s.modes.len(), 4, "{:?}", s.modes);
    assert!(s.modes[0].neutral);
    let light = &s.modes[1];
    assert!((light.damping_ratio - 0.05).abs() < 1e-14, "{light:?}");
    assert!((light.natural_frequency_hz - 20.0 / two_pi).abs() < 1e-13);
    assert!(light.eigenvalue.im > 0.0);
    assert!((s.modes[2].damping_ratio - 0.3).abs() < 1e-14);
    assert_eq!(s.modes[3].damping_ratio, 1.0);
    assert_eq!(s.modes[3].damped_frequency_hz, 0.0);
    assert_eq!(s.least_damped(), Some(light));
    assert!(s.modes.iter().all(|m| m.doubling_time_s().is_none()));

    // One growing pair: unstable, listed first, with its doubling time ln 2 / Re λ.
    eig.extend([Complex::new(2.0, -50.0), Complex::new(2.0, 50.0)]);
    let s = classify(with_eigenvalues(eig));
    assert_eq!(s.verdict, StabilityVerdict::Unstable);
    assert!(s.modes[0].is_growing());
    assert_eq!(s.growing_modes().count(), 1);
    let doubling = s.modes[0].doubling_time_s().unwrap();
    assert!((doubling - std::f64::consts::LN_2 / 2.0).abs() < 1e-15);
    assert!(s.modes[0].damping_ratio < 0.0);

    let s = classify(with_eigenvalues(vec![Complex::new(-1.0, 0.0)]));
    assert_eq!(s.verdict, StabilityVerdict::Stable);
}

#[test]
fn the_preset_rig_at_rest_has_the_lock_up_pair_and_one_neutral_mode() {
    // docs/model.md section 3.6: the lock-up poles −4.00 ± 20.96j (3.40 Hz, ζ = 0.188) are the
    // least damped; the mean chamber pressure of the closed, leak-free valve is neutral.
    let s = rig(None, 0.0).rest_stability().unwrap();
    assert_eq!(s.verdict, StabilityVerdict::Neutral);
    assert_eq!(s.modes.iter().filter(|m| m.neutral).count(), 1);
    let lock_up = s.least_damped().unwrap();
    assert!(
        (lock_up.eigenvalue.re - -4.00).abs() <= 0.005,
        "{lock_up:?}"
    );
    assert!(
        (lock_up.eigenvalue.im - 20.96).abs() <= 0.005,
        "{lock_up:?}"
    );
    let zeta = 4.00 / (4.00f64.hypot(20.96));
    assert!((lock_up.damping_ratio - zeta).abs() < 5e-4);
    // The same eigenvalues as `linearise` at null: the modes are a regrouping, not a
    // second computation.
    assert_eq!(s.linearisation.eigenvalues.len(), 8);
}

#[test]
fn a_drive_filter_destabilises_the_hydraulic_mode_without_leakage() {
    // With the 30 Hz third-order Butterworth in the drive, the phase lag at the hydraulic
    // resonance makes the loop's damping of that mode negative. The growing pair sits
    // near the closed-form frequency of the two masses on the oil column,
    // sqrt(k_h (1/M1 + 1/M2))/2π = 109.9 Hz (the pair is shifted a little by the loop:
    // within 5 %).
    let m = rig(Some(30.0), 0.0);
    let s = m.rest_stability().unwrap();
    assert_eq!(s.verdict, StabilityVerdict::Unstable);
    let growing: Vec<_> = s.growing_modes().collect();
    assert_eq!(growing.len(), 1, "{:?}", s.modes);
    let law = m.desired_force().loop_factor(&rig_vehicle());
    let closed_form = force_loop_diagnosis(m.actuator(), &rig_vehicle(), law)
        .unwrap()
        .hydraulic_natural_frequency_relative_hz;
    let f = growing[0].natural_frequency_hz;
    assert!(
        (f / closed_form - 1.0).abs() < 0.05,
        "{f} Hz against {closed_form} Hz"
    );
    assert!(growing[0].growth_rate_per_s > 1.0, "{:?}", growing[0]);
}

#[test]
fn the_growth_rate_matches_a_simulation_from_a_small_perturbation() {
    // A second route to Re λ: the nonlinear model from null with 1 Pa more in chamber y
    // and 1 Pa less in z. The growing mode dominates after a few of its time constants
    // (the others decay or stay at the 1 Pa level), so ln(max |Py − Pz| over the window
    // ending at 1.0 s / the same at 0.5 s) / 0.5 s is the growth rate. The amplitude stays
    // below 1e5 Pa, where the model is linear to 1e−2 (the drops across the edges are
    // 5 MPa). Window maxima of an oscillation sampled every 10 µs can fall up to half a
    // period (4.7 ms) apart between the two windows: ±0.5 % of the 0.5 s span at the
    // rate's scale; 2 % covers it with the residue of the other modes.
    let mut m = rig(Some(30.0), 0.0);
    let s = m.rest_stability().unwrap();
    let rate = s.growing_modes().next().unwrap().growth_rate_per_s;
    assert!(rate > 5.0 && rate < 20.0, "{rate}");

    let mut x = m.initial_state_sine();
    x[StateLayout::PY] += 1.0;
    x[StateLayout::PZ] -= 1.0;
    let h = 1e-5;
    let mut work = Rk4Workspace::new(x.len());
    let mut t = 0.0;
    let (mut first, mut second) = (0.0f64, 0.0f64);
    for step in 0..100_000 {
        rk4_step(&mut m, t, &mut x, h, &mut work).unwrap();
        t = (step + 1) as f64 * h;
        let dp = (x[StateLayout::PY] - x[StateLayout::PZ]).abs();
        if (0.45..=0.5).contains(&t) {
            first = first.max(dp);
        }
        if (0.95..=1.0).contains(&t) {
            second = second.max(dp);
        }
    }
    assert!(second < 1e5, "left the linear range: {second} Pa");
    let measured = (second / first).ln() / 0.5;
    assert!(
        (measured / rate - 1.0).abs() < 0.02,
        "simulated {measured} /s, eigenvalue {rate} /s"
    );
}

#[test]
fn a_little_leakage_stabilises_the_10_hz_filter() {
    // The thesis (section 4.2.2) found the 10 Hz drive filter negligible. Without leakage
    // the hydraulic mode grows very slowly (Re λ ≈ 0.07 /s, doubling in about 10 s);
    // a piston leakage of 1e−12 m³/s/Pa (6 mL/min at 1 MPa) damps it. The mean-pressure
    // mode stays neutral (the leakage runs between the chambers).
    let bare = rig(Some(10.0), 0.0).rest_stability().unwrap();
    assert_eq!(bare.verdict, StabilityVerdict::Unstable);
    let slow = bare.growing_modes().next().unwrap();
    assert!(slow.growth_rate_per_s < 1.0, "{slow:?}");
    assert!(slow.doubling_time_s().unwrap() > 1.0);
    let leaky = rig(Some(10.0), 1e-12).rest_stability().unwrap();
    assert_eq!(
        leaky.verdict,
        StabilityVerdict::Neutral,
        "{:?}",
        leaky.modes
    );
    assert_eq!(leaky.growing_modes().count(), 0);
}

#[test]
fn the_eigenvalues_of_a_nine_state_jacobian_match_a_50_digit_reference() {
    // The rig with a 5 ms valve lag (9 states). Its Jacobian couples Pa to m through
    // entries near 1e10; unbalanced, the eigenvalue routine put the hydraulic pair at
    // −32.0 ± 688i /s. The reference is mpmath's `eig` at 50 digits of this Jacobian
    // (printed exactly, shortest round-trip), which numpy's balanced LAPACK dgeev matches
    // to 1e−13. Tolerance: 1e−10 of max|λ| (the balanced backward error is ~1e−13).
    let options = HydraulicOptions {
        valve_time_constant_s: 0.005,
        ..HydraulicOptions::THESIS
    };
    let m = model(actuator(3e-5, 1e-4), options, RoadInput::flat());
    let s = m.rest_stability().unwrap();
    let reference = [
        (-128.157_445_590_837_23, 0.0),
        (-30.593_535_106_025_865, -931.445_942_320_834_2),
        (-30.593_535_106_025_865, 931.445_942_320_834_2),
        (-19.486_814_489_315_85, 0.0),
        (-3.943_117_551_804_792_5, -21.352_871_737_121_244),
        (-3.943_117_551_804_792_5, 21.352_871_737_121_244),
        (-2.769_419_572_045_655_4, 0.0),
        (-0.513_015_032_139_945_6, 0.0),
        (0.0, 0.0),
    ];
    let eigenvalues = &s.linearisation.eigenvalues;
    assert_eq!(eigenvalues.len(), reference.len());
    for (re, im) in reference {
        let z = Complex::new(re, im);
        let nearest = eigenvalues
            .iter()
            .map(|e| (e - z).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-10 * 931.45,
            "{z}: nearest computed at {nearest}"
        );
    }
    assert_eq!(s.verdict, StabilityVerdict::Neutral);
}
