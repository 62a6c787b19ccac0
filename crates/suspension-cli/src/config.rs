//! Configuration: the registry of keys, the embedded presets, TOML files and `--set`
//! overrides, and validation.
//!
//! Layers, each overriding the one before key by key:
//!
//! 1. the preset (`--preset NAME`, default `thesis-rig`), which sets every key;
//! 2. the file given by `--config FILE`, which may set any subset of the keys;
//! 3. every `--set KEY=VALUE`, in the order given.
//!
//! The effective [`Settings`] (a [`Study`] plus the values of the hydraulic options that
//! are switched off) are then checked with [`validate_settings`] before anything is
//! computed. Every key, its unit and its description live in [`KEYS`]; the key list of
//! `suspension config --list`, the README table and the error messages all come from it.
//!
//! Most keys are numbers. A few are named choices ([`KeyKind::Choice`]): their TOML value
//! is a string (`supply = "accumulator"`) and `--set` takes the name
//! (`--set hydraulic.supply=accumulator`). The registry stores a choice as its index in
//! the list of names, so every key reads and writes an `f64`.

use std::path::Path;

use suspension::hydraulic::{
    DesiredForce, HydraulicModel, HydraulicOptions, LeakageForm, RoadInput, SupplyPressure,
    VelocityEstimation,
};
use suspension::params::{ParameterError, Study};

use crate::error::CliError;
use crate::output::{fmt_shortest, toml_float};

/// What values a key takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyKind {
    /// A number in the key's unit.
    Number,
    /// A number in the key's unit where 0 means "none" (the option is off).
    NumberOrNone,
    /// One of the named choices (name, meaning); the value is the index of the name.
    Choice(&'static [(&'static str, &'static str)]),
}

/// One configuration key: its dotted name, its unit, what it means, where the thesis
/// gives it, and how to read and write it in the [`Settings`].
pub struct Key {
    /// Dotted name, `section.name`.
    pub key: &'static str,
    /// SI unit; empty for a dimensionless value or a choice.
    pub unit: &'static str,
    /// What the value is.
    pub description: &'static str,
    /// Where the thesis gives the preset value.
    pub source: &'static str,
    /// Number or named choice.
    pub kind: KeyKind,
    /// Read the value (a choice: the index of its name).
    pub get: fn(&Settings) -> f64,
    /// Write the value (a choice: the index of its name).
    pub set: fn(&mut Settings, f64),
}

impl Key {
    /// The section, the part before the dot.
    pub fn section(&self) -> &'static str {
        self.key.split_once('.').map_or(self.key, |(s, _)| s)
    }

    /// The name inside the section, the part after the dot.
    pub fn name(&self) -> &'static str {
        self.key.split_once('.').map_or(self.key, |(_, n)| n)
    }

    /// The unit for people: `dimensionless` when there is none, `choice` for a choice.
    pub fn unit_label(&self) -> &'static str {
        match self.kind {
            KeyKind::Choice(_) => "choice",
            _ => unit_label(self.unit),
        }
    }

    /// The named choices, if the key is a choice.
    pub fn choices(&self) -> Option<&'static [(&'static str, &'static str)]> {
        match self.kind {
            KeyKind::Choice(c) => Some(c),
            _ => None,
        }
    }

    /// The choice names, `|`-separated, quoted (`"constant" | "accumulator"`).
    pub fn choice_list(&self) -> String {
        self.choices()
            .unwrap_or(&[])
            .iter()
            .map(|(n, _)| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(" | ")
    }

    /// The name of choice `index`, if the key is a choice and the index is one of its.
    pub fn choice_name(&self, index: f64) -> Option<&'static str> {
        let choices = self.choices()?;
        (index >= 0.0 && index.fract() == 0.0)
            .then(|| choices.get(index as usize).map(|(n, _)| *n))
            .flatten()
    }

    /// The index of the choice called `name` (case-insensitive), if there is one.
    pub fn choice_index(&self, name: &str) -> Option<f64> {
        self.choices()?
            .iter()
            .position(|(n, _)| n.eq_ignore_ascii_case(name.trim()))
            .map(|i| i as f64)
    }

    /// A value for people: the shortest decimal, or the choice's name.
    pub fn display(&self, value: f64) -> String {
        match self.choice_name(value) {
            Some(name) => name.to_string(),
            None => fmt_shortest(value),
        }
    }

    /// A value as a TOML literal: a float, or the choice's name as a string.
    pub fn toml_value(&self, value: f64) -> String {
        match self.choice_name(value) {
            Some(name) => format!("\"{name}\""),
            None => toml_float(value),
        }
    }

    /// The value of this key in the preset study.
    pub fn preset_value(&self) -> f64 {
        (self.get)(&Settings::THESIS_RIG)
    }
}

/// A unit for people: `dimensionless` for the empty unit (and for `1`, which some library
/// errors use for a pure number).
pub fn unit_label(unit: &str) -> &str {
    if unit.is_empty() || unit == "1" {
        "dimensionless"
    } else {
        unit
    }
}

/// Everything the configuration sets: the [`Study`], plus the parameters of the hydraulic
/// options whose variant is switched off (the band-pass velocity estimation, the
/// accumulator cycle). Those are kept here so that a file may set them in any order with
/// the choice, and so that switching the option on uses them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The study every command computes with.
    pub study: Study,
    /// K, α (rad/s), β (rad²/s²) of the band-pass velocity estimation.
    pub velocity_filter: [f64; 3],
    /// Minimum (Pa), maximum (Pa) and period (s) of the accumulator cycle.
    pub accumulator: [f64; 3],
}

const THESIS_VELOCITY_FILTER: [f64; 3] = match VelocityEstimation::THESIS_FIGURE_3_5 {
    VelocityEstimation::BandPass {
        gain,
        damping_rate_alpha,
        beta,
    } => [gain, damping_rate_alpha, beta],
    VelocityEstimation::Ideal => [1.0, 0.5, 0.0625],
};

const THESIS_ACCUMULATOR: [f64; 3] = match SupplyPressure::THESIS_ACCUMULATOR {
    SupplyPressure::AccumulatorCycle {
        min_pa,
        max_pa,
        period_s,
    } => [min_pa, max_pa, period_s],
    SupplyPressure::Constant => [9.3e6, 10.5e6, 7.3],
};

