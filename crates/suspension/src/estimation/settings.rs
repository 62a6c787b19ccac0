//! The sensors of the rig and the noise the Kalman filter is designed for (configuration
//! sections `sensors` and `estimation`).
//!
//! Every noise is given, as on a data sheet, by its one-sided amplitude spectral density
//! ρ (unit/√Hz). The continuous-time filter works with the two-sided intensity of the
//! equivalent white noise, E[v(t) v(t + τ)] = V δ(τ), and the one-sided PSD of such a
//! noise is 2V, so V = ρ²/2 ([`two_sided_intensity`]). The r.m.s. noise a sensor shows in
//! its bandwidth B is ρ √B ([`SensorSettings::rms_noise`]).

use crate::params::{require_non_negative, require_positive, ParameterError};
use crate::road::IsoRoad;

/// Which signals the estimator measures (`sensors.set`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum SensorSet {
    /// Suspension travel (LVDT) and body acceleration.
    TravelBody,
    /// Suspension travel alone.
    Travel,
    /// Suspension travel and axle acceleration.
    TravelAxle,
    /// Suspension travel, body and axle acceleration.
    TravelBodyAxle,
    /// Body and axle acceleration alone (no travel sensor): the absolute body motion is
    /// then unobservable, so no estimator exists.
    BodyAxle,
}

/// One sensor of the quarter car.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Sensor {
    /// Suspension travel x1 − x2 (m), an LVDT across the actuator.
    Travel,
    /// Body acceleration x2'' (m/s²), an accelerometer on the body.
    BodyAcceleration,
    /// Axle acceleration x1'' (m/s²), an accelerometer on the axle.
    AxleAcceleration,
}

impl Sensor {
    /// Machine name.
    pub fn key(self) -> &'static str {
        match self {
            Sensor::Travel => "travel",
            Sensor::BodyAcceleration => "body_acceleration",
            Sensor::AxleAcceleration => "axle_acceleration",
        }
    }

    /// SI unit of the measured signal.
    pub fn unit(self) -> &'static str {
        match self {
            Sensor::Travel => "m",
            Sensor::BodyAcceleration | Sensor::AxleAcceleration => "m/s²",
        }
    }

    /// Unit of its noise density.
    pub fn noise_unit(self) -> &'static str {
        match self {
            Sensor::Travel => "m/√Hz",
            Sensor::BodyAcceleration | Sensor::AxleAcceleration => "m/s²/√Hz",
        }
    }
}

impl SensorSet {
    /// Every set, in the order of the `sensors.set` choices.
    pub const ALL: [SensorSet; 5] = [
        SensorSet::TravelBody,
        SensorSet::Travel,
        SensorSet::TravelAxle,
        SensorSet::TravelBodyAxle,
        SensorSet::BodyAxle,
    ];

    /// The configuration name.
    pub fn name(self) -> &'static str {
        match self {
            SensorSet::TravelBody => "travel-body",
            SensorSet::Travel => "travel",
            SensorSet::TravelAxle => "travel-axle",
            SensorSet::TravelBodyAxle => "travel-body-axle",
            SensorSet::BodyAxle => "body-axle",
        }
    }

    /// The sensors of the set, in measurement order (travel, body, axle).
    pub fn sensors(self) -> &'static [Sensor] {
        match self {
            SensorSet::TravelBody => &[Sensor::Travel, Sensor::BodyAcceleration],
            SensorSet::Travel => &[Sensor::Travel],
            SensorSet::TravelAxle => &[Sensor::Travel, Sensor::AxleAcceleration],
            SensorSet::TravelBodyAxle => &[
                Sensor::Travel,
                Sensor::BodyAcceleration,
                Sensor::AxleAcceleration,
            ],
            SensorSet::BodyAxle => &[Sensor::BodyAcceleration, Sensor::AxleAcceleration],
        }
    }

    /// The set stored as the index `index` of its choice.
    pub fn from_index(index: usize) -> Option<Self> {
        Self::ALL.get(index).copied()
    }

    /// Its index among the choices.
    pub fn index(self) -> usize {
        Self::ALL.iter().position(|s| *s == self).unwrap_or(0)
    }
}

