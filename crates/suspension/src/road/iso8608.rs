//! ISO 8608:2016 road roughness classes and the displacement PSD (docs/model.md section 3.2).
//!
//! One-sided displacement PSD in spatial frequency n (cycles/m):
//! Gd(n) = Gd(n0) (n/n0)^−w with n0 = 0.1 cycles/m and waviness w (2 for the classes).
//! At a constant speed V the road seen by the wheel is z(t) = z(V t), with the one-sided
//! temporal PSD G_z(f) = Gd(f/V)/V (m²/Hz). For w = 2 this is Gd(n0) n0² V / f², so the
//! road *velocity* is white with one-sided PSD 4π² n0² Gd(n0) V and two-sided intensity
//! q = 2π² n0² Gd(n0) V (docs/model.md section 3.1, 3.2).
//!
//! The thesis (section 2.2) writes the spectrum as S(Ω) = θ Ω^−n, one-sided in cycles/m,
//! so θ = Gd(n0) n0^w (θ = n0² Gd(n0) for n = 2) and q = 2π² θ V.

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

use super::{finite_result, require_band, require_positive, RoadError};

/// ISO 8608 road class, A (very good) to H (very poor).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub enum RoadClass {
    /// Gd(n0) = 16e−6 m³ (geometric mean), below 32e−6 m³.
    A,
    /// Gd(n0) = 64e−6 m³, from 32e−6 to 128e−6 m³.
    B,
    /// Gd(n0) = 256e−6 m³, from 128e−6 to 512e−6 m³.
    C,
    /// Gd(n0) = 1024e−6 m³, from 512e−6 to 2048e−6 m³.
    D,
    /// Gd(n0) = 4096e−6 m³, from 2048e−6 to 8192e−6 m³.
    E,
    /// Gd(n0) = 16384e−6 m³, from 8192e−6 to 32768e−6 m³.
    F,
    /// Gd(n0) = 65536e−6 m³, from 32768e−6 to 131072e−6 m³.
    G,
    /// Gd(n0) = 262144e−6 m³, from 131072e−6 m³ (ISO 8608 gives no upper limit).
    H,
}

/// Geometric means Gd(n0) of classes A–H (m³), ISO 8608:2016 table 1 (docs/model.md section 3.2).
const GEOMETRIC_MEAN_M3: [f64; 8] = [
    16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6, 16384e-6, 65536e-6, 262144e-6,
];

impl RoadClass {
    /// All classes, A to H.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    fn index(self) -> usize {
        self as usize
    }

    /// The class letter, `'A'` to `'H'`.
    pub fn letter(self) -> char {
        ['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'][self.index()]
    }

    /// The class value Gd(n0) (m³) at n0 = 0.1 cycles/m: the geometric mean of the class,
    /// 16e−6 · 4^k m³ for the k-th class (A 16e−6 … H 262144e−6), ISO 8608:2016 table 1
    /// (docs/model.md section 3.2). These are the class *means*, not the upper limits that some public
    /// code uses.
    pub fn geometric_mean_psd(self) -> f64 {
        GEOMETRIC_MEAN_M3[self.index()]
    }

    /// Class limits of Gd(n0) (m³) as (lower, upper): the geometric midpoints between
    /// neighbouring class means, √(Gd_k Gd_{k+1}) = 2 Gd_k (32e−6, 128e−6, 512e−6, …),
    /// ISO 8608:2016 table 1 (docs/model.md section 3.2). ISO gives class A only as "below 32e−6 m³", so
    /// its lower limit is returned as 0 m³ (a PSD is not negative); ISO gives class H only
    /// as "from 131072e−6 m³", so its upper limit is `None`.
    pub fn limits(self) -> (f64, Option<f64>) {
        let mean = self.geometric_mean_psd();
        let lower = if self == RoadClass::A {
            0.0
        } else {
            mean / 2.0
        };
        let upper = if self == RoadClass::H {
            None
        } else {
            Some(2.0 * mean)
        };
        (lower, upper)
    }

    /// The class whose limits contain `displacement_psd_at_reference_m3` = Gd(n0) (m³):
    /// lower ≤ Gd(n0) < upper (see [`RoadClass::limits`]). Accepts a finite Gd(n0) > 0 m³.
    pub fn classify(displacement_psd_at_reference_m3: f64) -> Result<RoadClass, RoadError> {
        let gd = displacement_psd_at_reference_m3;
        require_positive(
            "displacement PSD Gd(n0)",
            gd,
            "m³",
            "a finite number > 0 m³",
        )?;
        Ok(RoadClass::ALL
            .into_iter()
            .find(|class| class.limits().1.is_none_or(|upper| gd < upper))
            .unwrap_or(RoadClass::H))
    }
}

impl fmt::Display for RoadClass {
    /// The class letter, `A` to `H`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

impl FromStr for RoadClass {
    type Err = RoadError;

