//! Dense kernels of the integrators for small systems (n ≤ [`FIXED_MAX`]), each compiled
//! once per dimension so that every row operation is a loop of known length (unrolled and
//! vectorised), with a general version beyond: the LU solves of the RODAS4 stages, one
//! right-hand side or n of them by rows, and the products of the sensitivity equations.
//! The fixed and general versions do the same operations in the same order, so they agree
//! to the bit (tested).
//!
//! (Index loops throughout: the triangular solves read clearest so.)
//!
//! The hydraulic quarter car has 8 to 10 states; the products with J of its
//! sensitivities (n³ a step) cost several times the step itself when written for any n.

#![allow(clippy::needless_range_loop)]

/// The largest dimension with a fixed-size kernel (the hydraulic model's
/// [`MAX_STATES`](crate::hydraulic::MAX_STATES)).
#[cfg_attr(not(test), allow(dead_code))]
const FIXED_MAX: usize = 18;

/// Call `$f::<N>(args)` for the dimension `$n` when it is 1..=FIXED_MAX, else `$general`.
macro_rules! by_dimension {
    ($n:expr, $f:ident ( $($arg:expr),* ), $general:expr) => {
        match $n {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            6 => $f::<6>($($arg),*),
            7 => $f::<7>($($arg),*),
            8 => $f::<8>($($arg),*),
            9 => $f::<9>($($arg),*),
            10 => $f::<10>($($arg),*),
            11 => $f::<11>($($arg),*),
            12 => $f::<12>($($arg),*),
            13 => $f::<13>($($arg),*),
            14 => $f::<14>($($arg),*),
            15 => $f::<15>($($arg),*),
            16 => $f::<16>($($arg),*),
            17 => $f::<17>($($arg),*),
            18 => $f::<18>($($arg),*),
            _ => $general,
        }
    };
}

/// Solve A y = b in place (b becomes y) from the LU factors of
/// [`lu_factor`](super::rosenbrock::lu_factor) (row-major n × n, unit lower triangle
/// below the diagonal, pivot rows).
pub(crate) fn lu_solve(lu: &[f64], n: usize, pivots: &[usize], b: &mut [f64]) {
    by_dimension!(
        n,
        lu_solve_fixed(lu, pivots, b),
        lu_solve_general(lu, n, pivots, b)
    )
}

fn lu_solve_fixed<const N: usize>(lu: &[f64], pivots: &[usize], b: &mut [f64]) {
    let (rows, _) = lu.as_chunks::<N>();
    let b: &mut [f64; N] = match b.first_chunk_mut::<N>() {
        Some(b) => b,
        None => return,
    };
    for (k, &p) in pivots.iter().enumerate().take(N) {
        if p != k {
            b.swap(k, p);
        }
    }
    for i in 0..N {
        let mut s = 0.0;
        for j in 0..i {
            s += rows[i][j] * b[j];
        }
        b[i] -= s;
    }
    for i in (0..N).rev() {
        let mut s = 0.0;
        for j in i + 1..N {
            s += rows[i][j] * b[j];
        }
        b[i] = (b[i] - s) / rows[i][i];
    }
}

fn lu_solve_general(lu: &[f64], n: usize, pivots: &[usize], b: &mut [f64]) {
    for (k, &p) in pivots.iter().enumerate().take(n) {
        if p != k {
            b.swap(k, p);
        }
    }
    for i in 0..n {
        let mut s = 0.0;
        for j in 0..i {
            s += lu[i * n + j] * b[j];
        }
        b[i] -= s;
    }
    for i in (0..n).rev() {
        let mut s = 0.0;
        for j in i + 1..n {
            s += lu[i * n + j] * b[j];
        }
        b[i] = (b[i] - s) / lu[i * n + i];
    }
}

/// Solve A Y = B in place (B becomes Y) for the row-major n × n B of n right-hand sides,
/// from [`lu_factor`](super::rosenbrock::lu_factor)'s output: the row swaps, then forward
/// and back substitution by whole rows.
pub(crate) fn lu_solve_rows(lu: &[f64], n: usize, pivots: &[usize], b: &mut [f64]) {
    by_dimension!(
        n,
        lu_solve_rows_fixed(lu, pivots, b),
        lu_solve_rows_general(lu, n, pivots, b)
    )
}

