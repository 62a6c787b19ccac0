//! Integrals over frequency with error control: exact RMS values of a linear system on a
//! road whose spectrum is not rational (a wheelbase delay e^{−jωτ}, the coherence of two
//! wheel tracks), where no Lyapunov equation applies.
//!
//! [`integrate_spectra`] computes, for m outputs at once,
//!
//! ```text
//!     I_k = ∫_0^∞ g_k(f) df        (k = 1 … m, f in Hz)
//! ```
//!
//! of an integrand given as a closure that fills all m values at one frequency (one
//! complex solve of H(j2πf) gives every output). For a linear system driven by a road of
//! one-sided PSD G(f), the mean square of an output is ∫_0^∞ |H(j2πf)|² G(f) df; a road
//! whose *velocity* is white with two-sided intensity q (m²/s, as
//! [`crate::road::IsoRoad::velocity_intensity`] and [`super::stochastic`] define it:
//! E[v(t) v(t + s)] = q δ(s)) has the one-sided velocity PSD 2q per Hz, so
//! σ² = 2q ∫_0^∞ |H_v(j2πf)|² df with H_v = (Y/X0)/(j2πf) the response per road velocity.
//!
//! **Method.** Adaptive Gauss–Kronrod quadrature (7-point Gauss, 15-point Kronrod; Piessens,
//! de Doncker-Kapenga, Überhuber & Kahaner, *QUADPACK*, 1983, routine QK15 and its error
//! estimate) in the variable u = ln f, so ∫ g(f) df = ∫ g(e^u) e^u du: a resonance has the
//! same width in u wherever it lies, and power laws become exponentials.
//!
//! * The band [lower, upper] is first cut into equal *root panels* of `1/panels_per_decade`
//!   decade (more where `breakpoints_hz` split them, e.g. at the loop's resonances).
//! * Each panel carries, per output, its Kronrod value, the Kronrod value of |g| and
//!   QUADPACK's error estimate. The panel whose largest error relative to its output's
//!   tolerance is worst is halved, until every output meets its tolerance (the vector
//!   variant: one set of panels for all outputs, refined where the worst output needs it).
//! * **Tails.** Below the band and above it the integrand is taken to follow a power law.
//!   With equal root panels in u, the integrals J_0, J_1, … of consecutive panels of a
//!   power law f^β form a geometric sequence of ratio r = e^{(β+1)h}, so the part beyond
//!   the band is J_0 r/(1 − r), exact for a pure power law. The ratio is fitted from the
//!   last two root panels, and the tail's error is estimated by the change of that
//!   prediction when the ratio of the two panels before them is used instead. Where the
//!   tail error is not below a quarter of the tolerance, the band is extended by a root
//!   panel (down to `min_hz`, up to `max_hz`). For a signed integrand (a cross term such
//!   as a mean power) whose panel integrals change sign, the tail is bounded by the same
//!   extrapolation of ∫|g| and counted wholly as error.
//! * **Oscillation.** A delay makes |H|² oscillate in f with period 1/τ (V/L for a
//!   wheelbase L at speed V). The Gauss–Kronrod error estimate sees an unresolved
//!   oscillation and halves the panel until the oscillation is resolved; the tails see the
//!   panel integrals, which average the oscillation out.
//!
//! **Tolerance.** Output k meets the tolerance when its estimated error (panels plus tails)
//! is at most ε ∫_0^∞ |g_k| df, with ε = `relative_tolerance`: for a non-negative
//! integrand (a mean square) that is the relative error of I_k; for a signed one it is
//! relative to the integral of its magnitude (a cross term near zero by cancellation is
//! still found to that absolute accuracy). QUADPACK's estimate is conservative (it grows
//! the raw Gauss–Kronrod difference as (200 |K − G|)^{3/2}), so the achieved error is
//! usually far below ε.
//!
//! **Bounded work.** At most `max_panels` panels (15 evaluations each); when the
//! tolerance is not met within them, or the band reaches its limits before the tails are
//! small, [`SpectralError::ToleranceNotMet`] gives the estimate achieved.

use nalgebra::Complex;

use crate::params::ParameterError;

