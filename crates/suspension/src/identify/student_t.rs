//! The Student t quantile, from the regularized incomplete beta function.
//!
//! For ν > 0 degrees of freedom and t ≥ 0 the upper tail of the t distribution is
//!
//! ```text
//!   P(T > t) = ½ I_x(ν/2, ½),   x = ν / (ν + t²),
//! ```
//!
//! (Abramowitz & Stegun 1964, eq. 26.7.1 with 26.5.27), where I_x(a, b) is the
//! regularized incomplete beta function. I_x is evaluated by its continued fraction
//! (Abramowitz & Stegun eq. 26.5.8) with the modified Lentz algorithm (Lentz 1976;
//! Thompson & Barnett 1986), on the side of the symmetry I_x(a, b) = 1 − I_{1−x}(b, a)
//! where the fraction converges quickly, x < (a + 1)/(a + b + 2) (Press et al.,
//! "Numerical Recipes", 3rd ed., section 6.4). The prefactor x^a (1 − x)^b / B(a, b) is
//! formed in logarithms, with ln x and ln(1 − x) from `ln_1p` of the exact complement and
//! ln B(a, b) from a Stirling difference that does not cancel for large a.
//!
//! The quantile solves P(T > t) = q by a Newton iteration on ln P(T > t), safeguarded by
//! a bracket that it falls back to bisecting.
//!
//! The continued fraction loses about ε/(1 − x) relative to rounding when x is close to 1
//! on its direct side, x < (a + 1)/(a + b + 2), i.e. up to ε ν/3 for small t²/ν (measured:
//! 6e−11 at ν = 10⁷, t = 1.96). So for ν ≥ 10⁴ and z² ≤ ν/100, with z the normal
//! quantile, the Cornish–Fisher expansion of the t quantile about z (Abramowitz & Stegun
//! eq. 26.7.5, four terms) is used instead: its truncation is of order z (z²/ν)⁵ · 10⁻³
//! relative, below 1e−13 there, and 1/ν⁵ ≤ 1e−20. Everywhere else the beta route has
//! 1 − x ≥ min(3/ν, 1/101) and an error below 1e−12. The normal quantile comes from the
//! upper incomplete gamma function Q(½, z²/2) = erfc(z/√2) (A&S eq. 26.2.30 with 6.5.17)
//! by the same safeguarded Newton iteration.

use std::f64::consts::PI;

/// From this many degrees of freedom the Cornish–Fisher expansion is used where
/// z² ≤ ν/100 (see the module documentation).
const CORNISH_FISHER_FROM: f64 = 1e4;

/// Relative convergence threshold of the continued fractions (a few units in the last
/// place).
const FRACTION_TOLERANCE: f64 = 4.0 * f64::EPSILON;

/// Upper limit on the continued-fraction terms; the t CDF needs O(√ν) terms on the beta
/// route, at most a few thousand, so this is never reached by the quantile below.
const MAX_FRACTION_TERMS: usize = 200_000;

/// Smallest magnitude allowed for a Lentz denominator (Press et al. 2007, FPMIN).
const TINY: f64 = 1e-300;

