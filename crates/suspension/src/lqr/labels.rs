//! The labels of every gain and coefficient of the LQR designs, defined once: the symbol
//! the thesis uses, the signal it multiplies, a short description and the SI unit.
//!
//! [`GainLabel::label`] gives the table form `k1 (on x1 − x0)`, [`GainLabel::named`] the
//! form `ka, body-acceleration gain`. The designs pair them with their values:
//! [`StandardLqr::labelled_gain`](super::StandardLqr::labelled_gain),
//! [`SubOptimalCoefficients::labelled`](super::SubOptimalCoefficients::labelled),
//! [`FiveSignalCoefficients::labelled`](super::FiveSignalCoefficients::labelled),
//! [`FrequencyShapedLqr::labelled_gain`](super::FrequencyShapedLqr::labelled_gain),
//! [`FrequencyShapedLqr::labelled_coefficients`](super::FrequencyShapedLqr::labelled_coefficients)
//! and [`PhysicalSignalLaw::labelled_coefficients`](super::PhysicalSignalLaw::labelled_coefficients).
//!
//! State names: x0 road, x1 axle and x2 body displacement, x3 axle and x4 body velocity,
//! x1'' and x2'' the accelerations, ∫(x2 − x1) dt the frequency-shaped filter's integral.

/// The label of one gain or coefficient.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct GainLabel {
    /// The thesis's symbol, e.g. `k1`, `ka`, `K5`, `C2`; for the sub-optimal and
    /// five-signal coefficients also their JSON key.
    pub symbol: &'static str,
    /// The signal it multiplies, e.g. `x1 − x0`, `x2''`.
    pub signal: &'static str,
    /// A short description, e.g. `body-acceleration gain`.
    pub description: &'static str,
    /// SI unit of the gain, e.g. `N/m`, `N·s/m`, `kg`, `N/(m·s)`.
    pub unit: &'static str,
}

impl GainLabel {
    /// The table form `symbol (on signal)`, e.g. `k1 (on x1 − x0)`.
    pub fn label(&self) -> String {
        format!("{} (on {})", self.symbol, self.signal)
    }

    /// The named form `symbol, description`, e.g. `ka, body-acceleration gain`.
    pub fn named(&self) -> String {
        format!("{}, {}", self.symbol, self.description)
    }
}

const fn label(
    symbol: &'static str,
    signal: &'static str,
    description: &'static str,
    unit: &'static str,
) -> GainLabel {
    GainLabel {
        symbol,
        signal,
        description,
        unit,
    }
}

/// The standard LQR gain K of thesis eq 2.8, 4.3 on x̂ = [x1 − x0, x2 − x0, x3, x4]
/// ([`StandardLqr::gain`](super::StandardLqr::gain)).
pub const STANDARD_GAIN: [GainLabel; 4] = [
    label("k1", "x1 − x0", "axle-to-road displacement gain", "N/m"),
    label("k2", "x2 − x0", "body-to-road displacement gain", "N/m"),
    label("k3", "x3", "axle-velocity gain", "N·s/m"),
    label("k4", "x4", "body-velocity gain", "N·s/m"),
];

/// The coefficients ks, ka, kd, kv of the sub-optimal law, thesis eq 2.18
/// ([`SubOptimalCoefficients`](super::SubOptimalCoefficients), in its field order):
/// `u = ks (x1 − x2) + kd (x3 − x4) + kv x4 + ka x2''`.
pub const SUB_OPTIMAL_COEFFICIENTS: [GainLabel; 4] = [
    label("ks", "x1 − x2", "spring stiffness", "N/m"),
    label("ka", "x2''", "body-acceleration gain", "kg"),
    label("kd", "x3 − x4", "relative-velocity gain", "N·s/m"),
    label("kv", "x4", "body-velocity gain", "N·s/m"),
];

/// The coefficients ks, ka, kb, kd, kv of the five-signal law, thesis eq 2.22
/// ([`FiveSignalCoefficients`](super::FiveSignalCoefficients), in its field order):
/// `u = ks (x1 − x2) + kd (x3 − x4) + kv x3 + ka x2'' + kb x1''`.
pub const FIVE_SIGNAL_COEFFICIENTS: [GainLabel; 5] = [
    label("ks", "x1 − x2", "spring stiffness", "N/m"),
    label("ka", "x2''", "body-acceleration gain", "kg"),
    label("kb", "x1''", "axle-acceleration gain", "kg"),
    label("kd", "x3 − x4", "relative-velocity gain", "N·s/m"),
    label("kv", "x3", "axle-velocity gain", "N·s/m"),
];

/// The frequency-shaped gain Ka of thesis eq 2.35, 4.10 on
/// x̂a = [x1 − x0, x2 − x0, x3, x4, ∫(x2 − x1) dt]
/// ([`FrequencyShapedLqr::gain`](super::FrequencyShapedLqr::gain)).
pub const FREQUENCY_SHAPED_GAIN: [GainLabel; 5] = [
    label("K1", "x1 − x0", "axle-to-road displacement gain", "N/m"),
    label("K2", "x2 − x0", "body-to-road displacement gain", "N/m"),
    label("K3", "x3", "axle-velocity gain", "N·s/m"),
    label("K4", "x4", "body-velocity gain", "N·s/m"),
    label("K5", "∫(x2 − x1) dt", "integral-of-travel gain", "N/(m·s)"),
];

/// The physical-signal coefficients C1..C5 of thesis eq 2.37, 4.10
/// ([`FrequencyShapedLqr::coefficients`](super::FrequencyShapedLqr::coefficients),
/// [`PhysicalSignalLaw::coefficients`](super::PhysicalSignalLaw::coefficients)).
pub const FREQUENCY_SHAPED_COEFFICIENTS: [GainLabel; 5] = [
    label("C1", "x1''", "axle-acceleration coefficient", "kg"),
    label("C2", "x2 − x1", "relative-displacement coefficient", "N/m"),
    label("C3", "x3", "axle-velocity coefficient", "N·s/m"),
    label("C4", "x4 − x3", "relative-velocity coefficient", "N·s/m"),
    label(
        "C5",
        "∫(x2 − x1) dt",
        "integral-of-travel coefficient",
        "N/(m·s)",
    ),
];

/// `labels` paired with `values`, as many pairs as the shorter of the two has.
pub(crate) fn pair<'a>(
    labels: &'static [GainLabel],
    values: &'a [f64],
) -> impl Iterator<Item = (&'static GainLabel, f64)> + 'a {
    labels.iter().zip(values.iter().copied())
}