/// Gauss–Kronrod 15-point abscissae on [−1, 1] (the non-negative half, from the end):
/// odd indices 1, 3, 5 and the centre 7 are the 7-point Gauss nodes.
const KRONROD_NODES: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];

/// Kronrod weights of [`KRONROD_NODES`].
const KRONROD_WEIGHTS: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];

/// 7-point Gauss weights of the nodes KRONROD_NODES[1], [3], [5] and [7].
const GAUSS_WEIGHTS: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Evaluations of the integrand per panel (the 15 Kronrod nodes).
pub const EVALUATIONS_PER_PANEL: usize = 15;

/// Smallest relative tolerance accepted: the error estimate of each panel is never below
/// 50 u ∫|g| (QUADPACK's rounding floor, u = 1.1e−16), so a tolerance under ~1e−14 could
/// never be met; 1e−12 leaves room for the sum over panels.
pub const MIN_RELATIVE_TOLERANCE: f64 = 1e-12;

/// A ratio of consecutive root-panel integrals at or above this is taken as "not
/// decaying": the integrand falls more slowly than about f^(−1 − 0.1/h) (h the root width
/// in ln f), and the band is extended instead of extrapolated.
const MAX_TAIL_RATIO: f64 = 0.9;

/// The part of the tolerance a tail's error may take before the band is extended.
const TAIL_SHARE: f64 = 0.25;

/// The settings of [`integrate_spectra`] (frequencies in Hz).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct SpectralOptions {
    /// Relative tolerance ε (dimensionless): each output's estimated error is at most
    /// ε ∫_0^∞ |g_k| df. From [`MIN_RELATIVE_TOLERANCE`] to 0.1.
    pub relative_tolerance: f64,
    /// Lower end of the first band (Hz), > 0; rounded down to whole root panels.
    pub lower_hz: f64,
    /// Upper end of the first band (Hz), > `lower_hz`; rounded up to whole root panels.
    pub upper_hz: f64,
    /// Lowest frequency the band may be extended down to (Hz), 0 < `min_hz` ≤ `lower_hz`.
    pub min_hz: f64,
    /// Highest frequency the band may be extended up to (Hz), `upper_hz` ≤ `max_hz` ≤
    /// [`super::frequency::MAX_FREQUENCY_HZ`].
    pub max_hz: f64,
    /// Root panels per decade (1 to 100): the initial resolution, and the step of the
    /// tails' geometric fit.
    pub panels_per_decade: usize,
    /// Most panels (the work bound), from 3 to 100 000: each panel has 15 evaluations, and
    /// each halving replaces one panel by two, so at most 30 evaluations per panel kept.
    pub max_panels: usize,
    /// Frequencies (Hz) where the root panels are split at the start, such as the damped
    /// natural frequencies of the loop ([`resonance_breakpoints_hz`]); those outside the
    /// band are ignored. A narrow peak at a breakpoint is seen by the nodes that crowd the
    /// ends of the two panels beside it.
    pub breakpoints_hz: Vec<f64>,
    /// For each output, the output whose ∫|g| sets its tolerance (empty: each its own).
    /// A part of a sum (the oscillating cross term of a delayed input beside its smooth
    /// part) then needs accuracy only relative to the whole, not to itself.
    pub tolerance_reference: Vec<usize>,
    /// For each output, k (rad/Hz) when the integrand oscillates like cos(k f + φ) under an
    /// envelope that falls monotonically beyond the band (the cross term of a delay τ:
    /// k = 2πτ); 0 or empty: not oscillating. Its high-frequency tail is then bounded by the
    /// second mean value theorem, |∫_F^∞ A(f) cos(k f + φ) df| ≤ 2 A(F)/k, with A(F) taken
    /// as π/2 times the mean |g| over the outermost root panel (an over-estimate where A
    /// falls), and counted wholly as error.
    pub oscillation_rad_per_hz: Vec<f64>,
}

impl Default for SpectralOptions {
    /// ε = 1e−8 over 0.01–100 Hz at first, extended as needed within 1e−6 Hz to 1e6 Hz,
    /// 2 root panels per decade, at most 2 000 panels, no breakpoints.
    fn default() -> Self {
        Self {
            relative_tolerance: 1e-8,
            lower_hz: 0.01,
            upper_hz: 100.0,
            min_hz: 1e-6,
            max_hz: 1e6,
            panels_per_decade: 2,
            max_panels: 2_000,
            breakpoints_hz: Vec::new(),
            tolerance_reference: Vec::new(),
            oscillation_rad_per_hz: Vec::new(),
        }
    }
}