/// Student t quantile (inverse CDF): the t with P(T ≤ t) = `probability` for a t
/// distribution with `degrees_of_freedom` ν > 0 (ν need not be an integer; ν = +∞ gives
/// the standard normal quantile).
///
/// Method: see the module documentation (incomplete beta function by Lentz's continued
/// fraction, safeguarded Newton on the logarithm of the tail, Cornish–Fisher for
/// ν ≥ 10⁴ and z² ≤ ν/100). The relative error is below 1e−12 (about 1e−15 typically). The result is exactly antisymmetric,
/// t(1 − p) = −t(p) whenever 1 − p is exact.
///
/// Returns NaN when `probability` is not in (0, 1) or `degrees_of_freedom` is not > 0
/// (NaN included), and ±∞ only when the quantile exceeds the largest `f64` (ν ≪ 1 with a
/// small tail probability).
///
/// ```
/// use suspension::identify::student_t_quantile;
/// let t = student_t_quantile(0.975, 10.0);
/// assert!((t - 2.228_138_851_986_273).abs() < 1e-12);
/// ```
pub fn student_t_quantile(probability: f64, degrees_of_freedom: f64) -> f64 {
    if !(probability > 0.0 && probability < 1.0 && degrees_of_freedom > 0.0) {
        return f64::NAN;
    }
    if probability == 0.5 {
        return 0.0;
    }
    let (tail, sign) = if probability < 0.5 {
        (probability, -1.0)
    } else {
        (1.0 - probability, 1.0)
    };
    let nu = degrees_of_freedom;
    let t = if nu.is_infinite() {
        normal_upper_quantile(tail)
    } else if nu >= CORNISH_FISHER_FROM {
        let z = normal_upper_quantile(tail);
        if z * z <= 0.01 * nu {
            cornish_fisher(z, nu)
        } else {
            t_upper_quantile(tail, nu)
        }
    } else {
        t_upper_quantile(tail, nu)
    };
    sign * t
}

/// Cornish–Fisher expansion of the t quantile in powers of 1/ν about the normal quantile
/// z (Abramowitz & Stegun eq. 26.7.5):
/// t = z + g₁/ν + g₂/ν² + g₃/ν³ + g₄/ν⁴ with g₁ = (z³ + z)/4,
/// g₂ = (5z⁵ + 16z³ + 3z)/96, g₃ = (3z⁷ + 19z⁵ + 17z³ − 15z)/384,
/// g₄ = (79z⁹ + 776z⁷ + 1482z⁵ − 1920z³ − 945z)/92160.
pub(crate) fn cornish_fisher(z: f64, nu: f64) -> f64 {
    let z2 = z * z;
    let g1 = z * (z2 + 1.0) / 4.0;
    let g2 = z * ((5.0 * z2 + 16.0) * z2 + 3.0) / 96.0;
    let g3 = z * (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) / 384.0;
    let g4 = z * ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) / 92160.0;
    let w = 1.0 / nu;
    z + w * (g1 + w * (g2 + w * (g3 + w * g4)))
}

/// Coefficients B₂ₖ / (2k (2k − 1)) of the Stirling series of ln Γ, k = 1..8.
const STIRLING: [f64; 8] = [
    1.0 / 12.0,
    -1.0 / 360.0,
    1.0 / 1260.0,
    -1.0 / 1680.0,
    1.0 / 1188.0,
    -691.0 / 360_360.0,
    1.0 / 156.0,
    -3617.0 / 122_400.0,
];

/// The Stirling correction Σₖ B₂ₖ / (2k (2k − 1) x^{2k−1}) for x ≥ 8, where the first
/// omitted term is below 1e−16 (B₁₈/(18·17·8¹⁷) ≈ 8e−17).
fn stirling_correction(x: f64) -> f64 {
    let w = 1.0 / (x * x);
    let mut sum = 0.0;
    for c in STIRLING.iter().rev() {
        sum = sum * w + c;
    }
    sum / x
}

/// ln Γ(x) for x > 0: the Stirling series ln Γ(x) = (x − ½) ln x − x + ½ ln 2π + S(x)
/// (Abramowitz & Stegun eq. 6.1.40) for x ≥ 8, and below that the recurrence
/// ln Γ(x) = ln Γ(x + k) − ln(x (x + 1) ⋯ (x + k − 1)) up to x + k ≥ 8.
pub(crate) fn ln_gamma(x: f64) -> f64 {
    let mut shifted = x;
    let mut product = 1.0;
    while shifted < 8.0 {
        product *= shifted;
        shifted += 1.0;
    }
    let half_ln_two_pi = 0.5 * (2.0 * PI).ln();
    (shifted - 0.5) * shifted.ln() - shifted + half_ln_two_pi + stirling_correction(shifted)
        - product.ln()
}

