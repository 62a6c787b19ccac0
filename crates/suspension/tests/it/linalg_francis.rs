//! The eigenvalue-only Francis QR iteration (`linalg::francis`), which the CARE solver's
//! closed-loop check uses from 9 states: against eigenvalues known by construction, against
//! faer's routine, and through the trace identities.

use crate::support::Rng;
use suspension::linalg::{self, francis};
use suspension::{Complex, DMatrix};

/// The largest distance from an eigenvalue of `found` to the nearest unused one of
/// `expected` (a greedy matching of the two multisets; equal lengths required).
fn matching_distance(found: &[Complex<f64>], expected: &[Complex<f64>]) -> f64 {
    assert_eq!(found.len(), expected.len());
    let mut used = vec![false; expected.len()];
    let mut worst = 0.0_f64;
    for z in found {
        let (k, d) = expected
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, e)| (k, (z - e).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        used[k] = true;
        worst = worst.max(d);
    }
    worst
}

/// An orthogonal matrix: the Q factor of a random square matrix.
fn random_orthogonal(rng: &mut Rng, n: usize) -> DMatrix<f64> {
    rng.matrix(n, n).qr().q()
}

#[test]
fn known_eigenvalues_survive_an_orthogonal_similarity() {
    // A = Q D Qᵀ with D block diagonal (pairs a ± jb as [[a, b], [−b, a]], then reals):
    // A is normal, so every eigenvalue is perfectly conditioned and a backward-stable
    // method finds it within a small multiple of n ε ‖A‖.
    let mut rng = Rng::new(2026);
    for n in [1usize, 2, 3, 4, 9, 14, 15, 24, 33] {
        let mut d = DMatrix::zeros(n, n);
        let mut expected = Vec::new();
        let mut i = 0;
        while i < n {
            let a = rng.uniform_in(-50.0, 5.0);
            if i + 1 < n && i % 3 != 2 {
                let b = rng.uniform_in(0.5, 80.0);
                d[(i, i)] = a;
                d[(i + 1, i + 1)] = a;
                d[(i, i + 1)] = b;
                d[(i + 1, i)] = -b;
                expected.push(Complex::new(a, b));
                expected.push(Complex::new(a, -b));
                i += 2;
            } else {
                d[(i, i)] = a;
                expected.push(Complex::new(a, 0.0));
                i += 1;
            }
        }
        let q = random_orthogonal(&mut rng, n);
        let a = &q * &d * q.transpose();
        let found = francis::eigenvalues(&a).unwrap();
        let tolerance = 50.0 * n as f64 * f64::EPSILON * a.norm();
        let distance = matching_distance(&found, &expected);
        assert!(
            distance <= tolerance,
            "n = {n}: {distance:e} > {tolerance:e}"
        );
    }
}

#[test]
fn random_matrices_agree_with_faer_and_the_traces() {
    // Non-normal matrices: eigenvalue condition numbers of random Gaussian matrices are
    // moderate (≲ 1e3 at these sizes), so both backward-stable routines agree to about
    // 1e3 ε ‖A‖; Σλ = tr A and Σλ² = tr A² hold to rounding whatever the conditioning.
    let mut rng = Rng::new(7);
    for n in [3usize, 8, 9, 12, 14, 20, 28, 40] {
        for _ in 0..4 {
            let a = rng.matrix(n, n) * 10.0;
            let found = francis::eigenvalues(&a).unwrap();
            let reference = linalg::eigenvalues(&a).unwrap();
            let scale = a.norm();
            let distance = matching_distance(&found, &reference);
            assert!(distance <= 1e-10 * scale, "n = {n}: {distance:e}");
            let sum: Complex<f64> = found.iter().sum();
            let sum_sq: Complex<f64> = found.iter().map(|z| z * z).sum();
            let trace_sq = (&a * &a).trace();
            assert!((sum.re - a.trace()).abs() <= 100.0 * n as f64 * f64::EPSILON * scale);
            assert!(sum.im.abs() <= 100.0 * n as f64 * f64::EPSILON * scale);
            assert!((sum_sq.re - trace_sq).abs() <= 1e3 * n as f64 * f64::EPSILON * scale * scale);
            // Complex eigenvalues come in exact conjugate pairs.
            for z in &found {
                assert!(found.iter().any(|w| w.re == z.re && w.im == -z.im));
            }
        }
    }
}

#[test]
fn degenerate_and_invalid_input() {
    assert_eq!(francis::eigenvalues(&DMatrix::zeros(0, 0)), Some(vec![]));
    assert_eq!(
        francis::eigenvalues(&DMatrix::zeros(5, 5)),
        Some(vec![Complex::new(0.0, 0.0); 5])
    );
    assert_eq!(
        francis::eigenvalues(&DMatrix::from_element(1, 1, -3.5)),
        Some(vec![Complex::new(-3.5, 0.0)])
    );
    // A Jordan block: the defective eigenvalue 2 (multiplicity 12) is found to the
    // ε^(1/12) accuracy its conditioning allows.
    let n = 12;
    let jordan = DMatrix::from_fn(n, n, |i, j| match j as isize - i as isize {
        0 => 2.0,
        1 => 1.0,
        _ => 0.0,
    });
    for z in francis::eigenvalues(&jordan).unwrap() {
        assert!((z - Complex::new(2.0, 0.0)).norm() < 0.1, "{z}");
    }
    let mut bad = DMatrix::identity(10, 10);
    bad[(3, 4)] = f64::NAN;
    assert!(francis::eigenvalues(&bad).is_none());
    bad[(3, 4)] = f64::INFINITY;
    assert!(francis::eigenvalues(&bad).is_none());
    assert!(francis::eigenvalues(&DMatrix::zeros(3, 4)).is_none());
}

#[test]
fn the_care_reports_the_closed_loop_poles_of_its_gain() {
    // The half and full car's CAREs (12 and 14 states) take their closed-loop check from
    // the Francis iteration: the reported poles are faer's eigenvalues of A − BK to
    // rounding (the loop is well conditioned: ~1e−12 of its norm).
    use suspension::params::Study;
    use suspension::riccati::{solve_care, CareOptions};
    use suspension::vehicle::{design::cost_weights, model::CarModel, VehicleModel};
    let study = Study::PASSENGER_CAR;
    for kind in [VehicleModel::Half, VehicleModel::Full] {
        let model = CarModel::of_kind(&study.car, kind);
        let (q, r) = cost_weights(&study, &model);
        let (a, b) = (model.state_matrix(), model.input_matrix());
        let s = solve_care(&a, &b, &q, &r, &CareOptions::default()).unwrap();
        let ac = &a - &b * &s.gain;
        let reference = linalg::eigenvalues(&ac).unwrap();
        let poles = &s.diagnostics.closed_loop_poles;
        assert_eq!(poles.len(), 2 * model.coordinates());
        assert!(matching_distance(poles, &reference) <= 1e-12 * ac.norm());
        assert!(poles.iter().all(|p| p.re < 0.0));
        // Sorted by real part, as every pole list of the solver.
        assert!(poles.windows(2).all(|w| w[0].re <= w[1].re));
    }
}