/// Which end of the frequency axis a tail lies beyond.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum TailEnd {
    /// From 0 Hz up to the band.
    Low,
    /// From the band up to infinity.
    High,
}

impl TailEnd {
    fn name(self) -> &'static str {
        match self {
            TailEnd::Low => "low-frequency",
            TailEnd::High => "high-frequency",
        }
    }
}

/// The integrals of [`integrate_spectra`], with their error estimates and the work done.
/// Values are in the unit of the integrand times Hz (for a PSD in unit²/Hz: unit²).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct SpectralIntegral {
    /// I_k = ∫_0^∞ g_k(f) df, tails included.
    pub values: Vec<f64>,
    /// Estimated absolute error of each value (panels plus tails), ≤ ε ∫|g_k| df.
    pub error_estimates: Vec<f64>,
    /// ∫_0^∞ |g_k(f)| df, tails included: the scale of each output's tolerance.
    pub absolute_integrals: Vec<f64>,
    /// The part of each value below the band, ∫_0^lower g_k df, from the fitted power law.
    pub low_tails: Vec<f64>,
    /// The part of each value above the band, ∫_upper^∞ g_k df, from the fitted power law.
    pub high_tails: Vec<f64>,
    /// The band covered by panels at the end (Hz).
    pub band_hz: [f64; 2],
    /// Panels at the end.
    pub panels: usize,
    /// Integrand evaluations (calls of the closure), 15 per panel ever evaluated.
    pub evaluations: usize,
}

/// Why a spectral integral could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectralError {
    /// A setting is out of range.
    #[error("invalid spectral integration setting: {0}")]
    Parameter(#[from] ParameterError),
    /// The integrand gave NaN or an infinity.
    #[error("the integrand of output {output} is {value} at {frequency_hz} Hz: it must be finite")]
    NonFinite {
        /// Index of the output.
        output: usize,
        /// The frequency (Hz).
        frequency_hz: f64,
        /// The value returned.
        value: f64,
    },
    /// The integrand does not fall off fast enough at one end for the integral to exist
    /// (or to be found within the frequency limits).
    #[error(
        "the integral of output {output} does not converge at the {} end: at {frequency_hz:e} Hz \
         its integrand behaves like f^{exponent:.2} (an integral over 0..∞ needs {}), and the \
         band may not be extended beyond {frequency_hz:e} Hz",
        end.name(),
        match end { TailEnd::Low => "an exponent > −1", TailEnd::High => "an exponent < −1" }
    )]
    Divergent {
        /// Index of the output.
        output: usize,
        /// The end.
        end: TailEnd,
        /// The band's end there (Hz).
        frequency_hz: f64,
        /// The power-law exponent β of g ∝ f^β fitted from the last two root panels.
        exponent: f64,
    },
    /// The tolerance was not met within the work bound or the frequency limits.
    #[error(
        "the integral of output {output} is {estimate:e} with an estimated relative error of \
         {achieved_relative_error:.2e}, above the tolerance {relative_tolerance:e}, after \
         {panels} panels ({evaluations} evaluations) over {:e}–{:e} Hz: {reason}",
        band_hz[0], band_hz[1]
    )]
    ToleranceNotMet {
        /// Index of the worst output.
        output: usize,
        /// Its integral as estimated.
        estimate: f64,
        /// Its estimated error over ∫|g| df.
        achieved_relative_error: f64,
        /// The tolerance asked for.
        relative_tolerance: f64,
        /// Panels used.
        panels: usize,
        /// Evaluations used.
        evaluations: usize,
        /// The band covered (Hz).
        band_hz: [f64; 2],
        /// What stopped the refinement.
        reason: &'static str,
    },
}