/// ln B(a, b) = ln Γ(a) + ln Γ(b) − ln Γ(a + b) for a, b > 0. With A = max(a, b) ≥ 8 and
/// B = min(a, b) the difference ln Γ(A) − ln Γ(A + B) is formed from the Stirling series
/// as −B ln A − (A + B − ½) ln(1 + B/A) + B + S(A) − S(A + B), which has no cancellation
/// of the O(A ln A) terms, so ln B keeps its absolute accuracy for large A.
pub(crate) fn ln_beta(a: f64, b: f64) -> f64 {
    let (big, small) = if a >= b { (a, b) } else { (b, a) };
    if big < 8.0 {
        return ln_gamma(a) + ln_gamma(b) - ln_gamma(a + b);
    }
    let difference = -small * big.ln() - (big + small - 0.5) * (small / big).ln_1p()
        + small
        + stirling_correction(big)
        - stirling_correction(big + small);
    ln_gamma(small) + difference
}

/// The continued fraction of I_x(a, b) (A&S eq. 26.5.8) by the modified Lentz algorithm:
/// I_x(a, b) = x^a (1 − x)^b / (a B(a, b)) · 1/(1 + d₁/(1 + d₂/(1 + …))) with
/// d₂ₘ₊₁ = −(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)),
/// d₂ₘ = m (b − m) x / ((a + 2m − 1)(a + 2m)). Returns the fraction's value (without the
/// prefactor).
fn beta_continued_fraction(a: f64, b: f64, x: f64, y: f64) -> f64 {
    let qab = a + b;
    let qap = a + 1.0;
    let qam = a - 1.0;
    let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
    let mut c = 1.0;
    // 1 − (a + b)x/(a + 1), written with y = 1 − x when x is near 1 so that it
    // does not cancel.
    let first = if x > 0.5 {
        (1.0 - b + qab * y) / qap
    } else {
        1.0 - qab * x / qap
    };
    let mut d = 1.0 / guard(first);
    let mut h = d;
    for m in 1..=MAX_FRACTION_TERMS {
        let m = m as f64;
        let m2 = 2.0 * m;
        let even = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 / guard(1.0 + even * d);
        c = guard(1.0 + even / c);
        h *= d * c;
        let odd = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 / guard(1.0 + odd * d);
        c = guard(1.0 + odd / c);
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() < FRACTION_TOLERANCE {
            break;
        }
    }
    h
}

/// The regularized incomplete beta function I_x(a, b), given x, y = 1 − x and their
/// logarithms separately (so that neither loses accuracy when the other is near 1, and
/// x may underflow while ln x is still exact).
fn incomplete_beta(a: f64, b: f64, x: f64, y: f64, ln_x: f64, ln_y: f64) -> f64 {
    if !(x > 0.0) && !(ln_x > f64::NEG_INFINITY) {
        return 0.0;
    }
    if !(y > 0.0) {
        return 1.0;
    }
    let ln_front = a * ln_x + b * ln_y - ln_beta(a, b);
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_continued_fraction(a, b, x, y) / a
    } else {
        1.0 - ln_front.exp() * beta_continued_fraction(b, a, y, x) / b
    }
}

/// x = ν/(ν + t²), y = t²/(ν + t²), ln x and ln y for t ≥ 0, from s = t/√ν without
/// overflow: for s ≤ 1 from s², else from 1/s² = exp(−2 ln s) with
/// ln s = ln t − ½ ln ν (s itself may overflow for tiny ν).
struct BetaArgument {
    x: f64,
    y: f64,
    ln_x: f64,
    ln_y: f64,
}

