//! Measured data of the rig and the residuals of the hydraulic model against them, for
//! the parameter identification of [`crate::identify`] (thesis section 5.2: Csp·Kf and
//! the spool limit fitted to the measured frequency response "by trial and error").
//!
//! Parameters by configuration key ([`key_parameter`]): both bounds must be values the
//! configuration accepts for the key (its validation is the single source of every
//! limit), so a search never asks the model for a refused value. A key that accepts only
//! numbers > 0 ([`is_positive_only`]) is always searched in ln p, whatever the width of
//! its range: the search moves in ratios, the parameter cannot reach zero, and its
//! confidence interval p̂·exp(±t·se/p̂) is positive and asymmetric (a linear interval
//! p̂ ± t·se of a poorly determined positive parameter runs below zero). Such a range
//! spans at most [`MAX_SEARCH_DECADES`]; each run of the model keeps its step budget
//! [`MAX_STEPS_PER_RUN`], so no start is unbounded.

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

use super::hydraulic_runs::{
    hydraulic_frequency_response, simulate_hydraulic, HydraulicSeries, RunInput, RunSettings,
};
use super::periodic::PeriodicOptions;
use super::AnalysisError;
use crate::hydraulic::DesiredForce;
use crate::identify::{ResidualError, Residuals};
use crate::params::{ParameterError, Study};

/// The search range of a parameter fitted by its configuration key when no bounds are
/// given: a decade either side of its configured value, [v/10, 10 v]. The box must
/// contain the truth for a bounded fit to find it, and a factor of 10 covers the
/// uncertainty of a catalogue or hand-book value while keeping a Halton multi-start
/// dense enough to land in the basin (two decades, so [`crate::identify::ParameterScale::auto`] searches
/// it in logarithmic coordinates).
pub const DEFAULT_RANGE_FACTOR: f64 = 10.0;

/// Forward-difference step of the rig fits, in the optimiser's internal [0, 1]
/// coordinates (of the log range for a logarithmic parameter): the periodic detection and
/// the integrator leave ~1e−6 dB of noise in the residuals, far below the change such a
/// step makes, where the optimiser's generic 1e−6 would drown in it.
pub const RIG_DIFFERENCE_STEP: f64 = 1e-3;

/// The widest range a parameter searched in logarithmic coordinates may span, in
/// decades (upper/lower ≤ 10⁶). The default range spans two; six cover any honest prior
/// uncertainty of a physical parameter, while wider boxes (the survey's
/// `flow_coefficient=…:1e300`) only send the starts of a multi-start search to values
/// where the model is meaningless and every run spends its whole step budget.
pub const MAX_SEARCH_DECADES: f64 = 6.0;

/// Why the search range of a parameter fitted by its configuration key is refused
/// ([`key_parameter`]). Every variant names the key, the offending value and its unit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BoundsError {
    /// No bounds were given and the value is not positive, so there is no default range.
    #[error(
        "{key}: its value {} {unit} is not positive, so it has no default range \
         [v/10, 10 v]: it needs bounds",
        num(*.value)
    )]
    NoDefaultRange {
        /// The key.
        key: &'static str,
        /// Its value in the study.
        value: f64,
        /// Its unit.
        unit: &'static str,
    },
    /// The bounds are not finite, or lower ≥ upper.
    #[error(
        "{key}: the bounds {} to {} {unit} are not finite numbers with lower < upper",
        num(*.lower),
        num(*.upper)
    )]
    NotOrdered {
        /// The key.
        key: &'static str,
        /// The lower bound (in `unit`).
        lower: f64,
        /// The upper bound (in `unit`).
        upper: f64,
        /// Its unit.
        unit: &'static str,
    },
    /// A bound is a value the configuration does not accept for the key (with the other
    /// keys as configured): every trial point of the search would fail there, e.g. a
    /// lower bound ≤ 0 of a positive-only key.
    #[error(
        "{key}: the {which} bound {} {unit} is not an accepted value: {reason}",
        num(*.bound)
    )]
    NotAccepted {
        /// The key.
        key: &'static str,
        /// `lower` or `upper`.
        which: &'static str,
        /// The bound (in `unit`).
        bound: f64,
        /// Its unit.
        unit: &'static str,
        /// The validation's message: what is accepted.
        reason: String,
    },
    /// A logarithmic range spans more than [`MAX_SEARCH_DECADES`].
    #[error(
        "{key}: the range {} to {} {unit} spans {decades:.1} decades; at most {max} decades \
         are searched in logarithmic coordinates",
        num(*.lower),
        num(*.upper),
        max = MAX_SEARCH_DECADES
    )]
    TooWide {
        /// The key.
        key: &'static str,
        /// The lower bound (in `unit`).
        lower: f64,
        /// The upper bound (in `unit`).
        upper: f64,
        /// Its unit.
        unit: &'static str,
        /// log10(upper/lower).
        decades: f64,
    },
}