/// The damped natural frequencies |Im λ|/2π (Hz) of the complex poles `poles` (rad/s),
/// one per conjugate pair, sorted: where a lightly damped loop's spectra peak, for
/// [`SpectralOptions::breakpoints_hz`].
pub fn resonance_breakpoints_hz(poles: &[Complex<f64>]) -> Vec<f64> {
    let mut out: Vec<f64> = poles
        .iter()
        .filter(|p| p.im > 0.0 && p.im.is_finite())
        .map(|p| p.im / std::f64::consts::TAU)
        .collect();
    out.sort_by(f64::total_cmp);
    out
}

/// ∫_0^∞ g(f) df of one integrand (f in Hz); see [`integrate_spectra`].
///
/// ```
/// use suspension::analysis::spectral::{integrate_spectrum, SpectralOptions};
///
/// // ∫_0^∞ df / (1 + f²) = π/2.
/// let r = integrate_spectrum(|f| 1.0 / (1.0 + f * f), &SpectralOptions::default()).unwrap();
/// assert!((r.values[0] / std::f64::consts::FRAC_PI_2 - 1.0).abs() < 1e-8);
/// ```
///
/// # Errors
/// As [`integrate_spectra`].
pub fn integrate_spectrum(
    mut g: impl FnMut(f64) -> f64,
    options: &SpectralOptions,
) -> Result<SpectralIntegral, SpectralError> {
    integrate_spectra(
        1,
        |f, out: &mut [f64]| {
            out[0] = g(f);
            Ok::<(), SpectralError>(())
        },
        options,
    )
}

/// One panel [a, b] in u = ln f, with its per-output Kronrod value, Kronrod value of |g|
/// and error estimate.
struct Panel {
    a: f64,
    b: f64,
    root: i64,
    value: Vec<f64>,
    abs: Vec<f64>,
    err: Vec<f64>,
}

/// The tail beyond the band at one end: (value, error estimate), or `None` when the
/// absolute panel integrals do not decay (ratio ≥ [`MAX_TAIL_RATIO`]). `j` are the signed
/// and `a` the absolute integrals of the three outermost root panels, outermost first.
fn tail(j: [f64; 3], a: [f64; 3]) -> Option<(f64, f64)> {
    if a[0] == 0.0 {
        return Some((0.0, 0.0));
    }
    let geometric = |r: f64| r / (1.0 - r);
    let ra = a[0] / a[1];
    if !(ra < MAX_TAIL_RATIO) {
        return None;
    }
    let bound = a[0] * geometric(ra);
    let ratio = |x: f64, y: f64| {
        let r = x / y;
        (0.0..MAX_TAIL_RATIO).contains(&r).then_some(r)
    };
    match (ratio(j[0], j[1]), ratio(j[1], j[2])) {
        (Some(r), Some(r_before)) => {
            let t = j[0] * geometric(r);
            let before = j[0] * geometric(r_before);
            Some((t, (t - before).abs()))
        }
        // The panel integrals change sign (or the one before does not decay): only the
        // magnitude bound is known.
        _ => Some((0.0, bound)),
    }
}

struct Integrator<G> {
    g: G,
    m: usize,
    h: f64,
    u0: f64,
    breakpoints_u: Vec<f64>,
    node_values: Vec<f64>,
    buffer: Vec<f64>,
    evaluations: usize,
}