fn lu_solve_rows_fixed<const N: usize>(lu: &[f64], pivots: &[usize], b: &mut [f64]) {
    let (rows, _) = lu.as_chunks::<N>();
    let (b, _) = b.as_chunks_mut::<N>();
    if rows.len() < N || b.len() < N {
        return;
    }
    for (k, &p) in pivots.iter().enumerate().take(N) {
        if p != k {
            b.swap(k, p);
        }
    }
    for i in 1..N {
        let (above, rest) = b.split_at_mut(i);
        let row = &mut rest[0];
        for j in 0..i {
            let l = rows[i][j];
            if l != 0.0 {
                for c in 0..N {
                    row[c] -= l * above[j][c];
                }
            }
        }
    }
    for i in (0..N).rev() {
        let (head, below) = b.split_at_mut(i + 1);
        let row = &mut head[i];
        for j in i + 1..N {
            let u = rows[i][j];
            if u != 0.0 {
                for c in 0..N {
                    row[c] -= u * below[j - i - 1][c];
                }
            }
        }
        let d = rows[i][i];
        for v in row.iter_mut() {
            *v /= d;
        }
    }
}

fn lu_solve_rows_general(lu: &[f64], n: usize, pivots: &[usize], b: &mut [f64]) {
    for (k, &p) in pivots.iter().enumerate().take(n) {
        if p != k {
            for c in 0..n {
                b.swap(k * n + c, p * n + c);
            }
        }
    }
    for i in 1..n {
        let (above, rest) = b.split_at_mut(i * n);
        for j in 0..i {
            let l = lu[i * n + j];
            if l != 0.0 {
                for c in 0..n {
                    rest[c] -= l * above[j * n + c];
                }
            }
        }
    }
    for i in (0..n).rev() {
        let (head, below) = b.split_at_mut((i + 1) * n);
        let row = &mut head[i * n..];
        for j in i + 1..n {
            let u = lu[i * n + j];
            if u != 0.0 {
                for c in 0..n {
                    row[c] -= u * below[(j - i - 1) * n + c];
                }
            }
        }
        let d = lu[i * n + i];
        for v in row.iter_mut() {
            *v /= d;
        }
    }
}

/// out ← out + f · J W for row-major n × n J, W and out (the zero entries of J skipped).
pub(crate) fn add_product(out: &mut [f64], f: f64, jacobian: &[f64], w: &[f64], n: usize) {
    by_dimension!(
        n,
        add_product_fixed(out, f, jacobian, w),
        add_product_general(out, f, jacobian, w, n)
    )
}

fn add_product_fixed<const N: usize>(out: &mut [f64], f: f64, jacobian: &[f64], w: &[f64]) {
    let (out, _) = out.as_chunks_mut::<N>();
    let (j, _) = jacobian.as_chunks::<N>();
    let (w, _) = w.as_chunks::<N>();
    for (row, ji) in out.iter_mut().zip(j) {
        for (wk, &jik) in w.iter().zip(ji) {
            if jik != 0.0 {
                let g = f * jik;
                for c in 0..N {
                    row[c] += g * wk[c];
                }
            }
        }
    }
}

fn add_product_general(out: &mut [f64], f: f64, jacobian: &[f64], w: &[f64], n: usize) {
    for i in 0..n {
        for k in 0..n {
            let jik = jacobian[i * n + k];
            if jik != 0.0 {
                let g = f * jik;
                for c in 0..n {
                    out[i * n + c] += g * w[k * n + c];
                }
            }
        }
    }
}

/// Φ ← R(hJ) Φ for row-major n × n J and Φ, with RK4's stability function
/// R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 in Horner form: W = Φ, then for c in 1/4, 1/3, 1/2,
/// 1: W ← Φ + c h J W. `work` holds 2 n² values.
pub(crate) fn rk4_tangent(jacobian: &[f64], h: f64, phi: &mut [f64], work: &mut [f64], n: usize) {
    by_dimension!(
        n,
        rk4_tangent_fixed(jacobian, h, phi, work),
        rk4_tangent_general(jacobian, h, phi, work, n)
    )
}

fn rk4_tangent_general(jacobian: &[f64], h: f64, phi: &mut [f64], work: &mut [f64], n: usize) {
    let (w, next) = work.split_at_mut(n * n);
    w.copy_from_slice(phi);
    for c in [0.25, 1.0 / 3.0, 0.5, 1.0] {
        next[..n * n].copy_from_slice(phi);
        add_product_general(&mut next[..n * n], c * h, jacobian, w, n);
        w.swap_with_slice(&mut next[..n * n]);
    }
    phi.copy_from_slice(w);
}

