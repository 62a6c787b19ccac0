//! Comfort reactions to a weighted r.m.s. acceleration, ISO 2631-1:1997 Annex C,
//! as docs/model.md section 3.3 states them. The ranges overlap on purpose, so a value can belong to two
//! reactions.
//!
//! | reaction                | a_w (m/s²)   |
//! |-------------------------|--------------|
//! | not uncomfortable       | < 0.315      |
//! | a little uncomfortable  | 0.315 – 0.63 |
//! | fairly uncomfortable    | 0.5 – 1      |
//! | uncomfortable           | 0.8 – 1.6    |
//! | very uncomfortable      | 1.25 – 2.5   |
//! | extremely uncomfortable | > 2          |
//!
//! The "x – y" ranges are read as closed intervals and "< 0.315", "> 2" as strict bounds.
//! The upper bound 2.5 m/s² of "very uncomfortable" is unverified against the primary text
//! (docs/model.md section 3.3). Every a_w ≥ 0 lies in at least one range.

use std::fmt;

use super::ComfortError;

/// A comfort reaction of ISO 2631-1:1997 Annex C (docs/model.md section 3.3), in increasing order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum ComfortReaction {
    /// a_w < 0.315 m/s².
    NotUncomfortable,
    /// 0.315 m/s² ≤ a_w ≤ 0.63 m/s².
    ALittleUncomfortable,
    /// 0.5 m/s² ≤ a_w ≤ 1 m/s².
    FairlyUncomfortable,
    /// 0.8 m/s² ≤ a_w ≤ 1.6 m/s².
    Uncomfortable,
    /// 1.25 m/s² ≤ a_w ≤ 2.5 m/s² (the 2.5 m/s² bound is unverified, docs/model.md section 3.3).
    VeryUncomfortable,
    /// a_w > 2 m/s².
    ExtremelyUncomfortable,
}

impl ComfortReaction {
    /// All reactions, in increasing order.
    pub const ALL: [ComfortReaction; 6] = [
        ComfortReaction::NotUncomfortable,
        ComfortReaction::ALittleUncomfortable,
        ComfortReaction::FairlyUncomfortable,
        ComfortReaction::Uncomfortable,
        ComfortReaction::VeryUncomfortable,
        ComfortReaction::ExtremelyUncomfortable,
    ];

    /// The lower bound of the range (m/s²), `None` for "not uncomfortable" (which starts
    /// at 0 m/s²). Inclusive except for "extremely uncomfortable" (a_w > 2 m/s²).
    pub fn lower_bound_m_per_s2(self) -> Option<f64> {
        match self {
            ComfortReaction::NotUncomfortable => None,
            ComfortReaction::ALittleUncomfortable => Some(0.315),
            ComfortReaction::FairlyUncomfortable => Some(0.5),
            ComfortReaction::Uncomfortable => Some(0.8),
            ComfortReaction::VeryUncomfortable => Some(1.25),
            ComfortReaction::ExtremelyUncomfortable => Some(2.0),
        }
    }

    /// The upper bound of the range (m/s²), `None` for "extremely uncomfortable" (no upper
    /// bound). Inclusive except for "not uncomfortable" (a_w < 0.315 m/s²).
    pub fn upper_bound_m_per_s2(self) -> Option<f64> {
        match self {
            ComfortReaction::NotUncomfortable => Some(0.315),
            ComfortReaction::ALittleUncomfortable => Some(0.63),
            ComfortReaction::FairlyUncomfortable => Some(1.0),
            ComfortReaction::Uncomfortable => Some(1.6),
            ComfortReaction::VeryUncomfortable => Some(2.5),
            ComfortReaction::ExtremelyUncomfortable => None,
        }
    }

    /// Whether the weighted r.m.s. acceleration `a_w_m_per_s2` (m/s²) lies in this
    /// reaction's range. False for a negative or non-finite value.
    pub fn contains(self, a_w_m_per_s2: f64) -> bool {
        let a = a_w_m_per_s2;
        if !(a.is_finite() && a >= 0.0) {
            return false;
        }
        match self {
            ComfortReaction::NotUncomfortable => a < 0.315,
            ComfortReaction::ExtremelyUncomfortable => a > 2.0,
            _ => {
                // The middle ranges are closed and both bounds exist.
                let lo = self.lower_bound_m_per_s2().unwrap_or(0.0);
                let hi = self.upper_bound_m_per_s2().unwrap_or(f64::MAX);
                lo <= a && a <= hi
            }
        }
    }

    /// A kebab-case key: `not-uncomfortable`, `a-little-uncomfortable`,
    /// `fairly-uncomfortable`, `uncomfortable`, `very-uncomfortable`,
    /// `extremely-uncomfortable`.
    pub fn key(self) -> &'static str {
        match self {
            ComfortReaction::NotUncomfortable => "not-uncomfortable",
            ComfortReaction::ALittleUncomfortable => "a-little-uncomfortable",
            ComfortReaction::FairlyUncomfortable => "fairly-uncomfortable",
            ComfortReaction::Uncomfortable => "uncomfortable",
            ComfortReaction::VeryUncomfortable => "very-uncomfortable",
            ComfortReaction::ExtremelyUncomfortable => "extremely-uncomfortable",
        }
    }

    /// The words of ISO 2631-1 Annex C, e.g. `a little uncomfortable` (also `Display`).
    pub fn label(self) -> &'static str {
        match self {
            ComfortReaction::NotUncomfortable => "not uncomfortable",
            ComfortReaction::ALittleUncomfortable => "a little uncomfortable",
            ComfortReaction::FairlyUncomfortable => "fairly uncomfortable",
            ComfortReaction::Uncomfortable => "uncomfortable",
            ComfortReaction::VeryUncomfortable => "very uncomfortable",
            ComfortReaction::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }
}

impl fmt::Display for ComfortReaction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

/// Every comfort reaction whose range contains the weighted r.m.s. acceleration
/// `a_w_m_per_s2` (m/s²), in increasing order: one or two, since the ranges overlap
/// (ISO 2631-1:1997 Annex C; docs/model.md section 3.3).
///
/// # Errors
/// [`ComfortError::WeightedAcceleration`] for a negative or non-finite value.
pub fn comfort_reactions(a_w_m_per_s2: f64) -> Result<Vec<ComfortReaction>, ComfortError> {
    if !(a_w_m_per_s2.is_finite() && a_w_m_per_s2 >= 0.0) {
        return Err(ComfortError::WeightedAcceleration {
            value_m_per_s2: a_w_m_per_s2,
        });
    }
    Ok(ComfortReaction::ALL
        .into_iter()
        .filter(|r| r.contains(a_w_m_per_s2))
        .collect())
}

/// The comfort reactions of [`comfort_reactions`] joined with `" / "`, e.g.
/// `"a little uncomfortable / fairly uncomfortable"` for 0.55 m/s².
///
/// # Errors
/// [`ComfortError::WeightedAcceleration`] for a negative or non-finite value.
pub fn comfort_label(a_w_m_per_s2: f64) -> Result<String, ComfortError> {
    Ok(comfort_reactions(a_w_m_per_s2)?
        .iter()
        .map(|r| r.label())
        .collect::<Vec<_>>()
        .join(" / "))
}