impl<G, E> Integrator<G>
where
    G: FnMut(f64, &mut [f64]) -> Result<(), E>,
    E: From<SpectralError>,
{
    /// QK15 on [a, b] in u for every output.
    fn panel(&mut self, a: f64, b: f64, root: i64) -> Result<Panel, E> {
        let m = self.m;
        let centre = 0.5 * (a + b);
        let half = 0.5 * (b - a);
        // Node order: 0..7 the left nodes −x_j, 7 the centre, 8..15 the right nodes +x_j.
        for node in 0..EVALUATIONS_PER_PANEL {
            let x = if node < 7 {
                -KRONROD_NODES[node]
            } else {
                KRONROD_NODES[14 - node]
            };
            let u = centre + half * x;
            let f = u.exp();
            self.buffer.iter_mut().for_each(|v| *v = 0.0);
            (self.g)(f, &mut self.buffer)?;
            self.evaluations += 1;
            for (k, &v) in self.buffer.iter().enumerate() {
                if !v.is_finite() {
                    return Err(SpectralError::NonFinite {
                        output: k,
                        frequency_hz: f,
                        value: v,
                    }
                    .into());
                }
                // The Jacobian of f = e^u.
                self.node_values[node * m + k] = v * f;
            }
        }
        let weight = |node: usize| {
            let j = if node < 7 { node } else { 14 - node };
            let gauss = if j % 2 == 1 || j == 7 {
                GAUSS_WEIGHTS[j / 2]
            } else {
                0.0
            };
            (KRONROD_WEIGHTS[j], gauss)
        };
        let mut value = vec![0.0; m];
        let mut abs = vec![0.0; m];
        let mut err = vec![0.0; m];
        for k in 0..m {
            let (mut kronrod, mut gauss, mut kronrod_abs) = (0.0, 0.0, 0.0);
            for node in 0..EVALUATIONS_PER_PANEL {
                let y = self.node_values[node * m + k];
                let (wk, wg) = weight(node);
                kronrod += wk * y;
                gauss += wg * y;
                kronrod_abs += wk * y.abs();
            }
            let mean = 0.5 * kronrod;
            let asc: f64 = (0..EVALUATIONS_PER_PANEL)
                .map(|node| weight(node).0 * (self.node_values[node * m + k] - mean).abs())
                .sum();
            let (result, result_abs, result_asc) = (kronrod * half, kronrod_abs * half, asc * half);
            // QUADPACK QK15's error estimate.
            let mut e = ((kronrod - gauss) * half).abs();
            if result_asc != 0.0 && e != 0.0 {
                e = result_asc * (200.0 * e / result_asc).powf(1.5).min(1.0);
            }
            if result_abs > f64::MIN_POSITIVE / (50.0 * f64::EPSILON) {
                e = e.max(50.0 * f64::EPSILON * result_abs);
            }
            value[k] = result;
            abs[k] = result_abs;
            err[k] = e;
        }
        Ok(Panel {
            a,
            b,
            root,
            value,
            abs,
            err,
        })
    }

    /// The root panel `root` = [u0 + root h, u0 + (root + 1) h], split at the breakpoints
    /// inside it.
    fn root(&mut self, root: i64, panels: &mut Vec<Panel>) -> Result<(), E> {
        let a = self.u0 + root as f64 * self.h;
        let b = a + self.h;
        // A breakpoint closer than 1 % of the root to an end or another is not a new split.
        let gap = 0.01 * self.h;
        let mut cuts = vec![a];
        for &u in &self.breakpoints_u {
            if u > a + gap && u < b - gap && u > cuts[cuts.len() - 1] + gap {
                cuts.push(u);
            }
        }
        cuts.push(b);
        for w in cuts.windows(2) {
            let p = self.panel(w[0], w[1], root)?;
            panels.push(p);
        }
        Ok(())
    }
}