fn beta_argument(t: f64, nu: f64) -> BetaArgument {
    let root = nu.sqrt();
    if t <= root {
        let s = t / root;
        let s2 = s * s;
        let l = s2.ln_1p();
        BetaArgument {
            x: 1.0 / (1.0 + s2),
            y: s2 / (1.0 + s2),
            ln_x: -l,
            ln_y: if s2 > 0.0 {
                s2.ln() - l
            } else {
                f64::NEG_INFINITY
            },
        }
    } else {
        let ln_s = t.ln() - 0.5 * nu.ln();
        let r2 = (-2.0 * ln_s).exp();
        let l = r2.ln_1p();
        BetaArgument {
            x: r2 / (1.0 + r2),
            y: 1.0 / (1.0 + r2),
            ln_x: -2.0 * ln_s - l,
            ln_y: -l,
        }
    }
}

/// Upper tail P(T > t) of the t distribution for t ≥ 0, and ln of its density at t:
/// ln f(t) = ((ν + 1)/2) ln x − ½ ln ν − ln B(ν/2, ½).
fn t_upper_tail(t: f64, nu: f64, ln_b: f64) -> (f64, f64) {
    let arg = beta_argument(t, nu);
    let tail = 0.5 * incomplete_beta(0.5 * nu, 0.5, arg.x, arg.y, arg.ln_x, arg.ln_y);
    let ln_density = 0.5 * (nu + 1.0) * arg.ln_x - 0.5 * nu.ln() - ln_b;
    (tail, ln_density)
}

/// A starting value for the normal upper quantile, |error| < 4.5e−4 (Abramowitz & Stegun
/// eq. 26.2.23), for 0 < q ≤ ½.
fn normal_upper_guess(q: f64) -> f64 {
    let t = (-2.0 * q.ln()).sqrt();
    let num = 2.515_517 + t * (0.802_853 + t * 0.010_328);
    let den = 1.0 + t * (1.432_788 + t * (0.189_269 + t * 0.001_308));
    (t - num / den).max(0.0)
}

/// Upper incomplete gamma ratio Q(a, x) = Γ(a, x)/Γ(a) for a > 0, x ≥ 0: the series of
/// P(a, x) for x < a + 1 (A&S eq. 6.5.29) and the continued fraction of Q otherwise
/// (A&S eq. 6.5.31), both with prefactor e^{−x} x^a / Γ(a) (Press et al. 2007, section
/// 6.2).
fn upper_incomplete_gamma(a: f64, x: f64) -> f64 {
    if !(x > 0.0) {
        return 1.0;
    }
    let ln_front = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        let mut term = 1.0 / a;
        let mut sum = term;
        let mut ap = a;
        for _ in 0..MAX_FRACTION_TERMS {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * FRACTION_TOLERANCE {
                break;
            }
        }
        1.0 - sum * ln_front.exp()
    } else {
        let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..=MAX_FRACTION_TERMS {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = 1.0 / guard(an * d + b);
            c = guard(b + an / c);
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < FRACTION_TOLERANCE {
                break;
            }
        }
        ln_front.exp() * h
    }
}

/// Standard normal upper quantile: z ≥ 0 with Q(z) = ½ Q_Γ(½, z²/2) = `q`, 0 < q < ½.
pub(crate) fn normal_upper_quantile(q: f64) -> f64 {
    let half_ln_two_pi = 0.5 * (2.0 * PI).ln();
    let tail = |z: f64| {
        let value = 0.5 * upper_incomplete_gamma(0.5, 0.5 * z * z);
        let ln_density = -0.5 * z * z - half_ln_two_pi;
        (value, ln_density)
    };
    // Q(40) ≈ 3.7e−350 is below every positive double, so [0, 40] brackets every root.
    solve_upper_tail(q, normal_upper_guess(q), 0.0, 40.0, tail)
}

/// The t upper quantile for 0 < q < ½ and ν > 0 by the beta route.
fn t_upper_quantile(q: f64, nu: f64) -> f64 {
    let ln_b = ln_beta(0.5 * nu, 0.5);
    let tail = |t: f64| t_upper_tail(t, nu, ln_b);
    // Bracket: grow the upper end geometrically from the normal-based guess until its
    // tail is below q (the heavy tails of small ν need large t).
    let guess = cornish_fisher(normal_upper_guess(q), nu.max(4.0)).max(1e-3);
    let mut low = 0.0;
    let mut high = guess;
    loop {
        let (value, _) = tail(high);
        if value < q {
            break;
        }
        low = high;
        if high > f64::MAX / 16.0 {
            return f64::INFINITY;
        }
        high *= 16.0;
    }
    solve_upper_tail(q, guess.clamp(low, high), low, high, tail)
}