    /// One letter A–H, case-insensitive, surrounding white space ignored.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let trimmed = s.trim();
        let mut chars = trimmed.chars();
        if let (Some(c), None) = (chars.next(), chars.next()) {
            let upper = c.to_ascii_uppercase();
            if let Some(class) = RoadClass::ALL.into_iter().find(|k| k.letter() == upper) {
                return Ok(class);
            }
        }
        Err(RoadError::UnknownClass {
            given: s.to_string(),
        })
    }
}

/// An ISO 8608 road spectrum Gd(n) = Gd(n0) (n/n0)^−w (one-sided, m³ = m²/(cycles/m)),
/// n0 = [`IsoRoad::REFERENCE_SPATIAL_FREQUENCY`] = 0.1 cycles/m (ISO 8608:2016, docs/model.md section 3.2).
///
/// The fields are public plain data; every method validates them first
/// ([`IsoRoad::validate`]) and returns an error instead of a non-finite value.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct IsoRoad {
    /// Gd(n0): one-sided displacement PSD at n0 = 0.1 cycles/m (m³). Finite, > 0.
    pub displacement_psd_at_reference_m3: f64,
    /// Waviness w, the (positive) slope of the PSD on log–log axes (1). ISO 8608 uses 2.
    /// Finite, > 0.
    pub waviness: f64,
}

impl IsoRoad {
    /// n0 = 0.1 cycles/m, the reference spatial frequency of ISO 8608 (cycles/m).
    pub const REFERENCE_SPATIAL_FREQUENCY: f64 = 0.1;

    /// The ISO 8608 class waviness w = 2 (1).
    pub const DEFAULT_WAVINESS: f64 = 2.0;

    /// A road with Gd(n0) = `displacement_psd_at_reference_m3` (m³) and waviness
    /// `waviness` (1), both finite and > 0.
    pub fn new(displacement_psd_at_reference_m3: f64, waviness: f64) -> Result<Self, RoadError> {
        let road = Self {
            displacement_psd_at_reference_m3,
            waviness,
        };
        road.validate()?;
        Ok(road)
    }

    /// The class's road: Gd(n0) = [`RoadClass::geometric_mean_psd`], w = 2.
    pub fn from_class(class: RoadClass) -> Self {
        Self {
            displacement_psd_at_reference_m3: class.geometric_mean_psd(),
            waviness: Self::DEFAULT_WAVINESS,
        }
    }

    /// The road of the thesis form S(n) = θ n^−exponent (thesis section 2.2; one-sided in
    /// cycles/m), i.e. Gd(n0) = θ n0^−w with w = `exponent`. `theta` is in
    /// m³ (cycles/m)^w, which is m for w = 2 (cycles are pure numbers); `exponent` is 1.
    /// Both finite and > 0.
    pub fn from_thesis(theta: f64, exponent: f64) -> Result<Self, RoadError> {
        require_positive("thesis θ", theta, "m³·(cycles/m)^w", "a finite number > 0")?;
        require_positive("thesis exponent", exponent, "1", "a finite number > 0")?;
        let gd = finite_result(
            "displacement PSD Gd(n0) = θ n0^−w",
            theta * Self::REFERENCE_SPATIAL_FREQUENCY.powf(-exponent),
        )?;
        Self::new(gd, exponent)
    }

    /// `Ok(())` when Gd(n0) and w are finite and > 0.
    pub fn validate(&self) -> Result<(), RoadError> {
        require_positive(
            "displacement PSD Gd(n0)",
            self.displacement_psd_at_reference_m3,
            "m³",
            "a finite number > 0 m³",
        )?;
        require_positive("waviness w", self.waviness, "1", "a finite number > 0")
    }

    /// The thesis's θ = Gd(n0) n0^w (thesis section 2.2, docs/model.md section 3.2), in m³ (cycles/m)^w
    /// (m for w = 2): the coefficient of S(n) = θ n^−w.
    pub fn thesis_theta(&self) -> Result<f64, RoadError> {
        self.validate()?;
        finite_result(
            "thesis θ",
            self.displacement_psd_at_reference_m3
                * Self::REFERENCE_SPATIAL_FREQUENCY.powf(self.waviness),
        )
    }

    /// One-sided displacement PSD Gd(n) = Gd(n0) (n/n0)^−w (m³) at the spatial frequency
    /// `n_cycles_per_m` (finite, > 0 cycles/m); ISO 8608:2016 eq. (docs/model.md section 3.2).
    pub fn spatial_psd(&self, n_cycles_per_m: f64) -> Result<f64, RoadError> {
        self.validate()?;
        require_positive(
            "spatial frequency",
            n_cycles_per_m,
            "cycles/m",
            "a finite number > 0 cycles/m",
        )?;
        finite_result("displacement PSD Gd(n)", self.psd_unchecked(n_cycles_per_m))
    }

