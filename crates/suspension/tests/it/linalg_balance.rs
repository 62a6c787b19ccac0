//! Diagonal balancing (`linalg::balance`, Parlett & Reinsch 1969) and the balanced
//! eigenvalues: an exact similarity, a smaller norm, and a known spectrum recovered from
//! a matrix scaled like the hydraulic Jacobian (pressures against displacements).

use suspension::linalg::{balance, balanced_eigenvalues};
use suspension::random::Rng;
use suspension::{Complex, DMatrix};

fn one_norm(a: &DMatrix<f64>) -> f64 {
    (0..a.ncols())
        .map(|j| a.column(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Per-state scales spanning twelve decades, as pressures (1e6 Pa) against displacements
/// (1e−3 m) and velocities.
const SCALES: [f64; 9] = [1e6, 1e6, 1e-3, 1e-2, 1e-1, 1.0, 1e-3, 1e2, 1e-6];

/// A random 9×9 with a well-scaled core, then scaled as S M S⁻¹ with S = diag(SCALES).
fn badly_scaled(seed: u64) -> DMatrix<f64> {
    let mut rng = Rng::new(seed);
    let core = DMatrix::from_fn(9, 9, |_, _| 2.0 * rng.uniform() - 1.0);
    DMatrix::from_fn(9, 9, |i, j| SCALES[i] * core[(i, j)] / SCALES[j])
}

#[test]
fn balancing_is_an_exact_diagonal_similarity_that_shrinks_the_norm() {
    for seed in 1..20 {
        let a = badly_scaled(seed);
        let (b, d) = balance(&a);
        for (i, &di) in d.iter().enumerate() {
            // Powers of two: the scaling adds no rounding error.
            assert_eq!(di.log2().fract(), 0.0, "d[{i}] = {di}");
            for (j, &dj) in d.iter().enumerate() {
                assert_eq!(b[(i, j)], a[(i, j)] * dj / di, "({i}, {j})");
            }
        }
        // The core has norm ≤ 9; scaled, the norm is ~1e12. Balancing must bring it back
        // within a few times the core's (the powers of two leave a factor ≤ 2 per state).
        assert!(one_norm(&a) > 1e9);
        assert!(one_norm(&b) < 1e3, "{}", one_norm(&b));
    }
    // Non-finite input is returned unchanged; zero rows/columns are left alone.
    let mut bad = DMatrix::<f64>::identity(3, 3);
    bad[(0, 1)] = f64::NAN;
    let (b, d) = balance(&bad);
    assert!(b[(0, 1)].is_nan());
    assert_eq!(d, vec![1.0; 3]);
    let zero = DMatrix::<f64>::zeros(4, 4);
    assert_eq!(balance(&zero).1, vec![1.0; 4]);
}

#[test]
fn a_known_spectrum_is_recovered_from_a_badly_scaled_similarity() {
    // T is quasi-triangular with known eigenvalues; A = S Q T Qᵀ S⁻¹ with Q orthogonal
    // (the Q of a random matrix's QR) and S = diag(SCALES). The balanced eigenvalues
    // match to 1e−10 of the largest |λ|: the backward error ε‖B‖ (‖B‖ ≈ ‖T‖ ≈ 1e3) times
    // the eigenvalues' condition (the random Q keeps it near 1; a few hundred at worst).
    let known = [
        Complex::new(-128.0, 0.0),
        Complex::new(-30.0, 930.0),
        Complex::new(-30.0, -930.0),
        Complex::new(-19.5, 0.0),
        Complex::new(-4.0, 21.0),
        Complex::new(-4.0, -21.0),
        Complex::new(-2.75, 0.0),
        Complex::new(-0.5, 0.0),
        Complex::new(0.0, 0.0),
    ];
    let mut t = DMatrix::<f64>::zeros(9, 9);
    let mut i = 0;
    while i < 9 {
        let z = known[i];
        if z.im != 0.0 {
            // [[re, im], [−im, re]] has eigenvalues re ± i·im.
            t[(i, i)] = z.re;
            t[(i + 1, i + 1)] = z.re;
            t[(i, i + 1)] = z.im;
            t[(i + 1, i)] = -z.im;
            i += 2;
        } else {
            t[(i, i)] = z.re;
            i += 1;
        }
    }
    let mut rng = Rng::new(7);
    for r in 0..9 {
        for c in 0..9 {
            if c > r + 1 {
                t[(r, c)] = 20.0 * rng.uniform() - 10.0;
            }
        }
    }
    let q = DMatrix::from_fn(9, 9, |_, _| 2.0 * rng.uniform() - 1.0)
        .qr()
        .q();
    let core = &q * &t * q.transpose();
    let a = DMatrix::from_fn(9, 9, |r, c| SCALES[r] * core[(r, c)] / SCALES[c]);
    let mut computed = balanced_eigenvalues(&a).unwrap();
    let mut expected = known.to_vec();
    let key = |z: &Complex<f64>| (z.re, z.im);
    computed.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
    expected.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
    for (c, e) in computed.iter().zip(&expected) {
        assert!((c - e).norm() < 1e-10 * 931.0, "{c} against {e}");
    }
}