fn num(v: f64) -> String {
    crate::config::format_number(v)
}

/// Whether a numeric key accepts only positive values (with the other keys of `study`
/// as they are): the configuration refuses both 0 and −|v| for it, and its value v is
/// positive. Such a key is fitted in logarithmic coordinates ([`key_parameter`]). The
/// accepted values are those of the configuration's validation, the single source of
/// every key's limits, so nothing is restated here.
pub fn is_positive_only(study: &Study, key: &'static crate::config::Key) -> bool {
    if key.kind != crate::config::KeyKind::Number {
        return false;
    }
    let value = key.raw(study);
    if !(value.is_finite() && value > 0.0) {
        return false;
    }
    [0.0, -value]
        .iter()
        .all(|&v| study.with_values(&[key], &[v]).is_err())
}

/// The parameter to estimate for a numeric configuration key (`key.key` as its name),
/// starting from its value in `study` (in the key's unit).
///
/// `bounds` (lower, upper) in the key's unit replace the default range
/// [`DEFAULT_RANGE_FACTOR`]; without them a value ≤ 0 (or not finite) has no default range
/// ([`BoundsError::NoDefaultRange`]). A start outside the range is moved 1 % of the range
/// inside the nearest bound.
///
/// Both bounds must be values the configuration accepts for the key with the rest of
/// `study` ([`BoundsError::NotAccepted`]): a search that reaches a refused value cannot
/// evaluate the model there (half the starts of `--bounds
/// hydraulic.flow_coefficient=-1:1` failed, and its interval ran below zero).
///
/// The scale: a positive-only key ([`is_positive_only`]: masses, stiffnesses, areas,
/// volumes, pressures, gains, Csp, …) is always searched in logarithmic coordinates, so
/// its search moves in ratios and its confidence interval is p̂·exp(±t·se/p̂), positive
/// and asymmetric; any other key by [`crate::identify::ParameterScale::auto`] of the
/// range. A logarithmic range spans at most [`MAX_SEARCH_DECADES`]
/// ([`BoundsError::TooWide`]).
///
/// A fit by configuration key, as `suspension fit --params hydraulic.flow_coefficient`
/// does it: synthetic rig data from a "true" study, then Csp estimated from a start a
/// factor 2 off, in its default range.
///
/// ```
/// use suspension::analysis::actuator::desired_force;
/// use suspension::analysis::hydraulic_runs::RunSettings;
/// use suspension::analysis::identification::{
///     key_parameter, synthetic_frequency_response, MeasurementNoise, RigData, RigResiduals,
///     SignalWeights, RIG_DIFFERENCE_STEP,
/// };
/// use suspension::analysis::Controller;
/// use suspension::config::find_key;
/// use suspension::identify::{fit, FitOptions};
/// use suspension::params::Study;
///
/// let truth = Study::THESIS_RIG.with("hydraulic.flow_coefficient", 6e-5).unwrap();
/// let law = |s: &Study| {
///     desired_force(Controller::SubOptimal, s, &suspension::lqr::design(s).unwrap()).unwrap()
/// };
/// let noise = MeasurementNoise { db: 0.05, displacement_m: 0.0, force_n: 0.0, seed: 1 };
/// let frequencies = [2.0, 3.0, 4.0, 6.0, 9.0];
/// let data = RigData {
///     frequency: Some(
///         synthetic_frequency_response(
///             &truth, law(&truth), &frequencies, &noise, &RunSettings::DEFAULT, 1,
///         )
///         .unwrap(),
///     ),
///     step: None,
/// };
///
/// let start = Study::THESIS_RIG.with("hydraulic.flow_coefficient", 3e-5).unwrap();
/// let (_, key) = find_key("hydraulic.flow_coefficient").unwrap();
/// let parameter = key_parameter(&start, key, None).unwrap();
/// // A decade either side of the start (v/10 and 10 v, to rounding).
/// assert_eq!((parameter.lower, parameter.upper), (3e-5 / 10.0, 3e-5 * 10.0));
/// // Csp is positive only: a lower bound at or below zero is refused.
/// assert!(key_parameter(&start, key, Some((-1.0, 1.0))).is_err());
/// let apply = |v: &[f64]| start.with_values(&[key], v).map_err(|e| e.to_string());
/// let residuals =
///     RigResiduals::new(&apply, law(&start), &data, SignalWeights::DEFAULT).unwrap();
/// let options = FitOptions { difference_step: RIG_DIFFERENCE_STEP, ..FitOptions::DEFAULT };
/// let result = fit(&residuals, &[parameter], &options).unwrap();
/// assert!(result.converged);
/// // The truth is recovered within the noise: 0.05 dB on 10 values moves Csp by well
/// // under 1 %.
/// assert!((result.estimates[0] / 6e-5 - 1.0).abs() < 0.01, "{}", result.estimates[0]);
/// ```
///
/// # Errors
///
/// [`BoundsError`], before any evaluation of the model.
pub fn key_parameter(
    study: &Study,
    key: &'static crate::config::Key,
    bounds: Option<(f64, f64)>,
) -> Result<crate::identify::Parameter, BoundsError> {
    use crate::config::ConfigError;
    use crate::identify::ParameterScale;
    let value = key.raw(study);
    let unit = key.unit_label();
    let (lower, upper) = match bounds {
        Some(b) => b,
        None if value.is_finite() && value > 0.0 => {
            (value / DEFAULT_RANGE_FACTOR, value * DEFAULT_RANGE_FACTOR)
        }
        None => {
            return Err(BoundsError::NoDefaultRange {
                key: key.key,
                value,
                unit,
            })
        }
    };
    if !(lower.is_finite() && upper.is_finite() && lower < upper) {
        return Err(BoundsError::NotOrdered {
            key: key.key,
            lower,
            upper,
            unit,
        });
    }
    for (which, bound) in [("lower", lower), ("upper", upper)] {
        if let Err(error) = study.with_values(&[key], &[bound]) {
            let reason = match &error {
                ConfigError::Parameter(p) if p.key == key.key => {
                    format!("{} takes {}", key.key, p.accepted)
                }
                other => other.to_string(),
            };
            return Err(BoundsError::NotAccepted {
                key: key.key,
                which,
                bound,
                unit,
                reason,
            });
        }
    }
    let scale = if is_positive_only(study, key) {
        ParameterScale::Logarithmic
    } else {
        ParameterScale::auto(lower, upper)
    };
    if scale == ParameterScale::Logarithmic {
        // lower > 0 here: a positive-only key refuses 0 and −v, and `auto` needs it.
        let decades = (upper / lower).log10();
        if !(decades <= MAX_SEARCH_DECADES) {
            return Err(BoundsError::TooWide {
                key: key.key,
                lower,
                upper,
                unit,
                decades,
            });
        }
    }
    let initial = if lower <= value && value <= upper {
        value
    } else if value < lower {
        lower + 0.01 * (upper - lower)
    } else {
        upper - 0.01 * (upper - lower)
    };
    Ok(crate::identify::Parameter {
        name: key.key.to_string(),
        initial,
        lower,
        upper,
        scale,
    })
}