/// The sensors (`sensors.*`): which are fitted, their noise densities, bandwidths and the
/// sample rate of the controller.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct SensorSettings {
    /// The measured signals.
    pub set: SensorSet,
    /// ρ_b, one-sided noise density of the body accelerometer (m/s²/√Hz).
    pub body_acceleration_noise: f64,
    /// Bandwidth of the body accelerometer (Hz).
    pub body_acceleration_bandwidth_hz: f64,
    /// ρ_a, one-sided noise density of the axle accelerometer (m/s²/√Hz).
    pub axle_acceleration_noise: f64,
    /// Bandwidth of the axle accelerometer (Hz).
    pub axle_acceleration_bandwidth_hz: f64,
    /// ρ_t, one-sided noise density of the travel sensor (m/√Hz).
    pub travel_noise: f64,
    /// Bandwidth of the travel sensor (Hz).
    pub travel_bandwidth_hz: f64,
    /// Sample rate of the controller's converters (Hz); at least twice every bandwidth.
    pub sample_rate_hz: f64,
}

impl SensorSettings {
    /// The toolkit's defaults: a ±2 g MEMS accelerometer on the body (22.5 µg/√Hz, the
    /// ADXL355 class), a ±50 g one on the axle (25 µg/√Hz, the ADXL1002 class), an LVDT
    /// with 5 µm r.m.s. noise in 200 Hz, every sensor filtered to 200 Hz and sampled at
    /// 1 kHz.
    pub const DEFAULT: Self = Self {
        set: SensorSet::TravelBody,
        body_acceleration_noise: 2.2e-4,
        body_acceleration_bandwidth_hz: 200.0,
        axle_acceleration_noise: 2.5e-4,
        axle_acceleration_bandwidth_hz: 200.0,
        travel_noise: 3.5e-7,
        travel_bandwidth_hz: 200.0,
        sample_rate_hz: 1000.0,
    };

    /// ρ of `sensor` (its unit: [`Sensor::noise_unit`]).
    pub fn noise_density(&self, sensor: Sensor) -> f64 {
        match sensor {
            Sensor::Travel => self.travel_noise,
            Sensor::BodyAcceleration => self.body_acceleration_noise,
            Sensor::AxleAcceleration => self.axle_acceleration_noise,
        }
    }

    /// Bandwidth of `sensor` (Hz).
    pub fn bandwidth_hz(&self, sensor: Sensor) -> f64 {
        match sensor {
            Sensor::Travel => self.travel_bandwidth_hz,
            Sensor::BodyAcceleration => self.body_acceleration_bandwidth_hz,
            Sensor::AxleAcceleration => self.axle_acceleration_bandwidth_hz,
        }
    }

    /// R.m.s. noise of `sensor` in its bandwidth, ρ √B (its unit: [`Sensor::unit`]).
    pub fn rms_noise(&self, sensor: Sensor) -> f64 {
        self.noise_density(sensor) * self.bandwidth_hz(sensor).sqrt()
    }

