//! The thesis's printed values and errata (docs/model.md sections 1.3–1.5).

use suspension::lqr::thesis::{self, ThesisValues, ERRATA};

#[test]
fn rounded_matrices_of_eq_4_2() {
    let a = thesis::rounded_state_matrix();
    let b = thesis::rounded_input_matrix();
    assert_eq!(a[(2, 0)], -2.64e3);
    assert_eq!(a[(0, 2)], 1.0);
    assert_eq!(a[(1, 3)], 1.0);
    assert_eq!(a.iter().filter(|v| **v != 0.0).count(), 3);
    assert_eq!(b.as_slice(), &[0.0, 0.0, -0.084, 0.0138]);
    // They are the exact entries rounded: −λ/M1 = −2647, −1/M1 = −0.0840, 1/M2 = 0.01383.
    let rig = suspension::quarter_car::QuarterCar::THESIS_RIG;
    assert!((rig.state_matrix()[(2, 0)] - a[(2, 0)]).abs() / 2.64e3 < 5e-3);
    assert!((rig.input_matrix()[(2, 0)] - b[(2, 0)]).abs() < 5e-4);
    assert!((rig.input_matrix()[(3, 0)] - b[(3, 0)]).abs() < 5e-5);
}

#[test]
fn printed_values_are_collected() {
    let t = ThesisValues::PRINTED;
    assert_eq!(t.standard_gain, thesis::STANDARD_GAIN);
    assert_eq!(t.sub_optimal_body_acceleration_gain, -54.08);
    assert_eq!(t.sub_optimal_relative_velocity_gain, 877.7);
    assert_eq!(t.sub_optimal_body_velocity_gain, -1_562.5);
    assert_eq!(t.five_signal_relative_velocity_gain, 2_440.0);
    assert_eq!(t.five_signal_axle_velocity_gain, -1_563.0);
    assert_eq!(t.five_signal_axle_acceleration_gain, -5.325);
    assert_eq!(t.frequency_shaped_coefficients[0], 11.90);
    assert_eq!(t.frequency_shaped_gain[4], -1.265e5);
    assert_eq!(t.frequency_shaped_control_weight, 1e-7);
}

#[test]
fn errata_are_explained() {
    let ids: Vec<&str> = ERRATA.iter().map(|e| e.id).collect();
    for id in [
        "five-signal-kb",
        "frequency-shaped-gain",
        "frequency-shaped-coefficients",
        "frequency-shaped-whole-force",
    ] {
        assert!(ids.contains(&id), "missing erratum {id}");
    }
    let mut unique = ids.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), ids.len(), "erratum ids are unique");
    for e in ERRATA {
        assert!(!e.summary.is_empty() && !e.explanation.is_empty() && !e.equations.is_empty());
    }
    let kb = ERRATA.iter().find(|e| e.id == "five-signal-kb").unwrap();
    assert!(kb.explanation.contains("−7.145"));
}
