//! Measured data of the rig and the residuals of the hydraulic model against them, for
//! the parameter identification of [`crate::identify`] (thesis section 5.2: Csp·Kf and
//! the spool limit fitted to the measured frequency response "by trial and error").

/// One measured point of a frequency response (thesis eq 5.1: 20 log10 of the
/// peak-to-peak ratio to the road's). Either value may be missing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyPoint {
    /// Frequency (Hz), > 0.
    pub frequency_hz: f64,
    /// Body response (dB), if measured.
    pub body_db: Option<f64>,
    /// Axle response (dB), if measured.
    pub axle_db: Option<f64>,
}

/// A measured frequency response: points in any order, at distinct frequencies.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrequencyData {
    /// The points.
    pub points: Vec<FrequencyPoint>,
}

/// A measured step test (thesis section 5.2, Figures 5.5, 5.10): the axle released at
/// t = 0 from `axle_m[0]` on a flat road. Samples at strictly increasing times from 0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepData {
    /// Sample times (s), strictly increasing, the first 0.
    pub time_s: Vec<f64>,
    /// Axle displacement x1 (m).
    pub axle_m: Vec<f64>,
    /// Body displacement x2 (m).
    pub body_m: Vec<f64>,
    /// Actuator force F (N), if measured (the load cell).
    pub force_n: Option<Vec<f64>>,
}