    /// Gd(n) without validation, for callers that validated the road and n.
    pub(crate) fn psd_unchecked(&self, n_cycles_per_m: f64) -> f64 {
        self.displacement_psd_at_reference_m3
            * (n_cycles_per_m / Self::REFERENCE_SPATIAL_FREQUENCY).powf(-self.waviness)
    }

    /// One-sided temporal PSD of the road displacement seen at speed V:
    /// G_z(f) = Gd(f/V)/V (m²/Hz), at the frequency `f_hz` (Hz) and the speed
    /// `speed_m_per_s` (m/s), both finite and > 0. For w = 2: G_z(f) = Gd(n0) n0² V / f²
    /// (docs/model.md section 3.2).
    pub fn temporal_psd(&self, f_hz: f64, speed_m_per_s: f64) -> Result<f64, RoadError> {
        self.validate()?;
        require_positive("frequency", f_hz, "Hz", "a finite number > 0 Hz")?;
        require_speed(speed_m_per_s)?;
        finite_result(
            "temporal displacement PSD",
            self.psd_unchecked(f_hz / speed_m_per_s) / speed_m_per_s,
        )
    }

    /// Two-sided intensity q (m²/s) of the white road velocity at the speed
    /// `speed_m_per_s` V (m/s, finite and > 0): E[ż(t) ż(t + τ)] = q δ(τ) with
    /// q = 2π² n0² Gd(n0) V ≈ 0.19739 Gd(n0) V
    /// (docs/model.md section 3.1, 3.2; = 2π² θ V in the thesis form). The one-sided velocity PSD is 2q.
    /// Only for w = 2 (otherwise the velocity is not white): [`RoadError::WavinessNotTwo`].
    pub fn velocity_intensity(&self, speed_m_per_s: f64) -> Result<f64, RoadError> {
        self.validate()?;
        require_speed(speed_m_per_s)?;
        self.require_waviness_two("a white road velocity")?;
        let n0 = Self::REFERENCE_SPATIAL_FREQUENCY;
        finite_result(
            "road velocity intensity q",
            2.0 * PI * PI * n0 * n0 * self.displacement_psd_at_reference_m3 * speed_m_per_s,
        )
    }

    /// Displacement variance (m²) of the road restricted to the spatial band
    /// [`lower_cycles_per_m`, `upper_cycles_per_m`] (0 < n1 < n2, finite):
    /// σ² = ∫_{n1}^{n2} Gd(n) dn = Gd(n0) n0^w (n2^{1−w} − n1^{1−w}) / (1 − w)
    /// (Gd(n0) n0 ln(n2/n1) for w = 1; Gd(n0) n0² (1/n1 − 1/n2) for w = 2, docs/model.md section 3.2).
    /// Evaluated as Gd(n0) n0 (n0/n1)^{w−1} ln(n2/n1) · expm1(t)/t with
    /// t = (1 − w) ln(n2/n1), which has no cancellation near w = 1.
    pub fn band_variance(
        &self,
        lower_cycles_per_m: f64,
        upper_cycles_per_m: f64,
    ) -> Result<f64, RoadError> {
        self.validate()?;
        require_band((lower_cycles_per_m, upper_cycles_per_m))?;
        finite_result(
            "band variance",
            self.band_variance_unchecked(lower_cycles_per_m, upper_cycles_per_m),
        )
    }

    /// ∫_{n1}^{n2} Gd(n) dn (m²) without validation (0 < n1 ≤ n2 assumed).
    pub(crate) fn band_variance_unchecked(&self, n1: f64, n2: f64) -> f64 {
        let n0 = Self::REFERENCE_SPATIAL_FREQUENCY;
        let w = self.waviness;
        let log_ratio = (n2 / n1).ln();
        let t = (1.0 - w) * log_ratio;
        let expm1_over_t = if t == 0.0 { 1.0 } else { t.exp_m1() / t };
        self.displacement_psd_at_reference_m3
            * n0
            * (n0 / n1).powf(w - 1.0)
            * log_ratio
            * expm1_over_t
    }

    /// `Ok(())` when w = 2 exactly, otherwise [`RoadError::WavinessNotTwo`] naming `what`.
    pub(crate) fn require_waviness_two(&self, what: &'static str) -> Result<(), RoadError> {
        if self.waviness == 2.0 {
            Ok(())
        } else {
            Err(RoadError::WavinessNotTwo {
                waviness: self.waviness,
                what,
            })
        }
    }
}

/// `Ok(())` for a finite speed > 0 m/s.
pub(crate) fn require_speed(speed_m_per_s: f64) -> Result<(), RoadError> {
    require_positive("speed", speed_m_per_s, "m/s", "a finite number > 0 m/s")
}