/// What one residual compares: the data set, its row, the signal and the measured value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidualLabel {
    /// The signal.
    pub signal: Signal,
    /// Row of the data set (0-based, in the data's order).
    pub row: usize,
    /// Frequency (Hz) of a frequency-response point, or time (s) of a step sample.
    pub abscissa: f64,
    /// The measured value (dB, m or N).
    pub measured: f64,
}

/// The measured signals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Signal {
    /// Body frequency response (dB).
    BodyDb,
    /// Axle frequency response (dB).
    AxleDb,
    /// Axle displacement of the step test (m).
    AxleM,
    /// Body displacement of the step test (m).
    BodyM,
    /// Actuator force of the step test (N).
    ForceN,
}

impl Signal {
    /// Every signal, in residual order within a data set.
    pub const ALL: [Signal; 5] = [
        Signal::BodyDb,
        Signal::AxleDb,
        Signal::AxleM,
        Signal::BodyM,
        Signal::ForceN,
    ];

    /// The data-file column and weight key (`body_db`, `axle_db`, `x1`, `x2`, `force`).
    pub fn column(self) -> &'static str {
        match self {
            Signal::BodyDb => "body_db",
            Signal::AxleDb => "axle_db",
            Signal::AxleM => "x1",
            Signal::BodyM => "x2",
            Signal::ForceN => "force",
        }
    }

    /// The unit of the signal's weight (1/dB, 1/m, 1/N).
    pub fn weight_unit(self) -> &'static str {
        match self {
            Signal::BodyDb | Signal::AxleDb => "1/dB",
            Signal::AxleM | Signal::BodyM => "1/m",
            Signal::ForceN => "1/N",
        }
    }

    /// The unit of the measured value.
    pub fn unit(self) -> &'static str {
        match self {
            Signal::BodyDb | Signal::AxleDb => "dB",
            Signal::AxleM | Signal::BodyM => "m",
            Signal::ForceN => "N",
        }
    }
}