impl Settings {
    /// The thesis rig, with the thesis's band-pass integrator (Figure 3.5) and accumulator
    /// cycle (9.3–10.5 MPa, 7.3 s) as the values of those options, which are off.
    pub const THESIS_RIG: Self = Self {
        study: Study::THESIS_RIG,
        velocity_filter: THESIS_VELOCITY_FILTER,
        accumulator: THESIS_ACCUMULATOR,
    };

    /// The band-pass velocity estimation with the stored parameters.
    fn band_pass(&self) -> VelocityEstimation {
        let [gain, damping_rate_alpha, beta] = self.velocity_filter;
        VelocityEstimation::BandPass {
            gain,
            damping_rate_alpha,
            beta,
        }
    }

    /// The accumulator cycle with the stored parameters.
    fn accumulator_cycle(&self) -> SupplyPressure {
        let [min_pa, max_pa, period_s] = self.accumulator;
        SupplyPressure::AccumulatorCycle {
            min_pa,
            max_pa,
            period_s,
        }
    }

    /// Write the stored option parameters into the variants that are switched on.
    fn sync(&mut self) {
        let band_pass = self.band_pass();
        let accumulator = self.accumulator_cycle();
        let o = &mut self.study.hydraulic_options;
        if matches!(o.velocity_estimation, VelocityEstimation::BandPass { .. }) {
            o.velocity_estimation = band_pass;
        }
        if matches!(o.supply, SupplyPressure::AccumulatorCycle { .. }) {
            o.supply = accumulator;
        }
    }

    /// The hydraulic options with every option that has parameters switched on, so that
    /// the library checks the parameters of the options that are off too.
    fn every_option_on(&self) -> HydraulicOptions {
        let mut o = self.study.hydraulic_options;
        o.velocity_estimation = self.band_pass();
        o.supply = self.accumulator_cycle();
        o
    }
}

macro_rules! key {
    ($key:literal, $unit:literal, $description:literal, $source:literal, $($field:ident).+) => {
        Key {
            key: $key,
            unit: $unit,
            description: $description,
            source: $source,
            kind: KeyKind::Number,
            get: |s: &Settings| s.study.$($field).+,
            set: |s: &mut Settings, v: f64| s.study.$($field).+ = v,
        }
    };
}

/// A number of the hydraulic options where 0 means none (`Option<f64>` in the library).
macro_rules! optional_key {
    ($key:literal, $unit:literal, $description:literal, $source:literal, $field:ident) => {
        Key {
            key: $key,
            unit: $unit,
            description: $description,
            source: $source,
            kind: KeyKind::NumberOrNone,
            get: |s: &Settings| s.study.hydraulic_options.$field.unwrap_or(0.0),
            set: |s: &mut Settings, v: f64| {
                s.study.hydraulic_options.$field = (v != 0.0).then_some(v)
            },
        }
    };
}

/// A parameter of an option kept in [`Settings`] (`$store[$index]`).
macro_rules! stored_key {
    ($key:literal, $unit:literal, $description:literal, $source:literal, $store:ident, $index:literal) => {
        Key {
            key: $key,
            unit: $unit,
            description: $description,
            source: $source,
            kind: KeyKind::Number,
            get: |s: &Settings| s.$store[$index],
            set: |s: &mut Settings, v: f64| {
                s.$store[$index] = v;
                s.sync();
            },
        }
    };
}

/// The names of `hydraulic.leakage_form`.
pub const LEAKAGE_FORMS: &[(&str, &str)] = &[
    (
        "mass-conserving",
        "Ql = Cp (Py − Pz) leaves chamber y and enters chamber z",
    ),
    (
        "thesis-figure-5.11",
        "as the thesis's Figure 5.11 code: Ql added to both chambers (creates fluid)",
    ),
];

/// The names of `hydraulic.velocity_estimation`.
pub const VELOCITY_ESTIMATIONS: &[(&str, &str)] = &[
    ("ideal", "the true velocities x3, x4"),
    (
        "band-pass",
        "each velocity is the measured acceleration through K s/(s² + α s + β)",
    ),
];

/// The names of `hydraulic.supply`.
pub const SUPPLIES: &[(&str, &str)] = &[
    ("constant", "Ps = hydraulic.supply_pressure at all times"),
    (
        "accumulator",
        "Ps cycles between the accumulator minimum and maximum (triangle wave)",
    ),
];

