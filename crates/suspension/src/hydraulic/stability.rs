//! Small-signal stability of the whole rig at rest: the eigenvalues of the analytic
//! Jacobian at null, grouped into modes (frequency, damping ratio, growth rate).
//!
//! The load-blocked force loop of [`force_loop_diagnosis`](super::force_loop_diagnosis)
//! is first order, so it cannot show what a lag in the error path does. With a drive
//! filter (docs/model.md section 2.5: "check the stability of the force loop with it") or a
//! valve lag, the phase lag at the hydraulic resonance of the two masses on the oil
//! column, sqrt(k_h (1/M1 + 1/M2))/2π (110 Hz on the rig), turns the loop's damping of
//! that mode negative. Only the eigenvalues of the whole closed loop tell whether the
//! mode's own damping (leakage, friction) wins; this module reports them.

use nalgebra::Complex;

use super::{HydraulicError, HydraulicModel, Linearisation};

/// One mode of the linearised closed loop: a real eigenvalue, or a complex pair
/// (listed once, with Im λ > 0).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct Mode {
    /// The eigenvalue λ (1/s); Im λ ≥ 0.
    #[cfg_attr(
        feature = "serde",
        serde(serialize_with = "crate::linalg::serialization::complex"),
        schemars(with = "crate::linalg::serialization::ComplexSchema")
    )]
    #[cfg_attr(feature = "serde", serde(rename = "eigenvalue_per_s"))]
    pub eigenvalue: Complex<f64>,
    /// |λ|/(2π), the undamped natural frequency (Hz); 0 for λ = 0.
    pub natural_frequency_hz: f64,
    /// Im λ/(2π), the frequency of the oscillation (Hz); 0 for a real mode.
    pub damped_frequency_hz: f64,
    /// ζ = −Re λ/|λ| (dimensionless): 1 for a decaying real mode, < 0 for a growing
    /// mode; 0 for a neutral mode (and for λ = 0).
    pub damping_ratio: f64,
    /// Re λ (1/s): the amplitude varies as exp(Re λ · t).
    pub growth_rate_per_s: f64,
    /// True if |Re λ| is within the rounding allowance of the eigenvalue computation
    /// (see [`RestStability::rounding_per_s`]): a neutral mode, such as the mean chamber
    /// pressure of a closed, leak-free valve, neither grows nor decays.
    pub neutral: bool,
}

impl Mode {
    /// True if the mode grows: Re λ above the rounding allowance.
    pub fn is_growing(&self) -> bool {
        !self.neutral && self.growth_rate_per_s > 0.0
    }

    /// ln 2 / Re λ, the time for a growing mode's amplitude to double (s); `None` if the
    /// mode does not grow.
    pub fn doubling_time_s(&self) -> Option<f64> {
        self.is_growing()
            .then(|| std::f64::consts::LN_2 / self.growth_rate_per_s)
    }
}

/// The verdict on the rig's small-signal stability at rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum StabilityVerdict {
    /// Every mode decays.
    Stable,
    /// No mode grows, but some are neutral (within rounding of Re λ = 0).
    Neutral,
    /// At least one mode grows.
    Unstable,
}

/// The linearised closed loop at rest, mode by mode.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct RestStability {
    /// The linearisation the modes come from (the state, the Jacobian, the eigenvalues).
    pub linearisation: Linearisation,
    /// The modes, least damped first: growing modes by decreasing growth rate, then
    /// neutral, then decaying ones by increasing damping ratio.
    pub modes: Vec<Mode>,
    /// The allowance on |Re λ| below which a mode counts as neutral (1/s):
    /// 1e−9 · max|λ|, well above the backward error of the eigenvalue computation
    /// (a few ulp of ‖A‖, and ‖A‖ ≈ max|λ| for this nearly normal scaling) and far below
    /// any physical damping the model represents.
    #[cfg_attr(feature = "serde", serde(rename = "neutral_allowance_per_s"))]
    pub rounding_per_s: f64,
    /// Stable, neutral or unstable.
    pub verdict: StabilityVerdict,
}