/// Weights of the residuals, per unit of each signal: residual = weight × (model −
/// measured), and the fit minimises ½ Σ residual². The defaults make 1 dB, 1 mm and
/// 10 N count alike, roughly the thesis's measurement resolution of each (its model
/// matched the rig within 1 dB body, 2.5 dB axle). The statistics estimate one common
/// noise variance of the weighted residuals, so only the ratios between the weights
/// matter for the standard errors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignalWeights {
    /// Per dB of the body response (1/dB).
    pub body_db: f64,
    /// Per dB of the axle response (1/dB).
    pub axle_db: f64,
    /// Per m of the axle displacement (1/m).
    pub axle_m: f64,
    /// Per m of the body displacement (1/m).
    pub body_m: f64,
    /// Per N of the actuator force (1/N).
    pub force_n: f64,
}

impl SignalWeights {
    /// 1/dB, 1/dB, 1000/m, 1000/m, 0.1/N.
    pub const DEFAULT: Self = Self {
        body_db: 1.0,
        axle_db: 1.0,
        axle_m: 1e3,
        body_m: 1e3,
        force_n: 0.1,
    };

    /// The weight of `signal`.
    pub fn of(&self, signal: Signal) -> f64 {
        match signal {
            Signal::BodyDb => self.body_db,
            Signal::AxleDb => self.axle_db,
            Signal::AxleM => self.axle_m,
            Signal::BodyM => self.body_m,
            Signal::ForceN => self.force_n,
        }
    }

    /// Set the weight of `signal`.
    pub fn set(&mut self, signal: Signal, weight: f64) {
        match signal {
            Signal::BodyDb => self.body_db = weight,
            Signal::AxleDb => self.axle_db = weight,
            Signal::AxleM => self.axle_m = weight,
            Signal::BodyM => self.body_m = weight,
            Signal::ForceN => self.force_n = weight,
        }
    }
}