/// Every configuration key, in the order of the configuration file.
pub static KEYS: &[Key] = &[
    key!(
        "vehicle.axle_mass",
        "kg",
        "M1, axle (unsprung) mass",
        "Figure 3.1 d",
        vehicle.axle_mass
    ),
    key!(
        "vehicle.body_mass",
        "kg",
        "M2, body (sprung) mass",
        "Figure 3.1 d",
        vehicle.body_mass
    ),
    key!(
        "vehicle.tyre_stiffness",
        "N/m",
        "λ, tyre stiffness",
        "chapter 3, 4.1.1 (Figure 4.1 b simulates with 31 450)",
        vehicle.tyre_stiffness
    ),
    key!(
        "vehicle.spring_stiffness",
        "N/m",
        "ks, body spring stiffness",
        "chapter 4 (17 500 measured)",
        vehicle.spring_stiffness
    ),
    key!(
        "weights.q1",
        "1/m²",
        "q1, LQR weight on the tyre deflection (x1 − x0)²",
        "eq 4.1",
        weights.road_holding
    ),
    key!(
        "weights.q2",
        "1/m²",
        "q2, LQR weight on the suspension travel (x1 − x2)²",
        "eq 4.1",
        weights.suspension_travel
    ),
    key!(
        "weights.r",
        "1/N²",
        "r, LQR weight on the control force u²",
        "eq 4.1",
        weights.control
    ),
    key!(
        "sub_optimal.spring_stiffness",
        "N/m",
        "ks chosen for the sub-optimal realisation",
        "eq 4.4, 4.5",
        sub_optimal_spring_stiffness
    ),
    key!(
        "frequency_shaped.kp",
        "",
        "Kp, proportional coefficient of the PID filter",
        "eq 4.8",
        frequency_shaped.filter.proportional
    ),
    key!(
        "frequency_shaped.ki",
        "1/s",
        "Ki, integral coefficient of the PID filter",
        "eq 4.8",
        frequency_shaped.filter.integral
    ),
    key!(
        "frequency_shaped.kd",
        "s",
        "Kd, derivative coefficient of the PID filter",
        "eq 4.8",
        frequency_shaped.filter.derivative
    ),
    key!(
        "frequency_shaped.q1",
        "1/m²",
        "q1, weight on (x1 − x0)²",
        "eq 4.9",
        frequency_shaped.road_holding
    ),
    key!(
        "frequency_shaped.q2",
        "1/m²",
        "q2, weight on (x2 − x1)²",
        "eq 4.9",
        frequency_shaped.suspension_travel
    ),
    key!(
        "frequency_shaped.q3",
        "1/m²",
        "q3, weight on the filter output y2²",
        "eq 4.9",
        frequency_shaped.filtered_travel
    ),
    key!(
        "frequency_shaped.r",
        "1/N²",
        "R, weight on u²",
        "eq 4.10 (exponent lost in the OCR; the printed gains imply 1e-7)",
        frequency_shaped.control
    ),
    key!(
        "hydraulic.bulk_modulus",
        "Pa",
        "β, oil bulk modulus",
        "Figure 4.1 b",
        actuator.bulk_modulus
    ),
    key!(
        "hydraulic.supply_pressure",
        "Pa",
        "Ps, supply pressure",
        "Figure 4.1 b",
        actuator.supply_pressure
    ),
    key!(
        "hydraulic.return_pressure",
        "Pa",
        "Pe, return pressure",
        "Figure 4.1 b",
        actuator.return_pressure
    ),
    key!(
        "hydraulic.initial_chamber_pressure",
        "Pa",
        "Py0 = Pz0, initial chamber pressure",
        "Figure 4.1 b (as coded)",
        actuator.initial_chamber_pressure
    ),
    key!(
        "hydraulic.flow_coefficient",
        "m³/s/(m·√Pa)",
        "Csp, spool flow coefficient",
        "Figure 4.1 b, eq 4.20",
        actuator.spool_flow_coefficient
    ),
    key!(
        "hydraulic.spool_gain",
        "m/V",
        "Kf, spool displacement per volt of force error",
        "Figure 4.1 b, eq 4.18",
        actuator.spool_gain
    ),
    key!(
        "hydraulic.spool_limit",
        "m",
        "Xmax, spool travel limit",
        "Figure 4.1 b, eq 4.18",
        actuator.spool_limit
    ),
    key!(
        "hydraulic.piston_area_y",
        "m²",
        "Ay, piston area on the y side",
        "Figure 4.1 b",
        actuator.piston_area_y
    ),
    key!(
        "hydraulic.piston_area_z",
        "m²",
        "Az, piston area on the z side",
        "Figure 4.1 b",
        actuator.piston_area_z
    ),
    key!(
        "hydraulic.chamber_volume_y",
        "m³",
        "Vy0, y chamber volume at zero deflection",
        "Figure 4.1 b",
        actuator.chamber_volume_y
    ),
    key!(
        "hydraulic.chamber_volume_z",
        "m³",
        "Vz0, z chamber volume at zero deflection",
        "Figure 4.1 b",
        actuator.chamber_volume_z
    ),
    key!(
        "hydraulic.leakage",
        "m³/s/Pa",
        "Cp, leakage across the piston",
        "Figure 5.11 (0 in Figure 4.1 b)",
        actuator.leakage_coefficient
    ),
    key!(
        "hydraulic.load_cell_gain",
        "V/N",
        "Klc, load-cell gain",
        "Figure 4.1 b, eq 4.13",
        actuator.load_cell_gain
    ),
    key!(
        "hydraulic.position_gain",
        "V/m",
        "Klp, body-position transducer gain (as coded)",
        "Figure 4.1 b, eq 4.14",
        actuator.position_gain
    ),
    key!(
        "hydraulic.position_filter_gain",
        "",
        "Klpfilter, gain of the position filter",
        "Figure 4.1 b",
        actuator.position_filter_gain
    ),
    key!(
        "hydraulic.position_filter_a1",
        "1/s",
        "a1 of the position filter 1/(s² + a1 s + a2)",
        "Figure 4.1 b",
        actuator.position_filter_a1
    ),
    key!(
        "hydraulic.position_filter_a2",
        "1/s²",
        "a2 of the position filter 1/(s² + a1 s + a2)",
        "Figure 4.1 b",
        actuator.position_filter_a2
    ),
    Key {
        key: "hydraulic.leakage_form",
        unit: "",
        description: "Ql form: how the piston leakage enters the pressure equations",
        source: "spec 02 section 2.2; Figure 5.11 (the thesis's own form, labelled)",
        kind: KeyKind::Choice(LEAKAGE_FORMS),
        get: |s: &Settings| match s.study.hydraulic_options.leakage_form {
            LeakageForm::MassConserving => 0.0,
            LeakageForm::ThesisFigure511 => 1.0,
        },
        set: |s: &mut Settings, v: f64| {
            s.study.hydraulic_options.leakage_form = if v == 1.0 {
                LeakageForm::ThesisFigure511
            } else {
                LeakageForm::MassConserving
            }
        },
    },
    key!(
        "hydraulic.valve_time_constant",
        "s",
        "τ, first-order servo-valve lag (0 = none)",
        "section 4.2.2 (tried, found negligible; off)",
        hydraulic_options.valve_time_constant_s
    ),
    key!(
        "hydraulic.spool_lap",
        "m",
        "u, equal lap of the spool lands (> 0 overlap, < 0 underlap, 0 critically centred)",
        "spec 02 section 2.5 (0: critically centred, as the thesis)",
        hydraulic_options.spool_lap_m
    ),
    optional_key!(
        "hydraulic.drive_filter_cutoff",
        "Hz",
        "fc, cut-off of the third-order Butterworth low-pass in the valve drive (0 = none)",
        "spec 02 section 2.5 (the thesis's −42 dB at 50 Hz implies 10 Hz); off in the model",
        drive_filter_cutoff_hz
    ),
    Key {
        key: "hydraulic.velocity_estimation",
        unit: "",
        description: "Velocities of the desired force: ideal sensors or band-pass integrators",
        source: "Figure 3.5, eq 3.3 (ideal in the thesis model, section 4.2.2)",
        kind: KeyKind::Choice(VELOCITY_ESTIMATIONS),
        get: |s: &Settings| match s.study.hydraulic_options.velocity_estimation {
            VelocityEstimation::Ideal => 0.0,
            VelocityEstimation::BandPass { .. } => 1.0,
        },
        set: |s: &mut Settings, v: f64| {
            s.study.hydraulic_options.velocity_estimation = if v == 1.0 {
                s.band_pass()
            } else {
                VelocityEstimation::Ideal
            }
        },
    },
    stored_key!(
        "hydraulic.velocity_filter_gain",
        "",
        "K, gain of the band-pass integrator K s/(s² + α s + β) (1: calibrated)",
        "Figure 3.5",
        velocity_filter,
        0
    ),
    stored_key!(
        "hydraulic.velocity_filter_alpha",
        "rad/s",
        "α, damping coefficient of the band-pass integrator",
        "Figure 3.5 (R = 2 MΩ, C = 2 µF)",
        velocity_filter,
        1
    ),
    stored_key!(
        "hydraulic.velocity_filter_beta",
        "rad²/s²",
        "β, constant coefficient of the band-pass integrator (√β = 0.25 rad/s, 0.04 Hz)",
        "Figure 3.5 (R = 2 MΩ, C = 2 µF)",
        velocity_filter,
        2
    ),
    Key {
        key: "hydraulic.supply",
        unit: "",
        description: "Ps(t): constant, or the accumulator's charging cycle",
        source: "sections 3.2, 5.2 (constant in the thesis model)",
        kind: KeyKind::Choice(SUPPLIES),
        get: |s: &Settings| match s.study.hydraulic_options.supply {
            SupplyPressure::Constant => 0.0,
            SupplyPressure::AccumulatorCycle { .. } => 1.0,
        },
        set: |s: &mut Settings, v: f64| {
            s.study.hydraulic_options.supply = if v == 1.0 {
                s.accumulator_cycle()
            } else {
                SupplyPressure::Constant
            }
        },
    },
    stored_key!(
        "hydraulic.accumulator_min_pressure",
        "Pa",
        "Ps,min, lowest supply pressure of the accumulator cycle",
        "sections 3.2, 5.2 (9.3 MPa)",
        accumulator,
        0
    ),
    stored_key!(
        "hydraulic.accumulator_max_pressure",
        "Pa",
        "Ps,max, highest supply pressure of the accumulator cycle",
        "sections 3.2, 5.2 (10.5 MPa)",
        accumulator,
        1
    ),
    stored_key!(
        "hydraulic.accumulator_period",
        "s",
        "T_acc, period of the accumulator cycle",
        "section 5.2 (about 7.3 s)",
        accumulator,
        2
    ),
    optional_key!(
        "hydraulic.drive_limit",
        "m",
        "Xcmd, limit of the spool command Kf·Vdrive before the spool clamp (0 = none)",
        "spec 02 section 2.5 (drive-current limit; none in the thesis)",
        drive_limit_m
    ),
    key!(
        "hydraulic.coulomb_friction",
        "N",
        "Fc, Coulomb friction between piston and cylinder (0 = none)",
        "spec 02 section 2.5 (hydrostatic bearings: too low to measure, under 5 N); 0 in the model",
        hydraulic_options.coulomb_friction_n
    ),
    key!(
        "hydraulic.friction_velocity_scale",
        "m/s",
        "v_ε, velocity scale of the friction regularisation Fc·tanh(v/v_ε)",
        "toolkit option (not in the thesis)",
        hydraulic_options.friction_velocity_scale_m_per_s
    ),
    key!(
        "hydraulic.flow_smoothing_pressure",
        "Pa",
        "p_ε, smoothing of the sgnsqrt flow law (0 = the exact thesis law)",
        "toolkit option (0: eq 4.19–4.21 exactly, as the thesis)",
        hydraulic_options.flow_smoothing_pressure_pa
    ),
    key!(
        "hydraulic.integrator_soft_start",
        "s",
        "T_soft, soft start of the integral term: its gain rises smoothly from 0 at t = 0 to full at T_soft (0 = none)",
        "thesis section 5.2 (\"a reduced gain on the integral ... at least during system start up\"); 0 in the model",
        hydraulic_options.integrator_soft_start_s
    ),
    key!(
        "hydraulic.integrator_anti_windup",
        "s",
        "T_t, tracking time of back-calculation anti-windup on the integral while the spool command is clamped (0 = none)",
        "toolkit option (Åström & Hägglund 2006, section 3.5); not in the thesis",
        hydraulic_options.integrator_anti_windup_s
    ),
    key!(
        "hydraulic.integrator_offset",
        "m",
        "δ, offset of the integrator's input (transducer zero error or integrator drift): it integrates x2 − x1 + δ",
        "thesis section 5.2 (drift of the valve and integrator); 0 in the model",
        hydraulic_options.integrator_offset_m
    ),
    key!(
        "baseline.passive_damping",
        "N·s/m",
        "cs, passive damper between the masses of the linear baselines",
        "toolkit default (not in the thesis)",
        baselines.passive_damping
    ),
    key!(
        "baseline.sky_damping",
        "N·s/m",
        "c_sky, skyhook damping to an inertial reference",
        "toolkit default (not in the thesis)",
        baselines.sky_damping
    ),
    key!(
        "baseline.ground_damping",
        "N·s/m",
        "c_gnd, groundhook damping from the axle to the ground",
        "toolkit default (not in the thesis)",
        baselines.ground_damping
    ),
    key!(
        "baseline.hybrid_blend",
        "",
        "α of the hybrid law, in [0, 1] (1 skyhook, 0 groundhook)",
        "toolkit default (not in the thesis)",
        baselines.hybrid_blend
    ),
    key!(
        "baseline.semi_active_min_damping",
        "N·s/m",
        "c_min, softest setting of the semi-active damper",
        "toolkit default (not in the thesis)",
        baselines.semi_active_min_damping
    ),
    key!(
        "baseline.semi_active_max_damping",
        "N·s/m",
        "c_max, hardest setting of the semi-active damper",
        "toolkit default (not in the thesis)",
        baselines.semi_active_max_damping
    ),
    key!(
        "road.amplitude",
        "m",
        "X0, amplitude of the sinusoidal road of the nonlinear runs",
        "Figure 4.1 b (X0 = 4.1 mm, 8.2 mm peak to peak)",
        road.amplitude
    ),
];

