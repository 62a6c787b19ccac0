//! Sensors and state estimation: the measurement model of the quarter car, the
//! steady-state Kalman filter and the LQG law.
//!
//! * [`settings`]: the sensors (`sensors.*`) and the noise the filter is designed for
//!   (`estimation.*`).

pub mod settings;

pub use settings::{two_sided_intensity, EstimationSettings, Sensor, SensorSet, SensorSettings};