impl Default for SignalWeights {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The measured data of one fit: a frequency response, a step test, or both.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RigData {
    /// Frequency-response points.
    pub frequency: Option<FrequencyData>,
    /// A step test.
    pub step: Option<StepData>,
}

impl FrequencyData {
    /// Check the points: at least one, each frequency finite, > 0 and distinct, each
    /// measured value finite, at least one value per point. `what` names the data in
    /// the error key (e.g. the file name).
    pub fn validate(&self, what: &str) -> Result<(), ParameterError> {
        if self.points.is_empty() {
            return Err(ParameterError::new(
                what,
                0.0,
                "points",
                "at least one point",
            ));
        }
        let mut seen: Vec<f64> = Vec::with_capacity(self.points.len());
        for (i, p) in self.points.iter().enumerate() {
            let key = format!("{what} point {}", i + 1);
            if !(p.frequency_hz.is_finite() && p.frequency_hz > 0.0) {
                return Err(ParameterError::new(
                    &format!("{key} freq_hz"),
                    p.frequency_hz,
                    "Hz",
                    "a finite frequency > 0 Hz",
                ));
            }
            if seen.contains(&p.frequency_hz) {
                return Err(ParameterError::new(
                    &format!("{key} freq_hz"),
                    p.frequency_hz,
                    "Hz",
                    "a frequency not given twice",
                ));
            }
            seen.push(p.frequency_hz);
            for (name, v) in [("body_db", p.body_db), ("axle_db", p.axle_db)] {
                if let Some(v) = v {
                    if !v.is_finite() {
                        return Err(ParameterError::new(
                            &format!("{key} {name}"),
                            v,
                            "dB",
                            "a finite value",
                        ));
                    }
                }
            }
            if p.body_db.is_none() && p.axle_db.is_none() {
                return Err(ParameterError::new(
                    &key,
                    p.frequency_hz,
                    "Hz",
                    "a body_db or axle_db value at this frequency",
                ));
            }
        }
        Ok(())
    }
}

impl StepData {
    /// Check the samples: at least two, equal lengths, t\[0\] = 0, strictly increasing
    /// finite times, finite values.
    pub fn validate(&self, what: &str) -> Result<(), ParameterError> {
        let n = self.time_s.len();
        if n < 2 {
            return Err(ParameterError::new(
                what,
                n as f64,
                "samples",
                "at least two samples",
            ));
        }
        let lengths = [
            self.axle_m.len(),
            self.body_m.len(),
            self.force_n.as_ref().map_or(n, Vec::len),
        ];
        if let Some(&len) = lengths.iter().find(|&&l| l != n) {
            return Err(ParameterError::new(
                what,
                len as f64,
                "samples",
                format!("one value per time ({n} times)"),
            ));
        }
        if self.time_s[0] != 0.0 {
            return Err(ParameterError::new(
                &format!("{what} t"),
                self.time_s[0],
                "s",
                "the first sample at t = 0 s (the release of the axle)",
            ));
        }
        for i in 1..n {
            if !(self.time_s[i].is_finite() && self.time_s[i] > self.time_s[i - 1]) {
                return Err(ParameterError::new(
                    &format!("{what} sample {} t", i + 1),
                    self.time_s[i],
                    "s",
                    format!("a time after the previous {} s", self.time_s[i - 1]),
                ));
            }
        }
        let columns = [
            ("x1", "m", Some(&self.axle_m)),
            ("x2", "m", Some(&self.body_m)),
            ("force", "N", self.force_n.as_ref()),
        ];
        for (name, unit, column) in columns {
            if let Some(c) = column {
                if let Some((i, &v)) = c.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                    return Err(ParameterError::new(
                        &format!("{what} sample {} {name}", i + 1),
                        v,
                        unit,
                        "a finite value",
                    ));
                }
            }
        }
        Ok(())
    }

    /// Whether the samples are evenly spaced (to 1e−9 of the first interval).
    fn uniform_step_s(&self) -> Option<f64> {
        let h = self.time_s[1] - self.time_s[0];
        self.time_s
            .windows(2)
            .all(|w| ((w[1] - w[0]) - h).abs() <= 1e-9 * h)
            .then_some(h)
    }
}

/// The integrator steps one run of the residuals may take (one frequency point or the
/// step test): a trial point far outside the physical range (say a 10 g body, whose
/// periodic response needs millions of steps) then fails in well under a second and the
/// fit rejects it, instead of stalling. The rig's own runs take at most a few ten
/// thousand steps (RK4 at about 1 ms for up to a hundred periods).
pub const MAX_STEPS_PER_RUN: usize = 400_000;

/// How a parameter vector becomes a study (the caller maps configuration keys).
pub type ApplyParameters<'a> = dyn Fn(&[f64]) -> Result<Study, String> + Sync + 'a;

