//! Matrix exponential and exact discretisation against closed forms.

use suspension::linalg::expm::{expm, Discretisation};
use suspension::DMatrix;

#[test]
fn exponential_of_a_rotation_generator_is_a_rotation() {
    // exp([[0, w], [−w, 0]] t) = [[cos wt, sin wt], [−sin wt, cos wt]]; Padé with scaling
    // and squaring is accurate to a few ulps times the number of squarings.
    for wt in [1e-3, 0.5, 3.0, 40.0] {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, wt, -wt, 0.0]);
        let e = expm(&a).unwrap();
        let (s, c) = wt.sin_cos();
        let expected = DMatrix::from_row_slice(2, 2, &[c, s, -s, c]);
        assert!((e - expected).amax() < 1e-13 * wt.max(1.0), "{wt}");
    }
}

#[test]
fn scalar_discretisation_matches_the_closed_forms() {
    // Φ = e^{ah}, Γ0 = (e^{ah} − 1)/a · b, Γ1 = (e^{ah} − 1 − ah)/(a² h) · b.
    for (a, h) in [(-3.0_f64, 0.01), (-120.0, 1e-3), (2.0, 0.5), (-1e-3, 1.0)] {
        let b = 1.7;
        let d = Discretisation::new(
            &DMatrix::from_element(1, 1, a),
            &DMatrix::from_element(1, 1, b),
            h,
        )
        .unwrap();
        let e = (a * h).exp();
        let em1 = (a * h).exp_m1();
        let g0 = em1 / a * b;
        // e^{ah} − 1 − ah by its series when ah is small, to avoid cancellation.
        let x = a * h;
        let rest = if x.abs() < 1e-2 {
            x * x / 2.0 * (1.0 + x / 3.0 + x * x / 12.0 + x * x * x / 60.0)
        } else {
            em1 - x
        };
        let g1 = rest / (a * a * h) * b;
        assert!((d.transition[(0, 0)] / e - 1.0).abs() < 1e-14, "Φ {a} {h}");
        assert!(
            (d.hold_input[(0, 0)] / g0 - 1.0).abs() < 1e-13,
            "Γ0 {a} {h}"
        );
        assert!(
            (d.ramp_input[(0, 0)] / g1 - 1.0).abs() < 1e-12,
            "Γ1 {a} {h}"
        );
    }
}

#[test]
fn bad_inputs_are_errors() {
    let a = DMatrix::from_element(2, 2, 1.0);
    let b = DMatrix::from_element(2, 1, 1.0);
    assert!(Discretisation::new(&a, &b, 0.0).is_err());
    assert!(Discretisation::new(&a, &b, f64::NAN).is_err());
    assert!(Discretisation::new(&a, &DMatrix::from_element(3, 1, 1.0), 0.1).is_err());
    let mut bad = a.clone();
    bad[(0, 1)] = f64::INFINITY;
    assert!(Discretisation::new(&bad, &b, 0.1).is_err());
    assert!(expm(&DMatrix::from_element(1, 1, 1e6)).is_none());
}
