//! Configuration: the registry of keys, the embedded presets, TOML files and `--set`
//! overrides, and validation.
//!
//! Layers, each overriding the one before key by key:
//!
//! 1. the preset (`--preset NAME`, default `thesis-rig`), which sets every key;
//! 2. the file given by `--config FILE`, which may set any subset of the keys;
//! 3. every `--set KEY=VALUE`, in the order given.
//!
//! The effective [`Study`] is then checked with [`Study::validate`] before anything is
//! computed. Every key, its unit and its description live in [`KEYS`]; the key list of
//! `suspension config --list`, the README table and the error messages all come from it.

use std::path::Path;

use suspension::params::{ParameterError, Study};

use crate::error::CliError;
use crate::output::{fmt_shortest, toml_float};

/// One configuration key: its dotted name, its unit, what it means, where the thesis
/// gives it, and how to read and write it in a [`Study`].
pub struct Key {
    /// Dotted name, `section.name`.
    pub key: &'static str,
    /// SI unit; empty for a dimensionless value.
    pub unit: &'static str,
    /// What the value is.
    pub description: &'static str,
    /// Where the thesis gives the preset value.
    pub source: &'static str,
    /// Read the value from a study.
    pub get: fn(&Study) -> f64,
    /// Write the value into a study.
    pub set: fn(&mut Study, f64),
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

    /// The unit for people: `dimensionless` when there is none.
    pub fn unit_label(&self) -> &'static str {
        unit_label(self.unit)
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

macro_rules! key {
    ($key:literal, $unit:literal, $description:literal, $source:literal, $($field:ident).+) => {
        Key {
            key: $key,
            unit: $unit,
            description: $description,
            source: $source,
            get: |s: &Study| s.$($field).+,
            set: |s: &mut Study, v: f64| s.$($field).+ = v,
        }
    };
}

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
}

/// The effective configuration.
#[derive(Debug, Clone)]
pub struct Config {
    /// The study every command computes with.
    pub study: Study,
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

/// Apply a TOML document onto `study`, recording `origin` for each key it sets.
/// Returns which keys it set. `label` names the document in messages.
fn apply_toml(
    study: &mut Study,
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
            let number = match value {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                other => {
                    return Err(CliError::input(format!(
                        "{dotted}{place} must be a number in {}, found {}",
                        key.unit_label(),
                        toml_type(other)
                    ))
                    .with_hint(format!(
                        "write it as {name} = {} (a number, without quotes)",
                        toml_float((key.get)(&Study::THESIS_RIG))
                    )));
                }
            };
            (key.set)(study, number);
            origins[index] = origin.clone();
            set[index] = true;
        }
    }
    Ok(set)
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