/// The residuals of the hydraulic model against measured rig data, for
/// [`crate::identify::fit`]: for each measured value, weight × (model − measured).
///
/// * Frequency-response points: the nonlinear sinusoidal steady state of
///   [`hydraulic_frequency_response`] at the measured frequencies, with the road
///   amplitude of the study (thesis eq 5.1), run on `threads` threads.
/// * Step samples: [`simulate_hydraulic`] on the thesis's step test released from the
///   measured x1(0); evenly spaced data are simulated at their own interval, others at a
///   quarter of the shortest interval and interpolated (cubic Hermite with the
///   simulated velocities for x1, x2, linear for the force).
///
/// The controller's desired force `law` stays fixed while the parameters change (the
/// rig's gains were set once from the nominal design).
pub struct RigResiduals<'a> {
    apply: &'a ApplyParameters<'a>,
    law: DesiredForce,
    data: &'a RigData,
    weights: SignalWeights,
    labels: Vec<ResidualLabel>,
    /// The integrator settings of every run.
    pub settings: RunSettings,
    /// The periodic detection of the frequency-response points.
    pub periodic: PeriodicOptions,
    /// Threads of a frequency sweep.
    pub threads: usize,
}

impl<'a> RigResiduals<'a> {
    /// The residuals of `data` (validated here) with `weights` (finite, ≥ 0).
    ///
    /// The periodic tolerance is 1e−6 dB (not the sweep default 1e−4 dB), so that the
    /// forward differences of the fit see the model's change, not the detection's.
    pub fn new(
        apply: &'a ApplyParameters<'a>,
        law: DesiredForce,
        data: &'a RigData,
        weights: SignalWeights,
    ) -> Result<Self, AnalysisError> {
        if let Some(f) = &data.frequency {
            f.validate("frequency data")?;
        }
        if let Some(s) = &data.step {
            s.validate("step data")?;
        }
        for signal in Signal::ALL {
            let w = weights.of(signal);
            if !(w.is_finite() && w >= 0.0) {
                return Err(ParameterError::new(
                    &format!("weight {}", signal.column()),
                    w,
                    signal.weight_unit(),
                    "a finite weight ≥ 0",
                )
                .into());
            }
        }
        let mut labels = Vec::new();
        if let Some(f) = &data.frequency {
            for (row, p) in f.points.iter().enumerate() {
                for (signal, v) in [(Signal::BodyDb, p.body_db), (Signal::AxleDb, p.axle_db)] {
                    if let Some(measured) = v {
                        if weights.of(signal) > 0.0 {
                            labels.push(ResidualLabel {
                                signal,
                                row,
                                abscissa: p.frequency_hz,
                                measured,
                            });
                        }
                    }
                }
            }
        }
        if let Some(s) = &data.step {
            for row in 0..s.time_s.len() {
                let mut push = |signal: Signal, measured: f64| {
                    if weights.of(signal) > 0.0 {
                        labels.push(ResidualLabel {
                            signal,
                            row,
                            abscissa: s.time_s[row],
                            measured,
                        });
                    }
                };
                push(Signal::AxleM, s.axle_m[row]);
                push(Signal::BodyM, s.body_m[row]);
                if let Some(force) = &s.force_n {
                    push(Signal::ForceN, force[row]);
                }
            }
        }
        if labels.is_empty() {
            return Err(ParameterError::new(
                "data",
                0.0,
                "residuals",
                "at least one measured value with a weight > 0",
            )
            .into());
        }
        Ok(Self {
            apply,
            law,
            data,
            weights,
            labels,
            settings: RunSettings {
                max_steps_per_run: Some(MAX_STEPS_PER_RUN),
                ..RunSettings::DEFAULT
            },
            periodic: PeriodicOptions {
                tolerance_db: 1e-6,
                ..PeriodicOptions::DEFAULT
            },
            threads: 1,
        })
    }

    /// What each residual compares, in residual order.
    pub fn labels(&self) -> &[ResidualLabel] {
        &self.labels
    }

