//! The command line's side of the configuration: loading the layers (preset,
//! `--config FILE`, `--set`) into the library's [`Configuration`], and turning the
//! library's [`ConfigError`] and [`ParameterError`] into one-line errors with a hint that
//! says where the value came from and how to fix it.
//!
//! The registry of keys, the presets, the TOML layering and the validation are the
//! library's (`suspension::config`); this module reads the file and words the hints.

use crate::cli::ConfigArgs;

use std::ops::Deref;
use std::path::Path;

pub use suspension::config::{
    find_key, parameter_message, parse_number, sections, unit_label, Key, KeyKind, Origin,
    DEFAULT_PRESET, KEYS,
};
use suspension::config::{
    key_applies, key_source, preset_study, unknown_key, ConfigError, Configuration, Expected,
    PRESETS,
};
use suspension::params::{ParameterError, Study};

use crate::error::CliError;
use crate::output::{fmt_shortest, toml_float};

/// The effective configuration of a command: the library's [`Configuration`] (read
/// through `Deref`), built from the command line's layers and validated.
#[derive(Debug, Clone)]
pub struct Config(Configuration);

impl Config {
    /// A configuration already built (by the Python package, from its `Study`), checked
    /// as [`Config::load`] checks one.
    pub(crate) fn from_configuration(configuration: Configuration) -> Result<Self, CliError> {
        let config = Self(configuration);
        config.validate()?;
        Ok(config)
    }
}

impl Deref for Config {
    type Target = Configuration;
    fn deref(&self) -> &Configuration {
        &self.0
    }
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

/// The hint for a key that is not in the registry: the keys of its section when the
/// section exists, otherwise the sections.
fn unknown_key_hint(dotted: &str) -> String {
    let (section, _) = dotted.split_once('.').unwrap_or(("", dotted));
    if sections().contains(&section) {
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
    }
}

/// The input error (exit 2) for a configuration error, with a hint on how to fix it. A
/// defect of an embedded preset is an internal error (exit 1).
pub fn config_error(e: &ConfigError) -> CliError {
    let message = e.to_string();
    let key_of = |key: &str| find_key(key).map(|(_, k)| k);
    let hint = match e {
        ConfigError::Toml { .. } => "the file must be TOML with sections such as [vehicle] and lines key = number; `suspension config` prints a complete valid file".to_string(),
        ConfigError::NotASection { section, .. } => {
            format!("write [{section}] on its own line and put its keys below it")
        }
        ConfigError::UnknownSection { .. } => format!(
            "the sections are {}; `suspension config --list` shows every key with its unit",
            sections().join(", ")
        ),
        ConfigError::UnknownKey { key, .. } => unknown_key_hint(key),
        ConfigError::NotAChoice { key, .. } => match key_of(key) {
            Some(k) => format!(
                "write it as {} = {} ({})",
                k.name(),
                k.toml_value(k.preset_value()),
                choice_meanings(k)
            ),
            None => String::new(),
        },
        ConfigError::WrongType {
            key,
            expected: Expected::Choice,
            ..
        } => match key_of(key) {
            Some(k) => format!(
                "write it as {} = {} (with the quotes)",
                k.name(),
                k.toml_value(k.preset_value())
            ),
            None => String::new(),
        },
        ConfigError::WrongType {
            key,
            expected: Expected::Number,
            ..
        } => match key_of(key) {
            Some(k) => format!(
                "write it as {} = {} (a number, without quotes)",
                k.name(),
                toml_float(k.preset_value())
            ),
            None => String::new(),
        },
        ConfigError::OverrideNotAChoice { key, .. } => match key_of(key) {
            Some(k) => format!("give one of {} ({})", k.choice_list(), choice_meanings(k)),
            None => String::new(),
        },
        ConfigError::NotANumber { key, .. } => match key_of(key) {
            Some(k) => format!(
                "give a decimal number such as {}={}",
                k.key,
                fmt_shortest(k.preset_value())
            ),
            None => String::new(),
        },
        ConfigError::OverrideSyntax { .. } => {
            "for example --set vehicle.axle_mass=12.5 or --set weights.r=1e-8".to_string()
        }
        ConfigError::UnknownPreset { .. } => {
            let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
            format!("the presets are: {}", names.join(", "))
        }
        ConfigError::IncompletePreset { .. } => return CliError::internal(message),
        ConfigError::Parameter(p) => {
            return CliError::input(parameter_message(p)).with_hint(format!(
                "give {}",
                want(&p.key, &p.accepted)
            ))
        }
    };
    if hint.is_empty() {
        CliError::input(message)
    } else {
        CliError::input(message).with_hint(hint)
    }
}

/// What to give for `dotted`: `accepted`, with the key's unit when it has one.
fn want(dotted: &str, accepted: &str) -> String {
    let unit = find_key(dotted).map_or("", |(_, k)| k.unit);
    if unit.is_empty() {
        accepted.to_string()
    } else {
        format!("{accepted}, in {unit}")
    }
}

/// The error for a key that is not in the registry, with the closest valid key and the
/// list of valid keys (of the section when the section exists, otherwise the sections).
pub fn unknown_key_error(dotted: &str, place: &str) -> CliError {
    config_error(&unknown_key(dotted, place))
}

/// Parse the value of `key` as `--set` (and `sweep --vary`) accept it: a number, or for
/// a choice one of its names. `flag` names the argument in messages (`--set KEY=VALUE`).
pub fn parse_key_value(key: &'static Key, text: &str, flag: &str) -> Result<f64, CliError> {
    suspension::config::parse_value(key, text, flag).map_err(|e| config_error(&e))
}

impl Config {
    /// Build the effective configuration from a preset, an optional file and `--set`
    /// arguments, and validate it.
    pub fn load(
        preset: Option<&str>,
        file: Option<&Path>,
        sets: &[String],
    ) -> Result<Self, CliError> {
        let name = preset.unwrap_or(DEFAULT_PRESET);
        let mut configuration = Configuration::preset(name).map_err(|e| match e {
            ConfigError::UnknownPreset { .. } => config_error(&e),
            other => CliError::internal(format!("embedded {other}")),
        })?;
        if let Some(path) = file {
            let label = path.display().to_string();
            let text = std::fs::read_to_string(path).map_err(|e| {
                CliError::input(format!("cannot read config file '{label}': {e}")).with_hint(
                    "give the path of a TOML file with --config; `suspension config > my.toml` writes one to start from",
                )
            })?;
            configuration
                .apply_file(&text, &label)
                .map_err(|e| config_error(&e))?;
        }
        for arg in sets {
            configuration.apply_set(arg).map_err(|e| config_error(&e))?;
        }
        let config = Self(configuration);
        config.validate()?;
        Ok(config)
    }