/// ∫_0^∞ g_k(f) df (f in Hz) for `outputs` integrands at once, to the relative tolerance
/// of `options` (module documentation: method, tails, tolerance). `g(f, values)` fills
/// `values` (length `outputs`, zeroed before each call) with g_k(f); an error it returns
/// stops the integration and is returned as is.
///
/// # Errors
/// [`SpectralError::Parameter`] for a setting out of range or `outputs` = 0;
/// [`SpectralError::NonFinite`] for a non-finite integrand value;
/// [`SpectralError::Divergent`] where an integrand does not decay at an end (the integral
/// is infinite, e.g. the body displacement on a white-velocity road);
/// [`SpectralError::ToleranceNotMet`] when the panel bound or the frequency limits are
/// reached first, with the estimate achieved. All as `E::from`.
pub fn integrate_spectra<G, E>(
    outputs: usize,
    g: G,
    options: &SpectralOptions,
) -> Result<SpectralIntegral, E>
where
    G: FnMut(f64, &mut [f64]) -> Result<(), E>,
    E: From<SpectralError>,
{
    validate(outputs, options).map_err(E::from)?;
    let m = outputs;
    let h = std::f64::consts::LN_10 / options.panels_per_decade as f64;
    let u0 = options.lower_hz.ln();
    let roots = (((options.upper_hz.ln() - u0) / h).ceil() as i64).max(3);
    let (u_min, u_max) = (options.min_hz.ln(), options.max_hz.ln());
    // Slack for the rounding of u0 + i h against the limits.
    let slack = 1e-9 * h;
    let mut breakpoints_u: Vec<f64> = options.breakpoints_hz.iter().map(|f| f.ln()).collect();
    breakpoints_u.sort_by(f64::total_cmp);
    let mut it = Integrator {
        g,
        m,
        h,
        u0,
        breakpoints_u,
        node_values: vec![0.0; EVALUATIONS_PER_PANEL * m],
        buffer: vec![0.0; m],
        evaluations: 0,
    };
    let mut panels: Vec<Panel> = Vec::new();
    let (mut root_lo, mut root_hi) = (0i64, roots - 1);
    for r in root_lo..=root_hi {
        it.root(r, &mut panels)?;
    }
    let eps = options.relative_tolerance;
    loop {
        let band_hz = [
            (u0 + root_lo as f64 * h).exp(),
            (u0 + (root_hi + 1) as f64 * h).exp(),
        ];
        // Totals and the root panels' sums.
        let nroots = (root_hi - root_lo + 1) as usize;
        let mut root_value = vec![0.0; nroots * m];
        let mut root_abs = vec![0.0; nroots * m];
        let mut value = vec![0.0; m];
        let mut abs = vec![0.0; m];
        let mut err = vec![0.0; m];
        for p in &panels {
            let i = (p.root - root_lo) as usize;
            // Slices of the known length m, so the loop runs without bounds checks.
            let (rv, ra) = (&mut root_value[i * m..][..m], &mut root_abs[i * m..][..m]);
            let (pv, pa, pe) = (&p.value[..m], &p.abs[..m], &p.err[..m]);
            let (tv, ta, te) = (&mut value[..m], &mut abs[..m], &mut err[..m]);
            for k in 0..m {
                rv[k] += pv[k];
                ra[k] += pa[k];
                tv[k] += pv[k];
                ta[k] += pa[k];
                te[k] += pe[k];
            }
        }
        let three = |first: usize, step: isize, data: &[f64], k: usize| -> [f64; 3] {
            let at = |n: isize| data[(first as isize + n * step) as usize * m + k];
            [at(0), at(1), at(2)]
        };
        let mut tails = Vec::with_capacity(m);
        // The outermost root panel's width in f (Hz), for the oscillation bound.
        let last_width_hz = band_hz[1] * (1.0 - (-h).exp());
        for k in 0..m {
            let low = tail(three(0, 1, &root_value, k), three(0, 1, &root_abs, k));
            let oscillation = options
                .oscillation_rad_per_hz
                .get(k)
                .copied()
                .unwrap_or(0.0);
            let high = if oscillation > 0.0 {
                let outer = three(nroots - 1, -1, &root_abs, k)[0];
                let envelope = std::f64::consts::FRAC_PI_2 * outer / last_width_hz;
                Some((0.0, 2.0 * envelope / oscillation))
            } else {
                tail(
                    three(nroots - 1, -1, &root_value, k),
                    three(nroots - 1, -1, &root_abs, k),
                )
            };
            tails.push([low, high]);
        }
        let own: Vec<f64> = (0..m)
            .map(|k| {
                let t: f64 = tails[k].iter().flatten().map(|(t, _)| t.abs()).sum();
                abs[k] + t
            })
            .collect();
        let tol: Vec<f64> = (0..m)
            .map(|k| {
                let r = options.tolerance_reference.get(k).copied().unwrap_or(k);
                eps * own[k].max(own.get(r).copied().unwrap_or(own[k]))
            })
            .collect();
        let tail_err: Vec<f64> = (0..m)
            .map(|k| tails[k].iter().flatten().map(|(_, e)| e).sum())
            .collect();
        let cap_reached = panels.len() >= options.max_panels;
        let failure = |reason: &'static str, panels: usize, evaluations: usize| {
            let relative = |k: usize| (err[k] + tail_err[k]) / (tol[k] / eps);
            let k = (0..m)
                .max_by(|&i, &j| relative(i).total_cmp(&relative(j)))
                .unwrap_or(0);
            let estimate: f64 = value[k] + tails[k].iter().flatten().map(|(t, _)| t).sum::<f64>();
            E::from(SpectralError::ToleranceNotMet {
                output: k,
                estimate,
                achieved_relative_error: relative(k),
                relative_tolerance: eps,
                panels,
                evaluations,
                band_hz,
                reason,
            })
        };
        // 1. The panels first: refine until each output's panel error is within its share,
        //    so that the tails below are fitted to accurate panel integrals.
        let panels_ok = (0..m).all(|k| err[k] <= (1.0 - TAIL_SHARE) * tol[k]);
        if !panels_ok {
            if cap_reached {
                return Err(failure(
                    "the panel limit was reached",
                    panels.len(),
                    it.evaluations,
                ));
            }
            // Halve the panel with the worst error relative to its output's tolerance.
            let key = |p: &Panel| {
                p.err[..m]
                    .iter()
                    .zip(&tol[..m])
                    .map(|(&e, &t)| {
                        if t > 0.0 {
                            e / t
                        } else if e > 0.0 {
                            f64::INFINITY
                        } else {
                            0.0
                        }
                    })
                    .fold(0.0, f64::max)
            };
            // The last panel of the largest key (as `Iterator::max_by`), each key computed
            // once.
            let mut worst = 0;
            let mut worst_key = f64::NEG_INFINITY;
            for (i, p) in panels.iter().enumerate() {
                let k = key(p);
                if k.total_cmp(&worst_key) != std::cmp::Ordering::Less {
                    worst = i;
                    worst_key = k;
                }
            }
            let (a, b, root) = (panels[worst].a, panels[worst].b, panels[worst].root);
            let mid = 0.5 * (a + b);
            if !(mid > a && mid < b)
                || (b - a) <= 64.0 * f64::EPSILON * a.abs().max(b.abs()).max(1.0)
            {
                return Err(failure(
                    "a panel became too narrow to halve (the integrand is not smooth there)",
                    panels.len(),
                    it.evaluations,
                ));
            }
            panels.swap_remove(worst);
            let left = it.panel(a, mid, root)?;
            let right = it.panel(mid, b, root)?;
            panels.push(left);
            panels.push(right);
            continue;
        }
        // 2. The tails: extend the band where a tail does not decay or its error is above
        //    its share.
        let needs = |end: usize| {
            (0..m).any(|k| match tails[k][end] {
                None => true,
                Some((_, e)) => e > TAIL_SHARE * tol[k],
            })
        };
        let can_extend = [
            u0 + (root_lo - 1) as f64 * h >= u_min - slack,
            u0 + (root_hi + 2) as f64 * h <= u_max + slack,
        ];
        if !cap_reached {
            let mut extended = false;
            if needs(0) && can_extend[0] {
                root_lo -= 1;
                it.root(root_lo, &mut panels)?;
                extended = true;
            }
            if needs(1) && can_extend[1] {
                root_hi += 1;
                it.root(root_hi, &mut panels)?;
                extended = true;
            }
            if extended {
                continue;
            }
        }
        // A tail that does not decay at a frequency limit: the integral does not exist
        // (or not within the limits).
        for (end, tail_end) in [(0usize, TailEnd::Low), (1, TailEnd::High)] {
            if can_extend[end] {
                continue;
            }
            if let Some(k) = (0..m).find(|&k| tails[k][end].is_none()) {
                let a = if end == 0 {
                    three(0, 1, &root_abs, k)
                } else {
                    three(nroots - 1, -1, &root_abs, k)
                };
                // a[0]/a[1] = e^{∓(β + 1) h} for g ∝ f^β (low end: −, high end: +).
                let ln_ratio = (a[0] / a[1]).ln();
                let exponent = if end == 0 {
                    -ln_ratio / h - 1.0
                } else {
                    ln_ratio / h - 1.0
                };
                return Err(SpectralError::Divergent {
                    output: k,
                    end: tail_end,
                    frequency_hz: band_hz[end],
                    exponent,
                }
                .into());
            }
        }
        let met =
            (0..m).all(|k| tails[k].iter().all(Option::is_some) && err[k] + tail_err[k] <= tol[k]);
        if met {
            let low_tails: Vec<f64> = tails.iter().map(|t| t[0].map_or(0.0, |x| x.0)).collect();
            let high_tails: Vec<f64> = tails.iter().map(|t| t[1].map_or(0.0, |x| x.0)).collect();
            return Ok(SpectralIntegral {
                values: (0..m)
                    .map(|k| value[k] + low_tails[k] + high_tails[k])
                    .collect(),
                error_estimates: (0..m).map(|k| err[k] + tail_err[k]).collect(),
                absolute_integrals: own.clone(),
                low_tails,
                high_tails,
                band_hz,
                panels: panels.len(),
                evaluations: it.evaluations,
            });
        }
        return Err(failure(
            if cap_reached {
                "the panel limit was reached"
            } else {
                "a tail beyond the frequency limits is too large (widen min_hz/max_hz)"
            },
            panels.len(),
            it.evaluations,
        ));
    }
}