    /// The model's value of each residual's signal (dB, m, N) for `study` (e.g. the
    /// configuration at the estimates), in residual order.
    pub fn predictions(&self, study: &Study) -> Result<Vec<f64>, AnalysisError> {
        let mut out = Vec::with_capacity(self.labels.len());
        let mut frequency_values = Vec::new();
        if let Some(f) = &self.data.frequency {
            let frequencies: Vec<f64> = f.points.iter().map(|p| p.frequency_hz).collect();
            frequency_values = hydraulic_frequency_response(
                study,
                self.law,
                &frequencies,
                &self.settings,
                &self.periodic,
                self.threads,
                |_, _| {},
            )?;
        }
        let mut step_values: Option<[Vec<f64>; 3]> = None;
        if let Some(s) = &self.data.step {
            step_values = Some(self.step_run(study, s)?);
        }
        for label in &self.labels {
            let v = match label.signal {
                Signal::BodyDb => frequency_values[label.row].body_db,
                Signal::AxleDb => frequency_values[label.row].axle_db,
                Signal::AxleM | Signal::BodyM | Signal::ForceN => {
                    let k = match label.signal {
                        Signal::AxleM => 0,
                        Signal::BodyM => 1,
                        _ => 2,
                    };
                    step_values.as_ref().map_or(f64::NAN, |s| s[k][label.row])
                }
            };
            out.push(v);
        }
        Ok(out)
    }

    /// x1, x2, F at the step data's times.
    fn step_run(&self, study: &Study, s: &StepData) -> Result<[Vec<f64>; 3], AnalysisError> {
        let duration = *s.time_s.last().unwrap_or(&0.0);
        let input = RunInput::ThesisStep {
            axle_offset_m: s.axle_m[0],
            balanced: false,
        };
        if let Some(h) = s.uniform_step_s() {
            let run = simulate_hydraulic(study, self.law, &input, duration, h, &self.settings)?;
            let take = |name: &str| -> Vec<f64> {
                let c = run.column(name).unwrap_or(&[]);
                (0..s.time_s.len())
                    .map(|i| c.get(i).copied().unwrap_or(f64::NAN))
                    .collect()
            };
            return Ok([take("axle_m"), take("body_m"), take("force_n")]);
        }
        let shortest = s
            .time_s
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let h = (0.25 * shortest).max(duration / 1e6);
        let run = simulate_hydraulic(study, self.law, &input, duration, h, &self.settings)?;
        Ok(interpolate_run(&run, &s.time_s))
    }
}

/// x1, x2 (cubic Hermite with the velocities) and F (linear) of `run` at `times`.
fn interpolate_run(run: &HydraulicSeries, times: &[f64]) -> [Vec<f64>; 3] {
    let t = &run.time_s;
    let col = |name: &str| run.column(name).unwrap_or(&[]);
    let (x1, v1, x2, v2, f) = (
        col("axle_m"),
        col("axle_velocity_m_per_s"),
        col("body_m"),
        col("body_velocity_m_per_s"),
        col("force_n"),
    );
    let mut out = [Vec::new(), Vec::new(), Vec::new()];
    for &ti in times {
        let k = match t.partition_point(|&s| s <= ti) {
            0 => 0,
            k => (k - 1).min(t.len().saturating_sub(2)),
        };
        if t.len() < 2 || x1.len() < t.len() {
            for o in &mut out {
                o.push(f64::NAN);
            }
            continue;
        }
        let h = t[k + 1] - t[k];
        let s = ((ti - t[k]) / h).clamp(0.0, 1.0);
        let hermite = |y: &[f64], dy: &[f64]| {
            let (s2, s3) = (s * s, s * s * s);
            (2.0 * s3 - 3.0 * s2 + 1.0) * y[k]
                + (s3 - 2.0 * s2 + s) * h * dy[k]
                + (-2.0 * s3 + 3.0 * s2) * y[k + 1]
                + (s3 - s2) * h * dy[k + 1]
        };
        out[0].push(hermite(x1, v1));
        out[1].push(hermite(x2, v2));
        out[2].push(f[k] + s * (f[k + 1] - f[k]));
    }
    out
}