    /// The study every command computes with.
    pub fn study(&self) -> &Study {
        &self.0.study
    }

    /// This configuration with `key` set to `value` (a number, or a choice's index), its
    /// origin recorded as `--vary KEY=TEXT`, validated.
    pub fn with_value(&self, key: &Key, value: f64, text: &str) -> Result<Self, CliError> {
        let mut configuration = self.0.clone();
        if let Some((index, _)) = find_key(key.key) {
            let _ = key.set_raw(&mut configuration.study, value);
            configuration.origins[index] = Origin::Vary(format!("{}={}", key.key, text.trim()));
        }
        let config = Self(configuration);
        config.validate()?;
        Ok(config)
    }

    /// A hint for fixing the value of `dotted`, according to where it came from.
    pub fn fix_hint(&self, dotted: &str, accepted: &str) -> String {
        let want = want(dotted, accepted);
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

    /// The values that differ from the preset's origin, for hints: `: the values not from
    /// the preset are baseline.passive_damping = 0 N·s/m (--set baseline.passive_damping=0)`,
    /// or nothing when every value is the preset's.
    pub fn changed_values(&self) -> String {
        let mut parts = Vec::new();
        for key in suspension::config::KEYS {
            let from = match self.origin(key.key) {
                Some(Origin::Set(arg)) => format!("--set {arg}"),
                Some(Origin::Vary(arg)) => format!("--vary {arg}"),
                Some(Origin::File(path)) => format!("in {path}"),
                _ => continue,
            };
            let value = key.display(key.raw(self.study()));
            parts.push(format!(
                "{} = {value} {} ({from})",
                key.key,
                key.unit_label()
            ));
        }
        if parts.is_empty() {
            String::new()
        } else {
            format!(": the values not from the preset are {}", parts.join(", "))
        }
    }

    /// The input error for a parameter error, with a hint naming where the value came from.
    pub fn parameter_error(&self, e: &ParameterError) -> CliError {
        CliError::input(parameter_message(e)).with_hint(self.fix_hint(&e.key, &e.accepted))
    }

    /// Check the settings ([`suspension::config::validate`]).
    pub fn validate(&self) -> Result<(), CliError> {
        self.0.validate().map_err(|e| {
            let model = self.study().car.model;
            if key_applies(&e.key, model) {
                return self.parameter_error(&e);
            }
            // A key of the other vehicle: the fix is to drop it or to change the vehicle,
            // not another value.
            let drop = match self.origin(&e.key) {
                Some(Origin::Set(arg)) => format!("leave out --set {arg}"),
                Some(Origin::Vary(arg)) => format!("leave out --vary {arg}"),
                Some(Origin::File(path)) => format!("remove {} from {path}", e.key),
                _ => format!("leave {} at the preset's value", e.key),
            };
            let vehicle = if model.is_whole_vehicle() {
                "--set vehicle.model=quarter"
            } else {
                "--set vehicle.model=full (or half)"
            };
            CliError::input(parameter_message(&e)).with_hint(format!(
                "{drop}, or give {vehicle} to study the vehicle it describes"
            ))
        })
    }

    /// The keys as an aligned plain-text table: key, unit, effective value, description,
    /// and where the preset's value comes from ([`key_source`]); a key of the other
    /// vehicle than the configuration's is marked as not used.
    pub fn list_keys(&self) -> String {
        let model = self.study.car.model;
        let rows: Vec<[String; 5]> = KEYS
            .iter()
            .map(|k| {
                let description = match k.kind {
                    KeyKind::Choice(_) => {
                        format!("{} ({})", k.description, k.choice_list().replace('"', ""))
                    }
                    _ => k.description.to_string(),
                };
                let source = if key_applies(k.key, model) {
                    key_source(self.preset, k).to_string()
                } else {
                    format!(
                        "{} [not used by the {model} car]",
                        key_source(self.preset, k)
                    )
                };
                [
                    k.key.to_string(),
                    k.unit_label().to_string(),
                    k.display(k.raw(&self.study)),
                    description,
                    source,
                ]
            })
            .collect();
        let header = [
            "KEY".to_string(),
            "UNIT".to_string(),
            "VALUE".to_string(),
            "DESCRIPTION".to_string(),
            format!("SOURCE (preset {})", self.preset),
        ];
        let mut widths = [0usize; 4];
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
            out.push_str(&row[4]);
            out.push('\n');
        }
        out
    }
}

/// The presets with the vehicle each describes, for `config --presets`.
pub fn presets_text() -> String {
    let mut out = String::from("Presets (--preset NAME; each sets every key):\n");
    let rows: Vec<Vec<String>> = PRESETS
        .iter()
        .map(|(name, _)| {
            let (model, what) = match preset_study(name) {
                Ok(study) => (
                    study.car.model.name().to_string(),
                    if study.car.model.is_whole_vehicle() {
                        format!(
                            "{} car: body {} kg, wheelbase {} m",
                            study.car.model,
                            fmt_shortest(study.car.body.mass),
                            fmt_shortest(study.car.geometry.wheelbase())
                        )
                    } else {
                        format!(
                            "quarter car: body {} kg, axle {} kg",
                            fmt_shortest(study.vehicle.body_mass),
                            fmt_shortest(study.vehicle.axle_mass)
                        )
                    },
                ),
                Err(e) => ("?".to_string(), e.to_string()),
            };
            let default = if *name == DEFAULT_PRESET {
                " (the default)"
            } else {
                ""
            };
            vec![format!("{name}{default}"), model, what]
        })
        .collect();
    out.push_str(&crate::tables::table(
        &[vec![
            "preset".to_string(),
            "vehicle.model".to_string(),
            "what".to_string(),
        ]],
        &rows,
        &[0, 1, 2],
        "  ",
    ));
    out
}

/// The keys as a Markdown table (key, unit, `thesis-rig` and `passenger-car` values,
/// meaning, source), the table of the README. A choice's unit column lists its names; a
/// key the preset's vehicle does not use shows `—` for that preset, and the source names
/// the passenger car's own source where it differs ([`key_source`]).
pub fn markdown_table() -> String {
    let base = preset_study(DEFAULT_PRESET).unwrap_or(Study::THESIS_RIG);
    let car = preset_study("passenger-car").unwrap_or(Study::THESIS_RIG);
    let mut out = String::from(
        "| key | unit | thesis-rig | passenger-car | meaning | source |\n|---|---|---|---|---|---|\n",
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
                format!("`{}`", k.display(k.raw(&base))),
            ),
            _ => (k.unit_label().to_string(), k.display(k.raw(&base))),
        };
        let value = if key_applies(k.key, base.car.model) {
            value
        } else {
            "—".to_string()
        };
        let car_value = if !key_applies(k.key, car.car.model) {
            "—".to_string()
        } else if matches!(k.kind, KeyKind::Choice(_)) {
            format!("`{}`", k.display(k.raw(&car)))
        } else {
            k.display(k.raw(&car))
        };
        let car_source = key_source("passenger-car", k);
        let source = if car_source == k.source || !key_applies(k.key, car.car.model) {
            k.source.to_string()
        } else {
            format!("{}; passenger-car: {car_source}", k.source)
        };
        out.push_str(&format!(
            "| `{}` | {unit} | {value} | {car_value} | {} | {source} |\n",
            k.key, k.description
        ));
    }
    out
}

/// Load and validate the configuration the arguments describe.
pub fn load(args: &ConfigArgs) -> Result<Config, CliError> {
    Config::load(Some(&args.preset), args.config.as_deref(), &args.set)
}