fn validate(outputs: usize, o: &SpectralOptions) -> Result<(), SpectralError> {
    let fail = |name: &str, value: f64, unit: &'static str, accepted: String| {
        Err(SpectralError::Parameter(ParameterError::new(
            name, value, unit, accepted,
        )))
    };
    if outputs == 0 {
        return fail("outputs", 0.0, "", "at least 1 integrand".into());
    }
    let eps = o.relative_tolerance;
    if !(eps.is_finite() && (MIN_RELATIVE_TOLERANCE..=0.1).contains(&eps)) {
        return fail(
            "relative_tolerance",
            eps,
            "",
            format!("a number from {MIN_RELATIVE_TOLERANCE:e} to 0.1"),
        );
    }
    let max_hz_limit = super::frequency::MAX_FREQUENCY_HZ;
    if !(o.min_hz.is_finite() && o.min_hz > 0.0) {
        return fail("min_hz", o.min_hz, "Hz", "a finite frequency > 0 Hz".into());
    }
    if !(o.lower_hz.is_finite() && o.lower_hz >= o.min_hz) {
        return fail(
            "lower_hz",
            o.lower_hz,
            "Hz",
            format!("a finite frequency ≥ min_hz = {} Hz", o.min_hz),
        );
    }
    if !(o.upper_hz.is_finite() && o.upper_hz > o.lower_hz) {
        return fail(
            "upper_hz",
            o.upper_hz,
            "Hz",
            format!("a finite frequency > lower_hz = {} Hz", o.lower_hz),
        );
    }
    if !(o.max_hz >= o.upper_hz && o.max_hz <= max_hz_limit) {
        return fail(
            "max_hz",
            o.max_hz,
            "Hz",
            format!(
                "a frequency from upper_hz = {} Hz to {max_hz_limit:e} Hz",
                o.upper_hz
            ),
        );
    }
    if !(1..=100).contains(&o.panels_per_decade) {
        return fail(
            "panels_per_decade",
            o.panels_per_decade as f64,
            "",
            "an integer from 1 to 100".into(),
        );
    }
    if !(3..=100_000).contains(&o.max_panels) {
        return fail(
            "max_panels",
            o.max_panels as f64,
            "",
            "an integer from 3 to 100000".into(),
        );
    }
    if let Some(&f) = o
        .breakpoints_hz
        .iter()
        .find(|f| !(f.is_finite() && **f > 0.0))
    {
        return fail(
            "breakpoints_hz",
            f,
            "Hz",
            "finite frequencies > 0 Hz".into(),
        );
    }
    if let Some(&k) = o
        .oscillation_rad_per_hz
        .iter()
        .find(|k| !(k.is_finite() && **k >= 0.0))
    {
        return fail(
            "oscillation_rad_per_hz",
            k,
            "rad/Hz",
            "finite values ≥ 0 (0: not oscillating)".into(),
        );
    }
    if !(o.oscillation_rad_per_hz.is_empty() || o.oscillation_rad_per_hz.len() == outputs) {
        return fail(
            "oscillation_rad_per_hz",
            o.oscillation_rad_per_hz.len() as f64,
            "",
            format!("empty, or one value for each of the {outputs} outputs"),
        );
    }
    let refs = &o.tolerance_reference;
    if !(refs.is_empty() || refs.len() == outputs) || refs.iter().any(|&r| r >= outputs) {
        return fail(
            "tolerance_reference",
            refs.len() as f64,
            "",
            format!("empty, or one output index below {outputs} for each of the {outputs} outputs"),
        );
    }
    Ok(())
}