impl Residuals for RigResiduals<'_> {
    fn len(&self) -> usize {
        self.labels.len()
    }

    fn evaluate(&self, parameters: &[f64], residuals: &mut [f64]) -> Result<(), ResidualError> {
        let study = (self.apply)(parameters).map_err(|message| ResidualError { message })?;
        let values = self.predictions(&study).map_err(|e| ResidualError {
            message: e.to_string(),
        })?;
        for ((r, v), label) in residuals.iter_mut().zip(values).zip(&self.labels) {
            *r = self.weights.of(label.signal) * (v - label.measured);
        }
        Ok(())
    }
}

/// Noise of synthetic measurements: independent Gaussian errors of these standard
/// deviations, drawn from a seeded generator ([`crate::random::Rng`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasurementNoise {
    /// σ of each dB value (dB).
    pub db: f64,
    /// σ of each displacement sample (m).
    pub displacement_m: f64,
    /// σ of each force sample (N).
    pub force_n: f64,
    /// Seed of the generator.
    pub seed: u64,
}

fn check_noise(noise: &MeasurementNoise) -> Result<(), ParameterError> {
    for (key, v, unit) in [
        ("noise dB", noise.db, "dB"),
        ("noise displacement", noise.displacement_m, "m"),
        ("noise force", noise.force_n, "N"),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(ParameterError::new(key, v, unit, "a finite σ ≥ 0"));
        }
    }
    Ok(())
}

/// A synthetic frequency response of the hydraulic model with `law` at `frequencies_hz`
/// (the sinusoidal steady state of [`hydraulic_frequency_response`] at the study's road
/// amplitude), plus Gaussian noise of σ = `noise.db` on each value (body then axle at
/// each frequency, in order). For examples and for testing the fit with known values.
pub fn synthetic_frequency_response(
    study: &Study,
    law: DesiredForce,
    frequencies_hz: &[f64],
    noise: &MeasurementNoise,
    settings: &RunSettings,
    threads: usize,
) -> Result<FrequencyData, AnalysisError> {
    check_noise(noise)?;
    let points = hydraulic_frequency_response(
        study,
        law,
        frequencies_hz,
        settings,
        &PeriodicOptions {
            tolerance_db: 1e-6,
            ..PeriodicOptions::DEFAULT
        },
        threads,
        |_, _| {},
    )?;
    let mut rng = crate::random::Rng::new(noise.seed);
    let data = FrequencyData {
        points: points
            .iter()
            .map(|p| FrequencyPoint {
                frequency_hz: p.frequency_hz,
                body_db: Some(p.body_db + noise.db * rng.standard_normal()),
                axle_db: Some(p.axle_db + noise.db * rng.standard_normal()),
            })
            .collect(),
    };
    data.validate("synthetic frequency response")?;
    Ok(data)
}

/// A synthetic step test of the hydraulic model with `law`: the thesis's step test
/// released from `axle_offset_m`, sampled every `sample_interval_s` for `duration_s`,
/// plus Gaussian noise on x1, x2 (σ = `noise.displacement_m`) and the force
/// (σ = `noise.force_n`). The first sample keeps x1(0) exact (the release height is
/// set, not measured).
pub fn synthetic_step_test(
    study: &Study,
    law: DesiredForce,
    axle_offset_m: f64,
    duration_s: f64,
    sample_interval_s: f64,
    noise: &MeasurementNoise,
    settings: &RunSettings,
) -> Result<StepData, AnalysisError> {
    check_noise(noise)?;
    let run = simulate_hydraulic(
        study,
        law,
        &RunInput::ThesisStep {
            axle_offset_m,
            balanced: false,
        },
        duration_s,
        sample_interval_s,
        settings,
    )?;
    let mut rng = crate::random::Rng::new(noise.seed);
    let col = |name: &str| run.column(name).map(<[f64]>::to_vec).unwrap_or_default();
    let (mut x1, mut x2, mut force) = (col("axle_m"), col("body_m"), col("force_n"));
    for i in 0..run.time_s.len() {
        if i > 0 {
            x1[i] += noise.displacement_m * rng.standard_normal();
        }
        x2[i] += noise.displacement_m * rng.standard_normal();
        force[i] += noise.force_n * rng.standard_normal();
    }
    let data = StepData {
        time_s: run.time_s.clone(),
        axle_m: x1,
        body_m: x2,
        force_n: Some(force),
    };
    data.validate("synthetic step test")?;
    Ok(data)
}