/// [`rk4_tangent`] for n = N: J's nonzero entries gathered once for the four passes,
/// each row accumulated in a local array. The same operations in the same order as
/// [`rk4_tangent_general`] (the zero entries skipped in both).
fn rk4_tangent_fixed<const N: usize>(jacobian: &[f64], h: f64, phi: &mut [f64], work: &mut [f64]) {
    let (j, _) = jacobian.as_chunks::<N>();
    if j.len() < N {
        return;
    }
    // Row i's nonzero entries are (columns[start[i]..start[i + 1]], values[…]).
    let mut columns = [[0usize; N]; N];
    let mut values = [[0.0f64; N]; N];
    let mut counts = [0usize; N];
    for i in 0..N {
        for k in 0..N {
            if j[i][k] != 0.0 {
                columns[i][counts[i]] = k;
                values[i][counts[i]] = j[i][k];
                counts[i] += 1;
            }
        }
    }
    let (phi, _) = phi.as_chunks_mut::<N>();
    let (work, _) = work.as_chunks_mut::<N>();
    if phi.len() < N || work.len() < 2 * N {
        return;
    }
    let (w, next) = work.split_at_mut(N);
    w.copy_from_slice(&phi[..N]);
    for c in [0.25, 1.0 / 3.0, 0.5, 1.0] {
        let f = c * h;
        for i in 0..N {
            let mut acc = phi[i];
            for m in 0..counts[i] {
                let g = f * values[i][m];
                let wk = &w[columns[i][m]];
                for col in 0..N {
                    acc[col] += g * wk[col];
                }
            }
            next[i] = acc;
        }
        w.swap_with_slice(&mut next[..N]);
    }
    phi[..N].copy_from_slice(w);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reproducible pseudo-random matrix with some zero entries.
    fn matrix(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n * n)
            .map(|i| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let v = ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
                if i % (n + 1) == 0 {
                    v + n as f64
                } else if i % 5 == 3 {
                    0.0
                } else {
                    v
                }
            })
            .collect()
    }

    #[test]
    fn fixed_and_general_kernels_agree_to_the_bit() {
        for n in 1..=FIXED_MAX + 2 {
            let mut lu = matrix(n, 1 + n as u64);
            let mut pivots = vec![0; n];
            assert!(super::super::rosenbrock::lu_factor(&mut lu, n, &mut pivots));
            let b = matrix(n, 100 + n as u64);
            let (mut fixed, mut general) = (b.clone(), b.clone());
            lu_solve_rows(&lu, n, &pivots, &mut fixed);
            lu_solve_rows_general(&lu, n, &pivots, &mut general);
            assert_eq!(fixed, general, "n = {n}");
            let (mut fixed, mut general) = (b[..n].to_vec(), b[..n].to_vec());
            lu_solve(&lu, n, &pivots, &mut fixed);
            lu_solve_general(&lu, n, &pivots, &mut general);
            assert_eq!(fixed, general, "n = {n}");
            let j = matrix(n, 200 + n as u64);
            let (mut fixed, mut general) = (b.clone(), b.clone());
            add_product(&mut fixed, 0.3, &j, &b, n);
            add_product_general(&mut general, 0.3, &j, &b, n);
            assert_eq!(fixed, general, "n = {n}");
            let (mut fixed, mut general) = (b.clone(), b.clone());
            let mut work = vec![0.0; 2 * n * n];
            rk4_tangent(&j, 1e-3, &mut fixed, &mut work, n);
            rk4_tangent_general(&j, 1e-3, &mut general, &mut work, n);
            assert_eq!(fixed, general, "n = {n}");
        }
    }

    #[test]
    fn solves_leave_residuals_at_rounding_level() {
        // A is diagonally dominant (diagonal n ± 1/2, the other entries within ±1/2), so
        // ‖A⁻¹‖ ≤ 2 and a backward-stable solve leaves a residual of a few n ε ‖A‖ ‖Y‖.
        for n in [3, 8, 12, 20] {
            let a = matrix(n, 7 + n as u64);
            let mut lu = a.clone();
            let mut pivots = vec![0; n];
            assert!(super::super::rosenbrock::lu_factor(&mut lu, n, &mut pivots));
            let b = matrix(n, 9 + n as u64);
            let mut y = b.clone();
            lu_solve_rows(&lu, n, &pivots, &mut y);
            for i in 0..n {
                for c in 0..n {
                    let r: f64 =
                        (0..n).map(|k| a[i * n + k] * y[k * n + c]).sum::<f64>() - b[i * n + c];
                    assert!(r.abs() < 1e-13, "n = {n}: residual {r:e}");
                }
            }
        }
    }

    #[test]
    fn rk4_tangent_is_the_stability_polynomial() {
        // For a diagonal J the polynomial acts entry by entry: R(h λ) on the diagonal.
        let n = 4;
        let lambdas = [-1.0, -20.0, 0.5, -300.0];
        let mut j = vec![0.0; n * n];
        for (i, l) in lambdas.iter().enumerate() {
            j[i * n + i] = *l;
        }
        let h = 1e-3;
        let mut phi = vec![0.0; n * n];
        for i in 0..n {
            phi[i * n + i] = 1.0;
        }
        let mut work = vec![0.0; 2 * n * n];
        rk4_tangent(&j, h, &mut phi, &mut work, n);
        for (i, l) in lambdas.iter().enumerate() {
            let z = h * l;
            let r = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
            assert!(
                (phi[i * n + i] - r).abs() < 1e-15,
                "{} vs {r}",
                phi[i * n + i]
            );
        }
    }
}