/// The embedded presets: name and TOML text.
pub static PRESETS: &[(&str, &str)] = &[("thesis-rig", include_str!("../presets/thesis-rig.toml"))];

/// The preset used when `--preset` is not given.
pub const DEFAULT_PRESET: &str = "thesis-rig";

/// The sections, in the order of [`KEYS`].
pub fn sections() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for k in KEYS {
        if !out.contains(&k.section()) {
            out.push(k.section());
        }
    }
    out
}

/// The key called `dotted`, if there is one.
pub fn find_key(dotted: &str) -> Option<(usize, &'static Key)> {
    KEYS.iter().enumerate().find(|(_, k)| k.key == dotted)
}

/// Where the effective value of a key came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// The named preset.
    Preset(&'static str),
    /// A configuration file (its path as given).
    File(String),
    /// A `--set` argument (as given).
    Set(String),
    /// One value of a `sweep --vary KEY=V1,V2,..` (the key and that value, `KEY=V`).
    Vary(String),
}

/// The effective configuration.
#[derive(Debug, Clone)]
pub struct Config {
    /// The study, and the parameters of the options that are off.
    pub settings: Settings,
    /// The preset used as the base.
    pub preset: &'static str,
    /// The configuration file, if any.
    pub file: Option<String>,
    /// The `--set` arguments, in order.
    pub sets: Vec<String>,
    /// Where each key's value came from, indexed like [`KEYS`].
    pub origins: Vec<Origin>,
}

