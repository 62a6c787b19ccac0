//! `suspension config`: the effective configuration as TOML, the list of keys as text or
//! JSON, or the key table as Markdown.

use serde::Serialize;
use serde_json::Value;
use suspension::config::{preset_study, Key, KeyKind, Origin, KEYS};

use crate::cli::ConfigCmdArgs;
use crate::config::{load, markdown_table, Config};
use crate::error::CliError;
use crate::output::json_text;

/// One choice of a choice key.
#[derive(Serialize)]
struct ChoiceJson {
    name: &'static str,
    meaning: &'static str,
}

/// One key of `config --json`.
#[derive(Serialize)]
struct KeyJson {
    key: &'static str,
    section: &'static str,
    name: &'static str,
    /// The SI unit, empty for a dimensionless number or a choice.
    unit: &'static str,
    /// `number`, `number_or_none` (0 = none) or `choice`.
    kind: &'static str,
    /// The effective value: a number in `unit`, or the choice's name.
    value: Value,
    /// The value of the preset the configuration starts from.
    preset_value: Value,
    /// `preset`, `file`, `set` or `vary`, and what: the preset's name, the file, the
    /// argument.
    origin: &'static str,
    origin_detail: String,
    description: &'static str,
    thesis_source: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    choices: Option<Vec<ChoiceJson>>,
}

/// The document of `config --json`.
#[derive(Serialize)]
struct ConfigJson {
    preset: &'static str,
    sources: String,
    keys: Vec<KeyJson>,
}

fn value_json(key: &Key, value: f64) -> Value {
    match key.choice_name(value) {
        Some(name) => Value::from(name),
        None => serde_json::Number::from_f64(value).map_or(Value::Null, Value::Number),
    }
}

fn config_json(config: &Config) -> Result<Value, CliError> {
    let base = preset_study(config.preset).map_err(|e| CliError::internal(e.to_string()))?;
    let keys = KEYS
        .iter()
        .zip(&config.origins)
        .map(|(k, origin)| {
            let (origin, origin_detail) = match origin {
                Origin::Preset(name) => ("preset", name.to_string()),
                Origin::File(path) => ("file", path.clone()),
                Origin::Set(arg) => ("set", arg.clone()),
                Origin::Vary(arg) => ("vary", arg.clone()),
            };
            KeyJson {
                key: k.key,
                section: k.section(),
                name: k.name(),
                unit: k.unit,
                kind: match k.kind {
                    KeyKind::Number => "number",
                    KeyKind::NumberOrNone => "number_or_none",
                    KeyKind::Choice(_) => "choice",
                },
                value: value_json(k, k.raw(config.study())),
                preset_value: value_json(k, k.raw(&base)),
                origin,
                origin_detail,
                description: k.description,
                thesis_source: k.source,
                choices: k.choices().map(|c| {
                    c.iter()
                        .map(|&(name, meaning)| ChoiceJson { name, meaning })
                        .collect()
                }),
            }
        })
        .collect();
    serde_json::to_value(ConfigJson {
        preset: config.preset,
        sources: config.describe_sources(),
        keys,
    })
    .map_err(|e| CliError::internal(format!("cannot serialise the configuration: {e}")))
}

/// Run `suspension config` and return the text to print.
pub fn run(args: &ConfigCmdArgs) -> Result<String, CliError> {
    if args.markdown {
        // The table documents the keys, but a bad --config or --set is still an error.
        load(&args.config)?;
        return Ok(markdown_table());
    }
    let config = load(&args.config)?;
    Ok(if args.json {
        json_text(&config_json(&config)?)
    } else if args.list {
        config.list_keys()
    } else {
        config.to_toml()
    })
}