    /// Check every value; `prefix` is the configuration section (`sensors`). Every noise
    /// density is > 0 (a noise-free sensor has no Kalman filter: V would be singular),
    /// every bandwidth > 0, and the sample rate at least twice every bandwidth (Nyquist).
    pub fn validate(&self, prefix: &str) -> Result<(), ParameterError> {
        let noises = [
            ("body_accel_noise", self.body_acceleration_noise, "m/s²/√Hz"),
            ("axle_accel_noise", self.axle_acceleration_noise, "m/s²/√Hz"),
            ("travel_noise", self.travel_noise, "m/√Hz"),
        ];
        for (name, value, unit) in noises {
            require_positive(&format!("{prefix}.{name}"), value, unit)?;
        }
        require_positive(&format!("{prefix}.sample_rate"), self.sample_rate_hz, "Hz")?;
        let bandwidths = [
            ("body_accel_bandwidth", self.body_acceleration_bandwidth_hz),
            ("axle_accel_bandwidth", self.axle_acceleration_bandwidth_hz),
            ("travel_bandwidth", self.travel_bandwidth_hz),
        ];
        for (name, value) in bandwidths {
            let key = format!("{prefix}.{name}");
            require_positive(&key, value, "Hz")?;
            if 2.0 * value > self.sample_rate_hz {
                return Err(ParameterError::new(
                    &key,
                    value,
                    "Hz",
                    format!(
                        "at most half the sample rate {prefix}.sample_rate = {} Hz (Nyquist)",
                        self.sample_rate_hz
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The disturbances the Kalman filter is designed for (`estimation.*`): the ISO 8608
/// road at a speed, a white force error of the actuator, and the optional fictitious
/// force noise of loop-transfer recovery.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, schemars::JsonSchema))]
pub struct EstimationSettings {
    /// Gd(n0) of the design road at n0 = 0.1 cycles/m (m³), waviness 2.
    pub road_psd_m3: f64,
    /// Speed of the design road (m/s).
    pub speed_m_per_s: f64,
    /// ρ_f, one-sided density of the actuator's white force error (N/√Hz): the force
    /// between the masses is u + w. It must be > 0: without it the absolute body
    /// velocity, which only a force moves, is not excited, and the filter's Riccati
    /// equation has no stabilising solution.
    pub force_noise: f64,
    /// ρ_q, one-sided density (N/√Hz) of the fictitious force noise of loop-transfer
    /// recovery (Doyle & Stein 1979): the filter is designed for the process intensity
    /// W + q² B Bᵀ with q² = ρ_q²/2 (N²·s); 0 = no recovery.
    pub ltr_force_noise: f64,
}

impl EstimationSettings {
    /// The toolkit's defaults: the ISO 8608 class C road (Gd(n0) = 256e-6 m³) at 20 m/s,
    /// an actuator force error of 5 N/√Hz (about 19 N r.m.s. in the thesis's 1–15 Hz band),
    /// no recovery.
    pub const DEFAULT: Self = Self {
        road_psd_m3: 256e-6,
        speed_m_per_s: 20.0,
        force_noise: 5.0,
        ltr_force_noise: 0.0,
    };

    /// Two-sided intensity q of the design road's white velocity (m²/s),
    /// q = 2π² n0² Gd(n0) V ([`IsoRoad::velocity_intensity`]).
    pub fn road_velocity_intensity(&self) -> Result<f64, ParameterError> {
        let road = IsoRoad::new(self.road_psd_m3, IsoRoad::DEFAULT_WAVINESS).map_err(|_| {
            ParameterError::new(
                "estimation.road_psd",
                self.road_psd_m3,
                "m³",
                "a finite number > 0",
            )
        })?;
        road.velocity_intensity(self.speed_m_per_s).map_err(|_| {
            ParameterError::new(
                "estimation.speed",
                self.speed_m_per_s,
                "m/s",
                "a finite number > 0",
            )
        })
    }

    /// Check every value; `prefix` is the configuration section (`estimation`).
    pub fn validate(&self, prefix: &str) -> Result<(), ParameterError> {
        require_positive(&format!("{prefix}.road_psd"), self.road_psd_m3, "m³")?;
        require_positive(&format!("{prefix}.speed"), self.speed_m_per_s, "m/s")?;
        require_positive(&format!("{prefix}.force_noise"), self.force_noise, "N/√Hz")?;
        require_non_negative(
            &format!("{prefix}.ltr_force_noise"),
            self.ltr_force_noise,
            "N/√Hz",
        )?;
        self.road_velocity_intensity().map(|_| ())
    }
}

/// Two-sided intensity V = ρ²/2 of a white noise of one-sided amplitude density ρ
/// (unit/√Hz gives unit²·s).
pub fn two_sided_intensity(one_sided_density: f64) -> f64 {
    0.5 * one_sided_density * one_sided_density
}
