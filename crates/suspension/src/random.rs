//! A small, seeded, reproducible pseudo-random number generator.
//!
//! The core is xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number
//! generators", 2018, arXiv:1805.01407; ACM TOMS 47(4), 2021), a 256-bit-state generator
//! with period 2²⁵⁶ − 1 that passes BigCrush and PractRand. Its state is filled from a
//! 64-bit seed by SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number
//! generators", OOPSLA 2014), as Blackman & Vigna recommend, so that nearby seeds give
//! unrelated streams and the all-zero state cannot occur.
//!
//! **Reproducibility.** Every value is a function of the seed only, bit for bit, on every
//! platform and Rust version: the integer core uses wrapping 64-bit arithmetic, the
//! conversion to `f64` is exact, and [`Rng::standard_normal`] uses only IEEE 754 basic
//! operations (+, −, ×, ÷, √, all correctly rounded) together with a logarithm written
//! here from those operations, instead of the platform's `ln`, whose last bit may differ
//! between C libraries.

use std::f64::consts::{SQRT_2, TAU};

/// The all-zero state was given to [`Rng::from_state`]; xoshiro256** would then return
/// zero for ever.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("xoshiro256** state [0, 0, 0, 0] is not accepted: at least one word must be non-zero")]
pub struct ZeroStateError;

/// Seeded xoshiro256** generator with uniform and standard-normal variates.
///
/// ```
/// use suspension::random::Rng;
/// let mut a = Rng::new(7);
/// let mut b = Rng::new(7);
/// assert_eq!(a.next_u64(), b.next_u64());
/// let u = a.uniform();
/// assert!((0.0..1.0).contains(&u));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Rng {
    state: [u64; 4],
    /// Second variate of the last polar Box–Muller pair, returned by the next
    /// [`Rng::standard_normal`] call.
    spare_normal: Option<f64>,
}

/// One SplitMix64 step (Steele, Lea & Flood 2014): advance the Weyl sequence by the
/// golden-ratio increment and return its mixed value.
fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// Generator seeded from `seed`: the four state words are four successive SplitMix64
    /// outputs starting from `seed` (Blackman & Vigna 2018, section 5 "Seeding").
    /// SplitMix64 is a bijection of its counter, so the four words are distinct and the
    /// state is never all zero.
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        let state = [
            splitmix64(&mut x),
            splitmix64(&mut x),
            splitmix64(&mut x),
            splitmix64(&mut x),
        ];
        Self {
            state,
            spare_normal: None,
        }
    }

    /// Generator with the raw xoshiro256** state `state` (for reference vectors and for
    /// resuming a stream). The all-zero state is refused.
    pub fn from_state(state: [u64; 4]) -> Result<Self, ZeroStateError> {
        if state == [0; 4] {
            return Err(ZeroStateError);
        }
        Ok(Self {
            state,
            spare_normal: None,
        })
    }

    /// The raw xoshiro256** state (the cached second normal variate is not part of it).
    pub fn state(&self) -> [u64; 4] {
        self.state
    }

    /// Next 64 uniformly distributed bits: xoshiro256**, output rotl(s1 · 5, 7) · 9
    /// (Blackman & Vigna 2018, figure 1).
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.state;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform variate in [0, 1): the top 53 bits of [`Rng::next_u64`] times 2⁻⁵³, so
    /// every value is a multiple of 2⁻⁵³ and the conversion is exact (Blackman & Vigna
    /// 2018, section 4 "Generating uniform doubles").
    pub fn uniform(&mut self) -> f64 {
        const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
        (self.next_u64() >> 11) as f64 * SCALE
    }

    /// Uniform phase in [0, 2π) rad: 2π · [`Rng::uniform`]. The largest uniform value
    /// 1 − 2⁻⁵³ maps to the double just below 2π, so 2π itself never occurs.
    pub fn uniform_phase(&mut self) -> f64 {
        let phase = TAU * self.uniform();
        // Unreachable with round-to-nearest (see the doc comment); kept so that the
        // half-open range holds whatever the rounding.
        if phase < TAU {
            phase
        } else {
            0.0
        }
    }

    /// Standard normal variate N(0, 1), by the polar form of the Box–Muller method
    /// (Marsaglia & Bray, "A convenient method for generating normal variables", SIAM
    /// Review 6(3), 1964; Knuth, TAOCP vol. 2, 3rd ed., section 3.4.1, algorithm P):
    /// draw u, v uniform in (−1, 1) until 0 < s = u² + v² < 1, then u·√(−2 ln s / s) and
    /// v·√(−2 ln s / s) are two independent N(0, 1) variates. The second one is kept and
    /// returned by the next call. The acceptance rate is π/4.
    pub fn standard_normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        loop {
            // 2·uniform − 1 is exact: a multiple of 2⁻⁵² in [−1, 1).
            let u = 2.0 * self.uniform() - 1.0;
            let v = 2.0 * self.uniform() - 1.0;
            let s = u * u + v * v;
            // s is 0 or at least 2⁻¹⁰⁴ (a normal number), so the logarithm is accurate.
            if s > 0.0 && s < 1.0 {
                let factor = (-2.0 * portable_ln(s) / s).sqrt();
                self.spare_normal = Some(v * factor);
                return u * factor;
            }
        }
    }
}

/// Natural logarithm of a positive, normal, finite `x`, from IEEE 754 basic operations
/// only, so that it gives the same bits everywhere. Write x = 2ᵉ m with m in
/// [√½, √2), then ln m = 2 atanh(t) = 2 (t + t³/3 + t⁵/5 + …) with t = (m − 1)/(m + 1),
/// |t| ≤ 3 − 2√2 ≈ 0.1716, and ln x = e ln 2 + ln m with ln 2 split into a head whose
/// products with e are exact and a tail (the split of fdlibm's `e_log.c`). Twelve terms
/// of the series leave a truncation error below t²⁴/25 < 5e−20 relative, so the result
/// is within a few units in the last place of the true logarithm.
///
/// Only called with s in [2⁻¹⁰⁴, 1) by [`Rng::standard_normal`].
fn portable_ln(x: f64) -> f64 {
    // ln 2 = LN2_HI + LN2_LO; LN2_HI has 21 trailing zero bits (fdlibm's constants).
    const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000); // 6.93147180369123816490e-01
    const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76); // 1.90821492927058770002e-10
    const MANTISSA: u64 = (1u64 << 52) - 1;
    let bits = x.to_bits();
    let mut exponent = ((bits >> 52) & 0x7FF) as i64 - 1023;
    let mut m = f64::from_bits((bits & MANTISSA) | (1023u64 << 52));
    if m > SQRT_2 {
        m *= 0.5;
        exponent += 1;
    }
    let t = (m - 1.0) / (m + 1.0);
    let z = t * t;
    // Horner form of 1 + z/3 + z²/5 + … + z¹¹/23.
    let mut series = 1.0 / 23.0;
    let mut k = 10;
    loop {
        series = series * z + 1.0 / (2 * k + 1) as f64;
        if k == 0 {
            break;
        }
        k -= 1;
    }
    let ln_m = 2.0 * t * series;
    let e = exponent as f64;
    e * LN2_HI + (e * LN2_LO + ln_m)
}