/// The study a preset defines. Every key must be set by it.
pub fn preset_study(name: &str) -> Result<Study, CliError> {
    let (name, text) = find_preset(name)?;
    let mut study = Study::THESIS_RIG;
    let mut origins = vec![Origin::Preset(name); KEYS.len()];
    let set = apply_toml(
        &mut study,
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
    Ok(study)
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

impl Config {
    /// Build the effective configuration from a preset, an optional file and `--set`
    /// arguments, and validate it.
    pub fn load(
        preset: Option<&str>,
        file: Option<&Path>,
        sets: &[String],
    ) -> Result<Self, CliError> {
        let (preset, _) = find_preset(preset.unwrap_or(DEFAULT_PRESET))?;
        let mut study = preset_study(preset)?;
        let mut origins = vec![Origin::Preset(preset); KEYS.len()];

        let file_label = file.map(|p| p.display().to_string());
        if let (Some(path), Some(label)) = (file, &file_label) {
            let text = std::fs::read_to_string(path).map_err(|e| {
                CliError::input(format!("cannot read config file '{label}': {e}")).with_hint(
                    "give the path of a TOML file with --config; `suspension config > my.toml` writes one to start from",
                )
            })?;
            apply_toml(
                &mut study,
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
            let Some(number) = parse_number(value) else {
                return Err(CliError::input(format!(
                    "--set {dotted}={value}: '{}' is not a number ({} in {})",
                    value.trim(),
                    key.description,
                    key.unit_label()
                ))
                .with_hint(format!(
                    "give a decimal number such as --set {dotted}={}",
                    fmt_shortest((key.get)(&Study::THESIS_RIG))
                )));
            };
            (key.set)(&mut study, number);
            origins[index] = Origin::Set(arg.clone());
        }

        let config = Self {
            study,
            preset,
            file: file_label,
            sets: sets.to_vec(),
            origins,
        };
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

    /// Check the study ([`Study::validate`], then finiteness of every key).
    pub fn validate(&self) -> Result<(), CliError> {
        self.study
            .validate()
            .map_err(|e| self.parameter_error(&e))?;
        for key in KEYS {
            let v = (key.get)(&self.study);
            if !v.is_finite() {
                let e = ParameterError::new(key.key, v, key.unit, "a finite number");
                return Err(self.parameter_error(&e));
            }
        }
        Ok(())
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
        let base = preset_study(self.preset).unwrap_or(Study::THESIS_RIG);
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
            let value = (key.get)(&self.study);
            let changed = match origin {
                Origin::Preset(_) => String::new(),
                Origin::File(path) => format!(" Set in {path}"),
                Origin::Set(arg) => format!(" Set by --set {arg}"),
            };
            let differs = if value.to_bits() != (key.get)(&base).to_bits() {
                format!(" (preset: {})", fmt_shortest((key.get)(&base)))
            } else {
                String::new()
            };
            out.push_str(&format!(
                "# {}, {}. Thesis: {}.{changed}{differs}\n{} = {}\n",
                key.description,
                key.unit_label(),
                key.source,
                key.name(),
                toml_float(value)
            ));
        }
        out
    }

    /// The keys as an aligned plain-text table: key, unit, effective value, description.
    pub fn list_keys(&self) -> String {
        let rows: Vec<[String; 4]> = KEYS
            .iter()
            .map(|k| {
                [
                    k.key.to_string(),
                    k.unit_label().to_string(),
                    fmt_shortest((k.get)(&self.study)),
                    k.description.to_string(),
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
/// the table of the README.
pub fn markdown_table() -> String {
    let base = preset_study(DEFAULT_PRESET).unwrap_or(Study::THESIS_RIG);
    let mut out = String::from(
        "| key | unit | thesis-rig | meaning | thesis source |\n|---|---|---|---|---|\n",
    );
    for k in KEYS {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            k.key,
            k.unit_label(),
            fmt_shortest((k.get)(&base)),
            k.description,
            k.source
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preset_is_the_thesis_rig_exactly() {
        let study = preset_study("thesis-rig").unwrap();
        assert_eq!(study, Study::THESIS_RIG);
        for key in KEYS {
            assert_eq!(
                (key.get)(&study).to_bits(),
                (key.get)(&Study::THESIS_RIG).to_bits(),
                "{}",
                key.key
            );
        }
    }

    #[test]
    fn every_key_reaches_its_own_field() {
        // Setting a key changes that key only.
        for (i, key) in KEYS.iter().enumerate() {
            let mut s = Study::THESIS_RIG;
            (key.set)(&mut s, 12345.5);
            for (j, other) in KEYS.iter().enumerate() {
                let changed = (other.get)(&s) != (other.get)(&Study::THESIS_RIG);
                assert_eq!(changed, i == j, "{} vs {}", key.key, other.key);
            }
        }
        let mut names: Vec<&str> = KEYS.iter().map(|k| k.key).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), KEYS.len());
    }

    #[test]
    fn units_match_the_library_validation() {
        // A non-finite value of each key is rejected naming that key and our unit.
        for key in KEYS {
            let mut s = Study::THESIS_RIG;
            (key.set)(&mut s, f64::NAN);
            let e = s.validate().expect_err(key.key);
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
        ];
        let config = Config::load(None, None, &sets).unwrap();
        let mut study = Study::THESIS_RIG;
        let mut origins = vec![Origin::Preset("x"); KEYS.len()];
        let set = apply_toml(
            &mut study,
            &mut origins,
            &config.to_toml(),
            "t",
            &Origin::File("t".into()),
        )
        .unwrap();
        assert!(set.iter().all(|s| *s));
        assert_eq!(study, config.study);
        assert_eq!(study.weights.control, 2e-8);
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