/// Levenshtein distance between two strings (by characters).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut current = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != *cb);
            current[j + 1] = substitution.min(previous[j + 1] + 1).min(current[j] + 1);
        }
        previous = current;
    }
    previous[b.len()]
}

/// The candidate closest to `word`, if it is close enough to be a likely typo.
fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(2);
    candidates
        .into_iter()
        .map(|c| (edit_distance(word, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// The error for a key that is not in the registry, with the closest valid key and the
/// list of valid keys (of the section when the section exists, otherwise the sections).
pub fn unknown_key_error(dotted: &str, place: &str) -> CliError {
    let (section, name) = dotted.split_once('.').unwrap_or(("", dotted));
    let known_section = sections().contains(&section);
    // A close full key, or a key with the same name in another section.
    let suggestion = closest(dotted, KEYS.iter().map(|k| k.key)).or_else(|| {
        let same_name: Vec<&str> = KEYS
            .iter()
            .filter(|k| k.name() == name)
            .map(|k| k.key)
            .collect();
        (same_name.len() == 1).then(|| same_name[0])
    });
    let mut message = format!("unknown configuration key '{dotted}'{place}");
    if let Some(s) = suggestion {
        message.push_str(&format!(" (did you mean '{s}'?)"));
    }
    let hint = if known_section {
        let names: Vec<&str> = KEYS
            .iter()
            .filter(|k| k.section() == section)
            .map(|k| k.name())
            .collect();
        format!(
            "valid keys in [{section}]: {}; `suspension config --list` shows every key with its unit",
            names.join(", ")
        )
    } else {
        format!(
            "keys are written section.name; the sections are {}; `suspension config --list` shows every key with its unit",
            sections().join(", ")
        )
    };
    CliError::input(message).with_hint(hint)
}

/// Parse a number as `--set` accepts it: a decimal or exponent literal, optionally with
/// `_` digit separators (`31_500`); `nan` and `inf` parse (and are rejected later with the
/// key's own rule).
pub fn parse_number(text: &str) -> Option<f64> {
    let t = text.trim();
    if t.is_empty() {
        return None;
    }
    t.parse::<f64>().ok().or_else(|| {
        let cleaned = t.replace('_', "");
        if cleaned != t && !t.starts_with('_') && !t.ends_with('_') && !t.contains("__") {
            cleaned.parse::<f64>().ok()
        } else {
            None
        }
    })
}

/// Line and column (1-based) of a byte offset in `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Describe a TOML value's type for a message.
fn toml_type(value: &toml::Value) -> &'static str {
    match value {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a float",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date-time",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

/// Apply a TOML document onto `settings`, recording `origin` for each key it sets.
/// Returns which keys it set. `label` names the document in messages.
fn apply_toml(
    settings: &mut Settings,
    origins: &mut [Origin],
    text: &str,
    label: &str,
    origin: &Origin,
) -> Result<Vec<bool>, CliError> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let at = e
            .span()
            .map(|span| {
                let (line, column) = line_column(text, span.start);
                format!(" at line {line}, column {column}")
            })
            .unwrap_or_default();
        CliError::input(format!(
            "cannot parse {label} as TOML{at}: {}",
            e.message().trim()
        ))
        .with_hint(
            "the file must be TOML with sections such as [vehicle] and lines key = number; `suspension config` prints a complete valid file",
        )
    })?;
    let mut set = vec![false; KEYS.len()];
    let place = format!(" in {label}");
    for (section, body) in &table {
        let entries = match body {
            toml::Value::Table(entries) => entries,
            other => {
                // A bare `key = value` outside any section.
                if sections().contains(&section.as_str()) {
                    return Err(CliError::input(format!(
                        "'{section}'{place} must be a section [{section}], found {}",
                        toml_type(other)
                    ))
                    .with_hint(format!(
                        "write [{section}] on its own line and put its keys below it"
                    )));
                }
                return Err(unknown_key_error(section, &place));
            }
        };
        if !sections().contains(&section.as_str()) {
            let first = entries.keys().next().map_or("", String::as_str);
            let suggestion = closest(section, sections());
            let mut message = format!("unknown configuration section [{section}]{place}");
            if let Some(s) = suggestion {
                message.push_str(&format!(" (did you mean [{s}]?)"));
            } else if !first.is_empty() {
                return Err(unknown_key_error(&format!("{section}.{first}"), &place));
            }
            return Err(CliError::input(message).with_hint(format!(
                "the sections are {}; `suspension config --list` shows every key with its unit",
                sections().join(", ")
            )));
        }
        for (name, value) in entries {
            let dotted = format!("{section}.{name}");
            let Some((index, key)) = find_key(&dotted) else {
                return Err(unknown_key_error(&dotted, &place));
            };
            let number = match (key.kind, value) {
                (KeyKind::Choice(_), toml::Value::String(text)) => {
                    key.choice_index(text).ok_or_else(|| {
                        CliError::input(format!(
                            "{dotted}{place}: '{text}' is not one of {}",
                            key.choice_list()
                        ))
                        .with_hint(format!(
                            "write it as {name} = {} ({})",
                            key.toml_value(key.preset_value()),
                            choice_meanings(key)
                        ))
                    })?
                }
                (KeyKind::Choice(_), other) => {
                    return Err(CliError::input(format!(
                        "{dotted}{place} must be one of {} (a string), found {}",
                        key.choice_list(),
                        toml_type(other)
                    ))
                    .with_hint(format!(
                        "write it as {name} = {} (with the quotes)",
                        key.toml_value(key.preset_value())
                    )));
                }
                (_, toml::Value::Float(f)) => *f,
                (_, toml::Value::Integer(i)) => *i as f64,
                (_, other) => {
                    return Err(CliError::input(format!(
                        "{dotted}{place} must be a number in {}, found {}",
                        key.unit_label(),
                        toml_type(other)
                    ))
                    .with_hint(format!(
                        "write it as {name} = {} (a number, without quotes)",
                        toml_float(key.preset_value())
                    )));
                }
            };
            (key.set)(settings, number);
            origins[index] = origin.clone();
            set[index] = true;
        }
    }
    Ok(set)
}

/// The choices of a key with their meanings, for a hint: `constant: …; accumulator: …`.
fn choice_meanings(key: &Key) -> String {
    key.choices()
        .unwrap_or(&[])
        .iter()
        .map(|(n, m)| format!("{n}: {m}"))
        .collect::<Vec<_>>()
        .join("; ")
}

/// Parse the value of `key` as `--set` (and `sweep --vary`) accept it: a number, or for
/// a choice one of its names. `flag` names the argument in messages (`--set KEY=VALUE`).
pub fn parse_key_value(key: &Key, text: &str, flag: &str) -> Result<f64, CliError> {
    if key.choices().is_some() {
        return key.choice_index(text).ok_or_else(|| {
            CliError::input(format!(
                "{flag}: '{}' is not a choice of {} ({})",
                text.trim(),
                key.key,
                key.description
            ))
            .with_hint(format!(
                "give one of {} ({})",
                key.choice_list(),
                choice_meanings(key)
            ))
        });
    }
    parse_number(text).ok_or_else(|| {
        CliError::input(format!(
            "{flag}: '{}' is not a number ({} in {})",
            text.trim(),
            key.description,
            key.unit_label()
        ))
        .with_hint(format!(
            "give a decimal number such as {}={}",
            key.key,
            fmt_shortest(key.preset_value())
        ))
    })
}

/// The preset called `name`: its name (with the static lifetime) and its TOML text.
pub fn find_preset(name: &str) -> Result<(&'static str, &'static str), CliError> {
    PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .copied()
        .ok_or_else(|| {
            let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
            let mut message = format!("unknown preset '{name}'");
            if let Some(s) = closest(name, names.iter().copied()) {
                message.push_str(&format!(" (did you mean '{s}'?)"));
            }
            CliError::input(message).with_hint(format!("the presets are: {}", names.join(", ")))
        })
}

/// The settings a preset defines. Every key must be set by it.
pub fn preset_settings(name: &str) -> Result<Settings, CliError> {
    let (name, text) = find_preset(name)?;
    let mut settings = Settings::THESIS_RIG;
    let mut origins = vec![Origin::Preset(name); KEYS.len()];
    let set = apply_toml(
        &mut settings,
        &mut origins,
        text,
        &format!("preset '{name}'"),
        &Origin::Preset(name),
    )
    .map_err(|e| CliError::internal(format!("embedded {}", e.message)))?;
    if let Some(missing) = KEYS.iter().zip(&set).find(|(_, s)| !**s).map(|(k, _)| k) {
        return Err(CliError::internal(format!(
            "embedded preset '{name}' does not set {}",
            missing.key
        )));
    }
    Ok(settings)
}

/// The one-line message of a parameter error, with the unit written for people.
pub fn parameter_message(e: &ParameterError) -> String {
    let unit = if e.unit.is_empty() || e.unit == "1" {
        " (dimensionless)".to_string()
    } else {
        format!(" {}", e.unit)
    };
    format!(
        "{} = {}{unit} is not accepted: {}",
        e.key,
        fmt_shortest(e.value),
        e.accepted
    )
}

/// Check the settings: the study ([`Study::validate`]), the parameters of the options
/// that are off, the checks of the hydraulic model that combine the options with the
/// actuator (spool lap below the spool limit, accumulator above the return pressure),
/// the "0 = none" keys, then finiteness of every key.
pub fn validate_settings(settings: &Settings) -> Result<(), ParameterError> {
    for key in KEYS {
        let v = (key.get)(settings);
        if key.kind == KeyKind::NumberOrNone && !(v == 0.0 || (v.is_finite() && v > 0.0)) {
            return Err(ParameterError::new(
                key.key,
                v,
                key.unit,
                "0 (none) or a finite number > 0",
            ));
        }
    }
    let study = &settings.study;
    study.validate()?;
    settings.every_option_on().validate("hydraulic")?;
    // The model's own combined checks, with the options as they are.
    if let Err(suspension::hydraulic::HydraulicError::Parameter(p)) = HydraulicModel::new(
        study.actuator,
        study.vehicle,
        DesiredForce::ZERO,
        study.hydraulic_options,
        RoadInput::flat(),
    ) {
        return Err(p);
    }
    for key in KEYS {
        let v = (key.get)(settings);
        if !v.is_finite() {
            return Err(ParameterError::new(key.key, v, key.unit, "a finite number"));
        }
    }
    Ok(())
}

impl Config {
    /// Build the effective configuration from a preset, an optional file and `--set`
    /// arguments, and validate it.
    pub fn load(
        preset: Option<&str>,
        file: Option<&Path>,
        sets: &[String],
    ) -> Result<Self, CliError> {
        let (preset, _) = find_preset(preset.unwrap_or(DEFAULT_PRESET))?;
        let mut settings = preset_settings(preset)?;
        let mut origins = vec![Origin::Preset(preset); KEYS.len()];

        let file_label = file.map(|p| p.display().to_string());
        if let (Some(path), Some(label)) = (file, &file_label) {
            let text = std::fs::read_to_string(path).map_err(|e| {
                CliError::input(format!("cannot read config file '{label}': {e}")).with_hint(
                    "give the path of a TOML file with --config; `suspension config > my.toml` writes one to start from",
                )
            })?;
            apply_toml(
                &mut settings,
                &mut origins,
                &text,
                &format!("config file '{label}'"),
                &Origin::File(label.clone()),
            )?;
        }

        for arg in sets {
            let Some((dotted, value)) = arg.split_once('=') else {
                return Err(
                    CliError::input(format!("--set expects KEY=VALUE, got '{arg}'")).with_hint(
                        "for example --set vehicle.axle_mass=12.5 or --set weights.r=1e-8",
                    ),
                );
            };
            let dotted = dotted.trim();
            let Some((index, key)) = find_key(dotted) else {
                return Err(unknown_key_error(dotted, " in --set"));
            };
            let number = parse_key_value(key, value, &format!("--set {dotted}={value}"))?;
            (key.set)(&mut settings, number);
            origins[index] = Origin::Set(arg.clone());
        }

        let config = Self {
            settings,
            preset,
            file: file_label,
            sets: sets.to_vec(),
            origins,
        };
        config.validate()?;
        Ok(config)
    }

    /// Every value of the configuration (for reading a key with `Key::get`).
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The study every command computes with.
    pub fn study(&self) -> &Study {
        &self.settings.study
    }

    /// This configuration with `key` set to `value` (a number, or a choice's index), its
    /// origin recorded as `--vary KEY=TEXT`, validated.
    pub fn with_value(&self, key: &Key, value: f64, text: &str) -> Result<Self, CliError> {
        let mut config = self.clone();
        (key.set)(&mut config.settings, value);
        if let Some((index, _)) = find_key(key.key) {
            config.origins[index] = Origin::Vary(format!("{}={}", key.key, text.trim()));
        }
        config.validate()?;
        Ok(config)
    }

    /// Where the value of `dotted` came from.
    pub fn origin(&self, dotted: &str) -> Option<&Origin> {
        find_key(dotted).and_then(|(i, _)| self.origins.get(i))
    }

    /// A hint for fixing the value of `dotted`, according to where it came from.
    pub fn fix_hint(&self, dotted: &str, accepted: &str) -> String {
        let unit = find_key(dotted).map_or("", |(_, k)| k.unit);
        let want = if unit.is_empty() {
            accepted.to_string()
        } else {
            format!("{accepted}, in {unit}")
        };
        match self.origin(dotted) {
            Some(Origin::Set(arg)) => format!("change --set {arg}: give {want}"),
            Some(Origin::Vary(arg)) => format!("change the value {arg} of --vary: give {want}"),
            Some(Origin::File(path)) => {
                format!("change {dotted} in {path} (or override it with --set {dotted}=VALUE): give {want}")
            }
            Some(Origin::Preset(name)) => format!(
                "the value comes from preset '{name}'; override it with --set {dotted}=VALUE: give {want}"
            ),
            None => format!("give {want}"),
        }
    }

    /// The input error for a parameter error, with a hint naming where the value came from.
    pub fn parameter_error(&self, e: &ParameterError) -> CliError {
        CliError::input(parameter_message(e)).with_hint(self.fix_hint(&e.key, &e.accepted))
    }

    /// Check the settings ([`validate_settings`]).
    pub fn validate(&self) -> Result<(), CliError> {
        validate_settings(&self.settings).map_err(|e| self.parameter_error(&e))
    }

    /// A one-line description of the layers, e.g. `preset thesis-rig + file my.toml + 2 --set`.
    pub fn describe_sources(&self) -> String {
        let mut s = format!("preset {}", self.preset);
        if let Some(f) = &self.file {
            s.push_str(&format!(" + file {f}"));
        }
        if !self.sets.is_empty() {
            s.push_str(&format!(" + {} --set", self.sets.len()));
        }
        s
    }

    /// The effective configuration as a complete TOML file, every key commented with its
    /// unit and meaning, and marked when it differs from the preset.
    pub fn to_toml(&self) -> String {
        let base = preset_settings(self.preset).unwrap_or(Settings::THESIS_RIG);
        let mut out = String::new();
        out.push_str("# Effective configuration of `suspension` (");
        out.push_str(&self.describe_sources());
        out.push_str(").\n# Every value is SI; give this file back with --config FILE.\n");
        let mut current = "";
        for (key, origin) in KEYS.iter().zip(&self.origins) {
            if key.section() != current {
                current = key.section();
                out.push_str(&format!("\n[{current}]\n"));
            }
            let value = (key.get)(&self.settings);
            let changed = match origin {
                Origin::Preset(_) => String::new(),
                Origin::File(path) => format!(" Set in {path}"),
                Origin::Set(arg) => format!(" Set by --set {arg}"),
                Origin::Vary(arg) => format!(" Set by --vary {arg}"),
            };
            let differs = if value.to_bits() != (key.get)(&base).to_bits() {
                format!(" (preset: {})", key.display((key.get)(&base)))
            } else {
                String::new()
            };
            let unit = match key.kind {
                KeyKind::Choice(_) => format!("one of {}", key.choice_list()),
                _ => key.unit_label().to_string(),
            };
            out.push_str(&format!(
                "# {}, {unit}. Thesis: {}.{changed}{differs}\n{} = {}\n",
                key.description,
                key.source,
                key.name(),
                key.toml_value(value)
            ));
        }
        out
    }

    /// The keys as an aligned plain-text table: key, unit, effective value, description.
    pub fn list_keys(&self) -> String {
        let rows: Vec<[String; 4]> = KEYS
            .iter()
            .map(|k| {
                let description = match k.kind {
                    KeyKind::Choice(_) => {
                        format!("{} ({})", k.description, k.choice_list().replace('"', ""))
                    }
                    _ => k.description.to_string(),
                };
                [
                    k.key.to_string(),
                    k.unit_label().to_string(),
                    k.display((k.get)(&self.settings)),
                    description,
                ]
            })
            .collect();
        let header = [
            "KEY".to_string(),
            "UNIT".to_string(),
            "VALUE".to_string(),
            "DESCRIPTION".to_string(),
        ];
        let mut widths = [0usize; 3];
        for row in std::iter::once(&header).chain(&rows) {
            for (w, cell) in widths.iter_mut().zip(row.iter()) {
                *w = (*w).max(cell.chars().count());
            }
        }
        let mut out = String::new();
        for row in std::iter::once(&header).chain(&rows) {
            for (w, cell) in widths.iter().zip(row.iter()) {
                let pad = w - cell.chars().count();
                out.push_str(cell);
                out.push_str(&" ".repeat(pad + 2));
            }
            out.push_str(&row[3]);
            out.push('\n');
        }
        out
    }
}

/// The keys as a Markdown table (key, unit, `thesis-rig` value, meaning, thesis source),
/// the table of the README. A choice's unit column lists its names.
pub fn markdown_table() -> String {
    let base = preset_settings(DEFAULT_PRESET).unwrap_or(Settings::THESIS_RIG);
    let mut out = String::from(
        "| key | unit | thesis-rig | meaning | thesis source |\n|---|---|---|---|---|\n",
    );
    for k in KEYS {
        let (unit, value) = match k.kind {
            KeyKind::Choice(choices) => (
                format!(
                    "choice: {}",
                    choices
                        .iter()
                        .map(|(n, _)| format!("`{n}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                format!("`{}`", k.display((k.get)(&base))),
            ),
            _ => (k.unit_label().to_string(), k.display((k.get)(&base))),
        };
        out.push_str(&format!(
            "| `{}` | {unit} | {value} | {} | {} |\n",
            k.key, k.description, k.source
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preset_is_the_thesis_rig_exactly() {
        let settings = preset_settings("thesis-rig").unwrap();
        assert_eq!(settings, Settings::THESIS_RIG);
        assert_eq!(settings.study, Study::THESIS_RIG);
        for key in KEYS {
            assert_eq!(
                (key.get)(&settings).to_bits(),
                key.preset_value().to_bits(),
                "{}",
                key.key
            );
        }
    }

    /// A value of `key` different from the preset's (for a choice, another choice).
    fn other_value(key: &Key) -> f64 {
        match key.kind {
            KeyKind::Choice(_) => 1.0 - key.preset_value(),
            _ => 12345.5,
        }
    }

    #[test]
    fn every_key_reaches_its_own_field() {
        // Setting a key changes that key only.
        for (i, key) in KEYS.iter().enumerate() {
            let mut s = Settings::THESIS_RIG;
            (key.set)(&mut s, other_value(key));
            assert_eq!((key.get)(&s), other_value(key), "{}", key.key);
            for (j, other) in KEYS.iter().enumerate() {
                let changed = (other.get)(&s) != other.preset_value();
                assert_eq!(changed, i == j, "{} vs {}", key.key, other.key);
            }
        }
        let mut names: Vec<&str> = KEYS.iter().map(|k| k.key).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), KEYS.len());
    }

    #[test]
    fn option_parameters_reach_the_study_when_on() {
        let mut s = Settings::THESIS_RIG;
        let (_, gain) = find_key("hydraulic.velocity_filter_gain").unwrap();
        let (_, estimation) = find_key("hydraulic.velocity_estimation").unwrap();
        // The parameter first, then the choice, and the other way round.
        (gain.set)(&mut s, 1.04);
        assert_eq!(
            s.study.hydraulic_options.velocity_estimation,
            VelocityEstimation::Ideal
        );
        (estimation.set)(&mut s, 1.0);
        assert_eq!(
            s.study.hydraulic_options.velocity_estimation,
            VelocityEstimation::THESIS_MEASURED_GAIN
        );
        (gain.set)(&mut s, 1.0);
        assert_eq!(
            s.study.hydraulic_options.velocity_estimation,
            VelocityEstimation::THESIS_FIGURE_3_5
        );
        let (_, supply) = find_key("hydraulic.supply").unwrap();
        (supply.set)(&mut s, 1.0);
        assert_eq!(
            s.study.hydraulic_options.supply,
            SupplyPressure::THESIS_ACCUMULATOR
        );
        let (_, cutoff) = find_key("hydraulic.drive_filter_cutoff").unwrap();
        (cutoff.set)(&mut s, 10.0);
        assert_eq!(s.study.hydraulic_options.drive_filter_cutoff_hz, Some(10.0));
        (cutoff.set)(&mut s, 0.0);
        assert_eq!(s.study.hydraulic_options.drive_filter_cutoff_hz, None);
    }

    #[test]
    fn units_match_the_library_validation() {
        // A non-finite value of each numeric key is rejected naming that key and our unit
        // (also for the parameters of an option that is off).
        for key in KEYS {
            if key.choices().is_some() {
                continue;
            }
            let mut s = Settings::THESIS_RIG;
            (key.set)(&mut s, f64::NAN);
            let e = validate_settings(&s).expect_err(key.key);
            assert_eq!(e.key, key.key);
            // The library writes a pure number's unit as "" or "1".
            assert_eq!(unit_label(e.unit), key.unit_label(), "{}", key.key);
        }
    }

    #[test]
    fn effective_toml_round_trips() {
        let sets = vec![
            "weights.r=2e-8".to_string(),
            "vehicle.axle_mass=12.25".to_string(),
            "hydraulic.supply=accumulator".to_string(),
            "hydraulic.accumulator_period=5".to_string(),
            "hydraulic.drive_filter_cutoff=10".to_string(),
        ];
        let config = Config::load(None, None, &sets).unwrap();
        let mut settings = Settings::THESIS_RIG;
        let mut origins = vec![Origin::Preset("x"); KEYS.len()];
        let set = apply_toml(
            &mut settings,
            &mut origins,
            &config.to_toml(),
            "t",
            &Origin::File("t".into()),
        )
        .unwrap();
        assert!(set.iter().all(|s| *s));
        assert_eq!(settings, config.settings);
        assert_eq!(settings.study.weights.control, 2e-8);
        assert_eq!(
            settings.study.hydraulic_options.supply,
            SupplyPressure::AccumulatorCycle {
                min_pa: 9.3e6,
                max_pa: 10.5e6,
                period_s: 5.0
            }
        );
    }

    #[test]
    fn choices_parse_by_name() {
        let (_, key) = find_key("hydraulic.leakage_form").unwrap();
        assert_eq!(key.choice_index("thesis-figure-5.11"), Some(1.0));
        assert_eq!(key.choice_index(" Mass-Conserving "), Some(0.0));
        assert_eq!(key.choice_index("1"), None);
        assert!(parse_key_value(key, "bogus", "--set").is_err());
        assert_eq!(key.display(1.0), "thesis-figure-5.11");
        assert_eq!(key.toml_value(0.0), "\"mass-conserving\"");
        let (_, number) = find_key("hydraulic.spool_lap").unwrap();
        assert!(parse_key_value(number, "thesis", "--set").is_err());
        assert_eq!(parse_key_value(number, "1e-5", "--set").unwrap(), 1e-5);
    }

    #[test]
    fn suggestions() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        let e = unknown_key_error("vehicle.axle_mas", "");
        assert!(
            e.message.contains("did you mean 'vehicle.axle_mass'"),
            "{}",
            e.message
        );
        let e = unknown_key_error("axle_mass", "");
        assert!(e.message.contains("'vehicle.axle_mass'"), "{}", e.message);
        assert_eq!(parse_number("31_500"), Some(31_500.0));
        assert_eq!(parse_number(" 1e-8 "), Some(1e-8));
        assert_eq!(parse_number("abc"), None);
        assert_eq!(parse_number(""), None);
        assert!(parse_number("nan").is_some_and(f64::is_nan));
    }

    #[test]
    fn line_columns() {
        assert_eq!(line_column("ab\ncd", 4), (2, 2));
        assert_eq!(line_column("ab", 0), (1, 1));
        assert_eq!(line_column("ab", 99), (1, 3));
    }
}