/// Solve tail(t) = q for t in the bracket [low, high] (tail(low) ≥ q > tail(high),
/// tail decreasing) by Newton's method on ln tail(t) − ln q, whose derivative is
/// −f(t)/tail(t) with f the density: Δt = (ln tail − ln q) · tail / f. A Newton iterate
/// outside the current bracket is replaced by its midpoint (geometric when the bracket
/// spans more than a factor 4 with a positive lower end). `tail` returns the tail and
/// the logarithm of the density.
fn solve_upper_tail<F>(q: f64, start: f64, mut low: f64, mut high: f64, tail: F) -> f64
where
    F: Fn(f64) -> (f64, f64),
{
    let ln_q = q.ln();
    let mut t = start;
    for _ in 0..300 {
        let (value, ln_density) = tail(t);
        if value == q {
            return t;
        }
        if value > q {
            low = t;
        } else {
            high = t;
        }
        let newton = if value > 0.0 {
            t + (value.ln() - ln_q) * (value.ln() - ln_density).exp()
        } else {
            f64::NAN
        };
        let next = if newton > low && newton < high {
            newton
        } else if low > 0.0 && high > 4.0 * low {
            low.sqrt() * high.sqrt()
        } else {
            0.5 * (low + high)
        };
        let converged = (next - t).abs() <= 2.0 * f64::EPSILON * next.abs()
            || high - low <= 2.0 * f64::EPSILON * high;
        t = next;
        if converged {
            break;
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_gamma_matches_factorials_and_half_integers() {
        // Γ(n) = (n − 1)!, Γ(½) = √π, Γ(3/2) = √π/2; the tolerance is ~10 ulp of ln.
        let mut factorial: f64 = 1.0;
        for n in 1..30 {
            let expected = factorial.ln();
            let got = ln_gamma(n as f64);
            assert!(
                (got - expected).abs() <= 1e-14 * expected.abs().max(1.0),
                "n = {n}: {got} vs {expected}"
            );
            factorial *= n as f64;
        }
        let sqrt_pi = PI.sqrt();
        // Below 8 the value is the difference of the Stirling value at x + k (~10) and
        // ln of the shift product (~10), each correct to a few ε of its size: 1e−14.
        assert!((ln_gamma(0.5) - sqrt_pi.ln()).abs() < 1e-14);
        assert!((ln_gamma(1.5) - (0.5 * sqrt_pi).ln()).abs() < 1e-14);
    }

    #[test]
    fn ln_beta_stirling_difference_agrees_with_direct_form() {
        // Near the switch (A = 8) both forms have absolute accuracy ~1e−15.
        for &(a, b) in &[(8.0, 0.5), (9.5, 0.5), (20.0, 3.0), (12.0, 12.0)] {
            let direct = ln_gamma(a) + ln_gamma(b) - ln_gamma(a + b);
            assert!((ln_beta(a, b) - direct).abs() < 1e-13, "{a} {b}");
        }
        // B(a, 1) = 1/a exactly.
        assert!((ln_beta(1e6, 1.0) + 1e6_f64.ln()).abs() < 1e-12);
    }

    #[test]
    fn incomplete_gamma_gives_erfc() {
        // erfc(1) = 0.157299207050285130658779364917 (A&S table 7.1). Here Q = 1 − P with
        // P ≈ 0.84, whose prefactor carries the 1e−14 absolute error of ln Γ(½): 1e−14
        // relative to Q.
        let v = upper_incomplete_gamma(0.5, 1.0);
        assert!((v / 0.157_299_207_050_285_13 - 1.0).abs() < 1e-14);
    }
}