impl RestStability {
    /// The growing modes (those of [`Mode::is_growing`]), fastest-growing first.
    pub fn growing_modes(&self) -> impl Iterator<Item = &Mode> {
        self.modes.iter().filter(|m| m.is_growing())
    }

    /// The undamped oscillations: neutral modes with a frequency (Im λ > 0). After a
    /// disturbance they ring on, so a sinusoidal response from rest never settles.
    pub fn undamped_oscillations(&self) -> impl Iterator<Item = &Mode> {
        self.modes
            .iter()
            .filter(|m| m.neutral && m.damped_frequency_hz > 0.0)
    }

    /// The least-damped mode that is not neutral: the fastest-growing one if any grows,
    /// otherwise the decaying mode with the smallest damping ratio; `None` if every mode
    /// is neutral.
    pub fn least_damped(&self) -> Option<&Mode> {
        self.modes.iter().find(|m| !m.neutral)
    }
}

/// Relative allowance on |Re λ| for a neutral mode (see
/// [`RestStability::rounding_per_s`]).
const NEUTRAL_RELATIVE: f64 = 1e-9;

impl HydraulicModel {
    /// The small-signal stability of the closed loop at rest: the analytic Jacobian at
    /// null (the zero state with both chambers at `initial_chamber_pressure`, every
    /// optional state 0, t = 0), its eigenvalues grouped into modes.
    ///
    /// Null is the equilibrium on a flat road (no force asked, none made, the spool
    /// centred, no flow). With `integrator_offset` ≠ 0 the loop settles at a travel of
    /// the offset instead; the linearisation is still taken at null, which differs from
    /// that point only through the chamber volumes (a relative change of A·δ/V).
    ///
    /// The road does not enter the Jacobian (x0 is an input), so the model's road does
    /// not matter. Errors as [`linearise`](Self::linearise).
    pub fn rest_stability(&self) -> Result<RestStability, HydraulicError> {
        let x = self.initial_state_sine();
        let linearisation = self.linearise(0.0, &x)?;
        Ok(classify(linearisation))
    }
}

/// Group the eigenvalues of a linearisation into modes and give the verdict.
pub fn classify(linearisation: Linearisation) -> RestStability {
    let rounding = NEUTRAL_RELATIVE * linearisation.fastest_eigenvalue_magnitude;
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut modes: Vec<Mode> = linearisation
        .eigenvalues
        .iter()
        // A complex pair appears once (Im λ > 0); a real eigenvalue (Im λ within
        // rounding of 0) once. The eigenvalue routine returns exact conjugate pairs.
        .filter(|z| z.im > rounding || z.im.abs() <= rounding)
        .map(|&z| {
            let magnitude = z.norm();
            let neutral = z.re.abs() <= rounding;
            let real = z.im.abs() <= rounding;
            Mode {
                eigenvalue: if real { Complex::new(z.re, 0.0) } else { z },
                natural_frequency_hz: magnitude / two_pi,
                damped_frequency_hz: if real { 0.0 } else { z.im / two_pi },
                damping_ratio: if neutral || magnitude == 0.0 {
                    0.0
                } else {
                    -z.re / magnitude
                },
                growth_rate_per_s: z.re,
                neutral,
            }
        })
        .collect();
    modes.sort_by(|a, b| {
        let rank = |m: &Mode| {
            if m.is_growing() {
                0
            } else if m.neutral {
                1
            } else {
                2
            }
        };
        rank(a).cmp(&rank(b)).then_with(|| {
            if rank(a) == 0 {
                b.growth_rate_per_s.total_cmp(&a.growth_rate_per_s)
            } else {
                a.damping_ratio.total_cmp(&b.damping_ratio)
            }
        })
    });
    let verdict = if modes.iter().any(Mode::is_growing) {
        StabilityVerdict::Unstable
    } else if modes.iter().any(|m| m.neutral) {
        StabilityVerdict::Neutral
    } else {
        StabilityVerdict::Stable
    };
    RestStability {
        linearisation,
        modes,
        rounding_per_s: rounding,
        verdict,
    }
}
