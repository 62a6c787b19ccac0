//! Eigenvalues only, by Householder reduction to Hessenberg form and the implicit
//! double-shift QR iteration of Francis (1961/62), as in EISPACK's `orthes` and `hqr`
//! (Wilkinson & Reinsch 1971, Handbook for Automatic Computation II, contributions II/13
//! and II/14; Golub & Van Loan 2013, Algorithms 7.4.2 and 7.5.1).
//!
//! The reduction is [`crate::linalg::hessenberg`]'s, shared with the frequency responses.
//!
//! Neither the Schur vectors nor the parts of the quasi-triangular form outside the
//! active window are updated, which is what makes it cheaper than a Schur decomposition
//! (the 14 × 14 closed loop of the full car's CARE: half the time of faer's eigenvalue
//! routine, a third less than nalgebra's Schur form). The method is backward stable as any QR algorithm: the computed
//! eigenvalues are exact for a matrix within a small multiple of ε‖A‖ of A.

use nalgebra::{Complex, DMatrix};

/// Iterations allowed per eigenvalue before the iteration is declared stalled
/// (EISPACK's limit; exceptional shifts at 10 and 20).
const ITERATIONS_PER_EIGENVALUE: usize = 30;

/// The eigenvalues of the square matrix `a` (in the order in which they deflate), or
/// `None` when an entry is not finite, the iteration stalls, or a result is not finite.
pub fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let n = a.nrows();
    let mut h = row_major(a)?;
    crate::linalg::hessenberg::reduce_in_place(&mut h, n, |_, _| {});
    let ev = hessenberg_qr(&mut h, n)?;
    ev.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(ev)
}

/// A row-major copy of a finite square matrix (the QR sweeps' row updates are then
/// contiguous), or `None`.
fn row_major(a: &DMatrix<f64>) -> Option<Vec<f64>> {
    let n = a.nrows();
    if a.ncols() != n || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut h = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            h[i * n + j] = a[(i, j)];
        }
    }
    Some(h)
}

/// The eigenvalues of the upper Hessenberg `h` (row-major, destroyed) by the implicit
/// double-shift QR iteration on the active window only.
fn hessenberg_qr(h: &mut [f64], n: usize) -> Option<Vec<Complex<f64>>> {
    let at = |i: usize, j: usize| i * n + j;
    let eps = f64::EPSILON;
    let mut out = Vec::with_capacity(n);
    // Reference for a zero diagonal in the deflation test: the 1-norm of the entries.
    let norm: f64 = h.iter().map(|v| v.abs()).sum();
    if norm == 0.0 {
        out.resize(n, Complex::new(0.0, 0.0));
        return Some(out);
    }
    // Accumulated exceptional shifts (subtracted from the diagonal).
    let mut shift = 0.0;
    let mut iterations = 0;
    let mut nn = n;
    while nn > 0 {
        let last = nn - 1;
        // The active window is l..=last: find the lowest negligible subdiagonal entry.
        let mut l = last;
        while l > 0 {
            let mut s = h[at(l - 1, l - 1)].abs() + h[at(l, l)].abs();
            if s == 0.0 {
                s = norm;
            }
            if h[at(l, l - 1)].abs() <= eps * s {
                h[at(l, l - 1)] = 0.0;
                break;
            }
            l -= 1;
        }
        let x = h[at(last, last)];
        if l == last {
            out.push(Complex::new(x + shift, 0.0));
            nn -= 1;
            iterations = 0;
            continue;
        }
        let y = h[at(last - 1, last - 1)];
        let w = h[at(last, last - 1)] * h[at(last - 1, last)];
        if l == last - 1 {
            // A 2 × 2 block [[y, ·], [·, x]]: its two eigenvalues.
            let p = 0.5 * (y - x);
            let q = p * p + w;
            let z = q.abs().sqrt();
            let base = x + shift;
            if q >= 0.0 {
                let z = p + z.copysign(p);
                let first = base + z;
                let second = if z != 0.0 { base - w / z } else { first };
                out.push(Complex::new(first, 0.0));
                out.push(Complex::new(second, 0.0));
            } else {
                out.push(Complex::new(base + p, z));
                out.push(Complex::new(base + p, -z));
            }
            nn -= 2;
            iterations = 0;
            continue;
        }
        if iterations == ITERATIONS_PER_EIGENVALUE {
            return None;
        }
        let (mut x, mut y, mut w) = (x, y, w);
        if iterations == 10 || iterations == 20 {
            // Exceptional shift (EISPACK): break a cycle of the standard shifts.
            shift += x;
            for i in 0..=last {
                h[at(i, i)] -= x;
            }
            let s = h[at(last, last - 1)].abs() + h[at(last - 1, last - 2)].abs();
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
        }
        iterations += 1;
        // Look for two consecutive small subdiagonal entries: the double step starts at m.
        let mut m = last - 2;
        let (mut p, mut q, mut r);
        loop {
            let z = h[at(m, m)];
            let rr = x - z;
            let ss = y - z;
            p = (rr * ss - w) / h[at(m + 1, m)] + h[at(m, m + 1)];
            q = h[at(m + 1, m + 1)] - z - rr - ss;
            r = h[at(m + 2, m + 1)];
            let s = p.abs() + q.abs() + r.abs();
            p /= s;
            q /= s;
            r /= s;
            if m == l {
                break;
            }
            let u = h[at(m, m - 1)].abs() * (q.abs() + r.abs());
            let v = p.abs() * (h[at(m - 1, m - 1)].abs() + z.abs() + h[at(m + 1, m + 1)].abs());
            if u <= eps * v {
                break;
            }
            m -= 1;
        }
        for i in m + 2..=last {
            h[at(i, i - 2)] = 0.0;
            if i != m + 2 {
                h[at(i, i - 3)] = 0.0;
            }
        }
        // The double QR step on rows l..=last, chasing the bulge from column m.
        let mut k = m;
        while k < last {
            let not_last = k != last - 1;
            let mut scale = 1.0;
            if k != m {
                p = h[at(k, k - 1)];
                q = h[at(k + 1, k - 1)];
                r = if not_last { h[at(k + 2, k - 1)] } else { 0.0 };
                scale = p.abs() + q.abs() + r.abs();
                if scale != 0.0 {
                    p /= scale;
                    q /= scale;
                    r /= scale;
                }
            }
            let s = (p * p + q * q + r * r).sqrt().copysign(p);
            if s != 0.0 {
                if k == m {
                    if l != m {
                        h[at(k, k - 1)] = -h[at(k, k - 1)];
                    }
                } else {
                    h[at(k, k - 1)] = -s * scale;
                }
                p += s;
                let (xx, yy, zz) = (p / s, q / s, r / s);
                q /= p;
                r /= p;
                // Row modification (columns k..=last of the window).
                for j in k..=last {
                    let mut t = h[at(k, j)] + q * h[at(k + 1, j)];
                    if not_last {
                        t += r * h[at(k + 2, j)];
                        h[at(k + 2, j)] -= t * zz;
                    }
                    h[at(k + 1, j)] -= t * yy;
                    h[at(k, j)] -= t * xx;
                }
                // Column modification (rows l..=min(last, k+3)).
                let top = last.min(k + 3);
                for i in l..=top {
                    let mut t = xx * h[at(i, k)] + yy * h[at(i, k + 1)];
                    if not_last {
                        t += zz * h[at(i, k + 2)];
                        h[at(i, k + 2)] -= t * r;
                    }
                    h[at(i, k + 1)] -= t * q;
                    h[at(i, k)] -= t;
                }
            }
            k += 1;
        }
    }
    Some(out)
}
